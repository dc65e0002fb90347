#include "vtkTextureSliceTables.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkShaderProgram.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceHelperErrors.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceShaders.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cassert>

namespace lamina
{
bool UploadTable1D(vtkOpenGLRenderWindow* win, vtkTextureObject* tex,
  vtkTransferFunctionAdaptor* adaptor, bool extinction)
{
  tex->ReleaseGraphicsResources(win);
  tex->SetContext(win);
  tex->SetInternalFormat(GL_RGBA32F);
  tex->SetWrapS(vtkTextureObject::ClampToEdge);
  const int filter =
    adaptor->GetInterpolate() ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
  tex->SetMinificationFilter(filter);
  tex->SetMagnificationFilter(filter);
  return tex->Create1DFromRaw(adaptor->GetTableSize(), 4, VTK_FLOAT,
    const_cast<float*>(extinction ? adaptor->GetExtinctionTable() : adaptor->GetTable()));
}

bool UploadTable2D(
  vtkOpenGLRenderWindow* win, vtkTextureObject* tex, int w, int h, const float* rgba)
{
  tex->ReleaseGraphicsResources(win);
  tex->SetContext(win);
  tex->SetInternalFormat(GL_RGBA32F);
  tex->SetWrapS(vtkTextureObject::ClampToEdge);
  tex->SetWrapT(vtkTextureObject::ClampToEdge);
  tex->SetMinificationFilter(vtkTextureObject::Linear);
  tex->SetMagnificationFilter(vtkTextureObject::Linear);
  return tex->Create2DFromRaw(w, h, 4, VTK_FLOAT, const_cast<float*>(rgba));
}

TransferTables::TransferTables(vtkObject* owner, HelperErrors& errors)
  : MapperPart(owner, errors)
{
  for (auto& adaptor : this->Adaptors)
  {
    errors.Watch(adaptor);
  }
}

bool TransferTables::Upload(vtkOpenGLRenderWindow* win, vtkVolumeProperty* property, int components,
  int mode, vtkTextureSliceRenderStatistics* stats)
{
  const double unit0 = property->GetScalarOpacityUnitDistance(0);
  bool used[4] = { false, false, false, false };
  if (mode == COMPONENTS_DEPENDENT_TWO)
  {
    // Colour of component 0 (opaque, so the table holds the colour itself), opacity of 1.
    this->Adaptors[0]->SetFunctions(property->GetRGBTransferFunction(0), nullptr);
    this->Adaptors[0]->SetUnitDistance(1.0);
    this->Adaptors[0]->SetSampleDistance(1.0);
    this->Adaptors[1]->SetFunctions(nullptr, property->GetScalarOpacity(0));
    this->Adaptors[1]->SetUnitDistance(unit0);
    this->Adaptors[1]->SetSampleDistance(unit0);
    used[0] = used[1] = true;
  }
  else if (mode == COMPONENTS_DEPENDENT_RGBA)
  {
    // Colour straight from components 0..2; opacity of component 3.
    this->Adaptors[3]->SetFunctions(nullptr, property->GetScalarOpacity(0));
    this->Adaptors[3]->SetUnitDistance(unit0);
    this->Adaptors[3]->SetSampleDistance(unit0);
    used[3] = true;
  }
  else
  {
    for (int i = 0; i < components; ++i)
    {
      this->Adaptors[i]->SetVolumeProperty(property, i);
      this->Adaptors[i]->SetSampleDistance(property->GetScalarOpacityUnitDistance(i));
      used[i] = true;
    }
  }
  vtkIdType bytes = 0;
  for (int i = 0; i < 4; ++i)
  {
    if (!used[i])
    {
      continue;
    }
    vtkTransferFunctionAdaptor* adaptor = this->Adaptors[i];
    TableState& table = this->States[i];
    if (!adaptor->Update())
    {
      vtkErrorWithObjectMacro(this->Owner,
        "The transfer function of component " << i
                                              << " cannot be tabulated: " << this->Errors.Take());
      return false;
    }
    if (!RefreshTable(win, this->Textures[i], adaptor, false, table, bytes))
    {
      vtkErrorWithObjectMacro(
        this->Owner, "Uploading the transfer-function table of component " << i << " failed");
      return false;
    }
  }
  stats->SetTransferFunctionBytesUploaded(bytes);
  return true;
}

bool TransferTables::RefreshTable(vtkOpenGLRenderWindow* win, vtkTextureObject* tex,
  vtkTransferFunctionAdaptor* adaptor, bool extinction, TableState& table, vtkIdType& bytes)
{
  const float* values = extinction ? adaptor->GetExtinctionTable() : adaptor->GetTable();
  const size_t tableFloats = static_cast<size_t>(adaptor->GetTableSize()) * 4;
  const bool changed = table.Build != adaptor->GetBuildCount() &&
    (table.Values.size() != tableFloats || table.Interpolate != adaptor->GetInterpolate() ||
      !std::equal(table.Values.begin(), table.Values.end(), values));
  table.Build = adaptor->GetBuildCount();
  if (!changed && tex->GetHandle() && tex->GetContext() == win)
  {
    return true;
  }
  if (!UploadTable1D(win, tex, adaptor, extinction))
  {
    table = TableState();
    return false;
  }
  table.Values.assign(values, values + tableFloats);
  table.Interpolate = adaptor->GetInterpolate();
  bytes += static_cast<vtkIdType>(tableFloats * sizeof(float));
  return true;
}

bool TransferTables::ExtinctionExact()
{
  vtkTransferFunctionAdaptor* adaptor = this->Adaptors[0];
  return adaptor->HasExtinctionTable() &&
    adaptor->GetExtinctionError() <= std::max(adaptor->GetTolerance(), adaptor->GetMaximumError());
}

bool TransferTables::UploadExtinction(
  vtkOpenGLRenderWindow* win, vtkTextureSliceRenderStatistics* stats)
{
  vtkIdType bytes = 0;
  if (!RefreshTable(
        win, this->ExtinctionTexture, this->Adaptors[0], true, this->ExtinctionState, bytes))
  {
    vtkErrorWithObjectMacro(this->Owner, "Uploading the extinction table failed");
    return false;
  }
  stats->SetTransferFunctionBytesUploaded(stats->GetTransferFunctionBytesUploaded() + bytes);
  return true;
}

bool TransferTables::UploadPreIntegrated(vtkOpenGLRenderWindow* win, vtkVolumeProperty* property,
  double segmentLength, vtkTextureSliceRenderStatistics* stats)
{
  // The cached adaptor for this length (most recently used first), or a new one in place of the
  // least recently used.
  constexpr size_t kCachedLengths = 4;
  auto& cache = this->PreAdaptors;
  auto found = std::find_if(cache.begin(), cache.end(),
    [segmentLength](const vtkSmartPointer<vtkTransferFunctionAdaptor>& a)
    { return a->GetSampleDistance() == segmentLength; });
  if (found == cache.end())
  {
    if (cache.size() >= kCachedLengths)
    {
      cache.pop_back();
    }
    auto created = vtkSmartPointer<vtkTransferFunctionAdaptor>::New();
    this->Errors.Watch(created);
    created->SetSampleDistance(segmentLength);
    created->PreIntegrationOn();
    cache.insert(cache.begin(), created);
  }
  else
  {
    std::rotate(cache.begin(), found, found + 1);
  }
  vtkTransferFunctionAdaptor* adaptor = cache.front();
  this->PreAdaptor = adaptor;
  adaptor->SetVolumeProperty(property, 0);
  if (!adaptor->Update())
  {
    vtkErrorWithObjectMacro(
      this->Owner, "The transfer function cannot be pre-integrated: " << this->Errors.Take());
    return false;
  }
  vtkTextureObject* tex = this->PreIntegratedTexture;
  if (this->PreIntegratedResident == adaptor &&
    this->PreIntegratedBuild == adaptor->GetBuildCount() && tex->GetHandle() &&
    tex->GetContext() == win)
  {
    return true;
  }
  const int n = adaptor->GetPreIntegratedTableSize();
  if (!UploadTable2D(win, tex, n, n, adaptor->GetPreIntegratedTable()))
  {
    vtkErrorWithObjectMacro(
      this->Owner, "Uploading the pre-integrated table (" << n << "x" << n << ") failed");
    this->PreIntegratedBuild = -1;
    this->PreIntegratedResident = nullptr;
    return false;
  }
  this->PreIntegratedBuild = adaptor->GetBuildCount();
  this->PreIntegratedResident = adaptor;
  stats->SetTransferFunctionBytesUploaded(stats->GetTransferFunctionBytesUploaded() +
    static_cast<vtkIdType>(n) * n * 4 * static_cast<vtkIdType>(sizeof(float)));
  return true;
}

void TransferTables::TabulateGradientOpacity(
  vtkPiecewiseFunction* f, const double range[2], float* values)
{
  const double width = range[1] > range[0] ? range[1] - range[0] : 1.0;
  f->GetTable(0.0, 0.25 * width, GradientTableSize, values);
}

bool TransferTables::UploadGradient(vtkOpenGLRenderWindow* win, vtkVolumeProperty* property,
  bool gradientOpacity, const double range[2], vtkTextureSliceRenderStatistics* stats,
  int component)
{
  assert(component >= 0 && component < 4);
  std::vector<float> values(gradientOpacity ? GradientTableSize : 1, 1.0f);
  if (gradientOpacity)
  {
    TabulateGradientOpacity(property->GetGradientOpacity(component), range, values.data());
  }
  vtkTextureObject* tex = this->GradientTexture[component];
  std::vector<float>& resident = this->GradientValues[component];
  if (values == resident && tex->GetHandle() && tex->GetContext() == win)
  {
    return true;
  }
  tex->ReleaseGraphicsResources(win);
  tex->SetContext(win);
  tex->SetInternalFormat(GL_R32F);
  tex->SetWrapS(vtkTextureObject::ClampToEdge);
  tex->SetMinificationFilter(vtkTextureObject::Linear);
  tex->SetMagnificationFilter(vtkTextureObject::Linear);
  if (!tex->Create1DFromRaw(static_cast<unsigned int>(values.size()), 1, VTK_FLOAT, values.data()))
  {
    vtkErrorWithObjectMacro(this->Owner, "Uploading the gradient-opacity table failed");
    resident.clear();
    return false;
  }
  resident = values;
  stats->SetTransferFunctionBytesUploaded(stats->GetTransferFunctionBytesUploaded() +
    static_cast<vtkIdType>(values.size() * sizeof(float)));
  return true;
}

bool TransferTables::HasTable(int i, vtkOpenGLRenderWindow* win)
{
  return this->Textures[i]->GetHandle() && this->Textures[i]->GetContext() == win;
}

void TransferTables::Activate(
  vtkShaderProgram* program, vtkOpenGLRenderWindow* win, int first, int components, bool extinction)
{
  if (extinction)
  {
    assert(first == 0 && components == 1 && "the extinction table is one component's");
    this->ExtinctionTexture->Activate();
    for (const char* sampler : TableSamplers)
    {
      program->SetUniformi(sampler, this->ExtinctionTexture->GetTextureUnit());
    }
    return;
  }
  this->Textures[first]->Activate();
  for (int i = 0; i < 4; ++i)
  {
    // Tables of this render; a sampler without one shares the first table's unit.
    const bool own = i != first && i < components && this->HasTable(i, win);
    if (own)
    {
      this->Textures[i]->Activate();
    }
    program->SetUniformi(TableSamplers[i],
      (own || i == first ? this->Textures[i] : this->Textures[first])->GetTextureUnit());
  }
}

void TransferTables::Deactivate()
{
  for (auto& table : this->Textures)
  {
    if (table->GetHandle() && table->GetTextureUnit() >= 0)
    {
      table->Deactivate();
    }
  }
  if (this->ExtinctionTexture->GetHandle() && this->ExtinctionTexture->GetTextureUnit() >= 0)
  {
    this->ExtinctionTexture->Deactivate();
  }
}

void TransferTables::Release(vtkWindow* window)
{
  for (auto& table : this->Textures)
  {
    table->ReleaseGraphicsResources(window);
  }
  for (auto& state : this->States)
  {
    state = TableState();
  }
  this->ExtinctionTexture->ReleaseGraphicsResources(window);
  this->ExtinctionState = TableState();
  this->Transfer2DTexture->ReleaseGraphicsResources(window);
  this->Transfer2DKey.clear();
  for (int i = 0; i < 4; ++i)
  {
    this->GradientTexture[i]->ReleaseGraphicsResources(window);
    this->GradientValues[i].clear();
  }
  this->PreIntegratedTexture->ReleaseGraphicsResources(window);
  this->PreIntegratedBuild = -1;
  this->PreIntegratedResident = nullptr;
}

bool TransferTables::UploadTransfer2D(
  vtkOpenGLRenderWindow* win, vtkImageData* image, vtkTextureSliceRenderStatistics* stats)
{
  vtkDataArray* rgba = image->GetPointData()->GetScalars();
  const std::vector<double> key = { static_cast<double>(reinterpret_cast<uintptr_t>(image)),
    static_cast<double>(image->GetMTime()), static_cast<double>(rgba->GetMTime()) };
  vtkTextureObject* tex = this->Transfer2DTexture;
  if (key == this->Transfer2DKey && tex->GetHandle() && tex->GetContext() == win)
  {
    return true;
  }
  this->Transfer2DKey.clear();
  int dims[3];
  image->GetDimensions(dims);
  GLint limit = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &limit);
  if (dims[0] > limit || dims[1] > limit ||
    !UploadTable2D(win, tex, dims[0], dims[1], static_cast<const float*>(rgba->GetVoidPointer(0))))
  {
    vtkErrorWithObjectMacro(this->Owner,
      "Uploading the 2D transfer function (" << dims[0] << " x " << dims[1]
                                             << ") failed (GL_MAX_TEXTURE_SIZE " << limit << ")");
    return false;
  }
  this->Transfer2DKey = key;
  stats->SetTransferFunctionBytesUploaded(stats->GetTransferFunctionBytesUploaded() +
    static_cast<vtkIdType>(dims[0]) * dims[1] * 4 * static_cast<vtkIdType>(sizeof(float)));
  return true;
}
}
