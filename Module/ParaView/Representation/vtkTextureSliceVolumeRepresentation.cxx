#include "vtkTextureSliceVolumeRepresentation.h"

#include "vtkAppendFilter.h"
#include "vtkAppendPolyData.h"
#include "vtkCleanPolyData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkUnstructuredGrid.h"

#include <cassert>
#include <vector>

vtkStandardNewMacro(vtkTextureSliceVolumeRepresentation);

vtkTextureSliceVolumeRepresentation::vtkTextureSliceVolumeRepresentation()
{
  // The superclass made its own mapper and connects whatever VolumeMapper holds at render time
  // (input, scalar array, cropping planes, the actor's mapper): replacing it here is all it takes.
  this->VolumeMapper = vtkSmartPointer<vtkTextureSliceVolumeMapper>::New();
  this->SetNumberOfInputPorts(2);
}

vtkTextureSliceVolumeRepresentation::~vtkTextureSliceVolumeRepresentation() = default;

vtkTextureSliceVolumeMapper* vtkTextureSliceVolumeRepresentation::GetSliceMapper()
{
  auto* mapper = vtkTextureSliceVolumeMapper::SafeDownCast(this->VolumeMapper);
  assert(mapper && "the representation's mapper is always a vtkTextureSliceVolumeMapper");
  return mapper;
}

int vtkTextureSliceVolumeRepresentation::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return this->Superclass::FillInputPortInformation(port, info);
}

namespace
{
// Every rank's piece of the region appended into one dataset of the same type (points merged,
// so that faces between pieces are shared again); nullptr where no rank has a cell.
vtkSmartPointer<vtkDataSet> GatherRegion(vtkDataSet* piece)
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  std::vector<vtkSmartPointer<vtkDataObject>> pieces;
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    controller->AllGather(piece, pieces);
  }
  else
  {
    pieces.emplace_back(piece);
  }
  // A surface where the pieces that hold cells are surfaces (a rank without a piece sent an
  // empty grid).
  bool polyData = false;
  for (const auto& object : pieces)
  {
    auto* dataSet = vtkDataSet::SafeDownCast(object);
    if (dataSet && dataSet->GetNumberOfCells() > 0)
    {
      polyData = vtkPolyData::SafeDownCast(dataSet) != nullptr;
      break;
    }
  }
  vtkIdType cells = 0;
  vtkNew<vtkAppendFilter> grids;
  grids->MergePointsOn();
  vtkNew<vtkAppendPolyData> surfaces;
  for (const auto& object : pieces)
  {
    auto* dataSet = vtkDataSet::SafeDownCast(object);
    if (!dataSet || dataSet->GetNumberOfCells() == 0)
    {
      continue;
    }
    cells += dataSet->GetNumberOfCells();
    if (polyData)
    {
      surfaces->AddInputData(vtkPolyData::SafeDownCast(dataSet));
    }
    else
    {
      grids->AddInputData(dataSet);
    }
  }
  if (cells == 0)
  {
    return nullptr;
  }
  if (polyData)
  {
    vtkNew<vtkCleanPolyData> clean; // the pieces' shared points merged
    clean->SetInputConnection(surfaces->GetOutputPort());
    clean->PointMergingOn();
    clean->SetTolerance(0.0);
    clean->Update();
    return clean->GetOutput();
  }
  grids->Update();
  return grids->GetOutput();
}
}

int vtkTextureSliceVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // Every rank takes part in the gather when one has a region: the connection is the same on
  // all of them (the proxy's), so they agree on whether to gather; a rank without a piece sends
  // an empty grid.
  vtkSmartPointer<vtkDataSet> region;
  if (this->GetNumberOfInputConnections(1) > 0)
  {
    vtkDataSet* piece = vtkDataSet::GetData(inputVector[1], 0);
    vtkNew<vtkUnstructuredGrid> none;
    region = GatherRegion(piece ? piece : none.GetPointer());
  }
  this->GetSliceMapper()->SetRegionOfInterest(region);
  return this->Superclass::RequestData(request, inputVector, outputVector);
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
