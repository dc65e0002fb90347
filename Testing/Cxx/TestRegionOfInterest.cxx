// Regions of interest (vtkTextureSliceVolumeMapper::SetRegionOfInterest) against the fp64
// reference integrator restricted to the same region: a tetrahedral cylinder and a cut-away box
// (concave: up to four crossings a ray) in both slicing modes, a closed polydata sphere
// pre-integrated in parallel projection, the eye inside a region, a label map's surface, maximum
// intensity, fewer slices for a smaller region, a region that changes, and bad regions.
#define LAMINA_TEST_PREFIX "region"
#include "LaminaMapperTestScene.h"
#include "LaminaTestRegions.h"
#include "vtkAppendFilter.h"
#include "vtkContourValues.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDiscreteFlyingEdges3D.h"
#include "vtkRegionOfInterestSurface.h"

namespace
{
// The wavelet 32^3 (bounds -15..16) with a ramp of colour and a moderate opacity.
void WaveletScene(Scene& scene)
{
  scene.SetInput(Wavelet());
  scene.Color->AddRGBPoint(37.0, 0.2, 0.3, 1.0);
  scene.Color->AddRGBPoint(150.0, 0.9, 0.9, 0.4);
  scene.Color->AddRGBPoint(277.0, 1.0, 0.2, 0.1);
  scene.Opacity->AddPoint(37.0, 0.0);
  scene.Opacity->AddPoint(120.0, 0.05);
  scene.Opacity->AddPoint(277.0, 0.3);
  scene.Property->SetScalarOpacityUnitDistance(1.0);
  scene.Mapper->SetSlicesPerVoxel(2.0);
}

// The same, looked at along `dir` from 70 units away (perspective at `scaleOrAngle` degrees, or
// parallel at that scale).
void WaveletScene(
  Scene& scene, const double dir[3], bool parallel = false, double scaleOrAngle = 30.0)
{
  WaveletScene(scene);
  const double centre[3] = { 0.5, 0.5, 0.5 };
  Aim(scene.Camera(), centre, dir, 70.0, parallel, scaleOrAngle);
}

// The wavelet's box less its high octant (CutAwayTets; concave: up to four crossings a ray).
vtkSmartPointer<vtkUnstructuredGrid> CutAway()
{
  const double lo[3] = { -13.0, -13.0, -13.0 }, hi[3] = { 14.0, 14.0, 14.0 };
  return lamina_test::CutAwayTets(lo, hi);
}

// The scene of CutAwayBothModes and Bricks: the wavelet with the cut-away region (returned, not
// yet the mapper's), seen across the notch: rays through the top layer pass from one arm through
// the notch into the other, crossing the boundary four times.
vtkSmartPointer<vtkUnstructuredGrid> CutAwayScene(Scene& scene)
{
  const double dir[3] = { -0.68, 0.68, -0.27 };
  WaveletScene(scene, dir);
  return CutAway();
}

// The reference restricted to `region` (the average-intensity range Scene::ReferenceIntegrator
// sets is read in that blend mode only, which no region test uses).
vtkSmartPointer<vtkImageData> RegionReference(Scene& scene, vtkDataSet* region)
{
  auto ref = scene.ReferenceIntegrator();
  ref->SetRegionOfInterest(region);
  return RenderedReference(ref.GetPointer());
}

// Renders with `region`, compares with the restricted reference; returns the RMSE.
double RenderAgainstReference(Scene& scene, vtkDataSet* region, const std::string& name)
{
  scene.Mapper->SetRegionOfInterest(region);
  auto result = scene.RenderCopy();
  EXPECT_TRUE(scene.Stats()->GetRendered()) << name;
  auto ref = RegionReference(scene, region);
  vtkNew<vtkLaminaImageCompare> cmp;
  EXPECT_TRUE(cmp->Compare(result, ref, nullptr));
  WritePNG(result, name);
  WritePNG(ref, name + "-ref");
  // The region matters: the whole volume's picture is far from the restricted one.
  auto full = scene.Reference();
  vtkNew<vtkLaminaImageCompare> apart;
  EXPECT_TRUE(apart->Compare(full, ref, nullptr));
  std::cout << name << ": RMSE " << cmp->GetRMSE() << " (max " << cmp->GetMaxAbsError()
            << "), whole volume vs region " << apart->GetRMSE() << ", crossings per pixel "
            << scene.Stats()->GetRegionLayers() << ", slices " << scene.Stats()->GetSlicesDrawn()
            << ", vertices " << scene.Stats()->GetVerticesDrawn() << "\n";
  EXPECT_GT(apart->GetRMSE(), 10.0 * cmp->GetRMSE()) << name;
  return cmp->GetRMSE();
}

// Issue 11: RMSE <= 2e-3 at 2 slices per voxel, the bound on renderers other than llvmpipe.
// On llvmpipe each region asks about 3x what it measures there (egl and xvfb alike), the margin
// for another CPU's llvmpipe code; what each measures is beside each call.
const double kBound = 2e-3;
double RegionBound(double llvmpipe)
{
  return lamina_test::Bound(llvmpipe, kBound);
}

}

TEST(RegionOfInterest, TetrahedralCylinderViewAligned)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  const double dir[3] = { -0.5, -0.35, -0.8 };
  WaveletScene(scene, dir);
  auto cylinder = lamina_test::CylinderTets(0.5, 0.5, 9.0, -12.0, 12.0, 24);
  scene.Mapper->SetRegionOfInterest(nullptr);
  scene.Render();
  const vtkIdType wholeVertices = scene.Stats()->GetVerticesDrawn();
  // Measured 7.7e-5; 3.2x.
  EXPECT_LE(RenderAgainstReference(scene, cylinder, "cylinder"), RegionBound(2.5e-4));
  EXPECT_EQ(scene.Stats()->GetRegionLayers(), 2) << "a convex region: two crossings a ray";
  EXPECT_LT(scene.Stats()->GetVerticesDrawn(), 0.75 * wholeVertices)
    << "only the region's bounds are sliced";
  // The region changes (its points move): the next frame sees it.
  vtkPoints* points = cylinder->GetPoints();
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    double p[3];
    points->GetPoint(i, p);
    points->SetPoint(i, 0.5 + 0.6 * (p[0] - 0.5), 0.5 + 0.6 * (p[1] - 0.5), p[2]);
  }
  points->Modified();
  // Measured 5.3e-5; 2.8x.
  EXPECT_LE(RenderAgainstReference(scene, cylinder, "cylinder-narrow"), RegionBound(1.5e-4));
  // Maximum intensity inside the region.
  scene.Mapper->SetBlendModeToMaximumIntensity();
  // Measured 4.9e-5; 3.1x.
  EXPECT_LE(RenderAgainstReference(scene, cylinder, "cylinder-mip"), RegionBound(1.5e-4));
}

TEST(RegionOfInterest, CutAwayBothModes)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  auto cutAway = CutAwayScene(scene);
  // Measured 1.87e-4 (view-aligned; 2.7x) and 4.2e-4 (axis-aligned; 2.4x).
  EXPECT_LE(RenderAgainstReference(scene, cutAway, "cutaway"), RegionBound(5e-4));
  EXPECT_EQ(scene.Stats()->GetRegionLayers(), 4);
  scene.Mapper->SetSlicingModeToAxisAligned();
  EXPECT_LE(RenderAgainstReference(scene, cutAway, "cutaway-axis"), RegionBound(1e-3));
  EXPECT_EQ(scene.Stats()->GetRegionLayers(), 4);
}

TEST(RegionOfInterest, PolyDataSpherePreIntegratedParallel)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  const double dir[3] = { 0.3, -0.5, -0.8 };
  WaveletScene(scene, dir, true, 20.0);
  const double c[3] = { 3.0, -2.0, 1.0 };
  auto sphere = lamina_test::SpherePolyData(c, 11.0, 32);
  scene.Mapper->SetPreIntegration(true);
  // Measured 2.5e-5; 3.2x.
  EXPECT_LE(RenderAgainstReference(scene, sphere, "sphere-pre"), RegionBound(8e-5));
  EXPECT_EQ(scene.Stats()->GetRegionLayers(), 2);
}

TEST(RegionOfInterest, EyeInsideTheRegion)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  WaveletScene(scene);
  // The camera inside the volume and inside the sphere, looking across it.
  scene.Camera()->SetPosition(0.5, 0.5, -6.0);
  scene.Camera()->SetFocalPoint(0.5, 0.5, 10.0);
  scene.Camera()->SetViewUp(0.0, 1.0, 0.0);
  scene.Camera()->SetViewAngle(60.0);
  scene.Camera()->SetClippingRange(0.5, 100.0);
  // Fainter, so that the rays see through the region to its far side.
  scene.Opacity->RemoveAllPoints();
  scene.Opacity->AddPoint(37.0, 0.0);
  scene.Opacity->AddPoint(277.0, 0.1);
  const double c[3] = { 0.5, 1.5, -3.0 };
  auto sphere = lamina_test::SpherePolyData(c, 8.0, 32);
  // Measured 3.9e-4; 2.5x.
  EXPECT_LE(RenderAgainstReference(scene, sphere, "eye-inside"), RegionBound(1e-3));
  EXPECT_EQ(scene.Stats()->GetRegionLayers(), 2) << "the eye (counted as a layer) and the exit";
}

TEST(RegionOfInterest, BadRegionDrawsNothing)
{
  Scene scene(64, 64);
  ASSERT_TRUE(scene.Window);
  const double dir[3] = { -0.5, -0.35, -0.8 };
  WaveletScene(scene, dir);
  lamina_test::ErrorObserver errors(scene.Mapper);
  vtkNew<vtkPolyData> open;
  {
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(0, 0, 0);
    points->InsertNextPoint(5, 0, 0);
    points->InsertNextPoint(0, 5, 0);
    open->SetPoints(points);
    vtkNew<vtkCellArray> polys;
    const vtkIdType tri[3] = { 0, 1, 2 };
    polys->InsertNextCell(3, tri);
    open->SetPolys(polys);
  }
  scene.Mapper->SetRegionOfInterest(open);
  scene.Render();
  EXPECT_EQ(errors.Count, 1);
  EXPECT_NE(errors.Message.find("The region of interest cannot be used: The region's boundary "
                                "is not closed"),
    std::string::npos)
    << errors.Message;
  EXPECT_FALSE(scene.Stats()->GetRendered());
  // A region beside the volume: a correct, empty picture.
  const double far[3] = { 100.0, 0.0, 0.0 };
  scene.Mapper->SetRegionOfInterest(lamina_test::SpherePolyData(far, 5.0, 16));
  vtkImageData* empty = scene.Render();
  EXPECT_TRUE(scene.Stats()->GetRendered());
  EXPECT_EQ(scene.Stats()->GetSlicesDrawn(), 0);
  ASSERT_TRUE(empty && empty->GetPointData()->GetScalars());
  // Nothing drawn is only the answer when the picture is there: the window's 64 x 64 pixels.
  int dims[3] = { 0, 0, 0 };
  empty->GetDimensions(dims);
  EXPECT_EQ(dims[0], 64);
  EXPECT_EQ(dims[1], 64);
  EXPECT_EQ(empty->GetPointData()->GetScalars()->GetNumberOfTuples(), 64 * 64);
  EXPECT_EQ(empty->GetPointData()->GetScalars()->GetNumberOfComponents(), 4);
  double alpha[2];
  empty->GetPointData()->GetScalars()->GetRange(alpha, 3);
  EXPECT_EQ(alpha[1], 0.0);
  // No region again: the whole volume.
  scene.Mapper->SetRegionOfInterest(nullptr);
  scene.Render();
  EXPECT_TRUE(scene.Stats()->GetRendered());
  EXPECT_GT(scene.Stats()->GetSlicesDrawn(), 0);
  EXPECT_EQ(scene.Stats()->GetRegionLayers(), 0);
  EXPECT_EQ(errors.Count, 1);
}

// Two blocks of tetrahedra tetrahedralized apart, meeting at a face split two ways (a
// T-junction): the mapper in both modes and the reference integrator refuse the region, naming
// it, where they drew two different pictures (0.038 RMSE apart) without a word; the same two
// blocks tetrahedralized as one are drawn by both, as the reference draws them.
TEST(RegionOfInterest, NonConformingTetrahedraAreRefused)
{
  Scene scene(64, 64);
  ASSERT_TRUE(scene.Window);
  const double dir[3] = { -0.5, -0.35, -0.8 };
  WaveletScene(scene, dir);
  const double* b = scene.Image->GetBounds();
  auto block = [&](double x0, double x1, int cells)
  {
    vtkNew<vtkImageData> box;
    box->SetDimensions(cells + 1, 3, 3);
    box->SetOrigin(x0, b[2] + 0.2 * (b[3] - b[2]), b[4] + 0.2 * (b[5] - b[4]));
    box->SetSpacing((x1 - x0) / cells, 0.3 * (b[3] - b[2]), 0.3 * (b[5] - b[4]));
    vtkNew<vtkDataSetTriangleFilter> tets;
    tets->SetInputData(box);
    tets->Update();
    return vtkSmartPointer<vtkUnstructuredGrid>(tets->GetOutput());
  };
  const double x0 = b[0] + 0.2 * (b[1] - b[0]), xm = b[0] + 0.5 * (b[1] - b[0]),
               x1 = b[0] + 0.8 * (b[1] - b[0]);
  vtkNew<vtkAppendFilter> apart;
  apart->AddInputData(block(x0, xm, 1));
  apart->AddInputData(block(xm, x1, 1));
  apart->Update();
  lamina_test::ErrorObserver errors(scene.Mapper);
  for (int mode :
    { vtkTextureSliceVolumeMapper::VIEW_ALIGNED, vtkTextureSliceVolumeMapper::AXIS_ALIGNED })
  {
    scene.Mapper->SetSlicingMode(mode);
    scene.Mapper->SetRegionOfInterest(apart->GetOutput());
    errors.Count = 0;
    errors.Message.clear();
    scene.Render();
    EXPECT_EQ(errors.Count, 1);
    EXPECT_NE(errors.Message.find("The region of interest cannot be used: The region's tetrahedra "
                                  "do not conform"),
      std::string::npos)
      << errors.Message;
    EXPECT_FALSE(scene.Stats()->GetRendered());
  }
  auto reference = scene.ReferenceIntegrator();
  reference->SetRegionOfInterest(apart->GetOutput());
  {
    lamina_test::CaptureVTKOutput output; // the region's error, then the integrator's
    EXPECT_EQ(reference->Render(), 0);
    EXPECT_NE(output.Text().find("The region's tetrahedra do not conform"), std::string::npos)
      << output.Text();
    EXPECT_NE(output.Text().find("the region of interest cannot be used"), std::string::npos)
      << output.Text();
  }
  // Tetrahedralized as one: conforming, drawn as the reference draws it (both modes), silently.
  errors.Count = 0;
  vtkSmartPointer<vtkUnstructuredGrid> whole = block(x0, x1, 2);
  for (int mode :
    { vtkTextureSliceVolumeMapper::VIEW_ALIGNED, vtkTextureSliceVolumeMapper::AXIS_ALIGNED })
  {
    scene.Mapper->SetSlicingMode(mode);
    scene.Mapper->SetRegionOfInterest(whole);
    vtkImageData* image = scene.Render();
    ASSERT_TRUE(scene.Stats()->GetRendered());
    auto ref = scene.ReferenceIntegrator();
    ref->SetRegionOfInterest(whole);
    auto expected = RenderedReference(ref.GetPointer());
    vtkNew<vtkLaminaImageCompare> cmp;
    ASSERT_TRUE(cmp->Compare(image, expected));
    std::cout << (mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? "slice2d" : "slice3d")
              << " conforming blocks against the reference: RMSE " << cmp->GetRMSE() << "\n";
    // Measured 7.60e-5 (slice3d) and 1.80e-4 (slice2d); 1.1x there, ACCURACY.md's 2e-3 / 4e-3
    // elsewhere.
    const bool stacks = mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED;
    EXPECT_LE(
      cmp->GetRMSE(), lamina_test::Bound(1.1 * (stacks ? 1.80e-4 : 7.61e-5), stacks ? 4e-3 : 2e-3));
  }
  EXPECT_EQ(errors.Count, 0) << errors.Message;
}

// An organ-mask route: a label map's surface (vtkDiscreteFlyingEdges3D around label 1, two
// overlapping balls) as the region.
TEST(RegionOfInterest, LabelMapSurface)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  const double dir[3] = { -0.4, -0.5, -0.75 };
  WaveletScene(scene, dir);
  auto labels = lamina_test::MakeField(32, "label",
    [](int i, int j, int k)
    {
      const double x = i - 15.0, y = j - 15.0, z = k - 15.0;
      const bool a = (x - 5) * (x - 5) + y * y + z * z < 64.0;
      const bool b = (x + 5) * (x + 5) + (y - 3) * (y - 3) + z * z < 49.0;
      return a || b ? 1.0 : 0.0;
    });
  labels->SetOrigin(-15.0, -15.0, -15.0);
  vtkNew<vtkDiscreteFlyingEdges3D> surface;
  surface->SetInputData(labels);
  surface->SetValue(0, 1.0);
  surface->ComputeNormalsOff();
  surface->ComputeGradientsOff();
  surface->Update();
  auto mask = vtkSmartPointer<vtkPolyData>::New();
  mask->DeepCopy(surface->GetOutput());
  ASSERT_GT(mask->GetNumberOfPolys(), 100);
  // Measured 3.0e-4; 2.7x.
  EXPECT_LE(RenderAgainstReference(scene, mask, "labelmap"), RegionBound(8e-4));
  EXPECT_GE(scene.Stats()->GetRegionLayers(), 2);
}

// The region with bricks: a budget that splits the wavelet into bricks gives the picture one
// texture gives.
TEST(RegionOfInterest, Bricks)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  auto cutAway = CutAwayScene(scene);
  scene.Mapper->SetRegionOfInterest(cutAway);
  auto whole = scene.RenderCopy();
  // The one-texture picture is the restricted reference's (the scene of CutAwayBothModes), so
  // that the two cannot agree on nothing: measured 1.87e-4 there; 2.7x.
  {
    vtkNew<vtkLaminaImageCompare> cmp;
    ASSERT_TRUE(cmp->Compare(whole, RegionReference(scene, cutAway), nullptr));
    std::cout << "cut-away in one texture against the reference: RMSE " << cmp->GetRMSE() << "\n";
    EXPECT_LE(cmp->GetRMSE(), RegionBound(5e-4));
  }
  scene.Mapper->SetMaxMemoryInBytes(32 * 1024);
  auto bricked = scene.RenderCopy();
  EXPECT_GT(scene.Stats()->GetNumberOfBricks(), 1);
  vtkNew<vtkLaminaImageCompare> same;
  ASSERT_TRUE(same->Compare(bricked, whole, nullptr));
  std::cout << "cut-away in " << scene.Stats()->GetNumberOfBricks()
            << " bricks against one texture: max " << same->GetMaxAbsError() << "\n";
  // Measured 8.3e-7 (egl and xvfb alike): float rounding where bricks meet; 3.6x.
  EXPECT_LT(same->GetMaxAbsError(), lamina_test::Bound(3e-6, 1e-5));
}

// An isosurface (a sphere of a radial field) inside the cut-away region, against the restricted
// reference: where a ray enters the region inside the sphere, the entry is not a crossing; the
// far side of the sphere is.
TEST(RegionOfInterest, Isosurface)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  auto field = lamina_test::MakeField(32, "radius",
    [](int i, int j, int k)
    {
      const double x = i - 15.5, y = j - 15.5, z = k - 15.5;
      return std::sqrt(x * x + y * y + z * z);
    });
  field->SetOrigin(-15.0, -15.0, -15.0);
  scene.SetInput(field);
  scene.Color->AddRGBPoint(0.0, 0.9, 0.8, 0.3);
  scene.Color->AddRGBPoint(30.0, 0.9, 0.8, 0.3);
  scene.Opacity->AddPoint(0.0, 0.7);
  scene.Opacity->AddPoint(30.0, 0.7);
  scene.Mapper->SetSlicesPerVoxel(2.0);
  scene.Mapper->SetBlendModeToIsoSurface();
  scene.Property->GetIsoSurfaceValues()->SetValue(0, 11.0);
  const double centre[3] = { 0.5, 0.5, 0.5 }, dir[3] = { -0.68, -0.55, -0.5 };
  Aim(scene.Camera(), centre, dir, 70.0, false, 30.0);
  auto region = CutAway();
  scene.Mapper->SetRegionOfInterest(region);
  auto result = scene.RenderCopy();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  auto ref = RegionReference(scene, region);
  WritePNG(result, "cutaway-iso");
  WritePNG(ref, "cutaway-iso-ref");
  // A ray grazing the sphere crosses it twice inside one slab, where the slab's ends see no
  // crossing (any isosurface, with or without a region): the silhouette's pixels are left out.
  int kept = 0, covered = 0;
  auto interior = InteriorMask(ref, 1, &kept, &covered);
  vtkNew<vtkLaminaImageCompare> cmp;
  ASSERT_TRUE(cmp->Compare(result, ref, interior));
  std::cout << "isosurface inside the cut-away: RMSE " << cmp->GetRMSE() << " over " << kept
            << " of " << covered << " covered pixels (max " << cmp->GetMaxAbsError() << ")\n";
  // Measured 1.9e-8 (egl and xvfb alike): the interior's pixels are the constant colour at the
  // exact crossing, up to float rounding; 3.2x.
  EXPECT_LE(cmp->GetRMSE(), RegionBound(6e-8));
  EXPECT_GT(kept, covered / 2);
  // The region shows the sphere's far side through the notch: the whole sphere looks otherwise.
  scene.Mapper->SetRegionOfInterest(nullptr);
  vtkNew<vtkLaminaImageCompare> whole;
  ASSERT_TRUE(whole->Compare(scene.RenderCopy(), ref, interior));
  std::cout << "the whole sphere against the region's reference: RMSE " << whole->GetRMSE() << "\n";
  EXPECT_GT(whole->GetRMSE(), 0.01);
}
