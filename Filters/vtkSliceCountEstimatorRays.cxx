#include "vtkSliceCountEstimatorPrivate.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkMath.h"
#include "vtkSMPTools.h"

namespace vtkSliceCountEstimatorPrivate
{
namespace
{
// Axis-aligned: the stack of the index axis nearest the direction (`major`), the stack blended
// with it near a switch (`second`) and that one's share.
void ChooseStacks(
  const std::array<double, 3>& dir, double blendBand, int& major, int& second, double& secondWeight)
{
  major = 0;
  for (int c = 1; c < 3; ++c)
  {
    major = std::abs(dir[c]) > std::abs(dir[major]) ? c : major;
  }
  for (int c = 0; c < 3; ++c)
  {
    second = c != major && (second < 0 || std::abs(dir[c]) > std::abs(dir[second])) ? c : second;
  }
  auto degrees = [](double cosine)
  { return std::acos(std::min(1.0, std::abs(cosine))) * 180.0 / vtkMath::Pi(); };
  secondWeight = vtkAxisAlignedSliceGeometry::ComputeBlendWeight(
    degrees(dir[major]), degrees(dir[second]), blendBand);
}
}

void Cache::CastRays(const std::vector<std::array<double, 3>>& directions, int perSide, int cell,
  bool axisAligned, double blendBand, std::vector<Ray>& rays, double& secondWeight) const
{
  const double* box = this->Box;
  const double minEdge = this->MinEdge;
  const double centre[3] = { 0.5 * box[0], 0.5 * box[1], 0.5 * box[2] };
  const double radius = 0.5 * vtkMath::Norm(box);
  rays.clear();
  for (auto dir : directions)
  {
    vtkMath::Normalize(dir.data());
    // Slices: view-aligned, normal to the view direction; axis-aligned, normal to the index axis
    // nearest it. A ray crosses them 1/|cos| of the spacing apart (cos with that normal).
    int major = -1, second = -1;
    if (axisAligned)
    {
      ChooseStacks(dir, blendBand, major, second, secondWeight);
    }
    double du[3], dv[3];
    vtkMath::Perpendiculars(dir.data(), du, dv, 0.0);
    // The grid's rays in parallel (each ray on its own: its chord, whether it may see
    // anything, its fine integral), kept in grid order.
    std::vector<Ray> grid(static_cast<size_t>(perSide) * perSide);
    std::vector<char> sees(grid.size(), 0);
    vtkSMPTools::For(0, static_cast<vtkIdType>(grid.size()),
      [&](vtkIdType first, vtkIdType last)
      {
        for (vtkIdType n = first; n < last; ++n)
        {
          const int i = static_cast<int>(n / perSide), j = static_cast<int>(n % perSide);
          // With a view, each ray's direction is spread over a cell's width (a Halton point in
          // +-kViewSpread of the direction): a perspective view's rays fan out, and a ray
          // exactly along a column of voxels is not typical.
          double rd[3] = { dir[0], dir[1], dir[2] };
          if (cell >= 0)
          {
            const int k = i * perSide + j + 1;
            const double su = kViewSpread * (2.0 * Halton(k, 2) - 1.0);
            const double sv = kViewSpread * (2.0 * Halton(k, 3) - 1.0);
            for (int c = 0; c < 3; ++c)
            {
              rd[c] = dir[c] + su * du[c] + sv * dv[c];
            }
            vtkMath::Normalize(rd);
          }
          double u[3], v[3];
          vtkMath::Perpendiculars(rd, u, v, 0.0);
          Ray& ray = grid[n];
          const double a = radius * (2.0 * (i + 0.5) / perSide - 1.0);
          const double b = radius * (2.0 * (j + 0.5) / perSide - 1.0);
          for (int c = 0; c < 3; ++c)
          {
            ray.Origin[c] = centre[c] + a * u[c] + b * v[c] - radius * rd[c];
            ray.Direction[c] = rd[c];
          }
          const double latticeStep =
            1.0 / std::max(1e-3, std::abs(vtkMath::Dot(rd, dir.data()))); // view-aligned planes
          // The chord through the box [0, box].
          double t0 = 0.0, t1 = 2.0 * radius;
          for (int c = 0; c < 3; ++c)
          {
            if (std::abs(rd[c]) < 1e-12)
            {
              if (ray.Origin[c] < 0.0 || ray.Origin[c] > box[c])
              {
                t1 = -1.0;
              }
              continue;
            }
            double ta = (0.0 - ray.Origin[c]) / rd[c], tb = (box[c] - ray.Origin[c]) / rd[c];
            t0 = std::max(t0, std::min(ta, tb));
            t1 = std::min(t1, std::max(ta, tb));
          }
          if (!(t1 - t0 > 1e-6 * minEdge))
          {
            continue;
          }
          ray.T0 = t0;
          ray.T1 = t1;
          ray.LatticeStep = latticeStep;
          ray.Major = major;
          ray.Second = second;
          if (!this->MaySee(ray.Origin, ray.Direction, t0, t1))
          {
            continue; // nothing visible along it: it would not count
          }
          this->IntegrateFinely(ray, kFineStepsPerVoxel);
          sees[n] = ray.Exact.A > 0.0;
        }
      });
    for (size_t n = 0; n < grid.size(); ++n)
    {
      if (sees[n])
      {
        rays.push_back(grid[n]);
      }
    }
  }
}

// One ray through the slabs of the view-aligned lattice (axis < 0) or of stack `axis`:
// its quads spacing0 apart along the axis and symmetric about the box centre
// (vtkAxisAlignedSliceGeometry's lattice), so at one slice per voxel on the voxel planes.
Segment Cache::Composite(const Ray& ray, int axis, double spacing0,
  vtkTransferFunctionAdaptor* segments, bool cellData) const
{
  double h = spacing0 * ray.LatticeStep;
  double planeZero = kLatticePhase * h; // the view's lattice phase: a fixed one here
  if (axis >= 0)
  {
    h = spacing0 / std::max(1e-3, std::abs(ray.Direction[axis]));
    // The stack's own rate per plane: spacing0 apart in world units.
    const double quads = vtkAxisAlignedSliceGeometry::GetLatticeCount(
      this->N[axis], cellData, this->Spacing[axis] / spacing0);
    const double base = 0.5 * this->Box[axis] - 0.5 * (quads - 1.0) * spacing0;
    planeZero = (base - ray.Origin[axis]) / ray.Direction[axis];
  }
  Segment slabs;
  const int kFirst = static_cast<int>(std::floor((ray.T0 - planeZero) / h - 0.5));
  for (int k = kFirst;; ++k)
  {
    const double plane = planeZero + k * h;
    const double lo = std::max(ray.T0, plane - 0.5 * h);
    const double hi = std::min(ray.T1, plane + 0.5 * h);
    if (lo >= ray.T1)
    {
      break;
    }
    if (!(hi > lo))
    {
      continue;
    }
    if (segments)
    {
      // Two segments through the slice's own sample, as the mapper's slab.
      const double middle = std::min(hi, std::max(lo, plane));
      const double sMiddle = this->ScalarAt(ray, middle);
      double front[4], back[4];
      segments->MapSegment(this->ScalarAt(ray, lo), sMiddle, front);
      segments->MapSegment(sMiddle, this->ScalarAt(ray, hi), back);
      slabs = Over(slabs, Stretched(front, (middle - lo) / spacing0));
      slabs = Over(slabs, Stretched(back, (hi - middle) / spacing0));
    }
    else
    {
      Add(slabs, this->Classify(this->ScalarAt(ray, std::min(hi, std::max(lo, plane)))), hi - lo);
    }
  }
  return slabs;
}

double Cache::CandidateError(const std::vector<Ray>& rays, double spacing0,
  vtkTransferFunctionAdaptor* segments, bool cellData, double secondWeight) const
{
  // Each ray's squared error in parallel, summed in ray order (the same estimate on any
  // number of threads).
  std::vector<double> squared(rays.size(), 0.0);
  vtkSMPTools::For(0, static_cast<vtkIdType>(rays.size()),
    [&](vtkIdType first, vtkIdType last)
    {
      for (vtkIdType n = first; n < last; ++n)
      {
        const Ray& ray = rays[n];
        Segment slabs = this->Composite(ray, ray.Major, spacing0, segments, cellData);
        if (ray.Major >= 0 && secondWeight > 0.0)
        {
          // Near a stack switch the mapper draws (1 - w) major + w second stack.
          const Segment second = this->Composite(ray, ray.Second, spacing0, segments, cellData);
          for (int ch = 0; ch < 3; ++ch)
          {
            slabs.C[ch] = (1.0 - secondWeight) * slabs.C[ch] + secondWeight * second.C[ch];
          }
          slabs.A = (1.0 - secondWeight) * slabs.A + secondWeight * second.A;
        }
        double e2 = (slabs.A - ray.Exact.A) * (slabs.A - ray.Exact.A);
        for (int ch = 0; ch < 3; ++ch)
        {
          e2 += (slabs.C[ch] - ray.Exact.C[ch]) * (slabs.C[ch] - ray.Exact.C[ch]);
        }
        squared[n] = 0.25 * e2;
      }
    });
  double squaredError = 0.0;
  for (double e2 : squared)
  {
    squaredError += e2;
  }
  return rays.empty() ? 0.0 : std::sqrt(squaredError / rays.size());
}
}
