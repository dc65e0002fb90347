// lamina-bench --skipping: the work the slicing mapper skips (BenchExperiments.h).
#include "BenchExperiments.h"
#include "BenchScenes.h"
#include "LaminaVolumes.h"

#include "vtkLaminaImageCompare.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkContourValues.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace lamina_bench
{
namespace
{
struct Case
{
  std::string Name;
  vtkSmartPointer<vtkImageData> Image;
  double LowAt, MaxOpacity;
  vtkIdType Budget;
};

struct Run
{
  double Wall = 0, GPU = 0;
  vtkSmartPointer<vtkImageData> First;
  int Visible = 0, Blocks = 0, Regions = 0, BricksDrawn = 0, Bricks = 0;
  long long UploadedAfterFirst = 0;
};

// A case's change to the mapper and a copy of the property before the orbit (the property
// given), and before each frame's draw (nullptr).
using Tweak = std::function<void(vtkTextureSliceVolumeMapper*, vtkVolumeProperty*)>;

std::vector<Case> SkippingCases()
{
  std::vector<Case> cases;
  cases.push_back({ "sparse-128", Sparse128(), 0.05, 0.6, vtkIdType(1) << 30 });
  cases.push_back({ "sparse-128 bricked", cases.back().Image, 0.05, 0.6, vtkIdType(2) << 20 });
  cases.push_back({ "wavelet-128", Wavelet(128), 0.3, 0.08, vtkIdType(1) << 30 });
  if (auto image = lamina::ReadMRI())
  {
    cases.push_back({ "mri-ch2", image, 0.15, 0.2, vtkIdType(1) << 30 });
  }
  return cases;
}

// A slicing mode and rate (slices per voxel).
struct Setting
{
  int Mode = vtkTextureSliceVolumeMapper::VIEW_ALIGNED;
  double Rate = 1.0;
  std::string Label() const
  {
    std::ostringstream label;
    label << (Mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? "slice2d" : "slice3d") << " "
          << Rate;
    return label.str();
  }
};

// The case's orbit through a slicing mapper (by default view-aligned, 1 slice per voxel;
// linear) with skipping on or off, and what the first frame drew.
Run RunCase(TimedWindow& timed, int frames, const Case& c, vtkVolumeProperty* property,
  bool skipping, const Tweak& tweak, const Setting& setting = Setting())
{
  Run r;
  auto mapper = vtkSmartPointer<vtkTextureSliceVolumeMapper>::New();
  mapper->SetInputData(c.Image);
  mapper->SetSlicingMode(setting.Mode);
  mapper->SetSlicesPerVoxel(setting.Rate);
  mapper->SetEmptySpaceSkipping(skipping);
  mapper->SetMaxMemoryInBytes(c.Budget);
  mapper->AutoAdjustSlicesOff();
  mapper->KeepFloatResultOn();
  vtkNew<vtkVolumeProperty> p;
  p->DeepCopy(property);
  if (tweak)
  {
    tweak(mapper, p);
  }
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(p);
  timed.Renderer->AddVolume(volume);
  OrbitTimes times;
  TimeOrbit(
    timed, c.Image, frames,
    [&](int)
    {
      if (tweak)
      {
        tweak(mapper, nullptr); // a camera change, where the case asks for one
      }
    },
    [&](int f)
    {
      vtkTextureSliceRenderStatistics* s = mapper->GetLastRenderStatistics();
      if (f == 0)
      {
        r.First = vtkSmartPointer<vtkImageData>::New();
        r.First->DeepCopy(mapper->GetFloatResult());
        r.Visible = s->GetVisibleBlocks();
        r.Blocks = s->GetNumberOfBlocks();
        r.Regions = s->GetRegionsDrawn();
        r.BricksDrawn = s->GetBricksDrawn();
        r.Bricks = s->GetNumberOfBricks();
        return true;
      }
      r.UploadedAfterFirst += s->GetVolumeBytesUploaded();
      return true;
    },
    times);
  timed.Renderer->RemoveVolume(volume);
  mapper->ReleaseGraphicsResources(timed.Window);
  r.Wall = times.Wall;
  r.GPU = times.GPU;
  return r;
}

// Empty-space skipping off and on, every case at every rate of the sweep in both slicing modes;
// `normalFrame` and `normalGPU` receive the wavelet's times with skipping on (view-aligned, 1
// slice per voxel). Returns the worst ratio of skipping on to off (wall).
double CompareSkipping(TimedWindow& timed, int frames, const std::vector<Case>& cases,
  std::ostream& csv, std::ostream& md, double& normalFrame, double& normalGPU)
{
  double worst = 0.0;
  for (const Case& c : cases)
  {
    Scene scene;
    scene.Name = c.Name;
    scene.Image = c.Image;
    MakeProperties(scene, c.LowAt, c.MaxOpacity);
    for (int mode :
      { vtkTextureSliceVolumeMapper::VIEW_ALIGNED, vtkTextureSliceVolumeMapper::AXIS_ALIGNED })
    {
      for (double rate : { 0.125, 0.25, 0.5, 1.0 })
      {
        const Setting setting{ mode, rate };
        const Run off = RunCase(timed, frames, c, scene.Property[1], false, nullptr, setting);
        const Run on = RunCase(timed, frames, c, scene.Property[1], true, nullptr, setting);
        vtkNew<vtkLaminaImageCompare> cmp;
        cmp->Compare(on.First, off.First);
        worst = std::max(worst, on.Wall / off.Wall);
        std::cerr << c.Name << " " << setting.Label() << ": off " << off.Wall << " s, on "
                  << on.Wall << " s (" << off.Wall / on.Wall << "x), " << on.Visible << " of "
                  << on.Blocks << " blocks visible, " << on.Regions << " regions, image RMSE "
                  << cmp->GetRMSE() << " max " << cmp->GetMaxAbsError() << "\n";
        for (const auto& entry : { std::make_pair("off", &off), std::make_pair("on", &on) })
        {
          const Run& r = *entry.second;
          csv << c.Name << ",skipping " << entry.first << " " << setting.Label() << "," << r.Wall
              << "," << r.GPU << "," << r.Visible << "," << r.Blocks << "," << r.Regions << ","
              << r.BricksDrawn << "," << r.Bricks << "," << r.UploadedAfterFirst << ","
              << (entry.second == &on ? cmp->GetRMSE() : 0.0) << ","
              << (entry.second == &on ? cmp->GetMaxAbsError() : 0.0) << "\n";
        }
        md << "| " << c.Name << " | " << setting.Label() << " | " << on.Visible << " of "
           << on.Blocks << " | " << on.Regions << " | " << on.BricksDrawn << " of " << on.Bricks
           << " | " << off.Wall << " / " << off.GPU << " | " << on.Wall << " / " << on.GPU << " | "
           << off.Wall / on.Wall << "x | " << cmp->GetRMSE() << " / " << cmp->GetMaxAbsError()
           << " | " << on.UploadedAfterFirst << " |\n";
        if (c.Name == "wavelet-128" && mode == vtkTextureSliceVolumeMapper::VIEW_ALIGNED &&
          rate == 1.0)
        {
          normalFrame = on.Wall;
          normalGPU = on.GPU;
        }
      }
    }
  }
  return worst;
}

// Early termination off and on: the dense scenes, and the MRI with an opaque skin.
void CompareTermination(TimedWindow& timed, int frames, const std::vector<Case>& cases,
  std::ostream& csv, std::ostream& md)
{
  md
    << "\n| early termination | off: wall / GPU s | on: wall / GPU s | speed-up (wall) | "
       "pixels terminated | image on vs off: RMSE / max |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const Case& c : cases)
  {
    if (c.Name != "wavelet-128" && c.Name != "mri-ch2")
    {
      continue;
    }
    for (double maxOpacity : { c.MaxOpacity, 1.0 })
    {
      if (c.Name == "wavelet-128" && maxOpacity == 1.0)
      {
        continue;
      }
      Scene scene;
      scene.Image = c.Image;
      MakeProperties(scene, c.LowAt, maxOpacity);
      long long terminated = 0;
      const Run off = RunCase(timed, frames, c, scene.Property[1], true,
        [](vtkTextureSliceVolumeMapper* m, vtkVolumeProperty* p)
        {
          if (p)
          {
            m->EarlyTerminationOff();
          }
        });
      const Run on = RunCase(timed, frames, c, scene.Property[1], true,
        [&](vtkTextureSliceVolumeMapper* m, vtkVolumeProperty* p)
        {
          if (!p)
          {
            terminated =
              std::max<long long>(terminated, m->GetLastRenderStatistics()->GetTerminatedPixels());
          }
        });
      vtkNew<vtkLaminaImageCompare> cmp;
      cmp->Compare(on.First, off.First);
      const std::string label = c.Name + (maxOpacity == 1.0 ? " opaque" : "");
      std::cerr << label << " early termination: off " << off.Wall << " s, on " << on.Wall << " s ("
                << off.Wall / on.Wall << "x), max " << cmp->GetMaxAbsError() << "\n";
      md << "| " << label << " | " << off.Wall << " / " << off.GPU << " | " << on.Wall << " / "
         << on.GPU << " | " << off.Wall / on.Wall << "x | " << terminated << " | " << cmp->GetRMSE()
         << " / " << cmp->GetMaxAbsError() << " |\n";
      csv << label << ",termination off," << off.Wall << "," << off.GPU << ",,,,,,,0,0\n";
      csv << label << ",termination on," << on.Wall << "," << on.GPU << ",,,,,,," << cmp->GetRMSE()
          << "," << cmp->GetMaxAbsError() << "\n";
    }
  }
}

// Nothing to draw, on the wavelet, against its normal frame.
void NothingToDraw(TimedWindow& timed, int frames, const Case& wavelet, double normalFrame,
  double normalGPU, std::ostream& csv, std::ostream& md)
{
  Scene scene;
  scene.Image = wavelet.Image;
  MakeProperties(scene, wavelet.LowAt, wavelet.MaxOpacity);
  md << "\n| nothing to draw (wavelet-128) | wall s | GPU s | of a normal frame (wall) |\n"
        "| --- | --- | --- | --- |\n| a normal frame | "
     << normalFrame << " | " << normalGPU << " | 1 |\n";
  vtkRenderer* renderer = timed.Renderer;
  const std::pair<const char*, Tweak> nothing[] = {
    { "a transparent transfer function",
      [](vtkTextureSliceVolumeMapper*, vtkVolumeProperty* p)
      {
        if (p)
        {
          vtkNew<vtkPiecewiseFunction> none;
          none->AddPoint(-1e30, 0.0);
          none->AddPoint(1e30, 0.0);
          p->SetScalarOpacity(none);
        }
      } },
    { "the camera turned away",
      [&](vtkTextureSliceVolumeMapper*, vtkVolumeProperty* p)
      {
        if (!p)
        {
          renderer->GetActiveCamera()->Yaw(180.0);
        }
      } },
    { "an isosurface without values",
      [](vtkTextureSliceVolumeMapper* m, vtkVolumeProperty* p)
      {
        if (p)
        {
          m->SetBlendModeToIsoSurface();
          p->GetIsoSurfaceValues()->SetNumberOfContours(0);
        }
      } },
  };
  for (const auto& n : nothing)
  {
    const Run r = RunCase(timed, frames, wavelet, scene.Property[1], true, n.second);
    std::cerr << n.first << ": " << r.Wall << " s (" << r.Wall / normalFrame
              << " of a normal frame)\n";
    csv << wavelet.Name << "," << n.first << "," << r.Wall << "," << r.GPU << "," << r.Visible
        << "," << r.Blocks << "," << r.Regions << "," << r.BricksDrawn << "," << r.Bricks << ","
        << r.UploadedAfterFirst << ",0,0\n";
    md << "| " << n.first << " | " << r.Wall << " | " << r.GPU << " | " << r.Wall / normalFrame
       << " |\n";
  }
}
}

int RunSkipping(const Options& o)
{
  const int size = o.Sizes.empty() ? 512 : o.Sizes[0];
  const int frames = o.Frames > 0 ? o.Frames : 5;
  const std::vector<Case> cases = SkippingCases();
  TimedWindow timed;
  if (!OpenTimedWindow(size, timed))
  {
    return 1;
  }
  std::ofstream csv(o.Out + "/skipping.csv");
  csv << "scene,case,median_wall_s,median_gpu_s,visible_blocks,blocks,regions,bricks_drawn,"
         "bricks,volume_bytes_uploaded_after_first,rmse_vs_unskipped,max_vs_unskipped\n";
  std::ostringstream md;
  md << "# Work skipped (lamina-bench --skipping)\n\nMachine: " << timed.GLRenderer << ", " << size
     << "^2, perspective orbit of " << frames
     << " frames after a warm-up (10 degrees apart), linear; skipping at every rate of the "
        "sweep in both slicing modes, the other tables slice3d at 1 slice per voxel. Times are "
        "medians.\n\n"
     << "| scene | mode, slices per voxel | visible blocks | regions | bricks drawn | skipping "
        "off: wall / GPU s | on: wall / GPU s | speed-up (wall) | image on vs off: RMSE / max | "
        "bytes uploaded by camera moves |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- "
        "| --- |\n";
  double normalFrame = -1.0, normalGPU = -1.0;
  const double worst = CompareSkipping(timed, frames, cases, csv, md, normalFrame, normalGPU);
  md << "\nSkipping on against off, the slowest row: " << worst
     << " of the time without skipping (issue 23 asks for at most 1.05).\n";
  CompareTermination(timed, frames, cases, csv, md);
  NothingToDraw(timed, frames, cases[2], normalFrame, normalGPU, csv, md);
  CloseTimedWindow(timed);
  std::ofstream(o.Out + "/skipping.md") << md.str();
  std::cerr << "lamina-bench: wrote " << o.Out << "/skipping.csv and skipping.md\n";
  return 0;
}
}
