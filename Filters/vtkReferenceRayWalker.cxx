// The ray walker (vtkReferenceRayWalkerPrivate.h): a ray clipped to the volume and its region of
// interest, image data cut into pieces where the interpolant changes form, the pieces of every
// blend mode that need no quadrature, and the ray's result.
#include "vtkReferenceRayWalkerPrivate.h"

#include "vtkEmissionAbsorptionPrivate.h" // For OpticalDepth
#include "vtkImageData.h"
#include "vtkRegionOfInterestSurface.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vtkReferenceIntegratorPrivate
{
using vtkEmissionAbsorptionPrivate::OpticalDepth;

namespace
{
// Appends to cuts the ray parameters t in (tin, tout) where p0[k] + d[k] t = m + shift for an
// integer m (d[k] != 0): the planes of one axis where the interpolant changes form.
void AppendPlaneCuts(const double p0[3], const double d[3], double tin, double tout, int k,
  double shift, std::vector<double>& cuts)
{
  const double pa = p0[k] + d[k] * tin;
  const double pb = p0[k] + d[k] * tout;
  const double lo = std::min(pa, pb) - shift;
  const double hi = std::max(pa, pb) - shift;
  for (double mm = std::floor(lo) + 1.0; mm < hi; mm += 1.0)
  {
    const double t = (mm + shift - p0[k]) / d[k];
    if (t > tin && t < tout)
    {
      cuts.push_back(t);
    }
  }
}
}

//------------------------------------------------------------------------------
void RayWalker::Reset()
{
  this->I[0] = this->I[1] = this->I[2] = 0.0;
  this->T = 1.0;
  this->Done = false;
  this->HasExt = false;
  this->Ext = 0.0;
  this->Sum = 0.0;
  this->Len = 0.0;
  this->A = 0.0;
  this->C[0] = this->C[1] = this->C[2] = 0.0;
  this->PrevValid = false;
  this->PrevS = 0.0;
}

//------------------------------------------------------------------------------
// Each part split where the ray crosses a cropping plane (field space), the pieces whose middle
// lies in a kept region kept, touching pieces merged.
void CropIntervals(const double planes[6], int flags, const double p0[3], const double d[3],
  std::vector<double>& parts, std::vector<double>& kept)
{
  kept.clear();
  for (size_t k = 0; k + 1 < parts.size(); k += 2)
  {
    const double a = parts[k], b = parts[k + 1];
    double cuts[8] = { a, b, b, b, b, b, b, b };
    int n = 1;
    for (int axis = 0; axis < 3; ++axis)
    {
      for (int side = 0; side < 2; ++side)
      {
        if (d[axis] != 0.0)
        {
          const double t = (planes[2 * axis + side] - p0[axis]) / d[axis];
          if (t > a && t < b)
          {
            cuts[n++] = t;
          }
        }
      }
    }
    cuts[n++] = b;
    std::sort(cuts, cuts + n);
    for (int i = 0; i + 1 < n; ++i)
    {
      const double lo = cuts[i], hi = cuts[i + 1];
      if (!(hi > lo))
      {
        continue;
      }
      const double mid = 0.5 * (lo + hi);
      int region = 0, weight = 1;
      for (int axis = 0; axis < 3; ++axis, weight *= 3)
      {
        const double x = p0[axis] + mid * d[axis];
        region += weight * ((x < planes[2 * axis] ? 0 : 1) + (x > planes[2 * axis + 1] ? 1 : 0));
      }
      if (!(flags & (1 << region)))
      {
        continue;
      }
      if (!kept.empty() && kept.back() == lo)
      {
        kept.back() = hi; // continues the piece before
      }
      else
      {
        kept.push_back(lo);
        kept.push_back(hi);
      }
    }
  }
  parts.swap(kept);
}

void CroppingPlanesInField(vtkImageData* input, const double planes[6], double field[6])
{
  const double* p = planes;
  double lo[3] = { p[0], p[2], p[4] }, hi[3] = { p[1], p[3], p[5] }, ilo[3], ihi[3];
  input->TransformPhysicalPointToContinuousIndex(lo, ilo);
  input->TransformPhysicalPointToContinuousIndex(hi, ihi);
  // Field space counts from the extent's first point.
  const int* extent = input->GetExtent();
  for (int k = 0; k < 3; ++k)
  {
    field[2 * k] = std::min(ilo[k], ihi[k]) - extent[2 * k];
    field[2 * k + 1] = std::max(ilo[k], ihi[k]) - extent[2 * k];
  }
}

void RayWalker::CropParts(const double p0[3], const double d[3], std::vector<double>& parts)
{
  CropIntervals(this->Sc.CropPlanes, this->Sc.CropFlags, p0, d, parts, this->Kept);
}

//------------------------------------------------------------------------------
// Each part split where the ray crosses a face of the mask's nearest-sample cells, the pieces
// whose middle lies where the mask is not 0 kept, touching pieces merged.
void RayWalker::MaskParts(const double p0[3], const double d[3], std::vector<double>& parts)
{
  std::vector<double>& kept = this->Kept;
  kept.clear();
  std::vector<double>& cuts = this->Cuts;
  for (size_t k = 0; k + 1 < parts.size(); k += 2)
  {
    const double a = parts[k], b = parts[k + 1];
    cuts.assign({ a });
    for (int axis = 0; axis < 3; ++axis)
    {
      if (d[axis] != 0.0)
      {
        AppendPlaneCuts(p0, d, a, b, axis, this->Sc.MaskOffset, cuts);
      }
    }
    std::sort(cuts.begin() + 1, cuts.end());
    cuts.push_back(b);
    for (size_t i = 0; i + 1 < cuts.size(); ++i)
    {
      const double lo = cuts[i], hi = cuts[i + 1];
      if (!(hi > lo))
      {
        continue;
      }
      const double mid = 0.5 * (lo + hi);
      const double x[3] = { p0[0] + mid * d[0], p0[1] + mid * d[1], p0[2] + mid * d[2] };
      if (this->Sc.MaskAt(x) == 0)
      {
        continue;
      }
      if (!kept.empty() && kept.back() == lo)
      {
        kept.back() = hi;
      }
      else
      {
        kept.push_back(lo);
        kept.push_back(hi);
      }
    }
  }
  parts.swap(kept);
}

//------------------------------------------------------------------------------
void RayWalker::Trace(const double origin[3], const double dir[3], double tmax, double rgba[4])
{
  this->Reset();
  rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;

  const double* m = this->Sc.W2F;
  double p0[3];
  double d[3];
  for (int k = 0; k < 3; ++k)
  {
    p0[k] =
      m[4 * k] * origin[0] + m[4 * k + 1] * origin[1] + m[4 * k + 2] * origin[2] + m[4 * k + 3];
    d[k] = m[4 * k] * dir[0] + m[4 * k + 1] * dir[1] + m[4 * k + 2] * dir[2];
  }
  std::copy(origin, origin + 3, this->RayW0);
  std::copy(dir, dir + 3, this->RayWD);
  std::copy(p0, p0 + 3, this->RayF0);
  std::copy(d, d + 3, this->RayFD);

  // Clip [0, tmax] to the field-space box (slab method).
  double tin = 0.0;
  double tout = tmax;
  for (int k = 0; k < 3; ++k)
  {
    const double lo = this->Sc.Box[2 * k];
    const double hi = this->Sc.Box[2 * k + 1];
    if (d[k] == 0.0)
    {
      if (p0[k] < lo || p0[k] > hi)
      {
        return;
      }
      continue;
    }
    double t1 = (lo - p0[k]) / d[k];
    double t2 = (hi - p0[k]) / d[k];
    if (t1 > t2)
    {
      std::swap(t1, t2);
    }
    tin = std::max(tin, t1);
    tout = std::min(tout, t2);
  }
  if (!(tin < tout))
  {
    return;
  }

  // The parts of [tin, tout] inside the region of interest (model coordinates: the ray's
  // parameter is the same through the affine map), front to back; the whole chord without one.
  std::vector<double>& parts = this->Parts;
  parts.assign({ tin, tout });
  if (this->Sc.Region)
  {
    const double* w = this->Sc.W2M;
    double om[3], dm[3];
    for (int k = 0; k < 3; ++k)
    {
      om[k] =
        w[4 * k] * origin[0] + w[4 * k + 1] * origin[1] + w[4 * k + 2] * origin[2] + w[4 * k + 3];
      dm[k] = w[4 * k] * dir[0] + w[4 * k + 1] * dir[1] + w[4 * k + 2] * dir[2];
    }
    this->Sc.Region->GetIntervals(om, dm, tin, tout, parts);
  }
  if (this->Sc.Crop)
  {
    this->CropParts(p0, d, parts);
  }
  if (this->Sc.Mask && !this->Sc.LabelMap)
  {
    this->MaskParts(p0, d, parts);
  }
  this->Cl = this->Base;
  if (parts.empty())
  {
    return; // the ray meets no kept part of the volume: transparent in every blend mode
  }
  for (size_t k = 0; k + 1 < parts.size() && !this->Done; k += 2)
  {
    this->PrevValid = false; // entering a part is not an iso crossing
    if (this->Sc.Implicit)
    {
      this->TraceImplicit(p0, d, parts[k], parts[k + 1]);
    }
    else
    {
      this->TraceImage(p0, d, parts[k], parts[k + 1]);
    }
  }

  switch (this->Sc.Mode)
  {
    case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
    case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
      if (this->HasExt)
      {
        double c[3];
        const double a = this->Cl->Alpha(this->Ext);
        this->Cl->Rgb(this->Ext, c);
        ++this->Samples;
        rgba[0] = c[0] * a;
        rgba[1] = c[1] * a;
        rgba[2] = c[2] * a;
        rgba[3] = a;
      }
      break;
    case vtkVolumeMapper::AVERAGE_INTENSITY_BLEND:
      if (this->Len > 0.0)
      {
        double v = this->Sum / this->Len;
        v = v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0;
        rgba[0] = rgba[1] = rgba[2] = v;
        rgba[3] = 1.0;
      }
      break;
    case vtkVolumeMapper::ADDITIVE_BLEND:
    {
      double v = this->Sum * this->Sc.InvUnit;
      v = v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0;
      rgba[0] = rgba[1] = rgba[2] = v;
      rgba[3] = 1.0;
      break;
    }
    case vtkVolumeMapper::ISOSURFACE_BLEND:
      rgba[0] = this->C[0];
      rgba[1] = this->C[1];
      rgba[2] = this->C[2];
      rgba[3] = this->A;
      break;
    default:
      rgba[0] = this->I[0];
      rgba[1] = this->I[1];
      rgba[2] = this->I[2];
      rgba[3] = 1.0 - this->T;
      break;
  }
}

//------------------------------------------------------------------------------
// Image data: split the ray where the interpolant changes form, one piece per cell (trilinear)
// or per nearest sample, and integrate each piece.
void RayWalker::TraceImage(const double p0[3], const double d[3], double tin, double tout)
{
  const Scene& sc = this->Sc;
  // Planes where the interpolant changes: index + offset integer.
  const double offset = (sc.CellData == sc.Linear) ? 0.5 : 0.0;
  std::vector<double>& cuts = this->Cuts;
  cuts.clear();
  cuts.push_back(tin);
  // Shaded composite: also where a central-difference point x +- H_k e_k crosses such a plane.
  const bool shaded = sc.Sh.On && sc.Mode == vtkVolumeMapper::COMPOSITE_BLEND;
  for (int k = 0; k < 3; ++k)
  {
    if (d[k] != 0.0)
    {
      AppendPlaneCuts(p0, d, tin, tout, k, offset, cuts);
      if (shaded)
      {
        AppendPlaneCuts(p0, d, tin, tout, k, offset + sc.Sh.H[k], cuts);
        AppendPlaneCuts(p0, d, tin, tout, k, offset - sc.Sh.H[k], cuts);
      }
      if (sc.LabelMap)
      {
        AppendPlaneCuts(p0, d, tin, tout, k, sc.MaskOffset, cuts); // where the label changes
      }
    }
  }
  std::sort(cuts.begin() + 1, cuts.end());
  cuts.push_back(tout);

  const int n[3] = { sc.Dims[0], sc.Dims[1], sc.Dims[2] };
  vtkIdType stride[3];
  ValueStrides(sc, stride);

  const size_t npieces = cuts.size() - 1;
  for (size_t q = 0; q < npieces && !this->Done; ++q)
  {
    const double t0 = cuts[q];
    const double t1 = cuts[q + 1];
    if (!(t1 > t0))
    {
      continue;
    }
    const double len = t1 - t0;
    const double tm = 0.5 * (t0 + t1);
    if (sc.LabelMap)
    {
      const double x[3] = { p0[0] + d[0] * tm, p0[1] + d[1] * tm, p0[2] + d[2] * tm };
      const int label = sc.MaskAt(x);
      this->Cl = label < static_cast<int>(sc.LabelCopy.size()) ? this->Labels + label : this->Base;
    }
    if (!sc.Linear)
    {
      vtkIdType id = 0;
      for (int k = 0; k < 3; ++k)
      {
        const double pm = p0[k] + d[k] * tm;
        const int imax = sc.CellData ? n[k] - 2 : n[k] - 1;
        double fi = sc.CellData ? std::floor(pm) : std::floor(pm + 0.5);
        fi = FiniteClamp(fi, static_cast<double>(imax));
        id += static_cast<vtkIdType>(fi) * stride[k];
      }
      if (sc.NComp > 1)
      {
        this->MultiConstantPiece(sc.Values + id * sc.NComp, len);
      }
      else if (shaded)
      {
        this->ShadedPiece(CubicSegment{ { sc.Values[id], 0.0, 0.0, 0.0 } }, t0, t1);
      }
      else
      {
        this->ConstantPiece(sc.Values[id], len, t0);
      }
      continue;
    }

    // Trilinear: per axis the two sample indices and the weight of the second, linear in u.
    vtkIdType i0[3];
    vtkIdType i1[3];
    double fa[3];
    double fd[3];
    TrilinearCell(sc, stride, p0, d, t0, t1, tm, i0, i1, fa, fd);
    if (sc.NComp > 1)
    {
      this->MultiTrilinearPiece(i0, i1, fa, fd, len);
      continue;
    }
    double v[8];
    bool finite = true;
    for (int c = 0; c < 8; ++c)
    {
      const vtkIdType id =
        ((c & 1) ? i1[0] : i0[0]) + ((c & 2) ? i1[1] : i0[1]) + ((c & 4) ? i1[2] : i0[2]);
      v[c] = sc.Values[id];
      finite = finite && IsFinite(v[c]);
    }
    if (!finite)
    {
      this->PrevValid = false;
      continue;
    }
    CubicSegment seg;
    BuildCubic(fa, fd, v, seg);
    if (shaded)
    {
      this->ShadedPiece(seg, t0, t1);
    }
    else
    {
      this->CubicPiece(seg, len, t0);
    }
  }
}

//------------------------------------------------------------------------------
// Multi-component, trilinear: the cubic of every component along the piece (a component with a
// non-finite corner is transparent in this cell), integrated by MultiCubicPiece.
void RayWalker::MultiTrilinearPiece(
  const vtkIdType i0[3], const vtkIdType i1[3], const double fa[3], const double fd[3], double len)
{
  const Scene& sc = this->Sc;
  const int nc = sc.NComp;
  const bool independent = this->MCl->Kind == MultiIndependent;
  MultiSegment mseg;
  mseg.N = nc;
  bool any = false;
  bool all = true;
  for (int comp = 0; comp < nc; ++comp)
  {
    double v[8];
    bool finite = true;
    for (int c = 0; c < 8; ++c)
    {
      const vtkIdType id =
        ((c & 1) ? i1[0] : i0[0]) + ((c & 2) ? i1[1] : i0[1]) + ((c & 4) ? i1[2] : i0[2]);
      v[c] = sc.Values[id * nc + comp];
      finite = finite && IsFinite(v[c]);
    }
    if (finite)
    {
      BuildCubic(fa, fd, v, mseg.S[comp]);
      any = true;
    }
    else
    {
      mseg.S[comp].C[0] = std::numeric_limits<double>::quiet_NaN();
      mseg.S[comp].C[1] = mseg.S[comp].C[2] = mseg.S[comp].C[3] = 0.0;
      all = false;
    }
  }
  if (independent ? any : all)
  {
    this->MultiCubicPiece(mseg, len);
  }
}

//------------------------------------------------------------------------------
// A piece where the scalar is constant (nearest interpolation): exact in every mode.
void RayWalker::ConstantPiece(double s, double len, double t0)
{
  const Scene& sc = this->Sc;
  if (!IsFinite(s))
  {
    this->PrevValid = false;
    return;
  }
  ++this->Samples;
  switch (sc.Mode)
  {
    case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
    case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
      this->UpdateExtremum(s);
      break;
    case vtkVolumeMapper::AVERAGE_INTENSITY_BLEND:
      if (s >= sc.AvgRange[0] && s <= sc.AvgRange[1])
      {
        this->Len += len;
        this->Sum += len * this->Cl->Alpha(s) * sc.Norm(s);
      }
      break;
    case vtkVolumeMapper::ADDITIVE_BLEND:
      this->Sum += len * this->Cl->Alpha(s) * sc.Norm(s);
      break;
    case vtkVolumeMapper::ISOSURFACE_BLEND:
    {
      if (this->PrevValid && s != this->PrevS)
      {
        const std::vector<double>& iso = sc.Iso;
        if (s > this->PrevS)
        {
          for (size_t i = 0; i < iso.size() && !this->Done; ++i)
          {
            if (iso[i] > this->PrevS && iso[i] <= s)
            {
              this->IsoComposite(iso[i], t0);
            }
          }
        }
        else
        {
          for (size_t i = iso.size(); i-- > 0 && !this->Done;)
          {
            if (iso[i] > s && iso[i] <= this->PrevS)
            {
              this->IsoComposite(iso[i], t0);
            }
          }
        }
      }
      this->PrevValid = true;
      this->PrevS = s;
      break;
    }
    default:
    {
      const double a = this->Cl->Alpha(s);
      if (a <= 0.0)
      {
        break;
      }
      double c[3];
      this->Cl->Rgb(s, c);
      if (a >= 1.0)
      {
        this->DepositOpaque(c);
        break;
      }
      this->AbsorbConstant(c, OpticalDepth(a) * sc.InvUnit * len);
      break;
    }
  }
}

//------------------------------------------------------------------------------
// Sub-piece boundaries of a cubic piece: 0, every u where s crosses a break value, 1.
void RayWalker::PieceCuts(const CubicSegment& seg)
{
  std::vector<double>& cuts = this->SubCuts;
  cuts.clear();
  cuts.push_back(0.0);
  AppendBreakRoots(seg, this->Sc.Breaks, cuts);
  std::sort(cuts.begin() + 1, cuts.end());
  cuts.push_back(1.0);
}

//------------------------------------------------------------------------------
// Multi-component, nearest: constant classification over the piece (COMPOSITE_BLEND).
void RayWalker::MultiConstantPiece(const double* s, double len)
{
  ++this->Samples;
  double mu;
  double c[3];
  const int r = this->MCl->Classify(s, true, mu, c);
  if (r == 0)
  {
    return;
  }
  if (r == 2)
  {
    this->MCl->OpaqueColor(s, c);
    this->DepositOpaque(c);
    return;
  }
  this->AbsorbConstant(c, mu * len);
}

//------------------------------------------------------------------------------
// Multi-component, trilinear: split where any component crosses one of its break values.
void RayWalker::MultiCubicPiece(const MultiSegment& seg, double len)
{
  std::vector<double>& cuts = this->SubCuts;
  cuts.clear();
  cuts.push_back(0.0);
  for (int c = 0; c < seg.N; ++c)
  {
    const CubicSegment& cs = seg.S[c];
    if (!this->Sc.CompBreaks[c].empty() && IsFinite(cs.C[0]) && IsFinite(cs.C[1]) &&
      IsFinite(cs.C[2]) && IsFinite(cs.C[3]))
    {
      AppendBreakRoots(cs, this->Sc.CompBreaks[c], cuts);
    }
  }
  std::sort(cuts.begin() + 1, cuts.end());
  cuts.push_back(1.0);
  for (size_t i = 0; i + 1 < cuts.size() && !this->Done; ++i)
  {
    if (cuts[i + 1] > cuts[i])
    {
      this->SmoothSpan(seg, cuts[i], cuts[i + 1], len);
    }
  }
}

//------------------------------------------------------------------------------
void RayWalker::CubicPiece(const CubicSegment& seg, double len, double t0)
{
  const Scene& sc = this->Sc;
  switch (sc.Mode)
  {
    case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
    case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
    {
      this->UpdateExtremum(seg.Eval(0.0));
      this->UpdateExtremum(seg.Eval(1.0));
      double cp[2];
      const int ncp = CubicCriticalPoints(seg, cp);
      for (int i = 0; i < ncp; ++i)
      {
        this->UpdateExtremum(seg.Eval(cp[i]));
      }
      this->Samples += 2 + ncp;
      break;
    }
    case vtkVolumeMapper::ISOSURFACE_BLEND:
    {
      const std::vector<double>& iso = sc.Iso;
      auto& cr = this->Crossings;
      cr.clear();
      const double s0 = seg.C[0];
      // A jump at the start of the piece (only after rounding: trilinear is continuous).
      if (this->PrevValid && s0 != this->PrevS)
      {
        if (s0 > this->PrevS)
        {
          for (size_t i = 0; i < iso.size(); ++i)
          {
            if (iso[i] > this->PrevS && iso[i] <= s0)
            {
              cr.emplace_back(t0, iso[i]);
            }
          }
        }
        else
        {
          for (size_t i = iso.size(); i-- > 0;)
          {
            if (iso[i] > s0 && iso[i] <= this->PrevS)
            {
              cr.emplace_back(t0, iso[i]);
            }
          }
        }
      }
      ForEachMonotonePiece(seg,
        [&](double ua, double ub, double sa, double sb)
        {
          this->Samples += 2;
          if (sb > sa)
          {
            for (size_t i = 0; i < iso.size(); ++i)
            {
              const double v = iso[i];
              if (v > sa && v <= sb)
              {
                const double u = (v == sb) ? ub : CubicRoot(seg, v, ua, ub);
                cr.emplace_back(t0 + u * len, v);
              }
            }
          }
          else if (sb < sa)
          {
            for (size_t i = iso.size(); i-- > 0;)
            {
              const double v = iso[i];
              if (v > sb && v <= sa)
              {
                const double u = (v == sa) ? ua : CubicRoot(seg, v, ua, ub);
                cr.emplace_back(t0 + u * len, v);
              }
            }
          }
        });
      // Crossings are generated in ray order; a stable sort guards against rounding.
      std::stable_sort(cr.begin(), cr.end(),
        [](const std::pair<double, double>& x, const std::pair<double, double>& y)
        { return x.first < y.first; });
      for (size_t i = 0; i < cr.size() && !this->Done; ++i)
      {
        this->IsoComposite(cr[i].second, cr[i].first);
      }
      this->PrevValid = true;
      this->PrevS = seg.Eval(1.0);
      break;
    }
    default:
    {
      this->PieceCuts(seg);
      const std::vector<double>& sub = this->SubCuts;
      for (size_t i = 0; i + 1 < sub.size() && !this->Done; ++i)
      {
        if (sub[i + 1] > sub[i])
        {
          this->SmoothSpan(seg, sub[i], sub[i + 1], len);
        }
      }
      break;
    }
  }
}

//------------------------------------------------------------------------------
void RayWalker::IsoComposite(double v, double t)
{
  const double a = this->Cl->Alpha(v);
  ++this->Samples;
  if (a <= 0.0)
  {
    return;
  }
  double c[3];
  this->Cl->Rgb(v, c);
  if (this->Sc.Sh.On)
  {
    this->ShadeAt(t, c); // lit at the crossing itself
  }
  const double w = (1.0 - this->A) * a;
  for (int k = 0; k < 3; ++k)
  {
    this->C[k] += w * c[k];
  }
  this->A += w;
  if (a >= 1.0 || this->A >= 1.0)
  {
    this->A = 1.0;
    this->Done = true;
  }
}

//------------------------------------------------------------------------------
void RayWalker::UpdateExtremum(double s)
{
  if (!IsFinite(s))
  {
    return;
  }
  const bool mip = this->Sc.Mode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND;
  if (!this->HasExt || (mip ? s > this->Ext : s < this->Ext))
  {
    this->Ext = s;
    this->HasExt = true;
  }
}

//------------------------------------------------------------------------------
// The ray becomes opaque with colour c: the remaining transmittance is deposited.
void RayWalker::DepositOpaque(const double c[3])
{
  for (int k = 0; k < 3; ++k)
  {
    this->I[k] += this->T * c[k];
  }
  this->T = 0.0;
  this->Done = true;
}

// A piece of constant colour c and optical depth tau, composited exactly.
void RayWalker::AbsorbConstant(const double c[3], double tau)
{
  const double e = -std::expm1(-tau);
  for (int k = 0; k < 3; ++k)
  {
    this->I[k] += this->T * c[k] * e;
  }
  this->T *= std::exp(-tau);
  if (this->T < TransmittanceCutoff)
  {
    this->Done = true;
  }
}
}
