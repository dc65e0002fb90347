// The ray walker's implicit field (vtkReferenceRayWalkerPrivate.h): uniform sub-steps along the
// ray, iso crossings and break values located by bisection, and the MIP / MinIP extremum refined
// by golden-section search.
#include "vtkReferenceRayWalkerPrivate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vtkReferenceIntegratorPrivate
{
//------------------------------------------------------------------------------
// Implicit field: uniform sub-steps along the ray.
void RayWalker::TraceImplicit(const double p0[3], const double d[3], double tin, double tout)
{
  const Scene& sc = this->Sc;
  const GaussRule& R = Rule();
  const double total = tout - tin;
  double steps = std::ceil(total / sc.Step - 1e-9);
  steps = std::max(1.0, std::min(steps, 1e7));
  const int nsteps = static_cast<int>(steps);
  const bool mipMode = sc.Mode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND ||
    sc.Mode == vtkVolumeMapper::MINIMUM_INTENSITY_BLEND;
  const bool mip = sc.Mode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND;

  ImplicitSegment whole{ sc.Field, { p0[0], p0[1], p0[2] }, { d[0], d[1], d[2] } };
  auto& ms = this->MipSamples;
  ms.clear();

  double ta = tin;
  double sa = whole.Eval(ta);
  ++this->Samples;
  if (mipMode && IsFinite(sa))
  {
    ms.emplace_back(ta, sa);
  }
  std::vector<double> sub;
  for (int k = 0; k < nsteps && !this->Done; ++k)
  {
    const double tb = (k + 1 == nsteps) ? tout : tin + total * (k + 1) / nsteps;
    const double sb = whole.Eval(tb);
    ++this->Samples;
    const double l = tb - ta;
    ImplicitSegment seg{ sc.Field, { p0[0] + d[0] * ta, p0[1] + d[1] * ta, p0[2] + d[2] * ta },
      { d[0] * l, d[1] * l, d[2] * l } };
    const bool bothFinite = IsFinite(sa) && IsFinite(sb);
    if (mipMode)
    {
      for (int i = 0; i < NQ; ++i)
      {
        const double s = seg.Eval(R.X[i]);
        ++this->Samples;
        if (IsFinite(s))
        {
          ms.emplace_back(ta + l * R.X[i], s);
        }
      }
      if (IsFinite(sb))
      {
        ms.emplace_back(tb, sb);
      }
    }
    else if (sc.Mode == vtkVolumeMapper::ISOSURFACE_BLEND)
    {
      if (bothFinite && sa != sb)
      {
        this->ImplicitIsoStep(seg, sa, sb, ta, l);
      }
    }
    else
    {
      this->ImplicitSmoothStep(seg, sa, sb, l, bothFinite, sub);
    }
    ta = tb;
    sa = sb;
  }

  if (mipMode && !ms.empty())
  {
    this->ImplicitExtremum(whole, mip);
  }
}

//------------------------------------------------------------------------------
// The iso crossings inside a sub-step [ta, ta + l] whose ends have the finite, different values
// sa and sb, composited in ray order.
void RayWalker::ImplicitIsoStep(
  const ImplicitSegment& seg, double sa, double sb, double ta, double l)
{
  const Scene& sc = this->Sc;
  const std::vector<double>& iso = sc.Iso;
  auto& cr = this->Crossings;
  cr.clear();
  if (sb > sa)
  {
    for (size_t i = 0; i < iso.size(); ++i)
    {
      const double v = iso[i];
      if (v > sa && v <= sb)
      {
        const double u = (v == sb) ? 1.0 : BisectRoot(seg, v, 0.0, 1.0, sa - v, this->Samples);
        cr.emplace_back(ta + u * l, v);
      }
    }
  }
  else
  {
    for (size_t i = iso.size(); i-- > 0;)
    {
      const double v = iso[i];
      if (v > sb && v <= sa)
      {
        const double u = (v == sa) ? 0.0 : BisectRoot(seg, v, 0.0, 1.0, sa - v, this->Samples);
        cr.emplace_back(ta + u * l, v);
      }
    }
  }
  std::stable_sort(cr.begin(), cr.end(),
    [](const std::pair<double, double>& x, const std::pair<double, double>& y)
    { return x.first < y.first; });
  for (size_t i = 0; i < cr.size() && !this->Done; ++i)
  {
    this->IsoComposite(cr[i].second);
  }
}

//------------------------------------------------------------------------------
// Composite or average / additive over a sub-step of length l (ends sa, sb); `sub` is scratch.
void RayWalker::ImplicitSmoothStep(const ImplicitSegment& seg, double sa, double sb, double l,
  bool bothFinite, std::vector<double>& sub)
{
  const Scene& sc = this->Sc;
  // Split the sub-step where the scalar crosses a break value (assumed monotone here).
  sub.clear();
  sub.push_back(0.0);
  if (bothFinite)
  {
    const double lo = std::min(sa, sb);
    const double hi = std::max(sa, sb);
    auto it = std::upper_bound(sc.Breaks.begin(), sc.Breaks.end(), lo);
    for (; it != sc.Breaks.end() && *it < hi; ++it)
    {
      sub.push_back(BisectRoot(seg, *it, 0.0, 1.0, sa - *it, this->Samples));
    }
    std::sort(sub.begin() + 1, sub.end());
  }
  sub.push_back(1.0);
  for (size_t i = 0; i + 1 < sub.size() && !this->Done; ++i)
  {
    if (!(sub[i + 1] > sub[i]))
    {
      continue;
    }
    if (sc.Mode == vtkVolumeMapper::COMPOSITE_BLEND)
    {
      this->CompositeStep(seg, sub[i], sub[i + 1], l, 0, true);
    }
    else
    {
      this->IntensityStep(seg, sub[i], sub[i + 1], l);
    }
  }
}

//------------------------------------------------------------------------------
// MIP / MinIP: the extremum of the ray's samples (MipSamples), refined between its neighbours.
void RayWalker::ImplicitExtremum(const ImplicitSegment& whole, bool mip)
{
  auto& ms = this->MipSamples;
  // Best sample, then golden-section search between its neighbours.
  size_t best = 0;
  for (size_t i = 1; i < ms.size(); ++i)
  {
    if (mip ? ms[i].second > ms[best].second : ms[i].second < ms[best].second)
    {
      best = i;
    }
  }
  double a = ms[best > 0 ? best - 1 : 0].first;
  double b = ms[best + 1 < ms.size() ? best + 1 : best].first;
  double bestS = ms[best].second;
  const double sign = mip ? -1.0 : 1.0; // minimise sign * s
  auto f = [&](double t)
  {
    const double s = whole.Eval(t);
    ++this->Samples;
    if (IsFinite(s) && (mip ? s > bestS : s < bestS))
    {
      bestS = s;
    }
    return IsFinite(s) ? sign * s : std::numeric_limits<double>::infinity();
  };
  double unused = 0.0; // f keeps the extremum itself (bestS)
  GoldenSectionMinimum(f, a, b, 100, 0.0, 1e-15, unused);
  this->UpdateExtremum(bestS);
}
}
