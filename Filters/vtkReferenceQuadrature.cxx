#include "vtkReferenceQuadraturePrivate.h"

#include <limits>
#include <utility>

namespace vtkReferenceIntegratorPrivate
{
//------------------------------------------------------------------------------
bool AllFinite(const double* v, int n)
{
  for (int i = 0; i < n; ++i)
  {
    if (!IsFinite(v[i]))
    {
      return false;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
GaussRule::GaussRule()
{
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < NQ; ++i)
  {
    double x = std::cos(pi * (i + 0.75) / (NQ + 0.5));
    double dp = 1.0;
    for (int iter = 0; iter < 100; ++iter)
    {
      double p0 = 1.0;
      double p1 = x;
      for (int k = 2; k <= NQ; ++k)
      {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = NQ * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-17)
      {
        break;
      }
    }
    // cos() gives descending x: X ascends in [0, 1].
    this->X[i] = 0.5 * (1.0 - x);
    this->W[i] = 1.0 / ((1.0 - x * x) * dp * dp);
  }
  for (int i = 0; i < NQ; ++i)
  {
    for (int j = 0; j < NQ; ++j)
    {
      double sum = 0.0;
      for (int k = 0; k < NQ; ++k)
      {
        sum += this->W[k] * this->Lagrange(j, this->X[i] * this->X[k]);
      }
      this->S[i][j] = this->X[i] * sum;
    }
  }
}

double GaussRule::Lagrange(int j, double x) const
{
  double l = 1.0;
  for (int m = 0; m < NQ; ++m)
  {
    if (m != j)
    {
      l *= (x - this->X[m]) / (this->X[j] - this->X[m]);
    }
  }
  return l;
}

const GaussRule& Rule()
{
  static const GaussRule rule;
  return rule;
}

//------------------------------------------------------------------------------
double CubicRoot(const CubicSegment& seg, double v, double a, double b)
{
  double ga = seg.Eval(a) - v;
  double x = 0.5 * (a + b);
  for (int iter = 0; iter < 100; ++iter)
  {
    const double gx = seg.Eval(x) - v;
    if (gx == 0.0)
    {
      return x;
    }
    if ((gx < 0.0) == (ga < 0.0))
    {
      a = x;
      ga = gx;
    }
    else
    {
      b = x;
    }
    const double d = seg.Derivative(x);
    double xn = (d != 0.0) ? x - gx / d : 0.5 * (a + b);
    if (!(xn > a && xn < b))
    {
      xn = 0.5 * (a + b);
    }
    if (xn == x || b - a <= 4.0 * std::numeric_limits<double>::epsilon())
    {
      return xn;
    }
    x = xn;
  }
  return x;
}

//------------------------------------------------------------------------------
int CubicCriticalPoints(const CubicSegment& seg, double cp[2])
{
  const double a = 3.0 * seg.C[3];
  const double b = 2.0 * seg.C[2];
  const double c = seg.C[1];
  int n = 0;
  double r[2];
  const double scale = std::fabs(a) + std::fabs(b) + std::fabs(c);
  if (scale == 0.0)
  {
    return 0;
  }
  if (std::fabs(a) <= 1e-14 * scale)
  {
    if (b != 0.0)
    {
      r[n++] = -c / b;
    }
  }
  else
  {
    const double disc = b * b - 4.0 * a * c;
    if (disc > 0.0)
    {
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      r[n++] = q / a;
      if (q != 0.0)
      {
        r[n++] = c / q;
      }
    }
  }
  int m = 0;
  for (int i = 0; i < n; ++i)
  {
    if (r[i] > 0.0 && r[i] < 1.0)
    {
      cp[m++] = r[i];
    }
  }
  if (m == 2 && cp[0] > cp[1])
  {
    std::swap(cp[0], cp[1]);
  }
  return m;
}

//------------------------------------------------------------------------------
void AppendBreakRoots(
  const CubicSegment& seg, const std::vector<double>& br, std::vector<double>& cuts)
{
  ForEachMonotonePiece(seg,
    [&](double ua, double ub, double sa, double sb)
    {
      const double lo = std::min(sa, sb);
      const double hi = std::max(sa, sb);
      auto it = std::upper_bound(br.begin(), br.end(), lo);
      for (; it != br.end() && *it < hi; ++it)
      {
        cuts.push_back(CubicRoot(seg, *it, ua, ub));
      }
    });
}

//------------------------------------------------------------------------------
void FitCubic(const double u[4], const double y[4], double c[4])
{
  // Newton's divided differences, then expanded.
  double a[4] = { y[0], y[1], y[2], y[3] };
  for (int level = 1; level < 4; ++level)
  {
    for (int j = 3; j >= level; --j)
    {
      a[j] = (a[j] - a[j - 1]) / (u[j] - u[j - level]);
    }
  }
  c[0] = a[3];
  c[1] = c[2] = c[3] = 0.0;
  int degree = 0;
  for (int j = 2; j >= 0; --j)
  {
    // c = c * (x - u[j]) + a[j]
    for (int k = degree + 1; k > 0; --k)
    {
      c[k] = c[k - 1] - u[j] * c[k];
    }
    c[0] = -u[j] * c[0] + a[j];
    ++degree;
  }
}
}
