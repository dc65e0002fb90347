// Regions of interest the tests share: a cylinder tetrahedralized by vtkDelaunay3D, a box with one
// octant cut away as conforming Kuhn tetrahedra, a sphere as a closed vtkPolyData.
#ifndef LaminaTestRegions_h
#define LaminaTestRegions_h

#include "LaminaVolumes.h"

#include "vtkCellType.h"
#include "vtkDelaunay3D.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkUnstructuredGrid.h"

#include <array>
#include <cmath>
#include <map>

namespace lamina_test
{
/// A cylinder of `sides` sides around the z axis through (cx, cy), z0 <= z <= z1, as tetrahedra
/// (the Delaunay tetrahedralization of its corners: the convex prism itself).
inline vtkSmartPointer<vtkUnstructuredGrid> CylinderTets(
  double cx, double cy, double radius, double z0, double z1, int sides)
{
  vtkNew<vtkPoints> points;
  for (const double z : { z0, z1 })
  {
    for (int k = 0; k < sides; ++k)
    {
      const double a = 2.0 * 3.14159265358979323846 * k / sides;
      points->InsertNextPoint(cx + radius * std::cos(a), cy + radius * std::sin(a), z);
    }
  }
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  vtkNew<vtkDelaunay3D> delaunay;
  delaunay->SetInputData(cloud);
  return lamina::UpdatedCopy<vtkUnstructuredGrid>(delaunay);
}

/// The box [lo, hi] as 2 x 2 x 2 cubes, less the cube at the high corner, each cube split into
/// six Kuhn tetrahedra along its main diagonal (the same split in every cube: they conform).
inline vtkSmartPointer<vtkUnstructuredGrid> CutAwayTets(const double lo[3], const double hi[3])
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  auto id = [](int i, int j, int k) { return static_cast<vtkIdType>(i + 3 * (j + 3 * k)); };
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 0; j < 3; ++j)
    {
      for (int i = 0; i < 3; ++i)
      {
        points->InsertNextPoint(lo[0] + 0.5 * i * (hi[0] - lo[0]),
          lo[1] + 0.5 * j * (hi[1] - lo[1]), lo[2] + 0.5 * k * (hi[2] - lo[2]));
      }
    }
  }
  grid->SetPoints(points);
  const int orders[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (int cube = 0; cube < 7; ++cube) // cube 7 (the high octant) is cut away
  {
    const int c[3] = { cube & 1, (cube >> 1) & 1, (cube >> 2) & 1 };
    for (const auto& o : orders)
    {
      int p[3] = { c[0], c[1], c[2] };
      vtkIdType tet[4];
      tet[0] = id(p[0], p[1], p[2]);
      for (int step = 0; step < 3; ++step)
      {
        ++p[o[step]];
        tet[step + 1] = id(p[0], p[1], p[2]);
      }
      grid->InsertNextCell(VTK_TETRA, 4, tet);
    }
  }
  return grid;
}

/// A sphere as a closed triangulated vtkPolyData.
inline vtkSmartPointer<vtkPolyData> SpherePolyData(const double centre[3], double radius, int res)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(centre[0], centre[1], centre[2]);
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(res);
  sphere->SetPhiResolution(res);
  return lamina::UpdatedCopy<vtkPolyData>(sphere);
}
}

#endif
