#include "vtkTextureSliceProxyGeometry.h"

#include "vtkCamera.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkObject.h"
#include "vtkPlane.h"
#include "vtkRenderer.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceHelperErrors.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceTerminationPass.h"
#include "vtkTextureSliceThickSlabs.h"
#include "vtkVolumeBrickLayout.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <utility>
#include <vector>

namespace lamina
{
namespace
{
// A brick whose regions fill most of their bounding box, or whose regions grown by a slice
// spacing (`grow`, index units per axis; nullptr: the fill rule alone) hold more than half of the
// box grown alike, draws the box as one region instead: the slices of a region are cut from it
// grown by a spacing, so the grown volume is what a region costs in fragments (at a few slices per
// voxel the growth of many small regions is most of it), and regions cost more than their fragments
// (a polygon per region and slice, the membership test in every fragment): the MNI MRI's 237
// regions at one slice per voxel, 60% of the box's fragments, drew slower than the whole box (issue
// 23). The hidden blocks inside have zero opacity, so the image is the same.
void MergeFilledRegions(std::vector<vtkVolumeBrickLayout::Region>& regions, const double* grow)
{
  auto grownVolume = [grow](const vtkVolumeBrickLayout::Box& b)
  {
    if (!grow)
    {
      return 0.0; // the fill rule alone
    }
    return (b.Hi[0] - b.Lo[0] + 2.0 * grow[0]) * (b.Hi[1] - b.Lo[1] + 2.0 * grow[1]) *
      (b.Hi[2] - b.Lo[2] + 2.0 * grow[2]);
  };
  std::vector<vtkVolumeBrickLayout::Region> merged;
  for (size_t first = 0; first < regions.size();)
  {
    size_t last = first;
    vtkVolumeBrickLayout::Region hull = regions[first];
    double filled = 0.0, partsCost = 0.0;
    while (last < regions.size() && regions[last].Brick == regions[first].Brick)
    {
      const vtkVolumeBrickLayout::Box& b = regions[last].Bounds;
      filled += double(b.Hi[0] - b.Lo[0]) * (b.Hi[1] - b.Lo[1]) * (b.Hi[2] - b.Lo[2]);
      partsCost += grownVolume(b);
      for (int a = 0; a < 3; ++a)
      {
        hull.Bounds.Lo[a] = std::min(hull.Bounds.Lo[a], b.Lo[a]);
        hull.Bounds.Hi[a] = std::max(hull.Bounds.Hi[a], b.Hi[a]);
      }
      ++last;
    }
    const vtkVolumeBrickLayout::Box& b = hull.Bounds;
    const double volume = double(b.Hi[0] - b.Lo[0]) * (b.Hi[1] - b.Lo[1]) * (b.Hi[2] - b.Lo[2]);
    if (last - first > 1 && (filled > 0.75 * volume || (grow && partsCost > 0.5 * grownVolume(b))))
    {
      merged.push_back(hull);
    }
    else
    {
      merged.insert(merged.end(), regions.begin() + first, regions.begin() + last);
    }
    first = last;
  }
  regions.swap(merged);
}

// Whether the index box lo..hi lies outside the view frustum (planes facing inwards).
bool OutsideFrustum(const SliceFrame& f, const double lo[3], const double hi[3],
  const double frustum[24], double spacingWC)
{
  // Outside the frustum: all eight corners (world) behind one of its planes.
  double corners[8][4];
  for (int corner = 0; corner < 8; ++corner)
  {
    const double p[4] = { corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1],
      corner & 4 ? hi[2] : lo[2], 1.0 };
    f.IndexToWorld->MultiplyPoint(p, corners[corner]);
  }
  for (int plane = 0; plane < 6; ++plane)
  {
    const double* e = frustum + 4 * plane;
    bool outside = true;
    for (int corner = 0; corner < 8 && outside; ++corner)
    {
      const double* w = corners[corner];
      // The region's corner grown by a slice spacing still counts (its slabs reach out).
      outside = e[0] * w[0] + e[1] * w[1] + e[2] * w[2] + e[3] <
        -spacingWC * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    }
    if (outside)
    {
      return true;
    }
  }
  return false;
}

// Box coordinates of a region's slices (over `regionBox`) re-expressed over `slicingBox`.
void RegionToSlicingBox(
  const double regionBox[6], const double slicingBox[6], std::vector<float>& boxCoords)
{
  for (size_t v = 0; v < boxCoords.size() / 3; ++v)
  {
    for (int a = 0; a < 3; ++a)
    {
      const double b =
        regionBox[2 * a] + boxCoords[3 * v + a] * (regionBox[2 * a + 1] - regionBox[2 * a]);
      boxCoords[3 * v + a] =
        static_cast<float>((b - slicingBox[2 * a]) / (slicingBox[2 * a + 1] - slicingBox[2 * a]));
    }
  }
}

// The corners of the box lo..hi (index coordinates) grown by `margin`, in model coordinates
// (world relative to the frame's centre); corner c has the high end of axis a where bit a is set.
void ModelCorners(
  const SliceFrame& f, const double lo[3], const double hi[3], double margin, double corners[8][3])
{
  for (int c = 0; c < 8; ++c)
  {
    double p[4] = { 0, 0, 0, 1 }, w[4];
    for (int a = 0; a < 3; ++a)
    {
      p[a] = (c >> a) & 1 ? hi[a] + margin : lo[a] - margin;
    }
    f.IndexToWorld->MultiplyPoint(p, w);
    for (int a = 0; a < 3; ++a)
    {
      corners[c][a] = w[a] - f.Centre[a];
    }
  }
}

// Whether the frame's view-aligned slices are fitted to their slabs (FitSlicesToSlabs): not for
// isosurfaces (SliceFrame::FitSlices), not with clipping planes, and only where the near plane
// (at `nearOffset` along thick.Normal) is clear of the kept box (the slices' own rule at the
// near plane is kept there).
bool SlicesFitTheirSlabs(const SliceFrame& f, const ThickSlabTerms& thick, double nearOffset)
{
  if (!f.FitSlices || f.NumberOfPlanes > 0)
  {
    return false;
  }
  const double* crop = f.Crop;
  const double lo[3] = { crop[0], crop[2], crop[4] }, hi[3] = { crop[1], crop[3], crop[5] };
  double kept[8][3];
  ModelCorners(f, lo, hi, 0.1, kept);
  for (const double* corner : kept)
  {
    if (!(vtkMath::Dot(corner, thick.Normal) < nearOffset - 1e-4 * f.Spacing))
    {
      return false;
    }
  }
  return true;
}

// One region's slices (`positions`, `boxCoords` as the geometry expanded them, or fitted;
// `start`: each slice's first vertex, a slice without vertices left out) appended to the
// pass with the region's box for the membership test; with thick slabs, up to thick.Slabs
// slices on consecutive lattice planes as one polygon on the back-most one's plane (offsets
// from the volume centre, `centreOffset` = centre . normal), each vertex with its group's
// lowest slice offset and count.
void AppendSlices(vtkViewAlignedSliceGeometry* geometry, const std::vector<float>& positions,
  const std::vector<float>& boxCoords, const std::vector<size_t>& start, const float low[3],
  const float high[3], int brick, bool frontToBack, const ThickSlabTerms& thick,
  double centreOffset, SliceFrame::Pass& pass)
{
  // The slices' vertex ranges (a slice of n vertices is n - 2 triangles), in drawing order:
  // back to front, or front to back in draws of at most TerminationInterval slices (the
  // termination test runs between draws). Grouped in that order, at most thick.Slabs
  // consecutive planes each (one each for thin slices), so that with a divisor of the interval
  // the termination tests fall between the same slices as with thin ones.
  std::vector<int> order(static_cast<size_t>(geometry->GetNumberOfSlices()));
  for (int slice = 0; slice < geometry->GetNumberOfSlices(); ++slice)
  {
    order[slice] = slice;
  }
  if (frontToBack)
  {
    std::reverse(order.begin(), order.end());
  }
  struct Group
  {
    size_t First = 0, Last = 0; // vertex range
    int Count = 0;
    double Lowest = 0.0; // the back-most slice's offset from the centre
  };
  std::vector<Group> groups;
  int previous = -1; // the last slice with a polygon (a slice fitted to a slab that misses the
                     // box has none, and no group)
  for (size_t i = 0; i < order.size(); ++i)
  {
    const int slice = order[i];
    if (start[slice + 1] == start[slice])
    {
      continue;
    }
    const bool consecutive = previous >= 0 &&
      std::llabs(geometry->GetSlicePlaneIndex(slice) - geometry->GetSlicePlaneIndex(previous)) == 1;
    previous = slice;
    const double offset = geometry->GetSlicePlaneOffset(slice) - centreOffset;
    if (groups.empty() || groups.back().Count >= thick.Slabs || !consecutive)
    {
      Group g;
      g.First = start[slice];
      g.Last = start[slice + 1];
      g.Lowest = offset;
      groups.push_back(g);
    }
    Group& g = groups.back();
    g.First = std::min(g.First, start[slice]); // a group's slices are adjacent in the list
    g.Last = std::max(g.Last, start[slice + 1]);
    g.Lowest = std::min(g.Lowest, offset);
    ++g.Count;
  }
  int inDraw = 0;
  for (const Group& g : groups)
  {
    const vtkIdType first = static_cast<vtkIdType>(pass.Positions.size() / 3);
    size_t count = g.Last - g.First;
    if (thick.Slabs > 1 && g.Count > 1)
    {
      count = AppendThickPolygon(
        thick, positions, g.First, g.Last, g.Lowest, pass.Positions, pass.BoxCoords);
    }
    else
    {
      pass.Positions.insert(
        pass.Positions.end(), positions.begin() + 3 * g.First, positions.begin() + 3 * g.Last);
      pass.BoxCoords.insert(
        pass.BoxCoords.end(), boxCoords.begin() + 3 * g.First, boxCoords.begin() + 3 * g.Last);
    }
    for (size_t v = 0; v < count; ++v)
    {
      pass.RegionLow.insert(pass.RegionLow.end(), low, low + 3);
      pass.RegionHigh.insert(pass.RegionHigh.end(), high, high + 3);
      if (thick.Slabs > 1)
      {
        pass.Slabs.push_back(static_cast<float>(g.Lowest));
        pass.Slabs.push_back(static_cast<float>(g.Count));
      }
    }
    if (count == 0)
    {
      continue;
    }
    ++pass.Polygons;
    if (pass.Draws.empty() || pass.Draws.back().Brick != brick ||
      (frontToBack && inDraw >= TerminationPass::Interval))
    {
      SliceFrame::Pass::Draw draw;
      draw.Brick = brick;
      draw.First = first;
      pass.Draws.push_back(draw);
      inDraw = 0;
    }
    pass.Draws.back().Count += static_cast<vtkIdType>(count);
    inDraw += g.Count;
  }
}

// The margin stack `axis` needs: half a quad spacing times the steepest ray's tangent against the
// stack normal, plus half a spacing (parallel: the one direction; perspective: the rays to the
// kept box's corners, the extremes of the tangent over the box), capped at a tangent of 16.
void StackMargin(
  vtkCamera* camera, const SliceFrame& f, double quadSpacing, int axis, double out[3])
{
  double eye[3], dop[3];
  camera->GetPosition(eye);
  camera->GetDirectionOfProjection(dop);
  double n[3] = { f.Inverse[axis][0], f.Inverse[axis][1], f.Inverse[axis][2] };
  vtkMath::Normalize(n);
  double tangent = 0.0;
  auto steepest = [&tangent](const double d[3], const double normal[3])
  {
    const double length = vtkMath::Norm(d);
    const double c = length > 0.0 ? std::fabs(vtkMath::Dot(d, normal)) / length : 1.0;
    tangent = std::max(tangent, c > 1.0 / 16.0 ? std::sqrt(std::max(0.0, 1.0 - c * c)) / c : 16.0);
  };
  if (camera->GetParallelProjection())
  {
    steepest(dop, n);
  }
  else
  {
    for (int i = 0; i < 8; ++i)
    {
      const double corner[4] = { f.Crop[(i & 1) ? 1 : 0], f.Crop[(i & 2) ? 3 : 2],
        f.Crop[(i & 4) ? 5 : 4], 1.0 };
      double w[4];
      f.IndexToWorld->MultiplyPoint(corner, w);
      const double d[3] = { w[0] - eye[0], w[1] - eye[1], w[2] - eye[2] };
      steepest(d, n);
    }
  }
  const double world = quadSpacing * (0.5 * tangent + 0.5);
  for (int c = 0; c < 3; ++c)
  {
    out[c] = c == axis ? 0.0 : world * vtkMath::Norm(f.Inverse[c]);
  }
}

}

ProxyGeometry::ProxyGeometry(vtkObject* owner, HelperErrors& errors)
  : MapperPart(owner, errors)
{
  errors.Watch(this->ViewAligned);
  for (auto& geometry : this->Stacks)
  {
    errors.Watch(geometry);
  }
}

void ProxyGeometry::GrowPlanes(vtkPlaneCollection* planes, int count, double distance)
{
  while (this->GrownPlanes->GetNumberOfItems() > count)
  {
    this->GrownPlanes->RemoveItem(this->GrownPlanes->GetNumberOfItems() - 1);
  }
  while (this->GrownPlanes->GetNumberOfItems() < count)
  {
    vtkNew<vtkPlane> plane;
    this->GrownPlanes->AddItem(plane);
  }
  for (int i = 0; i < count; ++i)
  {
    vtkPlane* plane = planes->GetItem(i);
    double normal[3], origin[3];
    plane->GetNormal(normal);
    plane->GetOrigin(origin);
    const double length = vtkMath::Norm(normal);
    for (int c = 0; c < 3 && length > 0.0; ++c)
    {
      origin[c] -= distance * normal[c] / length;
    }
    this->GrownPlanes->GetItem(i)->SetNormal(normal);
    this->GrownPlanes->GetItem(i)->SetOrigin(origin);
  }
}

int ProxyGeometry::BuildSlices(vtkRenderer* ren, vtkVolumeBrickLayout* layout,
  vtkPlaneCollection* clippingPlanes, SliceFrame& f, vtkTextureSliceRenderStatistics* stats)
{
  const double spacingWC = f.Spacing;
  const double* box = f.Box;
  // The slicing box is the volume grown by one slice spacing on every side (in index units,
  // the spacing times the length of the inverse's row): every slab that reaches into a
  // pixel's chord then has a fragment there, and the shader clamps the slabs to the chord.
  double grow[3];
  for (int a = 0; a < 3; ++a)
  {
    grow[a] = spacingWC * vtkMath::Norm(f.Inverse[a]);
  }
  double* slicingBox = f.SlicingBox;
  for (int a = 0; a < 3; ++a)
  {
    slicingBox[2 * a] = box[2 * a] - grow[a];
    slicingBox[2 * a + 1] = box[2 * a + 1] + grow[a];
  }
  stats->SetSliceSpacing(spacingWC);
  vtkCamera* camera = ren->GetActiveCamera();
  const bool parallel = camera->GetParallelProjection() != 0;
  double eyeIndex[3];
  EyeInIndex(camera, f.IndexToWorld, f.Inverse, box, eyeIndex);
  std::vector<vtkVolumeBrickLayout::Region> regions;
  layout->GetOrderedRegions(parallel, eyeIndex, regions);
  // A brick whose regions fill most of their bounding box, or cost more fragments than half of
  // it, draws the box as one region instead (their samples have zero opacity, so the image is
  // the same). Not the cost rule with a region of interest: an isosurface inside one at two
  // slices per voxel misses the crossing of 3 pixels in 2,314 drawn as one region (a tie, not
  // yet found; docs/limitations.md), which the regions drawn apart do not.
  MergeFilledRegions(regions, f.Region ? nullptr : grow);
  // The view frustum (planes facing inwards) culls whole regions.
  double frustum[24];
  camera->GetFrustumPlanes(ren->GetTiledAspectRatio(), frustum);
  vtkViewAlignedSliceGeometry* geometry = this->ViewAligned;
  geometry->SetBoxToWorldMatrix(f.IndexToWorld);
  geometry->SetCamera(camera);
  geometry->SetSliceSpacing(spacingWC);
  this->GrowPlanes(clippingPlanes, f.NumberOfPlanes, spacingWC);
  geometry->SetClippingPlanes(f.NumberOfPlanes > 0 ? this->GrownPlanes.GetPointer() : nullptr);
  geometry->SetCropping(f.Cropped);
  const double* crop = f.Crop;
  if (f.Cropped)
  {
    const double grownCrop[6] = { crop[0] - grow[0], crop[1] + grow[0], crop[2] - grow[1],
      crop[3] + grow[1], crop[4] - grow[2], crop[5] + grow[2] };
    geometry->SetCroppingBox(grownCrop);
  }
  SliceFrame::Pass& pass = f.Passes[0];
  pass = SliceFrame::Pass();
  pass.Axis = -1;
  pass.Spacing = spacingWC;
  f.NumberOfPasses = 0;
  // Thick slabs: the pixels' rays through the eye or along the direction of projection, and the
  // map from model positions to slicing-box coordinates (for the hull's new vertices).
  double sliceNormal[3];
  geometry->GetSliceNormal(sliceNormal);
  const ThickSlabTerms thick = SlicingThickTerms(camera, f, sliceNormal);
  const double centreOffset = vtkMath::Dot(f.Centre, thick.Normal);
  // Each slice fitted to its slab (not grown by a spacing on every side), where no clipping
  // plane cuts the slices and the near plane is clear of the kept box (the slices' own rule at
  // the near plane is kept: FitSlicesToSlabs); not for isosurfaces (SliceFrame::FitSlices).
  const double nearOffset = vtkMath::Dot(thick.Eye, thick.Normal) +
    camera->GetClippingRange()[0] * vtkMath::Dot(thick.Direction, thick.Normal);
  const bool fitSlices = SlicesFitTheirSlabs(f, thick, nearOffset);
  std::vector<float> positions, boxCoords;
  int regionsDrawn = 0, bricksDrawn = 0;
  std::vector<char> brickDrawn(static_cast<size_t>(layout->GetNumberOfBricks()), 0);
  if (f.FrontToBack)
  {
    std::reverse(regions.begin(), regions.end());
  }
  for (const vtkVolumeBrickLayout::Region& region : regions)
  {
    double lo[3], hi[3];
    bool empty = false;
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = box[2 * a] + region.Bounds.Lo[a];
      hi[a] = box[2 * a] + region.Bounds.Hi[a];
      if (a == f.ThinAxis)
      {
        // A volume one sample thick: its regions span the grown box across the plane.
        lo[a] = box[2 * a];
        hi[a] = box[2 * a + 1];
      }
      empty = empty || std::min(hi[a], crop[2 * a + 1]) < std::max(lo[a], crop[2 * a]);
    }
    empty = empty || OutsideFrustum(f, lo, hi, frustum, spacingWC);
    if (empty)
    {
      continue;
    }
    const double regionBox[6] = { lo[0] - grow[0], hi[0] + grow[0], lo[1] - grow[1],
      hi[1] + grow[1], lo[2] - grow[2], hi[2] + grow[2] };
    geometry->SetBoxBounds(regionBox);
    if (!geometry->Update())
    {
      vtkErrorWithObjectMacro(
        this->Owner, "The slice geometry could not be built: " << this->Errors.Take());
      return SLICES_FAILED;
    }
    if (geometry->GetNumberOfTriangles() == 0)
    {
      continue;
    }
    geometry->GetSliceNormal(pass.Normal);
    geometry->ExpandTriangles(positions, boxCoords, f.Centre);
    // Region box coordinates -> the slicing box's; the region for the membership test.
    RegionToSlicingBox(regionBox, slicingBox, boxCoords);
    float low[3], high[3];
    const int xyz[3] = { 0, 1, 2 };
    MembershipBox(region.Bounds, box, xyz, low, high);
    if (f.ThinAxis >= 0)
    {
      low[f.ThinAxis] = 0.0f; // the whole grown box (the sample lies on the plane, at 0.5)
      high[f.ThinAxis] = 1.0f;
    }
    std::vector<size_t> start = SliceStarts(geometry);
    if (fitSlices)
    {
      // The region's part of the kept box, a twentieth of a voxel larger (the rasteriser's
      // rounding at the polygons' edges), in model coordinates.
      double partLo[3], partHi[3], corners[8][3];
      for (int a = 0; a < 3; ++a)
      {
        partLo[a] = std::max(lo[a], crop[2 * a]);
        partHi[a] = std::min(hi[a], crop[2 * a + 1]);
      }
      ModelCorners(f, partLo, partHi, 0.05, corners);
      FitSlicesToSlabs(
        geometry, thick, corners, centreOffset, spacingWC, nearOffset, positions, boxCoords, start);
    }
    AppendSlices(geometry, positions, boxCoords, start, low, high, region.Brick, f.FrontToBack,
      thick, centreOffset, pass);
    pass.Slices += geometry->GetNumberOfSlices();
    ++regionsDrawn;
    bricksDrawn += brickDrawn[region.Brick] ? 0 : 1;
    brickDrawn[region.Brick] = 1;
  }
  pass.UseRegions = regionsDrawn > 1 || layout->GetNumberOfBricks() > 1;
  pass.SlabsPerPolygon = thick.Slabs;
  stats->SetRegionsDrawn(regionsDrawn);
  stats->SetBricksDrawn(bricksDrawn);
  stats->SetBricksSkipped(layout->GetNumberOfBricks() - bricksDrawn);
  stats->SetNumberOfBricks(layout->GetNumberOfBricks());
  stats->SetVisibleBlocks(layout->GetNumberOfVisibleBlocks());
  stats->SetNumberOfBlocks(layout->GetNumberOfBlocks());
  if (pass.Draws.empty())
  {
    return SLICES_NONE; // nothing in view or nothing visible: a correct, empty picture
  }
  f.NumberOfPasses = 1;
  return SLICES_READY;
}

int ProxyGeometry::BuildStacks(vtkRenderer* ren, vtkImageData* input, const int texDims[3],
  bool cellData, int interpolation, double slicesPerVoxel, double stillSlicesPerVoxel,
  double blendBand, vtkPlaneCollection* clippingPlanes, bool fitQuads, SliceFrame& f,
  vtkTextureSliceRenderStatistics* stats)
{
  vtkCamera* camera = ren->GetActiveCamera();
  const double S = slicesPerVoxel;
  // Box coordinates count from the first point of the extent.
  int extent[6];
  input->GetExtent(extent);
  vtkNew<vtkMatrix4x4> shift, boxToWorld;
  for (int a = 0; a < 3; ++a)
  {
    shift->SetElement(a, 3, extent[2 * a]);
  }
  vtkMatrix4x4::Multiply4x4(f.IndexToWorld, shift, boxToWorld);
  // World distance between voxel planes. SlicesPerVoxel counts per smallest voxel spacing, as in
  // the view-aligned mode: stack a gets S * (its plane distance / the smallest) quads per voxel
  // plane, so every stack's quads are the same world distance apart (with anisotropic voxels a
  // stack of sparse planes is not sampled more coarsely along the ray).
  double planeDistance[3], smallest = std::numeric_limits<double>::max();
  for (int a = 0; a < 3; ++a)
  {
    planeDistance[a] = 1.0 / vtkMath::Norm(f.Inverse[a]);
    if (texDims[a] > 1 || cellData)
    {
      smallest = std::min(smallest, planeDistance[a]);
    }
  }
  if (smallest == std::numeric_limits<double>::max())
  {
    smallest = planeDistance[0];
  }
  double rate[3], quadSpacing[3];
  for (int a = 0; a < 3; ++a)
  {
    rate[a] = S * planeDistance[a] / smallest;
    quadSpacing[a] = smallest / S;
  }
  this->GrowPlanes(clippingPlanes, f.NumberOfPlanes, smallest / S);
  const double cropBox[6] = { f.Crop[0] - extent[0], f.Crop[1] - extent[0], f.Crop[2] - extent[2],
    f.Crop[3] - extent[2], f.Crop[4] - extent[4], f.Crop[5] - extent[4] };
  for (auto& geometry : this->Stacks)
  {
    geometry->SetDimensions(const_cast<int*>(texDims));
    geometry->SetCellData(cellData);
    geometry->SetBoxToWorldMatrix(boxToWorld);
    geometry->SetSlicesPerVoxel(S);
    // The geometry counts every axis at the one rate it is given: the mapper checks the slicing
    // axis's own count instead (below), against the view-aligned mode's limit.
    geometry->SetMaximumNumberOfSlices(1 << 24);
    geometry->SetInterpolationType(interpolation);
    geometry->SetBlendBand(blendBand);
    geometry->SetCamera(camera);
    geometry->SetClippingPlanes(f.NumberOfPlanes > 0 ? this->GrownPlanes.GetPointer() : nullptr);
    geometry->SetCropping(f.Cropped);
    geometry->SetCroppingBox(const_cast<double*>(cropBox));
    // Each quad no larger than the pixels its slab reaches need (the same picture, fewer
    // fragments).
    geometry->SetFitQuadsToSlabs(fitQuads);
  }
  // At most as many quads per stack as the view-aligned mode allows slices.
  const double maximumQuads = this->ViewAligned->GetMaximumNumberOfSlices();
  for (int a = 0; a < 3; ++a)
  {
    const double planes = cellData ? texDims[a] : texDims[a] - 1.0;
    if (planes * rate[a] + 1.0 > maximumQuads)
    {
      vtkErrorWithObjectMacro(this->Owner,
        "Stack " << a << " would have " << planes * rate[a] + 1.0 << " quads at "
                 << stillSlicesPerVoxel << " slices per smallest voxel spacing, above "
                 << maximumQuads << " (lower SlicesPerVoxel)");
      return SLICES_FAILED;
    }
  }
  vtkAxisAlignedSliceGeometry* major = this->Stacks[0];
  vtkAxisAlignedSliceGeometry* second = this->Stacks[1];
  major->SetForcedAxis(-1);
  bool ok = major->Update();
  if (ok && major->GetSlicingAxis() >= 0)
  {
    double m[3];
    StackMargin(camera, f, quadSpacing[major->GetSlicingAxis()], major->GetSlicingAxis(), m);
    major->SetQuadMargin(m);
    major->SetSlicesPerVoxel(rate[major->GetSlicingAxis()]);
    major->SetForcedAxis(major->GetSlicingAxis()); // the rate is that axis's
    ok = major->Update();
  }
  const double weight = ok ? major->GetBlendWeight() : 0.0;
  const int secondAxis = ok ? major->GetSecondAxis() : -1;
  if (ok && weight > 0.0 && secondAxis >= 0)
  {
    double m[3];
    StackMargin(camera, f, quadSpacing[secondAxis], secondAxis, m);
    second->SetForcedAxis(secondAxis);
    second->SetQuadMargin(m);
    second->SetSlicesPerVoxel(rate[secondAxis]);
    ok = second->Update();
  }
  if (!ok)
  {
    vtkErrorWithObjectMacro(
      this->Owner, "The stack geometry could not be built: " << this->Errors.Take());
    return SLICES_FAILED;
  }
  stats->SetMajorAxis(major->GetMajorAxis());
  stats->SetSecondStackWeight(weight > 0.0 && secondAxis >= 0 ? weight : 0.0);
  f.NumberOfPasses = 0;
  f.SecondWeight = 0.0;
  vtkAxisAlignedSliceGeometry* drawn[2] = { major,
    weight > 0.0 && secondAxis >= 0 ? second : nullptr };
  int triangles = 0;
  for (vtkAxisAlignedSliceGeometry* geometry : drawn)
  {
    if (!geometry || geometry->GetSlicingAxis() < 0)
    {
      continue;
    }
    SliceFrame::Pass& pass = f.Passes[f.NumberOfPasses++];
    pass.Axis = geometry->GetSlicingAxis();
    geometry->GetStackNormal(pass.Axis, pass.Normal);
    pass.Spacing = geometry->GetQuadSpacing();
    pass.Slices = geometry->GetNumberOfQuads();
    pass.Polygons = pass.Slices;
    geometry->ExpandTriangles(pass.Positions, pass.BoxCoords, pass.Planes, f.Centre);
    triangles += static_cast<int>(geometry->GetNumberOfTriangles());
    double low = std::numeric_limits<double>::max(), high = -low;
    for (int q = 0; q < geometry->GetNumberOfQuads(); ++q)
    {
      const double* x = geometry->GetPositions() + 3 * geometry->GetQuadVertexOffset(q);
      const double d = (x[0] - f.Centre[0]) * pass.Normal[0] +
        (x[1] - f.Centre[1]) * pass.Normal[1] + (x[2] - f.Centre[2]) * pass.Normal[2];
      low = std::min(low, d);
      high = std::max(high, d);
    }
    pass.QuadRange[0] = static_cast<float>(low);
    pass.QuadRange[1] = static_cast<float>(high);
    if (f.SlabsPerPolygon > 1 && interpolation == VTK_LINEAR_INTERPOLATION)
    {
      ThickenStackPass(camera, *geometry, f, pass);
    }
  }
  if (f.NumberOfPasses == 2)
  {
    f.SecondWeight = weight;
  }
  else if (f.NumberOfPasses == 1 && drawn[0]->GetSlicingAxis() < 0)
  {
    f.SecondWeight = 0.0;
  }
  stats->SetSliceSpacing(f.NumberOfPasses > 0 ? f.Passes[0].Spacing : 0.0);
  return triangles > 0 ? SLICES_READY : SLICES_NONE;
}

int ProxyGeometry::SplitStacksIntoBricks(vtkRenderer* ren, vtkVolumeBrickLayout* layout,
  bool cellData, SliceFrame& f, vtkTextureSliceRenderStatistics* stats)
{
  const double* box = f.Box;
  vtkCamera* camera = ren->GetActiveCamera();
  double eyeIndex[3];
  EyeInIndex(camera, f.IndexToWorld, f.Inverse, box, eyeIndex);
  std::vector<vtkVolumeBrickLayout::Region> regions;
  layout->GetOrderedRegions(camera->GetParallelProjection() != 0, eyeIndex, regions);
  std::vector<int> bricks; // with a visible block, back to front
  for (const vtkVolumeBrickLayout::Region& region : regions)
  {
    if (bricks.empty() || bricks.back() != region.Brick)
    {
      bricks.push_back(region.Brick);
    }
  }
  vtkAxisAlignedSliceGeometry* geometries[2] = { this->Stacks[0], this->Stacks[1] };
  int slices = 0;
  for (int p = 0; p < f.NumberOfPasses; ++p)
  {
    SliceFrame::Pass& pass = f.Passes[p];
    const int a = pass.Axis;
    int u, v;
    vtkAxisAlignedSliceGeometry::GetInPlaneAxes(a, u, v);
    vtkAxisAlignedSliceGeometry* geometry =
      geometries[0]->GetSlicingAxis() == a ? geometries[0] : geometries[1];
    // Each quad's expanded vertices.
    std::vector<size_t> quadStart(static_cast<size_t>(geometry->GetNumberOfQuads()) + 1, 0);
    for (int q = 0; q < geometry->GetNumberOfQuads(); ++q)
    {
      quadStart[q + 1] =
        quadStart[q] + 3 * static_cast<size_t>(geometry->GetQuadNumberOfVertices(q) - 2);
    }
    std::vector<float> positions, boxCoords, planes, low, high;
    pass.Draws.clear();
    const double reach = geometry->GetQuadSpacing() * vtkMath::Norm(f.Inverse[a]) + 2.0;
    const int order[3] = { u, v, a };
    for (int brick : bricks)
    {
      const vtkVolumeBrickLayout::Box b = layout->GetBrickBox(brick);
      float lo[3], hi[3];
      MembershipBox(b, box, order, lo, hi);
      SliceFrame::Pass::Draw draw;
      draw.Brick = brick;
      draw.First = static_cast<vtkIdType>(positions.size() / 3);
      for (int q = 0; q < geometry->GetNumberOfQuads(); ++q)
      {
        // The quad's plane in index units along the axis (cell planes sit at cell centres).
        const double plane = geometry->GetQuadPosition(q) + (cellData ? 0.5 : 0.0);
        if (plane < b.Lo[a] - reach || plane > b.Hi[a] + reach)
        {
          continue;
        }
        const size_t first = quadStart[q], last = quadStart[q + 1];
        positions.insert(
          positions.end(), pass.Positions.begin() + 3 * first, pass.Positions.begin() + 3 * last);
        boxCoords.insert(
          boxCoords.end(), pass.BoxCoords.begin() + 3 * first, pass.BoxCoords.begin() + 3 * last);
        planes.insert(
          planes.end(), pass.Planes.begin() + 3 * first, pass.Planes.begin() + 3 * last);
        for (size_t i = first; i < last; ++i)
        {
          low.insert(low.end(), lo, lo + 3);
          high.insert(high.end(), hi, hi + 3);
        }
        ++slices;
      }
      draw.Count = static_cast<vtkIdType>(positions.size() / 3) - draw.First;
      if (draw.Count > 0)
      {
        pass.Draws.push_back(draw);
      }
    }
    pass.Positions.swap(positions);
    pass.BoxCoords.swap(boxCoords);
    pass.Planes.swap(planes);
    pass.RegionLow.swap(low);
    pass.RegionHigh.swap(high);
    pass.UseRegions = true;
  }
  stats->SetNumberOfBricks(layout->GetNumberOfBricks());
  stats->SetBricksDrawn(static_cast<int>(bricks.size()));
  stats->SetBricksSkipped(layout->GetNumberOfBricks() - static_cast<int>(bricks.size()));
  stats->SetVisibleBlocks(layout->GetNumberOfVisibleBlocks());
  stats->SetNumberOfBlocks(layout->GetNumberOfBlocks());
  stats->SetRegionsDrawn(static_cast<int>(bricks.size()));
  return f.Passes[0].Draws.empty() ? SLICES_NONE : SLICES_READY;
}
}
