#include "vtkTextureSliceMultiVolumePass.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkDualDepthPeelingPass.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMultiVolume.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkPlaneCollection.h"
#include "vtkRenderer.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkShaderProgram.h"
#include "vtkSliceCountEstimator.h"
#include "vtkTextureSliceChordPass.h"
#include "vtkTextureSliceCompositePass.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceHelperErrors.h"
#include "vtkTextureSliceOutputPass.h"
#include "vtkTextureSliceProxyGeometry.h"
#include "vtkTextureSliceRegionPass.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceTables.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkViewAlignedSliceGeometry.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

// The shader, embedded at build time from Rendering/shaders/vtkTextureSliceMultiFS.glsl.
#include "vtkTextureSliceMultiFS.h"

#include <algorithm>

namespace lamina
{
MultiVolumePass::Slot::Slot() = default;
MultiVolumePass::Slot::~Slot() = default;

//------------------------------------------------------------------------------
MultiVolumePass::MultiVolumePass(vtkTextureSliceVolumeMapper* owner, HelperErrors& errors,
  CompositePass& composite, ChordPass& chords, RegionPass& region, OutputPass& output,
  ProxyGeometry& proxy)
  : Owner(owner)
  , Errors(errors)
  , Composite(composite)
  , Chords(chords)
  , RegionOfInterest(region)
  , Output(output)
  , Proxy(proxy)
  , MultiFS(vtkTextureSliceMultiFS)
{
  for (Slot& slot : this->Slots)
  {
    this->Errors.Watch(slot.Encoder);
    this->Errors.Watch(slot.Adaptor);
    this->Errors.Watch(slot.SliceCount);
    this->Errors.Watch(slot.PreAdaptor);
    slot.PreAdaptor->PreIntegrationOn();
  }
}

MultiVolumePass::~MultiVolumePass() = default;

//------------------------------------------------------------------------------
void MultiVolumePass::Release(vtkWindow* window)
{
  for (Slot& slot : this->Slots)
  {
    slot.Texture->ReleaseGraphicsResources(window);
    slot.Table->ReleaseGraphicsResources(window);
    slot.Chord->ReleaseGraphicsResources(window);
    slot.PreTable->ReleaseGraphicsResources(window);
    slot.PreBuild = -1;
    slot.Array = nullptr;
    slot.TableBuild = -1;
  }
  this->ChordFBO->ReleaseGraphicsResources(window);
}

//------------------------------------------------------------------------------
// The mapper's settings several volumes take: composite, maximum, minimum, average or additive
// blending, view-aligned.
bool MultiVolumePass::CheckSettings(vtkMultiVolume* multi)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  if (!multi->IsA("vtkTextureSliceMultiVolume") && !this->WarnedClass)
  {
    this->WarnedClass = true;
    vtkWarningWithObjectMacro(mapper,
      "A plain vtkMultiVolume asks vtkGPUVolumeRayCastMapper for its bounds; use "
      "vtkTextureSliceMultiVolume with this mapper (same API)");
  }
  const int blend = mapper->GetBlendMode();
  if (blend != SB_COMPOSITE && blend != SB_MIP && blend != SB_MINIP && blend != SB_AVERAGE &&
    blend != SB_ADDITIVE)
  {
    vtkErrorWithObjectMacro(mapper,
      "Several volumes are drawn in composite, maximum, minimum, average or additive blending "
      "(not in blend mode "
        << blend << ")");
    return false;
  }
  if (mapper->GetSlicingMode() != vtkTextureSliceVolumeMapper::VIEW_ALIGNED)
  {
    vtkErrorWithObjectMacro(mapper, "Several volumes need the view-aligned slicing mode");
    return false;
  }
  vtkPlaneCollection* planes = mapper->GetClippingPlanes();
  if (planes && planes->GetNumberOfItems() > 8 && !this->WarnedPlanes)
  {
    this->WarnedPlanes = true;
    vtkWarningWithObjectMacro(mapper, << planes->GetNumberOfItems()
                                      << " clipping planes: several volumes are cut by the "
                                         "first 8 only");
  }
  return true;
}

//------------------------------------------------------------------------------
// Every connected input port's image, its vtkVolume, one-component point scalars and matrices.
bool MultiVolumePass::CollectInputs(vtkMultiVolume* multi, Items& items)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  for (int port = 0; port < mapper->GetNumberOfInputPorts(); ++port)
  {
    if (mapper->GetNumberOfInputConnections(port) == 0)
    {
      continue;
    }
    if (vtkAlgorithm* source = mapper->GetInputAlgorithm(port, 0))
    {
      source->Update();
    }
    auto* image = vtkImageData::SafeDownCast(mapper->GetInputDataObject(port, 0));
    if (!image)
    {
      vtkErrorWithObjectMacro(mapper, "Input port " << port << " is not vtkImageData");
      return false;
    }
    vtkVolume* volume = multi->GetVolume(port);
    if (!volume || !volume->GetProperty())
    {
      vtkErrorWithObjectMacro(mapper,
        "Input port " << port << " has no vtkVolume with a property in the "
                      << "vtkMultiVolume (SetVolume(volume, " << port << "))");
      return false;
    }
    auto item = std::unique_ptr<Item>(new Item);
    item->Port = port;
    item->Image = image;
    item->Volume = volume;
    image->GetDimensions(item->Dims);
    if (item->Dims[0] < 2 || item->Dims[1] < 2 || item->Dims[2] < 2)
    {
      vtkErrorWithObjectMacro(mapper,
        "Input port " << port << " (" << item->Dims[0] << " x " << item->Dims[1] << " x "
                      << item->Dims[2] << ") needs at least 2 points along every axis");
      return false;
    }
    int cellFlag = 0;
    item->Scalars = vtkAbstractMapper::GetScalars(image, mapper->GetScalarMode(),
      mapper->GetArrayAccessMode(), mapper->GetArrayId(), mapper->GetArrayName(), cellFlag);
    const vtkIdType points = static_cast<vtkIdType>(item->Dims[0]) * item->Dims[1] * item->Dims[2];
    if (!item->Scalars || cellFlag == 1 || item->Scalars->GetNumberOfComponents() != 1 ||
      item->Scalars->GetNumberOfTuples() != points)
    {
      vtkErrorWithObjectMacro(mapper,
        "Input port " << port << " needs one-component point scalars, one per point"
                      << " (several volumes take no cell data or components yet)");
      return false;
    }
    vtkMatrix4x4::Multiply4x4(
      volume->GetMatrix(), image->GetIndexToPhysicalMatrix(), item->IndexToWorld);
    double linear[3][3];
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        linear[r][c] = item->IndexToWorld->GetElement(r, c);
      }
    }
    vtkMath::Invert3x3(linear, item->Inverse);
    items.push_back(std::move(item));
  }
  if (items.empty())
  {
    vtkErrorWithObjectMacro(mapper, "The vtkMultiVolume's mapper has no input");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
// One port's volume texture, encoded and uploaded when the data changed.
bool MultiVolumePass::UploadVolume(
  vtkOpenGLRenderWindow* win, const Item& item, vtkIdType& uploaded)
{
  Slot& slot = this->Slots[item.Port];
  if (slot.Array == item.Scalars && slot.ArrayMTime == item.Scalars->GetMTime() &&
    slot.Texture->GetHandle() && slot.Texture->GetContext() == win)
  {
    return true;
  }
  slot.Array = nullptr;
  if (!slot.Encoder->Encode(item.Scalars, 0))
  {
    vtkErrorWithObjectMacro(this->Owner,
      "The scalars of input port " << item.Port << " cannot be uploaded: " << this->Errors.Take());
    return false;
  }
  slot.Texture->ReleaseGraphicsResources(win);
  if (!Upload3D(win, slot.Texture, slot.Encoder->GetFormat(), 1, item.Dims,
        slot.Encoder->GetTexels().data()))
  {
    vtkErrorWithObjectMacro(
      this->Owner, "Uploading the volume of input port " << item.Port << " failed");
    return false;
  }
  slot.Array = item.Scalars;
  slot.ArrayMTime = item.Scalars->GetMTime();
  uploaded += static_cast<vtkIdType>(slot.Encoder->GetTexels().size());
  return true;
}

//------------------------------------------------------------------------------
// Textures and tables (uploaded when the data or the transfer function changed); the finest
// voxel edge of them all.
bool MultiVolumePass::Upload(vtkOpenGLRenderWindow* win, const Items& items,
  vtkTextureSliceRenderStatistics* stats, double& minEdge)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
  long long textureBytes = 0;
  vtkIdType uploaded = 0;
  minEdge = VTK_DOUBLE_MAX;
  for (const auto& item : items)
  {
    Slot& slot = this->Slots[item->Port];
    textureBytes += static_cast<long long>(item->Scalars->GetNumberOfTuples()) *
      vtkScalarTextureEncoder::BytesPerTexelForType(item->Scalars->GetDataType());
    const vtkIdType budget = mapper->GetMaxMemoryInBytes();
    if (item->Dims[0] > maxSize || item->Dims[1] > maxSize || item->Dims[2] > maxSize ||
      textureBytes > budget)
    {
      vtkErrorWithObjectMacro(mapper,
        "Input port " << item->Port << " (" << item->Dims[0] << " x " << item->Dims[1] << " x "
                      << item->Dims[2] << ") does not fit "
                      << (textureBytes > budget ? "MaxMemoryInBytes beside the other volumes"
                                                : "one 3D texture")
                      << " (several volumes are not bricked yet)");
      return false;
    }
    if (!this->UploadVolume(win, *item, uploaded))
    {
      return false;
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
    for (int a = 0; a < 3; ++a)
    {
      minEdge = std::min(minEdge, ColumnNorm(item->IndexToWorld, a));
    }
  }
  stats->SetVolumeBytesUploaded(uploaded);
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
    estimator->SetAxisAligned(false);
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
    double edge = VTK_DOUBLE_MAX;
    for (int a = 0; a < 3; ++a)
    {
      edge = std::min(edge, ColumnNorm(item->IndexToWorld, a));
    }
    chosen = std::min(chosen, edge / estimator->GetSlicesPerVoxel());
    worst = std::max(worst, estimator->GetEstimatedError());
  }
  spacing = chosen;
  stats->SetSlicesChosen(true);
  stats->SetSlicesEstimated(estimated);
  stats->SetEstimatedError(worst);
  return true;
}

//------------------------------------------------------------------------------
// The world box around every volume, its centre the model origin; the slices. Returns a
// SliceResults.
int MultiVolumePass::Slice(vtkRenderer* ren, double minEdge, Frame& f)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  double world[6] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (const auto& item : f.Volumes)
  {
    int extent[6];
    item->Image->GetExtent(extent);
    for (int corner = 0; corner < 8; ++corner)
    {
      const double p[4] = { static_cast<double>(extent[corner & 1 ? 1 : 0]),
        static_cast<double>(extent[corner & 2 ? 3 : 2]),
        static_cast<double>(extent[corner & 4 ? 5 : 4]), 1.0 };
      double w[4];
      item->IndexToWorld->MultiplyPoint(p, w);
      for (int a = 0; a < 3; ++a)
      {
        world[2 * a] = std::min(world[2 * a], w[a]);
        world[2 * a + 1] = std::max(world[2 * a + 1], w[a]);
      }
    }
  }
  double spacing =
    minEdge / (mapper->GetSlicesPerVoxel() > 0.0 ? mapper->GetSlicesPerVoxel() : 1.0);
  if (!this->ChooseSpacing(ren, f, spacing))
  {
    return SLICES_FAILED;
  }
  const double slicesPerVoxel = minEdge / spacing;
  f.Spacing = spacing;
  for (int a = 0; a < 3; ++a)
  {
    f.Centre[a] = 0.5 * (world[2 * a] + world[2 * a + 1]);
  }
  vtkViewAlignedSliceGeometry* geometry = this->Proxy.GetViewAligned();
  vtkNew<vtkMatrix4x4> identity;
  geometry->SetBoxToWorldMatrix(identity);
  geometry->SetCamera(ren->GetActiveCamera());
  geometry->SetSliceSpacing(spacing);
  geometry->SetClippingPlanes(nullptr);
  geometry->SetCropping(false);
  const double grown[6] = { world[0] - spacing, world[1] + spacing, world[2] - spacing,
    world[3] + spacing, world[4] - spacing, world[5] + spacing };
  geometry->SetBoxBounds(grown);
  if (!geometry->Update())
  {
    vtkErrorWithObjectMacro(
      mapper, "The slice geometry could not be built: " << this->Errors.Take());
    return SLICES_FAILED;
  }
  vtkTextureSliceRenderStatistics* stats = f.Stats;
  stats->SetSliceSpacing(spacing);
  stats->SetSlicesPerVoxel(slicesPerVoxel);
  stats->SetNumberOfVolumes(static_cast<int>(f.Volumes.size()));
  if (geometry->GetNumberOfTriangles() == 0)
  {
    return SLICES_NONE;
  }
  std::vector<float> boxCoords; // each volume maps positions to its own texture
  geometry->ExpandTriangles(f.Positions, boxCoords, f.Centre);
  geometry->GetSliceNormal(f.Normal);
  for (int a = 0; a < 3; ++a)
  {
    f.NormalF[a] = static_cast<float>(f.Normal[a]);
  }
  return SLICES_READY;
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
// Each volume's chord (its box through its own matrix) into its chord target, and its map from
// model positions to texture coordinates.
bool MultiVolumePass::DrawChords(Frame& f, int segment)
{
  vtkOpenGLRenderWindow* win = f.Window;
  for (size_t v = 0; v < f.Volumes.size(); ++v)
  {
    const Item& item = *f.Volumes[v];
    int extent[6];
    item.Image->GetExtent(extent);
    double width3[3], origin[3];
    {
      // The model origin (the world centre) in this volume's index coordinates.
      vtkNew<vtkMatrix4x4> worldToIndex;
      vtkMatrix4x4::Invert(item.IndexToWorld, worldToIndex);
      const double c4[4] = { f.Centre[0], f.Centre[1], f.Centre[2], 1.0 };
      double i4[4];
      worldToIndex->MultiplyPoint(c4, i4);
      std::copy(i4, i4 + 3, origin);
    }
    float rows[3][3], boxOfOrigin[3];
    for (int r = 0; r < 3; ++r)
    {
      width3[r] = extent[2 * r + 1] - extent[2 * r];
      boxOfOrigin[r] = static_cast<float>((origin[r] - extent[2 * r]) / width3[r]);
      for (int c = 0; c < 3; ++c)
      {
        rows[r][c] = static_cast<float>(item.Inverse[r][c] / width3[r]);
      }
      // Texture coordinate r = (index - extent low + 1/2) / points: index = origin + inverse * p.
      const double points = item.Dims[r];
      float* row = f.TextureRows + 4 * (3 * v + r);
      for (int c = 0; c < 3; ++c)
      {
        row[c] = static_cast<float>(item.Inverse[r][c] / points);
      }
      row[3] = static_cast<float>((origin[r] - extent[2 * r] + 0.5) / points);
    }
    this->ChordFBO->SetContext(win);
    this->ChordFBO->Bind(GL_FRAMEBUFFER);
    this->ChordFBO->AddColorAttachment(0, this->Slots[item.Port].Chord);
    this->ChordFBO->ActivateDrawBuffer(0);
    if (this->ChordFBO->CheckFrameBufferStatus(GL_FRAMEBUFFER) == 0)
    {
      return false;
    }
    vtkShaderProgram* chords = this->Chords.Begin(win, *f.Camera, f.UseDepth, f.Peeling,
      f.PeelStage, f.Segments == 2 ? segment : 0, f.Multi, f.Width, f.Height, f.ShaderPlanes);
    if (!chords)
    {
      return false;
    }
    const int xyz[3] = { 0, 1, 2 };
    SetSliceFrameUniforms(chords, rows, xyz, f.NormalF, f.Camera->EyeF, f.Camera->DopF, f.Parallel);
    const float low[3] = { 0.0f, 0.0f, 0.0f }, high[3] = { 1.0f, 1.0f, 1.0f };
    const bool cut = v == 0 && f.Cropped; // the kept box of volume 0
    SetChordBoxUniforms(chords, boxOfOrigin, cut ? f.KeptLow : low, cut ? f.KeptHigh : high,
      f.ShaderPlanes, f.Planes);
    if (v == 0)
    {
      std::copy(&rows[0][0], &rows[0][0] + 9, &f.BoxRows0[0][0]);
      std::copy(boxOfOrigin, boxOfOrigin + 3, f.BoxOfOrigin0);
    }
    this->Chords.End();
  }
  return true;
}

//------------------------------------------------------------------------------
// A slot's map from texel values to its table's coordinate.
void MultiVolumePass::ValueToTable(const Slot& slot, float map[2])
{
  double tScale, tShift;
  slot.Adaptor->GetTextureCoordinateTransform(tScale, tShift);
  map[0] = static_cast<float>(slot.Encoder->GetValueScale() * tScale);
  map[1] = static_cast<float>(slot.Encoder->GetValueShift() * tScale + tShift);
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
      vtkScalarTextureEncoder* encoder = this->Slots[f.Volumes[v]->Port].Encoder;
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
    valueToPre[v][0] = static_cast<float>(slot.Encoder->GetValueScale() * scale);
    valueToPre[v][1] = static_cast<float>(slot.Encoder->GetValueShift() * scale + shift);
  }
  program->SetUniform2fv("valueToPreTable", MaxVolumes, valueToPre);
  program->SetUniformf("preIntegrationLength", static_cast<float>(f.Spacing));
}

//------------------------------------------------------------------------------
// The accumulation target cleared and its blending set: composite OVER (premultiplied, back to
// front); the other blend modes a second target beside it (the second accumulation texture: the
// volumes' coverage or lengths), both MAX-blended (mip, minip, from the lowest float) or summed.
void MultiVolumePass::BeginBlending(Frame& f)
{
  vtkOpenGLState* state = f.Window->GetState();
  vtkOpenGLFramebufferObject* target = this->Composite.GetAccumulationFBO();
  target->Bind(GL_FRAMEBUFFER);
  state->vtkglEnable(GL_BLEND);
  if (f.ShaderBlend == SB_COMPOSITE)
  {
    target->ActivateDrawBuffer(0);
    state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
    state->vtkglBlendEquation(GL_FUNC_ADD);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    return;
  }
  target->AddColorAttachment(1, this->Composite.GetAccumulation(1));
  target->ActivateDrawBuffers(2);
  const bool extreme = f.ShaderBlend == SB_MIP || f.ShaderBlend == SB_MINIP;
  const float lowest = -1e30f, none[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
  const float start[4] = { lowest, lowest, lowest, lowest };
  glClearBufferfv(GL_COLOR, 0, extreme ? start : none);
  glClearBufferfv(GL_COLOR, 1, none);
  state->vtkglBlendEquation(extreme ? GL_MAX : GL_FUNC_ADD);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
}

// The second target detached again (the accumulation FBO draws to one target elsewhere).
void MultiVolumePass::EndBlending(Frame& f)
{
  if (f.ShaderBlend == SB_COMPOSITE)
  {
    return;
  }
  vtkOpenGLFramebufferObject* target = this->Composite.GetAccumulationFBO();
  target->ActivateDrawBuffer(0);
  target->RemoveColorAttachment(1);
}

//------------------------------------------------------------------------------
// The slices, back to front, into the accumulation target(s) (BeginBlending); volume v on its
// own units (the samplers of absent volumes share volume 0's).
bool MultiVolumePass::DrawSlices(Frame& f)
{
  vtkOpenGLRenderWindow* win = f.Window;
  const int variant = (f.Region ? VARIANT_REGION_OF_INTEREST : 0) |
    (f.CropFlags >= 0 ? VARIANT_CROPPING : 0) | (f.PreIntegrate ? VARIANT_PREINTEGRATION : 0) |
    BlendVariant(f.ShaderBlend);
  vtkShaderProgram* program = win->GetShaderCache()->ReadyShaderProgram(
    this->Composite.GetSliceVS().Get(0).c_str(), this->MultiFS.Get(variant).c_str(), "");
  if (!program)
  {
    return false;
  }
  this->BeginBlending(f);
  this->SetSliceUniforms(f, program);
  if (f.CropFlags >= 0)
  {
    this->SetCroppingUniforms(f, program);
  }
  const char* volumes[4] = { "volume0", "volume1", "volume2", "volume3" };
  const char* tables[4] = { "transferFunction", "transferFunction1", "transferFunction2",
    "transferFunction3" };
  const char* chordNames[4] = { "chords0", "chords1", "chords2", "chords3" };
  const char* preTables[4] = { "preIntegrated0", "preIntegrated1", "preIntegrated2",
    "preIntegrated3" };
  for (const auto& item : f.Volumes)
  {
    Slot& slot = this->Slots[item->Port];
    if (f.PreIntegrate)
    {
      slot.PreTable->Activate();
    }
    slot.Texture->Activate();
    const GLint filter = TextureFilter(item->Volume->GetProperty());
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
    slot.Table->Activate();
    slot.Chord->Activate();
  }
  for (int v = 0; v < MaxVolumes; ++v)
  {
    const Slot& slot =
      this->Slots[f.Volumes[static_cast<size_t>(v) < f.Volumes.size() ? v : 0]->Port];
    program->SetUniformi(volumes[v], slot.Texture->GetTextureUnit());
    program->SetUniformi(tables[v], slot.Table->GetTextureUnit());
    program->SetUniformi(chordNames[v], slot.Chord->GetTextureUnit());
    if (f.PreIntegrate)
    {
      program->SetUniformi(preTables[v], slot.PreTable->GetTextureUnit());
    }
  }
  if (f.PreIntegrate)
  {
    this->SetPreIntegrationUniforms(f, program);
  }
  if (f.Region)
  {
    this->RegionOfInterest.Activate(program, f.RegionLayers);
  }
  vtkOpenGLVertexArrayObject* vao = this->Composite.GetVAO();
  this->Composite.ProgramInUse(program);
  vao->Bind();
  this->Composite.GetPositionVBO()->Upload(f.Positions, vtkOpenGLBufferObject::ArrayBuffer);
  vao->AddAttributeArray(program, this->Composite.GetPositionVBO(), "vertexMC", 0,
    3 * sizeof(float), VTK_FLOAT, 3, false);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(f.Positions.size() / 3));
  vao->Release();
  this->EndBlending(f);
  for (const auto& item : f.Volumes)
  {
    this->Slots[item->Port].Texture->Deactivate();
    this->Slots[item->Port].Table->Deactivate();
    this->Slots[item->Port].Chord->Deactivate();
    if (f.PreIntegrate)
    {
      this->Slots[item->Port].PreTable->Deactivate();
    }
  }
  if (f.Region)
  {
    this->RegionOfInterest.Deactivate();
  }
  f.Stats->SetSlicesDrawn(this->Proxy.GetViewAligned()->GetNumberOfSlices());
  f.Stats->SetPolygonsDrawn(this->Proxy.GetViewAligned()->GetNumberOfSlices());
  f.Stats->SetVerticesDrawn(static_cast<vtkIdType>(f.Positions.size() / 3));
  return true;
}

//------------------------------------------------------------------------------
void MultiVolumePass::Render(
  vtkRenderer* ren, vtkMultiVolume* multi, vtkTextureSliceRenderStatistics* stats)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!win)
  {
    vtkErrorWithObjectMacro(mapper, "Render needs an OpenGL render window");
    return;
  }
  Frame f;
  f.Window = win;
  f.Multi = multi;
  f.Stats = stats;
  f.ShaderBlend = mapper->GetBlendMode();
  f.PreIntegrate = mapper->GetPreIntegration() && f.ShaderBlend == SB_COMPOSITE;
  double minEdge = VTK_DOUBLE_MAX;
  if (!this->CheckSettings(multi))
  {
    return;
  }
  // A region of interest cuts the volume of port 0.
  if (!this->RegionOfInterest.Update())
  {
    vtkErrorWithObjectMacro(
      mapper, "The region of interest cannot be used: " << this->Errors.Take());
    return;
  }
  if (!this->CollectInputs(multi, f.Volumes) || !this->Upload(win, f.Volumes, stats, minEdge))
  {
    return;
  }
  const int slices = this->Slice(ren, minEdge, f);
  if (slices == SLICES_READY && f.PreIntegrate && !this->UploadPreIntegrated(f))
  {
    return;
  }
  if (slices != SLICES_READY)
  {
    if (slices == SLICES_NONE)
    {
      stats->SetRendered(true);
      this->Output.EmptyResults(ren, false, mapper->GetKeepFloatResult());
    }
    return;
  }
  int originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&f.Width, &f.Height, &originX, &originY);
  if (f.Width < 1 || f.Height < 1)
  {
    return;
  }
  vtkOpenGLState* state = win->GetState();
  FrameStateGuard stateGuard(state);
  // Under dual depth peeling, as for one volume (see vtkTextureSliceCompositePass).
  vtkDualDepthPeelingPass* peeling = FindPeelingPass(multi);
  f.Peeling = peeling;
  f.PeelStage = PeelingStage(peeling);
  f.Segments = f.PeelStage == 1 || f.PeelStage == 2 ? 2 : 1;
  f.UseDepth =
    this->Chords.CaptureSceneDepth(win, f.Width, f.Height, originX, originY, f.PeelStage != 0);
  vtkCamera* camera = ren->GetActiveCamera();
  const CameraTerms cam(ren, camera, f.Centre);
  f.Camera = &cam;
  f.ShaderPlanes = ShaderClipPlanes(mapper->GetClippingPlanes(), f.Centre, f.Planes);
  this->CroppingTerms(f);
  f.Parallel = camera->GetParallelProjection() ? 1 : 0;
  BeginSlicingState(state);
  bool ok =
    this->Composite.PrepareTargets(win, f.Width, f.Height, f.ShaderBlend != SB_COMPOSITE, false);
  for (const auto& item : f.Volumes)
  {
    ok = ok && AllocateTarget(win, this->Slots[item->Port].Chord, f.Width, f.Height);
  }
  ok = ok && this->Chords.Prepare(win, f.Width, f.Height, false);
  // The region of interest's crossings (volume 0's), as in one volume's frames: once, whatever
  // the segments (the chord passes do not touch them).
  f.Region = this->RegionOfInterest.GetRegion() != nullptr && f.Volumes[0]->Port == 0;
  if (ok && f.Region)
  {
    vtkMatrix4x4* propMatrix = f.Volumes[0]->Volume->GetMatrix();
    const bool eyeInside = !f.Parallel && this->RegionOfInterest.EyeInside(propMatrix, cam.Eye);
    this->Composite.GetVAO()->Release();
    f.RegionLayers = this->RegionOfInterest.Peel(win, propMatrix, f.Centre, cam.MCDC, f.Normal,
      cam.EyeModel, cam.Dop, f.Parallel != 0, eyeInside, f.Width, f.Height);
    ok = f.RegionLayers >= 0;
    stats->SetRegionLayers(std::max(f.RegionLayers, 0));
  }
  // Every segment of the rays (one, or under depth peeling two): each volume's chord, the
  // slices.
  const float zeros[2] = { 0.0f, 0.0f };
  ResolveTerms resolve;
  resolve.ShaderBlend = f.ShaderBlend;
  resolve.Table = this->Slots[f.Volumes[0]->Port].Table;
  resolve.ValueToTable = zeros;
  if (f.ShaderBlend != SB_COMPOSITE)
  {
    resolve.Volumes = static_cast<int>(f.Volumes.size());
    resolve.Lengths = this->Composite.GetAccumulation(1);
    for (size_t v = 0; v < f.Volumes.size(); ++v)
    {
      const Slot& slot = this->Slots[f.Volumes[v]->Port];
      resolve.Tables[v] = slot.Table;
      ValueToTable(slot, resolve.ValueToTables[v]);
    }
  }
  resolve.Accumulation = resolve.Accumulation2 = this->Composite.GetAccumulation(0);
  resolve.Width = f.Width;
  resolve.Height = f.Height;
  resolve.KeepFloat = mapper->GetKeepFloatResult();
  for (int segment = 0; segment < f.Segments && ok; ++segment)
  {
    ok = this->DrawChords(f, segment) && this->DrawSlices(f);
    if (peeling)
    {
      ok = ok && this->Output.ResolveSegment(win, resolve, segment);
    }
  }
  ok = this->Output.Finish(
    win, resolve, peeling, multi, f.PeelStage, f.Segments, originX, originY, ok);
  stats->SetPeelingStage(f.PeelStage);
  if (!ok)
  {
    vtkErrorWithObjectMacro(mapper,
      "The slicing passes of several volumes could not be set up (float target or shaders "
      "failed)");
    return;
  }
  stats->SetRendered(true);
}
}
