// Private to Lamina (not installed, not wrapped).
// GL-free terms of a frame of vtkTextureSliceVolumeMapper: what the slice builders return, how
// the components are classified, and the maps between the camera, the index box and the boxes
// the shaders test a sample against.
#ifndef vtkTextureSliceFrame_h
#define vtkTextureSliceFrame_h

#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkType.h"
#include "vtkVolumeBrickLayout.h"

#include <vector>

class vtkCamera;
class vtkImageData;
class vtkVolume;

namespace lamina
{
// BuildSlices() results.
enum SliceResults
{
  SLICES_FAILED = 0, ///< bad input or geometry: an error was reported
  SLICES_NONE = 1,   ///< nothing to draw: the picture is correct and empty
  SLICES_READY = 2,  ///< slices to draw
};

// How the components of the scalars are classified (the shader's componentMode).
enum ComponentModes
{
  COMPONENTS_INDEPENDENT = 0,    ///< one, or each component with its own functions and weight
  COMPONENTS_DEPENDENT_TWO = 1,  ///< colour of component 0, opacity of component 1
  COMPONENTS_DEPENDENT_RGBA = 2, ///< unsigned char RGB directly, opacity of component 3
};

// What PrepareFrame() and BuildSlices() or BuildStacks() hand to the passes.
struct SliceFrame
{
  vtkNew<vtkMatrix4x4> IndexToWorld; // index -> world: the image's geometry and the prop matrix
  vtkNew<vtkMatrix4x4> PropMatrix;   // data -> world: the vtkVolume's matrix
  double Spacing = 1.0;              // view-aligned: world distance between slices
  double Box[6];                     // the volume in index coordinates (the point extent)
  double SlicingBox[6];              // view-aligned: the volume grown by one spacing
  double Crop[6];                    // the kept box (cropping) in index coordinates
  bool Cropped = false;              // Crop is smaller than Box (cropping, a region's bounds)
  // Cropping with region flags other than the sub-volume alone: VTK's flags (bit i + 3j + 9k for
  // the region i, j, k along x, y, z, 0 below the first plane, 1 between, 2 above) and the planes
  // in index coordinates (x0 x1 y0 y1 z0 z1, within the box); Crop is then the bounds of the
  // regions kept. -1: no such cropping.
  int CropFlags = -1;
  double CropPlanes[6];
  // A point-data volume one sample thick along ThinAxis (else -1): drawn as VTK's ray caster
  // draws it, one sample per ray where the ray crosses its plane (world origin and unit normal),
  // the box grown by half a voxel either side so that the slices reach it.
  int ThinAxis = -1;
  double ThinOrigin[3] = { 0, 0, 0 }, ThinNormal[3] = { 0, 0, 1 };
  bool Region = false;    // a region of interest is drawn
  double Inverse[3][3];   // world directions -> index directions
  double Centre[3];       // the volume centre (world): the model origin
  int NumberOfPlanes = 0; // clipping planes
  // One pass per stack drawn (axis-aligned: the major axis's, and the second one's near a
  // switch, mixed with weight SecondWeight), or the one pass of the view-aligned slices.
  struct Pass
  {
    int Axis = -1;                  // the stack (axis-aligned) or -1 (view-aligned)
    double Normal[3] = { 0, 0, 1 }; // unit normal of the slices
    double Spacing = 1.0;           // world distance between slices
    int Slices = 0;
    int Polygons = 0;              // slice polygons (thick slabs: fewer than Slices)
    std::vector<float> Positions;  // triangle vertices relative to the centre
    std::vector<float> BoxCoords;  // their positions in the slicing box (view-aligned) or the
                                   // box, in-plane axes first (axis-aligned)
    std::vector<float> Planes;     // axis-aligned: each quad's planes p0, p1 and weight
    std::vector<float> RegionLow;  // view-aligned: each vertex's region in box coordinates
    std::vector<float> RegionHigh; // (a sample counts where low <= p < high)
    struct Draw                    // view-aligned: consecutive vertices of one brick
    {
      int Brick = 0;
      vtkIdType First = 0;
      vtkIdType Count = 0;
    };
    std::vector<Draw> Draws;
    std::vector<float> Slabs;      // thick polygons: each vertex's (lowest slice offset, count)
    int SlabsPerPolygon = 1;       // thick polygons: the most slices one stands for (1: thin)
    bool UseRegions = false;       // several regions or bricks (the membership test)
    float QuadRange[2] = { 0, 0 }; // axis-aligned: offsets of the first and last quad
  };
  Pass Passes[2];
  int NumberOfPasses = 0;
  bool FrontToBack = false; // view-aligned composite: front to back, with early termination
  int SlabsPerPolygon = 1;  // view-aligned: slices one polygon may stand for (thick slabs)
  bool FitSlices = true;    // view-aligned: each slice fitted to its slab (not isosurfaces)
  double SecondWeight = 0.0;
};

// The length of column c of m's linear part.
double ColumnNorm(vtkMatrix4x4* m, int c);

// The index axes in the order the slice shader's box coordinates come: a stack's in-plane axes
// then its slicing axis `axis` (axis-aligned), or x, y, z (`axis` -1: view-aligned).
void BoxAxisOrder(int axis, int order[3]);

// The eye (perspective) or the direction of projection (parallel) in a volume's index coordinates
// counted from the first point of its extent `box`, for vtkVolumeBrickLayout's region order.
void EyeInIndex(vtkCamera* camera, vtkMatrix4x4* indexToWorld, const double (&inverse)[3][3],
  const double* box, double eyeIndex[3]);

// The camera's direction through the volume's centre (parallel: the direction of projection) in
// vtkSliceCountEstimator's frame: the index axes, scaled by the spacing.
void EstimatorViewDirection(
  vtkCamera* camera, vtkVolume* vol, vtkImageData* input, double direction[3]);

// A region's (or brick's) box for the shaders' membership test, in box coordinates (0..1 over
// the volume `box`) with its axes in the order `order`: the inner faces a ten-thousandth of a voxel
// up (a sample exactly on a face, as axis views give, belongs to one side however it is rounded),
// the faces on the volume's own faces open.
void MembershipBox(const vtkVolumeBrickLayout::Box& b, const double* box, const int order[3],
  float low[3], float high[3]);

// Where a brick of texels first..last holds the field (point samples at texel centres; cell
// texels centred half a cell in), box coordinates with axes in the order `order`, open at the
// volume's faces where the volume itself ends.
void TexelBox(const int first[3], const int last[3], const int texDims[3], bool cellData,
  const double* box, const int order[3], float low[3], float high[3]);

// VTK's cropping of `input` (its planes, data's physical coordinates, x0 x1 y0 y1 z0 z1, and its
// region flags) in index coordinates within `box` (the point extent): `crop` the kept box (the
// sub-volume, or the bounds of the regions kept; empty when none is), and for flags other than
// VTK_CROP_SUBVOLUME `cropFlags` (27 bits) and `cropPlanes` the planes clamped into the box
// (else `cropFlags` -1). Exact for axis-aligned direction matrices, the bounding sub-box
// otherwise.
void CroppingInIndex(vtkImageData* input, const double box[6], const double planes[6], int flags,
  double crop[6], double cropPlanes[6], int& cropFlags);
}

#endif
