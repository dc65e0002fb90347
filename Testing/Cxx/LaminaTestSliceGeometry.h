// Checks shared by the tests of vtkAxisAlignedSliceGeometry and vtkViewAlignedSliceGeometry,
// which hand out their output the same way: flat position and texture-coordinate arrays, one
// polygon after the other, a triangle fan per polygon, Update() false with one error on a bad
// input and an update count.
#ifndef LaminaTestSliceGeometry_h
#define LaminaTestSliceGeometry_h

#include "LaminaTestGeometry.h"
#include "LaminaTestUtilities.h"

#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace lamina_test
{
/// Appends the `count` vertices from `first` of the flat arrays x (positions) and t (texture
/// coordinates) to X and T.
inline void AppendVertices(const double* x, const double* t, vtkIdType first, int count,
  std::vector<Vec3>& X, std::vector<Vec3>& T)
{
  for (int v = 0; v < count; ++v)
  {
    const vtkIdType id = first + v;
    X.push_back({ x[3 * id], x[3 * id + 1], x[3 * id + 2] });
    T.push_back({ t[3 * id], t[3 * id + 1], t[3 * id + 2] });
  }
}

/// How an output lists its polygons: their number, and polygon i's vertex offset and count.
struct PolygonLayout
{
  int Polygons;
  std::function<vtkIdType(int)> Offset;
  std::function<int(int)> Count;
};

/// The `polygons` polygons of g, copied: Polygon(g, i) copies polygon i.
template <class Polygon, class Geometry>
std::vector<Polygon> CopyPolygons(Geometry* g, int polygons)
{
  std::vector<Polygon> out;
  for (int i = 0; i < polygons; ++i)
  {
    out.emplace_back(g, i);
  }
  return out;
}

/// The triangle list `index` of `polygons` polygons, polygon i of count(i) vertices from
/// offset(i): the fans (first, first + k, first + k + 1), k = 1..count-2, in polygon order.
inline void ExpectTriangleFans(const unsigned int* index, int polygons,
  const std::function<vtkIdType(int)>& offset, const std::function<int(int)>& count)
{
  vtkIdType tri = 0;
  for (int i = 0; i < polygons; ++i)
  {
    const unsigned int first = static_cast<unsigned int>(offset(i));
    for (int k = 1; k + 1 < count(i); ++k, ++tri)
    {
      EXPECT_EQ(index[3 * tri], first);
      EXPECT_EQ(index[3 * tri + 1], first + static_cast<unsigned int>(k));
      EXPECT_EQ(index[3 * tri + 2], first + static_cast<unsigned int>(k) + 1);
    }
  }
}

/// The flat arrays and the triangle list of g against its polygons (copied, their positions
/// the members X, `word` naming one in messages): each has >= 3 vertices, the vertex offsets run
/// on without a gap, the totals are their sums (n and n - 2 a polygon), and the triangle list is
/// their fans. Call inside ASSERT_NO_FATAL_FAILURE.
template <class Geometry, class Polygon>
void CheckPolygonLayout(Geometry* g, const PolygonLayout& layout,
  const std::vector<Polygon>& polygons, std::vector<Vec3> Polygon::*X, const char* word)
{
  vtkIdType vertices = 0;
  vtkIdType triangles = 0;
  for (size_t i = 0; i < polygons.size(); ++i)
  {
    const size_t n = (polygons[i].*X).size();
    ASSERT_GE(n, 3u) << word << " " << i;
    EXPECT_EQ(layout.Offset(static_cast<int>(i)), vertices);
    vertices += static_cast<vtkIdType>(n);
    triangles += static_cast<vtkIdType>(n) - 2;
  }
  EXPECT_EQ(g->GetNumberOfVertices(), vertices);
  ASSERT_EQ(g->GetNumberOfTriangles(), triangles);
  ExpectTriangleFans(g->GetTriangleIndices(), layout.Polygons, layout.Offset, layout.Count);
}

/// The set-up a bad-input case spoils: `matrix` as the box-to-world matrix and `planes`, given
/// one harmless clipping plane (z >= 0), as the clipping planes of g.
template <class Geometry>
void SetUpSpoilable(Geometry* g, vtkMatrix4x4* matrix, vtkPlaneCollection* planes)
{
  vtkNew<vtkPlane> fine;
  fine->SetOrigin(0, 0, 0);
  fine->SetNormal(0, 0, 1);
  planes->AddItem(fine);
  g->SetBoxToWorldMatrix(matrix);
  g->SetClippingPlanes(planes);
}

/// After one input of g (updated once, without an error, before) was spoiled: Update() is false
/// with one error naming `name`, the output is empty (expectEmpty() checks what is particular to
/// the class), and asking again computes and reports nothing new.
template <class Geometry>
void ExpectRejected(Geometry* g, const ErrorObserver& errors, const char* name,
  const std::function<void()>& expectEmpty)
{
  EXPECT_FALSE(g->Update()) << name;
  EXPECT_EQ(errors.Count, 1) << name;
  EXPECT_NE(errors.Message.find(name), std::string::npos) << name << ": " << errors.Message;
  expectEmpty();
  EXPECT_EQ(g->GetNumberOfVertices(), 0) << name;
  EXPECT_EQ(g->GetNumberOfTriangles(), 0) << name;
  EXPECT_EQ(g->GetUpdateCount(), 2);

  EXPECT_FALSE(g->Update()) << name; // unchanged: the same answer, not computed again
  EXPECT_EQ(errors.Count, 1) << name;
  EXPECT_EQ(g->GetUpdateCount(), 2);
}

/// A bad input: the word its error must name, and how it spoils a geometry set up by
/// SetUpSpoilable (the geometry, its matrix, its plane collection).
template <class Geometry>
struct BadInputCase
{
  const char* Name;
  std::function<void(Geometry*, vtkMatrix4x4*, vtkPlaneCollection*)> Spoil;
};

/// The bad inputs both classes share, spoiling the matrix and the plane collection: a singular
/// matrix, one of rank 2, one not affine, a NaN translation; a plane of zero normal.
template <class Geometry>
std::vector<BadInputCase<Geometry>> SharedBadInputs()
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {
    { "BoxToWorldMatrix",
      [](Geometry*, vtkMatrix4x4* m, vtkPlaneCollection*) { m->SetElement(2, 2, 0.0); } },
    { "BoxToWorldMatrix",
      [](Geometry*, vtkMatrix4x4* m, vtkPlaneCollection*)
      {
        // Rank 2: the third column is the sum of the first two.
        m->SetElement(0, 2, 1.0);
        m->SetElement(1, 2, 1.0);
        m->SetElement(2, 2, 0.0);
      } },
    { "BoxToWorldMatrix",
      [](Geometry*, vtkMatrix4x4* m, vtkPlaneCollection*) { m->SetElement(3, 0, 0.1); } },
    { "BoxToWorldMatrix",
      [nan](Geometry*, vtkMatrix4x4* m, vtkPlaneCollection*) { m->SetElement(0, 3, nan); } },
    { "ClippingPlanes plane 1",
      [](Geometry*, vtkMatrix4x4*, vtkPlaneCollection* planes)
      {
        vtkNew<vtkPlane> bad;
        bad->SetNormal(0, 0, 0);
        planes->AddItem(bad);
      } },
  };
}

/// The cases of an input that must be positive and finite, set by set(g, value) and named
/// `name` in the error: 0, `negative`, NaN and infinity, in that order.
template <class Geometry>
std::vector<BadInputCase<Geometry>> NonPositiveCases(
  const char* name, void (*set)(Geometry*, double), double negative)
{
  std::vector<BadInputCase<Geometry>> cases;
  for (double value : { 0.0, negative, std::numeric_limits<double>::quiet_NaN(),
         std::numeric_limits<double>::infinity() })
  {
    cases.push_back(
      { name, [set, value](Geometry* g, vtkMatrix4x4*, vtkPlaneCollection*) { set(g, value); } });
  }
  return cases;
}

/// Each of `cases`, then of SharedBadInputs, on a fresh geometry: SetUpSpoilable and setUp(g),
/// then Update() must give `polygons` polygons (count(g)), then the case spoils it and
/// ExpectRejected checks the answer, expectEmpty(g, name) what is particular to the class. Call
/// inside ASSERT_NO_FATAL_FAILURE.
template <class Geometry>
void CheckBadInputs(std::vector<BadInputCase<Geometry>> cases,
  const std::function<void(Geometry*)>& setUp, const std::function<int(Geometry*)>& count,
  int polygons, const std::function<void(Geometry*, const char*)>& expectEmpty)
{
  for (const BadInputCase<Geometry>& c : SharedBadInputs<Geometry>())
  {
    cases.push_back(c);
  }
  for (const BadInputCase<Geometry>& c : cases)
  {
    vtkNew<Geometry> g;
    vtkNew<vtkMatrix4x4> matrix;
    vtkNew<vtkPlaneCollection> planes;
    SetUpSpoilable(g.GetPointer(), matrix, planes);
    setUp(g);
    ErrorObserver errors(g);
    ASSERT_TRUE(g->Update());
    ASSERT_EQ(count(g), polygons);

    c.Spoil(g, matrix, planes);
    ExpectRejected(g.GetPointer(), errors, c.Name, [&]() { expectEmpty(g, c.Name); });
  }
}
}

#endif
