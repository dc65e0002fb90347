// vtkSliceCountEstimator on the CPU: what it chooses for fields whose error behaviour is known.
#include "vtkSliceCountEstimator.h"

#include "LaminaTestUtilities.h"
#include "LaminaVolumes.h"

#include "vtkColorTransferFunction.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

TEST(SliceCountEstimator, ChoosesFromTheDataAndTheTransferFunction)
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.2, 0.4, 1.0);
  color->AddRGBPoint(1.0, 1.0, 0.5, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.05);
  opacity->AddPoint(1.0, 0.05);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(1.0);
  property->SetInterpolationTypeToLinear();

  // A constant field: every slab is exact, the fewest slices of the ladder do.
  auto constant = lamina_test::MakeField(17, "constant", [](int, int, int) { return 0.5; });
  vtkNew<vtkSliceCountEstimator> estimator;
  estimator->SetInput(constant, constant->GetPointData()->GetScalars(), false);
  estimator->SetVolumeProperty(property);
  ASSERT_TRUE(estimator->Update());
  EXPECT_EQ(estimator->GetSlicesPerVoxel(), 0.125);
  EXPECT_LT(estimator->GetEstimatedError(), 1e-6);
  EXPECT_GT(estimator->GetNumberOfRays(), 100); // of 400: the grids span the bounding sphere
  const int builds = estimator->GetBuildCount();
  ASSERT_TRUE(estimator->Update());
  EXPECT_EQ(estimator->GetBuildCount(), builds) << "nothing changed: nothing recomputed";

  // A field whose rays cross a sharp opacity step: the post-classified choice grows as the
  // target tightens, and pre-integration needs fewer slices for the same target.
  auto ramp = lamina_test::MakeField(
    33, "ramp", [](int i, int j, int k) { return (i + 0.7 * j + 0.4 * k) / 67.0; });
  opacity->RemoveAllPoints();
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(0.5, 0.0);
  opacity->AddPoint(0.505, 0.3);
  opacity->AddPoint(1.0, 0.3);
  estimator->SetInput(ramp, ramp->GetPointData()->GetScalars(), false);
  double previous = 0.0;
  for (const double target : { 2e-2, 5e-3, 1e-3 })
  {
    estimator->SetTargetError(target);
    estimator->SetPreIntegration(false);
    ASSERT_TRUE(estimator->Update());
    const double post = estimator->GetSlicesPerVoxel();
    const double postError = estimator->GetEstimatedError();
    estimator->SetPreIntegration(true);
    ASSERT_TRUE(estimator->Update());
    const double pre = estimator->GetSlicesPerVoxel();
    std::cout << "target " << target << ": post-classified " << post << " (estimate " << postError
              << "), pre-integrated " << pre << " (estimate " << estimator->GetEstimatedError()
              << ")\n";
    EXPECT_GE(post, previous) << "a tighter target never needs fewer slices";
    EXPECT_LE(pre, post) << "pre-integration places the step exactly on this linear field";
    EXPECT_LE(postError, target);
    previous = post;
  }
  EXPECT_GT(previous, 1.0) << "the step must need more than one slice per voxel at 1e-3";
}

// With a view direction the rays run along its cell; each cell's choice is kept until the
// inputs change, and the axis-aligned mode's slabs, crossed 1/|cos| apart, need more slices.
TEST(SliceCountEstimator, EstimatesAlongTheView)
{
  double a[3], b[3];
  // A direction and its opposite are two cells whose centres are opposite too (the rays run
  // front to back along the view: seen from behind, other features lie in front).
  const double d[3] = { 0.3, -0.2, 0.9 }, opposite[3] = { -0.3, 0.2, -0.9 };
  EXPECT_NE(
    vtkSliceCountEstimator::GetViewCell(d, a), vtkSliceCountEstimator::GetViewCell(opposite, b));
  for (int c = 0; c < 3; ++c)
  {
    EXPECT_NEAR(a[c], -b[c], 1e-12);
  }
  EXPECT_GT(vtkMath::Dot(a, d) / vtkMath::Norm(d), std::cos(vtkMath::RadiansFromDegrees(13.0)))
    << "the centre lies within the cell's half-diagonal of the direction";
  // Every cell of the 6 x 5 x 5 has its own id.
  std::set<int> cells;
  for (int face = 0; face < 6; ++face)
  {
    for (int i = 0; i < 5; ++i)
    {
      for (int j = 0; j < 5; ++j)
      {
        double dir[3];
        const int major = face / 2, u = (major + 1) % 3, v = (major + 2) % 3;
        dir[major] = face % 2 ? -1.0 : 1.0;
        dir[u] = std::tan(vtkMath::Pi() / 4.0 * ((2.0 * i + 1.0) / 5.0 - 1.0));
        dir[v] = std::tan(vtkMath::Pi() / 4.0 * ((2.0 * j + 1.0) / 5.0 - 1.0));
        double centre[3];
        cells.insert(vtkSliceCountEstimator::GetViewCell(dir, centre));
        vtkMath::Normalize(dir);
        EXPECT_NEAR(vtkMath::Dot(dir, centre), 1.0, 1e-12) << "a cell's centre is its own centre";
      }
    }
  }
  EXPECT_EQ(cells.size(), 150u);
  const double x[3] = { 1.0, 0.01, 0.0 }, y[3] = { 0.0, 1.0, 0.01 };
  EXPECT_NE(vtkSliceCountEstimator::GetViewCell(x, a), vtkSliceCountEstimator::GetViewCell(y, b));

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.2, 0.4, 1.0);
  color->AddRGBPoint(1.0, 1.0, 0.5, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(0.5, 0.0);
  opacity->AddPoint(0.505, 0.3);
  opacity->AddPoint(1.0, 0.3);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(1.0);
  property->SetInterpolationTypeToLinear();
  auto ramp = lamina_test::MakeField(
    33, "ramp", [](int i, int j, int k) { return (i + 0.7 * j + 0.4 * k) / 67.0; });
  vtkNew<vtkSliceCountEstimator> estimator;
  estimator->SetInput(ramp, ramp->GetPointData()->GetScalars(), false);
  estimator->SetVolumeProperty(property);
  estimator->SetTargetError(1e-3);
  const double diagonal[3] = { 1.0, 0.9, 0.8 };
  estimator->SetViewDirection(diagonal);
  ASSERT_TRUE(estimator->Update());
  const double viewAligned = estimator->GetSlicesPerVoxel();
  // Of the 20 x 20 rays over the bounding sphere, those that meet the step (half the ramp is
  // transparent) count.
  EXPECT_GT(estimator->GetNumberOfRays(), 100);
  EXPECT_LT(estimator->GetNumberOfRays(), 400);
  EXPECT_LE(estimator->GetEstimatedError(), 1e-3);
  const int builds = estimator->GetBuildCount();
  const double sameCell[3] = { 1.0, 0.92, 0.81 };
  estimator->SetViewDirection(sameCell);
  ASSERT_TRUE(estimator->Update());
  EXPECT_EQ(estimator->GetBuildCount(), builds) << "the same cell: nothing recomputed";
  estimator->SetViewDirection(x);
  ASSERT_TRUE(estimator->Update());
  EXPECT_EQ(estimator->GetBuildCount(), builds + 1) << "a new cell is estimated";
  estimator->SetViewDirection(diagonal);
  ASSERT_TRUE(estimator->Update());
  EXPECT_EQ(estimator->GetBuildCount(), builds + 1) << "a cell seen before is kept";
  EXPECT_EQ(estimator->GetSlicesPerVoxel(), viewAligned);

  estimator->SetAxisAligned(true);
  ASSERT_TRUE(estimator->Update());
  EXPECT_EQ(estimator->GetBuildCount(), builds + 2) << "a parameter changed";
  std::cout << "diagonal view, target 1e-3: view-aligned " << viewAligned << ", axis-aligned "
            << estimator->GetSlicesPerVoxel() << " slices per voxel\n";
  EXPECT_GT(estimator->GetSlicesPerVoxel(), viewAligned)
    << "slabs crossed 1.6x as long need more slices";

  // Nearest interpolation: the field the texture gives is a staircase, whose steps along the
  // rays need more slices than the ramp's straight line.
  estimator->SetAxisAligned(false);
  estimator->SetViewDirection(diagonal);
  ASSERT_TRUE(estimator->Update());
  const double linear = estimator->GetSlicesPerVoxel();
  property->SetInterpolationTypeToNearest();
  ASSERT_TRUE(estimator->Update());
  std::cout << "nearest interpolation: " << estimator->GetSlicesPerVoxel() << " slices per voxel ("
            << "linear " << linear << ")\n";
  EXPECT_GT(estimator->GetSlicesPerVoxel(), linear);
  property->SetInterpolationTypeToLinear();
  const int rebuilt = estimator->GetBuildCount();

  estimator->GlobalWarningDisplayOff();
  const double none[3] = { 0.0, 0.0, 0.0 };
  estimator->SetViewDirection(none); // reported, ignored
  ASSERT_TRUE(estimator->Update());
  EXPECT_EQ(estimator->GetBuildCount(), rebuilt + 1) << "the property changed back";
}

namespace
{
// Colour and opacity ramps over [0, 1]: opacity 0 below `from`, `top` at 1, per unit distance 1.
vtkSmartPointer<vtkVolumeProperty> RampProperty(double from, double top)
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.2, 0.4, 1.0);
  color->AddRGBPoint(1.0, 1.0, 0.5, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(from, 0.0);
  opacity->AddPoint(1.0, top);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(1.0);
  property->SetInterpolationTypeToLinear();
  return property;
}
}

// The rays run front to back along the view: a volume whose one half hides the other estimates
// differently from its two sides. Here the field is a uniform, nearly opaque medium but for a
// ripple three voxels long along z in the middle of the upper half, which only a camera above
// sees (from below, 32 voxels of the medium leave a transmittance of 1e-9).
TEST(SliceCountEstimator, TheNearSideIsWhatCounts)
{
  auto field = lamina_test::MakeField(64, "halves",
    [](int i, int j, int k)
    {
      const bool ripple = k >= 32 && i >= 16 && i <= 48 && j >= 16 && j <= 48;
      return ripple ? 0.5 + 0.45 * std::sin(2.0 * vtkMath::Pi() * k / 3.0) : 0.8;
    });
  auto property = RampProperty(0.1, 0.6);
  vtkNew<vtkSliceCountEstimator> estimator;
  estimator->SetInput(field, field->GetPointData()->GetScalars(), false);
  estimator->SetVolumeProperty(property);
  estimator->SetTargetError(1e-3);
  const double fromAbove[3] = { 0.05, 0.08, -1.0 }, fromBelow[3] = { -0.05, -0.08, 1.0 };
  estimator->SetViewDirection(fromAbove);
  ASSERT_TRUE(estimator->Update());
  const double above = estimator->GetSlicesPerVoxel();
  estimator->SetViewDirection(fromBelow);
  ASSERT_TRUE(estimator->Update());
  const double below = estimator->GetSlicesPerVoxel();
  std::cout << "seen from above (the ripple in front): " << above
            << " slices per voxel; from below (the uniform medium in front): " << below << "\n";
  EXPECT_GT(above, 2.0 * below) << "the ripple in front needs the slices";
}

// Six small blobs in an empty box: of the 20 x 20 rays over its bounding sphere only a few meet
// them, and the grid is made finer until about 256 do (at most 64 x 64); rays through no block
// with a visible value are not integrated (they would not count).
TEST(SliceCountEstimator, SparseVolumesGetEnoughRays)
{
  const double centres[6][3] = { { 10, 15, 20 }, { 50, 12, 30 }, { 32, 32, 32 }, { 15, 50, 45 },
    { 48, 48, 10 }, { 35, 10, 55 } };
  auto blobs = lamina_test::MakeField(64, "blobs",
    [&](int i, int j, int k) { return lamina::GaussianBlobs(i, j, k, centres, 12.0); });
  auto property = RampProperty(0.05, 0.6);
  vtkNew<vtkSliceCountEstimator> estimator;
  estimator->SetInput(blobs, blobs->GetPointData()->GetScalars(), false);
  estimator->SetVolumeProperty(property);
  const double view[3] = { 0.3, 0.2, 0.9 };
  estimator->SetViewDirection(view);
  ASSERT_TRUE(estimator->Update());
  std::cout << "six blobs: " << estimator->GetNumberOfRays() << " rays see them; chose "
            << estimator->GetSlicesPerVoxel() << " (estimate " << estimator->GetEstimatedError()
            << ")\n";
  // Each blob shows a disc about 7 voxels across; the 20 x 20 grid's rays are 5.5 voxels apart.
  EXPECT_GE(estimator->GetNumberOfRays(), 200);
  EXPECT_LE(estimator->GetEstimatedError(), 2e-3);
}

TEST(SliceCountEstimator, BadInputIsReported)
{
  vtkNew<vtkSliceCountEstimator> estimator;
  estimator->GlobalWarningDisplayOff();
  EXPECT_FALSE(estimator->Update()) << "no input";
}
