#include "vtkTextureSliceVolumeMapper.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDualDepthPeelingPass.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiVolume.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderPass.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkRegionOfInterestSurface.h"
#include "vtkRenderer.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkShaderProgram.h"
#include "vtkSliceCountEstimator.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceBrickCache.h"
#include "vtkTextureSliceChordPass.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceHelperErrors.h"
#include "vtkTextureSliceOutputPass.h"
#include "vtkTextureSliceProxyGeometry.h"
#include "vtkTextureSliceRegionPass.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceShaders.h"
#include "vtkTextureSliceShading.h"
#include "vtkTextureSliceTables.h"
#include "vtkTextureSliceTerminationPass.h"
#include "vtkTextureSliceVolumeInput.h"
#include "vtkTextureUnitManager.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkViewAlignedSliceGeometry.h"
#include "vtkVolume.h"
#include "vtkVolumeBrickLayout.h"
#include "vtkVolumeProperty.h"
#include "vtkWeakPointer.h"
#include "vtk_glew.h"

// The shaders, embedded at build time from Rendering/shaders/*.glsl.
#include "vtkTextureSliceFS.h"
#include "vtkTextureSliceMultiFS.h"
#include "vtkTextureSliceResolveVS.h"
#include "vtkTextureSliceVS.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkTextureSliceVolumeMapper);

using namespace lamina;

struct vtkTextureSliceVolumeMapper::Internals
{
  vtkNew<vtkTextureSliceRenderStatistics> Statistics;
  vtkNew<vtkTextureObject> IsoDepthTexture; // the accumulation's second target (isosurfaces)

  vtkNew<vtkTextureObject> AccumulationTexture;
  vtkNew<vtkOpenGLFramebufferObject> AccumulationFBO;
  vtkNew<vtkTextureObject> AccumulationTexture2; // the second stack's, near a stack switch
  vtkNew<vtkOpenGLFramebufferObject> AccumulationFBO2;
  vtkNew<vtkOpenGLBufferObject> PositionVBO;
  vtkNew<vtkOpenGLBufferObject> BoxCoordVBO;
  vtkNew<vtkOpenGLBufferObject> PlanesVBO;
  vtkNew<vtkOpenGLBufferObject> RegionLowVBO;  // view-aligned: each vertex's region, low and
  vtkNew<vtkOpenGLBufferObject> RegionHighVBO; // high corners in box coordinates
  vtkNew<vtkOpenGLVertexArrayObject> VAO;
  vtkShaderProgram* LastSliceProgram = nullptr;
  // The slice shaders' variants (see ShaderVariant), made on first use.
  ShaderSources SliceFS{ vtkTextureSliceFS }, SliceVS{ vtkTextureSliceVS },
    MultiFS{ vtkTextureSliceMultiFS };
  unsigned int TimerQuery = 0;
  // The window the GL objects above live in. Weak: a window deleted before the mapper (ParaView
  // deletes its views before their representations) takes its objects with it, and the mapper
  // must not make a dead context current.
  vtkWeakPointer<vtkOpenGLRenderWindow> Context;

  bool WarnedPlanes = false;
  bool WarnedGradients = false;
  bool WarnedStackBudget = false;
  // Early termination and occlusion queries (view-aligned front-to-back composite).
  TerminationPass Termination;
  // Several volumes (vtkMultiVolume): per input port its encoder, adaptor, 3D texture, table and
  // chord target (none shared with the one-volume path).
  struct MultiSlot
  {
    vtkNew<vtkScalarTextureEncoder> Encoder;
    vtkNew<vtkTransferFunctionAdaptor> Adaptor;
    vtkNew<vtkTextureObject> Texture;
    vtkNew<vtkTextureObject> Table;
    vtkNew<vtkTextureObject> Chord;
    vtkDataArray* Array = nullptr; // what Texture was made from
    vtkMTimeType ArrayMTime = 0;
    int TableBuild = -1; // the adaptor build Table holds
  };
  static constexpr int MaxVolumes = 4;
  MultiSlot Multi[MaxVolumes];
  vtkNew<vtkOpenGLFramebufferObject> MultiChordFBO;
  bool WarnedMultiVolumeClass = false;
  bool WarnedMultiUnsupported = false;
  bool WarnedMultiSliceCount = false;
  // Interaction: this frame's slice-count factor, and the GPU time a full-quality frame took
  // (estimated from the last measured frame, time proportional to the slices).
  double Reduction = 1.0;
  double FullFrameSeconds = -1.0;
  // SetSlicesPerVoxel(0): the estimator's choice; the still frame's slices per voxel either way.
  vtkNew<vtkSliceCountEstimator> SliceCount;
  double StillSlicesPerVoxel = 1.0;
  bool WarnedPreIntegration = false;

  // The helpers' errors, for the mapper's own (see HelperErrors).
  HelperErrors Errors;
  // The one-volume path's volume on the GPU, and its transfer-function tables.
  VolumeInput Volume;
  TransferTables Tables;
  // The slices and stacks (the several-volume pass slices with its view-aligned slicer too).
  ProxyGeometry Proxy;
  // The scene depth and the chords.
  ChordPass Chords;
  // The resolve, the float and depth results, the depth-peeling segments.
  OutputPass Output;
  // The region of interest and its crossings.
  RegionPass RegionOfInterest;

  explicit Internals(vtkTextureSliceVolumeMapper* owner)
    : Volume(owner, Errors)
    , Tables(owner, Errors)
    , Proxy(owner, Errors)
    , Chords(owner)
    , Output(owner)
    , RegionOfInterest(owner, Errors)
  {
    this->Errors.Watch(this->SliceCount);
    for (MultiSlot& slot : this->Multi)
    {
      this->Errors.Watch(slot.Encoder);
      this->Errors.Watch(slot.Adaptor);
    }
  }

  void Release(vtkWindow* window)
  {
    this->Volume.Release(window, this->Context != nullptr);
    this->Tables.Release(window);
    this->Chords.Release(window);
    this->IsoDepthTexture->ReleaseGraphicsResources(window);
    this->AccumulationTexture->ReleaseGraphicsResources(window);
    this->AccumulationFBO->ReleaseGraphicsResources(window);
    this->AccumulationTexture2->ReleaseGraphicsResources(window);
    this->AccumulationFBO2->ReleaseGraphicsResources(window);
    this->Termination.Release(window);
    this->PositionVBO->ReleaseGraphicsResources();
    this->BoxCoordVBO->ReleaseGraphicsResources();
    this->PlanesVBO->ReleaseGraphicsResources();
    this->RegionLowVBO->ReleaseGraphicsResources();
    this->RegionHighVBO->ReleaseGraphicsResources();
    this->VAO->ReleaseGraphicsResources();
    if (this->TimerQuery)
    {
      glDeleteQueries(1, &this->TimerQuery);
      this->TimerQuery = 0;
    }
    this->RegionOfInterest.Release(window);
    for (MultiSlot& slot : this->Multi)
    {
      slot.Texture->ReleaseGraphicsResources(window);
      slot.Table->ReleaseGraphicsResources(window);
      slot.Chord->ReleaseGraphicsResources(window);
      slot.Array = nullptr;
      slot.TableBuild = -1;
    }
    this->MultiChordFBO->ReleaseGraphicsResources(window);
    this->Output.Release(window);
    this->LastSliceProgram = nullptr;
    this->Context = nullptr;
  }
};

//------------------------------------------------------------------------------
vtkTextureSliceVolumeMapper::vtkTextureSliceVolumeMapper()
  : Internal(new Internals(this))
{
  // Port 0 is the volume; ports 1..3 the further volumes of a vtkMultiVolume (VTK's convention,
  // as vtkGPUVolumeRayCastMapper's).
  this->SetNumberOfInputPorts(Internals::MaxVolumes);
}

void vtkTextureSliceVolumeMapper::SetInputData(int port, vtkImageData* image)
{
  this->SetInputDataObject(port, image);
}

int vtkTextureSliceVolumeMapper::FillInputPortInformation(int port, vtkInformation* info)
{
  const int ok = this->Superclass::FillInputPortInformation(port, info);
  if (port > 0)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return ok;
}

//------------------------------------------------------------------------------
vtkTextureSliceVolumeMapper::~vtkTextureSliceVolumeMapper()
{
  if (this->Internal->Context)
  {
    this->ReleaseGraphicsResources(this->Internal->Context);
  }
}

//------------------------------------------------------------------------------
vtkTextureSliceRenderStatistics* vtkTextureSliceVolumeMapper::GetLastRenderStatistics()
{
  return this->Internal->Statistics;
}

//------------------------------------------------------------------------------
void vtkTextureSliceVolumeMapper::SetRegionOfInterest(vtkDataSet* region)
{
  if (this->Internal->RegionOfInterest.GetRegion() != region)
  {
    this->Internal->RegionOfInterest.SetRegion(region);
    this->Modified();
  }
}

vtkDataSet* vtkTextureSliceVolumeMapper::GetRegionOfInterest()
{
  return this->Internal->RegionOfInterest.GetRegion();
}

vtkMTimeType vtkTextureSliceVolumeMapper::GetMTime()
{
  const vtkMTimeType own = this->Superclass::GetMTime();
  vtkDataSet* region = this->Internal->RegionOfInterest.GetRegion();
  return region ? std::max(own, region->GetMTime()) : own;
}

vtkImageData* vtkTextureSliceVolumeMapper::GetFloatResult()
{
  return this->Internal->Output.GetFloatResult();
}

//------------------------------------------------------------------------------
vtkImageData* vtkTextureSliceVolumeMapper::GetDepthResult()
{
  return this->Internal->Output.GetDepthResult();
}

//------------------------------------------------------------------------------
void vtkTextureSliceVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Internal->Context)
  {
    this->Internal->Context->MakeCurrent();
  }
  this->Internal->Release(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

//------------------------------------------------------------------------------
// What both modes share: the index-to-world matrix, the box in index coordinates, the inverse
// directions, the kept (cropped) box and the model origin. Returns false for a point-data volume
// one sample thick (it encloses nothing, as for VTK's ray casters).
bool vtkTextureSliceVolumeMapper::PrepareFrame(
  vtkVolume* vol, vtkImageData* input, const int dims[3], SliceFrame& f)
{
  vtkMatrix4x4* indexToWorld = f.IndexToWorld;
  vtkMatrix4x4::Multiply4x4(vol->GetMatrix(), input->GetIndexToPhysicalMatrix(), indexToWorld);
  f.PropMatrix->DeepCopy(vol->GetMatrix());
  int extent[6];
  input->GetExtent(extent);
  double minEdge = std::numeric_limits<double>::max();
  for (int a = 0; a < 3; ++a)
  {
    if (dims[a] > 1)
    {
      minEdge = std::min(minEdge, ColumnNorm(indexToWorld, a));
    }
  }
  if (minEdge == std::numeric_limits<double>::max())
  {
    minEdge = ColumnNorm(indexToWorld, 0);
  }
  const double slicesPerVoxel = this->Internal->StillSlicesPerVoxel * this->Internal->Reduction;
  f.Spacing = minEdge / slicesPerVoxel;
  double* box = f.Box;
  for (int i = 0; i < 6; ++i)
  {
    box[i] = static_cast<double>(extent[i]);
  }
  if (box[0] == box[1] || box[2] == box[3] || box[4] == box[5])
  {
    return false;
  }
  // World directions to index coordinates: the inverse of index-to-world's linear part.
  double linear[3][3];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      linear[r][c] = indexToWorld->GetElement(r, c);
    }
  }
  vtkMath::Invert3x3(linear, f.Inverse);
  f.NumberOfPlanes = this->ClippingPlanes ? this->ClippingPlanes->GetNumberOfItems() : 0;
  double* crop = f.Crop;
  std::copy(box, box + 6, crop);
  if (this->Cropping)
  {
    // VTK's cropping planes are in the data's physical coordinates: take them to index space
    // (exact for axis-aligned direction matrices, the bounding sub-box otherwise).
    const double* p = this->CroppingRegionPlanes;
    double lo[3] = { p[0], p[2], p[4] }, hi[3] = { p[1], p[3], p[5] };
    double ilo[3], ihi[3];
    input->TransformPhysicalPointToContinuousIndex(lo, ilo);
    input->TransformPhysicalPointToContinuousIndex(hi, ihi);
    for (int a = 0; a < 3; ++a)
    {
      crop[2 * a] = std::max(box[2 * a], std::min(ilo[a], ihi[a]));
      crop[2 * a + 1] = std::min(box[2 * a + 1], std::max(ilo[a], ihi[a]));
    }
  }
  f.Cropped = this->Cropping != 0;
  f.Region = this->Internal->RegionOfInterest.GetRegion() != nullptr;
  if (f.Region)
  {
    // Only the region's bounds are sliced (its corners in index space; the shaders clamp every
    // slab to the region itself). A region beside the volume draws nothing.
    const double* b = this->Internal->RegionOfInterest.GetBounds();
    double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
    double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
    for (int corner = 0; corner < 8; ++corner)
    {
      double p[3] = { b[corner & 1 ? 1 : 0], b[corner & 2 ? 3 : 2], b[corner & 4 ? 5 : 4] }, ip[3];
      input->TransformPhysicalPointToContinuousIndex(p, ip);
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], ip[a]);
        hi[a] = std::max(hi[a], ip[a]);
      }
    }
    for (int a = 0; a < 3; ++a)
    {
      crop[2 * a] = std::max(crop[2 * a], lo[a]);
      crop[2 * a + 1] = std::min(crop[2 * a + 1], hi[a]);
      if (!(crop[2 * a] < crop[2 * a + 1]))
      {
        return false;
      }
    }
    f.Cropped = true;
  }
  // Vertices relative to the box centre keep float precision far from the world origin; the
  // shift goes into the matrix (in double).
  const double mid[4] = { 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.5 * (box[4] + box[5]),
    1.0 };
  double c4[4];
  indexToWorld->MultiplyPoint(mid, c4);
  std::copy(c4, c4 + 3, f.Centre);
  return true;
}

//------------------------------------------------------------------------------
// The factor this frame's slice count is multiplied by. VTK's interactors raise the window's
// DesiredUpdateRate while the user interacts (vtkRenderWindowInteractor: 15 frames a second) and
// drop it to the StillUpdateRate when done; the renderer allocates each prop its share of
// 1 / rate. An interactive frame (under a second allocated) draws fewer slices: the allocation
// over the GPU time a full-quality frame took (measured by the GL_TIME_ELAPSED query, scaled to
// full quality), at least 1/16. A still frame draws every slice.
double vtkTextureSliceVolumeMapper::InteractiveReduction(vtkVolume* vol)
{
  Internals& in = *this->Internal;
  const double allocated = vol->GetAllocatedRenderTime();
  if (!this->AutoAdjustSlices || !(allocated < 1.0) || !(in.FullFrameSeconds > 0.0))
  {
    return 1.0;
  }
  return std::max(1.0 / 16.0, std::min(1.0, allocated / in.FullFrameSeconds));
}

//------------------------------------------------------------------------------
void vtkTextureSliceVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  Internals& in = *this->Internal;
  vtkTextureSliceRenderStatistics* stats = in.Statistics;
  stats->Reset();
  in.Output.ClearResults();

  if (auto* multi = vtkMultiVolume::SafeDownCast(vol))
  {
    this->RenderMultiVolume(ren, multi);
    return;
  }
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  vtkVolumeProperty* property = vol ? vol->GetProperty() : nullptr;
  if (!win || !property)
  {
    vtkErrorMacro("Render needs an OpenGL render window and a volume with a property");
    return;
  }
  int shaderBlend = SB_COMPOSITE;
  switch (this->BlendMode)
  {
    case COMPOSITE_BLEND:
      shaderBlend = SB_COMPOSITE;
      break;
    case MAXIMUM_INTENSITY_BLEND:
      shaderBlend = SB_MIP;
      break;
    case MINIMUM_INTENSITY_BLEND:
      shaderBlend = SB_MINIP;
      break;
    case ADDITIVE_BLEND:
      shaderBlend = SB_ADDITIVE;
      break;
    case AVERAGE_INTENSITY_BLEND:
      shaderBlend = SB_AVERAGE;
      break;
    case ISOSURFACE_BLEND:
      shaderBlend = SB_ISOSURFACE;
      break;
    default:
      vtkErrorMacro("Blend mode " << this->BlendMode << " is not supported yet (the slice blend "
                                  << "arrives later)");
      return;
  }

  // The input: image data with scalars, a real extent and a usable spacing.
  if (this->GetInputAlgorithm())
  {
    this->GetInputAlgorithm()->Update();
  }
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  if (!input)
  {
    vtkErrorMacro("The input is not vtkImageData");
    return;
  }
  int dims[3];
  input->GetDimensions(dims);
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1)
  {
    vtkErrorMacro("The input volume is empty (dimensions " << dims[0] << " x " << dims[1] << " x "
                                                           << dims[2] << ")");
    return;
  }
  double spacing[3];
  input->GetSpacing(spacing);
  for (int a = 0; a < 3; ++a)
  {
    if (!std::isfinite(spacing[a]) || spacing[a] == 0.0)
    {
      vtkErrorMacro("The input spacing " << spacing[0] << ", " << spacing[1] << ", " << spacing[2]
                                         << " must be finite and nonzero");
      return;
    }
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro("The input has no scalars to render (scalar mode " << this->ScalarMode << ")");
    return;
  }
  const bool cellData = cellFlag == 1;
  int texDims[3];
  for (int a = 0; a < 3; ++a)
  {
    texDims[a] = cellData ? std::max(1, dims[a] - 1) : dims[a];
  }
  // The voxel count in 64 bits, checked: dimensions up to 2^31 - 1 each must not overflow.
  long long expected = 0;
  if (__builtin_mul_overflow(static_cast<long long>(texDims[0]), texDims[1], &expected) ||
    __builtin_mul_overflow(expected, static_cast<long long>(texDims[2]), &expected))
  {
    vtkErrorMacro("The input volume " << dims[0] << " x " << dims[1] << " x " << dims[2]
                                      << " has more voxels than a 64-bit count holds");
    return;
  }
  if (scalars->GetNumberOfTuples() != expected)
  {
    vtkErrorMacro("The scalar array '" << (scalars->GetName() ? scalars->GetName() : "") << "' has "
                                       << scalars->GetNumberOfTuples()
                                       << " tuples where the volume needs " << expected);
    return;
  }
  const bool axisAligned = this->SlicingMode == AXIS_ALIGNED;
  // Components: one; independent (each with its own functions and weight, VTK's weighted mix);
  // dependent two (colour of the first, opacity of the second) or four (unsigned char RGBA).
  const int components = scalars->GetNumberOfComponents();
  int componentMode = COMPONENTS_INDEPENDENT;
  if (components > 4)
  {
    vtkErrorMacro("The scalars have " << components << " components; at most 4 are supported");
    return;
  }
  if (components > 1 && !property->GetIndependentComponents())
  {
    if (components == 2 && property->GetColorChannels(0) == 3)
    {
      componentMode = COMPONENTS_DEPENDENT_TWO;
    }
    else if (components == 4 && scalars->GetDataType() == VTK_UNSIGNED_CHAR)
    {
      componentMode = COMPONENTS_DEPENDENT_RGBA;
    }
    else
    {
      vtkErrorMacro("Dependent components need 2 components and an RGB colour function, or 4 "
                    "unsigned char components (RGBA); got "
        << components << " " << scalars->GetDataTypeAsString() << " components");
      return;
    }
  }
  // Gradients: shading (composite and isosurfaces, as VTK's ray caster) and gradient opacity.
  const bool surfaceBlend = shaderBlend == SB_COMPOSITE || shaderBlend == SB_ISOSURFACE;
  const bool shading = property->GetShade(0) && surfaceBlend;
  const bool gradientOpacity =
    property->HasGradientOpacity(0) && !property->GetDisableGradientOpacity(0) && surfaceBlend;
  bool gradients = shading || gradientOpacity;
  if (gradients && components > 1)
  {
    if (!in.WarnedGradients)
    {
      in.WarnedGradients = true;
      vtkWarningMacro("Shading and gradient opacity of multi-component data are not supported "
                      "yet: the volume is drawn without them");
    }
    gradients = false;
  }
  if (components > 1 && shaderBlend != SB_COMPOSITE)
  {
    vtkErrorMacro("Multi-component data is rendered in composite blend mode only (yet)");
    return;
  }
  // Pre-integration: composite blending of one-component data, both modes (the other blend
  // modes do not integrate the transfer function along the ray).
  const bool preIntegrate = this->PreIntegration && shaderBlend == SB_COMPOSITE && components == 1;
  if (this->PreIntegration && !preIntegrate && shaderBlend == SB_COMPOSITE &&
    !in.WarnedPreIntegration)
  {
    in.WarnedPreIntegration = true;
    vtkWarningMacro("Pre-integration is not supported yet for multi-component data: the volume "
                    "is drawn post-classified");
  }
  // Ghost texels of a brick beyond the samples' support: one for gradients; three for
  // isosurfaces, whose crossing search spans a slab that may reach past the brick, and for
  // pre-integration, which samples the slab's two ends.
  const int ghostTexels = shaderBlend == SB_ISOSURFACE || preIntegrate ? 3 : 1;
  // Isosurfaces: the property's iso values, ascending (at most 8); none draws nothing, uploads
  // nothing.
  std::vector<double> isoValues;
  if (shaderBlend == SB_ISOSURFACE)
  {
    vtkContourValues* contours = property->GetIsoSurfaceValues();
    for (int i = 0; contours && i < contours->GetNumberOfContours(); ++i)
    {
      if (std::isfinite(contours->GetValue(i)))
      {
        isoValues.push_back(contours->GetValue(i));
      }
    }
    std::sort(isoValues.begin(), isoValues.end());
    if (isoValues.empty())
    {
      stats->SetRendered(true); // an isosurface with no values: a correct, empty picture
      in.Output.EmptyResults(ren, true, this->KeepFloatResult);
      return;
    }
    if (isoValues.size() > 8)
    {
      vtkWarningMacro(<< isoValues.size() << " iso values: the first 8 (ascending) are drawn");
      isoValues.resize(8);
    }
  }

  win->MakeCurrent();
  in.Context = win;
  vtkOpenGLState* state = win->GetState();
  vtkOpenGLState::ScopedglActiveTexture activeTextureSaver(state);
  const int interpolation = property->GetInterpolationType();

  // The volume's layout in bricks (one when it fits; in the axis-aligned mode bricks of stacks
  // are only used above the stacks' limits or the budget). Each mode holds only its own volume
  // textures: the 3D bricks, the whole stacks, or the stack bricks.
  in.Volume.SetStacks(win, axisAligned);
  // The region of interest's boundary (rebuilt when the region changed).
  if (!in.RegionOfInterest.Update())
  {
    vtkErrorMacro("The region of interest cannot be used: " << in.Errors.Take());
    return;
  }
  if (!in.Volume.PrepareBricks(
        win, scalars, cellData, texDims, axisAligned, this->MaxMemoryInBytes) ||
    !in.Tables.Upload(win, property, components, componentMode, stats))
  {
    return;
  }
  const bool stackBricks = axisAligned && in.Volume.GetLayout()->GetNumberOfBricks() > 1;
  if (!axisAligned || stackBricks)
  {
    in.Volume.ReleaseStacks();
  }
  else if (in.Volume.GetBrickCache()->GetNumberOfResidentBricks() > 0)
  {
    in.Volume.GetBrickCache()->ReleaseGraphicsResources(win);
  }
  in.Volume.ClassifyBlocks(shaderBlend, isoValues.data(), static_cast<int>(isoValues.size()),
    componentMode == COMPONENTS_INDEPENDENT ? components : 2, preIntegrate,
    this->EmptySpaceSkipping, in.Tables.GetAdaptor(0));
  // The table every pass can sample (a sampler never points at an empty unit).
  const int firstTable = componentMode == COMPONENTS_DEPENDENT_RGBA ? 3 : 0;
  const double unitDistance = property->GetScalarOpacityUnitDistance(0);

  // Slice geometry: view-aligned slices on the world lattice, or the stacks' quads.
  SliceFrame frame;
  int slices = SLICES_NONE;
  frame.FrontToBack = !axisAligned && this->EarlyTermination &&
    (shaderBlend == SB_COMPOSITE || shaderBlend == SB_ISOSURFACE);
  in.Reduction = this->InteractiveReduction(vol);
  stats->SetSliceReduction(in.Reduction);
  in.StillSlicesPerVoxel = this->SlicesPerVoxel > 0.0 ? this->SlicesPerVoxel : 1.0;
  if (this->SlicesPerVoxel <= 0.0 && shaderBlend == SB_COMPOSITE && components == 1)
  {
    // The fewest slices that meet the target error for this data and transfer function.
    in.SliceCount->SetInput(input, scalars, cellData);
    in.SliceCount->SetVolumeProperty(property);
    in.SliceCount->SetTargetError(this->TargetError);
    in.SliceCount->SetPreIntegration(preIntegrate);
    in.SliceCount->SetAxisAligned(axisAligned);
    in.SliceCount->SetStackBlendBand(this->StackBlendBand);
    // An interactive frame (fewer slices for the allocated time) keeps the view of the last
    // estimate: a view moving into new cells is estimated when the motion stops.
    const bool interactive = in.Reduction < 1.0;
    if (!interactive || in.SliceCount->GetBuildCount() == 0)
    {
      double view[3];
      EstimatorViewDirection(ren->GetActiveCamera(), vol, input, view);
      if (vtkMath::Norm(view) > 0.0)
      {
        in.SliceCount->SetViewDirection(view);
      }
      else
      {
        in.SliceCount->ClearViewDirection(); // the eye at the volume's centre
      }
    }
    const int estimates = in.SliceCount->GetBuildCount();
    if (!in.SliceCount->Update())
    {
      vtkErrorMacro("The slice count cannot be chosen: " << in.Errors.Take());
      return;
    }
    in.StillSlicesPerVoxel = in.SliceCount->GetSlicesPerVoxel();
    stats->SetSlicesChosen(true);
    stats->SetSlicesEstimated(in.SliceCount->GetBuildCount() != estimates);
    stats->SetEstimatedError(in.SliceCount->GetEstimatedError());
  }
  stats->SetSlicesPerVoxel(in.StillSlicesPerVoxel);
  if (this->PrepareFrame(vol, input, dims, frame))
  {
    slices = axisAligned
      ? in.Proxy.BuildStacks(ren, input, texDims, cellData, interpolation,
          in.StillSlicesPerVoxel * in.Reduction, in.StillSlicesPerVoxel, this->StackBlendBand,
          this->ClippingPlanes, frame, stats)
      : in.Proxy.BuildSlices(ren, in.Volume.GetLayout(), this->ClippingPlanes, frame, stats);
  }
  // The pre-integrated table holds segments of the full-quality slice spacing (interactive
  // frames with fewer slices correct its entries for their longer slabs, as for every slab
  // whose length is not the table's): a camera move or an interaction rebuilds nothing.
  if (slices == SLICES_READY && preIntegrate &&
    !in.Tables.UploadPreIntegrated(win, property, frame.Spacing / in.Reduction, stats))
  {
    return;
  }
  if (slices == SLICES_READY && axisAligned && !stackBricks && frame.NumberOfPasses == 2)
  {
    // Two stacks near a switch that the budget cannot hold together: the major one alone.
    const double stackBytes = static_cast<double>(scalars->GetNumberOfTuples()) * components *
      vtkScalarTextureEncoder::BytesPerTexelForType(scalars->GetDataType());
    if (2.0 * stackBytes > static_cast<double>(this->MaxMemoryInBytes))
    {
      if (!in.WarnedStackBudget)
      {
        in.WarnedStackBudget = true;
        vtkWarningMacro("MaxMemoryInBytes " << this->MaxMemoryInBytes << " holds one stack of "
                                            << static_cast<long long>(stackBytes)
                                            << " bytes, not two: near a stack switch only the "
                                               "major stack is drawn (the image may jump there)");
      }
      frame.NumberOfPasses = 1;
      frame.SecondWeight = 0.0;
      stats->SetSecondStackWeight(0.0);
    }
  }
  if (slices == SLICES_READY && stackBricks)
  {
    slices = in.Proxy.SplitStacksIntoBricks(ren, in.Volume.GetLayout(), cellData, frame, stats);
  }
  if (slices == SLICES_READY && axisAligned && !stackBricks)
  {
    int required = 0;
    for (int p = 0; p < frame.NumberOfPasses; ++p)
    {
      required |= 1 << frame.Passes[p].Axis;
    }
    if (!in.Volume.EnsureStacks(
          scalars, cellData, texDims, required, this->MaxMemoryInBytes, stats))
    {
      slices = SLICES_FAILED;
    }
  }
  // The gradient-opacity table spans the encoded data's range: made once the encoders hold it.
  if (slices == SLICES_READY && gradients &&
    !in.Tables.UploadGradient(
      win, property, gradientOpacity, in.Volume.GetEncoder(0)->GetFiniteRange(), stats))
  {
    slices = SLICES_FAILED;
  }
  stats->SetVolumeTextureBytes(axisAligned && !stackBricks
      ? in.Volume.ResidentStackBytes()
      : in.Volume.GetBrickCache()->GetResidentBytes());
  if (slices != SLICES_READY)
  {
    stats->SetRendered(slices == SLICES_NONE);
    if (slices == SLICES_NONE)
    {
      in.Output.EmptyResults(ren, shaderBlend == SB_ISOSURFACE, this->KeepFloatResult);
    }
    return;
  }
  vtkCamera* camera = ren->GetActiveCamera();
  const double* box = frame.Box;
  const double* slicingBox = frame.SlicingBox;
  const double* crop = frame.Crop;
  const double(&inverse)[3][3] = frame.Inverse;
  const double* centre = frame.Centre;
  const int numberOfPlanes = frame.NumberOfPlanes;

  // Viewport.
  int width = 0, height = 0, originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &originX, &originY);
  if (width < 1 || height < 1)
  {
    return;
  }

  // State we change, restored on every return path below.
  FrameStateGuard stateGuard(state);

  // GPU time of our own passes (skipped when the application has a time query running).
  GLint activeQuery = 0;
  glGetQueryiv(GL_TIME_ELAPSED, GL_CURRENT_QUERY, &activeQuery);
  const bool timing = activeQuery == 0;
  if (timing)
  {
    if (!in.TimerQuery)
    {
      glGenQueries(1, &in.TimerQuery);
    }
    glBeginQuery(GL_TIME_ELAPSED, in.TimerQuery);
  }

  // The opaque pass's depth, for occlusion by geometry.
  // Under dual depth peeling the pass's depths bound every ray (opaque geometry included); each
  // segment a call draws is sliced and resolved into a target of its own, then written the way
  // the pass takes it.
  vtkDualDepthPeelingPass* peeling = FindPeelingPass(vol);
  const int peelStage = PeelingStage(peeling);
  const int segments = peelStage == 1 || peelStage == 2 ? 2 : 1;
  const bool useDepth =
    in.Chords.CaptureSceneDepth(win, width, height, originX, originY, peelStage != 0);

  // The values every pass shares: camera terms, the box maps, the planes.
  const CameraTerms cam(ren, camera, centre);
  vtkMatrix4x4 *wcvc = cam.WCVC, *vcdc = cam.VCDC;
  vtkMatrix4x4* mcdc = cam.MCDC;
  const double *eye = cam.Eye, *dop = cam.Dop, *eyeModel = cam.EyeModel;
  const float *eyeF = cam.EyeF, *dopF = cam.DopF;
  const double nearDistance = cam.Near;
  // A perspective eye inside the region of interest starts its rays' first part (the peeled
  // crossings begin at the eye; a parallel view has the whole line).
  const bool eyeInRegion = frame.Region && !camera->GetParallelProjection() &&
    in.RegionOfInterest.EyeInside(frame.PropMatrix, eye);
  // Volume box -> world directions, the kept box, volume box -> texture coordinates (point
  // samples at texel centres), slicing box -> volume box (view-aligned).
  float boxScale[3] = { 1, 1, 1 }, boxShift[3] = { 0, 0, 0 }, low[3], high[3], rows[3][3],
        texScale[3], texShift[3];
  for (int r = 0; r < 3; ++r)
  {
    const double extentWidth = box[2 * r + 1] - box[2 * r];
    if (!axisAligned)
    {
      boxScale[r] = static_cast<float>((slicingBox[2 * r + 1] - slicingBox[2 * r]) / extentWidth);
      boxShift[r] = static_cast<float>((slicingBox[2 * r] - box[2 * r]) / extentWidth);
    }
    low[r] = static_cast<float>((crop[2 * r] - box[2 * r]) / extentWidth);
    high[r] = static_cast<float>((crop[2 * r + 1] - box[2 * r]) / extentWidth);
    for (int c = 0; c < 3; ++c)
    {
      rows[r][c] = static_cast<float>(inverse[r][c] / extentWidth);
    }
    const int texels = texDims[r];
    texScale[r] = cellData ? 1.0f : static_cast<float>((texels - 1.0) / texels);
    texShift[r] = cellData ? 0.0f : static_cast<float>(0.5 / texels);
  }
  // Clipping planes, for the per-pixel chord (the geometry clips the polygons).
  float planes[8][4];
  int shaderPlanes = 0;
  if (numberOfPlanes > 8 && !in.WarnedPlanes)
  {
    in.WarnedPlanes = true;
    vtkWarningMacro(<< numberOfPlanes << " clipping planes: the slabs at the cut are sized "
                    << "for the first 8 only");
  }
  for (int i = 0; i < numberOfPlanes && shaderPlanes < 8; ++i)
  {
    vtkPlane* plane = this->ClippingPlanes->GetItem(i);
    double normal[3], origin[3];
    plane->GetNormal(normal);
    plane->GetOrigin(origin);
    const double length = vtkMath::Norm(normal);
    if (!(length > 0.0))
    {
      continue;
    }
    for (int c = 0; c < 3; ++c)
    {
      planes[shaderPlanes][c] = static_cast<float>(normal[c] / length);
    }
    planes[shaderPlanes][3] = static_cast<float>(
      -((origin[0] - centre[0]) * normal[0] + (origin[1] - centre[1]) * normal[1] +
        (origin[2] - centre[2]) * normal[2]) /
      length);
    ++shaderPlanes;
  }
  // Texel value -> data value (the encoder) -> transfer-function table coordinate (adaptor), for
  // every component that is looked up; per component unit distance and weight.
  float valueToTables[4][2] = { { 0, 0 }, { 0, 0 }, { 0, 0 }, { 0, 0 } };
  float unitDistances[4] = { 1, 1, 1, 1 }, weights[4] = { 0, 0, 0, 0 };
  for (int i = 0; i < 4; ++i)
  {
    if (!in.Tables.HasTable(i, win) || i >= components)
    {
      continue;
    }
    const double vScale = in.Volume.GetEncoder(i)->GetValueScale();
    const double vShift = in.Volume.GetEncoder(i)->GetValueShift();
    double tScale, tShift;
    in.Tables.GetAdaptor(i)->GetTextureCoordinateTransform(tScale, tShift);
    valueToTables[i][0] = static_cast<float>(vScale * tScale);
    valueToTables[i][1] = static_cast<float>(vShift * tScale + tShift);
    unitDistances[i] = static_cast<float>(property->GetScalarOpacityUnitDistance(i));
    weights[i] = static_cast<float>(property->GetComponentWeight(i));
  }
  const float* valueToTable = valueToTables[0];
  const double vScale = in.Volume.GetEncoder(0)->GetValueScale(),
               vShift = in.Volume.GetEncoder(0)->GetValueShift();

  state->PushFramebufferBindings();
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_CULL_FACE);
  state->vtkglDepthMask(GL_FALSE);
  // Every target before any texture is activated (allocating binds on the active unit).
  const bool twoStacks = frame.NumberOfPasses == 2;
  bool ok = in.Chords.Prepare(win, width, height, true) &&
    EnsureTarget(win, in.AccumulationTexture, in.AccumulationFBO, width, height) &&
    (!twoStacks || EnsureTarget(win, in.AccumulationTexture2, in.AccumulationFBO2, width, height));
  // Isosurfaces kept as float results also keep the front-most crossing's depth.
  const bool keepDepth = shaderBlend == SB_ISOSURFACE && this->KeepFloatResult;
  ok = ok && (!keepDepth || AllocateTarget(win, in.IsoDepthTexture, width, height));
  const bool terminate = frame.FrontToBack;
  ok = ok && (!terminate || in.Termination.Prepare(win, width, height));
  int slicesDrawn = 0, stacksDrawn = 0;
  vtkIdType verticesDrawn = 0;
  // Every pass (stack) of every segment of the rays (one, or under depth peeling two).
  for (int run = 0; run < segments * frame.NumberOfPasses && ok; ++run)
  {
    const int segment = run / frame.NumberOfPasses;
    const int p = run % frame.NumberOfPasses;
    const SliceFrame::Pass& pass = frame.Passes[p];
    const float normalF[3] = { static_cast<float>(pass.Normal[0]),
      static_cast<float>(pass.Normal[1]), static_cast<float>(pass.Normal[2]) };
    auto setFrameUniforms = [&](vtkShaderProgram* program, bool inPlaneOrder)
    {
      // The slice shader of a stack takes box coordinates in its texture order: in-plane axes
      // first, then the slicing axis.
      int order[3] = { 0, 1, 2 };
      if (inPlaneOrder)
      {
        vtkAxisAlignedSliceGeometry::GetInPlaneAxes(pass.Axis, order[0], order[1]);
        order[2] = pass.Axis;
      }
      program->SetUniform3f("directionToBox0", rows[order[0]]);
      program->SetUniform3f("directionToBox1", rows[order[1]]);
      program->SetUniform3f("directionToBox2", rows[order[2]]);
      program->SetUniform3f("sliceNormalWC", normalF);
      program->SetUniform3f("eyeWC", eyeF);
      program->SetUniform3f("viewDirectionWC", dopF);
      program->SetUniformi("parallelProjection", camera->GetParallelProjection() ? 1 : 0);
    };

    // Pass 1: every pixel's chord through the volume, along this pass's slice normal.
    in.Chords.BindTarget();
    vtkShaderProgram* chords = in.Chords.Begin(
      win, cam, useDepth, peeling, peelStage, segments == 2 ? segment : 0, vol, width, height);
    ok = chords != nullptr;
    if (!ok)
    {
      break;
    }
    setFrameUniforms(chords, false);
    const float centreInBox[3] = { 0.5f, 0.5f, 0.5f }; // the model origin is the box centre
    chords->SetUniform3f("boxOfOrigin", centreInBox);
    chords->SetUniform3f("boxLow", low);
    chords->SetUniform3f("boxHigh", high);
    chords->SetUniformi("numberOfClipPlanes", shaderPlanes);
    if (shaderPlanes > 0)
    {
      chords->SetUniform4fv("clipPlanes", shaderPlanes, planes);
    }
    in.Chords.End();

    // Pass 1b: the region of interest's crossings at every pixel, along this pass's normal.
    int regionLayers = 0;
    if (frame.Region)
    {
      in.VAO->Release();
      regionLayers =
        in.RegionOfInterest.Peel(win, frame.PropMatrix, frame.Centre, mcdc, pass.Normal, eyeModel,
          dop, camera->GetParallelProjection() != 0, eyeInRegion, width, height);
      ok = regionLayers >= 0;
      if (!ok)
      {
        break;
      }
      stats->SetRegionLayers(std::max(stats->GetRegionLayers(), regionLayers));
    }

    // Pass 2: the slices, back to front, into this pass's float accumulation target.
    vtkOpenGLFramebufferObject* target = p == 0 ? in.AccumulationFBO : in.AccumulationFBO2;
    target->Bind(GL_FRAMEBUFFER);
    target->ActivateDrawBuffer(0);
    const float lowest = -std::numeric_limits<float>::max();
    if (shaderBlend == SB_MIP || shaderBlend == SB_MINIP)
    {
      state->vtkglClearColor(lowest, 0.0f, 0.0f, 0.0f);
    }
    else
    {
      state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    }
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
    state->vtkglEnable(GL_BLEND);
    if (terminate)
    {
      // Front to back: premultiplied UNDER (the same picture as OVER back to front), tested
      // against the termination depth (cleared to far; the slices lie at 0.5).
      state->vtkglBlendEquation(GL_FUNC_ADD);
      state->vtkglBlendFuncSeparate(GL_ONE_MINUS_DST_ALPHA, GL_ONE, GL_ONE_MINUS_DST_ALPHA, GL_ONE);
      target->AddDepthAttachment(in.Termination.GetDepth());
      state->vtkglDepthMask(GL_TRUE);
      state->vtkglClearDepth(1.0);
      state->vtkglClear(GL_DEPTH_BUFFER_BIT);
      state->vtkglDepthMask(GL_FALSE);
      state->vtkglEnable(GL_DEPTH_TEST);
      state->vtkglDepthFunc(GL_LESS);
    }
    else if (shaderBlend == SB_COMPOSITE || shaderBlend == SB_ISOSURFACE)
    {
      state->vtkglBlendEquation(GL_FUNC_ADD);
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    }
    else if (shaderBlend == SB_MIP || shaderBlend == SB_MINIP)
    {
      state->vtkglBlendEquation(GL_MAX);
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
    }
    else
    {
      state->vtkglBlendEquation(GL_FUNC_ADD);
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
    }
    const bool depthTarget = keepDepth && p == 0;
    if (depthTarget)
    {
      // The second target: the front-most crossing's view depth, MIN-blended (GL 4.0's
      // per-buffer blending; buffer 1 is set back to buffer 0's state after the draw).
      target->AddColorAttachment(1, in.IsoDepthTexture);
      target->ActivateDrawBuffers(2);
      const float far[4] = { 1e30f, 0.0f, 0.0f, 0.0f };
      glClearBufferfv(GL_COLOR, 1, far);
      glBlendEquationi(1, GL_MIN);
      glBlendFunci(1, GL_ONE, GL_ONE);
    }

    vtkShaderProgram* program = win->GetShaderCache()->ReadyShaderProgram(
      in.SliceVS.Get(axisAligned ? VARIANT_AXIS_ALIGNED : 0).c_str(),
      in.SliceFS
        .Get((components > 1 ? VARIANT_MULTI_COMPONENT : 0) |
          (axisAligned ? VARIANT_AXIS_ALIGNED : 0) |
          (shaderBlend == SB_ISOSURFACE ? VARIANT_ISOSURFACE : 0) |
          (gradients ? VARIANT_GRADIENTS : 0) | (pass.UseRegions ? VARIANT_REGIONS : 0) |
          (preIntegrate ? VARIANT_PREINTEGRATION : 0) |
          (frame.Region ? VARIANT_REGION_OF_INTEREST : 0))
        .c_str(),
      "");
    ok = program != nullptr;
    if (!ok)
    {
      break;
    }
    program->SetUniformMatrix("MCDCMatrix", mcdc);
    program->SetUniformi("constantDepth", terminate ? 1 : 0);
    setFrameUniforms(program, axisAligned);
    if (axisAligned)
    {
      int u, v;
      vtkAxisAlignedSliceGeometry::GetInPlaneAxes(pass.Axis, u, v);
      const float stackScale[3] = { texScale[u], texScale[v], 1.0f };
      const float stackShift[3] = { texShift[u], texShift[v], 0.0f };
      program->SetUniform3f("texScale", stackScale);
      program->SetUniform3f("texShift", stackShift);
      const int a = pass.Axis;
      const float layerMap[2] = { static_cast<float>(cellData ? texDims[a] : texDims[a] - 1),
        cellData ? -0.5f : 0.0f };
      program->SetUniform2f("layerMap", layerMap);
      program->SetUniformf("layerCount", static_cast<float>(texDims[a]));
      program->SetUniformf("layerBase", 0.0f);
      program->SetUniformi("nearestPlanes", interpolation == VTK_NEAREST_INTERPOLATION ? 1 : 0);
      program->SetUniform2f("quadRange", pass.QuadRange);
      program->SetUniformf("nearDistance", static_cast<float>(nearDistance));
    }
    else
    {
      program->SetUniform3f("texScale", texScale);
      program->SetUniform3f("texShift", texShift);
      // The near plane's offset along the normal, from the volume centre.
      double nearPoint[3];
      for (int c = 0; c < 3; ++c)
      {
        nearPoint[c] = eye[c] + nearDistance * dop[c] - centre[c];
      }
      program->SetUniformf("nearPlane", static_cast<float>(vtkMath::Dot(pass.Normal, nearPoint)));
      // The slice lattice's phase relative to the volume centre, for the membership test.
      const double phase = -std::fmod(vtkMath::Dot(pass.Normal, centre), pass.Spacing);
      program->SetUniformf("latticePhase", static_cast<float>(phase));
    }
    if (pass.UseRegions)
    {
      // The pixel's ray from the camera's own terms (as the chord pass), for the membership test.
      SetPixelRayUniforms(program, wcvc, vcdc);
      const float viewportSize[2] = { static_cast<float>(width), static_cast<float>(height) };
      program->SetUniform2f("viewportSize", viewportSize);
    }
    program->SetUniform3f("boxCoordScale", boxScale);
    program->SetUniform3f("boxCoordShift", boxShift);
    program->SetUniform2f("valueToTable", valueToTable);
    program->SetUniformi("numberOfComponents", components);
    program->SetUniformi("componentMode", componentMode);
    program->SetUniform2fv("valueToTables", 4, valueToTables);
    program->SetUniform1fv("unitDistances", 4, unitDistances);
    program->SetUniform1fv("componentWeights", 4, weights);
    const double* range = in.Volume.GetEncoder(0)->GetFiniteRange();
    const double w = range[1] > range[0] ? range[1] - range[0] : 1.0;
    const float valueToUnit[2] = { static_cast<float>(vScale / w),
      static_cast<float>((vShift - range[0]) / w) };
    program->SetUniform2f("valueToUnit", valueToUnit);
    const double* avg = this->GetAverageIPScalarRange();
    const float averageRange[2] = { static_cast<float>(std::max(-1e30, (avg[0] - range[0]) / w)),
      static_cast<float>(std::min(1e30, (avg[1] - range[0]) / w)) };
    program->SetUniform2f("averageRange", averageRange);
    if (shaderBlend == SB_ISOSURFACE)
    {
      float isoTexels[8] = { 0, 0, 0, 0, 0, 0, 0, 0 };
      for (size_t i = 0; i < isoValues.size(); ++i)
      {
        isoTexels[i] = static_cast<float>((isoValues[i] - vShift) / vScale);
      }
      program->SetUniformi("numberOfIsoValues", static_cast<int>(isoValues.size()));
      program->SetUniform1fv("isoValues", 8, isoTexels);
    }
    program->SetUniformf("sliceSpacing", static_cast<float>(pass.Spacing));
    if (preIntegrate)
    {
      // Texel value -> data value -> the pre-integrated table's coordinate.
      double scale, shift;
      vtkTransferFunctionAdaptor* preAdaptor = in.Tables.GetPreIntegratedAdaptor();
      assert(preAdaptor && "the pre-integrated table is uploaded before the draw");
      preAdaptor->GetPreIntegratedCoordinateTransform(scale, shift);
      const float valueToPreTable[2] = { static_cast<float>(vScale * scale),
        static_cast<float>(vShift * scale + shift) };
      program->SetUniform2f("valueToPreTable", valueToPreTable);
      program->SetUniformf(
        "preIntegrationLength", static_cast<float>(preAdaptor->GetSampleDistance()));
    }
    program->SetUniformf("unitDistance", static_cast<float>(unitDistance));
    program->SetUniformi("blendMode", shaderBlend);
    if (gradients && axisAligned) // view-aligned: per brick, below
    {
      SetGradientUniforms(program, ren, property, frame, pass.Axis, texDims, cellData,
        gradientOpacity, shading, in.Volume.GetEncoder(0));
    }

    // The volume: this pass's stack on a unit of its own (the view-aligned bricks are bound one
    // after the other below).
    int stackUnit = -1;
    GLint previousStack = 0;
    if (axisAligned)
    {
      stackUnit = state->GetTextureUnitManager()->Allocate();
      ok = stackUnit >= 0;
      if (!ok)
      {
        break;
      }
      state->vtkglActiveTexture(GL_TEXTURE0 + stackUnit);
      glGetIntegerv(GL_TEXTURE_BINDING_2D_ARRAY, &previousStack);
      if (!stackBricks)
      {
        glBindTexture(GL_TEXTURE_2D_ARRAY, in.Volume.GetStack(pass.Axis));
        const GLint filter = interpolation == VTK_NEAREST_INTERPOLATION ? GL_NEAREST : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, filter);
      }
      program->SetUniformi("stackTexture", stackUnit);
    }
    in.Chords.GetTarget()->Activate();
    program->SetUniformi("chords", in.Chords.GetTarget()->GetTextureUnit());
    if (frame.Region)
    {
      in.RegionOfInterest.Activate(program, regionLayers);
    }
    if (gradients)
    {
      in.Tables.GetGradientTable()->Activate();
      program->SetUniformi("gradientOpacityTable", in.Tables.GetGradientTable()->GetTextureUnit());
    }
    if (preIntegrate)
    {
      in.Tables.GetPreIntegratedTable()->Activate();
      program->SetUniformi(
        "preIntegratedTable", in.Tables.GetPreIntegratedTable()->GetTextureUnit());
    }
    in.Tables.Activate(program, win, firstTable, components);

    if (program != in.LastSliceProgram)
    {
      in.VAO->ShaderProgramChanged(); // before Bind(): it drops the old program's bindings
      in.LastSliceProgram = program;
    }
    in.VAO->Bind();
    // A vec3 per vertex.
    auto attribute =
      [&](vtkOpenGLBufferObject* vbo, const std::vector<float>& values, const char* name)
    {
      vbo->Upload(values, vtkOpenGLBufferObject::ArrayBuffer);
      in.VAO->AddAttributeArray(program, vbo, name, 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
    };
    attribute(in.PositionVBO, pass.Positions, "vertexMC");
    attribute(in.BoxCoordVBO, pass.BoxCoords, "boxCoord");
    if (axisAligned && shaderBlend != SB_ISOSURFACE) // isosurfaces do not use the planes
    {
      attribute(in.PlanesVBO, pass.Planes, "planes");
    }
    if (pass.UseRegions) // each vertex's region (or brick), for the membership test
    {
      attribute(in.RegionLowVBO, pass.RegionLow, "regionLow");
      attribute(in.RegionHighVBO, pass.RegionHigh, "regionHigh");
    }
    const vtkIdType numVertices = static_cast<vtkIdType>(pass.Positions.size() / 3);
    if (axisAligned && !stackBricks)
    {
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(numVertices));
    }
    else if (axisAligned)
    {
      // Stack bricks, back to front: each brick's stack for this axis on the pass's unit, its
      // in-plane texture map, its layers and its box for the membership test.
      const int a = pass.Axis;
      int u, v;
      vtkAxisAlignedSliceGeometry::GetInPlaneAxes(a, u, v);
      const int order[3] = { u, v, a };
      long long uploaded = 0;
      int evicted = 0, uploads = 0;
      const double phase = std::fmod(static_cast<double>(pass.QuadRange[0]), pass.Spacing);
      program->SetUniformf("latticePhase", static_cast<float>(phase));
      for (const SliceFrame::Pass::Draw& draw : pass.Draws)
      {
        int first[3], last[3];
        in.Volume.GetLayout()->GetBrickTexels(draw.Brick, ghostTexels, first, last);
        const int key = 4 * draw.Brick + a;
        const bool resident = in.Volume.GetBrickCache()->IsResident(key);
        const unsigned int handle =
          in.Volume.GetBrickCache()->AcquireStack(win, key, a, first, last, uploaded, evicted);
        if (!handle)
        {
          ok = false;
          break;
        }
        uploads += resident ? 0 : 1;
        state->vtkglActiveTexture(GL_TEXTURE0 + stackUnit);
        glBindTexture(GL_TEXTURE_2D_ARRAY, handle);
        const GLint filter = interpolation == VTK_NEAREST_INTERPOLATION ? GL_NEAREST : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, filter);
        int brickDims[3], gradientDims[3];
        for (int c = 0; c < 3; ++c)
        {
          brickDims[c] = last[c] - first[c] + 1;
          gradientDims[c] = c == a ? texDims[c] : brickDims[c];
        }
        float validLow[3], validHigh[3];
        TexelBox(first, last, texDims, cellData, box, order, validLow, validHigh);
        const float stackScale[3] = { static_cast<float>(
                                        (box[2 * u + 1] - box[2 * u]) / brickDims[u]),
          static_cast<float>((box[2 * v + 1] - box[2 * v]) / brickDims[v]), 1.0f };
        const float stackShift[3] = { static_cast<float>(
                                        ((cellData ? 0.0 : 0.5) - first[u]) / brickDims[u]),
          static_cast<float>(((cellData ? 0.0 : 0.5) - first[v]) / brickDims[v]), 0.0f };
        program->SetUniform3f("texScale", stackScale);
        program->SetUniform3f("texShift", stackShift);
        const float layerMap[2] = { static_cast<float>(cellData ? texDims[a] : texDims[a] - 1),
          static_cast<float>((cellData ? -0.5 : 0.0) - first[a]) };
        program->SetUniform2f("layerMap", layerMap);
        program->SetUniformf("layerCount", static_cast<float>(brickDims[a]));
        program->SetUniformf("layerBase", static_cast<float>(first[a]));
        program->SetUniform3f("brickLow", validLow);
        program->SetUniform3f("brickHigh", validHigh);
        if (gradients)
        {
          SetGradientUniforms(program, ren, property, frame, a, gradientDims, cellData,
            gradientOpacity, shading, in.Volume.GetEncoder(0));
        }
        glDrawArrays(
          GL_TRIANGLES, static_cast<GLint>(draw.First), static_cast<GLsizei>(draw.Count));
      }
      stats->SetVolumeBytesUploaded(stats->GetVolumeBytesUploaded() + uploaded);
      stats->SetBricksUploaded(stats->GetBricksUploaded() + uploads);
      stats->SetBricksEvicted(stats->GetBricksEvicted() + evicted);
      stats->SetVolumeTextureBytes(in.Volume.GetBrickCache()->GetResidentBytes());
    }
    else
    {
      // Termination tests between draws pay where pixels do terminate: when the last frame had
      // at least 1% of the viewport's pixels terminate (or this is the first such frame).
      const bool testTermination = terminate && in.Termination.TestBetweenDraws(width, height);
      // Brick by brick, back to front: each brick's texture (uploaded now if it is not
      // resident; the cache may evict bricks drawn before) and its map from box to texture
      // coordinates.
      // The termination test: pixels that reached the threshold get depth 0 (after the last
      // draw counted: the statistics' TerminatedPixels).
      bool counted = false;
      auto runTermination = [&](bool count)
      {
        in.VAO->Release();
        in.Termination.Run(
          win, in.AccumulationTexture, this->EarlyTerminationOpacity, count, stats);
        target->Bind(GL_FRAMEBUFFER);
        if (depthTarget)
        {
          target->ActivateDrawBuffers(2);
        }
        else
        {
          target->ActivateDrawBuffer(0);
        }
        win->GetShaderCache()->ReadyShaderProgram(program);
        in.VAO->Bind();
      };
      long long uploaded = 0;
      int evicted = 0, uploads = 0, occluded = 0, skippedBrick = -1;
      for (const SliceFrame::Pass::Draw& draw : pass.Draws)
      {
        if (draw.Brick == skippedBrick)
        {
          continue;
        }
        // A later brick, front to back, with the termination depth up to date: its box is
        // queried first, and a brick whose every pixel has terminated is skipped whole.
        if (testTermination && &draw != &pass.Draws.front() && draw.Brick != (&draw - 1)->Brick)
        {
          in.VAO->Release();
          const bool visible = in.Termination.BrickVisible(
            win, in.Volume.GetLayout()->GetBrickBox(draw.Brick), frame, mcdc);
          win->GetShaderCache()->ReadyShaderProgram(program);
          in.VAO->Bind();
          if (!visible)
          {
            skippedBrick = draw.Brick;
            ++occluded;
            continue;
          }
        }
        int first[3], last[3];
        in.Volume.GetLayout()->GetBrickTexels(draw.Brick, ghostTexels, first, last);
        const int key = 4 * draw.Brick + 3; // (stack bricks use 4 * brick + axis)
        const bool resident = in.Volume.GetBrickCache()->IsResident(key);
        vtkTextureObject* brick =
          in.Volume.GetBrickCache()->Acquire(win, key, first, last, uploaded, evicted);
        if (!brick)
        {
          ok = false;
          break;
        }
        uploads += resident ? 0 : 1;
        int brickDims[3];
        float brickScale[3], brickShift[3];
        for (int a = 0; a < 3; ++a)
        {
          brickDims[a] = last[a] - first[a] + 1;
          brickScale[a] = static_cast<float>((box[2 * a + 1] - box[2 * a]) / brickDims[a]);
          brickShift[a] = static_cast<float>(((cellData ? 0.0 : 0.5) - first[a]) / brickDims[a]);
        }
        program->SetUniform3f("texScale", brickScale);
        program->SetUniform3f("texShift", brickShift);
        // Where this brick's texture holds the field.
        const int xyz[3] = { 0, 1, 2 };
        float validLow[3], validHigh[3];
        TexelBox(first, last, texDims, cellData, box, xyz, validLow, validHigh);
        program->SetUniform3f("brickLow", validLow);
        program->SetUniform3f("brickHigh", validHigh);
        if (gradients)
        {
          SetGradientUniforms(program, ren, property, frame, -1, brickDims, cellData,
            gradientOpacity, shading, in.Volume.GetEncoder(0));
        }
        // The brick on a unit of its own, that unit's binding put back after the draw.
        const int brickUnit = state->GetTextureUnitManager()->Allocate();
        if (brickUnit < 0)
        {
          ok = false;
          break;
        }
        state->vtkglActiveTexture(GL_TEXTURE0 + brickUnit);
        GLint previousBrick = 0;
        glGetIntegerv(GL_TEXTURE_BINDING_3D, &previousBrick);
        glBindTexture(GL_TEXTURE_3D, brick->GetHandle());
        const GLint filter = interpolation == VTK_NEAREST_INTERPOLATION ? GL_NEAREST : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
        program->SetUniformi("volumeTexture", brickUnit);
        glDrawArrays(
          GL_TRIANGLES, static_cast<GLint>(draw.First), static_cast<GLsizei>(draw.Count));
        state->vtkglActiveTexture(GL_TEXTURE0 + brickUnit);
        glBindTexture(GL_TEXTURE_3D, static_cast<GLuint>(previousBrick));
        state->GetTextureUnitManager()->Free(brickUnit);
        const bool lastDraw = &draw == &pass.Draws.back();
        if (terminate && (lastDraw || testTermination))
        {
          runTermination(lastDraw);
          counted = counted || lastDraw;
        }
      }
      if (terminate && !counted)
      {
        runTermination(true); // the last brick was occluded: count all the same
      }
      stats->SetVolumeBytesUploaded(uploaded);
      stats->SetBricksUploaded(uploads);
      stats->SetBricksEvicted(evicted);
      stats->SetBricksOccluded(occluded);
      stats->SetBricksDrawn(stats->GetBricksDrawn() - occluded);
      stats->SetBricksSkipped(stats->GetBricksSkipped() + occluded);
      stats->SetVolumeTextureBytes(in.Volume.GetBrickCache()->GetResidentBytes());
      if (terminate)
      {
        state->vtkglDisable(GL_DEPTH_TEST);
        target->RemoveDepthAttachment();
      }
    }
    in.VAO->Release();
    if (depthTarget)
    {
      vtkNew<vtkFloatArray> depths;
      depths->SetName("Depth");
      depths->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
      target->ActivateReadBuffer(1);
      glReadPixels(0, 0, width, height, GL_RED, GL_FLOAT, depths->GetPointer(0));
      for (vtkIdType i = 0; i < depths->GetNumberOfTuples(); ++i)
      {
        if (!(depths->GetValue(i) < 1e29f))
        {
          depths->SetValue(i, std::numeric_limits<float>::infinity()); // no crossing here
        }
      }
      in.Output.GetDepthResult()->SetDimensions(width, height, 1);
      in.Output.GetDepthResult()->GetPointData()->SetScalars(depths);
      glBlendEquationi(1, GL_FUNC_ADD);
      if (terminate)
      {
        glBlendFuncSeparatei(1, GL_ONE_MINUS_DST_ALPHA, GL_ONE, GL_ONE_MINUS_DST_ALPHA, GL_ONE);
      }
      else
      {
        glBlendFunci(1, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      }
      target->ActivateReadBuffer(0);
      target->ActivateDrawBuffer(0);
      target->RemoveColorAttachment(1);
    }

    in.Chords.GetTarget()->Deactivate();
    if (frame.Region)
    {
      in.RegionOfInterest.Deactivate();
    }
    if (gradients)
    {
      in.Tables.GetGradientTable()->Deactivate();
    }
    if (preIntegrate)
    {
      in.Tables.GetPreIntegratedTable()->Deactivate();
    }
    in.Tables.Deactivate();
    if (axisAligned)
    {
      state->vtkglActiveTexture(GL_TEXTURE0 + stackUnit);
      glBindTexture(GL_TEXTURE_2D_ARRAY, static_cast<GLuint>(previousStack));
      state->GetTextureUnitManager()->Free(stackUnit);
      stacksDrawn |= 1 << pass.Axis;
    }
    slicesDrawn += pass.Slices;
    verticesDrawn += numVertices;
    if (peeling && p == frame.NumberOfPasses - 1)
    {
      ok = ok &&
        in.Output.Resolve(win, shaderBlend == SB_ISOSURFACE ? SB_COMPOSITE : shaderBlend,
          in.Tables.GetTable(firstTable), valueToTable, in.AccumulationTexture,
          in.AccumulationTexture2, twoStacks ? frame.SecondWeight : 0.0, width, height, 0, 0,
          this->KeepFloatResult, segment);
    }
  }
  if (ok)
  {
    stats->SetGradientsUsed(gradients);
    stats->SetSlicesDrawn(slicesDrawn);
    stats->SetVerticesDrawn(verticesDrawn);
    stats->SetStacksDrawn(stacksDrawn);
    if (axisAligned && !stackBricks)
    {
      stats->SetBricksDrawn(1);
      stats->SetNumberOfBricks(1);
    }
  }

  // Resolve: the float result (when kept) and the blend into VTK's framebuffer; under depth
  // peeling, the segments into the pass's targets.
  if (peeling)
  {
    state->PopFramebufferBindings();
    ok = ok && in.Output.WritePeelSegments(win, peeling, vol, peelStage, segments, width, height);
  }
  else
  {
    ok = ok &&
      in.Output.Resolve(win, shaderBlend == SB_ISOSURFACE ? SB_COMPOSITE : shaderBlend,
        in.Tables.GetTable(firstTable), valueToTable, in.AccumulationTexture,
        in.AccumulationTexture2, twoStacks ? frame.SecondWeight : 0.0, width, height, originX,
        originY, this->KeepFloatResult);
    state->PopFramebufferBindings();
  }
  stats->SetPeelingStage(peelStage);

  if (timing)
  {
    glEndQuery(GL_TIME_ELAPSED);
    GLuint64 ns = 0;
    glGetQueryObjectui64v(in.TimerQuery, GL_QUERY_RESULT, &ns);
    stats->SetGPUTimeSeconds(static_cast<double>(ns) * 1e-9);
    in.FullFrameSeconds = stats->GetGPUTimeSeconds() / in.Reduction;
  }
  if (!ok)
  {
    vtkErrorMacro("The slicing passes could not be set up (float target or shaders failed)");
    return;
  }
  stats->SetRendered(true);
}

//------------------------------------------------------------------------------
// Several volumes in one scene (a vtkMultiVolume: input port i drawn with the vtkVolume of port
// i, its property and its matrix). One set of view-aligned slices through the world box around
// them all, on the world lattice at the finest volume's spacing; every slab holds each volume
// that reaches into it, clamped to that volume's own chord, and the media add up in it
// (vtkTextureSliceMultiFS.glsl), so overlapping volumes interleave exactly in depth. Composite,
// one-component point data, each volume in one 3D texture.
void vtkTextureSliceVolumeMapper::RenderMultiVolume(vtkRenderer* ren, vtkMultiVolume* multi)
{
  Internals& in = *this->Internal;
  vtkTextureSliceRenderStatistics* stats = in.Statistics;
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!win)
  {
    vtkErrorMacro("Render needs an OpenGL render window");
    return;
  }
  if (!multi->IsA("vtkTextureSliceMultiVolume") && !in.WarnedMultiVolumeClass)
  {
    in.WarnedMultiVolumeClass = true;
    vtkWarningMacro("A plain vtkMultiVolume asks vtkGPUVolumeRayCastMapper for its bounds; use "
                    "vtkTextureSliceMultiVolume with this mapper (same API)");
  }
  if (this->BlendMode != COMPOSITE_BLEND)
  {
    vtkErrorMacro("Several volumes are drawn in composite blend mode only (blend mode "
      << this->BlendMode << ")");
    return;
  }
  if (this->SlicingMode != VIEW_ALIGNED)
  {
    vtkErrorMacro("Several volumes need the view-aligned slicing mode");
    return;
  }
  if ((this->Cropping || (this->ClippingPlanes && this->ClippingPlanes->GetNumberOfItems() > 0) ||
        this->PreIntegration) &&
    !in.WarnedMultiUnsupported)
  {
    in.WarnedMultiUnsupported = true;
    vtkWarningMacro("Cropping, clipping planes and pre-integration are not applied to several "
                    "volumes yet: they are drawn whole, post-classified");
  }
  // A region of interest cuts the volume of port 0.
  if (!in.RegionOfInterest.Update())
  {
    vtkErrorMacro("The region of interest cannot be used: " << in.Errors.Take());
    return;
  }
  struct Item
  {
    int Port;
    vtkImageData* Image;
    vtkVolume* Volume;
    vtkDataArray* Scalars;
    int Dims[3];
    vtkNew<vtkMatrix4x4> IndexToWorld;
    double Inverse[3][3];
  };
  std::vector<std::unique_ptr<Item>> items;
  for (int port = 0; port < this->GetNumberOfInputPorts(); ++port)
  {
    if (this->GetNumberOfInputConnections(port) == 0)
    {
      continue;
    }
    if (vtkAlgorithm* source = this->GetInputAlgorithm(port, 0))
    {
      source->Update();
    }
    auto* image = vtkImageData::SafeDownCast(this->GetInputDataObject(port, 0));
    if (!image)
    {
      vtkErrorMacro("Input port " << port << " is not vtkImageData");
      return;
    }
    vtkVolume* volume = multi->GetVolume(port);
    if (!volume || !volume->GetProperty())
    {
      vtkErrorMacro("Input port " << port << " has no vtkVolume with a property in the "
                                  << "vtkMultiVolume (SetVolume(volume, " << port << "))");
      return;
    }
    auto item = std::unique_ptr<Item>(new Item);
    item->Port = port;
    item->Image = image;
    item->Volume = volume;
    image->GetDimensions(item->Dims);
    if (item->Dims[0] < 2 || item->Dims[1] < 2 || item->Dims[2] < 2)
    {
      vtkErrorMacro("Input port " << port << " (" << item->Dims[0] << " x " << item->Dims[1]
                                  << " x " << item->Dims[2]
                                  << ") needs at least 2 points along every axis");
      return;
    }
    int cellFlag = 0;
    item->Scalars = vtkAbstractMapper::GetScalars(
      image, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
    const vtkIdType points = static_cast<vtkIdType>(item->Dims[0]) * item->Dims[1] * item->Dims[2];
    if (!item->Scalars || cellFlag == 1 || item->Scalars->GetNumberOfComponents() != 1 ||
      item->Scalars->GetNumberOfTuples() != points)
    {
      vtkErrorMacro("Input port " << port << " needs one-component point scalars, one per point"
                                  << " (several volumes take no cell data or components yet)");
      return;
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
    vtkErrorMacro("The vtkMultiVolume's mapper has no input");
    return;
  }

  // Textures and tables (uploaded when the data or the transfer function changed).
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
  long long textureBytes = 0;
  vtkIdType uploaded = 0;
  double minEdge = VTK_DOUBLE_MAX;
  for (const auto& item : items)
  {
    Internals::MultiSlot& slot = in.Multi[item->Port];
    textureBytes += static_cast<long long>(item->Scalars->GetNumberOfTuples()) *
      vtkScalarTextureEncoder::BytesPerTexelForType(item->Scalars->GetDataType());
    if (item->Dims[0] > maxSize || item->Dims[1] > maxSize || item->Dims[2] > maxSize ||
      textureBytes > this->MaxMemoryInBytes)
    {
      vtkErrorMacro("Input port " << item->Port << " (" << item->Dims[0] << " x " << item->Dims[1]
                                  << " x " << item->Dims[2] << ") does not fit "
                                  << (textureBytes > this->MaxMemoryInBytes
                                         ? "MaxMemoryInBytes beside the other volumes"
                                         : "one 3D texture")
                                  << " (several volumes are not bricked yet)");
      return;
    }
    if (slot.Array != item->Scalars || slot.ArrayMTime != item->Scalars->GetMTime() ||
      !slot.Texture->GetHandle() || slot.Texture->GetContext() != win)
    {
      slot.Array = nullptr;
      if (!slot.Encoder->Encode(item->Scalars, 0))
      {
        vtkErrorMacro("The scalars of input port " << item->Port
                                                   << " cannot be uploaded: " << in.Errors.Take());
        return;
      }
      static const int types[3] = { VTK_UNSIGNED_CHAR, VTK_UNSIGNED_SHORT, VTK_FLOAT };
      const int format = slot.Encoder->GetFormat();
      vtkTextureObject* tex = slot.Texture;
      tex->ReleaseGraphicsResources(win);
      tex->SetContext(win);
      tex->SetInternalFormat(kInternalFormats[format][0]);
      tex->SetWrapS(vtkTextureObject::ClampToEdge);
      tex->SetWrapT(vtkTextureObject::ClampToEdge);
      tex->SetWrapR(vtkTextureObject::ClampToEdge);
      GLint alignment = 4, binding = 0;
      glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
      glGetIntegerv(GL_TEXTURE_BINDING_3D, &binding);
      const bool ok = tex->Create3DFromRaw(item->Dims[0], item->Dims[1], item->Dims[2], 1,
        types[format], const_cast<std::uint8_t*>(slot.Encoder->GetTexels().data()));
      glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
      glBindTexture(GL_TEXTURE_3D, static_cast<GLuint>(binding));
      if (!ok)
      {
        vtkErrorMacro("Uploading the volume of input port " << item->Port << " failed");
        return;
      }
      slot.Array = item->Scalars;
      slot.ArrayMTime = item->Scalars->GetMTime();
      uploaded += static_cast<vtkIdType>(slot.Encoder->GetTexels().size());
    }
    vtkVolumeProperty* property = item->Volume->GetProperty();
    vtkTransferFunctionAdaptor* adaptor = slot.Adaptor;
    adaptor->SetVolumeProperty(property, 0);
    adaptor->SetSampleDistance(property->GetScalarOpacityUnitDistance(0));
    if (!adaptor->Update())
    {
      vtkErrorMacro("The transfer function of input port "
        << item->Port << " cannot be tabulated: " << in.Errors.Take());
      return;
    }
    vtkTextureObject* table = slot.Table;
    if (slot.TableBuild != adaptor->GetBuildCount() || !table->GetHandle() ||
      table->GetContext() != win)
    {
      if (!UploadTable1D(win, table, adaptor))
      {
        vtkErrorMacro(
          "Uploading the transfer-function table of input port " << item->Port << " failed");
        return;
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

  // The world box around every volume, its centre the model origin; the slices.
  double world[6] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (const auto& item : items)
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
  if (this->SlicesPerVoxel <= 0.0 && !in.WarnedMultiSliceCount)
  {
    in.WarnedMultiSliceCount = true;
    vtkWarningMacro("The automatic slice count is for one volume: several are drawn at one slice "
                    "per voxel");
  }
  const double slicesPerVoxel = this->SlicesPerVoxel > 0.0 ? this->SlicesPerVoxel : 1.0;
  const double spacing = minEdge / slicesPerVoxel;
  const double centre[3] = { 0.5 * (world[0] + world[1]), 0.5 * (world[2] + world[3]),
    0.5 * (world[4] + world[5]) };
  vtkCamera* camera = ren->GetActiveCamera();
  vtkViewAlignedSliceGeometry* geometry = in.Proxy.GetViewAligned();
  vtkNew<vtkMatrix4x4> identity;
  geometry->SetBoxToWorldMatrix(identity);
  geometry->SetCamera(camera);
  geometry->SetSliceSpacing(spacing);
  geometry->SetClippingPlanes(nullptr);
  geometry->SetCropping(false);
  const double grown[6] = { world[0] - spacing, world[1] + spacing, world[2] - spacing,
    world[3] + spacing, world[4] - spacing, world[5] + spacing };
  geometry->SetBoxBounds(grown);
  if (!geometry->Update())
  {
    vtkErrorMacro("The slice geometry could not be built: " << in.Errors.Take());
    return;
  }
  stats->SetSliceSpacing(spacing);
  stats->SetSlicesPerVoxel(slicesPerVoxel);
  stats->SetNumberOfVolumes(static_cast<int>(items.size()));
  if (geometry->GetNumberOfTriangles() == 0)
  {
    stats->SetRendered(true);
    in.Output.EmptyResults(ren, false, this->KeepFloatResult);
    return;
  }
  std::vector<float> positions, boxCoords; // each volume maps positions to its own texture
  geometry->ExpandTriangles(positions, boxCoords, centre);
  double normal[3];
  geometry->GetSliceNormal(normal);

  int width = 0, height = 0, originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &originX, &originY);
  if (width < 1 || height < 1)
  {
    return;
  }
  vtkOpenGLState* state = win->GetState();
  FrameStateGuard stateGuard(state);
  // Under dual depth peeling, as for one volume (see Render()).
  vtkDualDepthPeelingPass* peeling = FindPeelingPass(multi);
  const int peelStage = PeelingStage(peeling);
  const int segments = peelStage == 1 || peelStage == 2 ? 2 : 1;
  const bool useDepth =
    in.Chords.CaptureSceneDepth(win, width, height, originX, originY, peelStage != 0);
  const CameraTerms cam(ren, camera, centre);
  vtkMatrix4x4* mcdc = cam.MCDC;
  const double *eye = cam.Eye, *dop = cam.Dop;
  const float *eyeF = cam.EyeF, *dopF = cam.DopF;
  const float normalF[3] = { static_cast<float>(normal[0]), static_cast<float>(normal[1]),
    static_cast<float>(normal[2]) };
  const double nearDistance = cam.Near;
  const int parallel = camera->GetParallelProjection() ? 1 : 0;

  state->PushFramebufferBindings();
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_CULL_FACE);
  state->vtkglDepthMask(GL_FALSE);
  bool ok = EnsureTarget(win, in.AccumulationTexture, in.AccumulationFBO, width, height);
  for (const auto& item : items)
  {
    ok = ok && AllocateTarget(win, in.Multi[item->Port].Chord, width, height);
  }
  ok = ok && in.Chords.Prepare(win, width, height, false);
  // The region of interest's crossings (volume 0's), as in one volume's frames: once, whatever
  // the segments (the chord passes do not touch them).
  int regionLayers = 0;
  const bool region = in.RegionOfInterest.GetRegion() != nullptr && items[0]->Port == 0;
  if (ok && region)
  {
    vtkMatrix4x4* propMatrix = items[0]->Volume->GetMatrix();
    const bool eyeInside = !parallel && in.RegionOfInterest.EyeInside(propMatrix, eye);
    in.VAO->Release();
    regionLayers = in.RegionOfInterest.Peel(win, propMatrix, centre, mcdc, normal, cam.EyeModel,
      dop, parallel != 0, eyeInside, width, height);
    ok = regionLayers >= 0;
    stats->SetRegionLayers(std::max(regionLayers, 0));
  }
  // Every segment of the rays (one, or under depth peeling two): each volume's chord, the
  // slices.
  for (int segment = 0; segment < segments && ok; ++segment)
  {
    // Each volume's chord: its box through its own matrix.
    float rows[Internals::MaxVolumes][3][3];
    float textureRows[4 * Internals::MaxVolumes * 3] = {};
    for (size_t v = 0; v < items.size() && ok; ++v)
    {
      const Item& item = *items[v];
      int extent[6];
      item.Image->GetExtent(extent);
      double width3[3], origin[3];
      {
        // The model origin (the world centre) in this volume's index coordinates.
        vtkNew<vtkMatrix4x4> worldToIndex;
        vtkMatrix4x4::Invert(item.IndexToWorld, worldToIndex);
        const double c4[4] = { centre[0], centre[1], centre[2], 1.0 };
        double i4[4];
        worldToIndex->MultiplyPoint(c4, i4);
        std::copy(i4, i4 + 3, origin);
      }
      float boxOfOrigin[3];
      for (int r = 0; r < 3; ++r)
      {
        width3[r] = extent[2 * r + 1] - extent[2 * r];
        boxOfOrigin[r] = static_cast<float>((origin[r] - extent[2 * r]) / width3[r]);
        for (int c = 0; c < 3; ++c)
        {
          rows[v][r][c] = static_cast<float>(item.Inverse[r][c] / width3[r]);
        }
        // Texture coordinate r = (index - extent low + 1/2) / points: index = origin + inverse * p.
        const double points = item.Dims[r];
        float* row = textureRows + 4 * (3 * v + r);
        for (int c = 0; c < 3; ++c)
        {
          row[c] = static_cast<float>(item.Inverse[r][c] / points);
        }
        row[3] = static_cast<float>((origin[r] - extent[2 * r] + 0.5) / points);
      }
      in.MultiChordFBO->SetContext(win);
      in.MultiChordFBO->Bind(GL_FRAMEBUFFER);
      in.MultiChordFBO->AddColorAttachment(0, in.Multi[item.Port].Chord);
      in.MultiChordFBO->ActivateDrawBuffer(0);
      ok = in.MultiChordFBO->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
      if (!ok)
      {
        break;
      }
      vtkShaderProgram* chords = in.Chords.Begin(
        win, cam, useDepth, peeling, peelStage, segments == 2 ? segment : 0, multi, width, height);
      ok = chords != nullptr;
      if (!ok)
      {
        break;
      }
      chords->SetUniform3f("directionToBox0", rows[v][0]);
      chords->SetUniform3f("directionToBox1", rows[v][1]);
      chords->SetUniform3f("directionToBox2", rows[v][2]);
      chords->SetUniform3f("sliceNormalWC", normalF);
      chords->SetUniform3f("eyeWC", eyeF);
      chords->SetUniform3f("viewDirectionWC", dopF);
      chords->SetUniformi("parallelProjection", parallel);
      const float low[3] = { 0.0f, 0.0f, 0.0f }, high[3] = { 1.0f, 1.0f, 1.0f };
      chords->SetUniform3f("boxOfOrigin", boxOfOrigin);
      chords->SetUniform3f("boxLow", low);
      chords->SetUniform3f("boxHigh", high);
      chords->SetUniformi("numberOfClipPlanes", 0);
      in.Chords.End();
    }

    // The slices, back to front, OVER into the accumulation target.
    vtkShaderProgram* program = nullptr;
    if (ok)
    {
      in.AccumulationFBO->Bind(GL_FRAMEBUFFER);
      in.AccumulationFBO->ActivateDrawBuffer(0);
      state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
      state->vtkglClear(GL_COLOR_BUFFER_BIT);
      state->vtkglEnable(GL_BLEND);
      state->vtkglBlendEquation(GL_FUNC_ADD);
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      program = win->GetShaderCache()->ReadyShaderProgram(in.SliceVS.Get(0).c_str(),
        in.MultiFS.Get(region ? VARIANT_REGION_OF_INTEREST : 0).c_str(), "");
      ok = program != nullptr;
    }
    if (ok)
    {
      program->SetUniformMatrix("MCDCMatrix", mcdc);
      program->SetUniformi("constantDepth", 0);
      const float one[3] = { 1.0f, 1.0f, 1.0f }, zero[3] = { 0.0f, 0.0f, 0.0f };
      program->SetUniform3f("boxCoordScale", one);
      program->SetUniform3f("boxCoordShift", zero);
      program->SetUniform3f("texScale", one);
      program->SetUniform3f("texShift", zero);
      program->SetUniformi("numberOfVolumes", static_cast<int>(items.size()));
      program->SetUniform4fv(
        "textureRows", 3 * Internals::MaxVolumes, reinterpret_cast<float(*)[4]>(textureRows));
      float valueToTables[Internals::MaxVolumes][2] = {};
      float units[Internals::MaxVolumes] = { 1, 1, 1, 1 };
      for (size_t v = 0; v < items.size(); ++v)
      {
        const Internals::MultiSlot& slot = in.Multi[items[v]->Port];
        double tScale, tShift;
        slot.Adaptor->GetTextureCoordinateTransform(tScale, tShift);
        valueToTables[v][0] = static_cast<float>(slot.Encoder->GetValueScale() * tScale);
        valueToTables[v][1] = static_cast<float>(slot.Encoder->GetValueShift() * tScale + tShift);
        units[v] =
          static_cast<float>(items[v]->Volume->GetProperty()->GetScalarOpacityUnitDistance(0));
      }
      program->SetUniform2fv("valueToTable", Internals::MaxVolumes, valueToTables);
      program->SetUniform1fv("unitDistance", Internals::MaxVolumes, units);
      program->SetUniform3f("eyeWC", eyeF);
      program->SetUniform3f("viewDirectionWC", dopF);
      program->SetUniformi("parallelProjection", parallel);
      program->SetUniform3f("sliceNormalWC", normalF);
      program->SetUniformf("sliceSpacing", static_cast<float>(spacing));
      double nearPoint[3];
      for (int c = 0; c < 3; ++c)
      {
        nearPoint[c] = eye[c] + nearDistance * dop[c] - centre[c];
      }
      program->SetUniformf("nearPlane", static_cast<float>(vtkMath::Dot(normal, nearPoint)));
      // Volume v on its own units; the samplers of absent volumes share volume 0's.
      const char* volumes[4] = { "volume0", "volume1", "volume2", "volume3" };
      const char* tables[4] = { "table0", "table1", "table2", "table3" };
      const char* chordNames[4] = { "chords0", "chords1", "chords2", "chords3" };
      for (size_t v = 0; v < items.size(); ++v)
      {
        const int port = items[v]->Port;
        in.Multi[port].Texture->Activate();
        const GLint filter =
          items[v]->Volume->GetProperty()->GetInterpolationType() == VTK_NEAREST_INTERPOLATION
          ? GL_NEAREST
          : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
        in.Multi[port].Table->Activate();
        in.Multi[port].Chord->Activate();
      }
      for (int v = 0; v < Internals::MaxVolumes; ++v)
      {
        const int port = items[static_cast<size_t>(v) < items.size() ? v : 0]->Port;
        program->SetUniformi(volumes[v], in.Multi[port].Texture->GetTextureUnit());
        program->SetUniformi(tables[v], in.Multi[port].Table->GetTextureUnit());
        program->SetUniformi(chordNames[v], in.Multi[port].Chord->GetTextureUnit());
      }
      if (region)
      {
        in.RegionOfInterest.Activate(program, regionLayers);
      }
      if (program != in.LastSliceProgram)
      {
        in.VAO->ShaderProgramChanged();
        in.LastSliceProgram = program;
      }
      in.VAO->Bind();
      in.PositionVBO->Upload(positions, vtkOpenGLBufferObject::ArrayBuffer);
      in.VAO->AddAttributeArray(
        program, in.PositionVBO, "vertexMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(positions.size() / 3));
      in.VAO->Release();
      for (const auto& item : items)
      {
        in.Multi[item->Port].Texture->Deactivate();
        in.Multi[item->Port].Table->Deactivate();
        in.Multi[item->Port].Chord->Deactivate();
      }
      if (region)
      {
        in.RegionOfInterest.Deactivate();
      }
      stats->SetSlicesDrawn(geometry->GetNumberOfSlices());
      stats->SetVerticesDrawn(static_cast<vtkIdType>(positions.size() / 3));
    }
    if (peeling)
    {
      const float none[2] = { 0.0f, 0.0f };
      ok = ok &&
        in.Output.Resolve(win, SB_COMPOSITE, in.Multi[items[0]->Port].Table, none,
          in.AccumulationTexture, in.AccumulationTexture, 0.0, width, height, 0, 0,
          this->KeepFloatResult, segment);
    }
  }
  if (peeling)
  {
    state->PopFramebufferBindings();
    ok = ok && in.Output.WritePeelSegments(win, peeling, multi, peelStage, segments, width, height);
  }
  else
  {
    const float valueToTable0[2] = { 0.0f, 0.0f };
    ok = ok &&
      in.Output.Resolve(win, SB_COMPOSITE, in.Multi[items[0]->Port].Table, valueToTable0,
        in.AccumulationTexture, in.AccumulationTexture, 0.0, width, height, originX, originY,
        this->KeepFloatResult);
    state->PopFramebufferBindings();
  }
  stats->SetPeelingStage(peelStage);
  if (!ok)
  {
    vtkErrorMacro("The slicing passes of several volumes could not be set up (float target or "
                  "shaders failed)");
    return;
  }
  stats->SetRendered(true);
}

//------------------------------------------------------------------------------
void vtkTextureSliceVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent
     << "SlicingMode: " << (this->SlicingMode == VIEW_ALIGNED ? "view-aligned" : "axis-aligned")
     << "\n";
  os << indent << "SlicesPerVoxel: " << this->SlicesPerVoxel << "\n";
  os << indent << "StackBlendBand: " << this->StackBlendBand << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "TargetError: " << this->TargetError << "\n";
  os << indent << "MaxMemoryInBytes: " << this->MaxMemoryInBytes << "\n";
  os << indent << "KeepFloatResult: " << this->KeepFloatResult << "\n";
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "AutoAdjustSlices: " << this->AutoAdjustSlices << "\n";
  os << indent << "EarlyTermination: " << this->EarlyTermination << " at opacity "
     << this->EarlyTerminationOpacity << "\n";
  os << indent << "LastRenderStatistics:\n";
  this->Internal->Statistics->PrintSelf(os, indent.GetNextIndent());
}
