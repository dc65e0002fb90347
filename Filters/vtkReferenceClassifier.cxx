#include "vtkReferenceClassifierPrivate.h"

#include "vtkEmissionAbsorptionPrivate.h"  // For OpticalDepth
#include "vtkReferenceQuadraturePrivate.h" // For IsFinite

#include <algorithm>

namespace vtkReferenceIntegratorPrivate
{
using vtkEmissionAbsorptionPrivate::OpticalDepth;

//------------------------------------------------------------------------------
void ClassifierCopy::Initialize()
{
  if (this->Opacity)
  {
    this->LocalOpacity.Local()->DeepCopy(this->Opacity);
  }
  if (this->Color)
  {
    this->LocalColor.Local()->DeepCopy(this->Color);
  }
  if (this->Gray)
  {
    this->LocalGray.Local()->DeepCopy(this->Gray);
  }
}

Classifier ClassifierCopy::Local()
{
  Classifier cl;
  cl.Opacity = this->Opacity ? this->LocalOpacity.Local() : nullptr;
  cl.Color = this->Color ? this->LocalColor.Local() : nullptr;
  cl.Gray = this->Gray ? this->LocalGray.Local() : nullptr;
  return cl;
}

//------------------------------------------------------------------------------
int MultiClassifier::Classify(const double* s, bool allowOpaque, double& mu, double c[3]) const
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
  double a = this->Comp[0].Alpha(this->OpacityArgument(s[ia]));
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

//------------------------------------------------------------------------------
bool MultiClassifier::Opaque(const double* s) const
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
  return this->Comp[0].Alpha(this->OpacityArgument(s[ia])) >= 1.0;
}

//------------------------------------------------------------------------------
void MultiClassifier::OpaqueColor(const double* s, double c[3]) const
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

//------------------------------------------------------------------------------
void MultiClassifier::Rgb(const double* s, double c[3]) const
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

//------------------------------------------------------------------------------
namespace
{
// AddOpacityBreaks and AddColorBreaks: a node of F is N values, x first, then the midpoint and
// the sharpness of the segment to the next node.
template <int N, class F>
void AddBreaks(F* f, std::vector<double>& breaks)
{
  if (!f)
  {
    return;
  }
  const int n = f->GetSize();
  double prev[N] = {};
  prev[N - 2] = 0.5;
  for (int i = 0; i < n; ++i)
  {
    double val[N];
    f->GetNodeValue(i, val);
    breaks.push_back(val[0]);
    if (i > 0 && (prev[N - 2] != 0.5 || prev[N - 1] != 0.0))
    {
      breaks.push_back(prev[0] + prev[N - 2] * (val[0] - prev[0]));
    }
    std::copy(val, val + N, prev);
  }
}
}

void AddOpacityBreaks(vtkPiecewiseFunction* f, std::vector<double>& breaks)
{
  AddBreaks<4>(f, breaks);
}

void AddColorBreaks(vtkColorTransferFunction* f, std::vector<double>& breaks)
{
  AddBreaks<6>(f, breaks);
}

//------------------------------------------------------------------------------
void FinishBreaks(std::vector<double>& breaks)
{
  breaks.erase(std::remove_if(breaks.begin(), breaks.end(), [](double v) { return !IsFinite(v); }),
    breaks.end());
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
}
}
