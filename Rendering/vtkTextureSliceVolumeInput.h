// Private to Lamina (not installed, not wrapped).
// One volume's scalars for the GPU: the encoders' texels (made only when the data changed), the
// layout in bricks and blocks with the blocks' scalar ranges and their classification for
// empty-space skipping, and the textures: the view-aligned mode's 3D bricks and the axis-aligned
// mode's stack bricks through the brick cache, or the axis-aligned mode's whole stacks (2D
// texture arrays, each uploaded when a view first needs it). Owns those textures.
#ifndef vtkTextureSliceVolumeInput_h
#define vtkTextureSliceVolumeInput_h

#include "vtkNew.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkTextureSliceBrickCache.h"
#include "vtkTextureSliceHelperErrors.h" // for MapperPart
#include "vtkType.h"
#include "vtkVolumeBrickLayout.h"

#include <cstdint>
#include <vector>

class vtkDataArray;
class vtkObject;
class vtkOpenGLRenderWindow;
class vtkTextureSliceRenderStatistics;
class vtkTransferFunctionAdaptor;
class vtkWindow;

namespace lamina
{
class VolumeInput : public MapperPart
{
public:
  /// Errors are reported on `owner` (the mapper), the encoders' through `errors`.
  VolumeInput(vtkObject* owner, HelperErrors& errors);

  /// Component i's encoder (i < 4).
  vtkScalarTextureEncoder* GetEncoder(int i) { return this->Encoders[i]; }
  vtkVolumeBrickLayout* GetLayout() { return this->Layout; }
  vtkTextureSliceBrickCache* GetBrickCache() { return this->BrickCache; }

  /// The mode whose texture limits the layout follows (the stacks' 2D arrays or 3D textures):
  /// a change releases the bricks and lays the volume out again.
  void SetStacks(vtkOpenGLRenderWindow* win, bool stacks);

  /// The volume in main memory: the encoders' texels (made only when the data changed), its
  /// layout in bricks and blocks (one brick when the volume fits GL's texture size and
  /// `budget`; otherwise bricks of at most an eighth of the budget, so that several stay
  /// resident) and the blocks' scalar ranges. Bricks are uploaded later, when a frame draws
  /// them.
  bool PrepareBricks(vtkOpenGLRenderWindow* win, vtkDataArray* scalars, bool cellData,
    const int texDims[3], bool stacks, vtkIdType budget);

  /// Which blocks the frame must draw, from their scalar ranges and what the blend mode (a
  /// ShaderBlend) makes of them through `adaptor`'s table: composite, a block whose range meets
  /// a nonzero opacity in the table (entries around the range's ends included: the table is
  /// interpolated); maximum intensity, a block whose maximum reaches the lowest scalar of
  /// nonzero opacity (a ray's maximum below it is transparent either way); minimum intensity
  /// alike from above; isosurfaces, a block whose range holds an iso value. Additive and
  /// average intensity (every pixel the volume covers is opaque in them, drawn or not),
  /// pre-integration (a slab integrates past its block's range) and multi-component data are
  /// not classified: every block is drawn. Re-classified only when the table, the blend mode or
  /// the iso values change.
  void ClassifyBlocks(int shaderBlend, const double* isoValues, int numberOfIsoValues,
    int components, bool preIntegration, bool emptySpaceSkipping,
    vtkTransferFunctionAdaptor* adaptor);

  /// The stacks a view needs (bit a: stack a), each uploaded once: stack a is a 2D texture
  /// array, one layer per voxel plane along axis a, texels along its in-plane axes (lower index
  /// first). All stacks resident count against `budget`; a stack this view does not need is
  /// evicted to make room. Writes the statistics StacksUploaded and VolumeBytesUploaded.
  bool EnsureStacks(vtkDataArray* scalars, bool cellData, const int texDims[3], int required,
    vtkIdType budget, vtkTextureSliceRenderStatistics* stats);
  /// Stack a's texture (0 when not resident).
  unsigned int GetStack(int a) const { return this->Stacks[a].Handle; }
  vtkIdType ResidentStackBytes() const;
  /// The stacks' textures released (the context must be current).
  void ReleaseStacks();

  /// Everything on the GPU released (`current`: the context is current, the stacks can go).
  void Release(vtkWindow* window, bool current);

private:
  /// Stack a (in EnsureStacks(): missing, the encoders holding its texels) uploaded after
  /// evicting the stacks this view does not need; false (with an error) when GL cannot hold it.
  bool UploadStack(int a, const int texDims[3], int components, int texelBytes, int format,
    vtkIdType stackBytes, int required, vtkIdType budget, int maxSize, int maxLayers,
    vtkTextureSliceRenderStatistics* stats);

  // One encoder per component (at most 4).
  vtkNew<vtkScalarTextureEncoder> Encoders[4];
  // Bricks (one when the volume fits) cut from the encoders' texels, resident in a
  // least-recently-used cache bounded by the budget, and blocks with their scalar ranges.
  vtkNew<vtkTextureSliceBrickCache> BrickCache;
  vtkNew<vtkVolumeBrickLayout> Layout;
  unsigned long LayoutGeneration = 0;
  long long LayoutBudget = -1;
  int LayoutTextureLimit = 0;
  bool LayoutForStacks = false;      // the layout's limits are the stacks' (axis-aligned mode)
  std::vector<double> ClassifiedFor; // what the blocks were last classified for
  // What the encoders' texels and the bricks were made from, so that an unchanged input
  // encodes and uploads nothing.
  vtkDataArray* UploadedArray = nullptr;
  vtkMTimeType UploadedArrayMTime = 0;
  int TextureDims[3] = { 0, 0, 0 };
  bool CellData = false;
  int UploadedComponents = 0;
  // The axis-aligned mode's whole stacks.
  struct Stack
  {
    unsigned int Handle = 0;
    vtkIdType Bytes = 0;
  };
  Stack Stacks[3];
  vtkDataArray* StackArray = nullptr; // what the stacks (and the encoders' texels) were made from
  vtkMTimeType StackArrayMTime = 0;
  bool StackCellData = false;
  int StackDims[3] = { 0, 0, 0 };
  int StackComponents = 0;
  bool StackTexelsReady = false;         // the encoders hold this data's texels
  std::vector<std::uint8_t> Interleaved; // the components' texels, interleaved for the upload
};
}

#endif
