// The ray walker's shaded pieces (vtkReferenceRayWalkerPrivate.h): a composite piece of shaded
// image data cut where its shaded colour has a kink (located exactly, or found by bisection), its
// sub-steps halved while the lighting turns fast, and the colour shaded at an iso crossing.
#include "vtkReferenceRayWalkerPrivate.h"

#include "vtkReferenceShadingPrivate.h"

#include <algorithm>

namespace vtkReferenceIntegratorPrivate
{
// The functions whose sign changes are the shaded colour's kinks that are not located exactly
// (AppendLightRoots): N.L and N.H (Phong: R.V) of the positional lights and the edges of their
// cones, Phong's R.V of every other light, and c' - 1 per channel where the clamp may act.
void RayWalker::KinkValues(const ShadedSegment& seg, double u, std::vector<double>& k) const
{
  const Shading& sh = this->Sc.Sh;
  k.clear();
  double q[3];
  double x[3];
  double g[3];
  seg.At(u, q, x);
  if (!PieceGradient(seg, q, g))
  {
    g[0] = g[1] = g[2] = 0.0;
  }
  const double* v = seg.V;
  for (const ShadeLight& l : sh.Lights)
  {
    if (l.Kind != 2 && !sh.Phong)
    {
      continue;
    }
    double L[3];
    double a;
    LightVector(l, x, v, L, a);
    const double gl = g[0] * L[0] + g[1] * L[1] + g[2] * L[2];
    if (l.Kind == 2)
    {
      k.push_back(gl);
    }
    if (sh.Phong)
    {
      // R.V |g|^2 = 2 (g.L)(g.V) - (L.V) |g|^2: R.V's sign.
      k.push_back(2.0 * gl * (g[0] * v[0] + g[1] * v[1] + g[2] * v[2]) -
        (L[0] * v[0] + L[1] * v[1] + L[2] * v[2]) * (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
    }
    else
    {
      k.push_back(g[0] * (L[0] + v[0]) + g[1] * (L[1] + v[1]) + g[2] * (L[2] + v[2]));
    }
    if (l.Kind == 2 && l.Cone) // the spot factor jumps to 0 at the cone's edge
    {
      k.push_back(-(L[0] * l.Spot[0] + L[1] * l.Spot[1] + L[2] * l.Spot[2]) - l.ConeCos);
    }
  }
  if (sh.MayClamp)
  {
    const double s = seg.Eval(u);
    double c[3] = { 0.0, 0.0, 0.0 };
    if (IsFinite(s))
    {
      this->Cl->Rgb(s, c);
    }
    const bool hasG = g[0] != 0.0 || g[1] != 0.0 || g[2] != 0.0;
    double raw[3];
    ShadeRaw(sh, hasG, g, x, seg.V, c, raw);
    for (int i = 0; i < 3; ++i)
    {
      k.push_back(raw[i] - 1.0);
    }
  }
}

//------------------------------------------------------------------------------
// A composite piece [t0, t1] of a shaded ray (image data; TraceImage has cut it where a
// central-difference point changes cell): split where the scalar crosses a transfer-function
// node and where N.L or N.H of a headlight or directional light changes sign, then integrated.
void RayWalker::ShadedPiece(const CubicSegment& seg, double t0, double t1)
{
  const double len = t1 - t0;
  ShadedSegment ss;
  ss.S = seg;
  ss.Sc = &this->Sc;
  for (int k = 0; k < 3; ++k)
  {
    ss.Q0[k] = this->RayF0[k] + this->RayFD[k] * t0;
    ss.DQ[k] = this->RayFD[k] * len;
    ss.X0[k] = this->RayW0[k] + this->RayWD[k] * t0;
    ss.DX[k] = this->RayWD[k] * len;
    ss.V[k] = -this->RayWD[k];
  }
  if (!this->Sc.Linear)
  {
    double q[3];
    double x[3];
    ss.At(0.5, q, x);
    ss.FixedValid = WorldGradient(this->Sc, q, ss.FixedG);
    ss.Fixed = true;
  }
  this->PieceCuts(seg);
  std::vector<double>& cuts = this->SubCuts;
  AppendLightRoots(ss, cuts);
  std::sort(cuts.begin(), cuts.end());
  for (size_t i = 0; i + 1 < cuts.size() && !this->Done; ++i)
  {
    if (cuts[i + 1] > cuts[i])
    {
      this->ShadedSpan(ss, cuts[i], cuts[i + 1], len);
    }
  }
}

// A sub-piece of a shaded piece: sub-steps no longer than Step (as SmoothSpan), each cut where
// a kink function of KinkValues changes sign (bisection).
void RayWalker::ShadedSpan(const ShadedSegment& seg, double ua, double ub, double len)
{
  const Shading& sh = this->Sc.Sh;
  const double length = (ub - ua) * len;
  double steps = std::ceil(length / this->Sc.Step - 1e-9);
  steps = std::max(1.0, std::min(steps, 1e6));
  const int m = static_cast<int>(steps);
  const bool sampled = sh.Positional || sh.MayClamp || sh.Phong;
  std::vector<double>& ka = this->KinkA;
  std::vector<double>& r = this->KinkCuts;
  if (sampled)
  {
    this->KinkValues(seg, ua, ka);
  }
  for (int k = 0; k < m && !this->Done; ++k)
  {
    const double a = ua + (ub - ua) * k / m;
    const double b = (k + 1 == m) ? ub : ua + (ub - ua) * (k + 1) / m;
    if (!sampled)
    {
      this->ShadedStep(seg, a, b, len, 0);
      continue;
    }
    // The kink functions on KinkScan + 1 points of the sub-step: a root between two of them is
    // bisected; a pair of roots between three of them (a thin clamped highlight) is found from
    // the maximum of |f| near the middle one when its parabola says the sign may flip there.
    auto at = [&](int j) { return j == KinkScan ? b : a + (b - a) * j / KinkScan; };
    std::vector<std::vector<double>>& scan = this->KinkScanValues;
    scan.resize(KinkScan + 1);
    scan[0] = ka;
    for (int j = 1; j <= KinkScan; ++j)
    {
      this->KinkValues(seg, at(j), scan[j]);
    }
    ka = scan[KinkScan];
    r.assign({ a });
    for (size_t i = 0; i < ka.size(); ++i)
    {
      for (int j = 1; j <= KinkScan; ++j)
      {
        const double y0 = scan[j - 1][i];
        const double y1 = scan[j][i];
        if (!IsFinite(y0) || !IsFinite(y1))
        {
          continue;
        }
        if ((y0 < 0.0) != (y1 < 0.0))
        {
          r.push_back(this->KinkRoot(seg, i, at(j - 1), at(j), y0 < 0.0));
        }
        else if (j < KinkScan && IsFinite(scan[j + 1][i]) && (scan[j + 1][i] < 0.0) == (y1 < 0.0))
        {
          this->KinkPair(seg, i, at(j - 1), at(j + 1), y0, y1, scan[j + 1][i], r);
        }
      }
    }
    std::sort(r.begin() + 1, r.end());
    r.push_back(b);
    for (size_t i = 0; i + 1 < r.size() && !this->Done; ++i)
    {
      if (r[i + 1] > r[i])
      {
        this->ShadedStep(seg, r[i], r[i + 1], len, 0);
      }
    }
  }
}

// Kink function i has the same sign s at three equally spaced points lo, mid, hi (values y0, y1,
// y2): if |f| dips in the middle and its parabola comes near 0, the extremum is found
// (golden section) and, if f changes sign there, the two roots either side are appended.
void RayWalker::KinkPair(const ShadedSegment& seg, size_t i, double lo, double hi, double y0,
  double y1, double y2, std::vector<double>& roots) const
{
  const double sgn = y1 < 0.0 ? -1.0 : 1.0;
  const double z0 = sgn * y0, z1 = sgn * y1, z2 = sgn * y2; // all >= 0: look for a dip below 0
  const double curve = z0 + z2 - 2.0 * z1;
  if (!(z1 < z0 && z1 < z2 && curve > 0.0))
  {
    return;
  }
  const double vertex = z1 - (z2 - z0) * (z2 - z0) / (8.0 * curve);
  if (vertex > 0.5 * z1)
  {
    return; // the parabola stays well away from 0
  }
  std::vector<double> km;
  auto f = [&](double u)
  {
    this->KinkValues(seg, u, km);
    return sgn * km[i];
  };
  double fm = 0.0;
  const double xm = GoldenSectionMinimum(f, lo, hi, 60, 1e-14 * (hi - lo), 0.0, fm);
  if (fm < 0.0)
  {
    roots.push_back(this->KinkRoot(seg, i, lo, xm, sgn < 0.0));
    roots.push_back(this->KinkRoot(seg, i, xm, hi, sgn > 0.0));
  }
}

// The root of kink function i of KinkValues in [lo, hi] (its sign at lo: negativeLo).
double RayWalker::KinkRoot(
  const ShadedSegment& seg, size_t i, double lo, double hi, bool negativeLo) const
{
  std::vector<double> km;
  for (int iter = 0; iter < 60; ++iter)
  {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi)
    {
      break;
    }
    this->KinkValues(seg, mid, km);
    ((km[i] < 0.0) == negativeLo ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// One sub-step of a shaded piece, halved while the lighting turns too fast for the 8-point
// rule (near a critical point of the field the normal swings round over a short distance).
void RayWalker::ShadedStep(const ShadedSegment& seg, double ua, double ub, double len, int depth)
{
  if (depth < 24 && (!seg.Fixed || seg.Sc->Sh.Positional) &&
    ShadingTurn(seg, ua, ub) > ShadingTurnLimit)
  {
    const double mid = 0.5 * (ua + ub);
    this->ShadedStep(seg, ua, mid, len, depth + 1);
    this->ShadedStep(seg, mid, ub, len, depth + 1);
    return;
  }
  this->CompositeStep(seg, ua, ub, len, 0, true);
}

// Colour c shaded at ray parameter t (an iso crossing).
void RayWalker::ShadeAt(double t, double c[3]) const
{
  ShadedSegment ss;
  ss.S = CubicSegment{ { 0.0, 0.0, 0.0, 0.0 } };
  ss.Sc = &this->Sc;
  for (int k = 0; k < 3; ++k)
  {
    ss.Q0[k] = this->RayF0[k] + this->RayFD[k] * t;
    ss.X0[k] = this->RayW0[k] + this->RayWD[k] * t;
    ss.DQ[k] = ss.DX[k] = 0.0;
    ss.V[k] = -this->RayWD[k];
  }
  ShadeNode(ss, 0.0, c);
}
}
