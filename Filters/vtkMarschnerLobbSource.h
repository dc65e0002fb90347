/**
 * @class   vtkMarschnerLobbSource
 * @brief   The Marschner–Lobb test signal sampled on a regular grid over [-1, 1]^3.
 *
 * rho(x, y, z) = [(1 - sin(pi z / 2)) + alpha (1 + cos(2 pi f_M cos(pi r / 2)))] / (2 (1 + alpha)),
 * r = sqrt(x^2 + y^2) (Marschner and Lobb, "An Evaluation of Reconstruction Filters for Volume
 * Rendering", Visualization 1994), the standard test of volume reconstruction: values in [0, 1],
 * with ripples of frequency f_M close to the Nyquist limit of the usual 41^3 sampling. The
 * output is vtkImageData of float point scalars "rho", Dimensions^3 points on [-1, 1]^3 (spacing
 * 2 / (Dimensions - 1), origin -1). Evaluate() gives the analytic value anywhere, for tests that
 * measure against the continuous signal.
 *
 * Defaults: Dimensions 41, Frequency (f_M) 6, Alpha 0.25 (ACCURACY.md's). Dimensions below 2, a
 * non-finite frequency or alpha are reported with vtkErrorMacro and produce no output.
 */
#ifndef vtkMarschnerLobbSource_h
#define vtkMarschnerLobbSource_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkImageAlgorithm.h"

class LAMINAVOLUMESLICING_EXPORT vtkMarschnerLobbSource : public vtkImageAlgorithm
{
public:
  static vtkMarschnerLobbSource* New();
  vtkTypeMacro(vtkMarschnerLobbSource, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Points per axis (>= 2). Default 41.
  vtkSetMacro(Dimensions, int);
  vtkGetMacro(Dimensions, int);
  ///@}

  ///@{
  /// The ripple frequency f_M and the ripple amplitude alpha. Default 6 and 0.25.
  vtkSetMacro(Frequency, double);
  vtkGetMacro(Frequency, double);
  vtkSetMacro(Alpha, double);
  vtkGetMacro(Alpha, double);
  ///@}

  /// The analytic signal at (x, y, z).
  static double Evaluate(double x, double y, double z, double frequency = 6.0, double alpha = 0.25);

protected:
  vtkMarschnerLobbSource();
  ~vtkMarschnerLobbSource() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  void ExecuteDataWithInformation(vtkDataObject* output, vtkInformation* outInfo) override;

  int Dimensions = 41;
  double Frequency = 6.0;
  double Alpha = 0.25;

private:
  vtkMarschnerLobbSource(const vtkMarschnerLobbSource&) = delete;
  void operator=(const vtkMarschnerLobbSource&) = delete;
};

#endif
