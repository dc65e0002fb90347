// Geometry kernels shared by vtkViewAlignedSliceGeometry, vtkAxisAlignedSliceGeometry and
// vtkTetrahedralSliceGeometry: small vector algebra, polygon vertices that carry their box
// coordinates, Sutherland-Hodgman clipping against half-spaces and the removal of duplicate and
// collinear vertices (inline, here), and the checks and bookkeeping the filters share: the
// box-to-world matrix, the cropping box, the clipping planes, the MTime and the triangle fans
// (vtkSliceGeometryPrivate.cxx). A private header of the module (not installed), in its own
// namespace.
#ifndef vtkSliceGeometryPrivate_h
#define vtkSliceGeometryPrivate_h

#include "vtkType.h" // For vtkIdType, vtkMTimeType

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

class vtkCamera;
class vtkMatrix4x4;
class vtkObject;
class vtkPlaneCollection;

namespace vtkSliceGeometryPrivate
{
using Vec3 = std::array<double, 3>;

inline double Dot(const Vec3& a, const Vec3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline Vec3 Cross(const Vec3& a, const Vec3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}

inline Vec3 Sub(const Vec3& a, const Vec3& b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}

inline double Norm(const Vec3& a)
{
  return std::sqrt(Dot(a, a));
}

inline bool AllFinite(const double* v, int n)
{
  for (int i = 0; i < n; ++i)
  {
    if (!std::isfinite(v[i]))
    {
      return false;
    }
  }
  return true;
}

// Normalizes v, scaling first so that huge or tiny components neither overflow nor underflow.
// False for a zero or non-finite vector.
inline bool Normalize(const double in[3], Vec3& out)
{
  const double m = std::max({ std::fabs(in[0]), std::fabs(in[1]), std::fabs(in[2]) });
  if (!(std::isfinite(m) && m > 0.0))
  {
    return false;
  }
  out = { in[0] / m, in[1] / m, in[2] / m };
  const double len = Norm(out);
  out = { out[0] / len, out[1] / len, out[2] / len };
  return true;
}

// A vertex: its box coordinates and its world position relative to the box centre.
struct Vertex
{
  Vec3 Box;
  Vec3 Offset;
};

// The box-to-world map taken about the box centre: world = CentreWorld + L (box - CentreBox).
struct Frame
{
  double L[3][3];
  Vec3 CentreBox;
  Vec3 CentreWorld;

  Vec3 ToOffset(const Vec3& p) const
  {
    const Vec3 d = Sub(p, this->CentreBox);
    Vec3 r;
    for (int i = 0; i < 3; ++i)
    {
      r[i] = this->L[i][0] * d[0] + this->L[i][1] * d[1] + this->L[i][2] * d[2];
    }
    return r;
  }
};

// A kept half-space Offset.Normal + Constant >= 0 (unit normal), with its on-plane tolerance.
struct HalfSpace
{
  Vec3 Normal;
  double Constant;
  double Tolerance;
};

inline double Clamp(double x, double a, double b)
{
  return std::min(std::max(a, b), std::max(std::min(a, b), x));
}

// The point a + s (b - a), computed in box coordinates (each coordinate kept between the
// endpoints', so a coordinate both share, a box face, is kept exactly) and mapped to world.
inline Vertex Interpolate(const Vertex& a, const Vertex& b, double s, const Frame& frame)
{
  Vertex v;
  for (int i = 0; i < 3; ++i)
  {
    v.Box[i] = Clamp(a.Box[i] + s * (b.Box[i] - a.Box[i]), a.Box[i], b.Box[i]);
  }
  v.Offset = frame.ToOffset(v.Box);
  return v;
}

// Sutherland-Hodgman against one half-space. Vertices within the tolerance of the plane are
// kept as they are and create no crossing, so no duplicate appears where the plane passes
// through a vertex.
inline void ClipPolygon(std::vector<Vertex>& polygon, const HalfSpace& h, const Frame& frame,
  std::vector<Vertex>& scratch)
{
  scratch.clear();
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i)
  {
    const Vertex& a = polygon[i];
    const Vertex& b = polygon[(i + 1) % n];
    const double da = Dot(a.Offset, h.Normal) + h.Constant;
    const double db = Dot(b.Offset, h.Normal) + h.Constant;
    if (da >= -h.Tolerance)
    {
      scratch.push_back(a);
    }
    if ((da > h.Tolerance && db < -h.Tolerance) || (da < -h.Tolerance && db > h.Tolerance))
    {
      scratch.push_back(Interpolate(a, b, da / (da - db), frame));
    }
  }
  polygon.swap(scratch);
}

// Removes vertices within `tolerance` of their predecessor or of the line through their two
// neighbours (or on the wrong side of it), until none is left to remove or fewer than 3 remain.
inline void RemoveDegenerateVertices(
  std::vector<Vertex>& polygon, const Vec3& normal, double tolerance)
{
  bool removed = true;
  while (removed && polygon.size() >= 3)
  {
    removed = false;
    const size_t n = polygon.size();
    for (size_t i = 0; i < n; ++i)
    {
      const Vec3& a = polygon[(i + n - 1) % n].Offset;
      const Vec3& b = polygon[i].Offset;
      const Vec3& c = polygon[(i + 1) % n].Offset;
      const Vec3 ab = Sub(b, a);
      const Vec3 ac = Sub(c, a);
      const double lac = Norm(ac);
      if (Norm(ab) <= tolerance || lac <= tolerance ||
        Dot(Cross(ab, ac), normal) / lac <= tolerance)
      {
        polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(i));
        removed = true;
        break;
      }
    }
  }
  if (polygon.size() < 3)
  {
    polygon.clear();
  }
}

// The half-space Offset.Normal + Constant >= 0 through `origin` with unit normal `unit`, its
// on-plane tolerance `onPlaneTolerance` (size + |Constant|).
inline HalfSpace MakeHalfSpace(const Frame& frame, const double origin[3], const Vec3& unit,
  double size, double onPlaneTolerance)
{
  HalfSpace h;
  h.Normal = unit;
  h.Constant = Dot(Sub(frame.CentreWorld, { origin[0], origin[1], origin[2] }), h.Normal);
  h.Tolerance = onPlaneTolerance * (size + std::fabs(h.Constant));
  return h;
}

// Appends the fan of a polygon of `count` vertices from vertex `first`: (first, first + i,
// first + i + 1), i = 1..count-2.
template <class Index>
void AppendFan(std::vector<Index>& indices, vtkIdType first, int count)
{
  for (int i = 1; i + 1 < count; ++i)
  {
    indices.push_back(static_cast<Index>(first));
    indices.push_back(static_cast<Index>(first + i));
    indices.push_back(static_cast<Index>(first + i + 1));
  }
}

#pragma GCC visibility push(hidden) // private to the library: none of it exported
// The box-to-world matrix `matrix` (the identity when null) copied to m, checked finite, affine
// and not singular (|det L| > singularTolerance |c0| |c1| |c2|), with frame.L, the columns of L
// and det L filled in. False, with an error reported on `self`, otherwise.
bool ReadBoxToWorldMatrix(vtkObject* self, vtkMatrix4x4* matrix, double singularTolerance,
  double m[16], Frame& frame, Vec3 column[3], double& det);

// frame.CentreWorld from frame.CentreBox: L CentreBox plus the translation of m.
void SetCentreWorld(Frame& frame, const double m[16]);

// False, with an error reported on `self`, unless the cropping box is finite with min <= max on
// every axis.
bool CheckCroppingBox(vtkObject* self, const double crop[6]);

// The half-space through a clipping plane, `what` naming it in the error (reported on `self`,
// returning false) when its origin is not finite or its normal not a finite, non-zero vector.
bool MakeCheckedHalfSpace(vtkObject* self, const Frame& frame, const double origin[3],
  const double normal[3], double size, double onPlaneTolerance, const char* what, HalfSpace& h);

// The half-spaces through each of `planes` (may be null), checked as MakeCheckedHalfSpace()
// does ("ClippingPlanes plane <index>" naming a bad one), appended to `halfSpaces`; with
// `inputs`, each plane's origin and normal appended to it too.
bool AppendClippingHalfSpaces(vtkObject* self, vtkPlaneCollection* planes, const Frame& frame,
  double size, double onPlaneTolerance, std::vector<HalfSpace>& halfSpaces,
  std::vector<double>* inputs);

// The camera's direction of projection, position and near distance (the first value of its
// clipping range).
void ReadCamera(vtkCamera* camera, double dop[3], double position[3], double& nearDistance);

// t, raised to the MTime of the matrix, the plane collection and each of its planes (either may
// be null).
vtkMTimeType GetInputsMTime(vtkMTimeType t, vtkMatrix4x4* matrix, vtkPlaneCollection* planes);
#pragma GCC visibility pop
} // namespace vtkSliceGeometryPrivate

#endif
