#include "vtkVolumeReferenceIntegrator.h"

#include "vtkAbstractMapper.h" // For VTK_SCALAR_MODE_*
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkImplicitFunction.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRegionOfInterestSurface.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkVolumeReferenceIntegrator);

namespace
{
// v clamped to [0, hi] for an index; a NaN (a ray parameter that overflowed) gives 0.
inline double FiniteClamp(double v, double hi)
{
  return v >= 0.0 ? (v <= hi ? v : hi) : 0.0;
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

  GaussRule()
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

  double Lagrange(int j, double x) const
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
};

const GaussRule& Rule()
{
  static const GaussRule rule;
  return rule;
}

// Transmittance below which a composite ray stops.
constexpr double TransmittanceCutoff = 1e-15;
// Largest opacity below 1 (used where an opaque node must not stop the ray).
constexpr double AlmostOne = 1.0 - std::numeric_limits<double>::epsilon() / 2.0;

inline bool IsFinite(double v)
{
  return std::isfinite(v);
}

//------------------------------------------------------------------------------
// Transfer-function evaluation on one thread's copies of the functions.
struct Classifier
{
  vtkPiecewiseFunction* Opacity = nullptr;
  vtkColorTransferFunction* Color = nullptr; // 3 colour channels
  vtkPiecewiseFunction* Gray = nullptr;      // 1 colour channel

  double Alpha(double s) const
  {
    const double a = this->Opacity->GetValue(s);
    return a > 0.0 ? (a < 1.0 ? a : 1.0) : 0.0; // NaN -> 0
  }

  void Rgb(double s, double c[3]) const
  {
    if (this->Color)
    {
      this->Color->GetColor(s, c);
    }
    else
    {
      c[0] = c[1] = c[2] = this->Gray->GetValue(s);
    }
  }
};

//------------------------------------------------------------------------------
// Classification of multi-component samples (COMPOSITE_BLEND only), as VTK 9.1's GPU ray
// caster in the limit of a vanishing step. Classify() returns 0 (transparent), 1 (extinction
// mu > 0 and colour c, the emission being c*mu) or 2 (opaque, only when allowOpaque).
enum MultiKind
{
  MultiIndependent = 0,
  MultiDependent2 = 1, // colour function 0 at s0, opacity function 0 at s1
  MultiDependent4 = 2  // colour (s0, s1, s2)/255, opacity function 0 at s3
};

struct MultiClassifier
{
  int Kind = MultiIndependent;
  int N = 1;
  Classifier Comp[4];
  double Weight[4] = { 1.0, 1.0, 1.0, 1.0 };
  double InvUnit[4] = { 1.0, 1.0, 1.0, 1.0 };

  int Classify(const double* s, bool allowOpaque, double& mu, double c[3]) const
  {
    mu = 0.0;
    c[0] = c[1] = c[2] = 0.0;
    if (this->Kind == MultiIndependent)
    {
      // mu_eff = sum_{w>0} mu_i^2 / sum_j w_j mu_j, emission E = sum_{w>0} w_i mu_i c_i.
      double num = 0.0;
      double den = 0.0;
      double e[3] = { 0.0, 0.0, 0.0 };
      for (int i = 0; i < this->N; ++i)
      {
        const double w = this->Weight[i];
        if (!(w > 0.0) || !IsFinite(s[i]))
        {
          continue;
        }
        double a = this->Comp[i].Alpha(s[i]);
        if (a <= 0.0)
        {
          continue;
        }
        if (a >= 1.0)
        {
          if (allowOpaque)
          {
            return 2;
          }
          a = AlmostOne;
        }
        const double mi = -std::log1p(-a) * this->InvUnit[i];
        double ci[3];
        this->Comp[i].Rgb(s[i], ci);
        num += mi * mi;
        den += w * mi;
        for (int k = 0; k < 3; ++k)
        {
          e[k] += w * mi * ci[k];
        }
      }
      if (!(den > 0.0) || !(num > 0.0))
      {
        return 0;
      }
      mu = num / den;
      const double f = den / num; // c = E / mu_eff
      for (int k = 0; k < 3; ++k)
      {
        c[k] = e[k] * f;
      }
      return 1;
    }
    const int ia = this->Kind == MultiDependent2 ? 1 : 3;
    for (int i = 0; i <= ia; ++i)
    {
      if (!IsFinite(s[i]))
      {
        return 0;
      }
    }
    double a = this->Comp[0].Alpha(s[ia]);
    if (a <= 0.0)
    {
      return 0;
    }
    if (a >= 1.0)
    {
      if (allowOpaque)
      {
        return 2;
      }
      a = AlmostOne;
    }
    mu = -std::log1p(-a) * this->InvUnit[0];
    this->Rgb(s, c);
    return 1;
  }

  // Whether the sample makes the ray opaque (alpha reaches 1 where it counts).
  bool Opaque(const double* s) const
  {
    if (this->Kind == MultiIndependent)
    {
      for (int i = 0; i < this->N; ++i)
      {
        if (this->Weight[i] > 0.0 && IsFinite(s[i]) && this->Comp[i].Alpha(s[i]) >= 1.0)
        {
          return true;
        }
      }
      return false;
    }
    const int ia = this->Kind == MultiDependent2 ? 1 : 3;
    for (int i = 0; i <= ia; ++i)
    {
      if (!IsFinite(s[i]))
      {
        return false;
      }
    }
    return this->Comp[0].Alpha(s[ia]) >= 1.0;
  }

  // The colour deposited where the ray becomes opaque: the limit of E/mu_eff as the opaque
  // components' extinctions go to infinity (c of the opacity channel for dependent data).
  void OpaqueColor(const double* s, double c[3]) const
  {
    c[0] = c[1] = c[2] = 0.0;
    if (this->Kind == MultiIndependent)
    {
      double wsum = 0.0;
      int n = 0;
      for (int i = 0; i < this->N; ++i)
      {
        const double w = this->Weight[i];
        if (w > 0.0 && IsFinite(s[i]) && this->Comp[i].Alpha(s[i]) >= 1.0)
        {
          double ci[3];
          this->Comp[i].Rgb(s[i], ci);
          for (int k = 0; k < 3; ++k)
          {
            c[k] += w * ci[k];
          }
          wsum += w;
          ++n;
        }
      }
      if (n > 0)
      {
        for (int k = 0; k < 3; ++k)
        {
          c[k] *= wsum / n;
        }
      }
      return;
    }
    this->Rgb(s, c);
  }

  // Dependent colour.
  void Rgb(const double* s, double c[3]) const
  {
    if (this->Kind == MultiDependent2)
    {
      this->Comp[0].Rgb(s[0], c);
    }
    else
    {
      for (int k = 0; k < 3; ++k)
      {
        c[k] = s[k] / 255.0;
      }
    }
  }
};

//------------------------------------------------------------------------------
// Everything a ray needs, shared read-only by all threads.
struct Scene
{
  int Width = 0;
  int Height = 0;
  double InvProj[16];

  bool Implicit = false;
  vtkImplicitFunction* Field = nullptr;
  double Box[6];  // field-space box: index space (image) or model space (implicit)
  double W2F[16]; // world -> field space
  const vtkRegionOfInterestSurface* Region = nullptr; // the region of interest, or none
  double W2M[16];                                     // world -> model (the region's space)

  const double* Values = nullptr; // NComp interleaved values per point / cell
  int NComp = 1;
  std::vector<double> CompBreaks[4]; // multi-component: break values of each component
  int Dims[3] = { 0, 0, 0 };         // point dimensions
  bool CellData = false;
  bool Linear = true;

  int Mode = vtkVolumeMapper::COMPOSITE_BLEND;
  double Step = 0.0;
  double InvUnit = 1.0;
  std::vector<double> Breaks; // sorted scalar values where the integrand may have a kink
  std::vector<double> Iso;    // sorted iso values
  double NormLo = 0.0;
  double NormScale = 0.0;
  double AvgRange[2] = { 0.0, 0.0 };

  double Norm(double s) const { return (s - this->NormLo) * this->NormScale; }
};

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

// The NComp scalars along one piece of a ray (multi-component image data).
struct MultiSegment
{
  int N;
  CubicSegment S[4];
  void Eval(double u, double s[4]) const
  {
    for (int c = 0; c < this->N; ++c)
    {
      s[c] = this->S[c].Eval(u);
    }
  }
};

struct ImplicitSegment
{
  vtkImplicitFunction* Field;
  double Q0[3];
  double DQ[3];
  double Eval(double u) const
  {
    double x[3] = { this->Q0[0] + u * this->DQ[0], this->Q0[1] + u * this->DQ[1],
      this->Q0[2] + u * this->DQ[2] };
    return this->Field->FunctionValue(x);
  }
};

//------------------------------------------------------------------------------
// Root of s(u) = v on [a, b] where s(a) - v and s(b) - v have opposite signs and s is monotone:
// safeguarded Newton for the cubic.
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
// Integrates one ray; holds the per-ray accumulators of every blend mode.
class RayWalker
{
public:
  RayWalker(const Scene& scene, const Classifier& cl, const MultiClassifier* mcl)
    : Sc(scene)
    , Cl(cl)
    , MCl(mcl)
  {
  }

  vtkIdType Samples = 0;

  void Trace(const double origin[3], const double dir[3], double tmax, double rgba[4]);

private:
  const Scene& Sc;
  const Classifier& Cl;
  const MultiClassifier* MCl; // multi-component data only

  // composite
  double I[3];
  double T;
  bool Done;
  // MIP / MinIP
  bool HasExt;
  double Ext;
  // average / additive
  double Sum;
  double Len;
  // isosurface
  double A;
  double C[3];
  bool PrevValid;
  std::vector<double> Parts; // the ray's parts inside the region of interest
  double PrevS;

  std::vector<double> Cuts;    // piece ends along the ray (TraceImage)
  std::vector<double> SubCuts; // sub-piece ends inside one cubic piece (PieceCuts)
  std::vector<std::pair<double, double>> Crossings;
  std::vector<std::pair<double, double>> MipSamples;

  void Reset();
  void TraceImage(const double p0[3], const double d[3], double tin, double tout);
  void TraceImplicit(const double p0[3], const double d[3], double tin, double tout);

  void ConstantPiece(double s, double len);
  void CubicPiece(const CubicSegment& seg, double len, double t0);
  void PieceCuts(const CubicSegment& seg);
  void MultiConstantPiece(const double* s, double len);
  void MultiCubicPiece(const MultiSegment& seg, double len);

  template <class Seg>
  bool OpaqueAt(const Seg& seg, double u);
  template <class Seg>
  void OpaqueColorAt(const Seg& seg, double u, double c[3]);

  template <class Seg>
  void CompositeStep(const Seg& seg, double ua, double ub, double len, int depth, bool allowOpaque);
  template <class Seg>
  void IntensityStep(const Seg& seg, double ua, double ub, double len);
  template <class Seg>
  void SmoothSpan(const Seg& seg, double ua, double ub, double len);

  void IsoComposite(double v);
  void UpdateExtremum(double s);
};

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
        const double a = this->Cl.Alpha(this->Ext);
        this->Cl.Rgb(this->Ext, c);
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
  for (int k = 0; k < 3; ++k)
  {
    if (d[k] == 0.0)
    {
      continue;
    }
    const double pa = p0[k] + d[k] * tin;
    const double pb = p0[k] + d[k] * tout;
    const double lo = std::min(pa, pb) - offset;
    const double hi = std::max(pa, pb) - offset;
    for (double mm = std::floor(lo) + 1.0; mm < hi; mm += 1.0)
    {
      const double t = (mm + offset - p0[k]) / d[k];
      if (t > tin && t < tout)
      {
        cuts.push_back(t);
      }
    }
  }
  std::sort(cuts.begin() + 1, cuts.end());
  cuts.push_back(tout);

  const int nx = sc.Dims[0];
  const int ny = sc.Dims[1];
  const int nz = sc.Dims[2];
  const int n[3] = { nx, ny, nz };
  // Value strides: points, or cells (dims - 1).
  const vtkIdType sx = 1;
  const vtkIdType sy = sc.CellData ? (nx - 1) : nx;
  const vtkIdType sz =
    sc.CellData ? static_cast<vtkIdType>(nx - 1) * (ny - 1) : static_cast<vtkIdType>(nx) * ny;
  const vtkIdType stride[3] = { sx, sy, sz };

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
      else
      {
        this->ConstantPiece(sc.Values[id], len);
      }
      continue;
    }

    // Trilinear: per axis the two sample indices and the weight of the second, linear in u.
    vtkIdType i0[3];
    vtkIdType i1[3];
    double fa[3];
    double fd[3];
    for (int k = 0; k < 3; ++k)
    {
      const double pm = p0[k] + d[k] * tm;
      double base;
      int c0;
      int c1;
      if (!sc.CellData)
      {
        c0 = static_cast<int>(FiniteClamp(std::floor(pm), n[k] - 2.0));
        c1 = c0 + 1;
        base = c0;
      }
      else
      {
        const int nc = n[k] - 1;
        if (nc >= 2)
        {
          c0 = static_cast<int>(FiniteClamp(std::floor(pm - 0.5), nc - 2.0));
          c1 = c0 + 1;
        }
        else
        {
          c0 = c1 = 0;
        }
        base = c0 + 0.5;
      }
      double f0 = p0[k] + d[k] * t0 - base;
      double f1 = p0[k] + d[k] * t1 - base;
      f0 = std::min(std::max(f0, 0.0), 1.0);
      f1 = std::min(std::max(f1, 0.0), 1.0);
      if (c0 == c1)
      {
        f0 = f1 = 0.0;
      }
      i0[k] = c0 * stride[k];
      i1[k] = c1 * stride[k];
      fa[k] = f0;
      fd[k] = f1 - f0;
    }
    // The trilinear interpolant of the corner values v along the piece, as a cubic in u.
    auto buildCubic = [&fa, &fd](const double v[8], CubicSegment& seg)
    {
      // Nested lerps as polynomials in u: x (linear), y (quadratic), z (cubic).
      // weight of the upper sample along axis k: fa[k] + fd[k] u.
      double ex[4][2];
      for (int bc = 0; bc < 4; ++bc)
      {
        const double lo = v[2 * bc];
        const double hi = v[2 * bc + 1];
        ex[bc][0] = lo + (hi - lo) * fa[0];
        ex[bc][1] = (hi - lo) * fd[0];
      }
      double gy[2][3];
      for (int c = 0; c < 2; ++c)
      {
        const double* lo = ex[2 * c];
        const double* hi = ex[2 * c + 1];
        const double w0 = fa[1];
        const double w1 = fd[1];
        // lo + (hi - lo) * (w0 + w1 u)
        const double d0 = hi[0] - lo[0];
        const double d1 = hi[1] - lo[1];
        gy[c][0] = lo[0] + d0 * w0;
        gy[c][1] = lo[1] + d1 * w0 + d0 * w1;
        gy[c][2] = d1 * w1;
      }
      {
        const double w0 = fa[2];
        const double w1 = fd[2];
        const double d0 = gy[1][0] - gy[0][0];
        const double d1 = gy[1][1] - gy[0][1];
        const double d2 = gy[1][2] - gy[0][2];
        seg.C[0] = gy[0][0] + d0 * w0;
        seg.C[1] = gy[0][1] + d1 * w0 + d0 * w1;
        seg.C[2] = gy[0][2] + d2 * w0 + d1 * w1;
        seg.C[3] = d2 * w1;
      }
    };
    if (sc.NComp > 1)
    {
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
          buildCubic(v, mseg.S[comp]);
          any = true;
        }
        else
        {
          // A component with a non-finite corner is transparent in this cell.
          mseg.S[comp].C[0] = std::numeric_limits<double>::quiet_NaN();
          mseg.S[comp].C[1] = mseg.S[comp].C[2] = mseg.S[comp].C[3] = 0.0;
          all = false;
        }
      }
      if (independent ? any : all)
      {
        this->MultiCubicPiece(mseg, len);
      }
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
    buildCubic(v, seg);
    this->CubicPiece(seg, len, t0);
  }
}

//------------------------------------------------------------------------------
// A piece where the scalar is constant (nearest interpolation): exact in every mode.
void RayWalker::ConstantPiece(double s, double len)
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
        this->Sum += len * this->Cl.Alpha(s) * sc.Norm(s);
      }
      break;
    case vtkVolumeMapper::ADDITIVE_BLEND:
      this->Sum += len * this->Cl.Alpha(s) * sc.Norm(s);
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
              this->IsoComposite(iso[i]);
            }
          }
        }
        else
        {
          for (size_t i = iso.size(); i-- > 0 && !this->Done;)
          {
            if (iso[i] > s && iso[i] <= this->PrevS)
            {
              this->IsoComposite(iso[i]);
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
      const double a = this->Cl.Alpha(s);
      if (a <= 0.0)
      {
        break;
      }
      double c[3];
      this->Cl.Rgb(s, c);
      if (a >= 1.0)
      {
        for (int k = 0; k < 3; ++k)
        {
          this->I[k] += this->T * c[k];
        }
        this->T = 0.0;
        this->Done = true;
        break;
      }
      const double tau = -std::log1p(-a) * sc.InvUnit * len;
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
      break;
    }
  }
}

//------------------------------------------------------------------------------
// Appends to cuts every u in (0, 1) where the cubic crosses a value of br (sorted).
void AppendBreakRoots(
  const CubicSegment& seg, const std::vector<double>& br, std::vector<double>& cuts)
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
    const double sa = seg.Eval(ua);
    const double sb = seg.Eval(ub);
    const double lo = std::min(sa, sb);
    const double hi = std::max(sa, sb);
    auto it = std::upper_bound(br.begin(), br.end(), lo);
    for (; it != br.end() && *it < hi; ++it)
    {
      cuts.push_back(CubicRoot(seg, *it, ua, ub));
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
    for (int k = 0; k < 3; ++k)
    {
      this->I[k] += this->T * c[k];
    }
    this->T = 0.0;
    this->Done = true;
    return;
  }
  const double tau = mu * len;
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
    return IsFinite(s) && this->Cl.Alpha(s) >= 1.0;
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
    this->Cl.Rgb(seg.Eval(u), c);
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
      for (int k = 0; k + 1 < nk; ++k)
      {
        const double ua = knots[k];
        const double ub = knots[k + 1];
        const double sa = seg.Eval(ua);
        const double sb = seg.Eval(ub);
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
      }
      // Crossings are generated in ray order; a stable sort guards against rounding.
      std::stable_sort(cr.begin(), cr.end(),
        [](const std::pair<double, double>& x, const std::pair<double, double>& y)
        { return x.first < y.first; });
      for (size_t i = 0; i < cr.size() && !this->Done; ++i)
      {
        this->IsoComposite(cr[i].second);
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
  int firstOpaque = -1;
  for (int i = 0; i < NQ; ++i)
  {
    if constexpr (std::is_same<Seg, MultiSegment>::value)
    {
      double sv[4];
      seg.Eval(ua + du * R.X[i], sv);
      ++this->Samples;
      if (this->MCl->Classify(sv, allowOpaque, mu[i], c[i]) == 2)
      {
        firstOpaque = i;
        break;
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
      double a = this->Cl.Alpha(s);
      if (a <= 0.0)
      {
        continue;
      }
      if (a >= 1.0)
      {
        if (allowOpaque)
        {
          firstOpaque = i;
          break;
        }
        a = AlmostOne;
      }
      mu[i] = -std::log1p(-a) * this->Sc.InvUnit;
      this->Cl.Rgb(s, c[i]);
    }
  }

  if (firstOpaque >= 0)
  {
    // The ray becomes opaque inside this step: find where alpha first reaches 1.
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
      for (int k = 0; k < 3; ++k)
      {
        this->I[k] += this->T * ch[k];
      }
      this->T = 0.0;
      this->Done = true;
    }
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
    this->Sum += wl * this->Cl.Alpha(s) * sc.Norm(s);
  }
}

//------------------------------------------------------------------------------
void RayWalker::IsoComposite(double v)
{
  const double a = this->Cl.Alpha(v);
  ++this->Samples;
  if (a <= 0.0)
  {
    return;
  }
  double c[3];
  this->Cl.Rgb(v, c);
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
              const double u =
                (v == sb) ? 1.0 : BisectRoot(seg, v, 0.0, 1.0, sa - v, this->Samples);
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
              const double u =
                (v == sa) ? 0.0 : BisectRoot(seg, v, 0.0, 1.0, sa - v, this->Samples);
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
    }
    else
    {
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
    ta = tb;
    sa = sb;
  }

  if (mipMode && !ms.empty())
  {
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
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - g * (b - a);
    double x2 = a + g * (b - a);
    double f1 = f(x1);
    double f2 = f(x2);
    for (int iter = 0; iter < 100 && b - a > 1e-15 * (std::fabs(a) + std::fabs(b)); ++iter)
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
    this->UpdateExtremum(bestS);
  }
}

//------------------------------------------------------------------------------
// Adds the x positions of a function's nodes (and of non-default midpoints) to breaks.
void AddOpacityBreaks(vtkPiecewiseFunction* f, std::vector<double>& breaks)
{
  if (!f)
  {
    return;
  }
  const int n = f->GetSize();
  double prev[4] = { 0.0, 0.0, 0.5, 0.0 };
  for (int i = 0; i < n; ++i)
  {
    double val[4];
    f->GetNodeValue(i, val);
    breaks.push_back(val[0]);
    if (i > 0 && (prev[2] != 0.5 || prev[3] != 0.0))
    {
      breaks.push_back(prev[0] + prev[2] * (val[0] - prev[0]));
    }
    std::copy(val, val + 4, prev);
  }
}

void AddColorBreaks(vtkColorTransferFunction* f, std::vector<double>& breaks)
{
  if (!f)
  {
    return;
  }
  const int n = f->GetSize();
  double prev[6] = { 0.0, 0.0, 0.0, 0.0, 0.5, 0.0 };
  for (int i = 0; i < n; ++i)
  {
    double val[6];
    f->GetNodeValue(i, val);
    breaks.push_back(val[0]);
    if (i > 0 && (prev[4] != 0.5 || prev[5] != 0.0))
    {
      breaks.push_back(prev[0] + prev[4] * (val[0] - prev[0]));
    }
    std::copy(val, val + 6, prev);
  }
}

//------------------------------------------------------------------------------
// Renders a band of image rows; each thread classifies with its own copies of the functions.
struct RowWorker
{
  const Scene* Sc;
  double* Out;
  vtkIdType* RowSamples;
  vtkPiecewiseFunction* SrcOpacity;
  vtkColorTransferFunction* SrcColor;
  vtkPiecewiseFunction* SrcGray;

  // Multi-component data (Multi.N > 1): the functions of each used component, and the
  // kind, weights and unit distances (the classifiers' function pointers are set per thread).
  MultiClassifier Multi;
  vtkPiecewiseFunction* SrcOpacityM[4] = { nullptr, nullptr, nullptr, nullptr };
  vtkColorTransferFunction* SrcColorM[4] = { nullptr, nullptr, nullptr, nullptr };
  vtkPiecewiseFunction* SrcGrayM[4] = { nullptr, nullptr, nullptr, nullptr };

  vtkSMPThreadLocalObject<vtkPiecewiseFunction> LocalOpacity;
  vtkSMPThreadLocalObject<vtkColorTransferFunction> LocalColor;
  vtkSMPThreadLocalObject<vtkPiecewiseFunction> LocalGray;
  vtkSMPThreadLocalObject<vtkPiecewiseFunction> LocalOpacityM[4];
  vtkSMPThreadLocalObject<vtkColorTransferFunction> LocalColorM[4];
  vtkSMPThreadLocalObject<vtkPiecewiseFunction> LocalGrayM[4];

  void Initialize()
  {
    this->LocalOpacity.Local()->DeepCopy(this->SrcOpacity);
    if (this->SrcColor)
    {
      this->LocalColor.Local()->DeepCopy(this->SrcColor);
    }
    else
    {
      this->LocalGray.Local()->DeepCopy(this->SrcGray);
    }
    for (int c = 0; c < 4; ++c)
    {
      if (this->SrcOpacityM[c])
      {
        this->LocalOpacityM[c].Local()->DeepCopy(this->SrcOpacityM[c]);
      }
      if (this->SrcColorM[c])
      {
        this->LocalColorM[c].Local()->DeepCopy(this->SrcColorM[c]);
      }
      if (this->SrcGrayM[c])
      {
        this->LocalGrayM[c].Local()->DeepCopy(this->SrcGrayM[c]);
      }
    }
  }

  void operator()(vtkIdType rowBegin, vtkIdType rowEnd)
  {
    Classifier cl;
    cl.Opacity = this->LocalOpacity.Local();
    cl.Color = this->SrcColor ? this->LocalColor.Local() : nullptr;
    cl.Gray = this->SrcColor ? nullptr : this->LocalGray.Local();
    MultiClassifier mcl = this->Multi;
    for (int c = 0; c < 4; ++c)
    {
      mcl.Comp[c].Opacity = this->SrcOpacityM[c] ? this->LocalOpacityM[c].Local() : nullptr;
      mcl.Comp[c].Color = this->SrcColorM[c] ? this->LocalColorM[c].Local() : nullptr;
      mcl.Comp[c].Gray = this->SrcGrayM[c] ? this->LocalGrayM[c].Local() : nullptr;
    }
    RayWalker walker(*this->Sc, cl, this->Multi.N > 1 ? &mcl : nullptr);
    const int w = this->Sc->Width;
    const int h = this->Sc->Height;
    const double* m = this->Sc->InvProj;
    for (vtkIdType j = rowBegin; j < rowEnd; ++j)
    {
      walker.Samples = 0;
      const double y = (static_cast<double>(j) + 0.5) / h * 2.0 - 1.0;
      for (int i = 0; i < w; ++i)
      {
        const double x = (i + 0.5) / w * 2.0 - 1.0;
        double ends[2][3];
        bool ok = true;
        for (int e = 0; e < 2; ++e)
        {
          const double ndc[4] = { x, y, e == 0 ? -1.0 : 1.0, 1.0 };
          double p[4];
          for (int r = 0; r < 4; ++r)
          {
            p[r] = m[4 * r] * ndc[0] + m[4 * r + 1] * ndc[1] + m[4 * r + 2] * ndc[2] +
              m[4 * r + 3] * ndc[3];
          }
          if (p[3] == 0.0 || !IsFinite(p[3]))
          {
            ok = false;
            break;
          }
          for (int k = 0; k < 3; ++k)
          {
            ends[e][k] = p[k] / p[3];
          }
        }
        double* out = this->Out + 4 * (static_cast<vtkIdType>(j) * w + i);
        out[0] = out[1] = out[2] = out[3] = 0.0;
        if (!ok)
        {
          continue;
        }
        double dir[3] = { ends[1][0] - ends[0][0], ends[1][1] - ends[0][1],
          ends[1][2] - ends[0][2] };
        const double tmax = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        if (!(tmax > 0.0) || !IsFinite(tmax))
        {
          continue;
        }
        for (int k = 0; k < 3; ++k)
        {
          dir[k] /= tmax;
        }
        walker.Trace(ends[0], dir, tmax, out);
      }
      this->RowSamples[j] = walker.Samples;
    }
  }

  void Reduce() {}
};

// Finite, sorted, unique.
void FinishBreaks(std::vector<double>& breaks)
{
  breaks.erase(std::remove_if(breaks.begin(), breaks.end(), [](double v) { return !IsFinite(v); }),
    breaks.end());
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
}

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
} // anonymous namespace

//------------------------------------------------------------------------------
vtkVolumeReferenceIntegrator::vtkVolumeReferenceIntegrator()
{
  for (int i = 0; i < 6; ++i)
  {
    this->ImplicitFieldBounds[i] = 0.0;
  }
  this->ScalarMode = VTK_SCALAR_MODE_DEFAULT;
  this->ImageSize[0] = 64;
  this->ImageSize[1] = 64;
  this->BlendMode = vtkVolumeMapper::COMPOSITE_BLEND;
  this->StepSize = 0.0;
  this->LastStepSize = 0.0;
  this->AverageIPScalarRange[0] = VTK_FLOAT_MIN;
  this->AverageIPScalarRange[1] = VTK_FLOAT_MAX;
  this->ScalarRange[0] = 0.0;
  this->ScalarRange[1] = -1.0;
  this->NumberOfSamples = 0;
}

//------------------------------------------------------------------------------
vtkVolumeReferenceIntegrator::~vtkVolumeReferenceIntegrator() = default;

//------------------------------------------------------------------------------
void vtkVolumeReferenceIntegrator::SetInputData(vtkImageData* input)
{
  if (this->Input != input || (input && this->ImplicitField))
  {
    this->Input = input;
    if (input)
    {
      this->ImplicitField = nullptr;
    }
    this->Modified();
  }
}

vtkImageData* vtkVolumeReferenceIntegrator::GetInput()
{
  return this->Input;
}

//------------------------------------------------------------------------------
void vtkVolumeReferenceIntegrator::SetImplicitField(vtkImplicitFunction* f, const double bounds[6])
{
  this->ImplicitField = f;
  if (f)
  {
    this->Input = nullptr;
  }
  for (int i = 0; i < 6; ++i)
  {
    this->ImplicitFieldBounds[i] = (f && bounds) ? bounds[i] : 0.0;
  }
  this->Modified();
}

vtkImplicitFunction* vtkVolumeReferenceIntegrator::GetImplicitField()
{
  return this->ImplicitField;
}

//------------------------------------------------------------------------------
void vtkVolumeReferenceIntegrator::SetVolumeProperty(vtkVolumeProperty* property)
{
  if (this->VolumeProperty != property)
  {
    this->VolumeProperty = property;
    this->Modified();
  }
}

vtkVolumeProperty* vtkVolumeReferenceIntegrator::GetVolumeProperty()
{
  return this->VolumeProperty;
}

//------------------------------------------------------------------------------
void vtkVolumeReferenceIntegrator::SetVolumeMatrix(vtkMatrix4x4* matrix)
{
  if (this->VolumeMatrix != matrix)
  {
    this->VolumeMatrix = matrix;
    this->Modified();
  }
}

vtkMatrix4x4* vtkVolumeReferenceIntegrator::GetVolumeMatrix()
{
  return this->VolumeMatrix;
}

//------------------------------------------------------------------------------
void vtkVolumeReferenceIntegrator::SetRegionOfInterest(vtkDataSet* region)
{
  if (this->RegionOfInterest != region)
  {
    this->RegionOfInterest = region;
    this->Modified();
  }
}

vtkDataSet* vtkVolumeReferenceIntegrator::GetRegionOfInterest()
{
  return this->RegionOfInterest;
}

//------------------------------------------------------------------------------
void vtkVolumeReferenceIntegrator::SetCamera(vtkCamera* camera)
{
  if (this->Camera != camera)
  {
    this->Camera = camera;
    this->Modified();
  }
}

vtkCamera* vtkVolumeReferenceIntegrator::GetCamera()
{
  return this->Camera;
}

//------------------------------------------------------------------------------
vtkImageData* vtkVolumeReferenceIntegrator::GetOutput()
{
  return this->Output;
}

//------------------------------------------------------------------------------
int vtkVolumeReferenceIntegrator::Render()
{
  // ---- validation: nothing below touches the output until everything is checked.
  vtkVolumeProperty* prop = this->VolumeProperty;
  if (!prop)
  {
    vtkErrorMacro("Render: no VolumeProperty set.");
    return 0;
  }
  if (!this->Camera)
  {
    vtkErrorMacro("Render: no Camera set.");
    return 0;
  }
  const int w = this->ImageSize[0];
  const int h = this->ImageSize[1];
  if (w <= 0 || h <= 0)
  {
    vtkErrorMacro("Render: ImageSize " << w << " x " << h << " must be positive.");
    return 0;
  }
  const int mode = this->BlendMode;
  if (mode != vtkVolumeMapper::COMPOSITE_BLEND &&
    mode != vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND &&
    mode != vtkVolumeMapper::MINIMUM_INTENSITY_BLEND &&
    mode != vtkVolumeMapper::AVERAGE_INTENSITY_BLEND && mode != vtkVolumeMapper::ADDITIVE_BLEND &&
    mode != vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    vtkErrorMacro("Render: BlendMode " << mode << " is not supported.");
    return 0;
  }
  if (!(this->StepSize >= 0.0) || !IsFinite(this->StepSize))
  {
    vtkErrorMacro("Render: StepSize " << this->StepSize << " must be >= 0 (0 = automatic).");
    return 0;
  }
  const double unit = prop->GetScalarOpacityUnitDistance(0);
  if ((mode == vtkVolumeMapper::COMPOSITE_BLEND || mode == vtkVolumeMapper::ADDITIVE_BLEND) &&
    (!(unit > 0.0) || !IsFinite(unit)))
  {
    vtkErrorMacro(
      "Render: VolumeProperty ScalarOpacityUnitDistance " << unit << " must be positive.");
    return 0;
  }

  double mv[16];
  if (this->VolumeMatrix)
  {
    vtkMatrix4x4::DeepCopy(mv, this->VolumeMatrix);
  }
  else
  {
    vtkMatrix4x4::Identity(mv);
  }
  if (!AllFinite(mv, 16) || vtkMatrix4x4::Determinant(mv) == 0.0)
  {
    vtkErrorMacro("Render: VolumeMatrix is singular or not finite.");
    return 0;
  }

  Scene sc;
  sc.Width = w;
  sc.Height = h;
  sc.Mode = mode;
  sc.InvUnit = (unit > 0.0 && IsFinite(unit)) ? 1.0 / unit : 1.0;
  sc.AvgRange[0] = this->AverageIPScalarRange[0];
  sc.AvgRange[1] = this->AverageIPScalarRange[1];

  std::vector<double> values;
  bool empty = false; // a volume of zero thickness: a transparent image
  double autoStep = 0.0;
  double dataRange[2] = { 0.0, -1.0 };
  double f2w[16]; // field space -> world
  int ncomp = 1;  // scalar components used

  if (this->ImplicitField)
  {
    const double* b = this->ImplicitFieldBounds;
    if (!AllFinite(b, 6) || b[0] > b[1] || b[2] > b[3] || b[4] > b[5])
    {
      vtkErrorMacro("Render: ImplicitField bounds (" << b[0] << ", " << b[1] << ", " << b[2] << ", "
                                                     << b[3] << ", " << b[4] << ", " << b[5]
                                                     << ") are not a valid box.");
      return 0;
    }
    sc.Implicit = true;
    sc.Field = this->ImplicitField;
    std::copy(b, b + 6, sc.Box);
    empty = b[0] == b[1] || b[2] == b[3] || b[4] == b[5];
    std::copy(mv, mv + 16, f2w);
    autoStep = std::numeric_limits<double>::max();
    for (int k = 0; k < 3; ++k)
    {
      const double ex = (b[2 * k + 1] - b[2 * k]) *
        std::sqrt(mv[k] * mv[k] + mv[4 + k] * mv[4 + k] + mv[8 + k] * mv[8 + k]);
      if (ex > 0.0)
      {
        autoStep = std::min(autoStep, ex / 128.0);
      }
    }
  }
  else
  {
    vtkImageData* input = this->Input;
    if (!input)
    {
      vtkErrorMacro("Render: no input (neither SetInputData nor SetImplicitField was called).");
      return 0;
    }
    int dims[3];
    input->GetDimensions(dims);
    int ext[6];
    input->GetExtent(ext);
    if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0)
    {
      vtkErrorMacro("Render: input vtkImageData is empty (dimensions "
        << dims[0] << " x " << dims[1] << " x " << dims[2] << ").");
      return 0;
    }
    const double* sp = input->GetSpacing();
    for (int k = 0; k < 3; ++k)
    {
      if (!(sp[k] > 0.0) || !IsFinite(sp[k]))
      {
        vtkErrorMacro("Render: input vtkImageData spacing ("
          << sp[0] << ", " << sp[1] << ", " << sp[2] << ") must be positive and finite.");
        return 0;
      }
    }
    const double* origin = input->GetOrigin();
    if (!AllFinite(origin, 3))
    {
      vtkErrorMacro("Render: input vtkImageData origin is not finite.");
      return 0;
    }
    double dir[9];
    vtkMatrix3x3::DeepCopy(dir, input->GetDirectionMatrix());
    if (!AllFinite(dir, 9) || vtkMatrix3x3::Determinant(dir) == 0.0)
    {
      vtkErrorMacro("Render: input vtkImageData direction matrix is singular or not finite.");
      return 0;
    }
    // The volume's extent in world units must itself be finite (a finite spacing times a large
    // extent can overflow): every ray parameter is computed from it.
    for (int k = 0; k < 3; ++k)
    {
      const double lo = origin[k] + ext[2 * k] * sp[k], hi = origin[k] + ext[2 * k + 1] * sp[k];
      if (!IsFinite(lo) || !IsFinite(hi) || !IsFinite(hi - lo) || std::fabs(hi) > 1e150 ||
        std::fabs(lo) > 1e150)
      {
        vtkErrorMacro("Render: input vtkImageData bounds along axis "
          << k << " (" << lo << ", " << hi << ") are not finite or beyond 1e150.");
        return 0;
      }
    }

    vtkDataArray* scalars = nullptr;
    bool cellData = false;
    switch (this->ScalarMode)
    {
      case VTK_SCALAR_MODE_DEFAULT:
        scalars = input->GetPointData()->GetScalars();
        if (!scalars)
        {
          scalars = input->GetCellData()->GetScalars();
          cellData = true;
        }
        break;
      case VTK_SCALAR_MODE_USE_POINT_DATA:
        scalars = input->GetPointData()->GetScalars();
        break;
      case VTK_SCALAR_MODE_USE_CELL_DATA:
        scalars = input->GetCellData()->GetScalars();
        cellData = true;
        break;
      default:
        vtkErrorMacro("Render: ScalarMode " << this->ScalarMode
                                            << " is not supported (use DEFAULT, USE_POINT_DATA or "
                                               "USE_CELL_DATA).");
        return 0;
    }
    if (!scalars)
    {
      vtkErrorMacro("Render: input vtkImageData has no "
        << (this->ScalarMode == VTK_SCALAR_MODE_USE_POINT_DATA
               ? "point"
               : (this->ScalarMode == VTK_SCALAR_MODE_USE_CELL_DATA ? "cell" : "point or cell"))
        << " scalars.");
      return 0;
    }
    if (scalars->GetNumberOfComponents() < 1)
    {
      vtkErrorMacro("Render: input scalars '" << (scalars->GetName() ? scalars->GetName() : "")
                                              << "' have no components.");
      return 0;
    }
    const vtkIdType expected = cellData ? input->GetNumberOfCells() : input->GetNumberOfPoints();
    if (scalars->GetNumberOfTuples() != expected)
    {
      vtkErrorMacro("Render: input " << (cellData ? "cell" : "point") << " scalars '"
                                     << (scalars->GetName() ? scalars->GetName() : "") << "' have "
                                     << scalars->GetNumberOfTuples() << " tuples, expected "
                                     << expected << ".");
      return 0;
    }

    ncomp = scalars->GetNumberOfComponents();
    const char* sname = scalars->GetName() ? scalars->GetName() : "";
    if (ncomp > 4)
    {
      vtkErrorMacro("Render: input scalars '" << sname << "' have " << ncomp
                                              << " components; at most 4 are supported.");
      return 0;
    }
    if (ncomp > 1 && mode != vtkVolumeMapper::COMPOSITE_BLEND)
    {
      vtkErrorMacro("Render: multi-component input (scalars '"
        << sname << "', " << ncomp << " components) is only supported with COMPOSITE_BLEND, not "
        << "BlendMode " << mode << ".");
      return 0;
    }
    if (ncomp > 1 && !prop->GetIndependentComponents())
    {
      if (ncomp == 3)
      {
        vtkErrorMacro("Render: 3 dependent components (IndependentComponents off) are not "
                      "supported (VTK supports 2 or 4 dependent components).");
        return 0;
      }
      if (ncomp == 4 && scalars->GetDataType() != VTK_UNSIGNED_CHAR)
      {
        vtkErrorMacro("Render: 4 dependent components (RGBA, IndependentComponents off) require "
                      "unsigned char scalars, got "
          << scalars->GetDataTypeAsString() << ".");
        return 0;
      }
    }
    if (ncomp > 1 && prop->GetIndependentComponents())
    {
      for (int c = 1; c < ncomp; ++c)
      {
        const double uc = prop->GetScalarOpacityUnitDistance(c);
        if (!(uc > 0.0) || !IsFinite(uc))
        {
          vtkErrorMacro("Render: VolumeProperty ScalarOpacityUnitDistance("
            << c << ") " << uc << " must be positive.");
          return 0;
        }
      }
    }

    empty = dims[0] < 2 || dims[1] < 2 || dims[2] < 2;
    const vtkIdType nv = scalars->GetNumberOfTuples();
    if (ncomp > 1)
    {
      values.resize(static_cast<size_t>(nv) * ncomp);
      for (vtkIdType i = 0; i < nv; ++i)
      {
        for (int c = 0; c < ncomp; ++c)
        {
          values[static_cast<size_t>(i) * ncomp + c] = scalars->GetComponent(i, c);
        }
      }
    }
    else
    {
      values.resize(static_cast<size_t>(nv));
    }
    for (vtkIdType i = 0; i < nv; ++i)
    {
      const double v = scalars->GetComponent(i, 0);
      if (ncomp == 1)
      {
        values[static_cast<size_t>(i)] = v;
      }
      if (IsFinite(v))
      {
        if (dataRange[0] > dataRange[1])
        {
          dataRange[0] = dataRange[1] = v;
        }
        else
        {
          dataRange[0] = std::min(dataRange[0], v);
          dataRange[1] = std::max(dataRange[1], v);
        }
      }
    }
    sc.Values = values.data();
    sc.NComp = ncomp;
    std::copy(dims, dims + 3, sc.Dims);
    sc.CellData = cellData;
    sc.Linear = prop->GetInterpolationType() != VTK_NEAREST_INTERPOLATION;
    for (int k = 0; k < 3; ++k)
    {
      sc.Box[2 * k] = 0.0;
      sc.Box[2 * k + 1] = dims[k] - 1.0;
    }

    // 0-based index -> physical -> world.
    double i2p[16];
    vtkMatrix4x4::Identity(i2p);
    for (int r = 0; r < 3; ++r)
    {
      double t = origin[r];
      for (int k = 0; k < 3; ++k)
      {
        i2p[4 * r + k] = dir[3 * r + k] * sp[k];
        t += dir[3 * r + k] * sp[k] * ext[2 * k];
      }
      i2p[4 * r + 3] = t;
    }
    vtkMatrix4x4::Multiply4x4(mv, i2p, f2w);
    autoStep = std::numeric_limits<double>::max();
    for (int k = 0; k < 3; ++k)
    {
      const double edge =
        std::sqrt(f2w[k] * f2w[k] + f2w[4 + k] * f2w[4 + k] + f2w[8 + k] * f2w[8 + k]);
      autoStep = std::min(autoStep, 0.5 * edge);
    }
  }

  if (!AllFinite(f2w, 16) || vtkMatrix4x4::Determinant(f2w) == 0.0)
  {
    vtkErrorMacro("Render: the volume's model-to-world transform is singular.");
    return 0;
  }
  vtkMatrix4x4::Invert(f2w, sc.W2F);
  vtkMatrix4x4::Invert(mv, sc.W2M);
  if (this->RegionOfInterest)
  {
    if (!this->RegionSurface)
    {
      this->RegionSurface = vtkSmartPointer<vtkRegionOfInterestSurface>::New();
    }
    this->RegionSurface->SetRegion(this->RegionOfInterest);
    if (!this->RegionSurface->Update())
    {
      vtkErrorMacro("Render: the region of interest cannot be used (see the error above).");
      return 0;
    }
    sc.Region = this->RegionSurface;
  }

  // Normalisation for the average and additive modes.
  if (mode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND || mode == vtkVolumeMapper::ADDITIVE_BLEND)
  {
    double r[2] = { this->ScalarRange[0], this->ScalarRange[1] };
    if (r[0] > r[1])
    {
      if (sc.Implicit)
      {
        vtkErrorMacro("Render: ScalarRange must be set to use an ImplicitField with the "
                      "average or additive blend mode.");
        return 0;
      }
      r[0] = dataRange[0];
      r[1] = dataRange[1];
    }
    if (r[0] > r[1] || !IsFinite(r[0]) || !IsFinite(r[1]))
    {
      r[0] = r[1] = 0.0; // no finite value at all: every sample is transparent anyway
    }
    sc.NormLo = r[0];
    sc.NormScale = (r[1] > r[0]) ? 1.0 / (r[1] - r[0]) : 0.0;
  }

  // Camera: NDC -> world.
  double proj[16];
  vtkMatrix4x4::DeepCopy(
    proj, this->Camera->GetCompositeProjectionTransformMatrix(static_cast<double>(w) / h, -1, 1));
  if (!AllFinite(proj, 16) || vtkMatrix4x4::Determinant(proj) == 0.0)
  {
    vtkErrorMacro("Render: the Camera's projection is singular (check its clipping range).");
    return 0;
  }
  vtkMatrix4x4::Invert(proj, sc.InvProj);

  // Transfer functions of component 0 (Get* create VTK's defaults when unset).
  vtkPiecewiseFunction* opacity = prop->GetScalarOpacity(0);
  vtkColorTransferFunction* color = nullptr;
  vtkPiecewiseFunction* gray = nullptr;
  if (prop->GetColorChannels(0) == 1)
  {
    gray = prop->GetGrayTransferFunction(0);
  }
  else
  {
    color = prop->GetRGBTransferFunction(0);
  }
  if (!opacity || (!color && !gray))
  {
    vtkErrorMacro("Render: VolumeProperty has no scalar opacity or colour function.");
    return 0;
  }

  AddOpacityBreaks(opacity, sc.Breaks);
  AddOpacityBreaks(gray, sc.Breaks);
  AddColorBreaks(color, sc.Breaks);
  if (mode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND)
  {
    sc.Breaks.push_back(sc.AvgRange[0]);
    sc.Breaks.push_back(sc.AvgRange[1]);
  }
  sc.Breaks.erase(
    std::remove_if(sc.Breaks.begin(), sc.Breaks.end(), [](double v) { return !IsFinite(v); }),
    sc.Breaks.end());
  std::sort(sc.Breaks.begin(), sc.Breaks.end());
  sc.Breaks.erase(std::unique(sc.Breaks.begin(), sc.Breaks.end()), sc.Breaks.end());

  if (mode == vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    vtkContourValues* iso = prop->GetIsoSurfaceValues();
    const int niso = iso ? iso->GetNumberOfContours() : 0;
    for (int i = 0; i < niso; ++i)
    {
      const double v = iso->GetValue(i);
      if (IsFinite(v))
      {
        sc.Iso.push_back(v);
      }
    }
    std::sort(sc.Iso.begin(), sc.Iso.end());
    sc.Iso.erase(std::unique(sc.Iso.begin(), sc.Iso.end()), sc.Iso.end());
  }

  // Multi-component classification (COMPOSITE_BLEND only, checked above).
  MultiClassifier multi;
  vtkPiecewiseFunction* opacityM[4] = { nullptr, nullptr, nullptr, nullptr };
  vtkColorTransferFunction* colorM[4] = { nullptr, nullptr, nullptr, nullptr };
  vtkPiecewiseFunction* grayM[4] = { nullptr, nullptr, nullptr, nullptr };
  if (ncomp > 1)
  {
    multi.N = ncomp;
    if (prop->GetIndependentComponents())
    {
      multi.Kind = MultiIndependent;
      for (int c = 0; c < ncomp; ++c)
      {
        const double wc = prop->GetComponentWeight(c);
        multi.Weight[c] = (wc > 0.0 && IsFinite(wc)) ? wc : 0.0;
        multi.InvUnit[c] = 1.0 / prop->GetScalarOpacityUnitDistance(c);
        opacityM[c] = prop->GetScalarOpacity(c);
        if (prop->GetColorChannels(c) == 1)
        {
          grayM[c] = prop->GetGrayTransferFunction(c);
        }
        else
        {
          colorM[c] = prop->GetRGBTransferFunction(c);
        }
        if (!opacityM[c] || (!colorM[c] && !grayM[c]))
        {
          vtkErrorMacro("Render: VolumeProperty has no scalar opacity or colour function for "
                        "component "
            << c << ".");
          return 0;
        }
        if (multi.Weight[c] > 0.0) // a component of weight 0 is not seen at all
        {
          AddOpacityBreaks(opacityM[c], sc.CompBreaks[c]);
          AddOpacityBreaks(grayM[c], sc.CompBreaks[c]);
          AddColorBreaks(colorM[c], sc.CompBreaks[c]);
        }
      }
    }
    else
    {
      multi.Kind = ncomp == 2 ? MultiDependent2 : MultiDependent4;
      multi.InvUnit[0] = sc.InvUnit;
      opacityM[0] = opacity;
      if (ncomp == 2)
      {
        colorM[0] = color;
        grayM[0] = gray;
        AddOpacityBreaks(gray, sc.CompBreaks[0]);
        AddColorBreaks(color, sc.CompBreaks[0]);
        AddOpacityBreaks(opacity, sc.CompBreaks[1]);
      }
      else
      {
        AddOpacityBreaks(opacity, sc.CompBreaks[3]);
      }
    }
    for (int c = 0; c < ncomp; ++c)
    {
      FinishBreaks(sc.CompBreaks[c]);
    }
  }

  sc.Step = this->StepSize > 0.0 ? this->StepSize : autoStep;
  if (!(sc.Step > 0.0) || !IsFinite(sc.Step))
  {
    vtkErrorMacro("Render: could not determine a quadrature step (degenerate volume).");
    return 0;
  }

  // ---- integration
  vtkNew<vtkDoubleArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  double* out = rgba->GetPointer(0);
  std::fill(out, out + 4 * static_cast<vtkIdType>(w) * h, 0.0);
  std::vector<vtkIdType> rowSamples(static_cast<size_t>(h), 0);

  if (!empty && !(mode == vtkVolumeMapper::ISOSURFACE_BLEND && sc.Iso.empty()))
  {
    RowWorker worker;
    worker.Sc = &sc;
    worker.Out = out;
    worker.RowSamples = rowSamples.data();
    worker.SrcOpacity = opacity;
    worker.SrcColor = color;
    worker.SrcGray = gray;
    worker.Multi = multi;
    for (int c = 0; c < 4; ++c)
    {
      worker.SrcOpacityM[c] = opacityM[c];
      worker.SrcColorM[c] = colorM[c];
      worker.SrcGrayM[c] = grayM[c];
    }
    (void)Rule(); // build the static rule before the threads start
    vtkSMPTools::For(0, h, 1, worker);
  }

  vtkIdType samples = 0;
  for (vtkIdType s : rowSamples)
  {
    samples += s;
  }
  this->NumberOfSamples = samples;
  this->LastStepSize = sc.Step;

  this->Output->Initialize();
  this->Output->SetExtent(0, w - 1, 0, h - 1, 0, 0);
  this->Output->SetOrigin(0.0, 0.0, 0.0);
  this->Output->SetSpacing(1.0, 1.0, 1.0);
  this->Output->GetPointData()->SetScalars(rgba);
  this->Modified();
  return 1;
}

//------------------------------------------------------------------------------
void vtkVolumeReferenceIntegrator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Input: " << static_cast<void*>(this->Input.GetPointer()) << "\n";
  os << indent << "ScalarMode: " << this->ScalarMode << "\n";
  os << indent << "ImplicitField: " << static_cast<void*>(this->ImplicitField.GetPointer()) << "\n";
  os << indent << "ImplicitFieldBounds: (" << this->ImplicitFieldBounds[0] << ", "
     << this->ImplicitFieldBounds[1] << ", " << this->ImplicitFieldBounds[2] << ", "
     << this->ImplicitFieldBounds[3] << ", " << this->ImplicitFieldBounds[4] << ", "
     << this->ImplicitFieldBounds[5] << ")\n";
  os << indent << "VolumeProperty: " << static_cast<void*>(this->VolumeProperty.GetPointer())
     << "\n";
  os << indent << "VolumeMatrix: ";
  if (this->VolumeMatrix)
  {
    os << "\n";
    this->VolumeMatrix->PrintSelf(os, indent.GetNextIndent());
  }
  else
  {
    os << "(none: identity)\n";
  }
  os << indent << "Camera: " << static_cast<void*>(this->Camera.GetPointer()) << "\n";
  os << indent << "ImageSize: " << this->ImageSize[0] << " x " << this->ImageSize[1] << "\n";
  os << indent << "BlendMode: " << this->BlendMode << "\n";
  os << indent << "StepSize: " << this->StepSize << (this->StepSize == 0.0 ? " (automatic)" : "")
     << "\n";
  os << indent << "LastStepSize: " << this->LastStepSize << "\n";
  os << indent << "AverageIPScalarRange: (" << this->AverageIPScalarRange[0] << ", "
     << this->AverageIPScalarRange[1] << ")\n";
  os << indent << "ScalarRange: (" << this->ScalarRange[0] << ", " << this->ScalarRange[1] << ")"
     << (this->ScalarRange[0] > this->ScalarRange[1] ? " (automatic)" : "") << "\n";
  os << indent << "NumberOfSamples: " << this->NumberOfSamples << "\n";
  os << indent << "Output: " << static_cast<void*>(this->Output.GetPointer()) << "\n";
}
