// What every ray of vtkVolumeReferenceIntegrator reads (the Scene), the pieces a ray is cut into,
// and the interpolated field and its gradient at a point. Private to the module (not installed).
#ifndef vtkReferenceScenePrivate_h
#define vtkReferenceScenePrivate_h

#include "vtkImplicitFunction.h"           // For ImplicitSegment::Eval
#include "vtkReferenceQuadraturePrivate.h" // For CubicSegment
#include "vtkVolumeMapper.h"               // For the blend modes

#include <vector>

class vtkRegionOfInterestSurface;

#pragma GCC visibility push(hidden) // private to the library: none of it exported
namespace vtkReferenceIntegratorPrivate
{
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
  bool Phong = false; // the specular term: Phong's R.V, else Blinn-Phong's N.H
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
  bool Implicit = false;
  vtkImplicitFunction* Field = nullptr;
  double Box[6];  // field-space box: index space (image) or model space (implicit)
  double W2F[16]; // world -> field space
  const vtkRegionOfInterestSurface* Region = nullptr; // the region of interest, or none
  double W2M[16];                                     // world -> model (the region's space)
  bool Crop = false;    // cropping: the parts of a ray in kept regions only
  double CropPlanes[6]; // ... its planes in field (index) space, x0 x1 y0 y1 z0 z1
  int CropFlags = 0;    // ... VTK's region flags
  // A mask (one label per texel, x fastest, Dims or cell dims): binary, the parts of a ray where
  // it is not 0; a label map, the functions of each sample's label. MaskOffset: the planes where
  // the nearest mask sample changes are index + MaskOffset integer.
  const unsigned short* Mask = nullptr;
  bool LabelMap = false;
  int MaskDims[3] = { 0, 0, 0 };
  double MaskOffset = 0.5;
  // Label map: label l < LabelRows with functions of its own is classified by the thread's copy
  // LabelCopy[l] (an index into the copies after the five of SetUp::Functions; -1: label 0's).
  std::vector<int> LabelCopy;
  double LabelBlend = 1.0;             // MaskBlendFactor
  int MaskAt(const double p[3]) const; // the label of the texel nearest field-space point p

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

// The scalar along one piece of a ray of an implicit field.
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

// Value strides of the scene's field: points, or cells (dims - 1).
void ValueStrides(const Scene& sc, vtkIdType stride[3]);

// The interpolated field of one-component image data at field-space point q (point-index
// coordinates), clamped to the volume as a clamp-to-edge texture, with the ray walker's
// interpolation (trilinear between points or cell centres, or nearest). NaN where a sample it
// uses is not finite.
double FieldAt(const Scene& sc, const double q[3]);

// The world gradient at field-space point q by central differences of half-width H[i] along
// each index axis (VTK's ray caster's gradient); false where it is 0 or not finite.
bool WorldGradient(const Scene& sc, const double q[3], double g[3]);

// The world gradient along a shaded piece at u (q = its field-space point).
bool PieceGradient(const ShadedSegment& seg, const double q[3], double g[3]);

// The trilinear cell of a piece [t0, t1] of the field-space ray p0 + d t (tm its midpoint):
// per axis the two sample offsets (i0, i1: index times stride) and the weight of the second,
// fa + fd u for u in [0, 1].
void TrilinearCell(const Scene& sc, const vtkIdType stride[3], const double p0[3],
  const double d[3], double t0, double t1, double tm, vtkIdType i0[3], vtkIdType i1[3],
  double fa[3], double fd[3]);

// The trilinear interpolant of the corner values v along a piece, as a cubic in u: nested
// lerps as polynomials in u, x (linear), y (quadratic), z (cubic); the weight of the upper
// sample along axis k is fa[k] + fd[k] u.
void BuildCubic(const double fa[3], const double fd[3], const double v[8], CubicSegment& seg);
}
#pragma GCC visibility pop

#endif
