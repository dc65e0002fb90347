// Private to Lamina (not installed, not wrapped).
// One volume's transfer-function tables on the GPU: a 1D table per component that is looked up,
// the pre-integrated 2D table of component 0 (adaptors for the last few slab lengths) and the
// gradient-opacity table. Each is uploaded only when what it holds changed; the class owns its
// textures and writes the statistic TransferFunctionBytesUploaded.
#ifndef vtkTextureSliceTables_h
#define vtkTextureSliceTables_h

#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceHelperErrors.h" // for MapperPart
#include "vtkTransferFunctionAdaptor.h"

#include <vector>

class vtkImageData;
class vtkObject;
class vtkOpenGLRenderWindow;
class vtkPiecewiseFunction;
class vtkShaderProgram;
class vtkTextureSliceRenderStatistics;
class vtkVolumeProperty;
class vtkWindow;

namespace lamina
{
// The 1D table of `adaptor` (RGBA float, clamped, interpolated as the adaptor says) into `tex`:
// its opacity table, or its extinction table.
bool UploadTable1D(vtkOpenGLRenderWindow* win, vtkTextureObject* tex,
  vtkTransferFunctionAdaptor* adaptor, bool extinction = false);

// A w x h table of RGBA float (bilinear, clamped at its edges) into `tex`.
bool UploadTable2D(
  vtkOpenGLRenderWindow* win, vtkTextureObject* tex, int w, int h, const float* rgba);

class TransferTables : public MapperPart
{
public:
  /// Errors are reported on `owner` (the mapper), its helpers' through `errors`.
  TransferTables(vtkObject* owner, HelperErrors& errors);

  /// The tables of the components `mode` (a ComponentModes) looks up: opacity for the unit
  /// distance (exponent 1; the shader corrects it per pixel for the real segment length). A
  /// rebuilt table that came out the same as the one on the GPU (a property change that does
  /// not touch the functions, such as the interpolation) is not uploaded again. Sets the
  /// statistic to the bytes uploaded.
  bool Upload(vtkOpenGLRenderWindow* win, vtkVolumeProperty* property, int components, int mode,
    vtkTextureSliceRenderStatistics* stats);

  /// Whether component 0's extinction table (vtkTransferFunctionAdaptor) interpolates at least
  /// as closely as its opacity table (or within the adaptor's tolerance), after Upload().
  bool ExtinctionExact();
  /// Component 0's extinction table, uploaded when what it holds changed (adds its bytes).
  bool UploadExtinction(vtkOpenGLRenderWindow* win, vtkTextureSliceRenderStatistics* stats);

  /// The pre-integrated table of component 0 for slabs of `segmentLength` (world units), a 2D
  /// float texture (bilinear, clamped), uploaded when the transfer function or the length
  /// changed. Adds its bytes to the statistic.
  bool UploadPreIntegrated(vtkOpenGLRenderWindow* win, vtkVolumeProperty* property,
    double segmentLength, vtkTextureSliceRenderStatistics* stats);

  /// The gradient-opacity table: the property's gradient opacity function over gradient
  /// magnitudes [0, a quarter of the scalar `range`] (VTK's ray caster's table range; larger
  /// magnitudes take the last entry), uploaded when it changes. Without gradient opacity it is
  /// one entry of 1 (the shader's sampler must still point at a 1D texture). Adds its bytes.
  bool UploadGradient(vtkOpenGLRenderWindow* win, vtkVolumeProperty* property, bool gradientOpacity,
    const double range[2], vtkTextureSliceRenderStatistics* stats, int component = 0);

  /// A 2D transfer function (vtkVolumeProperty TF_2D: a W x H image of RGBA float, x the scalar
  /// over its range, y the gradient magnitude) into a 2D float texture (bilinear, clamped),
  /// uploaded when the image or its scalars changed. Adds its bytes to the statistic.
  bool UploadTransfer2D(
    vtkOpenGLRenderWindow* win, vtkImageData* image, vtkTextureSliceRenderStatistics* stats);
  vtkTextureObject* GetTransfer2D() { return this->Transfer2DTexture; }

  /// Component i's adaptor and table texture (i < 4).
  vtkTransferFunctionAdaptor* GetAdaptor(int i) { return this->Adaptors[i]; }
  vtkTextureObject* GetTable(int i) { return this->Textures[i]; }
  /// Whether component i's table is on the GPU of `win`.
  bool HasTable(int i, vtkOpenGLRenderWindow* win);

  /// The slice program's samplers "transferFunction", "transferFunction1..3": the tables of this
  /// render, activated; a sampler without one shares table `first`'s unit. With `extinction`
  /// (one component) "transferFunction" is the extinction table. Deactivate() after.
  void Activate(vtkShaderProgram* program, vtkOpenGLRenderWindow* win, int first, int components,
    bool extinction = false);
  void Deactivate();

  vtkTextureObject* GetGradientTable(int component = 0) { return this->GradientTexture[component]; }
  vtkTextureObject* GetPreIntegratedTable() { return this->PreIntegratedTexture; }
  /// The adaptor of the pre-integrated table uploaded last (nullptr before the first).
  vtkTransferFunctionAdaptor* GetPreIntegratedAdaptor() { return this->PreAdaptor; }

  static constexpr int GradientTableSize = 1024;
  /// A gradient-opacity function at GradientTableSize nodes over [0, a quarter of `range`] (the
  /// encoded data's range: VTK's ray caster reads the table at the gradient magnitude times the
  /// mean spacing), into `values`.
  static void TabulateGradientOpacity(
    vtkPiecewiseFunction* f, const double range[2], float* values);

  void Release(vtkWindow* window);

private:
  vtkNew<vtkTransferFunctionAdaptor> Adaptors[4];
  vtkNew<vtkTextureObject> Textures[4];
  struct TableState // what a table texture holds
  {
    int Build = -1;
    std::vector<float> Values;
    bool Interpolate = true;
  };
  TableState States[4];
  // `adaptor`'s table (or its extinction table) into `tex` where what it holds changed since
  // `table` recorded it, or `tex` is not on `win`; adds the bytes uploaded. False (and `table`
  // forgotten) where the upload failed.
  static bool RefreshTable(vtkOpenGLRenderWindow* win, vtkTextureObject* tex,
    vtkTransferFunctionAdaptor* adaptor, bool extinction, TableState& table, vtkIdType& bytes);
  vtkNew<vtkTextureObject> ExtinctionTexture; // component 0's, when a frame uses it
  TableState ExtinctionState;
  vtkNew<vtkTextureObject> GradientTexture[4]; // component i's
  std::vector<float> GradientValues[4];
  vtkNew<vtkTextureObject> Transfer2DTexture;
  std::vector<double> Transfer2DKey; // the image and the times it was uploaded for
  // Pre-integration: the adaptors of component 0 for segments of the full-quality slice spacing
  // (the last few spacings, so that an automatic slice count changing with the view does not
  // rebuild its tables), the one in use, its 2D table on the GPU and the build and adaptor that
  // table was uploaded from.
  std::vector<vtkSmartPointer<vtkTransferFunctionAdaptor>> PreAdaptors;
  vtkTransferFunctionAdaptor* PreAdaptor = nullptr;
  vtkTransferFunctionAdaptor* PreIntegratedResident = nullptr;
  vtkNew<vtkTextureObject> PreIntegratedTexture;
  int PreIntegratedBuild = -1;
};
}

#endif
