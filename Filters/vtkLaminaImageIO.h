/**
 * @class   vtkLaminaImageIO
 * @brief   Reads and writes rendered images with OpenImageIO: PNG (8-bit), EXR and TIFF (float).
 *
 * Images are 2D vtkImageData (extent W x H x 1) with 1 to 4 components, row 0 at the bottom as
 * in VTK. Files are written upright (row 0 at the top), so a file viewer shows what the camera
 * saw. Unsigned char data is written as is; float and double data are written as 32-bit float to
 * EXR/TIFF, and to PNG clamped to [0, 1] and rounded to 8 bits. Four-component images are taken
 * as premultiplied RGBA: EXR/TIFF keep all four channels (premultiplied, as EXR defines alpha);
 * PNG gets the RGB channels alone, which is the image over black (PNG's alpha would be read as
 * straight alpha). Reading returns float data scaled
 * to [0, 1] for 8/16-bit files and as stored for float files, flipped back to VTK's row order.
 *
 * The format follows the file name's extension: `.png`, `.exr`, `.tif`/`.tiff`; any other
 * extension OpenImageIO knows is accepted too. Errors (unknown extension, unwritable path,
 * missing or corrupt file, wrong image shape) are reported with vtkErrorMacro and by
 * GetLastErrorMessage(); nothing is written half.
 *
 * Supports: 1-4 components, unsigned char / float / double pixels, round trips within the
 * format's precision. Does not support: 3D images, multi-part or deep EXR files.
 */
#ifndef vtkLaminaImageIO_h
#define vtkLaminaImageIO_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h"  // for the return value
#include "vtkWrappingHints.h" // for VTK_WRAPEXCLUDE

#include <string> // for the error message

class vtkImageData;

class LAMINAVOLUMESLICING_EXPORT vtkLaminaImageIO : public vtkObject
{
public:
  static vtkLaminaImageIO* New();
  vtkTypeMacro(vtkLaminaImageIO, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Write a W x H x 1 image to `path`. Returns true on success; on failure the file is not
   * left behind and the reason is in GetLastErrorMessage().
   */
  bool WriteImage(vtkImageData* image, const char* path);

  /**
   * Read an image file into a new float vtkImageData (row 0 at the bottom), or nullptr on
   * failure with the reason in GetLastErrorMessage().
   */
  VTK_WRAPEXCLUDE vtkSmartPointer<vtkImageData> ReadImage(const char* path);

  /**
   * ReadImage() into the caller's `image` (what Python calls: VTK's wrappers cannot return a
   * vtkSmartPointer). Returns false, with `image` untouched, on failure.
   */
  bool ReadImageInto(const char* path, vtkImageData* image);

  /// The reason the last call failed; empty after a success.
  const char* GetLastErrorMessage() const { return this->LastErrorMessage.c_str(); }

protected:
  vtkLaminaImageIO() = default;
  ~vtkLaminaImageIO() override = default;

  void Fail(const std::string& message);

  std::string LastErrorMessage;

private:
  vtkLaminaImageIO(const vtkLaminaImageIO&) = delete;
  void operator=(const vtkLaminaImageIO&) = delete;
};

#endif
