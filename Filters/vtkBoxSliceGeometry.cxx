#include "vtkBoxSliceGeometry.h"

#include "vtkPlaneCollection.h"
#include "vtkSliceGeometryPrivate.h"

#include <algorithm>

//------------------------------------------------------------------------------
vtkBoxSliceGeometry::vtkBoxSliceGeometry() = default;
vtkBoxSliceGeometry::~vtkBoxSliceGeometry() = default;

vtkCxxSetSmartPointerMacro(vtkBoxSliceGeometry, ClippingPlanes, vtkPlaneCollection);

vtkPlaneCollection* vtkBoxSliceGeometry::GetClippingPlanes() const
{
  return this->ClippingPlanes;
}

vtkMTimeType vtkBoxSliceGeometry::GetMTime()
{
  return vtkSliceGeometryPrivate::GetInputsMTime(
    this->Superclass::GetMTime(), nullptr, this->ClippingPlanes);
}

void vtkBoxSliceGeometry::ClearOutput()
{
  this->Superclass::ClearOutput();
  this->TriangleIndices.clear();
}

bool vtkBoxSliceGeometry::CropBox(double lo[3], double hi[3], bool& empty)
{
  if (!this->Cropping)
  {
    return true;
  }
  const double* crop = this->CroppingBox;
  if (!vtkSliceGeometryPrivate::CheckCroppingBox(this, crop))
  {
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    lo[a] = std::max(lo[a], crop[2 * a]);
    hi[a] = std::min(hi[a], crop[2 * a + 1]);
    empty = empty || lo[a] > hi[a];
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkBoxSliceGeometry::ExpandVertices(std::vector<float>& positions,
  std::vector<float>& textureCoordinates, const double origin[3]) const
{
  const double zero[3] = { 0.0, 0.0, 0.0 };
  const double* shift = origin ? origin : zero;
  positions.resize(this->TriangleIndices.size() * 3);
  textureCoordinates.resize(this->TriangleIndices.size() * 3);
  for (size_t i = 0; i < this->TriangleIndices.size(); ++i)
  {
    const size_t vertex = this->TriangleIndices[i];
    for (int c = 0; c < 3; ++c)
    {
      positions[3 * i + c] = static_cast<float>(this->Positions[3 * vertex + c] - shift[c]);
      textureCoordinates[3 * i + c] = static_cast<float>(this->TextureCoordinates[3 * vertex + c]);
    }
  }
}

//------------------------------------------------------------------------------
void vtkBoxSliceGeometry::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ClippingPlanes: " << this->ClippingPlanes.GetPointer() << "\n";
  os << indent << "Cropping: " << (this->Cropping ? "On" : "Off") << "\n";
  const double* c = this->CroppingBox;
  os << indent << "CroppingBox: " << c[0] << ", " << c[1] << ", " << c[2] << ", " << c[3] << ", "
     << c[4] << ", " << c[5] << "\n";
  os << indent << "NumberOfTriangles: " << this->GetNumberOfTriangles() << "\n";
}
