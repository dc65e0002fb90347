// vtkVolumeReferenceIntegrator's Blinn-Phong shading: the lights in world space, the shaded colour
// of a sample, where N.L and N.H change sign along a piece and how fast its lighting turns.
// Private to the module (not installed).
#ifndef vtkReferenceShadingPrivate_h
#define vtkReferenceShadingPrivate_h

#include "vtkReferenceScenePrivate.h" // For Scene, ShadedSegment

#include <string>
#include <vector>

class vtkCamera;
class vtkColorTransferFunction;
class vtkLightCollection;
class vtkPiecewiseFunction;
class vtkVolumeProperty;

#pragma GCC visibility push(hidden) // private to the library: none of it exported
namespace vtkReferenceIntegratorPrivate
{
// The lights that are on, in world space for `camera` (see SetLights): none given, the white
// headlight of intensity 1 a vtkRenderer creates.
void GatherLights(vtkLightCollection* lights, vtkCamera* camera, std::vector<ShadeLight>& out);

// sc.Sh for a property that shades (composite or iso): coefficients, lights, the gradient's
// stencil and its map to world space (sc.W2F and the field must be set). False, with the
// reason, on input that cannot be shaded.
bool SetUpShading(Scene& sc, vtkVolumeProperty* prop, vtkLightCollection* lights, vtkCamera* camera,
  bool twoSided, int specularModel, double gradientStep, int ncomp, vtkColorTransferFunction* color,
  vtkPiecewiseFunction* gray, std::string& error);

// The unit vector from world point x towards light l (v: towards the eye) and the light's
// attenuation there (distance and spot cone; 1 for headlights and directional lights).
void LightVector(const ShadeLight& l, const double x[3], const double v[3], double L[3], double& a);

// The shaded colour before the clamp, for colour c at world point x, world gradient g
// (hasG false: no normal, ambient only), view vector v.
void ShadeRaw(const Shading& sh, bool hasG, const double g[3], const double x[3], const double v[3],
  const double c[3], double out[3]);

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

// Appends to cuts the u in (0, 1) where N.L or N.H changes sign along the shaded piece for the
// lights whose L and H are constant along the ray (headlights, directional lights): the world
// gradient is a cubic vector on the piece (every central-difference point stays in one cell),
// found from four samples, so each of these is a cubic.
void AppendLightRoots(const ShadedSegment& seg, std::vector<double>& cuts);

// How far the shaded colour's directions turn over [ua, ub]: the largest change of the unit
// normal and of the unit vectors to positional lights between its ends and middle (a normal
// that is 0 is left out), times sqrt(specular power) (the highlight's angular scale).
double ShadingTurn(const ShadedSegment& seg, double ua, double ub);
}
#pragma GCC visibility pop

#endif
