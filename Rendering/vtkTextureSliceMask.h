// Private to Lamina (not installed, not wrapped).
// A mask input on the GPU (vtkGPUVolumeRayCastMapper's SetMaskInput): one label per volume
// sample in a 3D texture of its own (unsigned normalized, 8 or 16 bits; not bricked: the whole
// volume's, in every mode), and for a label map the label table (vtkLabelMapTransferTable, a 2D
// float texture, one row per label). Each is uploaded only when what it holds changed; the
// slice shader's mask variant (vtkTextureSliceMask.glsl) reads them.
#ifndef vtkTextureSliceMask_h
#define vtkTextureSliceMask_h

#include "vtkLabelMapTransferTable.h"
#include "vtkNew.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceHelperErrors.h" // for MapperPart
#include "vtkType.h"

#include <vector>

class vtkImageData;
class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkTextureSliceRenderStatistics;
class vtkVolumeProperty;
class vtkWindow;

namespace lamina
{
struct FramePlan;
struct SliceFrame;

class MaskTextures : public MapperPart
{
public:
  MaskTextures(vtkObject* owner, HelperErrors& errors);

  /// The plan's mask read and uploaded where it, its scalars or the volume's layout changed;
  /// for a label map the table of `property`'s labels over `range` (the data values the 1D
  /// tables span) mixed by `blendFactor`. False, with an error naming what is wrong on the
  /// owner, where the mask cannot be used (nothing is drawn then). Adds the bytes uploaded to
  /// the statistics.
  bool Update(vtkOpenGLRenderWindow* win, const FramePlan& plan, vtkVolumeProperty* property,
    const double range[2], double blendFactor, vtkTextureSliceRenderStatistics* stats);

  /// The slice program's mask samplers and terms: box coordinates (axes in `order`, the shader's)
  /// of the frame's box to mask texels; texel value -> data value is v * vScale + vShift.
  void Activate(vtkShaderProgram* program, const FramePlan& plan, const SliceFrame& frame,
    const int order[3], double vScale, double vShift);
  void Deactivate();

  void Release(vtkWindow* window);

private:
  vtkNew<vtkTextureObject> MaskTexture;
  vtkNew<vtkTextureObject> LabelTexture;
  vtkNew<vtkLabelMapTransferTable> Labels;
  std::vector<double> MaskKey; // what the mask texture holds
  int LabelBuild = -1;         // the label table build the label texture holds
  int MaxLabel = 0;
  bool LabelMap = false;
};
}

#endif
