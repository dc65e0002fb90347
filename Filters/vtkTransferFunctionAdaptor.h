/**
 * @class   vtkTransferFunctionAdaptor
 * @brief   Turns VTK's colour/opacity transfer functions into the premultiplied float RGBA table
 *          the slicing shaders sample.
 *
 * The input is one of
 * - a vtkVolumeProperty (colour or gray function and scalar opacity of one component, and its
 *   ScalarOpacityUnitDistance as the unit distance),
 * - a vtkColorTransferFunction and a vtkPiecewiseFunction (either may be null: white / opaque),
 * - a vtkLookupTable, e.g. an HSVA table built from hue/saturation/value/alpha ranges.
 *
 * The output is a table of RGBA floats over a scalar range [r0, r1]: alpha corrected for the
 * sample distance Δs against the unit distance Δs₀, α′ = 1 − (1 − α)^(Δs/Δs₀), and colour
 * premultiplied by α′ (associated colour, as blending needs it). A scalar s is looked up at the
 * texture coordinate t = s·scale + shift (GetTextureCoordinateTransform()), which is right for
 * a 1D texture of GetTableSize() texels with clamp-to-edge wrapping:
 * - functions (CTF/PWF/property) are sampled at N nodes spanning [r0, r1] and meant for linear
 *   filtering; N is the smallest power of two from 256 to GetMaximumTableSize() for which linear
 *   interpolation of the table stays within GetTolerance() (default 1e-4) of the exact functions,
 *   checked at three points inside every table interval (GetMaximumError() tells what it got;
 *   functions with jumps cannot reach any tolerance and get the maximum size);
 * - a vtkLookupTable is copied entry for entry and meant for nearest filtering
 *   (GetInterpolate() is false), which is exactly how VTK maps through it.
 *
 * With functions as input a second table of the same nodes holds the colour unpremultiplied
 * and the optical depth over SampleDistance, tau = -ln(1 - alpha') (GetExtinctionTable(); 1e30
 * where opaque): an opacity for e times that distance is then 1 - exp(-tau * e) with no logarithm
 * per sample, and the colour is that opacity times the table's. Its interpolation is checked at
 * the same points as the table's (GetExtinctionError()): linear in tau is not linear in alpha, so
 * where the opacity runs steeply towards 1 it is the coarser of the two.
 *
 * Update() rebuilds only when an input or parameter changed since the last build (the model is
 * VTK's vtkOpenGLVolumeLookupTable: NeedsUpdate() before InternalUpdate()); GetBuildCount()
 * counts the rebuilds, so tests and the mapper can tell a table upload is due.
 *
 * Pre-integration (SetPreIntegration(), Engel, Kraus & Ertl 2001): a second, 2D table of the
 * premultiplied colour and opacity of a whole segment of length SampleDistance along which the
 * scalar runs linearly from s_front to s_back, GetPreIntegrationTableSize() nodes spanning the
 * same range on each axis (x the front scalar, y the back), meant for bilinear filtering. Each
 * entry is the emission-absorption integral over the segment with the attenuation inside it
 * (not Engel's approximation that drops it): the extinction is tau = -ln(1 - alpha_TF) / unit
 * distance, the integral is composited from node-interval steps (8 midpoint pieces each) and
 * every entry of one |back - front| is a window of equal steps, so the table costs O(N^2)
 * composites (see BuildPreIntegratedTable in the source). It is rebuilt with the 1D table, i.e.
 * only when a function or the sample distance changes.
 *
 * Supports: the three inputs above, 1-component gray or RGB colour, clamping outside the range,
 * any sample distance > 0 (also below and above the unit distance), pre-integrated tables.
 * Does not support yet: gradient-opacity tables, log-scale lookup
 * tables, below/above-range colours of a vtkLookupTable, independent components (one adaptor
 * per component).
 */
#ifndef vtkTransferFunctionAdaptor_h
#define vtkTransferFunctionAdaptor_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h"  // for the inputs
#include "vtkWrappingHints.h" // for VTK_SIZEHINT

#include <cmath>  // for the table size
#include <vector> // for the table

class vtkColorTransferFunction;
class vtkLookupTable;
class vtkPiecewiseFunction;
class vtkVolumeProperty;

class LAMINAVOLUMESLICING_EXPORT vtkTransferFunctionAdaptor : public vtkObject
{
public:
  static vtkTransferFunctionAdaptor* New();
  vtkTypeMacro(vtkTransferFunctionAdaptor, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The inputs; setting one clears the others. A volume property is read for component
   * `component` (default 0); its ScalarOpacityUnitDistance replaces UnitDistance.
   */
  void SetVolumeProperty(vtkVolumeProperty* property, int component = 0);
  void SetFunctions(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity);
  void SetLookupTable(vtkLookupTable* table);
  vtkVolumeProperty* GetVolumeProperty() const;
  vtkLookupTable* GetLookupTable() const;
  ///@}

  ///@{
  /**
   * The distance between samples along a ray, in world units, that opacity is corrected for.
   * Must be > 0. Default is 1.
   */
  vtkSetMacro(SampleDistance, double);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /**
   * The distance over which a table opacity applies unchanged (VTK's
   * ScalarOpacityUnitDistance). Must be > 0. Default is 1; a volume property input overrides it.
   */
  vtkSetMacro(UnitDistance, double);
  vtkGetMacro(UnitDistance, double);
  ///@}

  ///@{
  /**
   * The scalar range the table spans. When r0 >= r1 (the default: 0, 0) the range of the input
   * functions (union of colour and opacity ranges) or of the lookup table is used.
   */
  vtkSetVector2Macro(ScalarRange, double);
  vtkGetVector2Macro(ScalarRange, double);
  ///@}

  ///@{
  /// Largest allowed deviation of the interpolated table from the functions. Default is 1e-4.
  vtkSetMacro(Tolerance, double);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /**
   * Largest table the adaptor builds (a power of two; 16384 is llvmpipe's 1D texture limit).
   * Default is 16384.
   */
  vtkSetClampMacro(MaximumTableSize, int, 2, 1 << 20);
  vtkGetMacro(MaximumTableSize, int);
  ///@}

  /**
   * Rebuild the table if an input or parameter changed since the last build. Returns false (with
   * an error naming the problem) on bad input — no input, a distance <= 0, an empty range — and
   * then keeps the previous table.
   */
  bool Update();

  ///@{
  /// The table of the last successful Update(): GetTableSize() RGBA float quadruples.
  const float* GetTable() const VTK_SIZEHINT(4 * GetTableSize()) { return this->Values.data(); }
  int GetTableSize() const { return static_cast<int>(this->Values.size() / 4); }
  vtkGetVector2Macro(TableRange, double);
  ///@}

  ///@{
  /**
   * The extinction table of the last successful Update() (see the class comment): GetTableSize()
   * quadruples (r, g, b, tau) at the same nodes and coordinates as GetTable(), for linear
   * filtering; empty for a lookup table. GetExtinctionError() is the largest deviation of its
   * interpolation, turned into premultiplied colour and opacity, from the exact functions (the
   * measure of GetMaximumError()).
   */
  const float* GetExtinctionTable() const VTK_SIZEHINT(4 * GetTableSize())
  {
    return this->ExtinctionValues.data();
  }
  bool HasExtinctionTable() const { return !this->ExtinctionValues.empty(); }
  vtkGetMacro(ExtinctionError, double);
  ///@}

  /// True when the table is meant for linear filtering (functions), false for nearest (LUTs).
  bool GetInterpolate() const { return this->Interpolate; }

  /// t = s * scale + shift maps a scalar to the 1D texture coordinate of the table.
  void GetTextureCoordinateTransform(double& scale, double& shift) const;

  /// Look a scalar up as the GPU would: through the table, interpolated or nearest.
  void MapScalar(double s, double rgba[4]) const;

  /// The exact premultiplied, opacity-corrected RGBA of scalar s from the inputs (no table).
  void EvaluateExact(double s, double rgba[4]) const;

  ///@{
  /**
   * Also build the pre-integrated table (see the class comment) for segments of length
   * SampleDistance, of PreIntegrationTableSize^2 entries (default 256). Default off.
   */
  vtkSetMacro(PreIntegration, bool);
  vtkGetMacro(PreIntegration, bool);
  vtkBooleanMacro(PreIntegration, bool);
  vtkSetClampMacro(PreIntegrationTableSize, int, 2, 4096);
  vtkGetMacro(PreIntegrationTableSize, int);
  ///@}

  ///@{
  /**
   * The pre-integrated table of the last successful Update() with PreIntegration on: size^2 RGBA
   * float quadruples, entry (front i, back j) at 4 * (j * size + i), node i at scalar
   * r0 + (r1 - r0) * i / (size - 1). Empty when PreIntegration is off.
   */
  const float* GetPreIntegratedTable() const
    VTK_SIZEHINT(4 * GetPreIntegratedTableSize() * GetPreIntegratedTableSize())
  {
    return this->PreIntegrated.data();
  }
  int GetPreIntegratedTableSize() const
  {
    return static_cast<int>(std::lround(std::sqrt(this->PreIntegrated.size() / 4.0)));
  }
  ///@}

  /// t = s * scale + shift maps a scalar to the pre-integrated table's coordinate (either axis).
  void GetPreIntegratedCoordinateTransform(double& scale, double& shift) const;

  /// Look a segment up as the GPU would: the pre-integrated table, bilinearly interpolated.
  void MapSegment(double front, double back, double rgba[4]) const;

  /**
   * The segment's integral from the functions themselves (no table): `steps` midpoint pieces,
   * front to back, of length `length` / `steps` each. The reference the table is checked against.
   */
  void EvaluateSegmentExact(
    double front, double back, double length, int steps, double rgba[4]) const;

  /// The largest deviation found when checking the last build against the exact functions.
  vtkGetMacro(MaximumError, double);

  /// How many times Update() rebuilt the table.
  vtkGetMacro(BuildCount, int);

protected:
  vtkTransferFunctionAdaptor();
  ~vtkTransferFunctionAdaptor() override;

  bool NeedsUpdate();
  bool InternalUpdate();
  vtkMTimeType GetInputsMTime();
  void ClearInputs();
  bool ResolveRange(double range[2]) const;
  // The table at `size` nodes, and the extinction table beside it (when non-null).
  void SampleTable(int size, std::vector<float>& values, std::vector<float>* extinction) const;
  // The largest deviation of the interpolated table (an extinction table when `extinction`)
  // from the exact premultiplied functions.
  double MeasureError(const std::vector<float>& values, bool extinction = false) const;
  void EvaluateFunctions(double s, double rgb[3], double& alpha, double& unit) const;
  // The colour and the extinction per world unit of scalar s (pre-integration's integrand).
  void EvaluateOptics(double s, double colour[3], double& tau) const;
  void BuildPreIntegratedTable(int size, std::vector<float>& table) const;

  vtkSmartPointer<vtkVolumeProperty> Property;
  int Component = 0;
  vtkSmartPointer<vtkColorTransferFunction> Color;
  vtkSmartPointer<vtkPiecewiseFunction> Opacity;
  vtkSmartPointer<vtkLookupTable> Table;

  double SampleDistance = 1.0;
  double UnitDistance = 1.0;
  double ScalarRange[2] = { 0.0, 0.0 };
  double Tolerance = 1e-4;
  int MaximumTableSize = 16384;
  bool PreIntegration = false;
  int PreIntegrationTableSize = 256;

  std::vector<float> Values;
  std::vector<float> PreIntegrated;
  std::vector<float> ExtinctionValues;
  double TableRange[2] = { 0.0, 1.0 };
  bool Interpolate = true;
  double MaximumError = 0.0;
  double ExtinctionError = 0.0;
  int BuildCount = 0;
  vtkMTimeType BuildMTime = 0; // the inputs' MTime the table was built from

private:
  vtkTransferFunctionAdaptor(const vtkTransferFunctionAdaptor&) = delete;
  void operator=(const vtkTransferFunctionAdaptor&) = delete;
};

#endif
