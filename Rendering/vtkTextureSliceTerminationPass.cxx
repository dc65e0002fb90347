#include "vtkTextureSliceTerminationPass.h"

#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtk_glew.h"

#include "vtkTextureSliceOccluderFS.h"
#include "vtkTextureSliceOccluderVS.h"
#include "vtkTextureSliceResolveVS.h"
#include "vtkTextureSliceTerminateFS.h"

#include <vector>

namespace lamina
{
TerminationPass::TerminationPass() = default;
TerminationPass::~TerminationPass() = default;

bool TerminationPass::Prepare(vtkOpenGLRenderWindow* win, int width, int height)
{
  bool ok = AllocateDepthTarget(win, this->Depth, width, height);
  if (ok)
  {
    this->FBO->SetContext(win);
    this->FBO->Bind(GL_FRAMEBUFFER);
    this->FBO->AddDepthAttachment(this->Depth);
    this->FBO->DeactivateDrawBuffers();
    ok = this->FBO->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
  }
  if (ok && !this->Quad)
  {
    this->Quad.reset(
      new vtkOpenGLQuadHelper(win, vtkTextureSliceResolveVS, vtkTextureSliceTerminateFS, ""));
  }
  return ok && this->Quad->Program && this->Quad->Program->GetCompiled();
}

bool TerminationPass::TestBetweenDraws(int width, int height) const
{
  return this->LastTerminatedPixels < 0 ||
    this->LastTerminatedPixels * 100 >= static_cast<vtkIdType>(width) * height;
}

void TerminationPass::Run(vtkOpenGLRenderWindow* win, vtkTextureObject* accumulation,
  double threshold, bool count, vtkTextureSliceRenderStatistics* stats)
{
  vtkOpenGLState* state = win->GetState();
  if (count)
  {
    if (!this->SamplesQuery)
    {
      glGenQueries(1, &this->SamplesQuery);
    }
    glBeginQuery(GL_SAMPLES_PASSED, this->SamplesQuery);
  }
  this->FBO->Bind(GL_FRAMEBUFFER);
  state->vtkglDisable(GL_BLEND);
  state->vtkglDepthFunc(GL_ALWAYS);
  state->vtkglDepthMask(GL_TRUE);
  win->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
  accumulation->Activate();
  this->Quad->Program->SetUniformi("accumulation", accumulation->GetTextureUnit());
  this->Quad->Program->SetUniformf("threshold", static_cast<float>(threshold));
  this->Quad->Render();
  accumulation->Deactivate();
  if (count)
  {
    glEndQuery(GL_SAMPLES_PASSED);
    GLuint samples = 0;
    glGetQueryObjectuiv(this->SamplesQuery, GL_QUERY_RESULT, &samples);
    stats->SetTerminatedPixels(static_cast<vtkIdType>(samples));
    this->LastTerminatedPixels = static_cast<vtkIdType>(samples);
  }
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglDepthFunc(GL_LESS);
  state->vtkglEnable(GL_BLEND);
}

bool TerminationPass::BrickVisible(vtkOpenGLRenderWindow* win, const vtkVolumeBrickLayout::Box& b,
  const SliceFrame& f, vtkMatrix4x4* mcdc)
{
  vtkOpenGLState* state = win->GetState();
  vtkShaderProgram* occluder = win->GetShaderCache()->ReadyShaderProgram(
    vtkTextureSliceOccluderVS, vtkTextureSliceOccluderFS, "");
  if (!occluder)
  {
    return true; // no query: draw the brick
  }
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
  {
    const double grow = f.Spacing * vtkMath::Norm(f.Inverse[a]);
    lo[a] = f.Box[2 * a] + b.Lo[a] - grow;
    hi[a] = f.Box[2 * a] + b.Hi[a] + grow;
  }
  // The 12 triangles of the box's faces, model coordinates (world relative to the centre).
  static const int faces[6][4] = { { 0, 2, 6, 4 }, { 1, 5, 7, 3 }, { 0, 4, 5, 1 }, { 2, 3, 7, 6 },
    { 0, 1, 3, 2 }, { 4, 6, 7, 5 } };
  double corners[8][3];
  for (int c = 0; c < 8; ++c)
  {
    const double p[4] = { c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2],
      1.0 };
    double w[4];
    f.IndexToWorld->MultiplyPoint(p, w);
    for (int k = 0; k < 3; ++k)
    {
      corners[c][k] = w[k] - f.Centre[k];
    }
  }
  std::vector<float> vertices;
  for (const auto& face : faces)
  {
    for (int corner : { face[0], face[1], face[2], face[0], face[2], face[3] })
    {
      for (int k = 0; k < 3; ++k)
      {
        vertices.push_back(static_cast<float>(corners[corner][k]));
      }
    }
  }
  occluder->SetUniformMatrix("MCDCMatrix", mcdc);
  this->OccluderVAO->Bind();
  this->OccluderVBO->Upload(vertices, vtkOpenGLBufferObject::ArrayBuffer);
  this->OccluderVAO->AddAttributeArray(
    occluder, this->OccluderVBO, "vertexMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
  if (!this->OcclusionQuery)
  {
    glGenQueries(1, &this->OcclusionQuery);
  }
  GLboolean mask[4] = { GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE };
  glGetBooleanv(GL_COLOR_WRITEMASK, mask);
  state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glBeginQuery(GL_ANY_SAMPLES_PASSED, this->OcclusionQuery);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size() / 3));
  glEndQuery(GL_ANY_SAMPLES_PASSED);
  state->vtkglColorMask(mask[0], mask[1], mask[2], mask[3]);
  this->OccluderVAO->Release();
  GLuint any = 1;
  glGetQueryObjectuiv(this->OcclusionQuery, GL_QUERY_RESULT, &any);
  return any != 0;
}

void TerminationPass::Release(vtkWindow* window)
{
  this->Depth->ReleaseGraphicsResources(window);
  this->FBO->ReleaseGraphicsResources(window);
  ReleaseQuad(this->Quad, window);
  if (this->SamplesQuery)
  {
    glDeleteQueries(1, &this->SamplesQuery);
    this->SamplesQuery = 0;
  }
  if (this->OcclusionQuery)
  {
    glDeleteQueries(1, &this->OcclusionQuery);
    this->OcclusionQuery = 0;
  }
  this->OccluderVBO->ReleaseGraphicsResources();
  this->OccluderVAO->ReleaseGraphicsResources();
}
}
