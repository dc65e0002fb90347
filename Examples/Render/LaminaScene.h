// lamina-render's scene: volume files through VTK's readers, the built-in default volume, and
// transfer functions from ParaView colour-map JSON.
#ifndef LaminaScene_h
#define LaminaScene_h

#include "vtkSmartPointer.h"

#include <string>

class vtkImageData;
class vtkVolumeProperty;

namespace lamina
{
/**
 * Reads .vti .mha .mhd .nii .nii.gz .nrrd .nhdr .vtk through VTK's readers. Returns nullptr with
 * a message naming the file and the problem (missing, unreadable, corrupt, no scalars, empty).
 */
vtkSmartPointer<vtkImageData> ReadVolume(const std::string& path, std::string& error);

/// The default scene's volume: VTK's wavelet (vtkRTAnalyticSource) on 64^3 points, spacing 1.
vtkSmartPointer<vtkImageData> MakeDefaultVolume();

/// Checks a volume is renderable (dimensions >= 1, scalars on every point or cell, finite
/// spacing > 0); the message names `what` and the problem.
bool ValidateVolume(vtkImageData* image, const std::string& what, std::string& error);

/// A cool-to-warm colour map and an opacity ramp over `range`: the default transfer function.
void SetDefaultTransferFunction(vtkVolumeProperty* property, const double range[2]);

/**
 * Reads a ParaView colour-map JSON file (an object, or a list whose first entry is one) with
 * "RGBPoints" [x, r, g, b, ...], optional "Points" [x, opacity, midpoint, sharpness, ...] and
 * optional "ColorSpace" (RGB, HSV, Lab, Diverging), values in data units, into the property's
 * colour and scalar-opacity functions. Without "Points" the opacity is the default ramp over
 * the RGBPoints range. Returns false with a message naming the file and the problem.
 */
bool ReadParaViewColorMap(
  const std::string& path, vtkVolumeProperty* property, std::string& error);
}

#endif
