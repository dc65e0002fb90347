// vtkRegionOfInterestSurface on the CPU: the boundary of tetrahedral grids and closed surfaces
// (triangle counts, enclosed volumes and line crossings in closed form), points merged, the
// inside test, and bad input.
#include "LaminaTestRegions.h"
#include "LaminaTestUtilities.h"
#include "vtkRegionOfInterestSurface.h"

#include "vtkAppendFilter.h"
#include "vtkCellArray.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkPlaneSource.h"

#include <gtest/gtest.h>

#include <vector>

namespace
{
const double Pi = 3.14159265358979323846;

std::vector<double> Intervals(vtkRegionOfInterestSurface* s, const double o[3], const double d[3])
{
  std::vector<double> out;
  s->GetIntervals(o, d, -1e30, 1e30, out);
  return out;
}
}

TEST(RegionOfInterestSurface, CutAwayBoxClosedForms)
{
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 2, 2, 2 };
  vtkNew<vtkRegionOfInterestSurface> s;
  s->SetRegion(lamina_test::CutAwayTets(lo, hi));
  ASSERT_TRUE(s->Update());
  // 21 outer unit squares and the cut octant's 3 inner ones, two triangles each.
  EXPECT_EQ(s->GetNumberOfTriangles(), 48);
  EXPECT_NEAR(s->GetEnclosedVolume(), 7.0, 1e-12);
  const double* b = s->GetBounds();
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_EQ(b[2 * a], 0.0);
    EXPECT_EQ(b[2 * a + 1], 2.0);
  }
  const double up[3] = { 0, 0, 1 };
  // Through the cut-away column: in from z = 0 to z = 1 only.
  const double o1[3] = { 1.5, 1.3, -1.0 };
  auto i1 = Intervals(s, o1, up);
  ASSERT_EQ(i1.size(), 2u);
  EXPECT_NEAR(i1[0], 1.0, 1e-12);
  EXPECT_NEAR(i1[1], 2.0, 1e-12);
  // Through a full column: z = 0 to 2.
  const double o2[3] = { 0.5, 1.3, -1.0 };
  auto i2 = Intervals(s, o2, up);
  ASSERT_EQ(i2.size(), 2u);
  EXPECT_NEAR(i2[0], 1.0, 1e-12);
  EXPECT_NEAR(i2[1], 3.0, 1e-12);
  // Along x at y, z in the cut octant's shadow: two parts? No: x in [0, 1] only.
  const double o3[3] = { -1.0, 1.4, 1.6 }, dx[3] = { 1, 0, 0 };
  auto i3 = Intervals(s, o3, dx);
  ASSERT_EQ(i3.size(), 2u);
  EXPECT_NEAR(i3[0], 1.0, 1e-12);
  EXPECT_NEAR(i3[1], 2.0, 1e-12);
  // A diagonal line through the notch leaves and re-enters: two parts. From (0.5, 1.5, 1.5)
  // along (1, 0, 0) ... use a line crossing the cut octant's corner region: x = 1.5 + u,
  // y = 1.5 - u, z = 1.5: inside where x <= 1 or y <= 1.
  const double o4[3] = { 0.0, 3.0, 1.5 }, d4[3] = { 1.0, -1.0, 0.0 };
  auto i4 = Intervals(s, o4, d4);
  // x = u, y = 3 - u: inside the box for 1 <= u <= 2 (y <= 2, x <= 2); there x <= 1 or y <= 1
  // holds only at u = 1 and u = 2: the line touches the notch's corners. Parts of zero length
  // are dropped, so nothing or points only.
  for (size_t k = 0; k + 1 < i4.size(); k += 2)
  {
    EXPECT_LT(i4[k + 1] - i4[k], 1e-9);
  }
  const double o5[3] = { 0.0, 2.8, 1.5 }, d5[3] = { 1.0, -1.0, 0.0 };
  auto i5 = Intervals(s, o5, d5);
  // x = u, y = 2.8 - u: in the box for 0.8 <= u <= 2; inside where u <= 1 or u >= 1.8.
  ASSERT_EQ(i5.size(), 4u);
  EXPECT_NEAR(i5[0], 0.8, 1e-12);
  EXPECT_NEAR(i5[1], 1.0, 1e-12);
  EXPECT_NEAR(i5[2], 1.8, 1e-12);
  EXPECT_NEAR(i5[3], 2.0, 1e-12);
  // Clamped to [tmin, tmax].
  std::vector<double> clamped;
  s->GetIntervals(o5, d5, 0.9, 1.9, clamped);
  ASSERT_EQ(clamped.size(), 4u);
  EXPECT_EQ(clamped[0], 0.9);
  EXPECT_EQ(clamped[3], 1.9);
  // Inside test.
  const double inside[3] = { 0.5, 0.5, 1.5 }, notch[3] = { 1.5, 1.5, 1.5 },
               outside[3] = { 3.0, 0.5, 0.5 };
  EXPECT_TRUE(s->IsInside(inside));
  EXPECT_FALSE(s->IsInside(notch));
  EXPECT_FALSE(s->IsInside(outside));
  // The wrapped forms.
  vtkNew<vtkDoubleArray> t;
  EXPECT_EQ(s->GetCrossings(o5, d5, t), 4);
  EXPECT_EQ(t->GetNumberOfTuples(), 4);
  EXPECT_NEAR(t->GetValue(2), 1.8, 1e-12);
  vtkNew<vtkDoubleArray> parts;
  EXPECT_EQ(s->GetIntervals(o5, d5, -1e30, 1e30, parts), 2);
  EXPECT_EQ(parts->GetNumberOfComponents(), 2);
  EXPECT_NEAR(parts->GetComponent(1, 0), 1.8, 1e-12);
}

TEST(RegionOfInterestSurface, SeparateTetrahedraAreMerged)
{
  // The cut-away box with every tetrahedron given its own four points: the same boundary.
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 2, 2, 2 };
  auto shared = lamina_test::CutAwayTets(lo, hi);
  auto separate = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  separate->SetPoints(points);
  for (vtkIdType c = 0; c < shared->GetNumberOfCells(); ++c)
  {
    vtkIdType ids[4];
    for (int k = 0; k < 4; ++k)
    {
      ids[k] = points->InsertNextPoint(shared->GetPoint(shared->GetCell(c)->GetPointId(k)));
    }
    separate->InsertNextCell(VTK_TETRA, 4, ids);
  }
  vtkNew<vtkRegionOfInterestSurface> s;
  s->SetRegion(separate);
  ASSERT_TRUE(s->Update());
  EXPECT_EQ(s->GetNumberOfTriangles(), 48);
  EXPECT_NEAR(s->GetEnclosedVolume(), 7.0, 1e-12);
  const int builds = s->GetBuildCount();
  EXPECT_TRUE(s->Update());
  EXPECT_EQ(s->GetBuildCount(), builds) << "an unchanged region is not rebuilt";
  // A corner of one tetrahedron moved out of the box: rebuilt, and refused: the moved
  // tetrahedron now overlaps its neighbours, so its faces that no longer meet theirs have a
  // tetrahedron just beyond them (the boundary stays closed, but a line would count crossings
  // inside the union).
  points->SetPoint(0, -1.0, 0.0, 0.0);
  points->Modified();
  lamina_test::ErrorObserver errors(s);
  EXPECT_FALSE(s->Update());
  EXPECT_NE(errors.Message.find("tetrahedra do not conform"), std::string::npos) << errors.Message;
  EXPECT_EQ(s->GetNumberOfTriangles(), 0);
}

// Two blocks tetrahedralized apart (each a unit cube in five tetrahedra, the same pattern, so
// the face where they meet is split along crossing diagonals: a T-junction of the kind the issue
// names) are refused, naming the face; the same two cubes tetrahedralized as one (conforming:
// the filter alternates the pattern) are the 2 x 1 x 1 box, 20 boundary triangles.
TEST(RegionOfInterestSurface, NonConformingTetrahedraAreRefused)
{
  auto cube = [](double x0)
  {
    vtkNew<vtkImageData> box;
    box->SetDimensions(2, 2, 2);
    box->SetOrigin(x0, 0.0, 0.0);
    vtkNew<vtkDataSetTriangleFilter> tets;
    tets->SetInputData(box);
    tets->Update();
    return vtkSmartPointer<vtkUnstructuredGrid>(tets->GetOutput());
  };
  vtkNew<vtkAppendFilter> apart;
  apart->AddInputData(cube(0.0));
  apart->AddInputData(cube(1.0));
  apart->Update();
  vtkNew<vtkRegionOfInterestSurface> s;
  s->SetRegion(apart->GetOutput());
  {
    lamina_test::ErrorObserver errors(s);
    EXPECT_FALSE(s->Update());
    EXPECT_NE(
      errors.Message.find("tetrahedra do not conform: the boundary face"), std::string::npos)
      << errors.Message;
    EXPECT_NE(errors.Message.find("(1, "), std::string::npos)
      << "the face at x = 1: " << errors.Message;
  }
  vtkNew<vtkImageData> both;
  both->SetDimensions(3, 2, 2);
  vtkNew<vtkDataSetTriangleFilter> together;
  together->SetInputData(both);
  together->Update();
  s->SetRegion(together->GetOutput());
  ASSERT_TRUE(s->Update());
  EXPECT_NEAR(s->GetEnclosedVolume(), 2.0, 1e-12);
  EXPECT_EQ(s->GetNumberOfTriangles(), 20); // 2 x 2 on each of the ends, 2 x 4 on the four sides
}

TEST(RegionOfInterestSurface, CylinderAndSphere)
{
  const int sides = 24;
  vtkNew<vtkRegionOfInterestSurface> s;
  s->SetRegion(lamina_test::CylinderTets(0.5, 0.5, 10.0, -12.0, 12.0, sides));
  ASSERT_TRUE(s->Update());
  const double area = 0.5 * sides * 100.0 * std::sin(2.0 * Pi / sides);
  EXPECT_NEAR(s->GetEnclosedVolume(), area * 24.0, 1e-7 * area * 24.0);
  // Along the axis: through the caps' centres, where their triangulations' edges meet (each
  // crossing counted once).
  const double o[3] = { 0.5, 0.5, -20.0 }, up[3] = { 0, 0, 1 };
  auto parts = Intervals(s, o, up);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_NEAR(parts[0], 8.0, 1e-9);
  EXPECT_NEAR(parts[1], 32.0, 1e-9);
  // Along x through the axis: the polygon's half-width at angle 0 is the radius (a corner).
  const double ox[3] = { -20.0, 0.5, 0.0 }, dx[3] = { 1, 0, 0 };
  parts = Intervals(s, ox, dx);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_NEAR(parts[0], 20.5 - 10.0, 1e-9);
  EXPECT_NEAR(parts[1], 20.5 + 10.0, 1e-9);

  const double centre[3] = { 1.0, 2.0, 3.0 };
  vtkNew<vtkRegionOfInterestSurface> sphere;
  sphere->SetRegion(lamina_test::SpherePolyData(centre, 5.0, 32));
  ASSERT_TRUE(sphere->Update());
  const double v = 4.0 / 3.0 * Pi * 125.0;
  EXPECT_LT(sphere->GetEnclosedVolume(), v);
  EXPECT_GT(sphere->GetEnclosedVolume(), 0.97 * v);
  const double oz[3] = { 1.0, 2.0, -10.0 };
  parts = Intervals(sphere, oz, up);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_NEAR(parts[0], 13.0 - 5.0, 1e-9) << "through the poles";
  EXPECT_NEAR(parts[1], 13.0 + 5.0, 1e-9);
  EXPECT_TRUE(sphere->IsInside(centre));
}

TEST(RegionOfInterestSurface, BadInput)
{
  vtkNew<vtkRegionOfInterestSurface> s;
  lamina_test::ErrorObserver errors(s);
  EXPECT_FALSE(s->Update());
  EXPECT_NE(errors.Message.find("No region"), std::string::npos) << errors.Message;

  vtkNew<vtkImageData> image;
  s->SetRegion(image);
  EXPECT_FALSE(s->Update());
  EXPECT_NE(errors.Message.find("vtkImageData"), std::string::npos) << errors.Message;

  vtkNew<vtkUnstructuredGrid> hex;
  vtkNew<vtkPoints> points;
  for (int i = 0; i < 8; ++i)
  {
    points->InsertNextPoint(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  }
  hex->SetPoints(points);
  const vtkIdType ids[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
  hex->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
  s->SetRegion(hex);
  EXPECT_FALSE(s->Update());
  EXPECT_NE(errors.Message.find("Cell 0 of the region has type 12"), std::string::npos)
    << errors.Message;
  EXPECT_EQ(s->GetNumberOfTriangles(), 0);

  vtkNew<vtkPlaneSource> plane;
  plane->Update();
  s->SetRegion(plane->GetOutput());
  EXPECT_FALSE(s->Update());
  EXPECT_NE(errors.Message.find("not closed"), std::string::npos) << errors.Message;

  vtkNew<vtkPolyData> lines;
  lines->SetPoints(points);
  vtkNew<vtkCellArray> cells;
  const vtkIdType line[2] = { 0, 1 };
  cells->InsertNextCell(2, line);
  lines->SetLines(cells);
  s->SetRegion(lines);
  EXPECT_FALSE(s->Update());
  EXPECT_NE(errors.Message.find("no polygons"), std::string::npos) << errors.Message;

  const double lo[3] = { 0, 0, 0 }, hi[3] = { 2, 2, 2 };
  auto grid = lamina_test::CutAwayTets(lo, hi);
  grid->GetPoints()->SetPoint(4, std::nan(""), 0.0, 0.0);
  s->SetRegion(grid);
  EXPECT_FALSE(s->Update());
  EXPECT_NE(errors.Message.find("Point 4 of the region is not finite"), std::string::npos)
    << errors.Message;
}
