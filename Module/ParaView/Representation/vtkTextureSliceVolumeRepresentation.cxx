#include "vtkTextureSliceVolumeRepresentation.h"

#include "vtkMultiProcessController.h"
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

void vtkTextureSliceVolumeRepresentation::SetBlendMode(int mode)
{
  if (mode < vtkVolumeMapper::COMPOSITE_BLEND || mode > vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    vtkErrorMacro("BlendMode " << mode
                               << " is not one of this representation's blend modes (0 composite, "
                                  "1 maximum, 2 minimum, 3 average, 4 additive, 5 isosurface)");
    return;
  }
  this->Superclass::SetBlendMode(mode);
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  if (ranks > 1 && mode != vtkVolumeMapper::COMPOSITE_BLEND &&
    mode != vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    vtkWarningMacro("BlendMode " << mode << " on " << ranks
                                 << " ranks: ParaView composites the ranks' pictures OVER one "
                                    "another, so maximum, minimum, average and additive blending "
                                    "are right only where one rank's piece covers a pixel");
  }
}

void vtkTextureSliceVolumeRepresentation::SetUseGradientForTransfer2D(bool use)
{
  this->Superclass::SetUseGradientForTransfer2D(use);
  if (!use)
  {
    vtkWarningMacro("UseGradientForTransfer2D off (a 2D transfer function over a second array) is "
                    "not supported yet by the Slice Volume representation: the 2D transfer "
                    "function is drawn over the gradient magnitude");
  }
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

void vtkTextureSliceVolumeRepresentation::SetPreIntegration(bool on)
{
  this->GetSliceMapper()->SetPreIntegration(on);
}

void vtkTextureSliceVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SliceMapper:\n";
  this->GetSliceMapper()->PrintSelf(os, indent.GetNextIndent());
}
