// vtkVolumeReferenceIntegrator's ray walker: one ray at a time with the accumulators of every blend
// mode; defined by tracer in vtkReferenceRayWalker.cxx (image data), ...Steps.cxx (quadrature),
// ...Shaded.cxx and ...Implicit.cxx. Private to the module (not installed).
#ifndef vtkReferenceRayWalkerPrivate_h
#define vtkReferenceRayWalkerPrivate_h

#include "vtkReferenceClassifierPrivate.h" // For Classifier, MultiClassifier
#include "vtkReferenceScenePrivate.h"      // For Scene and the segments

#include <utility>
#include <vector>

class vtkImageData;

#pragma GCC visibility push(hidden) // private to the library: none of it exported
namespace vtkReferenceIntegratorPrivate
{
// Transmittance below which a composite ray stops.
constexpr double TransmittanceCutoff = 1e-15;
// How far the shading may turn over one shaded sub-step (ShadingTurn) before it is halved.
constexpr double ShadingTurnLimit = 0.5;
// Points per shaded sub-step where the kinks that are not located exactly are looked for.
constexpr int KinkScan = 8;

//------------------------------------------------------------------------------
// Parts of a ray p0 + t d (pairs of ray parameters, front to back, in field space) cut to the
// cropping regions kept: VTK's region flags over the planes x0 x1 y0 y1 z0 z1 (field space),
// split exactly at the planes, touching pieces merged. `kept`: scratch.
void CropIntervals(const double planes[6], int flags, const double p0[3], const double d[3],
  std::vector<double>& parts, std::vector<double>& kept);

// VTK's cropping planes (physical coordinates, x0 x1 y0 y1 z0 z1) in `input`'s field space (its
// continuous index from the extent's first point; for a direction matrix that is not
// axis-aligned, the index box of the two corners).
void CroppingPlanesInField(vtkImageData* input, const double planes[6], double field[6]);

//------------------------------------------------------------------------------
// Integrates one ray; holds the per-ray accumulators of every blend mode.
class RayWalker
{
public:
  // labels: a label map's classifier of every label below scene.LabelCopy.size() (else null).
  RayWalker(const Scene& scene, const Classifier& cl, const MultiClassifier* mcl,
    const Classifier* labels = nullptr)
    : Sc(scene)
    , Base(&cl)
    , Cl(&cl)
    , MCl(mcl)
    , Labels(labels)
  {
  }

  vtkIdType Samples = 0;

  void Trace(const double origin[3], const double dir[3], double tmax, double rgba[4]);

private:
  const Scene& Sc;
  const Classifier* Base;     // the property's functions (label 0's)
  const Classifier* Cl;       // the functions of the piece being integrated
  const MultiClassifier* MCl; // multi-component data only
  const Classifier* Labels;   // label maps: each label's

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
  std::vector<double> Kept;  // scratch of CropParts
  // Parts (pairs of ray parameters, front to back) cut to the kept cropping regions.
  void CropParts(const double p0[3], const double d[3], std::vector<double>& parts);
  // Parts cut to where a binary mask is not 0.
  void MaskParts(const double p0[3], const double d[3], std::vector<double>& parts);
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
  void DepositOpaque(const double c[3]);
  void AbsorbConstant(const double c[3], double tau);

  // implicit field: the parts of TraceImplicit
  void ImplicitIsoStep(const ImplicitSegment& seg, double sa, double sb, double ta, double l);
  void ImplicitSmoothStep(const ImplicitSegment& seg, double sa, double sb, double l,
    bool bothFinite, std::vector<double>& sub);
  void ImplicitExtremum(const ImplicitSegment& whole, bool mip);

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
}
#pragma GCC visibility pop

#endif
