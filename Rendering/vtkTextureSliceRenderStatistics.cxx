#include "vtkTextureSliceRenderStatistics.h"

#include "vtkObjectFactory.h"

#include <algorithm>
#include <cassert>
#include <iterator>

vtkStandardNewMacro(vtkTextureSliceRenderStatistics);

//------------------------------------------------------------------------------
void vtkTextureSliceRenderStatistics::Reset()
{
  this->SlicesDrawn = 0;
  this->PolygonsDrawn = 0;
  this->VerticesDrawn = 0;
  this->BricksDrawn = 0;
  this->BricksSkipped = 0;
  this->VolumeBytesUploaded = 0;
  this->TransferFunctionBytesUploaded = 0;
  this->SliceSpacing = 0.0;
  this->GPUTimeSeconds = -1.0;
  this->Rendered = false;
  std::fill(std::begin(this->PartSeconds), std::end(this->PartSeconds), 0.0);
  this->PartsProfiled = false;
  this->FragmentsShaded = -1;
  this->VolumeTextureBytes = 0;
  this->StacksUploaded = 0;
  this->StacksDrawn = 0;
  this->MajorAxis = -1;
  this->SecondStackWeight = 0.0;
  this->NumberOfBricks = 0;
  this->BricksUploaded = 0;
  this->BricksEvicted = 0;
  this->RegionsDrawn = 0;
  this->RegionLayers = 0;
  this->NumberOfVolumes = 1;
  this->PeelingStage = 0;
  this->NumberOfBlocks = 0;
  this->VisibleBlocks = 0;
  this->SliceReduction = 1.0;
  this->SlicesPerVoxel = 0.0;
  this->SlicesChosen = false;
  this->EstimatedError = -1.0;
  this->SlicesEstimated = false;
  this->AccumulationBits = 32;
  this->GradientsUsed = false;
  this->ExtinctionTableUsed = false;
  this->TerminatedPixels = 0;
  this->BricksOccluded = 0;
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkTextureSliceRenderStatistics::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SlicesDrawn: " << this->SlicesDrawn << "\n";
  os << indent << "PolygonsDrawn: " << this->PolygonsDrawn << "\n";
  os << indent << "VerticesDrawn: " << this->VerticesDrawn << "\n";
  os << indent << "BricksDrawn: " << this->BricksDrawn << "\n";
  os << indent << "BricksSkipped: " << this->BricksSkipped << "\n";
  os << indent << "VolumeBytesUploaded: " << this->VolumeBytesUploaded << "\n";
  os << indent << "TransferFunctionBytesUploaded: " << this->TransferFunctionBytesUploaded << "\n";
  os << indent << "SliceSpacing: " << this->SliceSpacing << "\n";
  os << indent << "GPUTimeSeconds: " << this->GPUTimeSeconds << "\n";
  os << indent << "Rendered: " << this->Rendered << "\n";
  os << indent << "VolumeTextureBytes: " << this->VolumeTextureBytes << "\n";
  os << indent << "StacksUploaded: " << this->StacksUploaded << "\n";
  os << indent << "StacksDrawn: " << this->StacksDrawn << "\n";
  os << indent << "MajorAxis: " << this->MajorAxis << "\n";
  os << indent << "SecondStackWeight: " << this->SecondStackWeight << "\n";
  os << indent << "NumberOfBricks: " << this->NumberOfBricks << "\n";
  os << indent << "BricksUploaded: " << this->BricksUploaded << "\n";
  os << indent << "BricksEvicted: " << this->BricksEvicted << "\n";
  os << indent << "RegionsDrawn: " << this->RegionsDrawn << "\n";
  os << indent << "RegionLayers: " << this->RegionLayers << "\n";
  os << indent << "NumberOfVolumes: " << this->NumberOfVolumes << "\n";
  os << indent << "PeelingStage: " << this->PeelingStage << "\n";
  os << indent << "NumberOfBlocks: " << this->NumberOfBlocks << "\n";
  os << indent << "VisibleBlocks: " << this->VisibleBlocks << "\n";
  os << indent << "SliceReduction: " << this->SliceReduction << "\n";
  os << indent << "SlicesPerVoxel: " << this->SlicesPerVoxel
     << (this->SlicesChosen ? " (chosen)" : "") << (this->SlicesEstimated ? " (estimated now)" : "")
     << ", estimated error " << this->EstimatedError << ", accumulation bits "
     << this->AccumulationBits << "\n";
  os << indent << "GradientsUsed: " << this->GradientsUsed << "\n";
  os << indent << "ExtinctionTableUsed: " << this->ExtinctionTableUsed << "\n";
  os << indent << "TerminatedPixels: " << this->TerminatedPixels << "\n";
  os << indent << "BricksOccluded: " << this->BricksOccluded << "\n";
  os << indent << "FragmentsShaded: " << this->FragmentsShaded << "\n";
}

//------------------------------------------------------------------------------
void vtkTextureSliceRenderStatistics::AddPartSeconds(int part, double seconds)
{
  assert(part >= 0 && part < NUMBER_OF_PARTS);
  this->PartSeconds[part] += seconds;
}

//------------------------------------------------------------------------------
const char* vtkTextureSliceRenderStatistics::GetPartName(int part)
{
  static const char* const names[NUMBER_OF_PARTS] = { "setup", "scene_depth", "chords", "region",
    "slices", "termination", "output" };
  return part >= 0 && part < NUMBER_OF_PARTS ? names[part] : "";
}
