// Shaded pictures (vtkVolumeProperty::ShadeOn) against the fp64 reference's shading (issue 21,
// item 3): the wavelet and the Marschner-Lobb signal, lit by the renderer's own headlight (made
// at the first render) or by one directional scene light, with Blinn-Phong's specular term and
// with Phong's, drawn by vtkTextureSliceVolumeMapper in
// both slicing modes at 2 and 4 slices per voxel, against vtkVolumeReferenceIntegrator given the
// same property, camera and lights (VTK 9.1's gradient: central differences n / (n - 1) voxels
// either side). The RMSE inside the silhouette stays within 1.1x of what llvmpipe measures and
// falls as the slices double. Printed beside it, for the record: the distance to a reference
// with the mapper's own one-voxel central differences, and how far VTK 9.1's scene-light path
// (which drops the ambient term) would move the picture.
#define LAMINA_TEST_PREFIX "shaded"
#include "LaminaMapperTestScene.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMarschnerLobbSource.h"

#include <map>

namespace
{
// The scene's field, transfer functions and Phong coefficients (those of TestAgainstVTK's
// shaded peers); the camera's focal point and distance.
void SetUpShadedScene(Scene& scene, const std::string& name, double focal[3], double& distance)
{
  if (name == "wavelet")
  {
    SetUpWavelet(scene);
    scene.Property->SetScalarOpacityUnitDistance(1.0);
    std::fill(focal, focal + 3, 0.5);
    distance = 90.0;
  }
  else
  {
    scene.SetInput(MarschnerLobbImage()); // 41^3 on [-1, 1]^3
    scene.Color->AddRGBPoint(0.0, 0.1, 0.3, 0.9);
    scene.Color->AddRGBPoint(0.5, 0.9, 0.8, 0.3);
    scene.Color->AddRGBPoint(1.0, 0.9, 0.2, 0.1);
    scene.Opacity->AddPoint(0.0, 0.0);
    scene.Opacity->AddPoint(0.3, 0.0);
    scene.Opacity->AddPoint(1.0, 0.25);
    scene.Property->SetScalarOpacityUnitDistance(0.05); // one voxel
    std::fill(focal, focal + 3, 0.0);
    distance = 6.0;
  }
  scene.Property->ShadeOn();
  SetPeersPhong(scene.Property.GetPointer());
}

// "headlight": the renderer's own, which it makes at the next render (it has no light then);
// "scene light": one directional light from the upper left, slightly warm; "one-sided scene
// light": the same with the renderer's two-sided lighting off, where the gradient's sign shows
// (two-sided lighting takes |N.L| and |N.H|: a normal pointing the wrong way looks the same).
void UseLights(Scene& scene, const std::string& light, const double focal[3])
{
  scene.Renderer->RemoveAllLights();
  scene.Renderer->SetTwoSidedLighting(light == "one-sided scene light" ? 0 : 1);
  if (light != "headlight")
  {
    vtkNew<vtkLight> l;
    l->SetLightTypeToSceneLight();
    l->SetFocalPoint(focal[0], focal[1], focal[2]);
    l->SetPosition(focal[0] - 60.0, focal[1] + 70.0, focal[2] + 40.0);
    l->SetColor(1.0, 0.95, 0.85);
    l->SetIntensity(0.9);
    scene.Renderer->AddLight(l);
  }
}

// The shaded reference of the scene as its camera and its renderer's lights stand now (call
// after a render: the renderer makes its headlight then).
vtkSmartPointer<vtkImageData> ShadedReference(Scene& scene, double gradientStep = 0.0)
{
  auto ref = scene.ReferenceIntegrator();
  ref->SetLights(scene.Renderer->GetLights());
  ref->SetTwoSidedLighting(scene.Renderer->GetTwoSidedLighting());
  ref->SetSpecularModel(scene.Mapper->GetSpecularModel()); // the same values
  ref->SetGradientStep(gradientStep);
  return RenderedReference(ref.GetPointer());
}

double InteriorRMSE(vtkImageData* image, vtkImageData* reference, vtkImageData* mask)
{
  vtkNew<vtkLaminaImageCompare> cmp;
  EXPECT_TRUE(cmp->Compare(image, reference, mask));
  return cmp->GetRMSE();
}

// What llvmpipe measured (RMSE over the pixels 2 inside the reference's silhouette, 64^2), by
// "scene light mode slices-per-voxel": against the reference as VTK defines the gradient, and
// against the one with one-voxel differences (the mapper's own). A rerun there is
// bit-identical; 1.1x is head-room that still sees a regression of a tenth. Most of it is the two
// definitions of the gradient: the mapper's central differences reach one voxel either side,
// VTK 9.1's n / (n - 1) (32/31 for the wavelet, 41/40 for Marschner-Lobb); against a reference with
// one-voxel differences the same pictures are 1.8-12x closer and converge at second order (0.53e-3
// -> 0.14e-3 for the wavelet's headlight, view-aligned).
const std::map<std::string, std::pair<double, double>> Measured = {
  { "wavelet headlight view-aligned 2", { 0.001377, 0.0005168 } },
  { "wavelet headlight view-aligned 4", { 0.001286, 0.0001318 } },
  { "wavelet headlight axis-aligned 2", { 0.001704, 0.0009557 } },
  { "wavelet headlight axis-aligned 4", { 0.001332, 0.0002486 } },
  { "wavelet scene light view-aligned 2", { 0.0008983, 0.0004682 } },
  { "wavelet scene light view-aligned 4", { 0.0007686, 0.0001232 } },
  { "wavelet scene light axis-aligned 2", { 0.001133, 0.0007854 } },
  { "wavelet scene light axis-aligned 4", { 0.0008038, 0.0002025 } },
  { "wavelet one-sided scene light view-aligned 2", { 0.0006984, 0.0002899 } },
  { "wavelet one-sided scene light view-aligned 4", { 0.000646, 7.773e-05 } },
  { "wavelet one-sided scene light axis-aligned 2", { 0.0008752, 0.0004678 } },
  { "wavelet one-sided scene light axis-aligned 4", { 0.0006728, 0.000121 } },
  { "marschner-lobb headlight view-aligned 2", { 0.003714, 0.001363 } },
  { "marschner-lobb headlight view-aligned 4", { 0.003494, 0.0002596 } },
  { "marschner-lobb headlight axis-aligned 2", { 0.004273, 0.002514 } },
  { "marschner-lobb headlight axis-aligned 4", { 0.003502, 0.000445 } },
  { "marschner-lobb scene light view-aligned 2", { 0.003741, 0.0008396 } },
  { "marschner-lobb scene light view-aligned 4", { 0.003634, 0.0001818 } },
  { "marschner-lobb scene light axis-aligned 2", { 0.003839, 0.00133 } },
  { "marschner-lobb scene light axis-aligned 4", { 0.003631, 0.0002714 } },
  { "marschner-lobb one-sided scene light view-aligned 2", { 0.001748, 0.0003678 } },
  { "marschner-lobb one-sided scene light view-aligned 4", { 0.001688, 9.338e-05 } },
  { "marschner-lobb one-sided scene light axis-aligned 2", { 0.001776, 0.0005706 } },
  { "marschner-lobb one-sided scene light axis-aligned 4", { 0.00169, 0.0001427 } },
  // Phong's specular term (measured through OSMesa, VTK 9.3: the same llvmpipe as EGL's).
  { "wavelet headlight phong view-aligned 2", { 0.001247, 0.0005382 } },
  { "wavelet headlight phong view-aligned 4", { 0.001132, 0.0001348 } },
  { "wavelet headlight phong axis-aligned 2", { 0.001584, 0.0009544 } },
  { "wavelet headlight phong axis-aligned 4", { 0.001182, 0.0002457 } },
  { "wavelet scene light phong view-aligned 2", { 0.0008741, 0.0004862 } },
  { "wavelet scene light phong view-aligned 4", { 0.000729, 0.0001297 } },
  { "wavelet scene light phong axis-aligned 2", { 0.001119, 0.00083 } },
  { "wavelet scene light phong axis-aligned 4", { 0.0007593, 0.0002126 } },
  { "wavelet one-sided scene light phong view-aligned 2", { 0.000683, 0.0002819 } },
  { "wavelet one-sided scene light phong view-aligned 4", { 0.0006359, 7.959e-05 } },
  { "wavelet one-sided scene light phong axis-aligned 2", { 0.0008574, 0.000463 } },
  { "wavelet one-sided scene light phong axis-aligned 4", { 0.0006623, 0.0001215 } },
  { "marschner-lobb headlight phong view-aligned 2", { 0.003338, 0.001751 } },
  { "marschner-lobb headlight phong view-aligned 4", { 0.002932, 0.0004923 } },
  { "marschner-lobb headlight phong axis-aligned 2", { 0.003856, 0.002577 } },
  { "marschner-lobb headlight phong axis-aligned 4", { 0.002998, 0.0007421 } },
  { "marschner-lobb scene light phong view-aligned 2", { 0.003264, 0.0008059 } },
  { "marschner-lobb scene light phong view-aligned 4", { 0.00314, 0.0001899 } },
  { "marschner-lobb scene light phong axis-aligned 2", { 0.00333, 0.001194 } },
  { "marschner-lobb scene light phong axis-aligned 4", { 0.003144, 0.0002738 } },
  { "marschner-lobb one-sided scene light phong view-aligned 2", { 0.001748, 0.0003678 } },
  { "marschner-lobb one-sided scene light phong view-aligned 4", { 0.001687, 9.337e-05 } },
  { "marschner-lobb one-sided scene light phong axis-aligned 2", { 0.001776, 0.0005706 } },
  { "marschner-lobb one-sided scene light phong axis-aligned 4", { 0.00169, 0.0001426 } },
};

void AgainstTheShadedReference(const std::string& name)
{
  const auto start = std::chrono::steady_clock::now();
  Scene scene(64, 64); // 64^2: the shaded reference is the slow part
  ASSERT_TRUE(scene.Window);
  double focal[3], distance;
  SetUpShadedScene(scene, name, focal, distance);
  const double dir[3] = { -std::sin(30 * Pi / 180) * std::cos(20 * Pi / 180),
    -std::sin(20 * Pi / 180), -std::cos(30 * Pi / 180) * std::cos(20 * Pi / 180) };
  const std::string lights[3] = { "headlight", "scene light", "one-sided scene light" };
  for (int run = 0; run < 6; ++run)
  {
    // Blinn-Phong's specular term (VTK 9.1's ray caster's), then Phong's (VTK 9.2's and 9.3's):
    // each set explicitly, so that every VTK's flavour checks both against the same bounds.
    const bool phong = run >= 3;
    const std::string& light = lights[run % 3];
    const std::string lightName = light + (phong ? " phong" : "");
    scene.Mapper->SetSpecularModel(phong ? vtkTextureSliceVolumeMapper::SPECULAR_PHONG
                                         : vtkTextureSliceVolumeMapper::SPECULAR_BLINN_PHONG);
    UseLights(scene, light, focal);
    Aim(scene.Camera(), focal, dir, distance, false, 30.0);
    scene.Mapper->SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);
    scene.Mapper->SetSlicesPerVoxel(2.0);
    scene.Render(); // the renderer makes its headlight now, if it has no light
    ASSERT_EQ(scene.Renderer->GetLights()->GetNumberOfItems(), 1);
    EXPECT_EQ(vtkLight::SafeDownCast(scene.Renderer->GetLights()->GetItemAsObject(0))
                ->LightTypeIsHeadlight(),
      light == "headlight");
    const auto t0 = std::chrono::steady_clock::now();
    auto ref = ShadedReference(scene);
    const double refSeconds = Seconds(t0);
    auto oneVoxel = ShadedReference(scene, 1.0); // the mapper's own central differences
    int kept = 0, covered = 0;
    auto interior = InteriorMask(ref, 2, &kept, &covered);
    EXPECT_GT(kept, scene.W * scene.H / 8) << name << ": the volume is there";
    const std::string file =
      (light == "headlight" ? "headlight" : (light == "scene light" ? "scenelight" : "onesided")) +
      std::string(phong ? "-phong" : "");
    WritePNG(ref, name + "-" + file + "-reference");
    // (VTK 9.1's ray caster lights one scene light through its multi-light path, whose ambient
    // term is ka times the lights' ambient colours, black by default: measured, that alone
    // moves the picture by 0.036 (wavelet) and 0.047 (Marschner-Lobb) from the reference.)
    std::cout << name << ", " << lightName << ": reference " << refSeconds << " s, " << kept
              << " pixels 2 inside its silhouette (of " << covered << ")\n";
    for (int mode :
      { vtkTextureSliceVolumeMapper::VIEW_ALIGNED, vtkTextureSliceVolumeMapper::AXIS_ALIGNED })
    {
      const std::string m =
        mode == vtkTextureSliceVolumeMapper::VIEW_ALIGNED ? "view-aligned" : "axis-aligned";
      scene.Mapper->SetSlicingMode(mode);
      double previous = 0.0, previousOneVoxel = 0.0;
      for (double spv : { 2.0, 4.0 })
      {
        scene.Mapper->SetSlicesPerVoxel(spv);
        vtkImageData* image = scene.Render();
        ASSERT_TRUE(scene.Stats()->GetRendered());
        ASSERT_TRUE(AllFinite(image));
        EXPECT_TRUE(scene.Stats()->GetGradientsUsed());
        const std::string label = name + " " + lightName + " " + m + " " + std::to_string(int(spv));
        const double e = InteriorRMSE(image, ref, interior);
        const double e1 = InteriorRMSE(image, oneVoxel, interior);
        std::cout << "  " << m << " " << spv << " slices per voxel: RMSE " << e
                  << " (against one-voxel central differences: " << e1 << ")\n";
        if (spv == 4.0)
        {
          WritePNG(image, name + "-" + file + "-" + m);
          EXPECT_LT(e, previous) << label << ": the error falls as the slices double";
          // With the mapper's own gradient the shading's own error shows: second order.
          EXPECT_LT(e1, 0.5 * previousOneVoxel) << label << ": against one-voxel differences";
        }
        previous = e;
        previousOneVoxel = e1;
        const auto found = Measured.find(label);
        EXPECT_NE(found, Measured.end()) << label << ": no llvmpipe measurement to bound it by";
        const std::pair<double, double> measured =
          found == Measured.end() ? std::make_pair(0.0, 0.0) : found->second;
        EXPECT_LE(e, lamina_test::Bound(1.1 * measured.first, 4.0 / 255))
          << label << " (measured " << measured.first << ")";
        EXPECT_LE(e1, lamina_test::Bound(1.1 * measured.second, 4.0 / 255))
          << label << " against one-voxel differences (measured " << measured.second << ")";
      }
    }
  }
  std::cout << name << " shaded against the reference: " << Seconds(start) << " s\n";
}
} // namespace

TEST(ShadedReference, Wavelet)
{
  AgainstTheShadedReference("wavelet");
}

TEST(ShadedReference, MarschnerLobb)
{
  AgainstTheShadedReference("marschner-lobb");
}
