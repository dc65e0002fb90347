// Small exact vector and matrix algebra shared by the slice-geometry tests: 3-vectors, row-major
// 4x4 affine matrices, and their conversion to vtkMatrix4x4.
// Written here on purpose rather than taken from Filters/vtkSliceGeometryPrivate.h (whose Dot,
// Cross, Sub and Norm read the same): the tests compute their expectations independently of the
// classes under test, so a fault in the filters' kernels cannot reach the expectations too.
#ifndef LaminaTestGeometry_h
#define LaminaTestGeometry_h

#include "vtkMatrix4x4.h"
#include "vtkSmartPointer.h"

#include <array>
#include <cmath>

namespace lamina_test
{
using Vec3 = std::array<double, 3>;
using Mat4 = std::array<double, 16>; // row-major affine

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

inline Vec3 Add(const Vec3& a, const Vec3& b)
{
  return { a[0] + b[0], a[1] + b[1], a[2] + b[2] };
}

inline Vec3 Scale(const Vec3& a, double s)
{
  return { a[0] * s, a[1] * s, a[2] * s };
}

inline double Norm(const Vec3& a)
{
  return std::sqrt(Dot(a, a));
}

inline Vec3 Unit(const Vec3& a)
{
  return Scale(a, 1.0 / Norm(a));
}

inline Mat4 Identity()
{
  return { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
}

inline Mat4 Multiply(const Mat4& a, const Mat4& b)
{
  Mat4 c{};
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      for (int k = 0; k < 4; ++k)
      {
        c[4 * i + j] += a[4 * i + k] * b[4 * k + j];
      }
    }
  }
  return c;
}

inline Mat4 Rotation(Vec3 axis, double angle)
{
  axis = Unit(axis);
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  const double x = axis[0], y = axis[1], z = axis[2];
  return { t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0, t * x * y + s * z, t * y * y + c,
    t * y * z - s * x, 0, t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0, 0, 0, 0, 1 };
}

inline Mat4 Diagonal(double a, double b, double c)
{
  return { a, 0, 0, 0, 0, b, 0, 0, 0, 0, c, 0, 0, 0, 0, 1 };
}

inline Mat4 Translation(const Vec3& t)
{
  return { 1, 0, 0, t[0], 0, 1, 0, t[1], 0, 0, 1, t[2], 0, 0, 0, 1 };
}

inline Vec3 Apply(const Mat4& m, const Vec3& p)
{
  Vec3 r;
  for (int i = 0; i < 3; ++i)
  {
    r[i] = m[4 * i] * p[0] + m[4 * i + 1] * p[1] + m[4 * i + 2] * p[2] + m[4 * i + 3];
  }
  return r;
}

inline vtkSmartPointer<vtkMatrix4x4> ToVTK(const Mat4& m)
{
  auto matrix = vtkSmartPointer<vtkMatrix4x4>::New();
  matrix->DeepCopy(m.data());
  return matrix;
}
}

#endif
