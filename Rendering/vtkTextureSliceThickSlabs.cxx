#include "vtkTextureSliceThickSlabs.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace lamina
{
namespace
{
using Point = std::array<double, 3>;

double Dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Two unit vectors spanning the plane of normal n.
void PlaneBasis(const double n[3], double u[3], double v[3])
{
  const double other[3] = { std::fabs(n[0]) < 0.9 ? 1.0 : 0.0, std::fabs(n[0]) < 0.9 ? 0.0 : 1.0,
    0.0 };
  u[0] = n[1] * other[2] - n[2] * other[1];
  u[1] = n[2] * other[0] - n[0] * other[2];
  u[2] = n[0] * other[1] - n[1] * other[0];
  const double length = std::sqrt(Dot(u, u));
  for (int i = 0; i < 3; ++i)
  {
    u[i] /= length;
  }
  v[0] = n[1] * u[2] - n[2] * u[1];
  v[1] = n[2] * u[0] - n[0] * u[2];
  v[2] = n[0] * u[1] - n[1] * u[0];
}
}

size_t AppendThickPolygon(const ThickSlabTerms& t, const std::vector<float>& source, size_t first,
  size_t last, double plane, std::vector<float>& positions, std::vector<float>& boxCoords)
{
  assert(first <= last && 3 * last <= source.size());
  const double* n = t.Normal;
  double u[3], v[3];
  PlaneBasis(n, u, v);
  // Each vertex moved along its pixel's ray onto the plane.
  struct Projected
  {
    double X, Y;
    Point P;
  };
  std::vector<Projected> points;
  points.reserve(last - first);
  const double eyeOffset = Dot(t.Eye, n);
  const double dopRate = Dot(t.Direction, n);
  for (size_t i = first; i < last; ++i)
  {
    const double q[3] = { source[3 * i], source[3 * i + 1], source[3 * i + 2] };
    Point p;
    if (t.Parallel)
    {
      // q + s * direction on the plane.
      const double s = (plane - Dot(q, n)) / dopRate;
      for (int c = 0; c < 3; ++c)
      {
        p[c] = q[c] + s * t.Direction[c];
      }
    }
    else
    {
      // eye + s * (q - eye) on the plane (the slices lie on one side of the eye: s > 0).
      const double s = (plane - eyeOffset) / (Dot(q, n) - eyeOffset);
      assert(s > 0.0 && "thick slices lie on one side of the eye");
      for (int c = 0; c < 3; ++c)
      {
        p[c] = t.Eye[c] + s * (q[c] - t.Eye[c]);
      }
    }
    points.push_back({ Dot(p.data(), u), Dot(p.data(), v), p });
  }
  // Andrew's monotone chain: the hull counter-clockwise in (u, v), collinear points dropped.
  std::sort(points.begin(), points.end(),
    [](const Projected& a, const Projected& b) { return a.X < b.X || (a.X == b.X && a.Y < b.Y); });
  auto cross = [](const Projected& o, const Projected& a, const Projected& b)
  { return (a.X - o.X) * (b.Y - o.Y) - (a.Y - o.Y) * (b.X - o.X); };
  std::vector<const Projected*> hull(2 * points.size() + 1);
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i)
  {
    while (k >= 2 && cross(*hull[k - 2], *hull[k - 1], points[i]) <= 0.0)
    {
      --k;
    }
    hull[k++] = &points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;)
  {
    while (k >= lower && cross(*hull[k - 2], *hull[k - 1], points[i]) <= 0.0)
    {
      --k;
    }
    hull[k++] = &points[i];
  }
  const size_t corners = k > 0 ? k - 1 : 0; // the last point repeats the first
  if (corners < 3)
  {
    return 0;
  }
  auto append = [&](const Point& p)
  {
    for (int c = 0; c < 3; ++c)
    {
      positions.push_back(static_cast<float>(p[c]));
    }
    for (int r = 0; r < 3; ++r)
    {
      const double* m = t.ModelToBox[r];
      boxCoords.push_back(static_cast<float>(m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3]));
    }
  };
  for (size_t i = 1; i + 1 < corners; ++i)
  {
    append(hull[0]->P);
    append(hull[i]->P);
    append(hull[i + 1]->P);
  }
  return 3 * (corners - 2);
}
}
