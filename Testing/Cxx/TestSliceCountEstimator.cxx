// vtkSliceCountEstimator on the CPU: what it chooses for fields whose error behaviour is known.
#include "vtkSliceCountEstimator.h"

#include "LaminaTestUtilities.h"

#include "vtkColorTransferFunction.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cmath>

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

  // A constant field: every slab is exact, the fewest slices of the ladder do.
  auto constant = lamina_test::MakeField(17, "constant", [](int, int, int) { return 0.5; });
  vtkNew<vtkSliceCountEstimator> estimator;
  estimator->SetInput(constant, constant->GetPointData()->GetScalars(), false);
  estimator->SetVolumeProperty(property);
  ASSERT_TRUE(estimator->Update());
  EXPECT_EQ(estimator->GetSlicesPerVoxel(), 0.25);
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

TEST(SliceCountEstimator, BadInputIsReported)
{
  vtkNew<vtkSliceCountEstimator> estimator;
  estimator->GlobalWarningDisplayOff();
  EXPECT_FALSE(estimator->Update()) << "no input";
}
