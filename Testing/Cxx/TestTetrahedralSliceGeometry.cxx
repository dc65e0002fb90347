// vtkTetrahedralSliceGeometry on the CPU: exact slice areas of known tetrahedra, a cube of six
// tetrahedra against vtkViewAlignedSliceGeometry's box slices, winding, texture coordinates, and
// bad input.
#include "vtkTetrahedralSliceGeometry.h"
#include "vtkViewAlignedSliceGeometry.h"

#include "vtkCellType.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

namespace
{
using Vec3 = std::array<double, 3>;

vtkSmartPointer<vtkUnstructuredGrid> MakeGrid(
  const std::vector<Vec3>& points, const std::vector<std::array<vtkIdType, 4>>& tets)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  for (const Vec3& p : points)
  {
    pts->InsertNextPoint(p.data());
  }
  grid->SetPoints(pts);
  for (const auto& t : tets)
  {
    grid->InsertNextCell(VTK_TETRA, 4, t.data());
  }
  return grid;
}

// The unit cube's 8 corners (bit a of the index: coordinate a) and its Kuhn split into six
// tetrahedra along the diagonal 0-7, one per ordering of the axes.
vtkSmartPointer<vtkUnstructuredGrid> KuhnCube()
{
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i)
  {
    corners.push_back({ double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1) });
  }
  const int orders[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  std::vector<std::array<vtkIdType, 4>> tets;
  for (const auto& o : orders)
  {
    const vtkIdType a = 1 << o[0], b = a | (1 << o[1]);
    tets.push_back({ 0, a, b, 7 });
  }
  return MakeGrid(corners, tets);
}

// Every triangle of the output faces +n (counter-clockwise seen from the camera side).
void ExpectWoundTowards(vtkTetrahedralSliceGeometry* g, const Vec3& n)
{
  const double* p = g->GetPositions();
  const vtkIdType* t = g->GetTriangleIndices();
  for (vtkIdType i = 0; i < g->GetNumberOfTriangles(); ++i)
  {
    const double* a = p + 3 * t[3 * i];
    const double* b = p + 3 * t[3 * i + 1];
    const double* c = p + 3 * t[3 * i + 2];
    const Vec3 u = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const Vec3 v = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    const Vec3 w = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
      u[0] * v[1] - u[1] * v[0] };
    EXPECT_GE(w[0] * n[0] + w[1] * n[1] + w[2] * n[2], -1e-15) << "triangle " << i;
  }
}
}

// The corner tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1) along z: the plane z = d cuts the
// triangle of legs 1 - d, area (1 - d)^2 / 2; the planes through its base (z = 0) and apex
// (z = 1) cut nothing.
TEST(TetrahedralSliceGeometry, CornerTetrahedronAreasAreExact)
{
  auto grid = MakeGrid({ { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }, { { 0, 1, 2, 3 } });
  vtkNew<vtkTetrahedralSliceGeometry> g;
  g->SetInputData(grid);
  g->SetSliceNormal(0.0, 0.0, 2.0); // normalized by Update()
  g->SetSliceSpacing(0.125);
  ASSERT_TRUE(g->Update());
  ASSERT_EQ(g->GetNumberOfSlices(), 7) << "z = 0.125 .. 0.875";
  double volume = 0.0;
  for (int i = 0; i < g->GetNumberOfSlices(); ++i)
  {
    const double d = g->GetSliceOffset(i);
    EXPECT_NEAR(d, 0.125 * (i + 1), 1e-15) << "back to front";
    EXPECT_NEAR(g->GetSliceArea(i), 0.5 * (1.0 - d) * (1.0 - d), 1e-15);
    EXPECT_EQ(g->GetSliceNumberOfTriangles(i), 1) << "one triangle per plane";
    volume += g->GetSliceArea(i) * 0.125;
  }
  // The midpoint rule of (1 - z)^2 / 2 over [0, 1] with 8 panels (the planes at the panels'
  // ends, the first panel's end z = 0 empty): sum = h * sum_{i=1..7} (1 - ih)^2 / 2.
  EXPECT_NEAR(volume, 0.125 * 0.5 * (140.0 / 64.0), 1e-14);
  EXPECT_EQ(g->GetNumberOfPolygons(), 7);
  ExpectWoundTowards(g, { 0.0, 0.0, 1.0 });
  // Texture coordinates: the default box [0,1]^3 and identity matrix give the positions.
  for (vtkIdType i = 0; i < 3 * g->GetNumberOfVertices(); ++i)
  {
    EXPECT_NEAR(g->GetTextureCoordinates()[i], g->GetPositions()[i], 1e-15);
  }
  const int updates = g->GetUpdateCount();
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetUpdateCount(), updates) << "nothing changed, nothing recomputed";
  grid->Modified();
  ASSERT_TRUE(g->Update());
  EXPECT_EQ(g->GetUpdateCount(), updates + 1) << "the grid changed";
}

// A plane with two vertices on each side cuts a quadrilateral: the tetrahedron a = (0,0,0),
// b = (1,0,0) (at y = 0), c = (0,1,0), e = (1,1,1) (at y = 1) cut at y = d has the corners
// (0,d,0) on a-c, (d,d,d) on a-e, (1,d,d) on b-e and (1-d,d,0) on b-c.
TEST(TetrahedralSliceGeometry, QuadrilateralSections)
{
  auto grid = MakeGrid({ { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 1, 1 } }, { { 0, 1, 2, 3 } });
  vtkNew<vtkTetrahedralSliceGeometry> g;
  g->SetInputData(grid);
  g->SetSliceNormal(0.0, 1.0, 0.0);
  g->SetSliceSpacing(0.25);
  ASSERT_TRUE(g->Update());
  ASSERT_EQ(g->GetNumberOfSlices(), 3);
  for (int i = 0; i < 3; ++i)
  {
    const double d = g->GetSliceOffset(i);
    // The quadrilateral (0,0), (d,d), (1,d), (1-d,0) in (x, z): the shoelace formula.
    const double q[4][2] = { { 0, 0 }, { d, d }, { 1, d }, { 1 - d, 0 } };
    double twice = 0.0;
    for (int k = 0; k < 4; ++k)
    {
      twice += q[k][0] * q[(k + 1) % 4][1] - q[(k + 1) % 4][0] * q[k][1];
    }
    EXPECT_NEAR(g->GetSliceArea(i), 0.5 * std::abs(twice), 1e-15) << "y = " << d;
    EXPECT_EQ(g->GetSliceNumberOfTriangles(i), 2) << "a quadrilateral, as a fan of two";
  }
  ExpectWoundTowards(g, { 0.0, 1.0, 0.0 });
}

// The unit cube as six tetrahedra: every slice of an oblique lattice has exactly the area of the
// cube's own section, the polygon vtkViewAlignedSliceGeometry cuts from the box on the same
// plane (the tetrahedra tile it: no gap, no overlap), and the planes are the same.
TEST(TetrahedralSliceGeometry, CubeOfSixTetrahedraTilesTheBoxSections)
{
  for (const Vec3 normal : { Vec3{ 0.3, -0.5, 0.81 }, Vec3{ 1.0, 1.0, 1.0 }, Vec3{ 0, 0, 1 } })
  {
    vtkNew<vtkTetrahedralSliceGeometry> tets;
    tets->SetInputData(KuhnCube());
    tets->SetSliceNormal(normal[0], normal[1], normal[2]);
    tets->SetSliceSpacing(0.07);
    ASSERT_TRUE(tets->Update());
    vtkNew<vtkViewAlignedSliceGeometry> box;
    box->SetSliceNormal(normal[0], normal[1], normal[2]);
    box->SetSliceSpacing(0.07);
    ASSERT_TRUE(box->Update());
    ASSERT_EQ(tets->GetNumberOfSlices(), box->GetNumberOfSlices());
    double largest = 0.0;
    const double len =
      std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    const Vec3 unit = { normal[0] / len, normal[1] / len, normal[2] / len };
    for (int i = 0; i < box->GetNumberOfSlices(); ++i)
    {
      EXPECT_NEAR(tets->GetSliceOffset(i), box->GetSlicePlaneOffset(i), 1e-12) << "same plane";
      // The box slice's polygon area (a fan about its first vertex, projected on n).
      const double* p = box->GetPositions() + 3 * box->GetSliceVertexOffset(i);
      double area = 0.0;
      for (int k = 1; k + 1 < box->GetSliceNumberOfVertices(i); ++k)
      {
        const Vec3 u = { p[3 * k] - p[0], p[3 * k + 1] - p[1], p[3 * k + 2] - p[2] };
        const Vec3 v = { p[3 * k + 3] - p[0], p[3 * k + 4] - p[1], p[3 * k + 5] - p[2] };
        area += 0.5 *
          ((u[1] * v[2] - u[2] * v[1]) * unit[0] + (u[2] * v[0] - u[0] * v[2]) * unit[1] +
            (u[0] * v[1] - u[1] * v[0]) * unit[2]);
      }
      largest = std::max(largest, std::abs(tets->GetSliceArea(i) - area));
      EXPECT_NEAR(tets->GetSliceArea(i), area, 1e-12) << "slice " << i;
    }
    std::cout << "normal (" << normal[0] << ", " << normal[1] << ", " << normal[2]
              << "): " << tets->GetNumberOfSlices() << " slices, " << tets->GetNumberOfPolygons()
              << " polygons, largest area difference from the box's sections " << largest << "\n";
    ExpectWoundTowards(tets, unit);
  }
}

// Texture coordinates through the box matrix: a box [-0.5, 9.5]^3 (a 10-voxel cell box) scaled
// by 0.1 and shifted puts world x at box (x - 0.3) / 0.1.
TEST(TetrahedralSliceGeometry, TextureCoordinatesFollowTheBox)
{
  auto grid =
    MakeGrid({ { 0.3, 0.3, 0.3 }, { 1.0, 0.3, 0.3 }, { 0.3, 1.0, 0.3 }, { 0.3, 0.3, 1.0 } },
      { { 0, 1, 2, 3 } });
  vtkNew<vtkMatrix4x4> boxToWorld;
  for (int a = 0; a < 3; ++a)
  {
    boxToWorld->SetElement(a, a, 0.1);
    boxToWorld->SetElement(a, 3, 0.3);
  }
  vtkNew<vtkTetrahedralSliceGeometry> g;
  g->SetInputData(grid);
  g->SetBoxToWorldMatrix(boxToWorld);
  g->SetBoxBounds(-0.5, 9.5, -0.5, 9.5, -0.5, 9.5);
  g->SetSliceSpacing(0.1);
  ASSERT_TRUE(g->Update());
  ASSERT_GT(g->GetNumberOfVertices(), 0);
  for (vtkIdType v = 0; v < g->GetNumberOfVertices(); ++v)
  {
    for (int a = 0; a < 3; ++a)
    {
      const double box = (g->GetPositions()[3 * v + a] - 0.3) / 0.1;
      EXPECT_NEAR(g->GetTextureCoordinates()[3 * v + a], (box + 0.5) / 10.0, 1e-12);
    }
  }
}

TEST(TetrahedralSliceGeometry, BadInputIsReported)
{
  vtkNew<vtkTetrahedralSliceGeometry> g;
  g->GlobalWarningDisplayOff();
  EXPECT_FALSE(g->Update()) << "no input";
  // A hexahedron is not a tetrahedron: refused, nothing output.
  auto grid = KuhnCube();
  const vtkIdType hex[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
  grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  g->SetInputData(grid);
  EXPECT_FALSE(g->Update());
  EXPECT_EQ(g->GetNumberOfSlices(), 0);
  EXPECT_EQ(g->GetNumberOfVertices(), 0);
  g->SetInputData(KuhnCube());
  g->SetSliceSpacing(0.0);
  EXPECT_FALSE(g->Update()) << "spacing 0";
  g->SetSliceSpacing(0.1);
  g->SetSliceNormal(0.0, 0.0, 0.0);
  EXPECT_FALSE(g->Update()) << "no normal";
  g->SetSliceNormal(0.0, 0.0, 1.0);
  g->SetMaximumNumberOfSlices(5);
  EXPECT_FALSE(g->Update()) << "9 planes above 5";
  g->SetMaximumNumberOfSlices(100);
  EXPECT_TRUE(g->Update());
  // z = 0.1 .. 1: the cube's top face (the region behind it) is cut, its bottom face (the
  // region in front of it) is not; every section is the whole unit square, once.
  EXPECT_EQ(g->GetNumberOfSlices(), 10);
  for (int i = 0; i < g->GetNumberOfSlices(); ++i)
  {
    EXPECT_NEAR(g->GetSliceArea(i), 1.0, 1e-14) << "z = " << g->GetSliceOffset(i);
  }
  g->GlobalWarningDisplayOn();
}
