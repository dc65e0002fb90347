// vtkScalarTextureEncoder: every scalar type decodes back to its value through
// value = texel * scale + shift, as a GPU sampler returns texels.
#include "vtkScalarTextureEncoder.h"

#include "vtkCharArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkLongLongArray.h"
#include "vtkNew.h"
#include "vtkShortArray.h"
#include "vtkSignedCharArray.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedIntArray.h"
#include "vtkUnsignedShortArray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace
{
// The texel as the GPU sees it: normalized for UNORM formats, the float itself otherwise.
double Texel(const vtkScalarTextureEncoder* e, vtkIdType i)
{
  const auto& t = e->GetTexels();
  switch (e->GetFormat())
  {
    case vtkScalarTextureEncoder::UNORM8:
      return t[static_cast<size_t>(i)] / 255.0;
    case vtkScalarTextureEncoder::UNORM16:
    {
      std::uint16_t v;
      std::memcpy(&v, &t[2 * static_cast<size_t>(i)], 2);
      return v / 65535.0;
    }
    default:
    {
      float v;
      std::memcpy(&v, &t[4 * static_cast<size_t>(i)], 4);
      return v;
    }
  }
}

template <typename ArrayT>
void CheckRoundTrip(const std::vector<double>& values, int format, double tolerance)
{
  vtkNew<ArrayT> a;
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (size_t i = 0; i < values.size(); ++i)
  {
    a->SetTuple1(static_cast<vtkIdType>(i), values[i]);
  }
  vtkNew<vtkScalarTextureEncoder> e;
  ASSERT_TRUE(e->Encode(a));
  EXPECT_EQ(e->GetFormat(), format) << a->GetDataTypeAsString();
  for (size_t i = 0; i < values.size(); ++i)
  {
    const double decoded = Texel(e, static_cast<vtkIdType>(i)) * e->GetValueScale() + e->GetValueShift();
    EXPECT_NEAR(decoded, a->GetTuple1(static_cast<vtkIdType>(i)), tolerance)
      << a->GetDataTypeAsString() << " value " << i;
  }
}
}

TEST(ScalarTextureEncoder, EightAndSixteenBitStayExactIntegers)
{
  // Integer texels decode exactly, up to the double rounding of texel/255 * 255 (1e-12).
  CheckRoundTrip<vtkUnsignedCharArray>({ 0, 1, 17, 128, 254, 255 }, vtkScalarTextureEncoder::UNORM8, 1e-9);
  CheckRoundTrip<vtkSignedCharArray>({ -128, -1, 0, 1, 127 }, vtkScalarTextureEncoder::UNORM8, 1e-9);
  CheckRoundTrip<vtkUnsignedShortArray>({ 0, 1, 1000, 65534, 65535 }, vtkScalarTextureEncoder::UNORM16, 1e-9);
  CheckRoundTrip<vtkShortArray>({ -32768, -5, 0, 7, 32767 }, vtkScalarTextureEncoder::UNORM16, 1e-9);
}

TEST(ScalarTextureEncoder, WideTypesKeepTheirStructureInFloat)
{
  // Float texels in [0,1] carry 24 bits: relative to the range width, 6e-8.
  CheckRoundTrip<vtkIntArray>({ -2000000000, 0, 12345, 2000000000 }, vtkScalarTextureEncoder::FLOAT32, 4e9 * 6e-8);
  CheckRoundTrip<vtkUnsignedIntArray>({ 0, 7, 4000000000.0 }, vtkScalarTextureEncoder::FLOAT32, 4e9 * 6e-8);
  CheckRoundTrip<vtkLongLongArray>({ -5, 3, 11 }, vtkScalarTextureEncoder::FLOAT32, 16 * 6e-8);
  CheckRoundTrip<vtkFloatArray>({ -1.5, 0.25, 3.0 }, vtkScalarTextureEncoder::FLOAT32, 4.5 * 6e-8);
  // 1e9 + [0, 1e-3]: a cast to float would make every value 1e9; shifted, they stay apart.
  CheckRoundTrip<vtkDoubleArray>({ 1e9, 1e9 + 2.5e-4, 1e9 + 5e-4, 1e9 + 1e-3 },
    vtkScalarTextureEncoder::FLOAT32, 1e-3 * 6e-8 + 1e-7 /* double rounding of 1e9 + x */);
}

TEST(ScalarTextureEncoder, NonFiniteValuesBecomeNaNTexels)
{
  vtkNew<vtkDoubleArray> a;
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : { 1.0, std::nan(""), inf, -inf, 3.0 })
  {
    a->InsertNextValue(v);
  }
  vtkNew<vtkScalarTextureEncoder> e;
  ASSERT_TRUE(e->Encode(a));
  EXPECT_EQ(e->GetNumberOfNonFinite(), 3);
  EXPECT_EQ(e->GetFiniteRange()[0], 1.0);
  EXPECT_EQ(e->GetFiniteRange()[1], 3.0);
  EXPECT_TRUE(std::isnan(Texel(e, 1)));
  EXPECT_TRUE(std::isnan(Texel(e, 2)));
  EXPECT_TRUE(std::isnan(Texel(e, 3)));
  EXPECT_DOUBLE_EQ(Texel(e, 0) * e->GetValueScale() + e->GetValueShift(), 1.0);

  // All NaN: zeros' scale is 1, every texel NaN, nothing finite.
  vtkNew<vtkFloatArray> allNaN;
  allNaN->InsertNextValue(std::nanf(""));
  allNaN->InsertNextValue(std::nanf(""));
  ASSERT_TRUE(e->Encode(allNaN));
  EXPECT_EQ(e->GetNumberOfNonFinite(), 2);
  EXPECT_EQ(e->GetValueScale(), 1.0);
}

TEST(ScalarTextureEncoder, ComponentsAndBadInput)
{
  vtkNew<vtkFloatArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->InsertNextTuple3(1, 10, 100);
  rgb->InsertNextTuple3(2, 20, 200);
  vtkNew<vtkScalarTextureEncoder> e;
  ASSERT_TRUE(e->Encode(rgb, 2));
  EXPECT_DOUBLE_EQ(e->GetFiniteRange()[0], 100.0);
  EXPECT_DOUBLE_EQ(e->GetFiniteRange()[1], 200.0);
  vtkObject::GlobalWarningDisplayOff(); // the errors below are expected
  EXPECT_FALSE(e->Encode(rgb, 3));
  EXPECT_FALSE(e->Encode(nullptr));
  vtkNew<vtkFloatArray> empty;
  EXPECT_FALSE(e->Encode(empty));
  vtkObject::GlobalWarningDisplayOn();
  // A failed call keeps the last good result.
  EXPECT_DOUBLE_EQ(e->GetFiniteRange()[1], 200.0);
}
