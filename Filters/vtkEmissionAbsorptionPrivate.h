// The emission-absorption pieces vtkTransferFunctionAdaptor (pre-integration) and
// vtkSliceCountEstimator (its simulation of the mapper's slabs) composite: a sample's colour and
// extinction, a piece of constant optics, and front-to-back OVER of premultiplied RGBA. A private
// header of the module (not installed); everything is inline in its own namespace.
#ifndef vtkEmissionAbsorptionPrivate_h
#define vtkEmissionAbsorptionPrivate_h

#include <algorithm>
#include <cmath>

namespace vtkEmissionAbsorptionPrivate
{
/// A sample's colour (not premultiplied) and extinction per unit length.
struct Optics
{
  double Colour[3];
  double Tau;
};

/// -ln(1 - alpha): the optical depth of an opacity alpha < 1 over the unit distance it is given
/// for (the reference integrators multiply it by 1 / unitDistance).
inline double OpticalDepth(double alpha)
{
  return -std::log1p(-alpha);
}

/// The extinction of a transfer-function opacity given for `unitDistance` (VTK's
/// ScalarOpacityUnitDistance): 1 - exp(-tau * unitDistance) = alpha; opaque is 1e30.
inline double Extinction(double alpha, double unitDistance)
{
  return alpha >= 1.0 ? 1e30 : OpticalDepth(alpha) / unitDistance;
}

/// An opacity for one length stretched to `exponent` times it: 1 - (1 - alpha)^exponent, alpha
/// clamped to [0, 1] (VTK's opacity correction; the shader's correctOpacity()).
inline double CorrectOpacity(double alpha, double exponent)
{
  alpha = std::min(1.0, std::max(0.0, alpha));
  if (alpha >= 1.0)
  {
    return 1.0;
  }
  return 1.0 - std::pow(1.0 - alpha, exponent);
}

/// Premultiplied colour and opacity of a stretch of a ray.
struct Segment
{
  double C[3] = { 0.0, 0.0, 0.0 };
  double A = 0.0;
};

/// `front` OVER `back`, front to back.
inline Segment Over(const Segment& front, const Segment& back)
{
  Segment out;
  const double t = 1.0 - front.A;
  for (int c = 0; c < 3; ++c)
  {
    out.C[c] = front.C[c] + t * back.C[c];
  }
  out.A = front.A + t * back.A;
  return out;
}

/// A piece of constant optics of length `length`.
inline Segment Constant(const Optics& o, double length)
{
  Segment s;
  s.A = -std::expm1(-o.Tau * length);
  for (int c = 0; c < 3; ++c)
  {
    s.C[c] = o.Colour[c] * s.A;
  }
  return s;
}
}

#endif
