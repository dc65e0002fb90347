/**
 * @class   vtkSliceCountEstimator
 * @brief   Chooses the slices per voxel a slicing render needs to meet a target error, from the
 *          data and the transfer function.
 *
 * vtkTextureSliceVolumeMapper::SetSlicesPerVoxel(0) asks for it. The estimate simulates the
 * mapper's own scheme on the CPU along parallel rays through the volume — with a view direction
 * (SetViewDirection; the mapper gives the camera's), 20 x 20 rays about the direction, the first
 * seen in its cell (a 5 x 5 grid on each of the six cube faces, 18 degrees wide each way, keeps
 * that choice; the rays run along the direction, so front to back as the camera sees the volume: a
 * direction and its opposite are two cells), their directions spread over a cell's width (Halton
 * points) as a perspective view's rays fan out, else 10 x 10 rays along each of four fixed
 * directions (near each index axis, and the diagonal). Where fewer than 256 of them see anything (a
 * small or sparse volume) the grid is made finer, to about 256 that do (at most 64 x 64 a
 * direction); rays through no block of an 8^3-cell occupancy grid with a visible value are not
 * integrated (they see nothing). The field is the volume's as its texture gives it (trilinear, or
 * nearest where the property asks for it), classified through the transfer-function table: each
 * ray's emission-absorption integral once finely (8 midpoint steps per voxel, at least twice a
 * candidate's rate) and then as the mapper composites it — slabs between slice planes 1/S of the
 * smallest voxel spacing apart (view-aligned: normal to the view direction; AxisAligned: normal to
 * the index axis nearest it; a ray crosses them 1/|cos| apart), each classified at its centre
 * sample (post-classified), or as two segments, front to centre sample and centre sample to back,
 * each looked up by its end scalars in the pre-integrated table the mapper builds for that spacing
 * and stretched to its length as the mapper does (pre-integrated) — for S in a ladder of 0.125,
 * 0.1875, 0.25, 0.375, 0.5, 0.75, 1, 1.5, 2, 3, 4, 6, 8, 12, 16 slices per voxel (1.33x or 1.5x
 * apart: an estimate just above the target costs at most 1.5x the slices), from the fewest up. The
 * choice is the smallest S whose RMSE (premultiplied RGBA) over the rays the fine integral sees
 * anything along — the pixels the volume covers — is at most the target. Its accuracy, measured in
 * TestPreIntegration (the wavelet, the MRI and Marschner-Lobb, parallel and perspective cameras,
 * both modes): the rendered error is 0.9-1.25x the estimate. The data's and the transfer function's
 * frequencies (a sharp opacity needs more slices than the data's Nyquist rate) enter through the
 * simulation itself. GetEstimatedError() is that RMSE. Accumulation is float (32-bit) at every
 * choice: the estimate does not model rounding, which stays below 1e-5.
 *
 * Update() recomputes only when the data, the property or a parameter changed, or the view
 * direction entered a cell not estimated since; the choices of the cells seen are kept.
 */
#ifndef vtkSliceCountEstimator_h
#define vtkSliceCountEstimator_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h" // for the inputs

#include <memory> // for the internals

class vtkDataArray;
class vtkImageData;
class vtkVolumeProperty;

class LAMINAVOLUMESLICING_EXPORT vtkSliceCountEstimator : public vtkObject
{
public:
  static vtkSliceCountEstimator* New();
  vtkTypeMacro(vtkSliceCountEstimator, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The volume (its geometry) and the scalars rendered (component 0; point or cell data).
  void SetInput(vtkImageData* image, vtkDataArray* scalars, bool cellData);
  /// The property whose component-0 functions and unit distance classify the samples.
  void SetVolumeProperty(vtkVolumeProperty* property);

  ///@{
  /// The RMSE the choice must meet (premultiplied RGBA in [0, 1]). Default 2e-3.
  vtkSetClampMacro(TargetError, double, 1e-6, 0.5);
  vtkGetMacro(TargetError, double);
  ///@}

  ///@{
  /// Simulate pre-integrated slabs instead of post-classified ones. Default off.
  vtkSetMacro(PreIntegration, bool);
  vtkGetMacro(PreIntegration, bool);

  ///@{
  /**
   * The direction the rays run, in the image's axes scaled by its spacing (index axes, lengths
   * in world units: the direction matrix and the prop's matrix removed); any length but zero.
   * Without one (ClearViewDirection, the default) four fixed directions are simulated.
   */
  void SetViewDirection(const double direction[3]);
  void ClearViewDirection();
  ///@}

  /// The cell of a direction (unit or not) and the unit direction at the cell's centre.
  static int GetViewCell(const double direction[3], double centre[3]);

  /// Simulate the axis-aligned mode's slabs (default off: the view-aligned mode's).
  vtkSetMacro(AxisAligned, bool);
  vtkGetMacro(AxisAligned, bool);

  /// Axis-aligned: the mapper's StackBlendBand (degrees; default 2), the mix of two stacks near a
  /// switch that the estimate simulates too.
  vtkSetClampMacro(StackBlendBand, double, 0.0, 45.0);
  vtkGetMacro(StackBlendBand, double);
  ///@}

  /// Recompute if an input or parameter changed; false (with an error) on bad input.
  bool Update();

  ///@{
  /// The choice and its estimated RMSE (the largest candidate's when none meets the target).
  double GetSlicesPerVoxel() const { return this->SlicesPerVoxel; }
  double GetEstimatedError() const { return this->EstimatedError; }
  int GetNumberOfRays() const { return this->NumberOfRays; }
  ///@}

  /// How many times Update() recomputed.
  vtkGetMacro(BuildCount, int);

protected:
  vtkSliceCountEstimator();
  ~vtkSliceCountEstimator() override;

  vtkSmartPointer<vtkImageData> Image;
  vtkSmartPointer<vtkDataArray> Scalars;
  vtkSmartPointer<vtkVolumeProperty> Property;
  bool CellData = false;
  double TargetError = 2e-3;
  bool PreIntegration = false;
  bool AxisAligned = false;
  double StackBlendBand = 2.0;
  double SlicesPerVoxel = 1.0;
  double EstimatedError = 0.0;
  int NumberOfRays = 0;
  int BuildCount = 0;
  vtkMTimeType BuildMTime = 0;
  bool UseViewDirection = false;
  double ViewDirection[3] = { 0.0, 0.0, 1.0 };

  struct Internals;
  std::unique_ptr<Internals> Internal;

private:
  vtkSliceCountEstimator(const vtkSliceCountEstimator&) = delete;
  void operator=(const vtkSliceCountEstimator&) = delete;
};

#endif
