// Tests of vtkVolumeReferenceIntegrator against closed forms.
//
// Every expectation is computed here independently of the integrator: pixel rays from the
// camera's own parameters (position, focal point, view up, parallel scale / view angle), chord
// lengths by ray-box slab intersection, optical depths in closed form.

#include "LaminaTestUtilities.h"
#include "vtkVolumeReferenceIntegrator.h"

#include "vtkAbstractMapper.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkContourValues.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkImplicitFunction.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRTAnalyticSource.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkSphere.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{
const double Pi = 3.14159265358979323846;

//------------------------------------------------------------------------------
// Implicit fields used by the analytic tests.

// The implicit function F::Value(x), of zero gradient; F's parameters are its public members.
template <class F>
class FieldOf
  : public vtkImplicitFunction
  , public F
{
public:
  static FieldOf* New()
  {
    auto result = new FieldOf;
    result->InitializeObjectBase();
    return result;
  }
  vtkTypeMacro(FieldOf, vtkImplicitFunction);
  using vtkImplicitFunction::EvaluateFunction;
  double EvaluateFunction(double x[3]) override { return this->F::Value(x); }
  void EvaluateGradient(double*, double g[3]) override { g[0] = g[1] = g[2] = 0.0; }
};

// f = 1 - exp(-K * Unit * D::Density(x)): with the identity opacity function alpha(f) = f the
// extinction is exactly mu = -ln(1 - alpha)/Unit = K * D::Density(x).
template <class D>
struct Optical : D
{
  double Value(const double x[3]) const
  {
    return -std::expm1(-this->K * this->Unit * this->D::Density(x));
  }
  double K = 1.0;
  double Unit = 1.0;
};

// G(x), a Gaussian.
struct Gaussian
{
  double Density(const double x[3]) const
  {
    double r2 = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      r2 += (x[k] - this->Center[k]) * (x[k] - this->Center[k]);
    }
    return std::exp(-r2 / (2.0 * this->Sigma * this->Sigma));
  }
  double Center[3] = { 0.0, 0.0, 0.0 };
  double Sigma = 1.0;
};

// rho = (1 - r^2/R^2)^2 inside R, 0 outside.
struct SphereBump
{
  double Density(const double x[3]) const
  {
    const double q = 1.0 - (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) / (this->R * this->R);
    return q > 0.0 ? q * q : 0.0;
  }
  double R = 1.0;
};

// f = |x| (distance to the origin).
struct Radius
{
  double Value(const double x[3]) const
  {
    return std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  }
};

using GaussianOpticalField = FieldOf<Optical<Gaussian>>;
using SphereOpticalField = FieldOf<Optical<SphereBump>>;
using RadiusField = FieldOf<Radius>;

// The Gaussian optical field of the given centre, sigma, K and unit distance.
vtkSmartPointer<GaussianOpticalField> MakeGaussianField(
  const std::array<double, 3>& centre, double sigma, double k, double unit)
{
  auto field = vtkSmartPointer<GaussianOpticalField>::New();
  std::copy(centre.begin(), centre.end(), field->Center);
  field->Sigma = sigma;
  field->K = k;
  field->Unit = unit;
  return field;
}

//------------------------------------------------------------------------------
void Report(const char* name, double value)
{
  std::cout << "[ MAXERR   ] " << name << " = " << value << std::endl;
}

// Reports the largest error `value` of `name` and expects it <= bound.
void ReportMax(const char* name, double value, double bound)
{
  Report(name, value);
  EXPECT_LE(value, bound) << name;
}

void Normalize(double v[3])
{
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  v[0] /= n;
  v[1] /= n;
  v[2] /= n;
}

void Cross(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

vtkSmartPointer<vtkCamera> MakeCamera(const double focal[3], const double toCamera[3],
  double distance, const double up[3], bool parallel, double scaleOrAngle, double nearClip,
  double farClip)
{
  double dir[3] = { toCamera[0], toCamera[1], toCamera[2] };
  Normalize(dir);
  auto cam = vtkSmartPointer<vtkCamera>::New();
  cam->SetFocalPoint(focal[0], focal[1], focal[2]);
  cam->SetPosition(
    focal[0] + distance * dir[0], focal[1] + distance * dir[1], focal[2] + distance * dir[2]);
  cam->SetViewUp(up[0], up[1], up[2]);
  cam->OrthogonalizeViewUp();
  cam->SetParallelProjection(parallel ? 1 : 0);
  if (parallel)
  {
    cam->SetParallelScale(scaleOrAngle);
  }
  else
  {
    cam->SetViewAngle(scaleOrAngle);
  }
  cam->SetClippingRange(nearClip, farClip);
  return cam;
}

// The same with the vectors given by value.
vtkSmartPointer<vtkCamera> MakeCamera(const std::array<double, 3>& focal,
  const std::array<double, 3>& toCamera, double distance, const std::array<double, 3>& up,
  bool parallel, double scaleOrAngle, double nearClip, double farClip)
{
  return MakeCamera(
    focal.data(), toCamera.data(), distance, up.data(), parallel, scaleOrAngle, nearClip, farClip);
}

// The ray of pixel (i, j) built from the camera parameters (not from its matrices).
struct Ray
{
  double O[3];
  double D[3];
};

Ray PixelRay(vtkCamera* cam, int i, int j, int w, int h)
{
  double pos[3];
  double fp[3];
  double up[3];
  cam->GetPosition(pos);
  cam->GetFocalPoint(fp);
  cam->GetViewUp(up);
  double dop[3] = { fp[0] - pos[0], fp[1] - pos[1], fp[2] - pos[2] };
  Normalize(dop);
  double right[3];
  Cross(dop, up, right);
  Normalize(right);
  double upn[3];
  Cross(right, dop, upn);
  const double x = (i + 0.5) / w * 2.0 - 1.0;
  const double y = (j + 0.5) / h * 2.0 - 1.0;
  const double aspect = static_cast<double>(w) / h;
  Ray r;
  if (cam->GetParallelProjection())
  {
    const double s = cam->GetParallelScale();
    for (int k = 0; k < 3; ++k)
    {
      r.O[k] = pos[k] + x * s * aspect * right[k] + y * s * upn[k];
      r.D[k] = dop[k];
    }
  }
  else
  {
    const double t = std::tan(cam->GetViewAngle() * Pi / 360.0);
    for (int k = 0; k < 3; ++k)
    {
      r.O[k] = pos[k];
      r.D[k] = dop[k] + x * t * aspect * right[k] + y * t * upn[k];
    }
    Normalize(r.D);
  }
  return r;
}

// Chord of the (infinite) line through a box; returns false if it misses. margin grows
// (positive) or shrinks (negative) the box.
bool BoxChord(const Ray& r, const double b[6], double& tin, double& tout, double margin = 0.0)
{
  tin = -std::numeric_limits<double>::infinity();
  tout = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k)
  {
    const double lo = b[2 * k] - margin;
    const double hi = b[2 * k + 1] + margin;
    if (r.D[k] == 0.0)
    {
      if (r.O[k] < lo || r.O[k] > hi)
      {
        return false;
      }
      continue;
    }
    double t1 = (lo - r.O[k]) / r.D[k];
    double t2 = (hi - r.O[k]) / r.D[k];
    if (t1 > t2)
    {
      std::swap(t1, t2);
    }
    tin = std::max(tin, t1);
    tout = std::min(tout, t2);
  }
  return tin < tout;
}

// Point scalars f(x, y, z) at the physical points of an axis-aligned image.
vtkSmartPointer<vtkImageData> MakeImage(const int dims[3], const double spacing[3],
  const double origin[3], const std::function<double(double, double, double)>& f)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(dims[0], dims[1], dims[2]);
  img->SetSpacing(spacing[0], spacing[1], spacing[2]);
  img->SetOrigin(origin[0], origin[1], origin[2]);
  vtkNew<vtkDoubleArray> a;
  a->SetName("s");
  a->SetNumberOfTuples(static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2]);
  vtkIdType id = 0;
  for (int k = 0; k < dims[2]; ++k)
  {
    for (int j = 0; j < dims[1]; ++j)
    {
      for (int i = 0; i < dims[0]; ++i)
      {
        a->SetValue(id++,
          f(origin[0] + i * spacing[0], origin[1] + j * spacing[1], origin[2] + k * spacing[2]));
      }
    }
  }
  img->GetPointData()->SetScalars(a);
  return img;
}

// The same with the grid given by value.
vtkSmartPointer<vtkImageData> MakeImage(const std::array<int, 3>& dims,
  const std::array<double, 3>& spacing, const std::array<double, 3>& origin,
  const std::function<double(double, double, double)>& f)
{
  return MakeImage(dims.data(), spacing.data(), origin.data(), f);
}

struct RGBNode
{
  double X;
  double R;
  double G;
  double B;
};

vtkSmartPointer<vtkVolumeProperty> MakeProperty(const std::vector<std::pair<double, double>>& alpha,
  const std::vector<RGBNode>& rgb, double unit, bool linear)
{
  auto prop = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkNew<vtkPiecewiseFunction> pwf;
  for (const auto& n : alpha)
  {
    pwf->AddPoint(n.first, n.second);
  }
  vtkNew<vtkColorTransferFunction> ctf;
  for (const auto& n : rgb)
  {
    ctf->AddRGBPoint(n.X, n.R, n.G, n.B);
  }
  prop->SetScalarOpacity(pwf);
  prop->SetColor(ctf);
  prop->SetScalarOpacityUnitDistance(unit);
  if (linear)
  {
    prop->SetInterpolationTypeToLinear();
  }
  else
  {
    prop->SetInterpolationTypeToNearest();
  }
  return prop;
}

const double* Pixel(vtkImageData* img, int i, int j)
{
  vtkDoubleArray* a = vtkDoubleArray::SafeDownCast(img->GetPointData()->GetArray("RGBA"));
  const int w = img->GetDimensions()[0];
  return a->GetPointer(4 * (static_cast<vtkIdType>(j) * w + i));
}

double MaxAbsDiff(vtkImageData* a, vtkImageData* b)
{
  vtkDoubleArray* x = vtkDoubleArray::SafeDownCast(a->GetPointData()->GetArray("RGBA"));
  vtkDoubleArray* y = vtkDoubleArray::SafeDownCast(b->GetPointData()->GetArray("RGBA"));
  EXPECT_EQ(x->GetNumberOfValues(), y->GetNumberOfValues());
  double m = 0.0;
  for (vtkIdType i = 0; i < x->GetNumberOfValues(); ++i)
  {
    m = std::max(m, std::fabs(x->GetValue(i) - y->GetValue(i)));
  }
  return m;
}

// A deep copy of the last output (the integrator reuses its output object).
vtkSmartPointer<vtkImageData> Snapshot(vtkVolumeReferenceIntegrator* ri)
{
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->DeepCopy(ri->GetOutput());
  return copy;
}

vtkSmartPointer<vtkImageData> Wavelet(int half)
{
  vtkNew<vtkRTAnalyticSource> src;
  src->SetWholeExtent(-half, half, -half, half, -half, half);
  src->Update();
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->DeepCopy(src->GetOutput());
  return img;
}

vtkSmartPointer<vtkVolumeProperty> WaveletProperty(bool linear)
{
  return MakeProperty({ { 40.0, 0.0 }, { 120.0, 0.05 }, { 200.0, 0.3 }, { 280.0, 0.8 } },
    { { 40.0, 0.1, 0.2, 0.9 }, { 160.0, 0.9, 0.9, 0.2 }, { 280.0, 0.9, 0.1, 0.1 } }, 2.0, linear);
}

vtkSmartPointer<vtkCamera> WaveletCamera(double half)
{
  return MakeCamera({ 0.0, 0.0, 0.0 }, { 0.45, 0.35, 0.82 }, 4.0 * half, { 0.0, 1.0, 0.0 }, false,
    40.0, 0.5 * half, 8.0 * half);
}

// Point scalars with several components, value f(comp, x, y, z), in the given array type.
vtkSmartPointer<vtkImageData> MakeMultiImage(const int dims[3], const double spacing[3],
  const double origin[3], int ncomp, vtkDataArray* a,
  const std::function<double(int, double, double, double)>& f)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(dims[0], dims[1], dims[2]);
  img->SetSpacing(spacing[0], spacing[1], spacing[2]);
  img->SetOrigin(origin[0], origin[1], origin[2]);
  a->SetName("m");
  a->SetNumberOfComponents(ncomp);
  a->SetNumberOfTuples(static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2]);
  vtkIdType id = 0;
  for (int k = 0; k < dims[2]; ++k)
  {
    for (int j = 0; j < dims[1]; ++j)
    {
      for (int i = 0; i < dims[0]; ++i)
      {
        for (int c = 0; c < ncomp; ++c)
        {
          a->SetComponent(id, c,
            f(c, origin[0] + i * spacing[0], origin[1] + j * spacing[1],
              origin[2] + k * spacing[2]));
        }
        ++id;
      }
    }
  }
  img->GetPointData()->SetScalars(a);
  return img;
}

// Constant opacity / colour functions of one component of a property.
void SetComponentFunctions(
  vtkVolumeProperty* prop, int comp, double alpha, const double rgb[3], double unit, double weight)
{
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(-10.0, alpha);
  pwf->AddPoint(300.0, alpha);
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(-10.0, rgb[0], rgb[1], rgb[2]);
  ctf->AddRGBPoint(300.0, rgb[0], rgb[1], rgb[2]);
  prop->SetScalarOpacity(comp, pwf);
  prop->SetColor(comp, ctf);
  prop->SetScalarOpacityUnitDistance(comp, unit);
  prop->SetComponentWeight(comp, weight);
}

// Integrator with a property, camera and image size; the field is set by the caller.
vtkSmartPointer<vtkVolumeReferenceIntegrator> MakeIntegrator(
  vtkVolumeProperty* prop, vtkCamera* cam, int w, int h)
{
  auto ri = vtkSmartPointer<vtkVolumeReferenceIntegrator>::New();
  ri->SetVolumeProperty(prop);
  ri->SetCamera(cam);
  ri->SetImageSize(w, h);
  // The shaded closed forms below are Blinn-Phong's unless a test says otherwise (the default
  // follows the VTK built against).
  ri->SetSpecularModelToBlinnPhong();
  return ri;
}

// The same with the image as its input.
vtkSmartPointer<vtkVolumeReferenceIntegrator> MakeIntegrator(
  vtkVolumeProperty* prop, vtkCamera* cam, int w, int h, vtkImageData* input)
{
  auto ri = MakeIntegrator(prop, cam, w, h);
  ri->SetInputData(input);
  return ri;
}

// A property of constant colour c: the opacity nodes `alpha`, the colour given at the first and
// the last of their scalars.
vtkSmartPointer<vtkVolumeProperty> ConstantColourProperty(
  const std::vector<std::pair<double, double>>& alpha, const double c[3], double unit, bool linear)
{
  const double lo = alpha.front().first;
  const double hi = alpha.back().first;
  return MakeProperty(alpha, { { lo, c[0], c[1], c[2] }, { hi, c[0], c[1], c[2] } }, unit, linear);
}

// e = (c a, a): the premultiplied colour of opacity a.
void Premultiply(const double c[3], double a, double e[4])
{
  for (int k = 0; k < 3; ++k)
  {
    e[k] = c[k] * a;
  }
  e[3] = a;
}

// The largest |px[k] - e[k]| over the four components.
double PixelError(const double* px, const double e[4])
{
  double err = 0.0;
  for (int k = 0; k < 4; ++k)
  {
    err = std::max(err, std::fabs(px[k] - e[k]));
  }
  return err;
}

// The largest error of a w x h picture against its expectation: expected(i, j, e) fills e
// (zero on entry) with pixel (i, j)'s expected RGBA, or returns false where the pixel is not
// compared.
double PictureError(
  vtkImageData* out, int w, int h, const std::function<bool(int, int, double[4])>& expected)
{
  double maxErr = 0.0;
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      double e[4] = { 0.0, 0.0, 0.0, 0.0 };
      if (expected(i, j, e))
      {
        maxErr = std::max(maxErr, PixelError(Pixel(out, i, j), e));
      }
    }
  }
  return maxErr;
}

// PictureError of cam's picture of a box: a pixel whose ray misses the box is expected
// transparent; for the others expected(ray, tin, tout, e) fills e (zero on entry) from the chord.
double ChordPictureError(vtkImageData* out, vtkCamera* cam, int w, int h, const double box[6],
  const std::function<void(const Ray&, double, double, double[4])>& expected)
{
  return PictureError(out, w, h,
    [&](int i, int j, double e[4])
    {
      const Ray r = PixelRay(cam, i, j, w, h);
      double tin;
      double tout;
      if (BoxChord(r, box, tin, tout))
      {
        expected(r, tin, tout, e);
      }
      return true;
    });
}

// The length of the ray's chord through the box, 0 where it misses.
double ChordLength(const Ray& r, const double box[6])
{
  double tin;
  double tout;
  return BoxChord(r, box, tin, tout) ? tout - tin : 0.0;
}

// The ray's closest approach to `centre`: its parameter t0 and the squared distance b2 there.
void ClosestApproach(const Ray& r, const double centre[3], double& t0, double& b2)
{
  t0 = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    t0 += (centre[k] - r.O[k]) * r.D[k];
  }
  b2 = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    const double q = r.O[k] + t0 * r.D[k] - centre[k];
    b2 += q * q;
  }
}

// Checks a picture of the box with alpha = 1 - exp(-mu L) over the exact chord L and colour
// c alpha: the pixels whose ray misses the box (grown by 1e-9) must be exactly 0 (asserted;
// call inside ASSERT_NO_FATAL_FAILURE) and are counted in `missed`; for the others hit(err) is
// given the pixel's largest error.
void CheckBoxChordPicture(vtkImageData* out, vtkCamera* cam, int w, int h, const double box[6],
  double mu, const double c[3], int& missed, const std::function<void(double)>& hit)
{
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      const Ray r = PixelRay(cam, i, j, w, h);
      const double* px = Pixel(out, i, j);
      double tin;
      double tout;
      if (!BoxChord(r, box, tin, tout, 1e-9))
      {
        ++missed;
        for (int k = 0; k < 4; ++k)
        {
          ASSERT_EQ(px[k], 0.0) << "pixel " << i << "," << j << " misses the box";
        }
        continue;
      }
      double e[4];
      Premultiply(c, -std::expm1(-mu * ChordLength(r, box)), e);
      hit(PixelError(px, e));
    }
  }
}

// What Render() must do with a bad input: fail with one error naming `keyword`, leaving the
// output (its time and its pixels, `before`) untouched.
void ExpectRenderError(vtkVolumeReferenceIntegrator* ri, lamina_test::ErrorObserver& obs,
  vtkImageData* before, vtkMTimeType outTime, const char* what, const char* keyword)
{
  obs.Count = 0;
  obs.Message.clear();
  EXPECT_EQ(ri->Render(), 0) << what;
  EXPECT_EQ(obs.Count, 1) << what;
  EXPECT_NE(obs.Message.find(keyword), std::string::npos)
    << what << ": message was '" << obs.Message << "'";
  EXPECT_EQ(ri->GetOutput()->GetMTime(), outTime) << what << ": output touched";
  EXPECT_EQ(MaxAbsDiff(before, ri->GetOutput()), 0.0) << what;
}

const double UnitBox[6] = { 0.0, 1.0, 0.0, 1.0, 0.0, 1.0 };

// Four parallel views of the unit box: face-on, 22.5 and 45 degrees about y, and diagonal.
std::vector<vtkSmartPointer<vtkCamera>> UnitBoxCameras()
{
  const double focal[3] = { 0.5, 0.5, 0.5 };
  const double up[3] = { 0.0, 1.0, 0.0 };
  const double s225 = std::sin(22.5 * Pi / 180.0);
  const double c225 = std::cos(22.5 * Pi / 180.0);
  const double views[4][3] = { { 0.0, 0.0, 1.0 }, { s225, 0.0, c225 },
    { std::sqrt(0.5), 0.0, std::sqrt(0.5) }, { 1.0, 1.0, 1.0 } };
  std::vector<vtkSmartPointer<vtkCamera>> cams;
  for (const auto& v : views)
  {
    cams.push_back(MakeCamera(focal, v, 3.0, up, true, 1.0, 0.5, 6.0));
  }
  return cams;
}

// Face-on camera along -z over the unit box (every ray that hits has chord 1).
vtkSmartPointer<vtkCamera> FaceOnCamera()
{
  return MakeCamera(
    { 0.5, 0.5, 0.5 }, { 0.0, 0.0, 1.0 }, 3.0, { 0.0, 1.0, 0.0 }, true, 0.4, 0.5, 6.0);
}

// The 6^3 grid of spacing 0.2 over the unit box.
const int UnitGridDims[3] = { 6, 6, 6 };
const double UnitGridSpacing[3] = { 0.2, 0.2, 0.2 };
const double ZeroOrigin[3] = { 0.0, 0.0, 0.0 };
} // namespace

//------------------------------------------------------------------------------
// 1. Homogeneous box: alpha = 1 - exp(-mu L) with the exact chord length L.
TEST(ReferenceIntegrator, HomogeneousBoxChords)
{
  auto img = MakeImage(
    UnitGridDims, UnitGridSpacing, ZeroOrigin, [](double, double, double) { return 1.0; });
  const double color[3] = { 0.2, 0.5, 0.8 };
  const int w = 48;
  const int h = 40;
  double maxErr = 0.0;
  int missed = 0;
  for (double alpha0 : { 0.05, 0.5, 0.95 })
  {
    const double mu = -std::log1p(-alpha0); // unit distance 1 = face-on thickness
    for (bool linear : { true, false })
    {
      auto prop = ConstantColourProperty({ { 0.0, alpha0 }, { 2.0, alpha0 } }, color, 1.0, linear);
      for (const auto& cam : UnitBoxCameras())
      {
        auto ri = MakeIntegrator(prop, cam, w, h, img);
        ASSERT_EQ(ri->Render(), 1);
        ASSERT_NO_FATAL_FAILURE(CheckBoxChordPicture(ri->GetOutput(), cam, w, h, UnitBox, mu, color,
          missed, [&](double err) { maxErr = std::max(maxErr, err); }));
      }
    }
  }
  ReportMax("HomogeneousBoxChords", maxErr, 1e-6);
  EXPECT_GT(missed, 0);
}

//------------------------------------------------------------------------------
// 1b. Cropping region flags: the homogeneous unit box cut by three pairs of planes into 27
// regions; each pixel's alpha is 1 - exp(-mu L) with L the length of its chord inside the regions
// kept, computed here by splitting the chord at the planes (every view of UnitBoxCameras, flags
// VTK_CROP_FENCE, VTK_CROP_INVERTED_CROSS, four corners and the centre, and none: transparent).
TEST(ReferenceIntegrator, CroppingRegionFlags)
{
  auto img = MakeImage(
    UnitGridDims, UnitGridSpacing, ZeroOrigin, [](double, double, double) { return 1.0; });
  const double color[3] = { 0.2, 0.5, 0.8 };
  const double planes[6] = { 0.3, 0.7, 0.2, 0.6, 0.25, 0.55 };
  const double mu = -std::log1p(-0.5);
  auto prop = ConstantColourProperty({ { 0.0, 0.5 }, { 2.0, 0.5 } }, color, 1.0, true);
  const int w = 48, h = 40;
  double maxErr = 0.0;
  int partial = 0; // pixels whose chord is partly kept
  for (int flags : { VTK_CROP_FENCE, VTK_CROP_INVERTED_CROSS,
         (1 << 0) | (1 << 8) | (1 << 20) | (1 << 26) | (1 << 13), 0 })
  {
    for (const auto& cam : UnitBoxCameras())
    {
      auto ri = MakeIntegrator(prop, cam, w, h, img);
      ri->CroppingOn();
      ri->SetCroppingRegionPlanes(planes);
      ri->SetCroppingRegionFlags(flags);
      ASSERT_EQ(ri->Render(), 1);
      for (int j = 0; j < h; ++j)
      {
        for (int i = 0; i < w; ++i)
        {
          const Ray r = PixelRay(cam, i, j, w, h);
          double tin, tout, kept = 0.0;
          if (BoxChord(r, UnitBox, tin, tout))
          {
            std::vector<double> cuts = { tin, tout };
            for (int k = 0; k < 6; ++k)
            {
              if (r.D[k / 2] != 0.0)
              {
                const double t = (planes[k] - r.O[k / 2]) / r.D[k / 2];
                if (t > tin && t < tout)
                {
                  cuts.push_back(t);
                }
              }
            }
            std::sort(cuts.begin(), cuts.end());
            for (size_t c = 0; c + 1 < cuts.size(); ++c)
            {
              const double mid = 0.5 * (cuts[c] + cuts[c + 1]);
              int region = 0;
              for (int k = 0, weight = 1; k < 3; ++k, weight *= 3)
              {
                const double x = r.O[k] + mid * r.D[k];
                region += weight * (x < planes[2 * k] ? 0 : (x > planes[2 * k + 1] ? 2 : 1));
              }
              kept += (flags >> region) & 1 ? cuts[c + 1] - cuts[c] : 0.0;
            }
            partial += kept > 1e-9 && kept < tout - tin - 1e-9 ? 1 : 0;
          }
          const double a = -std::expm1(-mu * kept);
          const double e[4] = { color[0] * a, color[1] * a, color[2] * a, a };
          maxErr = std::max(maxErr, PixelError(Pixel(ri->GetOutput(), i, j), e));
        }
      }
    }
  }
  ReportMax("CroppingRegionFlags", maxErr, 1e-6);
  EXPECT_GT(partial, 1000); // the cuts are inside the picture
}

//------------------------------------------------------------------------------
// 1c. Masks (vtkGPUVolumeRayCastMapper's SetMaskInput): the homogeneous unit box with a mask of
// one value per point, each holding over its nearest-point cell (faces half-way between the
// points). Binary: each pixel's alpha is 1 - exp(-mu L), L the length of its chord where the
// mask is not 0; a label map: the chord's pieces composited front to back, each with its
// label's colour and opacity (label 1 its own colour and opacity, label 2 its own opacity, label
// 0 and label 3, which has no functions, the property's), mixed with the property's by the blend
// factor as VTK's ray caster mixes them. The chord is split at the cell faces here; every view of
// UnitBoxCameras. Errors name a mask of the wrong size and a label that is not an integer.
namespace
{
// The label of the nearest point of UnitGridDims's grid to x.
int NearestLabel(const std::vector<int>& labels, const double x[3])
{
  int id = 0;
  for (int k = 2; k >= 0; --k)
  {
    const int i = std::max(0,
      std::min(UnitGridDims[k] - 1, static_cast<int>(std::floor(x[k] / UnitGridSpacing[k] + 0.5))));
    id = id * UnitGridDims[k] + i;
  }
  return labels[static_cast<size_t>(id)];
}

// The ray's chord through the unit box split at the mask's cell faces: (t0, t1, label) pieces.
std::vector<std::array<double, 3>> MaskPieces(const Ray& r, const std::vector<int>& labels)
{
  std::vector<std::array<double, 3>> pieces;
  double tin, tout;
  if (!BoxChord(r, UnitBox, tin, tout))
  {
    return pieces;
  }
  std::vector<double> cuts = { tin, tout };
  for (int k = 0; k < 3; ++k)
  {
    for (int i = 0; i + 1 < UnitGridDims[k] && r.D[k] != 0.0; ++i)
    {
      const double t = ((i + 0.5) * UnitGridSpacing[k] - r.O[k]) / r.D[k];
      if (t > tin && t < tout)
      {
        cuts.push_back(t);
      }
    }
  }
  std::sort(cuts.begin(), cuts.end());
  for (size_t c = 0; c + 1 < cuts.size(); ++c)
  {
    const double mid = 0.5 * (cuts[c] + cuts[c + 1]);
    const double x[3] = { r.O[0] + mid * r.D[0], r.O[1] + mid * r.D[1], r.O[2] + mid * r.D[2] };
    pieces.push_back({ cuts[c], cuts[c + 1], static_cast<double>(NearestLabel(labels, x)) });
  }
  return pieces;
}

vtkSmartPointer<vtkImageData> LabelImage(const std::vector<int>& labels)
{
  size_t n = 0;
  return MakeImage(UnitGridDims, UnitGridSpacing, ZeroOrigin,
    [&](double, double, double) { return static_cast<double>(labels[n++]); });
}
}

TEST(ReferenceIntegrator, Masks)
{
  auto img = MakeImage(
    UnitGridDims, UnitGridSpacing, ZeroOrigin, [](double, double, double) { return 1.0; });
  std::vector<int> binary, labels;
  for (int k = 0; k < UnitGridDims[2]; ++k)
  {
    for (int j = 0; j < UnitGridDims[1]; ++j)
    {
      for (int i = 0; i < UnitGridDims[0]; ++i)
      {
        binary.push_back((i + j + k) % 3 == 0 ? 0 : 1);
        labels.push_back((i + 2 * j + k) % 4);
      }
    }
  }
  const double c0[3] = { 0.2, 0.5, 0.8 }, c1[3] = { 0.9, 0.3, 0.1 };
  const double a0 = 0.5, a1 = 0.8, a2 = 0.2, unit = 1.0;
  auto prop = ConstantColourProperty({ { 0.0, a0 }, { 2.0, a0 } }, c0, unit, true);
  vtkNew<vtkColorTransferFunction> color1;
  color1->AddRGBPoint(0.0, c1[0], c1[1], c1[2]);
  color1->AddRGBPoint(2.0, c1[0], c1[1], c1[2]);
  vtkNew<vtkPiecewiseFunction> opacity1, opacity2;
  opacity1->AddPoint(0.0, a1);
  opacity1->AddPoint(2.0, a1);
  opacity2->AddPoint(0.0, a2);
  opacity2->AddPoint(2.0, a2);
  prop->SetLabelColor(1, color1);
  prop->SetLabelScalarOpacity(1, opacity1);
  prop->SetLabelScalarOpacity(2, opacity2);
  auto binaryMask = LabelImage(binary), labelMask = LabelImage(labels);
  const int w = 48, h = 40;
  double maxBinary = 0.0, maxLabel = 0.0;
  int partial = 0;
  for (const auto& cam : UnitBoxCameras())
  {
    auto ri = MakeIntegrator(prop, cam, w, h, img);
    ri->SetMaskInput(binaryMask);
    ASSERT_EQ(ri->Render(), 1);
    for (int j = 0; j < h; ++j)
    {
      for (int i = 0; i < w; ++i)
      {
        double kept = 0.0, whole = 0.0;
        for (const auto& p : MaskPieces(PixelRay(cam, i, j, w, h), binary))
        {
          kept += p[2] != 0.0 ? p[1] - p[0] : 0.0;
          whole += p[1] - p[0];
        }
        partial += kept > 1e-9 && kept < whole - 1e-9 ? 1 : 0;
        double e[4];
        Premultiply(c0, -std::expm1(std::log1p(-a0) / unit * kept), e);
        maxBinary = std::max(maxBinary, PixelError(Pixel(ri->GetOutput(), i, j), e));
      }
    }
    for (double f : { 1.0, 0.6 })
    {
      ri->SetMaskInput(labelMask);
      ri->SetMaskType(1);
      ri->SetMaskBlendFactor(f);
      ASSERT_EQ(ri->Render(), 1);
      for (int j = 0; j < h; ++j)
      {
        for (int i = 0; i < w; ++i)
        {
          double rgb[3] = { 0, 0, 0 }, T = 1.0;
          for (const auto& p : MaskPieces(PixelRay(cam, i, j, w, h), labels))
          {
            const int l = static_cast<int>(p[2]);
            double a = a0, c[3] = { c0[0], c0[1], c0[2] };
            if (l == 1 || l == 2)
            {
              const double* cl = l == 1 ? c1 : c0;
              a = (1.0 - f) * a0 + f * (l == 1 ? a1 : a2);
              for (int k = 0; k < 3; ++k)
              {
                c[k] = (1.0 - f) * c0[k] + f * cl[k];
              }
            }
            const double alpha = -std::expm1(std::log1p(-a) / unit * (p[1] - p[0]));
            for (int k = 0; k < 3; ++k)
            {
              rgb[k] += T * alpha * c[k];
            }
            T *= 1.0 - alpha;
          }
          const double e[4] = { rgb[0], rgb[1], rgb[2], 1.0 - T };
          maxLabel = std::max(maxLabel, PixelError(Pixel(ri->GetOutput(), i, j), e));
        }
      }
      ri->SetMaskType(0);
    }
  }
  ReportMax("Masks binary", maxBinary, 1e-6);
  ReportMax("Masks label map", maxLabel, 1e-6);
  EXPECT_GT(partial, 1000); // the mask cuts chords inside the picture

  // A mask of other dimensions, and a label map value that is not a label: errors naming them.
  auto cam = UnitBoxCameras().front();
  auto ri = MakeIntegrator(prop, cam, w, h, img);
  vtkNew<vtkImageData> small;
  small->SetDimensions(3, 3, 3);
  small->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  ri->SetMaskInput(small);
  {
    lamina_test::ErrorObserver obs(ri);
    EXPECT_EQ(ri->Render(), 0);
    EXPECT_NE(obs.Message.find("the mask input is 3 x 3 x 3 points, the volume 6 x 6 x 6"),
      std::string::npos)
      << obs.Message;
  }
  auto half = MakeImage(
    UnitGridDims, UnitGridSpacing, ZeroOrigin, [](double x, double, double) { return x + 0.5; });
  ri->SetMaskInput(half);
  ri->SetMaskType(1);
  {
    lamina_test::ErrorObserver obs(ri);
    EXPECT_EQ(ri->Render(), 0);
    EXPECT_NE(obs.Message.find("value 0.5 at sample (0, 0, 0) is not a label"), std::string::npos)
      << obs.Message;
  }
  ri->SetMaskInput(labelMask);
  ri->SetBlendMode(vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND);
  {
    lamina_test::ErrorObserver obs(ri);
    EXPECT_EQ(ri->Render(), 0);
    EXPECT_NE(obs.Message.find("label-map mask applies to COMPOSITE_BLEND"), std::string::npos)
      << obs.Message;
  }
}

//------------------------------------------------------------------------------
// 2a. Gaussian blob, constant colour: I = c (1 - T), T = exp(-K int G) in erf form.
TEST(ReferenceIntegrator, GaussianBlobOpticalDepth)
{
  auto field = MakeGaussianField({ 0.1, -0.05, 0.0 }, 0.3, 3.0, 0.5);
  const double box[6] = { -1.0, 1.0, -1.0, 1.0, -1.0, 1.0 };
  const double c[3] = { 0.9, 0.6, 0.3 };
  auto prop = ConstantColourProperty({ { 0.0, 0.0 }, { 1.0, 1.0 } }, c, field->Unit, true);
  const int w = 40;
  const int h = 40;
  double maxErr = 0.0;
  for (bool parallel : { true, false })
  {
    auto cam = MakeCamera({ 0.0, 0.0, 0.0 }, { 0.3, 0.4, 0.866 }, 4.0, { 0.0, 1.0, 0.0 }, parallel,
      parallel ? 1.2 : 30.0, 1.0, 8.0);
    auto ri = MakeIntegrator(prop, cam, w, h);
    ri->SetImplicitField(field, box);
    ASSERT_EQ(ri->Render(), 1);
    const double s = field->Sigma;
    maxErr = std::max(maxErr,
      ChordPictureError(ri->GetOutput(), cam, w, h, box,
        [&](const Ray& r, double tin, double tout, double e[4])
        {
          double t0;
          double b2;
          ClosestApproach(r, field->Center, t0, b2);
          const double tau = field->K * std::exp(-b2 / (2.0 * s * s)) * s * std::sqrt(Pi / 2.0) *
            (std::erf((tout - t0) / (s * std::sqrt(2.0))) -
              std::erf((tin - t0) / (s * std::sqrt(2.0))));
          Premultiply(c, -std::expm1(-tau), e);
        }));
  }
  ReportMax("GaussianBlobOpticalDepth", maxErr, 1e-6);
}

//------------------------------------------------------------------------------
// 2b. Sphere with density (1 - r^2/R^2)^2: int along a chord = (16/15) a^5 / R^4.
TEST(ReferenceIntegrator, SphereOpticalDepth)
{
  vtkNew<SphereOpticalField> field;
  field->R = 0.8;
  field->K = 2.0;
  field->Unit = 1.0;
  const double box[6] = { -1.0, 1.0, -1.0, 1.0, -1.0, 1.0 };
  const double c[3] = { 0.3, 0.8, 0.5 };
  auto prop = ConstantColourProperty({ { 0.0, 0.0 }, { 1.0, 1.0 } }, c, field->Unit, true);
  const int w = 40;
  const int h = 32;
  auto cam =
    MakeCamera({ 0.0, 0.0, 0.0 }, { -0.2, 0.5, 0.7 }, 3.0, { 0.0, 0.0, 1.0 }, true, 1.0, 1.0, 6.0);
  auto ri = MakeIntegrator(prop, cam, w, h);
  ri->SetImplicitField(field, box);
  {
    // Cropping is for image input: with an implicit field, an error naming it.
    lamina_test::ErrorObserver obs(ri);
    ri->CroppingOn();
    EXPECT_EQ(ri->Render(), 0);
    EXPECT_NE(obs.Message.find("implicit field"), std::string::npos) << obs.Message;
    ri->CroppingOff();
  }
  ASSERT_EQ(ri->Render(), 1);
  const double maxErr = PictureError(ri->GetOutput(), w, h,
    [&](int i, int j, double e[4])
    {
      double t0;
      double b2;
      ClosestApproach(PixelRay(cam, i, j, w, h), ZeroOrigin, t0, b2);
      const double R = field->R;
      const double a2 = R * R - b2;
      const double tau =
        a2 > 0.0 ? field->K * 16.0 / 15.0 * std::pow(a2, 2.5) / std::pow(R, 4) : 0.0;
      Premultiply(c, -std::expm1(-tau), e);
      return true;
    });
  ReportMax("SphereOpticalDepth", maxErr, 1e-6);
}

//------------------------------------------------------------------------------
// 2c. Linear ramp s = x in image data (trilinear is exact), alpha(s) = a0 + a1 s:
// int -ln(1 - alpha(s(t))) dt = (F(w_out) - F(w_in)) / (a1 dx), F(w) = w ln w - w.
TEST(ReferenceIntegrator, LinearRampOpticalDepth)
{
  const double box[6] = { 0.0, 1.0, 0.0, 1.0, 0.0, 1.0 };
  auto img = MakeImage({ 9, 9, 9 }, { 0.125, 0.125, 0.125 }, { 0.0, 0.0, 0.0 },
    [](double x, double, double) { return x; });
  const double a0 = 0.1;
  const double a1 = 0.6;
  const double unit = 0.7;
  const double c[3] = { 0.7, 0.2, 0.4 };
  auto prop = ConstantColourProperty({ { 0.0, a0 }, { 1.0, a0 + a1 } }, c, unit, true);
  const double focal[3] = { 0.5, 0.5, 0.5 };
  const double views[2][3] = { { 0.5, 0.3, 0.81 }, { 0.0, 0.0, 1.0 } };
  const double up[3] = { 0.0, 1.0, 0.0 };
  const int w = 40;
  const int h = 40;
  double maxErr = 0.0;
  for (const auto& v : views)
  {
    auto cam = MakeCamera(focal, v, 3.0, up, true, 0.9, 0.5, 6.0);
    auto ri = MakeIntegrator(prop, cam, w, h, img);
    ASSERT_EQ(ri->Render(), 1);
    maxErr = std::max(maxErr,
      ChordPictureError(ri->GetOutput(), cam, w, h, box,
        [&](const Ray& r, double tin, double tout, double e[4])
        {
          double tau = 0.0;
          const double xa = r.O[0] + tin * r.D[0];
          const double xb = r.O[0] + tout * r.D[0];
          const double wa = 1.0 - a0 - a1 * xa;
          const double wb = 1.0 - a0 - a1 * xb;
          const double L = tout - tin;
          if (std::fabs(wb - wa) > 1e-4)
          {
            auto F = [](double q) { return q * std::log(q) - q; };
            tau = (F(wb) - F(wa)) / (a1 * r.D[0]) / unit;
          }
          else
          {
            const double wm = 0.5 * (wa + wb);
            const double d = 0.5 * (wb - wa);
            tau = L * (-std::log(wm) + d * d / (6.0 * wm * wm)) / unit;
          }
          Premultiply(c, -std::expm1(-tau), e);
        }));
  }
  ReportMax("LinearRampOpticalDepth", maxErr, 1e-6);
}

//------------------------------------------------------------------------------
// 3. Step halving: the automatic step and half of it agree to 1e-6.
TEST(ReferenceIntegrator, StepHalvingWavelet)
{
  const int half = 8;
  auto img = Wavelet(half);
  auto cam = WaveletCamera(half);
  double maxDiff = 0.0;
  for (bool linear : { true, false })
  {
    auto ri = MakeIntegrator(WaveletProperty(linear), cam, 48, 48);
    ri->SetInputData(img);
    ASSERT_EQ(ri->Render(), 1);
    auto full = Snapshot(ri);
    const double hAuto = ri->GetLastStepSize();
    EXPECT_GT(hAuto, 0.0);
    ri->SetStepSize(0.5 * hAuto);
    ASSERT_EQ(ri->Render(), 1);
    EXPECT_EQ(ri->GetLastStepSize(), 0.5 * hAuto);
    maxDiff = std::max(maxDiff, MaxAbsDiff(full, ri->GetOutput()));
    // The image is not empty: the test has teeth.
    double maxAlpha = 0.0;
    for (int j = 0; j < 48; ++j)
    {
      for (int i = 0; i < 48; ++i)
      {
        maxAlpha = std::max(maxAlpha, Pixel(full, i, j)[3]);
      }
    }
    EXPECT_GT(maxAlpha, 0.3);
  }
  ReportMax("StepHalvingWavelet", maxDiff, 1e-6);
}

TEST(ReferenceIntegrator, StepHalvingGaussian)
{
  auto field = MakeGaussianField({ 0.2, 0.0, 0.0 }, 0.25, 5.0, 1.0);
  const double box[6] = { -1.0, 1.0, -1.0, 1.0, -1.0, 1.0 };
  // A non-trivial transfer function on top of the field: kinks and a varying colour.
  auto prop = MakeProperty({ { 0.0, 0.0 }, { 0.3, 0.2 }, { 0.7, 0.25 }, { 1.0, 0.9 } },
    { { 0.0, 0.1, 0.1, 0.9 }, { 0.5, 0.9, 0.5, 0.1 }, { 1.0, 1.0, 1.0, 1.0 } }, 0.4, true);
  auto cam = MakeCamera(
    { 0.0, 0.0, 0.0 }, { 0.2, -0.3, 0.9 }, 4.0, { 0.0, 1.0, 0.0 }, false, 35.0, 1.0, 8.0);
  auto ri = MakeIntegrator(prop, cam, 40, 40);
  ri->SetImplicitField(field, box);
  ASSERT_EQ(ri->Render(), 1);
  auto full = Snapshot(ri);
  ri->SetStepSize(0.5 * ri->GetLastStepSize());
  ASSERT_EQ(ri->Render(), 1);
  const double maxDiff = MaxAbsDiff(full, ri->GetOutput());
  ReportMax("StepHalvingGaussian", maxDiff, 1e-6);
}

//------------------------------------------------------------------------------
// 4. MIP, MinIP, average and additive on the ramp s = x; isosurfaces on the ramp and a sphere.
namespace
{
struct RampScene
{
  vtkSmartPointer<vtkImageData> Image;
  vtkSmartPointer<vtkCamera> Camera;
  double Box[6] = { 0.0, 1.0, 0.0, 1.0, 0.0, 1.0 };
  int W = 40;
  int H = 36;
  RampScene(const double toCam[3])
  {
    this->Image = MakeImage({ 5, 5, 5 }, { 0.25, 0.25, 0.25 }, { 0.0, 0.0, 0.0 },
      [](double x, double, double) { return x; });
    const double focal[3] = { 0.5, 0.5, 0.5 };
    const double up[3] = { 0.0, 1.0, 0.0 };
    this->Camera = MakeCamera(focal, toCam, 3.0, up, true, 0.9, 0.5, 6.0);
  }
  // An integrator of the scene (image, camera, size) with `prop`.
  vtkSmartPointer<vtkVolumeReferenceIntegrator> Integrator(vtkVolumeProperty* prop) const
  {
    return MakeIntegrator(prop, this->Camera, this->W, this->H, this->Image);
  }
  // PictureError of the scene's picture: a pixel whose ray misses is expected transparent; for
  // the others expected(xa, xb, len, e) fills e (zero on entry) from the chord's ends, or
  // returns false where the pixel is not compared.
  double Error(vtkImageData* out,
    const std::function<bool(double&, double&, double, double[4])>& expected) const
  {
    return PictureError(out, this->W, this->H,
      [&](int i, int j, double e[4])
      {
        double xa;
        double xb;
        double len;
        return !this->Ends(i, j, xa, xb, len) || expected(xa, xb, len, e);
      });
  }
  // Scalar (= x) at the chord ends; false when the ray misses.
  bool Ends(int i, int j, double& xa, double& xb, double& len) const
  {
    const Ray r = PixelRay(this->Camera, i, j, this->W, this->H);
    double tin;
    double tout;
    if (!BoxChord(r, this->Box, tin, tout))
    {
      return false;
    }
    xa = r.O[0] + tin * r.D[0];
    xb = r.O[0] + tout * r.D[0];
    len = tout - tin;
    return true;
  }
};

// alpha(s) = 0.2 + 0.6 s, c(s) = (s, 1 - s, 0.5) on [0, 1].
vtkSmartPointer<vtkVolumeProperty> RampProperty()
{
  return MakeProperty(
    { { 0.0, 0.2 }, { 1.0, 0.8 } }, { { 0.0, 0.0, 1.0, 0.5 }, { 1.0, 1.0, 0.0, 0.5 } }, 0.5, true);
}

void RampClassify(double s, double c[3], double& a)
{
  a = 0.2 + 0.6 * s;
  c[0] = s;
  c[1] = 1.0 - s;
  c[2] = 0.5;
}
} // namespace

TEST(ReferenceIntegrator, MaximumMinimumIntensityRamp)
{
  const double toCam[3] = { 0.5, 0.3, 0.81 };
  RampScene scene(toCam);
  auto prop = RampProperty();
  double maxErr = 0.0;
  for (int mode :
    { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, vtkVolumeMapper::MINIMUM_INTENSITY_BLEND })
  {
    auto ri = scene.Integrator(prop);
    ri->SetBlendMode(mode);
    ASSERT_EQ(ri->Render(), 1);
    maxErr = std::max(maxErr,
      scene.Error(ri->GetOutput(),
        [&](double& xa, double& xb, double, double e[4])
        {
          const double s =
            mode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND ? std::max(xa, xb) : std::min(xa, xb);
          double c[3];
          double a;
          RampClassify(s, c, a);
          Premultiply(c, a, e);
          return true;
        }));
  }
  ReportMax("MaximumMinimumIntensityRamp", maxErr, 1e-6);
}

TEST(ReferenceIntegrator, AverageAdditiveRamp)
{
  const double toCam[3] = { 0.5, 0.3, 0.81 };
  RampScene scene(toCam);
  // alpha = 0.5 everywhere; s^ = x (the data range is [0, 1]).
  auto prop = MakeProperty(
    { { 0.0, 0.5 }, { 1.0, 0.5 } }, { { 0.0, 1.0, 1.0, 1.0 }, { 1.0, 1.0, 1.0, 1.0 } }, 0.8, true);
  double maxErr = 0.0;
  int transparent = 0;
  for (int variant = 0; variant < 3; ++variant)
  {
    auto ri = scene.Integrator(prop);
    ri->SetBlendMode(
      variant == 2 ? vtkVolumeMapper::ADDITIVE_BLEND : vtkVolumeMapper::AVERAGE_INTENSITY_BLEND);
    if (variant == 1)
    {
      ri->SetAverageIPScalarRange(0.25, 0.75);
    }
    ASSERT_EQ(ri->Render(), 1);
    maxErr = std::max(maxErr,
      scene.Error(ri->GetOutput(),
        [&](double& xa, double& xb, double len, double e[4])
        {
          double v = -1.0;
          if (variant == 0)
          {
            v = 0.5 * 0.5 * (xa + xb);
          }
          else if (variant == 1)
          {
            // x is linear along the ray: the in-range part is the clipped x interval.
            const double lo = std::max(std::min(xa, xb), 0.25);
            const double hi = std::min(std::max(xa, xb), 0.75);
            if (hi > lo)
            {
              v = 0.5 * 0.5 * (lo + hi);
            }
            else if (xa == xb && xa >= 0.25 && xa <= 0.75)
            {
              v = 0.5 * xa;
            }
          }
          else
          {
            v = std::min(1.0, 0.5 * 0.5 * (xa + xb) * len / 0.8);
          }
          if (v >= 0.0)
          {
            e[0] = e[1] = e[2] = v;
            e[3] = 1.0;
          }
          else
          {
            ++transparent;
          }
          return true;
        }));
  }
  ReportMax("AverageAdditiveRamp", maxErr, 1e-6);
  EXPECT_GT(transparent, 0);
}

TEST(ReferenceIntegrator, IsosurfaceRamp)
{
  const double toCam[3] = { 0.5, 0.3, 0.81 };
  RampScene scene(toCam);
  const double iso[2] = { 0.3, 0.62 };
  double maxErr = 0.0;
  int hits = 0;
  for (bool linear : { true, false })
  {
    auto prop = RampProperty();
    prop->SetInterpolationType(linear ? VTK_LINEAR_INTERPOLATION : VTK_NEAREST_INTERPOLATION);
    prop->GetIsoSurfaceValues()->SetValue(0, iso[1]); // given unsorted on purpose
    prop->GetIsoSurfaceValues()->SetValue(1, iso[0]);
    auto ri = scene.Integrator(prop);
    ri->SetBlendMode(vtkVolumeMapper::ISOSURFACE_BLEND);
    ASSERT_EQ(ri->Render(), 1);
    maxErr = std::max(maxErr,
      scene.Error(ri->GetOutput(),
        [&](double& xa, double& xb, double, double e[4])
        {
          bool skip = false;
          if (!linear)
          {
            // nearest: the field is the closest grid plane's x; crossings happen between them.
            xa = 0.25 * std::floor(xa / 0.25 + 0.5);
            xb = 0.25 * std::floor(xb / 0.25 + 0.5);
          }
          // crossings in ray order
          std::vector<double> vs;
          for (double v : iso)
          {
            if (std::min(xa, xb) < v && v < std::max(xa, xb))
            {
              vs.push_back(v);
            }
            if (std::fabs(xa - v) < 1e-9 || std::fabs(xb - v) < 1e-9)
            {
              skip = true;
            }
          }
          if (xb < xa)
          {
            std::reverse(vs.begin(), vs.end());
          }
          for (double v : vs)
          {
            double c[3];
            double a;
            RampClassify(v, c, a);
            const double wgt = (1.0 - e[3]) * a;
            for (int k = 0; k < 3; ++k)
            {
              e[k] += wgt * c[k];
            }
            e[3] += wgt;
          }
          hits += vs.empty() ? 0 : 1;
          return !skip;
        }));
  }
  ReportMax("IsosurfaceRamp", maxErr, 1e-6);
  EXPECT_GT(hits, 100);
}

TEST(ReferenceIntegrator, IsosurfaceSphere)
{
  vtkNew<RadiusField> field;
  const double box[6] = { -1.0, 1.0, -1.0, 1.0, -1.0, 1.0 };
  const double R0 = 0.6;
  auto prop = MakeProperty(
    { { 0.0, 0.9 }, { 2.0, 0.1 } }, { { 0.0, 1.0, 0.2, 0.1 }, { 2.0, 0.1, 0.3, 1.0 } }, 1.0, true);
  prop->GetIsoSurfaceValues()->SetValue(0, R0);
  const int w = 40;
  const int h = 40;
  auto cam =
    MakeCamera({ 0.0, 0.0, 0.0 }, { 0.3, -0.2, 0.9 }, 3.0, { 0.0, 1.0, 0.0 }, true, 0.9, 0.5, 6.0);
  auto ri = MakeIntegrator(prop, cam, w, h);
  ri->SetImplicitField(field, box);
  ri->SetBlendMode(vtkVolumeMapper::ISOSURFACE_BLEND);
  ASSERT_EQ(ri->Render(), 1);
  // the TF at the iso value
  const double a = 0.9 - 0.8 * R0 / 2.0;
  const double cv[3] = { 1.0 - 0.9 * R0 / 2.0, 0.2 + 0.1 * R0 / 2.0, 0.1 + 0.9 * R0 / 2.0 };
  int inside = 0;
  int outside = 0;
  const double maxErr = PictureError(ri->GetOutput(), w, h,
    [&](int i, int j, double e[4])
    {
      double t0;
      double b2;
      ClosestApproach(PixelRay(cam, i, j, w, h), ZeroOrigin, t0, b2);
      const double b = std::sqrt(b2);
      if (std::fabs(b - R0) < 0.01)
      {
        return false; // grazing rays: the two crossings may fall in one sub-step
      }
      if (b < R0)
      {
        // enters (r falls through R0) and leaves (r rises through R0): two crossings
        ++inside;
        e[3] = 1.0 - (1.0 - a) * (1.0 - a);
        for (int k = 0; k < 3; ++k)
        {
          e[k] = cv[k] * a * (2.0 - a);
        }
      }
      else
      {
        ++outside;
      }
      return true;
    });
  Report("IsosurfaceSphere", maxErr);
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
  EXPECT_LE(maxErr, 1e-6);

  // No iso values: a transparent image (the largest |pixel - 0| is 0).
  prop->GetIsoSurfaceValues()->SetNumberOfContours(0);
  ASSERT_EQ(ri->Render(), 1);
  const double maxAbs =
    PictureError(ri->GetOutput(), w, h, [](int, int, double[4]) { return true; });
  EXPECT_EQ(maxAbs, 0.0);
}

// Opacity reaching 1: alpha(s) = min(2 s, 1) on the ramp s = x. Rays that reach x = 0.5 become
// opaque there (alpha exactly 1, colour c); the others follow the closed form of test 2c.
TEST(ReferenceIntegrator, OpaqueRegion)
{
  const double toCam[3] = { -0.5, 0.3, 0.81 };
  RampScene scene(toCam);
  const double unit = 0.6;
  const double c[3] = { 0.3, 0.6, 0.9 };
  auto prop = ConstantColourProperty({ { 0.0, 0.0 }, { 0.5, 1.0 }, { 1.0, 1.0 } }, c, unit, true);
  auto ri = scene.Integrator(prop);
  ASSERT_EQ(ri->Render(), 1);
  double maxErr = 0.0;
  int opaque = 0;
  int partial = 0;
  for (int j = 0; j < scene.H; ++j)
  {
    for (int i = 0; i < scene.W; ++i)
    {
      double xa;
      double xb;
      double len;
      double exp[4] = { 0.0, 0.0, 0.0, 0.0 };
      if (scene.Ends(i, j, xa, xb, len))
      {
        if (std::max(xa, xb) > 0.5 + 1e-9)
        {
          ++opaque;
          Premultiply(c, 1.0, exp);
        }
        else if (std::max(xa, xb) < 0.5 - 1e-9)
        {
          ++partial;
          // w = 1 - 2x; int -ln w dt = (F(wb) - F(wa)) / (2 dx)
          const double wa = 1.0 - 2.0 * xa;
          const double wb = 1.0 - 2.0 * xb;
          auto F = [](double q) { return q * std::log(q) - q; };
          const double tau = (F(wb) - F(wa)) / (2.0 * (xb - xa) / len) / unit;
          Premultiply(c, -std::expm1(-tau), exp);
        }
        else
        {
          continue;
        }
      }
      const double* px = Pixel(ri->GetOutput(), i, j);
      for (int k = 0; k < 4; ++k)
      {
        ASSERT_TRUE(std::isfinite(px[k]));
        maxErr = std::max(maxErr, std::fabs(px[k] - exp[k]));
      }
      if (exp[3] == 1.0)
      {
        EXPECT_EQ(px[3], 1.0);
      }
    }
  }
  Report("OpaqueRegion", maxErr);
  EXPECT_GT(opaque, 100);
  EXPECT_GT(partial, 100);
  EXPECT_LE(maxErr, 1e-6);
}

// MIP / MinIP of an implicit field r = |x| over a box: the minimum is interior (closest
// approach, found by refinement), the maximum at a chord end.
TEST(ReferenceIntegrator, MaximumMinimumIntensityImplicit)
{
  vtkNew<RadiusField> field;
  const double box[6] = { -1.0, 1.0, -0.8, 0.9, -1.0, 1.0 };
  // alpha(s) = 0.1 + 0.4 s, c(s) = (s/2, 1 - s/2, 0.25) on [0, 2]
  auto prop = MakeProperty({ { 0.0, 0.1 }, { 2.0, 0.9 } },
    { { 0.0, 0.0, 1.0, 0.25 }, { 2.0, 1.0, 0.0, 0.25 } }, 1.0, true);
  const int w = 32;
  const int h = 32;
  auto cam = MakeCamera(
    { 0.05, 0.0, 0.0 }, { 0.3, -0.2, 0.9 }, 3.0, { 0.0, 1.0, 0.0 }, false, 40.0, 0.5, 6.0);
  double maxErr = 0.0;
  for (int mode :
    { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, vtkVolumeMapper::MINIMUM_INTENSITY_BLEND })
  {
    auto ri = MakeIntegrator(prop, cam, w, h);
    ri->SetImplicitField(field, box);
    ri->SetBlendMode(mode);
    ASSERT_EQ(ri->Render(), 1);
    maxErr = std::max(maxErr,
      ChordPictureError(ri->GetOutput(), cam, w, h, box,
        [&](const Ray& r, double tin, double tout, double e[4])
        {
          auto radius = [&](double t)
          {
            double q = 0.0;
            for (int k = 0; k < 3; ++k)
            {
              q += (r.O[k] + t * r.D[k]) * (r.O[k] + t * r.D[k]);
            }
            return std::sqrt(q);
          };
          double s;
          if (mode == vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND)
          {
            s = std::max(radius(tin), radius(tout));
          }
          else
          {
            double t0;
            double b2;
            ClosestApproach(r, ZeroOrigin, t0, b2);
            s = radius(std::min(std::max(t0, tin), tout));
          }
          const double a = 0.1 + 0.4 * s;
          e[0] = 0.5 * s * a;
          e[1] = (1.0 - 0.5 * s) * a;
          e[2] = 0.25 * a;
          e[3] = a;
        }));
  }
  ReportMax("MaximumMinimumIntensityImplicit", maxErr, 1e-6);
}

//------------------------------------------------------------------------------
// 5. Point vs cell data, nearest vs linear on a tiny volume, seen along z (s constant per ray):
// alpha = 1 - (1 - alpha(s(x)))^(L/u).
TEST(ReferenceIntegrator, PointCellNearestLinear)
{
  // 3 x 2 x 2 points: box [0,2] x [0,1] x [0,1]; 2 cells along x.
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(3, 2, 2);
  img->SetSpacing(1.0, 1.0, 1.0);
  img->SetOrigin(0.0, 0.0, 0.0);
  vtkNew<vtkDoubleArray> cells;
  cells->SetName("cells");
  cells->SetNumberOfTuples(2);
  cells->SetValue(0, 0.2);
  cells->SetValue(1, 0.8);
  img->GetCellData()->SetScalars(cells);
  vtkNew<vtkDoubleArray> points;
  points->SetName("points");
  points->SetNumberOfTuples(12);
  const double pv[3] = { 0.1, 0.9, 0.3 };
  for (vtkIdType id = 0; id < 12; ++id)
  {
    points->SetValue(id, pv[id % 3]);
  }
  img->GetPointData()->SetScalars(points);

  const double unit = 0.5;
  const double c[3] = { 0.4, 0.9, 0.1 };
  const int w = 48;
  const int h = 24;
  auto cam =
    MakeCamera({ 1.0, 0.5, 0.5 }, { 0.0, 0.0, 1.0 }, 3.0, { 0.0, 1.0, 0.0 }, true, 0.6, 0.5, 6.0);
  double maxErr = 0.0;
  for (int scalarMode : { VTK_SCALAR_MODE_USE_POINT_DATA, VTK_SCALAR_MODE_USE_CELL_DATA })
  {
    for (bool linear : { false, true })
    {
      auto prop = ConstantColourProperty({ { 0.0, 0.0 }, { 1.0, 0.8 } }, c, unit, linear);
      auto ri = MakeIntegrator(prop, cam, w, h, img);
      ri->SetScalarMode(scalarMode);
      ASSERT_EQ(ri->Render(), 1);
      maxErr = std::max(maxErr,
        PictureError(ri->GetOutput(), w, h,
          [&](int i, int j, double e[4])
          {
            const Ray r = PixelRay(cam, i, j, w, h);
            const double x = r.O[0];
            const double y = r.O[1];
            if (x > 0.0 && x < 2.0 && y > 0.0 && y < 1.0)
            {
              double s;
              if (scalarMode == VTK_SCALAR_MODE_USE_CELL_DATA)
              {
                s = linear ? 0.2 + 0.6 * std::min(std::max(x - 0.5, 0.0), 1.0)
                           : (x < 1.0 ? 0.2 : 0.8);
              }
              else
              {
                if (linear)
                {
                  s = x < 1.0 ? pv[0] + (pv[1] - pv[0]) * x : pv[1] + (pv[2] - pv[1]) * (x - 1.0);
                }
                else
                {
                  s = x < 0.5 ? pv[0] : (x < 1.5 ? pv[1] : pv[2]);
                }
              }
              Premultiply(c, 1.0 - std::pow(1.0 - 0.8 * s, 1.0 / unit), e);
            }
            return true;
          }));
    }
  }
  ReportMax("PointCellNearestLinear", maxErr, 1e-6);
}

// A direction matrix (90 degrees about z) with the matching origin, an origin shift with the
// camera shifted alike, and a vtkVolume matrix with the camera moved by its inverse all give
// the image of the plain scene.
TEST(ReferenceIntegrator, DirectionOriginVolumeMatrix)
{
  vtkNew<vtkRTAnalyticSource> src;
  src->SetWholeExtent(0, 8, 0, 6, 0, 4);
  src->Update();
  auto a = vtkSmartPointer<vtkImageData>::New();
  a->DeepCopy(src->GetOutput());
  const int nx = 9;
  const int ny = 7;
  const int nz = 5;
  vtkDataArray* av = a->GetPointData()->GetScalars();

  // B(i, j, k) = A(nx-1-j, i, k); physical = (nx-1-j, i, k).
  auto b = vtkSmartPointer<vtkImageData>::New();
  b->SetDimensions(ny, nx, nz);
  b->SetOrigin(nx - 1.0, 0.0, 0.0);
  b->SetDirectionMatrix(0, -1, 0, 1, 0, 0, 0, 0, 1);
  vtkNew<vtkDoubleArray> bv;
  bv->SetNumberOfTuples(static_cast<vtkIdType>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < nx; ++j)
    {
      for (int i = 0; i < ny; ++i)
      {
        bv->SetValue(i + ny * (j + nx * k), av->GetComponent((nx - 1 - j) + nx * (i + ny * k), 0));
      }
    }
  }
  b->GetPointData()->SetScalars(bv);

  const double shift[3] = { 3.5, -2.25, 10.0 };
  auto c = vtkSmartPointer<vtkImageData>::New();
  c->DeepCopy(a);
  c->SetOrigin(shift);

  const double focal[3] = { 4.0, 3.0, 2.0 };
  const double toCam[3] = { 0.4, -0.5, 0.75 };
  const double up[3] = { 0.0, 0.0, 1.0 };
  auto cam = MakeCamera(focal, toCam, 20.0, up, false, 35.0, 5.0, 40.0);
  auto shifted = vtkSmartPointer<vtkCamera>::New();
  shifted->DeepCopy(cam);
  shifted->SetPosition(cam->GetPosition()[0] + shift[0], cam->GetPosition()[1] + shift[1],
    cam->GetPosition()[2] + shift[2]);
  shifted->SetFocalPoint(focal[0] + shift[0], focal[1] + shift[1], focal[2] + shift[2]);

  vtkNew<vtkVolume> volume;
  volume->SetPosition(1.0, 2.0, -3.0);
  volume->SetOrigin(4.0, 3.0, 2.0);
  volume->RotateWXYZ(30.0, 1.0, 1.0, 0.0);
  vtkMatrix4x4* m = volume->GetMatrix();
  // The same view of the moved volume: the camera moved by the volume matrix.
  auto moved = vtkSmartPointer<vtkCamera>::New();
  moved->DeepCopy(cam);
  {
    double p[4] = { cam->GetPosition()[0], cam->GetPosition()[1], cam->GetPosition()[2], 1.0 };
    double f[4] = { focal[0], focal[1], focal[2], 1.0 };
    double u[4] = { cam->GetViewUp()[0], cam->GetViewUp()[1], cam->GetViewUp()[2], 0.0 };
    double pp[4];
    double ff[4];
    double uu[4];
    m->MultiplyPoint(p, pp);
    m->MultiplyPoint(f, ff);
    m->MultiplyPoint(u, uu);
    moved->SetPosition(pp);
    moved->SetFocalPoint(ff);
    moved->SetViewUp(uu);
    moved->SetClippingRange(cam->GetClippingRange());
  }

  double maxDir = 0.0;
  double maxShift = 0.0;
  double maxMatrix = 0.0;
  for (bool linear : { true, false })
  {
    auto prop = MakeProperty({ { 40.0, 0.0 }, { 150.0, 0.2 }, { 280.0, 0.7 } },
      { { 40.0, 0.1, 0.2, 0.9 }, { 280.0, 0.9, 0.5, 0.1 } }, 1.5, linear);
    auto ri = MakeIntegrator(prop, cam, 40, 32);
    ri->SetInputData(a);
    ASSERT_EQ(ri->Render(), 1);
    auto ref = Snapshot(ri);
    ri->SetInputData(b);
    ASSERT_EQ(ri->Render(), 1);
    maxDir = std::max(maxDir, MaxAbsDiff(ref, ri->GetOutput()));
    ri->SetInputData(c);
    ri->SetCamera(shifted);
    ASSERT_EQ(ri->Render(), 1);
    maxShift = std::max(maxShift, MaxAbsDiff(ref, ri->GetOutput()));
    ri->SetInputData(a);
    ri->SetCamera(moved);
    ri->SetVolumeMatrix(m);
    ASSERT_EQ(ri->Render(), 1);
    maxMatrix = std::max(maxMatrix, MaxAbsDiff(ref, ri->GetOutput()));
    // the matrix does matter: the moved volume under the original camera differs
    ri->SetCamera(cam);
    ASSERT_EQ(ri->Render(), 1);
    EXPECT_GT(MaxAbsDiff(ref, ri->GetOutput()), 1e-2);
  }
  Report("DirectionMatrix", maxDir);
  Report("OriginShift", maxShift);
  Report("VolumeMatrix", maxMatrix);
  EXPECT_LE(maxDir, 1e-9);
  EXPECT_LE(maxShift, 1e-9);
  EXPECT_LE(maxMatrix, 1e-9);
}

//------------------------------------------------------------------------------
// 6. Perspective camera close to a slab: alpha = 1 - exp(-mu L) per pixel ray.
TEST(ReferenceIntegrator, PerspectiveSlab)
{
  const double box[6] = { 0.0, 1.0, 0.0, 1.0, 0.0, 0.25 };
  auto img = MakeImage({ 5, 5, 2 }, { 0.25, 0.25, 0.25 }, { 0.0, 0.0, 0.0 },
    [](double, double, double) { return 0.5; });
  const double alpha0 = 0.5;
  const double unit = 0.25; // face-on alpha of the slab = alpha0
  const double mu = -std::log1p(-alpha0) / unit;
  const double c[3] = { 0.6, 0.3, 0.9 };
  auto prop = ConstantColourProperty({ { 0.0, alpha0 }, { 1.0, alpha0 } }, c, unit, true);
  const double up[3] = { 0.0, 1.0, 0.0 };
  struct View
  {
    double Focal[3];
    double ToCam[3];
    double Dist;
    double Angle;
  };
  const View views[2] = { { { 0.5, 0.5, 0.125 }, { 0.0, 0.0, 1.0 }, 0.7, 90.0 },
    { { 0.5, 0.4, 0.1 }, { 0.8, 0.5, 0.6 }, 1.2, 70.0 } };
  const int w = 48;
  const int h = 40;
  double maxErr = 0.0;
  for (const View& v : views)
  {
    auto cam = MakeCamera(v.Focal, v.ToCam, v.Dist, up, false, v.Angle, 0.05, 5.0);
    auto ri = MakeIntegrator(prop, cam, w, h, img);
    ASSERT_EQ(ri->Render(), 1);
    maxErr = std::max(maxErr,
      PictureError(ri->GetOutput(), w, h,
        [&](int i, int j, double e[4])
        {
          const double L = ChordLength(PixelRay(cam, i, j, w, h), box);
          Premultiply(c, -std::expm1(-mu * L), e);
          return true;
        }));
  }
  ReportMax("PerspectiveSlab", maxErr, 1e-6);
}

//------------------------------------------------------------------------------
// 7. Determinism across runs and thread counts; bad inputs; NaN / Inf voxels.
TEST(ReferenceIntegrator, Deterministic)
{
  const int half = 8;
  auto img = Wavelet(half);
  auto ri = MakeIntegrator(WaveletProperty(true), WaveletCamera(half), 48, 48);
  ri->SetInputData(img);
  ASSERT_EQ(ri->Render(), 1);
  auto first = Snapshot(ri);
  ASSERT_EQ(ri->Render(), 1);
  auto second = Snapshot(ri);
  vtkSMPTools::Initialize(1);
  ASSERT_EQ(ri->Render(), 1);
  auto serial = Snapshot(ri);
  const vtkIdType serialSamples = ri->GetNumberOfSamples();
  vtkSMPTools::Initialize(0);
  ASSERT_EQ(ri->Render(), 1);
  auto parallel = Snapshot(ri);
  EXPECT_EQ(serialSamples, ri->GetNumberOfSamples());
  EXPECT_GT(serialSamples, 0);
  const size_t bytes = sizeof(double) * 4 * 48 * 48;
  auto raw = [](vtkImageData* im)
  { return vtkDoubleArray::SafeDownCast(im->GetPointData()->GetArray("RGBA"))->GetPointer(0); };
  EXPECT_EQ(std::memcmp(raw(first), raw(second), bytes), 0);
  EXPECT_EQ(std::memcmp(raw(first), raw(serial), bytes), 0);
  EXPECT_EQ(std::memcmp(raw(first), raw(parallel), bytes), 0);
}

TEST(ReferenceIntegrator, BadInputs)
{
  const int half = 4;
  auto good = Wavelet(half);
  auto prop = WaveletProperty(true);
  auto cam = WaveletCamera(half);
  auto ri = MakeIntegrator(prop, cam, 16, 16);
  lamina_test::ErrorObserver obs(ri);
  ri->SetInputData(good);
  ASSERT_EQ(ri->Render(), 1);
  auto before = Snapshot(ri);
  vtkMTimeType outTime = ri->GetOutput()->GetMTime();

  auto expectError = [&](const char* what, const char* keyword)
  { ExpectRenderError(ri, obs, before, outTime, what, keyword); };

  ri->SetInputData(nullptr);
  expectError("no input", "no input");
  ri->SetInputData(good);

  ri->SetVolumeProperty(nullptr);
  expectError("no property", "VolumeProperty");
  ri->SetVolumeProperty(prop);

  ri->SetCamera(nullptr);
  expectError("no camera", "Camera");
  ri->SetCamera(cam);

  ri->CroppingOn();
  ri->SetCroppingRegionPlanes(0.0, 1.0, 0.0, std::nan(""), 0.0, 1.0);
  expectError("NaN cropping plane", "cropping planes");
  ri->SetCroppingRegionPlanes(0.0, 1.0, 0.0, 1.0, 0.0, 1.0);
  ri->CroppingOff();

  ri->SetImageSize(0, 16);
  expectError("zero width", "ImageSize");
  ri->SetImageSize(16, -1);
  expectError("negative height", "ImageSize");
  ri->SetImageSize(16, 16);

  vtkNew<vtkImageData> noScalars;
  noScalars->SetDimensions(4, 4, 4);
  ri->SetInputData(noScalars);
  expectError("no scalars", "scalars");

  vtkNew<vtkImageData> emptyImage;
  emptyImage->SetExtent(0, -1, 0, 3, 0, 3);
  ri->SetInputData(emptyImage);
  expectError("empty volume", "empty");

  vtkNew<vtkImageData> zeroSpacing;
  zeroSpacing->DeepCopy(good);
  zeroSpacing->SetSpacing(1.0, 0.0, 1.0);
  ri->SetInputData(zeroSpacing);
  expectError("zero spacing", "spacing");
  zeroSpacing->SetSpacing(1.0, std::nan(""), 1.0);
  expectError("NaN spacing", "spacing");

  vtkNew<vtkImageData> wrongCount;
  wrongCount->SetDimensions(4, 4, 4);
  vtkNew<vtkDoubleArray> few;
  few->SetNumberOfTuples(10);
  few->FillValue(1.0);
  wrongCount->GetPointData()->SetScalars(few);
  ri->SetInputData(wrongCount);
  expectError("wrong scalar count", "tuples");

  ri->SetInputData(good);
  ri->SetStepSize(-1.0);
  expectError("negative step", "StepSize");
  ri->SetStepSize(0.0);

  ri->SetBlendMode(vtkVolumeMapper::SLICE_BLEND);
  expectError("slice blend", "BlendMode");
  ri->SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);

  vtkNew<vtkMatrix4x4> singular;
  singular->Zero();
  ri->SetVolumeMatrix(singular);
  expectError("singular volume matrix", "VolumeMatrix");
  ri->SetVolumeMatrix(nullptr);

  ri->SetScalarMode(VTK_SCALAR_MODE_USE_CELL_DATA);
  expectError("no cell scalars", "cell");
  ri->SetScalarMode(VTK_SCALAR_MODE_DEFAULT);

  vtkNew<RadiusField> field;
  const double box[6] = { -1.0, 1.0, -1.0, 1.0, -1.0, 1.0 };
  ri->SetImplicitField(field, box);
  EXPECT_EQ(ri->GetInput(), nullptr);
  ri->SetBlendMode(vtkVolumeMapper::ADDITIVE_BLEND);
  expectError("implicit additive without a range", "ScalarRange");
  const double badBox[6] = { 1.0, -1.0, -1.0, 1.0, -1.0, 1.0 };
  ri->SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);
  ri->SetImplicitField(field, badBox);
  expectError("inverted implicit bounds", "bounds");
  ri->SetInputData(good);
  EXPECT_EQ(ri->GetImplicitField(), nullptr);

  // and it still works afterwards
  ASSERT_EQ(ri->Render(), 1);
  EXPECT_EQ(MaxAbsDiff(before, ri->GetOutput()), 0.0);
}

TEST(ReferenceIntegrator, NonFiniteVoxels)
{
  const int half = 6;
  auto img = Wavelet(half);
  vtkDataArray* s = img->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); i += 7)
  {
    s->SetComponent(i, 0,
      (i % 3 == 0) ? std::nan("")
                   : ((i % 3 == 1) ? std::numeric_limits<double>::infinity()
                                   : -std::numeric_limits<double>::infinity()));
  }
  auto prop = WaveletProperty(true);
  prop->GetIsoSurfaceValues()->SetValue(0, 150.0);
  auto ri = MakeIntegrator(prop, WaveletCamera(half), 32, 32);
  ri->SetInputData(img);
  for (int mode : { vtkVolumeMapper::COMPOSITE_BLEND, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND,
         vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, vtkVolumeMapper::AVERAGE_INTENSITY_BLEND,
         vtkVolumeMapper::ADDITIVE_BLEND, vtkVolumeMapper::ISOSURFACE_BLEND })
  {
    for (bool linear : { true, false })
    {
      prop->SetInterpolationType(linear ? VTK_LINEAR_INTERPOLATION : VTK_NEAREST_INTERPOLATION);
      ri->SetBlendMode(mode);
      ASSERT_EQ(ri->Render(), 1);
      double maxAlpha = 0.0;
      for (int j = 0; j < 32; ++j)
      {
        for (int i = 0; i < 32; ++i)
        {
          const double* px = Pixel(ri->GetOutput(), i, j);
          for (int k = 0; k < 4; ++k)
          {
            ASSERT_TRUE(std::isfinite(px[k])) << "mode " << mode << " pixel " << i << "," << j;
            ASSERT_GE(px[k], 0.0);
            ASSERT_LE(px[k], 1.0 + 1e-12);
          }
          maxAlpha = std::max(maxAlpha, px[3]);
        }
      }
      EXPECT_GT(maxAlpha, 0.0) << "mode " << mode;
    }
  }

  // An all-NaN volume is transparent in every mode but additive (opaque black, as VTK).
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
  {
    s->SetComponent(i, 0, std::nan(""));
  }
  s->Modified();
  for (int mode : { vtkVolumeMapper::COMPOSITE_BLEND, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND,
         vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, vtkVolumeMapper::ISOSURFACE_BLEND })
  {
    ri->SetBlendMode(mode);
    ASSERT_EQ(ri->Render(), 1);
    for (int j = 0; j < 32; ++j)
    {
      for (int i = 0; i < 32; ++i)
      {
        for (int k = 0; k < 4; ++k)
        {
          ASSERT_EQ(Pixel(ri->GetOutput(), i, j)[k], 0.0) << "mode " << mode;
        }
      }
    }
  }
}

//------------------------------------------------------------------------------
// Multi-component data (COMPOSITE_BLEND, vtkGPUVolumeRayCastMapper semantics).

// (a) A component of weight 0 is invisible: the render equals the one-component render of
// component 0 (constant box and the wavelet).
TEST(ReferenceIntegrator, MultiIndependentZeroWeight)
{
  const int w = 40;
  const int h = 32;
  double maxErr = 0.0;
  const double c0[3] = { 0.2, 0.5, 0.8 };
  const double c1[3] = { 0.9, 0.1, 0.3 };
  // constant box
  {
    auto one = MakeImage(
      UnitGridDims, UnitGridSpacing, ZeroOrigin, [](double, double, double) { return 1.0; });
    vtkNew<vtkDoubleArray> a2;
    auto two = MakeMultiImage(UnitGridDims, UnitGridSpacing, ZeroOrigin, 2, a2,
      [](int c, double, double, double) { return c == 0 ? 1.0 : 0.6; });
    for (bool linear : { true, false })
    {
      auto prop1 = ConstantColourProperty({ { -10.0, 0.5 }, { 300.0, 0.5 } }, c0, 1.0, linear);
      auto prop2 = ConstantColourProperty({ { -10.0, 0.5 }, { 300.0, 0.5 } }, c0, 1.0, linear);
      SetComponentFunctions(prop2, 1, 0.9, c1, 0.7, 0.0);
      for (const auto& cam : UnitBoxCameras())
      {
        auto r1 = MakeIntegrator(prop1, cam, w, h, one);
        ASSERT_EQ(r1->Render(), 1);
        auto r2 = MakeIntegrator(prop2, cam, w, h, two);
        ASSERT_EQ(r2->Render(), 1);
        EXPECT_GT(Pixel(r2->GetOutput(), w / 2, h / 2)[3], 0.3);
        maxErr = std::max(maxErr, MaxAbsDiff(r1->GetOutput(), r2->GetOutput()));
      }
    }
  }
  // wavelet (varying colour and opacity, transfer-function node splitting)
  {
    const int half = 6;
    auto one = Wavelet(half);
    vtkDataArray* s = one->GetPointData()->GetScalars();
    auto two = vtkSmartPointer<vtkImageData>::New();
    two->CopyStructure(one);
    vtkNew<vtkDoubleArray> a2;
    a2->SetNumberOfComponents(2);
    a2->SetNumberOfTuples(s->GetNumberOfTuples());
    for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
    {
      a2->SetComponent(i, 0, s->GetComponent(i, 0));
      a2->SetComponent(i, 1, 300.0 - s->GetComponent(i, 0));
    }
    two->GetPointData()->SetScalars(a2);
    for (bool linear : { true, false })
    {
      auto prop1 = WaveletProperty(linear);
      auto prop2 = WaveletProperty(linear);
      vtkNew<vtkPiecewiseFunction> pwf;
      pwf->AddPoint(40.0, 0.9);
      pwf->AddPoint(150.0, 0.0);
      pwf->AddPoint(250.0, 1.0);
      prop2->SetScalarOpacity(1, pwf);
      prop2->SetColor(1, prop1->GetRGBTransferFunction(0));
      prop2->SetScalarOpacityUnitDistance(1, 0.5);
      prop2->SetComponentWeight(1, 0.0);
      auto r1 = MakeIntegrator(prop1, WaveletCamera(half), w, h, one);
      ASSERT_EQ(r1->Render(), 1);
      auto r2 = MakeIntegrator(prop2, WaveletCamera(half), w, h, two);
      ASSERT_EQ(r2->Render(), 1);
      maxErr = std::max(maxErr, MaxAbsDiff(r1->GetOutput(), r2->GetOutput()));
    }
  }
  ReportMax("MultiIndependentZeroWeight", maxErr, 1e-12);
}

// (b) Two constant components: mu_eff = sum_{w>0} mu_i^2 / sum w_j mu_j, E = sum w_i mu_i c_i,
// colour = E/mu_eff (1 - exp(-mu_eff L)), alpha = 1 - exp(-mu_eff L) over the exact chord L.
TEST(ReferenceIntegrator, MultiIndependentClosedForm)
{
  vtkNew<vtkFloatArray> a2;
  auto img = MakeMultiImage(UnitGridDims, UnitGridSpacing, ZeroOrigin, 2, a2,
    [](int c, double, double, double) { return c == 0 ? 1.0 : 2.0; });
  const double c0[3] = { 0.2, 0.5, 0.8 };
  const double gray1 = 0.4;
  const double alpha0 = 0.3;
  const double unit0 = 1.0;
  const double alpha1 = 0.6;
  const double unit1 = 0.5;
  const double mu0 = -std::log1p(-alpha0) / unit0;
  const double mu1 = -std::log1p(-alpha1) / unit1;
  const int w = 40;
  const int h = 32;
  double maxErr = 0.0;
  double faceErr = 0.0;
  for (double w1 : { 1.0, 0.5 })
  {
    const double muEff = (mu0 * mu0 + mu1 * mu1) / (mu0 + w1 * mu1);
    double E[3];
    double colour[3]; // E / mu_eff
    for (int k = 0; k < 3; ++k)
    {
      E[k] = c0[k] * mu0 + w1 * gray1 * mu1;
      colour[k] = E[k] / muEff;
    }
    for (bool linear : { true, false })
    {
      auto prop = vtkSmartPointer<vtkVolumeProperty>::New();
      SetComponentFunctions(prop, 0, alpha0, c0, unit0, 1.0);
      vtkNew<vtkPiecewiseFunction> opacity1;
      opacity1->AddPoint(0.0, alpha1);
      opacity1->AddPoint(5.0, alpha1);
      vtkNew<vtkPiecewiseFunction> grayFn;
      grayFn->AddPoint(0.0, gray1);
      grayFn->AddPoint(5.0, gray1);
      prop->SetScalarOpacity(1, opacity1);
      prop->SetColor(1, grayFn); // one colour channel
      prop->SetScalarOpacityUnitDistance(1, unit1);
      prop->SetComponentWeight(1, w1);
      prop->SetInterpolationType(linear ? VTK_LINEAR_INTERPOLATION : VTK_NEAREST_INTERPOLATION);
      ASSERT_EQ(prop->GetColorChannels(1), 1);
      auto cams = UnitBoxCameras();
      cams.push_back(FaceOnCamera());
      for (size_t v = 0; v < cams.size(); ++v)
      {
        vtkCamera* cam = cams[v];
        auto ri = MakeIntegrator(prop, cam, w, h, img);
        ASSERT_EQ(ri->Render(), 1);
        int hits = 0;
        int missed = 0;
        ASSERT_NO_FATAL_FAILURE(
          CheckBoxChordPicture(ri->GetOutput(), cam, w, h, UnitBox, muEff, colour, missed,
            [&](double err)
            {
              maxErr = std::max(maxErr, err);
              if (v + 1 == cams.size())
              {
                faceErr = std::max(faceErr, err);
                ++hits;
              }
            }));
        if (v + 1 == cams.size())
        {
          EXPECT_EQ(hits, w * h); // the face-on view sees the box everywhere, chord 1
        }
      }
    }
  }
  Report("MultiIndependentClosedForm", maxErr);
  Report("MultiIndependentClosedForm (face-on)", faceErr);
  EXPECT_LE(maxErr, 1e-9);
}

// Max error of a face-on render through a unit-thick slab of the 6^3 volume with spacing 0.2
// whose colour c and opacity alpha (per unit distance) depend on the pixel's (x, y) only: the
// closed form is alpha' = 1 - exp(-mu), mu = -ln(1 - alpha) / unit, colour c alpha'. Nearest
// interpolation takes (x, y) at the closest voxel.
double FaceOnUnitSlabError(vtkVolumeReferenceIntegrator* ri, vtkCamera* cam, int w, int h,
  bool linear, double unit, const std::function<void(double, double, double[3], double&)>& expect)
{
  return PictureError(ri->GetOutput(), w, h,
    [&](int i, int j, double e[4])
    {
      const Ray r = PixelRay(cam, i, j, w, h);
      double x = r.O[0];
      double y = r.O[1];
      if (!linear)
      {
        x = 0.2 * std::floor(x / 0.2 + 0.5);
        y = 0.2 * std::floor(y / 0.2 + 0.5);
      }
      double c[3], alpha;
      expect(x, y, c, alpha);
      const double mu = -std::log1p(-alpha) / unit;
      Premultiply(c, -std::expm1(-mu * 1.0), e);
      return true;
    });
}

// The dependent-components test of `img`: for trilinear and nearest interpolation, the property
// MakeProperty(alpha, rgb, unit, linear) with independent components off and then given more(),
// a 40 x 32 face-on render and its FaceOnUnitSlabError against `expect`, the largest returned in
// maxErr (call inside ASSERT_NO_FATAL_FAILURE).
void FaceOnDependentError(vtkImageData* img, const std::vector<std::pair<double, double>>& alpha,
  const std::vector<RGBNode>& rgb, double unit, const std::function<void(vtkVolumeProperty*)>& more,
  const std::function<void(double, double, double[3], double&)>& expect, double& maxErr)
{
  const int w = 40;
  const int h = 32;
  maxErr = 0.0;
  for (bool linear : { true, false })
  {
    auto prop = MakeProperty(alpha, rgb, unit, linear);
    prop->IndependentComponentsOff();
    more(prop);
    auto cam = FaceOnCamera();
    auto ri = MakeIntegrator(prop, cam, w, h, img);
    ASSERT_EQ(ri->Render(), 1);
    maxErr = std::max(maxErr, FaceOnUnitSlabError(ri, cam, w, h, linear, unit, expect));
  }
}

// (c) Dependent two components: colour function 0 at s0 = x, opacity function 0 at s1 = y,
// unit distance of component 0. Face-on along z: c(x) (1 - exp(-mu(y))) per pixel.
TEST(ReferenceIntegrator, MultiDependentTwoComponents)
{
  vtkNew<vtkDoubleArray> a2;
  auto img = MakeMultiImage(UnitGridDims, UnitGridSpacing, ZeroOrigin, 2, a2,
    [](int c, double x, double y, double) { return c == 0 ? x : y; });
  double maxErr = 0.0;
  ASSERT_NO_FATAL_FAILURE(FaceOnDependentError(
    img, { { 0.0, 0.1 }, { 1.0, 0.9 } }, { { 0.0, 1.0, 0.0, 0.0 }, { 1.0, 0.0, 0.0, 1.0 } }, 0.5,
    [](vtkVolumeProperty* prop)
    {
      // Functions of property index 1 must not be used.
      const double other[3] = { 0.0, 1.0, 0.0 };
      SetComponentFunctions(prop, 1, 0.99, other, 10.0, 1.0);
    },
    [](double x, double y, double c[3], double& alpha)
    {
      c[0] = 1.0 - x;
      c[1] = 0.0;
      c[2] = x;
      alpha = 0.1 + 0.8 * y;
    },
    maxErr));
  ReportMax("MultiDependentTwoComponents", maxErr, 1e-9);
}

// (d) Dependent four unsigned char components (RGBA): colour (r, g, b)/255, opacity function
// 0 at a. r = 250 x, g = 200 y, b = 200, a = 50 + 150 y; face-on along z.
TEST(ReferenceIntegrator, MultiDependentRGBA)
{
  vtkNew<vtkUnsignedCharArray> a4;
  auto img = MakeMultiImage(UnitGridDims, UnitGridSpacing, ZeroOrigin, 4, a4,
    [](int c, double x, double y, double)
    {
      const double v[4] = { 250.0 * x, 200.0 * y, 200.0, 50.0 + 150.0 * y };
      return std::floor(v[c] + 0.5);
    });
  double maxErr = 0.0;
  ASSERT_NO_FATAL_FAILURE(FaceOnDependentError(
    img, { { 0.0, 0.0 }, { 255.0, 0.8 } },
    // The colour function must not be used.
    { { 0.0, 0.0, 1.0, 0.0 }, { 255.0, 0.0, 1.0, 0.0 } }, 1.0, [](vtkVolumeProperty*) {},
    [](double x, double y, double c[3], double& alpha)
    {
      c[0] = 250.0 * x / 255.0;
      c[1] = 200.0 * y / 255.0;
      c[2] = 200.0 / 255.0;
      // The opacity function at r0 + (r1 - r0) s3/255, [r0, r1] = [50, 200] the opacity
      // channel's range (VTK 9.1's reading of dependent RGBA).
      alpha = 0.8 * (50.0 + 150.0 * (50.0 + 150.0 * y) / 255.0) / 255.0;
    },
    maxErr));
  ReportMax("MultiDependentRGBA", maxErr, 1e-9);
}

// (e) Unsupported multi-component input is an error and leaves the output untouched.
TEST(ReferenceIntegrator, MultiComponentErrors)
{
  const int dims[3] = { 4, 4, 4 };
  const double sp[3] = { 1.0, 1.0, 1.0 };
  const double org[3] = { 0.0, 0.0, 0.0 };
  auto prop = WaveletProperty(true);
  auto cam =
    MakeCamera({ 1.5, 1.5, 1.5 }, { 0.3, 0.2, 1.0 }, 10.0, { 0.0, 1.0, 0.0 }, true, 3.0, 1.0, 20.0);
  auto ri = MakeIntegrator(prop, cam, 16, 16);
  lamina_test::ErrorObserver obs(ri);
  auto value = [](int c, double x, double y, double z) { return 60.0 * (c + 1) + x + y + z; };
  vtkNew<vtkDoubleArray> g2;
  auto good = MakeMultiImage(dims, sp, org, 2, g2, value);
  ri->SetInputData(good);
  ASSERT_EQ(ri->Render(), 1);
  auto before = Snapshot(ri);
  EXPECT_GT(Pixel(before, 8, 8)[3], 0.0);
  const vtkMTimeType outTime = ri->GetOutput()->GetMTime();
  auto expectError = [&](const char* what, const char* keyword)
  { ExpectRenderError(ri, obs, before, outTime, what, keyword); };

  vtkNew<vtkDoubleArray> d3;
  auto three = MakeMultiImage(dims, sp, org, 3, d3, value);
  ri->SetInputData(three);
  prop->IndependentComponentsOff();
  expectError("3 dependent components", "3 dependent components");
  prop->IndependentComponentsOn();

  vtkNew<vtkFloatArray> f4;
  auto floatRGBA = MakeMultiImage(dims, sp, org, 4, f4, value);
  ri->SetInputData(floatRGBA);
  prop->IndependentComponentsOff();
  expectError("4 dependent float components", "unsigned char");
  prop->IndependentComponentsOn();

  ri->SetInputData(good);
  for (int mode : { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND,
         vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, vtkVolumeMapper::AVERAGE_INTENSITY_BLEND,
         vtkVolumeMapper::ADDITIVE_BLEND, vtkVolumeMapper::ISOSURFACE_BLEND })
  {
    ri->SetBlendMode(mode);
    expectError("non-composite blend with 2 components", "only supported with COMPOSITE_BLEND");
  }
  ri->SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);

  vtkNew<vtkDoubleArray> d5;
  auto five = MakeMultiImage(dims, sp, org, 5, d5, value);
  ri->SetInputData(five);
  expectError("5 components", "at most 4");

  ri->SetInputData(good);
  prop->SetScalarOpacityUnitDistance(1, 0.0);
  expectError("unit distance of component 1", "ScalarOpacityUnitDistance(1)");
  prop->SetScalarOpacityUnitDistance(1, 1.0);

  ASSERT_EQ(ri->Render(), 1);
  EXPECT_EQ(MaxAbsDiff(before, ri->GetOutput()), 0.0);
  ri->SetInputData(three);
  obs.Count = 0;
  EXPECT_EQ(ri->Render(), 1); // 3 independent components are fine
  EXPECT_EQ(obs.Count, 0);
}

//------------------------------------------------------------------------------
// 5. Shading: Blinn-Phong with VTK's gradient, against closed forms where the normal is known.
namespace
{
// A light as the expectations below compute it (world space).
struct TestLight
{
  int Kind = 0;                    // 0 headlight (L = V), 1 directional, 2 positional
  double ToLight[3] = { 0, 0, 0 }; // directional
  double Pos[3] = { 0, 0, 0 };     // positional
  double Spot[3] = { 0, 0, 0 };    // positional: unit direction it points in
  double Att[3] = { 1, 0, 0 };
  double ConeCos = -2.0; // <= -1: no cone
  double Exponent = 1.0;
  double Id[3] = { 1, 1, 1 }; // colour times intensity
  double Is[3] = { 1, 1, 1 };
};

struct Phong
{
  double Ka = 0.15, Kd = 0.6, Ks = 0.35, Power = 12.0;
  bool TwoSided = true;
  bool Reflection = false; // the specular term: Phong's R.V, else Blinn-Phong's N.H
};

// The positional light's unit vector towards it and its attenuation at x.
void TestLightAt(const TestLight& l, const double x[3], const double v[3], double L[3], double& a)
{
  a = 1.0;
  if (l.Kind != 2)
  {
    for (int k = 0; k < 3; ++k)
    {
      L[k] = l.Kind == 0 ? v[k] : l.ToLight[k];
    }
    return;
  }
  double d = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    L[k] = l.Pos[k] - x[k];
    d += L[k] * L[k];
  }
  d = std::sqrt(d);
  for (int k = 0; k < 3; ++k)
  {
    L[k] /= d;
  }
  a = 1.0 / (l.Att[0] + l.Att[1] * d + l.Att[2] * d * d);
  if (l.ConeCos > -1.0)
  {
    const double cd = -(L[0] * l.Spot[0] + L[1] * l.Spot[1] + L[2] * l.Spot[2]);
    a = cd >= l.ConeCos ? a * std::pow(cd, l.Exponent) : 0.0;
  }
}

// c' = clamp(ka c + kd c sum a Id (N.L)+ + ks sum a Is ((N.H)+)^p), H = (L + V) / |L + V|.
void ExpectedShade(const Phong& ph, const std::vector<TestLight>& lights, const double n[3],
  const double v[3], const double x[3], const double c[3], double out[3])
{
  double raw[3];
  for (int k = 0; k < 3; ++k)
  {
    raw[k] = ph.Ka * c[k];
  }
  for (const TestLight& l : lights)
  {
    double L[3];
    double a;
    TestLightAt(l, x, v, L, a);
    double h[3] = { L[0] + v[0], L[1] + v[1], L[2] + v[2] };
    Normalize(h);
    double nl = n[0] * L[0] + n[1] * L[1] + n[2] * L[2];
    double nh = n[0] * h[0] + n[1] * h[1] + n[2] * h[2];
    // R = 2 (N.L) N - L, the direction to the light mirrored about N.
    const double rv = 2.0 * nl * (n[0] * v[0] + n[1] * v[1] + n[2] * v[2]) -
      (L[0] * v[0] + L[1] * v[1] + L[2] * v[2]);
    nl = ph.TwoSided ? std::fabs(nl) : std::max(nl, 0.0);
    nh = ph.TwoSided ? std::fabs(nh) : std::max(nh, 0.0);
    if (ph.Reflection)
    {
      nh = nl > 0.0 ? std::max(rv, 0.0) : 0.0;
    }
    for (int k = 0; k < 3; ++k)
    {
      raw[k] += a * (ph.Kd * c[k] * l.Id[k] * nl + ph.Ks * l.Is[k] * std::pow(nh, ph.Power));
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    out[k] = std::min(std::max(raw[k], 0.0), 1.0);
  }
}

// The vtkLight of a TestLight (a scene light unless a headlight), and its collection.
vtkSmartPointer<vtkLightCollection> MakeLights(const std::vector<TestLight>& lights)
{
  auto lc = vtkSmartPointer<vtkLightCollection>::New();
  for (const TestLight& t : lights)
  {
    vtkNew<vtkLight> l;
    // Colours times intensity: colour / 2 at intensity 2 checks both are used.
    l->SetIntensity(2.0);
    l->SetDiffuseColor(0.5 * t.Id[0], 0.5 * t.Id[1], 0.5 * t.Id[2]);
    l->SetSpecularColor(0.5 * t.Is[0], 0.5 * t.Is[1], 0.5 * t.Is[2]);
    if (t.Kind == 0)
    {
      l->SetLightTypeToHeadlight();
    }
    else if (t.Kind == 1)
    {
      l->SetFocalPoint(1.0, 2.0, 3.0);
      l->SetPosition(1.0 + t.ToLight[0], 2.0 + t.ToLight[1], 3.0 + t.ToLight[2]);
    }
    else
    {
      l->PositionalOn();
      l->SetPosition(t.Pos);
      l->SetFocalPoint(t.Pos[0] + t.Spot[0], t.Pos[1] + t.Spot[1], t.Pos[2] + t.Spot[2]);
      l->SetAttenuationValues(t.Att[0], t.Att[1], t.Att[2]);
      l->SetConeAngle(t.ConeCos > -1.0 ? std::acos(t.ConeCos) * 180.0 / Pi : 180.0);
      l->SetExponent(t.Exponent);
    }
    lc->AddItem(l);
  }
  // A light that is off is not seen.
  vtkNew<vtkLight> off;
  off->SwitchOff();
  lc->AddItem(off);
  return lc;
}

// The ramp s = x (model) in an anisotropic image, turned and moved by a volume matrix: its
// world gradient is the matrix's rotation of e_x everywhere (VTK's central differences of a
// linear field, shortened but not turned where they are clamped at the volume's faces).
struct ShadedRamp
{
  vtkSmartPointer<vtkImageData> Image;
  vtkNew<vtkMatrix4x4> Matrix;
  double Box[6] = { 0.0, 1.0, 0.0, 1.2, 0.0, 1.25 };
  double N[3];
  const double C[3] = { 0.7, 0.4, 0.2 };
  const double Alpha = 0.3;
  const double Unit = 0.5;
  int W = 36;
  int H = 32;

  explicit ShadedRamp(bool constant = false)
  {
    this->Image = MakeImage({ 9, 7, 6 }, { 0.125, 0.2, 0.25 }, { 0.0, 0.0, 0.0 },
      [constant](double x, double, double) { return constant ? 0.5 : x; });
    // Rz(30 degrees) Rx(20 degrees), then a translation.
    const double a = 30.0 * Pi / 180.0, b = 20.0 * Pi / 180.0;
    const double r[3][3] = { { std::cos(a), -std::sin(a) * std::cos(b), std::sin(a) * std::sin(b) },
      { std::sin(a), std::cos(a) * std::cos(b), -std::cos(a) * std::sin(b) },
      { 0.0, std::sin(b), std::cos(b) } };
    const double t[3] = { 0.3, -0.2, 0.1 };
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        this->Matrix->SetElement(i, j, r[i][j]);
      }
      this->Matrix->SetElement(i, 3, t[i]);
      this->N[i] = r[i][0];
    }
  }

  vtkSmartPointer<vtkVolumeProperty> Property(const Phong& ph) const
  {
    auto prop =
      ConstantColourProperty({ { -1.0, this->Alpha }, { 3.0, this->Alpha } }, C, this->Unit, true);
    prop->ShadeOn();
    prop->SetAmbient(ph.Ka);
    prop->SetDiffuse(ph.Kd);
    prop->SetSpecular(ph.Ks);
    prop->SetSpecularPower(ph.Power);
    return prop;
  }

  vtkSmartPointer<vtkCamera> Camera(bool parallel) const
  {
    double centre[4] = { 0.5, 0.6, 0.625, 1.0 };
    this->Matrix->MultiplyPoint(centre, centre);
    const double toCam[3] = { 0.5, 0.3, 0.81 };
    const double up[3] = { 0.0, 1.0, 0.0 };
    return MakeCamera(centre, toCam, 3.0, up, parallel, parallel ? 0.9 : 40.0, 0.5, 6.0);
  }

  // An integrator of the ramp (image, volume matrix, size) with `prop` and `cam`.
  vtkSmartPointer<vtkVolumeReferenceIntegrator> Integrator(
    vtkVolumeProperty* prop, vtkCamera* cam) const
  {
    auto ri = MakeIntegrator(prop, cam, this->W, this->H, this->Image);
    ri->SetVolumeMatrix(this->Matrix);
    return ri;
  }

  // A world ray in model space (rigid matrix: the same parameter as in world).
  Ray ModelRay(const Ray& r) const
  {
    vtkNew<vtkMatrix4x4> inv;
    vtkMatrix4x4::Invert(this->Matrix, inv);
    Ray m;
    double o[4] = { r.O[0], r.O[1], r.O[2], 1.0 };
    double d[4] = { r.D[0], r.D[1], r.D[2], 0.0 };
    inv->MultiplyPoint(o, o);
    inv->MultiplyPoint(d, d);
    std::copy(o, o + 3, m.O);
    std::copy(d, d + 3, m.D);
    return m;
  }

  // The pixel's ray chord in model space.
  bool Chord(vtkCamera* cam, int i, int j, Ray& r, double& tin, double& tout) const
  {
    r = PixelRay(cam, i, j, this->W, this->H);
    return BoxChord(this->ModelRay(r), this->Box, tin, tout);
  }

  // PictureError of cam's picture of the ramp: a pixel whose ray misses is expected transparent;
  // for the others expected(world ray, tin, tout, e) fills e (zero on entry) from the chord, or
  // returns false where the pixel is not compared.
  double Error(vtkImageData* out, vtkCamera* cam,
    const std::function<bool(const Ray&, double, double, double[4])>& expected) const
  {
    return PictureError(out, this->W, this->H,
      [&](int i, int j, double e[4])
      {
        Ray r;
        double tin, tout;
        return !this->Chord(cam, i, j, r, tin, tout) || expected(r, tin, tout, e);
      });
  }
};

// Max error of the integrator's picture against the constant-normal closed form: every sample of
// a pixel has the same shaded colour c' (directional lights and headlights), so the picture is
// c' (1 - T), A = 1 - T with T = exp(-mu L).
double RampShadingError(const ShadedRamp& ramp, vtkVolumeReferenceIntegrator* ri, vtkCamera* cam,
  const Phong& ph, const std::vector<TestLight>& lights, const double n[3], int* lit = nullptr)
{
  const double mu = -std::log1p(-ramp.Alpha) / ramp.Unit;
  return ramp.Error(ri->GetOutput(), cam,
    [&](const Ray& r, double tin, double tout, double e[4])
    {
      const double v[3] = { -r.D[0], -r.D[1], -r.D[2] };
      double cs[3];
      ExpectedShade(ph, lights, n, v, r.O, ramp.C, cs);
      Premultiply(cs, -std::expm1(-mu * (tout - tin)), e);
      if (lit && cs[0] > ph.Ka * ramp.C[0] + 1e-3)
      {
        ++*lit;
      }
      return true;
    });
}

std::vector<TestLight> RampLights(double scale)
{
  TestLight head;
  head.Kind = 0;
  for (int k = 0; k < 3; ++k)
  {
    head.Id[k] = scale * 0.5;
    head.Is[k] = scale * 0.4;
  }
  TestLight dir;
  dir.Kind = 1;
  const double to[3] = { -0.3, 0.8, 0.52 };
  std::copy(to, to + 3, dir.ToLight);
  Normalize(dir.ToLight);
  const double id[3] = { 0.9, 0.7, 0.5 }, is[3] = { 0.3, 0.5, 0.8 };
  for (int k = 0; k < 3; ++k)
  {
    dir.Id[k] = scale * id[k];
    dir.Is[k] = scale * is[k];
  }
  return { head, dir };
}
} // namespace

// A constant gradient: the picture is the unshaded one's colour times the shading factor, to
// 1e-9, for a headlight and a directional scene light (two-sided or not, perspective and
// parallel, trilinear and nearest, Blinn-Phong's specular and Phong's) and with the colour
// clamped at 1 (brighter lights).
TEST(ReferenceIntegrator, ShadedRampClosedForm)
{
  ShadedRamp ramp;
  double maxErr = 0.0;
  int lit = 0;
  for (double scale : { 1.0, 3.0 })
  {
    const std::vector<TestLight> lights = RampLights(scale);
    auto lc = MakeLights(lights);
    for (int variant = 0; variant < 4; ++variant)
    {
      Phong ph;
      const bool twoSided = variant % 2 == 0;
      ph.TwoSided = twoSided;
      ph.Reflection = variant >= 2;
      for (bool linear : { true, false })
      {
        auto prop = ramp.Property(ph);
        prop->SetInterpolationType(linear ? VTK_LINEAR_INTERPOLATION : VTK_NEAREST_INTERPOLATION);
        for (bool parallel : { false, true })
        {
          auto cam = ramp.Camera(parallel);
          auto ri = ramp.Integrator(prop, cam);
          ri->SetLights(lc);
          ri->SetTwoSidedLighting(twoSided);
          ri->SetSpecularModel(ph.Reflection ? vtkVolumeReferenceIntegrator::SPECULAR_PHONG
                                             : vtkVolumeReferenceIntegrator::SPECULAR_BLINN_PHONG);
          ASSERT_EQ(ri->Render(), 1);
          maxErr = std::max(maxErr, RampShadingError(ramp, ri, cam, ph, lights, ramp.N, &lit));
        }
      }
    }
  }
  ReportMax("ShadedRampClosedForm", maxErr, 1e-9);
  EXPECT_GT(lit, 1000); // the lights are seen
}

// No lights given: the headlight vtkRenderer makes (white, intensity 1) at the camera. The same
// picture as that light given explicitly, and its closed form; an empty collection leaves
// only the ambient term.
TEST(ReferenceIntegrator, ShadedDefaultHeadlight)
{
  ShadedRamp ramp;
  Phong ph;
  auto prop = ramp.Property(ph);
  auto cam = ramp.Camera(false);
  auto ri = ramp.Integrator(prop, cam);
  ASSERT_EQ(ri->GetLights(), nullptr);
  ASSERT_EQ(ri->Render(), 1);
  auto byDefault = Snapshot(ri);
  std::vector<TestLight> head(1); // Kind 0, white
  const double err = RampShadingError(ramp, ri, cam, ph, head, ramp.N);
  vtkNew<vtkLightCollection> lc;
  vtkNew<vtkLight> light; // as vtkRenderer::CreateLight makes it
  light->SetLightTypeToHeadlight();
  light->SetPosition(cam->GetPosition());
  light->SetFocalPoint(cam->GetFocalPoint());
  lc->AddItem(light);
  ri->SetLights(lc);
  ASSERT_EQ(ri->Render(), 1);
  EXPECT_EQ(MaxAbsDiff(byDefault, ri->GetOutput()), 0.0);
  vtkNew<vtkLightCollection> none;
  ri->SetLights(none);
  ASSERT_EQ(ri->Render(), 1);
  const double ambientErr = RampShadingError(ramp, ri, cam, ph, {}, ramp.N);
  Report("ShadedDefaultHeadlight", std::max(err, ambientErr));
  EXPECT_LE(err, 1e-9);
  EXPECT_LE(ambientErr, 1e-9);
}

// A camera light follows the camera: at (1, 0.5, 1) in the camera's light frame (the camera at
// (0, 0, 1), the focal point at the origin) it shines from right + up / 2 + back, a directional
// light in world space.
TEST(ReferenceIntegrator, ShadedCameraLight)
{
  ShadedRamp ramp;
  Phong ph;
  auto prop = ramp.Property(ph);
  double maxErr = 0.0;
  for (bool parallel : { false, true })
  {
    auto cam = ramp.Camera(parallel);
    vtkNew<vtkLight> light;
    light->SetLightTypeToCameraLight();
    light->SetPosition(1.0, 0.5, 1.0);
    light->SetFocalPoint(0.0, 0.0, 0.0);
    light->SetColor(0.8, 0.9, 1.0);
    vtkNew<vtkLightCollection> lc;
    lc->AddItem(light);
    auto ri = ramp.Integrator(prop, cam);
    ri->SetLights(lc);
    ASSERT_EQ(ri->Render(), 1);
    double pos[3], fp[3], up[3];
    cam->GetPosition(pos);
    cam->GetFocalPoint(fp);
    cam->GetViewUp(up);
    double back[3] = { pos[0] - fp[0], pos[1] - fp[1], pos[2] - fp[2] };
    Normalize(back);
    double right[3], upn[3];
    Cross(up, back, right);
    Normalize(right);
    Cross(back, right, upn);
    TestLight t;
    t.Kind = 1;
    for (int k = 0; k < 3; ++k)
    {
      t.ToLight[k] = right[k] + 0.5 * upn[k] + back[k];
    }
    Normalize(t.ToLight);
    const double c[3] = { 0.8, 0.9, 1.0 };
    std::copy(c, c + 3, t.Id);
    std::copy(c, c + 3, t.Is);
    maxErr = std::max(maxErr, RampShadingError(ramp, ri, cam, ph, { t }, ramp.N));
  }
  ReportMax("ShadedCameraLight", maxErr, 1e-9);
}

// Where the gradient is 0 (a constant field: every central difference vanishes) there is no
// normal: N.L = N.H = 0 and only the ambient term is left, c' = ka c (VTK 9.1's ray caster: a
// zero normal, no diffuse term, pow(0, p) = 0 specular).
TEST(ReferenceIntegrator, ShadedZeroGradient)
{
  ShadedRamp ramp(true);
  const std::vector<TestLight> lights = RampLights(1.0);
  auto lc = MakeLights(lights);
  double maxErr = 0.0;
  for (bool linear : { true, false })
  {
    Phong ph;
    auto prop = ramp.Property(ph);
    prop->SetInterpolationType(linear ? VTK_LINEAR_INTERPOLATION : VTK_NEAREST_INTERPOLATION);
    auto cam = ramp.Camera(false);
    auto ri = ramp.Integrator(prop, cam);
    ri->SetLights(lc);
    ASSERT_EQ(ri->Render(), 1);
    const double zero[3] = { 0.0, 0.0, 0.0 };
    maxErr = std::max(maxErr, RampShadingError(ramp, ri, cam, ph, lights, zero));
  }
  ReportMax("ShadedZeroGradient", maxErr, 1e-9);
}

// Isosurfaces are lit where they are crossed: the ramp's plane x = v has the colour c(v)
// shaded with N, opacity alpha(v).
TEST(ReferenceIntegrator, ShadedIsosurfaceRamp)
{
  ShadedRamp ramp;
  Phong ph;
  const std::vector<TestLight> lights = RampLights(1.0);
  auto lc = MakeLights(lights);
  auto prop = ramp.Property(ph);
  prop->GetIsoSurfaceValues()->SetValue(0, 0.45);
  auto cam = ramp.Camera(false);
  auto ri = ramp.Integrator(prop, cam);
  ri->SetLights(lc);
  ri->SetBlendMode(vtkVolumeMapper::ISOSURFACE_BLEND);
  ASSERT_EQ(ri->Render(), 1);
  int hits = 0;
  const double maxErr = ramp.Error(ri->GetOutput(), cam,
    [&](const Ray& r, double tin, double tout, double e[4])
    {
      // x (model) along the chord, from the model-space ray.
      const Ray m = ramp.ModelRay(r);
      const double xa = m.O[0] + tin * m.D[0], xb = m.O[0] + tout * m.D[0];
      if (std::fabs(xa - 0.45) < 1e-9 || std::fabs(xb - 0.45) < 1e-9)
      {
        return false;
      }
      if (std::min(xa, xb) < 0.45 && 0.45 < std::max(xa, xb))
      {
        const double v[3] = { -r.D[0], -r.D[1], -r.D[2] };
        const double t = (0.45 - m.O[0]) / m.D[0];
        const double x[3] = { r.O[0] + t * r.D[0], r.O[1] + t * r.D[1], r.O[2] + t * r.D[2] };
        double cs[3];
        ExpectedShade(ph, lights, ramp.N, v, x, ramp.C, cs);
        Premultiply(cs, ramp.Alpha, e);
        ++hits;
      }
      return true;
    });
  ReportMax("ShadedIsosurfaceRamp", maxErr, 1e-9);
  EXPECT_GT(hits, 150);
}

// A positional spot light (attenuation, cone, exponent) inside the ramp's x range, so that N.L
// changes sign inside the volume and the cone's edge crosses it: the colour varies along each
// ray, I = int c'(x(t)) mu exp(-mu (t - tin)) dt, computed here by 24-point Gauss-Legendre on
// 256 pieces between the kinks (N.L = 0 at x = the light's x; the cone's edge by bisection).
TEST(ReferenceIntegrator, ShadedPositionalLight)
{
  ShadedRamp ramp;
  Phong ph;
  ph.Power = 6.0;
  TestLight spot;
  spot.Kind = 2;
  double pos[4] = { 0.4, 1.6, 0.7, 1.0 }; // model coordinates, above the volume
  ramp.Matrix->MultiplyPoint(pos, pos);
  std::copy(pos, pos + 3, spot.Pos);
  double aim[4] = { 0.5, -1.0, -0.05, 0.0 };
  ramp.Matrix->MultiplyPoint(aim, aim);
  std::copy(aim, aim + 3, spot.Spot);
  Normalize(spot.Spot);
  spot.Att[0] = 1.0;
  spot.Att[1] = 0.3;
  spot.Att[2] = 0.2;
  spot.ConeCos = std::cos(25.0 * Pi / 180.0);
  spot.Exponent = 2.0;
  const double id[3] = { 1.0, 0.8, 0.6 }, is[3] = { 0.5, 0.6, 0.9 };
  std::copy(id, id + 3, spot.Id);
  std::copy(is, is + 3, spot.Is);
  const std::vector<TestLight> lights = { spot };
  auto prop = ramp.Property(ph);
  auto cam = ramp.Camera(false);
  auto ri = ramp.Integrator(prop, cam);
  ri->SetLights(MakeLights(lights));
  ASSERT_EQ(ri->Render(), 1);
  vtkNew<vtkMatrix4x4> inv;
  vtkMatrix4x4::Invert(ramp.Matrix, inv);
  double xl[4] = { pos[0], pos[1], pos[2], 1.0 };
  inv->MultiplyPoint(xl, xl); // the light in model coordinates: N.L = 0 where x = xl[0]
  const double mu = -std::log1p(-ramp.Alpha) / ramp.Unit;
  // 24-point Gauss-Legendre on [0, 1].
  std::vector<double> gx, gw;
  for (int i = 0; i < 24; ++i)
  {
    double x = std::cos(Pi * (i + 0.75) / 24.5), dp = 1.0;
    for (int it = 0; it < 100; ++it)
    {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= 24; ++k)
      {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = 24 * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-16)
      {
        break;
      }
    }
    gx.push_back(0.5 * (1.0 - x));
    gw.push_back(1.0 / ((1.0 - x * x) * dp * dp));
  }
  int lit = 0;
  const double maxErr = ramp.Error(ri->GetOutput(), cam,
    [&](const Ray& r, double tin, double tout, double e[4])
    {
      const double v[3] = { -r.D[0], -r.D[1], -r.D[2] };
      auto at = [&](double t, double x[3])
      {
        for (int k = 0; k < 3; ++k)
        {
          x[k] = r.O[k] + t * r.D[k];
        }
      };
      auto coneEdge = [&](double t)
      {
        double x[3], L[3], a;
        at(t, x);
        TestLight open = spot;
        open.ConeCos = -2.0;
        TestLightAt(open, x, v, L, a);
        return -(L[0] * spot.Spot[0] + L[1] * spot.Spot[1] + L[2] * spot.Spot[2]) - spot.ConeCos;
      };
      std::vector<double> cuts = { tin, tout };
      const Ray model = ramp.ModelRay(r);
      const double tl = (xl[0] - model.O[0]) / model.D[0];
      if (tl > tin && tl < tout)
      {
        cuts.push_back(tl);
      }
      const int scan = 2000;
      for (int s = 0; s < scan; ++s)
      {
        double a = tin + (tout - tin) * s / scan, b = tin + (tout - tin) * (s + 1) / scan;
        const bool negA = coneEdge(a) < 0.0;
        if (negA == (coneEdge(b) < 0.0))
        {
          continue;
        }
        for (int it = 0; it < 200 && b - a > 1e-15; ++it)
        {
          const double m = 0.5 * (a + b);
          ((coneEdge(m) < 0.0) == negA ? a : b) = m;
        }
        cuts.push_back(0.5 * (a + b));
      }
      std::sort(cuts.begin(), cuts.end());
      for (size_t q = 0; q + 1 < cuts.size(); ++q)
      {
        const int pieces = 256;
        for (int p = 0; p < pieces; ++p)
        {
          const double a = cuts[q] + (cuts[q + 1] - cuts[q]) * p / pieces;
          const double b = cuts[q] + (cuts[q + 1] - cuts[q]) * (p + 1) / pieces;
          for (size_t g = 0; g < gx.size(); ++g)
          {
            const double t = a + (b - a) * gx[g];
            double x[3], cs[3];
            at(t, x);
            ExpectedShade(ph, lights, ramp.N, v, x, ramp.C, cs);
            const double f = (b - a) * gw[g] * mu * std::exp(-mu * (t - tin));
            for (int k = 0; k < 3; ++k)
            {
              e[k] += f * cs[k];
            }
          }
        }
      }
      e[3] = -std::expm1(-mu * (tout - tin));
      lit += e[0] > 1.2 * ph.Ka * ramp.C[0] * e[3] ? 1 : 0;
      return true;
    });
  Report("ShadedPositionalLight", maxErr);
  EXPECT_GT(lit, 100);
  EXPECT_LT(lit, ramp.W * ramp.H / 2); // the cone's edge is in the picture
  EXPECT_LE(maxErr, 1e-7);
}

// Step halving with shading (headlight, directional and positional lights): the automatic
// step and half of it agree to 1e-6, trilinear and nearest; a one-voxel GradientStep (the
// slice mapper's) moves the picture, a bad one is an error.
TEST(ReferenceIntegrator, StepHalvingShadedWavelet)
{
  const int half = 8;
  auto img = Wavelet(half);
  auto cam = WaveletCamera(half);
  std::vector<TestLight> lights = RampLights(1.0);
  TestLight spot;
  spot.Kind = 2;
  const double pos[3] = { 3.0, 12.0, 6.0 };
  std::copy(pos, pos + 3, spot.Pos);
  const double aim[3] = { -0.2, -1.0, -0.5 };
  std::copy(aim, aim + 3, spot.Spot);
  Normalize(spot.Spot);
  spot.Att[1] = 0.02;
  spot.ConeCos = std::cos(35.0 * Pi / 180.0);
  lights.push_back(spot);
  auto lc = MakeLights(lights);
  double maxDiff = 0.0;
  for (bool linear : { true, false })
  {
    auto prop = WaveletProperty(linear);
    prop->ShadeOn();
    prop->SetAmbient(0.2);
    prop->SetDiffuse(0.7);
    prop->SetSpecular(0.3);
    prop->SetSpecularPower(10.0);
    auto ri = MakeIntegrator(prop, cam, 48, 48);
    ri->SetInputData(img);
    ri->SetLights(lc);
    ASSERT_EQ(ri->Render(), 1);
    auto full = Snapshot(ri);
    ri->SetStepSize(0.5 * ri->GetLastStepSize());
    ASSERT_EQ(ri->Render(), 1);
    maxDiff = std::max(maxDiff, MaxAbsDiff(full, ri->GetOutput()));
    std::cout << (linear ? "trilinear" : "nearest") << ": step halving moves "
              << MaxAbsDiff(full, ri->GetOutput()) << "\n";
    if (linear)
    {
      ri->SetStepSize(0.0);
      ri->SetGradientStep(1.0);
      ASSERT_EQ(ri->Render(), 1);
      const double moved = MaxAbsDiff(full, ri->GetOutput());
      std::cout << "one-voxel central differences against VTK's 17/16: max " << moved << "\n";
      EXPECT_GT(moved, 1e-4);
      lamina_test::ErrorObserver obs(ri);
      ri->SetGradientStep(-1.0);
      EXPECT_EQ(ri->Render(), 0);
      EXPECT_NE(obs.Message.find("GradientStep"), std::string::npos) << obs.Message;
    }
    // Not black, not unshaded.
    prop->ShadeOff();
    ri->SetGradientStep(0.0);
    ASSERT_EQ(ri->Render(), 1);
    EXPECT_GT(MaxAbsDiff(full, ri->GetOutput()), 1e-2);
  }
  ReportMax("StepHalvingShadedWavelet", maxDiff, 1e-6);
}

// Shade is ignored where VTK does not shade (MIP: the same picture, bit for bit), and an error
// where this class cannot shade (an implicit field, several components).
TEST(ReferenceIntegrator, ShadedUnsupported)
{
  const int half = 4;
  auto img = Wavelet(half);
  auto prop = WaveletProperty(true);
  auto cam = WaveletCamera(half);
  auto ri = MakeIntegrator(prop, cam, 16, 16, img);
  ri->SetBlendMode(vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND);
  ASSERT_EQ(ri->Render(), 1);
  auto unshaded = Snapshot(ri);
  prop->ShadeOn();
  ASSERT_EQ(ri->Render(), 1);
  EXPECT_EQ(MaxAbsDiff(unshaded, ri->GetOutput()), 0.0);
  ri->SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);
  lamina_test::ErrorObserver obs(ri);
  vtkNew<vtkSphere> sphere;
  const double box[6] = { -1, 1, -1, 1, -1, 1 };
  ri->SetImplicitField(sphere, box);
  EXPECT_EQ(ri->Render(), 0);
  EXPECT_NE(obs.Message.find("ImplicitField"), std::string::npos) << obs.Message;
  const int dims[3] = { 4, 4, 4 };
  const double sp[3] = { 1, 1, 1 }, org[3] = { 0, 0, 0 };
  vtkNew<vtkFloatArray> a;
  ri->SetInputData(
    MakeMultiImage(dims, sp, org, 2, a, [](int c, double x, double, double) { return c + x; }));
  EXPECT_EQ(ri->Render(), 0);
  EXPECT_NE(obs.Message.find("multi-component"), std::string::npos) << obs.Message;
}

TEST(ReferenceIntegrator, PrintSelf)
{
  auto ri = vtkSmartPointer<vtkVolumeReferenceIntegrator>::New();
  std::ostringstream os;
  ri->Print(os);
  for (const char* key : { "Input", "ScalarMode", "ImplicitField", "ImplicitFieldBounds",
         "VolumeProperty", "VolumeMatrix", "Camera", "ImageSize", "BlendMode", "StepSize",
         "LastStepSize", "AverageIPScalarRange", "ScalarRange", "NumberOfSamples", "Output",
         "Lights", "TwoSidedLighting", "GradientStep" })
  {
    EXPECT_NE(os.str().find(key), std::string::npos) << key;
  }
}
