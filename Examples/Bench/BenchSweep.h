// lamina-bench's sweep: what it measures (BenchSweep.cxx) and what it writes (BenchReport.cxx).
#ifndef BenchSweep_h
#define BenchSweep_h

#include "BenchCommon.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <map>
#include <vector>

namespace lamina_bench
{
struct Sweep
{
  int Frames = 0; // orbit frames after the warm-up
  std::vector<int> Sizes;
  std::vector<Scene> Scenes;
  std::vector<Setting> Settings;
  nlohmann::json Meta;                          // the machine, GL renderer, date and settings
  std::vector<Point> Points;                    // every scene, size and setting measured
  std::map<int, double> Roofline3D, Roofline2D; // seconds per fragment, per window size
  std::chrono::steady_clock::time_point Start;
};

// Writes bench.csv, bench.json, summary.md and the plots into o.Out; false (with a message)
// where a plot cannot be written.
bool WriteReport(const Options& o, Sweep& sweep);
}

#endif
