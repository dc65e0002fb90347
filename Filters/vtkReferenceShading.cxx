#include "vtkReferenceShadingPrivate.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>

namespace vtkReferenceIntegratorPrivate
{
//------------------------------------------------------------------------------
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

//------------------------------------------------------------------------------
bool SetUpShading(Scene& sc, vtkVolumeProperty* prop, vtkLightCollection* lights, vtkCamera* camera,
  bool twoSided, int specularModel, double gradientStep, int ncomp, vtkColorTransferFunction* color,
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
  sh.Phong = specularModel == 1;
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

//------------------------------------------------------------------------------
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

//------------------------------------------------------------------------------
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
    double nl = n[0] * L[0] + n[1] * L[1] + n[2] * L[2];
    // Phong's R.V, R = 2 (N.L) N - L: the same for N and -N, so taken before two-sided
    // lighting flips N.L.
    const double rv = sh.Phong ? 2.0 * nl * (n[0] * v[0] + n[1] * v[1] + n[2] * v[2]) -
        (L[0] * v[0] + L[1] * v[1] + L[2] * v[2])
                               : 0.0;
    if (sh.TwoSided)
    {
      nl = std::fabs(nl);
    }
    double fs = 0.0;
    if (sh.Phong)
    {
      fs = nl > 0.0 && rv > 0.0 ? a * std::pow(rv, sh.Power) : 0.0;
    }
    else
    {
      double h[3] = { L[0] + v[0], L[1] + v[1], L[2] + v[2] };
      const double hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      double nh = hl > 0.0 ? (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / hl : 0.0;
      nh = sh.TwoSided ? std::fabs(nh) : nh;
      fs = nh > 0.0 ? a * std::pow(nh, sh.Power) : 0.0;
    }
    const double fd = nl > 0.0 ? a * nl : 0.0;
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

//------------------------------------------------------------------------------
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
      if (l.Kind == 0 || seg.Sc->Sh.Phong)
      {
        break; // H = L; Phong's R.V is quadratic in N (KinkValues samples it)
      }
    }
  }
}

//------------------------------------------------------------------------------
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
}
