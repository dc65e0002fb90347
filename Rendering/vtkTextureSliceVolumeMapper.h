/**
 * @class   vtkTextureSliceVolumeMapper
 * @brief   Direct volume rendering of vtkImageData by texture slicing, accurate to the
 *          emission–absorption integral.
 *
 * A drop-in vtkVolumeMapper: put it in a vtkVolume where a vtkGPUVolumeRayCastMapper stood. The
 * view-aligned mode cuts the volume box into polygons parallel to the viewport on a fixed world
 * lattice (vtkViewAlignedSliceGeometry), samples one 3D texture with the volume property's
 * interpolation, classifies each sample through the transfer-function table
 * (vtkTransferFunctionAdaptor, premultiplied colour), corrects its opacity for the length of the
 * pixel's own ray through the slice's slab (the half-way planes to its neighbours, clamped to the
 * pixel's exact chord through the volume, computed once per frame: the slabs tile every ray), and
 * blends the slices back to front into a 32-bit float target. The float result is composited
 * once into VTK's framebuffer over what is there; opaque geometry drawn before the volume hides
 * what lies behind it (the opaque pass's depth).
 *
 * The axis-aligned mode (SetSlicingModeToAxisAligned()) uses no 3D texture: stack a is a 2D
 * texture array with one layer per voxel plane along index axis a, uploaded the first time a
 * view needs it and kept while MaxMemoryInBytes allows (a stack the view does not need is
 * evicted to make room; a volume above the budget or the 2D texture limits is drawn brick by
 * brick, each brick with its own stacks, bricks without a visible block skipped). Each frame draws
 * the quads of the stack most parallel to the view (vtkAxisAlignedSliceGeometry: SlicesPerVoxel
 * quads per smallest voxel spacing, so that every stack's quads lie the same world distance apart;
 * linear interpolation blends a quad's two planes, nearest takes the closest), each standing for
 * its slab clamped to the pixel's chord with the opacity corrected per pixel for the ray's own
 * length through it (spacing / |cos theta|). Within StackBlendBand degrees of a major-axis switch
 * the two candidate stacks are both drawn and their pictures mixed, so the image does not jump.
 *
 * Blend modes (vtkVolumeMapper::SetBlendMode) as vtkGPUVolumeRayCastMapper gives them:
 * composite; maximum and minimum intensity (the extreme scalar along the ray, then classified);
 * additive (the sum of opacity × normalized scalar × segment / unit distance, shown as gray);
 * average (the opacity-weighted normalized scalar averaged over the ray length inside the
 * average range); isosurface (the property's iso values, at most 8: every crossing inside a slab
 * is located by root refinement between the slab's ends, never snapped to a slice, and
 * composited front to back with the iso value's colour and opacity, uncorrected; with
 * KeepFloatResult, GetDepthResult() holds the front-most crossing's depth). Nearest and linear
 * interpolation follow vtkVolumeProperty.
 *
 * Shading (vtkVolumeProperty::ShadeOn(), composite and isosurfaces, one-component data): Phong
 * with the property's ambient, diffuse, specular and specular power and the renderer's lights
 * (up to 6 that are on: the headlight as VTK's ray caster lights it, from the eye; directional
 * and positional lights with attenuation and cone), two-sided when the renderer is; the normal
 * is the gradient by central differences one voxel either side along each index axis, taken to
 * world space with the spacing, direction matrix and prop matrix (in the axis-aligned mode from
 * the 2D texture stack alone); the ambient term is the coefficient times the colour, as in VTK's
 * mappers. Gradient opacity multiplies a sample's opacity by the gradient opacity function at
 * |gradient| times the mean voxel spacing, over [0, a quarter of the scalar range] as VTK's ray
 * caster tabulates it.
 *
 * Data: point or cell scalars of every numeric type (vtkScalarTextureEncoder: 8/16-bit data stays
 * integer-normalized, wider types are shifted and scaled into float), 1 to 4 components:
 * independent components each through its own functions, unit distance and weight (mixed per
 * sample as vtkGPUVolumeRayCastMapper mixes them), dependent two components (colour of the first,
 * opacity of the second) and dependent unsigned char RGBA (colour direct, opacity of the
 * fourth); NaN/±Inf voxels are transparent (with linear interpolation, the slab of every sample
 * whose filter touches one). The volume texture is uploaded only when the data changes, the
 * transfer-function table only when the transfer function changes; a camera move uploads nothing.
 *
 * View-aligned mode, work skipped: a volume above MaxMemoryInBytes or GL_MAX_3D_TEXTURE_SIZE is
 * drawn in bricks (vtkVolumeBrickLayout) resident in an LRU texture cache
 * (vtkTextureSliceBrickCache); blocks the transfer function leaves transparent are not drawn and
 * bricks without a visible block not uploaded (SetEmptySpaceSkipping()); composite and
 * isosurfaces go front to back and stop where a pixel is opaque (SetEarlyTermination()); a
 * volume out of view or with nothing visible draws nothing; interactive frames draw fewer slices
 * (SetAutoAdjustSlices()). Each slab is counted by the region that holds its sample, so bricks
 * and skipping leave the image as one texture gives it.
 *
 * Supports: view-aligned and axis-aligned slicing, SlicesPerVoxel over- and subsampling, parallel
 * and perspective cameras (inside the volume too), clipping planes, cropping (every region flag of
 * SetCroppingRegionFlags), opaque geometry
 * (multisampled framebuffers too), the blend modes above, GetLastRenderStatistics(), a float copy
 * of the last image (SetKeepFloatResult), shading, gradient opacity, isosurfaces, pre-integration
 * (composite, both modes), regions of interest (SetRegionOfInterest), several volumes in one scene
 * (SetInputData(port, image) with a vtkTextureSliceMultiVolume), translucent geometry composited
 * in depth through VTK's dual depth peeling for volumes (vtkRenderer::UseDepthPeelingForVolumes:
 * each call draws the parts of the rays the pass's stage asks for). Does not support yet: blend
 * modes other than composite, shading, gradient opacity and pre-integration for multi-component
 * data; more than 8 iso values; a shaded slice blend (SLICE_BLEND draws the volume property's
 * SliceFunction plane unshaded: each pixel the transfer function at the ray's crossing of it);
 * shading and isosurfaces of point data one sample thick along an axis (drawn as VTK's ray
 * caster draws it: one sample per ray at its plane, the opacity of one sample distance, the
 * slice spacing); flat along two axes (nothing is drawn); a 2D transfer function and
 * UseClippedVoxelIntensity (each named in a warning).
 */
#ifndef vtkTextureSliceVolumeMapper_h
#define vtkTextureSliceVolumeMapper_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkVolumeMapper.h"

#include <memory> // for std::unique_ptr

class vtkDataArray;
class vtkDataSet;
class vtkDualDepthPeelingPass;
class vtkOpenGLFramebufferObject;
class vtkTextureObject;
class vtkInformation;
class vtkMultiVolume;
class vtkImageData;
class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkTextureSliceRenderStatistics;
class vtkVolumeProperty;
namespace lamina
{
struct FramePlan;
struct SliceFrame;
}

class LAMINAVOLUMESLICING_EXPORT vtkTextureSliceVolumeMapper : public vtkVolumeMapper
{
public:
  static vtkTextureSliceVolumeMapper* New();
  vtkTypeMacro(vtkTextureSliceVolumeMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Slicing modes.
  enum SlicingModes
  {
    AXIS_ALIGNED = 0, ///< three stacks of 2D-texture quads, one per volume axis
    VIEW_ALIGNED = 1, ///< polygons parallel to the viewport, one 3D texture
  };

  ///@{
  /// The slicing mode. Default is VIEW_ALIGNED.
  vtkSetClampMacro(SlicingMode, int, AXIS_ALIGNED, VIEW_ALIGNED);
  vtkGetMacro(SlicingMode, int);
  void SetSlicingModeToAxisAligned() { this->SetSlicingMode(AXIS_ALIGNED); }
  void SetSlicingModeToViewAligned() { this->SetSlicingMode(VIEW_ALIGNED); }
  ///@}

  ///@{
  /**
   * Slices per voxel spacing along the slicing direction: 1 puts one slice per voxel (the
   * smallest world-space voxel edge), 8 oversamples, 0.5 subsamples. 0 lets the mapper choose,
   * for composite blending, the fewest that meet TargetError (vtkSliceCountEstimator simulates
   * the slabs along rays through the data and the transfer function, post-classified or
   * pre-integrated; recomputed only when they change); the other blend modes then take 1. The
   * choice and its estimated error are in GetLastRenderStatistics(). Default is 1.
   */
  vtkSetClampMacro(SlicesPerVoxel, double, 0.0, 1024.0);
  vtkGetMacro(SlicesPerVoxel, double);
  /// The RMSE (premultiplied RGBA) the automatic slice count aims at. Default 2e-3.
  vtkSetClampMacro(TargetError, double, 1e-6, 0.5);
  vtkGetMacro(TargetError, double);
  ///@}

  ///@{
  /**
   * Axis-aligned mode: the half-width, in degrees, of the band around a major-axis switch (45
   * degrees between two stack normals) where the two candidate stacks are both drawn and their
   * pictures mixed, the second with weight 0.5 at the switch falling smoothly to 0 at the band's
   * edge (vtkAxisAlignedSliceGeometry::GetBlendWeight()), so the image does not jump where the
   * stack changes. 0 turns the blend off (one stack, a jump at the switch). Default is 2.
   */
  vtkSetClampMacro(StackBlendBand, double, 0.0, 45.0);
  vtkGetMacro(StackBlendBand, double);
  ///@}

  ///@{
  /**
   * Pre-integrated transfer function (Engel, Kraus & Ertl 2001), composite blending of
   * one-component data in both modes: each slab is integrated as two segments along each of which
   * the scalar runs linearly, from the value at the slab's front to the slice's own sample and from
   * there to the value at its back (the ends sampled on the pixel's ray), each looked up in
   * vtkTransferFunctionAdaptor's 2D table (attenuation inside the segment included) built for the
   * full-quality slice spacing, corrected per pixel for its own length (exact for a constant
   * scalar) and composited front to back. The middle sample is the one the slice reads anyway; it
   * finds the field's bends inside the slab (a narrow peak crossed and left between the ends).
   * Second-order accurate where the post-classified slab is first order (a step in the transfer
   * function); empty-space skipping is off while it is on (a slab reaches half a slice beyond its
   * block); bricks carry three ghost texels, as for isosurfaces. Multi-component data is drawn
   * post-classified, with a warning. Default off.
   */
  vtkSetMacro(PreIntegration, bool);
  vtkGetMacro(PreIntegration, bool);
  vtkBooleanMacro(PreIntegration, bool);
  ///@}

  /// The specular term of gradient shading.
  enum SpecularModels
  {
    SPECULAR_BLINN_PHONG = 0, ///< (N.H)^p, H halfway between the light and the viewer
    SPECULAR_PHONG = 1,       ///< (R.V)^p, R the direction to the light mirrored about N
  };

  ///@{
  /**
   * The specular term of gradient shading (composite and isosurfaces, both modes), with the
   * property's Specular and SpecularPower. Default: GetVTKSpecularModel(), the term of the GPU ray
   * caster of the VTK Lamina was built against: Blinn-Phong in VTK 9.1, Phong in ParaView 5.11's
   * VTK 9.2 and in VTK 9.3. With a headlight N.H is the cosine of the angle between N and the view
   * and R.V the cosine of twice it, so Phong's highlight is the narrower.
   * vtkVolumeReferenceIntegrator has the same setting.
   */
  vtkSetClampMacro(SpecularModel, int, SPECULAR_BLINN_PHONG, SPECULAR_PHONG);
  vtkGetMacro(SpecularModel, int);
  void SetSpecularModelToBlinnPhong() { this->SetSpecularModel(SPECULAR_BLINN_PHONG); }
  void SetSpecularModelToPhong() { this->SetSpecularModel(SPECULAR_PHONG); }
  static int GetVTKSpecularModel();
  ///@}

  ///@{
  /**
   * Texture memory budget in bytes for the volume: the 3D texture or the resident 3D bricks
   * (view-aligned), or all the stacks resident at once (axis-aligned: up to three times the
   * volume) or the resident stack bricks. A volume whose one copy does not fit (or that exceeds
   * GL's texture size limits) is drawn in bricks of at most an eighth of the budget, swapped
   * through a least-recently-used cache (vtkTextureSliceBrickCache); a budget that cannot hold one
   * brick is refused with an error. Default is 1 GiB.
   */
  vtkSetMacro(MaxMemoryInBytes, vtkIdType);
  vtkGetMacro(MaxMemoryInBytes, vtkIdType);
  ///@}

  ///@{
  /**
   * Fewer slices while the user interacts: when the renderer allocates this volume less than a
   * second (VTK's interactors raise the window's DesiredUpdateRate during interaction), the slice
   * count is scaled by the allocated time over the GPU time a full-quality frame took (measured,
   * GL_TIME_ELAPSED), down to 1/16; the still frame (StillUpdateRate) restores full quality. The
   * factor used is GetLastRenderStatistics()->GetSliceReduction(). Default on, as
   * vtkGPUVolumeRayCastMapper's AutoAdjustSampleDistances.
   */
  vtkSetMacro(AutoAdjustSlices, bool);
  vtkGetMacro(AutoAdjustSlices, bool);
  vtkBooleanMacro(AutoAdjustSlices, bool);
  ///@}

  ///@{
  /**
   * Early termination (view-aligned composite and isosurfaces): the slices are composited front
   * to back (premultiplied UNDER, the same picture as OVER back to front), and every 16 slices
   * the pixels whose opacity has reached EarlyTerminationOpacity are closed to the slices behind
   * (a depth test, so their fragments are not shaded; the test between slices runs while the
   * last frame saw at least 1% of the viewport terminate, the final count every frame). What is
   * left out changes a pixel by at most 1 - EarlyTerminationOpacity: by default 1e-4, well inside
   * VTK's ray casters' own threshold (they stop at 1 - 1/255, an error of up to 3.9e-3), so the
   * accuracy against the exact integral holds. Off: back to front, every slice. Default on, opacity
   * 0.9999.
   */
  vtkSetMacro(EarlyTermination, bool);
  vtkGetMacro(EarlyTermination, bool);
  vtkBooleanMacro(EarlyTermination, bool);
  vtkSetClampMacro(EarlyTerminationOpacity, double, 0.5, 1.0);
  vtkGetMacro(EarlyTerminationOpacity, double);
  ///@}

  ///@{
  /**
   * Thick slabs: one polygon stands for up to this many consecutive slices of a region, and
   * its fragment composites their slabs along its own ray in registers and blends once, so a
   * frame rasterises, fetches the chord and blends a float pixel once per group instead of once
   * per slice. The slabs and their samples are the ones the separate slices take, so the picture
   * is the same within float rounding (not in stack bricks, nor with nearest interpolation in
   * the axis-aligned mode: one slice per polygon there). 1: every slice a polygon of its own.
   * 0 (the default): the mapper's choice, from what it measured on llvmpipe (docs/performance.md):
   * 8 in the view-aligned mode for post-classified composite, additive and average frames
   * without shading, 1 otherwise (where a fragment's longer walk costs more than the passes it
   * saves: MIP, MinIP and isosurfaces, pre-integration, shading, the axis-aligned mode).
   */
  vtkSetClampMacro(SlabsPerPolygon, int, 0, 16);
  vtkGetMacro(SlabsPerPolygon, int);
  ///@}

  ///@{
  /**
   * Empty-space skipping (view-aligned mode): blocks whose scalar range the transfer function
   * (and the blend mode, see the class comment) leaves transparent are not drawn, and bricks with
   * no visible block are neither drawn nor uploaded. The image is the same either way; off draws
   * every block (for comparisons). Default on.
   */
  vtkSetMacro(EmptySpaceSkipping, bool);
  vtkGetMacro(EmptySpaceSkipping, bool);
  vtkBooleanMacro(EmptySpaceSkipping, bool);
  ///@}

  ///@{
  /**
   * Keep a float copy of each rendered image (premultiplied RGBA over a transparent background,
   * the size of the renderer's viewport, row 0 at the bottom), read back from the float target
   * before it meets the window's 8-bit framebuffer. Costs a readback per frame. Default off.
   */
  vtkSetMacro(KeepFloatResult, bool);
  vtkGetMacro(KeepFloatResult, bool);
  vtkBooleanMacro(KeepFloatResult, bool);
  ///@}

  ///@{
  /**
   * Time every part of a frame (vtkTextureSliceRenderStatistics::GetPartSeconds): the set-up,
   * the scene depth, the chords, the region's crossings, the slices, the termination tests and
   * the output, each finished (glFinish) before the next begins, by the wall clock (the CPU
   * work of the mapper and the driver counts: on llvmpipe the GPU is the CPU). It drains the
   * pipeline between passes, so a profiled frame is a little slower than one not profiled; for
   * benchmarks (lamina-bench's fixed-cost table, `lamina-render --profile`). One volume (not a
   * vtkMultiVolume). Default off.
   */
  vtkSetMacro(ProfileFrameParts, bool);
  vtkGetMacro(ProfileFrameParts, bool);
  vtkBooleanMacro(ProfileFrameParts, bool);
  ///@}

  ///@{
  /**
   * The image of input port `port` (0 to 3): several volumes in one scene, each drawn with the
   * vtkVolume a vtkTextureSliceMultiVolume holds for that port (VTK's vtkMultiVolume
   * convention; SetInputConnection(port, output) works as well). Port 0 is SetInputData(image)'s.
   * Several volumes are composited together, each clamped to its own box and sampled through
   * its own matrix and property, their media adding up where they overlap (composite); in
   * maximum, minimum, average and additive blending each volume's picture as if drawn alone, the
   * pictures added (VTK's independent components in those modes). Both slicing modes (the
   * axis-aligned mode's slices normal to the world axis nearest the view). One-component point
   * data, each volume in one texture, or in bricks beyond GL's texture size or where the volumes
   * do not fit MaxMemoryInBytes together; pre-integration and the automatic slice count per
   * volume; clipping planes cut every volume, cropping and a region of interest
   * (SetRegionOfInterest) the volume of port 0.
   */
  using vtkVolumeMapper::SetInputData;
  void SetInputData(int port, vtkImageData* image);
  ///@}

  ///@{
  /**
   * A region of interest: only the part of the volume inside it is drawn (OpenGL Volumizer's
   * volume *geometry*). A vtkUnstructuredGrid of VTK_TETRA cells (their union) or a closed
   * vtkPolyData surface (what it encloses), in the coordinates of the input's points (the
   * image's physical coordinates: the region moves with the data and the vtkVolume's matrix);
   * see vtkRegionOfInterestSurface. Every slab is clamped per pixel to the parts of the pixel's
   * ray inside the region, found by depth-peeling the region's boundary (up to 8 crossings
   * per pixel; a warning names a region with more), so the image is the region's exact
   * restriction; the slices are cut only within the region's bounds, so a smaller region draws
   * fewer of them. Both slicing modes, every blend mode, bricks; with several volumes
   * (SetInputData(port, image)) it cuts the volume of port 0. A region the surface class
   * rejects is reported and nothing is drawn. Held, not copied; its changes are seen. Default
   * nullptr: the whole volume.
   */
  void SetRegionOfInterest(vtkDataSet* region);
  vtkDataSet* GetRegionOfInterest();
  ///@}

  /// The mask types (SetMaskType), as vtkGPUVolumeRayCastMapper numbers them.
  enum MaskTypes
  {
    BinaryMaskType = 0,  ///< drawn only where the mask is > 0
    LabelMapMaskType = 1 ///< the mask's labels select the transfer functions
  };

  ///@{
  /**
   * A mask, as vtkGPUVolumeRayCastMapper takes one: a vtkImageData of one value per volume
   * sample (point scalars for point data, cell scalars for cell data, one component, the same
   * dimensions; taken sample for sample, its origin and spacing unused), each value holding over
   * its nearest sample's cell. BinaryMaskType (the default): the volume is drawn only where the
   * mask is > 0 (every blend mode; each slab clamped along its own ray to the cells it keeps).
   * LabelMapMaskType (composite blending of one component, as VTK's ray caster draws it): the
   * values are labels (integers 0 to 65535) and a sample takes its label's functions, label 0
   * the property's own, label l the property's GetLabelColor(l) and GetLabelScalarOpacity(l)
   * (the property's where it has none), mixed with the property's by MaskBlendFactor (1, the
   * default: the label's alone; 0: the property's); each slab composited piece by piece, cut
   * where its ray crosses a label's cell. Label opacities are corrected for each slab's length
   * as 1D ones are; VTK 9.1's ray caster does not correct them, so the two agree at a sample
   * distance of one ScalarOpacityUnitDistance. Not supported yet: label gradient opacity, a
   * mask beyond GL_MAX_3D_TEXTURE_SIZE (the mask is one texture, also when the volume is drawn
   * in bricks), pre-integration with a label map (post-classified; each named in a warning).
   * A mask that cannot be used is an error naming what is wrong; nothing is drawn. Held, not
   * copied; its changes are seen. Default nullptr.
   */
  void SetMaskInput(vtkImageData* mask);
  vtkImageData* GetMaskInput();
  vtkSetClampMacro(MaskType, int, BinaryMaskType, LabelMapMaskType);
  vtkGetMacro(MaskType, int);
  void SetMaskTypeToBinary() { this->SetMaskType(BinaryMaskType); }
  void SetMaskTypeToLabelMap() { this->SetMaskType(LabelMapMaskType); }
  vtkSetClampMacro(MaskBlendFactor, float, 0.0f, 1.0f);
  vtkGetMacro(MaskBlendFactor, float);
  ///@}

  /// The float copy of the last image (empty unless KeepFloatResult is on and a render drew).
  vtkImageData* GetFloatResult();

  /**
   * ISOSURFACE_BLEND with KeepFloatResult on: per pixel (the float result's layout, one float
   * "Depth") the view depth of the front-most iso crossing drawn, i.e. its distance from the
   * camera position along the direction of projection in world units; +inf where the ray
   * crosses no iso value. In the axis-aligned mode near a stack switch, the major stack's.
   * Empty otherwise.
   */
  vtkImageData* GetDepthResult();

  /// What the last render did.
  vtkTextureSliceRenderStatistics* GetLastRenderStatistics();

  /// vtkVolumeMapper API.
  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;
  vtkMTimeType GetMTime() override;

protected:
  vtkTextureSliceVolumeMapper();
  ~vtkTextureSliceVolumeMapper() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  int SlicingMode = VIEW_ALIGNED;
  double SlicesPerVoxel = 1.0;
  double StackBlendBand = 2.0;
  bool PreIntegration = false;
  int SpecularModel = GetVTKSpecularModel();
  vtkIdType MaxMemoryInBytes = vtkIdType(1) << 30;
  bool KeepFloatResult = false;
  bool ProfileFrameParts = false;
  bool EmptySpaceSkipping = true;
  double TargetError = 2e-3;
  bool AutoAdjustSlices = true;
  bool EarlyTermination = true;
  int SlabsPerPolygon = 0;
  double EarlyTerminationOpacity = 0.9999;
  int MaskType = BinaryMaskType;
  float MaskBlendFactor = 1.0f;

private:
  vtkTextureSliceVolumeMapper(const vtkTextureSliceVolumeMapper&) = delete;
  using SliceFrame = lamina::SliceFrame;
  bool PrepareFrame(vtkVolume* vol, vtkImageData* input, const int dims[3], SliceFrame& frame);
  double InteractiveReduction(vtkVolume* vol);
  bool PrepareVolume(
    vtkOpenGLRenderWindow* win, vtkVolumeProperty* property, const lamina::FramePlan& plan);
  bool ChooseSliceCount(
    vtkRenderer* ren, vtkVolume* vol, vtkVolumeProperty* property, const lamina::FramePlan& plan);
  int BuildFrame(vtkOpenGLRenderWindow* win, vtkRenderer* ren, vtkVolume* vol,
    vtkVolumeProperty* property, const lamina::FramePlan& plan, SliceFrame& frame);
  void FitStacksInBudget(const lamina::FramePlan& plan, SliceFrame& frame);
  void DrawFrame(vtkOpenGLRenderWindow* win, vtkRenderer* ren, vtkVolume* vol,
    vtkVolumeProperty* property, const lamina::FramePlan& plan, SliceFrame& frame);
  void RenderMultiVolume(vtkRenderer* ren, vtkMultiVolume* multi);
  void operator=(const vtkTextureSliceVolumeMapper&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
