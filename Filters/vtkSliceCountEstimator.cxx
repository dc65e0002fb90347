#include "vtkSliceCountEstimator.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"
#include "vtkSliceCountEstimatorPrivate.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

vtkStandardNewMacro(vtkSliceCountEstimator);

using namespace vtkSliceCountEstimatorPrivate;

void vtkSliceCountEstimator::SetInput(vtkImageData* image, vtkDataArray* scalars, bool cellData)
{
  if (this->Image != image || this->Scalars != scalars || this->CellData != cellData)
  {
    this->Image = image;
    this->Scalars = scalars;
    this->CellData = cellData;
    this->Modified();
  }
}

void vtkSliceCountEstimator::SetVolumeProperty(vtkVolumeProperty* property)
{
  if (this->Property != property)
  {
    this->Property = property;
    this->Modified();
  }
}

// The cache, loaded from the estimator's inputs.
struct vtkSliceCountEstimator::Internals : Cache
{
  bool Load(vtkSliceCountEstimator* self);
  void CastAllRays(const vtkSliceCountEstimator* self, int cell, std::vector<Ray>& rays,
    double& secondWeight) const;
};

void Cache::BuildOccupancy()
{
  for (int a = 0; a < 3; ++a)
  {
    this->Blocks[a] = std::max(1, (this->N[a] - 2) / kBlock + 1);
  }
  this->BlockVisible.assign(
    static_cast<size_t>(this->Blocks[0]) * this->Blocks[1] * this->Blocks[2], 0);
  // Slabs of blocks in parallel (each block written by one thread).
  vtkSMPTools::For(0, this->Blocks[2],
    [this](vtkIdType zFirst, vtkIdType zLast)
    {
      for (int bz = static_cast<int>(zFirst); bz < static_cast<int>(zLast); ++bz)
        for (int by = 0; by < this->Blocks[1]; ++by)
          for (int bx = 0; bx < this->Blocks[0]; ++bx)
          {
            const int b[3] = { bx, by, bz };
            int lo[3], hi[3];
            for (int a = 0; a < 3; ++a)
            {
              lo[a] = std::min(this->N[a] - 1, b[a] * kBlock);
              hi[a] = std::min(this->N[a] - 1, (b[a] + 1) * kBlock);
            }
            double vmin = VTK_DOUBLE_MAX, vmax = -VTK_DOUBLE_MAX;
            for (int k = lo[2]; k <= hi[2]; ++k)
              for (int j = lo[1]; j <= hi[1]; ++j)
              {
                const float* row =
                  &this->Values[(static_cast<size_t>(k) * this->N[1] + j) * this->N[0]];
                for (int i = lo[0]; i <= hi[0]; ++i)
                {
                  vmin = std::min(vmin, static_cast<double>(row[i]));
                  vmax = std::max(vmax, static_cast<double>(row[i]));
                }
              }
            this->BlockVisible[(static_cast<size_t>(bz) * this->Blocks[1] + by) * this->Blocks[0] +
              bx] = vmin <= vmax && this->MaxOpacity(vmin, vmax) > 0.0;
          }
    });
}

vtkTransferFunctionAdaptor* Cache::SegmentTable(int c, double spacing0, vtkVolumeProperty* property)
{
  if (!this->Segments[c])
  {
    this->Segments[c] = vtkSmartPointer<vtkTransferFunctionAdaptor>::New();
    this->Segments[c]->SetVolumeProperty(property, 0);
    this->Segments[c]->SetPreIntegration(true);
    this->Segments[c]->SetSampleDistance(spacing0);
    if (!this->Segments[c]->Update())
    {
      this->Segments[c] = nullptr;
      return nullptr;
    }
  }
  return this->Segments[c];
}

// The field on its grid, its world geometry, the unit-distance table and the occupancy; false
// (with an error on `self`) on bad input.
bool vtkSliceCountEstimator::Internals::Load(vtkSliceCountEstimator* self)
{
  // The field on its grid: point values at the points, cell values at the cell centres (half a
  // point spacing in); positions below are in point-index units.
  int dims[3];
  self->Image->GetDimensions(dims);
  for (int a = 0; a < 3; ++a)
  {
    this->N[a] = self->CellData ? std::max(1, dims[a] - 1) : dims[a];
  }
  this->Shift = self->CellData ? 0.5 : 0.0;
  this->Nearest = self->Property->GetInterpolationType() == VTK_NEAREST_INTERPOLATION;
  const vtkIdType count = static_cast<vtkIdType>(this->N[0]) * this->N[1] * this->N[2];
  if (self->Scalars->GetNumberOfTuples() < count)
  {
    vtkErrorWithObjectMacro(
      self, "The scalars hold " << self->Scalars->GetNumberOfTuples() << " tuples, not " << count);
    return false;
  }
  // World geometry (axis-aligned box from the spacing; the direction matrix and the prop's
  // matrix change where rays go, not how finely they must be sampled).
  double spacing[3];
  self->Image->GetSpacing(spacing);
  double minEdge = VTK_DOUBLE_MAX;
  for (int a = 0; a < 3; ++a)
  {
    this->Spacing[a] = std::abs(spacing[a]);
    this->Box[a] = (dims[a] - 1) * this->Spacing[a];
    if (dims[a] > 1)
    {
      minEdge = std::min(minEdge, this->Spacing[a]);
    }
  }
  if (!(minEdge > 0.0) || minEdge == VTK_DOUBLE_MAX)
  {
    vtkErrorWithObjectMacro(self,
      "The volume encloses nothing (dimensions " << dims[0] << " x " << dims[1] << " x " << dims[2]
                                                 << ")");
    return false;
  }
  this->MinEdge = minEdge;
  // The transfer function for the unit distance (VTK's ScalarOpacityUnitDistance).
  this->Table->SetVolumeProperty(self->Property, 0);
  this->Unit = self->Property->GetScalarOpacityUnitDistance(0);
  this->Table->SetSampleDistance(this->Unit);
  if (!this->Table->Update())
  {
    vtkErrorWithObjectMacro(self, "The transfer function cannot be tabulated");
    return false;
  }
  this->Values.resize(static_cast<size_t>(count));
  for (vtkIdType i = 0; i < count; ++i)
  {
    this->Values[i] = static_cast<float>(self->Scalars->GetComponent(i, 0));
  }
  this->BuildOccupancy();
  return true;
}

// The rays for the view cell `cell` (-1: the four fixed directions), a finer grid when too few
// of them see anything.
void vtkSliceCountEstimator::Internals::CastAllRays(
  const vtkSliceCountEstimator* self, int cell, std::vector<Ray>& rays, double& secondWeight) const
{
  std::vector<std::array<double, 3>> directions;
  int raysPerSide = kRaysPerSide;
  if (cell >= 0)
  {
    // About the direction itself (the first view of its cell, usually the still frame after a
    // motion), whose choice the cell keeps for the views after it.
    directions.push_back(
      { self->ViewDirection[0], self->ViewDirection[1], self->ViewDirection[2] });
    raysPerSide = kViewRaysPerSide;
  }
  else
  {
    directions = { { 1.0, 0.13, 0.07 }, { 0.11, 1.0, 0.05 }, { 0.06, 0.12, 1.0 },
      { 1.0, 1.0, 1.0 } };
  }

  this->CastRays(
    directions, raysPerSide, cell, self->AxisAligned, self->StackBlendBand, rays, secondWeight);
  if (static_cast<int>(rays.size()) < kMinSeeingRays && raysPerSide < kMaxRaysPerSide)
  {
    // Too few rays see anything for a steady RMSE: a grid fine enough for about kMinSeeingRays.
    const double finer = raysPerSide *
      std::sqrt(static_cast<double>(kMinSeeingRays) / std::max<size_t>(rays.size(), 4));
    this->CastRays(directions, std::min(kMaxRaysPerSide, static_cast<int>(std::ceil(finer))), cell,
      self->AxisAligned, self->StackBlendBand, rays, secondWeight);
  }
}

vtkSliceCountEstimator::vtkSliceCountEstimator()
  : Internal(new Internals)
{
}

vtkSliceCountEstimator::~vtkSliceCountEstimator() = default;

void vtkSliceCountEstimator::SetViewDirection(const double direction[3])
{
  const double length = vtkMath::Norm(direction);
  if (!(length > 0.0) || !std::isfinite(length))
  {
    vtkErrorMacro("SetViewDirection: the direction (" << direction[0] << ", " << direction[1]
                                                      << ", " << direction[2]
                                                      << ") has no length; ignored");
    return;
  }
  for (int c = 0; c < 3; ++c)
  {
    this->ViewDirection[c] = direction[c] / length;
  }
  this->UseViewDirection = true;
}

void vtkSliceCountEstimator::ClearViewDirection()
{
  this->UseViewDirection = false;
}

int vtkSliceCountEstimator::GetViewCell(const double direction[3], double centre[3])
{
  // The cube face the direction points through (the largest component and its sign: a volume
  // seen from the opposite side shows other features in front, and front to back they do not
  // composite alike), and a kViewBins x kViewBins grid on that face, even in angle (each cell
  // 90 / kViewBins degrees wide about each of the face's two axes).
  int major = 0;
  for (int c = 1; c < 3; ++c)
  {
    if (std::abs(direction[c]) > std::abs(direction[major]))
    {
      major = c;
    }
  }
  const int negative = direction[major] < 0.0 ? 1 : 0;
  const int u = (major + 1) % 3, v = (major + 2) % 3;
  const double quarter = 0.25 * vtkMath::Pi();
  auto bin = [quarter](double x)
  {
    const double angle = std::atan(x) / quarter; // -1..1 over the face
    return std::min(kViewBins - 1, std::max(0, static_cast<int>((angle + 1.0) * 0.5 * kViewBins)));
  };
  const int bu = bin(direction[u] / std::abs(direction[major]));
  const int bv = bin(direction[v] / std::abs(direction[major]));
  centre[major] = negative ? -1.0 : 1.0;
  centre[u] = std::tan(quarter * (2.0 * (bu + 0.5) / kViewBins - 1.0));
  centre[v] = std::tan(quarter * (2.0 * (bv + 0.5) / kViewBins - 1.0));
  vtkMath::Normalize(centre);
  return ((2 * major + negative) * kViewBins + bu) * kViewBins + bv;
}

bool vtkSliceCountEstimator::Update()
{
  Internals& in = *this->Internal;
  vtkMTimeType inputsTime = this->GetMTime();
  for (vtkObject* o : { static_cast<vtkObject*>(this->Image.GetPointer()),
         static_cast<vtkObject*>(this->Scalars.GetPointer()),
         static_cast<vtkObject*>(this->Property.GetPointer()) })
  {
    inputsTime = o ? std::max(inputsTime, o->GetMTime()) : inputsTime;
  }
  double cellDirection[3] = { 0.0, 0.0, 1.0 };
  const int cell = this->UseViewDirection ? GetViewCell(this->ViewDirection, cellDirection) : -1;
  if (this->BuildCount > 0 && inputsTime <= this->BuildMTime)
  {
    auto found = in.Choices.find(cell);
    if (found != in.Choices.end())
    {
      this->SlicesPerVoxel = found->second.SlicesPerVoxel;
      this->EstimatedError = found->second.Error;
      this->NumberOfRays = found->second.Rays;
      return true;
    }
  }
  else
  {
    // The inputs changed: everything cached goes.
    in.Choices.clear();
    in.Values.clear();
    for (auto& table : in.Segments)
    {
      table = nullptr;
    }
  }
  if (!this->Image || !this->Scalars || !this->Property)
  {
    vtkErrorMacro("Update needs an image, its scalars and a volume property");
    return false;
  }

  if (in.Values.empty() && !in.Load(this))
  {
    return false;
  }

  // The rays, each integrated finely once; only those the fine integral sees something along
  // count (the pixels the volume covers: the error the target is stated for).
  std::vector<Ray> rays;
  double secondWeight = 0.0; // axis-aligned, with a view: the second stack's share
  in.CastAllRays(this, cell, rays, secondWeight);

  const double minEdge = in.MinEdge;
  // The candidates from the fewest slices up; the first whose RMSE meets the target is chosen.
  // Pre-integrated, a candidate's slabs are looked up in the table the mapper builds for that
  // spacing, segments of other lengths corrected as the mapper corrects them.
  Internals::Choice choice = { kCandidates[kNumberOfCandidates - 1], 0.0,
    static_cast<int>(rays.size()) };
  int fineSteps = kFineStepsPerVoxel;
  for (int c = 0; c < kNumberOfCandidates; ++c)
  {
    const double spacing0 = minEdge / kCandidates[c];
    if (fineSteps < 2.0 * kCandidates[c])
    {
      fineSteps = static_cast<int>(std::ceil(2.0 * kCandidates[c]));
      vtkSMPTools::For(0, static_cast<vtkIdType>(rays.size()),
        [&](vtkIdType first, vtkIdType last)
        {
          for (vtkIdType n = first; n < last; ++n)
          {
            in.IntegrateFinely(rays[n], fineSteps);
          }
        });
    }
    vtkTransferFunctionAdaptor* segments = nullptr;
    if (this->PreIntegration)
    {
      segments = in.SegmentTable(c, spacing0, this->Property);
      if (!segments)
      {
        vtkErrorMacro("The pre-integrated table cannot be built");
        return false;
      }
    }
    const double rmse = in.CandidateError(rays, spacing0, segments, this->CellData, secondWeight);
    choice.SlicesPerVoxel = kCandidates[c];
    choice.Error = rmse;
    if (rmse <= this->TargetError)
    {
      break;
    }
  }
  in.Choices[cell] = choice;
  this->SlicesPerVoxel = choice.SlicesPerVoxel;
  this->EstimatedError = choice.Error;
  this->NumberOfRays = choice.Rays;
  this->BuildMTime = inputsTime;
  ++this->BuildCount;
  return true;
}

void vtkSliceCountEstimator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TargetError: " << this->TargetError << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "AxisAligned: " << this->AxisAligned << "\n";
  os << indent << "StackBlendBand: " << this->StackBlendBand << "\n";
  os << indent << "UseViewDirection: " << this->UseViewDirection << "\n";
  os << indent << "SlicesPerVoxel: " << this->SlicesPerVoxel << " (estimated RMSE "
     << this->EstimatedError << " over " << this->NumberOfRays << " rays)\n";
}
