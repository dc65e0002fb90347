#include "vtkTetrahedralSliceGeometry.h"

#include "vtkCellType.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkSliceGeometryPrivate.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cassert>
#include <cmath>

vtkStandardNewMacro(vtkTetrahedralSliceGeometry);

namespace
{
using vtkSliceGeometryPrivate::AppendFan;
using vtkSliceGeometryPrivate::Cross;
using vtkSliceGeometryPrivate::Dot;
using vtkSliceGeometryPrivate::Normalize;
using vtkSliceGeometryPrivate::Sub;
using vtkSliceGeometryPrivate::Vec3;
}

vtkTetrahedralSliceGeometry::vtkTetrahedralSliceGeometry() = default;
vtkTetrahedralSliceGeometry::~vtkTetrahedralSliceGeometry() = default;

void vtkTetrahedralSliceGeometry::SetInputData(vtkUnstructuredGrid* grid)
{
  if (this->Input != grid)
  {
    this->Input = grid;
    this->Modified();
  }
}

vtkUnstructuredGrid* vtkTetrahedralSliceGeometry::GetInput() const
{
  return this->Input;
}

vtkMTimeType vtkTetrahedralSliceGeometry::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->Input)
  {
    t = std::max(t, this->Input->GetMTime());
  }
  return t;
}

void vtkTetrahedralSliceGeometry::ClearOutput()
{
  this->Superclass::ClearOutput();
  this->Slices.clear();
  this->TriangleIndices.clear();
  this->NumberOfPolygons = 0;
}

// The state of one Compute(): the checked settings, each tetrahedron's vertices and offsets
// along n, and the tetrahedra each plane may cut.
struct vtkTetrahedralSliceGeometry::Setup
{
  bool Empty = false; // no cells, no points, or flat tetrahedra only: no slices
  double H = 1.0;     // SliceSpacing
  Vec3 N;
  double WorldToBox[16]; // world to normalized box coordinates, for the texture coordinates
  double BoxScale[3];
  struct Tet
  {
    Vec3 P[4];
    double S[4];
    long long First, Last; // lattice indices of the planes that may cut it
  };
  std::vector<Tet> Tets;
  long long KMin = 0, KMax = -1;
  std::vector<std::vector<vtkIdType>> ByPlane; // back to front, from plane KMin
  double MinimumArea = 0.0;
};

bool vtkTetrahedralSliceGeometry::Compute()
{
  this->ClearOutput();
  Setup s;
  if (!this->CheckInputs(s))
  {
    return false;
  }
  if (s.Empty)
  {
    return true; // an empty region: no slices
  }
  if (!this->CollectTetrahedra(s))
  {
    return false;
  }
  for (size_t p = 0; p < s.ByPlane.size(); ++p)
  {
    this->CutPlane(s, p);
  }
  return true;
}

bool vtkTetrahedralSliceGeometry::CheckInputs(Setup& s)
{
  if (!this->Input)
  {
    vtkErrorMacro("No input: SetInputData() a grid of tetrahedra");
    return false;
  }
  const double h = this->SliceSpacing;
  if (!(h > 0.0) || !std::isfinite(h))
  {
    vtkErrorMacro("SliceSpacing must be > 0 (it is " << h << ")");
    return false;
  }
  s.H = h;
  if (!Normalize(this->SliceNormal, s.N))
  {
    vtkErrorMacro("SliceNormal (" << this->SliceNormal[0] << ", " << this->SliceNormal[1] << ", "
                                  << this->SliceNormal[2] << ") has no direction");
    return false;
  }
  // World to normalized box coordinates, for the texture coordinates.
  double* worldToBox = s.WorldToBox;
  vtkMatrix4x4::Identity(worldToBox);
  if (this->BoxToWorldMatrix)
  {
    if (std::abs(this->BoxToWorldMatrix->Determinant()) < 1e-300)
    {
      vtkErrorMacro("BoxToWorldMatrix is singular");
      return false;
    }
    vtkMatrix4x4::Invert(*this->BoxToWorldMatrix->Element, worldToBox);
  }
  const double* b = this->BoxBounds;
  for (int a = 0; a < 3; ++a)
  {
    const double extent = b[2 * a + 1] - b[2 * a];
    s.BoxScale[a] = extent > 0.0 ? 1.0 / extent : 0.0;
  }

  vtkUnstructuredGrid* grid = this->Input;
  const vtkIdType cells = grid->GetNumberOfCells();
  for (vtkIdType c = 0; c < cells; ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      vtkErrorMacro("Cell " << c << " of the region has type " << grid->GetCellType(c)
                            << ", not VTK_TETRA (" << VTK_TETRA
                            << "): tetrahedralize it first (vtkDataSetTriangleFilter)");
      return false;
    }
  }
  s.Empty = cells == 0 || !grid->GetPoints(); // an empty region: no slices
  return true;
}

bool vtkTetrahedralSliceGeometry::CollectTetrahedra(Setup& s)
{
  vtkUnstructuredGrid* grid = this->Input;
  const vtkIdType cells = grid->GetNumberOfCells();
  vtkPoints* points = grid->GetPoints();
  const double h = s.H;
  const Vec3& n = s.N;
  // Each tetrahedron's vertices and their offsets along n; the planes strictly inside the
  // region's range of offsets.
  std::vector<Setup::Tet>& tets = s.Tets;
  tets.resize(static_cast<size_t>(cells));
  long long& kMin = s.KMin;
  long long& kMax = s.KMax;
  for (vtkIdType c = 0; c < cells; ++c)
  {
    const vtkIdType* ids = nullptr;
    vtkIdType count = 0;
    grid->GetCellPoints(c, count, ids);
    assert(count == 4 && "a VTK_TETRA has four points");
    Setup::Tet& tet = tets[c];
    double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
    for (int v = 0; v < 4; ++v)
    {
      points->GetPoint(ids[v], tet.P[v].data());
      tet.S[v] = Dot(tet.P[v], n);
      lo = std::min(lo, tet.S[v]);
      hi = std::max(hi, tet.S[v]);
    }
    // Plane k cuts where some vertex is behind it (s < k h) and some in front (s >= k h):
    // lo < k h <= hi.
    tet.First = static_cast<long long>(std::floor(lo / h)) + 1;
    tet.Last = static_cast<long long>(std::floor(hi / h));
    if (tet.First <= tet.Last)
    {
      kMin = kMax < kMin ? tet.First : std::min(kMin, tet.First);
      kMax = std::max(kMax, tet.Last);
    }
  }
  if (kMax < kMin)
  {
    return true; // flat tetrahedra only: no planes
  }
  if (kMax - kMin + 1 > this->MaximumNumberOfSlices)
  {
    vtkErrorMacro("The region would have " << (kMax - kMin + 1) << " slices at spacing " << h
                                           << ", above MaximumNumberOfSlices ("
                                           << this->MaximumNumberOfSlices << ")");
    return false;
  }

  // Bucket the (tetrahedron, plane) pairs by plane, back to front.
  const size_t planes = static_cast<size_t>(kMax - kMin + 1);
  std::vector<std::vector<vtkIdType>>& byPlane = s.ByPlane;
  byPlane.resize(planes);
  for (vtkIdType c = 0; c < cells; ++c)
  {
    for (long long k = tets[c].First; k <= tets[c].Last; ++k)
    {
      byPlane[static_cast<size_t>(k - kMin)].push_back(c);
    }
  }
  // The polygon's area below which it is dropped: relative to the region's size.
  double scale = 0.0;
  for (const Setup::Tet& tet : tets)
  {
    for (int v = 1; v < 4; ++v)
    {
      const Vec3 e = Sub(tet.P[v], tet.P[0]);
      scale = std::max(scale, Dot(e, e));
    }
  }
  s.MinimumArea = 1e-24 * scale;
  return true;
}

void vtkTetrahedralSliceGeometry::CutPlane(Setup& s, size_t p)
{
  const Vec3& n = s.N;
  const double* b = this->BoxBounds;
  const double minimumArea = s.MinimumArea;
  const double d = static_cast<double>(s.KMin + static_cast<long long>(p)) * s.H;
  Slice slice{ d, this->GetNumberOfTriangles(), 0, 0.0 };
  for (vtkIdType c : s.ByPlane[p])
  {
    const Setup::Tet& tet = s.Tets[c];
    int behind[4], front[4], nb = 0, nf = 0;
    for (int v = 0; v < 4; ++v)
    {
      if (tet.S[v] < d)
      {
        behind[nb++] = v;
      }
      else
      {
        front[nf++] = v;
      }
    }
    if (nb == 0 || nf == 0)
    {
      continue;
    }
    auto cut = [&](int i, int j)
    {
      const double f = (d - tet.S[i]) / (tet.S[j] - tet.S[i]);
      const Vec3& a = tet.P[i];
      const Vec3& e = tet.P[j];
      return Vec3{ a[0] + f * (e[0] - a[0]), a[1] + f * (e[1] - a[1]), a[2] + f * (e[2] - a[2]) };
    };
    Vec3 poly[4];
    int size = 0;
    if (nb == 1 || nf == 1)
    {
      // A triangle: the lone vertex's three edges.
      const int lone = nb == 1 ? behind[0] : front[0];
      const int* others = nb == 1 ? front : behind;
      for (int k = 0; k < 3; ++k)
      {
        poly[size++] = cut(lone, others[k]);
      }
    }
    else
    {
      // A quadrilateral: the edges b0-f0, b0-f1, b1-f1, b1-f0 in cycle order.
      poly[size++] = cut(behind[0], front[0]);
      poly[size++] = cut(behind[0], front[1]);
      poly[size++] = cut(behind[1], front[1]);
      poly[size++] = cut(behind[1], front[0]);
    }
    // Area (and winding) from the polygon's normal: counter-clockwise seen from +n.
    Vec3 normal = { 0.0, 0.0, 0.0 };
    for (int k = 1; k + 1 < size; ++k)
    {
      const Vec3 t = Cross(Sub(poly[k], poly[0]), Sub(poly[k + 1], poly[0]));
      normal = { normal[0] + t[0], normal[1] + t[1], normal[2] + t[2] };
    }
    const double twiceArea = Dot(normal, n);
    if (std::abs(twiceArea) <= 2.0 * minimumArea)
    {
      continue;
    }
    if (twiceArea < 0.0)
    {
      std::reverse(poly, poly + size);
    }
    slice.Area += 0.5 * std::abs(twiceArea);
    const vtkIdType first = this->GetNumberOfVertices();
    for (int k = 0; k < size; ++k)
    {
      double world[4] = { poly[k][0], poly[k][1], poly[k][2], 1.0 }, box[4];
      vtkMatrix4x4::MultiplyPoint(s.WorldToBox, world, box);
      for (int a = 0; a < 3; ++a)
      {
        this->Positions.push_back(poly[k][a]);
        this->TextureCoordinates.push_back((box[a] - b[2 * a]) * s.BoxScale[a]);
      }
    }
    AppendFan(this->TriangleIndices, first, size);
    ++this->NumberOfPolygons;
  }
  slice.NumberOfTriangles = this->GetNumberOfTriangles() - slice.FirstTriangle;
  if (slice.NumberOfTriangles > 0)
  {
    this->Slices.push_back(slice);
  }
}

const vtkTetrahedralSliceGeometry::Slice& vtkTetrahedralSliceGeometry::SliceAt(int slice) const
{
  assert(slice >= 0 && slice < static_cast<int>(this->Slices.size()));
  return this->Slices[slice];
}

void vtkTetrahedralSliceGeometry::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Input: " << this->Input.GetPointer() << "\n";
  os << indent << "SliceNormal: " << this->SliceNormal[0] << ", " << this->SliceNormal[1] << ", "
     << this->SliceNormal[2] << "\n";
  os << indent << "SliceSpacing: " << this->SliceSpacing << "\n";
  os << indent << "Slices: " << this->Slices.size() << ", polygons " << this->NumberOfPolygons
     << "\n";
}
