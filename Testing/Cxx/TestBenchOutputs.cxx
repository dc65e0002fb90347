// lamina-bench's smoke test: a tiny sweep (the executable named by LAMINA_BENCH, --tiny) writes
// a well-formed CSV (the header and one row per setting, every number finite), a JSON with the
// machine, GL renderer, date and the same points, a summary table naming each VTK setting, and
// a readable 900 x 600 plot; the --regions experiment's table. Timings are not checked.
#include "LaminaTestUtilities.h"
#include "vtkLaminaImageIO.h"

#include "vtkImageData.h"
#include "vtkNew.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

TEST(BenchOutputs, TinySweepIsWellFormed)
{
  const char* bench = std::getenv("LAMINA_BENCH");
  ASSERT_TRUE(bench && *bench) << "LAMINA_BENCH must name lamina-bench";
  const std::string out = lamina_test::OutputPath("bench-tiny");
  const std::string command =
    std::string("rm -rf '") + out + "' && '" + bench + "' --tiny --out '" + out + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  // The CSV: a comment line, the header, 4 settings (slice2d, slice3d, gpu, cpu).
  std::ifstream csv(out + "/bench.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("# lamina-bench tiny", 0), 0u) << line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("scene,size,mapper,per_voxel,interpolation,median_wall_s", 0), 0u) << line;
  int rows = 0;
  while (std::getline(csv, line))
  {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ','))
    {
      fields.push_back(f);
    }
    ASSERT_EQ(fields.size(), 17u) << line;
    for (size_t i = 5; i < fields.size(); ++i)
    {
      EXPECT_TRUE(std::isfinite(std::stod(fields[i]))) << line;
    }
    EXPECT_GT(std::stod(fields[5]), 0.0) << line;  // median wall time
    EXPECT_GE(std::stod(fields[9]), 0.0) << line;  // RMSE
    EXPECT_LT(std::stod(fields[9]), 0.05) << line; // a sane picture, not a blank one
    // The 8-bit window picture's error: VTK's own RMSE, Lamina's at least its float one's less
    // the rounding (1/255 at most per channel), and sane.
    EXPECT_GE(std::stod(fields[16]), std::stod(fields[9]) - 1.0 / 255.0) << line;
    EXPECT_LT(std::stod(fields[16]), 0.05) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 4);

  // The JSON: the machine, the renderer, the date, the same points.
  std::ifstream jf(out + "/bench.json");
  ASSERT_TRUE(jf.good());
  const nlohmann::json j = nlohmann::json::parse(jf);
  EXPECT_TRUE(j["meta"]["gl_renderer"].is_string());
  EXPECT_TRUE(j["meta"]["machine"].is_string());
  EXPECT_TRUE(j["meta"]["date"].is_string());
  EXPECT_EQ(j["points"].size(), 4u);
  EXPECT_TRUE(j["roofline_s_per_fragment"]["64"]["texture3d"].is_number());

  // The summary: a row for each VTK setting.
  std::ifstream md(out + "/summary.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| gpu-raycast 1/voxel linear |"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("| cpu-raycast 1/voxel linear |"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("Roofline"), std::string::npos);

  // The plot: a readable PNG of the chart's size.
  vtkNew<vtkLaminaImageIO> io;
  vtkSmartPointer<vtkImageData> plot = io->ReadImage((out + "/plot-wavelet-32-64.png").c_str());
  ASSERT_TRUE(plot) << io->GetLastErrorMessage();
  int dims[3];
  plot->GetDimensions(dims);
  EXPECT_EQ(dims[0], 900);
  EXPECT_EQ(dims[1], 600);
}

// The region-of-interest experiment at a tiny size: one row per region, the regions' shares of
// the volume falling from 1 (no region) and the slices drawn never rising with them (the bounds
// sliced shrink); the markdown table has the same rows. Timings are not checked.
TEST(BenchOutputs, RegionsExperimentIsWellFormed)
{
  const char* bench = std::getenv("LAMINA_BENCH");
  ASSERT_TRUE(bench && *bench) << "LAMINA_BENCH must name lamina-bench";
  const std::string out = lamina_test::OutputPath("bench-regions");
  const std::string command = std::string("rm -rf '") + out + "' && '" + bench +
    "' --regions --size 48 --frames 1 --out '" + out + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream csv(out + "/regions.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "region,volume_fraction,median_wall_s,median_gpu_s,slices,vertices,crossings");
  double lastShare = 2.0, lastSlices = 1e30;
  int rows = 0;
  while (std::getline(csv, line))
  {
    // "name",share,wall,gpu,slices,vertices,crossings
    const size_t quote = line.find("\",");
    ASSERT_NE(quote, std::string::npos) << line;
    std::vector<double> v;
    std::stringstream ss(line.substr(quote + 2));
    std::string f;
    while (std::getline(ss, f, ','))
    {
      v.push_back(std::stod(f));
    }
    ASSERT_EQ(v.size(), 6u) << line;
    EXPECT_LT(v[0], lastShare) << line;
    EXPECT_LE(v[3], lastSlices) << line;
    EXPECT_GT(v[1], 0.0) << line;
    EXPECT_EQ(v[5], rows == 0 ? 0.0 : 2.0) << line; // a sphere: two crossings a pixel
    lastShare = v[0];
    lastSlices = v[3];
    ++rows;
  }
  EXPECT_EQ(rows, 6);
  std::ifstream md(out + "/regions.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| sphere, radius 0.2 x half the box |"), std::string::npos);
}
