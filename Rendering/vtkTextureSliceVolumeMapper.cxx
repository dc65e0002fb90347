#include "vtkTextureSliceVolumeMapper.h"

#include "vtkActor2D.h"
#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiVolume.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkPlaneCollection.h"
#include "vtkPropCollection.h"
#include "vtkRenderer.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkSliceCountEstimator.h"
#include "vtkTextureSliceBrickCache.h"
#include "vtkTextureSliceChordPass.h"
#include "vtkTextureSliceCompositePass.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceFramePlan.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceHelperErrors.h"
#include "vtkTextureSliceMask.h"
#include "vtkTextureSliceMultiVolumePass.h"
#include "vtkTextureSliceOutputPass.h"
#include "vtkTextureSliceProxyGeometry.h"
#include "vtkTextureSliceRegionPass.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceShaders.h"
#include "vtkTextureSliceTables.h"
#include "vtkTextureSliceTerminationPass.h"
#include "vtkTextureSliceVolumeInput.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWeakPointer.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

vtkStandardNewMacro(vtkTextureSliceVolumeMapper);

using namespace lamina;

namespace
{
// Whether `ren` draws anything but volumes and 2D overlays (which write no depth the slices
// stop at): a visible prop of any other kind counts.
bool HasOpaqueGeometry(vtkRenderer* ren)
{
  vtkPropCollection* props = ren->GetViewProps();
  vtkCollectionSimpleIterator it;
  props->InitTraversal(it);
  while (vtkProp* prop = props->GetNextProp(it))
  {
    if (prop->GetVisibility() && !vtkVolume::SafeDownCast(prop) && !vtkActor2D::SafeDownCast(prop))
    {
      return true;
    }
  }
  return false;
}

// The axis-aligned mode draws stack bricks when the volume is laid out in more than one brick
// (above the stacks' limits or the budget); else whole stacks.
bool UsesStackBricks(VolumeInput& volume, const FramePlan& plan)
{
  return plan.AxisAligned && volume.GetLayout()->GetNumberOfBricks() > 1;
}
}

struct vtkTextureSliceVolumeMapper::Internals
{
  static constexpr int MaxVolumes = MultiVolumePass::MaxVolumes;
  vtkNew<vtkTextureSliceRenderStatistics> Statistics;
  unsigned int TimerQuery = 0;
  lamina::PartClock Clock; // SetProfileFrameParts: the frame timed part by part
  // The window the GL objects above live in. Weak: a window deleted before the mapper (ParaView
  // deletes its views before their representations) takes its objects with it, and the mapper
  // must not make a dead context current.
  vtkWeakPointer<vtkOpenGLRenderWindow> Context;

  bool WarnedPlanes = false;
  bool WarnedStackBudget = false;
  PlanWarnings Warned;
  // Interaction: this frame's slice-count factor, and the GPU time a full-quality frame took
  // (estimated from the last measured frame, time proportional to the slices).
  double Reduction = 1.0;
  double FullFrameSeconds = -1.0;
  // SetSlicesPerVoxel(0): the estimator's choice; the still frame's slices per voxel either way.
  vtkNew<vtkSliceCountEstimator> SliceCount;
  double StillSlicesPerVoxel = 1.0;

  // The helpers' errors, for the mapper's own (see HelperErrors).
  HelperErrors Errors;
  // The one-volume path's volume on the GPU, and its transfer-function tables.
  VolumeInput Volume;
  TransferTables Tables;
  // The slices and stacks (the several-volume pass slices with its view-aligned slicer too).
  ProxyGeometry Proxy;
  // The scene depth and the chords.
  ChordPass Chords;
  // The slices composited into the accumulation targets.
  CompositePass Composite;
  // Early termination and occlusion queries (view-aligned front-to-back composite).
  TerminationPass Termination;
  // The resolve, the float and depth results, the depth-peeling segments.
  OutputPass Output;
  // The region of interest and its crossings.
  RegionPass RegionOfInterest;
  // Several volumes (vtkMultiVolume).
  MultiVolumePass MultiVolume;
  // The mask input and its textures.
  vtkSmartPointer<vtkImageData> MaskInput;
  MaskTextures Mask;

  explicit Internals(vtkTextureSliceVolumeMapper* owner)
    : Volume(owner, Errors)
    , Tables(owner, Errors)
    , Proxy(owner, Errors)
    , Chords(owner)
    , Output(owner)
    , RegionOfInterest(owner, Errors)
    , MultiVolume(owner, Errors, Composite, Chords, RegionOfInterest, Output, Proxy)
    , Mask(owner, Errors)
  {
    this->Errors.Watch(this->SliceCount);
  }

  // GPU time of the frame's own passes (skipped when the application has a time query running).
  bool BeginTiming()
  {
    GLint activeQuery = 0;
    glGetQueryiv(GL_TIME_ELAPSED, GL_CURRENT_QUERY, &activeQuery);
    if (activeQuery != 0)
    {
      return false;
    }
    if (!this->TimerQuery)
    {
      glGenQueries(1, &this->TimerQuery);
    }
    glBeginQuery(GL_TIME_ELAPSED, this->TimerQuery);
    return true;
  }

  void EndTiming()
  {
    glEndQuery(GL_TIME_ELAPSED);
    GLuint64 ns = 0;
    glGetQueryObjectui64v(this->TimerQuery, GL_QUERY_RESULT, &ns);
    this->Statistics->SetGPUTimeSeconds(static_cast<double>(ns) * 1e-9);
    this->FullFrameSeconds = this->Statistics->GetGPUTimeSeconds() / this->Reduction;
  }

  void Release(vtkWindow* window)
  {
    this->Volume.Release(window, this->Context != nullptr);
    this->Tables.Release(window);
    this->Chords.Release(window);
    this->Composite.Release(window);
    this->Termination.Release(window);
    if (this->TimerQuery)
    {
      glDeleteQueries(1, &this->TimerQuery);
      this->TimerQuery = 0;
    }
    this->RegionOfInterest.Release(window);
    this->MultiVolume.Release(window, this->Context != nullptr);
    this->Mask.Release(window);
    this->Output.Release(window);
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

void vtkTextureSliceVolumeMapper::SetMaskInput(vtkImageData* mask)
{
  if (this->Internal->MaskInput != mask)
  {
    this->Internal->MaskInput = mask;
    this->Modified();
  }
}

vtkImageData* vtkTextureSliceVolumeMapper::GetMaskInput()
{
  return this->Internal->MaskInput;
}

vtkMTimeType vtkTextureSliceVolumeMapper::GetMTime()
{
  vtkMTimeType own = this->Superclass::GetMTime();
  vtkDataSet* region = this->Internal->RegionOfInterest.GetRegion();
  own = region ? std::max(own, region->GetMTime()) : own;
  vtkImageData* mask = this->Internal->MaskInput;
  return mask ? std::max(own, mask->GetMTime()) : own;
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
// directions, the kept (cropped) box and the model origin. A point-data volume one sample thick
// along one axis is its plane: the box grown either side of it (ThinAxis).
// Returns false for one flat along two axes or more (it has no area).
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
  int flat = 0;
  f.ThinAxis = -1;
  for (int a = 0; a < 3; ++a)
  {
    if (box[2 * a] == box[2 * a + 1])
    {
      ++flat;
      f.ThinAxis = a;
    }
  }
  if (flat > 1)
  {
    return false;
  }
  if (f.ThinAxis >= 0)
  {
    // The plane (world): through the index plane's point, normal to it (M^-T e_a).
    const int a = f.ThinAxis;
    double index[4] = { 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.5 * (box[4] + box[5]),
      1.0 };
    double world[4];
    indexToWorld->MultiplyPoint(index, world);
    std::copy(world, world + 3, f.ThinOrigin);
    // Half a voxel (the texture's one texel) and a slice spacing either side: every ray that
    // crosses the plane then has a chord longer than two spacings, which a slice always meets.
    const double grow = 0.5 + f.Spacing / ColumnNorm(indexToWorld, a);
    box[2 * a] -= grow;
    box[2 * a + 1] += grow;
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
  if (f.ThinAxis >= 0)
  {
    for (int k = 0; k < 3; ++k)
    {
      f.ThinNormal[k] = f.Inverse[f.ThinAxis][k]; // row a of M^-1: the index plane's normal
    }
    vtkMath::Normalize(f.ThinNormal);
  }
  f.NumberOfPlanes = this->ClippingPlanes ? this->ClippingPlanes->GetNumberOfItems() : 0;
  double* crop = f.Crop;
  std::copy(box, box + 6, crop);
  f.CropFlags = -1;
  if (this->Cropping)
  {
    CroppingInIndex(input, box, this->CroppingRegionPlanes, this->CroppingRegionFlags, crop,
      f.CropPlanes, f.CropFlags);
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
// A frame: the plan of the input and the property, the volume and its tables on the GPU, the
// slices, then the passes (see vtkTextureSliceCompositePass). Several volumes have a pass of
// their own (vtkTextureSliceMultiVolumePass).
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
  if (this->ProfileFrameParts)
  {
    win->MakeCurrent();
  }
  in.Clock.Start(this->ProfileFrameParts ? stats : nullptr);
  FramePlan plan;
  const int planned = MakeFramePlan(this, property, in.Warned, plan);
  if (planned == PLAN_EMPTY)
  {
    stats->SetRendered(true); // an isosurface with no values: a correct, empty picture
    in.Output.EmptyResults(ren, true, this->KeepFloatResult);
  }
  if (planned != PLAN_READY)
  {
    return;
  }

  win->MakeCurrent();
  in.Context = win;
  vtkOpenGLState::ScopedglActiveTexture activeTextureSaver(win->GetState());
  if (!this->PrepareVolume(win, property, plan))
  {
    return;
  }
  SliceFrame frame;
  const int slices = this->BuildFrame(win, ren, vol, property, plan, frame);
  if (slices != SLICES_READY)
  {
    stats->SetRendered(slices == SLICES_NONE);
    if (slices == SLICES_NONE)
    {
      in.Output.EmptyResults(ren, plan.ShaderBlend == SB_ISOSURFACE, this->KeepFloatResult);
    }
    return;
  }
  this->DrawFrame(win, ren, vol, property, plan, frame);
}

//------------------------------------------------------------------------------
// The volume's layout in bricks (one when it fits; in the axis-aligned mode bricks of stacks
// are only used above the stacks' limits or the budget), the tables, the blocks classified for
// empty-space skipping. Each mode holds only its own volume textures: the 3D bricks, the whole
// stacks, or the stack bricks.
bool vtkTextureSliceVolumeMapper::PrepareVolume(
  vtkOpenGLRenderWindow* win, vtkVolumeProperty* property, const FramePlan& plan)
{
  Internals& in = *this->Internal;
  const bool axisAligned = plan.AxisAligned;
  in.Volume.SetStacks(win, axisAligned);
  // The region of interest's boundary (rebuilt when the region changed).
  if (!in.RegionOfInterest.Update())
  {
    vtkErrorMacro("The region of interest cannot be used: " << in.Errors.Take());
    return false;
  }
  if (!in.Volume.PrepareBricks(
        win, plan.Scalars, plan.CellData, plan.TexDims, axisAligned, this->MaxMemoryInBytes) ||
    !in.Tables.Upload(win, property, plan.Components, plan.ComponentMode, in.Statistics))
  {
    return false;
  }
  const bool stackBricks = UsesStackBricks(in.Volume, plan);
  if (!axisAligned || stackBricks)
  {
    in.Volume.ReleaseStacks();
  }
  else if (in.Volume.GetBrickCache()->GetNumberOfResidentBricks() > 0)
  {
    in.Volume.GetBrickCache()->ReleaseGraphicsResources(win);
  }
  // The 2D transfer function and the mask. A 2D function and a label map classify samples in ways
  // the blocks' classification by the 1D table does not see: every block is drawn.
  if (plan.Transfer2D && !in.Tables.UploadTransfer2D(win, plan.Transfer2D, in.Statistics))
  {
    return false;
  }
  if (plan.MaskInput &&
    !in.Mask.Update(win, plan, property, in.Tables.GetAdaptor(0)->GetTableRange(),
      this->MaskBlendFactor, in.Statistics))
  {
    return false;
  }
  in.Volume.ClassifyBlocks(plan.ShaderBlend, plan.IsoValues.data(),
    static_cast<int>(plan.IsoValues.size()),
    plan.ComponentMode == COMPONENTS_INDEPENDENT ? plan.Components : 2, plan.PreIntegrate,
    this->EmptySpaceSkipping && !plan.LabelMap && !plan.Transfer2D, in.Tables.GetAdaptor(0));
  return true;
}

//------------------------------------------------------------------------------
// This frame's slices per voxel: the interaction's reduction of the still frame's, which is
// SlicesPerVoxel or, at 0, the fewest slices that meet the target error for this data and
// transfer function.
bool vtkTextureSliceVolumeMapper::ChooseSliceCount(
  vtkRenderer* ren, vtkVolume* vol, vtkVolumeProperty* property, const FramePlan& plan)
{
  Internals& in = *this->Internal;
  vtkTextureSliceRenderStatistics* stats = in.Statistics;
  in.Reduction = this->InteractiveReduction(vol);
  stats->SetSliceReduction(in.Reduction);
  in.StillSlicesPerVoxel = this->SlicesPerVoxel > 0.0 ? this->SlicesPerVoxel : 1.0;
  if (this->SlicesPerVoxel <= 0.0 && plan.ShaderBlend == SB_COMPOSITE && plan.Components == 1)
  {
    in.SliceCount->SetInput(plan.Input, plan.Scalars, plan.CellData);
    in.SliceCount->SetVolumeProperty(property);
    in.SliceCount->SetTargetError(this->TargetError);
    in.SliceCount->SetPreIntegration(plan.PreIntegrate);
    in.SliceCount->SetAxisAligned(plan.AxisAligned);
    in.SliceCount->SetStackBlendBand(this->StackBlendBand);
    // An interactive frame (fewer slices for the allocated time) keeps the view of the last
    // estimate: a view moving into new cells is estimated when the motion stops.
    const bool interactive = in.Reduction < 1.0;
    if (!interactive || in.SliceCount->GetBuildCount() == 0)
    {
      double view[3];
      EstimatorViewDirection(ren->GetActiveCamera(), vol, plan.Input, view);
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
      return false;
    }
    in.StillSlicesPerVoxel = in.SliceCount->GetSlicesPerVoxel();
    stats->SetSlicesChosen(true);
    stats->SetSlicesEstimated(in.SliceCount->GetBuildCount() != estimates);
    stats->SetEstimatedError(in.SliceCount->GetEstimatedError());
  }
  stats->SetSlicesPerVoxel(in.StillSlicesPerVoxel);
  return true;
}

//------------------------------------------------------------------------------
// Slice geometry: view-aligned slices on the world lattice, or the stacks' quads (split into
// stack bricks, or the stacks they need made resident); the pre-integrated and gradient-opacity
// tables. Returns a SliceResults.
int vtkTextureSliceVolumeMapper::BuildFrame(vtkOpenGLRenderWindow* win, vtkRenderer* ren,
  vtkVolume* vol, vtkVolumeProperty* property, const FramePlan& plan, SliceFrame& frame)
{
  Internals& in = *this->Internal;
  vtkTextureSliceRenderStatistics* stats = in.Statistics;
  const bool axisAligned = plan.AxisAligned;
  const bool stackBricks = UsesStackBricks(in.Volume, plan);
  int slices = SLICES_NONE;
  // (An error that ends the frame at once returns SLICES_FAILED before the statistics' volume
  // texture bytes are counted.)
  frame.FrontToBack = !axisAligned && this->EarlyTermination &&
    (plan.ShaderBlend == SB_COMPOSITE || plan.ShaderBlend == SB_ISOSURFACE);
  // Thick slabs (not yet in stack bricks): the slices per polygon asked for, or where thick
  // slabs measured faster on llvmpipe, 8.
  const bool thickPays = !axisAligned && !plan.PreIntegrate && !plan.Gradients &&
    (plan.ShaderBlend == SB_COMPOSITE || plan.ShaderBlend == SB_ADDITIVE ||
      plan.ShaderBlend == SB_AVERAGE);
  frame.SlabsPerPolygon =
    stackBricks ? 1 : (this->SlabsPerPolygon > 0 ? this->SlabsPerPolygon : (thickPays ? 8 : 1));
  // Isosurfaces keep the slices cut from the grown box: with slices fitted to their slabs a
  // crossing on a slab's boundary was missed in a few pixels (TestThickSlabs' isosurface, the
  // region of interest's), a tie not yet found.
  frame.FitSlices = plan.ShaderBlend != SB_ISOSURFACE;
  if (!this->ChooseSliceCount(ren, vol, property, plan))
  {
    return SLICES_FAILED;
  }
  if (this->PrepareFrame(vol, plan.Input, plan.Dims, frame))
  {
    slices = axisAligned
      ? in.Proxy.BuildStacks(ren, plan.Input, plan.TexDims, plan.CellData,
          property->GetInterpolationType(), in.StillSlicesPerVoxel * in.Reduction,
          in.StillSlicesPerVoxel, this->StackBlendBand, this->ClippingPlanes, !stackBricks, frame,
          stats)
      : in.Proxy.BuildSlices(ren, in.Volume.GetLayout(), this->ClippingPlanes, frame, stats);
  }
  // The pre-integrated table holds segments of the full-quality slice spacing (interactive
  // frames with fewer slices correct its entries for their longer slabs, as for every slab
  // whose length is not the table's): a camera move or an interaction rebuilds nothing.
  if (slices == SLICES_READY && plan.PreIntegrate &&
    !in.Tables.UploadPreIntegrated(win, property, frame.Spacing / in.Reduction, stats))
  {
    return SLICES_FAILED;
  }
  if (slices == SLICES_READY && axisAligned && !stackBricks && frame.NumberOfPasses == 2)
  {
    this->FitStacksInBudget(plan, frame);
  }
  if (slices == SLICES_READY && stackBricks)
  {
    slices =
      in.Proxy.SplitStacksIntoBricks(ren, in.Volume.GetLayout(), plan.CellData, frame, stats);
  }
  if (slices == SLICES_READY && axisAligned && !stackBricks)
  {
    int required = 0;
    for (int p = 0; p < frame.NumberOfPasses; ++p)
    {
      required |= 1 << frame.Passes[p].Axis;
    }
    if (!in.Volume.EnsureStacks(
          plan.Scalars, plan.CellData, plan.TexDims, required, this->MaxMemoryInBytes, stats))
    {
      slices = SLICES_FAILED;
    }
  }
  // The gradient-opacity tables span the encoded data's range: made once the encoders hold it
  // (one a component for independent components, as VTK's ray caster weighs them).
  for (int i = 0; i < GradientTables(plan) && slices == SLICES_READY && plan.Gradients; ++i)
  {
    if (!in.Tables.UploadGradient(
          win, property, plan.GradientOpacity, in.Volume.GetEncoder(i)->GetFiniteRange(), stats, i))
    {
      slices = SLICES_FAILED;
    }
  }
  if (plan.LabelGradientOpacity && slices == SLICES_READY &&
    !in.Mask.UpdateLabelGradients(win, property, in.Volume.GetEncoder(0)->GetFiniteRange(), stats))
  {
    slices = SLICES_FAILED;
  }
  stats->SetVolumeTextureBytes(axisAligned && !stackBricks
      ? in.Volume.ResidentStackBytes()
      : in.Volume.GetBrickCache()->GetResidentBytes());
  return slices;
}

//------------------------------------------------------------------------------
// Two stacks near a switch that the budget cannot hold together: the major one alone.
void vtkTextureSliceVolumeMapper::FitStacksInBudget(const FramePlan& plan, SliceFrame& frame)
{
  Internals& in = *this->Internal;
  const double stackBytes = static_cast<double>(plan.Scalars->GetNumberOfTuples()) *
    plan.Components * vtkScalarTextureEncoder::BytesPerTexelForType(plan.Scalars->GetDataType());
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
    in.Statistics->SetSecondStackWeight(0.0);
  }
}

//------------------------------------------------------------------------------
// The frame's passes: the scene depth, then for every pass (stack) of every segment of the rays
// the chords, the region's crossings and the slices (vtkTextureSliceCompositePass), then the
// resolve into VTK's framebuffer (or the depth-peeling segments into the pass's targets).
void vtkTextureSliceVolumeMapper::DrawFrame(vtkOpenGLRenderWindow* win, vtkRenderer* ren,
  vtkVolume* vol, vtkVolumeProperty* property, const FramePlan& plan, SliceFrame& frame)
{
  Internals& in = *this->Internal;
  vtkTextureSliceRenderStatistics* stats = in.Statistics;
  CompositeFrame c;
  c.Mapper = this;
  c.Window = win;
  c.Renderer = ren;
  c.Volume = vol;
  c.Property = property;
  c.Camera = ren->GetActiveCamera();
  c.Plan = &plan;
  c.Frame = &frame;
  int originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&c.Width, &c.Height, &originX, &originY);
  if (c.Width < 1 || c.Height < 1)
  {
    return;
  }
  const int width = c.Width, height = c.Height;
  // State we change, restored on every return path below.
  vtkOpenGLState* state = win->GetState();
  FrameStateGuard stateGuard(state);
  const bool timing = in.BeginTiming();
  c.Clock = &in.Clock;
  c.Clock->Mark(vtkTextureSliceRenderStatistics::PART_SETUP);
  // The opaque pass's depth, for occlusion by geometry. Under dual depth peeling the pass's
  // depths bound every ray (opaque geometry included); each segment a call draws is sliced and
  // resolved into a target of its own, then written the way the pass takes it.
  c.Peeling = FindPeelingPass(vol);
  c.PeelStage = PeelingStage(c.Peeling);
  c.Segments = c.PeelStage == 1 || c.PeelStage == 2 ? 2 : 1;
  // A renderer of volumes alone (and 2D overlays) has no opaque depth to read: the scene depth
  // is left out of the chord pass (its copy and its fetch per pixel).
  c.UseDepth = in.Chords.CaptureSceneDepth(
    win, width, height, originX, originY, c.PeelStage != 0 || !HasOpaqueGeometry(ren));
  c.Clock->Mark(vtkTextureSliceRenderStatistics::PART_SCENE_DEPTH);
  // The values every pass shares: camera terms, the box maps, the planes.
  const CameraTerms cam(ren, c.Camera, frame.Centre);
  c.Terms = &cam;
  // The passes over the whole window (the chords, the resolve) bounded to the volume's footprint.
  int footprint[4];
  FootprintRect(frame.IndexToWorld, frame.Centre, frame.Crop, cam.MCDC, width, height, footprint);
  in.Chords.SetFootprint(footprint);
  in.Output.SetFootprint(footprint);
  // A perspective eye inside the region of interest starts its rays' first part (the peeled
  // crossings begin at the eye; a parallel view has the whole line).
  c.EyeInRegion = frame.Region && !c.Camera->GetParallelProjection() &&
    in.RegionOfInterest.EyeInside(frame.PropMatrix, cam.Eye);
  c.StackBricks = UsesStackBricks(in.Volume, plan);
  c.KeepDepth = plan.ShaderBlend == SB_ISOSURFACE && this->KeepFloatResult;
  // Front to back, termination tests stop pixels between draws: with one draw (one brick, one
  // region) there is nothing to stop, and the tests (a full pass and a synchronous query) are
  // left out; the draw is the same.
  c.FrontToBack = frame.FrontToBack;
  c.Terminate = false;
  for (int p = 0; p < frame.NumberOfPasses; ++p)
  {
    c.Terminate = c.Terminate || (frame.FrontToBack && frame.Passes[p].Draws.size() > 1);
  }
  c.FirstTable = plan.ComponentMode == COMPONENTS_DEPENDENT_RGBA ? 3 : 0;
  // Composite slabs of one component, post-classified, take their opacity as 1 - exp(-tau e)
  // from the extinction table where it interpolates as closely as the opacity table.
  c.Extinction = plan.ShaderBlend == SB_COMPOSITE && plan.Components == 1 && !plan.PreIntegrate &&
    frame.ThinAxis < 0 && !plan.LabelMap && !plan.Transfer2D && in.Tables.ExtinctionExact();
  c.UnitDistance = property->GetScalarOpacityUnitDistance(0);
  c.Input = &in.Volume;
  c.Tables = &in.Tables;
  c.Chords = &in.Chords;
  c.Region = &in.RegionOfInterest;
  c.Mask = plan.MaskInput ? &in.Mask : nullptr;
  c.Termination = &in.Termination;
  c.Output = &in.Output;
  c.Stats = stats;
  ComputeSliceTerms(this, this->ClippingPlanes, in.WarnedPlanes, c);
  const bool twoStacks = frame.NumberOfPasses == 2;
  ResolveTerms& resolve = c.Resolve;
  // Isosurfaces and the slice blend accumulate premultiplied colour and opacity.
  resolve.ShaderBlend = plan.ShaderBlend == SB_ISOSURFACE || plan.ShaderBlend == SB_SLICE
    ? SB_COMPOSITE
    : plan.ShaderBlend;
  resolve.Table = in.Tables.GetTable(c.FirstTable);
  resolve.ValueToTable = c.Slice.ValueToTables[0];
  resolve.Accumulation = in.Composite.GetAccumulation(0);
  resolve.Accumulation2 = in.Composite.GetAccumulation(1);
  resolve.SecondWeight = twoStacks ? frame.SecondWeight : 0.0;
  resolve.Width = width;
  resolve.Height = height;
  resolve.KeepFloat = this->KeepFloatResult;

  BeginSlicingState(state);
  // Every target before any texture is activated (allocating binds on the active unit).
  bool ok = in.Chords.Prepare(win, width, height, true) &&
    in.Composite.PrepareTargets(win, width, height, twoStacks, c.KeepDepth) &&
    (!c.Terminate || in.Termination.Prepare(win, width, height)) &&
    (!c.Extinction || in.Tables.UploadExtinction(win, stats));
  c.Clock->Mark(vtkTextureSliceRenderStatistics::PART_SETUP);
  // Every pass (stack) of every segment of the rays (one, or under depth peeling two).
  for (int run = 0; run < c.Segments * frame.NumberOfPasses && ok; ++run)
  {
    ok = in.Composite.Draw(c, run);
  }
  if (ok)
  {
    stats->SetGradientsUsed(plan.Gradients);
    stats->SetExtinctionTableUsed(c.Extinction);
    stats->SetSlicesDrawn(c.SlicesDrawn);
    stats->SetPolygonsDrawn(c.PolygonsDrawn);
    stats->SetVerticesDrawn(c.VerticesDrawn);
    stats->SetStacksDrawn(c.StacksDrawn);
    if (plan.AxisAligned && !c.StackBricks)
    {
      stats->SetBricksDrawn(1);
      stats->SetNumberOfBricks(1);
    }
  }
  // Resolve: the float result (when kept) and the blend into VTK's framebuffer; under depth
  // peeling, the segments into the pass's targets.
  ok =
    in.Output.Finish(win, resolve, c.Peeling, vol, c.PeelStage, c.Segments, originX, originY, ok);
  c.Clock->Mark(vtkTextureSliceRenderStatistics::PART_OUTPUT);
  stats->SetPeelingStage(c.PeelStage);
  if (timing)
  {
    in.EndTiming();
  }
  if (!ok)
  {
    vtkErrorMacro("The slicing passes could not be set up (float target or shaders failed)");
    return;
  }
  stats->SetRendered(true);
}

//------------------------------------------------------------------------------
// Several volumes in one scene: see vtkTextureSliceMultiVolumePass.
void vtkTextureSliceVolumeMapper::RenderMultiVolume(vtkRenderer* ren, vtkMultiVolume* multi)
{
  this->Internal->MultiVolume.Render(ren, multi, this->Internal->Statistics);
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
  os << indent
     << "SpecularModel: " << (this->SpecularModel == SPECULAR_PHONG ? "Phong" : "Blinn-Phong")
     << "\n";
  os << indent << "TargetError: " << this->TargetError << "\n";
  os << indent << "MaxMemoryInBytes: " << this->MaxMemoryInBytes << "\n";
  os << indent << "KeepFloatResult: " << this->KeepFloatResult << "\n";
  os << indent << "ProfileFrameParts: " << this->ProfileFrameParts << "\n";
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "AutoAdjustSlices: " << this->AutoAdjustSlices << "\n";
  os << indent << "EarlyTermination: " << this->EarlyTermination << " at opacity "
     << this->EarlyTerminationOpacity << "\n";
  os << indent << "SlabsPerPolygon: " << this->SlabsPerPolygon << "\n";
  os << indent << "LastRenderStatistics:\n";
  this->Internal->Statistics->PrintSelf(os, indent.GetNextIndent());
}
