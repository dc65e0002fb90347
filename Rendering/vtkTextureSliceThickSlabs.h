// Private to Lamina (not installed, not wrapped).
// Thick slabs (issue 23): one polygon standing for several consecutive slices of a pass, so that
// a fragment composites their slabs in registers and blends once. The polygon is the convex hull
// of the slices' polygons projected along the pixels' rays (through the eye, or along the
// direction of projection) onto one of their planes: every pixel any of the slices covers gets
// a fragment, and the fragment's ray meets each slice's plane where that slice's own fragment
// would have sampled it.
#ifndef vtkTextureSliceThickSlabs_h
#define vtkTextureSliceThickSlabs_h

#include "vtkTextureSliceFrame.h" // for SliceFrame

#include <cstddef>
#include <vector>

class vtkAxisAlignedSliceGeometry;
class vtkCamera;
class vtkViewAlignedSliceGeometry;

namespace lamina
{
// The terms of a pass's thick polygons.
struct ThickSlabTerms
{
  int Slabs = 1;                       // slices per polygon at most (1: thin slices)
  bool Parallel = false;               // project along Direction, else through Eye
  double Eye[3] = { 0, 0, 0 };         // the eye, model coordinates (relative to the centre)
  double Direction[3] = { 0, 0, -1 };  // the direction of projection
  double Normal[3] = { 0, 0, 1 };      // the slices' unit normal
  double ModelToBox[3][4] = { { 0 } }; // model position -> the vertices' box coordinates
};

// The terms of a camera's rays for slices of unit normal `normal` (any length) in model
// coordinates (the world relative to `centre`), up to `slabs` slices a polygon; the caller sets
// ModelToBox.
ThickSlabTerms CameraThickSlabTerms(
  vtkCamera* camera, const double centre[3], const double normal[3], int slabs);

// One group's polygon: the hull of the triangles' vertices positions[3 * first .. 3 * last)
// (model coordinates, several slices' polygons) projected onto the plane at offset `plane`
// (x . Normal) along the pixels' rays, fanned into triangles appended to `positions` and
// `boxCoords`. Returns the vertices appended (0: the hull is degenerate; nothing appended).
size_t AppendThickPolygon(const ThickSlabTerms& t, const std::vector<float>& source, size_t first,
  size_t last, double plane, std::vector<float>& positions, std::vector<float>& boxCoords);

// A view-aligned slice fitted to its slab (the slices' margin grows with their spacing; this
// does not): the hull of what the box of `corners` (model coordinates; corner i has the high
// end of axis a where bit a of i is set) holds between the offsets `lower` and `upper` along
// t.Normal (upper may be infinite), projected along the pixels' rays onto the plane at `plane`,
// fanned into triangles appended to `positions` and `boxCoords`: every pixel whose ray crosses
// that part of the box, and no other. Returns the vertices appended (0: the slab misses the box).
size_t AppendSlabHull(const ThickSlabTerms& t, const double corners[8][3], double lower,
  double upper, double plane, std::vector<float>& positions, std::vector<float>& boxCoords);

// Where each slice's triangles begin in `geometry`'s expanded vertices (one past the last slice:
// their end).
std::vector<size_t> SliceStarts(vtkViewAlignedSliceGeometry* geometry);

// Each slice of `geometry` (its triangles in `positions`, `boxCoords`, from `start`) replaced by
// its polygon fitted to its slab of the box `corners` (AppendSlabHull; offsets along t.Normal
// from the centre, `centreOffset` = centre . normal), the near plane's rule included: the slice
// that has no slice beyond it before the near plane (at `nearOffset`) stands for the chord up to
// it (the shader's clampSlab), and a slice beyond the near plane is kept as it was. `start`
// follows; a slice whose slab misses the box is left without vertices.
void FitSlicesToSlabs(vtkViewAlignedSliceGeometry* geometry, const ThickSlabTerms& t,
  const double corners[8][3], double centreOffset, double spacing, double nearOffset,
  std::vector<float>& positions, std::vector<float>& boxCoords, std::vector<size_t>& start);

// An axis-aligned stack's quad: its expanded vertices [First, Last) in the pass, its lattice
// position, its offset along the stack normal from the centre, its plane coordinate.
struct StackQuad
{
  size_t First = 0, Last = 0;
  long long Lattice = 0;
  double Offset = 0.0;
  double Position = 0.0;
};

// The least-squares affine map from a pass's vertex positions to its box coordinates (exact for
// the stacks' vertices, whose box coordinates are an affine function of their positions).
void FitModelToBox(const std::vector<float>& positions, const std::vector<float>& boxCoords,
  double modelToBox[3][4]);

// An axis-aligned stack's quads (back to front, as `quads` lists them) regrouped in place into
// thick polygons of up to t.Slabs quads on consecutive lattice planes, on one side of the eye,
// each on its back-most quad's plane; every vertex gets its group's (lowest offset, count) in
// `slabs` and, in `planes`, the plane coordinate of its lowest quad and the coordinate's change
// per quad spacing up the offsets (with linear interpolation; a group of one quad is kept as
// it is, its own planes). Returns the polygons.
int ThickenStack(const ThickSlabTerms& t, const std::vector<StackQuad>& quads,
  std::vector<float>& positions, std::vector<float>& boxCoords, std::vector<float>& planes,
  std::vector<float>& slabs);

/// The view-aligned slices' thick-slab terms: the camera's rays, up to f.SlabsPerPolygon slices
/// a polygon, and the map from model positions to the slicing box's coordinates.
ThickSlabTerms SlicingThickTerms(vtkCamera* camera, const SliceFrame& f, const double normal[3]);

/// A stack pass's quads regrouped into thick polygons of up to f.SlabsPerPolygon quads.
void ThickenStackPass(vtkCamera* camera, const vtkAxisAlignedSliceGeometry& geometry,
  const SliceFrame& f, SliceFrame::Pass& pass);
}

#endif
