#include "vtkAxisAlignedSliceGeometry.h"

#include "vtkAxisAlignedSliceGeometryPrivate.h" // the tolerances, Lattice, Setup
#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

vtkStandardNewMacro(vtkAxisAlignedSliceGeometry);

using namespace vtkAxisAlignedSlicePrivate;

//------------------------------------------------------------------------------
vtkAxisAlignedSliceGeometry::vtkAxisAlignedSliceGeometry() = default;
vtkAxisAlignedSliceGeometry::~vtkAxisAlignedSliceGeometry() = default;

//------------------------------------------------------------------------------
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
  double dop[3], position[3], nearDistance;
  ReadCamera(camera, dop, position, nearDistance);
  const bool parallel = camera->GetParallelProjection() != 0;
  bool changed =
    !this->HasCamera || parallel != this->ParallelProjection || nearDistance != this->NearDistance;
  for (int c = 0; c < 3; ++c)
  {
    changed =
      changed || dop[c] != this->DirectionOfProjection[c] || position[c] != this->EyePosition[c];
  }
  if (changed)
  {
    this->HasCamera = true;
    this->ParallelProjection = parallel;
    this->NearDistance = nearDistance;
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
  this->QuadsValid = false;
  this->Superclass::ClearOutput();
}

//------------------------------------------------------------------------------
bool vtkAxisAlignedSliceGeometry::Compute()
{
  Setup s;
  if (!this->CheckInputs(s) || !this->SetUpBox(s) || !this->SetUpLattices(s) ||
    !this->SetUpHalfSpaces(s))
  {
    return false;
  }
  this->SelectAxes(s);
  if (this->PlaceQuads(s))
  {
    this->BuildQuads(s);
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkAxisAlignedSliceGeometry::CheckInputs(Setup& s)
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
  s.S = S;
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

  if (!ReadBoxToWorldMatrix(
        this, this->BoxToWorldMatrix, kSingularTolerance, s.M, s.Map, s.Column, s.Det))
  {
    return false;
  }

  if (!this->HasCamera)
  {
    vtkErrorMacro(<< "No camera: call SetCamera() before Update()");
    return false;
  }
  if (!AllFinite(this->EyePosition, 3) || !std::isfinite(this->NearDistance) ||
    !Normalize(this->DirectionOfProjection, s.Dop))
  {
    vtkErrorMacro(<< "The camera must have a finite position, near distance and direction of "
                  << "projection");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkAxisAlignedSliceGeometry::SetUpBox(Setup& s)
{
  const int* dims = this->Dimensions;
  const Vec3* column = s.Column;
  const double det = s.Det;
  Frame& frame = s.Map;
  // The box (box coordinates), its width per axis, and the cropped box.
  double* width = s.Width;
  double* lo = s.Lo;
  double* hi = s.Hi;
  bool& empty = s.Empty;
  for (int a = 0; a < 3; ++a)
  {
    width[a] = this->CellData ? dims[a] : dims[a] - 1.0;
    lo[a] = 0.0;
    hi[a] = width[a];
  }
  if (!this->CropBox(lo, hi, empty))
  {
    return false;
  }
  // A stack has area when neither of its in-plane axes is flat (zero width after cropping).
  bool flat[3];
  for (int a = 0; a < 3; ++a)
  {
    flat[a] = empty || hi[a] - lo[a] <= kFlatTolerance * std::max(1.0, width[a]);
  }
  bool* hasArea = s.HasArea;
  for (int a = 0; a < 3; ++a)
  {
    int u, v;
    InPlaneAxes(a, u, v);
    hasArea[a] = !flat[u] && !flat[v];
  }

  double& size = s.Size; // S_w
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
  SetCentreWorld(frame, s.M);

  // Stack normals n_a = M^-T e_a = (c_{a+1} x c_{a+2}) / det, normalized, and the world distance
  // between planes one index apart, |det| / |c_{a+1} x c_{a+2}|.
  Vec3* normal = s.Normal;
  double* planeDistance = s.PlaneDistance;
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
  return true;
}

//------------------------------------------------------------------------------
bool vtkAxisAlignedSliceGeometry::SetUpLattices(Setup& s)
{
  const int* dims = this->Dimensions;
  const double S = s.S;
  const double size = s.Size;
  const double* planeDistance = s.PlaneDistance;
  const double* lo = s.Lo;
  const double* hi = s.Hi;
  Lattice* lattice = s.Lattices;
  long long* first = s.First;
  long long* last = s.Last;
  // The lattices and their quad counts (cropped), checked on every stack that has area.
  s.Offset = this->CellData ? 0.5 : 0.0; // box coordinate of plane coordinate 0
  const double offset = s.Offset;
  for (int a = 0; a < 3; ++a)
  {
    lattice[a] = MakeLattice(dims[a], this->CellData, S);
    first[a] = 0;
    last[a] = -1;
    if (!s.HasArea[a])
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
  return true;
}

//------------------------------------------------------------------------------
bool vtkAxisAlignedSliceGeometry::SetUpHalfSpaces(Setup& s)
{
  const int* dims = this->Dimensions;
  const double* m = s.M;
  // The half-spaces: the clipping planes (checked here, before any output changes).
  std::vector<double>& inputs = s.Inputs;
  inputs = { static_cast<double>(dims[0]), static_cast<double>(dims[1]),
    static_cast<double>(dims[2]), this->CellData ? 1.0 : 0.0, s.S,
    static_cast<double>(this->InterpolationType), this->Cropping ? 1.0 : 0.0,
    static_cast<double>(this->MaximumNumberOfSlices) };
  inputs.insert(inputs.end(), m, m + 16);
  inputs.insert(inputs.end(), this->CroppingBox, this->CroppingBox + 6);
  inputs.insert(inputs.end(), this->QuadMargin, this->QuadMargin + 3);
  inputs.push_back(this->FitQuadsToSlabs ? 1.0 : 0.0);
  return AppendClippingHalfSpaces(
    this, this->ClippingPlanes, s.Map, s.Size, kOnPlaneTolerance, s.HalfSpaces, &inputs);
}

//------------------------------------------------------------------------------
void vtkAxisAlignedSliceGeometry::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Dimensions: " << this->Dimensions[0] << ", " << this->Dimensions[1] << ", "
     << this->Dimensions[2] << "\n";
  os << indent << "CellData: " << (this->CellData ? "On" : "Off") << "\n";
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
  os << indent << "QuadMargin: " << this->QuadMargin[0] << ", " << this->QuadMargin[1] << ", "
     << this->QuadMargin[2] << "\n";
  os << indent << "FitQuadsToSlabs: " << this->FitQuadsToSlabs << "\n";
  os << indent << "MajorAxis: " << this->MajorAxis << "\n";
  os << indent << "SecondAxis: " << this->SecondAxis << "\n";
  os << indent << "BlendWeight: " << this->BlendWeight << "\n";
  os << indent << "AxisCosines: " << this->AxisCosines[0] << ", " << this->AxisCosines[1] << ", "
     << this->AxisCosines[2] << "\n";
  os << indent << "RequiredStacks: " << this->RequiredStacks << "\n";
  os << indent << "SlicingAxis: " << this->SlicingAxis << "\n";
  os << indent << "QuadSpacing: " << this->QuadSpacing << "\n";
  os << indent << "NumberOfQuads: " << this->GetNumberOfQuads() << "\n";
  os << indent << "QuadUpdateCount: " << this->QuadUpdateCount << "\n";
}
