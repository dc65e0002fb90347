#include "vtkTextureSliceVolumeRepresentation.h"

#include "vtkObjectFactory.h"
#include "vtkTextureSliceVolumeMapper.h"

#include <cassert>

vtkStandardNewMacro(vtkTextureSliceVolumeRepresentation);

vtkTextureSliceVolumeRepresentation::vtkTextureSliceVolumeRepresentation()
{
  // The superclass made its own mapper and connects whatever VolumeMapper holds at render time
  // (input, scalar array, cropping planes, the actor's mapper): replacing it here is all it takes.
  this->VolumeMapper = vtkSmartPointer<vtkTextureSliceVolumeMapper>::New();
}

vtkTextureSliceVolumeRepresentation::~vtkTextureSliceVolumeRepresentation() = default;

vtkTextureSliceVolumeMapper* vtkTextureSliceVolumeRepresentation::GetSliceMapper()
{
  auto* mapper = vtkTextureSliceVolumeMapper::SafeDownCast(this->VolumeMapper);
  assert(mapper && "the representation's mapper is always a vtkTextureSliceVolumeMapper");
  return mapper;
}

void vtkTextureSliceVolumeRepresentation::SetSlicingMode(int mode)
{
  if (mode != vtkTextureSliceVolumeMapper::AXIS_ALIGNED &&
    mode != vtkTextureSliceVolumeMapper::VIEW_ALIGNED)
  {
    vtkErrorMacro(
      "SlicingMode " << mode << " is not a slicing mode (0 axis-aligned, 1 view-aligned)");
    return;
  }
  this->GetSliceMapper()->SetSlicingMode(mode);
}

void vtkTextureSliceVolumeRepresentation::SetSlicesPerVoxel(double slicesPerVoxel)
{
  if (!(slicesPerVoxel >= 0.0 && slicesPerVoxel <= 1024.0))
  {
    vtkErrorMacro("SlicesPerVoxel " << slicesPerVoxel << " is outside [0, 1024]");
    return;
  }
  this->GetSliceMapper()->SetSlicesPerVoxel(slicesPerVoxel);
}

void vtkTextureSliceVolumeRepresentation::SetStackBlendBand(double degrees)
{
  if (!(degrees >= 0.0 && degrees <= 45.0))
  {
    vtkErrorMacro("StackBlendBand " << degrees << " is outside [0, 45] degrees");
    return;
  }
  this->GetSliceMapper()->SetStackBlendBand(degrees);
}

void vtkTextureSliceVolumeRepresentation::SetMaxTextureMemoryMB(int megabytes)
{
  if (megabytes < 1)
  {
    vtkErrorMacro("MaxTextureMemoryMB " << megabytes << " is below 1 MB");
    return;
  }
  this->GetSliceMapper()->SetMaxMemoryInBytes(static_cast<vtkIdType>(megabytes) << 20);
}

void vtkTextureSliceVolumeRepresentation::SetEmptySpaceSkipping(bool on)
{
  this->GetSliceMapper()->SetEmptySpaceSkipping(on);
}

void vtkTextureSliceVolumeRepresentation::SetEarlyTermination(bool on)
{
  this->GetSliceMapper()->SetEarlyTermination(on);
}

void vtkTextureSliceVolumeRepresentation::SetAutoAdjustSlices(bool on)
{
  this->GetSliceMapper()->SetAutoAdjustSlices(on);
}

void vtkTextureSliceVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SliceMapper:\n";
  this->GetSliceMapper()->PrintSelf(os, indent.GetNextIndent());
}
