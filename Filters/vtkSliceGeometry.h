/**
 * @class   vtkSliceGeometry
 * @brief   What Lamina's three slice geometries share: the box-to-world matrix, the slice limit,
 *          the output vertices, and Update()'s caching.
 *
 * An abstract base of vtkViewAlignedSliceGeometry, vtkAxisAlignedSliceGeometry (through
 * vtkBoxSliceGeometry) and vtkTetrahedralSliceGeometry, GL-free. Update() recomputes only when an
 * input changed since the last computation (this object's MTime and whatever GetMTime() adds: the
 * matrix here, the subclasses' own inputs); GetUpdateCount() counts the computations, failed ones
 * included. A failed computation empties the output, and Update() returns false again without
 * computing (nor reporting) again until an input changes.
 */
#ifndef vtkSliceGeometry_h
#define vtkSliceGeometry_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h"  // for the matrix
#include "vtkWrappingHints.h" // for VTK_SIZEHINT

#include <vector> // for the output arrays

class vtkMatrix4x4;

class LAMINAVOLUMESLICING_EXPORT vtkSliceGeometry : public vtkObject
{
public:
  vtkTypeMacro(vtkSliceGeometry, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The affine map from box coordinates to world (last row 0 0 0 1, non-singular). Held, not
   * copied: changing the matrix later is seen by Update(). Default is nullptr (the identity).
   */
  void SetBoxToWorldMatrix(vtkMatrix4x4* matrix);
  vtkMatrix4x4* GetBoxToWorldMatrix() const;
  ///@}

  ///@{
  /**
   * The most slices Update() will make (each subclass says what it counts); more is reported as
   * an error instead of being allocated. Default is 16384.
   */
  vtkSetClampMacro(MaximumNumberOfSlices, int, 1, 1 << 24);
  vtkGetMacro(MaximumNumberOfSlices, int);
  ///@}

  /// Includes the matrix's MTime (subclasses add their own inputs').
  vtkMTimeType GetMTime() override;

  /**
   * Recompute if an input changed since the last computation. Returns true on success (also
   * when there is nothing to slice); false with an error naming the input on bad input, with
   * the output emptied. When nothing changed it returns the last result without computing (nor
   * reporting) again.
   */
  bool Update();

  /// How many times Update() computed (failed computations included).
  vtkGetMacro(UpdateCount, int);

  ///@{
  /**
   * All vertices of the last Update(): GetNumberOfVertices() world positions (x, y, z) and
   * texture coordinates (s, t, r), flat, in slice order.
   */
  vtkIdType GetNumberOfVertices() const
  {
    return static_cast<vtkIdType>(this->Positions.size() / 3);
  }
  const double* GetPositions() const VTK_SIZEHINT(3 * GetNumberOfVertices())
  {
    return this->Positions.data();
  }
  const double* GetTextureCoordinates() const VTK_SIZEHINT(3 * GetNumberOfVertices())
  {
    return this->TextureCoordinates.data();
  }
  ///@}

protected:
  vtkSliceGeometry();
  ~vtkSliceGeometry() override;

  /// One computation, on inputs that changed; false (with an error) on bad input.
  virtual bool Compute() = 0;
  /// Empty every output (a subclass clears its own and calls this).
  virtual void ClearOutput();

  vtkSmartPointer<vtkMatrix4x4> BoxToWorldMatrix;
  int MaximumNumberOfSlices = 16384;
  std::vector<double> Positions;
  std::vector<double> TextureCoordinates;
  int UpdateCount = 0;
  bool LastUpdateSucceeded = false;
  vtkMTimeType UpdateMTime = 0; // the inputs' MTime the output was computed from

private:
  vtkSliceGeometry(const vtkSliceGeometry&) = delete;
  void operator=(const vtkSliceGeometry&) = delete;
};

#endif
