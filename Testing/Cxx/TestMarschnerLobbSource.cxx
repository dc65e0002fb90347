// vtkMarschnerLobbSource: the sampled signal is the analytic one at every point, on the grid
// ACCURACY.md names (41^3 on [-1, 1]^3), with its known extremes; bad parameters are reported.
#include "LaminaTestUtilities.h"
#include "vtkMarschnerLobbSource.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"

#include <gtest/gtest.h>

#include <cmath>

TEST(MarschnerLobbSource, SamplesTheAnalyticSignal)
{
  vtkNew<vtkMarschnerLobbSource> source;
  source->Update();
  vtkImageData* image = source->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(dims[0], 41);
  EXPECT_EQ(dims[1], 41);
  EXPECT_EQ(dims[2], 41);
  EXPECT_DOUBLE_EQ(image->GetSpacing()[0], 0.05);
  EXPECT_DOUBLE_EQ(image->GetOrigin()[2], -1.0);
  vtkDataArray* rho = image->GetPointData()->GetScalars();
  ASSERT_TRUE(rho);
  EXPECT_STREQ(rho->GetName(), "rho");
  double maxDiff = 0.0;
  for (int k = 0; k < 41; ++k)
  {
    for (int j = 0; j < 41; ++j)
    {
      for (int i = 0; i < 41; ++i)
      {
        const double x = -1.0 + 0.05 * i, y = -1.0 + 0.05 * j, z = -1.0 + 0.05 * k;
        const double r = std::sqrt(x * x + y * y);
        // The definition, written out: [(1 - sin(pi z/2)) + a (1 + cos(2 pi fM cos(pi r/2)))]
        // / (2 (1 + a)), fM = 6, a = 0.25.
        const double pi = 3.14159265358979323846;
        const double expected = ((1.0 - std::sin(pi * z / 2.0)) +
                                  0.25 * (1.0 + std::cos(12.0 * pi * std::cos(pi * r / 2.0)))) /
          2.5;
        maxDiff =
          std::max(maxDiff, std::abs(rho->GetComponent((k * 41 + j) * 41 + i, 0) - expected));
      }
    }
  }
  EXPECT_LT(maxDiff, 1e-6); // float storage
  // Extremes: z = -1, r = 0 gives (2 + 0.5) / 2.5 = 1; z = 1 at r = 1/3 (cos(pi/6) f_M = 3 sqrt 3)
  // the ripple is not at its trough, but z = 1, the field is within [0, 0.2].
  EXPECT_NEAR(vtkMarschnerLobbSource::Evaluate(0.0, 0.0, -1.0), 1.0, 1e-15);
  EXPECT_NEAR(vtkMarschnerLobbSource::Evaluate(0.0, 0.0, 1.0), 0.2, 1e-15);
  double range[2];
  rho->GetRange(range);
  EXPECT_GE(range[0], 0.0);
  EXPECT_LE(range[1], 1.0 + 1e-7);
}

TEST(MarschnerLobbSource, BadParametersAreReported)
{
  vtkNew<vtkMarschnerLobbSource> source;
  lamina_test::ErrorObserver errors(source);
  source->SetDimensions(1);
  source->Update();
  EXPECT_GE(errors.Count, 1);
  EXPECT_NE(errors.Message.find("Dimensions"), std::string::npos) << errors.Message;
  EXPECT_EQ(source->GetOutput()->GetNumberOfPoints(), 0);
}
