#include "vtkTextureSliceOutputPass.h"

#include "vtkDualDepthPeelingPass.h"
#include "vtkFloatArray.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureSliceGL.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtk_glew.h"

#include "vtkTextureSlicePeelFS.h"
#include "vtkTextureSliceResolveFS.h"

#include <limits>

namespace lamina
{
OutputPass::OutputPass(vtkVolumeMapper* owner)
  : Owner(owner)
  , ResolveFS(vtkTextureSliceResolveFS)
{
}

OutputPass::~OutputPass() = default;

void OutputPass::ClearResults()
{
  this->FloatResult->Initialize();
  this->DepthResult->Initialize();
}

bool OutputPass::Resolve(
  vtkOpenGLRenderWindow* win, const ResolveTerms& t, int originX, int originY, int segment)
{
  vtkOpenGLState* state = win->GetState();
  const int shaderBlend = t.ShaderBlend, width = t.Width, height = t.Height;
  vtkTextureObject* table = t.Table;
  vtkTextureObject* accumulation = t.Accumulation;
  vtkTextureObject* accumulation2 = t.Accumulation2;
  const double secondWeight = t.SecondWeight;
  const bool keepFloat = t.KeepFloat;
  const int variant = BlendVariant(shaderBlend) | (secondWeight > 0.0 ? VARIANT_TWO_STACKS : 0) |
    (t.Volumes > 0 ? VARIANT_MULTI_VOLUME : 0);
  std::unique_ptr<vtkOpenGLQuadHelper>& quad = this->ResolveQuads[variant];
  vtkShaderProgram* resolve = ReadyQuad(quad, win, this->ResolveFS.Get(variant).c_str());
  const bool ok = resolve != nullptr;
  // The float result target is made before any texture is activated: allocating a texture
  // binds it on the active unit.
  // Into a target of the caller's (a depth-peeling segment): resolved there only.
  const bool into = segment >= 0;
  const bool keep = ok && (into || keepFloat) &&
    (into ? EnsureTarget(
              win, this->SegmentTextures[segment], this->SegmentFBOs[segment], width, height)
          : EnsureTarget(win, this->ResultTexture, this->ResultFBO, width, height));
  if (ok)
  {
    accumulation->Activate();
    if (secondWeight > 0.0)
    {
      accumulation2->Activate();
      resolve->SetUniformi("accumulation2", accumulation2->GetTextureUnit());
      resolve->SetUniformf("secondWeight", static_cast<float>(secondWeight));
    }
    if (t.Volumes > 0)
    {
      this->ActivateVolumes(resolve, t, true);
    }
    else
    {
      table->Activate();
      resolve->SetUniformi("transferFunction", table->GetTextureUnit());
      resolve->SetUniform2f("valueToTable", t.ValueToTable);
    }
    resolve->SetUniformi("accumulation", accumulation->GetTextureUnit());
    state->vtkglBlendEquation(GL_FUNC_ADD);
    if (keep)
    {
      state->vtkglViewport(0, 0, width, height);
      state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
      state->vtkglClear(GL_COLOR_BUFFER_BIT);
      state->vtkglDisable(GL_BLEND);
      RenderInRect(state, quad.get(), this->Footprint);
    }
    if (keep && !into)
    {
      vtkNew<vtkFloatArray> pixels;
      pixels->SetName("RGBA");
      pixels->SetNumberOfComponents(4);
      pixels->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
      this->ResultFBO->ActivateReadBuffer(0);
      glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, pixels->GetPointer(0));
      this->FloatResult->SetDimensions(width, height, 1);
      this->FloatResult->GetPointData()->SetScalars(pixels);
    }
    if (!into)
    {
      state->PopFramebufferBindings();
      state->PushFramebufferBindings(); // balanced by the pop below
      state->vtkglViewport(originX, originY, width, height);
      state->vtkglEnable(GL_BLEND);
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      state->vtkglDisable(GL_DEPTH_TEST);
      RenderInRect(state, quad.get(), this->Footprint, originX, originY);
    }
    if (t.Volumes > 0)
    {
      this->ActivateVolumes(resolve, t, false);
    }
    else
    {
      table->Deactivate();
    }
    if (secondWeight > 0.0)
    {
      accumulation2->Deactivate();
    }
    accumulation->Deactivate();
  }
  return ok;
}

// Several volumes' resolve terms: each volume's table (the samplers of absent volumes share
// volume 0's) and the lengths target, activated (or, `on` false, deactivated).
void OutputPass::ActivateVolumes(vtkShaderProgram* resolve, const ResolveTerms& t, bool on)
{
  for (int v = 0; v < t.Volumes; ++v)
  {
    if (on)
    {
      t.Tables[v]->Activate();
    }
    else
    {
      t.Tables[v]->Deactivate();
    }
  }
  if (!on)
  {
    t.Lengths->Deactivate();
    return;
  }
  t.Lengths->Activate();
  for (int v = 0; v < 4; ++v)
  {
    resolve->SetUniformi(TableSamplers[v], t.Tables[v < t.Volumes ? v : 0]->GetTextureUnit());
  }
  resolve->SetUniform2fv("valueToTables", 4, t.ValueToTables);
  resolve->SetUniformi("numberOfVolumes", t.Volumes);
  resolve->SetUniformi("lengths", t.Lengths->GetTextureUnit());
}

bool OutputPass::ResolveSegment(vtkOpenGLRenderWindow* win, const ResolveTerms& t, int segment)
{
  return this->Resolve(win, t, 0, 0, segment);
}

//------------------------------------------------------------------------------
bool OutputPass::Finish(vtkOpenGLRenderWindow* win, const ResolveTerms& t,
  vtkDualDepthPeelingPass* peeling, vtkVolume* vol, int stage, int segments, int originX,
  int originY, bool ok)
{
  vtkOpenGLState* state = win->GetState();
  if (peeling)
  {
    state->PopFramebufferBindings();
    return ok && this->WritePeelSegments(win, peeling, vol, stage, segments, t.Width, t.Height);
  }
  ok = ok && this->Resolve(win, t, originX, originY, -1);
  state->PopFramebufferBindings();
  return ok;
}

//------------------------------------------------------------------------------
bool OutputPass::WritePeelSegments(vtkOpenGLRenderWindow* win, vtkDualDepthPeelingPass* peeling,
  vtkVolume* vol, int stage, int segments, int width, int height)
{
  vtkOpenGLState* state = win->GetState();
  vtkShaderProgram* program = ReadyQuad(this->PeelQuad, win, vtkTextureSlicePeelFS);
  if (!program)
  {
    return false;
  }
  vtkTextureObject* front = this->SegmentTextures[0];
  vtkTextureObject* back = segments == 2 ? this->SegmentTextures[1].GetPointer() : front;
  front->Activate();
  if (back != front)
  {
    back->Activate();
  }
  program->SetUniformi("segment0", front->GetTextureUnit());
  program->SetUniformi("segment1", back->GetTextureUnit());
  program->SetUniformi("ddpStage", stage);
  peeling->SetShaderParameters(program, this->Owner, vol);
  state->vtkglViewport(0, 0, width, height);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglEnable(GL_BLEND);
  if (stage == 3)
  {
    state->vtkglBlendEquation(GL_FUNC_ADD);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  else
  {
    state->vtkglBlendEquation(GL_MAX);
  }
  this->PeelQuad->Render();
  if (back != front)
  {
    back->Deactivate();
  }
  front->Deactivate();
  return true;
}

void OutputPass::EmptyResults(vtkRenderer* ren, bool isosurface, bool keepFloat)
{
  int width = 0, height = 0, originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &originX, &originY);
  if (!keepFloat || width < 1 || height < 1)
  {
    return;
  }
  vtkNew<vtkFloatArray> pixels;
  pixels->SetName("RGBA");
  pixels->SetNumberOfComponents(4);
  pixels->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
  pixels->Fill(0.0);
  this->FloatResult->SetDimensions(width, height, 1);
  this->FloatResult->GetPointData()->SetScalars(pixels);
  if (isosurface)
  {
    vtkNew<vtkFloatArray> depths;
    depths->SetName("Depth");
    depths->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
    depths->Fill(std::numeric_limits<float>::infinity());
    this->DepthResult->SetDimensions(width, height, 1);
    this->DepthResult->GetPointData()->SetScalars(depths);
  }
}

void OutputPass::Release(vtkWindow* window)
{
  this->ResultTexture->ReleaseGraphicsResources(window);
  this->ResultFBO->ReleaseGraphicsResources(window);
  for (int i = 0; i < 2; ++i)
  {
    this->SegmentTextures[i]->ReleaseGraphicsResources(window);
    this->SegmentFBOs[i]->ReleaseGraphicsResources(window);
  }
  for (auto& quad : this->ResolveQuads)
  {
    ReleaseQuad(quad.second, window);
  }
  this->ResolveQuads.clear();
  ReleaseQuad(this->PeelQuad, window);
}
}
