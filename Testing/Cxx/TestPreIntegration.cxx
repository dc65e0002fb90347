// Pre-integration (vtkTextureSliceVolumeMapper::SetPreIntegration, view-aligned mode) against the
// fp64 reference integrator: the order of convergence on a scene built so that the two schemes
// differ in order (a step in the opacity, crossed once by every ray, where the field bends), and
// Marschner-Lobb with a narrow-peak transfer function.
#define LAMINA_TEST_PREFIX "preintegration"
#include "LaminaMapperTestScene.h"
#include "vtkImplicitFunction.h"
#include "vtkMarschnerLobbSource.h"
#include "vtkObjectFactory.h"
#include "vtkVolumeReferenceIntegrator.h"

namespace
{
// Least-squares slope of log(error) against log(segment length).
double LogLogSlope(const std::vector<double>& lengths, const std::vector<double>& errors)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(lengths.size());
  for (size_t k = 0; k < lengths.size(); ++k)
  {
    const double x = std::log(lengths[k]), y = std::log(errors[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// The wavelet, seen in perspective (30 degrees) along `dir` from four bounding radii.
void SetUpAimedWavelet(Scene& scene, const double dir[3])
{
  SetUpWavelet(scene);
  double centre[3];
  const double radius = BoundingSphere(scene.Image, centre);
  Aim(scene.Camera(), centre, dir, 4.0 * radius, false, 30.0);
}

// Mean absolute difference over all four channels.
double MeanAbsError(vtkImageData* a, vtkImageData* b)
{
  vtkDataArray* x = a->GetPointData()->GetScalars();
  vtkDataArray* y = b->GetPointData()->GetScalars();
  double sum = 0.0;
  for (vtkIdType t = 0; t < x->GetNumberOfTuples(); ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      sum += std::abs(x->GetComponent(t, c) - y->GetComponent(t, c));
    }
  }
  return sum / (4.0 * x->GetNumberOfTuples());
}
}

// A column of 9 x 5 x 1025 points looked at face-on along z, one ray per pixel. The field bends
// along the ray and shifts across x, s = (z / 1024)^2 + 0.08 x / 8, so each pixel's ray crosses
// the opacity step at s = 0.45 at its own depth (the errors average over where the step falls in
// its slab). Post-classified slabs take the opacity of their sample: the slab holding the step is
// wrong by up to its length, an error of first order. Pre-integration integrates the table along
// the slab's two linear pieces (front to the slice, slice to back): the step is placed exactly
// but for the field's curvature, second order. Segment lengths 128 .. 16 voxels post-classified,
// 256 .. 32 pre-integrated (below, the 256-node table's resolution of the step sets a floor
// near 1.5e-5).
void CheckConvergenceOrder(bool axisAligned)
{
  const int W = 32, H = 8;
  Scene scene(W, H);
  ASSERT_TRUE(scene.Window);
  auto image = vtkSmartPointer<vtkImageData>::New();
  const int nx = 9, ny = 5, nz = 1025;
  image->SetDimensions(nx, ny, nz);
  vtkNew<vtkFloatArray> s;
  s->SetNumberOfTuples(static_cast<vtkIdType>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        const double z = k / (nz - 1.0);
        s->SetValue((static_cast<vtkIdType>(k) * ny + j) * nx + i,
          static_cast<float>(z * z + 0.08 * i / (nx - 1.0)));
      }
  image->GetPointData()->SetScalars(s);
  scene.SetInput(image);
  if (axisAligned)
  {
    scene.Mapper->SetSlicingModeToAxisAligned();
  }
  scene.Color->AddRGBPoint(0.0, 0.2, 0.4, 1.0);
  scene.Color->AddRGBPoint(1.1, 1.0, 0.6, 0.2);
  scene.Opacity->AddPoint(0.0, 0.0);
  scene.Opacity->AddPoint(0.45, 0.0);
  scene.Opacity->AddPoint(0.451, 0.004);
  scene.Opacity->AddPoint(1.1, 0.004);
  scene.Property->SetScalarOpacityUnitDistance(1.0);
  // Face-on from +z (the front is the far end of the column, z = 1024), the column filling the
  // image: x across the 32 pixels, y across 8.
  const double focal[3] = { 4.0, 2.0, 512.0 }, faceOn[3] = { 0, 0, -1 };
  Aim(scene.Camera(), focal, faceOn, 2000.0, true, 2.0);
  scene.Window->SetSize(W, H);
  scene.Renderer->ResetCameraClippingRange();
  scene.Camera()->SetParallelScale(2.0);
  scene.Render();
  auto ref = scene.Reference();
  for (const bool pre : { false, true })
  {
    // Pre-integrated errors are far smaller: their lengths stop above the table's floor; the
    // post-classified ones below 256, where the pixels' steps span a quarter of one slab only
    // and the error depends on where in it they fall.
    const std::vector<double> lengths =
      pre ? std::vector<double>{ 256, 128, 64, 32 } : std::vector<double>{ 128, 64, 32, 16 };
    scene.Mapper->SetPreIntegration(pre);
    std::vector<double> h, err;
    std::cout << (axisAligned ? "axis-aligned, " : "view-aligned, ")
              << (pre ? "pre-integrated" : "post-classified") << ":";
    for (double length : lengths)
    {
      scene.Mapper->SetSlicesPerVoxel(1.0 / length);
      vtkImageData* result = scene.Render();
      ASSERT_TRUE(scene.Stats()->GetRendered());
      const double e = MeanAbsError(result, ref);
      h.push_back(length);
      err.push_back(e);
      std::cout << " h=" << length << " " << e;
    }
    const double slope = LogLogSlope(h, err);
    std::cout << "  slope " << slope << "\n";
    // Measured on llvmpipe (both modes): slope 1.944 pre-integrated, 1.136 post-classified.
    if (pre)
    {
      EXPECT_GE(slope, 1.8) << "pre-integration is second order";
      EXPECT_LE(slope, 2.3) << "pre-integration is second order";
    }
    else
    {
      EXPECT_GE(slope, 0.8) << "post-classification is first order at a step";
      EXPECT_LE(slope, 1.3) << "post-classification is first order at a step";
    }
    // The absolute error against the fp64 reference at each length, within 1.1x of llvmpipe's
    // measurement (the same in both modes to 1e-9); elsewhere 2x, for a GPU's 8-bit filtering
    // weights and table reads.
    const std::vector<double> measured = pre
      ? std::vector<double>{ 2.00005e-3, 5.38217e-4, 1.36093e-4, 3.54523e-5 }
      : std::vector<double>{ 1.36594e-2, 4.73317e-3, 2.47286e-3, 1.22966e-3 };
    for (std::size_t k = 0; k < err.size(); ++k)
    {
      EXPECT_LE(err[k], lamina_test::Bound(1.1, 2.0) * measured[k]) << "segment " << h[k];
    }
  }
}

TEST(PreIntegration, ConvergenceOrderViewAligned)
{
  CheckConvergenceOrder(false);
}

TEST(PreIntegration, ConvergenceOrderAxisAligned)
{
  CheckConvergenceOrder(true);
}

// The analytic Marschner-Lobb signal (ACCURACY.md: "the analytic rho is the reference").
class MarschnerLobbField : public vtkImplicitFunction
{
public:
  static MarschnerLobbField* New();
  vtkTypeMacro(MarschnerLobbField, vtkImplicitFunction);
  using vtkImplicitFunction::EvaluateFunction;
  double EvaluateFunction(double x[3]) override
  {
    return vtkMarschnerLobbSource::Evaluate(x[0], x[1], x[2]);
  }
  void EvaluateGradient(double*, double g[3]) override { g[0] = g[1] = g[2] = 0.0; }
};
vtkStandardNewMacro(MarschnerLobbField);

// Marschner-Lobb (41^3 on [-1, 1]^3) with an opacity peak at 0.5 (0.6 at the top, falling
// linearly to 0 at 0.5 -+ halfWidth): post-classified and pre-integrated at one and four slices per
// voxel, against the reference integrator of the same trilinear field and against the analytic
// signal's (ACCURACY.md: "the analytic rho is the reference"; the sampled field's own
// reconstruction error enters every renderer alike).
struct MarschnerLobbErrors
{
  double Post1, Post4, Pre1, Pre4;                   // against the trilinear field's integral
  double AnalyticPost4, AnalyticPre1, AnalyticFloor; // against the analytic signal's
};

MarschnerLobbErrors MeasureMarschnerLobb(bool axisAligned, double halfWidth)
{
  MarschnerLobbErrors r = {};
  const int W = 96, H = 96;
  Scene scene(W, H);
  EXPECT_TRUE(scene.Window);
  if (!scene.Window)
  {
    return r;
  }
  scene.SetInput(MarschnerLobbImage());
  if (axisAligned)
  {
    scene.Mapper->SetSlicingModeToAxisAligned();
  }
  scene.Color->AddRGBPoint(0.0, 0.1, 0.3, 0.9);
  scene.Color->AddRGBPoint(0.5, 0.9, 0.8, 0.3);
  scene.Color->AddRGBPoint(1.0, 0.9, 0.2, 0.1);
  scene.Opacity->AddPoint(0.0, 0.0);
  scene.Opacity->AddPoint(0.5 - halfWidth, 0.0);
  scene.Opacity->AddPoint(0.5, 0.6);
  scene.Opacity->AddPoint(0.5 + halfWidth, 0.0);
  scene.Opacity->AddPoint(1.0, 0.0);
  scene.Property->SetScalarOpacityUnitDistance(0.05); // one voxel
  double centre[3];
  const double radius = BoundingSphere(scene.Image, centre);
  const double dir[3] = { -0.5, -0.35, -0.8 };
  Aim(scene.Camera(), centre, dir, 6.0 * radius, false, 30.0);
  scene.Render();
  auto ref = scene.Reference();
  vtkNew<MarschnerLobbField> analytic;
  vtkNew<vtkVolumeReferenceIntegrator> exact;
  const double bounds[6] = { -1.0, 1.0, -1.0, 1.0, -1.0, 1.0 };
  exact->SetImplicitField(analytic, bounds);
  exact->SetVolumeProperty(scene.Property);
  exact->SetCamera(scene.Camera());
  exact->SetImageSize(W, H);
  EXPECT_EQ(exact->Render(), 1);
  auto error = [&](bool pre, double spv, vtkImageData* against)
  {
    scene.Mapper->SetPreIntegration(pre);
    scene.Mapper->SetSlicesPerVoxel(spv);
    vtkImageData* result = scene.Render();
    EXPECT_TRUE(scene.Stats()->GetRendered());
    vtkNew<vtkLaminaImageCompare> cmp;
    EXPECT_TRUE(cmp->Compare(result, against, nullptr));
    if (pre && spv == 1.0 && against == ref)
    {
      WritePNG(result,
        std::string(axisAligned ? "ml-pre-1-axis-" : "ml-pre-1-") +
          std::to_string(static_cast<int>(std::lround(1000 * halfWidth))));
    }
    return cmp->GetRMSE();
  };
  r.Post1 = error(false, 1.0, ref);
  r.Post4 = error(false, 4.0, ref);
  r.Pre1 = error(true, 1.0, ref);
  r.Pre4 = error(true, 4.0, ref);
  r.AnalyticPost4 = error(false, 4.0, exact->GetOutput());
  r.AnalyticPre1 = error(true, 1.0, exact->GetOutput());
  vtkNew<vtkLaminaImageCompare> floor;
  EXPECT_TRUE(floor->Compare(ref, exact->GetOutput(), nullptr));
  r.AnalyticFloor = floor->GetRMSE();
  std::cout << (axisAligned ? "axis-aligned" : "view-aligned")
            << " Marschner-Lobb, peak half-width " << halfWidth
            << ", RMSE against the trilinear field's integral: post-classified 1x " << r.Post1
            << ", 4x " << r.Post4 << "; pre-integrated 1x " << r.Pre1 << ", 4x " << r.Pre4
            << "; against the analytic signal's: post-classified 4x " << r.AnalyticPost4
            << ", pre-integrated 1x " << r.AnalyticPre1 << " (the trilinear field's own "
            << r.AnalyticFloor << ")\n";
  WritePNG(ref,
    std::string("ml-reference-") + std::to_string(static_cast<int>(std::lround(1000 * halfWidth))));
  return r;
}

// A narrow peak (half-width 0.01 of the range, narrower than the scalar change across a quarter
// voxel on the signal's slopes): pre-integrated at one slice per voxel is at least as accurate as
// post-classified at four, against either reference (issue 10; ACCURACY.md test 4).
// Measured here (view-aligned / axis-aligned), against the trilinear field's integral:
// pre-integrated 1x 0.0093 / 0.0140, post-classified 4x 0.0141 / 0.0195; against the analytic
// signal: 0.0463 / 0.0469 against 0.0471 / 0.0490 (the trilinear field's own 0.0450).
void CheckNarrowPeak(bool axisAligned)
{
  const MarschnerLobbErrors e = MeasureMarschnerLobb(axisAligned, 0.01);
  EXPECT_LE(e.Pre1, e.Post4) << "pre-integrated 1x against post-classified 4x";
  EXPECT_LE(e.AnalyticPre1, e.AnalyticPost4) << "the same against the analytic signal";
  EXPECT_LT(e.Pre1, 0.3 * e.Post1) << "pre-integration beats post-classification at 1x";
  EXPECT_LT(e.Pre4, 0.25 * e.Pre1) << "and converges";
}

// A wider peak (half-width 0.03): four post-classified samples a voxel resolve it, and
// post-classified 4x is the more accurate (0.0029 against pre-integrated 1x 0.0060 here,
// view-aligned; the crossover lies near half-width 0.015). What holds there is asserted:
// pre-integration is the more accurate at equal slices and converges.
void CheckWiderPeak(bool axisAligned)
{
  const MarschnerLobbErrors e = MeasureMarschnerLobb(axisAligned, 0.03);
  EXPECT_LT(e.Pre1, 0.3 * e.Post1) << "pre-integration must beat post-classification at 1x";
  EXPECT_LT(e.Pre4, 0.4 * e.Post4) << "and at 4x";
  EXPECT_LT(e.Pre4, 0.25 * e.Pre1) << "and converge";
}

TEST(PreIntegration, MarschnerLobbNarrowPeakViewAligned)
{
  CheckNarrowPeak(false);
}

TEST(PreIntegration, MarschnerLobbNarrowPeakAxisAligned)
{
  CheckNarrowPeak(true);
}

TEST(PreIntegration, MarschnerLobbWiderPeakViewAligned)
{
  CheckWiderPeak(false);
}

TEST(PreIntegration, MarschnerLobbWiderPeakAxisAligned)
{
  CheckWiderPeak(true);
}

// Bricks and empty space: the wavelet pre-integrated under a budget that bricks it (3D bricks,
// stack bricks) is the one-texture picture; the slabs' two ends are sampled inside each brick's
// ghost texels. Pre-integration draws every block (a slab reaches half a slice past its block).
TEST(PreIntegration, BrickedMatchesOneTexture)
{
  Scene scene(80, 80);
  ASSERT_TRUE(scene.Window);
  const double dir[3] = { 0.4, -0.3, -0.85 };
  SetUpAimedWavelet(scene, dir);
  scene.Mapper->SetPreIntegration(true);
  for (const bool axisAligned : { false, true })
  {
    if (axisAligned)
    {
      scene.Mapper->SetSlicingModeToAxisAligned();
    }
    else
    {
      scene.Mapper->SetSlicingModeToViewAligned();
    }
    scene.Mapper->SetMaxMemoryInBytes(1 << 30);
    auto whole = scene.RenderCopy();
    EXPECT_EQ(scene.Stats()->GetNumberOfBricks(), 1);
    const vtkIdType blocks = scene.Stats()->GetNumberOfBlocks();
    EXPECT_EQ(scene.Stats()->GetVisibleBlocks(), blocks) << "every block is drawn";
    // A quarter of the volume's float texels.
    scene.Mapper->SetMaxMemoryInBytes(scene.Image->GetNumberOfPoints());
    vtkImageData* bricked = scene.Render();
    ASSERT_TRUE(scene.Stats()->GetRendered());
    EXPECT_GT(scene.Stats()->GetNumberOfBricks(), 4);
    vtkNew<vtkLaminaImageCompare> cmp;
    ASSERT_TRUE(cmp->Compare(bricked, whole, nullptr));
    std::cout << (axisAligned ? "axis-aligned" : "view-aligned") << ": "
              << scene.Stats()->GetNumberOfBricks() << " bricks, largest difference "
              << cmp->GetMaxAbsError() << "\n";
    EXPECT_LE(cmp->GetMaxAbsError(), 1e-5);
    double range[2];
    whole->GetPointData()->GetScalars()->GetRange(range, 3);
    EXPECT_GT(range[1], 0.2) << "the wavelet should be visible";
  }
}

// Renders `scene` automatically and at each fixed setting of the ladder, post-classified and
// pre-integrated, and checks the choice against the fewest slices that meet the target.
void CheckAutomaticChoice(Scene& scene, const std::string& name)
{
  const double ladder[] = { 0.125, 0.1875, 0.25, 0.375, 0.5, 0.75, 1, 1.5, 2, 3, 4, 6, 8, 12, 16 };
  scene.Render();
  auto ref = scene.Reference();
  // TargetError is the RMSE over the pixels the volume covers (as the estimator's rays).
  int covered = 0;
  auto mask = CoverageMask(ref, &covered);
  const double target = 2e-3;
  scene.Mapper->SetTargetError(target);
  for (const bool pre : { false, true })
  {
    scene.Mapper->SetPreIntegration(pre);
    auto rmse = [&](double spv)
    {
      scene.Mapper->SetSlicesPerVoxel(spv);
      vtkImageData* image = scene.Render();
      EXPECT_TRUE(scene.Stats()->GetRendered());
      vtkNew<vtkLaminaImageCompare> cmp;
      EXPECT_TRUE(cmp->Compare(image, ref, mask));
      return cmp->GetRMSE();
    };
    const double autoError = rmse(0.0);
    const double chosen = scene.Stats()->GetSlicesPerVoxel();
    EXPECT_TRUE(scene.Stats()->GetSlicesChosen());
    EXPECT_EQ(scene.Stats()->GetAccumulationBits(), 32);
    const double estimate = scene.Stats()->GetEstimatedError();
    double fewest = -1.0, fewestError = 0.0;
    for (double spv : ladder)
    {
      const double e = rmse(spv);
      if (e <= target)
      {
        fewest = spv;
        fewestError = e;
        break;
      }
    }
    std::cout << name << (pre ? ", pre-integrated" : ", post-classified") << ": chose " << chosen
              << " slices per voxel (estimated RMSE " << estimate << ", measured " << autoError
              << "); the fewest of the ladder meeting " << target << ": " << fewest << " ("
              << fewestError << ")\n";
    // The estimate simulates other rays than the camera's: within a quarter of the target.
    EXPECT_LE(autoError, 1.25 * target) << name << ": the choice must meet its target";
    ASSERT_GT(fewest, 0.0) << name << ": no setting of the ladder meets the target";
    // At most 1.5x the fewest; a rung more where the fewest meets the target by less than the
    // estimate's own accuracy (its error above 0.8 of the target): no estimate tells it apart.
    const double allowed = fewestError > 0.8 * target ? 2.0 * fewest : 1.5 * fewest;
    EXPECT_LE(chosen, allowed) << name << ": the choice is wasteful";
  }
}

// SetSlicesPerVoxel(0): the mapper's choice meets TargetError (the RMSE over the covered pixels
// against the reference; within 1.25x, the estimate's own accuracy) and is at most 1.5x the
// fewest slices of the estimator's ladder that meet it (found here by rendering each), both
// post-classified and pre-integrated, on the wavelet, the MRI and Marschner-Lobb with a peak.
TEST(PreIntegration, AutomaticSliceCountMeetsItsTarget)
{
  for (const std::string name : { "wavelet", "mri", "marschner-lobb" })
  {
    Scene scene(96, 96);
    ASSERT_TRUE(scene.Window);
    double focal[3];
    if (name == "wavelet")
    {
      SetUpWavelet(scene);
    }
    else if (name == "mri")
    {
      SetUpMRI(scene, focal);
    }
    else
    {
      scene.SetInput(MarschnerLobbImage());
      scene.Color->AddRGBPoint(0.0, 0.1, 0.3, 0.9);
      scene.Color->AddRGBPoint(1.0, 0.9, 0.2, 0.1);
      scene.Opacity->AddPoint(0.0, 0.0);
      scene.Opacity->AddPoint(0.45, 0.0);
      scene.Opacity->AddPoint(0.5, 0.3);
      scene.Opacity->AddPoint(0.55, 0.0);
      scene.Opacity->AddPoint(1.0, 0.0);
      scene.Property->SetScalarOpacityUnitDistance(0.05);
    }
    const double radius = BoundingSphere(scene.Image, focal);
    const double dir[3] = { -0.45, -0.35, -0.82 };
    // Both projections in the view-aligned mode; the axis-aligned mode in perspective.
    for (const int variant : { 0, 1, 2 })
    {
      const bool parallel = variant == 1, axis = variant == 2;
      if (axis)
      {
        scene.Mapper->SetSlicingModeToAxisAligned();
      }
      Aim(scene.Camera(), focal, dir, 4.0 * radius, parallel, parallel ? radius : 30.0);
      CheckAutomaticChoice(
        scene, name + (parallel ? " parallel" : " perspective") + (axis ? " axis-aligned" : ""));
    }
  }
}

// The choice is what is drawn, in both modes: the automatic frame draws as many slices as a
// frame at the chosen slices per voxel.
TEST(PreIntegration, AutomaticSliceCountIsWhatIsDrawn)
{
  Scene scene(64, 64);
  ASSERT_TRUE(scene.Window);
  const double dir[3] = { 0.3, -0.4, -0.86 };
  SetUpAimedWavelet(scene, dir);
  scene.Mapper->SetTargetError(2e-4); // more than one slice per voxel
  for (const bool axisAligned : { false, true })
  {
    if (axisAligned)
    {
      scene.Mapper->SetSlicingModeToAxisAligned();
    }
    scene.Mapper->SetSlicesPerVoxel(0.0);
    scene.Render();
    const double chosen = scene.Stats()->GetSlicesPerVoxel();
    const int slices = scene.Stats()->GetSlicesDrawn();
    scene.Mapper->SetSlicesPerVoxel(chosen);
    scene.Render();
    std::cout << (axisAligned ? "axis-aligned" : "view-aligned") << ": chose " << chosen << ", "
              << slices << " slices drawn; " << scene.Stats()->GetSlicesDrawn()
              << " at that fixed rate\n";
    EXPECT_GT(chosen, 1.0);
    EXPECT_EQ(slices, scene.Stats()->GetSlicesDrawn());
  }
}

// The estimator runs once per view cell and inputs, and only in still frames: an interactive
// frame (the renderer's allocated time below the last full frame's) keeps the last choice while
// the view moves into a new cell; the still frame after it estimates that cell.
TEST(PreIntegration, AutomaticSliceCountEstimatesStillFrames)
{
  Scene scene(64, 64);
  ASSERT_TRUE(scene.Window);
  const double dir[3] = { 0.3, -0.4, -0.86 };
  SetUpAimedWavelet(scene, dir);
  scene.Mapper->SetSlicesPerVoxel(0.0);
  scene.Window->SetDesiredUpdateRate(1e-4); // still
  scene.Render();
  EXPECT_TRUE(scene.Stats()->GetSlicesEstimated()) << "the first frame estimates";
  const double first = scene.Stats()->GetSlicesPerVoxel();
  scene.Render();
  EXPECT_FALSE(scene.Stats()->GetSlicesEstimated()) << "the same view: the cell's choice is kept";
  // An interactive rate: four times what a full frame reaches (the GPU time of the frame just
  // drawn, which the mapper scales by), so the next frame is interactive on any renderer.
  ASSERT_GT(scene.Stats()->GetGPUTimeSeconds(), 0.0);
  const double interactive = 4.0 / scene.Stats()->GetGPUTimeSeconds();
  std::cout << "full frame " << scene.Stats()->GetGPUTimeSeconds() << " s\n";
  // Turn 60 degrees: another cell. Interactive first, then still.
  scene.Camera()->Azimuth(60.0);
  scene.Window->SetDesiredUpdateRate(interactive);
  scene.Render();
  EXPECT_LT(scene.Stats()->GetSliceReduction(), 1.0) << "an interactive frame";
  EXPECT_FALSE(scene.Stats()->GetSlicesEstimated()) << "interactive frames keep the last choice";
  EXPECT_EQ(scene.Stats()->GetSlicesPerVoxel(), first);
  scene.Window->SetDesiredUpdateRate(1e-4);
  scene.Render();
  EXPECT_EQ(scene.Stats()->GetSliceReduction(), 1.0);
  EXPECT_TRUE(scene.Stats()->GetSlicesEstimated()) << "the still frame estimates the new cell";
  // New inputs are estimated even while interacting.
  scene.Opacity->AddPoint(200.0, 0.5);
  scene.Window->SetDesiredUpdateRate(interactive);
  scene.Render();
  EXPECT_TRUE(scene.Stats()->GetSlicesEstimated()) << "the transfer function changed";
}
