#include "vtkTextureSliceGL.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkCamera.h"
#include "vtkDualDepthPeelingPass.h"
#include "vtkInformation.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderPass.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkProp.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include "vtkTextureSliceResolveVS.h"

#include <cassert>
#include <cstring>

namespace lamina
{
//------------------------------------------------------------------------------
void PartClock::Start(vtkTextureSliceRenderStatistics* stats)
{
  this->Stats = stats;
  if (stats)
  {
    glFinish(); // what VTK drew before the mapper is not charged to it
    stats->SetPartsProfiled(true);
    this->Last = std::chrono::steady_clock::now();
  }
}

void PartClock::BeginFragments()
{
  if (!this->Stats || !(GLEW_ARB_pipeline_statistics_query || GLEW_VERSION_4_6))
  {
    return;
  }
  if (this->Stats->GetFragmentsShaded() < 0)
  {
    this->Stats->SetFragmentsShaded(0);
  }
  assert(this->FragmentQuery == 0);
  glGenQueries(1, &this->FragmentQuery);
  glBeginQuery(GL_FRAGMENT_SHADER_INVOCATIONS, this->FragmentQuery);
}

void PartClock::EndFragments()
{
  if (this->FragmentQuery == 0)
  {
    return;
  }
  glEndQuery(GL_FRAGMENT_SHADER_INVOCATIONS);
  GLuint64 invocations = 0;
  glGetQueryObjectui64v(this->FragmentQuery, GL_QUERY_RESULT, &invocations);
  glDeleteQueries(1, &this->FragmentQuery);
  this->FragmentQuery = 0;
  this->Stats->SetFragmentsShaded(
    this->Stats->GetFragmentsShaded() + static_cast<vtkIdType>(invocations));
}

void PartClock::Mark(int part)
{
  if (!this->Stats)
  {
    return;
  }
  glFinish();
  const auto now = std::chrono::steady_clock::now();
  this->Stats->AddPartSeconds(part, std::chrono::duration<double>(now - this->Last).count());
  this->Last = now;
}

const unsigned int kInternalFormats[3][4] = { { GL_R8, GL_RG8, GL_RGB8, GL_RGBA8 },
  { GL_R16, GL_RG16, GL_RGB16, GL_RGBA16 }, { GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F } };
const unsigned int kPixelFormats[4] = { GL_RED, GL_RG, GL_RGB, GL_RGBA };
const unsigned int kPixelTypes[3] = { GL_UNSIGNED_BYTE, GL_UNSIGNED_SHORT, GL_FLOAT };

namespace
{
// The pass's stage is protected in VTK 9.1: read through a member pointer a subclass may take.
struct PeelingPassStage : public vtkDualDepthPeelingPass
{
  static int Of(vtkDualDepthPeelingPass* pass)
  {
    switch (pass->*(&PeelingPassStage::CurrentStage))
    {
      case InitializingDepth:
        return 1;
      case Peeling:
        return 2;
      case AlphaBlending:
        return 3;
      default:
        return 0;
    }
  }
};
}

int PeelingStage(vtkDualDepthPeelingPass* pass)
{
  return pass ? PeelingPassStage::Of(pass) : 0;
}

vtkDualDepthPeelingPass* FindPeelingPass(vtkProp* prop)
{
  vtkInformation* keys = prop ? prop->GetPropertyKeys() : nullptr;
  if (!keys || !keys->Has(vtkOpenGLRenderPass::RenderPasses()))
  {
    return nullptr;
  }
  for (int i = 0; i < keys->Length(vtkOpenGLRenderPass::RenderPasses()); ++i)
  {
    auto* pass =
      vtkDualDepthPeelingPass::SafeDownCast(keys->Get(vtkOpenGLRenderPass::RenderPasses(), i));
    if (pass && PeelingPassStage::Of(pass) != 0)
    {
      return pass;
    }
  }
  return nullptr;
}

CameraTerms::CameraTerms(vtkRenderer* ren, vtkCamera* camera, const double centre[3])
{
  vtkMatrix3x3* norms;
  static_cast<vtkOpenGLCamera*>(camera)->GetKeyMatrices(
    ren, this->WCVC, norms, this->VCDC, this->WCDC);
  vtkNew<vtkMatrix4x4> shiftT;
  for (int c = 0; c < 3; ++c)
  {
    shiftT->SetElement(3, c, centre[c]);
  }
  vtkMatrix4x4::Multiply4x4(shiftT, this->WCDC, this->MCDC);
  camera->GetPosition(this->Eye);
  camera->GetDirectionOfProjection(this->Dop);
  for (int c = 0; c < 3; ++c)
  {
    this->EyeModel[c] = this->Eye[c] - centre[c];
    this->EyeF[c] = static_cast<float>(this->EyeModel[c]);
    this->DopF[c] = static_cast<float>(this->Dop[c]);
  }
  this->Near = camera->GetClippingRange()[0];
  this->Far = camera->GetClippingRange()[1];
}

FrameStateGuard::FrameStateGuard(vtkOpenGLState* state)
  : State(state)
  , Blend(state, GL_BLEND)
  , Depth(state, GL_DEPTH_TEST)
  , Cull(state, GL_CULL_FACE)
  , Scissor(state, GL_SCISSOR_TEST)
  , BlendFunc(state)
  , Viewport(state)
  , DepthMask(state)
  , ClearColor(state)
  , ScissorBox(state)
  , BlendEquationRGB(GL_FUNC_ADD)
  , BlendEquationAlpha(GL_FUNC_ADD)
  , DepthFunc(GL_LESS)
{
  glGetIntegerv(GL_BLEND_EQUATION_RGB, &this->BlendEquationRGB);
  glGetIntegerv(GL_BLEND_EQUATION_ALPHA, &this->BlendEquationAlpha);
  glGetIntegerv(GL_DEPTH_FUNC, &this->DepthFunc);
  glGetDoublev(GL_DEPTH_CLEAR_VALUE, &this->ClearDepth);
}

FrameStateGuard::~FrameStateGuard()
{
  this->State->vtkglBlendEquationSeparate(static_cast<unsigned int>(this->BlendEquationRGB),
    static_cast<unsigned int>(this->BlendEquationAlpha));
  this->State->vtkglDepthFunc(static_cast<unsigned int>(this->DepthFunc));
  this->State->vtkglClearDepth(this->ClearDepth);
}

void FootprintRect(vtkMatrix4x4* indexToWorld, const double centre[3], const double box[6],
  vtkMatrix4x4* mcdc, int width, int height, int rect[4])
{
  double lo[2] = { 1e300, 1e300 }, hi[2] = { -1e300, -1e300 };
  for (int corner = 0; corner < 8; ++corner)
  {
    const double index[4] = { box[corner & 1 ? 1 : 0], box[corner & 2 ? 3 : 2],
      box[corner & 4 ? 5 : 4], 1.0 };
    double world[4], clip[4];
    indexToWorld->MultiplyPoint(index, world);
    const double model[4] = { world[0] - centre[0], world[1] - centre[1], world[2] - centre[2],
      1.0 };
    // MCDC is stored for GL (transposed): clip = model * MCDC.
    for (int r = 0; r < 4; ++r)
    {
      clip[r] = 0.0;
      for (int k = 0; k < 4; ++k)
      {
        clip[r] += model[k] * mcdc->GetElement(k, r);
      }
    }
    if (!(clip[3] > 1e-9 * std::abs(clip[2]) && clip[3] > 0.0))
    {
      rect[0] = rect[1] = 0; // a corner behind the eye: the whole target
      rect[2] = width;
      rect[3] = height;
      return;
    }
    for (int a = 0; a < 2; ++a)
    {
      const double ndc = clip[a] / clip[3];
      lo[a] = std::min(lo[a], ndc);
      hi[a] = std::max(hi[a], ndc);
    }
  }
  const int size[2] = { width, height };
  int low[2], high[2];
  for (int a = 0; a < 2; ++a)
  {
    const double from = std::floor((lo[a] * 0.5 + 0.5) * size[a]) - 1.0;
    const double to = std::ceil((hi[a] * 0.5 + 0.5) * size[a]) + 1.0;
    low[a] = static_cast<int>(std::max(0.0, std::min(from, double(size[a]))));
    high[a] = static_cast<int>(std::max(0.0, std::min(to, double(size[a]))));
  }
  rect[0] = low[0];
  rect[1] = low[1];
  rect[2] = high[0] - low[0];
  rect[3] = high[1] - low[1];
}

void RenderInRect(
  vtkOpenGLState* state, vtkOpenGLQuadHelper* quad, const int rect[4], int originX, int originY)
{
  vtkOpenGLState::ScopedglEnableDisable scissorTest(state, GL_SCISSOR_TEST);
  vtkOpenGLState::ScopedglScissor scissorBox(state);
  state->vtkglEnable(GL_SCISSOR_TEST);
  state->vtkglScissor(originX + rect[0], originY + rect[1], rect[2], rect[3]);
  quad->Render();
}

void SetPixelRayUniforms(vtkShaderProgram* program, vtkMatrix4x4* wcvc, vtkMatrix4x4* vcdc)
{
  const char* viewRows[3] = { "viewToWorld0", "viewToWorld1", "viewToWorld2" };
  for (int r = 0; r < 3; ++r)
  {
    const float row[3] = { static_cast<float>(wcvc->GetElement(r, 0)),
      static_cast<float>(wcvc->GetElement(r, 1)), static_cast<float>(wcvc->GetElement(r, 2)) };
    program->SetUniform3f(viewRows[r], row);
  }
  auto P = [vcdc](int r, int c) { return static_cast<float>(vcdc->GetElement(c, r)); };
  const float projectionX[4] = { P(0, 0), P(0, 1), P(0, 2), P(0, 3) };
  const float projectionY[4] = { P(1, 1), P(1, 2), P(1, 3), 0.0f };
  program->SetUniform4f("projectionX", projectionX);
  program->SetUniform4f("projectionY", projectionY);
}

void SetChordCameraUniforms(vtkShaderProgram* chords, vtkMatrix4x4* wcvc, vtkMatrix4x4* vcdc,
  double nearDistance, double farDistance)
{
  SetPixelRayUniforms(chords, wcvc, vcdc);
  auto P = [vcdc](int r, int c) { return static_cast<float>(vcdc->GetElement(c, r)); };
  const float depthTerms[2] = { -P(2, 2), P(2, 3) };
  chords->SetUniform2f("depthTerms", depthTerms);
  chords->SetUniformf("nearDistance", static_cast<float>(nearDistance));
  chords->SetUniformf("farDistance", static_cast<float>(farDistance));
}

void BeginSlicingState(vtkOpenGLState* state)
{
  state->PushFramebufferBindings();
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_CULL_FACE);
  state->vtkglDepthMask(GL_FALSE);
}

void SetSliceFrameUniforms(vtkShaderProgram* program, const float rows[3][3], const int order[3],
  const float normal[3], const float eye[3], const float dop[3], int parallel)
{
  program->SetUniform3f("directionToBox0", rows[order[0]]);
  program->SetUniform3f("directionToBox1", rows[order[1]]);
  program->SetUniform3f("directionToBox2", rows[order[2]]);
  program->SetUniform3f("sliceNormalWC", normal);
  program->SetUniform3f("eyeWC", eye);
  program->SetUniform3f("viewDirectionWC", dop);
  program->SetUniformi("parallelProjection", parallel);
}

void SetChordBoxUniforms(vtkShaderProgram* chords, const float boxOfOrigin[3], const float low[3],
  const float high[3], int planes, const float (*clipPlanes)[4])
{
  chords->SetUniform3f("boxOfOrigin", boxOfOrigin);
  chords->SetUniform3f("boxLow", low);
  chords->SetUniform3f("boxHigh", high);
  if (planes > 0)
  {
    chords->SetUniform4fv("clipPlanes", planes, clipPlanes);
  }
}

float NearPlaneOffset(const CameraTerms& cam, const double normal[3], const double centre[3])
{
  double nearPoint[3];
  for (int c = 0; c < 3; ++c)
  {
    nearPoint[c] = cam.Eye[c] + cam.Near * cam.Dop[c] - centre[c];
  }
  return static_cast<float>(vtkMath::Dot(normal, nearPoint));
}

int ShaderClipPlanes(vtkPlaneCollection* planes, const double centre[3], float out[8][4])
{
  int written = 0;
  const int count = planes ? planes->GetNumberOfItems() : 0;
  for (int i = 0; i < count && written < 8; ++i)
  {
    vtkPlane* plane = planes->GetItem(i);
    double normal[3], origin[3];
    plane->GetNormal(normal);
    plane->GetOrigin(origin);
    const double length = vtkMath::Norm(normal);
    if (!(length > 0.0))
    {
      continue;
    }
    for (int col = 0; col < 3; ++col)
    {
      out[written][col] = static_cast<float>(normal[col] / length);
    }
    out[written][3] = static_cast<float>(
      -((origin[0] - centre[0]) * normal[0] + (origin[1] - centre[1]) * normal[1] +
        (origin[2] - centre[2]) * normal[2]) /
      length);
    ++written;
  }
  return written;
}

int TextureFilter(vtkVolumeProperty* property)
{
  return property->GetInterpolationType() == VTK_NEAREST_INTERPOLATION ? GL_NEAREST : GL_LINEAR;
}

bool Upload3D(vtkOpenGLRenderWindow* win, vtkTextureObject* tex, int format, int components,
  const int dims[3], const void* texels)
{
  static const int types[3] = { VTK_UNSIGNED_CHAR, VTK_UNSIGNED_SHORT, VTK_FLOAT };
  tex->SetContext(win);
  tex->SetInternalFormat(kInternalFormats[format][components - 1]);
  tex->SetWrapS(vtkTextureObject::ClampToEdge);
  tex->SetWrapT(vtkTextureObject::ClampToEdge);
  tex->SetWrapR(vtkTextureObject::ClampToEdge);
  GLint alignment = 4, binding = 0;
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
  glGetIntegerv(GL_TEXTURE_BINDING_3D, &binding);
  const bool ok = tex->Create3DFromRaw(
    dims[0], dims[1], dims[2], components, types[format], const_cast<void*>(texels));
  // Put back through VTK's state cache, which Create3DFromRaw set to 1: behind its back the
  // cache would still say 1, and the next upload's own request for 1 would be skipped (bricks of
  // one-byte texels in rows of a width not a multiple of 4 then read skewed).
  win->GetState()->vtkglPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  glBindTexture(GL_TEXTURE_3D, static_cast<GLuint>(binding));
  return ok;
}

unsigned int UploadStackArray(const std::uint8_t* const texels[], int components, int texelBytes,
  int format, const int dims[3], int a, std::vector<std::uint8_t>& scratch, unsigned int& error)
{
  int u, v;
  vtkAxisAlignedSliceGeometry::GetInPlaneAxes(a, u, v);
  scratch.resize(static_cast<size_t>(dims[0]) * dims[1] * dims[2] * components * texelBytes);
  const vtkIdType stride[3] = { 1, dims[0], static_cast<vtkIdType>(dims[0]) * dims[1] };
  std::uint8_t* out = scratch.data();
  for (int p = 0; p < dims[a]; ++p)
  {
    for (int j = 0; j < dims[v]; ++j)
    {
      const vtkIdType row = p * stride[a] + j * stride[v];
      for (int i = 0; i < dims[u]; ++i)
      {
        const vtkIdType id = row + i * stride[u];
        for (int c = 0; c < components; ++c)
        {
          std::memcpy(out, texels[c] + id * texelBytes, static_cast<size_t>(texelBytes));
          out += texelBytes;
        }
      }
    }
  }
  while (glGetError() != GL_NO_ERROR)
  {
  }
  GLuint handle = 0;
  glGenTextures(1, &handle);
  glBindTexture(GL_TEXTURE_2D_ARRAY, handle);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, static_cast<GLint>(kInternalFormats[format][components - 1]),
    dims[u], dims[v], dims[a], 0, kPixelFormats[components - 1], kPixelTypes[format],
    scratch.data());
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_BASE_LEVEL, 0);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, 0);
  error = glGetError();
  if (error != GL_NO_ERROR)
  {
    glDeleteTextures(1, &handle);
    return 0;
  }
  return handle;
}

vtkShaderProgram* ReadyQuad(
  std::unique_ptr<vtkOpenGLQuadHelper>& quad, vtkOpenGLRenderWindow* win, const char* fs)
{
  if (!quad)
  {
    quad.reset(new vtkOpenGLQuadHelper(win, vtkTextureSliceResolveVS, fs, ""));
  }
  else
  {
    win->GetShaderCache()->ReadyShaderProgram(quad->Program);
  }
  vtkShaderProgram* program = quad->Program;
  return program && program->GetCompiled() ? program : nullptr;
}

void ReleaseQuad(std::unique_ptr<vtkOpenGLQuadHelper>& quad, vtkWindow* window)
{
  if (quad)
  {
    quad->ReleaseGraphicsResources(window);
    quad.reset();
  }
}

bool AllocateTarget(vtkOpenGLRenderWindow* win, vtkTextureObject* tex, int w, int h)
{
  if (tex->GetContext() != win || static_cast<int>(tex->GetWidth()) != w ||
    static_cast<int>(tex->GetHeight()) != h || !tex->GetHandle())
  {
    tex->SetContext(win);
    tex->SetInternalFormat(GL_RGBA32F);
    tex->SetFormat(GL_RGBA);
    tex->SetDataType(GL_FLOAT);
    tex->SetMinificationFilter(vtkTextureObject::Nearest);
    tex->SetMagnificationFilter(vtkTextureObject::Nearest);
    tex->SetWrapS(vtkTextureObject::ClampToEdge);
    tex->SetWrapT(vtkTextureObject::ClampToEdge);
    return tex->Allocate2D(w, h, 4, VTK_FLOAT);
  }
  return true;
}

bool EnsureTarget(
  vtkOpenGLRenderWindow* win, vtkTextureObject* tex, vtkOpenGLFramebufferObject* fbo, int w, int h)
{
  if (!AllocateTarget(win, tex, w, h))
  {
    return false;
  }
  fbo->SetContext(win);
  fbo->Bind(GL_FRAMEBUFFER);
  fbo->AddColorAttachment(0, tex);
  fbo->ActivateDrawBuffer(0);
  return fbo->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
}

bool AllocateDepthTarget(vtkOpenGLRenderWindow* win, vtkTextureObject* depth, int w, int h)
{
  if (depth->GetContext() != win || static_cast<int>(depth->GetWidth()) != w ||
    static_cast<int>(depth->GetHeight()) != h || !depth->GetHandle())
  {
    depth->ReleaseGraphicsResources(win);
    depth->SetContext(win);
    depth->SetWrapS(vtkTextureObject::ClampToEdge);
    depth->SetWrapT(vtkTextureObject::ClampToEdge);
    return depth->AllocateDepth(w, h, vtkTextureObject::Float32);
  }
  return true;
}
}
