// lamina-bench: run time against error, Lamina's slicing mapper beside VTK's ray casters.
//
// For each scene and window size it sweeps the settings of vtkTextureSliceVolumeMapper (mode,
// slices per voxel, interpolation) and of vtkGPUVolumeRayCastMapper and
// vtkFixedPointVolumeRayCastMapper (samples per voxel), and records for each, in one run: the
// median and spread of the frame time over a camera orbit after a warm-up frame (wall time, and
// GPU time from a GL_TIME_ELAPSED query around the frame), the process's peak memory, the
// texture bytes Lamina holds, and the error of the first orbit frame against the fp64 reference
// integrator (RMSE and max abs; Lamina's float output, VTK's 8-bit window). A roofline
// micro-benchmark gives the machine's time to draw and blend full-window quads sampling a 3D and
// a 2D-array texture with a trivial shader.
//
// Outputs in --out DIR: bench.csv and bench.json (every point, with the machine, GL renderer,
// date and settings), summary.md (per scene: for each VTK setting, the fastest Lamina setting at
// least as accurate and the ratio of their times; the roofline ratios), and per scene and size
// a picture plot-<scene>-<size>.png: error against time, log-log, one mark per setting, the
// Pareto front of each mapper as a line, drawn with VTK's own charts (vtkChartXY) offscreen.
//
// Usage: lamina-bench [--quick | --tiny] [--out DIR] [--frames N] [--scene NAME]...
//                     [--size N]... [--interpolation nearest|linear]
//        lamina-bench --skipping | --regions [--out DIR] [--frames N] [--size N]
//   (default: the full sweep, hours on a CPU renderer; --quick: a few minutes; --tiny: seconds,
//   for the smoke test; --quick sweeps wavelet-128, marschner-lobb and mri-ch2 unless --scene
//   names others). Exit code 2 on a bad argument, 1 on a rendering failure.
//
// The pieces: BenchOptions (the command line), BenchScenes (scenes, settings, mappers),
// BenchCommon (the orbit, the window, the timed frame), BenchSweep and BenchReport (the sweep and
// what it writes), BenchRoofline, BenchPlot, BenchSkipping (--skipping), BenchRegions (--regions).
#include "BenchExperiments.h"
#include "BenchOptions.h"

#include <sys/stat.h>

#include <cerrno>

using namespace lamina_bench;

int main(int argc, char* argv[])
{
  Options o;
  int rc = 0;
  if (!ParseOptions(argc, argv, o, rc))
  {
    return rc;
  }
  if (mkdir(o.Out.c_str(), 0755) != 0 && errno != EEXIST)
  {
    return Usage("--out '" + o.Out + "': cannot create the folder");
  }
  if (o.Skipping)
  {
    return RunSkipping(o);
  }
  if (o.Regions)
  {
    return RunRegions(o);
  }
  return RunSweep(o);
}
