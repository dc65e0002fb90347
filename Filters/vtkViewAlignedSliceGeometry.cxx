#include "vtkViewAlignedSliceGeometry.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkSliceGeometryPrivate.h" // the shared clipping kernels

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <string>

vtkStandardNewMacro(vtkViewAlignedSliceGeometry);

namespace
{
// Tolerances, all relative to S, the sum of the (cropped) box's world edge lengths. Rounding of
// the computations below is a few 1e-16 S, so these leave three to six orders of margin.
constexpr double kOnPlaneTolerance = 1e-12; // a corner (or vertex) this close to a plane is on it
constexpr double kMergeTolerance = 1e-10;   // vertices this close, or this close to a line, merge
constexpr double kFlatTolerance = 1e-12;    // a box this thin along one of its axes is flat
// |det L| <= this * |c0| |c1| |c2| (c: the columns of L) is a singular matrix.
constexpr double kSingularTolerance = 1e-12;
// Lattice indices beyond 2^53 are no longer exact doubles.
constexpr double kMaximumLatticeIndex = 9007199254740992.0;

using namespace vtkSliceGeometryPrivate;

#ifndef NDEBUG
// Twice the signed area of a polygon about `normal` (for the winding assertion).
double TwiceSignedArea(const std::vector<Vertex>& polygon, const Vec3& normal)
{
  Vec3 sum = { 0.0, 0.0, 0.0 };
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i)
  {
    const Vec3 c = Cross(polygon[i].Offset, polygon[(i + 1) % n].Offset);
    sum = { sum[0] + c[0], sum[1] + c[1], sum[2] + c[2] };
  }
  return Dot(sum, normal);
}
#endif
}

// The state of one Compute(): the checked inputs, the lattice and the scratch polygons.
struct vtkViewAlignedSliceGeometry::Setup
{
  bool Empty = false; // nothing to slice (cropped away, flat): a success with no slices
  double Spacing = 0.0;
  Vec3 N;
  double M[16];
  Frame Map;
  Vec3 Column[3];
  double Det = 0.0;
  Vec3 Lo, Hi;
  Vec3 Edge[3];
  double Size = 0.0; // S
  std::vector<HalfSpace> HalfSpaces;
  double Tolerance = 0.0;
  double K0 = 0.0, R = 0.0, JFirst = 0.0, JLast = 0.0;
  Vertex Corner[8];
  double CornerOffset[8];
  Vec3 U, V;
  double MergeTolerance = 0.0;
  std::vector<Vertex> Polygon;
  std::vector<Vertex> Scratch;
  std::vector<std::pair<double, Vertex>> Sorted;
};

//------------------------------------------------------------------------------
vtkViewAlignedSliceGeometry::vtkViewAlignedSliceGeometry() = default;
vtkViewAlignedSliceGeometry::~vtkViewAlignedSliceGeometry() = default;

//------------------------------------------------------------------------------
void vtkViewAlignedSliceGeometry::SetCamera(vtkCamera* camera)
{
  if (!camera)
  {
    vtkErrorMacro(<< "SetCamera: the camera is null");
    return;
  }
  double dop[3], position[3], nearDistance;
  ReadCamera(camera, dop, position, nearDistance);
  this->SetSliceNormal(-dop[0], -dop[1], -dop[2]);
  this->SetNearPlaneOrigin(position[0] + nearDistance * dop[0], position[1] + nearDistance * dop[1],
    position[2] + nearDistance * dop[2]);
  this->SetNearPlaneNormal(dop);
  this->SetNearPlaneClipping(true);
}

//------------------------------------------------------------------------------
void vtkViewAlignedSliceGeometry::ClearOutput()
{
  this->Superclass::ClearOutput();
  this->Slices.clear();
}

//------------------------------------------------------------------------------
bool vtkViewAlignedSliceGeometry::Compute()
{
  this->ClearOutput();
  Setup s;
  if (!this->SetUpBox(s))
  {
    return false;
  }
  if (s.Empty)
  {
    return true;
  }
  if (!this->SetUpHalfSpaces(s) || !this->SetUpLattice(s))
  {
    return false;
  }
  const long long first = static_cast<long long>(s.JFirst);
  const long long last = static_cast<long long>(s.JLast);
  for (long long j = first; j <= last; ++j)
  {
    this->CutSlice(s, j);
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkViewAlignedSliceGeometry::SetUpBox(Setup& s)
{
  // The inputs, checked.
  const double spacing = this->SliceSpacing;
  if (!(std::isfinite(spacing) && spacing > 0.0))
  {
    vtkErrorMacro(<< "SliceSpacing must be finite and > 0, got " << spacing);
    return false;
  }
  s.Spacing = spacing;
  Vec3& n = s.N;
  if (!Normalize(this->SliceNormal, n))
  {
    vtkErrorMacro(<< "SliceNormal must be a finite, non-zero vector, got " << this->SliceNormal[0]
                  << " " << this->SliceNormal[1] << " " << this->SliceNormal[2]);
    return false;
  }
  if (!ReadBoxToWorldMatrix(
        this, this->BoxToWorldMatrix, kSingularTolerance, s.M, s.Map, s.Column, s.Det))
  {
    return false;
  }
  const Vec3* column = s.Column;

  const double* bounds = this->BoxBounds;
  if (!AllFinite(bounds, 6) || bounds[0] > bounds[1] || bounds[2] > bounds[3] ||
    bounds[4] > bounds[5])
  {
    vtkErrorMacro(<< "BoxBounds must be finite with min <= max on every axis, got " << bounds[0]
                  << " " << bounds[1] << " " << bounds[2] << " " << bounds[3] << " " << bounds[4]
                  << " " << bounds[5]);
    return false;
  }
  Vec3& lo = s.Lo;
  Vec3& hi = s.Hi;
  lo = { bounds[0], bounds[2], bounds[4] };
  hi = { bounds[1], bounds[3], bounds[5] };
  if (!this->CropBox(lo.data(), hi.data(), s.Empty))
  {
    return false;
  }
  if (s.Empty)
  {
    return true; // the cropping box misses the volume: nothing to slice
  }

  // The box's world edges; a flat box encloses no volume and has nothing to slice.
  Vec3* edge = s.Edge;
  double& size = s.Size; // S
  for (int a = 0; a < 3; ++a)
  {
    const double length = hi[a] - lo[a];
    edge[a] = { column[a][0] * length, column[a][1] * length, column[a][2] * length };
    size += Norm(edge[a]);
  }
  if (!std::isfinite(size))
  {
    vtkErrorMacro(<< "BoxBounds and BoxToWorldMatrix give a box of non-finite size");
    return false;
  }
  const double volume = std::fabs(Dot(edge[0], Cross(edge[1], edge[2])));
  for (int a = 0; a < 3; ++a)
  {
    const double face = Norm(Cross(edge[(a + 1) % 3], edge[(a + 2) % 3]));
    if (!(face > 0.0) || volume / face <= kFlatTolerance * size)
    {
      s.Empty = true;
      return true; // flat along axis a: no slices
    }
  }
  return true;
}

bool vtkViewAlignedSliceGeometry::SetUpHalfSpaces(Setup& s)
{
  Frame& frame = s.Map;
  const Vec3& lo = s.Lo;
  const Vec3& hi = s.Hi;
  frame.CentreBox = { 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]) };
  SetCentreWorld(frame, s.M);

  // The half-spaces to clip with: the clipping planes, then the near plane.
  if (!AppendClippingHalfSpaces(
        this, this->ClippingPlanes, frame, s.Size, kOnPlaneTolerance, s.HalfSpaces, nullptr))
  {
    return false;
  }
  if (this->NearPlaneClipping)
  {
    HalfSpace h;
    if (!MakeCheckedHalfSpace(this, frame, this->NearPlaneOrigin, this->NearPlaneNormal, s.Size,
          kOnPlaneTolerance, "The near plane", h))
    {
      return false;
    }
    s.HalfSpaces.push_back(h);
  }
  return true;
}

bool vtkViewAlignedSliceGeometry::SetUpLattice(Setup& s)
{
  const Frame& frame = s.Map;
  const Vec3& n = s.N;
  const Vec3* edge = s.Edge;
  const double spacing = s.Spacing;
  const double size = s.Size;
  // The lattice planes strictly inside the box's extent along n, centre.n +- h. Offsets are
  // taken from the lattice plane k0 nearest the centre: plane k0 + j lies at
  // Offset.n = j * spacing + r relative to the centre, r = k0 * spacing - centre.n.
  const double centreOffset = Dot(frame.CentreWorld, n);
  const double half =
    0.5 * (std::fabs(Dot(edge[0], n)) + std::fabs(Dot(edge[1], n)) + std::fabs(Dot(edge[2], n)));
  const double tolerance = kOnPlaneTolerance * size;
  s.Tolerance = tolerance;
  const double ratio = centreOffset / spacing;
  if (!(std::fabs(ratio) < kMaximumLatticeIndex))
  {
    vtkErrorMacro(<< "SliceSpacing " << spacing << " is too small for a box at distance "
                  << centreOffset << " from the world origin along the slice normal: the "
                  << "lattice index exceeds 2^53");
    return false;
  }
  const double k0 = std::nearbyint(ratio);
  const double r = std::fma(k0, spacing, -centreOffset);
  const double jFirst = std::floor((-half + tolerance - r) / spacing) + 1.0;
  const double jLast = std::ceil((half - tolerance - r) / spacing) - 1.0;
  const double planes = jLast - jFirst + 1.0;
  if (!std::isfinite(planes) || planes > this->MaximumNumberOfSlices)
  {
    vtkErrorMacro(<< "MaximumNumberOfSlices " << this->MaximumNumberOfSlices
                  << " exceeded: the box spans " << planes << " planes of SliceSpacing "
                  << spacing);
    return false;
  }
  s.K0 = k0;
  s.R = r;
  s.JFirst = jFirst;
  s.JLast = jLast;

  // The corners (bit a of i: min or max along axis a) and their offsets along n.
  for (int i = 0; i < 8; ++i)
  {
    for (int a = 0; a < 3; ++a)
    {
      s.Corner[i].Box[a] = (i & (1 << a)) ? s.Hi[a] : s.Lo[a];
    }
    s.Corner[i].Offset = frame.ToOffset(s.Corner[i].Box);
    s.CornerOffset[i] = Dot(s.Corner[i].Offset, n);
  }

  // An in-plane basis with u x v = n: angles measured from u towards v run counter-clockwise
  // seen from +n.
  int least = 0;
  for (int a = 1; a < 3; ++a)
  {
    if (std::fabs(n[a]) < std::fabs(n[least]))
    {
      least = a;
    }
  }
  Vec3 axis = { 0.0, 0.0, 0.0 };
  axis[least] = 1.0;
  const Vec3 uRaw = Cross(n, axis);
  s.U = { 0.0, 0.0, 0.0 };
  Normalize(uRaw.data(), s.U);
  s.V = Cross(n, s.U);

  s.MergeTolerance = kMergeTolerance * size;
  s.Polygon.reserve(12);
  s.Scratch.reserve(12);
  s.Sorted.reserve(12);
  return true;
}

//------------------------------------------------------------------------------
void vtkViewAlignedSliceGeometry::CutSlice(Setup& s, long long j)
{
  const Frame& frame = s.Map;
  const Vec3& n = s.N;
  const Vec3& u = s.U;
  const Vec3& v = s.V;
  const Vertex* corner = s.Corner;
  const double tolerance = s.Tolerance;
  std::vector<Vertex>& polygon = s.Polygon;
  std::vector<std::pair<double, Vertex>>& sorted = s.Sorted;
  const double planeOffset = static_cast<double>(j) * s.Spacing + s.R;

  // Rezk-Salama / SBVRGeogen3D: corners on the plane, and one point per crossed edge.
  int side[8];
  double distance[8];
  polygon.clear();
  for (int i = 0; i < 8; ++i)
  {
    distance[i] = s.CornerOffset[i] - planeOffset;
    side[i] = distance[i] > tolerance ? 1 : (distance[i] < -tolerance ? -1 : 0);
    if (side[i] == 0)
    {
      polygon.push_back(corner[i]);
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    for (int i = 0; i < 8; ++i)
    {
      const int k = i | (1 << a);
      if (k != i && side[i] * side[k] < 0)
      {
        polygon.push_back(
          Interpolate(corner[i], corner[k], distance[i] / (distance[i] - distance[k]), frame));
      }
    }
  }
  if (polygon.size() < 3)
  {
    return;
  }

  // Sorted by angle about the centroid: counter-clockwise seen from +n.
  Vec3 centroid = { 0.0, 0.0, 0.0 };
  for (const Vertex& p : polygon)
  {
    for (int c = 0; c < 3; ++c)
    {
      centroid[c] += p.Offset[c] / static_cast<double>(polygon.size());
    }
  }
  sorted.clear();
  for (const Vertex& p : polygon)
  {
    const Vec3 d = Sub(p.Offset, centroid);
    sorted.emplace_back(std::atan2(Dot(d, v), Dot(d, u)), p);
  }
  std::sort(sorted.begin(), sorted.end(),
    [](const std::pair<double, Vertex>& x, const std::pair<double, Vertex>& y)
    { return x.first < y.first; });
  for (size_t i = 0; i < sorted.size(); ++i)
  {
    polygon[i] = sorted[i].second;
  }

  for (const HalfSpace& h : s.HalfSpaces)
  {
    ClipPolygon(polygon, h, frame, s.Scratch);
    if (polygon.empty())
    {
      break;
    }
  }
  RemoveDegenerateVertices(polygon, n, s.MergeTolerance);
  if (polygon.empty())
  {
    return;
  }
  assert(TwiceSignedArea(polygon, n) > 0.0 && "slice polygon wound clockwise");

  const double* bounds = this->BoxBounds;
  Slice slice;
  slice.VertexOffset = this->GetNumberOfVertices();
  slice.NumberOfVertices = static_cast<int>(polygon.size());
  slice.PlaneIndex = static_cast<long long>(s.K0) + j;
  slice.PlaneOffset = static_cast<double>(slice.PlaneIndex) * s.Spacing;
  for (const Vertex& p : polygon)
  {
    for (int c = 0; c < 3; ++c)
    {
      this->Positions.push_back(frame.CentreWorld[c] + p.Offset[c]);
      this->TextureCoordinates.push_back(
        (p.Box[c] - bounds[2 * c]) / (bounds[2 * c + 1] - bounds[2 * c]));
    }
  }
  AppendFan(this->TriangleIndices, slice.VertexOffset, slice.NumberOfVertices);
  this->Slices.push_back(slice);
}

//------------------------------------------------------------------------------
void vtkViewAlignedSliceGeometry::ExpandTriangles(std::vector<float>& positions,
  std::vector<float>& textureCoordinates, const double origin[3]) const
{
  this->ExpandVertices(positions, textureCoordinates, origin);
}

const vtkViewAlignedSliceGeometry::Slice& vtkViewAlignedSliceGeometry::SliceAt(int slice) const
{
  assert(slice >= 0 && slice < static_cast<int>(this->Slices.size()));
  return this->Slices[slice];
}

//------------------------------------------------------------------------------
void vtkViewAlignedSliceGeometry::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const double* b = this->BoxBounds;
  os << indent << "BoxBounds: " << b[0] << ", " << b[1] << ", " << b[2] << ", " << b[3] << ", "
     << b[4] << ", " << b[5] << "\n";
  os << indent << "SliceNormal: " << this->SliceNormal[0] << ", " << this->SliceNormal[1] << ", "
     << this->SliceNormal[2] << "\n";
  os << indent << "SliceSpacing: " << this->SliceSpacing << "\n";
  os << indent << "NearPlaneClipping: " << (this->NearPlaneClipping ? "On" : "Off") << "\n";
  os << indent << "NearPlaneOrigin: " << this->NearPlaneOrigin[0] << ", "
     << this->NearPlaneOrigin[1] << ", " << this->NearPlaneOrigin[2] << "\n";
  os << indent << "NearPlaneNormal: " << this->NearPlaneNormal[0] << ", "
     << this->NearPlaneNormal[1] << ", " << this->NearPlaneNormal[2] << "\n";
  os << indent << "NumberOfSlices: " << this->GetNumberOfSlices() << "\n";
}
