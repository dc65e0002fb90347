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

  /// A label map's gradient-opacity table (vtkVolumeProperty::SetLabelGradientOpacity): a row
  /// per label row of the label table, each label's function over [0, a quarter of `range`]
  /// (the encoded data's range, as the 1D gradient-opacity table; 1 for a label without one),
  /// at TransferTables::GradientTableSize nodes. Uploaded when the functions or the rows
  /// changed. False, with an error, where it cannot be uploaded.
  bool UpdateLabelGradients(vtkOpenGLRenderWindow* win, vtkVolumeProperty* property,
    const double range[2], vtkTextureSliceRenderStatistics* stats);

  /// The slice program's mask samplers and terms: box coordinates (axes in `order`, the shader's)
  /// of the frame's box to mask texels; texel value -> data value is v * vScale + vShift.
  void Activate(vtkShaderProgram* program, const FramePlan& plan, const SliceFrame& frame,
    const int order[3], double vScale, double vShift);
  void Deactivate();

  void Release(vtkWindow* window);

private:
  vtkNew<vtkTextureObject> MaskTexture;
  vtkNew<vtkTextureObject> LabelTexture;
  vtkNew<vtkTextureObject> LabelGradientTexture;
  std::vector<double> LabelGradientKey; // what the label gradient texture holds
  bool LabelGradients = false;          // the frame has it
  vtkNew<vtkLabelMapTransferTable> Labels;
  std::vector<double> MaskKey; // what the mask texture holds
  int LabelBuild = -1;         // the label table build the label texture holds
  int MaxLabel = 0;
  bool LabelMap = false;
};
}

#endif
