// lamina-bench --regions: the cost against the region of interest's volume (BenchExperiments.h).
#include "BenchExperiments.h"
#include "BenchScenes.h"

#include "vtkRegionOfInterestSurface.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeMapper.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

namespace lamina_bench
{
namespace
{
// A region: a sphere of radius `fraction` x `half` about `centre` (none where `fraction` is 0),
// its name and its share of the box's volume.
struct Region
{
  vtkSmartPointer<vtkPolyData> Surface;
  double Share = 1.0;
  std::string Name = "none (whole volume)";
};

// False where the region's surface cannot be made.
bool MakeRegion(double fraction, const double centre[3], double half, double boxVolume, Region& r)
{
  if (fraction > 0.0)
  {
    vtkNew<vtkSphereSource> sphere;
    sphere->SetCenter(centre[0], centre[1], centre[2]);
    sphere->SetRadius(fraction * half);
    sphere->SetThetaResolution(64);
    sphere->SetPhiResolution(64);
    sphere->Update();
    r.Surface = sphere->GetOutput();
    vtkNew<vtkRegionOfInterestSurface> surface;
    surface->SetRegion(r.Surface);
    if (!surface->Update())
    {
      return false;
    }
    r.Share = surface->GetEnclosedVolume() / boxVolume;
    std::ostringstream n;
    n << "sphere, radius " << fraction << " x half the box";
    r.Name = n.str();
  }
  return true;
}

// What one region's orbit drew (its first frame) and took.
struct Drawn
{
  OrbitTimes Times;
  int Slices = 0, Crossings = 0;
  vtkIdType Vertices = 0;
};

// The region's orbit (slice3d, 2 slices per voxel); false (with a message) where a frame fails.
bool DrawRegion(TimedWindow& timed, int frames, const Scene& scene, const Region& region, Drawn& d)
{
  auto mapper = vtkSmartPointer<vtkTextureSliceVolumeMapper>::New();
  mapper->SetInputData(scene.Image);
  mapper->SetSlicesPerVoxel(2.0);
  mapper->AutoAdjustSlicesOff();
  mapper->SetRegionOfInterest(region.Surface);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(scene.Property[1]);
  timed.Renderer->AddVolume(volume);
  const bool drawn = TimeOrbit(
    timed, scene.Image, frames, nullptr,
    [&](int f)
    {
      vtkTextureSliceRenderStatistics* st = mapper->GetLastRenderStatistics();
      if (!st->GetRendered())
      {
        std::cerr << "lamina-bench: the " << region.Name << " frame failed\n";
        return false;
      }
      if (f == 0)
      {
        d.Slices = st->GetSlicesDrawn();
        d.Vertices = st->GetVerticesDrawn();
        d.Crossings = st->GetRegionLayers();
      }
      return true;
    },
    d.Times);
  if (!drawn)
  {
    return false;
  }
  timed.Renderer->RemoveVolume(volume);
  mapper->ReleaseGraphicsResources(timed.Window);
  return true;
}
}

int RunRegions(const Options& o)
{
  const int size = o.Sizes.empty() ? 512 : o.Sizes[0];
  const int frames = o.Frames > 0 ? o.Frames : 5;
  Scene scene;
  scene.Name = "wavelet-128";
  scene.Image = Wavelet(128);
  MakeProperties(scene, 0.3, 0.08);
  double b[6];
  scene.Image->GetBounds(b);
  const double centre[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double half = 0.5 * (b[1] - b[0]);
  const double boxVolume = (b[1] - b[0]) * (b[3] - b[2]) * (b[5] - b[4]);
  TimedWindow timed;
  if (!OpenTimedWindow(size, timed))
  {
    return 1;
  }
  std::ofstream csv(o.Out + "/regions.csv");
  csv << "region,volume_fraction,median_wall_s,median_gpu_s,slices,vertices,crossings\n";
  std::ostringstream md;
  md << "# Cost against the region of interest's volume (lamina-bench --regions)\n\nMachine: "
     << timed.GLRenderer << ", " << size << "^2, wavelet 128^3, slice3d, 2 slices per voxel, "
     << "linear, perspective orbit of " << frames
     << " frames after a warm-up (10 degrees apart); regions: spheres (vtkSphereSource, 64 x 64) "
        "about the volume centre. Times are medians.\n\n"
     << "| region | share of the volume | wall s | GPU s | wall / whole | slices | vertices | "
        "crossings a pixel |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  double whole = -1.0;
  for (const double fraction : { 0.0, 1.0, 0.8, 0.6, 0.4, 0.2 })
  {
    Region region;
    Drawn d;
    if (!MakeRegion(fraction, centre, half, boxVolume, region) ||
      !DrawRegion(timed, frames, scene, region, d))
    {
      return 1;
    }
    const double wall = d.Times.Wall, gpu = d.Times.GPU;
    if (whole < 0.0)
    {
      whole = wall;
    }
    std::cerr << region.Name << ": share " << region.Share << ", " << wall << " s (" << wall / whole
              << " of the whole), " << d.Slices << " slices\n";
    csv << '"' << region.Name << "\"," << region.Share << "," << wall << "," << gpu << ","
        << d.Slices << "," << d.Vertices << "," << d.Crossings << "\n";
    md << "| " << region.Name << " | " << std::setprecision(3) << region.Share << " | " << wall
       << " | " << gpu << " | " << wall / whole << " | " << d.Slices << " | " << d.Vertices << " | "
       << d.Crossings << " |\n";
  }
  CloseTimedWindow(timed);
  std::ofstream(o.Out + "/regions.md") << md.str();
  std::cerr << "lamina-bench: wrote " << o.Out << "/regions.csv and regions.md\n";
  return 0;
}
}
