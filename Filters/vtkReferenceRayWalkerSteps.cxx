// The ray walker's quadrature sub-steps (vtkReferenceRayWalkerPrivate.h): emission-absorption with
// the 8-point Gauss-Legendre rule and collocation, where the ray becomes opaque, and the average /
// additive integrals, for every kind of piece (explicitly instantiated at the end).
#include "vtkReferenceRayWalkerPrivate.h"

#include "vtkEmissionAbsorptionPrivate.h" // For OpticalDepth
#include "vtkReferenceShadingPrivate.h"   // For ShadeNode

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace vtkReferenceIntegratorPrivate
{
using vtkEmissionAbsorptionPrivate::OpticalDepth;

//------------------------------------------------------------------------------
// Whether the ray is opaque at u, and the colour it deposits there.
template <class Seg>
bool RayWalker::OpaqueAt(const Seg& seg, double u)
{
  ++this->Samples;
  if constexpr (std::is_same<Seg, MultiSegment>::value)
  {
    double s[4];
    seg.Eval(u, s);
    return this->MCl->Opaque(s);
  }
  else
  {
    const double s = seg.Eval(u);
    return IsFinite(s) && this->Cl->Alpha(s) >= 1.0;
  }
}

template <class Seg>
void RayWalker::OpaqueColorAt(const Seg& seg, double u, double c[3])
{
  ++this->Samples;
  if constexpr (std::is_same<Seg, MultiSegment>::value)
  {
    double s[4];
    seg.Eval(u, s);
    this->MCl->OpaqueColor(s, c);
  }
  else
  {
    this->Cl->Rgb(seg.Eval(u), c);
    ShadeNode(seg, u, c);
  }
}

//------------------------------------------------------------------------------
// A sub-piece on which the integrand is smooth: cut into sub-steps no longer than Step.
template <class Seg>
void RayWalker::SmoothSpan(const Seg& seg, double ua, double ub, double len)
{
  const double length = (ub - ua) * len;
  double steps = std::ceil(length / this->Sc.Step - 1e-9);
  steps = std::max(1.0, std::min(steps, 1e6));
  const int m = static_cast<int>(steps);
  for (int k = 0; k < m && !this->Done; ++k)
  {
    const double a = ua + (ub - ua) * k / m;
    const double b = (k + 1 == m) ? ub : ua + (ub - ua) * (k + 1) / m;
    if constexpr (std::is_same<Seg, MultiSegment>::value)
    {
      this->CompositeStep(seg, a, b, len, 0, true); // multi-component: composite only
    }
    else
    {
      if (this->Sc.Mode == vtkVolumeMapper::COMPOSITE_BLEND)
      {
        this->CompositeStep(seg, a, b, len, 0, true);
      }
      else
      {
        this->IntensityStep(seg, a, b, len);
      }
    }
  }
}

//------------------------------------------------------------------------------
// The extinction and colour at the 8 nodes of [ua, ua + du]; returns the first node where the
// ray is opaque (allowOpaque), else -1 (mu and c are then set at every node).
template <class Seg>
int RayWalker::ClassifyNodes(
  const Seg& seg, double ua, double du, bool allowOpaque, double mu[NQ], double c[NQ][3])
{
  const GaussRule& R = Rule();
  for (int i = 0; i < NQ; ++i)
  {
    if constexpr (std::is_same<Seg, MultiSegment>::value)
    {
      double sv[4];
      seg.Eval(ua + du * R.X[i], sv);
      ++this->Samples;
      if (this->MCl->Classify(sv, allowOpaque, mu[i], c[i]) == 2)
      {
        return i;
      }
    }
    else
    {
      const double s = seg.Eval(ua + du * R.X[i]);
      ++this->Samples;
      mu[i] = 0.0;
      c[i][0] = c[i][1] = c[i][2] = 0.0;
      if (!IsFinite(s))
      {
        continue;
      }
      double a = this->Cl->Alpha(s);
      if (a <= 0.0)
      {
        continue;
      }
      if (a >= 1.0)
      {
        if (allowOpaque)
        {
          return i;
        }
        a = AlmostOne;
      }
      mu[i] = OpticalDepth(a) * this->Sc.InvUnit;
      this->Cl->Rgb(s, c[i]);
      ShadeNode(seg, ua + du * R.X[i], c[i]);
    }
  }
  return -1;
}

// The ray becomes opaque inside [ua, ub] (first at node firstOpaque): find where alpha first
// reaches 1, integrate up to there and deposit the remaining transmittance.
template <class Seg>
void RayWalker::OpaqueInStep(
  const Seg& seg, double ua, double du, int firstOpaque, double len, int depth)
{
  const GaussRule& R = Rule();
  double lo = ua;
  double hi = ua + du * R.X[firstOpaque];
  if (this->OpaqueAt(seg, lo))
  {
    hi = lo;
  }
  else
  {
    for (int iter = 0; iter < 64; ++iter)
    {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi)
      {
        break;
      }
      if (this->OpaqueAt(seg, mid))
      {
        hi = mid;
      }
      else
      {
        lo = mid;
      }
    }
  }
  if (hi > ua)
  {
    this->CompositeStep(seg, ua, hi, len, depth, false);
  }
  if (!this->Done)
  {
    double ch[3];
    this->OpaqueColorAt(seg, hi, ch);
    this->DepositOpaque(ch);
  }
}

//------------------------------------------------------------------------------
// Emission-absorption over [ua, ub] (u of a piece of world length len) with the 8-point rule.
template <class Seg>
void RayWalker::CompositeStep(
  const Seg& seg, double ua, double ub, double len, int depth, bool allowOpaque)
{
  if (this->Done || !(ub > ua))
  {
    return;
  }
  const GaussRule& R = Rule();
  const double du = ub - ua;
  const double l = du * len;
  double mu[NQ];
  double c[NQ][3];
  const int firstOpaque = this->ClassifyNodes(seg, ua, du, allowOpaque, mu, c);
  if (firstOpaque >= 0)
  {
    this->OpaqueInStep(seg, ua, du, firstOpaque, len, depth);
    return;
  }

  double wsum = 0.0;
  double cbar[3] = { 0.0, 0.0, 0.0 };
  double muMax = 0.0;
  bool varies = false;
  int ref = -1;
  for (int i = 0; i < NQ; ++i)
  {
    if (mu[i] <= 0.0)
    {
      continue;
    }
    const double wm = R.W[i] * mu[i];
    wsum += wm;
    for (int k = 0; k < 3; ++k)
    {
      cbar[k] += wm * c[i][k];
    }
    muMax = std::max(muMax, mu[i]);
    if (ref < 0)
    {
      ref = i;
    }
    else if (c[i][0] != c[ref][0] || c[i][1] != c[ref][1] || c[i][2] != c[ref][2])
    {
      varies = true;
    }
  }
  if (wsum <= 0.0)
  {
    return;
  }
  if (varies && muMax * l > 1.0 && depth < 40)
  {
    const double mid = 0.5 * (ua + ub);
    this->CompositeStep(seg, ua, mid, len, depth + 1, allowOpaque);
    this->CompositeStep(seg, mid, ub, len, depth + 1, allowOpaque);
    return;
  }
  const double tau = l * wsum;
  double e[3];
  if (varies)
  {
    for (int k = 0; k < 3; ++k)
    {
      cbar[k] /= wsum;
    }
  }
  else
  {
    for (int k = 0; k < 3; ++k)
    {
      cbar[k] = c[ref][k];
    }
  }
  const double absorbed = -std::expm1(-tau);
  for (int k = 0; k < 3; ++k)
  {
    e[k] = cbar[k] * absorbed;
  }
  if (varies)
  {
    // int (c - cbar) mu T over the step, with the optical depth at each node from the
    // collocation matrix.
    for (int i = 0; i < NQ; ++i)
    {
      if (mu[i] <= 0.0)
      {
        continue;
      }
      double taui = 0.0;
      for (int j = 0; j < NQ; ++j)
      {
        taui += R.S[i][j] * mu[j];
      }
      const double f = l * R.W[i] * mu[i] * std::exp(-l * taui);
      for (int k = 0; k < 3; ++k)
      {
        e[k] += f * (c[i][k] - cbar[k]);
      }
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    this->I[k] += this->T * e[k];
  }
  this->T *= std::exp(-tau);
  if (this->T < TransmittanceCutoff)
  {
    this->Done = true;
  }
}

//------------------------------------------------------------------------------
// Average / additive over [ua, ub]: int alpha s^ dt (and, for average, the in-range length).
template <class Seg>
void RayWalker::IntensityStep(const Seg& seg, double ua, double ub, double len)
{
  const Scene& sc = this->Sc;
  const GaussRule& R = Rule();
  const double du = ub - ua;
  const double l = du * len;
  const bool average = sc.Mode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND;
  for (int i = 0; i < NQ; ++i)
  {
    const double s = seg.Eval(ua + du * R.X[i]);
    ++this->Samples;
    if (!IsFinite(s))
    {
      continue;
    }
    if (average && !(s >= sc.AvgRange[0] && s <= sc.AvgRange[1]))
    {
      continue;
    }
    const double wl = l * R.W[i];
    this->Len += wl;
    this->Sum += wl * this->Cl->Alpha(s) * sc.Norm(s);
  }
}

//------------------------------------------------------------------------------
// The sub-steps the other tracers call (vtkReferenceRayWalker.cxx, ...Shaded.cxx, ...Implicit.cxx).
template void RayWalker::SmoothSpan(const CubicSegment&, double, double, double);
template void RayWalker::SmoothSpan(const MultiSegment&, double, double, double);
template void RayWalker::CompositeStep(const ShadedSegment&, double, double, double, int, bool);
template void RayWalker::CompositeStep(const ImplicitSegment&, double, double, double, int, bool);
template void RayWalker::IntensityStep(const ImplicitSegment&, double, double, double);
}
