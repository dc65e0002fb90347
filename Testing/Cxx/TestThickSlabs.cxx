// Thick slabs (issue 23, item 2; vtkTextureSliceVolumeMapper::SetSlabsPerPolygon), both slicing
// modes: one polygon
// standing for up to k consecutive slices, its fragment compositing their slabs in registers,
// gives the picture of k separate slices (one slab each) within float rounding: RMSE <= 1e-6 and
// max <= 3e-5 (one pixel's rounding in a few thousand compositing steps) in every blend mode,
// shaded, pre-integrated, in bricks, with empty-space skipping's many regions, parallel and
// perspective, the camera inside the volume (the near plane cuts the slabs), clipping planes,
// cropping, a region of interest and two-component data; and it draws fewer polygons (the
// statistics' vertices and the slices they stand for), so the test cannot pass on thin slices.
#define LAMINA_TEST_PREFIX "ThickSlabs"
#include "LaminaMapperTestScene.h"
#include "LaminaTestRegions.h"

#include "vtkContourValues.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <iostream>
#include <string>

namespace
{
struct ThickCase
{
  std::string Name;
  std::function<void(Scene&)> SetUp;
  bool OneRegion = true; // the slices of one region: every group but the last holds k of them
  int Mode = vtkTextureSliceVolumeMapper::VIEW_ALIGNED;
};

// The wavelet from azimuth 30, elevation 20 (perspective, 30 degrees), the default transfer
// function ramp.
void Wavelet30(Scene& scene)
{
  SetUpWavelet(scene);
  double c[3];
  const double r = BoundingSphere(scene.Image, c);
  const double direction[3] = { -0.47, -0.34, -0.81 };
  Aim(scene.Camera(), c, direction, 3.0 * r, false, 30.0);
}

// Sparse blobs in a 48^3 box: empty-space skipping draws many regions.
void Blobs(Scene& scene)
{
  const double c[4][3] = { { 0.2, 0.3, 0.3 }, { 0.8, 0.2, 0.6 }, { 0.5, 0.7, 0.5 },
    { 0.3, 0.8, 0.8 } };
  scene.SetInput(lamina_test::MakeField(48, "blobs",
    [&](int i, int j, int k)
    {
      double v = 0.0;
      for (const auto& p : c)
      {
        const double dx = i - p[0] * 47, dy = j - p[1] * 47, dz = k - p[2] * 47;
        v += std::exp(-(dx * dx + dy * dy + dz * dz) / 20.0);
      }
      return v;
    }));
  scene.Color->AddRGBPoint(0.0, 0.2, 0.3, 0.9);
  scene.Color->AddRGBPoint(1.0, 0.9, 0.4, 0.1);
  scene.Opacity->AddPoint(0.0, 0.0);
  scene.Opacity->AddPoint(0.05, 0.0);
  scene.Opacity->AddPoint(1.0, 0.5);
  double centre[3];
  const double r = BoundingSphere(scene.Image, centre);
  const double direction[3] = { -0.47, -0.34, -0.81 };
  Aim(scene.Camera(), centre, direction, 3.0 * r, false, 30.0);
}

std::vector<ThickCase> Cases()
{
  auto blend = [](int mode)
  {
    return [mode](Scene& s)
    {
      Wavelet30(s);
      s.Mapper->SetBlendMode(mode);
    };
  };
  return {
    { "composite", Wavelet30 },
    { "mip", blend(vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND) },
    { "minip", blend(vtkVolumeMapper::MINIMUM_INTENSITY_BLEND) },
    { "average", blend(vtkVolumeMapper::AVERAGE_INTENSITY_BLEND) },
    { "additive", blend(vtkVolumeMapper::ADDITIVE_BLEND) },
    { "isosurface",
      [](Scene& s)
      {
        Wavelet30(s);
        s.Mapper->SetBlendMode(vtkVolumeMapper::ISOSURFACE_BLEND);
        s.Property->GetIsoSurfaceValues()->SetValue(0, 120.0);
        s.Property->GetIsoSurfaceValues()->SetValue(1, 200.0);
      } },
    { "shaded",
      [](Scene& s)
      {
        Wavelet30(s);
        s.Property->ShadeOn();
      } },
    { "preintegrated",
      [](Scene& s)
      {
        Wavelet30(s);
        s.Mapper->SetPreIntegration(true);
      } },
    { "bricks",
      [](Scene& s)
      {
        Wavelet30(s);
        s.Mapper->SetMaxMemoryInBytes(60000);
      },
      false },
    { "skipping", Blobs, false },
    { "parallel",
      [](Scene& s)
      {
        Wavelet30(s);
        double c[3];
        const double r = BoundingSphere(s.Image, c);
        const double direction[3] = { -0.6, -0.5, -0.62 };
        Aim(s.Camera(), c, direction, 3.0 * r, true, 1.05 * r);
      } },
    { "inside",
      [](Scene& s)
      {
        // The camera inside the volume, looking across it: the near plane cuts the slices.
        Wavelet30(s);
        double c[3];
        BoundingSphere(s.Image, c);
        const double direction[3] = { -0.3, -0.2, -0.93 };
        Aim(s.Camera(), c, direction, 6.0, false, 60.0);
        s.Camera()->SetClippingRange(0.5, 100.0);
      } },
    { "clipped",
      [](Scene& s)
      {
        Wavelet30(s);
        vtkNew<vtkPlane> plane;
        double c[3];
        BoundingSphere(s.Image, c);
        plane->SetOrigin(c);
        plane->SetNormal(0.3, -0.8, 0.5);
        vtkNew<vtkPlaneCollection> planes;
        planes->AddItem(plane);
        s.Mapper->SetClippingPlanes(planes);
      } },
    { "cropped",
      [](Scene& s)
      {
        Wavelet30(s);
        double b[6];
        s.Image->GetBounds(b);
        s.Mapper->CroppingOn();
        s.Mapper->SetCroppingRegionPlanes(
          b[0] + 3.3, b[1] - 7.1, b[2] + 5.2, b[3], b[4] + 1.7, b[5] - 9.4);
        s.Mapper->SetCroppingRegionFlagsToSubVolume();
      } },
    { "region-of-interest",
      [](Scene& s)
      {
        Wavelet30(s);
        double c[3];
        const double r = BoundingSphere(s.Image, c);
        s.Mapper->SetRegionOfInterest(lamina_test::SpherePolyData(c, 0.45 * r, 24));
      } },
    { "two-components",
      [](Scene& s)
      {
        Wavelet30(s);
        auto two = lamina_test::MakeField(24, "two",
          [](int i, int j, int k) { return std::sin(0.3 * i) * std::cos(0.2 * j) + 0.05 * k; });
        vtkNew<vtkFloatArray> pair;
        pair->SetName("pair");
        pair->SetNumberOfComponents(2);
        vtkDataArray* one = two->GetPointData()->GetScalars();
        pair->SetNumberOfTuples(one->GetNumberOfTuples());
        for (vtkIdType i = 0; i < one->GetNumberOfTuples(); ++i)
        {
          pair->SetComponent(i, 0, one->GetComponent(i, 0));
          pair->SetComponent(i, 1, 1.0 - one->GetComponent(i, 0));
        }
        two->GetPointData()->SetScalars(pair);
        s.SetInput(two);
        s.Property->IndependentComponentsOn();
        for (int comp = 0; comp < 2; ++comp)
        {
          vtkNew<vtkPiecewiseFunction> opacity;
          opacity->AddPoint(-2.0, 0.0);
          opacity->AddPoint(2.0, 0.2);
          vtkNew<vtkColorTransferFunction> colour;
          colour->AddRGBPoint(-2.0, comp, 0.3, 1.0 - comp);
          colour->AddRGBPoint(2.0, 1.0, 1.0, 0.2);
          s.Property->SetScalarOpacity(comp, opacity);
          s.Property->SetColor(comp, colour);
        }
        double c[3];
        const double r = BoundingSphere(s.Image, c);
        const double direction[3] = { -0.47, -0.34, -0.81 };
        Aim(s.Camera(), c, direction, 3.0 * r, false, 30.0);
      } },
  };
}

// Every case in the view-aligned mode, and all but bricks (stack bricks draw thin quads) in the
// axis-aligned one.
std::vector<ThickCase> BothModes()
{
  std::vector<ThickCase> cases = Cases();
  for (ThickCase c : Cases())
  {
    if (c.Name == "bricks")
    {
      continue;
    }
    // A stack is one region, but a group does not straddle the eye (inside: one more).
    c.OneRegion = c.Name != "inside";
    c.Name = "slice2d-" + c.Name;
    c.Mode = vtkTextureSliceVolumeMapper::AXIS_ALIGNED;
    cases.push_back(c);
  }
  return cases;
}

class ThickSlabs : public ::testing::TestWithParam<ThickCase>
{
};

TEST_P(ThickSlabs, SamePictureAsThinSlices)
{
  const ThickCase& tc = GetParam();
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window) << "no render window";
  tc.SetUp(scene);
  scene.Mapper->SetSlicingMode(tc.Mode);
  scene.Mapper->SetSlabsPerPolygon(1);
  vtkNew<vtkImageData> thin;
  thin->DeepCopy(scene.Render());
  const vtkIdType thinVertices = scene.Stats()->GetVerticesDrawn();
  const int slices = scene.Stats()->GetSlicesDrawn();
  // Not an empty picture: at least a tenth of the pixels hold something.
  vtkDataArray* rgba = thin->GetPointData()->GetScalars();
  vtkIdType covered = 0;
  for (vtkIdType i = 0; i < rgba->GetNumberOfTuples(); ++i)
  {
    double largest = 0.0;
    for (int c = 0; c < rgba->GetNumberOfComponents(); ++c)
    {
      largest = std::max(largest, std::abs(rgba->GetComponent(i, c)));
    }
    covered += largest > 1e-3 ? 1 : 0;
  }
  ASSERT_GT(covered, rgba->GetNumberOfTuples() / 10) << tc.Name << ": an empty picture";
  ASSERT_GT(slices, 16);
  // Thin: a polygon per slice, but for a slice whose slab misses the box (fitted to its slab,
  // it has none; the slicing box is the box grown by a spacing along each axis, so at most two
  // beyond each end along the normal, per region).
  const int thinPolygons = scene.Stats()->GetPolygonsDrawn();
  EXPECT_LE(thinPolygons, slices) << tc.Name << ": thin slices";
  if (tc.OneRegion)
  {
    EXPECT_GE(thinPolygons, slices - 4) << tc.Name << ": thin slices";
  }
  WritePNG(thin, tc.Name + "-thin");
  for (int k : { 2, 4, 8, 16 })
  {
    scene.Mapper->SetSlabsPerPolygon(k);
    vtkImageData* thick = scene.Render();
    vtkNew<vtkLaminaImageCompare> cmp;
    ASSERT_TRUE(cmp->Compare(thin, thick)) << tc.Name << " k=" << k << ": pictures not comparable";
    std::cout << tc.Name << " k=" << k << ": rmse " << cmp->GetRMSE() << " max "
              << cmp->GetMaxAbsError() << ", polygons " << scene.Stats()->GetPolygonsDrawn()
              << " for " << scene.Stats()->GetSlicesDrawn() << " slices, vertices "
              << scene.Stats()->GetVerticesDrawn() << " (thin " << thinVertices << ")\n";
    EXPECT_LE(cmp->GetRMSE(), 1e-6) << tc.Name << " k=" << k;
    EXPECT_LE(cmp->GetMaxAbsError(), 3e-5) << tc.Name << " k=" << k;
    // The same slices, in fewer polygons: one per k consecutive slices with a polygon of a
    // region (exactly ceil(thin polygons / k) for one region), more where regions and bricks
    // cut the groups short.
    const int polygons = scene.Stats()->GetPolygonsDrawn();
    EXPECT_EQ(scene.Stats()->GetSlicesDrawn(), slices) << tc.Name << " k=" << k;
    EXPECT_GE(polygons, (thinPolygons + k - 1) / k) << tc.Name << " k=" << k;
    EXPECT_LT(polygons, thinPolygons) << tc.Name << " k=" << k;
    if (tc.OneRegion)
    {
      EXPECT_EQ(polygons, (thinPolygons + k - 1) / k) << tc.Name << " k=" << k;
    }
    if (k == 4)
    {
      WritePNG(thick, tc.Name + "-thick4");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryPath, ThickSlabs, ::testing::ValuesIn(BothModes()),
  [](const ::testing::TestParamInfo<ThickCase>& info)
  {
    std::string name = info.param.Name;
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
  });
}
