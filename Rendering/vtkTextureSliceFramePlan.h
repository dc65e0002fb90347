// Private to Lamina (not installed, not wrapped).
// What the input and the volume property make of a one-volume frame, free of GL: the blend mode's
// shader code, the scalars and their texture dimensions, how the components are classified,
// gradients, shading and pre-integration, the iso values; checked, with an error naming what is
// wrong (reported on the mapper).
#ifndef vtkTextureSliceFramePlan_h
#define vtkTextureSliceFramePlan_h

#include <vector>

class vtkDataArray;
class vtkImageData;
class vtkTextureSliceVolumeMapper;
class vtkVolumeProperty;

namespace lamina
{
struct FramePlan
{
  int ShaderBlend = 0;                 // a ShaderBlend
  double SliceOrigin[3] = { 0, 0, 0 }; // SB_SLICE: the property's slice plane (world)
  double SliceNormal[3] = { 0, 0, 1 }; // ... its unit normal
  vtkImageData* Input = nullptr;
  vtkDataArray* Scalars = nullptr;
  int Dims[3] = { 0, 0, 0 };    // the image's point dimensions
  int TexDims[3] = { 0, 0, 0 }; // texels per axis (points, or cells for cell data)
  bool CellData = false;
  bool AxisAligned = false;
  int Components = 1;
  int ComponentMode = 0; // a ComponentModes
  bool Shading = false;
  int SpecularModel = 0; // vtkTextureSliceVolumeMapper::SpecularModels
  bool GradientOpacity = false;
  bool LabelGradientOpacity = false; // a label map's labels with gradient opacity
  bool Gradients = false;            // shading or gradient opacity, drawn
  bool PreIntegrate = false;
  // Ghost texels of a brick beyond the samples' support: one for gradients; three for
  // isosurfaces, whose crossing search spans a slab that may reach past the brick, and for
  // pre-integration, which samples the slab's two ends.
  int GhostTexels = 1;
  std::vector<double> IsoValues; // ascending, at most 8
  // A mask input (vtkTextureSliceVolumeMapper::SetMaskInput): binary, or a label map (composite
  // blending of one component only, as VTK's ray caster; elsewhere drawn without it, warned).
  vtkImageData* MaskInput = nullptr;
  bool LabelMap = false;
  // The property's 2D transfer function (TransferFunctionMode TF_2D: scalar x gradient
  // magnitude, RGBA float), drawn in composite blending of one component (else null).
  vtkImageData* Transfer2D = nullptr;
};

// The gradient-opacity tables a plan's gradients read: one a component for independent
// components (VTK's ray caster weighs each by every component's), else component 0's.
inline int GradientTables(const FramePlan& plan)
{
  return plan.ComponentMode == 0 && plan.Components > 1 ? plan.Components : 1;
}

// Warnings given once per mapper.
struct PlanWarnings
{
  bool Gradients = false;
  bool PreIntegration = false;
  bool SliceShading = false;
  bool ClippedVoxelIntensity = false;
  bool LabelMapIgnored = false;
  bool LabelMapPreIntegration = false;
  bool Transfer2DIgnored = false;
  bool Transfer2DPreIntegration = false;
  bool Transfer2DLabelMap = false;
};

enum PlanResults
{
  PLAN_FAILED = 0, ///< bad input: an error was reported on the mapper
  PLAN_EMPTY = 1,  ///< nothing to draw (isosurfaces without values): a correct, empty picture
  PLAN_READY = 2,
};

/// The plan of the mapper's next frame of its input with `property` (the input's pipeline is
/// updated first). Returns a PlanResults.
int MakeFramePlan(vtkTextureSliceVolumeMapper* mapper, vtkVolumeProperty* property,
  PlanWarnings& warned, FramePlan& plan);
}

#endif
