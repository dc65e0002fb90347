// lamina-render's scene: volume files through VTK's readers, the built-in default volume, and
// transfer functions from ParaView colour-map JSON.
#ifndef LaminaScene_h
#define LaminaScene_h

#include "LaminaVolumeChecks.h"
#include "vtkPiecewiseFunction.h" // for DefaultOpacity
#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkDataSet;
class vtkImageData;
class vtkVolumeProperty;

namespace lamina
{
/**
 * Reads .vti .mha .mhd .nii .nii.gz .nrrd .nhdr .vtk through VTK's readers. Returns nullptr with
 * a message naming the file and the problem (missing, unreadable, corrupt, no scalars, empty).
 * Before the reader allocates, what the header promises (sizes x components x type size) is
 * checked against the data the file holds and against VolumeByteLimit(); after it reads, every
 * array against its extent (LaminaVolumeChecks.h): a truncated file, or one promising more than
 * memory holds, is refused, naming the promise and what the file holds. `promised`, when given,
 * receives the header's promises (as far as they were read).
 */
vtkSmartPointer<vtkImageData> ReadVolume(
  const std::string& path, std::string& error, std::vector<DataPromise>* promised = nullptr);

/**
 * Reads a region of interest for vtkTextureSliceVolumeMapper::SetRegionOfInterest (and the
 * reference integrator): a .vtu of tetrahedra or a .vtp closed surface, in the volume's data
 * coordinates. Returns nullptr with a message naming the file (as `--region 'path'`) and the
 * problem: missing, another extension, unreadable, or a region vtkRegionOfInterestSurface
 * rejects (a cell that is not a tetrahedron, a surface that is not closed, no cells, ...).
 */
vtkSmartPointer<vtkDataSet> ReadRegion(const std::string& path, std::string& error);

/// The default scene's volume: VTK's wavelet (vtkRTAnalyticSource) on 64^3 points, spacing 1.
vtkSmartPointer<vtkImageData> MakeDefaultVolume();

/// Checks a volume is renderable (dimensions >= 1, scalars on every point or cell, finite
/// spacing > 0); the message names `what` and the problem.
bool ValidateVolume(vtkImageData* image, const std::string& what, std::string& error);

/// The default opacity ramp over `range` (0 up to 35% of it, then up to 0.25).
vtkSmartPointer<vtkPiecewiseFunction> DefaultOpacity(const double range[2]);

/// A cool-to-warm colour map and the default opacity ramp over `range`: the default transfer
/// function, of the property's component `component`.
void SetDefaultTransferFunction(
  vtkVolumeProperty* property, const double range[2], int component = 0);

/**
 * Reads a ParaView colour-map JSON file (an object, or a list of them: entry `component` when
 * the list has one, else its first) with "RGBPoints" [x, r, g, b, ...], optional "Points"
 * [x, opacity, midpoint, sharpness, ...] and optional "ColorSpace" (RGB, HSV, Lab, Diverging),
 * values in data units, into the colour and scalar-opacity functions of the property's component
 * `component`. Without "Points" the opacity is the default ramp over the RGBPoints range.
 * Returns false with a message naming the file and the problem.
 */
bool ReadParaViewColorMap(
  const std::string& path, vtkVolumeProperty* property, std::string& error, int component = 0);
}

#endif
