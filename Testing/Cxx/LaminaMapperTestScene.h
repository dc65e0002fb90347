// The scene, closed forms and comparisons the mapper tests share (TestTextureSliceMapper for the
// view-aligned mode, TestAxisAlignedMapper for the axis-aligned one). Included once per test
// executable, after defining LAMINA_TEST_PREFIX (the output images' name prefix).
#ifndef LaminaMapperTestScene_h
#define LaminaMapperTestScene_h

#ifndef LAMINA_TEST_PREFIX
#error "define LAMINA_TEST_PREFIX before including LaminaMapperTestScene.h"
#endif

#include "LaminaTestUtilities.h"
#include "LaminaVolumePipeline.h"
#include "LaminaVolumes.h"
#include "vtkHeadlessRenderWindowFactory.h"
#include "vtkLaminaImageCompare.h"
#include "vtkLaminaImageIO.h"
#include "vtkMarschnerLobbSource.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkVolumeReferenceIntegrator.h"

#include "vtkActor.h"
#include "vtkBitArray.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkImageResample.h"
#include "vtkMatrix4x4.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlaneSource.h"
#include "vtkPointData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRTAnalyticSource.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace
{
const double Pi = 3.14159265358979323846;

// Both slicing modes, in the order the tests loop over them, and their lamina-render names.
const int Modes[2] = { vtkTextureSliceVolumeMapper::VIEW_ALIGNED,
  vtkTextureSliceVolumeMapper::AXIS_ALIGNED };

inline const char* ModeName(int mode)
{
  return mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? "slice2d" : "slice3d";
}

inline std::string Route()
{
  const char* env = std::getenv("LAMINA_WINDOW");
  return env && *env ? env : "auto";
}

inline std::string Out(const std::string& name)
{
  return lamina_test::OutputPath(LAMINA_TEST_PREFIX "-" + name + "-" + Route() + ".png");
}

inline void WritePNG(vtkImageData* image, const std::string& name)
{
  vtkNew<vtkLaminaImageIO> io;
  EXPECT_TRUE(io->WriteImage(image, Out(name).c_str())) << io->GetLastErrorMessage();
}

inline double Seconds(std::chrono::steady_clock::time_point since)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// A W x H x 1 mask (unsigned char) from a predicate on pixel (i, j), row 0 at the bottom.
inline vtkSmartPointer<vtkImageData> MakeMask(
  int w, int h, const std::function<bool(int, int)>& keep, int* kept = nullptr)
{
  auto mask = vtkSmartPointer<vtkImageData>::New();
  mask->SetDimensions(w, h, 1);
  vtkNew<vtkUnsignedCharArray> m;
  m->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  int n = 0;
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      const bool k = keep(i, j);
      n += k ? 1 : 0;
      m->SetValue(static_cast<vtkIdType>(j) * w + i, k ? 1 : 0);
    }
  }
  mask->GetPointData()->SetScalars(m);
  if (kept)
  {
    *kept = n;
  }
  return mask;
}

inline double Pixel(vtkImageData* image, int i, int j, int c)
{
  int dims[3];
  image->GetDimensions(dims);
  return image->GetPointData()->GetScalars()->GetComponent(
    static_cast<vtkIdType>(j) * dims[0] + i, c);
}

inline bool AllFinite(vtkImageData* image)
{
  vtkDataArray* a = image->GetPointData()->GetScalars();
  for (vtkIdType t = 0; t < a->GetNumberOfTuples(); ++t)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      if (!std::isfinite(a->GetComponent(t, c)))
      {
        return false;
      }
    }
  }
  return true;
}

// Places a camera looking along `direction` at `focal` from `distance` away.
inline void Aim(vtkCamera* camera, const double focal[3], const double direction[3],
  double distance, bool parallel, double scaleOrAngle)
{
  const double len = std::sqrt(
    direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
  camera->SetFocalPoint(focal[0], focal[1], focal[2]);
  camera->SetPosition(focal[0] - direction[0] / len * distance,
    focal[1] - direction[1] / len * distance, focal[2] - direction[2] / len * distance);
  const bool vertical = std::abs(direction[1] / len) > 0.99;
  camera->SetViewUp(0.0, vertical ? 0.0 : 1.0, vertical ? 1.0 : 0.0);
  camera->SetParallelProjection(parallel);
  if (parallel)
  {
    camera->SetParallelScale(scaleOrAngle);
  }
  else
  {
    camera->SetViewAngle(scaleOrAngle);
  }
}

// The centre of an image's bounds (in `centre`) and the radius of the sphere through its corners.
inline double BoundingSphere(vtkImageData* image, double centre[3])
{
  double b[6];
  image->GetBounds(b);
  for (int a = 0; a < 3; ++a)
  {
    centre[a] = 0.5 * (b[2 * a] + b[2 * a + 1]);
  }
  return 0.5 *
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
      (b[5] - b[4]) * (b[5] - b[4]));
}

// Renders a reference integrator (vtkVolumeReferenceIntegrator, vtkMultiVolumeReferenceIntegrator)
// expecting success and returns a copy of its picture.
template <class Integrator>
inline vtkSmartPointer<vtkImageData> RenderedReference(Integrator* ref)
{
  EXPECT_EQ(ref->Render(), 1);
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(ref->GetOutput());
  return out;
}

// One window, renderer and volume with the slice mapper keeping its float result.
struct Scene : lamina_test::VolumePipeline
{
  vtkSmartPointer<vtkImageData> Image;
  int W, H;

  Scene(int w, int h)
    : W(w)
    , H(h)
  {
    this->Window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
    if (!this->Window)
    {
      return;
    }
    this->Window->SetSize(w, h);
    this->Window->SetMultiSamples(0);
    this->Window->SetAlphaBitPlanes(1);
    this->Window->AddRenderer(this->Renderer);
    this->Renderer->SetBackground(0.0, 0.0, 0.0);
    this->Renderer->SetBackgroundAlpha(0.0);
    this->Mapper->KeepFloatResultOn();
    this->Property->SetInterpolationTypeToLinear();
    this->Property->SetScalarOpacityUnitDistance(1.0);
    this->Connect();
  }

  void SetInput(vtkImageData* image)
  {
    this->Image = image;
    this->Mapper->SetInputData(image);
  }

  // A constant opacity `alpha` per unit distance and a constant colour over [lo, hi].
  void ConstantTF(
    double lo, double hi, double alpha, double r = 1.0, double g = 1.0, double b = 1.0)
  {
    this->Color->RemoveAllPoints();
    this->Color->AddRGBPoint(lo, r, g, b);
    this->Color->AddRGBPoint(hi, r, g, b);
    this->Opacity->RemoveAllPoints();
    this->Opacity->AddPoint(lo, alpha);
    this->Opacity->AddPoint(hi, alpha);
  }

  vtkCamera* Camera() { return this->Renderer->GetActiveCamera(); }

  // Renders and returns the mapper's float result (owned by the mapper).
  vtkImageData* Render()
  {
    this->Window->Render();
    return this->Mapper->GetFloatResult();
  }

  vtkTextureSliceRenderStatistics* Stats() { return this->Mapper->GetLastRenderStatistics(); }

  // The fp64 reference integrator given the scene as the camera stands now: its image,
  // property, camera, image size, blend mode, average-intensity range and volume matrix (the
  // tests add a region of interest or lights to it).
  vtkSmartPointer<vtkVolumeReferenceIntegrator> ReferenceIntegrator()
  {
    auto ref = vtkSmartPointer<vtkVolumeReferenceIntegrator>::New();
    ref->SetInputData(this->Image);
    ref->SetVolumeProperty(this->Property);
    ref->SetCamera(this->Camera());
    ref->SetImageSize(this->W, this->H);
    ref->SetBlendMode(this->Mapper->GetBlendMode());
    ref->SetAverageIPScalarRange(this->Mapper->GetAverageIPScalarRange());
    ref->SetVolumeMatrix(this->Volume->GetMatrix());
    return ref;
  }

  // The fp64 reference of the scene as the camera stands now (call after Render()).
  vtkSmartPointer<vtkImageData> Reference()
  {
    return RenderedReference(this->ReferenceIntegrator().GetPointer());
  }

  // A deep copy of the float result.
  vtkSmartPointer<vtkImageData> RenderCopy()
  {
    auto out = vtkSmartPointer<vtkImageData>::New();
    out->DeepCopy(this->Render());
    return out;
  }
};

// Pixel (i, j)'s ray as the reference integrator defines it: the NDC pixel centre unprojected
// at z = -1 (p, on the near plane) and +1 (p + d, on the far plane) through the inverse
// composite projection.
inline void PixelRay(vtkCamera* camera, int w, int h, int i, int j, double p[3], double d[3])
{
  vtkNew<vtkMatrix4x4> inverse;
  inverse->DeepCopy(camera->GetCompositeProjectionTransformMatrix(double(w) / h, -1.0, 1.0));
  inverse->Invert();
  const double x = (i + 0.5) / w * 2.0 - 1.0, y = (j + 0.5) / h * 2.0 - 1.0;
  double a[4] = { x, y, -1.0, 1.0 }, b[4] = { x, y, 1.0, 1.0 };
  inverse->MultiplyPoint(a, a);
  inverse->MultiplyPoint(b, b);
  for (int k = 0; k < 3; ++k)
  {
    p[k] = a[k] / a[3];
    d[k] = b[k] / b[3] - p[k];
  }
}

// The exact chord of pixel (i, j)'s ray (PixelRay) through the world box [lo, hi]^3 between the
// near and far planes. Entry and exit points on request.
inline double Chord(vtkCamera* camera, int w, int h, int i, int j, const double lo[3],
  const double hi[3], double entry[3] = nullptr, double exit[3] = nullptr)
{
  double p[3], d[3];
  PixelRay(camera, w, h, i, j, p, d);
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k)
  {
    if (std::abs(d[k]) < 1e-300)
    {
      if (p[k] < lo[k] || p[k] > hi[k])
      {
        return 0.0;
      }
      continue;
    }
    double ta = (lo[k] - p[k]) / d[k], tb = (hi[k] - p[k]) / d[k];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  if (!(t1 > t0))
  {
    return 0.0;
  }
  for (int k = 0; k < 3 && entry && exit; ++k)
  {
    entry[k] = p[k] + t0 * d[k];
    exit[k] = p[k] + t1 * d[k];
  }
  return (t1 - t0) * std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

// Distance (world units, along the unit normal n) from x to the nearest plane of the mapper's
// slice lattice { x.n = k * spacing } (documented in vtkViewAlignedSliceGeometry).
inline double LatticeDistance(const double x[3], const double n[3], double spacing)
{
  const double q = (x[0] * n[0] + x[1] * n[1] + x[2] * n[2]) / spacing;
  return std::abs(q - std::round(q)) * spacing;
}

// The slab tests' views of the box [0, 20]^3 (SlabIsExactAtEveryAngle, both modes): orthographic
// at 0, 22.5 and 45 degrees azimuth and along the cube diagonal. Stacks: the stacks the
// axis-aligned mode draws for the view (bit a: stack a).
struct SlabView
{
  const char* Name;
  double Direction[3];
  int Stacks;
};

inline std::vector<SlabView> SlabViews()
{
  const double s = std::sqrt(0.5);
  return {
    { "0", { 0.0, 0.0, -1.0 }, 4 },
    { "22.5", { -std::sin(22.5 * Pi / 180), 0.0, -std::cos(22.5 * Pi / 180) }, 4 },
    { "45", { -s, 0.0, -s }, 5 },
    { "diagonal", { -1.0, -1.0, -1.0 }, 3 },
  };
}

// The exact chord (Chord) of every pixel's ray through the box [lo, hi]^3, row by row; `hit`
// (where given) sees each pixel whose ray meets the box, with its entry and exit points.
inline std::vector<double> PixelChords(vtkCamera* camera, int w, int h, const double lo[3],
  const double hi[3],
  const std::function<void(int, const double[3], const double[3])>& hit = nullptr)
{
  std::vector<double> chords(static_cast<size_t>(w) * h);
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      double entry[3], exit[3];
      chords[j * w + i] = Chord(camera, w, h, i, j, lo, hi, entry, exit);
      if (hit && chords[j * w + i] > 0.0)
      {
        hit(j * w + i, entry, exit);
      }
    }
  }
  return chords;
}

// Whether every pixel of the (2 band + 1)^2 neighbourhood of (i, j) has a ray through the box
// (chords from PixelChords): (i, j) lies outside the silhouette band.
inline bool InsideTheChordBand(
  const std::vector<double>& chords, int w, int h, int band, int i, int j)
{
  for (int dj = -band; dj <= band; ++dj)
  {
    for (int di = -band; di <= band; ++di)
    {
      const int x = i + di, y = j + dj;
      if (x < 0 || y < 0 || x >= w || y >= h || !(chords[y * w + x] > 0.0))
      {
        return false;
      }
    }
  }
  return true;
}

// The slab tests' scene (SlabIsExactAtEveryAngle in both modes, ThousandsOfSlicesStayExact): the
// homogeneous box [0, 20]^3 (21^3 points of 1.0) in a w x h window.
struct BoxScene : Scene
{
  BoxScene(int w, int h)
    : Scene(w, h)
  {
    this->SetInput(lamina_test::MakeConstantVolume(21, 1.0));
  }

  // A constant transfer function of total face-on opacity `faceOn` over the box's 20-unit depth:
  // per unit distance (u = 1) alpha a with (1 - a)^20 = 1 - faceOn. Returns the extinction
  // mu = -ln(1 - a).
  double FaceOn(double faceOn)
  {
    const double a = 1.0 - std::pow(1.0 - faceOn, 1.0 / 20.0);
    this->ConstantTF(0.0, 2.0, a);
    return -std::log1p(-a);
  }
};

// What SlabIsExactAtEveryAngle (both modes) measures of one picture of the box: each pixel's
// largest channel error against 1 - exp(-mu L), L its exact chord (`chords`, from PixelChords).
// Max (at pixel Worst) over the Kept pixels: those of the Covered pixels (ray through the box)
// outside the `band`-pixel silhouette band (InsideTheChordBand); MaxAll over every pixel, the
// band and the background included. Bad: the kept pixels above 2e-3; BadNearPlane: those of them
// with a chord end within 2e-3 of a slice plane (`ends`, each pixel's distance, where given).
struct SlabErrors
{
  double Max = 0.0, MaxAll = 0.0;
  int Covered = 0, Kept = 0, Bad = 0, BadNearPlane = 0, Worst[2] = { 0, 0 };
};

inline SlabErrors MeasureSlab(vtkImageData* image, const std::vector<double>& chords, int w, int h,
  int band, double mu, const std::vector<double>* ends = nullptr)
{
  SlabErrors s;
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      const double L = chords[j * w + i];
      const double exact = L > 0.0 ? -std::expm1(-mu * L) : 0.0;
      double e = 0.0;
      for (int c = 0; c < 4; ++c)
      {
        e = std::max(e, std::abs(Pixel(image, i, j, c) - exact));
      }
      s.MaxAll = std::max(s.MaxAll, e);
      if (L <= 0.0)
      {
        continue;
      }
      ++s.Covered;
      if (!InsideTheChordBand(chords, w, h, band, i, j))
      {
        continue;
      }
      ++s.Kept;
      if (e > 2e-3)
      {
        ++s.Bad;
        // Diagnostic: a chord end within 2e-3 units (1/200 pixel) of a slice plane.
        s.BadNearPlane += ends && (*ends)[j * w + i] < 2e-3 ? 1 : 0;
      }
      if (e > s.Max)
      {
        s.Max = e;
        s.Worst[0] = i;
        s.Worst[1] = j;
      }
    }
  }
  return s;
}

// SlabIsExactAtEveryAngle's checks (both modes) of a w x h picture of the box (MeasureSlab's `s`)
// at face-on opacity `faceOn` from view `v`: the kept pixels within `bound`, every pixel within
// `bandBound`. The picture at faceOn 0.5 is written.
inline void CheckSlab(vtkImageData* image, const SlabErrors& s, int w, int h, double faceOn,
  const SlabView& v, double bound, double bandBound)
{
  EXPECT_GT(s.Kept, w * h / 6) << v.Name; // the face-on box covers 48 x 48 pixels
  EXPECT_LE(s.Max, bound) << "alpha " << faceOn << " view " << v.Name << " at pixel " << s.Worst[0]
                          << ", " << s.Worst[1];
  EXPECT_LE(s.MaxAll, bandBound) << "alpha " << faceOn << " " << v.Name;
  if (faceOn == 0.5)
  {
    WritePNG(image, std::string("slab-") + v.Name);
  }
}

// Pixels at least `band` pixels inside the silhouette of the reference (every pixel within
// the (2 band + 1)^2 neighbourhood has reference alpha > 0).
inline vtkSmartPointer<vtkImageData> InteriorMask(
  vtkImageData* reference, int band, int* kept, int* covered)
{
  int dims[3];
  reference->GetDimensions(dims);
  int n = 0;
  MakeMask(
    dims[0], dims[1], [&](int i, int j) { return Pixel(reference, i, j, 3) > 0.0; }, &n);
  if (covered)
  {
    *covered = n;
  }
  return MakeMask(
    dims[0], dims[1],
    [&](int i, int j)
    {
      for (int dj = -band; dj <= band; ++dj)
      {
        for (int di = -band; di <= band; ++di)
        {
          const int x = i + di, y = j + dj;
          if (x < 0 || y < 0 || x >= dims[0] || y >= dims[1] || !(Pixel(reference, x, y, 3) > 0.0))
          {
            return false;
          }
        }
      }
      return true;
    },
    kept);
}

// Pixels the reference covers (alpha > 0).
inline vtkSmartPointer<vtkImageData> CoverageMask(vtkImageData* reference, int* kept = nullptr)
{
  int dims[3];
  reference->GetDimensions(dims);
  return MakeMask(
    dims[0], dims[1], [&](int i, int j) { return Pixel(reference, i, j, 3) > 0.0; }, kept);
}

// The silhouette band of the reference: pixels within `band` pixels of its edge, on either side
// (some pixel of the (2 band + 1)^2 neighbourhood covered, alpha > 0, and some not).
inline vtkSmartPointer<vtkImageData> BandMask(vtkImageData* reference, int band, int* kept)
{
  int dims[3];
  reference->GetDimensions(dims);
  return MakeMask(
    dims[0], dims[1],
    [&](int i, int j)
    {
      bool in = false, out = false;
      for (int dj = -band; dj <= band; ++dj)
      {
        for (int di = -band; di <= band; ++di)
        {
          const int x = i + di, y = j + dj;
          const bool covered =
            x >= 0 && y >= 0 && x < dims[0] && y < dims[1] && Pixel(reference, x, y, 3) > 0.0;
          (covered ? in : out) = true;
        }
      }
      return in && out;
    },
    kept);
}

// A flat (unlit) translucent plane z = z0, larger than any test's view, and the composite of
// the restricted references around it: front OVER (plane OVER back), premultiplied.
inline vtkSmartPointer<vtkActor> FlatPlane(double z0, double alpha, const double rgb[3])
{
  vtkNew<vtkPlaneSource> plane;
  plane->SetOrigin(-80.0, -80.0, z0);
  plane->SetPoint1(80.0, -80.0, z0);
  plane->SetPoint2(-80.0, 80.0, z0);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(plane->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
  actor->GetProperty()->SetOpacity(alpha);
  actor->GetProperty()->LightingOff();
  actor->GetProperty()->SetAmbient(0.0);
  actor->GetProperty()->SetDiffuse(1.0);
  return actor;
}

inline vtkSmartPointer<vtkImageData> OverPlane(
  vtkImageData* front, vtkImageData* back, double alpha, const double rgb[3])
{
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(front);
  vtkDataArray* r = out->GetPointData()->GetScalars();
  vtkDataArray* f = back->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < r->GetNumberOfTuples(); ++i)
  {
    const double a = r->GetComponent(i, 3);
    for (int c = 0; c < 3; ++c)
    {
      const double under = rgb[c] * alpha + (1.0 - alpha) * f->GetComponent(i, c);
      r->SetComponent(i, c, r->GetComponent(i, c) + (1.0 - a) * under);
    }
    r->SetComponent(i, 3, a + (1.0 - a) * (alpha + (1.0 - alpha) * f->GetComponent(i, 3)));
  }
  return out;
}

inline vtkSmartPointer<vtkImageData> Wavelet()
{
  return lamina::Wavelet(32);
}

// Marschner-Lobb (ACCURACY.md): rho on [-1, 1]^3, f_M = 6, alpha = 0.25, sampled 41^3.
inline vtkSmartPointer<vtkImageData> MarschnerLobbImage()
{
  vtkNew<vtkMarschnerLobbSource> source;
  source->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(source->GetOutput());
  return image;
}

// A dims^3 field of point scalars f(x, y, z) (float), unit spacing, origin 0.
inline vtkSmartPointer<vtkImageData> Field(
  int dims, const std::function<double(double, double, double)>& f)
{
  return lamina_test::MakeField(dims, "field", [&](int i, int j, int k) { return f(i, j, k); });
}
}

//==============================================================================
// Under Xvfb the X server resets when its last client disconnects, and a window that connects
// during the reset aborts ("bad X server connection"): the factory's probe connection and each
// test's window come and go. One small window kept open for the whole run holds a connection.
namespace
{
class KeepDisplayOpen : public ::testing::Environment
{
public:
  void SetUp() override
  {
    this->Window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
    if (this->Window)
    {
      this->Window->SetSize(8, 8);
      this->Window->Render();
    }
    // lamina_test::Bound asks the GL renderer once, from a window of its own: ask it here,
    // before any test's window exists, so that no test's context is disturbed by it.
    std::cout << "GL renderer: " << lamina_test::RendererName() << "\n";
  }
  void TearDown() override { this->Window = nullptr; }

private:
  vtkSmartPointer<vtkRenderWindow> Window;
};
const auto* const KeepDisplay = ::testing::AddGlobalTestEnvironment(new KeepDisplayOpen);

// The scene rendered (asserting a frame was drawn) and compared with the reference integrator's
// picture of it; prints "label: rmse R max M" and returns the RMSE in `rmse`.
inline void RenderAgainstReference(Scene& scene, const std::string& label, double& rmse)
{
  vtkImageData* image = scene.Render();
  ASSERT_TRUE(scene.Stats()->GetRendered());
  auto ref = scene.Reference();
  vtkNew<vtkLaminaImageCompare> cmp;
  ASSERT_TRUE(cmp->Compare(image, ref));
  rmse = cmp->GetRMSE();
  std::cout << label << ": rmse " << rmse << " max " << cmp->GetMaxAbsError() << "\n";
}

// What CompareWithReference measured on llvmpipe for one view: the RMSE over the pixels at least
// 2 inside the reference's silhouette, and over its silhouette band (2 pixels either side of the
// edge, where a ray's chord is shorter than a slab and the slices' placement, not the
// integration, decides the pixel).
struct ReferenceRMSE
{
  double Interior, Band;
};

// The four views CompareWithReference renders, in its order.
struct ReferenceBounds
{
  ReferenceRMSE CompositePerspective, CompositeParallel, MIPPerspective, MIPParallel;
  double Other; // on any other renderer: the whole image's RMSE (ACCURACY.md's figure)
};

// Composite and MIP, perspective and parallel, 2 slices per voxel, seen from azimuth 30,
// elevation 20, against the reference: inside the silhouette and in its band, each within 1.1x
// of what llvmpipe measured (`bounds`). A rerun there is bit-identical and llvmpipe's code for
// another CPU (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1) moves these RMSEs by under 0.1%, so 10% is
// head-room that still sees a regression of a tenth (a MIP sampled 6 times a slab instead of 8
// raises the MRI's by a fifth). On another renderer the whole image within `bounds.Other`.
inline void CompareWithReference(Scene& scene, const std::string& name, const double focal[3],
  double distance, double parallelScale, double angle, const ReferenceBounds& bounds)
{
  const double dir[3] = { -std::sin(30 * Pi / 180) * std::cos(20 * Pi / 180),
    -std::sin(20 * Pi / 180), -std::cos(30 * Pi / 180) * std::cos(20 * Pi / 180) };
  const ReferenceRMSE* measured[4] = { &bounds.CompositePerspective, &bounds.CompositeParallel,
    &bounds.MIPPerspective, &bounds.MIPParallel };
  const double margin = 1.1;
  scene.Mapper->SetSlicesPerVoxel(2.0);
  int view = 0;
  for (int blend : { vtkVolumeMapper::COMPOSITE_BLEND, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND })
  {
    for (bool parallel : { false, true })
    {
      const ReferenceRMSE& m = *measured[view++];
      scene.Mapper->SetBlendMode(blend);
      Aim(scene.Camera(), focal, dir, distance, parallel, parallel ? parallelScale : angle);
      const auto t0 = std::chrono::steady_clock::now();
      vtkImageData* image = scene.Render();
      const double renderSeconds = Seconds(t0);
      ASSERT_TRUE(scene.Stats()->GetRendered());
      ASSERT_TRUE(AllFinite(image));
      const auto t1 = std::chrono::steady_clock::now();
      auto ref = scene.Reference();
      const double refSeconds = Seconds(t1);
      vtkNew<vtkLaminaImageCompare> cmp;
      ASSERT_TRUE(cmp->Compare(image, ref));
      const double rmse = cmp->GetRMSE(), maxErr = cmp->GetMaxAbsError();
      const int* where = cmp->GetMaxErrorLocation();
      const int at[3] = { where[0], where[1], where[2] };
      int kept = 0, covered = 0, banded = 0;
      auto interior = InteriorMask(ref, 2, &kept, &covered);
      auto band = BandMask(ref, 2, &banded);
      ASSERT_TRUE(cmp->Compare(image, ref, interior));
      const double interiorRMSE = cmp->GetRMSE();
      ASSERT_TRUE(cmp->Compare(image, ref, band));
      const double bandRMSE = cmp->GetRMSE();
      const char* mode = blend == vtkVolumeMapper::COMPOSITE_BLEND ? "composite" : "mip";
      const std::string label = name + " " + mode + (parallel ? " parallel" : " perspective");
      std::cout << label << ": rmse " << rmse << " (" << kept
                << " pixels 2 inside the silhouette: " << interiorRMSE << "; " << banded
                << " in its band: " << bandRMSE << ") max " << maxErr << " at " << at[0] << ","
                << at[1] << " c" << at[2] << "; slices " << scene.Stats()->GetSlicesDrawn()
                << ", render " << renderSeconds << " s, reference " << refSeconds << " s\n";
      // The picture is there: most of the window's pixels are the volume's.
      EXPECT_GT(kept, scene.W * scene.H / 4) << label;
      if (lamina_test::OnLlvmpipe())
      {
        EXPECT_LE(interiorRMSE, margin * m.Interior) << label << " inside the silhouette";
        EXPECT_LE(bandRMSE, margin * m.Band) << label << " in the silhouette band";
      }
      else
      {
        EXPECT_LE(rmse, bounds.Other) << label;
      }
      const std::string file = name + "-" + mode + (parallel ? "-parallel" : "-perspective");
      WritePNG(image, file);
      WritePNG(ref, file + "-ref");
    }
  }
}

// The least-squares slope of log error against log spacing (spacing = 1 / rate).
inline double LogLogSlopeOverRates(const std::vector<double>& rates, const std::vector<double>& err)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int n = static_cast<int>(rates.size());
  for (int k = 0; k < n; ++k)
  {
    const double x = std::log(1.0 / rates[k]), y = std::log(err[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return n >= 2 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : 0.0;
}

// What OpticalDepthConverges samples: a smooth trilinear field post-classified (second order:
// slabs centred on their slice make the interior a midpoint rule), the same pre-integrated
// (second order), or the field nearest-interpolated, which jumps at every voxel face (first
// order: the slab holding a face takes one side's value for all of it).
enum class ConvergenceKind
{
  Smooth,
  PreIntegrated,
  Nearest
};

// The RMSE OpticalDepthConverges measures on llvmpipe at one slice per voxel (over the covered
// pixels; egl and xvfb alike): { gaussian, sphere, ramp } per mode and kind.
inline double MeasuredOpticalDepthRMSE(int mode, ConvergenceKind kind, const std::string& field)
{
  const bool axis = mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED;
  const double view[3][3] = { { 4.463e-5, 1.0552e-4, 1.1296e-4 },
    { 1.3783e-5, 2.1872e-5, 3.8133e-7 }, { 2.3655e-3, 4.2316e-3, 1.3218e-3 } };
  const double stacks[3][3] = { { 2.8984e-4, 8.6648e-4, 2.7437e-4 },
    { 7.1278e-5, 2.1596e-4, 3.4746e-7 }, { 2.9460e-3, 5.1821e-3, 2.4870e-3 } };
  const int k = static_cast<int>(kind);
  const int f = field == "gaussian" ? 0 : (field == "sphere" ? 1 : 2);
  return axis ? stacks[k][f] : view[k][f];
}

// 2. Analytic optical depth (ACCURACY.md #2): smooth fields in a 33^3 volume (Gaussian blob,
// sphere density, linear ramp), opacity linear in the scalar (0.3 per unit distance: the table
// holds it exactly) and a constant colour, against the fp64 reference, perspective and oblique,
// in the slicing `mode`. The slices double from 0.5 to 32 per voxel (about 26 .. 1664 through
// the volume, spanning the catalog's 64 -> 1024): over the pixels the volume covers the RMSE
// falls with every doubling while it is above the float floor, at the order `kind` has (the
// log-log slope over the rates above the floor), and each rate's RMSE stays within 1.1x of what
// llvmpipe measured (printed; the table below).
inline void OpticalDepthConverges(int mode, ConvergenceKind kind)
{
  const auto start = std::chrono::steady_clock::now();
  const int W = 64, H = 64;
  Scene scene(W, H);
  ASSERT_TRUE(scene.Window);
  scene.Mapper->SetSlicingMode(mode);
  scene.Mapper->SetPreIntegration(kind == ConvergenceKind::PreIntegrated);
  if (kind == ConvergenceKind::Nearest)
  {
    scene.Property->SetInterpolationTypeToNearest();
  }
  struct Case
  {
    const char* Name;
    std::function<double(double, double, double)> F;
  } cases[] = {
    { "gaussian",
      [](double x, double y, double z)
      {
        const double r2 = (x - 16) * (x - 16) + (y - 16) * (y - 16) + (z - 16) * (z - 16);
        return std::exp(-r2 / (2.0 * 3.0 * 3.0));
      } },
    { "sphere",
      [](double x, double y, double z)
      {
        const double q =
          1.0 - ((x - 16) * (x - 16) + (y - 16) * (y - 16) + (z - 16) * (z - 16)) / (12.0 * 12.0);
        return q > 0.0 ? q * q : 0.0;
      } },
    { "ramp", [](double x, double, double) { return x / 32.0; } },
  };
  scene.Color->AddRGBPoint(0.0, 1.0, 0.5, 0.25);
  scene.Color->AddRGBPoint(1.0, 1.0, 0.5, 0.25);
  scene.Opacity->AddPoint(0.0, 0.0);
  scene.Opacity->AddPoint(1.0, 0.3);
  const std::vector<double> rates = { 0.5, 1, 2, 4, 8, 16, 32 };
  // The float floor: measured on llvmpipe at >= 8 slices per voxel for the Gaussian and the
  // sphere, RMSE 4e-7 .. 1.5e-6 (fp32 positions, texture filtering and blending; pre-integrated:
  // the 256-node table). Below 1e-5 (about 10x that) a doubling need not lower the error, and
  // such points do not enter the slope.
  const double floorRMSE = 1e-5;
  const double focal[3] = { 16, 16, 16 };
  const double dir[3] = { -std::sin(30 * Pi / 180) * std::cos(20 * Pi / 180),
    -std::sin(20 * Pi / 180), -std::cos(30 * Pi / 180) * std::cos(20 * Pi / 180) };
  const char* kindName = kind == ConvergenceKind::Smooth
    ? "post-classified"
    : (kind == ConvergenceKind::PreIntegrated ? "pre-integrated" : "nearest");
  for (const Case& c : cases)
  {
    scene.SetInput(Field(33, c.F));
    Aim(scene.Camera(), focal, dir, 90.0, false, 30.0);
    scene.Mapper->SetSlicesPerVoxel(1.0);
    scene.Render();
    auto ref = scene.Reference();
    int covered = 0, kept = 0;
    auto mask = CoverageMask(ref, &covered);
    auto interior = InteriorMask(ref, 2, &kept, nullptr);
    EXPECT_GT(covered, W * H / 5) << c.Name << ": the volume is there";
    std::vector<double> rmse;
    std::cout << (mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED ? "axis-aligned "
                                                                    : "view-aligned ")
              << kindName << " " << c.Name << " (rmse over " << covered << " covered pixels / over "
              << kept << " pixels 2 inside the silhouette; max):";
    for (double spv : rates)
    {
      scene.Mapper->SetSlicesPerVoxel(spv);
      vtkImageData* image = scene.Render();
      ASSERT_TRUE(scene.Stats()->GetRendered());
      ASSERT_TRUE(AllFinite(image));
      vtkNew<vtkLaminaImageCompare> cmp;
      ASSERT_TRUE(cmp->Compare(image, ref, mask));
      rmse.push_back(cmp->GetRMSE());
      const double maxErr = cmp->GetMaxAbsError();
      ASSERT_TRUE(cmp->Compare(image, ref, interior));
      std::cout << "\n  spv " << spv << " (" << scene.Stats()->GetSlicesDrawn()
                << " slices): " << rmse.back() << " / " << cmp->GetRMSE() << "; " << maxErr;
    }
    // Where the asymptotic order shows: from the coarsest rate in the view-aligned mode; in the
    // axis-aligned mode from 1 quad per voxel plane (at 0.5 the error is not yet asymptotic:
    // 0.5 -> 1 falls 1.4x, each doubling after it 3.9-4.4x), and nearest from 2 (at 1 the quads
    // lie on the voxel planes, so each slab [k - 1/2, k + 1/2] takes the nearest field exactly
    // along the stack's axis, an error below the first-order trend).
    const double firstRate = mode == vtkTextureSliceVolumeMapper::VIEW_ALIGNED
      ? 0.5
      : (kind == ConvergenceKind::Nearest ? 2.0 : 1.0);
    std::vector<double> x, y;
    for (std::size_t k = 0; k < rates.size(); ++k)
    {
      if (rates[k] >= firstRate && rmse[k] >= floorRMSE)
      {
        x.push_back(rates[k]);
        y.push_back(rmse[k]);
      }
      if (k > 0 && rates[k - 1] >= firstRate && rmse[k - 1] >= floorRMSE)
      {
        // Each doubling lowers the error while it is above the float floor.
        EXPECT_LT(rmse[k], rmse[k - 1]) << c.Name << " at " << rates[k] << " slices per voxel";
      }
    }
    const double slope = LogLogSlopeOverRates(x, y);
    std::cout << "\n  slope " << slope << " over " << x.size() << " rates from " << firstRate
              << " above " << floorRMSE << "\n";
    if (kind == ConvergenceKind::Nearest)
    {
      ASSERT_GE(x.size(), 3u) << c.Name << ": too few rates above the floor for a slope";
      EXPECT_GE(slope, 0.8) << c.Name << ": first order where the field jumps";
      EXPECT_LE(slope, 1.3) << c.Name << ": first order where the field jumps";
    }
    else if (kind == ConvergenceKind::Smooth)
    {
      ASSERT_GE(x.size(), 3u) << c.Name << ": too few rates above the floor for a slope";
      EXPECT_GE(slope, 1.8) << c.Name << ": second order on a smooth field";
      EXPECT_LE(slope, 2.5) << c.Name;
    }
    else
    {
      // Pre-integrated errors reach the floor (the 256-node table, 1.5e-6 .. 2.5e-6 here) by 4
      // slices per voxel, leaving two or three rates above it, where the view-aligned lattice's
      // placement makes single doublings uneven (sphere: 5.1x, 2.1x, 4.1x): the slope shown is
      // printed, and TestPreIntegration's ConvergenceOrder asserts the order (>= 1.8, both
      // modes) on a field whose errors stay above the floor. A linear field is integrated
      // exactly: only float noise at every rate.
      if (std::string(c.Name) == "ramp")
      {
        // Measured up to 5.2e-6 (fp32 blending over 1,668 slices).
        EXPECT_LE(*std::max_element(rmse.begin(), rmse.end()), 1e-5) << "a linear field";
      }
    }
    if (kind != ConvergenceKind::Nearest)
    {
      // The catalog: down to <= 1e-4 at the finest rate (here about 1664 slices).
      EXPECT_LE(rmse.back(), 1e-4) << c.Name;
    }
    // The absolute error at one slice per voxel against the fp64 reference: within 1.1x of
    // llvmpipe's measurement (below); ACCURACY's 2e-3 elsewhere.
    const double measured = MeasuredOpticalDepthRMSE(mode, kind, c.Name);
    // (2e-6 where the measurement is float noise itself.)
    EXPECT_LE(rmse[1], lamina_test::Bound(std::max(1.1 * measured, 2e-6), 2e-3))
      << c.Name << " at one slice per voxel (measured " << measured << ")";
  }
  std::cout << "OpticalDepthConverges: " << Seconds(start) << " s\n";
}

// The Phong coefficients of the shaded scenes (TestAgainstVTK's shaded peers and polygonal
// isosurface, TestShadedReference): ambient 0.1, diffuse 0.7, specular 0.2 at power 10, on a
// vtkVolumeProperty or an actor's vtkProperty.
template <class Property>
inline void SetPeersPhong(Property* property)
{
  property->SetAmbient(0.1);
  property->SetDiffuse(0.7);
  property->SetSpecular(0.2);
  property->SetSpecularPower(10.0);
}

// The wavelet (Wavelet) as the scene's input, its scalar range in `range`.
inline void WaveletInput(Scene& scene, double range[2])
{
  auto wavelet = Wavelet();
  scene.SetInput(wavelet);
  wavelet->GetPointData()->GetScalars()->GetRange(range);
}

// A blue-yellow-red colour map over `range` and an opacity ramp: 0 at the bottom, `knee` at 30%
// of the range, `top` at the top.
inline void BlueYellowRed(Scene& scene, const double range[2], double knee, double top)
{
  scene.Color->AddRGBPoint(range[0], 0.1, 0.2, 0.9);
  scene.Color->AddRGBPoint(0.5 * (range[0] + range[1]), 0.9, 0.9, 0.3);
  scene.Color->AddRGBPoint(range[1], 0.9, 0.1, 0.1);
  scene.Opacity->AddPoint(range[0], 0.0);
  scene.Opacity->AddPoint(range[0] + 0.3 * (range[1] - range[0]), knee);
  scene.Opacity->AddPoint(range[1], top);
}

// The wavelet with a blue-yellow-red colour map and a faint-to-moderate opacity ramp.
inline void SetUpWavelet(Scene& scene)
{
  double range[2];
  WaveletInput(scene, range);
  BlueYellowRed(scene, range, 0.01, 0.15);
}

const char* const MRIPath = "/usr/share/mricron/templates/ch2.nii.gz";

// Whether the MRI is there; a failure naming the package when it is not (scripts/setup.sh
// installs it, so a missing file is a broken set-up, never a reason to skip).
inline bool HaveMRI()
{
  const bool there = std::ifstream(MRIPath).good();
  EXPECT_TRUE(there) << MRIPath << " is missing: install mricron-data (scripts/setup.sh does)";
  return there;
}

// ch2.nii.gz (181 x 217 x 181 at 1 mm) resampled by `factor` (by default to a quarter: 46 x 55 x
// 46 at 4 mm, linear, still unsigned char, which keeps the fp64 reference fast), with a
// skin-to-bone colour map and an opacity per voxel spacing (the same look at every factor).
// Returns the focal point (the volume centre) in `focal`.
inline void SetUpMRI(Scene& scene, double focal[3], double factor = 0.25)
{
  vtkNew<vtkNIFTIImageReader> reader;
  reader->SetFileName(MRIPath);
  vtkNew<vtkImageResample> resample;
  resample->SetInputConnection(reader->GetOutputPort());
  resample->SetMagnificationFactors(factor, factor, factor);
  resample->Update();
  auto mri = vtkSmartPointer<vtkImageData>::New();
  mri->DeepCopy(resample->GetOutput());
  int dims[3];
  mri->GetDimensions(dims);
  double range[2], bounds[6];
  mri->GetPointData()->GetScalars()->GetRange(range);
  mri->GetBounds(bounds);
  std::cout << "MRI " << dims[0] << " x " << dims[1] << " x " << dims[2] << " "
            << mri->GetPointData()->GetScalars()->GetDataTypeAsString() << " range " << range[0]
            << ".." << range[1] << " spacing " << mri->GetSpacing()[0] << "\n";
  scene.SetInput(mri);
  scene.Property->SetScalarOpacityUnitDistance(mri->GetSpacing()[0]); // one (resampled) voxel
  const double r0 = range[0], w = range[1] - range[0];
  scene.Color->AddRGBPoint(r0, 0.0, 0.0, 0.0);
  scene.Color->AddRGBPoint(r0 + 0.3 * w, 0.8, 0.5, 0.4);
  scene.Color->AddRGBPoint(r0 + w, 1.0, 1.0, 0.9);
  scene.Opacity->AddPoint(r0, 0.0);
  scene.Opacity->AddPoint(r0 + 0.15 * w, 0.0);
  scene.Opacity->AddPoint(r0 + 0.5 * w, 0.1);
  scene.Opacity->AddPoint(r0 + w, 0.4);
  for (int a = 0; a < 3; ++a)
  {
    focal[a] = 0.5 * (bounds[2 * a] + bounds[2 * a + 1]);
  }
}

// The wavelet against the reference (CompareWithReference) in the scene's mapper's `mode`.
inline void WaveletAgainstTheReference(int mode, const ReferenceBounds& bounds)
{
  const auto start = std::chrono::steady_clock::now();
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  scene.Mapper->SetSlicingMode(mode);
  SetUpWavelet(scene);
  const double focal[3] = { 0.5, 0.5, 0.5 };
  CompareWithReference(scene, "wavelet", focal, 90.0, 28.0, 30.0, bounds);
  std::cout << "wavelet against the reference: " << Seconds(start) << " s\n";
}

// The MRI (resampled to 4 mm) against the reference in the scene's mapper's `mode`.
inline void MRIAgainstTheReference(int mode, const ReferenceBounds& bounds)
{
  ASSERT_TRUE(HaveMRI());
  const auto start = std::chrono::steady_clock::now();
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  scene.Mapper->SetSlicingMode(mode);
  double focal[3];
  SetUpMRI(scene, focal);
  CompareWithReference(scene, "mri", focal, 500.0, 120.0, 30.0, bounds);
  std::cout << "MRI against the reference: " << Seconds(start) << " s\n";
}

//==============================================================================
// The tests both mapper test executables run, each in its own mode (the parameter):
// TestTextureSliceMapper instantiates MapperMode for the view-aligned mode, TestAxisAlignedMapper
// for the axis-aligned one; the other executables that include this header, for neither.
class MapperMode : public ::testing::TestWithParam<int>
{
};
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(MapperMode);

// Analytic optical depth (ACCURACY.md #2): OpticalDepthConverges (in the axis-aligned mode, quads
// interpolating between planes: the trilinear field).
TEST_P(MapperMode, OpticalDepthConverges)
{
  OpticalDepthConverges(GetParam(), ConvergenceKind::Smooth);
}

TEST_P(MapperMode, OpticalDepthConvergesPreIntegrated)
{
  OpticalDepthConverges(GetParam(), ConvergenceKind::PreIntegrated);
}

TEST_P(MapperMode, OpticalDepthConvergesFirstOrderWhereTheFieldJumps)
{
  OpticalDepthConverges(GetParam(), ConvergenceKind::Nearest);
}

// Real data against the reference at 2 slices per voxel (the axis-aligned mode: 2 quads per voxel
// plane): the VTK wavelet and the MRI ch2.nii.gz, composite and MIP, perspective and parallel:
// inside the silhouette and in its band within 1.1x of llvmpipe's measured RMSE ({ interior,
// band } per view below, by mode, measured on the egl and xvfb routes alike); on other renderers
// RMSE <= 2e-3 over the whole image (ACCURACY.md; the axis-aligned mode, ACCURACY.md #9's
// reference half: 4e-3).
inline const ReferenceBounds& RealDataBounds(int mode, const std::string& data)
{
  static const std::map<std::string, ReferenceBounds> measured = {
    { "slice3d wavelet",
      { { 1.13e-4, 3.47e-5 }, { 1.05e-4, 3.31e-5 }, { 4.57e-5, 2.49e-5 }, { 4.58e-5, 1.97e-5 },
        2e-3 } },
    { "slice3d mri",
      { { 1.116e-3, 5.98e-4 }, { 1.042e-3, 6.83e-4 }, { 1.648e-3, 6.03e-4 }, { 1.535e-3, 7.29e-4 },
        2e-3 } },
    { "slice2d wavelet",
      { { 2.07e-4, 7.67e-5 }, { 1.60e-4, 6.27e-5 }, { 6.01e-5, 3.49e-5 }, { 5.60e-5, 2.51e-5 },
        4e-3 } },
    { "slice2d mri",
      { { 3.936e-3, 1.617e-3 }, { 3.277e-3, 1.650e-3 }, { 2.579e-3, 6.54e-4 },
        { 2.301e-3, 7.39e-4 }, 4e-3 } },
  };
  return measured.at(ModeName(mode) + (" " + data));
}

TEST_P(MapperMode, WaveletMatchesTheReference)
{
  WaveletAgainstTheReference(GetParam(), RealDataBounds(GetParam(), "wavelet"));
}

TEST_P(MapperMode, MRIMatchesTheReference)
{
  MRIAgainstTheReference(GetParam(), RealDataBounds(GetParam(), "mri"));
}

// Which table a composite slab's opacity comes from: the extinction table (1 - exp(-tau e), no
// logarithm) for the wavelet's ramp to 0.15, which it interpolates as closely as the opacity
// table; the opacity table (1 - (1 - a)^e) for a ramp up to 1, where linear tau misses the last
// interval (vtkTransferFunctionAdaptor's ExtinctionTableHoldsColourAndOpticalDepth), and for
// MIP. Either way the picture is the reference's, within 1.1x of llvmpipe's measured RMSE.
TEST_P(MapperMode, OpacityFromTheCloserTable)
{
  const int mode = GetParam();
  Scene scene(96, 96);
  ASSERT_TRUE(scene.Window);
  scene.Mapper->SetSlicingMode(mode);
  scene.Mapper->SetSlicesPerVoxel(2.0);
  double range[2];
  WaveletInput(scene, range);
  const double focal[3] = { 0.5, 0.5, 0.5 };
  const double dir[3] = { -0.47, -0.34, -0.81 };
  Aim(scene.Camera(), focal, dir, 90.0, true, 28.0);
  const bool axisAligned = mode == vtkTextureSliceVolumeMapper::AXIS_ALIGNED;
  const struct
  {
    double Top;
    int Blend;
    bool Extinction;
    double Measured; // llvmpipe's RMSE against the reference inside the silhouette, by mode
  } cases[] = {
    { 0.15, vtkVolumeMapper::COMPOSITE_BLEND, true, axisAligned ? 1.61e-4 : 9.73e-5 },
    { 1.0, vtkVolumeMapper::COMPOSITE_BLEND, false, axisAligned ? 6.41e-4 : 3.35e-4 },
    { 0.15, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, false, axisAligned ? 5.58e-5 : 4.51e-5 },
  };
  for (const auto& c : cases)
  {
    scene.Color->RemoveAllPoints();
    scene.Opacity->RemoveAllPoints();
    BlueYellowRed(scene, range, 0.01, c.Top);
    scene.Mapper->SetBlendMode(c.Blend);
    vtkImageData* image = scene.Render();
    ASSERT_TRUE(scene.Stats()->GetRendered());
    const std::string label =
      std::string(c.Blend == vtkVolumeMapper::COMPOSITE_BLEND ? "composite" : "mip") +
      ", opacity up to " + std::to_string(c.Top);
    EXPECT_EQ(scene.Stats()->GetExtinctionTableUsed(), c.Extinction) << label;
    auto ref = scene.Reference();
    int kept = 0, covered = 0;
    auto interior = InteriorMask(ref, 2, &kept, &covered);
    vtkNew<vtkLaminaImageCompare> cmp;
    ASSERT_TRUE(cmp->Compare(image, ref, interior));
    std::cout << label << ": extinction table " << scene.Stats()->GetExtinctionTableUsed()
              << ", rmse inside the silhouette " << cmp->GetRMSE() << " (" << kept << " pixels)\n";
    EXPECT_GT(kept, scene.W * scene.H / 4) << label;
    EXPECT_LE(cmp->GetRMSE(), lamina_test::Bound(1.1 * c.Measured, 2e-3)) << label;
  }
}
}

#endif
