#include "vtkTextureSliceCompositePass.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureSliceBrickCache.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceFramePlan.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceShading.h"
#include "vtkTextureSliceTerminationPass.h"
#include "vtkTextureSliceVolumeInput.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkTextureUnitManager.h"
#include "vtkVolumeBrickLayout.h"
#include "vtk_glew.h"

#include <cmath>

// The composite pass's brick loops (see vtkTextureSliceCompositePass.cxx for the rest).
namespace lamina
{
//------------------------------------------------------------------------------
// Stack bricks, back to front: each brick's stack for this axis on the pass's unit, its in-plane
// texture map, its layers and its box for the membership test.
bool CompositePass::DrawStackBricks(CompositeFrame& c, PassState& s)
{
  const FramePlan& plan = *c.Plan;
  const SliceFrame::Pass& pass = *s.Pass;
  vtkShaderProgram* program = s.Program;
  vtkOpenGLState* state = c.Window->GetState();
  const int* texDims = plan.TexDims;
  const bool cellData = plan.CellData;
  const double* box = c.Frame->Box;
  vtkTextureSliceBrickCache* cache = c.Input->GetBrickCache();
  const int a = pass.Axis;
  int u, v;
  vtkAxisAlignedSliceGeometry::GetInPlaneAxes(a, u, v);
  const int order[3] = { u, v, a };
  long long uploaded = 0;
  int evicted = 0, uploads = 0;
  bool ok = true;
  const double phase = std::fmod(static_cast<double>(pass.QuadRange[0]), pass.Spacing);
  program->SetUniformf("latticePhase", static_cast<float>(phase));
  for (const SliceFrame::Pass::Draw& draw : pass.Draws)
  {
    int first[3], last[3];
    c.Input->GetLayout()->GetBrickTexels(draw.Brick, plan.GhostTexels, first, last);
    const int key = 4 * draw.Brick + a;
    const bool resident = cache->IsResident(key);
    const unsigned int handle =
      cache->AcquireStack(c.Window, key, a, first, last, uploaded, evicted);
    if (!handle)
    {
      ok = false;
      break;
    }
    uploads += resident ? 0 : 1;
    state->vtkglActiveTexture(GL_TEXTURE0 + s.StackUnit);
    glBindTexture(GL_TEXTURE_2D_ARRAY, handle);
    const GLint filter = TextureFilter(c.Property);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, filter);
    int brickDims[3], gradientDims[3];
    for (int i = 0; i < 3; ++i)
    {
      brickDims[i] = last[i] - first[i] + 1;
      gradientDims[i] = i == a ? texDims[i] : brickDims[i];
    }
    float validLow[3], validHigh[3];
    TexelBox(first, last, texDims, cellData, box, order, validLow, validHigh);
    const float stackScale[3] = { static_cast<float>((box[2 * u + 1] - box[2 * u]) / brickDims[u]),
      static_cast<float>((box[2 * v + 1] - box[2 * v]) / brickDims[v]), 1.0f };
    const float stackShift[3] = { static_cast<float>(
                                    ((cellData ? 0.0 : 0.5) - first[u]) / brickDims[u]),
      static_cast<float>(((cellData ? 0.0 : 0.5) - first[v]) / brickDims[v]), 0.0f };
    program->SetUniform3f("texScale", stackScale);
    program->SetUniform3f("texShift", stackShift);
    const float layerMap[2] = { static_cast<float>(cellData ? texDims[a] : texDims[a] - 1),
      static_cast<float>((cellData ? -0.5 : 0.0) - first[a]) };
    program->SetUniform2f("layerMap", layerMap);
    program->SetUniformf("layerCount", static_cast<float>(brickDims[a]));
    program->SetUniformf("layerBase", static_cast<float>(first[a]));
    program->SetUniform3f("brickLow", validLow);
    program->SetUniform3f("brickHigh", validHigh);
    if (plan.Gradients)
    {
      SetGradientUniforms(program, c.Renderer, c.Property, *c.Frame, a, gradientDims, cellData,
        plan.Shading, ComponentEncoders(c).data(), plan.Components);
    }
    c.Clock->BeginFragments();
    glDrawArrays(GL_TRIANGLES, static_cast<GLint>(draw.First), static_cast<GLsizei>(draw.Count));
    c.Clock->EndFragments();
  }
  vtkTextureSliceRenderStatistics* stats = c.Stats;
  stats->SetVolumeBytesUploaded(stats->GetVolumeBytesUploaded() + uploaded);
  stats->SetBricksUploaded(stats->GetBricksUploaded() + uploads);
  stats->SetBricksEvicted(stats->GetBricksEvicted() + evicted);
  stats->SetVolumeTextureBytes(cache->GetResidentBytes());
  return ok;
}

//------------------------------------------------------------------------------
// The termination test: pixels that reached the threshold get depth 0 (after the last draw
// counted: the statistics' TerminatedPixels); then the slices' target and program again.
void CompositePass::RunTermination(CompositeFrame& c, PassState& s, bool count)
{
  this->VAO->Release();
  c.Clock->Mark(vtkTextureSliceRenderStatistics::PART_SLICES);
  c.Termination->Run(
    c.Window, this->AccumulationTexture, c.Mapper->GetEarlyTerminationOpacity(), count, c.Stats);
  c.Clock->Mark(vtkTextureSliceRenderStatistics::PART_TERMINATION);
  s.Target->Bind(GL_FRAMEBUFFER);
  if (s.DepthTarget)
  {
    s.Target->ActivateDrawBuffers(2);
  }
  else
  {
    s.Target->ActivateDrawBuffer(0);
  }
  c.Window->GetShaderCache()->ReadyShaderProgram(s.Program);
  this->VAO->Bind();
}

//------------------------------------------------------------------------------
// Brick by brick (view-aligned), back to front or front to back: each brick's texture (uploaded
// now if it is not resident; the cache may evict bricks drawn before) and its map from box to
// texture coordinates; front to back, the termination test between draws where it pays, and a
// brick whose every pixel has terminated skipped whole.
bool CompositePass::DrawBricks(CompositeFrame& c, PassState& s)
{
  const SliceFrame::Pass& pass = *s.Pass;
  const bool terminate = c.Terminate;
  // Termination tests between draws pay where pixels do terminate: when the last frame had at
  // least 1% of the viewport's pixels terminate (or this is the first such frame).
  const bool testTermination = terminate && c.Termination->TestBetweenDraws(c.Width, c.Height);
  bool counted = false, ok = true;
  long long uploaded = 0;
  int evicted = 0, uploads = 0, occluded = 0, skippedBrick = -1;
  for (const SliceFrame::Pass::Draw& draw : pass.Draws)
  {
    if (draw.Brick == skippedBrick)
    {
      continue;
    }
    // A later brick, front to back, with the termination depth up to date: its box is queried
    // first, and a brick whose every pixel has terminated is skipped whole.
    if (testTermination && &draw != &pass.Draws.front() && draw.Brick != (&draw - 1)->Brick)
    {
      this->VAO->Release();
      c.Clock->Mark(vtkTextureSliceRenderStatistics::PART_SLICES);
      const bool visible = c.Termination->BrickVisible(
        c.Window, c.Input->GetLayout()->GetBrickBox(draw.Brick), *c.Frame, c.Terms->MCDC);
      c.Clock->Mark(vtkTextureSliceRenderStatistics::PART_TERMINATION);
      c.Window->GetShaderCache()->ReadyShaderProgram(s.Program);
      this->VAO->Bind();
      if (!visible)
      {
        skippedBrick = draw.Brick;
        ++occluded;
        continue;
      }
    }
    if (!this->DrawBrick(c, s, draw.Brick, draw.First, draw.Count, uploaded, evicted, uploads))
    {
      ok = false;
      break;
    }
    const bool lastDraw = &draw == &pass.Draws.back();
    if (terminate && (lastDraw || testTermination))
    {
      this->RunTermination(c, s, lastDraw);
      counted = counted || lastDraw;
    }
  }
  if (terminate && !counted)
  {
    this->RunTermination(c, s, true); // the last brick was occluded: count all the same
  }
  vtkTextureSliceRenderStatistics* stats = c.Stats;
  stats->SetVolumeBytesUploaded(stats->GetVolumeBytesUploaded() + uploaded);
  stats->SetBricksUploaded(uploads);
  stats->SetBricksEvicted(evicted);
  stats->SetBricksOccluded(occluded);
  stats->SetBricksDrawn(stats->GetBricksDrawn() - occluded);
  stats->SetBricksSkipped(stats->GetBricksSkipped() + occluded);
  stats->SetVolumeTextureBytes(c.Input->GetBrickCache()->GetResidentBytes());
  if (terminate)
  {
    c.Window->GetState()->vtkglDisable(GL_DEPTH_TEST);
    s.Target->RemoveDepthAttachment();
  }
  return ok;
}

//------------------------------------------------------------------------------
// One view-aligned brick's vertices, its texture on a unit of its own (that unit's binding put
// back after the draw).
bool CompositePass::DrawBrick(CompositeFrame& c, PassState& s, int brickIndex,
  vtkIdType firstVertex, vtkIdType count, long long& uploaded, int& evicted, int& uploads)
{
  const FramePlan& plan = *c.Plan;
  vtkShaderProgram* program = s.Program;
  vtkOpenGLState* state = c.Window->GetState();
  const double* box = c.Frame->Box;
  const bool cellData = plan.CellData;
  int first[3], last[3];
  c.Input->GetLayout()->GetBrickTexels(brickIndex, plan.GhostTexels, first, last);
  const int key = 4 * brickIndex + 3; // (stack bricks use 4 * brick + axis)
  const bool resident = c.Input->GetBrickCache()->IsResident(key);
  vtkTextureObject* brick =
    c.Input->GetBrickCache()->Acquire(c.Window, key, first, last, uploaded, evicted);
  if (!brick)
  {
    return false;
  }
  uploads += resident ? 0 : 1;
  int brickDims[3];
  float brickScale[3], brickShift[3];
  for (int a = 0; a < 3; ++a)
  {
    brickDims[a] = last[a] - first[a] + 1;
    brickScale[a] = static_cast<float>((box[2 * a + 1] - box[2 * a]) / brickDims[a]);
    brickShift[a] = static_cast<float>(((cellData ? 0.0 : 0.5) - first[a]) / brickDims[a]);
  }
  program->SetUniform3f("texScale", brickScale);
  program->SetUniform3f("texShift", brickShift);
  // Where this brick's texture holds the field.
  const int xyz[3] = { 0, 1, 2 };
  float validLow[3], validHigh[3];
  TexelBox(first, last, plan.TexDims, cellData, box, xyz, validLow, validHigh);
  program->SetUniform3f("brickLow", validLow);
  program->SetUniform3f("brickHigh", validHigh);
  if (plan.Gradients)
  {
    SetGradientUniforms(program, c.Renderer, c.Property, *c.Frame, -1, brickDims, cellData,
      plan.Shading, ComponentEncoders(c).data(), plan.Components);
  }
  const int brickUnit = state->GetTextureUnitManager()->Allocate();
  if (brickUnit < 0)
  {
    return false;
  }
  state->vtkglActiveTexture(GL_TEXTURE0 + brickUnit);
  GLint previousBrick = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_3D, &previousBrick);
  glBindTexture(GL_TEXTURE_3D, brick->GetHandle());
  const GLint filter = TextureFilter(c.Property);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
  program->SetUniformi("volumeTexture", brickUnit);
  c.Clock->BeginFragments();
  glDrawArrays(GL_TRIANGLES, static_cast<GLint>(firstVertex), static_cast<GLsizei>(count));
  c.Clock->EndFragments();
  state->vtkglActiveTexture(GL_TEXTURE0 + brickUnit);
  glBindTexture(GL_TEXTURE_3D, static_cast<GLuint>(previousBrick));
  state->GetTextureUnitManager()->Free(brickUnit);
  return true;
}

}
