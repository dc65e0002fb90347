// Unit tests of vtkTransferFunctionAdaptor: the premultiplied, opacity-corrected RGBA table the
// slicing shaders sample. Every expectation is computed here, independently of the adaptor, from
// the VTK functions themselves and the closed forms of ACCURACY.md:
//   α′ = 1 − (1 − α)^(Δs/Δs₀),  rgba = (rgb·α′, α′).
#include "vtkTransferFunctionAdaptor.h"

#include "vtkLabelMapTransferTable.h"

#include "LaminaTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkLookupTable.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSmartPointer.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
// The contract of the adaptor (its default Tolerance) and the accuracy target of the brief.
constexpr double kTolerance = 1e-4;
// The table holds floats: a node value v is stored with a rounding error of at most
// 2^-24·|v| ≤ 6e-8 (v ≤ 1), and linear interpolation of two such nodes keeps that bound. This is
// the only slack allowed on top of the 1e-4 contract when the table is looked up.
constexpr double kFloatStorage = 1.2e-7;
// EvaluateExact and the expectations below do the same double arithmetic (pow, one product), in
// possibly different order: a few ulps of values ≤ 1.
constexpr double kDoubleRounding = 1e-13;

// α′ = 1 − (1 − α)^(Δs/Δs₀) written out independently of the adaptor.
double Corrected(double alpha, double sampleDistance, double unitDistance)
{
  alpha = std::min(1.0, std::max(0.0, alpha));
  return 1.0 - std::pow(1.0 - alpha, sampleDistance / unitDistance);
}

void Premultiplied(const double rgb[3], double alpha, double sd, double ud, double out[4])
{
  const double a = Corrected(alpha, sd, ud);
  for (int c = 0; c < 3; ++c)
  {
    out[c] = std::min(1.0, std::max(0.0, rgb[c])) * a;
  }
  out[3] = a;
}

double MaxDiff(const double a[4], const double b[4])
{
  double d = 0.0;
  for (int c = 0; c < 4; ++c)
  {
    d = std::max(d, std::fabs(a[c] - b[c]));
  }
  return d;
}

// The largest channel difference between the adaptor's exact evaluation and the premultiplied
// closed form of colour(s) and opacity(s) (sample distance sd, unit distance ud), over every
// 101st of `scalars`.
double WorstExactError(vtkTransferFunctionAdaptor* tf, const std::vector<double>& scalars,
  const std::function<void(double, double[3])>& colour, vtkPiecewiseFunction* opacity, double sd,
  double ud)
{
  double worst = 0.0;
  for (size_t i = 0; i < scalars.size(); i += 101)
  {
    const double s = scalars[i];
    double rgb[3], expected[4], got[4];
    colour(s, rgb);
    Premultiplied(rgb, opacity->GetValue(s), sd, ud, expected);
    tf->EvaluateExact(s, got);
    worst = std::max(worst, MaxDiff(got, expected));
  }
  return worst;
}

using lamina_test::ErrorObserver;

// Scalars spread uniformly over [lo, hi] (a fixed seed: the run is reproducible).
std::vector<double> RandomScalars(double lo, double hi, int count, unsigned seed = 20240611u)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> s(count);
  for (double& v : s)
  {
    v = u(rng);
  }
  return s;
}

// The largest deviation of the GPU-style lookup (MapScalar) from EvaluateExact over `scalars`.
double LookupError(
  vtkTransferFunctionAdaptor* tf, const std::vector<double>& scalars, double* worstScalar = nullptr)
{
  double worst = 0.0;
  for (double s : scalars)
  {
    double table[4], exact[4];
    tf->MapScalar(s, table);
    tf->EvaluateExact(s, exact);
    const double d = MaxDiff(table, exact);
    if (d > worst || std::isnan(d))
    {
      worst = std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
      if (worstScalar)
      {
        *worstScalar = s;
      }
    }
  }
  return worst;
}

// Dense probes: `perInterval` evenly spaced points inside every table interval plus the function
// nodes themselves (where the kinks of a piecewise-linear function are), and random scalars.
std::vector<double> DenseScalars(vtkTransferFunctionAdaptor* tf, const std::vector<double>& nodes,
  int perInterval, int randomCount)
{
  const double* r = tf->GetTableRange();
  const int n = tf->GetTableSize();
  std::vector<double> s = RandomScalars(r[0], r[1], randomCount);
  for (int i = 0; i + 1 < n; ++i)
  {
    for (int k = 0; k < perInterval; ++k)
    {
      s.push_back(r[0] + (r[1] - r[0]) * (i + (k + 0.5) / perInterval) / (n - 1.0));
    }
  }
  s.insert(s.end(), nodes.begin(), nodes.end());
  return s;
}

std::vector<double> Nodes(vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf)
{
  std::vector<double> x;
  double v[6];
  for (int i = 0; ctf && i < ctf->GetSize(); ++i)
  {
    ctf->GetNodeValue(i, v);
    x.push_back(v[0]);
  }
  double p[4];
  for (int i = 0; pwf && i < pwf->GetSize(); ++i)
  {
    pwf->GetNodeValue(i, p);
    x.push_back(p[0]);
  }
  return x;
}

// A colour function with several nodes, two of them with nonzero midpoint/sharpness.
vtkSmartPointer<vtkColorTransferFunction> MakeColor()
{
  auto ctf = vtkSmartPointer<vtkColorTransferFunction>::New();
  ctf->AddRGBPoint(10.0, 0.0, 0.05, 0.2);
  ctf->AddRGBPoint(60.0, 0.9, 0.1, 0.1, 0.35, 0.4); // curved segment 60 → 150
  ctf->AddRGBPoint(150.0, 0.2, 0.8, 0.3);
  ctf->AddRGBPoint(200.0, 0.6, 0.6, 0.9, 0.6, 0.2); // curved segment 200 → 250
  ctf->AddRGBPoint(250.0, 1.0, 1.0, 1.0);
  return ctf;
}

// An opacity function with several nodes, two of them with nonzero midpoint/sharpness.
vtkSmartPointer<vtkPiecewiseFunction> MakeOpacity()
{
  auto pwf = vtkSmartPointer<vtkPiecewiseFunction>::New();
  pwf->AddPoint(10.0, 0.0);
  pwf->AddPoint(80.0, 0.35, 0.5, 0.3); // curved segment 80 → 120
  pwf->AddPoint(120.0, 0.9, 0.4, 0.2); // curved, off-centre segment 120 → 200
  pwf->AddPoint(200.0, 0.1);
  pwf->AddPoint(250.0, 0.6);
  return pwf;
}

std::vector<float> TableCopy(vtkTransferFunctionAdaptor* tf)
{
  return std::vector<float>(tf->GetTable(), tf->GetTable() + 4 * tf->GetTableSize());
}
} // namespace

//------------------------------------------------------------------------------
// 1. Accuracy of the table against the exact functions, and of EvaluateExact against the
//    closed form computed here from the functions.
TEST(TransferFunctionAdaptor, TableMatchesExactFunctions)
{
  auto ctf = MakeColor();
  auto pwf = MakeOpacity();
  const std::vector<double> nodes = Nodes(ctf, pwf);
  // Inside the range, and 10 % beyond each end (clamped lookups).
  const std::vector<double> scalars = RandomScalars(-14.0, 274.0, 100000);

  for (double unit : { 1.0, 2.5 })
  {
    for (double sd : { 0.25, 1.0, 3.7 })
    {
      SCOPED_TRACE("sample distance " + std::to_string(sd) + ", unit " + std::to_string(unit));
      vtkNew<vtkTransferFunctionAdaptor> tf;
      tf->SetFunctions(ctf, pwf);
      tf->SetSampleDistance(sd);
      tf->SetUnitDistance(unit);
      ASSERT_TRUE(tf->Update());
      EXPECT_TRUE(tf->GetInterpolate());
      EXPECT_DOUBLE_EQ(tf->GetTableRange()[0], 10.0); // union of the function ranges
      EXPECT_DOUBLE_EQ(tf->GetTableRange()[1], 250.0);

      // EvaluateExact against rgb·α′, α′ = 1 − (1 − α)^(Δs/Δs₀), from the functions directly.
      double worstExact = 0.0;
      for (size_t i = 0; i < scalars.size(); i += 97)
      {
        const double s = scalars[i];
        double rgb[3], expected[4], got[4];
        ctf->GetColor(s, rgb);
        Premultiplied(rgb, pwf->GetValue(s), sd, unit, expected);
        tf->EvaluateExact(s, got);
        worstExact = std::max(worstExact, MaxDiff(got, expected));
      }
      EXPECT_LE(worstExact, kDoubleRounding);

      // The table looked up as the GPU does, at 100k random scalars, the function nodes and a
      // dense grid inside every table interval.
      EXPECT_LE(tf->GetMaximumError(), kTolerance);
      double where = 0.0;
      const double err = LookupError(tf, scalars, &where);
      EXPECT_LE(err, kTolerance + kFloatStorage) << "worst at s = " << where;
      const double dense = LookupError(tf, DenseScalars(tf, nodes, 16, 0), &where);
      EXPECT_LE(dense, kTolerance + kFloatStorage) << "worst at s = " << where;
      std::cout << "[ measured ] CTF+PWF sd " << sd << " unit " << unit << ": table "
                << tf->GetTableSize() << ", MaximumError " << tf->GetMaximumError()
                << ", random-lookup error " << err << ", dense error " << dense << "\n";
    }
  }
}

// The extinction table: at node i (scalar r0 + (r1 − r0)·i/(n − 1)) the colour itself and the
// optical depth over the sample distance, τ = −ln(1 − α)·Δs/Δs₀; looked up as the GPU does (linear
// in τ) and turned into (rgb·α′, α′) with α′ = 1 − e^(−τ), it deviates from the closed form by at
// most what GetExtinctionError() reports. Where the opacity runs up to 1 (τ = ∞ at the end) linear
// τ misses α badly and the error says so: there the mapper keeps the opacity table.
TEST(TransferFunctionAdaptor, ExtinctionTableHoldsColourAndOpticalDepth)
{
  auto ctf = MakeColor();
  auto pwf = MakeOpacity();
  const double sd = 1.0, unit = 2.5;
  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetFunctions(ctf, pwf);
  tf->SetSampleDistance(sd);
  tf->SetUnitDistance(unit);
  ASSERT_TRUE(tf->Update());
  ASSERT_TRUE(tf->HasExtinctionTable());
  const int n = tf->GetTableSize();
  const float* ext = tf->GetExtinctionTable();
  const double r0 = tf->GetTableRange()[0], r1 = tf->GetTableRange()[1];
  for (int i = 0; i < n; ++i)
  {
    const double s = r0 + (r1 - r0) * i / (n - 1.0);
    double rgb[3];
    ctf->GetColor(s, rgb);
    const double tau = -std::log(1.0 - pwf->GetValue(s)) * sd / unit;
    for (int c = 0; c < 3; ++c)
    {
      ASSERT_NEAR(ext[4 * i + c], rgb[c], kFloatStorage) << "node " << i;
    }
    ASSERT_NEAR(ext[4 * i + 3], tau, kFloatStorage * std::max(1.0, tau)) << "node " << i;
  }
  // The GPU's lookup: linear filtering at t = s·scale + shift over n texels, clamped.
  double scale, shift;
  tf->GetTextureCoordinateTransform(scale, shift);
  auto lookup = [&](const float* table, double s, double rgba[4])
  {
    const double x =
      std::min(n - 1.0, std::max(0.0, std::min(1.0, std::max(0.0, s * scale + shift)) * n - 0.5));
    const int i0 = std::min(n - 2, static_cast<int>(std::floor(x)));
    const double f = x - i0;
    for (int c = 0; c < 4; ++c)
    {
      rgba[c] = (1.0 - f) * table[4 * i0 + c] + f * table[4 * (i0 + 1) + c];
    }
    const double a = -std::expm1(-rgba[3]);
    for (int c = 0; c < 3; ++c)
    {
      rgba[c] *= a;
    }
    rgba[3] = a;
  };
  double worst = 0.0;
  for (double s : DenseScalars(tf, Nodes(ctf, pwf), 16, 10000))
  {
    double rgb[3], expected[4], got[4];
    ctf->GetColor(s, rgb);
    Premultiplied(rgb, pwf->GetValue(s), sd, unit, expected);
    lookup(ext, s, got);
    worst = std::max(worst, MaxDiff(got, expected));
  }
  EXPECT_LE(worst, tf->GetExtinctionError() + kFloatStorage);
  EXPECT_LE(tf->GetExtinctionError(), kTolerance); // smooth functions: as close as the contract
  std::cout << "[ measured ] extinction table of " << n << " entries: ExtinctionError "
            << tf->GetExtinctionError() << " (MaximumError " << tf->GetMaximumError()
            << "), dense lookup error " << worst << "\n";

  // Opacity rising linearly to 1 over [0, 1]: the last interval runs from τ = ln(n − 1) to ∞, so
  // a lookup half-way is opaque where α = 1 − 1/(2(n − 1)). The opacity table interpolates α
  // exactly there.
  vtkNew<vtkPiecewiseFunction> ramp;
  ramp->AddPoint(0.0, 0.0);
  ramp->AddPoint(1.0, 1.0);
  tf->SetFunctions(nullptr, ramp);
  tf->SetUnitDistance(1.0);
  ASSERT_TRUE(tf->Update());
  const int m = tf->GetTableSize();
  EXPECT_LE(tf->GetMaximumError(), kTolerance);
  EXPECT_GE(tf->GetExtinctionError(), 0.99 / (2.0 * (m - 1.0)));
  EXPECT_GT(tf->GetExtinctionError(), tf->GetMaximumError());

  // A lookup table is nearest-filtered entry for entry: no extinction table.
  vtkNew<vtkLookupTable> lut;
  lut->SetNumberOfTableValues(16);
  lut->Build();
  tf->SetLookupTable(lut);
  ASSERT_TRUE(tf->Update());
  EXPECT_FALSE(tf->HasExtinctionTable());
}

// α = 1 stays 1 for every sample distance, α = 0 gives (0, 0, 0, 0); no colour function means
// white, no opacity function means opaque.
TEST(TransferFunctionAdaptor, OpacityCorrectionLimits)
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0.0, 0.2, 0.4, 0.6);
  ctf->AddRGBPoint(1.0, 0.8, 0.6, 0.4);
  vtkNew<vtkPiecewiseFunction> opaque;
  opaque->AddPoint(0.0, 1.0);
  opaque->AddPoint(1.0, 1.0);
  vtkNew<vtkPiecewiseFunction> clear;
  clear->AddPoint(0.0, 0.0);
  clear->AddPoint(1.0, 0.0);

  for (double sd : { 0.25, 1.0, 3.7 })
  {
    SCOPED_TRACE("sample distance " + std::to_string(sd));
    vtkNew<vtkTransferFunctionAdaptor> tf;
    tf->SetSampleDistance(sd);
    tf->SetUnitDistance(1.3);
    tf->SetFunctions(ctf, opaque);
    ASSERT_TRUE(tf->Update());
    for (double s : { 0.0, 0.3, 1.0 })
    {
      double rgba[4], rgb[3];
      tf->EvaluateExact(s, rgba);
      ctf->GetColor(s, rgb);
      EXPECT_EQ(rgba[3], 1.0); // exactly: an opaque sample stays opaque
      for (int c = 0; c < 3; ++c)
      {
        EXPECT_EQ(rgba[c], rgb[c]); // premultiplied by exactly 1
      }
      tf->MapScalar(s, rgba);
      EXPECT_EQ(rgba[3], 1.0f); // 1 is exact in float, and so is interpolating 1 with 1
    }

    tf->SetFunctions(ctf, clear);
    ASSERT_TRUE(tf->Update());
    for (double s : { 0.0, 0.3, 1.0 })
    {
      double rgba[4];
      tf->EvaluateExact(s, rgba);
      for (int c = 0; c < 4; ++c)
      {
        EXPECT_EQ(rgba[c], 0.0); // exactly (0, 0, 0, 0)
      }
      tf->MapScalar(s, rgba);
      for (int c = 0; c < 4; ++c)
      {
        EXPECT_EQ(rgba[c], 0.0);
      }
    }

    // Colour only: opaque; opacity only: white.
    tf->SetFunctions(ctf, nullptr);
    ASSERT_TRUE(tf->Update());
    double rgba[4], rgb[3];
    tf->EvaluateExact(0.3, rgba);
    ctf->GetColor(0.3, rgb);
    EXPECT_EQ(rgba[3], 1.0);
    EXPECT_EQ(rgba[0], rgb[0]);
    vtkNew<vtkPiecewiseFunction> half;
    half->AddPoint(0.0, 0.5);
    half->AddPoint(1.0, 0.5);
    tf->SetFunctions(nullptr, half);
    ASSERT_TRUE(tf->Update());
    tf->EvaluateExact(0.5, rgba);
    const double a = 1.0 - std::pow(0.5, sd / 1.3);
    for (int c = 0; c < 4; ++c)
    {
      EXPECT_NEAR(rgba[c], a, kDoubleRounding);
    }
  }
}

//------------------------------------------------------------------------------
// 2. A volume property: gray and RGB colour, its ScalarOpacityUnitDistance, component choice.
TEST(TransferFunctionAdaptor, VolumePropertyInput)
{
  vtkNew<vtkPiecewiseFunction> gray;
  gray->AddPoint(-50.0, 0.1);
  gray->AddPoint(20.0, 0.7, 0.3, 0.5);
  gray->AddPoint(100.0, 0.95);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(-40.0, 0.0);
  opacity->AddPoint(30.0, 0.6);
  opacity->AddPoint(120.0, 0.2);
  const std::vector<double> scalars = RandomScalars(-60.0, 130.0, 100000);

  vtkNew<vtkVolumeProperty> property;
  property->SetColor(gray);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(2.5);
  ASSERT_EQ(property->GetColorChannels(), 1);

  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetUnitDistance(7.0); // must be ignored: the property's 2.5 replaces it
  tf->SetSampleDistance(0.8);
  tf->SetVolumeProperty(property);
  ASSERT_TRUE(tf->Update());
  EXPECT_DOUBLE_EQ(tf->GetTableRange()[0], -50.0); // union of gray [-50,100], opacity [-40,120]
  EXPECT_DOUBLE_EQ(tf->GetTableRange()[1], 120.0);
  auto grayColour = [&](double s, double rgb[3]) { std::fill(rgb, rgb + 3, gray->GetValue(s)); };
  EXPECT_LE(WorstExactError(tf, scalars, grayColour, opacity, 0.8, 2.5), kDoubleRounding);
  EXPECT_LE(tf->GetMaximumError(), kTolerance);
  EXPECT_LE(LookupError(tf, scalars), kTolerance + kFloatStorage);
  std::cout << "[ measured ] gray property: table " << tf->GetTableSize() << ", MaximumError "
            << tf->GetMaximumError() << "\n";

  // RGB colour on the same property.
  auto ctf = MakeColor();
  property->SetColor(ctf);
  ASSERT_EQ(property->GetColorChannels(), 3);
  ASSERT_TRUE(tf->Update());
  EXPECT_DOUBLE_EQ(tf->GetTableRange()[0], -40.0); // union of CTF [10,250], opacity [-40,120]
  EXPECT_DOUBLE_EQ(tf->GetTableRange()[1], 250.0);
  auto rgbColour = [&](double s, double rgb[3]) { ctf->GetColor(s, rgb); };
  EXPECT_LE(WorstExactError(tf, scalars, rgbColour, opacity, 0.8, 2.5), kDoubleRounding);
  EXPECT_LE(tf->GetMaximumError(), kTolerance);
  const double rgbError = LookupError(tf, scalars);
  EXPECT_LE(rgbError, kTolerance + kFloatStorage);
  std::cout << "[ measured ] RGB property: table " << tf->GetTableSize() << ", MaximumError "
            << tf->GetMaximumError() << ", random-lookup error " << rgbError << "\n";

  // A change of the property's unit distance reaches the table: at s = 30 the opacity is 0.6.
  property->SetScalarOpacityUnitDistance(0.4);
  ASSERT_TRUE(tf->Update());
  double rgba[4];
  tf->EvaluateExact(30.0, rgba);
  EXPECT_NEAR(rgba[3], 1.0 - std::pow(0.4, 0.8 / 0.4), kDoubleRounding);

  // Component 1 has functions, a unit distance and a range of its own.
  vtkNew<vtkColorTransferFunction> ctf1;
  ctf1->AddRGBPoint(500.0, 1.0, 0.0, 0.0);
  ctf1->AddRGBPoint(900.0, 0.0, 0.0, 1.0);
  vtkNew<vtkPiecewiseFunction> opacity1;
  opacity1->AddPoint(400.0, 0.9);
  opacity1->AddPoint(900.0, 0.05);
  property->IndependentComponentsOn();
  property->SetColor(1, ctf1);
  property->SetScalarOpacity(1, opacity1);
  property->SetScalarOpacityUnitDistance(1, 0.5);
  tf->SetVolumeProperty(property, 1);
  ASSERT_TRUE(tf->Update());
  EXPECT_DOUBLE_EQ(tf->GetTableRange()[0], 400.0);
  EXPECT_DOUBLE_EQ(tf->GetTableRange()[1], 900.0);
  const std::vector<double> scalars1 = RandomScalars(380.0, 920.0, 100000);
  auto rgbColour1 = [&](double s, double rgb[3]) { ctf1->GetColor(s, rgb); };
  EXPECT_LE(WorstExactError(tf, scalars1, rgbColour1, opacity1, 0.8, 0.5), kDoubleRounding);
  EXPECT_LE(LookupError(tf, scalars1), kTolerance + kFloatStorage);
  // Closed form at s = 650: colour (0.625, 0, 0.375), α = 0.9 − 0.85·0.5 = 0.475, α′ for Δs/Δs₀
  // = 0.8/0.5 — the component-0 functions would give something else entirely.
  tf->EvaluateExact(650.0, rgba);
  const double a1 = 1.0 - std::pow(1.0 - 0.475, 1.6);
  EXPECT_NEAR(rgba[0], 0.625 * a1, 1e-12); // 1e-12: the CTF's own double interpolation
  EXPECT_NEAR(rgba[1], 0.0, 1e-12);
  EXPECT_NEAR(rgba[2], 0.375 * a1, 1e-12);
  EXPECT_NEAR(rgba[3], a1, 1e-12);
}

//------------------------------------------------------------------------------
// 3. An HSVA lookup table is copied entry for entry and looked up nearest, exactly as VTK does.
TEST(TransferFunctionAdaptor, LookupTableInput)
{
  vtkNew<vtkLookupTable> lut;
  lut->SetNumberOfColors(100);
  lut->SetTableRange(-2.0, 5.0);
  lut->SetHueRange(0.1, 0.8);
  lut->SetSaturationRange(0.3, 1.0);
  lut->SetValueRange(0.5, 1.0);
  lut->SetAlphaRange(0.05, 0.9);
  lut->Build();

  const double sd = 0.6, unit = 1.5;
  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetLookupTable(lut);
  tf->SetSampleDistance(sd);
  tf->SetUnitDistance(unit);
  ASSERT_TRUE(tf->Update());
  EXPECT_EQ(tf->GetTableSize(), 100);
  EXPECT_FALSE(tf->GetInterpolate());
  EXPECT_EQ(tf->GetTableRange()[0], -2.0);
  EXPECT_EQ(tf->GetTableRange()[1], 5.0);
  EXPECT_EQ(tf->GetMaximumError(), 0.0);

  // Entry i is the LUT's entry i, premultiplied and opacity-corrected.
  const float* table = tf->GetTable();
  for (int i = 0; i < 100; ++i)
  {
    double v[4], expected[4];
    lut->GetTableValue(i, v);
    Premultiplied(v, v[3], sd, unit, expected);
    for (int c = 0; c < 4; ++c)
    {
      EXPECT_NEAR(table[4 * i + c], expected[c], kFloatStorage) << "entry " << i;
    }
  }

  // MapScalar against the LUT's own GetColor/GetOpacity, across and outside the range (clamped).
  std::vector<double> scalars = RandomScalars(-3.0, 6.0, 100000);
  scalars.insert(scalars.end(), { -2.0, 5.0, -1e6, 1e6, -2.0 - 1e-9, 5.0 + 1e-9 });
  for (int k = 0; k < 100; ++k)
  {
    scalars.push_back(-2.0 + 7.0 * (k + 0.5) / 100.0); // cell centres
  }
  double worst = 0.0, where = 0.0;
  for (double s : scalars)
  {
    double rgb[3], expected[4], got[4];
    lut->GetColor(s, rgb);
    Premultiplied(rgb, lut->GetOpacity(s), sd, unit, expected);
    tf->MapScalar(s, got);
    const double d = MaxDiff(got, expected);
    if (d > worst)
    {
      worst = d;
      where = s;
    }
  }
  EXPECT_LE(worst, kFloatStorage) << "worst at s = " << where;
  // Clamping, spelled out: far below is entry 0, far above is entry 99.
  double lo[4], hi[4];
  tf->MapScalar(-1e6, lo);
  tf->MapScalar(1e6, hi);
  for (int c = 0; c < 4; ++c)
  {
    EXPECT_EQ(lo[c], table[c]);
    EXPECT_EQ(hi[c], table[4 * 99 + c]);
  }
}

//------------------------------------------------------------------------------
// 4. t = s·scale + shift puts the range ends where each layout needs them.
TEST(TransferFunctionAdaptor, TextureCoordinateTransform)
{
  // Node layout (functions, linear filtering): r0 → 0.5/n, r1 → (n − 0.5)/n, node i → (i + 0.5)/n.
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(-3.0, 0.0);
  pwf->AddPoint(17.0, 0.8);
  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetFunctions(nullptr, pwf);
  ASSERT_TRUE(tf->Update());
  int n = tf->GetTableSize();
  ASSERT_GT(n, 1);
  double scale, shift;
  tf->GetTextureCoordinateTransform(scale, shift);
  // 1e-14: double rounding of s·scale + shift for |s| ≤ 17, results ≤ 1.
  EXPECT_NEAR(-3.0 * scale + shift, 0.5 / n, 1e-14);
  EXPECT_NEAR(17.0 * scale + shift, (n - 0.5) / n, 1e-14);
  const float* table = tf->GetTable();
  for (int i : { 0, 1, n / 3, n - 2, n - 1 })
  {
    const double s = -3.0 + 20.0 * i / (n - 1.0);
    EXPECT_NEAR(s * scale + shift, (i + 0.5) / n, 1e-14) << "node " << i;
    double rgba[4];
    tf->MapScalar(s, rgba); // a texel centre returns the texel itself
    // 1e-10: the texel position is off the centre by double rounding (~1e-12 texels), times a
    // node-to-node difference ≤ 1; the node value itself is the same float on both sides.
    EXPECT_NEAR(rgba[3], table[4 * i + 3], 1e-10) << "node " << i;
  }

  // Cell layout (lookup table, nearest): r0 → 0, r1 → 1, cell k's centre → (k + 0.5)/n.
  vtkNew<vtkLookupTable> lut;
  lut->SetNumberOfColors(37);
  lut->SetTableRange(4.0, 11.0);
  lut->Build();
  tf->SetLookupTable(lut);
  ASSERT_TRUE(tf->Update());
  n = tf->GetTableSize();
  ASSERT_EQ(n, 37);
  tf->GetTextureCoordinateTransform(scale, shift);
  EXPECT_NEAR(4.0 * scale + shift, 0.0, 1e-14);
  EXPECT_NEAR(11.0 * scale + shift, 1.0, 1e-14);
  for (int k : { 0, 5, 36 })
  {
    EXPECT_NEAR((4.0 + 7.0 * (k + 0.5) / n) * scale + shift, (k + 0.5) / n, 1e-14);
  }
}

//------------------------------------------------------------------------------
// 5. Update() rebuilds exactly once per change, and never without one.
TEST(TransferFunctionAdaptor, RebuildsOnlyOnChange)
{
  auto ctf = MakeColor();
  auto pwf = MakeOpacity();
  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetFunctions(ctf, pwf);
  ASSERT_TRUE(tf->Update());
  ASSERT_TRUE(tf->Update());
  EXPECT_EQ(tf->GetBuildCount(), 1);

  int expected = 1;
  auto step = [&](const char* what)
  {
    SCOPED_TRACE(what);
    ASSERT_TRUE(tf->Update());
    EXPECT_EQ(tf->GetBuildCount(), ++expected);
    ASSERT_TRUE(tf->Update());
    EXPECT_EQ(tf->GetBuildCount(), expected); // no change, no build
  };

  ctf->AddRGBPoint(100.0, 0.5, 0.5, 0.0);
  step("colour function modified");
  double before[4], after[4];
  tf->EvaluateExact(100.0, before);
  pwf->AddPoint(100.0, 0.01);
  step("opacity function modified");
  tf->EvaluateExact(100.0, after);
  EXPECT_NE(before[3], after[3]);
  tf->SetSampleDistance(0.5);
  step("sample distance changed");
  tf->SetSampleDistance(0.5); // the same value again is no change
  ASSERT_TRUE(tf->Update());
  EXPECT_EQ(tf->GetBuildCount(), expected);
  tf->SetUnitDistance(2.0);
  step("unit distance changed");

  vtkNew<vtkVolumeProperty> property;
  property->SetColor(ctf);
  property->SetScalarOpacity(pwf);
  tf->SetVolumeProperty(property);
  step("switched to a volume property");
  property->SetScalarOpacityUnitDistance(3.0);
  step("property modified");
  pwf->AddPoint(30.0, 0.2);
  step("a function held by the property modified");

  vtkNew<vtkLookupTable> lut;
  lut->SetTableRange(0.0, 10.0);
  lut->Build();
  tf->SetLookupTable(lut);
  step("switched to a lookup table");
  // Modified but not rebuilt by the caller: the adaptor must build the LUT itself.
  lut->SetHueRange(0.5, 0.5);
  lut->SetSaturationRange(0.0, 0.0);
  step("lookup table modified");
  double rgba[4];
  tf->MapScalar(3.0, rgba);
  // Saturation 0 gives gray (value 1): every entry white, opacity 1.
  EXPECT_NEAR(rgba[0], 1.0, kFloatStorage);
  EXPECT_NEAR(rgba[1], 1.0, kFloatStorage);
  EXPECT_NEAR(rgba[2], 1.0, kFloatStorage);

  // The functions are no longer inputs: modifying them builds nothing.
  ctf->AddRGBPoint(120.0, 0.1, 0.1, 0.1);
  pwf->AddPoint(120.0, 0.3);
  property->SetScalarOpacityUnitDistance(4.0);
  ASSERT_TRUE(tf->Update());
  EXPECT_EQ(tf->GetBuildCount(), expected);

  tf->SetFunctions(ctf, pwf);
  step("switched back to functions");
  tf->SetTolerance(1e-3);
  step("tolerance changed");
}

//------------------------------------------------------------------------------
// 6. Bad input: Update() fails, reports an error, and keeps the previous table.
TEST(TransferFunctionAdaptor, BadInputKeepsPreviousTable)
{
  {
    SCOPED_TRACE("no input");
    vtkNew<vtkTransferFunctionAdaptor> tf;
    ErrorObserver errors(tf);
    EXPECT_FALSE(tf->Update());
    EXPECT_EQ(errors.Count, 1);
    EXPECT_NE(errors.Message.find("No input"), std::string::npos) << errors.Message;
    EXPECT_EQ(tf->GetTableSize(), 0);
    EXPECT_EQ(tf->GetBuildCount(), 0);
    tf->SetFunctions(nullptr, nullptr); // both null is still no input
    EXPECT_FALSE(tf->Update());
    EXPECT_EQ(errors.Count, 2);
  }

  auto ctf = MakeColor();
  auto pwf = MakeOpacity();
  struct Case
  {
    const char* Name;
    const char* Expect; // a word the message must contain
    std::function<void(vtkTransferFunctionAdaptor*)> Break;
    std::function<void(vtkTransferFunctionAdaptor*)> Repair;
  };
  vtkNew<vtkPiecewiseFunction> emptyOpacity;
  vtkNew<vtkColorTransferFunction> emptyColor;
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(ctf);
  property->SetScalarOpacity(pwf);
  const std::vector<Case> cases = {
    { "SampleDistance 0", "SampleDistance",
      [](vtkTransferFunctionAdaptor* t) { t->SetSampleDistance(0.0); },
      [](vtkTransferFunctionAdaptor* t) { t->SetSampleDistance(1.0); } },
    { "SampleDistance -1", "SampleDistance",
      [](vtkTransferFunctionAdaptor* t) { t->SetSampleDistance(-1.0); },
      [](vtkTransferFunctionAdaptor* t) { t->SetSampleDistance(1.0); } },
    { "SampleDistance NaN", "SampleDistance",
      [](vtkTransferFunctionAdaptor* t) { t->SetSampleDistance(std::nan("")); },
      [](vtkTransferFunctionAdaptor* t) { t->SetSampleDistance(1.0); } },
    { "SampleDistance +inf", "SampleDistance",
      [](vtkTransferFunctionAdaptor* t)
      { t->SetSampleDistance(std::numeric_limits<double>::infinity()); },
      [](vtkTransferFunctionAdaptor* t) { t->SetSampleDistance(1.0); } },
    { "UnitDistance 0", "unit distance",
      [](vtkTransferFunctionAdaptor* t) { t->SetUnitDistance(0.0); },
      [](vtkTransferFunctionAdaptor* t) { t->SetUnitDistance(1.0); } },
    { "property ScalarOpacityUnitDistance 0", "unit distance",
      [&](vtkTransferFunctionAdaptor* t)
      {
        property->SetScalarOpacityUnitDistance(0.0);
        t->SetVolumeProperty(property);
      },
      [&](vtkTransferFunctionAdaptor* t)
      {
        property->SetScalarOpacityUnitDistance(1.0);
        t->SetFunctions(ctf, pwf);
      } },
    { "empty functions, no ScalarRange", "range",
      [&](vtkTransferFunctionAdaptor* t) { t->SetFunctions(emptyColor, emptyOpacity); },
      [&](vtkTransferFunctionAdaptor* t) { t->SetFunctions(ctf, pwf); } },
    { "no input after a good build", "No input",
      [](vtkTransferFunctionAdaptor* t) { t->SetFunctions(nullptr, nullptr); },
      [&](vtkTransferFunctionAdaptor* t) { t->SetFunctions(ctf, pwf); } },
  };

  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.Name);
    vtkNew<vtkTransferFunctionAdaptor> tf;
    tf->SetFunctions(ctf, pwf);
    tf->SetSampleDistance(1.0);
    ASSERT_TRUE(tf->Update());
    const std::vector<float> good = TableCopy(tf);
    const double range[2] = { tf->GetTableRange()[0], tf->GetTableRange()[1] };
    const double maxError = tf->GetMaximumError();
    double scale, shift;
    tf->GetTextureCoordinateTransform(scale, shift);

    ErrorObserver errors(tf);
    c.Break(tf);
    EXPECT_FALSE(tf->Update());
    EXPECT_EQ(errors.Count, 1);
    EXPECT_NE(errors.Message.find(c.Expect), std::string::npos) << errors.Message;
    // The failure is not cached as success: a second Update() fails again.
    EXPECT_FALSE(tf->Update());
    EXPECT_EQ(errors.Count, 2);
    // The previous table, bit for bit, with its range, layout, error and transform.
    EXPECT_EQ(TableCopy(tf), good);
    EXPECT_EQ(tf->GetTableRange()[0], range[0]);
    EXPECT_EQ(tf->GetTableRange()[1], range[1]);
    EXPECT_TRUE(tf->GetInterpolate());
    EXPECT_EQ(tf->GetMaximumError(), maxError);
    EXPECT_EQ(tf->GetBuildCount(), 1);
    double scale2, shift2;
    tf->GetTextureCoordinateTransform(scale2, shift2);
    EXPECT_EQ(scale2, scale);
    EXPECT_EQ(shift2, shift);

    c.Repair(tf);
    EXPECT_TRUE(tf->Update());
    EXPECT_EQ(errors.Count, 2);
    EXPECT_EQ(tf->GetBuildCount(), 2);
  }

  // The same reports reach VTK's output window when nobody observes the adaptor.
  lamina_test::CaptureVTKOutput capture;
  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetFunctions(ctf, pwf);
  tf->SetSampleDistance(-2.0);
  EXPECT_FALSE(tf->Update());
  EXPECT_NE(capture.Text().find("SampleDistance -2"), std::string::npos) << capture.Text();
}

//------------------------------------------------------------------------------
// 7. The table size adapts to the functions.
TEST(TransferFunctionAdaptor, TableSizeAdapts)
{
  // A linear ramp is represented exactly by linear interpolation: the minimum 256 entries.
  vtkNew<vtkPiecewiseFunction> ramp;
  ramp->AddPoint(0.0, 0.0);
  ramp->AddPoint(1.0, 1.0);
  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetFunctions(nullptr, ramp);
  ASSERT_TRUE(tf->Update());
  EXPECT_EQ(tf->GetTableSize(), 256);
  EXPECT_LE(tf->GetMaximumError(), kFloatStorage); // only float storage remains
  const int rampSize = tf->GetTableSize();
  std::cout << "[ measured ] linear ramp: table " << rampSize << ", MaximumError "
            << tf->GetMaximumError() << "\n";

  // A narrow smooth bump (C1: sharpness 0.5 flattens every node), 0 → 1 → 0 over 10 % of the
  // range: continuous, but far from linear within a 256-entry table interval.
  vtkNew<vtkPiecewiseFunction> bump;
  bump->AddPoint(0.0, 0.0);
  bump->AddPoint(0.45, 0.0, 0.5, 0.5);
  bump->AddPoint(0.5, 1.0, 0.5, 0.5);
  bump->AddPoint(0.55, 0.0, 0.5, 0.5);
  bump->AddPoint(1.0, 0.0);
  tf->SetFunctions(nullptr, bump);
  ASSERT_TRUE(tf->Update());
  const int bumpSize = tf->GetTableSize();
  EXPECT_GT(bumpSize, rampSize);
  EXPECT_LT(bumpSize, tf->GetMaximumTableSize());
  EXPECT_EQ(bumpSize & (bumpSize - 1), 0) << "a power of two";
  EXPECT_LE(tf->GetMaximumError(), kTolerance);
  const double bumpDense = LookupError(tf, DenseScalars(tf, Nodes(nullptr, bump), 16, 100000));
  EXPECT_LE(bumpDense, kTolerance + kFloatStorage);
  std::cout << "[ measured ] smooth bump: table " << bumpSize << ", MaximumError "
            << tf->GetMaximumError() << ", dense error " << bumpDense << "\n";
  // The smallest such size: half of it does not reach the tolerance.
  {
    vtkNew<vtkTransferFunctionAdaptor> smaller;
    smaller->SetFunctions(nullptr, bump);
    smaller->SetMaximumTableSize(bumpSize / 2);
    ASSERT_TRUE(smaller->Update());
    EXPECT_EQ(smaller->GetTableSize(), bumpSize / 2);
    EXPECT_GT(smaller->GetMaximumError(), kTolerance);
  }

  // A jump cannot be reached by any table: the maximum size, and an honest error. With n even
  // the jump sits at the centre of the middle interval, where the interpolated table is 0.5 and
  // the function 0 or 1: the error is 0.5 (less the cliff's width times n). Two jumps: a linear
  // cliff 2e-12 wide at 0.5 (in every VTK), and a node of sharpness 1, which VTK 9.1 and 9.2 make
  // a step from 0 to 1 at its midpoint 0.5. VTK 9.3's vtkPiecewiseFunction::GetTable lost the
  // `continue` after its step, so its sharpness 1 is the smooth curve of its other sharpnesses
  // (the compressed Hermite curve, here s^11 steep): there the adaptor must meet its tolerance.
  vtkNew<vtkPiecewiseFunction> cliff;
  cliff->AddPoint(0.0, 0.0);
  cliff->AddPoint(0.5 - 1e-12, 0.0);
  cliff->AddPoint(0.5 + 1e-12, 1.0);
  cliff->AddPoint(1.0, 1.0);
  vtkNew<vtkPiecewiseFunction> step;
  step->AddPoint(0.0, 0.0, 0.5, 1.0);
  step->AddPoint(1.0, 1.0);
  const bool sharpnessStep = step->GetValue(0.499) == 0.0 && step->GetValue(0.501) == 1.0;
  for (vtkPiecewiseFunction* jumpFunction : { cliff.GetPointer(), step.GetPointer() })
  {
    const bool isStep = jumpFunction == cliff.GetPointer() || sharpnessStep;
    const std::string what = jumpFunction == cliff.GetPointer() ? "cliff" : "sharpness 1";
    for (int maxSize : { 16384, 1024 })
    {
      SCOPED_TRACE(what + ", MaximumTableSize " + std::to_string(maxSize));
      vtkNew<vtkTransferFunctionAdaptor> jump;
      jump->SetFunctions(nullptr, jumpFunction);
      jump->SetMaximumTableSize(maxSize);
      ASSERT_TRUE(jump->Update());
      // What a user measures never exceeds what the adaptor reported.
      const double found =
        LookupError(jump, DenseScalars(jump, Nodes(nullptr, jumpFunction), 16, 100000));
      EXPECT_LE(found, jump->GetMaximumError() + kFloatStorage);
      if (isStep)
      {
        EXPECT_EQ(jump->GetTableSize(), maxSize);
        EXPECT_GT(jump->GetMaximumError(), kTolerance);
        EXPECT_NEAR(jump->GetMaximumError(), 0.5, kFloatStorage);
      }
      else
      {
        EXPECT_LE(jump->GetMaximumError(), kTolerance);
        EXPECT_LE(found, kTolerance + kFloatStorage);
      }
      std::cout << "[ measured ] " << what << (isStep ? " (a step)" : " (this VTK: a smooth curve)")
                << ": table " << jump->GetTableSize() << ", MaximumError "
                << jump->GetMaximumError() << ", dense error " << found << "\n";
    }
  }
}

//------------------------------------------------------------------------------
// The reported MaximumError is honest and the tolerance is really met, also where a
// piecewise-linear function has a kink inside a table interval (the point where linear
// interpolation of the table is worst, which need not be at 1/4, 1/2 or 3/4 of the interval).
TEST(TransferFunctionAdaptor, MaximumErrorIsNotUnderreported)
{
  // Closed form. White, Δs = Δs₀ (rgba = α everywhere), range [0, 1]: α = 0.2 up to the kink
  // x_k, then rising with slope m = 0.1377. For a table of n nodes (spacing h = 1/(n − 1)) with
  // the kink at fraction f of an interval, the interpolation error peaks at the kink:
  //   e = m·h·f·(1 − f).
  // x_k = (100 + 1/3)/255 puts the kink at f = 1/3 of interval 100 of the 256-entry table:
  //   e(256) = (2/9)·m/255 = 1.200e-4 > 1e-4, whereas at 1/4, 1/2, 3/4 of that interval the
  //   error is only m/(6·255) = 0.900e-4.
  // With 512 entries the kink is at f = frac(x_k·511) = 0.0627: e(512) = 1.58e-5 ≤ 1e-4.
  // So the smallest power of two meeting the tolerance is 512.
  const double m = 0.1377;
  const double xk = (100.0 + 1.0 / 3.0) / 255.0;
  vtkNew<vtkPiecewiseFunction> kink;
  kink->AddPoint(0.0, 0.2);
  kink->AddPoint(xk, 0.2);
  kink->AddPoint(1.0, 0.2 + m * (1.0 - xk));
  const double e256 = (2.0 / 9.0) * m / 255.0;
  const double f512 = xk * 511.0 - std::floor(xk * 511.0);
  const double e512 = m / 511.0 * f512 * (1.0 - f512);
  ASSERT_GT(e256, kTolerance); // the construction itself
  ASSERT_LT(e512, kTolerance);

  {
    // The 256-entry table, forced: its lookup at the kink deviates by exactly e(256). This checks
    // the closed form against the adaptor's own interpolation, and that what it reports is
    // at least what a lookup finds.
    vtkNew<vtkTransferFunctionAdaptor> tf;
    tf->SetFunctions(nullptr, kink);
    tf->SetMaximumTableSize(256);
    ASSERT_TRUE(tf->Update());
    ASSERT_EQ(tf->GetTableSize(), 256);
    double table[4], exact[4];
    tf->MapScalar(xk, table);
    tf->EvaluateExact(xk, exact);
    // 3e-8: float storage of the two nodes (values ≈ 0.2, 2^-24·0.2 ≈ 1.2e-8 each).
    EXPECT_NEAR(std::fabs(exact[3] - table[3]), e256, 3e-8);
    std::cout << "[ measured ] kink, 256 entries: error at the kink "
              << std::fabs(exact[3] - table[3]) << " (closed form " << e256 << "), MaximumError "
              << tf->GetMaximumError() << "\n";
    EXPECT_GE(tf->GetMaximumError() + kFloatStorage, e256) << "the error is underreported";
  }

  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetFunctions(nullptr, kink);
  ASSERT_TRUE(tf->Update());
  std::cout << "[ measured ] kink, adaptive: table " << tf->GetTableSize() << ", MaximumError "
            << tf->GetMaximumError() << " (closed form at 256: " << e256 << ", at 512: " << e512
            << ")\n";
  EXPECT_EQ(tf->GetTableSize(), 512) << "256 entries deviate by " << e256 << " at s = " << xk;
  const double found = LookupError(tf, DenseScalars(tf, Nodes(nullptr, kink), 16, 100000));
  EXPECT_LE(found, kTolerance + kFloatStorage);
  EXPECT_LE(found, tf->GetMaximumError() + kFloatStorage);

  // The same on the multi-node functions of the accuracy test: nothing a lookup finds (dense
  // probes and the function nodes) exceeds the reported error.
  auto ctf = MakeColor();
  auto pwf = MakeOpacity();
  for (double sd : { 0.25, 1.0, 3.7 })
  {
    SCOPED_TRACE("sample distance " + std::to_string(sd));
    vtkNew<vtkTransferFunctionAdaptor> multi;
    multi->SetFunctions(ctf, pwf);
    multi->SetSampleDistance(sd);
    ASSERT_TRUE(multi->Update());
    double where = 0.0;
    const double dense =
      LookupError(multi, DenseScalars(multi, Nodes(ctf, pwf), 16, 100000), &where);
    EXPECT_LE(dense, multi->GetMaximumError() + kFloatStorage) << "worst at s = " << where;
  }
}

//==============================================================================
// A segment's emission-absorption integral computed here, independently of the adaptor: VTK's
// own functions (vtkColorTransferFunction::GetColor, vtkPiecewiseFunction::GetValue) at the
// midpoints of `steps` equal pieces along which the scalar runs linearly from `front` to `back`,
// the extinction of a piece tau = -ln(1 - alpha_TF) / unit distance, composited front to back
// in premultiplied colour.
void SegmentByQuadrature(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity,
  double unit, double front, double back, double length, int steps, double rgba[4])
{
  double c[3] = { 0, 0, 0 }, transmittance = 1.0;
  const double dl = length / steps;
  for (int m = 0; m < steps; ++m)
  {
    const double s = front + (back - front) * (m + 0.5) / steps;
    const double alphaTF = std::min(std::max(opacity->GetValue(s), 0.0), 1.0);
    const double tau = alphaTF >= 1.0 ? 1e300 : -std::log1p(-alphaTF) / unit;
    const double a = -std::expm1(-tau * dl);
    double rgb[3];
    color->GetColor(s, rgb);
    for (int k = 0; k < 3; ++k)
    {
      c[k] += transmittance * a * rgb[k];
    }
    transmittance *= 1.0 - a;
  }
  for (int k = 0; k < 3; ++k)
  {
    rgba[k] = c[k];
  }
  rgba[3] = 1.0 - transmittance;
}

//==============================================================================
// Pre-integration. Closed forms: a constant scalar gives the opacity-corrected sample; a constant
// colour with an extinction linear in the scalar gives alpha = 1 - exp(-L (tau_f + tau_b) / 2)
// for every segment (the scalar runs linearly, so the extinction does); and every entry against a
// 20000-piece midpoint integral of the functions themselves.
TEST(TransferFunctionAdaptor, PreIntegratedTableMatchesTheSegmentIntegral)
{
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  // A colour ramp and a narrow opacity peak (the case pre-integration is for).
  color->AddRGBPoint(0.0, 0.1, 0.2, 1.0);
  color->AddRGBPoint(0.5, 1.0, 1.0, 0.2);
  color->AddRGBPoint(1.0, 1.0, 0.1, 0.1);
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(0.48, 0.0);
  opacity->AddPoint(0.5, 0.9);
  opacity->AddPoint(0.52, 0.0);
  opacity->AddPoint(1.0, 0.05);
  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetFunctions(color, opacity);
  tf->SetUnitDistance(0.5);
  tf->SetPreIntegrationTableSize(64);
  EXPECT_EQ(tf->GetPreIntegratedTableSize(), 0);
  for (const double length : { 0.25, 1.0, 4.0 })
  {
    tf->SetSampleDistance(length);
    tf->PreIntegrationOn();
    ASSERT_TRUE(tf->Update());
    const int n = tf->GetPreIntegratedTableSize();
    ASSERT_EQ(n, 64);
    double worst = 0.0, worstIndependent = 0.0, largestAlpha = 0.0;
    for (int j = 0; j < n; j += 3)
    {
      for (int i = 0; i < n; i += 5)
      {
        const double sf = i / (n - 1.0), sb = j / (n - 1.0);
        double exact[4], independent[4];
        tf->EvaluateSegmentExact(sf, sb, length, 20000, exact);
        SegmentByQuadrature(color, opacity, 0.5, sf, sb, length, 20000, independent);
        const float* t = tf->GetPreIntegratedTable() + 4 * (j * n + i);
        for (int c = 0; c < 4; ++c)
        {
          worst = std::max(worst, std::abs(t[c] - exact[c]));
          worstIndependent = std::max(worstIndependent, std::abs(t[c] - independent[c]));
          // The adaptor's own integral of the functions agrees with the one written here.
          EXPECT_NEAR(exact[c], independent[c], 1e-7) << sf << " -> " << sb << ", " << c;
        }
        largestAlpha = std::max(largestAlpha, exact[3]);
        if (i == j)
        {
          // A constant scalar: the opacity-corrected sample, exactly.
          double sample[4];
          tf->EvaluateExact(sf, sample);
          for (int c = 0; c < 4; ++c)
          {
            EXPECT_NEAR(t[c], sample[c], 1e-6) << "diagonal entry " << i << ", component " << c;
          }
        }
      }
    }
    std::cout << "L = " << length << ": largest entry error " << worst << " (against the "
              << "independent quadrature " << worstIndependent << "; largest alpha " << largestAlpha
              << ")\n";
    EXPECT_GT(largestAlpha, 0.25) << "the peak must make some segments opaque-ish";
    // Measured 2.65e-4 (L = 0.25), 4.20e-4 (1), 4.28e-4 (4): the table's 8 midpoint pieces per
    // node interval across the narrow peak. 1.2x each (CPU double arithmetic: any machine).
    const double measured = length == 0.25 ? 2.647e-4 : (length == 1.0 ? 4.204e-4 : 4.280e-4);
    EXPECT_LE(worst, 1.2 * measured) << "segment length " << length;
    EXPECT_LE(worstIndependent, 1.2 * measured) << "segment length " << length;
  }
}

TEST(TransferFunctionAdaptor, PreIntegratedLinearExtinctionIsExact)
{
  // Constant colour, extinction tau(s) = 2 s (alpha_TF = 1 - exp(-2 s) per unit distance 1):
  // a segment from s_f to s_b of length L has alpha = 1 - exp(-L (s_f + s_b)), colour c alpha.
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.3, 0.6, 0.9);
  color->AddRGBPoint(1.0, 0.3, 0.6, 0.9);
  vtkNew<vtkPiecewiseFunction> opacity;
  const int nodes = 257;
  for (int i = 0; i < nodes; ++i)
  {
    const double s = i / (nodes - 1.0);
    opacity->AddPoint(s, 1.0 - std::exp(-2.0 * s));
  }
  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetFunctions(color, opacity);
  tf->SetSampleDistance(1.5);
  tf->PreIntegrationOn();
  tf->SetPreIntegrationTableSize(33);
  ASSERT_TRUE(tf->Update());
  const int n = tf->GetPreIntegratedTableSize();
  double worst = 0.0;
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      const double sf = i / (n - 1.0), sb = j / (n - 1.0);
      const double alpha = 1.0 - std::exp(-1.5 * (sf + sb));
      const float* t = tf->GetPreIntegratedTable() + 4 * (j * n + i);
      worst = std::max(worst, std::abs(t[3] - alpha));
      worst = std::max(worst, std::abs(t[0] - 0.3 * alpha));
      worst = std::max(worst, std::abs(t[2] - 0.9 * alpha));
    }
  }
  std::cout << "linear extinction: largest error " << worst << "\n";
  // The opacity function is piecewise linear between 257 nodes of 1 - exp(-2s): its own
  // deviation from the exponential, not the table's, dominates (measured 8.19e-6).
  EXPECT_LE(worst, 1e-5);
  // Looked up between nodes (bilinear, as the GPU does).
  double rgba[4];
  tf->MapSegment(0.3, 0.71, rgba);
  EXPECT_NEAR(rgba[3], 1.0 - std::exp(-1.5 * (0.3 + 0.71)), 2e-4);
}

TEST(TransferFunctionAdaptor, PreIntegratedTableRebuildsOnlyOnChange)
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 1.0, 0.0, 0.0);
  color->AddRGBPoint(1.0, 0.0, 0.0, 1.0);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(1.0, 0.5);
  vtkNew<vtkTransferFunctionAdaptor> tf;
  tf->SetFunctions(color, opacity);
  tf->PreIntegrationOn();
  ASSERT_TRUE(tf->Update());
  const int builds = tf->GetBuildCount();
  const std::vector<float> first(
    tf->GetPreIntegratedTable(), tf->GetPreIntegratedTable() + 4 * 256 * 256);
  ASSERT_TRUE(tf->Update());
  EXPECT_EQ(tf->GetBuildCount(), builds) << "nothing changed";
  tf->SetSampleDistance(2.0);
  ASSERT_TRUE(tf->Update());
  EXPECT_EQ(tf->GetBuildCount(), builds + 1) << "the segment length changed";
  EXPECT_GT(
    tf->GetPreIntegratedTable()[4 * (255 * 256 + 255) + 3], first[4 * (255 * 256 + 255) + 3]);
  opacity->AddPoint(0.5, 0.9);
  ASSERT_TRUE(tf->Update());
  EXPECT_EQ(tf->GetBuildCount(), builds + 2) << "the opacity changed";
  tf->PreIntegrationOff();
  ASSERT_TRUE(tf->Update());
  EXPECT_EQ(tf->GetPreIntegratedTableSize(), 0);
}

//------------------------------------------------------------------------------
// vtkLabelMapTransferTable: one row per label up to the largest with functions of its own, each
// row the label's functions (the property's where it has none) mixed with the property's by the
// blend factor, VTK's way (the base colour black where its opacity is 0), at nodes spanning the
// range; the node count a 1D table of the most demanding row's functions would need; rebuilt
// only on change; an error without a property.
TEST(LabelMapTransferTable, RowsHoldEachLabelsFunctions)
{
  vtkNew<vtkVolumeProperty> prop;
  vtkNew<vtkColorTransferFunction> c0, c2;
  vtkNew<vtkPiecewiseFunction> o0, o3;
  c0->AddRGBPoint(0.0, 0.1, 0.2, 0.9);
  c0->AddRGBPoint(100.0, 0.9, 0.8, 0.1);
  o0->AddPoint(0.0, 0.0);
  o0->AddPoint(40.0, 0.0);
  o0->AddPoint(100.0, 0.6);
  c2->AddRGBPoint(0.0, 1.0, 0.0, 0.0);
  c2->AddRGBPoint(100.0, 0.0, 1.0, 0.0);
  for (int i = 0; i <= 64; ++i) // wiggly: needs more nodes than the base functions
  {
    o3->AddPoint(100.0 * i / 64.0, i % 2 ? 0.9 : 0.1);
  }
  prop->SetColor(c0);
  prop->SetScalarOpacity(o0);
  prop->SetLabelColor(2, c2);
  prop->SetLabelScalarOpacity(3, o3);
  vtkNew<vtkLabelMapTransferTable> table;
  {
    lamina_test::ErrorObserver obs(table);
    EXPECT_FALSE(table->Update());
    EXPECT_NE(obs.Message.find("No VolumeProperty"), std::string::npos) << obs.Message;
  }
  table->SetVolumeProperty(prop);
  table->SetScalarRange(0.0, 100.0);
  for (double f : { 1.0, 0.3 })
  {
    table->SetBlendFactor(f);
    ASSERT_TRUE(table->Update());
    EXPECT_EQ(table->GetNumberOfRows(), 4);
    const int n = table->GetTableSize();
    vtkNew<vtkTransferFunctionAdaptor> own;
    own->SetFunctions(c0, o3);
    own->SetScalarRange(0.0, 100.0);
    ASSERT_TRUE(own->Update());
    EXPECT_EQ(n, own->GetTableSize()); // label 3's functions set the node count
    double worst = 0.0;
    for (int l = 0; l < 4; ++l)
    {
      for (int i = 0; i < n; ++i)
      {
        const double s = 100.0 * i / (n - 1.0);
        double a0 = o0->GetValue(s), cb[3], cl[3];
        c0->GetColor(s, cb);
        double a = a0, c[3] = { cb[0], cb[1], cb[2] };
        if (l >= 2)
        {
          const double al = l == 3 ? o3->GetValue(s) : a0;
          (l == 2 ? c2.GetPointer() : c0.GetPointer())->GetColor(s, cl);
          a = (1.0 - f) * a0 + f * al;
          for (int k = 0; k < 3; ++k)
          {
            c[k] = (a0 > 0.0 ? 1.0 - f : 0.0) * cb[k] + f * cl[k];
          }
        }
        const float* e = table->GetTable() + 4 * (static_cast<size_t>(l) * n + i);
        double exact[4];
        table->EvaluateExact(l, s, exact);
        for (int k = 0; k < 4; ++k)
        {
          const double want = k < 3 ? c[k] * a : a;
          worst = std::max({ worst, std::abs(e[k] - want), std::abs(exact[k] - want) });
        }
      }
    }
    EXPECT_LT(worst, 1e-6) << "blend factor " << f;
    double scale, shift;
    table->GetTextureCoordinateTransform(scale, shift);
    EXPECT_NEAR(0.0 * scale + shift, 0.5 / n, 1e-12);
    EXPECT_NEAR(100.0 * scale + shift, 1.0 - 0.5 / n, 1e-12);
  }
  const int builds = table->GetBuildCount();
  ASSERT_TRUE(table->Update());
  EXPECT_EQ(table->GetBuildCount(), builds); // nothing changed
  o3->AddPoint(50.0, 0.5);
  ASSERT_TRUE(table->Update());
  EXPECT_EQ(table->GetBuildCount(), builds + 1); // a label's function changed
}
