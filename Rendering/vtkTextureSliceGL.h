// Private to Lamina (not installed, not wrapped).
// The GL pieces every pass of vtkTextureSliceVolumeMapper shares: the camera's terms, the frame's
// GL state saved and restored, the pixel-ray and chord uniforms, full-screen quads, float
// render targets, the volume texture formats and VTK's dual depth peeling stage.
#ifndef vtkTextureSliceGL_h
#define vtkTextureSliceGL_h

#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkOpenGLState.h"

#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

class vtkCamera;
class vtkDualDepthPeelingPass;
class vtkOpenGLFramebufferObject;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkPlaneCollection;
class vtkProp;
class vtkRenderer;
class vtkShaderProgram;
class vtkTextureObject;
class vtkTextureSliceRenderStatistics;
class vtkVolumeProperty;
class vtkWindow;

namespace lamina
{
// The texture formats of the encoder's texel formats (8-bit, 16-bit, float), by component count.
extern const unsigned int kInternalFormats[3][4];
extern const unsigned int kPixelFormats[4];
extern const unsigned int kPixelTypes[3];

// VTK's dual depth peeling with volumes (vtkRenderer::UseDepthPeelingForVolumes and translucent
// geometry in the scene) calls the mapper once per stage and peel with a part of every ray to
// draw: the pass in the prop's property keys (vtkOpenGLRenderPass::RenderPasses()), or nullptr,
// and its stage: 1 initializing depth, 2 peeling, 3 alpha blending, 0 not peeling.
vtkDualDepthPeelingPass* FindPeelingPass(vtkProp* prop);
int PeelingStage(vtkDualDepthPeelingPass* pass);

// What every pass takes from the camera for a model origin at `centre` (world): VTK's key
// matrices, model -> clip (world shifted to the centre, GL layout, so (WCDC * T)^T = T^T *
// WCDC^T), the eye and the direction of projection (and their float forms relative to the
// centre), the clipping range.
struct CameraTerms
{
  vtkMatrix4x4 *WCVC = nullptr, *VCDC = nullptr, *WCDC = nullptr;
  vtkNew<vtkMatrix4x4> MCDC;
  double Eye[3], Dop[3], EyeModel[3];
  float EyeF[3], DopF[3];
  double Near, Far;

  CameraTerms(vtkRenderer* ren, vtkCamera* camera, const double centre[3]);
};

// The frame's parts timed one after another (vtkTextureSliceVolumeMapper::SetProfileFrameParts):
// Mark(part) finishes the GL work so far (glFinish) and charges the wall time since the last
// mark to `part` in the statistics. Not started (or started with no statistics), a mark does
// nothing and costs nothing.
class PartClock
{
public:
  void Start(vtkTextureSliceRenderStatistics* stats);
  void Mark(int part);
  bool On() const { return this->Stats != nullptr; }
  /// Around a slice draw: its fragment shader invocations added to the statistics'
  /// FragmentsShaded (GL_ARB_pipeline_statistics_query; nothing where GL lacks it).
  void BeginFragments();
  void EndFragments();

private:
  vtkTextureSliceRenderStatistics* Stats = nullptr;
  unsigned int FragmentQuery = 0; // the query of the draw being counted, 0 outside one
  std::chrono::steady_clock::time_point Last;
};

// The GL state a frame changes, restored when it goes out of scope (every return path).
struct FrameStateGuard
{
  vtkOpenGLState* State;
  vtkOpenGLState::ScopedglEnableDisable Blend, Depth, Cull, Scissor;
  vtkOpenGLState::ScopedglBlendFuncSeparate BlendFunc;
  vtkOpenGLState::ScopedglViewport Viewport;
  vtkOpenGLState::ScopedglDepthMask DepthMask;
  vtkOpenGLState::ScopedglClearColor ClearColor;
  vtkOpenGLState::ScopedglScissor ScissorBox;
  int BlendEquationRGB, BlendEquationAlpha, DepthFunc;
  double ClearDepth = 1.0;

  explicit FrameStateGuard(vtkOpenGLState* state);
  ~FrameStateGuard();
  FrameStateGuard(const FrameStateGuard&) = delete;
  FrameStateGuard& operator=(const FrameStateGuard&) = delete;
};

// The window rectangle (x, y, width, height, in pixels of a width x height target) that holds the
// projection of the index box `box` (mapped by indexToWorld, then by mcdc from model coordinates,
// the world relative to `centre`), a pixel wider on every side; the whole target where a corner
// lies behind the eye plane (the projection is unbounded there).
void FootprintRect(vtkMatrix4x4* indexToWorld, const double centre[3], const double box[6],
  vtkMatrix4x4* mcdc, int width, int height, int rect[4]);

// Draws `quad` with the scissor test bounded to `rect` (offset by the viewport's origin), the
// scissor state put back after.
void RenderInRect(vtkOpenGLState* state, vtkOpenGLQuadHelper* quad, const int rect[4],
  int originX = 0, int originY = 0);

// The slicing passes' GL state: the framebuffer bindings pushed (OutputPass::Finish() pops them),
// no scissor test, depth test, culling or depth writes (a FrameStateGuard puts them back).
void BeginSlicingState(vtkOpenGLState* state);

// The camera's own terms of vtkTextureSlicePixelRay.glsl: its rotation (view -> world is the
// transpose of WCVC's rotation; the GL-layout matrix holds that transpose) and the projection's
// rows (P = VCDC, stored transposed).
void SetPixelRayUniforms(vtkShaderProgram* program, vtkMatrix4x4* wcvc, vtkMatrix4x4* vcdc);

// The chord pass's camera terms: the pixel ray's, the depth terms (z_ndc of a view distance)
// and the clipping range.
void SetChordCameraUniforms(vtkShaderProgram* chords, vtkMatrix4x4* wcvc, vtkMatrix4x4* vcdc,
  double nearDistance, double farDistance);

// The slice frame's uniforms of the chord and slice shaders: box -> world directions (`rows` in
// the order `order`), the slice normal, the eye and the direction of projection (relative to
// the model origin), whether the projection is parallel.
void SetSliceFrameUniforms(vtkShaderProgram* program, const float rows[3][3], const int order[3],
  const float normal[3], const float eye[3], const float dop[3], int parallel);

// The chord shader's box: the model origin in box coordinates, the kept box in box coordinates,
// the clipping planes (`planes` of them).
void SetChordBoxUniforms(vtkShaderProgram* chords, const float boxOfOrigin[3], const float low[3],
  const float high[3], int planes, const float (*clipPlanes)[4]);

// The near plane's offset along a slice normal from the model origin `centre`.
float NearPlaneOffset(const CameraTerms& cam, const double normal[3], const double centre[3]);

/// The first 8 of `planes` (world coordinates; planes with a zero normal skipped) as the chord
/// program takes them: unit normal and offset from `centre` (the model origin), kept where
/// dot(xyz, x) + w >= 0. Returns how many were written; `planes` may be nullptr.
int ShaderClipPlanes(vtkPlaneCollection* planes, const double centre[3], float out[8][4]);

// A full-screen quad program (the resolve vertex shader, fragment shader `fs`): made on first use,
// else made current again; null when it does not compile.
vtkShaderProgram* ReadyQuad(
  std::unique_ptr<vtkOpenGLQuadHelper>& quad, vtkOpenGLRenderWindow* win, const char* fs);

// A full-screen quad's GL resources released (when there is one) and the quad dropped.
void ReleaseQuad(std::unique_ptr<vtkOpenGLQuadHelper>& quad, vtkWindow* window);

// The volume textures' filter for the property's interpolation (GL_NEAREST or GL_LINEAR).
int TextureFilter(vtkVolumeProperty* property);

// A 3D texture of `dims` texels in the encoder's `format` (a row of kInternalFormats) with
// `components`, clamped at its edges. vtkTextureObject sets the unpack alignment for its upload
// and binds the texture: the caller's alignment and the active unit's 3D binding are put back.
bool Upload3D(vtkOpenGLRenderWindow* win, vtkTextureObject* tex, int format, int components,
  const int dims[3], const void* texels);

// Stack `a` of a volume's texels (component c's in texels[c], x fastest, `texelBytes` each, `dims`
// texels) as a 2D texture array in the encoder's `format`: layer p the voxel plane p along axis a,
// texels along its in-plane axes (vtkAxisAlignedSliceGeometry::GetInPlaneAxes: lower index
// first), components interleaved; clamped at its edges, nearest filtering. `scratch` holds the
// interleaved texels for the upload. Returns the texture, or 0 with GL's error in `error`; the
// texture is left bound to the active unit's 2D array and the unpack alignment at 1 (the caller
// puts both back).
unsigned int UploadStackArray(const std::uint8_t* const texels[], int components, int texelBytes,
  int format, const int dims[3], int a, std::vector<std::uint8_t>& scratch, unsigned int& error);

// A float RGBA texture of the viewport's size (kept while the size holds).
bool AllocateTarget(vtkOpenGLRenderWindow* win, vtkTextureObject* tex, int w, int h);

// A float RGBA target of the viewport's size, cleared by the caller.
bool EnsureTarget(
  vtkOpenGLRenderWindow* win, vtkTextureObject* tex, vtkOpenGLFramebufferObject* fbo, int w, int h);

// A 32-bit float depth texture of the viewport's size, clamped at its edges (kept while the size
// holds).
bool AllocateDepthTarget(vtkOpenGLRenderWindow* win, vtkTextureObject* depth, int w, int h);
}

#endif
