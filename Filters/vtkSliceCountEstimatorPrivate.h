// Private to Lamina (not installed, not wrapped).
// vtkSliceCountEstimator's pieces: the ladder of candidates and the estimate's constants, the
// rays, and what stays valid while the data and the property do (Cache: the field, its tables and
// occupancy, the choice for each view cell). vtkSliceCountEstimatorRays.cxx casts the rays and
// measures a candidate's error along them; vtkSliceCountEstimator.cxx loads the cache.
#ifndef vtkSliceCountEstimatorPrivate_h
#define vtkSliceCountEstimatorPrivate_h

#include "vtkEmissionAbsorptionPrivate.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkType.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

class vtkVolumeProperty;

namespace vtkSliceCountEstimatorPrivate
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
inline double Halton(int k, int base)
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

using namespace vtkEmissionAbsorptionPrivate; // the one definition of the optics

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

// One ray of the estimate: its chord through the box, its slices' lattice, its fine integral.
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

// What stays valid while the data and the property do: the field, the tables, and the choice
// for each view cell already estimated.
struct Cache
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
  void BuildOccupancy();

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

  // The field at distance t along the ray (world units).
  double ScalarAt(const Ray& ray, double t) const
  {
    double p[3];
    for (int c = 0; c < 3; ++c)
    {
      p[c] = (ray.Origin[c] + t * ray.Direction[c]) / this->Spacing[c];
    }
    return this->Field(p);
  }

  // The ray's fine integral: stepsPerVoxel midpoint steps per smallest voxel edge.
  void IntegrateFinely(Ray& ray, int stepsPerVoxel) const
  {
    const int fine =
      std::max(1, static_cast<int>(std::ceil((ray.T1 - ray.T0) / this->MinEdge * stepsPerVoxel)));
    const double dt = (ray.T1 - ray.T0) / fine;
    ray.Exact = Segment();
    for (int k = 0; k < fine; ++k)
    {
      Add(ray.Exact, this->Classify(this->ScalarAt(ray, ray.T0 + (k + 0.5) * dt)), dt);
    }
  }

  // The rays of a grid of perSide x perSide across the bounding sphere, for each direction (with
  // a view, `cell` >= 0, each spread over the cell's width), those the fine integral sees
  // something along into `rays`; axis-aligned, `secondWeight` is the second stack's share.
  void CastRays(const std::vector<std::array<double, 3>>& directions, int perSide, int cell,
    bool axisAligned, double blendBand, std::vector<Ray>& rays, double& secondWeight) const;
  // Candidate c's pre-integrated table (the one the mapper builds for its spacing), built when
  // the candidate is first tried; nullptr when it cannot be built.
  vtkTransferFunctionAdaptor* SegmentTable(int c, double spacing0, vtkVolumeProperty* property);
  // One ray through the slabs of the view-aligned lattice (axis < 0) or of stack `axis`,
  // spacing0 apart (pre-integrated through `segments` when not null).
  Segment Composite(const Ray& ray, int axis, double spacing0, vtkTransferFunctionAdaptor* segments,
    bool cellData) const;
  // The candidate's RMSE over the rays (0 without rays).
  double CandidateError(const std::vector<Ray>& rays, double spacing0,
    vtkTransferFunctionAdaptor* segments, bool cellData, double secondWeight) const;
};
}

#endif
