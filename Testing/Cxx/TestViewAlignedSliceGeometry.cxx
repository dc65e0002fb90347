// Unit tests of vtkViewAlignedSliceGeometry: the slice polygons of view-aligned 3D-texture
// slicing. Expectations are closed forms computed here, independently of the class:
// - a plane x.n = t through a box viewed along an axis cuts the face (area = face area);
// - the unit cube cut by x + y + z = s (s in (0, 3)) is a triangle for s <= 1 or s >= 2 and a
//   hexagon in between, of area (√3/2) (s² − 3 (s−1)₊² + 3 (s−2)₊²);
// - the unit cube cut by x + y = s is a rectangle of area √2 min(s, 2 − s);
// - Σ area(k Δ) Δ over the lattice approximates the volume within Δ · max area (the cross-section
//   area of a convex body is unimodal in t, and a Riemann sum of a unimodal function vanishing
//   at both ends errs by at most one step times its maximum).
#include "vtkViewAlignedSliceGeometry.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkSmartPointer.h"

#include "LaminaTestGeometry.h"
#include "LaminaTestSliceGeometry.h"
#include "LaminaTestUtilities.h"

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

const double kSqrt3 = std::sqrt(3.0);
const double kSqrt2 = std::sqrt(2.0);
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Double rounding of the class and of the expectations here: a few hundred ulps of the box size
// at most. 1e-12 relative leaves three orders of margin and still catches any real error (the
// smallest geometric feature the tests look at is 1e-3 of the box).
constexpr double kRelative = 1e-12;

double Positive(double x)
{
  return x > 0.0 ? x : 0.0;
}

// The world-space description of a box: its 8 corners, edge-length sum S and volume.
struct WorldBox
{
  Vec3 Corner[8];
  double Size = 0.0;
  double Volume = 0.0;
};

WorldBox MakeWorldBox(const double b[6], const Mat4& m)
{
  WorldBox w;
  for (int i = 0; i < 8; ++i)
  {
    w.Corner[i] = Apply(m, { b[(i & 1) ? 1 : 0], b[(i & 2) ? 3 : 2], b[(i & 4) ? 5 : 4] });
  }
  const Vec3 e0 = Sub(w.Corner[1], w.Corner[0]);
  const Vec3 e1 = Sub(w.Corner[2], w.Corner[0]);
  const Vec3 e2 = Sub(w.Corner[4], w.Corner[0]);
  w.Size = Norm(e0) + Norm(e1) + Norm(e2);
  w.Volume = std::fabs(Dot(e0, Cross(e1, e2)));
  return w;
}

// One slice of the output, copied.
struct SliceData
{
  SliceData(vtkViewAlignedSliceGeometry* g, int i)
    : K(g->GetSlicePlaneIndex(i))
    , Offset(g->GetSlicePlaneOffset(i))
  {
    AppendVertices(g->GetPositions(), g->GetTextureCoordinates(), g->GetSliceVertexOffset(i),
      g->GetSliceNumberOfVertices(i), this->X, this->T);
  }
  long long K = 0;
  double Offset = 0.0;
  std::vector<Vec3> X;
  std::vector<Vec3> T;
};

std::vector<SliceData> Slices(vtkViewAlignedSliceGeometry* g)
{
  return CopyPolygons<SliceData>(g, g->GetNumberOfSlices());
}

// Signed area about n, taken relative to the first vertex (no cancellation far from the origin).
double SignedArea(const std::vector<Vec3>& x, const Vec3& n)
{
  double twice = 0.0;
  for (size_t i = 1; i + 1 < x.size(); ++i)
  {
    twice += Dot(Cross(Sub(x[i], x[0]), Sub(x[i + 1], x[0])), n);
  }
  return 0.5 * twice;
}

double TotalArea(vtkViewAlignedSliceGeometry* g, const Vec3& n)
{
  double sum = 0.0;
  for (const SliceData& s : Slices(g))
  {
    sum += SignedArea(s.X, n);
  }
  return sum;
}

// A kept half-space (x - Origin).Normal >= 0, world coordinates.
struct HalfSpace
{
  Vec3 Origin;
  Vec3 Normal;
};

// What a scene is, for the invariant checks.
struct Scene
{
  double Bounds[6] = { 0, 1, 0, 1, 0, 1 };
  Mat4 Matrix = Identity();
  Vec3 Normal = { 0, 0, 1 };
  double Spacing = 1.0;
  bool Crop = false;
  double CropBox[6] = { 0, 1, 0, 1, 0, 1 };
  std::vector<HalfSpace> Kept; // clipping and near planes
  double Relative = kRelative;

  void Apply(vtkViewAlignedSliceGeometry* g) const
  {
    g->SetBoxBounds(this->Bounds);
    g->SetBoxToWorldMatrix(ToVTK(this->Matrix));
    g->SetSliceNormal(this->Normal[0], this->Normal[1], this->Normal[2]);
    g->SetSliceSpacing(this->Spacing);
    g->SetCropping(this->Crop);
    g->SetCroppingBox(this->CropBox);
  }
};

// g set up for `scene` (and the clipping planes, if given) and updated. Call inside
// ASSERT_NO_FATAL_FAILURE.
void ApplyAndUpdate(
  const Scene& scene, vtkViewAlignedSliceGeometry* g, vtkPlaneCollection* planes = nullptr)
{
  scene.Apply(g);
  if (planes)
  {
    g->SetClippingPlanes(planes);
  }
  ASSERT_TRUE(g->Update());
}

// How the output lists its slices.
PolygonLayout Layout(vtkViewAlignedSliceGeometry* g)
{
  return { g->GetNumberOfSlices(), [g](int i) { return g->GetSliceVertexOffset(i); },
    [g](int i) { return g->GetSliceNumberOfVertices(i); } };
}

// The invariants every output must satisfy, checked vertex by vertex:
// - each slice has >= 3 vertices, and the flat arrays and the triangle list are consistent;
// - offsets are k Δ, strictly increasing (back to front);
// - every vertex is on its plane, |x.n − kΔ| <= rel (S + |x|);
// - every vertex is on the (cropped) box surface or on a clipping plane, inside the box and in
//   every kept half-space;
// - texture coordinates map back to the world position through the matrix;
// - the polygon is strictly convex and counter-clockwise about n (every turn > 0), with no two
//   vertices closer than 1e-9 S.
void CheckInvariants(vtkViewAlignedSliceGeometry* g, const Scene& scene)
{
  const Vec3 n = Unit(scene.Normal);
  const WorldBox box = MakeWorldBox(scene.Bounds, scene.Matrix);
  double effective[6];
  std::copy(scene.Bounds, scene.Bounds + 6, effective);
  if (scene.Crop)
  {
    for (int a = 0; a < 3; ++a)
    {
      effective[2 * a] = std::max(effective[2 * a], scene.CropBox[2 * a]);
      effective[2 * a + 1] = std::min(effective[2 * a + 1], scene.CropBox[2 * a + 1]);
    }
  }
  const double S = box.Size;
  const double rel = scene.Relative;
  const std::vector<SliceData> slices = Slices(g);
  ASSERT_NO_FATAL_FAILURE(CheckPolygonLayout(g, Layout(g), slices, &SliceData::X, "slice"));

  for (size_t i = 0; i < slices.size(); ++i)
  {
    const SliceData& s = slices[i];
    EXPECT_EQ(s.Offset, static_cast<double>(s.K) * scene.Spacing) << "slice " << i;
    if (i > 0)
    {
      EXPECT_GT(s.K, slices[i - 1].K) << "slice " << i << " not back to front";
      EXPECT_GT(s.Offset, slices[i - 1].Offset);
    }
    const size_t m = s.X.size();
    for (size_t v = 0; v < m; ++v)
    {
      const Vec3& x = s.X[v];
      const Vec3& t = s.T[v];
      const double scale = S + Norm(x);
      EXPECT_LE(std::fabs(Dot(x, n) - s.Offset), rel * scale)
        << "slice " << i << " vertex " << v << " off its plane";

      // Back through the matrix: p = lo + t (hi − lo), x = M p.
      Vec3 p;
      for (int a = 0; a < 3; ++a)
      {
        p[a] = scene.Bounds[2 * a] + t[a] * (scene.Bounds[2 * a + 1] - scene.Bounds[2 * a]);
      }
      const Vec3 back = Apply(scene.Matrix, p);
      EXPECT_LE(Norm(Sub(back, x)), rel * scale) << "slice " << i << " vertex " << v;

      bool onSurface = false;
      for (int a = 0; a < 3; ++a)
      {
        const double lo = effective[2 * a], hi = effective[2 * a + 1];
        const double tol = rel * std::max({ hi - lo, std::fabs(lo), std::fabs(hi) });
        EXPECT_GE(p[a], lo - tol) << "slice " << i << " vertex " << v << " outside the box";
        EXPECT_LE(p[a], hi + tol) << "slice " << i << " vertex " << v << " outside the box";
        onSurface = onSurface || std::fabs(p[a] - lo) <= tol || std::fabs(p[a] - hi) <= tol;
      }
      for (const HalfSpace& h : scene.Kept)
      {
        const double d = Dot(Sub(x, h.Origin), Unit(h.Normal));
        EXPECT_GE(d, -rel * (scale + Norm(h.Origin)))
          << "slice " << i << " vertex " << v << " in a clipped half-space";
        onSurface = onSurface || std::fabs(d) <= rel * (scale + Norm(h.Origin));
      }
      EXPECT_TRUE(onSurface) << "slice " << i << " vertex " << v
                             << " neither on the box surface nor on a clipping plane";

      // Strict convexity and counter-clockwise turn at vertex v.
      const Vec3 e1 = Sub(s.X[(v + 1) % m], x);
      const Vec3 e0 = Sub(x, s.X[(v + m - 1) % m]);
      EXPECT_GT(Norm(e1), 1e-9 * S) << "slice " << i << " duplicate vertex " << v;
      EXPECT_GT(Dot(Cross(e0, e1), n), 1e-9 * Norm(e0) * Norm(e1))
        << "slice " << i << " vertex " << v << ": collinear or clockwise";
      for (size_t w = v + 1; w < m; ++w)
      {
        EXPECT_GT(Norm(Sub(s.X[w], x)), 1e-9 * S) << "slice " << i << " duplicate vertices";
      }
    }
    EXPECT_GT(SignedArea(s.X, n), 0.0) << "slice " << i << " wound clockwise";
  }
}

// Cross-section area of the unit cube by x + y + z = s.
double DiagonalArea(double s)
{
  return 0.5 * kSqrt3 *
    (s * s - 3.0 * Positive(s - 1.0) * Positive(s - 1.0) +
      3.0 * Positive(s - 2.0) * Positive(s - 2.0));
}

// Number of lattice planes k Δ strictly inside (lo, hi).
long long PlanesInside(double lo, double hi, double spacing)
{
  long long count = 0;
  for (long long k = static_cast<long long>(std::floor(lo / spacing)) - 1;
       static_cast<double>(k) * spacing < hi + spacing; ++k)
  {
    const double t = static_cast<double>(k) * spacing;
    count += (t > lo && t < hi) ? 1 : 0;
  }
  return count;
}
}

//------------------------------------------------------------------------------
// 1. A view along any of the six axis directions: every slice is the face, a 4-gon of area 1.
TEST(ViewAlignedSliceGeometry, AxisAlignedViewGivesFaceQuads)
{
  const Vec3 axes[6] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 },
    { 0, 0, -1 } };
  for (const Vec3& axis : axes)
  {
    Scene scene;
    scene.Normal = axis;
    scene.Spacing = 0.1;
    vtkNew<vtkViewAlignedSliceGeometry> g;
    ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
    // x.n ranges over (0, 1) or (−1, 0): planes k = 1..9 or −9..−1, the faces excluded.
    ASSERT_EQ(g->GetNumberOfSlices(), 9);
    const long long firstK = (axis[0] + axis[1] + axis[2]) > 0 ? 1 : -9;
    for (int i = 0; i < 9; ++i)
    {
      EXPECT_EQ(g->GetSliceNumberOfVertices(i), 4);
      EXPECT_EQ(g->GetSlicePlaneIndex(i), firstK + i);
    }
    for (const SliceData& s : Slices(g))
    {
      EXPECT_NEAR(SignedArea(s.X, axis), 1.0, 1e-14);
    }
    CheckInvariants(g, scene);
  }

  // A scaled, translated box viewed along z: [0.25, 2.25] x [0, 3] x [0.25, 4.25] in world.
  Scene scene;
  scene.Matrix = Multiply(Translation({ 0.25, 0, 0.25 }), Diagonal(2, 3, 4));
  scene.Spacing = 0.5;
  vtkNew<vtkViewAlignedSliceGeometry> g;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
  ASSERT_EQ(g->GetNumberOfSlices(), 8); // z = 0.5 .. 4.0
  for (const SliceData& s : Slices(g))
  {
    EXPECT_EQ(s.X.size(), 4u);
    EXPECT_NEAR(SignedArea(s.X, { 0, 0, 1 }), 6.0, 1e-13);
    for (const Vec3& t : s.T)
    {
      EXPECT_NEAR(t[2], (s.Offset - 0.25) / 4.0, 1e-15); // r = (z − z0) / depth
    }
  }
  CheckInvariants(g, scene);
}

//------------------------------------------------------------------------------
// 2. Views along the eight cube diagonals: triangles near the corners, hexagons in the middle,
// areas (√3/2)(s² − 3(s−1)₊² + 3(s−2)₊²). With Δ = √3/30 the planes pass exactly through the
// corners at s = 1 and s = 2 (vertices shared by three edges must not duplicate).
TEST(ViewAlignedSliceGeometry, DiagonalViewTrianglesAndHexagons)
{
  for (int sign = 0; sign < 8; ++sign)
  {
    const Vec3 n =
      Unit({ (sign & 1) ? -1.0 : 1.0, (sign & 2) ? -1.0 : 1.0, (sign & 4) ? -1.0 : 1.0 });
    // The lowest corner along n: where s = 0.
    double lowest = 0.0;
    for (int c = 0; c < 8; ++c)
    {
      lowest =
        std::min(lowest, Dot({ double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1) }, n));
    }
    for (double spacing : { kSqrt3 / 30.0, 0.0123 })
    {
      Scene scene;
      scene.Normal = n;
      scene.Spacing = spacing;
      vtkNew<vtkViewAlignedSliceGeometry> g;
      ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
      CheckInvariants(g, scene);
      const std::vector<SliceData> slices = Slices(g);
      if (spacing == kSqrt3 / 30.0)
      {
        ASSERT_EQ(slices.size(), 29u) << "sign " << sign; // s = 0.1, 0.2, ..., 2.9
      }
      else
      {
        EXPECT_EQ(
          static_cast<long long>(slices.size()), PlanesInside(lowest, lowest + kSqrt3, spacing));
      }
      int triangles = 0, hexagons = 0;
      for (const SliceData& s : slices)
      {
        const double t = kSqrt3 * (s.Offset - lowest);
        const size_t expected = (t <= 1.0 + 1e-9 || t >= 2.0 - 1e-9) ? 3u : 6u;
        EXPECT_EQ(s.X.size(), expected) << "s = " << t;
        EXPECT_NEAR(SignedArea(s.X, n), DiagonalArea(t), 1e-12) << "s = " << t;
        triangles += s.X.size() == 3 ? 1 : 0;
        hexagons += s.X.size() == 6 ? 1 : 0;
      }
      if (spacing == kSqrt3 / 30.0)
      {
        EXPECT_EQ(triangles, 20); // s = 0.1 .. 1.0 and 2.0 .. 2.9
        EXPECT_EQ(hexagons, 9);   // s = 1.1 .. 1.9
      }
    }
  }
}

//------------------------------------------------------------------------------
// 3. A view along a face diagonal: planes x + y = k/10 contain box edges at k = 10 (four corners
// on the plane, no duplicate); every slice a rectangle of area √2 min(s, 2 − s).
TEST(ViewAlignedSliceGeometry, FaceDiagonalViewRectangles)
{
  Scene scene;
  scene.Normal = Unit({ 1, 1, 0 });
  scene.Spacing = kSqrt2 / 20.0;
  vtkNew<vtkViewAlignedSliceGeometry> g;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
  CheckInvariants(g, scene);
  const std::vector<SliceData> slices = Slices(g);
  ASSERT_EQ(slices.size(), 19u);
  for (const SliceData& s : slices)
  {
    const double t = kSqrt2 * s.Offset;
    EXPECT_EQ(s.X.size(), 4u) << "s = " << t;
    EXPECT_NEAR(SignedArea(s.X, scene.Normal), kSqrt2 * std::min(t, 2.0 - t), 1e-12);
  }
}

//------------------------------------------------------------------------------
// 4. Random oblique boxes (rotation, anisotropic spacing, origin, prop matrix) and views: all
// invariants hold, 3..6 vertices per slice, consecutive planes exactly one step apart, and
// Σ area Δ = volume within Δ max area.
TEST(ViewAlignedSliceGeometry, RandomBoxesSatisfyInvariants)
{
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial)
  {
    Scene scene;
    const double b[6] = { -0.5, 20.5 + 10 * u(rng), -0.5, 15.5, -0.5, 7.5 + 5 * u(rng) };
    std::copy(b, b + 6, scene.Bounds);
    const Mat4 direction = Rotation({ u(rng), u(rng), u(rng) }, 3.0 * u(rng));
    const Mat4 spacing = Diagonal(1.0 + 0.5 * u(rng), 1.0 + 0.5 * u(rng), 2.0 + u(rng));
    const Mat4 prop = Multiply(Translation({ 50 * u(rng), 50 * u(rng), 50 * u(rng) }),
      Rotation({ u(rng), u(rng), u(rng) }, 3.0 * u(rng)));
    scene.Matrix = Multiply(prop,
      Multiply(
        Translation({ 10 * u(rng), 10 * u(rng), 10 * u(rng) }), Multiply(direction, spacing)));
    scene.Normal = { u(rng), u(rng), u(rng) };
    scene.Spacing = 0.2 + 0.8 * (u(rng) + 1.0);
    vtkNew<vtkViewAlignedSliceGeometry> g;
    ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
    CheckInvariants(g, scene);

    const Vec3 n = Unit(scene.Normal);
    const WorldBox box = MakeWorldBox(scene.Bounds, scene.Matrix);
    double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
    for (const Vec3& c : box.Corner)
    {
      lo = std::min(lo, Dot(c, n));
      hi = std::max(hi, Dot(c, n));
    }
    const std::vector<SliceData> slices = Slices(g);
    EXPECT_EQ(static_cast<long long>(slices.size()), PlanesInside(lo, hi, scene.Spacing));
    double sum = 0.0, maxArea = 0.0;
    for (size_t i = 0; i < slices.size(); ++i)
    {
      EXPECT_GE(slices[i].X.size(), 3u);
      EXPECT_LE(slices[i].X.size(), 6u);
      if (i > 0)
      {
        EXPECT_EQ(slices[i].K, slices[i - 1].K + 1);
        EXPECT_NEAR(slices[i].Offset - slices[i - 1].Offset, scene.Spacing,
          1e-13 * (std::fabs(lo) + std::fabs(hi)));
      }
      const double area = SignedArea(slices[i].X, n);
      sum += area * scene.Spacing;
      maxArea = std::max(maxArea, area);
    }
    EXPECT_LE(std::fabs(sum - box.Volume), scene.Spacing * maxArea) << "trial " << trial;
  }
}

//------------------------------------------------------------------------------
// 5. Σ area Δ converges to the volume: within Δ max area at each Δ, and the error shrinks.
TEST(ViewAlignedSliceGeometry, VolumeSumConverges)
{
  Scene scene;
  scene.Bounds[1] = 2.0;
  scene.Bounds[3] = 3.0;
  scene.Bounds[5] = 4.0;
  scene.Matrix = Multiply(Translation({ 1.3, -0.7, 2.9 }), Rotation({ 1, 2, 3 }, 0.7));
  scene.Normal = { 0.3, -0.5, 0.8 };
  double previous = VTK_DOUBLE_MAX;
  for (double spacing : { 0.2, 0.05, 0.0125 })
  {
    scene.Spacing = spacing;
    vtkNew<vtkViewAlignedSliceGeometry> g;
    ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
    double maxArea = 0.0;
    for (const SliceData& s : Slices(g))
    {
      maxArea = std::max(maxArea, SignedArea(s.X, Unit(scene.Normal)));
    }
    const double error = std::fabs(TotalArea(g, Unit(scene.Normal)) * spacing - 24.0);
    EXPECT_LE(error, spacing * maxArea) << "Δ = " << spacing;
    EXPECT_LT(error, previous) << "Δ = " << spacing;
    previous = error;
  }
}

//------------------------------------------------------------------------------
// 6. Back to front: the first slice is the farthest from the camera, offsets increase by exactly
// Δ (planes k, k+1, ...), and the slices' distances from the camera decrease.
TEST(ViewAlignedSliceGeometry, BackToFrontOrderAndSpacing)
{
  vtkNew<vtkCamera> camera;
  camera->SetFocalPoint(0.5, 0.5, 0.5);
  camera->SetPosition(0.5 + 3.0, 0.5 + 2.0, 0.5 + 6.0); // distance 7
  camera->SetClippingRange(1.0, 20.0);
  vtkNew<vtkViewAlignedSliceGeometry> g;
  g->SetCamera(camera);
  g->SetSliceSpacing(0.03125); // 2^-5: offsets k Δ exact
  ASSERT_TRUE(g->Update());
  double dop[3];
  camera->GetDirectionOfProjection(dop);
  const Vec3 n = { -dop[0], -dop[1], -dop[2] };
  const Vec3 eye = { 3.5, 2.5, 6.5 };
  Scene scene;
  scene.Normal = n;
  scene.Spacing = 0.03125;
  CheckInvariants(g, scene);
  const std::vector<SliceData> slices = Slices(g);
  ASSERT_GT(slices.size(), 40u);
  double previousDistance = VTK_DOUBLE_MAX;
  for (size_t i = 0; i < slices.size(); ++i)
  {
    if (i > 0)
    {
      EXPECT_EQ(slices[i].K, slices[i - 1].K + 1);
      EXPECT_EQ(slices[i].Offset - slices[i - 1].Offset, 0.03125);
    }
    // Distance along the view direction from the eye to the slice plane.
    const double distance = Dot(Sub(slices[i].X[0], eye), { dop[0], dop[1], dop[2] });
    EXPECT_LT(distance, previousDistance);
    EXPECT_NEAR(distance, Dot(eye, n) - slices[i].Offset, 1e-13);
    previousDistance = distance;
  }
}

//------------------------------------------------------------------------------
// 7. The lattice is anchored at the world origin: moving the camera along n changes nothing;
// moving the box by Δ/3 along n keeps every plane on the lattice; moving it by exactly Δ moves
// every slice one plane up, the polygons translated by Δ n.
TEST(ViewAlignedSliceGeometry, LatticeInvariance)
{
  const Vec3 n = Unit({ 0.2, 0.9, -0.4 });
  const double spacing = 0.0625;
  Scene scene;
  scene.Matrix = Multiply(Translation({ 0.3, 0.1, -0.2 }), Rotation({ 1, 1, 0 }, 0.4));
  scene.Normal = n;
  scene.Spacing = spacing;

  // Two cameras 5 and 50 away along n: their near planes miss the box.
  auto slicesFrom = [&](double distance)
  {
    vtkNew<vtkCamera> camera;
    camera->SetFocalPoint(0.5, 0.5, 0.5);
    camera->SetPosition(0.5 + distance * n[0], 0.5 + distance * n[1], 0.5 + distance * n[2]);
    camera->SetClippingRange(0.5 * distance, 2.0 * distance);
    vtkNew<vtkViewAlignedSliceGeometry> g;
    scene.Apply(g);
    g->SetCamera(camera);
    EXPECT_TRUE(g->Update());
    const long long firstK = g->GetNumberOfSlices() > 0 ? g->GetSlicePlaneIndex(0) : -1;
    return std::make_pair(
      std::vector<double>(g->GetPositions(), g->GetPositions() + 3 * g->GetNumberOfVertices()),
      std::vector<long long>{ firstK, g->GetNumberOfSlices() });
  };
  const auto near = slicesFrom(5.0);
  const auto far = slicesFrom(50.0);
  ASSERT_FALSE(near.first.empty());
  EXPECT_EQ(near.first, far.first); // bit for bit
  EXPECT_EQ(near.second, far.second);

  vtkNew<vtkViewAlignedSliceGeometry> g0;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g0));
  const std::vector<SliceData> base = Slices(g0);

  Scene third = scene;
  third.Matrix = Multiply(Translation(Scale(n, spacing / 3.0)), scene.Matrix);
  vtkNew<vtkViewAlignedSliceGeometry> g1;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(third, g1));
  CheckInvariants(g1, third); // every vertex on x.n = k Δ: the planes stayed on the lattice
  const std::vector<SliceData> moved = Slices(g1);
  ASSERT_FALSE(moved.empty());
  ASSERT_FALSE(base.empty());
  EXPECT_LE(
    std::abs(static_cast<long long>(moved.size()) - static_cast<long long>(base.size())), 1);
  EXPECT_LE(std::abs(moved.front().K - base.front().K), 1);

  Scene step = scene;
  step.Matrix = Multiply(Translation(Scale(n, spacing)), scene.Matrix);
  vtkNew<vtkViewAlignedSliceGeometry> g2;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(step, g2));
  const std::vector<SliceData> stepped = Slices(g2);
  ASSERT_EQ(stepped.size(), base.size());
  for (size_t i = 0; i < base.size(); ++i)
  {
    EXPECT_EQ(stepped[i].K, base[i].K + 1);
    ASSERT_EQ(stepped[i].X.size(), base[i].X.size());
    for (size_t v = 0; v < base[i].X.size(); ++v)
    {
      EXPECT_LE(Norm(Sub(stepped[i].X[v], Add(base[i].X[v], Scale(n, spacing)))), 1e-13);
      EXPECT_LE(Norm(Sub(stepped[i].T[v], base[i].T[v])), 1e-13);
    }
  }
}

//------------------------------------------------------------------------------
// 8. Texture coordinates of an index-space box (the cell box of a 64 x 32 x 16 volume) map back
// to the world through spacing, direction, origin and prop matrix; checked inside
// CheckInvariants, and here against the inverse matrix as well.
TEST(ViewAlignedSliceGeometry, TextureCoordinatesMapToWorld)
{
  Scene scene;
  const double b[6] = { -0.5, 63.5, -0.5, 31.5, -0.5, 15.5 };
  std::copy(b, b + 6, scene.Bounds);
  scene.Matrix = Multiply(Multiply(Translation({ 5, -3, 2 }), Rotation({ 0, 0, 1 }, 0.3)),
    Multiply(
      Translation({ 10, -20, 5 }), Multiply(Rotation({ 1, 2, 3 }, 0.5), Diagonal(0.7, 1.3, 2.1))));
  scene.Normal = { 0.1, 0.7, 0.7 };
  scene.Spacing = 0.35;
  vtkNew<vtkViewAlignedSliceGeometry> g;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
  ASSERT_GT(g->GetNumberOfSlices(), 100);
  CheckInvariants(g, scene);

  vtkNew<vtkMatrix4x4> inverse;
  vtkMatrix4x4::Invert(ToVTK(scene.Matrix), inverse);
  for (const SliceData& s : Slices(g))
  {
    for (size_t v = 0; v < s.X.size(); ++v)
    {
      const double x[4] = { s.X[v][0], s.X[v][1], s.X[v][2], 1.0 };
      double p[4];
      inverse->MultiplyPoint(x, p);
      for (int a = 0; a < 3; ++a)
      {
        EXPECT_NEAR((p[a] - b[2 * a]) / (b[2 * a + 1] - b[2 * a]), s.T[v][a], 1e-12);
      }
    }
  }
}

//------------------------------------------------------------------------------
// 9. A reflecting matrix (x -> 1 − x maps the unit cube onto itself, determinant −1): the world
// polygons are the same as for the identity, still counter-clockwise from +n, with s -> 1 − s.
TEST(ViewAlignedSliceGeometry, ReflectionKeepsCounterClockwise)
{
  Scene plain;
  plain.Normal = { 0.3, 0.4, 0.5 };
  plain.Spacing = 0.05;
  Scene mirror = plain;
  mirror.Matrix = Multiply(Translation({ 1, 0, 0 }), Diagonal(-1, 1, 1));
  vtkNew<vtkViewAlignedSliceGeometry> g0;
  vtkNew<vtkViewAlignedSliceGeometry> g1;
  plain.Apply(g0);
  mirror.Apply(g1);
  ASSERT_TRUE(g0->Update());
  ASSERT_TRUE(g1->Update());
  CheckInvariants(g1, mirror); // includes counter-clockwise about n
  const std::vector<SliceData> a = Slices(g0);
  const std::vector<SliceData> b = Slices(g1);
  ASSERT_EQ(a.size(), b.size());
  const Vec3 n = Unit(plain.Normal);
  for (size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(a[i].K, b[i].K);
    ASSERT_EQ(a[i].X.size(), b[i].X.size());
    EXPECT_NEAR(SignedArea(a[i].X, n), SignedArea(b[i].X, n), 1e-14);
    for (size_t v = 0; v < a[i].X.size(); ++v)
    {
      // The same vertex somewhere in the mirrored polygon, with its s mirrored.
      bool found = false;
      for (size_t w = 0; w < b[i].X.size(); ++w)
      {
        if (Norm(Sub(a[i].X[v], b[i].X[w])) <= 1e-14)
        {
          found = true;
          EXPECT_NEAR(b[i].T[w][0], 1.0 - a[i].T[v][0], 1e-14);
        }
      }
      EXPECT_TRUE(found) << "slice " << i << " vertex " << v;
    }
  }

  // A mirrored direction matrix with a rotation (determinant −1) on an oblique box.
  Scene oblique;
  oblique.Matrix = Multiply(Rotation({ 1, -2, 0.5 }, 1.1), Diagonal(1.5, -0.8, 1.2));
  oblique.Normal = { -0.2, 0.3, 0.9 };
  oblique.Spacing = 0.04;
  vtkNew<vtkViewAlignedSliceGeometry> g2;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(oblique, g2));
  ASSERT_GT(g2->GetNumberOfSlices(), 20);
  CheckInvariants(g2, oblique);
}

//------------------------------------------------------------------------------
// 10. Clipping planes: half the cube removed halves every slice; the kept vertices satisfy the
// planes; the diagonal view cut by the symmetry plane x = y keeps exactly half of each slice.
TEST(ViewAlignedSliceGeometry, ClippingPlanes)
{
  vtkNew<vtkPlane> half;
  half->SetOrigin(0.5, 0.5, 0.5);
  half->SetNormal(1, 0, 0);
  vtkNew<vtkPlaneCollection> planes;
  planes->AddItem(half);

  Scene axis;
  axis.Spacing = 0.1;
  axis.Kept = { { { 0.5, 0.5, 0.5 }, { 1, 0, 0 } } };
  vtkNew<vtkViewAlignedSliceGeometry> g;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(axis, g, planes));
  ASSERT_EQ(g->GetNumberOfSlices(), 9);
  CheckInvariants(g, axis);
  for (const SliceData& s : Slices(g))
  {
    EXPECT_EQ(s.X.size(), 4u);
    EXPECT_NEAR(SignedArea(s.X, { 0, 0, 1 }), 0.5, 1e-14);
    for (const Vec3& x : s.X)
    {
      EXPECT_GE(x[0], 0.5);
    }
  }
  EXPECT_NEAR(TotalArea(g, { 0, 0, 1 }), 4.5, 1e-13); // half of 9

  // A second plane y >= 0.5: quarters.
  vtkNew<vtkPlane> quarter;
  quarter->SetOrigin(0.5, 0.5, 0.5);
  quarter->SetNormal(0, 1, 0);
  planes->AddItem(quarter);
  axis.Kept.push_back({ { 0.5, 0.5, 0.5 }, { 0, 1, 0 } });
  ASSERT_TRUE(g->Update());
  CheckInvariants(g, axis);
  EXPECT_NEAR(TotalArea(g, { 0, 0, 1 }), 2.25, 1e-13);

  // Diagonal view, symmetry plane x − y >= 0 through the centre: each slice exactly halved;
  // triangles stay triangles (the plane passes through a vertex), hexagons become pentagons.
  Scene diagonal;
  diagonal.Normal = Unit({ 1, 1, 1 });
  diagonal.Spacing = kSqrt3 / 30.0;
  vtkNew<vtkViewAlignedSliceGeometry> full;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(diagonal, full));
  const std::vector<SliceData> whole = Slices(full);

  vtkNew<vtkPlane> symmetry;
  symmetry->SetOrigin(0.5, 0.5, 0.5);
  symmetry->SetNormal(1, -1, 0);
  vtkNew<vtkPlaneCollection> symmetryPlanes;
  symmetryPlanes->AddItem(symmetry);
  diagonal.Kept = { { { 0.5, 0.5, 0.5 }, { 1, -1, 0 } } };
  vtkNew<vtkViewAlignedSliceGeometry> cut;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(diagonal, cut, symmetryPlanes));
  CheckInvariants(cut, diagonal);
  const std::vector<SliceData> halves = Slices(cut);
  ASSERT_EQ(halves.size(), whole.size());
  for (size_t i = 0; i < halves.size(); ++i)
  {
    const double t = kSqrt3 * halves[i].Offset;
    EXPECT_EQ(halves[i].X.size(), (t <= 1.0 + 1e-9 || t >= 2.0 - 1e-9) ? 3u : 5u) << "s = " << t;
    EXPECT_NEAR(SignedArea(halves[i].X, diagonal.Normal),
      0.5 * SignedArea(whole[i].X, diagonal.Normal), 1e-13);
  }

  // Planes on the faces of a rotated box, keeping all of it: vertices on those faces lie on the
  // planes within rounding (either side) and must be kept, not dropped or doubled.
  Scene rotated;
  rotated.Matrix = Multiply(Translation({ 0.1, 0.2, 0.3 }), Rotation({ 1, 2, 3 }, 0.9));
  rotated.Normal = { 0.3, -0.2, 0.9 };
  rotated.Spacing = 0.01;
  vtkNew<vtkViewAlignedSliceGeometry> unclipped;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(rotated, unclipped));
  vtkNew<vtkPlaneCollection> facePlanes;
  for (int a = 0; a < 3; ++a)
  {
    for (int side = 0; side < 2; ++side)
    {
      Vec3 p = { 0.5, 0.5, 0.5 };
      p[a] = side;
      Vec3 inward = { 0, 0, 0 };
      inward[a] = side ? -1.0 : 1.0;
      const Vec3 origin = Apply(rotated.Matrix, p);
      const Vec3 normal = Sub(Apply(rotated.Matrix, Add(p, inward)), origin);
      vtkNew<vtkPlane> face;
      face->SetOrigin(origin[0], origin[1], origin[2]);
      face->SetNormal(normal[0], normal[1], normal[2]);
      facePlanes->AddItem(face);
      rotated.Kept.push_back({ origin, normal });
    }
  }
  vtkNew<vtkViewAlignedSliceGeometry> onFaces;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(rotated, onFaces, facePlanes));
  CheckInvariants(onFaces, rotated);
  const std::vector<SliceData> a = Slices(unclipped);
  const std::vector<SliceData> b = Slices(onFaces);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(a[i].X.size(), b[i].X.size()) << "slice " << i;
    EXPECT_NEAR(
      SignedArea(a[i].X, Unit(rotated.Normal)), SignedArea(b[i].X, Unit(rotated.Normal)), 1e-14);
  }

  // A plane keeping nothing of the box: no slices, and no error.
  vtkNew<vtkPlane> away;
  away->SetOrigin(2, 0, 0);
  away->SetNormal(1, 0, 0);
  vtkNew<vtkPlaneCollection> awayPlanes;
  awayPlanes->AddItem(away);
  g->SetClippingPlanes(awayPlanes);
  ErrorObserver errors(g);
  EXPECT_TRUE(g->Update());
  EXPECT_EQ(g->GetNumberOfSlices(), 0);
  EXPECT_EQ(g->GetNumberOfTriangles(), 0);
  EXPECT_EQ(errors.Count, 0);
}

//------------------------------------------------------------------------------
// 11. Cropping: slices cover box ∩ cropping box, texture coordinates stay normalized over the
// whole box.
TEST(ViewAlignedSliceGeometry, CroppingBox)
{
  Scene scene;
  const double b[6] = { 0, 2, 0, 2, 0, 2 };
  const double crop[6] = { 0.5, 1.5, -1, 3, 0, 1 }; // y wider than the box: clamped
  std::copy(b, b + 6, scene.Bounds);
  std::copy(crop, crop + 6, scene.CropBox);
  scene.Crop = true;
  scene.Spacing = 0.25;
  vtkNew<vtkViewAlignedSliceGeometry> g;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
  CheckInvariants(g, scene);
  const std::vector<SliceData> slices = Slices(g);
  ASSERT_EQ(slices.size(), 3u); // z = 0.25, 0.5, 0.75 inside (0, 1)
  for (const SliceData& s : slices)
  {
    EXPECT_EQ(s.X.size(), 4u);
    EXPECT_NEAR(SignedArea(s.X, { 0, 0, 1 }), 1.0 * 2.0, 1e-14);
    for (size_t v = 0; v < 4; ++v)
    {
      EXPECT_TRUE(s.X[v][0] == 0.5 || s.X[v][0] == 1.5);
      EXPECT_TRUE(s.T[v][0] == 0.25 || s.T[v][0] == 0.75);
      EXPECT_EQ(s.T[v][2], s.X[v][2] / 2.0);
    }
  }

  // An oblique view of the cropped box: Σ area Δ = cropped volume 2 within Δ max area.
  scene.Normal = { 0.4, -0.3, 0.8 };
  scene.Spacing = 0.02;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
  CheckInvariants(g, scene);
  double maxArea = 0.0;
  for (const SliceData& s : Slices(g))
  {
    maxArea = std::max(maxArea, SignedArea(s.X, Unit(scene.Normal)));
  }
  EXPECT_NEAR(TotalArea(g, Unit(scene.Normal)) * scene.Spacing, 2.0, scene.Spacing * maxArea);

  // A cropping box beside the volume: nothing to slice, not an error.
  const double beside[6] = { 3, 4, 0, 1, 0, 1 };
  g->SetCroppingBox(beside);
  ErrorObserver errors(g);
  EXPECT_TRUE(g->Update());
  EXPECT_EQ(g->GetNumberOfSlices(), 0);
  EXPECT_EQ(errors.Count, 0);
}

//------------------------------------------------------------------------------
// 12. A perspective camera inside the box: nothing in front of the near plane, the slices
// behind it whole, the last slice the last lattice plane before the near plane. A parallel
// camera gives the same. An oblique near plane cuts the polygons themselves.
TEST(ViewAlignedSliceGeometry, CameraInsideBox)
{
  Scene scene;
  const double b[6] = { 0, 10, 0, 10, 0, 10 };
  std::copy(b, b + 6, scene.Bounds);
  scene.Spacing = 0.5;
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    vtkNew<vtkCamera> camera;
    camera->SetPosition(5, 5, 5);
    camera->SetFocalPoint(6, 7, 8);
    camera->SetClippingRange(0.5, 100.0);
    camera->SetParallelProjection(parallel != 0);
    vtkNew<vtkViewAlignedSliceGeometry> g;
    scene.Apply(g);
    g->SetCamera(camera);
    ASSERT_TRUE(g->Update());
    double dop[3];
    camera->GetDirectionOfProjection(dop);
    const Vec3 d = { dop[0], dop[1], dop[2] };
    scene.Normal = Scale(d, -1.0);
    scene.Kept = { { Add({ 5, 5, 5 }, Scale(d, 0.5)), d } };
    CheckInvariants(g, scene);
    const std::vector<SliceData> slices = Slices(g);
    ASSERT_FALSE(slices.empty());
    const double nearOffset = Dot({ 5, 5, 5 }, scene.Normal) - 0.5; // x.n of the near plane
    EXPECT_EQ(slices.back().K, static_cast<long long>(std::floor(nearOffset / 0.5)));
    for (const SliceData& s : slices)
    {
      for (const Vec3& x : s.X)
      {
        EXPECT_GE(Dot(Sub(x, { 5, 5, 5 }), d), 0.5 - 1e-12); // behind the near plane
      }
    }
    // Without the near plane the slices reach the far side of the box (more of them).
    g->NearPlaneClippingOff();
    ASSERT_TRUE(g->Update());
    EXPECT_GT(g->GetNumberOfSlices(), static_cast<int>(slices.size()) + 5);
    scene.Kept.clear();
  }

  // An oblique near plane x >= 5 under a view along (0.3, 0.2, 0.93): polygons cut; the half box
  // (volume 500) is what remains.
  Scene oblique = scene;
  oblique.Normal = { 0.3, 0.2, 0.93 };
  oblique.Spacing = 0.1;
  oblique.Kept = { { { 5, 5, 5 }, { 1, 0, 0 } } };
  vtkNew<vtkViewAlignedSliceGeometry> g;
  oblique.Apply(g);
  g->SetNearPlaneOrigin(5, 5, 5);
  g->SetNearPlaneNormal(1, 0, 0);
  g->NearPlaneClippingOn();
  ASSERT_TRUE(g->Update());
  CheckInvariants(g, oblique);
  double maxArea = 0.0;
  for (const SliceData& s : Slices(g))
  {
    maxArea = std::max(maxArea, SignedArea(s.X, Unit(oblique.Normal)));
  }
  EXPECT_NEAR(TotalArea(g, Unit(oblique.Normal)) * 0.1, 500.0, 0.1 * maxArea);
}

//------------------------------------------------------------------------------
// 13. Flat and degenerate boxes: the point extent of a one-slice volume (zero thickness) and a
// box thinner than 1e-12 of its size are flat: no slices, no error, whatever the view. Its cell
// box [-0.5, 0.5] slices normally. A box between two lattice planes has no slice.
TEST(ViewAlignedSliceGeometry, FlatAndDegenerateBoxes)
{
  const Vec3 views[3] = { { 0, 0, 1 }, { 1, 0, 0 }, { 1, 1, 1 } };
  for (double thickness : { 0.0, 1e-13 })
  {
    for (const Vec3& view : views)
    {
      vtkNew<vtkViewAlignedSliceGeometry> g;
      ErrorObserver errors(g);
      g->SetBoxBounds(0, 63, 0, 63, 0, thickness);
      g->SetSliceNormal(view[0], view[1], view[2]);
      g->SetSliceSpacing(0.01);
      EXPECT_TRUE(g->Update());
      EXPECT_EQ(g->GetNumberOfSlices(), 0);
      EXPECT_EQ(g->GetNumberOfVertices(), 0);
      EXPECT_EQ(errors.Count, 0) << errors.Message;
    }
  }

  // The same one-slice volume as its cell box, z spacing 2: slices through the 2-thick slab.
  Scene cell;
  const double b[6] = { -0.5, 63.5, -0.5, 63.5, -0.5, 0.5 };
  std::copy(b, b + 6, cell.Bounds);
  cell.Matrix = Diagonal(1, 1, 2);
  cell.Normal = { 0, 0, 1 };
  cell.Spacing = 0.25;
  vtkNew<vtkViewAlignedSliceGeometry> g;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(cell, g));
  EXPECT_EQ(g->GetNumberOfSlices(), 7); // z in (−1, 1): −0.75 .. 0.75
  CheckInvariants(g, cell);
  for (const SliceData& s : Slices(g))
  {
    EXPECT_NEAR(SignedArea(s.X, { 0, 0, 1 }), 64.0 * 64.0, 1e-9);
  }

  // A slab z in [0.02, 0.07] between the planes z = 0 and z = 0.1: no slice, no error.
  vtkNew<vtkViewAlignedSliceGeometry> between;
  ErrorObserver errors(between);
  between->SetBoxBounds(0, 1, 0, 1, 0.02, 0.07);
  between->SetSliceSpacing(0.1);
  EXPECT_TRUE(between->Update());
  EXPECT_EQ(between->GetNumberOfSlices(), 0);
  EXPECT_EQ(errors.Count, 0);

  // Views exactly along edges and diagonals of a box whose faces lie on lattice planes:
  // vertices on plane edges and corners, none duplicated (CheckInvariants).
  const Vec3 exact[4] = { { 1, 0, 0 }, { 1, 1, 0 }, { 1, -1, 1 }, { 0, 1, -1 } };
  for (const Vec3& view : exact)
  {
    Scene scene;
    scene.Normal = view;
    scene.Spacing = 0.125 / Norm(view); // planes through the lattice of box vertices
    vtkNew<vtkViewAlignedSliceGeometry> exactGeometry;
    ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, exactGeometry));
    CheckInvariants(exactGeometry, scene);
  }
}

//------------------------------------------------------------------------------
// 14. Huge and small coordinates: relative tolerances throughout.
TEST(ViewAlignedSliceGeometry, HugeAndSmallCoordinates)
{
  // (a) Origin 1e9, spacing 1, a 100^3 cube, diagonal view, Δ = 0.5: the closed-form count and
  // areas (the polygon shapes keep ~1e-9 relative accuracy although positions are ~1e9).
  // (b) Origin 0, spacing 1e-6, Δ = 5e-7: the same in miniature.
  struct Case
  {
    double Origin, Spacing, Delta, Relative;
  };
  // Vertex positions near 1e9 are rounded to 1.2e-7 (their ulp): 2e-15 relative of |x| bounds
  // the plane residual; areas from such positions are good to ~1e-9 relative.
  for (const Case& c : { Case{ 1e9, 1.0, 0.5, 2e-15 }, Case{ 0.0, 1e-6, 5e-7, kRelative } })
  {
    Scene scene;
    scene.Bounds[1] = scene.Bounds[3] = scene.Bounds[5] = 100.0;
    scene.Matrix = Multiply(
      Translation({ c.Origin, c.Origin, c.Origin }), Diagonal(c.Spacing, c.Spacing, c.Spacing));
    scene.Normal = Unit({ 1, 1, 1 });
    scene.Spacing = c.Delta;
    scene.Relative = c.Relative;
    vtkNew<vtkViewAlignedSliceGeometry> g;
    ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
    CheckInvariants(g, scene);
    const double side = 100.0 * c.Spacing;
    const double lowest = kSqrt3 * c.Origin;
    const std::vector<SliceData> slices = Slices(g);
    const long long expected = PlanesInside(lowest, lowest + kSqrt3 * side, c.Delta);
    EXPECT_LE(std::abs(static_cast<long long>(slices.size()) - expected), 1);
    for (size_t i = 0; i < slices.size(); ++i)
    {
      const double s = kSqrt3 * (slices[i].Offset - lowest) / side;
      // Skip the two slices within 1e-6 of the triangle/hexagon transitions, where the
      // rounded world position of the box decides the count.
      if (std::fabs(s - 1.0) > 1e-6 && std::fabs(s - 2.0) > 1e-6)
      {
        EXPECT_EQ(slices[i].X.size(), (s < 1.0 || s > 2.0) ? 3u : 6u);
      }
      EXPECT_NEAR(SignedArea(slices[i].X, scene.Normal) / (side * side), DiagonalArea(s), 1e-6);
      if (i > 0)
      {
        EXPECT_EQ(slices[i].K, slices[i - 1].K + 1);
      }
    }
  }

  // (c) Origin 1e9 and spacing 1e-6 (a 1e-4 box, Δ = 1e-6, lattice indices ~1.7e15): the
  // planes are consecutive and the count right; positions stored near 1e9 only resolve 1.2e-7,
  // so the volume check is loose (a few per cent) — a renderer should upload positions relative
  // to the box (ExpandTriangles' origin).
  Scene far;
  far.Bounds[1] = far.Bounds[3] = far.Bounds[5] = 100.0;
  far.Matrix = Multiply(Translation({ 1e9, 1e9, 1e9 }), Diagonal(1e-6, 1e-6, 1e-6));
  far.Normal = { 0, 0, 1 };
  far.Spacing = 1e-6;
  vtkNew<vtkViewAlignedSliceGeometry> g;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(far, g));
  const std::vector<SliceData> slices = Slices(g);
  EXPECT_GE(slices.size(), 98u);
  EXPECT_LE(slices.size(), 100u);
  for (size_t i = 1; i < slices.size(); ++i)
  {
    EXPECT_EQ(slices[i].K, slices[i - 1].K + 1);
  }
  EXPECT_NEAR(TotalArea(g, { 0, 0, 1 }) * 1e-6, 1e-12, 0.05e-12);
}

//------------------------------------------------------------------------------
// 15. Bad input: an error naming the input, Update() false, output emptied; asking again without
// a change computes (and reports) nothing new.
TEST(ViewAlignedSliceGeometry, BadInputs)
{
  auto cases = NonPositiveCases<vtkViewAlignedSliceGeometry>(
    "SliceSpacing", [](vtkViewAlignedSliceGeometry* g, double s) { g->SetSliceSpacing(s); }, -0.1);
  cases.insert(cases.end(),
    {
      { "SliceNormal", [](auto g, auto, auto) { g->SetSliceNormal(0, 0, 0); } },
      { "SliceNormal", [](auto g, auto, auto) { g->SetSliceNormal(kNaN, 0, 1); } },
      { "BoxBounds", [](auto g, auto, auto) { g->SetBoxBounds(0, 1, 1, 0, 0, 1); } },
      { "BoxBounds", [](auto g, auto, auto) { g->SetBoxBounds(0, 1, 0, kNaN, 0, 1); } },
      { "CroppingBox",
        [](auto g, auto, auto)
        {
          g->CroppingOn();
          g->SetCroppingBox(0, 1, 0, 1, 0.8, 0.2);
        } },
      { "near plane",
        [](auto g, auto, auto)
        {
          g->NearPlaneClippingOn();
          g->SetNearPlaneNormal(0, 0, 0);
        } },
      { "MaximumNumberOfSlices", [](auto g, auto, auto) { g->SetSliceSpacing(1e-5); } },
      { "MaximumNumberOfSlices",
        [](auto g, auto, auto)
        {
          g->SetMaximumNumberOfSlices(5); // 9 planes
        } },
      { "2^53",
        [](auto g, auto m, auto)
        {
          m->SetElement(2, 3, 1e9);
          g->SetSliceSpacing(1e-9);
        } },
    });
  ASSERT_NO_FATAL_FAILURE(CheckBadInputs<vtkViewAlignedSliceGeometry>(
    cases, [](vtkViewAlignedSliceGeometry* g) { g->SetSliceSpacing(0.1); },
    [](vtkViewAlignedSliceGeometry* g) { return g->GetNumberOfSlices(); }, 9,
    [](vtkViewAlignedSliceGeometry* g, const char* name)
    { EXPECT_EQ(g->GetNumberOfSlices(), 0) << name; }));

  vtkNew<vtkViewAlignedSliceGeometry> g;
  ErrorObserver errors(g);
  g->SetCamera(nullptr);
  EXPECT_EQ(errors.Count, 1);
  EXPECT_NE(errors.Message.find("camera"), std::string::npos) << errors.Message;
}

//------------------------------------------------------------------------------
// 16. Modified-time caching: Update() computes only when an input changed, including the held
// matrix, the plane collection and its planes; setting an equal value is no change.
TEST(ViewAlignedSliceGeometry, Caching)
{
  vtkNew<vtkViewAlignedSliceGeometry> g;
  vtkNew<vtkMatrix4x4> matrix;
  vtkNew<vtkPlaneCollection> planes;
  g->SetBoxToWorldMatrix(matrix);
  g->SetClippingPlanes(planes);
  EXPECT_EQ(g->GetUpdateCount(), 0);
  ASSERT_TRUE(g->Update());
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetUpdateCount(), 1);

  vtkNew<vtkPlane> plane;
  vtkNew<vtkCamera> camera;
  // Each change in turn, the update count after Update() and what else holds then.
  struct Step
  {
    const char* What;
    std::function<void()> Change;
    int UpdateCount;
    std::function<void()> Check; // or empty
  };
  auto area = [&](double expected) {
    return [&, expected]() { EXPECT_NEAR(TotalArea(g, { 0, 0, 1 }), expected, 1e-13); };
  };
  const Step steps[] = {
    { "the default spacing: no change", [&]() { g->SetSliceSpacing(1.0); }, 1, nullptr },
    { "spacing 0.1", [&]() { g->SetSliceSpacing(0.1); }, 2,
      [&]() { EXPECT_EQ(g->GetNumberOfSlices(), 9); } },
    { "the held matrix", [&]() { matrix->SetElement(0, 0, 2.0); }, 3, area(18.0) },
    { "a plane added",
      [&]()
      {
        plane->SetOrigin(1, 0, 0);
        plane->SetNormal(1, 0, 0);
        planes->AddItem(plane);
      },
      4, area(9.0) },
    { "the plane moved", [&]() { plane->SetOrigin(1.5, 0, 0); }, 5, area(4.5) },
    { "a camera",
      [&]()
      {
        camera->SetPosition(0.5, 0.5, 10);
        camera->SetFocalPoint(0.5, 0.5, 0.5);
        camera->SetClippingRange(1, 20);
        g->SetCamera(camera);
      },
      6, nullptr },
    { "the same view again", [&]() { g->SetCamera(camera); }, 6, nullptr },
    { "the camera turned",
      [&]()
      {
        camera->Azimuth(10);
        g->SetCamera(camera);
      },
      7, nullptr },
  };
  for (const Step& step : steps)
  {
    step.Change();
    ASSERT_TRUE(g->Update()) << step.What;
    EXPECT_EQ(g->GetUpdateCount(), step.UpdateCount) << step.What;
    if (step.Check)
    {
      step.Check();
    }
  }
}

//------------------------------------------------------------------------------
// 17. The triangle list: the fans' triangles are counter-clockwise, cover the polygons' area,
// and ExpandTriangles writes them relative to the origin asked for.
TEST(ViewAlignedSliceGeometry, TriangleList)
{
  Scene scene;
  scene.Matrix = Translation({ 1000, 2000, 3000 });
  scene.Normal = Unit({ 1, 1, 1 });
  scene.Spacing = kSqrt3 / 30.0;
  vtkNew<vtkViewAlignedSliceGeometry> g;
  ASSERT_NO_FATAL_FAILURE(ApplyAndUpdate(scene, g));
  EXPECT_EQ(g->GetNumberOfTriangles(), 20 * 1 + 9 * 4);
  const double origin[3] = { 1000, 2000, 3000 };
  std::vector<float> xyz, str;
  g->ExpandTriangles(xyz, str, origin);
  ASSERT_EQ(xyz.size(), static_cast<size_t>(9 * g->GetNumberOfTriangles()));
  ASSERT_EQ(str.size(), xyz.size());
  double area = 0.0;
  for (vtkIdType t = 0; t < g->GetNumberOfTriangles(); ++t)
  {
    Vec3 v[3];
    for (int k = 0; k < 3; ++k)
    {
      v[k] = { xyz[9 * t + 3 * k], xyz[9 * t + 3 * k + 1], xyz[9 * t + 3 * k + 2] };
      for (int c = 0; c < 3; ++c)
      {
        // Unit cube at the origin after the shift: positions equal texture coordinates.
        EXPECT_NEAR(v[k][c], str[9 * t + 3 * k + c], 1e-6);
      }
    }
    const double a = 0.5 * Dot(Cross(Sub(v[1], v[0]), Sub(v[2], v[0])), scene.Normal);
    EXPECT_GT(a, 0.0);
    area += a;
  }
  EXPECT_NEAR(area, TotalArea(g, scene.Normal), 1e-5);
  CheckInvariants(g, scene);
}

//------------------------------------------------------------------------------
// 18. PrintSelf names every input and what the output holds.
TEST(ViewAlignedSliceGeometry, PrintSelf)
{
  vtkNew<vtkViewAlignedSliceGeometry> g;
  g->Update();
  std::ostringstream os;
  g->Print(os);
  for (const char* name : { "BoxBounds", "BoxToWorldMatrix", "SliceNormal", "SliceSpacing",
         "NearPlaneClipping", "NearPlaneOrigin", "NearPlaneNormal", "ClippingPlanes", "Cropping",
         "CroppingBox", "MaximumNumberOfSlices", "NumberOfSlices", "NumberOfVertices",
         "NumberOfTriangles", "UpdateCount" })
  {
    EXPECT_NE(os.str().find(name), std::string::npos) << name;
  }
}
