#include "vtkVolumeReferenceIntegrator.h"

#include "vtkAbstractMapper.h" // For VTK_SCALAR_MODE_*
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkEmissionAbsorptionPrivate.h" // For OpticalDepth
#include "vtkImageData.h"
#include "vtkImplicitFunction.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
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
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkVolumeReferenceIntegrator);

namespace
{
using vtkEmissionAbsorptionPrivate::OpticalDepth;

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
// How far the shading may turn over one shaded sub-step (ShadingTurn) before it is halved.
constexpr double ShadingTurnLimit = 0.5;
// Points per shaded sub-step where the kinks that are not located exactly are looked for.
constexpr int KinkScan = 8;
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
        const double mi = OpticalDepth(a) * this->InvUnit[i];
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
    mu = OpticalDepth(a) * this->InvUnit[0];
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
// One light as the shading sees it: world space, colours times the intensity.
struct ShadeLight
{
  int Kind = 0; // 0 headlight (L = V), 1 directional, 2 positional
  double Diffuse[3] = { 0.0, 0.0, 0.0 };
  double Specular[3] = { 0.0, 0.0, 0.0 };
  double ToLight[3] = { 0.0, 0.0, 0.0 };  // directional: unit vector towards the light
  double Position[3] = { 0.0, 0.0, 0.0 }; // positional
  double Spot[3] = { 0.0, 0.0, 0.0 };     // positional: unit direction it points in
  double Atten[3] = { 1.0, 0.0, 0.0 };
  bool Cone = false;
  double ConeCos = -1.0;
  double Exponent = 1.0;
};

// Blinn-Phong shading of composite / iso samples (see the class description).
struct Shading
{
  bool On = false;
  double Ka = 0.0;
  double Kd = 0.0;
  double Ks = 0.0;
  double Power = 1.0;
  bool TwoSided = true;
  std::vector<ShadeLight> Lights;
  double H[3] = { 1.0, 1.0, 1.0 }; // central-difference half-widths, index units
  double G2W[9];                   // world gradient = G2W (row-major) * index gradient
  bool MayClamp = false;           // whether the shaded colour can exceed 1
  bool Positional = false;         // whether a light is positional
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
  Shading Sh;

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
// Value strides of the scene's field: points, or cells (dims - 1).
void ValueStrides(const Scene& sc, vtkIdType stride[3])
{
  const int nx = sc.Dims[0];
  const int ny = sc.Dims[1];
  stride[0] = 1;
  stride[1] = sc.CellData ? (nx - 1) : nx;
  stride[2] =
    sc.CellData ? static_cast<vtkIdType>(nx - 1) * (ny - 1) : static_cast<vtkIdType>(nx) * ny;
}

//------------------------------------------------------------------------------
// A piece of a shaded ray: the scalar, and where the piece lies in field and world space.
struct ShadedSegment
{
  CubicSegment S;
  const Scene* Sc;
  double Q0[3]; // field space: q(u) = Q0 + u DQ
  double DQ[3];
  double X0[3]; // world: x(u) = X0 + u DX
  double DX[3];
  double V[3]; // unit vector back along the ray (towards the eye)
  // Nearest interpolation: the gradient is constant on the piece (taken at its middle, away
  // from the planes where a central-difference point changes sample).
  bool Fixed = false;
  bool FixedValid = false;
  double FixedG[3] = { 0.0, 0.0, 0.0 };
  double Eval(double u) const { return this->S.Eval(u); }
  double Derivative(double u) const { return this->S.Derivative(u); }
  void At(double u, double q[3], double x[3]) const
  {
    for (int k = 0; k < 3; ++k)
    {
      q[k] = this->Q0[k] + u * this->DQ[k];
      x[k] = this->X0[k] + u * this->DX[k];
    }
  }
};

//------------------------------------------------------------------------------
// The interpolated field of one-component image data at field-space point q (point-index
// coordinates), clamped to the volume as a clamp-to-edge texture, with the ray walker's
// interpolation (trilinear between points or cell centres, or nearest). NaN where a sample it
// uses is not finite.
double FieldAt(const Scene& sc, const double q[3])
{
  const int* n = sc.Dims;
  vtkIdType stride[3];
  ValueStrides(sc, stride);
  vtkIdType i0[3];
  vtkIdType i1[3];
  double f[3];
  for (int k = 0; k < 3; ++k)
  {
    const double x = FiniteClamp(q[k], n[k] - 1.0);
    int c0;
    int c1;
    f[k] = 0.0;
    if (!sc.Linear)
    {
      const double fi = sc.CellData ? std::floor(x) : std::floor(x + 0.5);
      c0 = c1 = static_cast<int>(FiniteClamp(fi, sc.CellData ? n[k] - 2.0 : n[k] - 1.0));
    }
    else if (!sc.CellData)
    {
      c0 = static_cast<int>(FiniteClamp(std::floor(x), n[k] - 2.0));
      c1 = c0 + 1;
      f[k] = std::min(std::max(x - c0, 0.0), 1.0);
    }
    else if (n[k] - 1 >= 2)
    {
      c0 = static_cast<int>(FiniteClamp(std::floor(x - 0.5), n[k] - 3.0));
      c1 = c0 + 1;
      f[k] = std::min(std::max(x - (c0 + 0.5), 0.0), 1.0);
    }
    else
    {
      c0 = c1 = 0;
    }
    i0[k] = c0 * stride[k];
    i1[k] = c1 * stride[k];
  }
  double v[8];
  for (int c = 0; c < 8; ++c)
  {
    v[c] =
      sc.Values[((c & 1) ? i1[0] : i0[0]) + ((c & 2) ? i1[1] : i0[1]) + ((c & 4) ? i1[2] : i0[2])];
    if (!IsFinite(v[c]))
    {
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
  double e[4];
  for (int c = 0; c < 4; ++c)
  {
    e[c] = v[2 * c] + (v[2 * c + 1] - v[2 * c]) * f[0];
  }
  const double y0 = e[0] + (e[1] - e[0]) * f[1];
  const double y1 = e[2] + (e[3] - e[2]) * f[1];
  return y0 + (y1 - y0) * f[2];
}

// The world gradient at field-space point q by central differences of half-width H[i] along
// each index axis (VTK's ray caster's gradient); false where it is 0 or not finite.
bool WorldGradient(const Scene& sc, const double q[3], double g[3])
{
  const Shading& sh = sc.Sh;
  double gi[3];
  for (int i = 0; i < 3; ++i)
  {
    double p[3] = { q[0], q[1], q[2] };
    p[i] = q[i] + sh.H[i];
    const double up = FieldAt(sc, p);
    p[i] = q[i] - sh.H[i];
    const double down = FieldAt(sc, p);
    gi[i] = (up - down) / (2.0 * sh.H[i]);
  }
  for (int j = 0; j < 3; ++j)
  {
    g[j] = sh.G2W[3 * j] * gi[0] + sh.G2W[3 * j + 1] * gi[1] + sh.G2W[3 * j + 2] * gi[2];
  }
  const double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  return g2 > 0.0 && IsFinite(g2);
}

// The world gradient along a shaded piece at u (q = its field-space point).
bool PieceGradient(const ShadedSegment& seg, const double q[3], double g[3])
{
  if (seg.Fixed)
  {
    std::copy(seg.FixedG, seg.FixedG + 3, g);
    return seg.FixedValid;
  }
  return WorldGradient(*seg.Sc, q, g);
}

// The unit vector from world point x towards light l (v: towards the eye) and the light's
// attenuation there (distance and spot cone; 1 for headlights and directional lights).
void LightVector(const ShadeLight& l, const double x[3], const double v[3], double L[3], double& a)
{
  a = 1.0;
  if (l.Kind == 0)
  {
    std::copy(v, v + 3, L);
    return;
  }
  if (l.Kind == 1)
  {
    std::copy(l.ToLight, l.ToLight + 3, L);
    return;
  }
  double d[3] = { l.Position[0] - x[0], l.Position[1] - x[1], l.Position[2] - x[2] };
  const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int k = 0; k < 3; ++k)
  {
    L[k] = dist > 0.0 ? d[k] / dist : v[k];
  }
  a = 1.0 / std::max(l.Atten[0] + l.Atten[1] * dist + l.Atten[2] * dist * dist, 1e-30);
  if (l.Cone)
  {
    const double cd = -(L[0] * l.Spot[0] + L[1] * l.Spot[1] + L[2] * l.Spot[2]);
    a = cd >= l.ConeCos ? a * std::pow(std::max(cd, 0.0), l.Exponent) : 0.0;
  }
}

// The shaded colour before the clamp, for colour c at world point x, world gradient g
// (hasG false: no normal, ambient only), view vector v.
void ShadeRaw(const Shading& sh, bool hasG, const double g[3], const double x[3], const double v[3],
  const double c[3], double out[3])
{
  double n[3] = { 0.0, 0.0, 0.0 };
  if (hasG)
  {
    const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int k = 0; k < 3; ++k)
    {
      n[k] = g[k] / len;
    }
  }
  double diff[3] = { 0.0, 0.0, 0.0 };
  double spec[3] = { 0.0, 0.0, 0.0 };
  for (const ShadeLight& l : sh.Lights)
  {
    double L[3];
    double a;
    LightVector(l, x, v, L, a);
    double h[3] = { L[0] + v[0], L[1] + v[1], L[2] + v[2] };
    const double hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    double nl = n[0] * L[0] + n[1] * L[1] + n[2] * L[2];
    double nh = hl > 0.0 ? (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / hl : 0.0;
    if (sh.TwoSided)
    {
      nl = std::fabs(nl);
      nh = std::fabs(nh);
    }
    const double fd = nl > 0.0 ? a * nl : 0.0;
    const double fs = nh > 0.0 ? a * std::pow(nh, sh.Power) : 0.0;
    for (int k = 0; k < 3; ++k)
    {
      diff[k] += fd * l.Diffuse[k];
      spec[k] += fs * l.Specular[k];
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    out[k] = sh.Ka * c[k] + sh.Kd * c[k] * diff[k] + sh.Ks * spec[k];
  }
}

// c shaded at u along a shaded piece (in place); unshaded pieces keep their colour.
template <class Seg>
inline void ShadeNode(const Seg&, double, double[3])
{
}

inline void ShadeNode(const ShadedSegment& seg, double u, double c[3])
{
  double q[3];
  double x[3];
  double g[3];
  seg.At(u, q, x);
  const bool hasG = PieceGradient(seg, q, g);
  double raw[3];
  ShadeRaw(seg.Sc->Sh, hasG, g, x, seg.V, c, raw);
  for (int k = 0; k < 3; ++k)
  {
    c[k] = raw[k] > 0.0 ? (raw[k] < 1.0 ? raw[k] : 1.0) : 0.0;
  }
}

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

  void ConstantPiece(double s, double len, double t0);
  void CubicPiece(const CubicSegment& seg, double len, double t0);
  void PieceCuts(const CubicSegment& seg);
  void MultiConstantPiece(const double* s, double len);
  void MultiCubicPiece(const MultiSegment& seg, double len);
  void MultiTrilinearPiece(const vtkIdType i0[3], const vtkIdType i1[3], const double fa[3],
    const double fd[3], double len);

  template <class Seg>
  bool OpaqueAt(const Seg& seg, double u);
  template <class Seg>
  void OpaqueColorAt(const Seg& seg, double u, double c[3]);

  template <class Seg>
  void CompositeStep(const Seg& seg, double ua, double ub, double len, int depth, bool allowOpaque);
  template <class Seg>
  int ClassifyNodes(
    const Seg& seg, double ua, double du, bool allowOpaque, double mu[NQ], double c[NQ][3]);
  template <class Seg>
  void OpaqueInStep(const Seg& seg, double ua, double du, int firstOpaque, double len, int depth);
  template <class Seg>
  void IntensityStep(const Seg& seg, double ua, double ub, double len);
  template <class Seg>
  void SmoothSpan(const Seg& seg, double ua, double ub, double len);

  void IsoComposite(double v, double t = 0.0);
  void UpdateExtremum(double s);

  // shading (image data): the ray in world and field space, as Trace / TraceImage see it
  double RayW0[3];
  double RayWD[3];
  double RayF0[3];
  double RayFD[3];
  std::vector<double> KinkA; // sampled kink functions at a sub-step's start (ShadedSpan)
  std::vector<double> KinkCuts;
  void ShadedPiece(const CubicSegment& seg, double t0, double t1);
  void ShadedSpan(const ShadedSegment& seg, double ua, double ub, double len);
  void ShadedStep(const ShadedSegment& seg, double ua, double ub, double len, int depth);
  void KinkValues(const ShadedSegment& seg, double u, std::vector<double>& k) const;
  double KinkRoot(const ShadedSegment& seg, size_t i, double lo, double hi, bool negativeLo) const;
  void KinkPair(const ShadedSegment& seg, size_t i, double lo, double hi, double y0, double y1,
    double y2, std::vector<double>& roots) const;
  std::vector<std::vector<double>> KinkScanValues;
  void ShadeAt(double t, double c[3]) const;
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

// The trilinear cell of a piece [t0, t1] of the field-space ray p0 + d t (tm its midpoint):
// per axis the two sample offsets (i0, i1: index times stride) and the weight of the second,
// fa + fd u for u in [0, 1].
void TrilinearCell(const Scene& sc, const vtkIdType stride[3], const double p0[3],
  const double d[3], double t0, double t1, double tm, vtkIdType i0[3], vtkIdType i1[3],
  double fa[3], double fd[3])
{
  const int* n = sc.Dims;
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
}

// The trilinear interpolant of the corner values v along a piece, as a cubic in u: nested
// lerps as polynomials in u, x (linear), y (quadratic), z (cubic); the weight of the upper
// sample along axis k is fa[k] + fd[k] u.
void BuildCubic(const double fa[3], const double fd[3], const double v[8], CubicSegment& seg)
{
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
      const double tau = OpticalDepth(a) * sc.InvUnit * len;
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
    ShadeNode(seg, u, c);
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
      double a = this->Cl.Alpha(s);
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
      this->Cl.Rgb(s, c[i]);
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
    for (int k = 0; k < 3; ++k)
    {
      this->I[k] += this->T * ch[k];
    }
    this->T = 0.0;
    this->Done = true;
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
    this->Sum += wl * this->Cl.Alpha(s) * sc.Norm(s);
  }
}

//------------------------------------------------------------------------------
void RayWalker::IsoComposite(double v, double t)
{
  const double a = this->Cl.Alpha(v);
  ++this->Samples;
  if (a <= 0.0)
  {
    return;
  }
  double c[3];
  this->Cl.Rgb(v, c);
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
// The cubic through (u[j], y[j]), j = 0..3 (distinct u), as monomial coefficients.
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

// Appends to cuts the u in (0, 1) where N.L or N.H changes sign along the shaded piece for the
// lights whose L and H are constant along the ray (headlights, directional lights): the world
// gradient is a cubic vector on the piece (every central-difference point stays in one cell),
// found from four samples, so each of these is a cubic.
void AppendLightRoots(const ShadedSegment& seg, std::vector<double>& cuts)
{
  static const std::vector<double> zero{ 0.0 };
  const double u[4] = { 0.125, 0.375, 0.625, 0.875 };
  double g[3][4];
  for (int j = 0; j < 4; ++j)
  {
    double q[3];
    double x[3];
    double gj[3];
    seg.At(u[j], q, x);
    PieceGradient(seg, q, gj);
    for (int k = 0; k < 3; ++k)
    {
      if (!IsFinite(gj[k]))
      {
        return; // a stencil value is not finite: no normal to follow
      }
      g[k][j] = gj[k];
    }
  }
  double gc[3][4];
  for (int k = 0; k < 3; ++k)
  {
    FitCubic(u, g[k], gc[k]);
  }
  for (const ShadeLight& l : seg.Sc->Sh.Lights)
  {
    if (l.Kind == 2)
    {
      continue;
    }
    const double* L = l.Kind == 0 ? seg.V : l.ToLight;
    const double lv[3] = { L[0] + seg.V[0], L[1] + seg.V[1], L[2] + seg.V[2] };
    for (const double* w : { L, lv })
    {
      CubicSegment kink;
      for (int i = 0; i < 4; ++i)
      {
        kink.C[i] = w[0] * gc[0][i] + w[1] * gc[1][i] + w[2] * gc[2][i];
      }
      AppendBreakRoots(kink, zero, cuts);
      if (l.Kind == 0)
      {
        break; // H = L
      }
    }
  }
}

// The functions whose sign changes are the shaded colour's kinks that are not located exactly
// (AppendLightRoots): N.L and N.H of the positional lights and the edges of their cones, and
// c' - 1 per channel where the clamp may act.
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
  for (const ShadeLight& l : sh.Lights)
  {
    if (l.Kind == 2)
    {
      double L[3];
      double a;
      LightVector(l, x, seg.V, L, a);
      k.push_back(g[0] * L[0] + g[1] * L[1] + g[2] * L[2]);
      k.push_back(g[0] * (L[0] + seg.V[0]) + g[1] * (L[1] + seg.V[1]) + g[2] * (L[2] + seg.V[2]));
      if (l.Cone) // the spot factor jumps to 0 at the cone's edge
      {
        k.push_back(-(L[0] * l.Spot[0] + L[1] * l.Spot[1] + L[2] * l.Spot[2]) - l.ConeCos);
      }
    }
  }
  if (sh.MayClamp)
  {
    const double s = seg.Eval(u);
    double c[3] = { 0.0, 0.0, 0.0 };
    if (IsFinite(s))
    {
      this->Cl.Rgb(s, c);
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
  const bool sampled = sh.Positional || sh.MayClamp;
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

// How far the shaded colour's directions turn over [ua, ub]: the largest change of the unit
// normal and of the unit vectors to positional lights between its ends and middle (a normal
// that is 0 is left out), times sqrt(specular power) (the highlight's angular scale).
double ShadingTurn(const ShadedSegment& seg, double ua, double ub)
{
  const Shading& sh = seg.Sc->Sh;
  double n[3][3];
  bool has[3];
  double L[3][3];
  double turn = 0.0;
  for (int i = 0; i < 3; ++i)
  {
    const double u = i == 0 ? ua : (i == 1 ? 0.5 * (ua + ub) : ub);
    double q[3];
    double x[3];
    seg.At(u, q, x);
    has[i] = PieceGradient(seg, q, n[i]);
    const double len = has[i] ? std::sqrt(vtkMath::Dot(n[i], n[i])) : 0.0;
    for (int k = 0; k < 3; ++k)
    {
      n[i][k] = has[i] ? n[i][k] / len : 0.0;
    }
    for (const ShadeLight& l : sh.Lights)
    {
      if (l.Kind == 2)
      {
        double a;
        LightVector(l, x, seg.V, L[i], a);
        if (i > 0)
        {
          turn = std::max(turn, std::sqrt(vtkMath::Distance2BetweenPoints(L[i], L[i - 1])));
        }
      }
    }
  }
  for (int i = 1; i < 3; ++i)
  {
    if (has[i] && has[i - 1])
    {
      turn = std::max(turn, std::sqrt(vtkMath::Distance2BetweenPoints(n[i], n[i - 1])));
    }
  }
  return turn * std::sqrt(std::max(1.0, sh.Power));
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
    double unused = 0.0; // f keeps the extremum itself (bestS)
    GoldenSectionMinimum(f, a, b, 100, 0.0, 1e-15, unused);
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
// Finite, sorted, unique.
void FinishBreaks(std::vector<double>& breaks)
{
  breaks.erase(std::remove_if(breaks.begin(), breaks.end(), [](double v) { return !IsFinite(v); }),
    breaks.end());
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
}

// The multi-component classification (ncomp > 1, COMPOSITE_BLEND): kind, weights, unit distances
// and the functions of each used component, their break values in sc.CompBreaks. False, with
// the component in `bad`, when one has no scalar opacity or colour function.
bool SetUpMulti(Scene& sc, vtkVolumeProperty* prop, int ncomp, vtkPiecewiseFunction* opacity,
  vtkColorTransferFunction* color, vtkPiecewiseFunction* gray, MultiClassifier& multi,
  vtkPiecewiseFunction* opacityM[4], vtkColorTransferFunction* colorM[4],
  vtkPiecewiseFunction* grayM[4], int& bad)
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
        bad = c;
        return false;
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
  return true;
}

//------------------------------------------------------------------------------
// The lights that are on, in world space for `camera` (see SetLights): none given, the white
// headlight of intensity 1 a vtkRenderer creates.
void GatherLights(vtkLightCollection* lights, vtkCamera* camera, std::vector<ShadeLight>& out)
{
  out.clear();
  if (!lights)
  {
    ShadeLight l;
    std::fill(l.Diffuse, l.Diffuse + 3, 1.0);
    std::fill(l.Specular, l.Specular + 3, 1.0);
    out.push_back(l);
    return;
  }
  vtkCollectionSimpleIterator it;
  lights->InitTraversal(it);
  while (vtkLight* light = lights->GetNextLight(it))
  {
    if (!light->GetSwitch())
    {
      continue;
    }
    ShadeLight l;
    const double intensity = light->GetIntensity();
    for (int k = 0; k < 3; ++k)
    {
      l.Diffuse[k] = light->GetDiffuseColor()[k] * intensity;
      l.Specular[k] = light->GetSpecularColor()[k] * intensity;
    }
    bool ok = AllFinite(l.Diffuse, 3) && AllFinite(l.Specular, 3);
    if (!light->LightTypeIsHeadlight())
    {
      double pos[4] = { 0.0, 0.0, 0.0, 1.0 };
      double fp[4] = { 0.0, 0.0, 0.0, 1.0 };
      if (light->LightTypeIsCameraLight())
      {
        vtkMatrix4x4* m = camera->GetCameraLightTransformMatrix();
        light->GetPosition(pos);
        light->GetFocalPoint(fp);
        m->MultiplyPoint(pos, pos);
        m->MultiplyPoint(fp, fp);
        for (int k = 0; k < 3; ++k)
        {
          pos[k] /= pos[3];
          fp[k] /= fp[3];
        }
      }
      else
      {
        light->GetTransformedPosition(pos);
        light->GetTransformedFocalPoint(fp);
      }
      double dir[3] = { fp[0] - pos[0], fp[1] - pos[1], fp[2] - pos[2] };
      const double norm = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      for (int k = 0; k < 3; ++k)
      {
        dir[k] = norm > 0.0 ? dir[k] / norm : 0.0;
      }
      ok = ok && AllFinite(pos, 3) && AllFinite(dir, 3);
      if (light->GetPositional())
      {
        l.Kind = 2;
        std::copy(pos, pos + 3, l.Position);
        std::copy(dir, dir + 3, l.Spot);
        light->GetAttenuationValues(l.Atten);
        l.Cone = light->GetConeAngle() <= 90.0; // VTK 9.1's ray caster: a spot light
        l.ConeCos = std::cos(vtkMath::RadiansFromDegrees(light->GetConeAngle()));
        l.Exponent = light->GetExponent();
        ok = ok && AllFinite(l.Atten, 3) && IsFinite(l.ConeCos) && IsFinite(l.Exponent);
      }
      else
      {
        l.Kind = 1;
        for (int k = 0; k < 3; ++k)
        {
          l.ToLight[k] = -dir[k];
        }
        ok = ok && norm > 0.0;
      }
    }
    if (ok)
    {
      out.push_back(l);
    }
  }
}

// sc.Sh for a property that shades (composite or iso): coefficients, lights, the gradient's
// stencil and its map to world space (sc.W2F and the field must be set). False, with the
// reason, on input that cannot be shaded.
bool SetUpShading(Scene& sc, vtkVolumeProperty* prop, vtkLightCollection* lights, vtkCamera* camera,
  bool twoSided, double gradientStep, int ncomp, vtkColorTransferFunction* color,
  vtkPiecewiseFunction* gray, std::string& error)
{
  if (sc.Implicit || ncomp > 1)
  {
    error = sc.Implicit ? "an ImplicitField" : "multi-component data";
    error = "shading (vtkVolumeProperty::ShadeOn) is not supported with " + error + ".";
    return false;
  }
  if (!(gradientStep >= 0.0) || !IsFinite(gradientStep))
  {
    error = "GradientStep " + std::to_string(gradientStep) + " must be >= 0 (0 = VTK's).";
    return false;
  }
  Shading& sh = sc.Sh;
  sh.On = true;
  sh.Ka = prop->GetAmbient(0);
  sh.Kd = prop->GetDiffuse(0);
  sh.Ks = prop->GetSpecular(0);
  sh.Power = prop->GetSpecularPower(0);
  sh.TwoSided = twoSided;
  for (int i = 0; i < 3; ++i)
  {
    // VTK 9.1: in_cellStep = 1 / (n - 1) texture units for n samples, i.e. n / (n - 1) samples.
    const int n = sc.CellData ? sc.Dims[i] - 1 : sc.Dims[i];
    sh.H[i] = gradientStep > 0.0 ? gradientStep : (n > 1 ? n / (n - 1.0) : 1.0);
    for (int j = 0; j < 3; ++j)
    {
      sh.G2W[3 * j + i] = sc.W2F[4 * i + j]; // the inverse transpose of index -> world
    }
  }
  GatherLights(lights, camera, sh.Lights);
  // Whether c' can exceed 1 (then ShadedSpan locates where it does).
  double cmax = 1.0;
  const int nodes = color ? color->GetSize() : gray->GetSize();
  for (int i = 0; i < nodes; ++i)
  {
    double v[6];
    if (color)
    {
      color->GetNodeValue(i, v);
      cmax = std::max({ cmax, v[1], v[2], v[3] });
    }
    else
    {
      gray->GetNodeValue(i, v);
      cmax = std::max(cmax, v[1]);
    }
  }
  double bound = std::fabs(sh.Ka) * cmax;
  for (const ShadeLight& l : sh.Lights)
  {
    sh.Positional = sh.Positional || l.Kind == 2;
    const double a = l.Kind == 2
      ? (l.Atten[0] >= 1.0 && l.Atten[1] >= 0.0 && l.Atten[2] >= 0.0 ? 1.0 / l.Atten[0] : 1e30)
      : 1.0;
    bound += a *
      (std::fabs(sh.Kd) * cmax * std::max({ l.Diffuse[0], l.Diffuse[1], l.Diffuse[2] }) +
        std::fabs(sh.Ks) * std::max({ l.Specular[0], l.Specular[1], l.Specular[2] }));
  }
  sh.MayClamp = !(bound <= 1.0);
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
  this->TwoSidedLighting = 1;
  this->GradientStep = 0.0;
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
void vtkVolumeReferenceIntegrator::SetLights(vtkLightCollection* lights)
{
  if (this->Lights != lights)
  {
    this->Lights = lights;
    this->Modified();
  }
}

vtkLightCollection* vtkVolumeReferenceIntegrator::GetLights()
{
  return this->Lights;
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
  if (prop->GetShade() &&
    (mode == vtkVolumeMapper::COMPOSITE_BLEND || mode == vtkVolumeMapper::ISOSURFACE_BLEND))
  {
    std::string error;
    if (!SetUpShading(sc, prop, this->Lights, this->Camera, this->TwoSidedLighting != 0,
          this->GradientStep, ncomp, color, gray, error))
    {
      vtkErrorMacro("Render: " << error);
      return 0;
    }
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
  int bad = -1;
  if (ncomp > 1 &&
    !SetUpMulti(sc, prop, ncomp, opacity, color, gray, multi, opacityM, colorM, grayM, bad))
  {
    vtkErrorMacro("Render: VolumeProperty has no scalar opacity or colour function for "
                  "component "
      << bad << ".");
    return 0;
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
  os << indent << "Lights: " << static_cast<void*>(this->Lights.GetPointer())
     << (this->Lights ? "" : " (none: a white headlight)") << "\n";
  os << indent << "TwoSidedLighting: " << this->TwoSidedLighting << "\n";
  os << indent << "GradientStep: " << this->GradientStep
     << (this->GradientStep == 0.0 ? " (VTK's: n / (n - 1) samples)" : "") << "\n";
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
