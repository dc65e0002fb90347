// Private to Lamina (not installed, not wrapped).
// The first pass of a frame: the opaque scene's depth captured into a texture, then per pixel
// the chord of the pixel's ray through the volume (the kept box, the clipping planes, the scene
// depth, under dual depth peeling the pass's segment) as offsets along a pass's slice normal.
// Owns the scene-depth texture, the chord program and the one-volume chord target.
#ifndef vtkTextureSliceChordPass_h
#define vtkTextureSliceChordPass_h

#include "vtkNew.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceShaders.h"

#include <map>
#include <memory>

class vtkDualDepthPeelingPass;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkOpenGLState;
class vtkShaderProgram;
class vtkVolume;
class vtkVolumeMapper;
class vtkWindow;

namespace lamina
{
struct CameraTerms;

class ChordPass
{
public:
  /// `owner`: the mapper (warnings, the depth-peeling pass's shader parameters).
  explicit ChordPass(vtkVolumeMapper* owner);
  ~ChordPass();
  ChordPass(const ChordPass&) = delete;
  ChordPass& operator=(const ChordPass&) = delete;

  /// The opaque pass's depth into a texture. It always exists (the shaders' depth sampler must
  /// never share a unit with the volume sampler), and is filled by a copy, or by a blit where
  /// the framebuffer is multisampled. Returns whether it holds the scene's depth.
  bool CaptureSceneDepth(vtkOpenGLRenderWindow* win, int width, int height, int originX,
    int originY, bool allocateOnly = false);

  /// The one-volume chord target of the viewport's size (`withTarget`; else nothing to do).
  bool Prepare(vtkOpenGLRenderWindow* win, int width, int height, bool withTarget);
  vtkTextureObject* GetTarget() { return this->Target; }
  /// The one-volume chord target bound for drawing.
  void BindTarget();

  /// The chord pass's start, into the bound chord target: cleared, the program ready with the
  /// camera's terms, the scene depth (activated until End()) and, under dual depth peeling, the
  /// pass's stage, the call's segment and the pass's textures. nullptr when the program failed.
  /// The caller sets the box and slice uniforms, then calls End().
  /// `clipPlanes`: how many clipping planes the program cuts with (compiled in, 0 to 8).
  vtkShaderProgram* Begin(vtkOpenGLRenderWindow* win, const CameraTerms& cam, bool useDepth,
    vtkDualDepthPeelingPass* peeling, int stage, int segment, vtkVolume* vol, int width, int height,
    int clipPlanes);
  /// The chords drawn; the scene depth deactivated.
  void End();

  /// The window rectangle the chords are drawn in (x, y, width, height; FootprintRect()): the
  /// rest of the target is cleared to "no chord". The whole target until set.
  void SetFootprint(const int rect[4])
  {
    for (int i = 0; i < 4; ++i)
    {
      this->Footprint[i] = rect[i];
    }
  }

  void Release(vtkWindow* window);

private:
  vtkVolumeMapper* Owner;
  vtkNew<vtkTextureObject> SceneDepth;
  vtkNew<vtkOpenGLFramebufferObject> SceneDepthFBO;
  int SceneDepthFormat = -2; // what the depth texture was allocated as (see the capture)
  bool WarnedDepth = false;
  // The chord programs, one for each use of the scene depth and of dual depth peeling (compiled
  // in: llvmpipe runs the untaken side of a branch on a uniform too), and the one Begin() chose.
  ShaderSources ChordFS;
  std::map<int, std::unique_ptr<vtkOpenGLQuadHelper>> Quads;
  vtkOpenGLQuadHelper* Quad = nullptr;
  int Footprint[4] = { 0, 0, 1 << 30, 1 << 30 };
  vtkOpenGLState* State = nullptr;
  vtkNew<vtkTextureObject> Target;
  vtkNew<vtkOpenGLFramebufferObject> TargetFBO;
};
}

#endif
