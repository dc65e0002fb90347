// Private to Lamina (not installed, not wrapped).
// Several volumes in one scene (a vtkMultiVolume: input port i drawn with the vtkVolume of port
// i, its property and its matrix). One set of view-aligned slices through the world box around
// them all, on the world lattice at the finest volume's spacing; every slab holds each volume
// that reaches into it, clamped to that volume's own chord, and the media add up in it
// (vtkTextureSliceMultiFS.glsl), so overlapping volumes interleave exactly in depth. One-component
// point data, each volume in one 3D texture; in the axis-aligned mode the slices are normal to
// the world axis nearest the view instead and each volume is sampled from one stack of 2D
// textures (a 2D texture array, the planes of its own index axis nearest that axis), bilinear in
// a plane and linear (or nearest) between planes. A volume beyond GL's texture size, or volumes
// beyond MaxMemoryInBytes together, are drawn in bricks (vtkVolumeBrickLayout, resident in an LRU
// brick cache, as one volume's): each slice is cut into pieces, one per brick of each bricked
// volume, drawn with those bricks bound.
// Owns each port's encoder, adaptor, 3D texture or stack, table and chord target (none shared
// with the one-volume path); draws with the one-volume path's chord program, region of interest,
// accumulation target, vertex array and resolve.
#ifndef vtkTextureSliceMultiVolumePass_h
#define vtkTextureSliceMultiVolumePass_h

#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceShaders.h"
#include "vtkType.h"

#include <memory>
#include <vector>

class vtkDataArray;
class vtkDualDepthPeelingPass;
class vtkImageData;
class vtkMultiVolume;
class vtkOpenGLRenderWindow;
class vtkRenderer;
class vtkScalarTextureEncoder;
class vtkSliceCountEstimator;
class vtkShaderProgram;
class vtkTextureSliceRenderStatistics;
class vtkTextureSliceVolumeMapper;
class vtkTransferFunctionAdaptor;
class vtkVolume;
class vtkWindow;

namespace lamina
{
struct CameraTerms;
class ChordPass;
class CompositePass;
class HelperErrors;
class OutputPass;
class ProxyGeometry;
class RegionPass;
class VolumeInput;

class MultiVolumePass
{
public:
  static constexpr int MaxVolumes = 4;

  MultiVolumePass(vtkTextureSliceVolumeMapper* owner, HelperErrors& errors,
    CompositePass& composite, ChordPass& chords, RegionPass& region, OutputPass& output,
    ProxyGeometry& proxy);
  ~MultiVolumePass();
  MultiVolumePass(const MultiVolumePass&) = delete;
  MultiVolumePass& operator=(const MultiVolumePass&) = delete;

  /// Draws `multi`'s volumes (the mapper's input ports) into `ren`, counting into `stats`.
  void Render(vtkRenderer* ren, vtkMultiVolume* multi, vtkTextureSliceRenderStatistics* stats);

  /// `current`: the context is current (the stacks, raw GL textures, can be deleted).
  void Release(vtkWindow* window, bool current);

private:
  // Per input port: its encoder, adaptor, 3D texture, table and chord target.
  struct Slot
  {
    Slot();
    ~Slot();
    vtkNew<vtkScalarTextureEncoder> Encoder;
    vtkNew<vtkTransferFunctionAdaptor> Adaptor;
    vtkNew<vtkTextureObject> Texture;
    vtkNew<vtkTextureObject> Table;
    vtkNew<vtkTextureObject> Chord;
    vtkNew<vtkSliceCountEstimator> SliceCount;     // the automatic slice count's, for this volume
    vtkNew<vtkTransferFunctionAdaptor> PreAdaptor; // pre-integration: the table of the spacing
    vtkNew<vtkTextureObject> PreTable;
    int PreBuild = -1;             // the adaptor build PreTable holds
    vtkDataArray* Array = nullptr; // what Texture was made from
    vtkMTimeType ArrayMTime = 0;
    int TableBuild = -1;    // the adaptor build Table holds
    unsigned int Stack = 0; // axis-aligned: the 2D texture array of one stack (0: none)
    int StackAxis = -1;     // its index axis
    // A volume in bricks: its own encoder, layout and brick cache (Bricked: this frame's).
    std::unique_ptr<VolumeInput> Bricks;
    bool Bricked = false;
  };
  // A volume of the frame.
  struct Item
  {
    int Port;
    vtkImageData* Image;
    vtkVolume* Volume;
    vtkDataArray* Scalars;
    int Dims[3];
    vtkNew<vtkMatrix4x4> IndexToWorld;
    double Inverse[3][3];
    int StackAxis = -1; // axis-aligned: the index axis whose planes the frame samples
    double Origin[3] = { 0.0, 0.0, 0.0 }; // the model origin in index coordinates (from the
                                          // extent's first point)
  };
  // A piece of a slice (bricks): its vertices and each volume's brick (-1: not bricked).
  struct Piece
  {
    int First = 0, Count = 0;
    int Brick[MaxVolumes] = { -1, -1, -1, -1 };
  };
  using Items = std::vector<std::unique_ptr<Item>>;
  // What the frame's passes share.
  struct Frame
  {
    vtkOpenGLRenderWindow* Window = nullptr;
    vtkMultiVolume* Multi = nullptr;
    vtkTextureSliceRenderStatistics* Stats = nullptr;
    Items Volumes;
    double Spacing = 1.0;
    int Axis = -1; // axis-aligned: the world axis the slices are normal to (-1: view-aligned)
    double Centre[3];
    double Normal[3];
    float NormalF[3];
    std::vector<float> Positions;
    std::vector<Piece> Pieces; // bricks: every slice's pieces, back to front (else empty)
    bool Bricked = false;
    int Ghost = 1; // bricks: ghost texels
    float LatticePhase = 0.0f;
    const CameraTerms* Camera = nullptr;
    int Parallel = 0;
    int Width = 0, Height = 0;
    bool UseDepth = false;
    vtkDualDepthPeelingPass* Peeling = nullptr;
    int PeelStage = 0, Segments = 1;
    bool Region = false;
    int RegionLayers = 0;
    float TextureRows[4 * MaxVolumes * 3] = {};
    int ShaderBlend = 0;       // the mapper's blend mode (composite, mip, minip, average, additive)
    bool PreIntegrate = false; // composite slabs pre-integrated
    float Planes[8][4] = {};   // the clipping planes (model coordinates), ShaderPlanes of them
    int ShaderPlanes = 0;
    // Cropping cuts volume 0 (port 0's): its kept box (box coordinates; the chord's) and, for
    // region flags other than the sub-volume (CropFlags >= 0), the planes (box coordinates).
    bool Cropped = false;
    float KeptLow[3] = { 0, 0, 0 }, KeptHigh[3] = { 1, 1, 1 };
    int CropFlags = -1;
    float CropLow[3] = {}, CropHigh[3] = {};
    float BoxRows0[3][3] = {}; // volume 0's map from model directions to its box (the chords')
    float BoxOfOrigin0[3] = {};
  };

  static void ValueToTable(const Slot& slot, float map[2]);
  static vtkScalarTextureEncoder* Values(const Slot& slot);
  void CutIntoBricks(Frame& f);
  bool DrawPieces(Frame& f, vtkShaderProgram* program, const int stackUnits[MaxVolumes]);
  static void TextureRowsOf(
    const Item& item, const int first[3], const int last[3], float rows[12]);
  static double FinestEdge(const Item& item);
  bool CheckSettings(vtkMultiVolume* multi);
  bool CollectInputs(vtkMultiVolume* multi, Items& items);
  bool Upload(vtkOpenGLRenderWindow* win, const Items& items,
    vtkTextureSliceRenderStatistics* stats, double& minEdge);
  bool UploadVolume(vtkOpenGLRenderWindow* win, const Item& item, int axis, vtkIdType& uploaded);
  bool UploadTextures(Frame& f);
  static void ReleaseStack(Slot& slot);
  bool BindStacks(Frame& f, vtkShaderProgram* program, int units[MaxVolumes]);
  void UnbindStacks(Frame& f, const int units[MaxVolumes]);
  bool ChooseSpacing(vtkRenderer* ren, Frame& f, double& spacing);
  int Slice(vtkRenderer* ren, double minEdge, Frame& f);
  bool UploadPreIntegrated(Frame& f);
  void CroppingTerms(Frame& f);
  void SetCroppingUniforms(Frame& f, vtkShaderProgram* program);
  bool DrawChords(Frame& f, int segment);
  bool DrawSlices(Frame& f);
  void BeginBlending(Frame& f);
  void EndBlending(Frame& f);
  void SetSliceUniforms(Frame& f, vtkShaderProgram* program);
  void SetPreIntegrationUniforms(Frame& f, vtkShaderProgram* program);

  vtkTextureSliceVolumeMapper* Owner;
  HelperErrors& Errors;
  CompositePass& Composite;
  ChordPass& Chords;
  RegionPass& RegionOfInterest;
  OutputPass& Output;
  ProxyGeometry& Proxy;
  Slot Slots[MaxVolumes];
  vtkNew<vtkOpenGLFramebufferObject> ChordFBO;
  ShaderSources MultiFS;
  bool WarnedClass = false;
  bool WarnedPlanes = false;
  bool WarnedMask = false;
};
}

#endif
