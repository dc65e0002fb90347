// lamina-bench's smoke test: a tiny sweep (the executable named by LAMINA_BENCH, --tiny) writes
// a well-formed CSV (the header and one row per setting, every number finite), a JSON with the
// machine, GL renderer, date and the same points, a summary table naming each VTK setting, and
// a readable 900 x 600 plot. Timings are not checked.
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
    ASSERT_EQ(fields.size(), 16u) << line;
    for (size_t i = 5; i < fields.size(); ++i)
    {
      EXPECT_TRUE(std::isfinite(std::stod(fields[i]))) << line;
    }
    EXPECT_GT(std::stod(fields[5]), 0.0) << line;  // median wall time
    EXPECT_GE(std::stod(fields[9]), 0.0) << line;  // RMSE
    EXPECT_LT(std::stod(fields[9]), 0.05) << line; // a sane picture, not a blank one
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
