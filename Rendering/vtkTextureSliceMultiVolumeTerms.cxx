// The several-volume pass's inputs on the GPU and their terms (vtkTextureSliceMultiVolumePass.h):
// each port's texture and tables (1D, pre-integrated) uploaded when they changed, the automatic
// slice count's spacing, the cropping of volume 0, and the slice program's uniforms.
#include "vtkTextureSliceMultiVolumePass.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkShaderProgram.h"
#include "vtkSliceCountEstimator.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceHelperErrors.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceTables.h"
#include "vtkTextureSliceVolumeInput.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace lamina
{
//------------------------------------------------------------------------------
// A volume's shortest voxel edge in world units.
double MultiVolumePass::FinestEdge(const Item& item)
{
  double edge = VTK_DOUBLE_MAX;
  for (int a = 0; a < 3; ++a)
  {
    edge = std::min(edge, ColumnNorm(item.IndexToWorld, a));
  }
  return edge;
}

//------------------------------------------------------------------------------
// One port's volume texture, encoded when the data changed: its 3D texture (`axis` -1), else the
// stack of its index axis whose planes are nearest normal to world axis `axis` (item.StackAxis),
// each uploaded when missing (the other released).
bool MultiVolumePass::UploadVolume(
  vtkOpenGLRenderWindow* win, const Item& item, int axis, vtkIdType& uploaded)
{
  Slot& slot = this->Slots[item.Port];
  if (slot.Array != item.Scalars || slot.ArrayMTime != item.Scalars->GetMTime())
  {
    slot.Array = nullptr;
    if (!slot.Encoder->Encode(item.Scalars, 0))
    {
      vtkErrorWithObjectMacro(this->Owner,
        "The scalars of input port " << item.Port
                                     << " cannot be uploaded: " << this->Errors.Take());
      return false;
    }
    slot.Texture->ReleaseGraphicsResources(win);
    ReleaseStack(slot);
    slot.Array = item.Scalars;
    slot.ArrayMTime = item.Scalars->GetMTime();
  }
  const std::uint8_t* texels = slot.Encoder->GetTexels().data();
  if (axis < 0)
  {
    ReleaseStack(slot);
    if (slot.Texture->GetHandle() && slot.Texture->GetContext() == win)
    {
      return true;
    }
    slot.Texture->ReleaseGraphicsResources(win);
    if (!Upload3D(win, slot.Texture, slot.Encoder->GetFormat(), 1, item.Dims, texels))
    {
      vtkErrorWithObjectMacro(
        this->Owner, "Uploading the volume of input port " << item.Port << " failed");
      return false;
    }
  }
  else
  {
    slot.Texture->ReleaseGraphicsResources(win);
    if (slot.Stack && slot.StackAxis == item.StackAxis)
    {
      return true;
    }
    ReleaseStack(slot);
    GLint binding = 0, alignment = 4;
    glGetIntegerv(GL_TEXTURE_BINDING_2D_ARRAY, &binding);
    glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
    GLenum error = GL_NO_ERROR;
    std::vector<std::uint8_t> scratch;
    slot.Stack = UploadStackArray(&texels, 1, slot.Encoder->GetBytesPerTexel(),
      slot.Encoder->GetFormat(), item.Dims, item.StackAxis, scratch, error);
    win->GetState()->vtkglPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
    glBindTexture(GL_TEXTURE_2D_ARRAY, static_cast<GLuint>(binding));
    if (!slot.Stack)
    {
      vtkErrorWithObjectMacro(this->Owner,
        "Uploading stack " << item.StackAxis << " of input port " << item.Port
                           << " failed: GL error " << error);
      return false;
    }
    slot.StackAxis = item.StackAxis;
  }
  uploaded += static_cast<vtkIdType>(slot.Encoder->GetTexels().size());
  return true;
}

// A slot's stack deleted (the context is current).
void MultiVolumePass::ReleaseStack(Slot& slot)
{
  if (slot.Stack)
  {
    glDeleteTextures(1, &slot.Stack);
  }
  slot.Stack = 0;
  slot.StackAxis = -1;
}

// Every volume's texture for the frame's slices (Frame::Axis: 3D textures or stacks).
bool MultiVolumePass::UploadTextures(Frame& f)
{
  vtkIdType uploaded = 0;
  for (auto& item : f.Volumes)
  {
    if (f.Axis >= 0)
    {
      // The index axis whose planes are nearest the slices: the largest share of world axis
      // f.Axis in the plane normal (a row of the inverse matrix).
      double best = -1.0;
      for (int b = 0; b < 3; ++b)
      {
        const double* row = item->Inverse[b];
        const double share = std::abs(row[f.Axis]) / std::max(vtkMath::Norm(row), 1e-300);
        if (share > best)
        {
          best = share;
          item->StackAxis = b;
        }
      }
    }
    if (!this->Slots[item->Port].Bricked && !this->UploadVolume(f.Window, *item, f.Axis, uploaded))
    {
      return false;
    }
  }
  f.Stats->SetVolumeBytesUploaded(uploaded);
  return true;
}

//------------------------------------------------------------------------------
// Each volume in one texture, or in bricks (beyond GL's texture size, or every volume when they
// do not fit MaxMemoryInBytes together: each bricked volume's cache then takes an equal share of
// what the others leave), its texture or bricks uploaded once the slices say which
// (UploadTextures, DrawPieces); its table (uploaded when the transfer function changed); the
// finest voxel edge of them all.
bool MultiVolumePass::Upload(vtkOpenGLRenderWindow* win, const Items& items,
  vtkTextureSliceRenderStatistics* stats, double& minEdge)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  // The axis-aligned mode's stacks: any axis's (the view chooses), layers and planes.
  const bool stacks = mapper->GetSlicingMode() == vtkTextureSliceVolumeMapper::AXIS_ALIGNED;
  GLint maxSize = 0, maxLayers = 0;
  glGetIntegerv(stacks ? GL_MAX_TEXTURE_SIZE : GL_MAX_3D_TEXTURE_SIZE, &maxSize);
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
  maxSize = stacks ? std::min(maxSize, maxLayers) : maxSize;
  const long long budget = mapper->GetMaxMemoryInBytes();
  long long textureBytes = 0, wholeBytes = 0;
  std::vector<long long> bytes;
  for (const auto& item : items)
  {
    bytes.push_back(static_cast<long long>(item->Scalars->GetNumberOfTuples()) *
      vtkScalarTextureEncoder::BytesPerTexelForType(item->Scalars->GetDataType()));
    textureBytes += bytes.back();
  }
  int bricked = 0;
  for (size_t v = 0; v < items.size(); ++v)
  {
    const Item& item = *items[v];
    Slot& slot = this->Slots[item.Port];
    slot.Bricked = textureBytes > budget || item.Dims[0] > maxSize || item.Dims[1] > maxSize ||
      item.Dims[2] > maxSize;
    bricked += slot.Bricked ? 1 : 0;
    wholeBytes += slot.Bricked ? 0 : bytes[v];
  }
  minEdge = VTK_DOUBLE_MAX;
  for (const auto& item : items)
  {
    Slot& slot = this->Slots[item->Port];
    if (slot.Bricked)
    {
      slot.Texture->ReleaseGraphicsResources(win);
      ReleaseStack(slot);
      const vtkIdType share = static_cast<vtkIdType>((budget - wholeBytes) / bricked);
      if (!slot.Bricks->PrepareBricks(win, item->Scalars, false, item->Dims, stacks, share))
      {
        vtkErrorWithObjectMacro(mapper,
          "Input port " << item->Port << " (" << item->Dims[0] << " x " << item->Dims[1] << " x "
                        << item->Dims[2] << ") cannot be drawn in bricks of " << share
                        << " bytes of texture memory (MaxMemoryInBytes " << budget
                        << " shared by the volumes): " << this->Errors.Take());
        return false;
      }
    }
    vtkVolumeProperty* property = item->Volume->GetProperty();
    vtkTransferFunctionAdaptor* adaptor = slot.Adaptor;
    adaptor->SetVolumeProperty(property, 0);
    adaptor->SetSampleDistance(property->GetScalarOpacityUnitDistance(0));
    if (!adaptor->Update())
    {
      vtkErrorWithObjectMacro(mapper,
        "The transfer function of input port " << item->Port
                                               << " cannot be tabulated: " << this->Errors.Take());
      return false;
    }
    vtkTextureObject* table = slot.Table;
    if (slot.TableBuild != adaptor->GetBuildCount() || !table->GetHandle() ||
      table->GetContext() != win)
    {
      if (!UploadTable1D(win, table, adaptor))
      {
        vtkErrorWithObjectMacro(mapper,
          "Uploading the transfer-function table of input port " << item->Port << " failed");
        return false;
      }
      slot.TableBuild = adaptor->GetBuildCount();
    }
    minEdge = std::min(minEdge, FinestEdge(*item));
  }
  stats->SetVolumeTextureBytes(textureBytes);
  return true;
}

//------------------------------------------------------------------------------
// The automatic slice count (SetSlicesPerVoxel(0), composite): each volume's estimator
// (vtkSliceCountEstimator, the volume alone, its own view direction) chooses its slices per
// voxel for the target error, and the world spacing is the finest of the volumes' choices (each
// volume's finest edge over its slices per voxel); other blend modes keep `spacing` (one slice
// per voxel). False, with an error, where an estimate fails.
bool MultiVolumePass::ChooseSpacing(vtkRenderer* ren, Frame& f, double& spacing)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  vtkTextureSliceRenderStatistics* stats = f.Stats;
  stats->SetSlicesChosen(false);
  if (mapper->GetSlicesPerVoxel() > 0.0 || f.ShaderBlend != SB_COMPOSITE)
  {
    return true;
  }
  double chosen = VTK_DOUBLE_MAX, worst = 0.0;
  bool estimated = false;
  for (const auto& item : f.Volumes)
  {
    vtkSliceCountEstimator* estimator = this->Slots[item->Port].SliceCount;
    estimator->SetInput(item->Image, item->Scalars, false);
    estimator->SetVolumeProperty(item->Volume->GetProperty());
    estimator->SetTargetError(mapper->GetTargetError());
    estimator->SetPreIntegration(false);
    // Axis-aligned: the estimate's slabs normal to the volume's index axis nearest the view
    // (the world axis for a volume not turned), one stack (no blend band).
    estimator->SetAxisAligned(
      mapper->GetSlicingMode() == vtkTextureSliceVolumeMapper::AXIS_ALIGNED);
    estimator->SetStackBlendBand(0.0);
    double view[3];
    EstimatorViewDirection(ren->GetActiveCamera(), item->Volume, item->Image, view);
    if (vtkMath::Norm(view) > 0.0)
    {
      estimator->SetViewDirection(view);
    }
    else
    {
      estimator->ClearViewDirection(); // the eye at the volume's centre
    }
    const int builds = estimator->GetBuildCount();
    if (!estimator->Update())
    {
      vtkErrorWithObjectMacro(mapper,
        "The slice count of input port " << item->Port
                                         << " cannot be chosen: " << this->Errors.Take());
      return false;
    }
    estimated = estimated || estimator->GetBuildCount() != builds;
    chosen = std::min(chosen, FinestEdge(*item) / estimator->GetSlicesPerVoxel());
    worst = std::max(worst, estimator->GetEstimatedError());
  }
  spacing = chosen;
  stats->SetSlicesChosen(true);
  stats->SetSlicesEstimated(estimated);
  stats->SetEstimatedError(worst);
  return true;
}

//------------------------------------------------------------------------------
// Pre-integration: each volume's pre-integrated table for segments of the slice spacing, built
// and uploaded when its transfer function or the spacing changed.
bool MultiVolumePass::UploadPreIntegrated(Frame& f)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  for (const auto& item : f.Volumes)
  {
    Slot& slot = this->Slots[item->Port];
    vtkTransferFunctionAdaptor* adaptor = slot.PreAdaptor;
    adaptor->SetVolumeProperty(item->Volume->GetProperty(), 0);
    adaptor->SetSampleDistance(f.Spacing);
    if (!adaptor->Update())
    {
      vtkErrorWithObjectMacro(mapper,
        "The transfer function of input port "
          << item->Port << " cannot be pre-integrated: " << this->Errors.Take());
      return false;
    }
    vtkTextureObject* table = slot.PreTable;
    if (slot.PreBuild == adaptor->GetBuildCount() && table->GetHandle() &&
      table->GetContext() == f.Window)
    {
      continue;
    }
    const int n = adaptor->GetPreIntegratedTableSize();
    slot.PreBuild = -1;
    if (!UploadTable2D(f.Window, table, n, n, adaptor->GetPreIntegratedTable()))
    {
      vtkErrorWithObjectMacro(
        mapper, "Uploading the pre-integrated table of input port " << item->Port << " failed");
      return false;
    }
    slot.PreBuild = adaptor->GetBuildCount();
    f.Stats->SetTransferFunctionBytesUploaded(f.Stats->GetTransferFunctionBytesUploaded() +
      static_cast<vtkIdType>(n) * n * 4 * static_cast<vtkIdType>(sizeof(float)));
  }
  return true;
}

//------------------------------------------------------------------------------
// Cropping (the mapper's planes and flags) of volume 0 when it is port 0's, in its box
// coordinates (0..1 over its point extent).
void MultiVolumePass::CroppingTerms(Frame& f)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  f.Cropped = mapper->GetCropping() && f.Volumes[0]->Port == 0;
  if (!f.Cropped)
  {
    return;
  }
  vtkImageData* image = f.Volumes[0]->Image;
  int extent[6];
  image->GetExtent(extent);
  double box[6], crop[6], planes[6];
  std::copy(extent, extent + 6, box);
  CroppingInIndex(image, box, mapper->GetCroppingRegionPlanes(), mapper->GetCroppingRegionFlags(),
    crop, planes, f.CropFlags);
  for (int a = 0; a < 3; ++a)
  {
    const double width = box[2 * a + 1] - box[2 * a];
    f.KeptLow[a] = static_cast<float>((crop[2 * a] - box[2 * a]) / width);
    f.KeptHigh[a] = static_cast<float>((crop[2 * a + 1] - box[2 * a]) / width);
    if (f.CropFlags >= 0)
    {
      f.CropLow[a] = static_cast<float>((planes[2 * a] - box[2 * a]) / width);
      f.CropHigh[a] = static_cast<float>((planes[2 * a + 1] - box[2 * a]) / width);
    }
  }
}

//------------------------------------------------------------------------------
// The slice program's cropping terms (its cropping variant): volume 0's box map and planes.
void MultiVolumePass::SetCroppingUniforms(Frame& f, vtkShaderProgram* program)
{
  const float weights[3] = { 1.0f, 3.0f, 9.0f };
  program->SetUniform3f("cropLow", f.CropLow);
  program->SetUniform3f("cropHigh", f.CropHigh);
  program->SetUniform3f("cropWeights", weights);
  program->SetUniformi("cropFlags", f.CropFlags);
  program->SetUniform3f("directionToBox0", f.BoxRows0[0]);
  program->SetUniform3f("directionToBox1", f.BoxRows0[1]);
  program->SetUniform3f("directionToBox2", f.BoxRows0[2]);
  program->SetUniform3f("boxOfOrigin0", f.BoxOfOrigin0);
}

//------------------------------------------------------------------------------
// The encoder whose texels a slot's volume is drawn from: its bricks' or its own.
vtkScalarTextureEncoder* MultiVolumePass::Values(const Slot& slot)
{
  return slot.Bricked ? slot.Bricks->GetEncoder(0) : slot.Encoder.GetPointer();
}

//------------------------------------------------------------------------------
// A slot's map from texel values to its table's coordinate.
void MultiVolumePass::ValueToTable(const Slot& slot, float map[2])
{
  double tScale, tShift;
  slot.Adaptor->GetTextureCoordinateTransform(tScale, tShift);
  map[0] = static_cast<float>(Values(slot)->GetValueScale() * tScale);
  map[1] = static_cast<float>(Values(slot)->GetValueShift() * tScale + tShift);
}

//------------------------------------------------------------------------------
// The slice program's terms: the model -> clip matrix, each volume's texture map, table map and
// unit distance, the camera and the slices.
void MultiVolumePass::SetSliceUniforms(Frame& f, vtkShaderProgram* program)
{
  program->SetUniformMatrix("MCDCMatrix", f.Camera->MCDC);
  program->SetUniformi("constantDepth", 0);
  const float one[3] = { 1.0f, 1.0f, 1.0f }, zero[3] = { 0.0f, 0.0f, 0.0f };
  program->SetUniform3f("boxCoordScale", one);
  program->SetUniform3f("boxCoordShift", zero);
  program->SetUniform3f("texScale", one);
  program->SetUniform3f("texShift", zero);
  program->SetUniformi("numberOfVolumes", static_cast<int>(f.Volumes.size()));
  program->SetUniform4fv(
    "textureRows", 3 * MaxVolumes, reinterpret_cast<float(*)[4]>(f.TextureRows));
  float valueToTables[MaxVolumes][2] = {};
  float units[MaxVolumes] = { 1, 1, 1, 1 };
  for (size_t v = 0; v < f.Volumes.size(); ++v)
  {
    ValueToTable(this->Slots[f.Volumes[v]->Port], valueToTables[v]);
    units[v] =
      static_cast<float>(f.Volumes[v]->Volume->GetProperty()->GetScalarOpacityUnitDistance(0));
  }
  program->SetUniform2fv("valueToTable", MaxVolumes, valueToTables);
  program->SetUniform1fv("unitDistance", MaxVolumes, units);
  if (f.ShaderBlend != SB_COMPOSITE)
  {
    // Each volume's texels normalized over its own finite range, and the average's range there.
    float valueToUnit[MaxVolumes][2] = {}, averageRange[MaxVolumes][2] = {};
    const double* avg = this->Owner->GetAverageIPScalarRange();
    for (size_t v = 0; v < f.Volumes.size(); ++v)
    {
      vtkScalarTextureEncoder* encoder = Values(this->Slots[f.Volumes[v]->Port]);
      const double* range = encoder->GetFiniteRange();
      const double w = range[1] > range[0] ? range[1] - range[0] : 1.0;
      valueToUnit[v][0] = static_cast<float>(encoder->GetValueScale() / w);
      valueToUnit[v][1] = static_cast<float>((encoder->GetValueShift() - range[0]) / w);
      averageRange[v][0] = static_cast<float>(std::max(-1e30, (avg[0] - range[0]) / w));
      averageRange[v][1] = static_cast<float>(std::min(1e30, (avg[1] - range[0]) / w));
    }
    program->SetUniform2fv("valueToUnit", MaxVolumes, valueToUnit);
    program->SetUniform2fv("averageRange", MaxVolumes, averageRange);
  }
  program->SetUniform3f("eyeWC", f.Camera->EyeF);
  program->SetUniform3f("viewDirectionWC", f.Camera->DopF);
  program->SetUniformi("parallelProjection", f.Parallel);
  program->SetUniform3f("sliceNormalWC", f.NormalF);
  program->SetUniformf("sliceSpacing", static_cast<float>(f.Spacing));
  program->SetUniformf("nearPlane", NearPlaneOffset(*f.Camera, f.Normal, f.Centre));
}

//------------------------------------------------------------------------------
// Each volume's map from texel values to its pre-integrated table, and the table's length.
void MultiVolumePass::SetPreIntegrationUniforms(Frame& f, vtkShaderProgram* program)
{
  float valueToPre[MaxVolumes][2] = {};
  for (size_t v = 0; v < f.Volumes.size(); ++v)
  {
    const Slot& slot = this->Slots[f.Volumes[v]->Port];
    double scale, shift;
    slot.PreAdaptor->GetPreIntegratedCoordinateTransform(scale, shift);
    valueToPre[v][0] = static_cast<float>(Values(slot)->GetValueScale() * scale);
    valueToPre[v][1] = static_cast<float>(Values(slot)->GetValueShift() * scale + shift);
  }
  program->SetUniform2fv("valueToPreTable", MaxVolumes, valueToPre);
  program->SetUniformf("preIntegrationLength", static_cast<float>(f.Spacing));
}
}
