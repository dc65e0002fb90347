#include "vtkTextureSliceRegionPass.h"

#include "vtkDataSet.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceHelperErrors.h"
#include "vtk_glew.h"

#include "vtkTextureSliceRegionFS.h"
#include "vtkTextureSliceRegionVS.h"

#include <algorithm>
#include <vector>

namespace
{
// The program's uniforms for the boundary: its data -> model map (the prop matrix, shifted to the
// volume centre, from the corners' shift `shift`), MCDC, and the view's normal, eye and
// direction with the depth map over the region's view distances (`b`: its bounds).
void SetBoundaryUniforms(vtkShaderProgram* program, vtkMatrix4x4* propMatrix,
  const double centre[3], vtkMatrix4x4* mcdc, const double normal[3], const double eye[3],
  const double viewDirection[3], bool parallel, const double* b, const double shift[3])
{
  // Data -> model: the prop matrix, shifted to the volume centre, from the corners' shift; GL
  // layout (transposed).
  vtkNew<vtkMatrix4x4> dataToModel;
  dataToModel->DeepCopy(propMatrix);
  for (int r = 0; r < 3; ++r)
  {
    double t = dataToModel->GetElement(r, 3) - centre[r];
    for (int c = 0; c < 3; ++c)
    {
      t += dataToModel->GetElement(r, c) * shift[c];
    }
    dataToModel->SetElement(r, 3, t);
  }
  // The region's view distances over its bounds (corners through the same map), for the depth.
  double sLow = VTK_DOUBLE_MAX, sHigh = -VTK_DOUBLE_MAX;
  for (int corner = 0; corner < 8; ++corner)
  {
    const double p[4] = { b[corner & 1 ? 1 : 0] - shift[0], b[corner & 2 ? 3 : 2] - shift[1],
      b[corner & 4 ? 5 : 4] - shift[2], 1.0 };
    double m[4];
    dataToModel->MultiplyPoint(p, m);
    const double sv = (m[0] - eye[0]) * viewDirection[0] + (m[1] - eye[1]) * viewDirection[1] +
      (m[2] - eye[2]) * viewDirection[2];
    sLow = std::min(sLow, sv);
    sHigh = std::max(sHigh, sv);
  }
  if (!parallel)
  {
    sLow = std::max(sLow, 0.0);
  }
  const double margin = 1e-3 * (sHigh - sLow) + 1e-12;
  sLow -= margin;
  sHigh += margin;
  dataToModel->Transpose();
  program->SetUniformMatrix("dataToModel", dataToModel);
  program->SetUniformMatrix("MCDCMatrix", mcdc);
  const float normalF[3] = { static_cast<float>(normal[0]), static_cast<float>(normal[1]),
    static_cast<float>(normal[2]) };
  const float eyeF[3] = { static_cast<float>(eye[0]), static_cast<float>(eye[1]),
    static_cast<float>(eye[2]) };
  const float dopF[3] = { static_cast<float>(viewDirection[0]),
    static_cast<float>(viewDirection[1]), static_cast<float>(viewDirection[2]) };
  program->SetUniform3f("sliceNormalWC", normalF);
  program->SetUniform3f("eyeWC", eyeF);
  program->SetUniform3f("viewDirectionWC", dopF);
  const float depthMap[2] = { static_cast<float>(sLow), static_cast<float>(1.0 / (sHigh - sLow)) };
  program->SetUniform2f("depthMap", depthMap);
}
}

namespace lamina
{
RegionPass::RegionPass(vtkObject* owner, HelperErrors& errors)
  : MapperPart(owner, errors)
{
  errors.Watch(this->Surface);
}

bool RegionPass::Update()
{
  this->Surface->SetRegion(this->Region);
  return !this->Region || this->Surface->Update();
}

bool RegionPass::EyeInside(vtkMatrix4x4* propMatrix, const double eye[3])
{
  vtkNew<vtkMatrix4x4> worldToData;
  vtkMatrix4x4::Invert(propMatrix, worldToData);
  const double eye4[4] = { eye[0], eye[1], eye[2], 1.0 };
  double eyeData[4];
  worldToData->MultiplyPoint(eye4, eyeData);
  return this->Surface->IsInside(eyeData);
}

int RegionPass::Peel(vtkOpenGLRenderWindow* win, vtkMatrix4x4* propMatrix, const double centre[3],
  vtkMatrix4x4* mcdc, const double normal[3], const double eye[3], const double viewDirection[3],
  bool parallel, bool eyeInside, int width, int height)
{
  vtkOpenGLState* state = win->GetState();
  vtkRegionOfInterestSurface* surface = this->Surface;
  for (int i = 0; i < 2; ++i)
  {
    if (!AllocateTarget(win, this->Layers[i], width, height) ||
      !AllocateDepthTarget(win, this->Depth[i], width, height))
    {
      return -1;
    }
  }
  vtkOpenGLFramebufferObject* fbo = this->FBO;
  fbo->SetContext(win);
  fbo->Bind(GL_FRAMEBUFFER);
  const float eyeOffset = static_cast<float>(vtkMath::Dot(eye, normal));
  for (int i = 0; i < 2; ++i)
  {
    const float none[4] = { i == 0 && eyeInside ? eyeOffset : 3e38f, 3e38f, 3e38f, 3e38f };
    fbo->AddColorAttachment(0, this->Layers[i]);
    fbo->ActivateDrawBuffer(0);
    glClearBufferfv(GL_COLOR, 0, none);
  }
  vtkShaderProgram* program =
    win->GetShaderCache()->ReadyShaderProgram(vtkTextureSliceRegionVS, vtkTextureSliceRegionFS, "");
  if (!program)
  {
    return -1;
  }
  this->VAO->Bind();
  // The boundary relative to its bounds' centre (float precision far from the origin).
  const double* b = surface->GetBounds();
  const double shift[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const vtkIdType corners = 3 * surface->GetNumberOfTriangles();
  if (this->UploadedBuild != surface->GetBuildCount() || this->Shift[0] != shift[0] ||
    this->Shift[1] != shift[1] || this->Shift[2] != shift[2])
  {
    std::vector<float> vertices(static_cast<size_t>(3 * corners));
    const double* c = surface->GetTriangleCorners();
    for (vtkIdType i = 0; i < 3 * corners; ++i)
    {
      vertices[static_cast<size_t>(i)] = static_cast<float>(c[i] - shift[i % 3]);
    }
    this->VBO->Upload(vertices, vtkOpenGLBufferObject::ArrayBuffer);
    this->UploadedBuild = surface->GetBuildCount();
    std::copy(shift, shift + 3, this->Shift);
  }
  this->VAO->AddAttributeArray(
    program, this->VBO, "vertexDC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
  SetBoundaryUniforms(
    program, propMatrix, centre, mcdc, normal, eye, viewDirection, parallel, b, shift);

  GLboolean mask[4] = { GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE };
  glGetBooleanv(GL_COLOR_WRITEMASK, mask);
  const GLboolean depthClamp = glIsEnabled(GL_DEPTH_CLAMP);
  glEnable(GL_DEPTH_CLAMP);
  state->vtkglDisable(GL_BLEND);
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglDepthFunc(GL_LESS);
  state->vtkglDepthMask(GL_TRUE);
  state->vtkglClearDepth(1.0);
  const int layers = this->PeelLayers(program, state, corners, eyeInside);
  fbo->RemoveDepthAttachment();
  state->vtkglColorMask(mask[0], mask[1], mask[2], mask[3]);
  if (!depthClamp)
  {
    glDisable(GL_DEPTH_CLAMP);
  }
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  this->VAO->Release();
  return layers;
}

int RegionPass::PeelLayers(
  vtkShaderProgram* program, vtkOpenGLState* state, vtkIdType corners, bool eyeInside)
{
  vtkOpenGLFramebufferObject* fbo = this->FBO;
  if (!this->Query)
  {
    glGenQueries(1, &this->Query);
  }
  const int firstPeeled = eyeInside ? 1 : 0;
  int layers = firstPeeled;
  const int maxLayers = MaxLayers;
  for (int i = firstPeeled; i <= maxLayers; ++i)
  {
    // Pass maxLayers only asks whether a pixel has more crossings (colour writes off).
    const bool probe = i == maxLayers;
    fbo->AddColorAttachment(0, this->Layers[std::min(i, maxLayers - 1) / 4]);
    fbo->AddDepthAttachment(this->Depth[i % 2]);
    fbo->ActivateDrawBuffer(0);
    state->vtkglClear(GL_DEPTH_BUFFER_BIT);
    const int channel = i % 4;
    state->vtkglColorMask(!probe && channel == 0, !probe && channel == 1, !probe && channel == 2,
      !probe && channel == 3);
    program->SetUniformi("firstLayer", i == firstPeeled ? 1 : 0);
    vtkTextureObject* previous = this->Depth[(i + 1) % 2];
    if (i > firstPeeled)
    {
      previous->Activate();
      program->SetUniformi("previousDepth", previous->GetTextureUnit());
    }
    glBeginQuery(GL_ANY_SAMPLES_PASSED, this->Query);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(corners));
    glEndQuery(GL_ANY_SAMPLES_PASSED);
    if (i > firstPeeled)
    {
      previous->Deactivate();
    }
    GLuint any = 0;
    glGetQueryObjectuiv(this->Query, GL_QUERY_RESULT, &any);
    if (!any)
    {
      break;
    }
    if (probe)
    {
      if (!this->WarnedLayers)
      {
        this->WarnedLayers = true;
        vtkWarningWithObjectMacro(this->Owner,
          "The region of interest's boundary crosses some pixels' rays more than "
            << maxLayers << " times: the parts beyond the " << maxLayers
            << "th crossing are not drawn");
      }
      break;
    }
    layers = i + 1;
  }
  return layers;
}

void RegionPass::Activate(vtkShaderProgram* program, int layers)
{
  this->Layers[0]->Activate();
  program->SetUniformi("regionLayers0", this->Layers[0]->GetTextureUnit());
  this->Layers[1]->Activate();
  program->SetUniformi("regionLayers1", this->Layers[1]->GetTextureUnit());
  program->SetUniformi("regionLayerCount", layers);
}

void RegionPass::Deactivate()
{
  this->Layers[0]->Deactivate();
  this->Layers[1]->Deactivate();
}

void RegionPass::Release(vtkWindow* window)
{
  for (int i = 0; i < 2; ++i)
  {
    this->Layers[i]->ReleaseGraphicsResources(window);
    this->Depth[i]->ReleaseGraphicsResources(window);
  }
  this->FBO->ReleaseGraphicsResources(window);
  this->VBO->ReleaseGraphicsResources();
  this->VAO->ReleaseGraphicsResources();
  this->UploadedBuild = -1;
  if (this->Query)
  {
    glDeleteQueries(1, &this->Query);
    this->Query = 0;
  }
}
}
