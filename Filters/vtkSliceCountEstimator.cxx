#include "vtkSliceCountEstimator.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkDataArray.h"
#include "vtkEmissionAbsorptionPrivate.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

vtkStandardNewMacro(vtkSliceCountEstimator);

namespace
{
// The ladder of candidates (slices per voxel): 1.33x or 1.5x apart.
constexpr double kCandidates[] = { 0.125, 0.1875, 0.25, 0.375, 0.5, 0.75, 1, 1.5, 2, 3, 4, 6, 8, 12,
  16 };
constexpr int kNumberOfCandidates = sizeof(kCandidates) / sizeof(kCandidates[0]);
constexpr int kRaysPerSide = 10;
// The fine integral's midpoint steps per voxel: 8, and at least twice the candidate's slices
// (16 changed no estimate of TestPreIntegration by more than 3%; 4 was off on Marschner-Lobb).
constexpr int kFineStepsPerVoxel = 8;
// With a view direction: one grid of kViewRaysPerSide^2 rays about the direction; its cell (of
// kViewBins^2 on each of the six cube faces, 18 degrees wide each way) keeps the choice.
constexpr int kViewRaysPerSide = 20;
// Fewer rays than this seeing anything (a small or sparse volume on its grid) and the grid is made
// finer, up to kMaxRaysPerSide a side: an RMSE from a few dozen rays is mostly chance (six small
// blobs: 25 rays of 400, the estimate 0.37x the rendered error).
constexpr int kMinSeeingRays = 256;
constexpr int kMaxRaysPerSide = 64;
// Blocks of the occupancy grid that lets rays through nothing visible go unintegrated.
constexpr int kBlock = 8;
constexpr int kViewBins = 5;
// Half the spread of the rays' directions about the view direction, in tangent units: a cell's
// width (90 / kViewBins degrees: 18 degrees, tan 9 degrees = 0.16).
constexpr double kViewSpread = 0.16;

// The radical inverse of k in `base` (a Halton sequence's coordinate), in [0, 1).
double Halton(int k, int base)
{
  double result = 0.0, f = 1.0;
  for (; k > 0; k /= base)
  {
    f /= base;
    result += f * (k % base);
  }
  return result;
}

constexpr double kLatticePhase = 0.37; // where the slice planes fall along a ray, in slabs

using vtkEmissionAbsorptionPrivate::Constant;
using vtkEmissionAbsorptionPrivate::CorrectOpacity;
using vtkEmissionAbsorptionPrivate::Extinction;
using vtkEmissionAbsorptionPrivate::Optics;
using vtkEmissionAbsorptionPrivate::Over;
using vtkEmissionAbsorptionPrivate::Segment;

// Front to back: the ray so far, then a piece of constant optics behind it.
inline void Add(Segment& ray, const Optics& o, double length)
{
  ray = Over(ray, Constant(o, length));
}

// A pre-integrated table entry (premultiplied, for the table's segment length) stretched to
// `ratio` times that length, as the mapper's shader does: 1 - (1 - a)^ratio, colour rescaled.
inline Segment Stretched(const double rgba[4], double ratio)
{
  Segment s;
  const double a = rgba[3];
  s.A = CorrectOpacity(a, ratio);
  const double scale = a > 1e-7 ? s.A / a : ratio;
  for (int c = 0; c < 3; ++c)
  {
    s.C[c] = rgba[c] * scale;
  }
  return s;
}
}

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

// What stays valid while the data and the property do: the field, the tables, and the choice
// for each view cell already estimated.
struct vtkSliceCountEstimator::Internals
{
  int N[3] = { 0, 0, 0 };
  double Shift = 0.0;
  bool Nearest = false; // the property's interpolation: nearest, else trilinear
  double Spacing[3] = { 1.0, 1.0, 1.0 };
  double Box[3] = { 0.0, 0.0, 0.0 };
  double MinEdge = 1.0;
  std::vector<float> Values;
  vtkNew<vtkTransferFunctionAdaptor> Table; // the 1D table for the unit distance
  // Occupancy: blocks of kBlock cells (kBlock + 1 nodes a side, so every sample's interpolation
  // footprint lies in the block holding it), visible where the table's opacity is above zero
  // anywhere over the block's range of values.
  int Blocks[3] = { 1, 1, 1 };
  std::vector<char> BlockVisible;
  double Unit = 1.0;
  // Pre-integrated tables, one per candidate spacing (built when a candidate is first tried).
  std::array<vtkSmartPointer<vtkTransferFunctionAdaptor>, kNumberOfCandidates> Segments;
  struct Choice
  {
    double SlicesPerVoxel;
    double Error;
    int Rays;
  };
  std::map<int, Choice> Choices; // by view cell (-1: the four fixed directions)

  double Field(const double p[3]) const
  {
    if (this->Nearest)
    {
      // The texel whose cell holds the point (GL's nearest filtering of the texture).
      vtkIdType index = 0, stride = 1;
      for (int a = 0; a < 3; ++a)
      {
        const double q = p[a] - this->Shift;
        const int i = std::min(this->N[a] - 1, std::max(0, static_cast<int>(std::floor(q + 0.5))));
        index += i * stride;
        stride *= this->N[a];
      }
      return this->Values[index];
    }
    int i0[3];
    double f[3];
    for (int a = 0; a < 3; ++a)
    {
      const double q = std::min(this->N[a] - 1.0, std::max(0.0, p[a] - this->Shift));
      i0[a] = std::min(std::max(this->N[a] - 2, 0), static_cast<int>(q));
      f[a] = this->N[a] > 1 ? q - i0[a] : 0.0;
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
        index += std::min(i0[a] + d[a], this->N[a] - 1) * stride;
        stride *= this->N[a];
      }
      if (w > 0.0)
      {
        v += w * this->Values[index];
      }
    }
    return v;
  }

  Optics Classify(double s) const
  {
    double rgba[4];
    this->Table->MapScalar(s, rgba);
    Optics o;
    const double a = std::min(rgba[3], 1.0 - 1e-12);
    for (int c = 0; c < 3; ++c)
    {
      o.Colour[c] = a > 0.0 ? rgba[c] / a : 0.0;
    }
    o.Tau = Extinction(a, this->Unit);
    return o;
  }

  // The largest opacity the table gives a scalar in [lo, hi] (its entries that linear or nearest
  // filtering can reach from there).
  double MaxOpacity(double lo, double hi) const
  {
    const int n = this->Table->GetTableSize();
    double scale, shift;
    this->Table->GetTextureCoordinateTransform(scale, shift);
    const double t0 = std::min(1.0, std::max(0.0, lo * scale + shift)) * n - 0.5;
    const double t1 = std::min(1.0, std::max(0.0, hi * scale + shift)) * n - 0.5;
    const int i0 = std::max(0, static_cast<int>(std::floor(std::min(t0, t1))));
    const int i1 = std::min(n - 1, static_cast<int>(std::ceil(std::max(t0, t1))));
    const float* v = this->Table->GetTable();
    double best = 0.0;
    for (int i = i0; i <= i1; ++i)
    {
      best = std::max(best, static_cast<double>(v[4 * i + 3]));
    }
    return best;
  }

  void BuildOccupancy()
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
              this
                ->BlockVisible[(static_cast<size_t>(bz) * this->Blocks[1] + by) * this->Blocks[0] +
                  bx] = vmin <= vmax && this->MaxOpacity(vmin, vmax) > 0.0;
            }
      });
  }

  // Whether the chord [t0, t1] of the ray origin + t direction (box coordinates, world units)
  // passes through a visible block (a 3D digital differential analyser over the blocks). False
  // means the ray sees nothing at all: every sample along it is transparent.
  bool MaySee(const double origin[3], const double direction[3], double t0, double t1) const
  {
    double q0[3], dq[3], tMax[3], tDelta[3];
    int b[3], step[3];
    for (int a = 0; a < 3; ++a)
    {
      q0[a] = (origin[a] + t0 * direction[a]) / this->Spacing[a] - this->Shift;
      dq[a] = direction[a] / this->Spacing[a];
      b[a] =
        std::min(this->Blocks[a] - 1, std::max(0, static_cast<int>(std::floor(q0[a] / kBlock))));
      if (dq[a] > 0.0)
      {
        step[a] = 1;
        tMax[a] = t0 + ((b[a] + 1) * kBlock - q0[a]) / dq[a];
        tDelta[a] = kBlock / dq[a];
      }
      else if (dq[a] < 0.0)
      {
        step[a] = -1;
        tMax[a] = t0 + (b[a] * kBlock - q0[a]) / dq[a];
        tDelta[a] = -kBlock / dq[a];
      }
      else
      {
        step[a] = 0;
        tMax[a] = VTK_DOUBLE_MAX;
        tDelta[a] = VTK_DOUBLE_MAX;
      }
    }
    for (;;)
    {
      if (this
            ->BlockVisible[(static_cast<size_t>(b[2]) * this->Blocks[1] + b[1]) * this->Blocks[0] +
              b[0]])
      {
        return true;
      }
      int a = 0;
      for (int c = 1; c < 3; ++c)
      {
        a = tMax[c] < tMax[a] ? c : a;
      }
      if (tMax[a] > t1)
      {
        return false;
      }
      b[a] += step[a];
      if (b[a] < 0 || b[a] >= this->Blocks[a])
      {
        return false;
      }
      tMax[a] += tDelta[a];
    }
  }
};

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

  if (in.Values.empty())
  {
    // The field on its grid: point values at the points, cell values at the cell centres (half a
    // point spacing in); positions below are in point-index units.
    int dims[3];
    this->Image->GetDimensions(dims);
    for (int a = 0; a < 3; ++a)
    {
      in.N[a] = this->CellData ? std::max(1, dims[a] - 1) : dims[a];
    }
    in.Shift = this->CellData ? 0.5 : 0.0;
    in.Nearest = this->Property->GetInterpolationType() == VTK_NEAREST_INTERPOLATION;
    const vtkIdType count = static_cast<vtkIdType>(in.N[0]) * in.N[1] * in.N[2];
    if (this->Scalars->GetNumberOfTuples() < count)
    {
      vtkErrorMacro(
        "The scalars hold " << this->Scalars->GetNumberOfTuples() << " tuples, not " << count);
      return false;
    }
    // World geometry (axis-aligned box from the spacing; the direction matrix and the prop's
    // matrix change where rays go, not how finely they must be sampled).
    double spacing[3];
    this->Image->GetSpacing(spacing);
    double minEdge = VTK_DOUBLE_MAX;
    for (int a = 0; a < 3; ++a)
    {
      in.Spacing[a] = std::abs(spacing[a]);
      in.Box[a] = (dims[a] - 1) * in.Spacing[a];
      if (dims[a] > 1)
      {
        minEdge = std::min(minEdge, in.Spacing[a]);
      }
    }
    if (!(minEdge > 0.0) || minEdge == VTK_DOUBLE_MAX)
    {
      vtkErrorMacro("The volume encloses nothing (dimensions " << dims[0] << " x " << dims[1]
                                                               << " x " << dims[2] << ")");
      return false;
    }
    in.MinEdge = minEdge;
    // The transfer function for the unit distance (VTK's ScalarOpacityUnitDistance).
    in.Table->SetVolumeProperty(this->Property, 0);
    in.Unit = this->Property->GetScalarOpacityUnitDistance(0);
    in.Table->SetSampleDistance(in.Unit);
    if (!in.Table->Update())
    {
      vtkErrorMacro("The transfer function cannot be tabulated");
      return false;
    }
    in.Values.resize(static_cast<size_t>(count));
    for (vtkIdType i = 0; i < count; ++i)
    {
      in.Values[i] = static_cast<float>(this->Scalars->GetComponent(i, 0));
    }
    in.BuildOccupancy();
  }

  const double* box = in.Box;
  const double minEdge = in.MinEdge;
  const double centre[3] = { 0.5 * box[0], 0.5 * box[1], 0.5 * box[2] };
  const double radius = 0.5 * vtkMath::Norm(box);
  std::vector<std::array<double, 3>> directions;
  int raysPerSide = kRaysPerSide;
  if (cell >= 0)
  {
    // About the direction itself (the first view of its cell, usually the still frame after a
    // motion), whose choice the cell keeps for the views after it.
    directions.push_back(
      { this->ViewDirection[0], this->ViewDirection[1], this->ViewDirection[2] });
    raysPerSide = kViewRaysPerSide;
  }
  else
  {
    directions = { { 1.0, 0.13, 0.07 }, { 0.11, 1.0, 0.05 }, { 0.06, 0.12, 1.0 },
      { 1.0, 1.0, 1.0 } };
  }

  // The rays, each integrated finely once; only those the fine integral sees something along
  // count (the pixels the volume covers: the error the target is stated for).
  struct Ray
  {
    double Origin[3];
    double Direction[3];
    double T0, T1;
    double LatticeStep; // view-aligned: the distance between slice planes per unit spacing
    int Major;          // axis-aligned: the stack's axis (its quads' lattice); else -1
    int Second;         // axis-aligned: the stack blended with it near a switch
    Segment Exact;
  };
  auto scalarAt = [&](const Ray& ray, double t)
  {
    double p[3];
    for (int c = 0; c < 3; ++c)
    {
      p[c] = (ray.Origin[c] + t * ray.Direction[c]) / in.Spacing[c];
    }
    return in.Field(p);
  };
  auto integrateFinely = [&](Ray& ray, int stepsPerVoxel)
  {
    const int fine =
      std::max(1, static_cast<int>(std::ceil((ray.T1 - ray.T0) / minEdge * stepsPerVoxel)));
    const double dt = (ray.T1 - ray.T0) / fine;
    ray.Exact = Segment();
    for (int k = 0; k < fine; ++k)
    {
      Add(ray.Exact, in.Classify(scalarAt(ray, ray.T0 + (k + 0.5) * dt)), dt);
    }
  };
  std::vector<Ray> rays;
  double secondWeight = 0.0; // axis-aligned, with a view: the second stack's share
  // The rays of a grid of perSide x perSide across the bounding sphere, for each direction.
  auto castRays = [&](int perSide)
  {
    rays.clear();
    for (auto dir : directions)
    {
      vtkMath::Normalize(dir.data());
      // Slices: view-aligned, normal to the view direction; axis-aligned, normal to the index axis
      // nearest it. A ray crosses them 1/|cos| of the spacing apart (cos with that normal).
      int major = -1, second = -1;
      if (this->AxisAligned)
      {
        major = 0;
        for (int c = 1; c < 3; ++c)
        {
          major = std::abs(dir[c]) > std::abs(dir[major]) ? c : major;
        }
        for (int c = 0; c < 3; ++c)
        {
          second =
            c != major && (second < 0 || std::abs(dir[c]) > std::abs(dir[second])) ? c : second;
        }
        auto degrees = [](double cosine)
        { return std::acos(std::min(1.0, std::abs(cosine))) * 180.0 / vtkMath::Pi(); };
        secondWeight = vtkAxisAlignedSliceGeometry::ComputeBlendWeight(
          degrees(dir[major]), degrees(dir[second]), this->StackBlendBand);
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
            if (!in.MaySee(ray.Origin, ray.Direction, t0, t1))
            {
              continue; // nothing visible along it: it would not count
            }
            integrateFinely(ray, kFineStepsPerVoxel);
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
  };
  castRays(raysPerSide);
  if (static_cast<int>(rays.size()) < kMinSeeingRays && raysPerSide < kMaxRaysPerSide)
  {
    // Too few rays see anything for a steady RMSE: a grid fine enough for about kMinSeeingRays.
    const double finer = raysPerSide *
      std::sqrt(static_cast<double>(kMinSeeingRays) / std::max<size_t>(rays.size(), 4));
    castRays(std::min(kMaxRaysPerSide, static_cast<int>(std::ceil(finer))));
  }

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
            integrateFinely(rays[n], fineSteps);
          }
        });
    }
    vtkTransferFunctionAdaptor* segments = nullptr;
    if (this->PreIntegration)
    {
      if (!in.Segments[c])
      {
        in.Segments[c] = vtkSmartPointer<vtkTransferFunctionAdaptor>::New();
        in.Segments[c]->SetVolumeProperty(this->Property, 0);
        in.Segments[c]->SetPreIntegration(true);
        in.Segments[c]->SetSampleDistance(spacing0);
        if (!in.Segments[c]->Update())
        {
          in.Segments[c] = nullptr;
          vtkErrorMacro("The pre-integrated table cannot be built");
          return false;
        }
      }
      segments = in.Segments[c];
    }
    // One ray through the slabs of the view-aligned lattice (axis < 0) or of stack `axis`:
    // its quads spacing0 apart along the axis and symmetric about the box centre
    // (vtkAxisAlignedSliceGeometry's lattice), so at one slice per voxel on the voxel planes.
    auto composite = [&](const Ray& ray, int axis)
    {
      double h = spacing0 * ray.LatticeStep;
      double planeZero = kLatticePhase * h; // the view's lattice phase: a fixed one here
      if (axis >= 0)
      {
        h = spacing0 / std::max(1e-3, std::abs(ray.Direction[axis]));
        // The stack's own rate per plane: spacing0 apart in world units.
        const double quads = vtkAxisAlignedSliceGeometry::GetLatticeCount(
          in.N[axis], this->CellData, in.Spacing[axis] / spacing0);
        const double base = 0.5 * box[axis] - 0.5 * (quads - 1.0) * spacing0;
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
          const double sMiddle = scalarAt(ray, middle);
          double front[4], back[4];
          segments->MapSegment(scalarAt(ray, lo), sMiddle, front);
          segments->MapSegment(sMiddle, scalarAt(ray, hi), back);
          slabs = Over(slabs, Stretched(front, (middle - lo) / spacing0));
          slabs = Over(slabs, Stretched(back, (hi - middle) / spacing0));
        }
        else
        {
          Add(slabs, in.Classify(scalarAt(ray, std::min(hi, std::max(lo, plane)))), hi - lo);
        }
      }
      return slabs;
    };
    // Each ray's squared error in parallel, summed in ray order (the same estimate on any
    // number of threads).
    std::vector<double> squared(rays.size(), 0.0);
    vtkSMPTools::For(0, static_cast<vtkIdType>(rays.size()),
      [&](vtkIdType first, vtkIdType last)
      {
        for (vtkIdType n = first; n < last; ++n)
        {
          const Ray& ray = rays[n];
          Segment slabs = composite(ray, ray.Major);
          if (ray.Major >= 0 && secondWeight > 0.0)
          {
            // Near a stack switch the mapper draws (1 - w) major + w second stack.
            const Segment second = composite(ray, ray.Second);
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
    const double rmse = rays.empty() ? 0.0 : std::sqrt(squaredError / rays.size());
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
