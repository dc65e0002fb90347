/**
 * @class   vtkRegionOfInterestSurface
 * @brief   The closed boundary surface of a volume's region of interest, and where a line crosses
 *          it (CPU, no GL).
 *
 * A region of interest is where a volume is drawn (OpenGL Volumizer's *geometry*, apart from the
 * volume's appearance). It is given either as a vtkUnstructuredGrid of VTK_TETRA cells (the
 * region is their union) or as a closed vtkPolyData surface (the region is what it encloses:
 * polygons and triangle strips, triangulated here; vertices and lines are ignored). Points are in
 * the coordinates of the volume's data (the image's physical coordinates), so the region moves
 * with the vtkVolume's matrix as the data does.
 *
 * Update() builds the boundary as triangles: for a grid, the faces used by one tetrahedron only
 * (points that coincide exactly are merged first, so a grid of separate tetrahedra works too),
 * each wound so its normal points out of its tetrahedron; for a surface, its polygons fanned into
 * triangles. The boundary must be closed: every edge used by an even number of triangles (else
 * a line could cross it an odd number of times). The region is then the set of points a line
 * from them crosses the boundary an odd number of times; along any line the region is the union
 * of the intervals between crossings 1-2, 3-4, ... in order (GetIntervals()).
 *
 * Bad input — no region, a data set that is neither, a cell that is not a tetrahedron (its id and
 * type), no polygon, a point that is not finite, a boundary that is not closed (an edge and the
 * number of triangles using it) — is reported with vtkErrorMacro naming it; Update() then
 * returns false and the surface is empty. Update() recomputes only when the region (or its
 * MTime) changed.
 *
 * @sa vtkTextureSliceVolumeMapper::SetRegionOfInterest vtkTetrahedralSliceGeometry
 */
#ifndef vtkRegionOfInterestSurface_h
#define vtkRegionOfInterestSurface_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h"  // for the region
#include "vtkWrappingHints.h" // for VTK_SIZEHINT

#include <vector> // for the triangles

class vtkDataSet;
class vtkDoubleArray;

class LAMINAVOLUMESLICING_EXPORT vtkRegionOfInterestSurface : public vtkObject
{
public:
  static vtkRegionOfInterestSurface* New();
  vtkTypeMacro(vtkRegionOfInterestSurface, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The region: a vtkUnstructuredGrid of tetrahedra or a closed vtkPolyData. Held, not copied.
  void SetRegion(vtkDataSet* region);
  vtkDataSet* GetRegion() const;
  ///@}

  /// Builds the boundary when the region changed. Returns false (with an error) on bad input.
  bool Update();

  /// The boundary triangles after Update().
  vtkIdType GetNumberOfTriangles() const;

  /// Their corners, 9 coordinates per triangle (x, y, z of three points).
  const double* GetTriangleCorners() const VTK_SIZEHINT(9 * GetNumberOfTriangles());

  /// The boundary's bounds (xmin, xmax, ymin, ymax, zmin, zmax); inverted when empty.
  vtkGetVector6Macro(Bounds, double);

  /// The volume the boundary encloses (divergence theorem; for a grid, its tetrahedra's sum).
  vtkGetMacro(EnclosedVolume, double);

  /// How many times Update() has built the boundary (it changes when the boundary may have).
  vtkGetMacro(BuildCount, int);

  /// The parameters t of every crossing of the line origin + t direction with the boundary, in
  /// ascending order (t may be negative). Returns their number.
  int GetCrossings(const double origin[3], const double direction[3], vtkDoubleArray* t) const;

  /// As above, into a vector (C++).
  VTK_WRAPEXCLUDE void GetCrossings(
    const double origin[3], const double direction[3], std::vector<double>& t) const;

  /// The parts of the segment origin + t direction, tmin <= t <= tmax, inside the region: pairs
  /// (enter, leave) in ascending order, into `intervals` (cleared first). Returns their number.
  int GetIntervals(const double origin[3], const double direction[3], double tmin, double tmax,
    vtkDoubleArray* intervals) const;

  /// As above, into a vector of enter, leave pairs (C++).
  VTK_WRAPEXCLUDE void GetIntervals(const double origin[3], const double direction[3], double tmin,
    double tmax, std::vector<double>& intervals) const;

  /// Whether point p is inside the region (an odd number of crossings along a fixed ray from it).
  bool IsInside(const double p[3]) const;

protected:
  vtkRegionOfInterestSurface();
  ~vtkRegionOfInterestSurface() override;

  vtkSmartPointer<vtkDataSet> Region;
  vtkMTimeType BuiltTime = 0;
  vtkDataSet* BuiltRegion = nullptr;
  std::vector<double> Corners; // 9 per triangle
  double Bounds[6] = { 1, -1, 1, -1, 1, -1 };
  double EnclosedVolume = 0.0;
  int BuildCount = 0;

private:
  vtkRegionOfInterestSurface(const vtkRegionOfInterestSurface&) = delete;
  void operator=(const vtkRegionOfInterestSurface&) = delete;
  bool Build();
};

#endif
