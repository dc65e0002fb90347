/**
 * @class   vtkLaminaImageCompare
 * @brief   Error metrics between two images: max abs error, RMSE and PSNR, optionally masked.
 *
 * Every image test in Lamina measures a rendering against a reference with this class. Both
 * images must have the same dimensions and number of components; values are compared on a
 * [0, 1] scale (unsigned char images are divided by 255, float and double images are taken as
 * they are). A mask (an image of the same dimensions whose first component is nonzero where
 * pixels count) restricts the comparison; a component range restricts it to some channels
 * (e.g. alpha only). PSNR is 10·log10(1 / MSE), infinite for identical images.
 *
 * Supports: 1-4 components of any numeric type, masks, channel ranges, the location of the
 * largest difference. Does not support: perceptual metrics, images of different sizes
 * (reported as an error).
 */
#ifndef vtkLaminaImageCompare_h
#define vtkLaminaImageCompare_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"

class vtkImageData;

class LAMINAVOLUMESLICING_EXPORT vtkLaminaImageCompare : public vtkObject
{
public:
  static vtkLaminaImageCompare* New();
  vtkTypeMacro(vtkLaminaImageCompare, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Compare `test` against `reference` over the pixels where `mask` (may be nullptr) is nonzero
   * and the components [firstComponent, lastComponent] (-1 = the last one). Returns false, with
   * an error, if the images cannot be compared (missing, different shapes, empty mask).
   */
  bool Compare(vtkImageData* test, vtkImageData* reference, vtkImageData* mask = nullptr,
    int firstComponent = 0, int lastComponent = -1);

  ///@{
  /// Results of the last Compare(). All 0 before the first.
  vtkGetMacro(MaxAbsError, double);
  vtkGetMacro(RMSE, double);
  vtkGetMacro(PSNR, double);
  vtkGetMacro(NumberOfValues, vtkIdType);
  vtkGetVector3Macro(MaxErrorLocation, int); ///< x, y, component of the largest difference
  ///@}

protected:
  vtkLaminaImageCompare() = default;
  ~vtkLaminaImageCompare() override = default;

  double MaxAbsError = 0.0;
  double RMSE = 0.0;
  double PSNR = 0.0;
  vtkIdType NumberOfValues = 0;
  int MaxErrorLocation[3] = { 0, 0, 0 };

private:
  vtkLaminaImageCompare(const vtkLaminaImageCompare&) = delete;
  void operator=(const vtkLaminaImageCompare&) = delete;
};

#endif
