// Our own baselines: the mapper's float output for the main scenes, both slicing modes, against
// images stored in Testing/Baseline (EXR, premultiplied RGBA), so that any change in our output
// shows. On Mesa's llvmpipe the comparison is as tight as llvmpipe itself is deterministic: a
// rerun on one machine is bit-identical (max difference 0; Stress.RatesOpacitiesAndRepeatability
// holds that), but llvmpipe's generated code follows the CPU's features, and the baselines
// (written on one AMD EPYC) differ on another EPYC (AVX-512) by at most 7.2e-7 (12 float ulps
// near 1; RMSE 6.7e-8; 0 on 4 of the 10 scenes). The bound there is max 1e-6 and RMSE 2e-7: a
// thousand times below the smallest real change seen. (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1 moves the
// MRI by 5.6e-4: the bound sees llvmpipe's own code paths apart.) On other GL implementations (a
// GPU's texture filtering rounds its weights to a few bits) the bound is RMSE 2e-4, max 1e-2: it
// still sees a change of the sampling, compositing, classification or shading (the axis-aligned
// and view-aligned pictures of the wavelet differ by RMSE 2.5e-5 in MIP, 1.8e-4 in composite).
//
// Regenerate after an intended change, and look at the new images before committing them:
//   cmake --build build --target lamina-update-baselines
// (runs this test with --update-baselines, which ctest never passes: it writes
// Testing/Baseline/<scene>.exr in the source tree and compares nothing; git diff --stat then
// shows which changed).
#define LAMINA_TEST_PREFIX "Baseline"
#include "LaminaMapperTestScene.h"

#include "vtkContourValues.h"

#ifndef LAMINA_BASELINE_DIR
#error "LAMINA_BASELINE_DIR must name the source tree's Testing/Baseline"
#endif

namespace
{
// Set by --update-baselines on the command line (the lamina-update-baselines target).
bool UpdateBaselines = false;

// Renders the scene with our mapper in `mode` and checks it against Testing/Baseline/name.exr
// (or writes it there in update mode).
void CheckBaseline(Scene& scene, const std::string& name)
{
  vtkImageData* image = scene.Render();
  ASSERT_TRUE(scene.Stats()->GetRendered()) << name;
  const std::string path = std::string(LAMINA_BASELINE_DIR) + "/" + name + ".exr";
  vtkNew<vtkLaminaImageIO> io;
  if (UpdateBaselines)
  {
    ASSERT_TRUE(io->WriteImage(image, path.c_str())) << io->GetLastErrorMessage();
    std::cout << "wrote " << path << "\n";
    return;
  }
  vtkSmartPointer<vtkImageData> baseline = io->ReadImage(path.c_str());
  ASSERT_TRUE(baseline) << path << " is missing or unreadable (" << io->GetLastErrorMessage()
                        << "); regenerate with the lamina-update-baselines target";
  vtkNew<vtkLaminaImageCompare> cmp;
  ASSERT_TRUE(cmp->Compare(image, baseline)) << name;
  std::cout << name << ": RMSE " << cmp->GetRMSE() << ", max " << cmp->GetMaxAbsError()
            << " against the baseline\n";
  const std::string& renderer = lamina_test::RendererName();
  EXPECT_LE(cmp->GetRMSE(), lamina_test::Bound(2e-7, 2e-4)) << name << " on " << renderer;
  EXPECT_LE(cmp->GetMaxAbsError(), lamina_test::Bound(1e-6, 1e-2)) << name << " on " << renderer;
  WritePNG(image, name);
}

void Orbit(Scene& scene, const double focal[3], double distance, bool parallel, double scale)
{
  const double dir[3] = { -std::sin(30 * Pi / 180) * std::cos(20 * Pi / 180),
    -std::sin(20 * Pi / 180), -std::cos(30 * Pi / 180) * std::cos(20 * Pi / 180) };
  Aim(scene.Camera(), focal, dir, distance, parallel, parallel ? scale : 30.0);
}
}

TEST(Baselines, MainScenes)
{
  for (const char* mode : { "slice3d", "slice2d" })
  {
    const std::string m = mode;
    auto setMode = [&](Scene& scene)
    {
      if (m == "slice2d")
      {
        scene.Mapper->SetSlicingModeToAxisAligned();
      }
      scene.Mapper->SetSlicesPerVoxel(2.0);
    };
    {
      // The wavelet: composite (perspective), MIP (parallel), shaded composite, isosurface.
      Scene scene(96, 96);
      ASSERT_TRUE(scene.Window);
      setMode(scene);
      SetUpWavelet(scene);
      const double focal[3] = { 0.5, 0.5, 0.5 };
      Orbit(scene, focal, 90.0, false, 28.0);
      CheckBaseline(scene, m + "-wavelet-composite");
      scene.Mapper->SetBlendMode(vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND);
      Orbit(scene, focal, 90.0, true, 28.0);
      CheckBaseline(scene, m + "-wavelet-mip");
      scene.Mapper->SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);
      scene.Property->ShadeOn();
      // The baselines' specular term in every flavour (the default follows the VTK built
      // against); TestShadedReference checks Phong's.
      scene.Mapper->SetSpecularModelToBlinnPhong();
      scene.Property->SetAmbient(0.1);
      scene.Property->SetDiffuse(0.7);
      scene.Property->SetSpecular(0.2);
      Orbit(scene, focal, 90.0, false, 28.0);
      CheckBaseline(scene, m + "-wavelet-shaded");
      // Isosurfaces: more opaque than the volume's ramp, so that the surfaces count.
      double range[2];
      scene.Image->GetPointData()->GetScalars()->GetRange(range);
      scene.Opacity->RemoveAllPoints();
      scene.Opacity->AddPoint(range[0], 0.4);
      scene.Opacity->AddPoint(range[1], 0.9);
      scene.Mapper->SetBlendMode(vtkVolumeMapper::ISOSURFACE_BLEND);
      scene.Property->GetIsoSurfaceValues()->SetValue(0, 160.0);
      scene.Property->GetIsoSurfaceValues()->SetValue(1, 220.0);
      CheckBaseline(scene, m + "-wavelet-isosurfaces");
    }
    if (HaveMRI())
    {
      Scene scene(96, 96);
      ASSERT_TRUE(scene.Window);
      setMode(scene);
      double focal[3];
      SetUpMRI(scene, focal);
      Orbit(scene, focal, 500.0, false, 120.0);
      CheckBaseline(scene, m + "-mri-composite");
    }
  }
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i)
  {
    UpdateBaselines = UpdateBaselines || std::string(argv[i]) == "--update-baselines";
  }
  return RUN_ALL_TESTS();
}
