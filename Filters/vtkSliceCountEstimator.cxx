#include "vtkSliceCountEstimator.h"

#include "vtkDataArray.h"
#include "vtkEmissionAbsorptionPrivate.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkSliceCountEstimator);

namespace
{
// The ladder of candidates (slices per voxel), neighbours at most 1.5x apart.
constexpr double kCandidates[] = { 0.25, 0.5, 1, 1.5, 2, 3, 4, 6, 8, 12, 16 };
constexpr int kNumberOfCandidates = sizeof(kCandidates) / sizeof(kCandidates[0]);
constexpr int kRaysPerSide = 10;
constexpr int kFineStepsPerVoxel = 16;
constexpr int kPreIntegrationPieces = 8;
constexpr double kLatticePhase = 0.37; // where the slice planes fall along a ray, in slabs

using vtkEmissionAbsorptionPrivate::Constant;
using vtkEmissionAbsorptionPrivate::Extinction;
using vtkEmissionAbsorptionPrivate::Optics;
using vtkEmissionAbsorptionPrivate::Over;
using vtkEmissionAbsorptionPrivate::Segment;

// Front to back: the ray so far, then a piece of constant optics behind it.
inline void Add(Segment& ray, const Optics& o, double length)
{
  ray = Over(ray, Constant(o, length));
}
}

vtkSliceCountEstimator::vtkSliceCountEstimator() = default;
vtkSliceCountEstimator::~vtkSliceCountEstimator() = default;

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

bool vtkSliceCountEstimator::Update()
{
  vtkMTimeType inputsTime = this->GetMTime();
  for (vtkObject* o : { static_cast<vtkObject*>(this->Image.GetPointer()),
         static_cast<vtkObject*>(this->Scalars.GetPointer()),
         static_cast<vtkObject*>(this->Property.GetPointer()) })
  {
    inputsTime = o ? std::max(inputsTime, o->GetMTime()) : inputsTime;
  }
  if (this->BuildCount > 0 && inputsTime <= this->BuildMTime)
  {
    return true;
  }
  if (!this->Image || !this->Scalars || !this->Property)
  {
    vtkErrorMacro("Update needs an image, its scalars and a volume property");
    return false;
  }

  // The field on its grid: point values at the points, cell values at the cell centres (half a
  // point spacing in); positions below are in point-index units.
  int dims[3];
  this->Image->GetDimensions(dims);
  int n[3];
  for (int a = 0; a < 3; ++a)
  {
    n[a] = this->CellData ? std::max(1, dims[a] - 1) : dims[a];
  }
  const double shift = this->CellData ? 0.5 : 0.0;
  const vtkIdType count = static_cast<vtkIdType>(n[0]) * n[1] * n[2];
  if (this->Scalars->GetNumberOfTuples() < count)
  {
    vtkErrorMacro(
      "The scalars hold " << this->Scalars->GetNumberOfTuples() << " tuples, not " << count);
    return false;
  }
  std::vector<float> values(static_cast<size_t>(count));
  for (vtkIdType i = 0; i < count; ++i)
  {
    values[i] = static_cast<float>(this->Scalars->GetComponent(i, 0));
  }
  auto field = [&](const double p[3])
  {
    int i0[3];
    double f[3];
    for (int a = 0; a < 3; ++a)
    {
      const double q = std::min(n[a] - 1.0, std::max(0.0, p[a] - shift));
      i0[a] = std::min(std::max(n[a] - 2, 0), static_cast<int>(q));
      f[a] = n[a] > 1 ? q - i0[a] : 0.0;
    }
    double v = 0.0;
    for (int c = 0; c < 8; ++c)
    {
      const int d[3] = { c & 1, (c >> 1) & 1, (c >> 2) & 1 };
      double w = 1.0;
      vtkIdType index = 0, stride = 1;
      for (int a = 0; a < 3; ++a)
      {
        w *= d[a] ? f[a] : 1.0 - f[a];
        index += std::min(i0[a] + d[a], n[a] - 1) * stride;
        stride *= n[a];
      }
      if (w > 0.0)
      {
        v += w * values[index];
      }
    }
    return v;
  };

  // The transfer function for the unit distance (VTK's ScalarOpacityUnitDistance).
  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetVolumeProperty(this->Property, 0);
  const double unit = this->Property->GetScalarOpacityUnitDistance(0);
  tf->SetSampleDistance(unit);
  if (!tf->Update())
  {
    vtkErrorMacro("The transfer function cannot be tabulated");
    return false;
  }
  auto optics = [&](double s)
  {
    double rgba[4];
    tf->MapScalar(s, rgba);
    Optics o;
    const double a = std::min(rgba[3], 1.0 - 1e-12);
    for (int c = 0; c < 3; ++c)
    {
      o.Colour[c] = a > 0.0 ? rgba[c] / a : 0.0;
    }
    o.Tau = Extinction(a, unit);
    return o;
  };

  // World geometry (axis-aligned box from the spacing; the direction matrix and the prop's
  // matrix change where rays go, not how finely they must be sampled).
  double spacing[3];
  this->Image->GetSpacing(spacing);
  double box[3], minEdge = VTK_DOUBLE_MAX;
  for (int a = 0; a < 3; ++a)
  {
    box[a] = (dims[a] - 1) * std::abs(spacing[a]);
    if (dims[a] > 1)
    {
      minEdge = std::min(minEdge, std::abs(spacing[a]));
    }
  }
  if (!(minEdge > 0.0) || minEdge == VTK_DOUBLE_MAX)
  {
    vtkErrorMacro("The volume encloses nothing (dimensions " << dims[0] << " x " << dims[1] << " x "
                                                             << dims[2] << ")");
    return false;
  }
  const double centre[3] = { 0.5 * box[0], 0.5 * box[1], 0.5 * box[2] };
  const double radius = 0.5 * vtkMath::Norm(box);
  const std::array<std::array<double, 3>, 4> directions = { { { 1.0, 0.13, 0.07 },
    { 0.11, 1.0, 0.05 }, { 0.06, 0.12, 1.0 }, { 1.0, 1.0, 1.0 } } };

  std::vector<double> squaredErrors(kNumberOfCandidates, 0.0);
  int rays = 0;
  for (auto dir : directions)
  {
    vtkMath::Normalize(dir.data());
    double u[3], v[3];
    vtkMath::Perpendiculars(dir.data(), u, v, 0.0);
    for (int i = 0; i < kRaysPerSide; ++i)
    {
      for (int j = 0; j < kRaysPerSide; ++j)
      {
        const double a = radius * (2.0 * (i + 0.5) / kRaysPerSide - 1.0);
        const double b = radius * (2.0 * (j + 0.5) / kRaysPerSide - 1.0);
        double origin[3];
        for (int c = 0; c < 3; ++c)
        {
          origin[c] = centre[c] + a * u[c] + b * v[c] - radius * dir[c];
        }
        // The chord through the box [0, box].
        double t0 = 0.0, t1 = 2.0 * radius;
        for (int c = 0; c < 3; ++c)
        {
          if (std::abs(dir[c]) < 1e-12)
          {
            if (origin[c] < 0.0 || origin[c] > box[c])
            {
              t1 = -1.0;
            }
            continue;
          }
          double ta = (0.0 - origin[c]) / dir[c], tb = (box[c] - origin[c]) / dir[c];
          t0 = std::max(t0, std::min(ta, tb));
          t1 = std::min(t1, std::max(ta, tb));
        }
        if (!(t1 - t0 > 1e-6 * minEdge))
        {
          continue;
        }
        auto scalarAt = [&](double t)
        {
          double p[3];
          for (int c = 0; c < 3; ++c)
          {
            p[c] = (origin[c] + t * dir[c]) / std::abs(spacing[c]);
          }
          return field(p);
        };
        // The integral, finely.
        Segment exact;
        const int fine =
          std::max(1, static_cast<int>(std::ceil((t1 - t0) / minEdge * kFineStepsPerVoxel)));
        const double dt = (t1 - t0) / fine;
        for (int k = 0; k < fine; ++k)
        {
          Add(exact, optics(scalarAt(t0 + (k + 0.5) * dt)), dt);
        }
        // The mapper's slabs at each candidate spacing.
        for (int c = 0; c < kNumberOfCandidates; ++c)
        {
          const double h = minEdge / kCandidates[c];
          Segment slabs;
          const int kFirst = static_cast<int>(std::floor(t0 / h - kLatticePhase - 0.5));
          for (int k = kFirst;; ++k)
          {
            const double plane = (k + kLatticePhase) * h;
            const double lo = std::max(t0, plane - 0.5 * h), hi = std::min(t1, plane + 0.5 * h);
            if (lo >= t1)
            {
              break;
            }
            if (!(hi > lo))
            {
              continue;
            }
            if (this->PreIntegration)
            {
              const double sf = scalarAt(lo), sb = scalarAt(hi);
              for (int q = 0; q < kPreIntegrationPieces; ++q)
              {
                const double f = (q + 0.5) / kPreIntegrationPieces;
                Add(slabs, optics(sf + f * (sb - sf)), (hi - lo) / kPreIntegrationPieces);
              }
            }
            else
            {
              Add(slabs, optics(scalarAt(std::min(hi, std::max(lo, plane)))), hi - lo);
            }
          }
          double e2 = (slabs.A - exact.A) * (slabs.A - exact.A);
          for (int ch = 0; ch < 3; ++ch)
          {
            e2 += (slabs.C[ch] - exact.C[ch]) * (slabs.C[ch] - exact.C[ch]);
          }
          squaredErrors[c] += 0.25 * e2;
        }
        ++rays;
      }
    }
  }
  this->NumberOfRays = rays;
  this->SlicesPerVoxel = kCandidates[kNumberOfCandidates - 1];
  this->EstimatedError = 0.0;
  for (int c = 0; c < kNumberOfCandidates; ++c)
  {
    const double rmse = rays > 0 ? std::sqrt(squaredErrors[c] / rays) : 0.0;
    this->SlicesPerVoxel = kCandidates[c];
    this->EstimatedError = rmse;
    if (rmse <= this->TargetError)
    {
      break;
    }
  }
  this->BuildMTime = inputsTime;
  ++this->BuildCount;
  return true;
}

void vtkSliceCountEstimator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TargetError: " << this->TargetError << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "SlicesPerVoxel: " << this->SlicesPerVoxel << " (estimated RMSE "
     << this->EstimatedError << " over " << this->NumberOfRays << " rays)\n";
}
