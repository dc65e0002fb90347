// Unit tests of vtkAxisAlignedSliceGeometry: the quads of axis-aligned 2D-texture slicing.
// Expectations are computed here independently of the class, from the documented rules:
// - the stack normal of axis a is c_{a+1} x c_{a+2} (c: the matrix's columns), sign(det) times;
// - quad counts: point data floor((N-1) S) + 1, cell data max(1, floor(N S)), evaluated here in
//   integer arithmetic for rational S;
// - "CCW seen from the camera" is checked where it matters, in normalized device coordinates
//   through the camera's own projection matrix;
// - back to front: the depth along the direction of projection (parallel) or the distance from
//   the eye to the quad's plane on each side of the eye (perspective) decreases.
#include "vtkAxisAlignedSliceGeometry.h"

#include "LaminaTestUtilities.h"
#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkSmartPointer.h"

#include "LaminaTestGeometry.h"
#include "LaminaTestSliceGeometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using namespace lamina_test; // Vec3, Mat4 and their algebra

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kPi = std::acos(-1.0);
constexpr double kRelative = 1e-12;

Vec3 Column(const Mat4& m, int a)
{
  return { m[a], m[4 + a], m[8 + a] };
}
double Determinant(const Mat4& m)
{
  return Dot(Column(m, 0), Cross(Column(m, 1), Column(m, 2)));
}
// The unit world normal of stack a, towards increasing index: sign(det) (c_{a+1} x c_{a+2}).
Vec3 StackNormal(const Mat4& m, int a)
{
  const Vec3 n = Unit(Cross(Column(m, (a + 1) % 3), Column(m, (a + 2) % 3)));
  return Determinant(m) < 0 ? Scale(n, -1.0) : n;
}
// Box coordinates of a world point.
Vec3 ToBox(const Mat4& m, const Vec3& x)
{
  vtkNew<vtkMatrix4x4> inverse;
  inverse->DeepCopy(m.data());
  inverse->Invert();
  double in[4] = { x[0], x[1], x[2], 1.0 }, out[4];
  inverse->MultiplyPoint(in, out);
  return { out[0], out[1], out[2] };
}

void InPlane(int a, int& u, int& v)
{
  u = a == 0 ? 1 : 0;
  v = a == 2 ? 1 : 2;
}

// A camera at `position` looking at `focal` (view up chosen away from the view direction).
vtkSmartPointer<vtkCamera> MakeCamera(
  const Vec3& position, const Vec3& focal, bool parallel, double nearDistance = 0.01)
{
  auto camera = vtkSmartPointer<vtkCamera>::New();
  camera->SetPosition(position.data());
  camera->SetFocalPoint(focal.data());
  const Vec3 d = Unit(Sub(focal, position));
  const Vec3 up = std::fabs(d[2]) < 0.9 ? Vec3{ 0, 0, 1 } : Vec3{ 0, 1, 0 };
  camera->SetViewUp(up.data());
  camera->SetClippingRange(nearDistance, 1e7);
  camera->SetParallelProjection(parallel);
  return camera;
}

// A camera at distance `distance` from `centre`, looking along `direction`.
vtkSmartPointer<vtkCamera> LookAlong(
  const Vec3& centre, const Vec3& direction, bool parallel, double distance = 100.0)
{
  return MakeCamera(
    Sub(centre, Scale(Unit(direction), distance)), centre, parallel, 1e-4 * distance);
}

// The scene the checks compare against.
struct Scene
{
  int Dims[3] = { 2, 2, 2 };
  bool Cell = false;
  Mat4 Matrix = Identity();
  double S = 1.0;
  int Interpolation = VTK_LINEAR_INTERPOLATION;
  bool Crop = false;
  double CropBox[6] = { 0, 1, 0, 1, 0, 1 };
  std::vector<std::pair<Vec3, Vec3>> Planes; // clipping planes: origin, normal (kept side)
  double Relative = kRelative;

  double Width(int a) const { return this->Cell ? this->Dims[a] : this->Dims[a] - 1.0; }
  double Offset() const { return this->Cell ? 0.5 : 0.0; }
  Vec3 Centre() const
  {
    return ::Apply(
      this->Matrix, { 0.5 * this->Width(0), 0.5 * this->Width(1), 0.5 * this->Width(2) });
  }
  double Size() const
  {
    double s = 0;
    for (int a = 0; a < 3; ++a)
    {
      s += Norm(Column(this->Matrix, a)) * std::max(1.0, this->Width(a));
    }
    return s;
  }
  void Effective(double lo[3], double hi[3]) const
  {
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = 0;
      hi[a] = this->Width(a);
      if (this->Crop)
      {
        lo[a] = std::max(lo[a], this->CropBox[2 * a]);
        hi[a] = std::min(hi[a], this->CropBox[2 * a + 1]);
      }
    }
  }
  vtkSmartPointer<vtkPlaneCollection> PlaneCollection() const
  {
    auto planes = vtkSmartPointer<vtkPlaneCollection>::New();
    for (const auto& p : this->Planes)
    {
      vtkNew<vtkPlane> plane;
      plane->SetOrigin(p.first.data());
      plane->SetNormal(p.second.data());
      planes->AddItem(plane);
    }
    return planes;
  }
  void Apply(vtkAxisAlignedSliceGeometry* g) const
  {
    g->SetDimensions(this->Dims[0], this->Dims[1], this->Dims[2]);
    g->SetCellData(this->Cell);
    g->SetBoxToWorldMatrix(ToVTK(this->Matrix));
    g->SetSlicesPerVoxel(this->S);
    g->SetInterpolationType(this->Interpolation);
    g->SetCropping(this->Crop);
    g->SetCroppingBox(this->CropBox);
    g->SetClippingPlanes(this->Planes.empty() ? nullptr : this->PlaneCollection().GetPointer());
  }
};

// A scene of nx x ny x nz points and s slices a voxel, the rest as default.
Scene Grid(int nx, int ny, int nz, double s = 1.0)
{
  Scene scene;
  scene.Dims[0] = nx;
  scene.Dims[1] = ny;
  scene.Dims[2] = nz;
  scene.S = s;
  return scene;
}

// Quad counts from N and S = p / q, in integer arithmetic.
long long PointCount(long long n, long long p, long long q)
{
  return (n - 1) * p / q + 1;
}
long long CellCount(long long n, long long p, long long q)
{
  return std::max(1LL, n * p / q);
}

// One quad of the output, copied.
struct QuadData
{
  QuadData(vtkAxisAlignedSliceGeometry* g, int i)
    : T(g->GetQuadPosition(i))
    , M(g->GetQuadLatticeIndex(i))
    , P0(g->GetQuadPlane0(i))
    , P1(g->GetQuadPlane1(i))
    , W(g->GetQuadPlaneWeight(i))
  {
    AppendVertices(g->GetPositions(), g->GetTextureCoordinates(), g->GetQuadVertexOffset(i),
      g->GetQuadNumberOfVertices(i), this->X, this->Tex);
  }
  double T = 0;
  long long M = 0;
  int P0 = 0, P1 = 0;
  double W = 0;
  std::vector<Vec3> X;
  std::vector<Vec3> Tex;
};

std::vector<QuadData> Quads(vtkAxisAlignedSliceGeometry* g)
{
  return CopyPolygons<QuadData>(g, g->GetNumberOfQuads());
}

// World positions to normalized device coordinates through the camera.
std::vector<std::array<double, 2>> ToNDC(vtkCamera* camera, const std::vector<Vec3>& x)
{
  vtkMatrix4x4* p = camera->GetCompositeProjectionTransformMatrix(1.0, -1.0, 1.0);
  std::vector<std::array<double, 2>> out;
  for (const Vec3& v : x)
  {
    double in[4] = { v[0], v[1], v[2], 1.0 }, clip[4];
    p->MultiplyPoint(in, clip);
    EXPECT_GT(clip[3], 0.0) << "vertex behind the eye";
    out.push_back({ clip[0] / clip[3], clip[1] / clip[3] });
  }
  return out;
}

double SignedAreaNDC(const std::vector<std::array<double, 2>>& p)
{
  double twice = 0;
  for (size_t i = 0; i < p.size(); ++i)
  {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    twice += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * twice;
}

// The documented nearest-plane rule: round, ties towards the centre (the lower at the centre).
int NearestPlane(double tc, double centre)
{
  const double f = std::floor(tc);
  if (tc - f < 0.5)
  {
    return static_cast<int>(f);
  }
  if (tc - f > 0.5)
  {
    return static_cast<int>(f) + 1;
  }
  return static_cast<int>(tc < centre ? f + 1 : f);
}

// The eye's plane coordinate along `axis`.
double EyePlaneCoordinate(const Scene& scene, vtkCamera* camera, int axis)
{
  double e[3];
  camera->GetPosition(e);
  return ToBox(scene.Matrix, { e[0], e[1], e[2] })[axis] - scene.Offset();
}

// How the output lists its quads.
PolygonLayout Layout(vtkAxisAlignedSliceGeometry* g)
{
  return { g->GetNumberOfQuads(), [g](int i) { return g->GetQuadVertexOffset(i); },
    [g](int i) { return g->GetQuadNumberOfVertices(i); } };
}

// Every documented property of an output, checked vertex by vertex.
void CheckQuads(vtkAxisAlignedSliceGeometry* g, const Scene& scene, vtkCamera* camera)
{
  const int a = g->GetSlicingAxis();
  ASSERT_GE(a, 0);
  int u, v;
  InPlane(a, u, v);
  double lo[3], hi[3];
  scene.Effective(lo, hi);
  const double size = scene.Size();
  const double rel = scene.Relative;
  const int n = scene.Dims[a];
  const double centre = 0.5 * (n - 1.0);
  double dopArray[3], eyeArray[3];
  camera->GetDirectionOfProjection(dopArray);
  camera->GetPosition(eyeArray);
  const Vec3 dop = { dopArray[0], dopArray[1], dopArray[2] };
  const Vec3 eye = { eyeArray[0], eyeArray[1], eyeArray[2] };
  const double nearDistance = camera->GetClippingRange()[0];
  const bool parallel = camera->GetParallelProjection() != 0;
  const Vec3 normal = StackNormal(scene.Matrix, a);
  const double tEye = EyePlaneCoordinate(scene, camera, a);
  const std::vector<QuadData> quads = Quads(g);
  ASSERT_NO_FATAL_FAILURE(CheckPolygonLayout(g, Layout(g), quads, &QuadData::X, "quad"));

  bool seenAbove = false;
  for (size_t i = 0; i < quads.size(); ++i)
  {
    const QuadData& q = quads[i];

    // On the lattice, and the plane attributes by the documented rules.
    EXPECT_EQ(q.T, g->GetQuadPosition(static_cast<int>(i)));
    const double tc = std::min(std::max(q.T, 0.0), n - 1.0);
    if (scene.Interpolation == VTK_LINEAR_INTERPOLATION)
    {
      EXPECT_EQ(q.P0, static_cast<int>(std::floor(tc))) << "quad " << i << " t " << q.T;
      EXPECT_EQ(q.P1, std::min(q.P0 + 1, n - 1)) << "quad " << i;
      EXPECT_EQ(q.W, tc - std::floor(tc)) << "quad " << i;
    }
    else
    {
      EXPECT_EQ(q.P0, NearestPlane(tc, centre)) << "quad " << i << " t " << q.T;
      EXPECT_EQ(q.P1, q.P0);
      EXPECT_EQ(q.W, 0.0);
    }
    EXPECT_GE(q.P0, 0);
    EXPECT_LE(q.P1, n - 1);
    EXPECT_GE(q.W, 0.0);
    EXPECT_LT(q.W, 1.0);

    // Back to front.
    if (parallel)
    {
      if (i > 0)
      {
        // Depth along dop of the quads' planes grows with t as (t - t_e) n.dop.
        const double d0 = (quads[i - 1].T - tEye) * Dot(normal, dop);
        const double d1 = (q.T - tEye) * Dot(normal, dop);
        EXPECT_LT(d1, d0) << "quad " << i << " not back to front";
      }
    }
    else
    {
      const bool above = q.T > tEye;
      if (above)
      {
        seenAbove = true;
      }
      EXPECT_FALSE(seenAbove && !above) << "quad " << i << ": below the eye after one above it";
      if (i > 0 && (quads[i - 1].T > tEye) == above)
      {
        EXPECT_LT(std::fabs(q.T - tEye), std::fabs(quads[i - 1].T - tEye))
          << "quad " << i << " not back to front";
      }
    }

    // Vertices: texture coordinates back to world, in the plane, inside the (cropped) box, on
    // its boundary or on a cutting plane, in front of the near plane.
    bool cut = false;
    for (size_t k = 0; k < q.X.size(); ++k)
    {
      const Vec3& x = q.X[k];
      const Vec3& tex = q.Tex[k];
      const double scale = size + Norm(x);
      Vec3 p;
      const int order[3] = { u, v, a };
      for (int c = 0; c < 3; ++c)
      {
        const int axis = order[c];
        if (scene.Width(axis) > 0)
        {
          p[axis] = tex[c] * scene.Width(axis);
        }
        else
        {
          EXPECT_EQ(tex[c], 0.5);
          p[axis] = 0.0;
        }
      }
      EXPECT_LE(Norm(Sub(Apply(scene.Matrix, p), x)), rel * scale)
        << "quad " << i << " vertex " << k << ": texture coordinates do not map to it";
      EXPECT_NEAR(p[a], q.T + scene.Offset(), 1e-12 * std::max(1.0, scene.Width(a)))
        << "quad " << i << " vertex " << k << " off its plane";
      bool onBoundary[2] = { false, false };
      for (int c = 0; c < 2; ++c)
      {
        const int axis = c == 0 ? u : v;
        const double tol = 1e-12 * std::max(1.0, scene.Width(axis));
        EXPECT_GE(p[axis], lo[axis] - tol) << "quad " << i << " vertex " << k << " outside";
        EXPECT_LE(p[axis], hi[axis] + tol) << "quad " << i << " vertex " << k << " outside";
        onBoundary[c] =
          std::fabs(p[axis] - lo[axis]) <= tol || std::fabs(p[axis] - hi[axis]) <= tol;
      }
      const double nearSide = Dot(Sub(x, eye), dop) - nearDistance;
      EXPECT_GE(nearSide, -rel * (scale + Norm(eye)))
        << "quad " << i << " vertex " << k << " in front of the near plane";
      bool onPlane = std::fabs(nearSide) <= rel * (scale + Norm(eye));
      for (const auto& h : scene.Planes)
      {
        const double d = Dot(Sub(x, h.first), Unit(h.second));
        EXPECT_GE(d, -rel * (scale + Norm(h.first))) << "quad " << i << " vertex " << k;
        onPlane = onPlane || std::fabs(d) <= rel * (scale + Norm(h.first));
      }
      EXPECT_TRUE(onBoundary[0] || onBoundary[1] || onPlane)
        << "quad " << i << " vertex " << k << " neither on the box boundary nor on a plane";
      cut = cut || onPlane || !(onBoundary[0] && onBoundary[1]);
    }
    if (!cut)
    {
      EXPECT_EQ(q.X.size(), 4u) << "quad " << i << ": an uncut quad has its 4 corners";
    }

    // Counter-clockwise and strictly convex seen from the camera.
    const auto ndc = ToNDC(camera, q.X);
    EXPECT_GT(SignedAreaNDC(ndc), 0.0) << "quad " << i << " wound clockwise on screen";
    const size_t m = ndc.size();
    for (size_t k = 0; k < m; ++k)
    {
      const auto& p0 = ndc[(k + m - 1) % m];
      const auto& p1 = ndc[k];
      const auto& p2 = ndc[(k + 1) % m];
      const double turn = (p1[0] - p0[0]) * (p2[1] - p1[1]) - (p1[1] - p0[1]) * (p2[0] - p1[0]);
      EXPECT_GT(turn, 0.0) << "quad " << i << " vertex " << k << ": not a convex CCW turn";
    }
  }
}

using lamina_test::ErrorObserver;

// A geometry for `scene` seen by `camera`, not updated yet.
vtkSmartPointer<vtkAxisAlignedSliceGeometry> Prepare(const Scene& scene, vtkCamera* camera)
{
  auto g = vtkSmartPointer<vtkAxisAlignedSliceGeometry>::New();
  scene.Apply(g);
  g->SetCamera(camera);
  return g;
}

// The same, updated.
vtkSmartPointer<vtkAxisAlignedSliceGeometry> Make(const Scene& scene, vtkCamera* camera)
{
  auto g = Prepare(scene, camera);
  EXPECT_TRUE(g->Update());
  return g;
}

const Vec3 kAxis[3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };

Mat4 Oblique()
{
  return Multiply(
    Translation({ 3, -7, 11 }), Multiply(Rotation({ 1, 2, 3 }, 0.7), Diagonal(0.5, 2.0, 3.0)));
}
}

//------------------------------------------------------------------------------
// 1. Views along +-i, +-j, +-k, parallel and perspective: that axis is the major axis with
// cosine 1, the others 0; the second is the lowest other axis (a tie at 0); no blend.
TEST(AxisAlignedSliceGeometry, MajorAxisAlongIndexAxes)
{
  Scene scene = Grid(5, 6, 7);
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    for (int a = 0; a < 3; ++a)
    {
      for (double sign : { 1.0, -1.0 })
      {
        auto camera = LookAlong(scene.Centre(), Scale(kAxis[a], sign), parallel != 0);
        auto g = Make(scene, camera);
        EXPECT_EQ(g->GetMajorAxis(), a) << "axis " << a << " sign " << sign;
        EXPECT_EQ(g->GetSlicingAxis(), a);
        EXPECT_EQ(g->GetSecondAxis(), a == 0 ? 1 : 0);
        EXPECT_EQ(g->GetBlendWeight(), 0.0);
        EXPECT_EQ(g->GetRequiredStacks(), 1 << a);
        EXPECT_TRUE(g->IsStackRequired(a));
        for (int b = 0; b < 3; ++b)
        {
          EXPECT_NEAR(g->GetAxisCosine(b), b == a ? 1.0 : 0.0, 1e-15);
        }
        EXPECT_EQ(g->GetNumberOfQuads(), scene.Dims[a]);
        CheckQuads(g, scene, camera);
      }
    }
  }
}

//------------------------------------------------------------------------------
// 2. Rotated, anisotropic and sheared matrices: the axis whose world stack normal is most
// parallel to the view wins, not the index axis with the largest raw component.
TEST(AxisAlignedSliceGeometry, MajorAxisRotatedAnisotropicSheared)
{
  // (a) The volume turned 90 degrees about z: index axis 0 runs along world y, axis 1 along -x.
  {
    Scene scene = Grid(9, 9, 9);
    scene.Matrix = Rotation({ 0, 0, 1 }, 0.5 * kPi);
    auto alongY = LookAlong(scene.Centre(), { 0, 1, 0 }, true);
    EXPECT_EQ(Make(scene, alongY)->GetMajorAxis(), 0);
    auto alongX = LookAlong(scene.Centre(), { 1, 0, 0 }, true);
    EXPECT_EQ(Make(scene, alongX)->GetMajorAxis(), 1);
  }
  // (b) Spacing 1, 1, 10; a view 30 degrees from world z: the z stack (cos 0.866) beats x (cos
  // 0.5), although the view direction in index space, M^-1 d = (0.5, 0, 0.0866), is largest
  // along i.
  {
    Scene scene;
    scene.Dims[0] = scene.Dims[1] = 64;
    scene.Dims[2] = 8;
    scene.Matrix = Diagonal(1, 1, 10);
    const Vec3 d = { std::sin(kPi / 6), 0, std::cos(kPi / 6) };
    const Vec3 index = { d[0] / 1, d[1] / 1, d[2] / 10 };
    ASSERT_GT(std::fabs(index[0]), std::fabs(index[2])); // the trap
    for (int parallel = 0; parallel < 2; ++parallel)
    {
      auto camera = LookAlong(scene.Centre(), d, parallel != 0);
      auto g = Make(scene, camera);
      EXPECT_EQ(g->GetMajorAxis(), 2);
      EXPECT_NEAR(g->GetAxisCosine(2), std::cos(kPi / 6), 1e-14);
      EXPECT_NEAR(g->GetAxisCosine(0), 0.5, 1e-14);
      CheckQuads(g, scene, camera);
    }
  }
  // (c) Rotated and anisotropic, 200 random views: the cosines are |n_a . d| with the normals
  // computed here, and the major axis is their argmax.
  {
    Scene scene = Grid(7, 9, 5);
    scene.Matrix = Oblique();
    std::mt19937 random(7);
    std::normal_distribution<double> gauss;
    for (int trial = 0; trial < 200; ++trial)
    {
      const Vec3 d = Unit({ gauss(random), gauss(random), gauss(random) });
      auto camera = LookAlong(scene.Centre(), d, true);
      auto g = Make(scene, camera);
      double cosine[3];
      for (int a = 0; a < 3; ++a)
      {
        cosine[a] = std::fabs(Dot(StackNormal(scene.Matrix, a), d));
        EXPECT_NEAR(g->GetAxisCosine(a), cosine[a], 1e-13);
      }
      const int expected = static_cast<int>(std::max_element(cosine, cosine + 3) - cosine);
      std::vector<double> sorted(cosine, cosine + 3);
      std::sort(sorted.begin(), sorted.end());
      if (sorted[2] - sorted[1] > 1e-6)
      {
        EXPECT_EQ(g->GetMajorAxis(), expected) << "trial " << trial;
      }
    }
  }
  // (d) Sheared: the third column leans along x. Stack 0's quads are the planes i = const, whose
  // normal is c1 x c2 = (1, 0, -2)/sqrt 5, not the column c0 = x; the quads lie in those planes.
  {
    Scene scene = Grid(6, 6, 6);
    scene.Matrix = { 1, 0, 2, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
    auto camera = LookAlong(scene.Centre(), { 1, 0, -2 }, true);
    auto g = Make(scene, camera);
    EXPECT_EQ(g->GetMajorAxis(), 0);
    EXPECT_NEAR(g->GetAxisCosine(0), 1.0, 1e-15);
    double n[3];
    g->GetStackNormal(0, n);
    const Vec3 expected = Unit({ 1, 0, -2 });
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(n[c], expected[c], 1e-15);
    }
    for (const QuadData& q : Quads(g))
    {
      const Vec3 e1 = Sub(q.X[1], q.X[0]), e2 = Sub(q.X[2], q.X[1]);
      const Vec3 faceNormal = Unit(Cross(e1, e2));
      EXPECT_NEAR(std::fabs(Dot(faceNormal, expected)), 1.0, 1e-14);
    }
    CheckQuads(g, scene, camera);
  }
  // (e) Perspective: the eye far along +x beside the box looking down -z. The direction from the
  // eye to the centre, mostly -x, picks axis 0; a parallel camera there picks z.
  {
    Scene scene = Grid(11, 11, 11);
    const Vec3 eye = { 105, 5, 15 };
    auto perspective = MakeCamera(eye, { 105, 5, 0 }, false);
    auto g = Make(scene, perspective);
    EXPECT_EQ(g->GetMajorAxis(), 0);
    const Vec3 v = Unit(Sub({ 5, 5, 5 }, eye));
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(g->GetSelectionDirection()[c], v[c], 1e-15);
      EXPECT_NEAR(g->GetAxisCosine(c), std::fabs(v[c]), 1e-15);
    }
    auto parallel = MakeCamera(eye, { 105, 5, 0 }, true);
    EXPECT_EQ(Make(scene, parallel)->GetMajorAxis(), 2);
  }
  // (f) Perspective with the eye inside the bounding sphere (D = 3 < R = 5 sqrt 3), off-centre
  // along x and looking along +z: the documented blend (C - e)/R + (1 - D/R) dop picks z, where
  // the bare direction to the centre would pick x.
  {
    Scene scene = Grid(11, 11, 11);
    auto camera = MakeCamera({ 8, 5, 5 }, { 8, 5, 6 }, false, 0.1);
    auto g = Make(scene, camera);
    const double r = 5 * std::sqrt(3.0);
    const Vec3 v = Unit({ -3 / r, 0, 1 - 3 / r });
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(g->GetSelectionDirection()[c], v[c], 1e-15);
    }
    EXPECT_EQ(g->GetMajorAxis(), 2);
    CheckQuads(g, scene, camera);
  }
}

//------------------------------------------------------------------------------
// 3. Exact diagonals pick the lowest tied axis; 1000 perturbations by up to 1e-12 never change
// the major or the second axis, with the identity and with a rotated matrix.
TEST(AxisAlignedSliceGeometry, TieStability)
{
  Scene scene = Grid(9, 9, 9);
  struct Diagonal
  {
    Vec3 Direction;
    int Major, Second;
  };
  const Diagonal diagonals[] = { { { 1, 1, 0 }, 0, 1 }, { { 1, 0, 1 }, 0, 2 },
    { { 0, 1, 1 }, 1, 2 }, { { 1, 1, 1 }, 0, 1 }, { { -1, 1, 0 }, 0, 1 }, { { 1, -1, -1 }, 0, 1 },
    { { 0, -1, 1 }, 1, 2 }, { { -1, -1, -1 }, 0, 1 } };
  std::mt19937 random(11);
  std::uniform_real_distribution<double> jitter(-1e-12, 1e-12);
  for (const Mat4& matrix : { Identity(), Rotation({ 0.3, -1, 0.2 }, 1.1) })
  {
    scene.Matrix = matrix;
    for (const Diagonal& diagonal : diagonals)
    {
      // The diagonal of the index axes, in world.
      const Vec3 d = Sub(Apply(matrix, diagonal.Direction), Apply(matrix, { 0, 0, 0 }));
      for (int parallel = 0; parallel < 2; ++parallel)
      {
        vtkNew<vtkAxisAlignedSliceGeometry> g;
        scene.Apply(g);
        for (int trial = 0; trial <= 1000; ++trial)
        {
          Vec3 jittered = d;
          Vec3 centre = scene.Centre();
          if (trial > 0)
          {
            for (int c = 0; c < 3; ++c)
            {
              jittered[c] += jitter(random);
              centre[c] += jitter(random);
            }
          }
          auto camera = MakeCamera(Sub(centre, jittered), centre, parallel != 0);
          g->SetCamera(camera);
          ASSERT_TRUE(g->Update());
          ASSERT_EQ(g->GetMajorAxis(), diagonal.Major) << "trial " << trial;
          ASSERT_EQ(g->GetSecondAxis(), diagonal.Second) << "trial " << trial;
          ASSERT_NEAR(g->GetBlendWeight(), 0.5, 1e-9) << "trial " << trial;
          ASSERT_EQ(g->GetRequiredStacks(), (1 << diagonal.Major) | (1 << diagonal.Second));
        }
      }
    }
  }
}

//------------------------------------------------------------------------------
// 4. The blend weight as a view turns in the xy plane through the 45-degree switch: 0.5 at the
// switch, 0.5 (1 - smoothstep(|delta| / band)) within the band, 0 outside, symmetric, monotone;
// the stacks' weights are continuous across the switch. Band 5 and band 0.
TEST(AxisAlignedSliceGeometry, BlendWeight)
{
  Scene scene = Grid(9, 9, 9);
  auto smoothstep = [](double x) { return x * x * (3 - 2 * x); };
  vtkNew<vtkAxisAlignedSliceGeometry> g;
  scene.Apply(g);
  auto at = [&](double degrees)
  {
    const double phi = degrees * kPi / 180;
    g->SetCamera(LookAlong(scene.Centre(), { std::cos(phi), std::sin(phi), 0 }, true));
    EXPECT_TRUE(g->Update());
    return g->GetBlendWeight();
  };
  // The weight of stack `axis` in (1 - w) major + w second.
  auto stackWeight = [&](int axis)
  {
    if (g->GetMajorAxis() == axis)
    {
      return 1 - g->GetBlendWeight();
    }
    return g->GetSecondAxis() == axis ? g->GetBlendWeight() : 0.0;
  };

  EXPECT_NEAR(at(45), 0.5, 1e-12);
  EXPECT_EQ(g->GetRequiredStacks(), 3);
  for (double far : { 0.0, 10.0, 30.0, 42.99, 47.01, 60.0, 90.0, 135.0 - 2.01 })
  {
    EXPECT_EQ(at(far), 0.0) << far;
    EXPECT_EQ(g->GetRequiredStacks(), 1 << g->GetMajorAxis()) << far;
  }
  double previous = 0.5;
  for (int step = 0; step <= 60; ++step)
  {
    const double delta = 0.05 * step;
    const double plus = at(45 + delta);
    if (step > 0)
    {
      EXPECT_EQ(g->GetMajorAxis(), 1);
      EXPECT_EQ(g->GetSecondAxis(), 0);
    }
    const double minus = at(45 - delta);
    if (step > 0)
    {
      EXPECT_EQ(g->GetMajorAxis(), 0);
      EXPECT_EQ(g->GetSecondAxis(), 1);
    }
    const double expected = delta < 2 ? 0.5 * (1 - smoothstep(delta / 2)) : 0.0;
    EXPECT_NEAR(plus, expected, 1e-9) << delta;
    EXPECT_NEAR(minus, plus, 1e-12) << delta;
    if (step > 0 && delta < 2)
    {
      EXPECT_LT(plus, previous) << delta; // strictly decreasing inside the band
    }
    EXPECT_LE(plus, previous);
    previous = plus;
  }
  // Continuity of each stack's weight across the switch.
  at(45 - 1e-7);
  const double x0 = stackWeight(0), y0 = stackWeight(1);
  at(45 + 1e-7);
  EXPECT_NEAR(stackWeight(0), x0, 1e-6);
  EXPECT_NEAR(stackWeight(1), y0, 1e-6);
  // Other switches: x/z at 45 degrees in the xz plane.
  g->SetCamera(LookAlong(scene.Centre(), { 1, 0, 1 }, false));
  ASSERT_TRUE(g->Update());
  EXPECT_NEAR(g->GetBlendWeight(), 0.5, 1e-12);
  EXPECT_EQ(g->GetRequiredStacks(), 5);

  // Band 5 degrees: w(44) = 0.5 (1 - smoothstep(0.2)) = 0.448.
  g->SetBlendBand(5);
  EXPECT_NEAR(at(44), 0.448, 1e-9);
  EXPECT_EQ(at(39.99), 0.0);
  // Band 0: never a blend, not even at the switch.
  g->SetBlendBand(0);
  for (double degrees : { 45.0, 44.9, 45.1, 30.0 })
  {
    EXPECT_EQ(at(degrees), 0.0) << degrees;
    EXPECT_EQ(g->GetRequiredStacks(), 1 << g->GetMajorAxis());
  }
}

//------------------------------------------------------------------------------
// 5. Quad counts from N for S = 1, 8, 0.5, 3 and 0.3, point and cell data, along each axis.
TEST(AxisAlignedSliceGeometry, QuadCounts)
{
  struct Rate
  {
    double S;
    long long P, Q;
  };
  const Rate rates[] = { { 1, 1, 1 }, { 8, 8, 1 }, { 0.5, 1, 2 }, { 3, 3, 1 }, { 0.3, 3, 10 } };
  for (int cell = 0; cell < 2; ++cell)
  {
    Scene scene = Grid(5, 8, 13);
    scene.Cell = cell != 0;
    for (const Rate& rate : rates)
    {
      scene.S = rate.S;
      for (int a = 0; a < 3; ++a)
      {
        auto camera = LookAlong(scene.Centre(), kAxis[a], true);
        auto g = Make(scene, camera);
        const long long n = scene.Dims[a];
        const long long expected =
          cell ? CellCount(n, rate.P, rate.Q) : PointCount(n, rate.P, rate.Q);
        EXPECT_EQ(g->GetNumberOfQuads(), expected)
          << (cell ? "cell" : "point") << " S " << rate.S << " axis " << a;
        CheckQuads(g, scene, camera);
      }
    }
  }
  // The closed forms spelled out for N = 8 (point): 8, 57, 4 quads; (cell): 8, 64, 4.
  Scene scene = Grid(8, 8, 8);
  auto camera = LookAlong(scene.Centre(), kAxis[2], true);
  const int point[3] = { 8, 57, 4 }, cells[3] = { 8, 64, 4 };
  const double rates3[3] = { 1, 8, 0.5 };
  for (int i = 0; i < 3; ++i)
  {
    scene.S = rates3[i];
    scene.Cell = false;
    EXPECT_EQ(Make(scene, camera)->GetNumberOfQuads(), point[i]);
    scene.Cell = true;
    EXPECT_EQ(Make(scene, camera)->GetNumberOfQuads(), cells[i]);
  }
}

//------------------------------------------------------------------------------
// 6. Quad positions exactly on the documented lattice, spaced 1/S, symmetric about the box
// centre, and the same for every camera.
TEST(AxisAlignedSliceGeometry, LatticePositions)
{
  auto positions = [](const Scene& scene, vtkCamera* camera)
  {
    auto g = Make(scene, camera);
    std::vector<std::pair<long long, double>> out;
    for (const QuadData& q : Quads(g))
    {
      out.push_back({ q.M, q.T });
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  struct Case
  {
    int N;
    bool Cell;
    double S;
    std::vector<double> T;
  };
  std::vector<Case> cases = {
    { 8, false, 1, { 0, 1, 2, 3, 4, 5, 6, 7 } },
    { 8, false, 0.5, { 0.5, 2.5, 4.5, 6.5 } }, // N even: midway, symmetric
    { 9, false, 0.5, { 0, 2, 4, 6, 8 } },      // N odd: every other plane
    { 8, true, 1, { 0, 1, 2, 3, 4, 5, 6, 7 } },
    { 8, true, 0.5, { 0.5, 2.5, 4.5, 6.5 } },
    { 3, true, 0.25, { 1 } }, // N S < 1: one quad at the centre
    { 1, true, 1, { 0 } },
  };
  Case eight = { 8, false, 8, {} };
  for (int m = 0; m <= 56; ++m)
  {
    eight.T.push_back(m / 8.0); // every voxel plane among them
  }
  cases.push_back(eight);
  Case eightCell = { 4, true, 8, {} };
  for (int m = 0; m < 32; ++m)
  {
    eightCell.T.push_back(-0.5 + (m + 0.5) / 8.0); // slab centres
  }
  cases.push_back(eightCell);
  for (const Case& c : cases)
  {
    Scene scene;
    scene.Dims[0] = 4;
    scene.Dims[1] = 5;
    scene.Dims[2] = c.N;
    scene.Cell = c.Cell;
    scene.S = c.S;
    scene.Matrix = Multiply(Translation({ 10, 20, 30 }), Diagonal(1, 1, 0.7));
    auto camera = LookAlong(scene.Centre(), { 0.1, 0.2, 1 }, true);
    const auto got = positions(scene, camera);
    ASSERT_EQ(got.size(), c.T.size()) << "N " << c.N << " S " << c.S << " cell " << c.Cell;
    for (size_t i = 0; i < got.size(); ++i)
    {
      EXPECT_EQ(got[i].first, static_cast<long long>(i));
      EXPECT_EQ(got[i].second, c.T[i]) << "N " << c.N << " S " << c.S << " quad " << i;
    }
  }

  // A non-dyadic rate: spacing 1/S and symmetry to rounding; the lattice formula exactly.
  Scene scene;
  scene.Dims[0] = scene.Dims[1] = 3;
  scene.Dims[2] = 10;
  scene.S = 1.0 / 3.0 * 7.0; // 7/3: K = floor(9 * 7/3) + 1 = 22
  auto camera = LookAlong(scene.Centre(), { 0, 0, 1 }, true);
  const auto got = positions(scene, camera);
  ASSERT_EQ(got.size(), 22u);
  for (size_t i = 0; i < got.size(); ++i)
  {
    EXPECT_EQ(got[i].second, 4.5 + (2.0 * i - 21.0) / (2.0 * scene.S));
    if (i > 0)
    {
      EXPECT_NEAR(got[i].second - got[i - 1].second, 1 / scene.S, 1e-14);
    }
    EXPECT_NEAR(got[i].second + got[got.size() - 1 - i].second, 9.0, 1e-14);
  }
  // The first and last quads: (N - 1 - (K - 1)/S)/2 = (9 - 9)/2 = 0 inside the end planes.
  EXPECT_NEAR(got.front().second, 0.0, 1e-14);
  EXPECT_NEAR(got.back().second, 9.0, 1e-14);

  // Independent of the camera: parallel and perspective, near and far, both sides.
  scene.S = 3.7;
  scene.Matrix = Oblique();
  const auto reference =
    positions(scene, LookAlong(scene.Centre(), StackNormal(scene.Matrix, 2), true));
  ASSERT_FALSE(reference.empty());
  const Vec3 n = StackNormal(scene.Matrix, 2);
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    for (double distance : { 50.0, 500.0, 5e4 })
    {
      for (double sign : { 1.0, -1.0 })
      {
        const Vec3 d = Unit(Add(Scale(n, sign), { 0.05, -0.1, 0.02 }));
        auto view = LookAlong(scene.Centre(), d, parallel != 0, distance);
        auto g = Make(scene, view);
        ASSERT_EQ(g->GetSlicingAxis(), 2);
        EXPECT_EQ(positions(scene, view), reference) << "distance " << distance;
      }
    }
  }
}

//------------------------------------------------------------------------------
// 7. Back to front for both directions along each axis: the same quads (lattice positions and
// vertex sets), in reverse order; parallel and perspective; and an eye beside the box, between
// the planes, whose two groups are each back to front.
TEST(AxisAlignedSliceGeometry, BackToFrontBothDirections)
{
  Scene scene = Grid(6, 7, 8);
  scene.Matrix = Oblique();
  scene.S = 2;
  auto sorted = [](std::vector<Vec3> x)
  {
    std::sort(x.begin(), x.end());
    return x;
  };
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    for (int a = 0; a < 3; ++a)
    {
      const Vec3 n = StackNormal(scene.Matrix, a);
      auto forward = LookAlong(scene.Centre(), n, parallel != 0, 80);
      auto backward = LookAlong(scene.Centre(), Scale(n, -1), parallel != 0, 80);
      auto gf = Make(scene, forward);
      auto gb = Make(scene, backward);
      ASSERT_EQ(gf->GetSlicingAxis(), a);
      ASSERT_EQ(gb->GetSlicingAxis(), a);
      CheckQuads(gf, scene, forward);
      CheckQuads(gb, scene, backward);
      const auto qf = Quads(gf), qb = Quads(gb);
      ASSERT_EQ(qf.size(), qb.size());
      ASSERT_EQ(static_cast<long long>(qf.size()), PointCount(scene.Dims[a], 2, 1));
      for (size_t i = 0; i < qf.size(); ++i)
      {
        const QuadData& f = qf[i];
        const QuadData& b = qb[qf.size() - 1 - i];
        EXPECT_EQ(f.M, b.M);
        EXPECT_EQ(f.T, b.T);
        EXPECT_EQ(sorted(f.X), sorted(b.X)) << "axis " << a << " quad " << i;
      }
      // Looking along +n the first quad is the farthest: the highest t.
      EXPECT_GT(qf.front().T, qf.back().T);
    }
  }

  // The eye beside the box, level with its middle along z, looking at the centre from the side
  // at a slant where z is still the major axis.
  Scene box;
  box.Dims[0] = box.Dims[1] = 11;
  box.Dims[2] = 41; // a tall box: views from beside it still favour z
  box.Matrix = Diagonal(1, 1, 0.25);
  const Vec3 c = box.Centre();
  auto camera = MakeCamera({ c[0] + 4, c[1] + 2, c[2] + 30 }, c, false, 0.1);
  auto g = Make(box, camera);
  ASSERT_EQ(g->GetSlicingAxis(), 2);
  CheckQuads(g, box, camera);
  // Eye at z = 35 with the box's z in [0, 10]: all quads below; now beside it at z = 5.3.
  auto beside = MakeCamera({ c[0] + 40, c[1], c[2] + 0.3 }, { c[0], c[1], c[2] + 0.3 }, false, 1);
  g->SetForcedAxis(2);
  g->SetCamera(beside);
  ASSERT_TRUE(g->Update());
  CheckQuads(g, box, beside);
  const double tEye = EyePlaneCoordinate(box, beside, 2);
  EXPECT_NEAR(tEye, 21.2, 1e-12);
  int belowCount = 0, aboveCount = 0;
  for (const QuadData& q : Quads(g))
  {
    (q.T < tEye ? belowCount : aboveCount) += 1;
  }
  EXPECT_EQ(belowCount, 22); // t = 0..21
  EXPECT_EQ(aboveCount, 19); // t = 22..40
  // An eye exactly on a quad's plane drops that quad (it covers no pixel).
  auto onPlane = MakeCamera({ c[0] + 40, c[1], c[2] }, c, false, 1);
  g->SetCamera(onPlane);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetNumberOfQuads(), 40);
  for (const QuadData& q : Quads(g))
  {
    EXPECT_NE(q.T, 20.0);
  }
}

//------------------------------------------------------------------------------
// 8. The invariants on a variety of scenes: point and cell data, rates, interpolation, matrices
// including reflections, parallel and perspective views from random directions.
TEST(AxisAlignedSliceGeometry, RandomScenesSatisfyInvariants)
{
  std::mt19937 random(3);
  std::normal_distribution<double> gauss;
  std::uniform_int_distribution<int> dimension(2, 12);
  const double rates[] = { 1, 8, 0.5, 2.5, 0.3 };
  const long long numerators[] = { 1, 8, 1, 5, 3 }, denominators[] = { 1, 1, 2, 2, 10 };
  for (int trial = 0; trial < 120; ++trial)
  {
    Scene scene;
    for (int a = 0; a < 3; ++a)
    {
      scene.Dims[a] = dimension(random);
    }
    scene.Cell = trial % 2 == 1;
    scene.S = rates[trial % 5];
    scene.Interpolation = (trial / 2) % 2 ? VTK_NEAREST_INTERPOLATION : VTK_LINEAR_INTERPOLATION;
    Mat4 m = Multiply(Rotation({ gauss(random), gauss(random), gauss(random) }, gauss(random)),
      Diagonal(0.5 + std::fabs(gauss(random)), 0.5 + std::fabs(gauss(random)),
        0.5 + std::fabs(gauss(random))));
    if (trial % 3 == 0)
    {
      m = Multiply(Diagonal(1, -1, 1), m); // a reflection
    }
    scene.Matrix = Multiply(Translation({ gauss(random), gauss(random), gauss(random) }), m);
    const Vec3 d = Unit({ gauss(random), gauss(random), gauss(random) });
    auto camera = LookAlong(scene.Centre(), d, trial % 4 < 2, 60);
    auto g = Make(scene, camera);
    const int a = g->GetMajorAxis();
    ASSERT_GE(a, 0);
    const long long n = scene.Dims[a];
    const long long p = numerators[trial % 5], q = denominators[trial % 5]; // S = p / q
    EXPECT_EQ(g->GetNumberOfQuads(), scene.Cell ? CellCount(n, p, q) : PointCount(n, p, q))
      << "trial " << trial;
    CheckQuads(g, scene, camera);
  }
}

//------------------------------------------------------------------------------
// 9. Plane indices: linear p0 = floor(t), p1 = p0 + 1 clamped, w = t - p0 exactly (w = 0 on the
// voxel planes, so everywhere at S = 1); nearest round(t) with ties towards the centre.
TEST(AxisAlignedSliceGeometry, PlaneIndices)
{
  Scene scene;
  scene.Dims[0] = scene.Dims[1] = 3;
  scene.Dims[2] = 6;
  auto camera = LookAlong(scene.Centre(), { 0, 0, -1 }, true); // increasing t
  // Linear, S = 1: on the planes.
  auto g = Make(scene, camera);
  std::vector<QuadData> q = Quads(g);
  ASSERT_EQ(q.size(), 6u);
  for (int i = 0; i < 6; ++i)
  {
    EXPECT_EQ(q[i].T, i);
    EXPECT_EQ(q[i].P0, i);
    EXPECT_EQ(q[i].P1, std::min(i + 1, 5));
    EXPECT_EQ(q[i].W, 0.0);
  }
  // Linear, S = 4: t = m/4.
  scene.S = 4;
  q = Quads(Make(scene, camera));
  ASSERT_EQ(q.size(), 21u);
  for (int m = 0; m < 21; ++m)
  {
    EXPECT_EQ(q[m].T, m / 4.0);
    EXPECT_EQ(q[m].P0, std::min(m / 4, 5));
    EXPECT_EQ(q[m].P1, std::min(m / 4 + 1, 5));
    EXPECT_EQ(q[m].W, (m % 4) / 4.0);
  }
  EXPECT_EQ(q.back().P0, 5);
  EXPECT_EQ(q.back().P1, 5);
  EXPECT_EQ(q.back().W, 0.0);
  // Nearest, S = 4 (centre 2.5): 0.5 -> 1, 1.5 -> 2, 2.5 -> 2, 3.5 -> 3, 4.5 -> 4 (ties
  // towards the centre, the lower one at the centre).
  scene.Interpolation = VTK_NEAREST_INTERPOLATION;
  q = Quads(Make(scene, camera));
  const int expected[21] = { 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5 };
  std::vector<int> count(6, 0);
  for (int m = 0; m < 21; ++m)
  {
    EXPECT_EQ(q[m].P0, expected[m]) << "t " << q[m].T;
    EXPECT_EQ(q[m].P1, expected[m]);
    EXPECT_EQ(q[m].W, 0.0);
    ++count[q[m].P0];
  }
  // Symmetric but for the quad at the centre itself (t = 2.5 -> 2): 2, 4, 5, 4, 4, 2.
  EXPECT_EQ(count, std::vector<int>({ 2, 4, 5, 4, 4, 2 }));
  // Cell data, N = 4, S = 2: slab centres -0.25 .. 3.25; beyond the end planes the end plane.
  scene.Dims[2] = 4;
  scene.Cell = true;
  scene.S = 2;
  scene.Interpolation = VTK_LINEAR_INTERPOLATION;
  q = Quads(Make(scene, camera));
  ASSERT_EQ(q.size(), 8u);
  EXPECT_EQ(q[0].T, -0.25);
  EXPECT_EQ(q[0].P0, 0);
  EXPECT_EQ(q[0].P1, 1);
  EXPECT_EQ(q[0].W, 0.0);
  EXPECT_EQ(q[2].T, 0.75);
  EXPECT_EQ(q[2].P0, 0);
  EXPECT_EQ(q[2].W, 0.75);
  EXPECT_EQ(q[7].T, 3.25);
  EXPECT_EQ(q[7].P0, 3);
  EXPECT_EQ(q[7].P1, 3);
  EXPECT_EQ(q[7].W, 0.0);
}

//------------------------------------------------------------------------------
// 10. The world distance between consecutive quads: |M e_a| / S for orthogonal columns (rotated,
// anisotropic), |det| / |c_u x c_v| / S for a shear; measured between the quads' planes.
TEST(AxisAlignedSliceGeometry, QuadSpacing)
{
  auto measured = [](vtkAxisAlignedSliceGeometry* g, const Vec3& n)
  {
    const std::vector<QuadData> q = Quads(g);
    std::vector<double> gaps;
    for (size_t i = 1; i < q.size(); ++i)
    {
      gaps.push_back(std::fabs(Dot(Sub(q[i].X[0], q[i - 1].X[0]), n)));
    }
    return gaps;
  };
  Scene scene = Grid(5, 6, 7);
  scene.Matrix = Oblique();
  for (double S : { 1.0, 8.0, 0.5 })
  {
    scene.S = S;
    for (int a = 0; a < 3; ++a)
    {
      const Vec3 n = StackNormal(scene.Matrix, a);
      auto camera = LookAlong(scene.Centre(), n, true);
      auto g = Make(scene, camera);
      ASSERT_EQ(g->GetSlicingAxis(), a);
      const double expected = Norm(Column(scene.Matrix, a)) / S; // 0.5, 2, 3 over S
      EXPECT_NEAR(g->GetQuadSpacing(), expected, 1e-14 * expected) << "S " << S << " axis " << a;
      for (double gap : measured(g, n))
      {
        EXPECT_NEAR(gap, expected, 1e-12 * expected);
      }
    }
  }
  // Shear: c2 = (2, 0, 1). Stack 2's planes are z = const, 1 apart per index; |M e_2| = sqrt 5.
  scene.Matrix = { 1, 0, 2, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  scene.S = 2;
  auto camera = LookAlong(scene.Centre(), { 0, 0, 1 }, true);
  auto g = Make(scene, camera);
  ASSERT_EQ(g->GetSlicingAxis(), 2);
  EXPECT_NEAR(g->GetQuadSpacing(), 0.5, 1e-15);
  EXPECT_GT(Norm(Column(scene.Matrix, 2)) / 2, 1.1);
  for (double gap : measured(g, { 0, 0, 1 }))
  {
    EXPECT_NEAR(gap, 0.5, 1e-14);
  }
}

//------------------------------------------------------------------------------
// 11. Counter-clockwise on screen with reflecting matrices, from many views, parallel and
// perspective, and for the expanded triangles too.
TEST(AxisAlignedSliceGeometry, WindingWithReflections)
{
  const Mat4 matrices[] = { Identity(), Diagonal(-1, 1, 1), Diagonal(1, -2, 0.5),
    Multiply(Diagonal(-1, -1, -1), Oblique()),
    Multiply(Rotation({ 1, 1, 0 }, 2.0), Diagonal(1, 1, -1)) };
  std::mt19937 random(5);
  std::normal_distribution<double> gauss;
  for (const Mat4& m : matrices)
  {
    Scene scene = Grid(4, 5, 6);
    scene.Matrix = m;
    for (int trial = 0; trial < 12; ++trial)
    {
      const Vec3 d = Unit({ gauss(random), gauss(random), gauss(random) });
      auto camera = LookAlong(scene.Centre(), d, trial % 2 == 0, 40);
      auto g = Make(scene, camera);
      // Every quad is there (a wrongly wound one must not silently vanish), 2 triangles each.
      ASSERT_GE(g->GetMajorAxis(), 0);
      EXPECT_EQ(g->GetNumberOfQuads(), scene.Dims[g->GetMajorAxis()]);
      EXPECT_EQ(g->GetNumberOfTriangles(), 2 * g->GetNumberOfQuads());
      CheckQuads(g, scene, camera);
      std::vector<float> xyz, tex, planes;
      g->ExpandTriangles(xyz, tex, planes);
      for (vtkIdType t = 0; t < g->GetNumberOfTriangles(); ++t)
      {
        std::vector<Vec3> tri;
        for (int k = 0; k < 3; ++k)
        {
          tri.push_back({ xyz[9 * t + 3 * k], xyz[9 * t + 3 * k + 1], xyz[9 * t + 3 * k + 2] });
        }
        EXPECT_GT(SignedAreaNDC(ToNDC(camera, tri)), 0.0) << "triangle " << t;
      }
    }
  }
}

//------------------------------------------------------------------------------
// 12. A camera inside the box, perspective and parallel: no vertex in front of the near plane,
// quads cut by it, the documented order on both sides of the eye.
TEST(AxisAlignedSliceGeometry, CameraInsideBox)
{
  Scene scene = Grid(21, 21, 21, 2);
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    auto camera = MakeCamera({ 7, 9, 10 }, { 7.3, 9.4, 11 }, parallel != 0, 0.5);
    auto g = Make(scene, camera);
    EXPECT_EQ(g->GetMajorAxis(), 2);
    CheckQuads(g, scene, camera);
    const std::vector<QuadData> q = Quads(g);
    ASSERT_FALSE(q.empty());
    // Every quad is at least partly past the near plane; the ones below the near plane's
    // lowest point are gone. The near plane z-extent within the box: quads with t well above
    // the eye are whole rectangles, those crossing the plane are cut.
    int cut = 0;
    for (const QuadData& quad : q)
    {
      cut += quad.X.size() != 4 ? 1 : 0;
      EXPECT_GT(quad.T, 10.0 - 20.0 * 0.7); // nothing far behind the eye survives
    }
    EXPECT_GT(cut, 0);
    EXPECT_LT(static_cast<int>(q.size()), 41);
  }
}

//------------------------------------------------------------------------------
// 13. Cropping: quads on the same lattice, inside the cropped range (ends included), their
// rectangles the cropped box, texture coordinates normalized over the whole box.
TEST(AxisAlignedSliceGeometry, Cropping)
{
  Scene scene = Grid(11, 11, 11, 2);
  scene.Crop = true;
  const double crop[6] = { 2.2, 7.9, 1, 9, 3.25, 6.75 };
  std::copy(crop, crop + 6, scene.CropBox);
  auto camera = LookAlong(scene.Centre(), { 0.1, 0.1, 1 }, true);
  auto g = Make(scene, camera);
  CheckQuads(g, scene, camera);
  std::vector<QuadData> q = Quads(g);
  ASSERT_EQ(q.size(), 7u); // 3.5, 4, ..., 6.5
  for (size_t i = 0; i < q.size(); ++i)
  {
    EXPECT_EQ(q[i].T, 6.5 - 0.5 * i);
    EXPECT_EQ(q[i].M, 13 - static_cast<long long>(i));
    for (size_t k = 0; k < q[i].X.size(); ++k)
    {
      const Vec3& x = q[i].X[k];
      EXPECT_TRUE(x[0] == 2.2 || x[0] == 7.9) << x[0];
      EXPECT_TRUE(x[1] == 1.0 || x[1] == 9.0) << x[1];
      EXPECT_NEAR(q[i].Tex[k][0], x[0] / 10, 1e-15);
      EXPECT_NEAR(q[i].Tex[k][1], x[1] / 10, 1e-15);
      EXPECT_NEAR(q[i].Tex[k][2], x[2] / 10, 1e-15);
    }
  }
  // Ends on the lattice are included: z in [4, 6] gives 4, 4.5, 5, 5.5, 6.
  scene.CropBox[4] = 4;
  scene.CropBox[5] = 6;
  EXPECT_EQ(Make(scene, camera)->GetNumberOfQuads(), 5);
  // A cropping box that misses the volume: nothing, no error.
  scene.CropBox[4] = 20;
  scene.CropBox[5] = 30;
  vtkNew<vtkAxisAlignedSliceGeometry> missing;
  ErrorObserver errors(missing); // from the first setter on
  scene.Apply(missing);
  missing->SetCamera(camera);
  EXPECT_TRUE(missing->Update());
  EXPECT_EQ(missing->GetNumberOfQuads(), 0);
  EXPECT_EQ(errors.Count, 0);
}

//------------------------------------------------------------------------------
// 13b. QuadMargin grows each rectangle along its in-plane axes only (cropped box first), with
// texture coordinates following the vertices past [0, 1]; the lattice is unchanged.
TEST(AxisAlignedSliceGeometry, QuadMargin)
{
  Scene scene = Grid(11, 11, 11);
  scene.Crop = true;
  const double crop[6] = { 2, 8, 1, 9, 3, 7 };
  std::copy(crop, crop + 6, scene.CropBox);
  auto camera = LookAlong(scene.Centre(), { 0.1, 0.1, 1 }, true);
  auto plain = Make(scene, camera);
  auto g = Prepare(scene, camera);
  g->SetQuadMargin(0.5, 1.25, 3.0); // the slicing axis's 3 is unused
  ASSERT_TRUE(g->Update());
  ASSERT_EQ(g->GetSlicingAxis(), 2);
  ASSERT_EQ(g->GetNumberOfQuads(), plain->GetNumberOfQuads());
  std::vector<QuadData> q = Quads(g), p = Quads(plain);
  ASSERT_EQ(q.size(), 5u); // z = 7, 6, 5, 4, 3
  for (size_t i = 0; i < q.size(); ++i)
  {
    EXPECT_EQ(q[i].T, p[i].T);
    EXPECT_EQ(q[i].P0, p[i].P0);
    ASSERT_EQ(q[i].X.size(), 4u);
    for (size_t k = 0; k < q[i].X.size(); ++k)
    {
      const Vec3& x = q[i].X[k];
      EXPECT_TRUE(x[0] == 1.5 || x[0] == 8.5) << x[0];
      EXPECT_TRUE(x[1] == -0.25 || x[1] == 10.25) << x[1];
      EXPECT_EQ(x[2], q[i].T);
      EXPECT_NEAR(q[i].Tex[k][0], x[0] / 10, 1e-15);
      EXPECT_NEAR(q[i].Tex[k][1], x[1] / 10, 1e-15);
    }
  }
  // A margin change rebuilds the quads; the same margin again does not.
  const int rebuilds = g->GetQuadUpdateCount();
  g->SetQuadMargin(0.5, 1.25, 3.0);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetQuadUpdateCount(), rebuilds);
  g->SetQuadMargin(0.0, 0.0, 0.0);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetQuadUpdateCount(), rebuilds + 1);
  EXPECT_EQ(g->GetNumberOfVertices(), plain->GetNumberOfVertices());
}

//------------------------------------------------------------------------------
// 13c. FitQuadsToSlabs: each rectangle is what its slab of the box (half-way to the neighbours,
// out to the box's faces for the first and last quad) projects onto its plane along the view,
// plus a twentieth of a voxel, never beyond QuadMargin; with clipping planes it is QuadMargin's.
TEST(AxisAlignedSliceGeometry, FitQuadsToSlabs)
{
  Scene scene = Grid(11, 11, 11, 0.25); // quads at z = 1, 5, 9; slabs [0, 3], [3, 7], [7, 10]
  auto camera = LookAlong(scene.Centre(), { 0.5, 0, 1 }, true);
  auto g = Prepare(scene, camera);
  g->SetQuadMargin(100, 100, 0);
  g->FitQuadsToSlabsOn();
  ASSERT_TRUE(g->Update());
  ASSERT_EQ(g->GetSlicingAxis(), 2);
  std::vector<QuadData> q = Quads(g);
  ASSERT_EQ(q.size(), 3u);
  // Along the view a point at z reaches the plane z = t at x + 0.5 (t - z).
  auto expectRectangle = [](const QuadData& quad, double x0, double x1, double y0, double y1)
  {
    ASSERT_EQ(quad.X.size(), 4u);
    for (const Vec3& x : quad.X)
    {
      EXPECT_TRUE(std::fabs(x[0] - x0) < 1e-12 || std::fabs(x[0] - x1) < 1e-12)
        << "t " << quad.T << ": x " << x[0] << ", expected " << x0 << " or " << x1;
      EXPECT_TRUE(std::fabs(x[1] - y0) < 1e-12 || std::fabs(x[1] - y1) < 1e-12)
        << "t " << quad.T << ": y " << x[1];
      EXPECT_EQ(x[2], quad.T);
    }
  };
  for (const QuadData& quad : q)
  {
    if (quad.T == 1.0)
    {
      expectRectangle(quad, -1.05, 10.55, -0.05, 10.05); // z in [0, 3]: shifts 0.5, -1
    }
    else if (quad.T == 5.0)
    {
      expectRectangle(quad, -1.05, 11.05, -0.05, 10.05); // z in [3, 7]: shifts 1, -1
    }
    else
    {
      EXPECT_EQ(quad.T, 9.0);
      expectRectangle(quad, -0.55, 11.05, -0.05, 10.05); // z in [7, 10]: shifts 1, -0.5
    }
  }
  // Never beyond QuadMargin.
  g->SetQuadMargin(0.3, 0.3, 0);
  ASSERT_TRUE(g->Update());
  for (const QuadData& quad : Quads(g))
  {
    expectRectangle(quad, -0.3, 10.3, -0.05, 10.05);
  }
  // A clipping plane that keeps everything: the quads are QuadMargin's (its grown half-space
  // could take a first or last quad away, whose neighbour's slab then reaches the face).
  g->SetQuadMargin(100, 100, 0);
  vtkNew<vtkPlaneCollection> planes;
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(-50, 0, 0);
  plane->SetNormal(1, 0, 0);
  planes->AddItem(plane);
  g->SetClippingPlanes(planes);
  ASSERT_TRUE(g->Update());
  for (const QuadData& quad : Quads(g))
  {
    expectRectangle(quad, -50, 110, -100, 110);
  }
}

//------------------------------------------------------------------------------
// 14. Clipping planes cut the quads with Sutherland-Hodgman: a plane x >= 5 halves each
// rectangle; an oblique one leaves triangles and pentagons on its kept side.
TEST(AxisAlignedSliceGeometry, ClippingPlanes)
{
  Scene scene = Grid(11, 11, 11);
  scene.Planes = { { { 5, 0, 0 }, { 1, 0, 0 } } };
  auto camera = LookAlong(scene.Centre(), { 0, 0, 1 }, true);
  auto g = Make(scene, camera);
  CheckQuads(g, scene, camera);
  ASSERT_EQ(g->GetNumberOfQuads(), 11);
  for (const QuadData& q : Quads(g))
  {
    ASSERT_EQ(q.X.size(), 4u);
    for (const Vec3& x : q.X)
    {
      EXPECT_TRUE(x[0] == 5.0 || x[0] == 10.0);
    }
  }
  scene.Planes = { { { 5, 5, 5 }, { 1, 1, 0.5 } } };
  auto oblique = Make(scene, camera);
  CheckQuads(oblique, scene, camera);
  int triangles = 0, pentagons = 0;
  for (const QuadData& q : Quads(oblique))
  {
    triangles += q.X.size() == 3 ? 1 : 0;
    pentagons += q.X.size() == 5 ? 1 : 0;
  }
  EXPECT_GT(triangles, 0);
  EXPECT_GT(pentagons, 0);
}

//------------------------------------------------------------------------------
// 15. Axes with one plane: point data N_z = 1 is one quad, drawn with the z stack at every
// angle; the other stacks give nothing. Cell data with N_z = 1 is one voxel thick. Two flat
// axes: nothing at all. No errors.
TEST(AxisAlignedSliceGeometry, AxesWithOnePlane)
{
  Scene scene = Grid(16, 12, 1);
  vtkNew<vtkAxisAlignedSliceGeometry> g;
  ErrorObserver errors(g);
  scene.Apply(g);
  auto top = LookAlong(scene.Centre(), { 0, 0, -1 }, true);
  g->SetCamera(top);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetMajorAxis(), 2);
  ASSERT_EQ(g->GetNumberOfQuads(), 1);
  EXPECT_EQ(g->GetQuadPosition(0), 0.0);
  EXPECT_EQ(g->GetQuadPlane0(0), 0);
  EXPECT_EQ(g->GetQuadPlane1(0), 0);
  EXPECT_EQ(g->GetQuadPlaneWeight(0), 0.0);
  CheckQuads(g, scene, top);
  // 60 degrees off z towards x (cos_x 0.866 > cos_z 0.5): still the z stack.
  auto slant = LookAlong(scene.Centre(), { std::sin(kPi / 3), 0, std::cos(kPi / 3) }, false);
  g->SetCamera(slant);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetMajorAxis(), 2);
  EXPECT_EQ(g->GetSecondAxis(), -1);
  EXPECT_EQ(g->GetBlendWeight(), 0.0);
  EXPECT_EQ(g->GetRequiredStacks(), 4);
  EXPECT_GT(g->GetAxisCosine(0), g->GetAxisCosine(2));
  EXPECT_EQ(g->GetNumberOfQuads(), 1);
  CheckQuads(g, scene, slant);
  // The x stack has zero thickness along z: no quads.
  g->SetForcedAxis(0);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetSlicingAxis(), 0);
  EXPECT_EQ(g->GetNumberOfQuads(), 0);
  EXPECT_EQ(g->GetNumberOfVertices(), 0);
  g->SetForcedAxis(-1);

  // Cell data, one cell along z: a voxel-thick slab; the x stack has 16 quads 1 voxel tall.
  scene.Cell = true;
  vtkNew<vtkAxisAlignedSliceGeometry> cell;
  scene.Apply(cell);
  auto side = LookAlong(scene.Centre(), { 1, 0, 0 }, true);
  cell->SetCamera(side);
  ASSERT_TRUE(cell->Update());
  EXPECT_EQ(cell->GetMajorAxis(), 0);
  EXPECT_EQ(cell->GetNumberOfQuads(), 16);
  CheckQuads(cell, scene, side);

  // Two or three axes with one plane: no stack has area.
  for (int dims : { 0, 1 })
  {
    vtkNew<vtkAxisAlignedSliceGeometry> line;
    ErrorObserver lineErrors(line);
    line->SetDimensions(dims == 0 ? 16 : 1, 1, 1);
    for (const Vec3& d : { Vec3{ 1, 0, 0 }, Vec3{ 0, 1, 0 }, Vec3{ 1, 1, 1 } })
    {
      line->SetCamera(LookAlong({ 0, 0, 0 }, d, true));
      EXPECT_TRUE(line->Update());
      EXPECT_EQ(line->GetNumberOfQuads(), 0);
      EXPECT_GE(line->GetMajorAxis(), 0);
    }
    EXPECT_EQ(lineErrors.Count, 0) << lineErrors.Message;
  }
  EXPECT_EQ(errors.Count, 0) << errors.Message;
}

//------------------------------------------------------------------------------
// 16. Bad input: one error naming it, Update() false, output empty; asking again computes (and
// reports) nothing new.
TEST(AxisAlignedSliceGeometry, BadInputs)
{
  auto cases = NonPositiveCases<vtkAxisAlignedSliceGeometry>(
    "SlicesPerVoxel", [](vtkAxisAlignedSliceGeometry* g, double s) { g->SetSlicesPerVoxel(s); },
    -1.0);
  cases.insert(cases.end(),
    {
      { "Dimensions", [](auto g, auto, auto) { g->SetDimensions(10, 0, 10); } },
      { "QuadMargin", [](auto g, auto, auto) { g->SetQuadMargin(0.0, -0.5, 0.0); } },
      { "QuadMargin", [](auto g, auto, auto) { g->SetQuadMargin(kNaN, 0.0, 0.0); } },
      { "Dimensions", [](auto g, auto, auto) { g->SetDimensions(-3, 10, 10); } },
      { "BlendBand", [](auto g, auto, auto) { g->SetBlendBand(-1.0); } },
      { "BlendBand", [](auto g, auto, auto) { g->SetBlendBand(46.0); } },
      { "BlendBand", [](auto g, auto, auto) { g->SetBlendBand(kNaN); } },
      { "camera", [](auto g, auto, auto) { g->SetCamera(nullptr); } },
      { "camera",
        [](auto g, auto, auto)
        {
          vtkNew<vtkCamera> camera;
          camera->SetPosition(kNaN, 0, 0);
          g->SetCamera(camera);
        } },
      { "CroppingBox",
        [](auto g, auto, auto)
        {
          g->CroppingOn();
          g->SetCroppingBox(0, 9, 0, 9, 8, 2);
        } },
      { "MaximumNumberOfSlices", [](auto g, auto, auto) { g->SetSlicesPerVoxel(1e4); } },
      { "MaximumNumberOfSlices", [](auto g, auto, auto) { g->SetMaximumNumberOfSlices(5); } },
      { "MaximumNumberOfSlices", [](auto g, auto, auto) { g->SetSlicesPerVoxel(1e300); } },
    });
  ASSERT_NO_FATAL_FAILURE(CheckBadInputs<vtkAxisAlignedSliceGeometry>(
    cases,
    [](vtkAxisAlignedSliceGeometry* g)
    {
      g->SetDimensions(10, 10, 10);
      g->SetCamera(LookAlong({ 4.5, 4.5, 4.5 }, { 0.1, 0.2, 1 }, true));
    },
    [](vtkAxisAlignedSliceGeometry* g) { return g->GetNumberOfQuads(); }, 10,
    [](vtkAxisAlignedSliceGeometry* g, const char* name)
    {
      EXPECT_EQ(g->GetNumberOfQuads(), 0) << name;
      EXPECT_EQ(g->GetMajorAxis(), -1) << name;
      EXPECT_EQ(g->GetSecondAxis(), -1) << name;
      EXPECT_EQ(g->GetRequiredStacks(), 0) << name;
      EXPECT_EQ(g->GetSlicingAxis(), -1) << name;
    }));

  // No camera ever set.
  vtkNew<vtkAxisAlignedSliceGeometry> g;
  ErrorObserver errors(g);
  EXPECT_FALSE(g->Update());
  EXPECT_EQ(errors.Count, 1);
  EXPECT_NE(errors.Message.find("camera"), std::string::npos) << errors.Message;
  // Recovery: a camera makes it work.
  g->SetCamera(LookAlong({ 0.5, 0.5, 0.5 }, { 0, 0, 1 }, true));
  EXPECT_TRUE(g->Update());
  EXPECT_EQ(g->GetNumberOfQuads(), 2);
  EXPECT_EQ(errors.Count, 1);
}

//------------------------------------------------------------------------------
// 17. Caching: Update() computes only when an input changed; a camera move that keeps the
// slicing axis, the sides of the quads and a clear near plane refreshes the view values only,
// and the quads stay bit for bit; anything else rebuilds.
TEST(AxisAlignedSliceGeometry, Caching)
{
  Scene scene = Grid(10, 10, 10, 2);
  vtkNew<vtkAxisAlignedSliceGeometry> g;
  vtkNew<vtkMatrix4x4> matrix;
  vtkNew<vtkPlaneCollection> planes;
  scene.Apply(g);
  g->SetBoxToWorldMatrix(matrix);
  g->SetClippingPlanes(planes);
  const Vec3 c = scene.Centre();
  auto camera = MakeCamera({ c[0], c[1], c[2] + 50 }, c, true);
  g->SetCamera(camera);
  EXPECT_EQ(g->GetUpdateCount(), 0);
  ASSERT_TRUE(g->Update());
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetUpdateCount(), 1);
  EXPECT_EQ(g->GetQuadUpdateCount(), 1);

  g->SetSlicesPerVoxel(2); // the same value: no change
  g->SetCamera(camera);    // the same view
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetUpdateCount(), 1);

  auto snapshot = [&]()
  {
    std::vector<double> all(g->GetPositions(), g->GetPositions() + 3 * g->GetNumberOfVertices());
    all.insert(all.end(), g->GetTextureCoordinates(),
      g->GetTextureCoordinates() + 3 * g->GetNumberOfVertices());
    for (int i = 0; i < g->GetNumberOfQuads(); ++i)
    {
      all.push_back(g->GetQuadPosition(i));
    }
    return all;
  };
  const std::vector<double> before = snapshot();
  const double cosineBefore = g->GetAxisCosine(2);

  // Parallel: azimuth 20 degrees keeps z; the quads stay, the cosines move.
  camera->Azimuth(20);
  g->SetCamera(camera);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetUpdateCount(), 2);
  EXPECT_EQ(g->GetQuadUpdateCount(), 1);
  EXPECT_EQ(snapshot(), before);
  EXPECT_LT(g->GetAxisCosine(2), cosineBefore - 0.01);
  CheckQuads(g, scene, camera);

  // Perspective from above, moving sideways: same side of every quad, near plane clear.
  camera->SetParallelProjection(true);
  auto above = MakeCamera({ c[0], c[1], c[2] + 50 }, c, false);
  g->SetCamera(above);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetQuadUpdateCount(), 1);
  for (int step = 1; step <= 5; ++step)
  {
    auto moved = MakeCamera({ c[0] + step, c[1] - step, c[2] + 50 + step }, c, false);
    g->SetCamera(moved);
    ASSERT_TRUE(g->Update());
    CheckQuads(g, scene, moved);
  }
  EXPECT_EQ(g->GetUpdateCount(), 8);
  EXPECT_EQ(g->GetQuadUpdateCount(), 1);
  EXPECT_EQ(snapshot(), before);

  // The blend band: a view value only.
  g->SetBlendBand(10);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetUpdateCount(), 9);
  EXPECT_EQ(g->GetQuadUpdateCount(), 1);

  // From below: the quads come reversed, rebuilt.
  EXPECT_EQ(g->GetQuadPosition(0), 0.0); // from above the farthest quad is t = 0
  auto below = MakeCamera({ c[0], c[1], c[2] - 50 }, c, false);
  g->SetCamera(below);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetQuadUpdateCount(), 2);
  EXPECT_EQ(g->GetQuadPosition(0), 9.0); // from below, t = 9
  // Across the switch to x: rebuilt.
  auto side = MakeCamera({ c[0] + 50, c[1], c[2] + 10 }, c, false);
  g->SetCamera(side);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetSlicingAxis(), 0);
  EXPECT_EQ(g->GetQuadUpdateCount(), 3);
  // Data inputs: S, the held matrix, a clipping plane.
  g->SetSlicesPerVoxel(1);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetQuadUpdateCount(), 4);
  EXPECT_EQ(g->GetNumberOfQuads(), 10);
  matrix->SetElement(0, 0, 2.0);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetQuadUpdateCount(), 5);
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0, 0, 4.5);
  plane->SetNormal(0, 0, 1);
  planes->AddItem(plane);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetQuadUpdateCount(), 6);
  plane->SetOrigin(0, 0, 5.5);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetQuadUpdateCount(), 7);
  EXPECT_EQ(g->GetUpdateCount(), 15);

  // A camera inside the box: the near plane cuts it, so every move rebuilds.
  planes->RemoveAllItems();
  matrix->Identity();
  auto inside = MakeCamera({ 4, 4, 3 }, { 4, 4, 9 }, false, 0.5);
  g->SetCamera(inside);
  ASSERT_TRUE(g->Update());
  const int rebuilt = g->GetQuadUpdateCount();
  inside->SetPosition(4, 4, 3.1);
  g->SetCamera(inside);
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetQuadUpdateCount(), rebuilt + 1);
}

//------------------------------------------------------------------------------
// 18. Huge and small coordinates: origin 1e9 with unit spacing, spacing 1e-6 at the origin.
TEST(AxisAlignedSliceGeometry, HugeAndSmallCoordinates)
{
  struct Case
  {
    double Origin, Spacing, Relative;
  };
  for (const Case& c :
    { Case{ 1e9, 1.0, 4e-15 }, Case{ 0.0, 1e-6, kRelative }, Case{ -1e9, 1e-3, 4e-15 } })
  {
    Scene scene = Grid(30, 40, 50, 2);
    scene.Matrix = Multiply(Translation({ c.Origin, c.Origin, c.Origin }),
      Multiply(Rotation({ 1, -1, 2 }, 0.4), Diagonal(c.Spacing, c.Spacing, c.Spacing)));
    scene.Relative = c.Relative;
    for (int parallel = 0; parallel < 2; ++parallel)
    {
      const Vec3 n = StackNormal(scene.Matrix, 1);
      auto camera = LookAlong(
        scene.Centre(), Unit(Add(n, { 0.1, 0.05, -0.1 })), parallel != 0, 200 * c.Spacing);
      auto g = Make(scene, camera);
      ASSERT_EQ(g->GetSlicingAxis(), 1);
      EXPECT_EQ(g->GetNumberOfQuads(), PointCount(40, 2, 1));
      EXPECT_NEAR(g->GetQuadSpacing(), c.Spacing / 2, 1e-14 * c.Spacing);
      CheckQuads(g, scene, camera);
    }
  }
}

//------------------------------------------------------------------------------
// 19. The expanded triangle list: two triangles per uncut quad, positions relative to the
// origin asked for, texture coordinates and the quad's plane attributes on every vertex.
TEST(AxisAlignedSliceGeometry, ExpandTriangles)
{
  Scene scene = Grid(4, 5, 6, 1.5);
  scene.Matrix = Translation({ 1000, 2000, 3000 });
  auto camera = LookAlong(scene.Centre(), { 0.2, 0.1, 1 }, false);
  auto g = Make(scene, camera);
  ASSERT_EQ(g->GetNumberOfQuads(), 8); // floor(5 * 1.5) + 1
  EXPECT_EQ(g->GetNumberOfTriangles(), 16);
  const double origin[3] = { 1000, 2000, 3000 };
  std::vector<float> xyz, tex, planes;
  g->ExpandTriangles(xyz, tex, planes, origin);
  ASSERT_EQ(xyz.size(), static_cast<size_t>(9 * g->GetNumberOfTriangles()));
  ASSERT_EQ(tex.size(), xyz.size());
  ASSERT_EQ(planes.size(), xyz.size());
  for (vtkIdType t = 0; t < g->GetNumberOfTriangles(); ++t)
  {
    const int quad = static_cast<int>(t / 2);
    for (int k = 0; k < 3; ++k)
    {
      const size_t at = static_cast<size_t>(9 * t + 3 * k);
      // The box at the origin after the shift: positions are the texture coordinates (s, t, r)
      // = (x, y, z) / (3, 4, 5), in index order (u, v) = (0, 1) for the z stack.
      EXPECT_NEAR(xyz[at], tex[at] * 3, 1e-5);
      EXPECT_NEAR(xyz[at + 1], tex[at + 1] * 4, 1e-5);
      EXPECT_NEAR(xyz[at + 2], tex[at + 2] * 5, 1e-5);
      EXPECT_EQ(planes[at], static_cast<float>(g->GetQuadPlane0(quad)));
      EXPECT_EQ(planes[at + 1], static_cast<float>(g->GetQuadPlane1(quad)));
      EXPECT_EQ(planes[at + 2], static_cast<float>(g->GetQuadPlaneWeight(quad)));
      const vtkIdType vertex = g->GetTriangleIndices()[3 * t + k];
      EXPECT_NEAR(xyz[at], g->GetPositions()[3 * vertex] - 1000, 1e-4);
    }
  }
}

//------------------------------------------------------------------------------
// 20. The blend's second stack: a second instance forced to GetSecondAxis() gives that stack's
// quads, back to front and facing the camera, while the view values stay those of the view.
TEST(AxisAlignedSliceGeometry, ForcedAxisForTheSecondStack)
{
  Scene scene = Grid(7, 8, 9, 2);
  const double phi = 44.0 * kPi / 180;
  auto camera = LookAlong(scene.Centre(), { std::cos(phi), std::sin(phi), 0.1 }, false, 60);
  auto major = Make(scene, camera);
  ASSERT_EQ(major->GetMajorAxis(), 0);
  ASSERT_EQ(major->GetSecondAxis(), 1);
  ASSERT_GT(major->GetBlendWeight(), 0.0);
  EXPECT_EQ(major->GetRequiredStacks(), 3);
  vtkNew<vtkAxisAlignedSliceGeometry> second;
  scene.Apply(second);
  second->SetForcedAxis(major->GetSecondAxis());
  second->SetCamera(camera);
  ASSERT_TRUE(second->Update());
  EXPECT_EQ(second->GetMajorAxis(), 0);
  EXPECT_EQ(second->GetSlicingAxis(), 1);
  EXPECT_EQ(second->GetBlendWeight(), major->GetBlendWeight());
  EXPECT_EQ(second->GetNumberOfQuads(), PointCount(8, 2, 1));
  CheckQuads(second, scene, camera);
}

//------------------------------------------------------------------------------
// 21. PrintSelf names every input and what the output holds.
TEST(AxisAlignedSliceGeometry, PrintSelf)
{
  vtkNew<vtkAxisAlignedSliceGeometry> g;
  g->SetCamera(LookAlong({ 0.5, 0.5, 0.5 }, { 0, 0, 1 }, true));
  g->Update();
  std::ostringstream os;
  g->Print(os);
  for (const char* name : { "Dimensions", "CellData", "BoxToWorldMatrix", "SlicesPerVoxel",
         "InterpolationType", "BlendBand", "ForcedAxis", "Camera", "ClippingPlanes", "Cropping",
         "CroppingBox", "MaximumNumberOfSlices", "MajorAxis", "SecondAxis", "BlendWeight",
         "AxisCosines", "RequiredStacks", "SlicingAxis", "QuadSpacing", "NumberOfQuads",
         "NumberOfVertices", "NumberOfTriangles", "UpdateCount", "QuadUpdateCount" })
  {
    EXPECT_NE(os.str().find(name), std::string::npos) << name;
  }
}
