// vtkAxisAlignedSliceGeometry's private parts: its tolerances, the quad lattice of an axis, and
// the state one Compute() passes between its steps (vtkAxisAlignedSliceGeometry.cxx checks
// the inputs and sets up the box, lattices and half-spaces; vtkAxisAlignedSliceQuads.cxx selects
// the axes and builds the quads). Private to the module (not installed).
#ifndef vtkAxisAlignedSliceGeometryPrivate_h
#define vtkAxisAlignedSliceGeometryPrivate_h

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkSliceGeometryPrivate.h" // the shared clipping kernels

#include <algorithm>
#include <cmath>
#include <vector>

namespace vtkAxisAlignedSlicePrivate
{
using namespace vtkSliceGeometryPrivate;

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

inline Lattice MakeLattice(int planes, bool cellData, double slicesPerVoxel)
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

inline double Smoothstep(double u)
{
  u = Clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

// The in-plane axes, lower index first.
inline void InPlaneAxes(int axis, int& u, int& v)
{
  u = axis == 0 ? 1 : 0;
  v = axis == 2 ? 1 : 2;
}
} // namespace vtkAxisAlignedSlicePrivate

// The state of one Compute(): the checked inputs, the box and its lattices, the
// half-spaces, the view's choice of quads and the scratch polygons.
struct vtkAxisAlignedSliceGeometry::Setup
{
  using Vec3 = vtkSliceGeometryPrivate::Vec3;
  double S = 1.0; // SlicesPerVoxel
  double M[16];
  vtkSliceGeometryPrivate::Frame Map;
  Vec3 Column[3];
  double Det = 0.0;
  Vec3 Dop;
  // The box (box coordinates), its width per axis, and the cropped box.
  double Width[3];
  double Lo[3], Hi[3];
  bool Empty = false;
  bool HasArea[3];
  double Size = 0.0; // S_w
  Vec3 Normal[3];
  double PlaneDistance[3];
  double Offset = 0.0; // box coordinate of plane coordinate 0
  vtkAxisAlignedSlicePrivate::Lattice Lattices[3];
  long long First[3], Last[3];
  std::vector<vtkSliceGeometryPrivate::HalfSpace> HalfSpaces;
  std::vector<double> Inputs; // the non-camera inputs, for the quads' cache
  Vec3 Eye;
  // The quads of the slicing axis: below..above bound the quads below and above the eye.
  int Axis = -1;
  long long Below = 0, Above = 0;
  vtkSliceGeometryPrivate::HalfSpace NearPlane;
  int NearState = 0;
  long long Key[5];
  // Building the quads.
  int U = 0, V = 0;
  double BaseTurn = 1.0;
  double MergeTolerance = 0.0;
  // FitQuadsToSlabs: whether this frame's quads are fitted, and the camera in box coordinates
  // (the eye, or the direction of projection for a parallel camera).
  bool Fit = false;
  Vec3 EyeBox;
  Vec3 DopBox;
  std::vector<vtkSliceGeometryPrivate::Vertex> Polygon;
  std::vector<vtkSliceGeometryPrivate::Vertex> Scratch;
};

#endif
