#include "vtkSliceGeometry.h"

#include "vtkMatrix4x4.h"
#include "vtkSliceGeometryPrivate.h"

//------------------------------------------------------------------------------
vtkSliceGeometry::vtkSliceGeometry() = default;
vtkSliceGeometry::~vtkSliceGeometry() = default;

vtkCxxSetSmartPointerMacro(vtkSliceGeometry, BoxToWorldMatrix, vtkMatrix4x4);

vtkMatrix4x4* vtkSliceGeometry::GetBoxToWorldMatrix() const
{
  return this->BoxToWorldMatrix;
}

vtkMTimeType vtkSliceGeometry::GetMTime()
{
  return vtkSliceGeometryPrivate::GetInputsMTime(
    this->Superclass::GetMTime(), this->BoxToWorldMatrix, nullptr);
}

//------------------------------------------------------------------------------
bool vtkSliceGeometry::Update()
{
  const vtkMTimeType t = this->GetMTime();
  if (this->UpdateCount > 0 && t <= this->UpdateMTime)
  {
    return this->LastUpdateSucceeded;
  }
  this->UpdateMTime = t;
  ++this->UpdateCount;
  this->LastUpdateSucceeded = this->Compute();
  if (!this->LastUpdateSucceeded)
  {
    this->ClearOutput();
  }
  return this->LastUpdateSucceeded;
}

void vtkSliceGeometry::ClearOutput()
{
  this->Positions.clear();
  this->TextureCoordinates.clear();
}

//------------------------------------------------------------------------------
void vtkSliceGeometry::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BoxToWorldMatrix: " << this->BoxToWorldMatrix.GetPointer() << "\n";
  if (this->BoxToWorldMatrix)
  {
    this->BoxToWorldMatrix->PrintSelf(os, indent.GetNextIndent());
  }
  os << indent << "MaximumNumberOfSlices: " << this->MaximumNumberOfSlices << "\n";
  os << indent << "NumberOfVertices: " << this->GetNumberOfVertices() << "\n";
  os << indent << "UpdateCount: " << this->UpdateCount << "\n";
  os << indent << "LastUpdateSucceeded: " << this->LastUpdateSucceeded << "\n";
  os << indent << "UpdateMTime: " << this->UpdateMTime << "\n";
}
