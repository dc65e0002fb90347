// A mask input as vtkGPUVolumeRayCastMapper takes one (SetMaskInput, a vtkImageData of one value
// per volume sample), read into one label per texel for vtkTextureSliceVolumeMapper and
// vtkVolumeReferenceIntegrator alike, so both check it by the same rules and see the same labels.
// Private to the module (not installed).
#ifndef vtkVolumeMaskPrivate_h
#define vtkVolumeMaskPrivate_h

#include "vtkType.h"

#include <string>
#include <vector>

class vtkImageData;

#pragma GCC visibility push(hidden) // private to the library: none of it exported
namespace lamina
{
/// The mask types, as vtkGPUVolumeRayCastMapper numbers them.
enum MaskTypes
{
  MASK_BINARY = 0,    ///< samples where the mask is 0 (or negative, or NaN) are not drawn
  MASK_LABEL_MAP = 1, ///< the mask's label selects the sample's transfer functions
};

/// One label per texel, x fastest: binary masks 1 where the value is > 0 and 0 elsewhere (NaN
/// too); label maps the value itself.
struct VolumeMaskLabels
{
  std::vector<unsigned short> Labels;
  int Dims[3] = { 0, 0, 0 }; // texels per axis (the volume's: points, or cells for cell data)
  int MaxLabel = 0;
};

/// Reads `mask` for a volume of `texDims` texels of point (or, `cellData`, cell) scalars: the
/// mask's own point (cell) scalars, one component, the same texel dimensions (the mask's origin
/// and spacing are not used: it is taken sample for sample, as VTK's ray caster takes it); a
/// label map's values must be integers from 0 to 65535. False, with a sentence saying what is
/// wrong in `error`, where the mask cannot be used.
bool ReadVolumeMask(vtkImageData* mask, const int texDims[3], bool cellData, int maskType,
  VolumeMaskLabels& out, std::string& error);
}
#pragma GCC visibility pop

#endif
