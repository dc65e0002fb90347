/**
 * @class   vtkTextureSliceMultiVolume
 * @brief   vtkMultiVolume for vtkTextureSliceVolumeMapper: several overlapping volumes in one
 *          scene, composited together in depth.
 *
 * VTK's convention for several volumes drawn by one mapper, as vtkGPUVolumeRayCastMapper draws
 * them: the mapper takes volume i's image on input port i (SetInputConnection(i, ...) or
 * SetInputData(i, ...), ports 0 to 3), this prop holds the vtkVolume of each port
 * (SetVolume(volume, i): its property and its matrix), and the renderer draws this prop with
 * the mapper (SetMapper(mapper), renderer->AddVolume(this)). vtkMultiVolume itself asks
 * vtkGPUVolumeRayCastMapper for its bounds; this subclass computes them from any mapper's port
 * inputs (each input's bounds through its volume's matrix), so culling and ResetCamera see the
 * volumes. The API is vtkMultiVolume's.
 *
 * @sa vtkTextureSliceVolumeMapper vtkMultiVolume
 */
#ifndef vtkTextureSliceMultiVolume_h
#define vtkTextureSliceMultiVolume_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkMultiVolume.h"

class LAMINAVOLUMESLICING_EXPORT vtkTextureSliceMultiVolume : public vtkMultiVolume
{
public:
  static vtkTextureSliceMultiVolume* New();
  vtkTypeMacro(vtkTextureSliceMultiVolume, vtkMultiVolume);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The world bounds of every port's input through its volume's matrix (uninitialized when no
  /// port has both an input and a volume).
  double* GetBounds() override;
  using vtkMultiVolume::GetBounds;

protected:
  vtkTextureSliceMultiVolume() = default;
  ~vtkTextureSliceMultiVolume() override = default;

private:
  vtkTextureSliceMultiVolume(const vtkTextureSliceMultiVolume&) = delete;
  void operator=(const vtkTextureSliceMultiVolume&) = delete;
};

#endif
