// lamina-bench's scenes, transfer functions, settings and mappers.
#ifndef BenchScenes_h
#define BenchScenes_h

#include "BenchCommon.h"

#include <functional>
#include <string>
#include <vector>

class vtkVolumeMapper;

namespace lamina_bench
{
// VTK's wavelet (vtkRTAnalyticSource) on n^3 points, spacing 1, centred at (0.5, 0.5, 0.5).
vtkSmartPointer<vtkImageData> Wavelet(int n);

// Six small Gaussian blobs in an empty 128^3 box.
vtkSmartPointer<vtkImageData> Sparse128();

// A colour ramp and an opacity ramp over the scene's range (opacity per voxel spacing).
void MakeProperties(Scene& scene, double lowOpacityAt, double maxOpacity);

// The level's scenes (`named`: --scene named some, and --quick then builds the full set).
std::vector<Scene> MakeScenes(const std::string& level, bool named);

// The level's settings: every slicing setting before VTK's ray casters.
std::vector<Setting> MakeSettings(const std::string& level);

// The mapper of setting `s` on `image`.
vtkSmartPointer<vtkVolumeMapper> MakeMapper(const Setting& s, vtkImageData* image);
}

#endif
