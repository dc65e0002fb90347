// The stress suite (ACCURACY.md items 15-23, ctest label "stress"): extreme data, geometry,
// cameras, windows and slice rates, in both slicing modes, each compared with the fp64
// reference integrator on the same data or with the unit-scale version of the same scene; after
// every render no pixel is NaN and no GL error is left set; the same frame rendered again is
// bit-identical; rendering and releasing leaves no GL object behind.
#define LAMINA_TEST_PREFIX "Stress"
#include "LaminaMapperTestScene.h"

#include "vtkCharArray.h"
#include "vtkContourValues.h"
#include "vtkDoubleArray.h"
#include "vtkIntArray.h"
#include "vtkLongLongArray.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkShortArray.h"
#include "vtkSignedCharArray.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedIntArray.h"
#include "vtkUnsignedLongLongArray.h"
#include "vtkUnsignedShortArray.h"

#include <map>

namespace
{
const int Modes[2] = { vtkTextureSliceVolumeMapper::VIEW_ALIGNED,
  vtkTextureSliceVolumeMapper::AXIS_ALIGNED };
const char* ModeName(int mode)
{
  return mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? "slice2d" : "slice3d";
}

// A smooth blob in [0, 1] on n^3 points (unit spacing, origin 0).
double Blob(double x, double y, double z, int n)
{
  const double c = 0.5 * (n - 1), s = 0.3 * (n - 1);
  return std::exp(-((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c)) / (s * s));
}

// The blob stored as `type`: value = offset + scale * blob (rounded for integer types).
vtkSmartPointer<vtkImageData> TypedBlob(int type, int n, double offset, double scale)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  vtkSmartPointer<vtkDataArray> a;
  a.TakeReference(vtkDataArray::CreateDataArray(type));
  a->SetName("blob");
  a->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  const bool integer = type != VTK_FLOAT && type != VTK_DOUBLE;
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const double v = offset + scale * Blob(i, j, k, n);
        a->SetComponent(
          (static_cast<vtkIdType>(k) * n + j) * n + i, 0, integer ? std::round(v) : v);
      }
    }
  }
  image->GetPointData()->SetScalars(a);
  return image;
}

// A colour ramp and an opacity ramp over [lo, hi] (opacity per unit distance up to `alpha`).
void RampTF(Scene& scene, double lo, double hi, double alpha = 0.2)
{
  scene.Color->RemoveAllPoints();
  scene.Color->AddRGBPoint(lo, 0.1, 0.2, 0.9);
  scene.Color->AddRGBPoint(lo + 0.5 * (hi - lo), 0.9, 0.9, 0.3);
  scene.Color->AddRGBPoint(hi, 0.9, 0.1, 0.1);
  scene.Opacity->RemoveAllPoints();
  scene.Opacity->AddPoint(lo, 0.0);
  scene.Opacity->AddPoint(hi, alpha);
}

// Looks at the image's centre from azimuth 30, elevation 20, at `distance` radii.
void LookAtImage(Scene& scene, bool parallel, double distance = 3.0, double angle = 30.0)
{
  double c[3];
  const double r = BoundingSphere(scene.Image, c);
  const double dir[3] = { -std::sin(30 * Pi / 180) * std::cos(20 * Pi / 180),
    -std::sin(20 * Pi / 180), -std::cos(30 * Pi / 180) * std::cos(20 * Pi / 180) };
  Aim(scene.Camera(), c, dir, distance * r, parallel, parallel ? 1.1 * r : angle);
}

// Renders, checks what every stress render must hold (rendered, finite, no GL error left), and
// returns a copy of the float result.
vtkSmartPointer<vtkImageData> RenderChecked(Scene& scene, const std::string& label)
{
  auto image = scene.RenderCopy();
  EXPECT_TRUE(scene.Stats()->GetRendered()) << label;
  int dims[3] = { 0, 0, 0 };
  image->GetDimensions(dims);
  if (dims[0] == scene.W && dims[1] == scene.H)
  {
    EXPECT_TRUE(AllFinite(image)) << label << ": a NaN or Inf pixel";
  }
  scene.Window->MakeCurrent();
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR)) << label << ": a GL error left set";
  return image;
}

// The render against the reference integrator: RMSE within `bound`; returns the RMSE.
double AgainstReference(Scene& scene, const std::string& label, double bound)
{
  auto image = RenderChecked(scene, label);
  auto ref = scene.Reference();
  vtkNew<vtkLaminaImageCompare> cmp;
  EXPECT_TRUE(cmp->Compare(image, ref)) << label;
  std::cout << label << ": RMSE against the reference " << cmp->GetRMSE() << ", max "
            << cmp->GetMaxAbsError() << "\n";
  EXPECT_LE(cmp->GetRMSE(), bound) << label;
  if (cmp->GetRMSE() > bound)
  {
    std::string file = label;
    std::replace(file.begin(), file.end(), ' ', '-');
    WritePNG(image, file);
    WritePNG(ref, file + "-reference");
  }
  return cmp->GetRMSE();
}

double Difference(vtkImageData* a, vtkImageData* b)
{
  vtkNew<vtkLaminaImageCompare> cmp;
  EXPECT_TRUE(cmp->Compare(a, b));
  return cmp->GetRMSE();
}

// Live GL objects of the current context by kind (names 1..4096: a test context has fewer).
std::map<std::string, int> CountGLObjects()
{
  std::map<std::string, int> n;
  for (GLuint name = 1; name <= 4096; ++name)
  {
    n["textures"] += glIsTexture(name) ? 1 : 0;
    n["buffers"] += glIsBuffer(name) ? 1 : 0;
    n["framebuffers"] += glIsFramebuffer(name) ? 1 : 0;
    n["vertex arrays"] += glIsVertexArray(name) ? 1 : 0;
    n["queries"] += glIsQuery(name) ? 1 : 0;
  }
  return n;
}
}

//==============================================================================
// 15. Every scalar type, shifted and scaled ranges: against the reference on the same data, and
// against the float blob on [0, 1] (the same picture after normalisation, up to the integer
// types' rounding).
TEST(Stress, EveryScalarTypeShiftedAndScaled)
{
  struct Type
  {
    int Id;
    double Offset, Scale;
  } types[] = {
    { VTK_CHAR, -100, 200 },
    { VTK_SIGNED_CHAR, -120, 240 },
    { VTK_UNSIGNED_CHAR, 20, 220 },
    { VTK_SHORT, -30000, 60000 },
    { VTK_UNSIGNED_SHORT, 1000, 60000 },
    { VTK_INT, -2e9, 4e9 },
    { VTK_UNSIGNED_INT, 1e9, 3e9 },
    { VTK_LONG_LONG, -4e15, 8e15 },
    { VTK_UNSIGNED_LONG_LONG, 1e18, 8e18 },
    { VTK_FLOAT, 1e6, 1e3 },
    { VTK_DOUBLE, 1e9, 1e-3 },
  };
  const int n = 17;
  for (int mode : Modes)
  {
    Scene scene(48, 48);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    scene.Mapper->SetSlicesPerVoxel(2.0);
    scene.SetInput(TypedBlob(VTK_FLOAT, n, 0.0, 1.0));
    RampTF(scene, 0.0, 1.0);
    LookAtImage(scene, false);
    auto unit = RenderChecked(scene, "unit float");
    for (const Type& t : types)
    {
      scene.SetInput(TypedBlob(t.Id, n, t.Offset, t.Scale));
      RampTF(scene, t.Offset, t.Offset + t.Scale);
      const std::string label = std::string(ModeName(mode)) + " " +
        vtkImageScalarTypeNameMacro(t.Id) + " [" + std::to_string(t.Offset) + ", +" +
        std::to_string(t.Scale) + "]";
      AgainstReference(scene, label, 2e-3);
      auto image = RenderChecked(scene, label);
      const double d = Difference(image, unit);
      std::cout << label << ": RMSE against the unit float scene " << d << "\n";
      // 8-bit data rounds the blob to 1/200 of the range: up to 3e-3 in the picture.
      EXPECT_LE(d, t.Scale <= 255 ? 4e-3 : 2e-4) << label;
    }
  }
}

//==============================================================================
// 16. NaN and +-Inf voxels are transparent, an all-NaN volume draws nothing: no NaN pixel, the
// reference's picture (which leaves every cell touching a non-finite value transparent too).
TEST(Stress, NonFiniteVoxels)
{
  const int n = 17;
  for (int mode : Modes)
  {
    Scene scene(48, 48);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    scene.Mapper->SetSlicesPerVoxel(2.0);
    auto image = TypedBlob(VTK_FLOAT, n, 0.0, 1.0);
    vtkDataArray* a = image->GetPointData()->GetScalars();
    const double specials[3] = { std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
    for (vtkIdType t = 0; t < a->GetNumberOfTuples(); t += 97)
    {
      a->SetComponent(t, 0, specials[(t / 97) % 3]);
    }
    scene.SetInput(image);
    RampTF(scene, 0.0, 1.0);
    LookAtImage(scene, false);
    // Linear interpolation makes every sample whose filter touches a non-finite voxel
    // transparent; the reference leaves the cells touching one transparent: the same cells, up
    // to where each samples inside them.
    AgainstReference(scene, std::string(ModeName(mode)) + " NaN/Inf voxels", 1e-2);
    auto nan = TypedBlob(VTK_FLOAT, n, 0.0, 1.0);
    nan->GetPointData()->GetScalars()->Fill(std::numeric_limits<double>::quiet_NaN());
    scene.SetInput(nan);
    auto empty = RenderChecked(scene, std::string(ModeName(mode)) + " all NaN");
    double maxAlpha = 0.0;
    for (int j = 0; j < 48 && empty->GetNumberOfPoints() > 0; ++j)
    {
      for (int i = 0; i < 48; ++i)
      {
        maxAlpha = std::max(maxAlpha, Pixel(empty, i, j, 3));
      }
    }
    EXPECT_EQ(maxAlpha, 0.0) << ModeName(mode) << " all NaN draws nothing";
  }
}

//==============================================================================
// 17. A constant field, a range of width 1e-12 and double data 1e9 + [0, 1e-3]: finite and right
// (the reference on the same data; the two narrow ranges also against the unit scene).
TEST(Stress, DegenerateRanges)
{
  const int n = 17;
  for (int mode : Modes)
  {
    Scene scene(48, 48);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    scene.Mapper->SetSlicesPerVoxel(2.0);
    const std::string m = ModeName(mode);
    scene.SetInput(lamina_test::MakeConstantVolume(n, 5.0));
    scene.ConstantTF(4.0, 6.0, 0.05);
    LookAtImage(scene, false);
    AgainstReference(scene, m + " constant field", 1e-4);
    scene.SetInput(TypedBlob(VTK_FLOAT, n, 0.0, 1.0));
    RampTF(scene, 0.0, 1.0);
    auto unit = RenderChecked(scene, m + " unit");
    for (double offset : { 1.0, 1e9 })
    {
      const double width = offset == 1.0 ? 1e-12 : 1e-3;
      scene.SetInput(TypedBlob(VTK_DOUBLE, n, offset, width));
      RampTF(scene, offset, offset + width);
      const std::string label =
        m + " double " + std::to_string(offset) + " + [0, " + std::to_string(width) + "]";
      auto image = RenderChecked(scene, label);
      const double d = Difference(image, unit);
      std::cout << label << ": RMSE against the unit scene " << d << "\n";
      EXPECT_LE(d, 2e-4) << label;
    }
  }
}

//==============================================================================
// 18. Spacing 1e-6 ... 1e6, origin 1e9: the same picture as the unit scene (the camera scaled
// and moved alike); anisotropic 1:1:20 and a flipped direction matrix: against the reference.
TEST(Stress, ExtremeGeometry)
{
  const int n = 17;
  for (int mode : Modes)
  {
    Scene scene(48, 48);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    scene.Mapper->SetSlicesPerVoxel(2.0);
    const std::string m = ModeName(mode);
    auto image = TypedBlob(VTK_FLOAT, n, 0.0, 1.0);
    scene.SetInput(image);
    RampTF(scene, 0.0, 1.0);
    LookAtImage(scene, false);
    auto unit = RenderChecked(scene, m + " unit");
    for (double s : { 1e-6, 1e-3, 1e3, 1e6 })
    {
      image->SetSpacing(s, s, s);
      scene.Property->SetScalarOpacityUnitDistance(s);
      LookAtImage(scene, false);
      const std::string label = m + " spacing " + std::to_string(s);
      const double d = Difference(RenderChecked(scene, label), unit);
      std::cout << label << ": RMSE against the unit scene " << d << "\n";
      EXPECT_LE(d, 2e-4) << label;
    }
    image->SetSpacing(1, 1, 1);
    scene.Property->SetScalarOpacityUnitDistance(1.0);
    for (double o : { 1e6, 1e9 })
    {
      image->SetOrigin(o, -o, o);
      LookAtImage(scene, false);
      const std::string label = m + " origin " + std::to_string(o);
      const double d = Difference(RenderChecked(scene, label), unit);
      std::cout << label << ": RMSE against the unit scene " << d << "\n";
      // Far from the origin the camera itself is in float on the GPU (VTK's matrices): a
      // fraction of a pixel of shift at 1e9 shows at the blob's edges.
      EXPECT_LE(d, o < 1e7 ? 2e-4 : 5e-3) << label;
    }
    image->SetOrigin(0, 0, 0);
    image->SetSpacing(1.0, 1.0, 20.0);
    LookAtImage(scene, false);
    AgainstReference(scene, m + " anisotropic 1:1:20", 2e-3);
    image->SetSpacing(1, 1, 1);
    const double flip[9] = { -1, 0, 0, 0, 1, 0, 0, 0, -1 };
    image->SetDirectionMatrix(flip);
    LookAtImage(scene, false);
    AgainstReference(scene, m + " flipped direction matrix", 2e-3);
    const double identity[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    image->SetDirectionMatrix(identity);
  }
}

//==============================================================================
// 19. Volumes 1, 2 and 3 voxels thick along each axis (cell data for 1: one cell; point data for
// 2 and 3), face-on and edge-on: the reference's picture, face-on the exact alpha.
TEST(Stress, ThinVolumes)
{
  for (int mode : Modes)
  {
    Scene scene(48, 48);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    const std::string m = ModeName(mode);
    for (int thick : { 1, 2, 3 })
    {
      for (int axis = 0; axis < 3; ++axis)
      {
        int dims[3] = { 17, 17, 17 };
        auto image = vtkSmartPointer<vtkImageData>::New();
        vtkNew<vtkFloatArray> a;
        a->SetName("one");
        if (thick == 1)
        {
          dims[axis] = 2; // one cell
          image->SetDimensions(dims);
          a->SetNumberOfTuples(image->GetNumberOfCells());
          a->FillValue(1.0f);
          image->GetCellData()->SetScalars(a);
        }
        else
        {
          dims[axis] = thick;
          image->SetDimensions(dims);
          a->SetNumberOfTuples(image->GetNumberOfPoints());
          a->FillValue(1.0f);
          image->GetPointData()->SetScalars(a);
        }
        scene.SetInput(image);
        scene.ConstantTF(0.0, 2.0, 0.3);
        for (bool faceOn : { true, false })
        {
          double b[6];
          image->GetBounds(b);
          const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
          double dir[3] = { 0, 0, 0 };
          dir[axis] = -1.0;
          if (!faceOn)
          {
            dir[(axis + 1) % 3] = -1.0; // 45 degrees: through the slab's edge
          }
          Aim(scene.Camera(), c, dir, 60.0, true, 12.0);
          const std::string label = m + " " + std::to_string(thick) + " voxel" +
            (thick > 1 ? "s" : "") + " thick along " + "xyz"[axis] +
            (faceOn ? ", face-on" : ", edge-on");
          AgainstReference(scene, label, 2e-3);
          if (faceOn)
          {
            // The centre pixel: thickness (1 for one cell, thick - 1 for points) at alpha 0.3
            // per unit distance.
            auto img = RenderChecked(scene, label);
            const double L = thick == 1 ? 1.0 : thick - 1.0;
            const double exact = 1.0 - std::pow(0.7, L);
            EXPECT_NEAR(Pixel(img, 24, 24, 3), exact, 2e-3) << label;
          }
        }
      }
    }
  }
}

//==============================================================================
// 20. Cameras: inside the volume, the near plane cutting it, extreme zoom (a few voxels fill the
// window), a very wide angle (160 degrees): against the reference. Windows of 1x1 (the reference
// of the same pixel) and 4096x4096 (its pixels averaged 16x16 against a 256x256 render).
TEST(Stress, ExtremeCamerasAndWindows)
{
  const int n = 17;
  for (int mode : Modes)
  {
    const std::string m = ModeName(mode);
    {
      Scene scene(48, 48);
      ASSERT_TRUE(scene.Window);
      scene.Mapper->SetSlicingMode(mode);
      scene.Mapper->SetSlicesPerVoxel(2.0);
      scene.SetInput(TypedBlob(VTK_FLOAT, n, 0.0, 1.0));
      RampTF(scene, 0.0, 1.0);
      const double centre[3] = { 8, 8, 8 }, dir[3] = { -0.3, -0.2, -1.0 };
      Aim(scene.Camera(), centre, dir, 3.0, false, 60.0); // the eye inside the volume
      AgainstReference(scene, m + " camera inside", 3e-3);
      // The near plane 4 units in front of the eye, inside the volume (these tests never reset
      // the clipping range: the camera keeps it).
      scene.Camera()->SetClippingRange(4.0, 100.0);
      AgainstReference(scene, m + " near plane cutting", 3e-3);
      EXPECT_EQ(scene.Camera()->GetClippingRange()[0], 4.0);
      scene.Camera()->SetClippingRange(0.01, 1000.01);
      Aim(scene.Camera(), centre, dir, 40.0, true, 0.5); // a window's width: one voxel
      AgainstReference(scene, m + " extreme zoom", 3e-3);
      Aim(scene.Camera(), centre, dir, 12.0, false, 160.0);
      AgainstReference(scene, m + " 160-degree view angle", 3e-3);
    }
    {
      Scene one(1, 1);
      ASSERT_TRUE(one.Window);
      one.Mapper->SetSlicingMode(mode);
      one.SetInput(TypedBlob(VTK_FLOAT, n, 0.0, 1.0));
      RampTF(one, 0.0, 1.0);
      LookAtImage(one, false);
      // One pixel: the modes' own accuracy at one slice per voxel (issue 3: 2e-3, issue 4:
      // 4e-3).
      AgainstReference(one, m + " 1x1 window", mode == Modes[0] ? 2e-3 : 4e-3);
    }
  }
  // 4096^2 (llvmpipe: a few seconds a frame): averaged down, the 256^2 picture.
  Scene big(4096, 4096), small(256, 256);
  ASSERT_TRUE(big.Window && small.Window);
  for (Scene* s : { &big, &small })
  {
    s->SetInput(TypedBlob(VTK_FLOAT, 9, 0.0, 1.0));
    RampTF(*s, 0.0, 1.0);
    LookAtImage(*s, true);
  }
  auto b = RenderChecked(big, "4096x4096");
  auto sm = RenderChecked(small, "256x256");
  double sum = 0.0;
  for (int j = 0; j < 256; ++j)
  {
    for (int i = 0; i < 256; ++i)
    {
      double avg = 0.0;
      for (int dj = 0; dj < 16; ++dj)
      {
        for (int di = 0; di < 16; ++di)
        {
          avg += Pixel(b, 16 * i + di, 16 * j + dj, 3);
        }
      }
      avg /= 256.0;
      sum += (avg - Pixel(sm, i, j, 3)) * (avg - Pixel(sm, i, j, 3));
    }
  }
  const double rmse = std::sqrt(sum / (256.0 * 256.0));
  std::cout << "4096x4096 averaged 16x16 against 256x256: alpha RMSE " << rmse << "\n";
  EXPECT_LE(rmse, 5e-3);
}

//==============================================================================
// Slices per voxel from 0.01 to 16 (thousands of slices), opacity near 0 and exactly 1: against
// the reference. 23: the same frame rendered again is bit-identical.
TEST(Stress, RatesOpacitiesAndRepeatability)
{
  for (int mode : Modes)
  {
    const std::string m = ModeName(mode);
    Scene scene(48, 48);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    scene.SetInput(TypedBlob(VTK_FLOAT, 129, 0.0, 1.0));
    RampTF(scene, 0.0, 1.0, 0.05);
    LookAtImage(scene, false);
    for (double spv : { 0.01, 0.1, 16.0 })
    {
      scene.Mapper->SetSlicesPerVoxel(spv);
      // 0.01 per voxel: two to five slices for 129 planes, each standing for a slab of 100
      // voxels sampled once (first order): a coarse but finite picture.
      AgainstReference(scene, m + " " + std::to_string(spv) + " slices per voxel",
        spv < 0.05 ? 0.2 : (spv < 1.0 ? 1e-2 : 2e-3));
      std::cout << "  slices drawn " << scene.Stats()->GetSlicesDrawn() << "\n";
    }
    scene.Mapper->SetSlicesPerVoxel(1.0);
    scene.SetInput(TypedBlob(VTK_FLOAT, 17, 0.0, 1.0));
    LookAtImage(scene, false);
    for (double alpha : { 1e-6, 1.0 })
    {
      RampTF(scene, 0.0, 1.0, alpha);
      scene.Opacity->RemoveAllPoints();
      scene.Opacity->AddPoint(0.0, alpha);
      scene.Opacity->AddPoint(1.0, alpha);
      // Opacity 1: the ray is opaque at its entry; a slab's one sample lies up to half a slab
      // inside, so the colour there differs from the entry's by the colour gradient (5e-3).
      AgainstReference(scene, m + " opacity " + std::to_string(alpha), alpha < 1.0 ? 2e-3 : 5e-3);
    }
    RampTF(scene, 0.0, 1.0);
    auto first = RenderChecked(scene, m + " repeat");
    for (int r = 0; r < 4; ++r)
    {
      auto again = RenderChecked(scene, m + " repeat");
      vtkNew<vtkLaminaImageCompare> cmp;
      ASSERT_TRUE(cmp->Compare(first, again));
      EXPECT_EQ(cmp->GetMaxAbsError(), 0.0) << m << ": render " << r + 2 << " differs";
    }
  }
}

//==============================================================================
// Rendering in both modes and every blend mode, then releasing the mapper's resources, leaves
// the context with the GL objects it had before.
TEST(Stress, NoLeakedGLObjects)
{
  Scene scene(48, 48);
  ASSERT_TRUE(scene.Window);
  scene.SetInput(TypedBlob(VTK_FLOAT, 17, 0.0, 1.0));
  RampTF(scene, 0.0, 1.0);
  LookAtImage(scene, false);
  scene.Volume->VisibilityOff();
  scene.Window->Render(); // VTK's own objects for an empty frame
  scene.Window->MakeCurrent();
  // The window's shared full-screen quad buffer, which VTK's quad helpers (ours too) use and
  // the window owns.
  vtkOpenGLRenderWindow::SafeDownCast(scene.Window)->GetTQuad2DVBO();
  const std::map<std::string, int> before = CountGLObjects();
  scene.Volume->VisibilityOn();
  for (int mode : Modes)
  {
    scene.Mapper->SetSlicingMode(mode);
    for (int blend : { vtkVolumeMapper::COMPOSITE_BLEND, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND,
           vtkVolumeMapper::ISOSURFACE_BLEND })
    {
      scene.Mapper->SetBlendMode(blend);
      scene.Property->GetIsoSurfaceValues()->SetValue(0, 0.5);
      scene.Property->SetShade(blend != vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND);
      RenderChecked(scene, std::string(ModeName(mode)) + " blend " + std::to_string(blend));
      for (double az : { 10.0, 50.0 }) // two stacks in the axis-aligned mode
      {
        scene.Camera()->Azimuth(az);
        RenderChecked(scene, "orbit");
      }
    }
  }
  scene.Window->MakeCurrent();
  std::map<std::string, int> during = CountGLObjects();
  scene.Mapper->ReleaseGraphicsResources(scene.Window);
  scene.Window->MakeCurrent();
  const std::map<std::string, int> after = CountGLObjects();
  for (const auto& kind : before)
  {
    std::cout << kind.first << ": " << kind.second << " before, " << during[kind.first]
              << " while rendering, " << after.at(kind.first) << " after release\n";
    EXPECT_EQ(after.at(kind.first), kind.second) << kind.first << " leaked";
  }
  EXPECT_GT(during["textures"], before.at("textures")); // the count sees the mapper's
}

//==============================================================================
// 21. Resource limits: a volume above MaxMemoryInBytes, and one longer than
// GL_MAX_3D_TEXTURE_SIZE (and the stacks' GL_MAX_ARRAY_TEXTURE_LAYERS), still render, in both
// modes bricked (3D bricks, or per-brick stacks of 2D arrays): the image is the unbricked one,
// close to the reference, and nothing is reported; with the limit lifted, one brick again.
TEST(Stress, ResourceLimitsBrick)
{
  for (int mode : Modes)
  {
    const std::string m = ModeName(mode);
    Scene scene(48, 48);
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
    scene.SetInput(TypedBlob(VTK_FLOAT, 65, 0.0, 1.0)); // 1.1 MB of float texels
    RampTF(scene, 0.0, 1.0, 0.05);
    LookAtImage(scene, false);
    auto whole = scene.RenderCopy();
    ASSERT_EQ(scene.Stats()->GetNumberOfBricks(), 1);
    scene.Mapper->SetMaxMemoryInBytes(300000);
    {
      lamina_test::CaptureVTKOutput output;
      AgainstReference(scene, m + " above MaxMemoryInBytes", 2e-3);
      {
        EXPECT_EQ(output.Text(), "");
        EXPECT_GT(scene.Stats()->GetNumberOfBricks(), 4);
        EXPECT_GT(scene.Stats()->GetBricksEvicted(), 0); // the cache swapped within the frame
        vtkNew<vtkLaminaImageCompare> cmp;
        ASSERT_TRUE(cmp->Compare(scene.Mapper->GetFloatResult(), whole));
        std::cout << "  " << scene.Stats()->GetNumberOfBricks() << " bricks, "
                  << scene.Stats()->GetBricksEvicted() << " evicted: against the unbricked "
                  << "image RMSE " << cmp->GetRMSE() << ", max " << cmp->GetMaxAbsError() << "\n";
        EXPECT_LE(cmp->GetMaxAbsError(), 1e-4);
      }
    }
    EXPECT_LE(scene.Stats()->GetVolumeTextureBytes(), 300000);
    {
      lamina_test::CaptureVTKOutput output;
      RenderChecked(scene, m + " again");
      EXPECT_EQ(output.Text(), "");
    }
    scene.Mapper->SetMaxMemoryInBytes(vtkIdType(1) << 30);
    {
      lamina_test::CaptureVTKOutput output;
      AgainstReference(scene, m + " the limit lifted", 2e-3);
      EXPECT_EQ(output.Text(), "");
      EXPECT_EQ(scene.Stats()->GetNumberOfBricks(), 1);
    }
    // A budget too small for even one brick is refused, drawing nothing.
    {
      scene.Mapper->SetMaxMemoryInBytes(1000);
      lamina_test::CaptureVTKOutput output;
      scene.Render();
      EXPECT_FALSE(scene.Stats()->GetRendered());
      EXPECT_NE(output.Text().find("cannot hold even one brick"), std::string::npos)
        << output.Text();
      scene.Mapper->SetMaxMemoryInBytes(vtkIdType(1) << 30);
    }
    // Longer than any texture dimension llvmpipe (and most GPUs) allows for 3D textures and
    // array layers: GL_MAX_3D_TEXTURE_SIZE + 1 points along x.
    scene.Window->MakeCurrent();
    GLint max3D = 0, maxLayers = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3D);
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
    const int n = std::max(max3D, maxLayers) + 1;
    auto longVolume = vtkSmartPointer<vtkImageData>::New();
    longVolume->SetDimensions(n, 4, 4);
    longVolume->SetSpacing(64.0 / n, 1.0, 1.0);
    vtkNew<vtkFloatArray> a;
    a->SetName("ramp");
    a->SetNumberOfTuples(longVolume->GetNumberOfPoints());
    for (vtkIdType t = 0; t < a->GetNumberOfTuples(); ++t)
    {
      a->SetValue(t, static_cast<float>((t % n) / (n - 1.0)));
    }
    longVolume->GetPointData()->SetScalars(a);
    scene.SetInput(longVolume);
    LookAtImage(scene, false);
    {
      lamina_test::CaptureVTKOutput output;
      AgainstReference(scene, m + " " + std::to_string(n) + " points long", 2e-3);
      EXPECT_EQ(output.Text(), "");
      EXPECT_GE(scene.Stats()->GetNumberOfBricks(), 2);
    }
  }
}
