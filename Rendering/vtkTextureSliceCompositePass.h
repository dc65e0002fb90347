// Private to Lamina (not installed, not wrapped).
// The one-volume frame's drawing passes: for every pass (stack) of every segment of the rays,
// the chord pass's uniforms, the region of interest's crossings, then the slices back to front
// (or front to back, with early termination) into a float accumulation target, brick by brick or
// stack by stack, with the shader variant of the frame's plan. Owns the accumulation targets
// (the several-volume pass draws into the first too), the isosurfaces' depth target, the slice
// vertex buffers and vertex array, and the slice shaders' variants.
#ifndef vtkTextureSliceCompositePass_h
#define vtkTextureSliceCompositePass_h

#include "vtkNew.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceOutputPass.h"
#include "vtkTextureSliceShaders.h"
#include "vtkType.h"

#include <array>

class vtkCamera;
class vtkDualDepthPeelingPass;
class vtkOpenGLRenderWindow;
class vtkPlaneCollection;
class vtkRenderer;
class vtkScalarTextureEncoder;
class vtkShaderProgram;
class vtkTextureSliceRenderStatistics;
class vtkTextureSliceVolumeMapper;
class vtkVolume;
class vtkVolumeProperty;
class vtkWindow;

namespace lamina
{
struct CameraTerms;
struct FramePlan;
class ChordPass;
class PartClock;
class MaskTextures;
class RegionPass;
class TerminationPass;
class TransferTables;
class VolumeInput;

// The values every pass of a frame shares: volume box -> world directions (rows), the kept box,
// volume box -> texture coordinates (point samples at texel centres), slicing box -> volume box
// (view-aligned), the clipping planes for the per-pixel chord, and texel value -> data value ->
// transfer-function table coordinate for every component looked up, with its unit distance and
// weight.
struct SliceTerms
{
  float BoxScale[3] = { 1, 1, 1 }, BoxShift[3] = { 0, 0, 0 }, Low[3], High[3], Rows[3][3],
        TexScale[3], TexShift[3];
  float CropLow[3] = { 0, 0, 0 }, CropHigh[3] = { 1, 1, 1 }; // cropping planes, box coordinates
  float Planes[8][4];
  int ShaderPlanes = 0;
  float ValueToTables[4][2] = { { 0, 0 }, { 0, 0 }, { 0, 0 }, { 0, 0 } };
  float UnitDistances[4] = { 1, 1, 1, 1 }, Weights[4] = { 0, 0, 0, 0 };
  double VScale = 1.0, VShift = 0.0; // component 0's texel -> data value
};

// What a frame's passes read and count: the mapper and the scene, the plan and the geometry,
// the frame's terms, the other passes.
struct CompositeFrame
{
  vtkTextureSliceVolumeMapper* Mapper = nullptr;
  vtkOpenGLRenderWindow* Window = nullptr;
  vtkRenderer* Renderer = nullptr;
  vtkVolume* Volume = nullptr;
  vtkVolumeProperty* Property = nullptr;
  vtkCamera* Camera = nullptr;
  const FramePlan* Plan = nullptr;
  SliceFrame* Frame = nullptr;
  const CameraTerms* Terms = nullptr;
  SliceTerms Slice;
  int Width = 0, Height = 0;
  bool StackBricks = false; // axis-aligned stacks in bricks
  bool KeepDepth = false;   // isosurfaces kept as float results keep their depth too
  bool FrontToBack = false; // view-aligned composite front to back (UNDER)
  bool Terminate = false;   // ... with termination tests (more than one draw to stop)
  bool UseDepth = false;    // the chords stop at the scene's depth
  bool EyeInRegion = false;
  vtkDualDepthPeelingPass* Peeling = nullptr;
  int PeelStage = 0, Segments = 1;
  int FirstTable = 0;
  bool Extinction = false; // composite slabs' opacity from the extinction table (no logarithm)
  double UnitDistance = 1.0;
  VolumeInput* Input = nullptr;
  TransferTables* Tables = nullptr;
  ChordPass* Chords = nullptr;
  RegionPass* Region = nullptr;
  MaskTextures* Mask = nullptr; // a mask input's (else null)
  TerminationPass* Termination = nullptr;
  OutputPass* Output = nullptr;
  vtkTextureSliceRenderStatistics* Stats = nullptr;
  PartClock* Clock = nullptr; // the frame's parts (SetProfileFrameParts; a no-op when off)
  ResolveTerms Resolve;       // the frame's resolve (under depth peeling, each segment's)
  // Counted by the passes.
  int SlicesDrawn = 0, PolygonsDrawn = 0, StacksDrawn = 0;
  vtkIdType VerticesDrawn = 0;
};

/// The volume's encoders, one a component.
std::array<vtkScalarTextureEncoder*, 4> ComponentEncoders(CompositeFrame& c);

/// The frame's slice terms (`owner` warns once, through `warnedPlanes`, of planes beyond 8).
void ComputeSliceTerms(vtkTextureSliceVolumeMapper* owner, vtkPlaneCollection* clippingPlanes,
  bool& warnedPlanes, CompositeFrame& c);

class CompositePass
{
public:
  CompositePass();
  ~CompositePass();
  CompositePass(const CompositePass&) = delete;
  CompositePass& operator=(const CompositePass&) = delete;

  /// The accumulation targets of the viewport's size (the second for two stacks) and the
  /// isosurfaces' depth target (`keepDepth`).
  bool PrepareTargets(
    vtkOpenGLRenderWindow* win, int width, int height, bool twoStacks, bool keepDepth);

  /// Run `run` of the frame: pass (stack) run % passes of segment run / passes; under depth
  /// peeling the segment's last pass resolves it. Returns false when a target, a shader or a
  /// texture failed.
  bool Draw(CompositeFrame& c, int run);

  vtkTextureObject* GetAccumulation(int i)
  {
    return i == 0 ? this->AccumulationTexture : this->AccumulationTexture2;
  }
  vtkOpenGLFramebufferObject* GetAccumulationFBO() { return this->AccumulationFBO; }

  /// The slice vertex array and position buffer, with the program they were last bound for (the
  /// several-volume pass draws with them too).
  vtkOpenGLVertexArrayObject* GetVAO() { return this->VAO; }
  vtkOpenGLBufferObject* GetPositionVBO() { return this->PositionVBO; }
  void ProgramInUse(vtkShaderProgram* program);

  ShaderSources& GetSliceVS() { return this->SliceVS; }

  void Release(vtkWindow* window);

private:
  // One pass's (stack's) state while it is drawn.
  struct PassState
  {
    int Segment = 0;
    int P = 0; // the pass
    const SliceFrame::Pass* Pass = nullptr;
    float NormalF[3];
    int RegionLayers = 0;
    vtkOpenGLFramebufferObject* Target = nullptr;
    bool DepthTarget = false;
    vtkShaderProgram* Program = nullptr;
    int StackUnit = -1;
    int PreviousStack = 0; // the stack unit's 2D array binding before the pass
    vtkIdType NumVertices = 0;
  };
  bool DrawChords(CompositeFrame& c, PassState& s);
  bool PeelRegion(CompositeFrame& c, PassState& s);
  void BeginTarget(CompositeFrame& c, PassState& s);
  bool ReadyProgram(CompositeFrame& c, PassState& s);
  void SetGeometryUniforms(CompositeFrame& c, PassState& s);
  void SetValueUniforms(CompositeFrame& c, PassState& s);
  bool BindTextures(CompositeFrame& c, PassState& s);
  void BindAttributes(CompositeFrame& c, PassState& s);
  bool DrawStackBricks(CompositeFrame& c, PassState& s);
  bool DrawBricks(CompositeFrame& c, PassState& s);
  bool DrawBrick(CompositeFrame& c, PassState& s, int brick, vtkIdType first, vtkIdType count,
    long long& uploaded, int& evicted, int& uploads);
  void RunTermination(CompositeFrame& c, PassState& s, bool count);
  void ReadDepth(CompositeFrame& c, PassState& s);
  void UnbindTextures(CompositeFrame& c, PassState& s);

  vtkNew<vtkTextureObject> IsoDepthTexture; // the accumulation's second target (isosurfaces)
  vtkNew<vtkTextureObject> AccumulationTexture;
  vtkNew<vtkOpenGLFramebufferObject> AccumulationFBO;
  vtkNew<vtkTextureObject> AccumulationTexture2; // the second stack's, near a stack switch
  vtkNew<vtkOpenGLFramebufferObject> AccumulationFBO2;
  vtkNew<vtkOpenGLBufferObject> PositionVBO;
  vtkNew<vtkOpenGLBufferObject> BoxCoordVBO;
  vtkNew<vtkOpenGLBufferObject> PlanesVBO;
  vtkNew<vtkOpenGLBufferObject> RegionLowVBO;  // view-aligned: each vertex's region, low and
  vtkNew<vtkOpenGLBufferObject> RegionHighVBO; // high corners in box coordinates
  vtkNew<vtkOpenGLBufferObject> SlabsVBO;      // thick polygons: (lowest offset, count)
  vtkNew<vtkOpenGLVertexArrayObject> VAO;
  vtkShaderProgram* LastSliceProgram = nullptr;
  // The slice shaders' variants (see ShaderVariant), made on first use.
  ShaderSources SliceFS, SliceVS;
};
}

#endif
