// The measuring stick holds together: lamina-render's VTK ray casters and the fp64 reference
// integrator, given the same scene, place the same camera and agree within the ray casters'
// known error floors (8-bit output, sampling at a finite step). A camera off by a pixel, a
// transfer function mapped differently or an image flipped would break these bounds.
#include "LaminaTestUtilities.h"
#include "vtkLaminaImageCompare.h"
#include "vtkLaminaImageIO.h"

#include "vtkDataSetTriangleFilter.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSphereSource.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLImageDataWriter.h"
#include "vtkXMLPolyDataWriter.h"
#include "vtkXMLUnstructuredGridWriter.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace
{
// An output file of this ctest entry: its EGL and Xvfb entries run side by side under
// `ctest -j 2` and share the output folder, so each name carries the route.
std::string Out(const std::string& name)
{
  const char* route = std::getenv("LAMINA_WINDOW");
  return lamina_test::OutputPath(
    "peers-" + std::string(route && *route ? route : "auto") + "-" + name);
}

vtkSmartPointer<vtkImageData> Render(const std::string& mapper, const std::string& extra)
{
  const std::string exr = Out(mapper + ".exr");
  const lamina_test::CommandResult r = lamina_test::RenderCLI(
    "--mapper " + mapper + " --size 128x96 --azimuth 30 --elevation 20 -o " + exr + " " + extra);
  EXPECT_EQ(r.Code, 0) << mapper << ": " << r.Err;
  vtkNew<vtkLaminaImageIO> io;
  return io->ReadImage(exr.c_str());
}
}

TEST(RenderPeers, RayCastersAgreeWithTheReference)
{
  // Four samples per voxel: the ray casters' sampling error stays well below their 8-bit floor.
  const std::string scene = "--slices-per-voxel 4";
  auto reference = Render("reference", scene);
  auto gpu = Render("gpu-raycast", scene);
  auto cpu = Render("cpu-raycast", scene);
  ASSERT_TRUE(reference && gpu && cpu);

  vtkNew<vtkLaminaImageCompare> compare;
  ASSERT_TRUE(compare->Compare(gpu, reference));
  std::cout << "gpu-raycast vs reference: max " << compare->GetMaxAbsError() << " rmse "
            << compare->GetRMSE() << " psnr " << compare->GetPSNR() << "\n";
  // The GPU ray caster at 4 samples per voxel: 8-bit output (1/255 = 0.0039 per channel) plus
  // its first-order sampling error. Measured on llvmpipe (128x96): RMSE 1.149e-3, max 7.81e-3;
  // 1.1x there (a rerun is bit-identical), the earlier 0.004 and 0.02 elsewhere.
  EXPECT_LT(compare->GetRMSE(), lamina_test::Bound(1.1 * 1.149e-3, 0.004));
  EXPECT_LT(compare->GetMaxAbsError(), lamina_test::Bound(1.1 * 7.810e-3, 0.02));

  ASSERT_TRUE(compare->Compare(cpu, reference));
  std::cout << "cpu-raycast vs reference: max " << compare->GetMaxAbsError() << " rmse "
            << compare->GetRMSE() << " psnr " << compare->GetPSNR() << "\n";
  // vtkFixedPointVolumeRayCastMapper is the coarser peer: 15-bit fixed-point colour and opacity
  // tables, its own ray start and opacity correction, and an image drawn back through a
  // texture. Measured on llvmpipe (128x96): RMSE 1.453e-2, max 0.1433 at the volume's fringe;
  // 1.1x there, the earlier 0.025 and 0.2 elsewhere (issue 5 examined the difference).
  EXPECT_LT(compare->GetRMSE(), lamina_test::Bound(1.1 * 1.453e-2, 0.025));
  EXPECT_LT(compare->GetMaxAbsError(), lamina_test::Bound(1.1 * 0.1433, 0.2));
}

// lamina-render --mapper slice2d (the axis-aligned mode) and slice3d against the reference through
// the CLI's own --compare, with the stats a user reads: the stack drawn, the texture bytes.
TEST(RenderPeers, SlicingMappersThroughTheCLI)
{
  const std::string view = " --size 128x96 --azimuth 30 --elevation 20 --slices-per-voxel 2";
  const std::string ref = Out("slicing-reference.exr");
  ASSERT_EQ(lamina_test::RenderCLI("--mapper reference" + view + " -o " + ref).Code, 0);
  for (const std::string mapper : { "slice2d", "slice3d" })
  {
    const std::string out = Out(mapper + ".png");
    const lamina_test::CommandResult r = lamina_test::RenderCLI(
      "--mapper " + mapper + view + " --stats --compare " + ref + " -o " + out);
    ASSERT_EQ(r.Code, 0) << r.Err;
    const auto stats = nlohmann::json::parse(r.Out);
    const double rmse = stats["compare"]["rmse"];
    std::cout << mapper << " vs reference: rmse " << rmse << " max "
              << stats["compare"]["max_abs_error"] << "\n";
    // Measured on llvmpipe: slice2d 7.965e-5, slice3d 3.933e-5 (the CLI's float result against
    // its reference mapper's EXR); 1.1x there. Elsewhere ACCURACY.md's slice2d 4e-3, slice3d 2e-3
    // at 2 slices per voxel.
    const bool stacks = mapper == "slice2d";
    EXPECT_LT(rmse, lamina_test::Bound(1.1 * (stacks ? 7.965e-5 : 3.933e-5), stacks ? 4e-3 : 2e-3));
    EXPECT_EQ(stats["compare"]["components"], 4);
    // The default scene, float scalars: 64^3 x 4 bytes on the GPU (one stack, or the 3D texture).
    EXPECT_EQ(stats["volume_texture_bytes"], 64 * 64 * 64 * 4);
    if (mapper == "slice2d")
    {
      EXPECT_EQ(stats["major_axis"], 2); // azimuth 30, elevation 20: closest to z
      EXPECT_EQ(stats["stacks_drawn"], 4);
      EXPECT_EQ(stats["stacks_uploaded"], 4);
      EXPECT_EQ(stats["second_stack_weight"], 0.0);
    }
  }
  // Shaded: the reference integrator shades as VTK's ray caster defines it (the default
  // headlight, central differences n/(n-1) voxels apart); slice3d against it through the CLI.
  const std::string shadedRef = Out("shaded-reference.exr");
  ASSERT_EQ(
    lamina_test::RenderCLI("--mapper reference --shade" + view + " -o " + shadedRef).Code, 0);
  const lamina_test::CommandResult shaded = lamina_test::RenderCLI("--mapper slice3d --shade" +
    view + " --stats --compare " + shadedRef + " -o " + Out("shaded-slice3d.png"));
  ASSERT_EQ(shaded.Code, 0) << shaded.Err;
  const double shadedRMSE = nlohmann::json::parse(shaded.Out)["compare"]["rmse"];
  std::cout << "slice3d --shade vs the shaded reference: rmse " << shadedRMSE << "\n";
  // Measured 2.421e-4 on llvmpipe (Lamina's one-voxel gradient stencil against VTK's
  // n/(n-1)): 1.1x there, 4/255 elsewhere.
  EXPECT_LT(shadedRMSE, lamina_test::Bound(1.1 * 2.421e-4, 4.0 / 255));

  // A reference of another size cannot be compared: exit code 2, the file named.
  const lamina_test::CommandResult r = lamina_test::RenderCLI(
    "--mapper slice2d --size 64x64 -o " + Out("mismatch.png") + " --compare " + ref);
  EXPECT_EQ(r.Code, 2);
  EXPECT_NE(r.Err.find(ref), std::string::npos) << r.Err;
}

// --region: a closed surface (a sphere inside the default scene's wavelet, off its centre) and a
// grid of tetrahedra (a cube, five tetrahedra), through the slicing mappers against the
// reference integrator given the same region, through the CLI's --compare; the region is in the
// stats, and the picture is the region's (far from the uncut volume's).
TEST(RenderPeers, RegionOfInterestThroughTheCLI)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(5.0, 0.0, 0.0);
  sphere->SetRadius(20.0);
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(16);
  sphere->Update();
  const std::string vtp = Out("region-sphere.vtp");
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(sphere->GetOutput());
  writer->SetFileName(vtp.c_str());
  ASSERT_EQ(writer->Write(), 1);
  vtkNew<vtkImageData> cube;
  cube->SetDimensions(2, 2, 2);
  cube->SetOrigin(-12.0, -10.0, -8.0);
  cube->SetSpacing(22.0, 20.0, 18.0);
  vtkNew<vtkDataSetTriangleFilter> tetrahedra;
  tetrahedra->SetInputData(cube);
  tetrahedra->Update();
  const std::string vtu = Out("region-cube.vtu");
  vtkNew<vtkXMLUnstructuredGridWriter> gridWriter;
  gridWriter->SetInputData(tetrahedra->GetOutput());
  gridWriter->SetFileName(vtu.c_str());
  ASSERT_EQ(gridWriter->Write(), 1);

  const std::string view = " --size 96x96 --azimuth 30 --elevation 20 --slices-per-voxel 2";
  const std::string whole = Out("region-whole.exr");
  ASSERT_EQ(lamina_test::RenderCLI("--mapper reference" + view + " -o " + whole).Code, 0);
  // Measured on llvmpipe (slice3d / slice2d against the reference, RMSE): sphere 1.182e-5 /
  // 2.143e-5, cube 1.293e-5 / 2.409e-5; 1.1x there, ACCURACY.md's 2e-3 / 4e-3 elsewhere.
  const struct
  {
    std::string Name, File;
    double Slice3D, Slice2D;
  } regions[] = { { "sphere", vtp, 1.182e-5, 2.143e-5 }, { "cube", vtu, 1.293e-5, 2.409e-5 } };
  for (const auto& region : regions)
  {
    const std::string ref = Out("region-" + region.Name + "-reference.exr");
    const lamina_test::CommandResult r = lamina_test::RenderCLI("--mapper reference" + view +
      " --region " + region.File + " --stats --compare " + whole + " -o " + ref);
    ASSERT_EQ(r.Code, 0) << r.Err;
    const auto refStats = nlohmann::json::parse(r.Out);
    EXPECT_EQ(refStats["region"], region.File);
    const double cut = refStats["compare"]["rmse"];
    EXPECT_GT(cut, 0.01) << region.Name << ": the region cut nothing";
    for (const std::string mapper : { "slice3d", "slice2d" })
    {
      const lamina_test::CommandResult s = lamina_test::RenderCLI("--mapper " + mapper + view +
        " --region " + region.File + " --stats --compare " + ref + " -o " +
        Out("region-" + region.Name + "-" + mapper + ".png"));
      ASSERT_EQ(s.Code, 0) << s.Err;
      const double rmse = nlohmann::json::parse(s.Out)["compare"]["rmse"];
      std::cout << region.Name << " " << mapper << " vs the reference: rmse " << rmse
                << " (the region against the whole volume: " << cut << ")\n";
      const bool stacks = mapper == "slice2d";
      EXPECT_LT(rmse,
        lamina_test::Bound(1.1 * (stacks ? region.Slice2D : region.Slice3D), stacks ? 4e-3 : 2e-3))
        << region.Name << " " << mapper;
    }
  }
}

// A binary mask through the CLI (--mask): a ball off the default volume's centre, as a .vti of
// its 64^3 points; the slicing mappers against the reference with the same mask.
TEST(RenderPeers, MaskThroughTheCLI)
{
  vtkNew<vtkImageData> mask;
  mask->SetDimensions(64, 64, 64);
  mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* values = static_cast<unsigned char*>(mask->GetScalarPointer());
  for (int k = 0, n = 0; k < 64; ++k)
  {
    for (int j = 0; j < 64; ++j)
    {
      for (int i = 0; i < 64; ++i, ++n)
      {
        const double x = i - 26.0, y = j - 32.0, z = k - 35.0;
        values[n] = x * x + y * y + z * z < 22.0 * 22.0 ? 1 : 0;
      }
    }
  }
  const std::string vti = Out("mask-ball.vti");
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(mask);
  writer->SetFileName(vti.c_str());
  ASSERT_EQ(writer->Write(), 1);
  const std::string view = " --size 96x96 --azimuth 30 --elevation 20 --slices-per-voxel 2";
  const std::string whole = Out("mask-whole.exr"), ref = Out("mask-reference.exr");
  ASSERT_EQ(lamina_test::RenderCLI("--mapper reference" + view + " -o " + whole).Code, 0);
  const lamina_test::CommandResult r = lamina_test::RenderCLI(
    "--mapper reference" + view + " --mask " + vti + " --stats --compare " + whole + " -o " + ref);
  ASSERT_EQ(r.Code, 0) << r.Err;
  const auto refStats = nlohmann::json::parse(r.Out);
  EXPECT_EQ(refStats["mask"], vti);
  const double cut = refStats["compare"]["rmse"];
  EXPECT_GT(cut, 0.01) << "the mask cut nothing";
  // Measured on llvmpipe (RMSE against the reference): slice3d 3.320e-4, slice2d 6.391e-4; 1.1x
  // there, ACCURACY.md's 2e-3 / 4e-3 elsewhere.
  for (const std::string mapper : { "slice3d", "slice2d" })
  {
    const lamina_test::CommandResult s = lamina_test::RenderCLI("--mapper " + mapper + view +
      " --mask " + vti + " --stats --compare " + ref + " -o " + Out("mask-" + mapper + ".png"));
    ASSERT_EQ(s.Code, 0) << s.Err;
    const double rmse = nlohmann::json::parse(s.Out)["compare"]["rmse"];
    std::cout << mapper << " with the mask vs the reference: rmse " << rmse
              << " (the mask against the whole volume: " << cut << ")\n";
    const bool stacks = mapper == "slice2d";
    EXPECT_LT(rmse, lamina_test::Bound(1.1 * (stacks ? 6.391e-4 : 3.320e-4), stacks ? 4e-3 : 2e-3))
      << mapper;
  }
}

// Multi-component data through the CLI: every component drawn (independent, each with its own
// default functions over its own range; dependent two; unsigned char RGBA), slice3d and slice2d
// against the reference, and each picture far from the first component's alone.
TEST(RenderPeers, ComponentsThroughTheCLI)
{
  const int n = 40;
  auto blob = [](double x, double y, double z, double cx, double cy, double cz, double w)
  { return std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz)) / w); };
  vtkNew<vtkFloatArray> two, first;
  two->SetNumberOfComponents(2);
  vtkNew<vtkUnsignedCharArray> rgba;
  rgba->SetNumberOfComponents(4);
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const double a = blob(i, j, k, 15, 20, 20, 90.0), b = blob(i, j, k, 25, 20, 18, 70.0);
        two->InsertNextTuple2(a, b);
        first->InsertNextValue(static_cast<float>(a));
        rgba->InsertNextTuple4(std::floor(255 * a), std::floor(128 + 100 * std::sin(0.2 * i)),
          std::floor(255 * (1 - b)), std::floor(230 * std::max(a, b)));
      }
    }
  }
  auto write = [&](vtkDataArray* scalars, const std::string& name)
  {
    vtkNew<vtkImageData> image;
    image->SetDimensions(n, n, n);
    image->GetPointData()->SetScalars(scalars);
    const std::string vti = Out(name + ".vti");
    vtkNew<vtkXMLImageDataWriter> writer;
    writer->SetInputData(image);
    writer->SetFileName(vti.c_str());
    EXPECT_EQ(writer->Write(), 1);
    return vti;
  };
  const std::string twoVti = write(two, "two-components"), firstVti = write(first, "first");
  const std::string rgbaVti = write(rgba, "rgba");
  const std::string view = " --size 96x96 --azimuth 30 --elevation 20 --slices-per-voxel 2";
  struct Case
  {
    const char* Name;
    std::string Volume, Components;
    double Slice3D, Slice2D; // RMSE against the reference, measured on llvmpipe (1.1x there,
                             // ACCURACY.md's 2e-3 / 4e-3 elsewhere)
  };
  const Case cases[] = {
    { "independent", twoVti, "independent", 2.797e-4, 3.528e-4 },
    { "dependent", twoVti, "dependent", 2.117e-5, 7.420e-5 },
    { "rgba", rgbaVti, "dependent", 1.810e-4, 1.803e-4 },
  };
  const std::string firstRef = Out("components-first-ref.exr");
  ASSERT_EQ(
    lamina_test::RenderCLI("--mapper reference" + view + " " + firstVti + " -o " + firstRef).Code,
    0);
  for (const Case& c : cases)
  {
    const std::string ref = Out(std::string("components-") + c.Name + "-ref.exr");
    const lamina_test::CommandResult r = lamina_test::RenderCLI("--mapper reference" + view + " " +
      c.Volume + " --components " + c.Components + " --stats --compare " + firstRef + " -o " + ref);
    ASSERT_EQ(r.Code, 0) << r.Err;
    const auto refStats = nlohmann::json::parse(r.Out);
    EXPECT_EQ(refStats["components"], c.Volume == rgbaVti ? 4 : 2);
    EXPECT_EQ(refStats["independent_components"], c.Components == "independent");
    const double alone = refStats["compare"]["rmse"];
    for (const std::string mapper : { "slice3d", "slice2d" })
    {
      const lamina_test::CommandResult s = lamina_test::RenderCLI("--mapper " + mapper + view +
        " " + c.Volume + " --components " + c.Components + " --stats --compare " + ref + " -o " +
        Out(std::string("components-") + c.Name + "-" + mapper + ".png"));
      ASSERT_EQ(s.Code, 0) << s.Err;
      const double rmse = nlohmann::json::parse(s.Out)["compare"]["rmse"];
      std::cout << c.Name << " components, " << mapper << " vs the reference: rmse " << rmse
                << " (the first component alone: " << alone << ")\n";
      const bool stacks = mapper == "slice2d";
      EXPECT_LT(
        rmse, lamina_test::Bound(1.1 * (stacks ? c.Slice2D : c.Slice3D), stacks ? 4e-3 : 2e-3))
        << c.Name << " " << mapper;
      EXPECT_GT(alone, 10.0 * rmse) << c.Name << ": every component is drawn";
    }
  }
}
