#include "vtkTextureSliceThickSlabs.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkCamera.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkViewAlignedSliceGeometry.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <utility>

namespace lamina
{
namespace
{
using Point = std::array<double, 3>;

// Two unit vectors spanning the plane of normal n.
void PlaneBasis(const double n[3], double u[3], double v[3])
{
  const double other[3] = { std::fabs(n[0]) < 0.9 ? 1.0 : 0.0, std::fabs(n[0]) < 0.9 ? 0.0 : 1.0,
    0.0 };
  u[0] = n[1] * other[2] - n[2] * other[1];
  u[1] = n[2] * other[0] - n[0] * other[2];
  u[2] = n[0] * other[1] - n[1] * other[0];
  const double length = std::sqrt(vtkMath::Dot(u, u));
  for (int i = 0; i < 3; ++i)
  {
    u[i] /= length;
  }
  v[0] = n[1] * u[2] - n[2] * u[1];
  v[1] = n[2] * u[0] - n[0] * u[2];
  v[2] = n[0] * u[1] - n[1] * u[0];
}

// The hull of `points` (model coordinates) projected along the pixels' rays onto the plane at
// offset `plane` (x . Normal), fanned into triangles appended to `positions` and `boxCoords`;
// the vertices appended (0: a degenerate hull, nothing appended).
size_t AppendProjectedHull(const ThickSlabTerms& t, const std::vector<Point>& source, double plane,
  std::vector<float>& positions, std::vector<float>& boxCoords)
{
  const double* n = t.Normal;
  double u[3], v[3];
  PlaneBasis(n, u, v);
  // Each point moved along its pixel's ray onto the plane.
  struct Projected
  {
    double X, Y;
    Point P;
  };
  std::vector<Projected> points;
  points.reserve(source.size());
  const double eyeOffset = vtkMath::Dot(t.Eye, n);
  const double dopRate = vtkMath::Dot(t.Direction, n);
  for (const Point& q : source)
  {
    Point p;
    if (t.Parallel)
    {
      // q + s * direction on the plane.
      const double s = (plane - vtkMath::Dot(q.data(), n)) / dopRate;
      for (int c = 0; c < 3; ++c)
      {
        p[c] = q[c] + s * t.Direction[c];
      }
    }
    else
    {
      // eye + s * (q - eye) on the plane (the points lie on the plane's side of the eye: s > 0).
      const double s = (plane - eyeOffset) / (vtkMath::Dot(q.data(), n) - eyeOffset);
      assert(s > 0.0 && "the points lie on one side of the eye");
      for (int c = 0; c < 3; ++c)
      {
        p[c] = t.Eye[c] + s * (q[c] - t.Eye[c]);
      }
    }
    points.push_back({ vtkMath::Dot(p.data(), u), vtkMath::Dot(p.data(), v), p });
  }
  if (points.size() < 3)
  {
    return 0;
  }
  // Andrew's monotone chain: the hull counter-clockwise in (u, v), collinear points dropped.
  std::sort(points.begin(), points.end(),
    [](const Projected& a, const Projected& b) { return a.X < b.X || (a.X == b.X && a.Y < b.Y); });
  auto cross = [](const Projected& o, const Projected& a, const Projected& b)
  { return (a.X - o.X) * (b.Y - o.Y) - (a.Y - o.Y) * (b.X - o.X); };
  std::vector<const Projected*> hull(2 * points.size() + 1);
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i)
  {
    while (k >= 2 && cross(*hull[k - 2], *hull[k - 1], points[i]) <= 0.0)
    {
      --k;
    }
    hull[k++] = &points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;)
  {
    while (k >= lower && cross(*hull[k - 2], *hull[k - 1], points[i]) <= 0.0)
    {
      --k;
    }
    hull[k++] = &points[i];
  }
  const size_t corners = k > 0 ? k - 1 : 0; // the last point repeats the first
  if (corners < 3)
  {
    return 0;
  }
  auto append = [&](const Point& p)
  {
    for (int c = 0; c < 3; ++c)
    {
      positions.push_back(static_cast<float>(p[c]));
    }
    for (int r = 0; r < 3; ++r)
    {
      const double* m = t.ModelToBox[r];
      boxCoords.push_back(static_cast<float>(m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3]));
    }
  };
  for (size_t i = 1; i + 1 < corners; ++i)
  {
    append(hull[0]->P);
    append(hull[i]->P);
    append(hull[i + 1]->P);
  }
  return 3 * (corners - 2);
}
}

size_t AppendThickPolygon(const ThickSlabTerms& t, const std::vector<float>& source, size_t first,
  size_t last, double plane, std::vector<float>& positions, std::vector<float>& boxCoords)
{
  assert(first <= last && 3 * last <= source.size());
  std::vector<Point> points;
  points.reserve(last - first);
  for (size_t i = first; i < last; ++i)
  {
    points.push_back({ source[3 * i], source[3 * i + 1], source[3 * i + 2] });
  }
  return AppendProjectedHull(t, points, plane, positions, boxCoords);
}

size_t AppendSlabHull(const ThickSlabTerms& t, const double corners[8][3], double lower,
  double upper, double plane, std::vector<float>& positions, std::vector<float>& boxCoords)
{
  const double* n = t.Normal;
  double offset[8];
  std::vector<Point> points;
  for (int i = 0; i < 8; ++i)
  {
    offset[i] = vtkMath::Dot(corners[i], n);
    if (offset[i] >= lower && offset[i] <= upper)
    {
      points.push_back({ corners[i][0], corners[i][1], corners[i][2] });
    }
  }
  // Where the box's 12 edges cross the slab's two planes.
  for (int a = 0; a < 8; ++a)
  {
    for (int bit : { 1, 2, 4 })
    {
      const int b = a | bit;
      if (b == a)
      {
        continue;
      }
      for (double level : { lower, upper })
      {
        if (std::isfinite(level) && (offset[a] - level) * (offset[b] - level) < 0.0)
        {
          const double s = (level - offset[a]) / (offset[b] - offset[a]);
          points.push_back({ corners[a][0] + s * (corners[b][0] - corners[a][0]),
            corners[a][1] + s * (corners[b][1] - corners[a][1]),
            corners[a][2] + s * (corners[b][2] - corners[a][2]) });
        }
      }
    }
  }
  return AppendProjectedHull(t, points, plane, positions, boxCoords);
}

std::vector<size_t> SliceStarts(vtkViewAlignedSliceGeometry* geometry)
{
  std::vector<size_t> start(static_cast<size_t>(geometry->GetNumberOfSlices()) + 1, 0);
  for (int slice = 0; slice < geometry->GetNumberOfSlices(); ++slice)
  {
    start[slice + 1] = start[slice] + 3 * (geometry->GetSliceNumberOfVertices(slice) - 2);
  }
  return start;
}

void FitSlicesToSlabs(vtkViewAlignedSliceGeometry* geometry, const ThickSlabTerms& thick,
  const double corners[8][3], double centreOffset, double spacing, double nearOffset,
  std::vector<float>& positions, std::vector<float>& boxCoords, std::vector<size_t>& start)
{
  std::vector<float> fittedPositions, fittedBox;
  std::vector<size_t> fittedStart(start.size(), 0);
  const double nearLimit = nearOffset - 1e-4 * spacing;
  for (int slice = 0; slice < geometry->GetNumberOfSlices(); ++slice)
  {
    const double d = geometry->GetSlicePlaneOffset(slice) - centreOffset;
    if (d > nearLimit)
    {
      // Cut by the near plane: kept as it was (the shader drops its fragments).
      fittedPositions.insert(fittedPositions.end(), positions.begin() + 3 * start[slice],
        positions.begin() + 3 * start[slice + 1]);
      fittedBox.insert(fittedBox.end(), boxCoords.begin() + 3 * start[slice],
        boxCoords.begin() + 3 * start[slice + 1]);
    }
    else
    {
      const double lower = d - 0.5 * spacing;
      const double upper =
        d + spacing > nearLimit ? std::numeric_limits<double>::infinity() : d + 0.5 * spacing;
      AppendSlabHull(thick, corners, lower, upper, d, fittedPositions, fittedBox);
    }
    fittedStart[slice + 1] = fittedPositions.size() / 3;
  }
  positions.swap(fittedPositions);
  boxCoords.swap(fittedBox);
  start.swap(fittedStart);
}

void FitModelToBox(
  const std::vector<float>& positions, const std::vector<float>& boxCoords, double modelToBox[3][4])
{
  // Normal equations of [x y z 1] -> box, the positions taken about their mean.
  const size_t n = positions.size() / 3;
  double mean[3] = { 0, 0, 0 };
  for (size_t i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      mean[c] += positions[3 * i + c] / static_cast<double>(n);
    }
  }
  double a[4][4] = { { 0 } }, b[4][3] = { { 0 } };
  for (size_t i = 0; i < n; ++i)
  {
    const double x[4] = { positions[3 * i] - mean[0], positions[3 * i + 1] - mean[1],
      positions[3 * i + 2] - mean[2], 1.0 };
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        a[r][c] += x[r] * x[c];
      }
      for (int o = 0; o < 3; ++o)
      {
        b[r][o] += x[r] * boxCoords[3 * i + o];
      }
    }
  }
  // Gauss-Jordan with partial pivoting (the system is symmetric positive definite for vertices
  // of two or more quads).
  for (int col = 0; col < 4; ++col)
  {
    int pivot = col;
    for (int r = col + 1; r < 4; ++r)
    {
      pivot = std::fabs(a[r][col]) > std::fabs(a[pivot][col]) ? r : pivot;
    }
    std::swap(a[col], a[pivot]);
    std::swap(b[col], b[pivot]);
    const double d = a[col][col];
    assert(d != 0.0 && "the vertices span the space");
    for (int r = 0; r < 4; ++r)
    {
      if (r == col)
      {
        continue;
      }
      const double f = a[r][col] / d;
      for (int c = 0; c < 4; ++c)
      {
        a[r][c] -= f * a[col][c];
      }
      for (int o = 0; o < 3; ++o)
      {
        b[r][o] -= f * b[col][o];
      }
    }
  }
  for (int o = 0; o < 3; ++o)
  {
    double shift = b[3][o] / a[3][3];
    for (int c = 0; c < 3; ++c)
    {
      modelToBox[o][c] = b[c][o] / a[c][c];
      shift -= modelToBox[o][c] * mean[c];
    }
    modelToBox[o][3] = shift;
  }
}

int ThickenStack(const ThickSlabTerms& t, const std::vector<StackQuad>& quads,
  std::vector<float>& positions, std::vector<float>& boxCoords, std::vector<float>& planes,
  std::vector<float>& slabs)
{
  const double eyeOffset = vtkMath::Dot(t.Eye, t.Normal);
  std::vector<float> outPositions, outBox, outPlanes;
  slabs.clear();
  int polygons = 0;
  for (size_t first = 0; first < quads.size();)
  {
    // The group: consecutive lattice planes, all on one side of the eye (perspective).
    size_t last = first + 1;
    auto side = [&](const StackQuad& q)
    { return t.Parallel ? 1 : (q.Offset > eyeOffset) - (q.Offset < eyeOffset); };
    while (last < quads.size() && static_cast<int>(last - first) < t.Slabs &&
      std::llabs(quads[last].Lattice - quads[last - 1].Lattice) == 1 &&
      side(quads[last]) == side(quads[first]) && side(quads[first]) != 0)
    {
      ++last;
    }
    const StackQuad* lowest = &quads[first];
    const StackQuad* highest = &quads[first];
    for (size_t q = first; q < last; ++q)
    {
      lowest = quads[q].Offset < lowest->Offset ? &quads[q] : lowest;
      highest = quads[q].Offset > highest->Offset ? &quads[q] : highest;
    }
    const int count = static_cast<int>(last - first);
    size_t added = 0;
    float groupPlanes[3] = { 0, 0, 0 };
    if (count > 1)
    {
      // Onto the back-most (first drawn) quad's plane; plane coordinates from the lowest quad.
      const size_t begin = quads[first].First, end = quads[last - 1].Last;
      added = AppendThickPolygon(t, positions, std::min(begin, end), std::max(begin, end),
        quads[first].Offset, outPositions, outBox);
      groupPlanes[0] = static_cast<float>(lowest->Position);
      groupPlanes[1] = static_cast<float>(
        (highest->Position - lowest->Position) / (count - 1)); // per spacing up the offsets
    }
    if (added == 0)
    {
      // One quad, or a degenerate hull: the quads as they are.
      for (size_t q = first; q < last; ++q)
      {
        const StackQuad& quad = quads[q];
        outPositions.insert(outPositions.end(), positions.begin() + 3 * quad.First,
          positions.begin() + 3 * quad.Last);
        outBox.insert(
          outBox.end(), boxCoords.begin() + 3 * quad.First, boxCoords.begin() + 3 * quad.Last);
        outPlanes.insert(
          outPlanes.end(), planes.begin() + 3 * quad.First, planes.begin() + 3 * quad.Last);
        for (size_t v = quad.First; v < quad.Last; ++v)
        {
          slabs.push_back(static_cast<float>(quad.Offset));
          slabs.push_back(-1.0f); // a quad of its own: its planes as the geometry gave them
        }
        ++polygons;
      }
    }
    else
    {
      for (size_t v = 0; v < added; ++v)
      {
        outPlanes.insert(outPlanes.end(), groupPlanes, groupPlanes + 3);
        slabs.push_back(static_cast<float>(lowest->Offset));
        slabs.push_back(static_cast<float>(count));
      }
      ++polygons;
    }
    first = last;
  }
  positions.swap(outPositions);
  boxCoords.swap(outBox);
  planes.swap(outPlanes);
  return polygons;
}

ThickSlabTerms CameraThickSlabTerms(
  vtkCamera* camera, const double centre[3], const double normal[3], int slabs)
{
  ThickSlabTerms t;
  t.Slabs = slabs;
  t.Parallel = camera->GetParallelProjection() != 0;
  double eye[3];
  camera->GetPosition(eye);
  camera->GetDirectionOfProjection(t.Direction);
  for (int c = 0; c < 3; ++c)
  {
    t.Eye[c] = eye[c] - centre[c];
    t.Normal[c] = normal[c];
  }
  vtkMath::Normalize(t.Normal);
  return t;
}

//------------------------------------------------------------------------------
// The view-aligned slices' thick-slab terms: the camera's rays, up to f.SlabsPerPolygon slices a
// polygon, and the map from model positions to the slicing box's coordinates.
ThickSlabTerms SlicingThickTerms(vtkCamera* camera, const SliceFrame& f, const double normal[3])
{
  ThickSlabTerms thick =
    CameraThickSlabTerms(camera, f.Centre, normal, std::max(1, f.SlabsPerPolygon));
  vtkNew<vtkMatrix4x4> worldToIndex;
  vtkMatrix4x4::Invert(f.IndexToWorld, worldToIndex);
  const double* slicingBox = f.SlicingBox;
  for (int r = 0; r < 3; ++r)
  {
    const double width = slicingBox[2 * r + 1] - slicingBox[2 * r];
    double shift = worldToIndex->GetElement(r, 3) - slicingBox[2 * r];
    for (int c = 0; c < 3; ++c)
    {
      thick.ModelToBox[r][c] = worldToIndex->GetElement(r, c) / width;
      shift += worldToIndex->GetElement(r, c) * f.Centre[c];
    }
    thick.ModelToBox[r][3] = shift / width;
  }
  return thick;
}

//------------------------------------------------------------------------------
// A stack pass's quads regrouped into thick polygons of up to f.SlabsPerPolygon quads.
void ThickenStackPass(vtkCamera* camera, const vtkAxisAlignedSliceGeometry& geometry,
  const SliceFrame& f, SliceFrame::Pass& pass)
{
  ThickSlabTerms thick = CameraThickSlabTerms(camera, f.Centre, pass.Normal, f.SlabsPerPolygon);
  FitModelToBox(pass.Positions, pass.BoxCoords, thick.ModelToBox);
  std::vector<StackQuad> quads(static_cast<size_t>(geometry.GetNumberOfQuads()));
  size_t at = 0;
  for (int q = 0; q < geometry.GetNumberOfQuads(); ++q)
  {
    StackQuad& quad = quads[q];
    quad.First = at;
    at += 3 * static_cast<size_t>(geometry.GetQuadNumberOfVertices(q) - 2);
    quad.Last = at;
    quad.Lattice = geometry.GetQuadLatticeIndex(q);
    quad.Position = geometry.GetQuadPosition(q);
    const double* x = geometry.GetPositions() + 3 * geometry.GetQuadVertexOffset(q);
    quad.Offset = (x[0] - f.Centre[0]) * thick.Normal[0] + (x[1] - f.Centre[1]) * thick.Normal[1] +
      (x[2] - f.Centre[2]) * thick.Normal[2];
  }
  pass.Polygons =
    ThickenStack(thick, quads, pass.Positions, pass.BoxCoords, pass.Planes, pass.Slabs);
  pass.SlabsPerPolygon = thick.Slabs;
}
}
