#include "vtkTextureSliceMultiVolume.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkAlgorithm.h"
#include "vtkDataSet.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"

#include <algorithm>

vtkStandardNewMacro(vtkTextureSliceMultiVolume);

//------------------------------------------------------------------------------
double* vtkTextureSliceMultiVolume::GetBounds()
{
  double previous[6];
  std::copy(this->Bounds, this->Bounds + 6, previous);
  vtkMath::UninitializeBounds(this->Bounds);
  vtkAbstractVolumeMapper* mapper = this->Mapper;
  if (!mapper)
  {
    return this->Bounds;
  }
  bool first = true;
  for (const auto& entry : this->Volumes)
  {
    const int port = entry.first;
    vtkVolume* volume = entry.second;
    if (!volume || port >= mapper->GetNumberOfInputPorts() ||
      mapper->GetNumberOfInputConnections(port) == 0)
    {
      continue;
    }
    if (vtkAlgorithm* source = mapper->GetInputAlgorithm(port, 0))
    {
      source->Update();
    }
    auto* data = vtkDataSet::SafeDownCast(mapper->GetInputDataObject(port, 0));
    if (!data)
    {
      continue;
    }
    double b[6];
    data->GetBounds(b);
    if (!vtkMath::AreBoundsInitialized(b))
    {
      continue;
    }
    volume->ComputeMatrix();
    const auto world = this->ComputeAABounds(b, volume->GetMatrix());
    for (int a = 0; a < 3; ++a)
    {
      this->Bounds[2 * a] = first ? world[2 * a] : std::min(this->Bounds[2 * a], world[2 * a]);
      this->Bounds[2 * a + 1] =
        first ? world[2 * a + 1] : std::max(this->Bounds[2 * a + 1], world[2 * a + 1]);
    }
    first = false;
  }
  if (!first && !std::equal(previous, previous + 6, this->Bounds))
  {
    // As vtkMultiVolume: a translation to the box's low corner, the box's size as the texture
    // matrix, the data bounds from the origin.
    this->Matrix->Identity();
    for (int a = 0; a < 3; ++a)
    {
      this->Matrix->SetElement(a, 3, this->Bounds[2 * a]);
      this->TexToBBox->SetElement(a, a, this->Bounds[2 * a + 1] - this->Bounds[2 * a]);
      this->DataBounds[2 * a] = 0.0;
      this->DataBounds[2 * a + 1] = this->Bounds[2 * a + 1] - this->Bounds[2 * a];
    }
    this->BoundsComputeTime.Modified();
  }
  return this->Bounds;
}

//------------------------------------------------------------------------------
void vtkTextureSliceMultiVolume::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
