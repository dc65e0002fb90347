/**
 * @class   vtkBoxSliceGeometry
 * @brief   The settings and output the two box slicers share: clipping planes, the cropping box
 *          and the slices as a triangle list.
 *
 * An abstract base of vtkViewAlignedSliceGeometry and vtkAxisAlignedSliceGeometry (on
 * vtkSliceGeometry), GL-free: both cut the volume's box into convex polygons, clip them with
 * world-space planes, crop them to a sub-box and hand them out as triangle fans.
 */
#ifndef vtkBoxSliceGeometry_h
#define vtkBoxSliceGeometry_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkSliceGeometry.h"

class vtkPlaneCollection;

class LAMINAVOLUMESLICING_EXPORT vtkBoxSliceGeometry : public vtkSliceGeometry
{
public:
  vtkTypeMacro(vtkBoxSliceGeometry, vtkSliceGeometry);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * World-space clipping planes (VTK's convention: (x - origin).normal >= 0 is kept). Held, not
   * copied; the planes' own changes are seen by Update(). Default is nullptr (none).
   */
  void SetClippingPlanes(vtkPlaneCollection* planes);
  vtkPlaneCollection* GetClippingPlanes() const;
  ///@}

  ///@{
  /**
   * Cropping: when on, the slices cover only the box ∩ CroppingBox (box coordinates: xmin, xmax,
   * ymin, ymax, zmin, zmax); texture coordinates stay normalized over the whole box. An empty
   * intersection yields no slices. Default is off and 0, 1, 0, 1, 0, 1.
   */
  vtkSetMacro(Cropping, bool);
  vtkGetMacro(Cropping, bool);
  vtkBooleanMacro(Cropping, bool);
  vtkSetVector6Macro(CroppingBox, double);
  vtkGetVector6Macro(CroppingBox, double);
  ///@}

  /// Includes the MTime of the matrix, the plane collection and each of its planes.
  vtkMTimeType GetMTime() override;

  ///@{
  /**
   * The slices as a flat triangle list, back to front: each polygon fanned from its first
   * vertex, 3 vertex indices per triangle, counter-clockwise seen from the camera.
   */
  vtkIdType GetNumberOfTriangles() const
  {
    return static_cast<vtkIdType>(this->TriangleIndices.size() / 3);
  }
  const unsigned int* GetTriangleIndices() const VTK_SIZEHINT(3 * GetNumberOfTriangles())
  {
    return this->TriangleIndices.data();
  }
  ///@}

protected:
  vtkBoxSliceGeometry();
  ~vtkBoxSliceGeometry() override;

  void ClearOutput() override;

  /**
   * With Cropping on, [lo, hi] (box coordinates per axis) intersected with the CroppingBox, and
   * `empty` set when the intersection is empty on any axis; false (with an error) when the
   * cropping box is not finite with min <= max.
   */
  bool CropBox(double lo[3], double hi[3], bool& empty);

  /**
   * The triangle list expanded for a vertex buffer without an index buffer: 9 floats of
   * positions relative to `origin` (nullptr: the world origin) and 9 of texture coordinates per
   * triangle.
   */
  void ExpandVertices(std::vector<float>& positions, std::vector<float>& textureCoordinates,
    const double origin[3]) const;

  vtkSmartPointer<vtkPlaneCollection> ClippingPlanes;
  bool Cropping = false;
  double CroppingBox[6] = { 0.0, 1.0, 0.0, 1.0, 0.0, 1.0 };
  std::vector<unsigned int> TriangleIndices;

private:
  vtkBoxSliceGeometry(const vtkBoxSliceGeometry&) = delete;
  void operator=(const vtkBoxSliceGeometry&) = delete;
};

#endif
