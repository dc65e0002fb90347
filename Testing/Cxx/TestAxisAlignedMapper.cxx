// vtkTextureSliceVolumeMapper, axis-aligned mode (three stacks of 2D-texture quads), measured
// against the exact integral: the slab's closed form at every angle, the fp64 reference on the
// wavelet and an MRI, the image's continuity through a stack switch, and what the mode puts on
// the GPU (no 3D texture; only the stacks a view needs, within the memory budget).
#define LAMINA_TEST_PREFIX "AxisAlignedMapper"
#include "LaminaMapperTestScene.h"

#include "vtkContourValues.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"

namespace
{
// The GL textures of the current context whose target is `target` (names 1..4096: a test's
// context holds far fewer). Asks GL itself, not the mapper.
int CountTextures(GLenum target)
{
  int count = 0;
  for (GLuint name = 1; name <= 4096; ++name)
  {
    if (glIsTexture(name))
    {
      GLint t = 0;
      glGetTextureParameteriv(name, GL_TEXTURE_TARGET, &t);
      count += static_cast<GLenum>(t) == target ? 1 : 0;
    }
  }
  while (glGetError() != GL_NO_ERROR)
  {
  }
  return count;
}

// The root mean square difference of two float results (every channel of every pixel).
double RMSDifference(vtkImageData* a, vtkImageData* b)
{
  vtkDataArray* x = a->GetPointData()->GetScalars();
  vtkDataArray* y = b->GetPointData()->GetScalars();
  EXPECT_EQ(x->GetNumberOfValues(), y->GetNumberOfValues());
  double sum = 0.0;
  const vtkIdType n = std::min(x->GetNumberOfValues(), y->GetNumberOfValues());
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double d = x->GetVariantValue(i).ToDouble() - y->GetVariantValue(i).ToDouble();
    sum += d * d;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

void AxisAligned(Scene& scene)
{
  scene.Mapper->SetSlicingModeToAxisAligned();
}
}

//==============================================================================
// 1. Slab, exact (ACCURACY.md #1, axis-aligned): a homogeneous box, face-on opacity 0.05 / 0.5 /
// 0.95, orthographic at 0, 22.5, 45 degrees azimuth and along the cube diagonal, one quad per
// voxel plane, linear interpolation: every channel of every pixel inside the silhouette within
// 2e-3 of 1 - exp(-mu L), L the exact chord. At 45 degrees and on the diagonal (all three axes
// tied) two stacks are mixed half and half (x and z, then x and y, the two lowest tied axes):
// each must be exact on its own.
TEST(AxisAlignedMapper, SlabIsExactAtEveryAngle)
{
  const auto start = std::chrono::steady_clock::now();
  const int W = 96, H = 96;
  BoxScene scene(W, H);
  ASSERT_TRUE(scene.Window);
  AxisAligned(scene);
  scene.Mapper->SetSlicesPerVoxel(1.0);
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 20, 20, 20 }, centre[3] = { 10, 10, 10 };
  for (const SlabView& v : SlabViews())
  {
    Aim(scene.Camera(), centre, v.Direction, 100.0, true, 20.0);
    const std::vector<double> chords = PixelChords(scene.Camera(), W, H, lo, hi);
    // As in the view-aligned test: the two-pixel silhouette band is left out (rays there
    // graze an edge and can fall between quads of the stack).
    const int band = 2;
    for (double faceOn : { 0.05, 0.5, 0.95 })
    {
      const double mu = scene.FaceOn(faceOn);
      vtkImageData* image = scene.Render();
      ASSERT_TRUE(scene.Stats()->GetRendered());
      ASSERT_TRUE(AllFinite(image));
      EXPECT_EQ(scene.Stats()->GetStacksDrawn(), v.Stacks) << v.Name;
      const SlabErrors s = MeasureSlab(image, chords, W, H, band, mu);
      std::cout << "slab alpha " << faceOn << " view " << v.Name << ": max error " << s.Max
                << " at " << s.Worst[0] << "," << s.Worst[1] << " over " << s.Kept
                << " interior pixels (with the rest " << s.MaxAll << "); stacks "
                << scene.Stats()->GetStacksDrawn() << " (second "
                << scene.Stats()->GetSecondStackWeight() << "), quads "
                << scene.Stats()->GetSlicesDrawn() << "\n";
      // ACCURACY.md asks max error <= 2e-3 at one quad per voxel plane, every angle (the
      // bound on other renderers). llvmpipe measures at most 1.4e-6 inside the silhouette (every
      // view, every opacity, one stack or two mixed): fp32 float noise; the bound is 1e-5.
      // The band and the background (the second bound): on another renderer a grazing ray may
      // miss its quad.
      CheckSlab(
        image, s, W, H, faceOn, v, lamina_test::Bound(1e-5, 2e-3), lamina_test::Bound(1e-5, 0.12));
    }
  }
  std::cout << "SlabIsExactAtEveryAngle: " << Seconds(start) << " s\n";
}

//==============================================================================
// Analytic optical depth (ACCURACY.md #2) and 3. peers of the ground truth (ACCURACY.md #9's
// reference half: the real data against the reference): MapperMode's tests in
// LaminaMapperTestScene.h (the bounds measured in this mode there), in the axis-aligned mode.
INSTANTIATE_TEST_SUITE_P(
  AxisAlignedMapper, MapperMode, ::testing::Values(vtkTextureSliceVolumeMapper::AXIS_ALIGNED));

//==============================================================================
// 2. The stack switch (ACCURACY.md #7): the camera orbits the wavelet from 44 to 46 degrees
// azimuth in 0.25-degree steps; the major axis changes from z to x at 45. The frame-to-frame
// change (RMS over the image) at the switch must stay within twice the median change. The
// same orbit with the blend band off shows the jump the blend removes.
TEST(AxisAlignedMapper, StackSwitchDoesNotPop)
{
  const auto start = std::chrono::steady_clock::now();
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  AxisAligned(scene);
  SetUpWavelet(scene);
  scene.Mapper->SetSlicesPerVoxel(1.0);
  const double focal[3] = { 0.5, 0.5, 0.5 };
  double ratios[2] = { 0.0, 0.0 };
  for (double bandDegrees : { 2.0, 0.0 })
  {
    scene.Mapper->SetStackBlendBand(bandDegrees);
    std::vector<vtkSmartPointer<vtkImageData>> frames;
    std::vector<int> axes;
    for (int step = 0; step <= 8; ++step)
    {
      const double azimuth = (44.0 + 0.25 * step) * Pi / 180;
      const double dir[3] = { -std::sin(azimuth) * std::cos(0.2), -std::sin(0.2),
        -std::cos(azimuth) * std::cos(0.2) };
      Aim(scene.Camera(), focal, dir, 90.0, false, 30.0);
      frames.push_back(scene.RenderCopy());
      ASSERT_TRUE(scene.Stats()->GetRendered());
      axes.push_back(scene.Stats()->GetMajorAxis());
    }
    std::vector<double> changes;
    int switchAt = -1;
    for (size_t f = 1; f < frames.size(); ++f)
    {
      changes.push_back(RMSDifference(frames[f - 1], frames[f]));
      if (axes[f] != axes[f - 1])
      {
        switchAt = static_cast<int>(f) - 1;
      }
    }
    ASSERT_GE(switchAt, 0) << "the major axis never changed between 44 and 46 degrees";
    std::vector<double> sorted = changes;
    std::sort(sorted.begin(), sorted.end());
    const double median = 0.5 * (sorted[3] + sorted[4]);
    const double ratio = changes[switchAt] / median;
    ratios[bandDegrees > 0.0 ? 0 : 1] = ratio;
    std::cout << "blend band " << bandDegrees << ": changes";
    for (double c : changes)
    {
      std::cout << " " << c;
    }
    std::cout << "; at the switch (frame " << switchAt << " -> " << switchAt + 1 << ") "
              << changes[switchAt] << " = " << ratio << " x the median " << median << "\n";
    if (bandDegrees > 0.0)
    {
      EXPECT_LE(changes[switchAt], 2.0 * median);
      WritePNG(frames[4], "switch-45");
    }
  }
  // The measurement can see a jump: without the blend the switch stands out.
  EXPECT_GT(ratios[1], ratios[0]);
  std::cout << "StackSwitchDoesNotPop: " << Seconds(start) << " s\n";
}

//==============================================================================
// 4. What the mode puts on the GPU. GL itself is asked for the context's 3D textures: none in
// the axis-aligned mode (and one as soon as the same mapper renders view-aligned, which shows
// the count sees them). A view along one axis uploads that axis's stack only; turning to another
// axis uploads that one and nothing else; a render that changes nothing uploads nothing; the
// stacks resident stay within MaxMemoryInBytes, evicting those the view does not need.
TEST(AxisAlignedMapper, UploadsOnlyTheStacksAViewNeeds)
{
  Scene scene(64, 64);
  ASSERT_TRUE(scene.Window);
  AxisAligned(scene);
  auto image = lamina_test::MakeConstantVolume(17, 1.0); // float: 4 bytes a voxel
  scene.SetInput(image);
  scene.ConstantTF(0.0, 2.0, 0.05);
  const vtkIdType volumeBytes = 17 * 17 * 17 * 4;
  const double centre[3] = { 8, 8, 8 };
  const double alongZ[3] = { 0, 0, -1 }, alongX[3] = { -1, 0, 0 }, alongY[3] = { 0, -1, 0 };

  Aim(scene.Camera(), centre, alongZ, 60.0, true, 12.0);
  scene.Render();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  EXPECT_EQ(scene.Stats()->GetMajorAxis(), 2);
  EXPECT_EQ(scene.Stats()->GetStacksUploaded(), 4);
  EXPECT_EQ(scene.Stats()->GetStacksDrawn(), 4);
  EXPECT_EQ(scene.Stats()->GetVolumeBytesUploaded(), volumeBytes);
  EXPECT_EQ(scene.Stats()->GetVolumeTextureBytes(), volumeBytes);
  EXPECT_EQ(scene.Stats()->GetSlicesDrawn(), 17);
  scene.Window->MakeCurrent();
  EXPECT_EQ(CountTextures(GL_TEXTURE_3D), 0);
  EXPECT_EQ(CountTextures(GL_TEXTURE_2D_ARRAY), 1);

  scene.Render(); // nothing changed: nothing uploaded
  EXPECT_EQ(scene.Stats()->GetStacksUploaded(), 0);
  EXPECT_EQ(scene.Stats()->GetVolumeBytesUploaded(), 0);

  Aim(scene.Camera(), centre, alongX, 60.0, true, 12.0);
  scene.Render();
  EXPECT_EQ(scene.Stats()->GetMajorAxis(), 0);
  EXPECT_EQ(scene.Stats()->GetStacksUploaded(), 1);
  EXPECT_EQ(scene.Stats()->GetVolumeTextureBytes(), 2 * volumeBytes);
  scene.Window->MakeCurrent();
  EXPECT_EQ(CountTextures(GL_TEXTURE_3D), 0);
  EXPECT_EQ(CountTextures(GL_TEXTURE_2D_ARRAY), 2);

  // A budget of one and a half volumes: the y stack evicts the two the view no longer needs.
  scene.Mapper->SetMaxMemoryInBytes(volumeBytes * 3 / 2);
  Aim(scene.Camera(), centre, alongY, 60.0, true, 12.0);
  scene.Render();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  EXPECT_EQ(scene.Stats()->GetStacksUploaded(), 2);
  EXPECT_EQ(scene.Stats()->GetVolumeTextureBytes(), volumeBytes);
  scene.Window->MakeCurrent();
  EXPECT_EQ(CountTextures(GL_TEXTURE_2D_ARRAY), 1);

  // Below one volume: stacks of bricks (TestStress and TestBricking measure the picture), still
  // no 3D texture, and what is resident stays within the budget.
  scene.Mapper->SetMaxMemoryInBytes(volumeBytes - 1);
  Aim(scene.Camera(), centre, alongZ, 60.0, true, 12.0);
  lamina_test::ErrorObserver errors(scene.Mapper); // for the rest of the test
  {
    lamina_test::CaptureVTKOutput output;
    scene.Render();
    EXPECT_EQ(output.Text(), "");
  }
  EXPECT_EQ(errors.Count, 0);
  EXPECT_TRUE(scene.Stats()->GetRendered());
  EXPECT_GT(scene.Stats()->GetNumberOfBricks(), 1);
  EXPECT_LE(scene.Stats()->GetVolumeTextureBytes(), volumeBytes - 1);
  scene.Window->MakeCurrent();
  EXPECT_EQ(CountTextures(GL_TEXTURE_3D), 0);
  EXPECT_GT(CountTextures(GL_TEXTURE_2D_ARRAY), 1);

  // The control: the same mapper, view-aligned, holds one 3D texture and no stacks.
  scene.Mapper->SetMaxMemoryInBytes(vtkIdType(1) << 30);
  scene.Mapper->SetSlicingModeToViewAligned();
  scene.Render();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  scene.Window->MakeCurrent();
  EXPECT_EQ(CountTextures(GL_TEXTURE_3D), 1);
  EXPECT_EQ(CountTextures(GL_TEXTURE_2D_ARRAY), 0);
  EXPECT_EQ(errors.Count, 0);
}

//==============================================================================
// 5. Over- and subsampling, nearest and linear: the four cases of the seed's figure on a coarse
// field (not interpolated / interpolated, 1 / 8 quads per voxel), and what tells them apart.
// With nearest interpolation, 8 quads per plane take the planes' values (each plane 8 times):
// the image differs from the linear one, which converges on the reference as quads are added.
TEST(AxisAlignedMapper, OversamplingAndInterpolation)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  AxisAligned(scene);
  // A Gaussian blob sampled coarsely (9^3): the planes show.
  auto blob = Field(9,
    [](double x, double y, double z)
    {
      const double r2 = (x - 4) * (x - 4) + (y - 4) * (y - 4) + (z - 4) * (z - 4);
      return std::exp(-r2 / 8.0);
    });
  scene.SetInput(blob);
  scene.Color->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
  scene.Color->AddRGBPoint(1.0, 1.0, 0.8, 0.2);
  scene.Opacity->AddPoint(0.0, 0.0);
  scene.Opacity->AddPoint(1.0, 0.6);
  const double focal[3] = { 4, 4, 4 }, dir[3] = { -0.5, -0.35, -1.0 };
  Aim(scene.Camera(), focal, dir, 40.0, false, 25.0);
  double errors[2][2]; // [nearest/linear][1/8 quads per voxel]
  for (int linear = 0; linear < 2; ++linear)
  {
    scene.Property->SetInterpolationType(
      linear ? VTK_LINEAR_INTERPOLATION : VTK_NEAREST_INTERPOLATION);
    for (int k = 0; k < 2; ++k)
    {
      const double spv = k ? 8.0 : 1.0;
      scene.Mapper->SetSlicesPerVoxel(spv);
      vtkImageData* image = scene.Render();
      ASSERT_TRUE(scene.Stats()->GetRendered());
      EXPECT_EQ(scene.Stats()->GetSlicesDrawn(), k ? 65 : 9);
      auto ref = scene.Reference();
      vtkNew<vtkLaminaImageCompare> cmp;
      ASSERT_TRUE(cmp->Compare(image, ref));
      errors[linear][k] = cmp->GetRMSE();
      std::cout << (linear ? "linear" : "nearest") << " " << spv
                << " quads per voxel: rmse vs reference " << cmp->GetRMSE() << "\n";
      WritePNG(image, std::string(linear ? "linear" : "nearest") + "-" + (k ? "8" : "1"));
    }
  }
  // Linear interpolation converges with oversampling; nearest interpolation is a different
  // (blockier) picture whatever the rate, and the reference integrator agrees with each.
  EXPECT_LT(errors[1][1], 0.5 * errors[1][0]);
  EXPECT_LT(errors[1][1], 4e-3);
  EXPECT_LT(errors[0][1], 4e-3);
}

//==============================================================================
// 6. GL state is left as found, on every path of both modes: the mapper is rendered directly
// (inside a frame the window has set up) and the state GL reports before and after must match:
// capabilities, blend function and equations, depth mask, viewport, clear colour, the active
// unit and every unit's 1D/2D/3D/2D-array bindings, framebuffer bindings, unpack alignment.
namespace
{
std::vector<GLint> GLStateNow()
{
  std::vector<GLint> s;
  for (GLenum cap : { GL_BLEND, GL_DEPTH_TEST, GL_CULL_FACE, GL_SCISSOR_TEST })
  {
    s.push_back(glIsEnabled(cap));
  }
  for (GLenum q : { GL_BLEND_SRC_RGB, GL_BLEND_DST_RGB, GL_BLEND_SRC_ALPHA, GL_BLEND_DST_ALPHA,
         GL_BLEND_EQUATION_RGB, GL_BLEND_EQUATION_ALPHA, GL_DEPTH_WRITEMASK, GL_DEPTH_FUNC,
         GL_ACTIVE_TEXTURE, GL_DRAW_FRAMEBUFFER_BINDING, GL_READ_FRAMEBUFFER_BINDING,
         GL_UNPACK_ALIGNMENT })
  {
    GLint v = 0;
    glGetIntegerv(q, &v);
    s.push_back(v);
  }
  GLint viewport[4];
  glGetIntegerv(GL_VIEWPORT, viewport);
  s.insert(s.end(), viewport, viewport + 4);
  GLfloat clear[5];
  glGetFloatv(GL_COLOR_CLEAR_VALUE, clear);
  glGetFloatv(GL_DEPTH_CLEAR_VALUE, clear + 4);
  for (GLfloat c : clear)
  {
    s.push_back(static_cast<GLint>(c * 1e6f));
  }
  GLint active = 0;
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  for (int unit = 0; unit < 16; ++unit)
  {
    glActiveTexture(GL_TEXTURE0 + unit);
    for (GLenum b : { GL_TEXTURE_BINDING_1D, GL_TEXTURE_BINDING_2D, GL_TEXTURE_BINDING_3D,
           GL_TEXTURE_BINDING_2D_ARRAY })
    {
      GLint v = 0;
      glGetIntegerv(b, &v);
      s.push_back(v);
    }
  }
  glActiveTexture(static_cast<GLenum>(active));
  return s;
}
}

TEST(AxisAlignedMapper, LeavesGLStateAsFound)
{
  Scene scene(64, 64);
  ASSERT_TRUE(scene.Window);
  SetUpWavelet(scene);
  const double focal[3] = { 0.5, 0.5, 0.5 };
  struct Path
  {
    const char* Name;
    int Mode;
    double Azimuth; // degrees about y
    vtkIdType Budget;
    int Blend;
    bool Renders;
  } paths[] = {
    { "view-aligned", vtkTextureSliceVolumeMapper::VIEW_ALIGNED, 30, vtkIdType(1) << 30,
      vtkVolumeMapper::COMPOSITE_BLEND, true },
    { "one stack", vtkTextureSliceVolumeMapper::AXIS_ALIGNED, 30, vtkIdType(1) << 30,
      vtkVolumeMapper::COMPOSITE_BLEND, true },
    { "two stacks", vtkTextureSliceVolumeMapper::AXIS_ALIGNED, 44.5, vtkIdType(1) << 30,
      vtkVolumeMapper::COMPOSITE_BLEND, true },
    { "axis-aligned bricked", vtkTextureSliceVolumeMapper::AXIS_ALIGNED, 30, 20000,
      vtkVolumeMapper::COMPOSITE_BLEND, true },
    { "isosurface with depth", vtkTextureSliceVolumeMapper::VIEW_ALIGNED, 30, vtkIdType(1) << 30,
      vtkVolumeMapper::ISOSURFACE_BLEND, true },
    { "view-aligned bricked", vtkTextureSliceVolumeMapper::VIEW_ALIGNED, 30, 20000,
      vtkVolumeMapper::COMPOSITE_BLEND, true },
    { "view-aligned MIP bricked", vtkTextureSliceVolumeMapper::VIEW_ALIGNED, 30, 20000,
      vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, true },
    { "isosurface bricked", vtkTextureSliceVolumeMapper::VIEW_ALIGNED, 30, 20000,
      vtkVolumeMapper::ISOSURFACE_BLEND, true },
    { "refused (slice blend without a plane)", vtkTextureSliceVolumeMapper::AXIS_ALIGNED, 30,
      vtkIdType(1) << 30, vtkVolumeMapper::SLICE_BLEND, false },
  };
  scene.Property->GetIsoSurfaceValues()->SetValue(0, 150.0);
  lamina_test::ErrorObserver errors(scene.Mapper);
  lamina_test::CaptureVTKOutput output;
  for (const Path& p : paths)
  {
    scene.Mapper->SetSlicingMode(p.Mode);
    scene.Mapper->SetMaxMemoryInBytes(p.Budget);
    scene.Mapper->SetBlendMode(p.Blend);
    const double a = p.Azimuth * Pi / 180;
    const double dir[3] = { -std::sin(a), -0.2, -std::cos(a) };
    Aim(scene.Camera(), focal, dir, 90.0, false, 30.0);
    scene.Render(); // sets the window up (and uploads)
    scene.Window->MakeCurrent();
    // Where a render draws the volume: the window's render framebuffer (with depth).
    auto* window = vtkOpenGLRenderWindow::SafeDownCast(scene.Window);
    ASSERT_TRUE(window && window->GetRenderFramebuffer());
    window->GetState()->PushFramebufferBindings();
    window->GetRenderFramebuffer()->Bind();
    const std::vector<GLint> before = GLStateNow();
    scene.Mapper->Render(scene.Renderer, scene.Volume);
    EXPECT_EQ(scene.Stats()->GetRendered(), p.Renders) << p.Name;
    if (std::string(p.Name).find("bricked") != std::string::npos)
    {
      EXPECT_GT(scene.Stats()->GetNumberOfBricks(), 1) << p.Name;
    }
    if (std::string(p.Name) == "two stacks")
    {
      EXPECT_EQ(scene.Stats()->GetStacksDrawn(), 5) << p.Name;
    }
    const std::vector<GLint> after = GLStateNow();
    ASSERT_EQ(before.size(), after.size());
    for (size_t i = 0; i < before.size(); ++i)
    {
      EXPECT_EQ(before[i], after[i]) << p.Name << ": GL state value " << i << " changed";
    }
    window->GetState()->PopFramebufferBindings();
  }
  EXPECT_EQ(
    errors.Count, 2); // the slice blend without a plane: the window's render and the direct one
  // Nothing else was reported (a warning, e.g. of an unreadable depth buffer, fails the test).
  EXPECT_EQ(output.Text().find("Warning"), std::string::npos) << output.Text();
}

//==============================================================================
// 7. Coarse slices shade only the pixels their slabs reach: each axis-aligned quad is fitted to
// what its slab of the box projects to (vtkAxisAlignedSliceGeometry::SetFitQuadsToSlabs), and
// so is each view-aligned slice (not cut from the box grown by a spacing): no margin that
// scales with the spacing. One slice for the whole box shades little more than the box's
// footprint (both modes covered the whole window before), and the picture of a homogeneous
// box, one exact slab per pixel, still matches the reference at every pixel.
TEST(AxisAlignedMapper, CoarseSlicesShadeOnlyTheirSlabsPixels)
{
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  scene.SetInput(Field(33, [](double, double, double) { return 0.5; }));
  scene.Color->AddRGBPoint(0.0, 0.9, 0.6, 0.2);
  scene.Color->AddRGBPoint(1.0, 0.9, 0.6, 0.2);
  scene.Opacity->AddPoint(0.0, 0.03);
  scene.Opacity->AddPoint(1.0, 0.03);
  scene.Mapper->ProfileFramePartsOn();
  scene.Mapper->SetSlabsPerPolygon(1);
  const double focal[3] = { 16, 16, 16 }, dir[3] = { -0.45, -0.3, -1.0 };
  for (int mode :
    { vtkTextureSliceVolumeMapper::AXIS_ALIGNED, vtkTextureSliceVolumeMapper::VIEW_ALIGNED })
  {
    scene.Mapper->SetSlicingMode(mode);
    for (bool parallel : { false, true })
    {
      const std::string name =
        std::string(mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? "slice2d " : "slice3d ") +
        (parallel ? "parallel" : "perspective");
      Aim(scene.Camera(), focal, dir, 110.0, parallel, 30.0);
      scene.Mapper->SetSlicesPerVoxel(0.02); // one quad, or a few slices
      vtkImageData* image = scene.Render();
      vtkTextureSliceRenderStatistics* s = scene.Stats();
      ASSERT_TRUE(s->GetRendered()) << name;
      ASSERT_LE(s->GetSlicesDrawn(), 4) << name;
      vtkIdType covered = 0;
      vtkDataArray* rgba = image->GetPointData()->GetScalars();
      for (vtkIdType i = 0; i < rgba->GetNumberOfTuples(); ++i)
      {
        covered += rgba->GetComponent(i, 3) > 0.0 ? 1 : 0;
      }
      auto ref = scene.Reference();
      vtkNew<vtkLaminaImageCompare> cmp;
      ASSERT_TRUE(cmp->Compare(image, ref));
      std::cout << name << ": " << s->GetSlicesDrawn() << " slices, " << s->GetPolygonsDrawn()
                << " polygons, " << s->GetFragmentsShaded() << " fragments for " << covered
                << " covered pixels of " << 96 * 96 << "; against the reference RMSE "
                << cmp->GetRMSE() << ", max " << cmp->GetMaxAbsError() << "\n";
      EXPECT_GT(covered, 96 * 96 / 8) << name;
      EXPECT_LT(covered, 96 * 96 * 3 / 4) << name;
      if (s->GetFragmentsShaded() >= 0)
      {
        // Each slice's fitted polygon: a little more than the footprint.
        EXPECT_GE(s->GetFragmentsShaded(), covered) << name;
        EXPECT_LE(s->GetFragmentsShaded(), covered * 3 / 2 * s->GetPolygonsDrawn()) << name;
      }
      EXPECT_LE(cmp->GetMaxAbsError(), 2e-5) << name;
    }
  }
}
