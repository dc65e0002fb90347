// Private to Lamina (not installed, not wrapped).
// The last pass of a frame: the accumulation resolved to premultiplied RGBA and blended once into
// VTK's framebuffer, the float result (and an isosurface's depth result) kept for the caller,
// empty results for a frame with nothing to draw, and under VTK's dual depth peeling the resolved
// segments written into the pass's targets. Owns its targets and quads.
#ifndef vtkTextureSliceOutputPass_h
#define vtkTextureSliceOutputPass_h

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceShaders.h"

#include <map>
#include <memory>

class vtkDualDepthPeelingPass;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkRenderer;
class vtkShaderProgram;
class vtkVolume;
class vtkVolumeMapper;
class vtkWindow;

namespace lamina
{
// What a frame's resolve reads (see OutputPass::Resolve).
struct ResolveTerms
{
  int ShaderBlend = 0;
  vtkTextureObject* Table = nullptr;
  const float* ValueToTable = nullptr; // two values
  vtkTextureObject* Accumulation = nullptr;
  vtkTextureObject* Accumulation2 = nullptr;
  double SecondWeight = 0.0;
  int Width = 0, Height = 0;
  bool KeepFloat = false;
  // Several volumes in a blend mode other than composite (Volumes > 0): volume i's term in
  // channel i of Accumulation, its coverage or length in channel i of Lengths, its table
  // Tables[i] at ValueToTables[i] (Table and ValueToTable unused).
  int Volumes = 0;
  vtkTextureObject* Lengths = nullptr;
  vtkTextureObject* Tables[4] = {};
  float ValueToTables[4][2] = {};
};

class OutputPass
{
public:
  /// `owner`: the mapper, for the depth-peeling pass's shader parameters.
  explicit OutputPass(vtkVolumeMapper* owner);
  ~OutputPass();
  OutputPass(const OutputPass&) = delete;
  OutputPass& operator=(const OutputPass&) = delete;

  /// The float result and the depth result (empty until a frame keeps them).
  vtkImageData* GetFloatResult() { return this->FloatResult; }
  vtkImageData* GetDepthResult() { return this->DepthResult; }
  /// Both results emptied (at the start of every frame).
  void ClearResults();

  /// The window rectangle the volume covers (FootprintRect()): the resolve draws there only.
  void SetFootprint(const int rect[4])
  {
    for (int i = 0; i < 4; ++i)
    {
      this->Footprint[i] = rect[i];
    }
  }

  /// Under dual depth peeling: the call's resolved segments written into the pass's targets,
  /// with the pass's blending (maximum while initializing and peeling, OVER while alpha
  /// blending: the outputs are final values, see vtkTextureSlicePeelFS.glsl). Called with
  /// VTK's (the pass's) framebuffer bound.
  bool WritePeelSegments(vtkOpenGLRenderWindow* win, vtkDualDepthPeelingPass* peeling,
    vtkVolume* vol, int stage, int segments, int width, int height);

  /// Under dual depth peeling, the resolve of one segment of the rays (0 or 1).
  bool ResolveSegment(vtkOpenGLRenderWindow* win, const ResolveTerms& t, int segment);

  /// The frame's end, after its slicing passes (BeginSlicingState()): the accumulation resolved
  /// into VTK's framebuffer, or under depth peeling the call's segments written into the pass's
  /// targets; the framebuffer bindings the frame pushed popped on every path. Returns `ok` and
  /// whether that worked.
  bool Finish(vtkOpenGLRenderWindow* win, const ResolveTerms& t, vtkDualDepthPeelingPass* peeling,
    vtkVolume* vol, int stage, int segments, int originX, int originY, bool ok);

  /// A frame with nothing to draw: with `keepFloat`, a transparent float result of the
  /// viewport's size (and, for isosurfaces, a depth result of +inf), made on the CPU.
  void EmptyResults(vtkRenderer* ren, bool isosurface, bool keepFloat);

  void Release(vtkWindow* window);

private:
  /// The resolve pass: the accumulation (mixed with the second at SecondWeight > 0) to
  /// premultiplied RGBA through the table (MIP and MinIP look their value up there), written to
  /// the float result target (when KeepFloat) and read back, then blended once into VTK's
  /// framebuffer. Called with the mapper's own framebuffer bindings pushed over VTK's: it pops
  /// them to reach VTK's framebuffer and pushes again, so the caller's final pop stays balanced.
  /// With `segment` 0 or 1 (dual depth peeling) it resolves into that segment's target only.
  bool Resolve(
    vtkOpenGLRenderWindow* win, const ResolveTerms& t, int originX, int originY, int segment);

  void ActivateVolumes(vtkShaderProgram* resolve, const ResolveTerms& t, bool on);

  int Footprint[4] = { 0, 0, 1 << 30, 1 << 30 }; // the resolve's rectangle
  vtkVolumeMapper* Owner;
  vtkNew<vtkImageData> FloatResult;
  vtkNew<vtkImageData> DepthResult;
  vtkNew<vtkTextureObject> ResultTexture;
  vtkNew<vtkOpenGLFramebufferObject> ResultFBO;
  // Dual depth peeling: the segments of a call, resolved, and the pass that writes them out.
  vtkNew<vtkTextureObject> SegmentTextures[2];
  vtkNew<vtkOpenGLFramebufferObject> SegmentFBOs[2];
  // The resolve programs, one per blend mode and stack count (compiled in: llvmpipe runs the
  // untaken side of a branch on a uniform too).
  ShaderSources ResolveFS;
  std::map<int, std::unique_ptr<vtkOpenGLQuadHelper>> ResolveQuads;
  std::unique_ptr<vtkOpenGLQuadHelper> PeelQuad;
};
}

#endif
