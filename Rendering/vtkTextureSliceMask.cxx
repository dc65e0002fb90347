#include "vtkTextureSliceMask.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkShaderProgram.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceFramePlan.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceTables.h"
#include "vtkVolumeMaskPrivate.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <string>

namespace lamina
{
MaskTextures::MaskTextures(vtkObject* owner, HelperErrors& errors)
  : MapperPart(owner, errors)
{
  errors.Watch(this->Labels);
}

bool MaskTextures::Update(vtkOpenGLRenderWindow* win, const FramePlan& plan,
  vtkVolumeProperty* property, const double range[2], double blendFactor,
  vtkTextureSliceRenderStatistics* stats)
{
  this->LabelGradients = false; // until UpdateLabelGradients()
  vtkImageData* mask = plan.MaskInput;
  vtkDataArray* scalars =
    plan.CellData ? mask->GetCellData()->GetScalars() : mask->GetPointData()->GetScalars();
  const std::vector<double> key = { static_cast<double>(reinterpret_cast<uintptr_t>(mask)),
    static_cast<double>(mask->GetMTime()),
    static_cast<double>(reinterpret_cast<uintptr_t>(scalars)),
    scalars ? static_cast<double>(scalars->GetMTime()) : 0.0, plan.CellData ? 1.0 : 0.0,
    plan.LabelMap ? 1.0 : 0.0, static_cast<double>(plan.TexDims[0]),
    static_cast<double>(plan.TexDims[1]), static_cast<double>(plan.TexDims[2]) };
  this->LabelMap = plan.LabelMap;
  if (key != this->MaskKey || !this->MaskTexture->GetHandle() ||
    this->MaskTexture->GetContext() != win)
  {
    this->MaskKey.clear();
    VolumeMaskLabels labels;
    std::string why;
    if (!ReadVolumeMask(mask, plan.TexDims, plan.CellData,
          plan.LabelMap ? MASK_LABEL_MAP : MASK_BINARY, labels, why))
    {
      vtkErrorWithObjectMacro(this->Owner, "The mask input cannot be used: " << why);
      return false;
    }
    GLint limit = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &limit);
    if (std::max({ labels.Dims[0], labels.Dims[1], labels.Dims[2] }) > limit)
    {
      vtkErrorWithObjectMacro(this->Owner,
        "The mask input (" << labels.Dims[0] << " x " << labels.Dims[1] << " x " << labels.Dims[2]
                           << ") exceeds GL_MAX_3D_TEXTURE_SIZE " << limit
                           << ": masks are not drawn in bricks yet");
      return false;
    }
    const bool wide = labels.MaxLabel > 255;
    std::vector<unsigned char> narrow;
    if (!wide)
    {
      narrow.assign(labels.Labels.begin(), labels.Labels.end());
    }
    vtkTextureObject* tex = this->MaskTexture;
    tex->ReleaseGraphicsResources(win);
    tex->SetMinificationFilter(vtkTextureObject::Nearest);
    tex->SetMagnificationFilter(vtkTextureObject::Nearest);
    if (!Upload3D(win, tex, wide ? 1 : 0, 1, labels.Dims,
          wide ? static_cast<const void*>(labels.Labels.data())
               : static_cast<const void*>(narrow.data())))
    {
      vtkErrorWithObjectMacro(this->Owner, "Uploading the mask texture failed");
      return false;
    }
    this->MaxLabel = wide ? 65535 : 255;
    this->MaskKey = key;
    stats->SetVolumeBytesUploaded(stats->GetVolumeBytesUploaded() +
      static_cast<vtkIdType>(labels.Labels.size()) * (wide ? 2 : 1));
  }
  if (!plan.LabelMap)
  {
    return true;
  }
  vtkLabelMapTransferTable* table = this->Labels;
  table->SetVolumeProperty(property);
  table->SetScalarRange(range[0], range[1]);
  table->SetBlendFactor(blendFactor);
  if (!table->Update())
  {
    vtkErrorWithObjectMacro(
      this->Owner, "The label map's table cannot be built: " << this->Errors.Take());
    return false;
  }
  vtkTextureObject* tex = this->LabelTexture;
  if (this->LabelBuild == table->GetBuildCount() && tex->GetHandle() && tex->GetContext() == win)
  {
    return true;
  }
  GLint limit = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &limit);
  if (table->GetNumberOfRows() > limit || table->GetTableSize() > limit ||
    !UploadTable2D(win, tex, table->GetTableSize(), table->GetNumberOfRows(), table->GetTable()))
  {
    vtkErrorWithObjectMacro(this->Owner,
      "Uploading the label map's table (" << table->GetTableSize() << " x "
                                          << table->GetNumberOfRows() << ") failed");
    this->LabelBuild = -1;
    return false;
  }
  this->LabelBuild = table->GetBuildCount();
  stats->SetTransferFunctionBytesUploaded(stats->GetTransferFunctionBytesUploaded() +
    static_cast<vtkIdType>(table->GetTableSize()) * table->GetNumberOfRows() * 4 *
      static_cast<vtkIdType>(sizeof(float)));
  return true;
}

bool MaskTextures::UpdateLabelGradients(vtkOpenGLRenderWindow* win, vtkVolumeProperty* property,
  const double range[2], vtkTextureSliceRenderStatistics* stats)
{
  this->LabelGradients = true;
  const int rows = this->Labels->GetNumberOfRows();
  // The key: the rows, the range and each label function's modification time.
  std::vector<double> key = { static_cast<double>(rows), range[0], range[1] };
  for (int r = 1; r < rows; ++r)
  {
    vtkPiecewiseFunction* f = property->GetLabelGradientOpacity(r);
    key.push_back(f ? static_cast<double>(f->GetMTime()) : -1.0);
  }
  vtkTextureObject* tex = this->LabelGradientTexture;
  if (key == this->LabelGradientKey && tex->GetHandle() && tex->GetContext() == win)
  {
    return true;
  }
  const int n = TransferTables::GradientTableSize;
  std::vector<float> table(static_cast<size_t>(4) * n * rows, 1.0f);
  std::vector<float> values(static_cast<size_t>(n));
  for (int r = 1; r < rows; ++r)
  {
    vtkPiecewiseFunction* f = property->GetLabelGradientOpacity(r);
    if (!f)
    {
      continue;
    }
    TransferTables::TabulateGradientOpacity(f, range, values.data());
    for (int i = 0; i < n; ++i)
    {
      table[4 * (static_cast<size_t>(r) * n + i)] = values[i];
    }
  }
  this->LabelGradientKey.clear();
  if (!UploadTable2D(win, tex, n, rows, table.data()))
  {
    vtkErrorWithObjectMacro(this->Owner,
      "Uploading the label map's gradient-opacity table (" << n << " x " << rows << ") failed");
    return false;
  }
  this->LabelGradientKey = key;
  stats->SetTransferFunctionBytesUploaded(stats->GetTransferFunctionBytesUploaded() +
    static_cast<vtkIdType>(table.size() * sizeof(float)));
  return true;
}

void MaskTextures::Activate(vtkShaderProgram* program, const FramePlan& plan,
  const SliceFrame& frame, const int order[3], double vScale, double vShift)
{
  this->MaskTexture->Activate();
  program->SetUniformi("maskTexture", this->MaskTexture->GetTextureUnit());
  program->SetUniformf("maskLabelScale", static_cast<float>(this->MaxLabel));
  // Mask texel coordinate along texture axis a from box coordinate b (the shader's axis k with
  // order[k] = a): the index in the extent, nearest point (+ 0.5) or the cell it lies in.
  int extent[6];
  plan.Input->GetExtent(extent);
  float rows[3][3] = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } }, shift[3];
  for (int k = 0; k < 3; ++k)
  {
    const int a = order[k];
    rows[a][k] = static_cast<float>(frame.Box[2 * a + 1] - frame.Box[2 * a]);
    shift[a] = static_cast<float>(frame.Box[2 * a] - extent[2 * a] + (plan.CellData ? 0.0 : 0.5));
  }
  program->SetUniform3f("maskRow0", rows[0]);
  program->SetUniform3f("maskRow1", rows[1]);
  program->SetUniform3f("maskRow2", rows[2]);
  program->SetUniform3f("maskShift", shift);
  const float dims[3] = { static_cast<float>(plan.TexDims[0]), static_cast<float>(plan.TexDims[1]),
    static_cast<float>(plan.TexDims[2]) };
  program->SetUniform3f("maskDims", dims);
  if (this->LabelMap)
  {
    this->LabelTexture->Activate();
    program->SetUniformi("labelTable", this->LabelTexture->GetTextureUnit());
    double scale, shift0;
    this->Labels->GetTextureCoordinateTransform(scale, shift0);
    const float valueToLabelTable[2] = { static_cast<float>(vScale * scale),
      static_cast<float>(vShift * scale + shift0) };
    program->SetUniform2f("valueToLabelTable", valueToLabelTable);
    program->SetUniformi("labelRows", this->Labels->GetNumberOfRows());
    if (this->LabelGradients)
    {
      this->LabelGradientTexture->Activate();
      program->SetUniformi("labelGradientTable", this->LabelGradientTexture->GetTextureUnit());
    }
  }
}

void MaskTextures::Deactivate()
{
  this->MaskTexture->Deactivate();
  if (this->LabelMap)
  {
    this->LabelTexture->Deactivate();
    if (this->LabelGradients)
    {
      this->LabelGradientTexture->Deactivate();
    }
  }
}

void MaskTextures::Release(vtkWindow* window)
{
  this->MaskTexture->ReleaseGraphicsResources(window);
  this->LabelTexture->ReleaseGraphicsResources(window);
  this->LabelGradientTexture->ReleaseGraphicsResources(window);
  this->LabelGradientKey.clear();
  this->MaskKey.clear();
  this->LabelBuild = -1;
}
}
