// lamina-bench's sweep report: bench.csv, bench.json, summary.md and the plots (BenchSweep.h).
#include "BenchPlot.h"
#include "BenchSweep.h"

#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeMapper.h"

#include "vtkNew.h"

#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

namespace lamina_bench
{
namespace
{
// CSV and JSON.
void WriteTables(const Options& o, Sweep& sweep)
{
  std::ofstream csv(o.Out + "/bench.csv");
  csv << "# lamina-bench " << sweep.Meta["level"].get<std::string>() << ", "
      << sweep.Meta["date"].get<std::string>() << ", " << sweep.Meta["machine"].get<std::string>()
      << ", " << sweep.Meta["gl_renderer"].get<std::string>() << "\n";
  csv << "scene,size,mapper,per_voxel,interpolation,median_wall_s,min_wall_s,max_wall_s,"
         "median_gpu_s,rmse,max_abs_error,peak_rss_mib,texture_mib,slices,covered_pixels,"
         "seconds_per_fragment,rmse_8bit\n";
  nlohmann::json json;
  json["meta"] = sweep.Meta;
  json["roofline_s_per_fragment"] = nlohmann::json::object();
  for (const auto& r : sweep.Roofline3D)
  {
    json["roofline_s_per_fragment"][std::to_string(r.first)] = { { "texture3d", r.second },
      { "array2d", sweep.Roofline2D[r.first] } };
  }
  for (const Point& p : sweep.Points)
  {
    const double perFragment = p.Slices > 0 && p.CoveredPixels > 0
      ? p.MedianGPU / (static_cast<double>(p.Slices) * p.CoveredPixels)
      : -1.0;
    csv << p.Scene << "," << p.Size << "," << p.S.Mapper << "," << p.S.PerVoxel << ","
        << p.S.Interpolation << "," << p.MedianWall << "," << p.MinWall << "," << p.MaxWall << ","
        << p.MedianGPU << "," << p.RMSE << "," << p.MaxError << "," << p.PeakRSSMiB << ","
        << p.TextureMiB << "," << p.Slices << "," << p.CoveredPixels << "," << perFragment << ","
        << p.RMSE8 << "\n";
    json["points"].push_back({ { "scene", p.Scene }, { "size", p.Size }, { "mapper", p.S.Mapper },
      { "per_voxel", p.S.PerVoxel }, { "interpolation", p.S.Interpolation },
      { "median_wall_s", p.MedianWall }, { "min_wall_s", p.MinWall }, { "max_wall_s", p.MaxWall },
      { "median_gpu_s", p.MedianGPU }, { "rmse", p.RMSE }, { "max_abs_error", p.MaxError },
      { "peak_rss_mib", p.PeakRSSMiB }, { "texture_mib", p.TextureMiB }, { "slices", p.Slices },
      { "covered_pixels", p.CoveredPixels }, { "seconds_per_fragment", perFragment },
      { "chosen_per_voxel", p.ChosenPerVoxel }, { "estimated_error", p.EstimatedError },
      { "rmse_8bit", p.RMSE8 }, { "part_ms", p.PartMs },
      { "fragments_shaded", p.FragmentsShaded } });
  }
  std::ofstream(o.Out + "/bench.json") << json.dump(2) << "\n";
}

// Per VTK setting, the fastest Lamina setting at least as accurate, both errors those of the
// 8-bit window picture (Lamina's float picture's beside it).
void CompareWithVTK(std::ostream& md, const Scene& scene, int size, const std::vector<Point>& mine)
{
  md << "### " << scene.Name << ", " << size << "²\n\n"
     << "| VTK setting | its time s | its RMSE (8-bit) | fastest Lamina setting at least as "
        "accurate (8-bit) | its time s | its RMSE (8-bit) | its RMSE (float) | VTK time / Lamina "
        "time |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Point& v : mine)
  {
    if (v.S.Mapper.rfind("slice", 0) == 0)
    {
      continue;
    }
    const Point* best = nullptr;
    for (const Point& l : mine)
    {
      if (l.S.Mapper.rfind("slice", 0) == 0 && l.RMSE8 <= v.RMSE8 &&
        (!best || l.MedianWall < best->MedianWall))
      {
        best = &l;
      }
    }
    md << "| " << v.S.Label() << " | " << std::setprecision(3) << v.MedianWall << " | " << v.RMSE8
       << " | ";
    if (best)
    {
      md << best->S.Label() << " | " << best->MedianWall << " | " << best->RMSE8 << " | "
         << best->RMSE << " | " << std::setprecision(2) << v.MedianWall / best->MedianWall
         << " |\n";
    }
    else
    {
      md << "none | | | | |\n";
    }
  }
}

void CompareWithRoofline(std::ostream& md, int size, const std::vector<Point>& mine, Sweep& sweep)
{
  // Our time per fragment against the roofline (GPU time / (slices x covered pixels)).
  double bestRatio = 0.0;
  std::string bestLabel;
  for (const Point& l : mine)
  {
    if (l.Slices > 0 && l.CoveredPixels > 0 && l.MedianGPU > 0)
    {
      const double perFragment = l.MedianGPU / (static_cast<double>(l.Slices) * l.CoveredPixels);
      const double ratio =
        perFragment / (l.S.AxisAligned() ? sweep.Roofline2D[size] : sweep.Roofline3D[size]);
      if (bestLabel.empty() || ratio < bestRatio)
      {
        bestRatio = ratio;
        bestLabel = l.S.Label();
      }
    }
  }
  md << "\nRoofline (" << size << "²): " << std::setprecision(3) << sweep.Roofline3D[size] * 1e9
     << " ns per fragment sampling a 3D texture, " << sweep.Roofline2D[size] * 1e9
     << " ns a 2D array; Lamina's best time per fragment (GPU time / (slices × covered "
        "pixels)) is "
     << bestRatio << "× it (" << bestLabel << ").\n\n";
}

// Where a frame's time goes, part by part (the profiled frames), for the slicing settings at
// 1/16 and 1 slice per voxel: the fixed cost is what does not grow with the slices.
void FramePartsTable(std::ostream& md, const std::vector<Point>& mine)
{
  using Stats = vtkTextureSliceRenderStatistics;
  md << "Frame parts, ms (median of the orbit frames, profiled: glFinish after each part; "
        "\"rest\" is the frame's wall time past the mapper's parts, VTK's own work):\n\n"
        "| setting | slices |";
  for (int k = 0; k < Stats::NUMBER_OF_PARTS; ++k)
  {
    md << " " << Stats::GetPartName(k) << " |";
  }
  md << " rest | all but slices | fragments shaded | slices ns per fragment |\n|";
  for (int k = 0; k < Stats::NUMBER_OF_PARTS + 6; ++k)
  {
    md << " --- |";
  }
  md << "\n";
  for (const Point& l : mine)
  {
    if (l.PartMs.empty() || !(l.S.PerVoxel == 0.0625 || l.S.PerVoxel == 1.0))
    {
      continue;
    }
    double fixed = 0.0;
    md << "| " << l.S.Label() << " | " << l.Slices << " |";
    for (size_t k = 0; k < l.PartMs.size(); ++k)
    {
      md << " " << std::setprecision(2) << std::fixed << l.PartMs[k] << " |";
      fixed += static_cast<int>(k) == Stats::PART_SLICES ? 0.0 : l.PartMs[k];
    }
    md << " " << fixed << " | " << std::defaultfloat << std::setprecision(3) << l.FragmentsShaded
       << " | ";
    if (l.FragmentsShaded > 0)
    {
      md << std::setprecision(3) << 1e6 * l.PartMs[Stats::PART_SLICES] / l.FragmentsShaded;
    }
    md << " |\n";
  }
  md << "\n";
}

void CompareAutomatic(std::ostream& md, int size, const std::vector<Point>& mine, double target)
{
  // Where the automatic slice count lands: against the fastest fixed setting of the same
  // mapper whose error over the covered pixels meets the same target.
  bool header = false;
  for (const Point& a : mine)
  {
    if (!a.S.Slicing() || a.S.PerVoxel > 0.0)
    {
      continue;
    }
    if (!header)
    {
      md << "Automatic slice count (target RMSE " << target
         << " over the covered pixels):\n\n| mapper | chose /voxel | estimate | its RMSE "
            "(covered) | its time s | fastest fixed setting meeting the target | its time "
            "s | time ratio | slices ratio |\n| --- | --- | --- | --- | --- | --- | --- | --- "
            "| --- "
            "|\n";
      header = true;
    }
    const Point* best = nullptr;
    for (const Point& l : mine)
    {
      if (l.S.Mapper == a.S.Mapper && l.S.PerVoxel > 0.0 &&
        l.S.Interpolation == a.S.Interpolation && l.CoveredRMSE(size) <= target &&
        (!best || l.MedianWall < best->MedianWall))
      {
        best = &l;
      }
    }
    md << "| " << a.S.Mapper << " | " << a.ChosenPerVoxel << " | " << a.EstimatedError << " | "
       << a.CoveredRMSE(size) << " | " << a.MedianWall << " | ";
    if (best)
    {
      // The time ratio includes the estimator's work on the orbit's frames (a new view cell
      // every 18 degrees); the slices ratio is the choice against that setting's rate.
      md << best->S.Label() << " | " << best->MedianWall << " | " << a.MedianWall / best->MedianWall
         << " | " << a.ChosenPerVoxel / best->S.PerVoxel << " |\n";
    }
    else
    {
      md << "none in the sweep | | | |\n";
    }
  }
  if (header)
  {
    md << "\n";
  }
}

void CompareFrameByFrame(std::ostream& md, const std::vector<Point>& mine, double target)
{
  // Frame by frame: each orbit frame's choice against the fastest fixed setting of the same
  // mapper whose error on that frame meets the target, both timed on that frame.
  bool header = false;
  for (const Point& a : mine)
  {
    if (!a.S.Slicing() || a.S.PerVoxel > 0.0 || a.FrameCoveredRMSE.empty())
    {
      continue;
    }
    if (!header)
    {
      md << "Frame by frame (each orbit frame against its own reference; the time includes "
            "the estimator's work where the frame entered a new view cell):\n\n| mapper | "
            "frame (azimuth) | chose /voxel | estimated | estimate | its RMSE (covered) | its "
            "time s | fastest fixed setting meeting the target there | its time s | time "
            "ratio | slices ratio |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | "
            "--- | --- |\n";
      header = true;
    }
    for (size_t f = 0; f < a.FrameCoveredRMSE.size(); ++f)
    {
      const Point* best = nullptr;
      for (const Point& l : mine)
      {
        if (l.S.Mapper == a.S.Mapper && l.S.PerVoxel > 0.0 &&
          l.S.Interpolation == a.S.Interpolation && f < l.FrameCoveredRMSE.size() &&
          l.FrameCoveredRMSE[f] <= target && (!best || l.FrameWall[f] < best->FrameWall[f]))
        {
          best = &l;
        }
      }
      md << "| " << a.S.Mapper << " | " << f + 1 << " (" << OrbitAzimuth(static_cast<int>(f) + 1)
         << "°) | " << a.FrameChosen[f] << " | " << (a.FrameEstimated[f] ? "yes" : "no") << " | "
         << a.FrameEstimate[f] << " | " << a.FrameCoveredRMSE[f] << " | " << a.FrameWall[f]
         << " | ";
      if (best)
      {
        md << best->S.Label() << " | " << best->FrameWall[f] << " | "
           << a.FrameWall[f] / best->FrameWall[f] << " | " << a.FrameChosen[f] / best->S.PerVoxel
           << " |\n";
      }
      else
      {
        md << "none in the sweep | | | |\n";
      }
    }
  }
  if (header)
  {
    md << "\n";
  }
}

// The plot and the summary's tables of one scene at one size; false (with a message) where the
// plot cannot be written.
bool Summarize(const Options& o, Sweep& sweep, const Scene& scene, int size, std::ostream& md)
{
  std::vector<Point> mine;
  for (const Point& p : sweep.Points)
  {
    if (p.Scene == scene.Name && p.Size == size)
    {
      mine.push_back(p);
    }
  }
  const std::string name = scene.Name + "-" + std::to_string(size);
  if (!Plot(mine, scene.Name + ", " + std::to_string(size) + "x" + std::to_string(size),
        o.Out + "/plot-" + name + ".png"))
  {
    std::cerr << "lamina-bench: the plot of " << name << " could not be written\n";
    return false;
  }
  CompareWithVTK(md, scene, size, mine);
  CompareWithRoofline(md, size, mine, sweep);
  FramePartsTable(md, mine);
  const double target = vtkNew<vtkTextureSliceVolumeMapper>()->GetTargetError();
  CompareAutomatic(md, size, mine, target);
  CompareFrameByFrame(md, mine, target);
  return true;
}
}

bool WriteReport(const Options& o, Sweep& sweep)
{
  WriteTables(o, sweep);
  // The summary and the pictures.
  std::ofstream md(o.Out + "/summary.md");
  md << "lamina-bench " << o.Level << ", " << sweep.Meta["date"].get<std::string>() << "; "
     << sweep.Meta["machine"].get<std::string>() << "; "
     << sweep.Meta["gl_renderer"].get<std::string>() << "; median of " << sweep.Frames
     << " orbit frames after a warm-up.\n\n";
  for (const Scene& scene : sweep.Scenes)
  {
    for (int size : sweep.Sizes)
    {
      if (!Summarize(o, sweep, scene, size, md))
      {
        return false;
      }
    }
  }
  std::cerr << "lamina-bench: wrote " << o.Out << "/bench.csv, bench.json, summary.md and "
            << sweep.Scenes.size() * sweep.Sizes.size() << " plots in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep.Start).count()
            << " s\n";
  return true;
}
}
