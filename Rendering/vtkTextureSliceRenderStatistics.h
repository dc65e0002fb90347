/**
 * @class   vtkTextureSliceRenderStatistics
 * @brief   What the last render of a vtkTextureSliceVolumeMapper did.
 *
 * Tests and benchmarks assert on these numbers: how many slices were drawn, how many bricks were
 * drawn or skipped, how many bytes of texture were uploaded (volume and transfer function
 * separately), the slice spacing used, and the GPU time measured with a GL_TIME_ELAPSED query
 * around the mapper's own draw calls (negative when the driver gave none). Every render resets
 * all of them first, so a render that draws nothing reports zeros.
 */
#ifndef vtkTextureSliceRenderStatistics_h
#define vtkTextureSliceRenderStatistics_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"

class LAMINAVOLUMESLICING_EXPORT vtkTextureSliceRenderStatistics : public vtkObject
{
public:
  static vtkTextureSliceRenderStatistics* New();
  vtkTypeMacro(vtkTextureSliceRenderStatistics, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Zero every counter (GPU time to -1).
  void Reset();

  ///@{
  /// Counters of the last render.
  vtkGetMacro(SlicesDrawn, int);
  vtkGetMacro(VerticesDrawn, vtkIdType);
  vtkGetMacro(BricksDrawn, int);
  vtkGetMacro(BricksSkipped, int);
  vtkGetMacro(VolumeBytesUploaded, vtkIdType);
  vtkGetMacro(TransferFunctionBytesUploaded, vtkIdType);
  vtkGetMacro(SliceSpacing, double);
  vtkGetMacro(GPUTimeSeconds, double);
  vtkGetMacro(Rendered, bool); ///< false when the render drew nothing (bad input, empty scene)
  ///@}

  ///@{
  /**
   * The slice polygons drawn: one per slice, or with thick slabs
   * (vtkTextureSliceVolumeMapper::SetSlabsPerPolygon) one per group of up to that many
   * consecutive slices of a region (SlicesDrawn still counts the slices they stand for).
   */
  vtkGetMacro(PolygonsDrawn, int);
  vtkSetMacro(PolygonsDrawn, int);
  ///@}

  ///@{
  /**
   * The volume's textures: the bytes resident after the render (the 3D texture, or the
   * axis-aligned stacks), and in the axis-aligned mode the stacks uploaded and drawn (bit a:
   * stack a), the major axis (-1 in the view-aligned mode) and the second stack's mix weight
   * (0 when one stack was drawn).
   */
  vtkGetMacro(VolumeTextureBytes, vtkIdType);
  vtkGetMacro(StacksUploaded, int);
  vtkGetMacro(StacksDrawn, int);
  vtkGetMacro(MajorAxis, int);
  vtkGetMacro(SecondStackWeight, double);
  vtkSetMacro(VolumeTextureBytes, vtkIdType);
  vtkSetMacro(StacksUploaded, int);
  vtkSetMacro(StacksDrawn, int);
  vtkSetMacro(MajorAxis, int);
  vtkSetMacro(SecondStackWeight, double);
  ///@}

  ///@{
  /**
   * Bricking and empty-space skipping (view-aligned mode): the bricks the volume is split into
   * (1 when it fits one texture), those uploaded and evicted by this render, the regions of
   * visible blocks drawn, and the blocks and the visible ones (classified against the transfer
   * function). BricksDrawn + BricksSkipped = NumberOfBricks.
   * SliceReduction: the factor the slice count was multiplied by for an interactive frame (1 for
   * a still frame, see vtkTextureSliceVolumeMapper::SetAutoAdjustSlices()).
   * GradientsUsed: whether the frame's shader computed gradients (shading or gradient opacity).
   * ExtinctionTableUsed: whether its slabs took their opacity from the extinction table,
   * 1 - exp(-tau e) with no logarithm (composite, one component, not pre-integrated, where that
   * table interpolates as closely as the opacity table: vtkTransferFunctionAdaptor).
   * TerminatedPixels: pixels whose opacity reached the early-termination threshold (composited
   * front to back; 0 when early termination was not used, or when the frame was one draw of at
   * most 16 slices, where there is nothing to stop between draws and no test runs). BricksOccluded:
   * bricks skipped (not uploaded, not drawn) because every pixel they cover had terminated (an
   * occlusion query).
   */
  vtkGetMacro(NumberOfBricks, int);
  vtkGetMacro(BricksUploaded, int);
  vtkGetMacro(BricksEvicted, int);
  vtkGetMacro(RegionsDrawn, int);
  vtkGetMacro(NumberOfBlocks, int);
  vtkGetMacro(VisibleBlocks, int);
  vtkGetMacro(SliceReduction, double);
  vtkGetMacro(GradientsUsed, bool);
  vtkSetMacro(GradientsUsed, bool);
  vtkGetMacro(ExtinctionTableUsed, bool);
  vtkSetMacro(ExtinctionTableUsed, bool);
  vtkGetMacro(TerminatedPixels, vtkIdType);
  vtkSetMacro(TerminatedPixels, vtkIdType);
  vtkGetMacro(BricksOccluded, int);
  vtkSetMacro(BricksOccluded, int);
  vtkSetMacro(NumberOfBricks, int);
  vtkSetMacro(BricksUploaded, int);
  vtkSetMacro(BricksEvicted, int);
  vtkSetMacro(RegionsDrawn, int);
  vtkSetMacro(NumberOfBlocks, int);
  vtkSetMacro(VisibleBlocks, int);
  vtkSetMacro(SliceReduction, double);
  ///@}

  ///@{
  /**
   * The region of interest (vtkTextureSliceVolumeMapper::SetRegionOfInterest): the most
   * crossings of its boundary any pixel's ray has (the depth-peeling passes that found them;
   * at most 8), 0 without a region.
   */
  vtkGetMacro(RegionLayers, int);
  vtkSetMacro(RegionLayers, int);
  ///@}

  ///@{
  /**
   * VTK's dual depth peeling (translucent geometry with vtkRenderer::UseDepthPeelingForVolumes):
   * the stage this call drew, 1 initializing depth, 2 peeling, 3 alpha blending, 0 none.
   */
  vtkGetMacro(PeelingStage, int);
  vtkSetMacro(PeelingStage, int);
  ///@}

  ///@{
  /// The volumes drawn together (a vtkMultiVolume's inputs; 1 for one vtkVolume).
  vtkGetMacro(NumberOfVolumes, int);
  vtkSetMacro(NumberOfVolumes, int);
  ///@}

  ///@{
  /**
   * The slices per voxel of the still frame (SetSlicesPerVoxel(), or the mapper's choice when
   * that is 0), whether the mapper chose it, the RMSE its estimate expected
   * (vtkSliceCountEstimator; -1 when it did not choose), whether this frame ran the estimator
   * (new data, property or target, or a still frame whose view entered a cell not estimated
   * before; an interactive frame keeps the last cell's choice) and the accumulation's bits per
   * channel (32: float at every choice).
   */
  vtkGetMacro(SlicesPerVoxel, double);
  vtkSetMacro(SlicesPerVoxel, double);
  vtkGetMacro(SlicesChosen, bool);
  vtkSetMacro(SlicesChosen, bool);
  vtkGetMacro(EstimatedError, double);
  vtkSetMacro(EstimatedError, double);
  vtkGetMacro(SlicesEstimated, bool);
  vtkSetMacro(SlicesEstimated, bool);
  vtkGetMacro(AccumulationBits, int);
  vtkSetMacro(AccumulationBits, int);
  ///@}

  ///@{
  /**
   * Where a frame's time went, part by part (vtkTextureSliceVolumeMapper::SetProfileFrameParts;
   * one volume, not a vtkMultiVolume): each part's wall-clock seconds, its GL work finished
   * (glFinish) before the next part begins. PART_SETUP is the mapper's own CPU work and the
   * driver's before the first pass (the plan, uploads, the slices' geometry, the targets);
   * PART_SCENE_DEPTH the opaque scene's depth copied; PART_CHORDS the chord pass;
   * PART_REGION the region of interest's crossings; PART_SLICES the slices themselves (their
   * state, uniforms and draws); PART_TERMINATION the early-termination passes and occlusion
   * queries; PART_OUTPUT the resolve into VTK's framebuffer and the float read-back. All 0 (and
   * GetPartsProfiled() false) when the frame was not profiled.
   */
  enum FramePart
  {
    PART_SETUP,
    PART_SCENE_DEPTH,
    PART_CHORDS,
    PART_REGION,
    PART_SLICES,
    PART_TERMINATION,
    PART_OUTPUT,
    NUMBER_OF_PARTS
  };
  double GetPartSeconds(int part) const
  {
    return part >= 0 && part < NUMBER_OF_PARTS ? this->PartSeconds[part] : 0.0;
  }
  void AddPartSeconds(int part, double seconds);
  /// The part's name as `--stats` prints it: "setup", "scene_depth", ..., "output".
  static const char* GetPartName(int part);
  vtkGetMacro(PartsProfiled, bool);
  vtkSetMacro(PartsProfiled, bool);
  /// A profiled frame's fragment shader invocations in the slices' draws (what was rasterised
  /// and shaded, discarded fragments included; GL_ARB_pipeline_statistics_query), -1 when not
  /// counted (not profiled, or GL lacks the query).
  vtkGetMacro(FragmentsShaded, vtkIdType);
  vtkSetMacro(FragmentsShaded, vtkIdType);
  ///@}

  ///@{
  /// Set by the mapper.
  vtkSetMacro(SlicesDrawn, int);
  vtkSetMacro(VerticesDrawn, vtkIdType);
  vtkSetMacro(BricksDrawn, int);
  vtkSetMacro(BricksSkipped, int);
  vtkSetMacro(VolumeBytesUploaded, vtkIdType);
  vtkSetMacro(TransferFunctionBytesUploaded, vtkIdType);
  vtkSetMacro(SliceSpacing, double);
  vtkSetMacro(GPUTimeSeconds, double);
  vtkSetMacro(Rendered, bool);
  ///@}

  /// Total texture bytes uploaded by the last render.
  vtkIdType GetTextureBytesUploaded() const
  {
    return this->VolumeBytesUploaded + this->TransferFunctionBytesUploaded;
  }

protected:
  vtkTextureSliceRenderStatistics() = default;
  ~vtkTextureSliceRenderStatistics() override = default;

  int SlicesDrawn = 0;
  int PolygonsDrawn = 0;
  vtkIdType VerticesDrawn = 0;
  int BricksDrawn = 0;
  int BricksSkipped = 0;
  vtkIdType VolumeBytesUploaded = 0;
  vtkIdType TransferFunctionBytesUploaded = 0;
  double SliceSpacing = 0.0;
  double GPUTimeSeconds = -1.0;
  bool Rendered = false;
  double PartSeconds[NUMBER_OF_PARTS] = {};
  bool PartsProfiled = false;
  vtkIdType FragmentsShaded = -1;
  vtkIdType VolumeTextureBytes = 0;
  int StacksUploaded = 0;
  int StacksDrawn = 0;
  int MajorAxis = -1;
  double SecondStackWeight = 0.0;
  int NumberOfBricks = 0;
  int BricksUploaded = 0;
  int BricksEvicted = 0;
  int RegionsDrawn = 0;
  int RegionLayers = 0;
  int NumberOfVolumes = 1;
  int PeelingStage = 0;
  int NumberOfBlocks = 0;
  int VisibleBlocks = 0;
  double SliceReduction = 1.0;
  double SlicesPerVoxel = 0.0;
  bool SlicesChosen = false;
  double EstimatedError = -1.0;
  bool SlicesEstimated = false;
  int AccumulationBits = 32;
  bool GradientsUsed = false;
  bool ExtinctionTableUsed = false;
  vtkIdType TerminatedPixels = 0;
  int BricksOccluded = 0;

private:
  vtkTextureSliceRenderStatistics(const vtkTextureSliceRenderStatistics&) = delete;
  void operator=(const vtkTextureSliceRenderStatistics&) = delete;
};

#endif
