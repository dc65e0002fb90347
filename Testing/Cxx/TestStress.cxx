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

// The mapper in slicing `mode` at `slicesPerVoxel`.
void SliceAt(Scene& scene, int mode, double slicesPerVoxel)
{
  scene.Mapper->SetSlicingMode(mode);
  scene.Mapper->SetSlicesPerVoxel(slicesPerVoxel);
}

// The float blob on n^3 points, [0, 1], under RampTF (opacity up to `alpha`), looked at by
// LookAtImage; returns the blob.
vtkSmartPointer<vtkImageData> ShowBlob(
  Scene& scene, int n, double alpha = 0.2, bool parallel = false)
{
  auto blob = TypedBlob(VTK_FLOAT, n, 0.0, 1.0);
  scene.SetInput(blob);
  RampTF(scene, 0.0, 1.0, alpha);
  LookAtImage(scene, parallel);
  return blob;
}

// Renders, checks what every stress render must hold (rendered, the window's W x H pixels, all
// finite, no GL error left), and returns a copy of the float result.
vtkSmartPointer<vtkImageData> RenderChecked(Scene& scene, const std::string& label)
{
  auto image = scene.RenderCopy();
  EXPECT_TRUE(scene.Stats()->GetRendered()) << label;
  int dims[3] = { 0, 0, 0 };
  image->GetDimensions(dims);
  const bool windowSized = dims[0] == scene.W && dims[1] == scene.H && dims[2] == 1 &&
    image->GetPointData()->GetScalars() &&
    image->GetPointData()->GetScalars()->GetNumberOfTuples() ==
      static_cast<vtkIdType>(scene.W) * scene.H;
  EXPECT_TRUE(windowSized) << label << ": the result is " << dims[0] << " x " << dims[1] << " x "
                           << dims[2] << ", not the window's " << scene.W << " x " << scene.H;
  if (windowSized)
  {
    EXPECT_TRUE(AllFinite(image)) << label << ": a NaN or Inf pixel";
  }
  scene.Window->MakeCurrent();
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR)) << label << ": a GL error left set";
  return image;
}

// The render against the reference integrator: RMSE within `bound`; returns the RMSE (and, on
// request, the render and the reference).
double AgainstReference(Scene& scene, const std::string& label, double bound,
  vtkSmartPointer<vtkImageData>* rendered = nullptr,
  vtkSmartPointer<vtkImageData>* reference = nullptr)
{
  auto image = RenderChecked(scene, label);
  auto ref = scene.Reference();
  vtkNew<vtkLaminaImageCompare> cmp;
  EXPECT_TRUE(cmp->Compare(image, ref)) << label;
  std::cout << label << ": RMSE against the reference " << cmp->GetRMSE() << ", max "
            << cmp->GetMaxAbsError() << " (bound " << bound << ")\n";
  EXPECT_LE(cmp->GetRMSE(), bound) << label;
  if (cmp->GetRMSE() > bound)
  {
    std::string file = label;
    std::replace(file.begin(), file.end(), ' ', '-');
    WritePNG(image, file);
    WritePNG(ref, file + "-reference");
  }
  if (rendered)
  {
    *rendered = image;
  }
  if (reference)
  {
    *reference = ref;
  }
  return cmp->GetRMSE();
}

// lamina_test::Bound, by slicing mode: the llvmpipe bound of the view-aligned mode or of the
// axis-aligned one (the two slice differently, so they measure differently); `other` elsewhere.
double ModeBound(int mode, double viewAligned, double axisAligned, double other)
{
  return lamina_test::Bound(
    mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? axisAligned : viewAligned, other);
}

// The unit scene (the float 17^3 blob on [0, 1] under RampTF, two slices per voxel) against the
// reference, so that the comparisons against it cannot pass on two empty pictures: measured
// slice3d 6.2e-5 and slice2d 2.0e-4 (as the float types of 15); 3x, 2.5x. Returns its render.
vtkSmartPointer<vtkImageData> UnitAgainstReference(Scene& scene, int mode, const std::string& label)
{
  vtkSmartPointer<vtkImageData> unit;
  AgainstReference(scene, label, ModeBound(mode, 2e-4, 5e-4, 2e-3), &unit);
  return unit;
}

double Difference(vtkImageData* a, vtkImageData* b)
{
  vtkNew<vtkLaminaImageCompare> cmp;
  EXPECT_TRUE(cmp->Compare(a, b));
  return cmp->GetRMSE();
}

// A faint picture (opacity 1e-6 per unit distance: alpha 2.1e-5 at most) is there, not merely
// close to nothing: its largest alpha that of the reference, its error small against the
// reference's own magnitude, and every pixel the reference covers covered. Measured (egl and
// xvfb alike): the largest alphas' ratio within 3.1e-7 of 1 (1e-6 here, 3.2x; elsewhere 3%);
// RMSE 1.9e-4 (slice3d) and 5.2e-4 (slice2d) of the reference's largest alpha (6e-4 and 1.5e-3,
// 3.2x and 2.9x; elsewhere 5%), the largest pixel error 3.3e-3 and 6.6e-3 of it (1e-2 and 2e-2,
// 3x; elsewhere 10%); none of the 1876 covered pixels transparent (elsewhere up to 2% of them,
// for pixel centres on the silhouette where another rasteriser's rules differ).
void FaintPictureIsThere(vtkImageData* image, vtkImageData* ref, int mode, const std::string& label)
{
  int dims[3] = { 0, 0, 0 };
  image->GetDimensions(dims);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  vtkDataArray* r = ref->GetPointData()->GetScalars();
  ASSERT_TRUE(a && r) << label;
  ASSERT_EQ(a->GetNumberOfTuples(), r->GetNumberOfTuples()) << label;
  double imageMax = 0.0, refMax = 0.0;
  vtkIdType covered = 0, missing = 0;
  for (vtkIdType t = 0; t < r->GetNumberOfTuples(); ++t)
  {
    imageMax = std::max(imageMax, a->GetComponent(t, 3));
    refMax = std::max(refMax, r->GetComponent(t, 3));
    if (r->GetComponent(t, 3) > 0.0)
    {
      ++covered;
      missing += a->GetComponent(t, 3) > 0.0 ? 0 : 1;
    }
  }
  vtkNew<vtkLaminaImageCompare> cmp;
  ASSERT_TRUE(cmp->Compare(image, ref)) << label;
  const double relRMSE = refMax > 0.0 ? cmp->GetRMSE() / refMax : 1.0;
  const double relMax = refMax > 0.0 ? cmp->GetMaxAbsError() / refMax : 1.0;
  const double ratio = refMax > 0.0 ? imageMax / refMax : 0.0;
  std::cout << label << ": largest alpha " << imageMax << ", the reference's " << refMax
            << " (ratio - 1: " << ratio - 1.0 << "); RMSE " << relRMSE << " and max " << relMax
            << " of the reference's largest alpha; " << missing << " of the reference's " << covered
            << " covered pixels left transparent\n";
  // The scene: opacity 1e-6 along chords of up to ~21 units, over most of the window.
  EXPECT_GT(refMax, 1e-5) << label << ": the reference itself is a picture";
  EXPECT_GT(covered, dims[0] * dims[1] / 4) << label;
  EXPECT_NEAR(ratio, 1.0, lamina_test::Bound(1e-6, 0.03)) << label;
  EXPECT_LE(relRMSE, ModeBound(mode, 6e-4, 1.5e-3, 0.05)) << label;
  EXPECT_LE(relMax, ModeBound(mode, 1e-2, 2e-2, 0.1)) << label;
  EXPECT_LE(static_cast<double>(missing), lamina_test::Bound(0.0, 0.02 * covered)) << label;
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

// One slicing mode (the parameter: Modes, in their order) and a 48 x 48 scene in it; a test
// starts only when the scene has a window.
class StressMode : public ::testing::TestWithParam<int>
{
protected:
  const int mode = GetParam();
  const std::string m = ModeName(mode);
  Scene scene{ 48, 48 };

  void SetUp() override
  {
    ASSERT_TRUE(scene.Window);
    scene.Mapper->SetSlicingMode(mode);
  }
};

INSTANTIATE_TEST_SUITE_P(Stress, StressMode, ::testing::ValuesIn(Modes));

//==============================================================================
// 15. Every scalar type, shifted and scaled ranges: against the reference on the same data, and
// against the float blob on [0, 1] (the same picture after normalisation, up to the integer
// types' rounding).
TEST_P(StressMode, EveryScalarTypeShiftedAndScaled)
{
  // Unit: the llvmpipe bound of the RMSE against the unit float scene, about 3x what each type
  // measures there (egl and xvfb alike, both modes' largest): the 8-bit types' rounding of the
  // blob to 1/200 of the range 5.5e-4; the 16-bit types' 1/60000 1.13e-6; the 32- and 64-bit
  // integers 1.08e-8 (float rounding of the normalised values); float 1e6 + [0, 1e3] 6.0e-6 and
  // double 1e9 + [0, 1e-3] 1.24e-5 (the shift and scale applied in float). The margin absorbs
  // another CPU's llvmpipe code (vector width, fused multiply-adds).
  struct Type
  {
    int Id;
    double Offset, Scale, Unit;
  } types[] = {
    { VTK_CHAR, -100, 200, 1.5e-3 },
    { VTK_SIGNED_CHAR, -120, 240, 1.5e-3 },
    { VTK_UNSIGNED_CHAR, 20, 220, 1.5e-3 },
    { VTK_SHORT, -30000, 60000, 4e-6 },
    { VTK_UNSIGNED_SHORT, 1000, 60000, 4e-6 },
    { VTK_INT, -2e9, 4e9, 4e-8 },
    { VTK_UNSIGNED_INT, 1e9, 3e9, 4e-8 },
    { VTK_LONG_LONG, -4e15, 8e15, 4e-8 },
    { VTK_UNSIGNED_LONG_LONG, 1e18, 8e18, 4e-8 },
    { VTK_FLOAT, 1e6, 1e3, 2e-5 },
    { VTK_DOUBLE, 1e9, 1e-3, 4e-5 },
  };
  const int n = 17;
  scene.Mapper->SetSlicesPerVoxel(2.0);
  ShowBlob(scene, n);
  // The unit scene is itself the reference's picture (UnitAgainstReference; the float types'
  // figures below).
  auto unit = UnitAgainstReference(scene, mode, std::string(ModeName(mode)) + " unit float");
  for (const Type& t : types)
  {
    scene.SetInput(TypedBlob(t.Id, n, t.Offset, t.Scale));
    RampTF(scene, t.Offset, t.Offset + t.Scale);
    const std::string label = std::string(ModeName(mode)) + " " +
      vtkImageScalarTypeNameMacro(t.Id) + " [" + std::to_string(t.Offset) + ", +" +
      std::to_string(t.Scale) + "]";
    // By the type (the range's width alone would count double 1e9 + [0, 1e-3] as 8-bit).
    const bool eightBit = vtkAbstractArray::GetDataTypeSize(t.Id) == 1;
    // Measured: the 8-bit types 4.25e-4 (slice3d) and 4.05e-4 (slice2d), 2.4x; the others
    // 6.4e-5 (slice3d, 3.1x) and 2.0e-4 (slice2d, 2.5x): the modes' own sampling error.
    AgainstReference(
      scene, label, eightBit ? lamina_test::Bound(1e-3, 2e-3) : ModeBound(mode, 2e-4, 5e-4, 2e-3));
    auto image = RenderChecked(scene, label);
    const double d = Difference(image, unit);
    std::cout << label << ": RMSE against the unit float scene " << d << "\n";
    // Elsewhere: 8-bit data rounds the blob to 1/200 of the range: up to 3e-3 in the picture.
    EXPECT_LE(d, lamina_test::Bound(t.Unit, eightBit ? 4e-3 : 2e-4)) << label;
  }
}

//==============================================================================
// 16. NaN and +-Inf voxels are transparent, an all-NaN volume draws nothing: no NaN pixel, the
// reference's picture (which leaves every cell touching a non-finite value transparent too).
TEST_P(StressMode, NonFiniteVoxels)
{
  const int n = 17;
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
  // to where each samples inside them. Measured 2.30e-3 (slice3d; 2.2x) and 5.43e-3 (slice2d;
  // the old 1e-2 kept, 1.8x: its 2D stacks sample the cells at other depths than the
  // reference).
  AgainstReference(
    scene, std::string(ModeName(mode)) + " NaN/Inf voxels", ModeBound(mode, 5e-3, 1e-2, 1e-2));
  auto nan = TypedBlob(VTK_FLOAT, n, 0.0, 1.0);
  nan->GetPointData()->GetScalars()->Fill(std::numeric_limits<double>::quiet_NaN());
  scene.SetInput(nan);
  auto empty = RenderChecked(scene, std::string(ModeName(mode)) + " all NaN");
  // Nothing drawn is only the answer when the picture is there: the window's 48 x 48 pixels,
  // every one of them transparent.
  int dims[3] = { 0, 0, 0 };
  empty->GetDimensions(dims);
  ASSERT_EQ(dims[0], 48) << ModeName(mode) << " all NaN";
  ASSERT_EQ(dims[1], 48) << ModeName(mode) << " all NaN";
  ASSERT_TRUE(empty->GetPointData()->GetScalars()) << ModeName(mode) << " all NaN";
  ASSERT_EQ(empty->GetPointData()->GetScalars()->GetNumberOfTuples(), 48 * 48);
  ASSERT_EQ(empty->GetPointData()->GetScalars()->GetNumberOfComponents(), 4);
  double maxAlpha = 0.0;
  for (int j = 0; j < 48; ++j)
  {
    for (int i = 0; i < 48; ++i)
    {
      maxAlpha = std::max(maxAlpha, Pixel(empty, i, j, 3));
    }
  }
  std::cout << ModeName(mode) << " all NaN: largest alpha " << maxAlpha << "\n";
  EXPECT_EQ(maxAlpha, 0.0) << ModeName(mode) << " all NaN draws nothing";
}

//==============================================================================
// 17. A constant field, a range of width 1e-12 and double data 1e9 + [0, 1e-3]: finite and right
// (the reference on the same data; the two narrow ranges also against the unit scene).
TEST_P(StressMode, DegenerateRanges)
{
  const int n = 17;
  scene.Mapper->SetSlicesPerVoxel(2.0);
  scene.SetInput(lamina_test::MakeConstantVolume(n, 5.0));
  scene.ConstantTF(4.0, 6.0, 0.05);
  LookAtImage(scene, false);
  // Measured 7.6e-7 (slice3d) and 6.8e-7 (slice2d): fp32 accumulation of a constant medium;
  // 2.6x.
  AgainstReference(scene, m + " constant field", lamina_test::Bound(2e-6, 1e-4));
  scene.SetInput(TypedBlob(VTK_FLOAT, n, 0.0, 1.0));
  RampTF(scene, 0.0, 1.0);
  const auto unit = UnitAgainstReference(scene, mode, m + " unit");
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
    // Measured, both modes: width 1e-12 2.3e-5, 1e9 + [0, 1e-3] 1.24e-5 (the range's shift
    // and scale in float); 2.6x, 3.2x.
    EXPECT_LE(d, lamina_test::Bound(offset == 1.0 ? 6e-5 : 4e-5, 2e-4)) << label;
  }
}

//==============================================================================
// 18. Spacing 1e-6 ... 1e6, origin 1e9: the same picture as the unit scene (the camera scaled
// and moved alike); anisotropic 1:1:20 and a flipped direction matrix: against the reference.
TEST_P(StressMode, ExtremeGeometry)
{
  const int n = 17;
  scene.Mapper->SetSlicesPerVoxel(2.0);
  auto image = ShowBlob(scene, n);
  const auto unit = UnitAgainstReference(scene, mode, m + " unit");
  for (double s : { 1e-6, 1e-3, 1e3, 1e6 })
  {
    image->SetSpacing(s, s, s);
    scene.Property->SetScalarOpacityUnitDistance(s);
    LookAtImage(scene, false);
    const std::string label = m + " spacing " + std::to_string(s);
    const double d = Difference(RenderChecked(scene, label), unit);
    std::cout << label << ": RMSE against the unit scene " << d << "\n";
    // Measured at most 6.2e-8 (slice3d) and 5.9e-8 (slice2d; 0 at 1e-6): a few float
    // roundings of the scaled geometry; 3.2x.
    EXPECT_LE(d, lamina_test::Bound(2e-7, 2e-4)) << label;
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
    // fraction of a pixel of shift shows at the blob's edges. Measured slice3d 9.9e-5 at 1e6
    // (the old 2e-4 kept: 2x) and 9.9e-6 at 1e9 (3x); slice2d 0 at 1e6 and 2.2e-8 at 1e9,
    // bounded as the spacings above (2e-7: float rounding). Elsewhere 2e-4 and 5e-3.
    const bool nearOrigin = o < 1e7;
    EXPECT_LE(d, ModeBound(mode, nearOrigin ? 2e-4 : 3e-5, 2e-7, nearOrigin ? 2e-4 : 5e-3))
      << label;
  }
  image->SetOrigin(0, 0, 0);
  image->SetSpacing(1.0, 1.0, 20.0);
  LookAtImage(scene, false);
  // Measured 8.1e-6 (slice3d, 3.1x) and 1.5e-5 (slice2d, 2.6x).
  AgainstReference(scene, m + " anisotropic 1:1:20", ModeBound(mode, 2.5e-5, 4e-5, 2e-3));
  image->SetSpacing(1, 1, 1);
  const double flip[9] = { -1, 0, 0, 0, 1, 0, 0, 0, -1 };
  image->SetDirectionMatrix(flip);
  LookAtImage(scene, false);
  // Measured 6.1e-5 (slice3d, 3.3x) and 2.0e-4 (slice2d, 2.5x): the unit scene's own error.
  AgainstReference(scene, m + " flipped direction matrix", ModeBound(mode, 2e-4, 5e-4, 2e-3));
  const double identity[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  image->SetDirectionMatrix(identity);
}

//==============================================================================
// 19. Volumes 1, 2 and 3 voxels thick along each axis (cell data for 1: one cell; point data for
// 2 and 3), face-on and edge-on: the reference's picture, face-on the exact alpha.
TEST_P(StressMode, ThinVolumes)
{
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
        // Measured face-on at most 7.9e-9 (slice3d) and 3.2e-8 (slice2d), edge-on 3.0e-7 and
        // 3.2e-7: float rounding of a constant medium (edge-on: of the chords through the
        // slab's edge); 3.1x.
        AgainstReference(scene, label, lamina_test::Bound(faceOn ? 1e-7 : 1e-6, 2e-3));
        if (faceOn)
        {
          // The centre pixel: thickness (1 for one cell, thick - 1 for points) at alpha 0.3
          // per unit distance.
          auto img = RenderChecked(scene, label);
          const double L = thick == 1 ? 1.0 : thick - 1.0;
          const double exact = 1.0 - std::pow(0.7, L);
          std::cout << label << ": centre alpha " << Pixel(img, 24, 24, 3) << ", exact " << exact
                    << ", error " << std::abs(Pixel(img, 24, 24, 3) - exact) << "\n";
          // Measured at most 4.8e-8 (slice2d, one cell; slice3d 1.2e-8): the float rounding
          // of 0.3 and 0.51; 3.1x.
          EXPECT_NEAR(Pixel(img, 24, 24, 3), exact, lamina_test::Bound(1.5e-7, 2e-3)) << label;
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
      SliceAt(scene, mode, 2.0);
      scene.SetInput(TypedBlob(VTK_FLOAT, n, 0.0, 1.0));
      RampTF(scene, 0.0, 1.0);
      const double centre[3] = { 8, 8, 8 }, dir[3] = { -0.3, -0.2, -1.0 };
      Aim(scene.Camera(), centre, dir, 3.0, false, 60.0); // the eye inside the volume
      // Measured 4.2e-4 (slice3d, 2.4x) and 1.28e-3 (slice2d: the old 3e-3 kept, 2.3x).
      AgainstReference(scene, m + " camera inside", ModeBound(mode, 1e-3, 3e-3, 3e-3));
      // The near plane 4 units in front of the eye, inside the volume (these tests never reset
      // the clipping range: the camera keeps it).
      scene.Camera()->SetClippingRange(4.0, 100.0);
      // Measured 5.9e-4 (slice3d, 2.5x) and 1.23e-3 (slice2d: the old 3e-3 kept, 2.4x).
      AgainstReference(scene, m + " near plane cutting", ModeBound(mode, 1.5e-3, 3e-3, 3e-3));
      EXPECT_EQ(scene.Camera()->GetClippingRange()[0], 4.0);
      scene.Camera()->SetClippingRange(0.01, 1000.01);
      Aim(scene.Camera(), centre, dir, 40.0, true, 0.5); // a window's width: one voxel
      // Measured 3.1e-4 (slice3d, 2.5x) and 8.6e-4 (slice2d, 2.3x).
      AgainstReference(scene, m + " extreme zoom", ModeBound(mode, 8e-4, 2e-3, 3e-3));
      Aim(scene.Camera(), centre, dir, 12.0, false, 160.0);
      // Measured 2.2e-5 (slice3d, 2.8x) and 4.8e-5 (slice2d, 3.1x).
      AgainstReference(scene, m + " 160-degree view angle", ModeBound(mode, 6e-5, 1.5e-4, 3e-3));
    }
    {
      Scene one(1, 1);
      ASSERT_TRUE(one.Window);
      one.Mapper->SetSlicingMode(mode);
      ShowBlob(one, n);
      // One pixel: the modes' own accuracy at one slice per voxel (issue 3: 2e-3, issue 4:
      // 4e-3). Not tightened: measured 1.50e-3 (slice3d) and 3.36e-3 (slice2d), 1.3x and 1.2x
      // under these already.
      AgainstReference(one, m + " 1x1 window", mode == Modes[0] ? 2e-3 : 4e-3);
    }
  }
  // 4096^2 (llvmpipe: a few seconds a frame): averaged down, the 256^2 picture.
  Scene big(4096, 4096), small(256, 256);
  ASSERT_TRUE(big.Window && small.Window);
  for (Scene* s : { &big, &small })
  {
    ShowBlob(*s, 9, 0.2, true);
  }
  auto b = RenderChecked(big, "4096x4096");
  // The 256^2 picture is the reference's (so that the two cannot agree on nothing): measured
  // 6.5e-4 (view-aligned, one slice per voxel); the generic 2e-3 there, 3.1x, on any renderer.
  vtkSmartPointer<vtkImageData> sm;
  AgainstReference(small, "256x256", 2e-3, &sm);
  ASSERT_EQ(b->GetNumberOfPoints(), 4096 * 4096);
  ASSERT_EQ(sm->GetNumberOfPoints(), 256 * 256);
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
  // Measured 1.45e-5 (egl and xvfb alike): the two resolutions' edge pixels; 3.4x.
  EXPECT_LE(rmse, lamina_test::Bound(5e-5, 5e-3));
}

//==============================================================================
// Slices per voxel from 0.01 to 16 (thousands of slices), opacity near 0 and exactly 1: against
// the reference. 23: the same frame rendered again is bit-identical.
TEST_P(StressMode, RatesOpacitiesAndRepeatability)
{
  ShowBlob(scene, 129, 0.05);
  for (double spv : { 0.01, 0.1, 16.0 })
  {
    scene.Mapper->SetSlicesPerVoxel(spv);
    // 0.01 per voxel: two to five slices for 129 planes, each standing for a slab of 100
    // voxels sampled once (first order): a coarse but finite picture; measured 0.070
    // (slice3d) and 0.168 (slice2d), the old 0.2 kept (2.9x, 1.2x: first order, where
    // another machine's slice positions move the picture most). 0.1 per voxel: measured
    // 6.3e-4 (slice3d, 3.2x) and 9.0e-4 (slice2d, 2.8x); 16 per voxel (thousands of slices in
    // float): 9.8e-6 in both modes, 3.1x.
    double bound = lamina_test::Bound(3e-5, 2e-3);
    if (spv < 1.0)
    {
      bound = spv < 0.05 ? 0.2 : ModeBound(mode, 2e-3, 2.5e-3, 1e-2);
    }
    AgainstReference(scene, m + " " + std::to_string(spv) + " slices per voxel", bound);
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
    const std::string label = m + " opacity " + std::to_string(alpha);
    if (alpha < 1.0)
    {
      // Opacity 1e-6: the whole picture is about 2e-5, so an RMSE bound on its own would
      // pass an empty one. Measured RMSE 3.9e-9 (slice3d, 3.1x) and 1.08e-8 (slice2d, 2.8x);
      // and the picture must be there (FaintPictureIsThere).
      vtkSmartPointer<vtkImageData> image, ref;
      AgainstReference(scene, label, ModeBound(mode, 1.2e-8, 3e-8, 2e-3), &image, &ref);
      FaintPictureIsThere(image, ref, mode, label);
    }
    else
    {
      // Opacity 1: the ray is opaque at its entry; a slab's one sample lies up to half a slab
      // inside, so the colour there differs from the entry's by the colour gradient (5e-3).
      // Measured 3.13e-3 (slice3d: the old 5e-3 kept, 1.6x) and 1.38e-3 (slice2d, 2.5x).
      AgainstReference(scene, label, ModeBound(mode, 5e-3, 3.5e-3, 5e-3));
    }
  }
  RampTF(scene, 0.0, 1.0);
  // The first of the repeated frames is the reference's picture (bit-identical frames of
  // nothing would pass otherwise): measured 2.5e-4 (slice3d, 3.2x) and 7.8e-4 (slice2d, 2.5x).
  vtkSmartPointer<vtkImageData> first;
  AgainstReference(scene, m + " repeat", ModeBound(mode, 8e-4, 2e-3, 2e-3), &first);
  for (int r = 0; r < 4; ++r)
  {
    auto again = RenderChecked(scene, m + " repeat");
    vtkNew<vtkLaminaImageCompare> cmp;
    ASSERT_TRUE(cmp->Compare(first, again));
    EXPECT_EQ(cmp->GetMaxAbsError(), 0.0) << m << ": render " << r + 2 << " differs";
  }
}

//==============================================================================
// Rendering in both modes and every blend mode, then releasing the mapper's resources, leaves
// the context with the GL objects it had before.
TEST(Stress, NoLeakedGLObjects)
{
  Scene scene(48, 48);
  ASSERT_TRUE(scene.Window);
  ShowBlob(scene, 17);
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
TEST_P(StressMode, ResourceLimitsBrick)
{
  ShowBlob(scene, 65, 0.05); // 1.1 MB of float texels
  auto whole = scene.RenderCopy();
  ASSERT_EQ(scene.Stats()->GetNumberOfBricks(), 1);
  scene.Mapper->SetMaxMemoryInBytes(300000);
  {
    lamina_test::CaptureVTKOutput output;
    // Measured 1.43e-5 (slice3d, 2.8x) and 4.8e-5 (slice2d, 3.1x), bricked or not (below).
    AgainstReference(scene, m + " above MaxMemoryInBytes", ModeBound(mode, 4e-5, 1.5e-4, 2e-3));
    {
      EXPECT_EQ(output.Text(), "");
      EXPECT_GT(scene.Stats()->GetNumberOfBricks(), 4);
      EXPECT_GT(scene.Stats()->GetBricksEvicted(), 0); // the cache swapped within the frame
      vtkNew<vtkLaminaImageCompare> cmp;
      ASSERT_TRUE(cmp->Compare(scene.Mapper->GetFloatResult(), whole));
      std::cout << "  " << scene.Stats()->GetNumberOfBricks() << " bricks, "
                << scene.Stats()->GetBricksEvicted() << " evicted: against the unbricked "
                << "image RMSE " << cmp->GetRMSE() << ", max " << cmp->GetMaxAbsError() << "\n";
      // Measured max 4.8e-7 (slice3d) and 6.3e-7 (slice2d): the bricks' ghost texels
      // interpolate as the whole texture does, up to float rounding at brick faces; 3.2x.
      EXPECT_LE(cmp->GetMaxAbsError(), lamina_test::Bound(2e-6, 1e-4));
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
    // Measured as above: 1.43e-5 (slice3d, 2.8x), 4.8e-5 (slice2d, 3.1x).
    AgainstReference(scene, m + " the limit lifted", ModeBound(mode, 4e-5, 1.5e-4, 2e-3));
    EXPECT_EQ(output.Text(), "");
    EXPECT_EQ(scene.Stats()->GetNumberOfBricks(), 1);
  }
  // A budget too small for even one brick is refused, drawing nothing.
  {
    scene.Mapper->SetMaxMemoryInBytes(1000);
    lamina_test::CaptureVTKOutput output;
    scene.Render();
    EXPECT_FALSE(scene.Stats()->GetRendered());
    EXPECT_NE(output.Text().find("cannot hold even one brick"), std::string::npos) << output.Text();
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
    // Measured (2049 points on llvmpipe) 6.3e-7 (slice3d) and 6.2e-7 (slice2d): a smooth
    // ramp seen through 4 x 4 points; 3.2x.
    AgainstReference(
      scene, m + " " + std::to_string(n) + " points long", lamina_test::Bound(2e-6, 2e-3));
    EXPECT_EQ(output.Text(), "");
    EXPECT_GE(scene.Stats()->GetNumberOfBricks(), 2);
  }
}
