#include "BenchScenes.h"
#include "LaminaVolumes.h"

#include "vtkMarschnerLobbSource.h"
#include "vtkTextureSliceVolumeMapper.h"

#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkVolumeProperty.h"

#include <algorithm>

namespace lamina_bench
{
vtkSmartPointer<vtkImageData> Wavelet(int n)
{
  // The wavelet's features scale with its extent: keep them per voxel.
  return lamina::Wavelet(n, 0.5);
}

// Six small Gaussian blobs in an empty 128^3 box.
vtkSmartPointer<vtkImageData> Sparse128()
{
  return lamina::MakeField(128, 0.0, 127.0, "f",
    [](double x, double y, double z)
    {
      const double c[6][3] = { { 20, 30, 40 }, { 100, 25, 60 }, { 64, 64, 64 }, { 30, 100, 90 },
        { 95, 95, 20 }, { 70, 20, 110 } };
      return lamina::GaussianBlobs(x, y, z, c, 50.0);
    });
}

// A colour ramp and an opacity ramp over the scene's range (opacity per voxel spacing).
void MakeProperties(Scene& scene, double lowOpacityAt, double maxOpacity)
{
  double range[2];
  scene.Image->GetPointData()->GetScalars()->GetRange(range);
  const double w = range[1] - range[0];
  double* spacing = scene.Image->GetSpacing();
  for (int k = 0; k < 2; ++k)
  {
    vtkNew<vtkColorTransferFunction> colour;
    colour->AddRGBPoint(range[0], 0.23, 0.30, 0.75);
    colour->AddRGBPoint(range[0] + 0.5 * w, 0.87, 0.87, 0.87);
    colour->AddRGBPoint(range[1], 0.71, 0.02, 0.15);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(range[0], 0.0);
    opacity->AddPoint(range[0] + lowOpacityAt * w, 0.0);
    opacity->AddPoint(range[1], maxOpacity);
    auto p = vtkSmartPointer<vtkVolumeProperty>::New();
    p->SetColor(colour);
    p->SetScalarOpacity(opacity);
    p->SetScalarOpacityUnitDistance(std::min(spacing[0], std::min(spacing[1], spacing[2])));
    p->SetInterpolationType(k ? VTK_LINEAR_INTERPOLATION : VTK_NEAREST_INTERPOLATION);
    scene.Property[k] = p;
  }
}

std::vector<Scene> MakeScenes(const std::string& level, bool named)
{
  std::vector<Scene> scenes;
  auto add = [&](const std::string& name, vtkSmartPointer<vtkImageData> image, double lowAt,
               double maxOpacity)
  {
    Scene s;
    s.Name = name;
    s.Image = image;
    MakeProperties(s, lowAt, maxOpacity);
    scenes.push_back(s);
  };
  if (level == "tiny")
  {
    add("wavelet-32", Wavelet(32), 0.3, 0.15);
    return scenes;
  }
  add("wavelet-128", Wavelet(128), 0.3, 0.08);
  vtkNew<vtkMarschnerLobbSource> marschnerLobb; // 41^3, f_M = 6, alpha = 0.25
  marschnerLobb->Update();
  add("marschner-lobb", marschnerLobb->GetOutput(), 0.45, 0.5);
  if (auto image = lamina::ReadMRI())
  {
    add("mri-ch2", image, 0.15, 0.2);
  }
  if (level == "quick" && !named)
  {
    return scenes;
  }
  add("wavelet-256", Wavelet(256), 0.3, 0.05);
  // Sparse: six small Gaussian blobs in an empty 128^3 box (under 10% non-empty).
  add("sparse-128", Sparse128(), 0.05, 0.6);
  return scenes;
}

std::vector<Setting> MakeSettings(const std::string& level)
{
  std::vector<double> rates = { 0.125, 0.25, 0.5, 1, 2, 4, 8 };
  std::vector<std::string> interpolations = { "nearest", "linear" };
  std::vector<double> cpuRates = { 1, 2 };
  if (level == "quick")
  {
    rates = { 0.125, 0.25, 0.5, 1, 2, 4 };
    interpolations = { "linear" };
    cpuRates = { 1 };
  }
  else if (level == "tiny")
  {
    rates = { 1 };
    interpolations = { "linear" };
    cpuRates = { 1 };
  }
  std::vector<Setting> settings;
  for (const std::string& interpolation : interpolations)
  {
    // Every slicing setting before VTK's ray casters: frames drawn after those were seen to run
    // slower in the same window, whatever the setting.
    for (const char* mapper : { "slice2d", "slice3d" })
    {
      // Lamina's coarser settings too: a slice every 16 or 32 voxels (no ray-caster rate of
      // VTK's is that coarse; at equal error Lamina's coarse settings stand against VTK's).
      if (level != "tiny")
      {
        for (double r : { 0.03125, 0.0625 })
        {
          settings.push_back({ mapper, r, interpolation });
        }
      }
      for (double r : rates)
      {
        settings.push_back({ mapper, r, interpolation });
      }
    }
    if (level != "tiny" && interpolation == "linear")
    {
      // Pre-integrated, and the mapper's own choice (SetSlicesPerVoxel(0), both schemes).
      for (const char* mapper : { "slice2d-pre", "slice3d-pre" })
      {
        for (double r : rates)
        {
          if (r >= 0.25 && r <= 4)
          {
            settings.push_back({ mapper, r, interpolation });
          }
        }
      }
      for (const char* mapper : { "slice2d", "slice3d", "slice2d-pre", "slice3d-pre" })
      {
        settings.push_back({ mapper, 0.0, interpolation });
      }
    }
    for (double r : rates)
    {
      settings.push_back({ "gpu-raycast", r, interpolation });
    }
    for (double r : cpuRates)
    {
      settings.push_back({ "cpu-raycast", r, interpolation });
    }
  }
  return settings;
}

vtkSmartPointer<vtkVolumeMapper> MakeMapper(const Setting& s, vtkImageData* image)
{
  double* spacing = image->GetSpacing();
  const double minSpacing = std::min(spacing[0], std::min(spacing[1], spacing[2]));
  const float distance = static_cast<float>(minSpacing / s.PerVoxel);
  vtkSmartPointer<vtkVolumeMapper> mapper;
  if (s.Slicing())
  {
    auto m = vtkSmartPointer<vtkTextureSliceVolumeMapper>::New();
    m->SetSlicingMode(s.AxisAligned() ? vtkTextureSliceVolumeMapper::AXIS_ALIGNED
                                      : vtkTextureSliceVolumeMapper::VIEW_ALIGNED);
    m->SetSlicesPerVoxel(s.PerVoxel);
    m->SetPreIntegration(s.PreIntegrated());
    mapper = m;
  }
  else if (s.Mapper == "gpu-raycast")
  {
    auto m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
    m->SetAutoAdjustSampleDistances(0);
    m->SetLockSampleDistanceToInputSpacing(0);
    m->SetUseJittering(0);
    m->SetSampleDistance(distance);
    mapper = m;
  }
  else
  {
    auto m = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
    m->SetAutoAdjustSampleDistances(0);
    m->SetLockSampleDistanceToInputSpacing(0);
    m->SetSampleDistance(distance);
    m->SetInteractiveSampleDistance(distance);
    m->SetImageSampleDistance(1.0f);
    mapper = m;
  }
  mapper->SetInputData(image);
  return mapper;
}
}
