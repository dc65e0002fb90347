#include "vtkAxisAlignedSliceGeometry.h"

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
#include <initializer_list>
#include <limits>
#include <string>

vtkStandardNewMacro(vtkAxisAlignedSliceGeometry);

namespace
{
// Tolerances relative to S_w, the sum of the box's world edge lengths (a flat axis counted as
// one voxel). Rounding below is a few 1e-16 S_w, so these leave orders of margin.
constexpr double kOnPlaneTolerance = 1e-12; // a vertex or quad this close to a plane is on it
constexpr double kMergeTolerance = 1e-10;   // vertices this close, or this close to a line, merge
constexpr double kFlatTolerance = 1e-12;    // a cropped width this small (box units) is flat
// |det L| <= this * |c0| |c1| |c2| (c: the columns of L) is a singular matrix.
constexpr double kSingularTolerance = 1e-12;
// Axis cosines within this relative difference of the largest are tied (lowest index wins).
constexpr double kTieTolerance = 1e-9;
// (N - 1) S within this relative distance below an integer counts as that integer.
constexpr double kCountTolerance = 1e-9;
// Lattice positions stay exact integers-over-2S up to 2^52 quads.
constexpr double kMaximumCount = 4503599627370496.0;
constexpr double kDegrees = 57.295779513082320876798154814105; // 180 / pi

using namespace vtkSliceGeometryPrivate;

// The quad lattice of one axis: K positions t_m = c + (2m - (K - 1)) / (2S), m = 0..K-1.
struct Lattice
{
  double Centre = 0.0;
  double Count = 1.0;
  double SlicesPerVoxel = 1.0;

  double Position(long long m) const
  {
    return this->Centre +
      (2.0 * static_cast<double>(m) - (this->Count - 1.0)) / (2.0 * this->SlicesPerVoxel);
  }

  // The first m in [first, last + 1] with Position(m) >= x (positions increase with m).
  long long FirstAtLeast(double x, long long first, long long last) const
  {
    long long lo = first, hi = last + 1;
    while (lo < hi)
    {
      const long long mid = lo + (hi - lo) / 2;
      if (this->Position(mid) >= x)
      {
        hi = mid;
      }
      else
      {
        lo = mid + 1;
      }
    }
    return lo;
  }

  // The first m in [first, last + 1] with Position(m) > x.
  long long FirstAbove(double x, long long first, long long last) const
  {
    long long lo = first, hi = last + 1;
    while (lo < hi)
    {
      const long long mid = lo + (hi - lo) / 2;
      if (this->Position(mid) > x)
      {
        hi = mid;
      }
      else
      {
        lo = mid + 1;
      }
    }
    return lo;
  }
};

Lattice MakeLattice(int planes, bool cellData, double slicesPerVoxel)
{
  Lattice lattice;
  lattice.Centre = 0.5 * (static_cast<double>(planes) - 1.0);
  lattice.SlicesPerVoxel = slicesPerVoxel;
  const double width = cellData ? planes : planes - 1.0; // in plane spacings
  const double ls = width * slicesPerVoxel;
  const double k = std::floor(ls + kCountTolerance * std::max(1.0, ls));
  lattice.Count = cellData ? std::max(1.0, k) : k + 1.0;
  return lattice;
}

double Smoothstep(double u)
{
  u = Clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

// The in-plane axes, lower index first.
void InPlaneAxes(int axis, int& u, int& v)
{
  u = axis == 0 ? 1 : 0;
  v = axis == 2 ? 1 : 2;
}
}

//------------------------------------------------------------------------------
vtkAxisAlignedSliceGeometry::vtkAxisAlignedSliceGeometry() = default;
vtkAxisAlignedSliceGeometry::~vtkAxisAlignedSliceGeometry() = default;

//------------------------------------------------------------------------------
void vtkAxisAlignedSliceGeometry::SetBoxToWorldMatrix(vtkMatrix4x4* matrix)
{
  if (this->BoxToWorldMatrix != matrix)
  {
    this->BoxToWorldMatrix = matrix;
    this->Modified();
  }
}

vtkMatrix4x4* vtkAxisAlignedSliceGeometry::GetBoxToWorldMatrix() const
{
  return this->BoxToWorldMatrix;
}

void vtkAxisAlignedSliceGeometry::SetClippingPlanes(vtkPlaneCollection* planes)
{
  if (this->ClippingPlanes != planes)
  {
    this->ClippingPlanes = planes;
    this->Modified();
  }
}

vtkPlaneCollection* vtkAxisAlignedSliceGeometry::GetClippingPlanes() const
{
  return this->ClippingPlanes;
}

void vtkAxisAlignedSliceGeometry::SetCamera(vtkCamera* camera)
{
  if (!camera)
  {
    if (this->HasCamera)
    {
      this->HasCamera = false;
      this->Modified();
    }
    return;
  }
  double dop[3];
  double position[3];
  double range[2];
  camera->GetDirectionOfProjection(dop);
  camera->GetPosition(position);
  camera->GetClippingRange(range);
  const bool parallel = camera->GetParallelProjection() != 0;
  bool changed =
    !this->HasCamera || parallel != this->ParallelProjection || range[0] != this->NearDistance;
  for (int c = 0; c < 3; ++c)
  {
    changed =
      changed || dop[c] != this->DirectionOfProjection[c] || position[c] != this->EyePosition[c];
  }
  if (changed)
  {
    this->HasCamera = true;
    this->ParallelProjection = parallel;
    this->NearDistance = range[0];
    std::copy(dop, dop + 3, this->DirectionOfProjection);
    std::copy(position, position + 3, this->EyePosition);
    this->Modified();
  }
}

//------------------------------------------------------------------------------
double vtkAxisAlignedSliceGeometry::GetAxisCosine(int axis) const
{
  assert(axis >= 0 && axis < 3);
  return this->AxisCosines[axis];
}

void vtkAxisAlignedSliceGeometry::GetStackNormal(int axis, double normal[3]) const
{
  assert(axis >= 0 && axis < 3);
  std::copy(this->StackNormals[axis], this->StackNormals[axis] + 3, normal);
}

double vtkAxisAlignedSliceGeometry::GetLatticeCount(
  int planes, bool cellData, double slicesPerVoxel)
{
  return MakeLattice(planes, cellData, slicesPerVoxel).Count;
}

double vtkAxisAlignedSliceGeometry::ComputeBlendWeight(
  double majorAngle, double secondAngle, double blendBand)
{
  const double x = 0.5 * std::fabs(secondAngle - majorAngle);
  return (blendBand > 0.0 && x < blendBand) ? 0.5 * (1.0 - Smoothstep(x / blendBand)) : 0.0;
}

void vtkAxisAlignedSliceGeometry::GetInPlaneAxes(int axis, int& u, int& v)
{
  assert(axis >= 0 && axis < 3);
  InPlaneAxes(axis, u, v);
}

//------------------------------------------------------------------------------
vtkMTimeType vtkAxisAlignedSliceGeometry::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->BoxToWorldMatrix)
  {
    t = std::max(t, this->BoxToWorldMatrix->GetMTime());
  }
  if (this->ClippingPlanes)
  {
    t = std::max(t, this->ClippingPlanes->GetMTime());
    vtkCollectionSimpleIterator it;
    this->ClippingPlanes->InitTraversal(it);
    while (vtkPlane* plane = this->ClippingPlanes->GetNextPlane(it))
    {
      t = std::max(t, plane->GetMTime());
    }
  }
  return t;
}

bool vtkAxisAlignedSliceGeometry::Update()
{
  if (this->UpdateCount > 0 && this->GetMTime() <= this->UpdateMTime)
  {
    return this->LastUpdateSucceeded;
  }
  this->UpdateMTime = this->GetMTime();
  ++this->UpdateCount;
  this->LastUpdateSucceeded = this->InternalUpdate();
  if (!this->LastUpdateSucceeded)
  {
    this->ClearOutput();
  }
  return this->LastUpdateSucceeded;
}

void vtkAxisAlignedSliceGeometry::ClearOutput()
{
  this->MajorAxis = -1;
  this->SecondAxis = -1;
  this->BlendWeight = 0.0;
  this->RequiredStacks = 0;
  std::fill(this->AxisCosines, this->AxisCosines + 3, 0.0);
  std::fill(this->SelectionDirection, this->SelectionDirection + 3, 0.0);
  for (auto& normal : this->StackNormals)
  {
    std::fill(normal, normal + 3, 0.0);
  }
  this->SlicingAxis = -1;
  this->QuadSpacing = 0.0;
  this->Quads.clear();
  this->Positions.clear();
  this->TextureCoordinates.clear();
  this->TriangleIndices.clear();
  this->QuadsValid = false;
}

//------------------------------------------------------------------------------
bool vtkAxisAlignedSliceGeometry::InternalUpdate()
{
  // --- The inputs, checked. ---
  const int* dims = this->Dimensions;
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1)
  {
    vtkErrorMacro(<< "Dimensions must be >= 1 on every axis, got " << dims[0] << " " << dims[1]
                  << " " << dims[2]);
    return false;
  }
  const double S = this->SlicesPerVoxel;
  if (!(std::isfinite(S) && S > 0.0))
  {
    vtkErrorMacro(<< "SlicesPerVoxel must be finite and > 0, got " << S);
    return false;
  }
  if (!(this->BlendBand >= 0.0 && this->BlendBand <= 45.0))
  {
    vtkErrorMacro(<< "BlendBand must be in [0, 45] degrees, got " << this->BlendBand);
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    if (!(this->QuadMargin[a] >= 0.0 && std::isfinite(this->QuadMargin[a])))
    {
      vtkErrorMacro(<< "QuadMargin must be finite and >= 0 on every axis, got "
                    << this->QuadMargin[0] << " " << this->QuadMargin[1] << " "
                    << this->QuadMargin[2]);
      return false;
    }
  }

  double m[16];
  if (this->BoxToWorldMatrix)
  {
    std::copy(
      &this->BoxToWorldMatrix->Element[0][0], &this->BoxToWorldMatrix->Element[0][0] + 16, m);
  }
  else
  {
    vtkMatrix4x4::Identity(m);
  }
  if (!AllFinite(m, 16))
  {
    vtkErrorMacro(<< "BoxToWorldMatrix has a non-finite element");
    return false;
  }
  if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0)
  {
    vtkErrorMacro(<< "BoxToWorldMatrix is not affine: its last row is " << m[12] << " " << m[13]
                  << " " << m[14] << " " << m[15] << ", not 0 0 0 1");
    return false;
  }
  Frame frame;
  Vec3 column[3];
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      frame.L[i][j] = m[4 * i + j];
      column[j][i] = m[4 * i + j];
    }
  }
  const double det = Dot(column[0], Cross(column[1], column[2]));
  if (!(std::fabs(det) > kSingularTolerance * Norm(column[0]) * Norm(column[1]) * Norm(column[2])))
  {
    vtkErrorMacro(<< "BoxToWorldMatrix is singular (determinant " << det << ")");
    return false;
  }

  if (!this->HasCamera)
  {
    vtkErrorMacro(<< "No camera: call SetCamera() before Update()");
    return false;
  }
  Vec3 dop;
  if (!AllFinite(this->EyePosition, 3) || !std::isfinite(this->NearDistance) ||
    !Normalize(this->DirectionOfProjection, dop))
  {
    vtkErrorMacro(<< "The camera must have a finite position, near distance and direction of "
                  << "projection");
    return false;
  }

  // The box (box coordinates), its width per axis, and the cropped box.
  double width[3];
  double lo[3], hi[3];
  bool empty = false;
  for (int a = 0; a < 3; ++a)
  {
    width[a] = this->CellData ? dims[a] : dims[a] - 1.0;
    lo[a] = 0.0;
    hi[a] = width[a];
  }
  if (this->Cropping)
  {
    const double* crop = this->CroppingBox;
    if (!AllFinite(crop, 6) || crop[0] > crop[1] || crop[2] > crop[3] || crop[4] > crop[5])
    {
      vtkErrorMacro(<< "CroppingBox must be finite with min <= max on every axis, got " << crop[0]
                    << " " << crop[1] << " " << crop[2] << " " << crop[3] << " " << crop[4] << " "
                    << crop[5]);
      return false;
    }
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::max(lo[a], crop[2 * a]);
      hi[a] = std::min(hi[a], crop[2 * a + 1]);
      empty = empty || lo[a] > hi[a];
    }
  }
  // A stack has area when neither of its in-plane axes is flat (zero width after cropping).
  bool flat[3];
  for (int a = 0; a < 3; ++a)
  {
    flat[a] = empty || hi[a] - lo[a] <= kFlatTolerance * std::max(1.0, width[a]);
  }
  bool hasArea[3];
  for (int a = 0; a < 3; ++a)
  {
    int u, v;
    InPlaneAxes(a, u, v);
    hasArea[a] = !flat[u] && !flat[v];
  }

  double size = 0.0; // S_w
  for (int a = 0; a < 3; ++a)
  {
    size += Norm(column[a]) * std::max(1.0, width[a]);
  }
  if (!std::isfinite(size))
  {
    vtkErrorMacro(<< "Dimensions and BoxToWorldMatrix give a box of non-finite size");
    return false;
  }
  frame.CentreBox = { 0.5 * width[0], 0.5 * width[1], 0.5 * width[2] };
  for (int i = 0; i < 3; ++i)
  {
    frame.CentreWorld[i] = frame.L[i][0] * frame.CentreBox[0] + frame.L[i][1] * frame.CentreBox[1] +
      frame.L[i][2] * frame.CentreBox[2] + m[4 * i + 3];
  }

  // Stack normals n_a = M^-T e_a = (c_{a+1} x c_{a+2}) / det, normalized, and the world distance
  // between planes one index apart, |det| / |c_{a+1} x c_{a+2}|.
  Vec3 normal[3];
  double planeDistance[3];
  for (int a = 0; a < 3; ++a)
  {
    const Vec3 cross = Cross(column[(a + 1) % 3], column[(a + 2) % 3]);
    Normalize(cross.data(), normal[a]);
    if (det < 0.0)
    {
      normal[a] = { -normal[a][0], -normal[a][1], -normal[a][2] };
    }
    planeDistance[a] = std::fabs(det) / Norm(cross);
  }

  // The lattices and their quad counts (cropped), checked on every stack that has area.
  const double offset = this->CellData ? 0.5 : 0.0; // box coordinate of plane coordinate 0
  Lattice lattice[3];
  long long first[3], last[3];
  for (int a = 0; a < 3; ++a)
  {
    lattice[a] = MakeLattice(dims[a], this->CellData, S);
    first[a] = 0;
    last[a] = -1;
    if (!hasArea[a])
    {
      continue;
    }
    if (!(lattice[a].Count <= kMaximumCount))
    {
      vtkErrorMacro(<< "MaximumNumberOfSlices " << this->MaximumNumberOfSlices << " exceeded: axis "
                    << a << " would have " << lattice[a].Count << " quads at SlicesPerVoxel " << S);
      return false;
    }
    const long long count = static_cast<long long>(lattice[a].Count);
    const double tolerance = kOnPlaneTolerance * size / planeDistance[a]; // in plane spacings
    first[a] = lattice[a].FirstAtLeast(lo[a] - offset - tolerance, 0, count - 1);
    last[a] = lattice[a].FirstAbove(hi[a] - offset + tolerance, 0, count - 1) - 1;
    if (last[a] - first[a] + 1 > this->MaximumNumberOfSlices)
    {
      vtkErrorMacro(<< "MaximumNumberOfSlices " << this->MaximumNumberOfSlices << " exceeded: axis "
                    << a << " would have " << last[a] - first[a] + 1 << " quads at SlicesPerVoxel "
                    << S);
      return false;
    }
  }

  // The half-spaces: the clipping planes (checked here, before any output changes).
  std::vector<HalfSpace> halfSpaces;
  std::vector<double> inputs = { static_cast<double>(dims[0]), static_cast<double>(dims[1]),
    static_cast<double>(dims[2]), this->CellData ? 1.0 : 0.0, S,
    static_cast<double>(this->InterpolationType), this->Cropping ? 1.0 : 0.0,
    static_cast<double>(this->MaximumNumberOfSlices) };
  inputs.insert(inputs.end(), m, m + 16);
  inputs.insert(inputs.end(), this->CroppingBox, this->CroppingBox + 6);
  inputs.insert(inputs.end(), this->QuadMargin, this->QuadMargin + 3);
  auto makeHalfSpace = [&](const double origin[3], const Vec3& unit)
  {
    HalfSpace h;
    h.Normal = unit;
    h.Constant = Dot(Sub(frame.CentreWorld, { origin[0], origin[1], origin[2] }), h.Normal);
    h.Tolerance = kOnPlaneTolerance * (size + std::fabs(h.Constant));
    return h;
  };
  if (this->ClippingPlanes)
  {
    vtkCollectionSimpleIterator it;
    this->ClippingPlanes->InitTraversal(it);
    int index = 0;
    while (vtkPlane* plane = this->ClippingPlanes->GetNextPlane(it))
    {
      const double* origin = plane->GetOrigin();
      const double* n = plane->GetNormal();
      Vec3 unit;
      if (!AllFinite(origin, 3) || !Normalize(n, unit))
      {
        vtkErrorMacro(<< "ClippingPlanes plane " << index << " must have a finite origin and a "
                      << "finite, non-zero normal, got origin " << origin[0] << " " << origin[1]
                      << " " << origin[2] << " normal " << n[0] << " " << n[1] << " " << n[2]);
        return false;
      }
      halfSpaces.push_back(makeHalfSpace(origin, unit));
      inputs.insert(inputs.end(), origin, origin + 3);
      inputs.insert(inputs.end(), n, n + 3);
      ++index;
    }
  }

  // --- The view: selection direction, cosines, major and second axes, blend weight. ---
  const Vec3 eye = { this->EyePosition[0], this->EyePosition[1], this->EyePosition[2] };
  Vec3 selection = dop;
  if (!this->ParallelProjection)
  {
    // The bounding-sphere radius: half the longest of the box's diagonals.
    double radius = 0.0;
    for (int signs = 0; signs < 4; ++signs)
    {
      Vec3 diagonal = { 0.0, 0.0, 0.0 };
      for (int a = 0; a < 3; ++a)
      {
        const double s = (a > 0 && (signs & (1 << (a - 1)))) ? -width[a] : width[a];
        for (int c = 0; c < 3; ++c)
        {
          diagonal[c] += column[a][c] * s;
        }
      }
      radius = std::max(radius, 0.5 * Norm(diagonal));
    }
    const Vec3 toCentre = Sub(frame.CentreWorld, eye);
    const double distance = Norm(toCentre);
    // Outside the sphere the unit direction to the centre; inside, that direction scaled by
    // D / R plus (1 - D / R) dop; the direction of projection where this (nearly) vanishes.
    Vec3 raw = dop;
    if (distance > 0.0 && distance >= radius)
    {
      raw = { toCentre[0] / distance, toCentre[1] / distance, toCentre[2] / distance };
    }
    else if (radius > 0.0)
    {
      const double blend = 1.0 - distance / radius;
      raw = { toCentre[0] / radius + blend * dop[0], toCentre[1] / radius + blend * dop[1],
        toCentre[2] / radius + blend * dop[2] };
    }
    if (!(Norm(raw) > 1e-6) || !Normalize(raw.data(), selection))
    {
      selection = dop;
    }
  }
  double angle[3];
  for (int a = 0; a < 3; ++a)
  {
    this->AxisCosines[a] = std::fabs(Dot(normal[a], selection));
    angle[a] = std::atan2(Norm(Cross(normal[a], selection)), this->AxisCosines[a]) * kDegrees;
    std::copy(normal[a].begin(), normal[a].end(), this->StackNormals[a]);
  }
  std::copy(selection.begin(), selection.end(), this->SelectionDirection);
  const double* cosine = this->AxisCosines;
  // The lowest-index axis among `candidates` whose cosine is within kTieTolerance of the best.
  auto best = [cosine](std::initializer_list<int> candidates)
  {
    double top = 0.0;
    for (int a : candidates)
    {
      top = std::max(top, cosine[a]);
    }
    for (int a : candidates)
    {
      if (cosine[a] >= top * (1.0 - kTieTolerance))
      {
        return a;
      }
    }
    return *candidates.begin();
  };
  const int flatAxes = static_cast<int>(!this->CellData && dims[0] == 1) +
    static_cast<int>(!this->CellData && dims[1] == 1) +
    static_cast<int>(!this->CellData && dims[2] == 1);
  if (flatAxes == 1)
  {
    this->MajorAxis = dims[0] == 1 ? 0 : (dims[1] == 1 ? 1 : 2); // point data here
    this->SecondAxis = -1;
    this->BlendWeight = 0.0;
  }
  else
  {
    this->MajorAxis = best({ 0, 1, 2 });
    const int o1 = (this->MajorAxis + 1) % 3, o2 = (this->MajorAxis + 2) % 3;
    this->SecondAxis = best({ std::min(o1, o2), std::max(o1, o2) });
    this->BlendWeight =
      ComputeBlendWeight(angle[this->MajorAxis], angle[this->SecondAxis], this->BlendBand);
  }
  this->RequiredStacks = (1 << this->MajorAxis) |
    (this->BlendWeight > 0.0 && this->SecondAxis >= 0 ? (1 << this->SecondAxis) : 0);

  // --- The quads of the slicing axis: what of the view they depend on. ---
  const int axis = this->ForcedAxis >= 0 ? this->ForcedAxis : this->MajorAxis;
  const Lattice& lat = lattice[axis];
  const long long m0 = first[axis], m1 = last[axis];
  const double tTolerance = kOnPlaneTolerance * size / planeDistance[axis];
  // Quads m0..below-1 are below the eye (t < t_e), above..m1 above it (t > t_e); between them,
  // a quad through the eye is dropped.
  long long below = m0, above = m1 + 1;
  if (m1 >= m0)
  {
    if (this->ParallelProjection)
    {
      const bool awayIncreasing = Dot(normal[axis], dop) > 0.0; // the eye at t = -infinity
      below = awayIncreasing ? m0 : m1 + 1;
      above = below;
    }
    else
    {
      // The eye's plane coordinate: row `axis` of L^-1 is n_axis / planeDistance.
      const Vec3 d = Sub(eye, frame.CentreWorld);
      const double tEye =
        frame.CentreBox[axis] - offset + Dot(normal[axis], d) / planeDistance[axis];
      below = lat.FirstAtLeast(tEye - tTolerance, m0, m1);
      above = lat.FirstAbove(tEye + tTolerance, m0, m1);
    }
  }
  // The near plane: clear of the (cropped) box in front (0), behind it all (1), or cutting (2).
  const double nearOrigin[3] = { eye[0] + this->NearDistance * dop[0],
    eye[1] + this->NearDistance * dop[1], eye[2] + this->NearDistance * dop[2] };
  const HalfSpace nearPlane = makeHalfSpace(nearOrigin, dop);
  int nearState = 0;
  if (!empty)
  {
    int front = 0, behind = 0;
    for (int i = 0; i < 8; ++i)
    {
      const Vec3 corner = { (i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1],
        (i & 4) ? hi[2] : lo[2] };
      const double dist = Dot(frame.ToOffset(corner), nearPlane.Normal) + nearPlane.Constant;
      front += dist > nearPlane.Tolerance ? 1 : 0;
      behind += dist < -nearPlane.Tolerance ? 1 : 0;
    }
    nearState = front == 8 ? 0 : (behind == 8 ? 1 : 2);
  }
  const long long key[5] = { axis, below, above, nearState, hasArea[axis] && !empty ? 1 : 0 };

  this->SlicingAxis = axis;
  this->QuadSpacing = planeDistance[axis] / S;
  if (this->QuadsValid && nearState != 2 && inputs == this->QuadInputs &&
    std::equal(key, key + 5, this->QuadViewKey))
  {
    return true; // the quads would come out the same: keep them
  }

  // --- Build the quads. ---
  ++this->QuadUpdateCount;
  this->Quads.clear();
  this->Positions.clear();
  this->TextureCoordinates.clear();
  this->TriangleIndices.clear();
  this->QuadInputs = inputs;
  std::copy(key, key + 5, this->QuadViewKey);
  this->QuadsValid = true;
  if (!hasArea[axis] || empty || m1 < m0 || nearState == 1)
  {
    return true;
  }
  if (nearState == 2)
  {
    halfSpaces.push_back(nearPlane);
  }

  int u, v;
  InPlaneAxes(axis, u, v);
  const int n = dims[axis];
  // The rectangle's corners in the order (u lo, v lo), (u hi, v lo), (u hi, v hi), (u lo, v hi)
  // turn about M e_u x M e_v = det M^-T (e_u x e_v), which is +-det n_axis (minus for axis 1,
  // where e_u x e_v = e0 x e2 = -e1).
  const double baseTurn = (det > 0.0 ? 1.0 : -1.0) * (axis == 1 ? -1.0 : 1.0);
  const double mergeTolerance = kMergeTolerance * size;
  std::vector<Vertex> polygon;
  std::vector<Vertex> scratch;
  polygon.reserve(12);
  scratch.reserve(12);
  auto emit = [&](long long index, double facing)
  {
    const double t = lat.Position(index);
    const double b = t + offset;
    const double* g = this->QuadMargin;
    const double us[4] = { lo[u] - g[u], hi[u] + g[u], hi[u] + g[u], lo[u] - g[u] };
    const double vs[4] = { lo[v] - g[v], lo[v] - g[v], hi[v] + g[v], hi[v] + g[v] };
    polygon.resize(4);
    for (int i = 0; i < 4; ++i)
    {
      const int k = baseTurn * facing > 0.0 ? i : 3 - i;
      Vec3 p;
      p[axis] = b;
      p[u] = us[k];
      p[v] = vs[k];
      polygon[i].Box = p;
      polygon[i].Offset = frame.ToOffset(p);
    }
    for (const HalfSpace& h : halfSpaces)
    {
      ClipPolygon(polygon, h, frame, scratch);
      if (polygon.empty())
      {
        return;
      }
    }
    const Vec3 turn = { facing * normal[axis][0], facing * normal[axis][1],
      facing * normal[axis][2] };
    RemoveDegenerateVertices(polygon, turn, mergeTolerance);
    if (polygon.empty())
    {
      return;
    }

    Quad quad;
    quad.VertexOffset = this->GetNumberOfVertices();
    quad.NumberOfVertices = static_cast<int>(polygon.size());
    quad.Position = t;
    quad.LatticeIndex = index;
    const double tc = Clamp(t, 0.0, n - 1.0);
    const double floorT = std::floor(tc);
    if (this->InterpolationType == VTK_LINEAR_INTERPOLATION)
    {
      quad.Plane0 = static_cast<int>(floorT);
      quad.Plane1 = std::min(quad.Plane0 + 1, n - 1);
      quad.Weight = tc - floorT;
    }
    else
    {
      const double fraction = tc - floorT;
      double nearest = fraction < 0.5 ? floorT : floorT + 1.0;
      if (fraction == 0.5)
      {
        nearest = tc < lat.Centre ? floorT + 1.0 : floorT; // the tie goes towards the centre
      }
      quad.Plane0 = quad.Plane1 = std::min(static_cast<int>(nearest), n - 1);
      quad.Weight = 0.0;
    }
    for (const Vertex& p : polygon)
    {
      for (int c = 0; c < 3; ++c)
      {
        this->Positions.push_back(frame.CentreWorld[c] + p.Offset[c]);
      }
      for (int c : { u, v, axis })
      {
        this->TextureCoordinates.push_back(width[c] > 0.0 ? p.Box[c] / width[c] : 0.5);
      }
    }
    for (int i = 1; i + 1 < quad.NumberOfVertices; ++i)
    {
      this->TriangleIndices.push_back(static_cast<unsigned int>(quad.VertexOffset));
      this->TriangleIndices.push_back(static_cast<unsigned int>(quad.VertexOffset + i));
      this->TriangleIndices.push_back(static_cast<unsigned int>(quad.VertexOffset + i + 1));
    }
    this->Quads.push_back(quad);
  };
  // Below the eye (seen from +n): increasing t; then above it (seen from -n): decreasing t.
  for (long long i = m0; i < below; ++i)
  {
    emit(i, 1.0);
  }
  for (long long i = m1; i >= above; --i)
  {
    emit(i, -1.0);
  }
  return true;
}

//------------------------------------------------------------------------------
vtkIdType vtkAxisAlignedSliceGeometry::GetQuadVertexOffset(int quad) const
{
  assert(quad >= 0 && quad < this->GetNumberOfQuads());
  return this->Quads[quad].VertexOffset;
}

int vtkAxisAlignedSliceGeometry::GetQuadNumberOfVertices(int quad) const
{
  assert(quad >= 0 && quad < this->GetNumberOfQuads());
  return this->Quads[quad].NumberOfVertices;
}

double vtkAxisAlignedSliceGeometry::GetQuadPosition(int quad) const
{
  assert(quad >= 0 && quad < this->GetNumberOfQuads());
  return this->Quads[quad].Position;
}

long long vtkAxisAlignedSliceGeometry::GetQuadLatticeIndex(int quad) const
{
  assert(quad >= 0 && quad < this->GetNumberOfQuads());
  return this->Quads[quad].LatticeIndex;
}

int vtkAxisAlignedSliceGeometry::GetQuadPlane0(int quad) const
{
  assert(quad >= 0 && quad < this->GetNumberOfQuads());
  return this->Quads[quad].Plane0;
}

int vtkAxisAlignedSliceGeometry::GetQuadPlane1(int quad) const
{
  assert(quad >= 0 && quad < this->GetNumberOfQuads());
  return this->Quads[quad].Plane1;
}

double vtkAxisAlignedSliceGeometry::GetQuadPlaneWeight(int quad) const
{
  assert(quad >= 0 && quad < this->GetNumberOfQuads());
  return this->Quads[quad].Weight;
}

void vtkAxisAlignedSliceGeometry::ExpandTriangles(std::vector<float>& positions,
  std::vector<float>& textureCoordinates, std::vector<float>& planes, const double origin[3]) const
{
  const double zero[3] = { 0.0, 0.0, 0.0 };
  const double* shift = origin ? origin : zero;
  const size_t count = this->TriangleIndices.size();
  positions.resize(count * 3);
  textureCoordinates.resize(count * 3);
  planes.resize(count * 3);
  size_t written = 0;
  size_t index = 0;
  for (const Quad& quad : this->Quads)
  {
    const size_t corners = 3 * static_cast<size_t>(quad.NumberOfVertices - 2);
    for (size_t k = 0; k < corners; ++k, ++index, written += 3)
    {
      const size_t vertex = this->TriangleIndices[index];
      for (int c = 0; c < 3; ++c)
      {
        positions[written + c] = static_cast<float>(this->Positions[3 * vertex + c] - shift[c]);
        textureCoordinates[written + c] =
          static_cast<float>(this->TextureCoordinates[3 * vertex + c]);
      }
      planes[written] = static_cast<float>(quad.Plane0);
      planes[written + 1] = static_cast<float>(quad.Plane1);
      planes[written + 2] = static_cast<float>(quad.Weight);
    }
  }
  assert(index == count);
}

//------------------------------------------------------------------------------
void vtkAxisAlignedSliceGeometry::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Dimensions: " << this->Dimensions[0] << ", " << this->Dimensions[1] << ", "
     << this->Dimensions[2] << "\n";
  os << indent << "CellData: " << (this->CellData ? "On" : "Off") << "\n";
  os << indent << "BoxToWorldMatrix: " << this->BoxToWorldMatrix.GetPointer() << "\n";
  if (this->BoxToWorldMatrix)
  {
    this->BoxToWorldMatrix->PrintSelf(os, indent.GetNextIndent());
  }
  os << indent << "SlicesPerVoxel: " << this->SlicesPerVoxel << "\n";
  os << indent << "InterpolationType: "
     << (this->InterpolationType == VTK_LINEAR_INTERPOLATION ? "Linear" : "Nearest") << "\n";
  os << indent << "BlendBand: " << this->BlendBand << "\n";
  os << indent << "ForcedAxis: " << this->ForcedAxis << "\n";
  os << indent << "Camera: " << (this->HasCamera ? "set" : "none") << "\n";
  if (this->HasCamera)
  {
    os << indent << "ParallelProjection: " << (this->ParallelProjection ? "On" : "Off") << "\n";
    os << indent << "DirectionOfProjection: " << this->DirectionOfProjection[0] << ", "
       << this->DirectionOfProjection[1] << ", " << this->DirectionOfProjection[2] << "\n";
    os << indent << "EyePosition: " << this->EyePosition[0] << ", " << this->EyePosition[1] << ", "
       << this->EyePosition[2] << "\n";
    os << indent << "NearDistance: " << this->NearDistance << "\n";
  }
  os << indent << "ClippingPlanes: " << this->ClippingPlanes.GetPointer() << "\n";
  os << indent << "Cropping: " << (this->Cropping ? "On" : "Off") << "\n";
  const double* c = this->CroppingBox;
  os << indent << "CroppingBox: " << c[0] << ", " << c[1] << ", " << c[2] << ", " << c[3] << ", "
     << c[4] << ", " << c[5] << "\n";
  os << indent << "MaximumNumberOfSlices: " << this->MaximumNumberOfSlices << "\n";
  os << indent << "QuadMargin: " << this->QuadMargin[0] << ", " << this->QuadMargin[1] << ", "
     << this->QuadMargin[2] << "\n";
  os << indent << "MajorAxis: " << this->MajorAxis << "\n";
  os << indent << "SecondAxis: " << this->SecondAxis << "\n";
  os << indent << "BlendWeight: " << this->BlendWeight << "\n";
  os << indent << "AxisCosines: " << this->AxisCosines[0] << ", " << this->AxisCosines[1] << ", "
     << this->AxisCosines[2] << "\n";
  os << indent << "RequiredStacks: " << this->RequiredStacks << "\n";
  os << indent << "SlicingAxis: " << this->SlicingAxis << "\n";
  os << indent << "QuadSpacing: " << this->QuadSpacing << "\n";
  os << indent << "NumberOfQuads: " << this->GetNumberOfQuads() << "\n";
  os << indent << "NumberOfVertices: " << this->GetNumberOfVertices() << "\n";
  os << indent << "NumberOfTriangles: " << this->GetNumberOfTriangles() << "\n";
  os << indent << "UpdateCount: " << this->UpdateCount << "\n";
  os << indent << "QuadUpdateCount: " << this->QuadUpdateCount << "\n";
  os << indent << "LastUpdateSucceeded: " << this->LastUpdateSucceeded << "\n";
  os << indent << "UpdateMTime: " << this->UpdateMTime << "\n";
}
