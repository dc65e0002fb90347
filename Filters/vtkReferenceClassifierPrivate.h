// The reference integrators' classification: one component's opacity and colour (also used by
// vtkMultiVolumeReferenceIntegrator), each thread's copies of the functions, multi-component
// samples and the functions' break values. Private to the module (not installed).
#ifndef vtkReferenceClassifierPrivate_h
#define vtkReferenceClassifierPrivate_h

#include "vtkColorTransferFunction.h" // For Classifier::Rgb
#include "vtkPiecewiseFunction.h"     // For Classifier::Alpha
#include "vtkSMPThreadLocalObject.h"  // For ClassifierCopy

#include <limits>
#include <vector>

#pragma GCC visibility push(hidden) // private to the library: none of it exported
namespace vtkReferenceIntegratorPrivate
{
// Largest opacity below 1 (used where an opaque node must not stop the ray).
constexpr double AlmostOne = 1.0 - std::numeric_limits<double>::epsilon() / 2.0;

//------------------------------------------------------------------------------
// Transfer-function evaluation on one thread's copies of the functions.
struct Classifier
{
  vtkPiecewiseFunction* Opacity = nullptr;
  vtkColorTransferFunction* Color = nullptr; // 3 colour channels
  vtkPiecewiseFunction* Gray = nullptr;      // 1 colour channel
  // A label-map label's functions mixed with the property's (Base) by the mask blend factor,
  // as VTK's ray caster mixes them: opacity (1 - f) a0 + f a, colour (1 - f) c0 + f c with c0
  // black where a0 is 0 (vtkLabelMapTransferTable). No Base: these functions alone.
  const Classifier* Base = nullptr;
  double Factor = 1.0;

  double Alpha(double s) const
  {
    const double a = this->OwnAlpha(s);
    return this->Base ? (1.0 - this->Factor) * this->Base->OwnAlpha(s) + this->Factor * a : a;
  }

  void Rgb(double s, double c[3]) const
  {
    this->OwnRgb(s, c);
    if (this->Base)
    {
      double c0[3];
      this->Base->OwnRgb(s, c0);
      const double k0 = this->Base->OwnAlpha(s) > 0.0 ? 1.0 - this->Factor : 0.0;
      for (int k = 0; k < 3; ++k)
      {
        c[k] = k0 * c0[k] + this->Factor * c[k];
      }
    }
  }

  double OwnAlpha(double s) const
  {
    const double a = this->Opacity->GetValue(s);
    return a > 0.0 ? (a < 1.0 ? a : 1.0) : 0.0; // NaN -> 0
  }

  void OwnRgb(double s, double c[3]) const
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

// One component's transfer functions (the sources, any of them null) and each thread's deep
// copies of those that are set: Initialize() on a thread makes its copies, Local() then gives its
// classifier (null where the source is).
class ClassifierCopy
{
public:
  vtkPiecewiseFunction* Opacity = nullptr;
  vtkColorTransferFunction* Color = nullptr;
  vtkPiecewiseFunction* Gray = nullptr;

  void Initialize();
  Classifier Local();

private:
  vtkSMPThreadLocalObject<vtkPiecewiseFunction> LocalOpacity;
  vtkSMPThreadLocalObject<vtkColorTransferFunction> LocalColor;
  vtkSMPThreadLocalObject<vtkPiecewiseFunction> LocalGray;
};

//------------------------------------------------------------------------------
// Classification of multi-component samples (COMPOSITE_BLEND only), as VTK 9.1's GPU ray
// caster in the limit of a vanishing step. Classify() returns 0 (transparent), 1 (extinction
// mu > 0 and colour c, the emission being c*mu) or 2 (opaque, only when allowOpaque).
enum MultiKind
{
  MultiIndependent = 0,
  MultiDependent2 = 1, // colour function 0 at s0, opacity function 0 at s1
  MultiDependent4 = 2  // colour (s0, s1, s2)/255, opacity function 0 at r0 + (r1 - r0) s3/255
};

struct MultiClassifier
{
  int Kind = MultiIndependent;
  int N = 1;
  Classifier Comp[4];
  double Weight[4] = { 1.0, 1.0, 1.0, 1.0 };
  double InvUnit[4] = { 1.0, 1.0, 1.0, 1.0 };
  // Dependent RGBA: the opacity function's argument AlphaShift + AlphaScale * s3. VTK 9.1's GPU
  // ray caster reads s3/255 (the texture's normalized value, not rescaled for dependent RGBA) in
  // an opacity table spanning s3's finite range [r0, r1]: shift r0, scale (r1 - r0)/255.
  double AlphaShift = 0.0, AlphaScale = 1.0;
  double OpacityArgument(double s) const
  {
    return this->Kind == MultiDependent4 ? this->AlphaShift + this->AlphaScale * s : s;
  }

  int Classify(const double* s, bool allowOpaque, double& mu, double c[3]) const;

  // Whether the sample makes the ray opaque (alpha reaches 1 where it counts).
  bool Opaque(const double* s) const;

  // The colour deposited where the ray becomes opaque: the limit of E/mu_eff as the opaque
  // components' extinctions go to infinity (c of the opacity channel for dependent data).
  void OpaqueColor(const double* s, double c[3]) const;

  // Dependent colour.
  void Rgb(const double* s, double c[3]) const;
};

// Adds the x positions of a function's nodes (and of non-default midpoints) to breaks.
void AddOpacityBreaks(vtkPiecewiseFunction* f, std::vector<double>& breaks);

// The same for a colour function.
void AddColorBreaks(vtkColorTransferFunction* f, std::vector<double>& breaks);

// Finite, sorted, unique.
void FinishBreaks(std::vector<double>& breaks);
}
#pragma GCC visibility pop

#endif
