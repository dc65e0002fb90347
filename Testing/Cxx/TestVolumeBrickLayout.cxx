// vtkVolumeBrickLayout: exact block and brick boxes, block ranges against a brute-force scan
// of the texels each block's samples interpolate (point and cell data, non-finite values), and
// regions that cover exactly the visible blocks, stay inside their bricks and come back to front
// along every ray.
#include "vtkVolumeBrickLayout.h"

#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkUnsignedShortArray.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace
{
using Box = vtkVolumeBrickLayout::Box;
using Region = vtkVolumeBrickLayout::Region;

long long Volume(const Box& b)
{
  return static_cast<long long>(b.Hi[0] - b.Lo[0]) * (b.Hi[1] - b.Lo[1]) * (b.Hi[2] - b.Lo[2]);
}

bool Inside(const Box& inner, const Box& outer)
{
  for (int a = 0; a < 3; ++a)
  {
    if (inner.Lo[a] < outer.Lo[a] || inner.Hi[a] > outer.Hi[a])
    {
      return false;
    }
  }
  return true;
}

// The ray parameter where the ray (t >= 0) enters box b, or NaN where it misses (slab method).
double Entry(const Box& b, const double o[3], const double d[3])
{
  double t0 = -1e300, t1 = 1e300;
  for (int a = 0; a < 3; ++a)
  {
    if (std::abs(d[a]) < 1e-15)
    {
      if (o[a] < b.Lo[a] || o[a] > b.Hi[a])
      {
        return std::nan("");
      }
      continue;
    }
    double ta = (b.Lo[a] - o[a]) / d[a], tb = (b.Hi[a] - o[a]) / d[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  // Only what lies ahead of the ray's origin (the eye) counts.
  return t0 + 1e-9 < t1 && t1 > 1e-9 ? std::max(t0, 0.0) : std::nan("");
}
}

TEST(VolumeBrickLayout, BoxesAndTexels)
{
  vtkNew<vtkVolumeBrickLayout> layout;
  const int points[3] = { 17, 9, 5 };
  const int brick[3] = { 8, 8, 8 };
  ASSERT_TRUE(layout->Configure(points, false, 4, brick));
  EXPECT_EQ(layout->GetBlocks()[0], 4);
  EXPECT_EQ(layout->GetBlocks()[1], 2);
  EXPECT_EQ(layout->GetBlocks()[2], 1);
  EXPECT_EQ(layout->GetBricks()[0], 2);
  EXPECT_EQ(layout->GetBricks()[1], 1);
  EXPECT_EQ(layout->GetBricks()[2], 1);
  Box b = layout->GetBlockBox(1 + 4 * 1); // block (1, 1, 0)
  EXPECT_EQ(b.Lo[0], 4);
  EXPECT_EQ(b.Hi[0], 8);
  EXPECT_EQ(b.Lo[1], 4);
  EXPECT_EQ(b.Hi[1], 8);
  EXPECT_EQ(b.Lo[2], 0);
  EXPECT_EQ(b.Hi[2], 4);
  b = layout->GetBrickBox(1);
  EXPECT_EQ(b.Lo[0], 8);
  EXPECT_EQ(b.Hi[0], 16);
  int first[3], last[3];
  layout->GetBrickTexels(1, 1, first, last);
  EXPECT_EQ(first[0], 7);
  EXPECT_EQ(last[0], 16);
  EXPECT_EQ(first[1], 0);
  EXPECT_EQ(last[1], 8);
  layout->GetBrickTexels(0, 0, first, last);
  EXPECT_EQ(first[0], 0);
  EXPECT_EQ(last[0], 8);
  // Cell data: 16 cells along x; a block's samples reach one cell before its box.
  ASSERT_TRUE(layout->Configure(points, true, 4, brick));
  layout->GetBrickTexels(1, 0, first, last);
  EXPECT_EQ(first[0], 7);
  EXPECT_EQ(last[0], 15);
  layout->GetBrickTexels(1, 1, first, last);
  EXPECT_EQ(first[0], 6);
  EXPECT_EQ(last[0], 15);
  // A flat axis has one block of width 0; bad arguments are refused.
  const int flat[3] = { 10, 10, 1 };
  ASSERT_TRUE(layout->Configure(flat, false, 4, brick));
  EXPECT_EQ(layout->GetBlocks()[2], 1);
  EXPECT_EQ(layout->GetBlockBox(0).Hi[2], 0);
  const int zero[3] = { 0, 8, 8 };
  EXPECT_FALSE(layout->Configure(zero, false, 4, brick));
  EXPECT_FALSE(layout->Configure(points, false, 0, brick));
  EXPECT_FALSE(layout->Configure(flat, true, 4, brick)); // cell data needs two points
}

TEST(VolumeBrickLayout, RangesMatchABruteForceScan)
{
  for (bool cellData : { false, true })
  {
    const int points[3] = { 23, 14, 9 };
    int texels[3];
    for (int a = 0; a < 3; ++a)
    {
      texels[a] = cellData ? points[a] - 1 : points[a];
    }
    vtkNew<vtkFloatArray> values;
    values->SetNumberOfComponents(2);
    values->SetNumberOfTuples(static_cast<vtkIdType>(texels[0]) * texels[1] * texels[2]);
    std::mt19937 random(7);
    std::uniform_real_distribution<float> uniform(-5.0f, 5.0f);
    for (vtkIdType t = 0; t < values->GetNumberOfTuples(); ++t)
    {
      values->SetComponent(t, 0, 1e6f);
      values->SetComponent(t, 1, uniform(random));
    }
    values->SetComponent(17, 1, std::numeric_limits<float>::quiet_NaN());
    values->SetComponent(40, 1, std::numeric_limits<float>::infinity());
    vtkNew<vtkVolumeBrickLayout> layout;
    const int brick[3] = { 10, 10, 10 };
    ASSERT_TRUE(layout->Configure(points, cellData, 5, brick));
    ASSERT_TRUE(layout->ComputeRanges(values, 1));
    for (int block = 0; block < layout->GetNumberOfBlocks(); ++block)
    {
      const Box b = layout->GetBlockBox(block);
      double lo = 1e300, hi = -1e300;
      int first[3], last[3];
      for (int a = 0; a < 3; ++a)
      {
        first[a] = cellData ? std::max(0, b.Lo[a] - 1) : b.Lo[a];
        last[a] = cellData ? std::min(b.Hi[a], texels[a] - 1) : b.Hi[a];
      }
      for (int k = first[2]; k <= last[2]; ++k)
        for (int j = first[1]; j <= last[1]; ++j)
          for (int i = first[0]; i <= last[0]; ++i)
          {
            const double v = values->GetComponent(i + texels[0] * (j + texels[1] * k), 1);
            if (std::isfinite(v))
            {
              lo = std::min(lo, v);
              hi = std::max(hi, v);
            }
          }
      EXPECT_EQ(layout->GetBlockRange(block)[0], lo) << "block " << block << " cell " << cellData;
      EXPECT_EQ(layout->GetBlockRange(block)[1], hi) << "block " << block << " cell " << cellData;
    }
  }
  // An array of the wrong size is refused; a block of nothing but NaN has an empty range.
  vtkNew<vtkVolumeBrickLayout> layout;
  const int points[3] = { 9, 9, 9 };
  const int brick[3] = { 8, 8, 8 };
  ASSERT_TRUE(layout->Configure(points, false, 4, brick));
  vtkNew<vtkFloatArray> wrong;
  wrong->SetNumberOfTuples(100);
  EXPECT_FALSE(layout->ComputeRanges(wrong, 0));
  vtkNew<vtkFloatArray> nan;
  nan->SetNumberOfTuples(9 * 9 * 9);
  nan->Fill(std::numeric_limits<float>::quiet_NaN());
  ASSERT_TRUE(layout->ComputeRanges(nan, 0));
  EXPECT_GT(layout->GetBlockRange(0)[0], layout->GetBlockRange(0)[1]);
  layout->Classify([](double, double) { return true; });
  EXPECT_EQ(layout->GetNumberOfVisibleBlocks(), 0);
  EXPECT_EQ(layout->GetNumberOfRegions(), 0);
}

TEST(VolumeBrickLayout, RegionsCoverTheVisibleBlocksInVisibilityOrder)
{
  // A sphere's shell of visible blocks in a 97 x 80 x 64 volume of 8-voxel blocks and 32-voxel
  // bricks.
  const int points[3] = { 97, 80, 64 };
  vtkNew<vtkUnsignedShortArray> values;
  values->SetNumberOfTuples(static_cast<vtkIdType>(points[0]) * points[1] * points[2]);
  for (int k = 0; k < points[2]; ++k)
    for (int j = 0; j < points[1]; ++j)
      for (int i = 0; i < points[0]; ++i)
      {
        const double r =
          std::sqrt((i - 48.0) * (i - 48.0) + (j - 40.0) * (j - 40.0) + (k - 30.0) * (k - 30.0));
        values->SetValue(i + points[0] * (j + points[1] * k), r > 20 && r < 26 ? 1000 : 10);
      }
  vtkNew<vtkVolumeBrickLayout> layout;
  const int brick[3] = { 32, 32, 32 };
  ASSERT_TRUE(layout->Configure(points, false, 8, brick));
  ASSERT_TRUE(layout->ComputeRanges(values, 0));
  layout->Classify([](double, double hi) { return hi > 500; });
  const int visible = layout->GetNumberOfVisibleBlocks();
  ASSERT_GT(visible, 0);
  ASSERT_LT(visible, layout->GetNumberOfBlocks());
  EXPECT_LT(layout->GetNumberOfRegions(), visible); // blocks were merged

  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int view = 0; view < 12; ++view)
  {
    const bool parallel = view % 3 == 2;
    double eye[3];
    if (parallel)
    {
      for (double& e : eye)
      {
        e = uniform(random);
      }
    }
    else
    {
      // Outside and inside the volume.
      const double scale = view % 2 ? 300.0 : 40.0;
      for (int a = 0; a < 3; ++a)
      {
        eye[a] = points[a] / 2.0 + scale * uniform(random);
      }
    }
    std::vector<Region> regions;
    layout->GetOrderedRegions(parallel, eye, regions);
    ASSERT_EQ(static_cast<int>(regions.size()), layout->GetNumberOfRegions());
    // Cover: the regions' volumes add up to the visible blocks', each region inside its brick,
    // every visible block inside exactly one region and no hidden block in any.
    long long total = 0;
    for (const Region& r : regions)
    {
      total += Volume(r.Bounds);
      EXPECT_TRUE(Inside(r.Bounds, layout->GetBrickBox(r.Brick)));
    }
    long long blockTotal = 0;
    for (int b = 0; b < layout->GetNumberOfBlocks(); ++b)
    {
      const Box box = layout->GetBlockBox(b);
      int containing = 0;
      for (const Region& r : regions)
      {
        containing += Inside(box, r.Bounds) ? 1 : 0;
      }
      EXPECT_EQ(containing, layout->IsBlockVisible(b) ? 1 : 0) << "block " << b;
      blockTotal += layout->IsBlockVisible(b) ? Volume(box) : 0;
    }
    EXPECT_EQ(total, blockTotal);
    // Order: along random rays, the regions hit come in decreasing entry distance.
    for (int ray = 0; ray < 400; ++ray)
    {
      double o[3], d[3];
      for (int a = 0; a < 3; ++a)
      {
        const double target = points[a] * (0.5 + 0.5 * uniform(random));
        d[a] = parallel ? eye[a] : target - eye[a];
        o[a] = parallel ? target - 1000.0 * eye[a] : eye[a];
      }
      double previous = std::numeric_limits<double>::infinity();
      for (const Region& r : regions)
      {
        const double t = Entry(r.Bounds, o, d);
        if (std::isnan(t))
        {
          continue;
        }
        EXPECT_LE(t, previous + 1e-9) << "view " << view << " ray " << ray;
        previous = std::min(previous, t);
      }
    }
  }
}
