// The numerics of vtkVolumeReferenceIntegrator's rays: the Gauss-Legendre rule and collocation
// matrix, the cubic along a trilinear piece with its roots and critical points, bisection, golden
// section and finiteness tests. Private to the module (not installed).
#ifndef vtkReferenceQuadraturePrivate_h
#define vtkReferenceQuadraturePrivate_h

#include "vtkType.h" // For vtkIdType

#include <algorithm>
#include <cmath>
#include <vector>

#pragma GCC visibility push(hidden) // private to the library: none of it exported
namespace vtkReferenceIntegratorPrivate
{
inline bool IsFinite(double v)
{
  return std::isfinite(v);
}

/// Whether all n values are finite.
bool AllFinite(const double* v, int n);

// v clamped to [0, hi] for an index; a NaN (a ray parameter that overflowed) gives 0.
inline double FiniteClamp(double v, double hi)
{
  return v >= 0.0 ? (v <= hi ? v : hi) : 0.0;
}

// The minimum of f on [a, b] by golden-section search: at most `iterations` steps, while the
// bracket is wider than max(absWidth, relWidth (|a| + |b|)). Returns where it is, its value in fm.
template <typename F>
double GoldenSectionMinimum(
  const F& f, double a, double b, int iterations, double absWidth, double relWidth, double& fm)
{
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int iter = 0;
       iter < iterations && b - a > std::max(absWidth, relWidth * (std::fabs(a) + std::fabs(b)));
       ++iter)
  {
    if (f1 < f2)
    {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = f(x1);
    }
    else
    {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = f(x2);
    }
  }
  fm = std::min(f1, f2);
  return f1 < f2 ? x1 : x2;
}

//------------------------------------------------------------------------------
// Gauss-Legendre rule on [0, 1] with its collocation (spectral integration) matrix:
// S[i][j] = int_0^X[i] L_j(x) dx, L_j the Lagrange basis polynomial of node j, so that
// sum_j S[i][j] f(X[j]) integrates the interpolating polynomial of f from 0 to X[i].
constexpr int NQ = 8;

struct GaussRule
{
  double X[NQ];
  double W[NQ];
  double S[NQ][NQ];

  GaussRule();
  double Lagrange(int j, double x) const;
};

/// The rule (built once, on first use).
const GaussRule& Rule();

//------------------------------------------------------------------------------
// The scalar along one piece of a ray, as a function of u in [0, 1].
struct CubicSegment
{
  double C[4]; // s(u) = C0 + C1 u + C2 u^2 + C3 u^3
  double Eval(double u) const
  {
    return this->C[0] + u * (this->C[1] + u * (this->C[2] + u * this->C[3]));
  }
  double Derivative(double u) const
  {
    return this->C[1] + u * (2.0 * this->C[2] + u * 3.0 * this->C[3]);
  }
};

// Root of s(u) = v on [a, b] where s(a) - v and s(b) - v have opposite signs and s is monotone:
// safeguarded Newton for the cubic.
double CubicRoot(const CubicSegment& seg, double v, double a, double b);

// Root of s(u) = v on [a, b] with a sign change, for any segment: bisection to full precision.
template <class Seg>
double BisectRoot(const Seg& seg, double v, double a, double b, double ga, vtkIdType& samples)
{
  for (int iter = 0; iter < 80; ++iter)
  {
    const double m = 0.5 * (a + b);
    if (m <= a || m >= b)
    {
      break;
    }
    const double gm = seg.Eval(m) - v;
    ++samples;
    if (gm == 0.0)
    {
      return m;
    }
    if (!IsFinite(gm))
    {
      break;
    }
    if ((gm < 0.0) == (ga < 0.0))
    {
      a = m;
      ga = gm;
    }
    else
    {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// Critical points of the cubic strictly inside (0, 1), ascending; returns how many (0..2).
int CubicCriticalPoints(const CubicSegment& seg, double cp[2]);

// Calls f(ua, ub, s(ua), s(ub)) for each piece [ua, ub] of [0, 1] on which the cubic is monotone,
// in order: the pieces between 0, its critical points inside (0, 1) and 1.
template <class F>
void ForEachMonotonePiece(const CubicSegment& seg, const F& f)
{
  double knots[4];
  int nk = 0;
  knots[nk++] = 0.0;
  double cp[2];
  const int ncp = CubicCriticalPoints(seg, cp);
  for (int i = 0; i < ncp; ++i)
  {
    knots[nk++] = cp[i];
  }
  knots[nk++] = 1.0;
  for (int i = 0; i + 1 < nk; ++i)
  {
    const double ua = knots[i];
    const double ub = knots[i + 1];
    f(ua, ub, seg.Eval(ua), seg.Eval(ub));
  }
}

// Appends to cuts every u in (0, 1) where the cubic crosses a value of br (sorted).
void AppendBreakRoots(
  const CubicSegment& seg, const std::vector<double>& br, std::vector<double>& cuts);

// The cubic through (u[j], y[j]), j = 0..3 (distinct u), as monomial coefficients.
void FitCubic(const double u[4], const double y[4], double c[4]);
}
#pragma GCC visibility pop

#endif
