// Bricking, empty-space skipping and the work a frame does not do (issue 8), view-aligned mode:
// - a volume above the texture budget, drawn in bricks through the LRU cache, against the same
//   volume in one texture (composite, shaded, MIP, isosurfaces; perspective and parallel);
// - sparse data: the image with empty-space skipping against the image without it, and the
//   work skipped (blocks, regions, vertices, bricks, bytes) from the render statistics;
// - nothing to draw (a transparent transfer function, a volume behind the camera or beside the
//   frustum, an isosurface without values): nothing drawn, nothing uploaded, a transparent image;
// - a camera move uploads nothing; a transfer-function edit uploads its table only (and a brick
//   that becomes visible); shading off computes no gradients;
// - interaction: a high DesiredUpdateRate draws fewer slices, the still frame all of them.
#define LAMINA_TEST_PREFIX "Bricking"
#include "LaminaMapperTestScene.h"

#include "vtkContourValues.h"
#include "vtkCullerCollection.h"
#include "vtkImageShiftScale.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkVolumeBrickLayout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

namespace
{
// A float field with `count` (up to six) Gaussian blobs (radius ~ 4 voxels) in an n^3 box: a few
// percent of the blocks are not transparent under an opacity that starts at 0.05.
vtkSmartPointer<vtkImageData> Blobs(int n, int count = 6)
{
  const double c[6][3] = { { 0.15, 0.25, 0.3 }, { 0.8, 0.2, 0.5 }, { 0.5, 0.5, 0.5 },
    { 0.25, 0.8, 0.7 }, { 0.75, 0.75, 0.15 }, { 0.55, 0.15, 0.85 } };
  return lamina_test::MakeField(n, "blobs",
    [&](int i, int j, int k)
    {
      double v = 0.0;
      for (int b = 0; b < count; ++b)
      {
        const double* p = c[b];
        const double dx = i - p[0] * (n - 1), dy = j - p[1] * (n - 1), dz = k - p[2] * (n - 1);
        v += std::exp(-(dx * dx + dy * dy + dz * dz) / 16.0);
      }
      return v;
    });
}

void BlobTF(Scene& scene)
{
  scene.Color->RemoveAllPoints();
  scene.Color->AddRGBPoint(0.0, 0.2, 0.3, 0.9);
  scene.Color->AddRGBPoint(1.0, 0.9, 0.4, 0.1);
  scene.Opacity->RemoveAllPoints();
  scene.Opacity->AddPoint(0.0, 0.0);
  scene.Opacity->AddPoint(0.05, 0.0);
  scene.Opacity->AddPoint(1.0, 0.4);
}

// The view: the volume centre from azimuth 30, elevation 20 (perspective) or along a diagonal
// (parallel).
void Look(Scene& scene, bool parallel)
{
  double c[3];
  const double r = BoundingSphere(scene.Image, c);
  const double direction[3] = { parallel ? -0.6 : -0.47, parallel ? -0.5 : -0.34,
    parallel ? -0.62 : -0.81 };
  Aim(scene.Camera(), c, direction, 3.0 * r, parallel, parallel ? 1.05 * r : 40.0);
}

struct Difference
{
  double RMSE, Max;
};

Difference Compare(vtkImageData* a, vtkImageData* b)
{
  vtkNew<vtkLaminaImageCompare> cmp;
  EXPECT_TRUE(cmp->Compare(a, b));
  return { cmp->GetRMSE(), cmp->GetMaxAbsError() };
}

// The largest difference between two pictures of the same samples (bricked against one texture,
// skipped against drawn in full): llvmpipe measures at most 2.7e-6 in every case here (fp32
// texture coordinates through another brick's matrix, and another blend order where regions
// meet), so 1e-5 is float noise with a margin, while a ghost texel off by one or a brick's
// samples moved by a tenth of a voxel is above 1e-3. On other renderers the filtering weights
// are rounded to 8 bits (a GPU's), which moves a sample by up to 1/256 of a texel's difference:
// 1e-3 there.
double SameSamplesMax()
{
  return lamina_test::Bound(1e-5, 1e-3);
}

bool AllZero(vtkImageData* image)
{
  vtkDataArray* s = image ? image->GetPointData()->GetScalars() : nullptr;
  if (!s)
  {
    return false;
  }
  for (int c = 0; c < s->GetNumberOfComponents(); ++c)
  {
    double range[2];
    s->GetRange(range, c);
    if (range[0] != 0.0 || range[1] != 0.0)
    {
      return false;
    }
  }
  return true;
}
}

// A volume of 8.3 MB of float texels under a 1 MB budget: many bricks, swapped through the
// cache within each frame, and the image of the whole volume in one texture.
TEST(Bricking, BrickedMatchesUnbricked)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  vtkNew<vtkRTAnalyticSource> source;
  source->SetWholeExtent(0, 143, 0, 127, 0, 111);
  source->SetCenter(72, 64, 56);
  source->SetStandardDeviation(0.3);
  source->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(source->GetOutput());
  scene.SetInput(image);
  double range[2];
  image->GetPointData()->GetScalars()->GetRange(range);
  BlueYellowRed(scene, range, 0.0, 0.05);
  scene.Property->SetAmbient(0.2);
  scene.Property->SetDiffuse(0.7);
  scene.Property->SetSpecular(0.2);
  const double iso = range[0] + 0.6 * (range[1] - range[0]);
  const vtkIdType budget = 1 << 20;
  struct Case
  {
    const char* Name;
    int Blend;
    bool Shade;
  };
  const Case cases[] = { { "composite", vtkVolumeMapper::COMPOSITE_BLEND, false },
    { "shaded", vtkVolumeMapper::COMPOSITE_BLEND, true },
    { "mip", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, false },
    { "isosurface", vtkVolumeMapper::ISOSURFACE_BLEND, true } };
  for (int mode :
    { vtkTextureSliceVolumeMapper::VIEW_ALIGNED, vtkTextureSliceVolumeMapper::AXIS_ALIGNED })
    for (const Case& c : cases)
    {
      scene.Mapper->SetSlicingMode(mode);
      scene.Mapper->SetBlendMode(c.Blend);
      scene.Property->SetShade(c.Shade ? 1 : 0);
      scene.Property->GetIsoSurfaceValues()->SetNumberOfContours(0);
      if (c.Blend == vtkVolumeMapper::ISOSURFACE_BLEND)
      {
        scene.Property->GetIsoSurfaceValues()->SetValue(0, iso);
      }
      for (bool parallel : { false, true })
      {
        Look(scene, parallel);
        scene.Mapper->SetMaxMemoryInBytes(vtkIdType(1) << 30);
        auto whole = scene.RenderCopy();
        ASSERT_TRUE(scene.Stats()->GetRendered());
        ASSERT_EQ(scene.Stats()->GetNumberOfBricks(), 1);
        scene.Mapper->SetMaxMemoryInBytes(budget);
        lamina_test::CaptureVTKOutput output;
        vtkImageData* bricked = scene.Render();
        ASSERT_TRUE(scene.Stats()->GetRendered()) << output.Text();
        EXPECT_EQ(output.Text(), "");
        vtkTextureSliceRenderStatistics* s = scene.Stats();
        EXPECT_GT(s->GetNumberOfBricks(), 16);
        EXPECT_LE(s->GetVolumeTextureBytes(), budget);
        EXPECT_GT(s->GetBricksEvicted(), 0);
        const Difference d = Compare(bricked, whole);
        std::cout << (mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? "slice2d " : "slice3d ")
                  << c.Name << (parallel ? " parallel" : " perspective") << ": "
                  << s->GetNumberOfBricks() << " bricks (" << s->GetBricksDrawn() << " drawn, "
                  << s->GetBricksUploaded() << " uploaded, " << s->GetBricksEvicted()
                  << " evicted, " << s->GetVolumeTextureBytes() << " bytes resident of " << budget
                  << "); against one texture: RMSE " << d.RMSE << ", max " << d.Max << "\n";
        EXPECT_LE(d.Max, SameSamplesMax()) << c.Name;
      }
    }
}

// One-byte texels in bricks whose rows are not a multiple of 4 bytes wide (unsigned char, 45 x 55
// x 45 points), in both modes: the same picture as one texture, within the filtering's rounding.
// Each brick upload asks for an unpack alignment of 1 through VTK's state cache: put back behind
// the cache's back after the first, the later requests were skipped and the bricks read skewed
// (RMSE 0.03 here, 0.13 on the MRI, found by TestAgainstVTK's CroppingRegionFlags).
TEST(Bricking, OneByteTexelsInBricksOfAnyWidth)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  vtkNew<vtkRTAnalyticSource> source;
  source->SetWholeExtent(-22, 22, -27, 27, -22, 22);
  vtkNew<vtkImageShiftScale> bytes;
  bytes->SetInputConnection(source->GetOutputPort());
  bytes->SetShift(-37.0);
  bytes->SetOutputScalarTypeToUnsignedChar();
  bytes->ClampOverflowOn();
  bytes->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(bytes->GetOutput());
  scene.SetInput(image);
  const double range[2] = { 0.0, 255.0 };
  BlueYellowRed(scene, range, 0.0, 0.3);
  for (int mode :
    { vtkTextureSliceVolumeMapper::VIEW_ALIGNED, vtkTextureSliceVolumeMapper::AXIS_ALIGNED })
  {
    scene.Mapper->SetSlicingMode(mode);
    Look(scene, false);
    scene.Mapper->SetMaxMemoryInBytes(vtkIdType(1) << 30);
    auto whole = scene.RenderCopy();
    ASSERT_EQ(scene.Stats()->GetNumberOfBricks(), 1);
    // Under a budget of a third of the volume (axis-aligned: of one stack).
    scene.Mapper->SetMaxMemoryInBytes(30000);
    vtkImageData* bricked = scene.Render();
    ASSERT_TRUE(scene.Stats()->GetRendered());
    const Difference d = Compare(bricked, whole);
    std::cout << (mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? "slice2d" : "slice3d") << ": "
              << scene.Stats()->GetNumberOfBricks() << " bricks; against one texture: RMSE "
              << d.RMSE << ", max " << d.Max << "\n";
    if (mode == vtkTextureSliceVolumeMapper::VIEW_ALIGNED)
    {
      EXPECT_GT(scene.Stats()->GetNumberOfBricks(), 16);
    }
    // Not bit-identical: llvmpipe filters one-byte texels with 8-bit weights, and a brick puts a
    // sample at other texture coordinates than the whole volume does (in the axis-aligned mode
    // the bilinear fetch within a layer): measured RMSE 1.07e-6 (slice3d) and 1.47e-5 (slice2d),
    // bounded at twice that; skewed rows measured 0.03.
    const bool axisAligned = mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED;
    EXPECT_LE(d.RMSE, lamina_test::Bound(axisAligned ? 3e-5 : 2.2e-6, 1e-3));
  }
}

// Sparse data: empty-space skipping leaves the image as it is and skips most of the work; with
// a budget that bricks the volume, bricks with nothing visible are neither drawn nor uploaded.
TEST(Bricking, SparseSkippingIsExactAndSkipsWork)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  scene.SetInput(Blobs(112));
  BlobTF(scene);
  scene.Property->SetScalarOpacityUnitDistance(1.0);
  for (vtkIdType budget : { vtkIdType(1) << 30, vtkIdType(1) << 20 })
  {
    scene.Mapper->SetMaxMemoryInBytes(budget);
    for (int blend : { vtkVolumeMapper::COMPOSITE_BLEND, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND,
           vtkVolumeMapper::ISOSURFACE_BLEND })
    {
      scene.Mapper->SetBlendMode(blend);
      scene.Property->GetIsoSurfaceValues()->SetNumberOfContours(0);
      scene.Property->GetIsoSurfaceValues()->SetValue(0, 0.5);
      for (bool parallel : { false, true })
      {
        Look(scene, parallel);
        scene.Mapper->EmptySpaceSkippingOff();
        auto all = scene.RenderCopy();
        const vtkIdType allVertices = scene.Stats()->GetVerticesDrawn();
        const int bricks = scene.Stats()->GetNumberOfBricks();
        // A new mapper state for the upload count: release and render again with skipping.
        scene.Mapper->ReleaseGraphicsResources(scene.Window);
        scene.Mapper->EmptySpaceSkippingOn();
        vtkImageData* skipped = scene.Render();
        vtkTextureSliceRenderStatistics* s = scene.Stats();
        ASSERT_TRUE(s->GetRendered());
        const Difference d = Compare(skipped, all);
        std::cout << "blend " << blend << (parallel ? " parallel" : " perspective") << " budget "
                  << budget << ": " << s->GetVisibleBlocks() << " of " << s->GetNumberOfBlocks()
                  << " blocks visible, " << s->GetRegionsDrawn() << " regions, "
                  << s->GetVerticesDrawn() << " vertices (" << allVertices << " unskipped), "
                  << s->GetBricksDrawn() << " of " << bricks << " bricks drawn, "
                  << s->GetVolumeBytesUploaded() << " bytes uploaded; against no skipping: RMSE "
                  << d.RMSE << ", max " << d.Max << "\n";
        EXPECT_LE(d.Max, SameSamplesMax());
        EXPECT_LE(s->GetVisibleBlocks(), s->GetNumberOfBlocks() / 10);
        if (bricks > 1)
        {
          EXPECT_GT(s->GetBricksSkipped(), 0);
          EXPECT_EQ(s->GetBricksUploaded(), s->GetBricksDrawn()); // nothing else uploaded
        }
      }
    }
  }
}

// Nothing to draw: no slices, no volume bytes uploaded, a transparent float result, a render
// that still counts as done.
TEST(Bricking, NothingToDrawDrawsAndUploadsNothing)
{
  struct Case
  {
    const char* Name;
    std::function<void(Scene&)> Set;
  };
  double centre[3];
  const Case cases[] = {
    { "a transparent transfer function",
      [](Scene& s)
      {
        s.Opacity->RemoveAllPoints();
        s.Opacity->AddPoint(0.0, 0.0);
        s.Opacity->AddPoint(2.0, 0.0);
      } },
    { "the volume behind the camera",
      [&](Scene& s)
      {
        vtkCamera* camera = s.Camera();
        double p[3], f[3];
        camera->GetPosition(p);
        camera->GetFocalPoint(f);
        camera->SetFocalPoint(2 * p[0] - f[0], 2 * p[1] - f[1], 2 * p[2] - f[2]);
      } },
    { "the volume beside the frustum",
      [&](Scene& s)
      {
        vtkCamera* camera = s.Camera();
        camera->SetViewAngle(10.0);
        camera->Yaw(60.0); // the volume's angular radius is under 20 degrees
      } },
    { "an isosurface without values",
      [](Scene& s)
      {
        s.Mapper->SetBlendModeToIsoSurface();
        s.Property->GetIsoSurfaceValues()->SetNumberOfContours(0);
      } },
  };
  for (const Case& c : cases)
  {
    Scene scene(64, 64);
    ASSERT_TRUE(scene.Window);
    // VTK's own frustum culler would not even call the mapper for a volume out of view; without
    // it (as an application may run) the mapper must see that itself.
    scene.Renderer->GetCullers()->RemoveAllItems();
    scene.SetInput(Blobs(64));
    BlobTF(scene);
    Look(scene, false);
    scene.Image->GetCenter(centre);
    c.Set(scene);
    // A background of its own colour, so that the window itself can show that nothing was
    // drawn over it: the window with the volume is the window without it, bit for bit.
    scene.Renderer->SetBackground(0.2, 0.3, 0.4);
    scene.Renderer->SetBackgroundAlpha(1.0);
    vtkImageData* image = scene.Render();
    vtkTextureSliceRenderStatistics* s = scene.Stats();
    EXPECT_TRUE(s->GetRendered()) << c.Name;
    EXPECT_EQ(s->GetSlicesDrawn(), 0) << c.Name;
    EXPECT_EQ(s->GetVolumeBytesUploaded(), 0) << c.Name;
    EXPECT_EQ(s->GetVolumeTextureBytes(), 0) << c.Name;
    ASSERT_TRUE(image) << c.Name;
    int dims[3];
    image->GetDimensions(dims);
    EXPECT_EQ(dims[0] * dims[1], 64 * 64) << c.Name << ": the float result is the window's size";
    EXPECT_TRUE(AllZero(image)) << c.Name;
    auto window = vtkHeadlessRenderWindowFactory::CaptureRGBA(scene.Window);
    scene.Volume->VisibilityOff();
    auto without = lamina_test::RenderRGBA(scene.Window);
    scene.Volume->VisibilityOn();
    vtkNew<vtkLaminaImageCompare> cmp;
    ASSERT_TRUE(cmp->Compare(window, without)) << c.Name;
    EXPECT_EQ(cmp->GetMaxAbsError(), 0.0) << c.Name << ": the window shows only the background";
    EXPECT_NEAR(Pixel(window, 32, 32, 2), 0.4, 1.0 / 255) << c.Name << ": the background is there";
    std::cout << c.Name << ": " << s->GetSlicesDrawn() << " slices, " << s->GetVolumeBytesUploaded()
              << " volume bytes uploaded\n";
  }
}

// What a frame does not redo: a camera move uploads nothing; an opacity edit that keeps every
// brick's visibility uploads the table alone; one that makes more of the volume visible uploads
// the bricks that became visible and no others; shading off computes no gradients.
TEST(Bricking, NoRedundantWork)
{
  Scene scene(64, 64);
  ASSERT_TRUE(scene.Window);
  scene.SetInput(Blobs(96, 1)); // one blob: its bricks fit the budget together
  BlobTF(scene);
  scene.Mapper->SetMaxMemoryInBytes(2 << 20); // 3.5 MB of texels: bricks
  Look(scene, false);
  auto first = scene.RenderCopy();
  vtkTextureSliceRenderStatistics* s = scene.Stats();
  ASSERT_TRUE(s->GetRendered());
  ASSERT_GT(s->GetNumberOfBricks(), 1);
  ASSERT_EQ(s->GetBricksEvicted(), 0); // the visible bricks fit the budget together
  EXPECT_GT(s->GetVolumeBytesUploaded(), 0);
  EXPECT_GT(s->GetTransferFunctionBytesUploaded(), 0);
  EXPECT_FALSE(s->GetGradientsUsed());
  const int drawn = s->GetBricksDrawn();
  scene.Camera()->Azimuth(10.0);
  scene.Render();
  EXPECT_EQ(s->GetTextureBytesUploaded(), 0) << "a camera move";
  EXPECT_EQ(s->GetBricksUploaded(), 0);
  // More opacity where it already was: the same blocks are visible.
  scene.Opacity->AddPoint(1.0, 0.8);
  auto brighter = scene.RenderCopy();
  EXPECT_GT(s->GetTransferFunctionBytesUploaded(), 0);
  EXPECT_EQ(s->GetVolumeBytesUploaded(), 0) << "an opacity edit";
  EXPECT_GT(Compare(brighter, first).Max, 1e-2); // the edit shows
  // Opacity down to a lower value: more blocks (and bricks) visible, those bricks uploaded.
  scene.Opacity->RemovePoint(0.05);
  scene.Opacity->AddPoint(0.001, 0.0);
  scene.Opacity->AddPoint(0.002, 0.01);
  scene.Render();
  std::cout << "lower threshold: " << s->GetBricksDrawn() << " bricks drawn (" << drawn
            << " before), " << s->GetBricksUploaded() << " uploaded\n";
  EXPECT_GT(s->GetBricksDrawn(), drawn);
  EXPECT_EQ(s->GetBricksUploaded(), s->GetBricksDrawn() - drawn);
  // Shading on: gradients; off again: none.
  scene.Property->ShadeOn();
  scene.Render();
  EXPECT_TRUE(s->GetGradientsUsed());
  scene.Property->ShadeOff();
  scene.Render();
  EXPECT_FALSE(s->GetGradientsUsed());
  EXPECT_EQ(s->GetVolumeBytesUploaded(), 0);
}

// Interaction: with the window asking for four times the frame rate a full frame reaches (its
// measured GPU time, so the test means the same on any renderer, however fast), the slice count
// falls to a quarter; the still frame draws every slice again.
TEST(Bricking, InteractionDrawsFewerSlices)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  SetUpWavelet(scene);
  Look(scene, false);
  scene.Mapper->SetSlicesPerVoxel(2.0);
  scene.Render();
  vtkTextureSliceRenderStatistics* s = scene.Stats();
  const int full = s->GetSlicesDrawn();
  const double fullSeconds = s->GetGPUTimeSeconds();
  ASSERT_GT(fullSeconds, 0.0);
  EXPECT_EQ(s->GetSliceReduction(), 1.0);
  scene.Window->SetDesiredUpdateRate(4.0 / fullSeconds);
  scene.Render();
  std::cout << "interactive: " << s->GetSlicesDrawn() << " slices of " << full << ", factor "
            << s->GetSliceReduction() << ", GPU " << s->GetGPUTimeSeconds() << " s (full "
            << fullSeconds << " s)\n";
  // The allocation over the full frame's time: 1/4 (up to the renderer's time bookkeeping).
  EXPECT_NEAR(s->GetSliceReduction(), 0.25, 0.01);
  EXPECT_LT(s->GetSlicesDrawn(), full / 2);
  scene.Window->SetDesiredUpdateRate(0.0001);
  scene.Render();
  EXPECT_EQ(s->GetSliceReduction(), 1.0);
  EXPECT_EQ(s->GetSlicesDrawn(), full);
  // Off: never reduced.
  scene.Mapper->AutoAdjustSlicesOff();
  scene.Window->SetDesiredUpdateRate(4.0 / fullSeconds);
  scene.Render();
  EXPECT_EQ(s->GetSlicesDrawn(), full);
}

// Early termination: front to back, the pixels that reached the threshold closed to what lies
// behind. On an opaque scene the image changes by at most 1 - threshold (1e-4 by default; VTK's
// 1 - 1/255 when asked), pixels do terminate, and with termination off none do.
TEST(Bricking, EarlyTerminationChangesLittle)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  scene.SetInput(Blobs(64));
  scene.Color->AddRGBPoint(0.0, 0.2, 0.3, 0.9);
  scene.Color->AddRGBPoint(1.0, 0.9, 0.4, 0.1);
  scene.Opacity->AddPoint(0.0, 0.02);
  scene.Opacity->AddPoint(0.3, 0.6);
  scene.Opacity->AddPoint(1.0, 1.0);
  scene.Property->SetScalarOpacityUnitDistance(1.0);
  for (int blend : { vtkVolumeMapper::COMPOSITE_BLEND, vtkVolumeMapper::ISOSURFACE_BLEND })
  {
    scene.Mapper->SetBlendMode(blend);
    scene.Property->GetIsoSurfaceValues()->SetNumberOfContours(0);
    scene.Property->GetIsoSurfaceValues()->SetValue(0, 0.2);
    scene.Property->GetIsoSurfaceValues()->SetValue(1, 0.6);
    for (bool parallel : { false, true })
    {
      Look(scene, parallel);
      scene.Mapper->EarlyTerminationOff();
      auto all = scene.RenderCopy();
      EXPECT_EQ(scene.Stats()->GetTerminatedPixels(), 0);
      for (double threshold : { 0.9999, 1.0 - 1.0 / 255.0 })
      {
        scene.Mapper->EarlyTerminationOn();
        scene.Mapper->SetEarlyTerminationOpacity(threshold);
        vtkImageData* early = scene.Render();
        const Difference d = Compare(early, all);
        std::cout << "blend " << blend << (parallel ? " parallel" : " perspective")
                  << ", threshold " << threshold << ": " << scene.Stats()->GetTerminatedPixels()
                  << " pixels terminated; against no termination: RMSE " << d.RMSE << ", max "
                  << d.Max << "\n";
        if (blend == vtkVolumeMapper::COMPOSITE_BLEND)
        {
          EXPECT_GT(scene.Stats()->GetTerminatedPixels(), 100);
        }
        EXPECT_LE(d.Max, (1.0 - threshold) + 2e-5);
      }
    }
  }
}

// Bricks of cell data (texels at the cells: the support reaches a cell before each block) and of
// two independent components (the cache interleaves them), against one texture.
TEST(Bricking, CellDataAndComponentsBricked)
{
  Scene scene(80, 80);
  ASSERT_TRUE(scene.Window);
  const int n = 72; // points per axis: 71^3 cells
  for (int mode :
    { vtkTextureSliceVolumeMapper::VIEW_ALIGNED, vtkTextureSliceVolumeMapper::AXIS_ALIGNED })
    for (bool cells : { true, false })
    {
      scene.Mapper->SetSlicingMode(mode);
      auto image = vtkSmartPointer<vtkImageData>::New();
      image->SetDimensions(n, n, n);
      const int m = cells ? n - 1 : n;
      vtkNew<vtkFloatArray> values;
      values->SetName("field");
      values->SetNumberOfComponents(cells ? 1 : 2);
      values->SetNumberOfTuples(static_cast<vtkIdType>(m) * m * m);
      for (int k = 0; k < m; ++k)
      {
        for (int j = 0; j < m; ++j)
        {
          for (int i = 0; i < m; ++i)
          {
            const vtkIdType t = (static_cast<vtkIdType>(k) * m + j) * m + i;
            const double r = std::sqrt(
              (i - 35.0) * (i - 35.0) + (j - 30.0) * (j - 30.0) + (k - 40.0) * (k - 40.0));
            values->SetComponent(t, 0, 0.5 + 0.5 * std::cos(r / 4.0));
            if (!cells)
            {
              values->SetComponent(t, 1, (i + j) / (2.0 * m));
            }
          }
        }
      }
      if (cells)
      {
        image->GetCellData()->SetScalars(values);
      }
      else
      {
        image->GetPointData()->SetScalars(values);
      }
      scene.SetInput(image);
      scene.ConstantTF(0.0, 1.0, 0.03, 0.8, 0.6, 0.3);
      scene.Opacity->RemoveAllPoints();
      scene.Opacity->AddPoint(0.0, 0.0);
      scene.Opacity->AddPoint(0.5, 0.0);
      scene.Opacity->AddPoint(1.0, 0.06);
      if (!cells)
      {
        scene.Property->IndependentComponentsOn();
        vtkNew<vtkColorTransferFunction> colour;
        colour->AddRGBPoint(0.0, 0.1, 0.3, 0.9);
        colour->AddRGBPoint(1.0, 0.1, 0.9, 0.3);
        vtkNew<vtkPiecewiseFunction> opacity;
        opacity->AddPoint(0.0, 0.0);
        opacity->AddPoint(1.0, 0.02);
        scene.Property->SetColor(1, colour);
        scene.Property->SetScalarOpacity(1, opacity);
        scene.Property->SetComponentWeight(1, 1.0);
      }
      for (bool parallel : { false, true })
      {
        Look(scene, parallel);
        scene.Mapper->SetMaxMemoryInBytes(vtkIdType(1) << 30);
        auto whole = scene.RenderCopy();
        ASSERT_TRUE(scene.Stats()->GetRendered());
        double alpha[2];
        whole->GetPointData()->GetScalars()->GetRange(alpha, 3);
        EXPECT_GT(alpha[1], 0.2); // a picture, not an empty frame
        scene.Mapper->SetMaxMemoryInBytes(512 << 10);
        vtkImageData* bricked = scene.Render();
        ASSERT_TRUE(scene.Stats()->GetRendered());
        EXPECT_GT(scene.Stats()->GetNumberOfBricks(), 8);
        const Difference d = Compare(bricked, whole);
        std::cout << (mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? "slice2d " : "slice3d ")
                  << (cells ? "cell data" : "two components")
                  << (parallel ? " parallel" : " perspective") << ": "
                  << scene.Stats()->GetNumberOfBricks() << " bricks; against one texture: RMSE "
                  << d.RMSE << ", max " << d.Max << "\n";
        EXPECT_LE(d.Max, SameSamplesMax());
      }
    }
}

// Bricks under what cuts the volume: a clipping plane, cropping, the camera inside the volume
// (the near plane cuts the bricks), opaque geometry in front: the bricked image is the one-texture
// image in both modes.
TEST(Bricking, BricksUnderClippingCroppingAndANearCamera)
{
  Scene scene(72, 72);
  ASSERT_TRUE(scene.Window);
  scene.SetInput(Blobs(80));
  BlobTF(scene);
  scene.Opacity->AddPoint(0.01, 0.02);
  struct Case
  {
    const char* Name;
    std::function<void(Scene&, bool)> Set; // (scene, on)
  };
  const Case cases[] = {
    { "clipping plane",
      [](Scene& s, bool on)
      {
        s.Mapper->RemoveAllClippingPlanes();
        if (on)
        {
          vtkNew<vtkPlane> plane;
          plane->SetOrigin(40.0, 40.0, 40.0);
          plane->SetNormal(0.3, -1.0, 0.4);
          s.Mapper->AddClippingPlane(plane);
        }
      } },
    { "cropping",
      [](Scene& s, bool on)
      {
        s.Mapper->SetCropping(on);
        s.Mapper->SetCroppingRegionPlanes(10.5, 61.0, 5.0, 70.25, 17.0, 55.5);
      } },
    { "camera inside",
      [](Scene& s, bool on)
      {
        if (on)
        {
          const double focal[3] = { 40.0, 40.0, 40.0 }, direction[3] = { -0.4, -0.3, -0.87 };
          Aim(s.Camera(), focal, direction, 25.0, false, 70.0);
          s.Camera()->SetClippingRange(0.5, 300.0);
        }
      } },
  };
  for (int mode :
    { vtkTextureSliceVolumeMapper::VIEW_ALIGNED, vtkTextureSliceVolumeMapper::AXIS_ALIGNED })
  {
    scene.Mapper->SetSlicingMode(mode);
    for (const Case& c : cases)
    {
      Look(scene, false);
      c.Set(scene, true);
      scene.Mapper->SetMaxMemoryInBytes(vtkIdType(1) << 30);
      scene.Renderer->ResetCameraClippingRange();
      if (std::string(c.Name) == "camera inside")
      {
        scene.Camera()->SetClippingRange(0.5, 300.0);
      }
      auto whole = scene.RenderCopy();
      ASSERT_TRUE(scene.Stats()->GetRendered()) << c.Name;
      scene.Mapper->SetMaxMemoryInBytes(600 << 10);
      vtkImageData* bricked = scene.Render();
      ASSERT_TRUE(scene.Stats()->GetRendered()) << c.Name;
      EXPECT_GT(scene.Stats()->GetNumberOfBricks(), 8) << c.Name;
      double alpha[2];
      whole->GetPointData()->GetScalars()->GetRange(alpha, 3);
      const Difference d = Compare(bricked, whole);
      std::cout << (mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? "slice2d " : "slice3d ")
                << c.Name << ": " << scene.Stats()->GetNumberOfBricks() << " bricks; largest alpha "
                << alpha[1] << "; against one texture: RMSE " << d.RMSE << ", max " << d.Max
                << "\n";
      EXPECT_GT(alpha[1], 0.1) << c.Name;
      EXPECT_LE(d.Max, SameSamplesMax()) << c.Name;
      c.Set(scene, false);
    }
  }
}

namespace
{
// A 64^3 field opaque in its front half (z high, towards the camera) and translucent behind,
// seen face-on from +z in parallel: every ray crosses the opaque half first.
void OpaqueFront(Scene& scene)
{
  const int n = 64;
  scene.SetInput(lamina_test::MakeField(n, "front",
    [](int i, int j, int k)
    { return k > n / 2 ? 1.0f : static_cast<float>(0.3 + 0.2 * std::sin(0.3 * i + 0.2 * j)); }));
  scene.Color->AddRGBPoint(0.0, 0.9, 0.5, 0.2);
  scene.Color->AddRGBPoint(1.0, 0.2, 0.5, 0.9);
  scene.Opacity->AddPoint(0.0, 0.05);
  scene.Opacity->AddPoint(1.0, 0.9);
  const double focal[3] = { 31.5, 31.5, 31.5 }, direction[3] = { 0.05, 0.04, -1.0 };
  Aim(scene.Camera(), focal, direction, 200.0, true, 30.0);
}
}

// Occlusion queries per brick: behind an opaque front the bricks whose every pixel has
// terminated are neither uploaded nor drawn, and the image is within the threshold of the image
// drawn without early termination.
TEST(Bricking, OccludedBricksAreSkipped)
{
  Scene scene(64, 64);
  ASSERT_TRUE(scene.Window);
  OpaqueFront(scene);
  scene.Mapper->SetMaxMemoryInBytes(300 << 10); // 1 MB of texels: bricks
  scene.Mapper->EarlyTerminationOff();
  auto all = scene.RenderCopy();
  vtkTextureSliceRenderStatistics* s = scene.Stats();
  const int bricks = s->GetBricksDrawn();
  EXPECT_EQ(s->GetBricksOccluded(), 0);
  scene.Mapper->EarlyTerminationOn();
  scene.Render();                       // counts the terminated pixels
  vtkImageData* early = scene.Render(); // tests between draws now
  std::cout << s->GetNumberOfBricks() << " bricks, " << bricks << " drawn without termination; "
            << s->GetBricksOccluded() << " occluded, " << s->GetBricksDrawn() << " drawn, "
            << s->GetTerminatedPixels() << " pixels terminated\n";
  EXPECT_GT(s->GetTerminatedPixels(), 64 * 64 / 2);
  // Measured on llvmpipe: 77 of the 128 bricks occluded (docs/performance.md's figure), all of them
  // there; on other renderers (another rasteriser's coverage of a brick's box) at least one.
  EXPECT_GE(s->GetBricksOccluded(), lamina_test::Bound(77, 1));
  EXPECT_EQ(s->GetBricksDrawn() + s->GetBricksOccluded(), bricks);
  EXPECT_LE(s->GetBricksUploaded(), s->GetBricksDrawn()); // no occluded brick is uploaded
  const Difference d = Compare(early, all);
  std::cout << "against no termination: RMSE " << d.RMSE << ", max " << d.Max << "\n";
  EXPECT_LE(d.Max, 1e-4 + 2e-5);
}

// A frame drawn in one draw (one brick, one region, at most 16 slices) has nothing to stop between
// draws: no termination pass, no query (TerminatedPixels 0, no time in the profiled termination
// part), and the same image as with the tests; split into bricks, the tests run and pixels
// terminate. The frame's parts (SetProfileFrameParts) are timed only when asked, every one that ran
// positive.
TEST(Bricking, OneDrawRunsNoTerminationTests)
{
  Scene scene(64, 64);
  ASSERT_TRUE(scene.Window);
  OpaqueFront(scene);
  // Few slices: one draw of at most TerminationPass::Interval (16) of them.
  scene.Mapper->SetSlicesPerVoxel(0.2);
  vtkTextureSliceRenderStatistics* s = scene.Stats();
  using Stats = vtkTextureSliceRenderStatistics;
  // Not profiled: no part timed, no fragment counted.
  scene.Render();
  EXPECT_FALSE(s->GetPartsProfiled());
  EXPECT_EQ(s->GetFragmentsShaded(), -1);
  for (int p = 0; p < Stats::NUMBER_OF_PARTS; ++p)
  {
    EXPECT_EQ(s->GetPartSeconds(p), 0.0) << Stats::GetPartName(p);
  }
  scene.Mapper->ProfileFramePartsOn();
  auto one = scene.RenderCopy();
  ASSERT_EQ(s->GetNumberOfBricks(), 1);
  ASSERT_EQ(s->GetRegionsDrawn(), 1);
  ASSERT_LE(s->GetSlicesDrawn(), 16);
  EXPECT_TRUE(s->GetPartsProfiled());
  EXPECT_EQ(s->GetTerminatedPixels(), 0);
  EXPECT_EQ(s->GetPartSeconds(Stats::PART_TERMINATION), 0.0);
  for (int p : { Stats::PART_SETUP, Stats::PART_CHORDS, Stats::PART_SLICES, Stats::PART_OUTPUT })
  {
    EXPECT_GT(s->GetPartSeconds(p), 0.0) << Stats::GetPartName(p);
  }
  EXPECT_EQ(s->GetPartSeconds(Stats::PART_REGION), 0.0); // no region of interest
  // The fragments shaded (where GL counts them): at least the covered pixels' (every covered
  // pixel has a fragment of at least one slice), and at most every slice over the window.
  if (s->GetFragmentsShaded() >= 0)
  {
    vtkIdType covered = 0;
    vtkDataArray* rgba = one->GetPointData()->GetScalars();
    for (vtkIdType i = 0; i < rgba->GetNumberOfTuples(); ++i)
    {
      covered += rgba->GetComponent(i, 3) > 0.0 ? 1 : 0;
    }
    std::cout << s->GetFragmentsShaded() << " fragments shaded, " << covered << " pixels covered, "
              << s->GetSlicesDrawn() << " slices\n";
    EXPECT_GT(covered, 1000);
    EXPECT_GE(s->GetFragmentsShaded(), covered);
    EXPECT_LE(s->GetFragmentsShaded(), static_cast<vtkIdType>(s->GetSlicesDrawn()) * 64 * 64);
  }
  std::cout << "one draw:";
  for (int p = 0; p < Stats::NUMBER_OF_PARTS; ++p)
  {
    std::cout << " " << Stats::GetPartName(p) << " " << s->GetPartSeconds(p) * 1e3 << " ms";
  }
  std::cout << "\n";
  // Bricks: draws to stop between, the tests run (the second frame between draws too).
  scene.Mapper->SetMaxMemoryInBytes(300 << 10);
  scene.Render();
  auto bricked = scene.RenderCopy();
  std::cout << s->GetNumberOfBricks() << " bricks: " << s->GetTerminatedPixels()
            << " pixels terminated, termination "
            << s->GetPartSeconds(Stats::PART_TERMINATION) * 1e3 << " ms\n";
  EXPECT_GT(s->GetNumberOfBricks(), 1);
  EXPECT_GT(s->GetTerminatedPixels(), 64 * 64 / 2);
  EXPECT_GT(s->GetPartSeconds(Stats::PART_TERMINATION), 0.0);
  const Difference d = Compare(bricked, one);
  std::cout << "bricked with termination against one draw: RMSE " << d.RMSE << ", max " << d.Max
            << "\n";
  EXPECT_LE(d.Max, 1e-4 + 2e-5);
}
