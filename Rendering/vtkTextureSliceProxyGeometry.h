// Private to Lamina (not installed, not wrapped).
// A frame's proxy geometry, free of GL: the view-aligned slices (per region of visible blocks,
// back to front or front to back, culled by the frustum and cut by the grown clipping planes
// and cropping box), the axis-aligned stacks' quads (the major stack and near a switch the
// second) and their split into stack bricks. Writes the statistics of what it cut.
#ifndef vtkTextureSliceProxyGeometry_h
#define vtkTextureSliceProxyGeometry_h

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkNew.h"
#include "vtkPlaneCollection.h"
#include "vtkTextureSliceHelperErrors.h" // for MapperPart
#include "vtkViewAlignedSliceGeometry.h"

class vtkImageData;
class vtkObject;
class vtkRenderer;
class vtkTextureSliceRenderStatistics;
class vtkVolumeBrickLayout;

namespace lamina
{
struct SliceFrame;

class ProxyGeometry : public MapperPart
{
public:
  /// Errors are reported on `owner` (the mapper), the geometry's through `errors`.
  ProxyGeometry(vtkObject* owner, HelperErrors& errors);

  /// The view-aligned slice polygons of this render, on the world lattice: for every region of
  /// visible blocks of `layout` (back to front), in view and inside the cropping box, its slices
  /// cut from the region grown by one slice spacing (clipping planes and cropping grown alike:
  /// the shaders cut exactly). A fragment's slab counts only where its sample lies in the
  /// fragment's region (each vertex carries it), so the slabs still tile every ray exactly once,
  /// drawn by the region that holds the sample; a sample in a hidden block has zero opacity, so
  /// the image is the one the whole volume gives. Returns a SliceResults.
  int BuildSlices(vtkRenderer* ren, vtkVolumeBrickLayout* layout,
    vtkPlaneCollection* clippingPlanes, SliceFrame& f, vtkTextureSliceRenderStatistics* stats);

  /// The axis-aligned quads of this render at `slicesPerVoxel` (per smallest voxel spacing):
  /// the major axis's stack, and near a stack switch (`blendBand`) the second stack too (mixed
  /// in the resolve). Each quad reaches beyond the box by the margin a ray of this view needs to
  /// meet it within its slab, and the clipping planes are grown by a quad spacing: the shader
  /// clamps every slab to the pixel's chord. `fitQuads`: each quad fitted to its slab
  /// (vtkAxisAlignedSliceGeometry::SetFitQuadsToSlabs; not for stack bricks). Returns a
  /// SliceResults.
  int BuildStacks(vtkRenderer* ren, vtkImageData* input, const int texDims[3], bool cellData,
    int interpolation, double slicesPerVoxel, double stillSlicesPerVoxel, double blendBand,
    vtkPlaneCollection* clippingPlanes, bool fitQuads, SliceFrame& f,
    vtkTextureSliceRenderStatistics* stats);

  /// The axis-aligned mode above the stacks' limits or the budget: each pass's quads drawn brick
  /// by brick (bricks with a visible block, back to front), a brick taking the quads whose plane
  /// lies within a quad spacing (and the interpolation's reach) of its extent along the stack
  /// axis. A slab counts in the brick that holds its sample (each vertex carries the brick's
  /// box, in the stack's texture order), so the slabs tile every ray as with whole stacks.
  int SplitStacksIntoBricks(vtkRenderer* ren, vtkVolumeBrickLayout* layout, bool cellData,
    SliceFrame& f, vtkTextureSliceRenderStatistics* stats);

  /// The view-aligned slicer (the several-volume pass slices its world box with it).
  vtkViewAlignedSliceGeometry* GetViewAligned() { return this->ViewAligned; }

private:
  // The clipping planes moved out by `distance` along their normals, for the slice geometry
  // (the shaders cut exactly at the planes themselves).
  void GrowPlanes(vtkPlaneCollection* planes, int count, double distance);

  vtkNew<vtkViewAlignedSliceGeometry> ViewAligned;
  // The axis-aligned mode's quads: the major axis's stack, and the second stack near a switch.
  vtkNew<vtkAxisAlignedSliceGeometry> Stacks[2];
  vtkNew<vtkPlaneCollection> GrownPlanes;
};
}

#endif
