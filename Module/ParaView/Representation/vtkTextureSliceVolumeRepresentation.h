/**
 * @class   vtkTextureSliceVolumeRepresentation
 * @brief   ParaView's image volume representation, drawn by Lamina's texture-slicing mapper.
 *
 * The "Slice Volume" representation of image data (LaminaSliceVolume.xml): everything
 * vtkImageVolumeRepresentation does — the transfer functions, shading, cropping, isosurface
 * values, the outline where a rank has no data, the partition bounds ParaView's ordered
 * compositing sorts the ranks by — with a vtkTextureSliceVolumeMapper in place of ParaView's
 * ray-casting mapper, and the mapper's own settings: slicing mode, slices per voxel, the stack
 * blend band, the texture-memory budget, empty-space skipping, early termination, interactive
 * slice reduction, and all of its blend modes (ParaView's own volume representation offers
 * composite, isosurface and slice only; this one adds maximum and minimum intensity, average and
 * additive, and has no slice mode).
 *
 * Under ParaView's MPI engine (pvbatch, pvserver) each rank renders the piece of the image it
 * holds and ParaView composites the ranks' pictures in visibility order (IceT, ordered
 * compositing by the pieces' bounds). The view-aligned slices lie on one world-anchored lattice,
 * so the pieces' slices continue one another across their shared faces.
 *
 * A region of interest (the RegionOfInterest input, port 1: a vtkUnstructuredGrid of tetrahedra
 * or a closed vtkPolyData surface, in the image's data coordinates, e.g. a reader of a .vtu or
 * .vtp file or any source in the pipeline) restricts the volume to its inside
 * (vtkTextureSliceVolumeMapper::SetRegionOfInterest). Under MPI the ranks' pieces of the region
 * are gathered first, so that every rank cuts its piece of the image by the whole region.
 */
#ifndef vtkTextureSliceVolumeRepresentation_h
#define vtkTextureSliceVolumeRepresentation_h

#include "LaminaSliceRepresentationModule.h" // for export macro
#include "vtkImageVolumeRepresentation.h"

class vtkTextureSliceVolumeMapper;

class LAMINASLICEREPRESENTATION_EXPORT vtkTextureSliceVolumeRepresentation
  : public vtkImageVolumeRepresentation
{
public:
  static vtkTextureSliceVolumeRepresentation* New();
  vtkTypeMacro(vtkTextureSliceVolumeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Forwarded to the mapper (vtkTextureSliceVolumeMapper's documentation says what each does).
  void SetSlicingMode(int mode);
  void SetSlicesPerVoxel(double slicesPerVoxel);
  void SetStackBlendBand(double degrees);
  void SetMaxTextureMemoryMB(int megabytes);
  void SetEmptySpaceSkipping(bool on);
  void SetEarlyTermination(bool on);
  void SetAutoAdjustSlices(bool on);
  void SetPreIntegration(bool on);
  ///@}

  /**
   * The blend mode (vtkVolumeMapper::BlendModes: composite, maximum and minimum intensity,
   * average, additive, isosurface). With several ranks, ParaView composites the ranks' pictures
   * OVER one another in visibility order: right for composite and isosurfaces, not for the
   * others (a maximum over ranks is not an OVER of their maxima); choosing one of those with
   * more than one rank warns.
   */
  void SetBlendMode(int mode);

  /**
   * ParaView's 2D transfer function over the gradient magnitude (on, the default) or over a
   * second array (off): the mapper draws the gradient magnitude's only, so turning it off warns
   * (the 2D function is still drawn over the gradient magnitude).
   */
  void SetUseGradientForTransfer2D(bool use);

  /// The region of interest's connection (port 1) removed: the whole volume is drawn.
  void RemoveRegionOfInterest() { this->SetInputConnection(1, nullptr); }

  /// The mapper this representation renders with.
  vtkTextureSliceVolumeMapper* GetSliceMapper();

protected:
  vtkTextureSliceVolumeRepresentation();
  ~vtkTextureSliceVolumeRepresentation() override;

  /// Port 1: the region of interest (optional, vtkUnstructuredGrid or vtkPolyData).
  int FillInputPortInformation(int port, vtkInformation* info) override;
  /// The region of interest gathered (every rank's piece) and given to the mapper, then the
  /// superclass's.
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

private:
  vtkTextureSliceVolumeRepresentation(const vtkTextureSliceVolumeRepresentation&) = delete;
  void operator=(const vtkTextureSliceVolumeRepresentation&) = delete;
};

#endif
