// ACCURACY.md's catalog items that had no test of their own, in both slicing modes:
// 3. opacity-correction invariance (the same scene at N, 2N, 4N, 8N slices converges; additive
//    blending is linear in the opacity and in the unit distance),
// 6. associated colour (a red opaque region beside a blue transparent one: no blue bleeds in),
// 8. perspective (a close camera with a wide angle on a homogeneous box: the corners are as
//    exact as the centre).
// Bounds: what llvmpipe measures with a stated margin (lamina_test::Bound); the catalog's own
// figure on other renderers.
#define LAMINA_TEST_PREFIX "AccuracyCatalog"
#include "LaminaMapperTestScene.h"

namespace
{
double RMS(vtkImageData* a, vtkImageData* b)
{
  vtkNew<vtkLaminaImageCompare> cmp;
  EXPECT_TRUE(cmp->Compare(a, b));
  return cmp->GetRMSE();
}

void LookAtWavelet(Scene& scene)
{
  const double focal[3] = { 0.5, 0.5, 0.5 };
  const double dir[3] = { -std::sin(30 * Pi / 180) * std::cos(20 * Pi / 180),
    -std::sin(20 * Pi / 180), -std::cos(30 * Pi / 180) * std::cos(20 * Pi / 180) };
  Aim(scene.Camera(), focal, dir, 90.0, false, 30.0);
}
}

//==============================================================================
// 3. Opacity-correction invariance: the wavelet (composite) at 1, 2, 4 and 8 slices per voxel.
// Each doubling's change to the picture falls (the opacity correction makes the slab count a
// discretisation, not a change of the medium), and the finest picture is the reference's.
TEST(AccuracyCatalog, OpacityCorrectionInvariance)
{
  for (int mode : Modes)
  {
    Scene scene(64, 64);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    SetUpWavelet(scene);
    LookAtWavelet(scene);
    std::vector<vtkSmartPointer<vtkImageData>> images;
    for (double spv : { 1.0, 2.0, 4.0, 8.0 })
    {
      scene.Mapper->SetSlicesPerVoxel(spv);
      images.push_back(scene.RenderCopy());
      ASSERT_TRUE(scene.Stats()->GetRendered());
    }
    const double d12 = RMS(images[0], images[1]), d24 = RMS(images[1], images[2]),
                 d48 = RMS(images[2], images[3]);
    auto ref = scene.Reference();
    const double finest = RMS(images[3], ref);
    std::cout << ModeName(mode) << ": change 1 -> 2: " << d12 << ", 2 -> 4: " << d24
              << ", 4 -> 8: " << d48 << "; 8 slices per voxel against the reference " << finest
              << "\n";
    // Converging, about second order (measured ratios 3.8 .. 4.2): each change at most half
    // the one before.
    EXPECT_LT(d24, 0.5 * d12) << ModeName(mode);
    EXPECT_LT(d48, 0.5 * d24) << ModeName(mode);
    // Measured 6.13e-6 (slice3d) / 1.064e-5 (slice2d) on llvmpipe: 1.1x there; 2e-3 elsewhere.
    const double measured =
      mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? 1.0636e-5 : 6.130e-6;
    EXPECT_LE(finest, lamina_test::Bound(1.1 * measured, 2e-3)) << ModeName(mode);
  }
}

// Additive blending is linear: in the transfer function's opacity (twice every opacity point:
// twice the picture, while under the clamp at 1) and in the unit distance (twice the unit: half
// the picture), at any slice rate (no opacity correction's exponent: each slab adds its length).
TEST(AccuracyCatalog, AdditiveScalesLinearly)
{
  for (int mode : Modes)
  {
    Scene scene(64, 64);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    double range[2];
    WaveletInput(scene, range);
    scene.Color->AddRGBPoint(range[0], 1.0, 1.0, 1.0);
    scene.Color->AddRGBPoint(range[1], 1.0, 1.0, 1.0);
    auto opacity = [&](double scale)
    {
      scene.Opacity->RemoveAllPoints();
      scene.Opacity->AddPoint(range[0], 0.0);
      scene.Opacity->AddPoint(range[1], 0.004 * scale);
    };
    opacity(1.0);
    scene.Mapper->SetBlendModeToAdditive();
    scene.Mapper->SetSlicesPerVoxel(2.0);
    LookAtWavelet(scene);
    auto base = scene.RenderCopy();
    double baseRange[2];
    base->GetPointData()->GetScalars()->GetRange(baseRange, 0);
    ASSERT_GT(baseRange[1], 0.05) << "the sum is there";
    ASSERT_LT(baseRange[1], 0.45) << "and twice it stays under the clamp";
    opacity(2.0);
    auto twice = scene.RenderCopy();
    opacity(1.0);
    scene.Property->SetScalarOpacityUnitDistance(2.0);
    auto halfUnit = scene.RenderCopy();
    scene.Property->SetScalarOpacityUnitDistance(1.0);
    scene.Mapper->SetSlicesPerVoxel(4.0);
    auto finer = scene.RenderCopy();
    double worstTwice = 0.0, worstHalf = 0.0;
    vtkDataArray* b = base->GetPointData()->GetScalars();
    for (vtkIdType t = 0; t < b->GetNumberOfTuples(); ++t)
    {
      const double v = b->GetComponent(t, 0);
      worstTwice = std::max(
        worstTwice, std::abs(twice->GetPointData()->GetScalars()->GetComponent(t, 0) - 2.0 * v));
      worstHalf = std::max(
        worstHalf, std::abs(halfUnit->GetPointData()->GetScalars()->GetComponent(t, 0) - 0.5 * v));
    }
    const double rates = RMS(base, finer);
    std::cout << ModeName(mode) << " additive: max deviation from 2x " << worstTwice
              << ", from 1/2 " << worstHalf << "; 2 against 4 slices per voxel RMSE " << rates
              << " (the sum's own picture up to " << baseRange[1] << ")\n";
    // Float rounding of a sum over the slabs (measured 0: scaling by 2 is exact in float).
    EXPECT_LE(worstTwice, 4e-6) << ModeName(mode);
    EXPECT_LE(worstHalf, 4e-6) << ModeName(mode);
    // The slice rate changes only the quadrature of the sum (second order; measured 4.0e-6
    // / 5.9e-6).
    EXPECT_LE(rates,
      lamina_test::Bound(
        1.1 * (mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? 5.947e-6 : 4.028e-6), 2e-3))
      << ModeName(mode);
  }
}

//==============================================================================
// 6. Associated colour: a scalar ramp across the volume whose transfer function is red and opaque
// below 0.45, transparent from 0.46, and turns blue only from 0.49 on, where nothing is seen: the
// exact integral holds no blue. The table is premultiplied (associated) before it is
// interpolated, so every sample, whatever slab it stands for and however the filtering mixes
// neighbouring entries or voxels, takes the blue of transparent scalars with weight 0; colour and
// opacity interpolated apart and multiplied after would tint the red edge. No pixel's blue above
// 1/255 (the reference's: 0).
TEST(AccuracyCatalog, AssociatedColourDoesNotBleed)
{
  for (int mode : Modes)
  {
    Scene scene(64, 64);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    scene.SetInput(Field(16, [](double x, double, double) { return x / 15.0; }));
    scene.Color->AddRGBPoint(0.0, 1.0, 0.0, 0.0);
    scene.Color->AddRGBPoint(0.49, 1.0, 0.0, 0.0);
    scene.Color->AddRGBPoint(0.51, 0.0, 0.0, 1.0);
    scene.Color->AddRGBPoint(1.0, 0.0, 0.0, 1.0);
    scene.Opacity->AddPoint(0.0, 0.5);
    scene.Opacity->AddPoint(0.45, 0.5);
    scene.Opacity->AddPoint(0.46, 0.0);
    scene.Opacity->AddPoint(1.0, 0.0);
    scene.Mapper->SetSlicesPerVoxel(2.0);
    const double centre[3] = { 7.5, 7.5, 7.5 }, dir[3] = { -0.3, -0.2, -1.0 };
    Aim(scene.Camera(), centre, dir, 60.0, true, 12.0);
    vtkImageData* result = scene.Render();
    ASSERT_TRUE(scene.Stats()->GetRendered());
    double maxRed = 0.0, maxBlue = 0.0;
    for (int j = 0; j < 64; ++j)
    {
      for (int i = 0; i < 64; ++i)
      {
        maxRed = std::max(maxRed, Pixel(result, i, j, 0));
        maxBlue = std::max(maxBlue, Pixel(result, i, j, 2));
      }
    }
    auto ref = scene.Reference();
    double refBlue = 0.0;
    for (int j = 0; j < 64; ++j)
    {
      for (int i = 0; i < 64; ++i)
      {
        refBlue = std::max(refBlue, Pixel(ref, i, j, 2));
      }
    }
    std::cout << ModeName(mode) << " associated colour: largest red " << maxRed << ", largest blue "
              << maxBlue << " (the reference's " << refBlue << ")\n";
    EXPECT_GT(maxRed, 0.5) << ModeName(mode) << ": the red half is there";
    EXPECT_LE(maxBlue, 1.0 / 255) << ModeName(mode) << ": blue of opacity 0 bled in";
    EXPECT_LE(refBlue, 1e-12) << "the exact integral holds no blue";
    WritePNG(result, std::string("associated-") + ModeName(mode));
  }
}

//==============================================================================
// 8. Perspective: a close camera (1.5 units in front of a 20-unit box) with a 100-degree view
// angle, face-on; against the closed form 1 - exp(-mu L) of each pixel's exact chord. The
// corners (rays about 55 degrees off the axis, leaving through the box's sides, chords 14.3
// against the centre's 20.3) are as exact as the centre (llvmpipe: 7.9e-7 and 1.5e-6):
// corner error <= centre error + 2e-3 (the catalog), and each within 4x llvmpipe's float noise.
TEST(AccuracyCatalog, PerspectiveCornersAreAsExactAsTheCentre)
{
  for (int mode : Modes)
  {
    const int W = 64, H = 64;
    Scene scene(W, H);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    scene.SetInput(lamina_test::MakeConstantVolume(21, 1.0)); // box [0, 20]^3
    const double a = 1.0 - std::pow(0.5, 1.0 / 20.0);         // face-on alpha 0.5
    const double mu = -std::log1p(-a);
    scene.ConstantTF(0.0, 2.0, a);
    scene.Mapper->SetSlicesPerVoxel(1.0);
    scene.Camera()->SetPosition(10.0, 10.0, 21.5);
    scene.Camera()->SetFocalPoint(10.0, 10.0, 0.0);
    scene.Camera()->SetViewUp(0.0, 1.0, 0.0);
    scene.Camera()->SetViewAngle(100.0);
    scene.Camera()->SetParallelProjection(false);
    vtkImageData* image = scene.Render();
    ASSERT_TRUE(scene.Stats()->GetRendered());
    const double lo[3] = { 0, 0, 0 }, hi[3] = { 20, 20, 20 };
    double centre = 0.0, corner = 0.0, cornerChord = 0.0, centreChord = 0.0;
    for (int j = 0; j < H; ++j)
    {
      for (int i = 0; i < W; ++i)
      {
        const double L = Chord(scene.Camera(), W, H, i, j, lo, hi);
        const double exact = L > 0.0 ? -std::expm1(-mu * L) : 0.0;
        double e = 0.0;
        for (int c = 0; c < 4; ++c)
        {
          e = std::max(e, std::abs(Pixel(image, i, j, c) - exact));
        }
        const bool inCentre = std::abs(i - 31.5) < 4 && std::abs(j - 31.5) < 4;
        const bool inCorner = (i < 4 || i >= W - 4) && (j < 4 || j >= H - 4);
        if (inCentre)
        {
          centre = std::max(centre, e);
          centreChord = L;
        }
        if (inCorner)
        {
          corner = std::max(corner, e);
          cornerChord = std::max(cornerChord, L);
        }
      }
    }
    std::cout << ModeName(mode) << " perspective: centre error " << centre << " (chord "
              << centreChord << "), corner error " << corner << " (chord " << cornerChord << ")\n";
    EXPECT_GT(cornerChord, 5.0) << "the corners look into the box, through its sides";
    EXPECT_LE(corner, centre + 2e-3) << ModeName(mode);
    EXPECT_LE(corner, lamina_test::Bound(4.0 * 7.914e-7, 2e-3)) << ModeName(mode);
    EXPECT_LE(centre, lamina_test::Bound(4.0 * 1.4967e-6, 2e-3)) << ModeName(mode);
  }
}
