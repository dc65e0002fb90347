/**
 * @class   vtkMultiVolumeReferenceIntegrator
 * @brief   fp64 emission-absorption integral of several overlapping volumes together: the ground
 *          truth for vtkMultiVolume scenes.
 *
 * Where volumes overlap their media add up: extinction mu = sum_i mu_i(s_i), emission
 * sum_i mu_i c_i, with mu_i = -ln(1 - alpha_i(s_i)) / u_i from volume i's scalar opacity per
 * ScalarOpacityUnitDistance u_i and c_i its colour, each evaluated directly from volume i's
 * vtkVolumeProperty (component 0) at its own field s_i (trilinear or nearest, as the property
 * says) through its own volume matrix. One ray per pixel centre from the near to the far plane
 * (as vtkVolumeReferenceIntegrator's rays). The ray is cut at every volume's box faces and cell
 * faces (where a trilinear field changes its polynomial form), each piece in equal sub-steps of at
 * most 1/StepsPerVoxel of the finest voxel spacing, integrated by the midpoint rule with the exact
 * exponential of each sub-step (second order: at the default 32 steps per voxel within 1e-5 of
 * vtkVolumeReferenceIntegrator's closed form for one volume, see the tests). One-component point
 * data; a volume may be restricted to a region of interest (its parts of each ray,
 * vtkRegionOfInterestSurface::GetIntervals, cut the ray too).
 *
 * The other blend modes (BlendMode: maximum, minimum, average and additive intensity) have no
 * shared medium: each volume is integrated alone, exactly, by vtkVolumeReferenceIntegrator in
 * that blend mode (its own matrix, region, AverageIPScalarRange, its scalars normalized over
 * their own finite range), and the pictures add, each channel clamped to [0, 1]: as VTK's GPU
 * ray caster combines independent components in these modes (each component's maximum or
 * minimum classified by its own functions, premultiplied, summed; the average and additive
 * values summed), with every weight 1. A pixel no volume covers stays transparent. Output:
 * ImageSize[0] x ImageSize[1] x 1, "RGBA" doubles, premultiplied, row 0 at the bottom. Threads over
 * rows (vtkSMPTools; each thread copies the transfer functions); results do not depend on the
 * thread count.
 *
 * Bad input (no volume, an image without one-component point scalars, no camera, a singular
 * matrix, a unit distance <= 0) is reported with vtkErrorMacro; Render() then returns 0.
 *
 * @sa vtkVolumeReferenceIntegrator vtkTextureSliceMultiVolume
 */
#ifndef vtkMultiVolumeReferenceIntegrator_h
#define vtkMultiVolumeReferenceIntegrator_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkCamera.h"                 // for the smart-pointer Set/Get macros
#include "vtkNew.h"                    // for the output
#include "vtkObject.h"
#include "vtkSmartPointer.h" // for the inputs

#include <vector> // for the inputs

class vtkDataSet;
class vtkImageData;
class vtkMatrix4x4;
class vtkVolumeProperty;

class LAMINAVOLUMESLICING_EXPORT vtkMultiVolumeReferenceIntegrator : public vtkObject
{
public:
  static vtkMultiVolumeReferenceIntegrator* New();
  vtkTypeMacro(vtkMultiVolumeReferenceIntegrator, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Adds a volume: its image, property and volume (prop) matrix (nullptr: identity). Held.
  void AddVolume(vtkImageData* image, vtkVolumeProperty* property, vtkMatrix4x4* matrix);
  void RemoveAllVolumes();

  /// A region of interest for volume `index` (in order of AddVolume(), from 0; a
  /// vtkRegionOfInterestSurface input in that volume's data coordinates): the volume contributes
  /// only inside it. nullptr: everywhere. Held.
  void SetRegionOfInterest(int index, vtkDataSet* region);
  int GetNumberOfVolumes() const { return static_cast<int>(this->Volumes.size()); }

  ///@{
  /// The camera. Default nullptr (Render() reports an error).
  vtkSetSmartPointerMacro(Camera, vtkCamera);
  vtkGetSmartPointerMacro(Camera, vtkCamera);
  ///@}

  ///@{
  /// The output size in pixels. Default 64 x 64.
  vtkSetVector2Macro(ImageSize, int);
  vtkGetVector2Macro(ImageSize, int);
  ///@}

  ///@{
  /// Sub-steps per finest voxel spacing (at least). Default 32.
  vtkSetClampMacro(StepsPerVoxel, int, 1, 4096);
  vtkGetMacro(StepsPerVoxel, int);
  ///@}

  ///@{
  /// Cropping, as vtkVolumeMapper's (planes in physical coordinates, x0 x1 y0 y1 z0 z1, and region
  /// flags), of volume 0 (the first added), in its data coordinates: as
  /// vtkTextureSliceVolumeMapper crops the volume of its input port 0. Default: off.
  vtkSetMacro(Cropping, vtkTypeBool);
  vtkGetMacro(Cropping, vtkTypeBool);
  vtkBooleanMacro(Cropping, vtkTypeBool);
  vtkSetVector6Macro(CroppingRegionPlanes, double);
  vtkGetVector6Macro(CroppingRegionPlanes, double);
  vtkSetMacro(CroppingRegionFlags, int);
  vtkGetMacro(CroppingRegionFlags, int);
  ///@}

  ///@{
  /// vtkVolumeMapper's blend mode: COMPOSITE_BLEND (the default), MAXIMUM_INTENSITY_BLEND,
  /// MINIMUM_INTENSITY_BLEND, AVERAGE_INTENSITY_BLEND or ADDITIVE_BLEND (others: Render()
  /// reports an error).
  vtkSetMacro(BlendMode, int);
  vtkGetMacro(BlendMode, int);
  ///@}

  ///@{
  /// The average mode's scalar range (data units, every volume's), as vtkVolumeMapper's.
  /// Default: everything.
  vtkSetVector2Macro(AverageIPScalarRange, double);
  vtkGetVector2Macro(AverageIPScalarRange, double);
  ///@}

  /// Integrates every pixel's ray. Returns 1 on success, 0 (with an error) on bad input.
  int Render();

  /// The last successful Render()'s image (owned by this object).
  vtkImageData* GetOutput();

protected:
  vtkMultiVolumeReferenceIntegrator();
  ~vtkMultiVolumeReferenceIntegrator() override;

  struct Input
  {
    vtkSmartPointer<vtkImageData> Image;
    vtkSmartPointer<vtkVolumeProperty> Property;
    vtkSmartPointer<vtkMatrix4x4> Matrix;
    vtkSmartPointer<vtkDataSet> Region;
  };
  std::vector<Input> Volumes;
  vtkSmartPointer<vtkCamera> Camera;
  int ImageSize[2] = { 64, 64 };
  int StepsPerVoxel = 32;
  int BlendMode = 0; // vtkVolumeMapper::COMPOSITE_BLEND
  vtkTypeBool Cropping = 0;
  double CroppingRegionPlanes[6] = { 0, 1, 0, 1, 0, 1 };
  int CroppingRegionFlags = 0x2000; // VTK_CROP_SUBVOLUME
  double AverageIPScalarRange[2] = { -1e300, 1e300 };
  vtkNew<vtkImageData> Output;

  /// The blend modes other than composite: each volume alone, the pictures added.
  int RenderEachAlone();

private:
  vtkMultiVolumeReferenceIntegrator(const vtkMultiVolumeReferenceIntegrator&) = delete;
  void operator=(const vtkMultiVolumeReferenceIntegrator&) = delete;
};

#endif
