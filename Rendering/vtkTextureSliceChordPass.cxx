#include "vtkTextureSliceChordPass.h"

#include "vtkDualDepthPeelingPass.h"
#include "vtkObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceShaders.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtk_glew.h"

#include <string>

#include "vtkTextureSliceChordFS.h"
#include "vtkTextureSliceResolveVS.h"

namespace lamina
{
ChordPass::ChordPass(vtkVolumeMapper* owner)
  : Owner(owner)
  , ChordFS(vtkTextureSliceChordFS)
{
}

ChordPass::~ChordPass() = default;

bool ChordPass::CaptureSceneDepth(
  vtkOpenGLRenderWindow* win, int width, int height, int originX, int originY, bool allocateOnly)
{
  vtkOpenGLState* state = win->GetState();
  bool useDepth = false;
  vtkTextureObject* depth = this->SceneDepth;
  GLint drawFBO = 0, samples = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &drawFBO);
  glGetIntegerv(GL_SAMPLES, &samples);
  // A blit (the multisampled case) needs the source's depth format exactly: read it off the
  // framebuffer's depth attachment. A copy converts, so float depth serves otherwise.
  int format = vtkTextureObject::Float32; // a depth format, or -1: 24-bit depth + 8 stencil
  if (samples > 1)
  {
    GLint depthBits = 0, stencilBits = 0, componentType = GL_FLOAT;
    glGetFramebufferAttachmentParameteriv(
      GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &depthBits);
    glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
      GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE, &stencilBits);
    glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
      GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &componentType);
    format = stencilBits > 0      ? -1
      : componentType == GL_FLOAT ? vtkTextureObject::Float32
      : depthBits <= 16           ? vtkTextureObject::Fixed16
      : depthBits <= 24           ? vtkTextureObject::Fixed24
                                  : vtkTextureObject::Fixed32;
  }
  if (depth->GetContext() != win || static_cast<int>(depth->GetWidth()) != width ||
    static_cast<int>(depth->GetHeight()) != height || !depth->GetHandle() ||
    format != this->SceneDepthFormat)
  {
    depth->ReleaseGraphicsResources(win);
    depth->SetContext(win);
    if (format < 0)
    {
      depth->AllocateDepthStencil(width, height);
    }
    else
    {
      depth->AllocateDepth(width, height, format);
    }
    depth->SetMinificationFilter(vtkTextureObject::Nearest);
    depth->SetMagnificationFilter(vtkTextureObject::Nearest);
    this->SceneDepthFormat = format;
  }
  if (allocateOnly)
  {
    return false; // the texture exists for the samplers; it holds no depth
  }
  while (glGetError() != GL_NO_ERROR)
  {
  }
  state->PushFramebufferBindings();
  if (samples <= 1)
  {
    state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, drawFBO);
    depth->CopyFromFrameBuffer(originX, originY, 0, 0, width, height);
  }
  else
  {
    this->SceneDepthFBO->SetContext(win);
    this->SceneDepthFBO->Bind(GL_DRAW_FRAMEBUFFER);
    this->SceneDepthFBO->AddDepthAttachment(depth); // a depth-stencil texture's depth, too
    state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, drawFBO);
    glBlitFramebuffer(originX, originY, originX + width, originY + height, 0, 0, width, height,
      GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  }
  useDepth = glGetError() == GL_NO_ERROR;
  state->PopFramebufferBindings();
  if (!useDepth && !this->WarnedDepth)
  {
    this->WarnedDepth = true;
    vtkWarningWithObjectMacro(this->Owner,
      "The framebuffer's depth could not be read: opaque geometry will not hide "
      "the volume");
  }
  return useDepth;
}

bool ChordPass::Prepare(vtkOpenGLRenderWindow* win, int width, int height, bool withTarget)
{
  if (withTarget && !EnsureTarget(win, this->Target, this->TargetFBO, width, height))
  {
    return false;
  }
  return true;
}

void ChordPass::BindTarget()
{
  this->TargetFBO->Bind(GL_FRAMEBUFFER);
  this->TargetFBO->ActivateDrawBuffer(0);
}

vtkShaderProgram* ChordPass::Begin(vtkOpenGLRenderWindow* win, const CameraTerms& cam,
  bool useDepth, vtkDualDepthPeelingPass* peeling, int stage, int segment, vtkVolume* vol,
  int width, int height, int clipPlanes)
{
  vtkOpenGLState* state = win->GetState();
  this->State = state;
  state->vtkglViewport(0, 0, width, height);
  state->vtkglDisable(GL_BLEND);
  state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  const int variant = (useDepth ? VARIANT_SCENE_DEPTH : 0) | (stage != 0 ? VARIANT_PEELING : 0);
  // The clipping planes' count compiled in: llvmpipe runs a loop up to a uniform bound through
  // the array's whole length (with no plane, that was half the pass's time).
  std::unique_ptr<vtkOpenGLQuadHelper>& quad = this->Quads[variant | (clipPlanes << 16)];
  vtkShaderProgram* chords = ReadyQuad(quad, win,
    this->ChordFS.Get(variant, "#define LAMINA_CLIP_PLANES " + std::to_string(clipPlanes) + "\n")
      .c_str());
  if (!chords)
  {
    return nullptr;
  }
  this->Quad = quad.get();
  this->SceneDepth->Activate();
  if (useDepth)
  {
    chords->SetUniformi("sceneDepth", this->SceneDepth->GetTextureUnit());
  }
  if (stage != 0)
  {
    chords->SetUniformi("ddpStage", stage);
    chords->SetUniformi("ddpSegment", segment);
  }
  if (peeling)
  {
    peeling->SetShaderParameters(chords, this->Owner, vol);
  }
  SetChordCameraUniforms(chords, cam.WCVC, cam.VCDC, cam.Near, cam.Far);
  return chords;
}

void ChordPass::End()
{
  RenderInRect(this->State, this->Quad, this->Footprint);
  this->SceneDepth->Deactivate();
}

void ChordPass::Release(vtkWindow* window)
{
  this->SceneDepth->ReleaseGraphicsResources(window);
  this->SceneDepthFBO->ReleaseGraphicsResources(window);
  for (auto& quad : this->Quads)
  {
    ReleaseQuad(quad.second, window);
  }
  this->Quads.clear();
  this->Quad = nullptr;
  this->Target->ReleaseGraphicsResources(window);
  this->TargetFBO->ReleaseGraphicsResources(window);
}
}
