// Translucent geometry inside a volume (issue 11): a translucent plane through the wavelet, drawn
// with VTK's dual depth peeling for volumes (vtkRenderer::UseDepthPeelingForVolumes), against a
// reference built from the same scene: the reference integrator over the volume in front of the
// plane, the plane's flat colour, the reference over the volume behind it, composited in that
// order. Without depth peeling VTK draws the plane first and the volume over it; both modes.
#define LAMINA_TEST_PREFIX "translucent"
#include "LaminaMapperTestScene.h"
#include "vtkCubeSource.h"

namespace
{
// The reference integral restricted to a box (a half space of the scene, as a closed surface).
vtkSmartPointer<vtkImageData> RestrictedReference(Scene& scene, const double bounds[6])
{
  vtkNew<vtkCubeSource> box;
  box->SetBounds(bounds[0], bounds[1], bounds[2], bounds[3], bounds[4], bounds[5]);
  box->Update();
  vtkNew<vtkVolumeReferenceIntegrator> ref;
  ref->SetInputData(scene.Image);
  ref->SetVolumeProperty(scene.Property);
  ref->SetCamera(scene.Camera());
  ref->SetImageSize(scene.W, scene.H);
  ref->SetRegionOfInterest(box->GetOutput());
  EXPECT_EQ(ref->Render(), 1);
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(ref->GetOutput());
  return out;
}

void CheckTranslucentPlane(bool axisAligned)
{
  const int W = 96, H = 96;
  Scene scene(W, H);
  ASSERT_TRUE(scene.Window);
  scene.SetInput(Wavelet());
  scene.Color->AddRGBPoint(37.0, 0.2, 0.3, 1.0);
  scene.Color->AddRGBPoint(277.0, 1.0, 0.3, 0.1);
  scene.Opacity->AddPoint(37.0, 0.0);
  scene.Opacity->AddPoint(277.0, 0.12);
  scene.Mapper->SetSlicesPerVoxel(2.0);
  if (axisAligned)
  {
    scene.Mapper->SetSlicingModeToAxisAligned();
  }
  // The plane z = 3 through the volume, flat green, opacity 0.4, larger than the view.
  const double z0 = 3.0, alpha = 0.4, green[3] = { 0.2, 0.9, 0.3 };
  scene.Renderer->AddActor(FlatPlane(z0, alpha, green));
  const double centre[3] = { 0.5, 0.5, 0.5 }, dir[3] = { -0.35, -0.3, -0.9 };
  Aim(scene.Camera(), centre, dir, 70.0, false, 30.0);
  scene.Renderer->ResetCameraClippingRange();

  // The reference: in front of the plane (the camera's side, z > z0), the plane, behind it.
  const double front[6] = { -100, 100, -100, 100, z0, 100 },
               back[6] = { -100, 100, -100, 100, -100, z0 };
  auto ref =
    OverPlane(RestrictedReference(scene, front), RestrictedReference(scene, back), alpha, green);

  const std::string mode = axisAligned ? "axis" : "view";
  scene.Renderer->SetUseDepthPeeling(1);
  scene.Renderer->SetUseDepthPeelingForVolumes(1);
  scene.Renderer->SetMaximumNumberOfPeels(8);
  scene.Renderer->SetOcclusionRatio(0.0);
  auto peeled = lamina_test::RenderRGBA(scene.Window);
  EXPECT_TRUE(scene.Stats()->GetRendered());
  EXPECT_NE(scene.Stats()->GetPeelingStage(), 0) << "the mapper ran inside the peeling pass";
  WritePNG(peeled, "plane-peeled-" + mode);
  WritePNG(ref, "plane-ref-" + mode);
  vtkNew<vtkLaminaImageCompare> cmp;
  ASSERT_TRUE(cmp->Compare(peeled, ref, nullptr));

  scene.Renderer->SetUseDepthPeeling(0);
  scene.Renderer->SetUseDepthPeelingForVolumes(0);
  auto pasted = lamina_test::RenderRGBA(scene.Window);
  EXPECT_EQ(scene.Stats()->GetPeelingStage(), 0);
  WritePNG(pasted, "plane-unpeeled-" + mode);
  vtkNew<vtkLaminaImageCompare> wrong;
  ASSERT_TRUE(wrong->Compare(pasted, ref, nullptr));
  std::cout << mode << "-aligned, a translucent plane inside the volume, RMSE against the "
            << "reference: depth peeling for volumes " << cmp->GetRMSE() << " (max "
            << cmp->GetMaxAbsError() << "); without (the plane under the volume) "
            << wrong->GetRMSE() << "\n";
  // DDP composites through 8-bit targets: a few 1/255 steps. Measured 1.79e-3 in both modes
  // (egl and xvfb alike); 2.2x. Elsewhere the old 6e-3.
  EXPECT_LT(cmp->GetRMSE(), lamina_test::Bound(4e-3, 6e-3));
  EXPECT_GT(wrong->GetRMSE(), 3.0 * cmp->GetRMSE());
}
}

TEST(TranslucentGeometry, PlaneInsideTheVolumeViewAligned)
{
  CheckTranslucentPlane(false);
}

TEST(TranslucentGeometry, PlaneInsideTheVolumeAxisAligned)
{
  CheckTranslucentPlane(true);
}
