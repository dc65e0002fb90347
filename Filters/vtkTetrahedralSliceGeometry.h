/**
 * @class   vtkTetrahedralSliceGeometry
 * @brief   The ordered slice polygons of a tetrahedral region of interest: every tetrahedron of a
 *          vtkUnstructuredGrid cut by planes perpendicular to the view, back to front, on the CPU.
 *
 * The first piece of a volume's *geometry* in OpenGL Volumizer's sense (where the volume is drawn,
 * apart from its appearance): a texture-slicing renderer that draws these polygons, textured from
 * the volume's 3D texture, renders only the inside of the region. The tetrahedra are in world
 * coordinates (the grid's points). Slices lie on the same world-anchored lattice as
 * vtkViewAlignedSliceGeometry's, { x : x.n = k * SliceSpacing } with n the normalized SliceNormal
 * (pointing towards the camera), so a region's slices are coplanar with the box's. Each plane cuts
 * each tetrahedron it crosses in a triangle (one vertex on one side) or a quadrilateral (two and
 * two); as the tetrahedra tile the region without overlap, a slice's polygons tile the plane's
 * section of the region exactly. A vertex on a plane counts as in front of it (the side n points
 * to), so a plane through a face shared by two tetrahedra yields it once (from the one behind),
 * a face of the region's boundary yields it when the region lies behind the face and nothing when
 * it lies in front, and polygons of zero area (a plane through an edge or a vertex) are dropped.
 * Slices come back to front (increasing k); each polygon is wound counter-clockwise seen from +n.
 * Texture coordinates are box coordinates normalized over BoxBounds, through the inverse of
 * BoxToWorldMatrix, as the view-aligned geometry's.
 *
 * Update() recomputes only when an input changed (this object's MTime, the grid's and the
 * matrix's). Bad input — a cell that is not a VTK_TETRA (reported with its id and type), a slice
 * spacing <= 0 or NaN, a zero normal, a singular matrix, more slices than MaximumNumberOfSlices —
 * is reported with vtkErrorMacro naming it; Update() then returns false and the output is empty.
 *
 * Supports: any tetrahedral grid (disconnected, concave regions), any affine box matrix. Does not
 * support yet: other cell types (tetrahedralize them first, e.g. vtkDataSetTriangleFilter),
 * closed surfaces (vtkDelaunay3D or TetGen to tetrahedralize), near-plane and clipping-plane
 * clipping of the polygons, the mapper drawing them.
 */
#ifndef vtkTetrahedralSliceGeometry_h
#define vtkTetrahedralSliceGeometry_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkSliceGeometry.h"

#include <vector> // for the output arrays

class vtkUnstructuredGrid;

class LAMINAVOLUMESLICING_EXPORT vtkTetrahedralSliceGeometry : public vtkSliceGeometry
{
public:
  static vtkTetrahedralSliceGeometry* New();
  vtkTypeMacro(vtkTetrahedralSliceGeometry, vtkSliceGeometry);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The region: a grid of VTK_TETRA cells in world coordinates. Held, not copied.
  void SetInputData(vtkUnstructuredGrid* grid);
  vtkUnstructuredGrid* GetInput() const;
  ///@}

  ///@{
  /// The volume box in box coordinates (texture coordinates are normalized over it). Default is
  /// 0, 1, 0, 1, 0, 1.
  vtkSetVector6Macro(BoxBounds, double);
  vtkGetVector6Macro(BoxBounds, double);
  ///@}

  ///@{
  /// The slicing normal in world coordinates, towards the camera; normalized by Update().
  /// Default is 0, 0, 1.
  vtkSetVector3Macro(SliceNormal, double);
  vtkGetVector3Macro(SliceNormal, double);
  ///@}

  ///@{
  /// The distance between slice planes in world units, > 0. Default is 1.
  vtkSetMacro(SliceSpacing, double);
  vtkGetMacro(SliceSpacing, double);
  ///@}

  /// Includes the grid's and the matrix's MTime.
  vtkMTimeType GetMTime() override;

  ///@{
  /**
   * The slices of the last Update(), back to front: slice i lies on the plane x.n =
   * GetSliceOffset(i) and holds the triangles [GetSliceFirstTriangle(i), GetSliceFirstTriangle(i)
   * + GetSliceNumberOfTriangles(i)) of GetTriangleIndices(); GetSliceArea(i) is the area of its
   * polygons (the plane's section of the region).
   */
  int GetNumberOfSlices() const { return static_cast<int>(this->Slices.size()); }
  double GetSliceOffset(int slice) const { return this->SliceAt(slice).Offset; }
  vtkIdType GetSliceFirstTriangle(int slice) const { return this->SliceAt(slice).FirstTriangle; }
  vtkIdType GetSliceNumberOfTriangles(int slice) const
  {
    return this->SliceAt(slice).NumberOfTriangles;
  }
  double GetSliceArea(int slice) const { return this->SliceAt(slice).Area; }
  ///@}

  ///@{
  /// The triangles of all polygons (a fan per polygon), three vertex indices each.
  vtkIdType GetNumberOfTriangles() const
  {
    return static_cast<vtkIdType>(this->TriangleIndices.size() / 3);
  }
  const vtkIdType* GetTriangleIndices() const VTK_SIZEHINT(3 * GetNumberOfTriangles())
  {
    return this->TriangleIndices.data();
  }
  ///@}

  /// The number of polygons of the last Update() (triangles and quadrilaterals).
  vtkIdType GetNumberOfPolygons() const { return this->NumberOfPolygons; }

protected:
  vtkTetrahedralSliceGeometry();
  ~vtkTetrahedralSliceGeometry() override;

  bool Compute() override;
  void ClearOutput() override;

  // Compute()'s steps on the state of one computation (defined in the .cxx): the settings and
  // cell types checked, the tetrahedra's offsets and planes collected, then each plane cut.
  struct Setup;
  bool CheckInputs(Setup& s);
  bool CollectTetrahedra(Setup& s);
  void CutPlane(Setup& s, size_t p);

  vtkSmartPointer<vtkUnstructuredGrid> Input;
  double BoxBounds[6] = { 0.0, 1.0, 0.0, 1.0, 0.0, 1.0 };
  double SliceNormal[3] = { 0.0, 0.0, 1.0 };
  double SliceSpacing = 1.0;

  struct Slice
  {
    double Offset;
    vtkIdType FirstTriangle;
    vtkIdType NumberOfTriangles;
    double Area;
  };
  std::vector<Slice> Slices;
  const Slice& SliceAt(int slice) const; // asserted in range
  std::vector<vtkIdType> TriangleIndices;
  vtkIdType NumberOfPolygons = 0;

private:
  vtkTetrahedralSliceGeometry(const vtkTetrahedralSliceGeometry&) = delete;
  void operator=(const vtkTetrahedralSliceGeometry&) = delete;
};

#endif
