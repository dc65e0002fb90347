#include "vtkRegionOfInterestSurface.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <map>
#include <utility>

vtkStandardNewMacro(vtkRegionOfInterestSurface);

namespace
{
const double kSlack = 1e-10; // barycentric slack of the line-triangle test

double Det3(const double a[3], const double b[3], const double c[3])
{
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
    a[2] * (b[0] * c[1] - b[1] * c[0]);
}

// Points that coincide exactly become one (separate tetrahedra, a surface's seams): each
// point's index in `unique`. False (with an error on `self`) at a point that is not finite.
bool MergePoints(vtkObject* self, vtkPoints* points, vtkIdType numberOfPoints,
  std::vector<vtkIdType>& merged, std::vector<std::array<double, 3>>& unique)
{
  std::map<std::array<double, 3>, vtkIdType> index;
  for (vtkIdType i = 0; i < numberOfPoints; ++i)
  {
    std::array<double, 3> p;
    points->GetPoint(i, p.data());
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    {
      vtkErrorWithObjectMacro(self,
        "Point " << i << " of the region is not finite (" << p[0] << ", " << p[1] << ", " << p[2]
                 << ")");
      return false;
    }
    auto it = index.emplace(p, static_cast<vtkIdType>(unique.size())).first;
    if (it->second == static_cast<vtkIdType>(unique.size()))
    {
      unique.push_back(p);
    }
    merged[static_cast<size_t>(i)] = it->second;
  }
  return true;
}

// A grid of tetrahedra's boundary: its faces used once (wound outwards), and the tetrahedra's
// volume added to `volume`. False (with an error on `self`) at a cell that is not a tetrahedron.
bool TetrahedraBoundary(vtkObject* self, vtkUnstructuredGrid* grid,
  const std::vector<vtkIdType>& merged, const std::vector<std::array<double, 3>>& unique,
  std::vector<std::array<vtkIdType, 3>>& triangles, double& volume)
{
  vtkNew<vtkIdList> ids;
  // Faces by their sorted corners: used once, a boundary face (wound outwards).
  std::map<std::array<vtkIdType, 3>, std::pair<int, std::array<vtkIdType, 3>>> faces;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      vtkErrorWithObjectMacro(self,
        "Cell " << c << " of the region has type " << grid->GetCellType(c) << ", not VTK_TETRA ("
                << VTK_TETRA << "): tetrahedralize it first (vtkDataSetTriangleFilter)");
      return false;
    }
    grid->GetCellPoints(c, ids);
    assert(ids->GetNumberOfIds() == 4 && "a VTK_TETRA has four points");
    vtkIdType v[4];
    for (int k = 0; k < 4; ++k)
    {
      v[k] = merged[static_cast<size_t>(ids->GetId(k))];
    }
    const double* p[4] = { unique[v[0]].data(), unique[v[1]].data(), unique[v[2]].data(),
      unique[v[3]].data() };
    double e[3][3];
    for (int k = 0; k < 3; ++k)
    {
      for (int a = 0; a < 3; ++a)
      {
        e[k][a] = p[k + 1][a] - p[0][a];
      }
    }
    const double det = Det3(e[0], e[1], e[2]);
    volume += std::abs(det) / 6.0;
    // Face opposite corner k, wound so that its normal points away from corner k.
    static const int opposite[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
    for (const auto& o : opposite)
    {
      std::array<vtkIdType, 3> face = { v[o[0]], v[o[1]], v[o[2]] };
      if (det < 0.0)
      {
        std::swap(face[1], face[2]);
      }
      std::array<vtkIdType, 3> key = face;
      std::sort(key.begin(), key.end());
      auto& entry = faces[key];
      ++entry.first;
      entry.second = face;
    }
  }
  for (const auto& f : faces)
  {
    if (f.second.first == 1)
    {
      triangles.push_back(f.second.second);
    }
  }
  return true;
}

// Whether point q lies strictly inside the tetrahedron of corners p (barycentric coordinates all
// above a relative slack).
bool InsideTetrahedron(const double* const p[4], const double q[3])
{
  double e[3][3], r[3];
  for (int a = 0; a < 3; ++a)
  {
    for (int k = 0; k < 3; ++k)
    {
      e[k][a] = p[k + 1][a] - p[0][a];
    }
    r[a] = q[a] - p[0][a];
  }
  const double det = Det3(e[0], e[1], e[2]);
  if (det == 0.0)
  {
    return false;
  }
  const double l1 = Det3(r, e[1], e[2]) / det, l2 = Det3(e[0], r, e[2]) / det,
               l3 = Det3(e[0], e[1], r) / det;
  const double slack = 1e-9;
  return l1 > slack && l2 > slack && l3 > slack && 1.0 - l1 - l2 - l3 > slack;
}

// The region is the union of the tetrahedra, and a line's crossings of the boundary bound it
// only if the tetrahedra conform: a boundary face with another tetrahedron just beyond it (two
// blocks tetrahedralized apart, meeting at a face split two ways: a T-junction; or tetrahedra
// that overlap) would count a crossing inside the union. Each boundary face is probed a
// millionth of its size outside its centre; false (with an error naming the face and the
// tetrahedron) where that point lies inside one. Tetrahedra are binned on a grid by their
// bounds, so a probe meets only those near it.
bool TetrahedraConform(vtkObject* self, vtkUnstructuredGrid* grid,
  const std::vector<vtkIdType>& merged, const std::vector<std::array<double, 3>>& unique,
  const std::vector<std::array<vtkIdType, 3>>& triangles)
{
  const vtkIdType cells = grid->GetNumberOfCells();
  std::vector<std::array<vtkIdType, 4>> tets(static_cast<size_t>(cells));
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < cells; ++c)
  {
    grid->GetCellPoints(c, ids);
    for (int k = 0; k < 4; ++k)
    {
      tets[c][k] = merged[static_cast<size_t>(ids->GetId(k))];
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], unique[tets[c][k]][a]);
        hi[a] = std::max(hi[a], unique[tets[c][k]][a]);
      }
    }
  }
  const int n = std::max(1, std::min(64, static_cast<int>(std::cbrt(static_cast<double>(cells)))));
  auto bin = [&](double x, int a)
  {
    const double w = hi[a] - lo[a];
    const int i = w > 0.0 ? static_cast<int>((x - lo[a]) / w * n) : 0;
    return std::max(0, std::min(n - 1, i));
  };
  std::vector<std::vector<vtkIdType>> bins(static_cast<size_t>(n) * n * n);
  for (vtkIdType c = 0; c < cells; ++c)
  {
    int b0[3], b1[3];
    for (int a = 0; a < 3; ++a)
    {
      double tl = VTK_DOUBLE_MAX, th = -VTK_DOUBLE_MAX;
      for (int k = 0; k < 4; ++k)
      {
        tl = std::min(tl, unique[tets[c][k]][a]);
        th = std::max(th, unique[tets[c][k]][a]);
      }
      b0[a] = bin(tl, a);
      b1[a] = bin(th, a);
    }
    for (int i = b0[0]; i <= b1[0]; ++i)
      for (int j = b0[1]; j <= b1[1]; ++j)
        for (int k = b0[2]; k <= b1[2]; ++k)
          bins[(static_cast<size_t>(k) * n + j) * n + i].push_back(c);
  }
  for (const auto& t : triangles)
  {
    const double* a = unique[t[0]].data();
    const double* b = unique[t[1]].data();
    const double* c = unique[t[2]].data();
    double u[3], v[3], normal[3], q[3];
    double size = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      u[k] = b[k] - a[k];
      v[k] = c[k] - a[k];
      size = std::max(size, std::max(std::abs(u[k]), std::abs(v[k])));
    }
    normal[0] = u[1] * v[2] - u[2] * v[1];
    normal[1] = u[2] * v[0] - u[0] * v[2];
    normal[2] = u[0] * v[1] - u[1] * v[0];
    const double length =
      std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    if (!(length > 0.0))
    {
      continue; // a flat face: a flat tetrahedron adds nothing
    }
    for (int k = 0; k < 3; ++k)
    {
      q[k] = (a[k] + b[k] + c[k]) / 3.0 + 1e-6 * size * normal[k] / length;
    }
    for (vtkIdType other :
      bins[(static_cast<size_t>(bin(q[2], 2)) * n + bin(q[1], 1)) * n + bin(q[0], 0)])
    {
      const double* p[4] = { unique[tets[other][0]].data(), unique[tets[other][1]].data(),
        unique[tets[other][2]].data(), unique[tets[other][3]].data() };
      if (InsideTetrahedron(p, q))
      {
        vtkErrorWithObjectMacro(self,
          "The region's tetrahedra do not conform: the boundary face ("
            << a[0] << ", " << a[1] << ", " << a[2] << ") (" << b[0] << ", " << b[1] << ", " << b[2]
            << ") (" << c[0] << ", " << c[1] << ", " << c[2] << ") has tetrahedron " << other
            << " just beyond it, as where blocks tetrahedralized apart meet at faces split "
            << "differently, or where tetrahedra overlap; tetrahedralize the region as one "
            << "(vtkDataSetTriangleFilter on the whole) or give it as a closed surface");
        return false;
      }
    }
  }
  return true;
}

// A surface's polygons fanned and strips split (alternate windings kept consistent), and the
// volume they enclose into `volume`. False (with an error on `self`) when it has none.
bool SurfaceTriangles(vtkObject* self, vtkPolyData* surface, const std::vector<vtkIdType>& merged,
  const std::vector<std::array<double, 3>>& unique,
  std::vector<std::array<vtkIdType, 3>>& triangles, double& volume)
{
  // Polygons fanned, strips split (alternate windings kept consistent).
  auto addCells = [&](vtkCellArray* cells, bool strips)
  {
    if (!cells)
    {
      return;
    }
    vtkIdType n = 0;
    const vtkIdType* pts = nullptr;
    for (cells->InitTraversal(); cells->GetNextCell(n, pts);)
    {
      for (vtkIdType k = 2; k < n; ++k)
      {
        std::array<vtkIdType, 3> t = { merged[static_cast<size_t>(pts[strips ? k - 2 : 0])],
          merged[static_cast<size_t>(pts[k - 1])], merged[static_cast<size_t>(pts[k])] };
        if (strips && (k % 2) == 1)
        {
          std::swap(t[1], t[2]);
        }
        triangles.push_back(t);
      }
    }
  };
  addCells(surface->GetPolys(), false);
  addCells(surface->GetStrips(), true);
  if (triangles.empty())
  {
    vtkErrorWithObjectMacro(self,
      "The region's surface has no polygons (" << surface->GetNumberOfCells()
                                               << " cells, none a polygon or strip)");
    return false;
  }
  double signedVolume = 0.0;
  for (const auto& t : triangles)
  {
    signedVolume += Det3(unique[t[0]].data(), unique[t[1]].data(), unique[t[2]].data()) / 6.0;
  }
  volume = std::abs(signedVolume);
  return true;
}

// Closed: every edge used an even number of times (zero-area triangles take part too). False
// (with an error on `self`) at the first edge that is not.
bool IsClosed(vtkObject* self, const std::vector<std::array<vtkIdType, 3>>& triangles,
  const std::vector<std::array<double, 3>>& unique)
{
  std::map<std::pair<vtkIdType, vtkIdType>, int> edges;
  for (const auto& t : triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType a = t[k], b = t[(k + 1) % 3];
      ++edges[std::make_pair(std::min(a, b), std::max(a, b))];
    }
  }
  for (const auto& e : edges)
  {
    if (e.second % 2 != 0)
    {
      const auto& a = unique[e.first.first];
      const auto& b = unique[e.first.second];
      vtkErrorWithObjectMacro(self,
        "The region's boundary is not closed: the edge from ("
          << a[0] << ", " << a[1] << ", " << a[2] << ") to (" << b[0] << ", " << b[1] << ", "
          << b[2] << ") is used by " << e.second << " triangle" << (e.second == 1 ? "" : "s"));
      return false;
    }
  }
  return true;
}
}

//------------------------------------------------------------------------------
vtkRegionOfInterestSurface::vtkRegionOfInterestSurface() = default;
vtkRegionOfInterestSurface::~vtkRegionOfInterestSurface() = default;

//------------------------------------------------------------------------------
vtkCxxSetSmartPointerMacro(vtkRegionOfInterestSurface, Region, vtkDataSet);

vtkDataSet* vtkRegionOfInterestSurface::GetRegion() const
{
  return this->Region;
}

vtkIdType vtkRegionOfInterestSurface::GetNumberOfTriangles() const
{
  return static_cast<vtkIdType>(this->Corners.size() / 9);
}

const double* vtkRegionOfInterestSurface::GetTriangleCorners() const
{
  return this->Corners.data();
}

//------------------------------------------------------------------------------
bool vtkRegionOfInterestSurface::Update()
{
  vtkDataSet* region = this->Region;
  const vtkMTimeType t = std::max(this->GetMTime(), region ? region->GetMTime() : 0);
  if (region && region == this->BuiltRegion && t <= this->BuiltTime && !this->Corners.empty())
  {
    return true;
  }
  this->Corners.clear();
  this->BuiltRegion = nullptr;
  this->EnclosedVolume = 0.0;
  const bool ok = this->Build();
  ++this->BuildCount;
  if (!ok)
  {
    this->Corners.clear();
    this->EnclosedVolume = 0.0;
  }
  else
  {
    this->BuiltRegion = region;
    this->BuiltTime = t;
  }
  double* b = this->Bounds;
  b[0] = b[2] = b[4] = 1.0;
  b[1] = b[3] = b[5] = -1.0;
  for (size_t i = 0; i < this->Corners.size(); i += 3)
  {
    for (int a = 0; a < 3; ++a)
    {
      const double v = this->Corners[i + a];
      if (i == 0)
      {
        b[2 * a] = b[2 * a + 1] = v;
      }
      b[2 * a] = std::min(b[2 * a], v);
      b[2 * a + 1] = std::max(b[2 * a + 1], v);
    }
  }
  return ok;
}

//------------------------------------------------------------------------------
bool vtkRegionOfInterestSurface::Build()
{
  vtkDataSet* region = this->Region;
  if (!region)
  {
    vtkErrorMacro("No region: SetRegion() a vtkUnstructuredGrid of tetrahedra or a closed "
                  "vtkPolyData");
    return false;
  }
  auto* grid = vtkUnstructuredGrid::SafeDownCast(region);
  auto* surface = vtkPolyData::SafeDownCast(region);
  if (!grid && !surface)
  {
    vtkErrorMacro("The region is a " << region->GetClassName()
                                     << "; it must be a vtkUnstructuredGrid of tetrahedra or a "
                                        "closed vtkPolyData");
    return false;
  }
  vtkPoints* points = grid ? grid->GetPoints() : surface->GetPoints();
  const vtkIdType numberOfPoints = points ? points->GetNumberOfPoints() : 0;
  // Points that coincide exactly become one (separate tetrahedra, a surface's seams).
  std::vector<vtkIdType> merged(static_cast<size_t>(numberOfPoints));
  std::vector<std::array<double, 3>> unique;
  if (!MergePoints(this, points, numberOfPoints, merged, unique))
  {
    return false;
  }
  std::vector<std::array<vtkIdType, 3>> triangles;
  double volume = 0.0;
  if (grid ? !TetrahedraBoundary(this, grid, merged, unique, triangles, volume)
           : !SurfaceTriangles(this, surface, merged, unique, triangles, volume))
  {
    return false;
  }
  if (!IsClosed(this, triangles, unique) ||
    (grid && !TetrahedraConform(this, grid, merged, unique, triangles)))
  {
    return false;
  }
  if (triangles.empty())
  {
    vtkErrorMacro("The region is empty (no tetrahedra)");
    return false;
  }
  this->Corners.reserve(9 * triangles.size());
  for (const auto& t : triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      this->Corners.insert(this->Corners.end(), unique[t[k]].begin(), unique[t[k]].end());
    }
  }
  this->EnclosedVolume = volume;
  return true;
}

//------------------------------------------------------------------------------
void vtkRegionOfInterestSurface::GetCrossings(
  const double origin[3], const double direction[3], std::vector<double>& t) const
{
  t.clear();
  // (t, facing) of every triangle the line meets; thread-safe (the reference integrator's rows
  // run in parallel).
  thread_local std::vector<std::pair<double, bool>> hits;
  hits.clear();
  const double* c = this->Corners.data();
  const size_t n = this->Corners.size() / 9;
  for (size_t i = 0; i < n; ++i, c += 9)
  {
    // Moller-Trumbore: origin + t d = p0 + u e1 + v e2.
    const double e1[3] = { c[3] - c[0], c[4] - c[1], c[5] - c[2] };
    const double e2[3] = { c[6] - c[0], c[7] - c[1], c[8] - c[2] };
    const double p[3] = { direction[1] * e2[2] - direction[2] * e2[1],
      direction[2] * e2[0] - direction[0] * e2[2], direction[0] * e2[1] - direction[1] * e2[0] };
    const double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (det == 0.0)
    {
      continue; // the line lies in the triangle's plane: it does not cross there
    }
    const double inv = 1.0 / det;
    const double s[3] = { origin[0] - c[0], origin[1] - c[1], origin[2] - c[2] };
    // Barycentric coordinates with a little slack: a line through an edge must meet at least one
    // of the two triangles there whatever the rounding (duplicates are merged below).
    const double u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) * inv;
    if (u < -kSlack || u > 1.0 + kSlack)
    {
      continue;
    }
    const double q[3] = { s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2],
      s[0] * e1[1] - s[1] * e1[0] };
    const double v = (direction[0] * q[0] + direction[1] * q[1] + direction[2] * q[2]) * inv;
    if (v < -kSlack || u + v > 1.0 + kSlack)
    {
      continue;
    }
    hits.emplace_back((e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) * inv, det > 0.0);
  }
  std::sort(hits.begin(), hits.end());
  // A line through an edge or a corner meets every triangle there: one crossing where they face
  // the same way (the boundary's triangles are wound consistently), two where they face
  // opposite ways (the line grazes the boundary: in and out at once).
  const double* b = this->Bounds;
  const double scale = std::abs(b[1] - b[0]) + std::abs(b[3] - b[2]) + std::abs(b[5] - b[4]);
  const double dn = std::sqrt(
    direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
  const double eps = 1e-8 *
    (scale + std::abs(origin[0]) + std::abs(origin[1]) + std::abs(origin[2])) /
    (dn > 0.0 ? dn : 1.0);
  for (size_t i = 0; i < hits.size(); ++i)
  {
    bool duplicate = false;
    for (size_t j = i; j-- > 0 && hits[i].first - hits[j].first <= eps;)
    {
      duplicate = duplicate || hits[j].second == hits[i].second;
    }
    if (!duplicate)
    {
      t.push_back(hits[i].first);
    }
  }
}

int vtkRegionOfInterestSurface::GetCrossings(
  const double origin[3], const double direction[3], vtkDoubleArray* t) const
{
  std::vector<double> crossings;
  this->GetCrossings(origin, direction, crossings);
  if (t)
  {
    t->SetNumberOfComponents(1);
    t->SetNumberOfTuples(static_cast<vtkIdType>(crossings.size()));
    std::copy(crossings.begin(), crossings.end(), t->GetPointer(0));
  }
  return static_cast<int>(crossings.size());
}

//------------------------------------------------------------------------------
void vtkRegionOfInterestSurface::GetIntervals(const double origin[3], const double direction[3],
  double tmin, double tmax, std::vector<double>& intervals) const
{
  std::vector<double> crossings;
  this->GetCrossings(origin, direction, crossings);
  intervals.clear();
  // An odd count (a line through an edge counted on both sides) leaves the last one unpaired.
  for (size_t k = 0; k + 1 < crossings.size(); k += 2)
  {
    const double a = std::max(tmin, crossings[k]);
    const double b = std::min(tmax, crossings[k + 1]);
    if (a < b)
    {
      intervals.push_back(a);
      intervals.push_back(b);
    }
  }
}

int vtkRegionOfInterestSurface::GetIntervals(const double origin[3], const double direction[3],
  double tmin, double tmax, vtkDoubleArray* intervals) const
{
  std::vector<double> pairs;
  this->GetIntervals(origin, direction, tmin, tmax, pairs);
  if (intervals)
  {
    intervals->SetNumberOfComponents(2);
    intervals->SetNumberOfTuples(static_cast<vtkIdType>(pairs.size() / 2));
    std::copy(pairs.begin(), pairs.end(), intervals->GetPointer(0));
  }
  return static_cast<int>(pairs.size() / 2);
}

//------------------------------------------------------------------------------
bool vtkRegionOfInterestSurface::IsInside(const double p[3]) const
{
  // A direction unlikely to run along an edge of a user's mesh.
  const double d[3] = { 0.5403023058681398, 0.6967067093471654, 0.4717351256396085 };
  std::vector<double> crossings;
  this->GetCrossings(p, d, crossings);
  const auto ahead =
    std::count_if(crossings.begin(), crossings.end(), [](double t) { return t > 0.0; });
  return (ahead % 2) == 1;
}

//------------------------------------------------------------------------------
void vtkRegionOfInterestSurface::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Region: " << static_cast<void*>(this->Region.GetPointer()) << "\n";
  os << indent << "Triangles: " << this->GetNumberOfTriangles() << "\n";
  os << indent << "EnclosedVolume: " << this->EnclosedVolume << "\n";
}
