/**
 * @class   vtkLabelMapTransferTable
 * @brief   The transfer-function table of a label-map mask: one row per label, as
 *          vtkGPUVolumeRayCastMapper's label maps classify a sample.
 *
 * With a label-map mask (vtkTextureSliceVolumeMapper::SetMaskTypeToLabelMap) a sample takes the
 * functions of its label: label 0 (unmasked) the property's own colour and scalar opacity of
 * component 0; label l > 0 vtkVolumeProperty::GetLabelColor(l) and GetLabelScalarOpacity(l),
 * each the property's own where the label has none. With a MaskBlendFactor f below 1 a labelled
 * sample mixes the two as VTK's ray caster does: opacity (1 - f) a0 + f al and colour
 * (1 - f) c0 + f cl, c0 taken as black where a0 is 0. Row l of GetTable() holds that mixture at
 * GetTableSize() nodes spanning ScalarRange, premultiplied, for the unit distance (the mapper
 * corrects it for each slab's length as it corrects 1D tables; VTK 9.1's ray caster does not
 * correct label opacities, so the two agree at a sample distance of one unit distance). The node
 * count is the largest a vtkTransferFunctionAdaptor chooses for any row's functions with the same
 * tolerance, so each row interpolates as closely as a 1D table would; the rows are
 * GetNumberOfRows() = the largest label with functions of its own + 1 (labels above it take row
 * 0: the property's functions).
 *
 * Supports: colour (RGB or the property's gray function) and scalar opacity per label, the blend
 * factor. Does not support: label gradient opacity (vtkVolumeProperty::SetLabelGradientOpacity;
 * the mapper warns), lookup tables.
 */
#ifndef vtkLabelMapTransferTable_h
#define vtkLabelMapTransferTable_h

#include "LaminaVolumeSlicingModule.h" // For export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h" // For the property

#include <vector>

class vtkVolumeProperty;

class LAMINAVOLUMESLICING_EXPORT vtkLabelMapTransferTable : public vtkObject
{
public:
  static vtkLabelMapTransferTable* New();
  vtkTypeMacro(vtkLabelMapTransferTable, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The property whose functions and label functions the rows hold. Default nullptr.
  void SetVolumeProperty(vtkVolumeProperty* property);
  vtkVolumeProperty* GetVolumeProperty();
  ///@}

  ///@{
  /// The scalar range the rows span (r0 < r1). Default (0, 1).
  vtkSetVector2Macro(ScalarRange, double);
  vtkGetVector2Macro(ScalarRange, double);
  ///@}

  ///@{
  /// VTK's MaskBlendFactor: 1 (default) a labelled sample's own functions, 0 the property's.
  vtkSetClampMacro(BlendFactor, double, 0.0, 1.0);
  vtkGetMacro(BlendFactor, double);
  ///@}

  ///@{
  /// The interpolation tolerance the node count is chosen for (vtkTransferFunctionAdaptor's).
  /// Default 1e-4.
  vtkSetMacro(Tolerance, double);
  vtkGetMacro(Tolerance, double);
  ///@}

  /// Rebuild the rows where the property, a label's functions or a parameter changed since the
  /// last build. False, with an error naming it, without a property, with an empty range or
  /// functions missing; the previous rows are then kept.
  bool Update();

  ///@{
  /// GetNumberOfRows() rows of GetTableSize() premultiplied RGBA nodes, row 0 first.
  const float* GetTable() const { return this->Values.data(); }
  int GetTableSize() const { return this->Size; }
  int GetNumberOfRows() const { return this->Rows; }
  /// How many times Update() rebuilt the rows.
  int GetBuildCount() const { return this->BuildCount; }
  ///@}

  /// t = s * scale + shift: a scalar's texture coordinate along a row (linear filtering, nodes at
  /// texel centres).
  void GetTextureCoordinateTransform(double& scale, double& shift) const;

  /// Row `label`'s exact premultiplied RGBA at scalar s (the functions themselves, no table).
  void EvaluateExact(int label, double s, double rgba[4]) const;

protected:
  vtkLabelMapTransferTable();
  ~vtkLabelMapTransferTable() override;

  vtkSmartPointer<vtkVolumeProperty> VolumeProperty;
  double ScalarRange[2] = { 0.0, 1.0 };
  double BlendFactor = 1.0;
  double Tolerance = 1e-4;

private:
  vtkLabelMapTransferTable(const vtkLabelMapTransferTable&) = delete;
  void operator=(const vtkLabelMapTransferTable&) = delete;

  std::vector<double> BuiltFor; // what the rows were built from
  std::vector<float> Values;
  int Size = 0;
  int Rows = 0;
  int BuildCount = 0;
  std::vector<double> Key() const;
};

#endif
