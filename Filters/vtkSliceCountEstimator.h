/**
 * @class   vtkSliceCountEstimator
 * @brief   Chooses the slices per voxel a slicing render needs to meet a target error, from the
 *          data and the transfer function.
 *
 * vtkTextureSliceVolumeMapper::SetSlicesPerVoxel(0) asks for it. The estimate simulates the
 * mapper's own scheme on the CPU along a fixed set of rays through the volume (10 x 10 parallel
 * rays along each of four directions: near each index axis and the diagonal), with the volume's
 * trilinear field and the transfer-function table: each ray's emission-absorption integral once
 * finely (16 steps per voxel) and then as the mapper composites it — slabs of 1/S voxel, each
 * classified at its centre sample (post-classified) or integrated along the linear run between
 * its two ends (pre-integrated) — for S in a ladder of 0.25, 0.5, 1, 1.5, 2, 3, 4, 6, 8, 12, 16
 * slices per voxel (neighbours at most 1.5x apart). The choice is the smallest S whose RMSE over
 * the rays that meet the volume (premultiplied RGBA) is at most the target; the data's and the
 * transfer function's frequencies (a sharp opacity needs more slices than the data's Nyquist
 * rate) enter through the simulation itself. GetEstimatedError() is that RMSE. Accumulation is
 * float (32-bit) at every choice: the estimate does not model rounding, which stays below 1e-5.
 *
 * Update() recomputes only when the data, the property or a parameter changed.
 */
#ifndef vtkSliceCountEstimator_h
#define vtkSliceCountEstimator_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h" // for the inputs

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
  double SlicesPerVoxel = 1.0;
  double EstimatedError = 0.0;
  int NumberOfRays = 0;
  int BuildCount = 0;
  vtkMTimeType BuildMTime = 0;

private:
  vtkSliceCountEstimator(const vtkSliceCountEstimator&) = delete;
  void operator=(const vtkSliceCountEstimator&) = delete;
};

#endif
