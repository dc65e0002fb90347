#include "vtkTextureSliceFramePlan.h"

#include "vtkAlgorithm.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceShaders.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace lamina
{
namespace
{
// The shader's blend of the mapper's blend mode (the same code), or -1 (with an error) for one
// not supported.
int ShaderBlendOf(vtkTextureSliceVolumeMapper* mapper)
{
  const int blend = mapper->GetBlendMode();
  if (blend < SB_COMPOSITE || blend > SB_SLICE)
  {
    vtkErrorWithObjectMacro(
      mapper, "Blend mode " << blend << " is not a vtkVolumeMapper blend mode");
    return -1;
  }
  return blend;
}

// The slice blend mode: the volume property's SliceFunction, a vtkPlane (world coordinates, as
// VTK's GPU ray caster takes it), with a normal that is not zero.
bool PlanSlice(vtkTextureSliceVolumeMapper* mapper, vtkVolumeProperty* property,
  PlanWarnings& warned, FramePlan& plan)
{
  vtkPlane* plane = vtkPlane::SafeDownCast(property->GetSliceFunction());
  if (!plane)
  {
    vtkErrorWithObjectMacro(mapper,
      "The slice blend mode needs the volume property's SliceFunction, a vtkPlane; it is "
        << (property->GetSliceFunction() ? property->GetSliceFunction()->GetClassName()
                                         : "not set"));
    return false;
  }
  plane->GetOrigin(plan.SliceOrigin);
  plane->GetNormal(plan.SliceNormal);
  if (!(vtkMath::Normalize(plan.SliceNormal) > 0.0) || !std::isfinite(plan.SliceOrigin[0]) ||
    !std::isfinite(plan.SliceOrigin[1]) || !std::isfinite(plan.SliceOrigin[2]))
  {
    vtkErrorWithObjectMacro(
      mapper, "The slice plane needs a finite origin and a normal that is not 0");
    return false;
  }
  if (property->GetShade(0) && !warned.SliceShading)
  {
    warned.SliceShading = true;
    vtkWarningWithObjectMacro(
      mapper, "The slice blend mode is drawn unshaded (shading it is not supported yet)");
  }
  return true;
}

// The input: image data with scalars, a real extent and a usable spacing.
bool PlanInput(vtkTextureSliceVolumeMapper* mapper, FramePlan& plan)
{
  if (mapper->GetInputAlgorithm())
  {
    mapper->GetInputAlgorithm()->Update();
  }
  vtkImageData* input = vtkImageData::SafeDownCast(mapper->GetInput());
  if (!input)
  {
    vtkErrorWithObjectMacro(mapper, "The input is not vtkImageData");
    return false;
  }
  plan.Input = input;
  int* dims = plan.Dims;
  input->GetDimensions(dims);
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1)
  {
    vtkErrorWithObjectMacro(mapper,
      "The input volume is empty (dimensions " << dims[0] << " x " << dims[1] << " x " << dims[2]
                                               << ")");
    return false;
  }
  double spacing[3];
  input->GetSpacing(spacing);
  for (int a = 0; a < 3; ++a)
  {
    if (!std::isfinite(spacing[a]) || spacing[a] == 0.0)
    {
      vtkErrorWithObjectMacro(mapper,
        "The input spacing " << spacing[0] << ", " << spacing[1] << ", " << spacing[2]
                             << " must be finite and nonzero");
      return false;
    }
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(input, mapper->GetScalarMode(),
    mapper->GetArrayAccessMode(), mapper->GetArrayId(), mapper->GetArrayName(), cellFlag);
  if (!scalars)
  {
    vtkErrorWithObjectMacro(
      mapper, "The input has no scalars to render (scalar mode " << mapper->GetScalarMode() << ")");
    return false;
  }
  plan.Scalars = scalars;
  plan.CellData = cellFlag == 1;
  for (int a = 0; a < 3; ++a)
  {
    plan.TexDims[a] = plan.CellData ? std::max(1, dims[a] - 1) : dims[a];
  }
  // The voxel count in 64 bits, checked: dimensions up to 2^31 - 1 each must not overflow.
  long long expected = 0;
  if (__builtin_mul_overflow(static_cast<long long>(plan.TexDims[0]), plan.TexDims[1], &expected) ||
    __builtin_mul_overflow(expected, static_cast<long long>(plan.TexDims[2]), &expected))
  {
    vtkErrorWithObjectMacro(mapper,
      "The input volume " << dims[0] << " x " << dims[1] << " x " << dims[2]
                          << " has more voxels than a 64-bit count holds");
    return false;
  }
  if (scalars->GetNumberOfTuples() != expected)
  {
    vtkErrorWithObjectMacro(mapper,
      "The scalar array '" << (scalars->GetName() ? scalars->GetName() : "") << "' has "
                           << scalars->GetNumberOfTuples() << " tuples where the volume needs "
                           << expected);
    return false;
  }
  return true;
}

// Components: one; independent (each with its own functions and weight, VTK's weighted mix);
// dependent two (colour of the first, opacity of the second) or four (unsigned char RGBA).
// Gradients, shading and pre-integration follow from them and the blend.
bool PlanComponents(vtkTextureSliceVolumeMapper* mapper, vtkVolumeProperty* property,
  PlanWarnings& warned, FramePlan& plan)
{
  vtkDataArray* scalars = plan.Scalars;
  const int components = scalars->GetNumberOfComponents();
  plan.Components = components;
  plan.ComponentMode = COMPONENTS_INDEPENDENT;
  if (components > 4)
  {
    vtkErrorWithObjectMacro(
      mapper, "The scalars have " << components << " components; at most 4 are supported");
    return false;
  }
  if (components > 1 && !property->GetIndependentComponents())
  {
    if (components == 2 && property->GetColorChannels(0) == 3)
    {
      plan.ComponentMode = COMPONENTS_DEPENDENT_TWO;
    }
    else if (components == 4 && scalars->GetDataType() == VTK_UNSIGNED_CHAR)
    {
      plan.ComponentMode = COMPONENTS_DEPENDENT_RGBA;
    }
    else
    {
      vtkErrorWithObjectMacro(mapper,
        "Dependent components need 2 components and an RGB colour function, or 4 "
        "unsigned char components (RGBA); got "
          << components << " " << scalars->GetDataTypeAsString() << " components");
      return false;
    }
  }
  // Gradients: shading (composite and isosurfaces, as VTK's ray caster) and gradient opacity.
  const int shaderBlend = plan.ShaderBlend;
  const bool surfaceBlend = shaderBlend == SB_COMPOSITE || shaderBlend == SB_ISOSURFACE;
  plan.Shading = property->GetShade(0) && surfaceBlend;
  plan.SpecularModel = mapper->GetSpecularModel();
  plan.GradientOpacity =
    property->HasGradientOpacity(0) && !property->GetDisableGradientOpacity(0) && surfaceBlend;
  plan.Gradients = plan.Shading || plan.GradientOpacity;
  if (components > 1 && shaderBlend != SB_COMPOSITE)
  {
    vtkErrorWithObjectMacro(
      mapper, "Multi-component data is rendered in composite blend mode only (yet)");
    return false;
  }
  // Pre-integration: composite blending of one-component data, both modes (the other blend
  // modes do not integrate the transfer function along the ray).
  plan.PreIntegrate = mapper->GetPreIntegration() && shaderBlend == SB_COMPOSITE && components == 1;
  if (mapper->GetPreIntegration() && !plan.PreIntegrate && shaderBlend == SB_COMPOSITE &&
    !warned.PreIntegration)
  {
    warned.PreIntegration = true;
    vtkWarningWithObjectMacro(mapper,
      "Pre-integration is not supported yet for multi-component data: the volume "
      "is drawn post-classified");
  }
  plan.GhostTexels = shaderBlend == SB_ISOSURFACE || plan.PreIntegrate ? 3 : 1;
  return true;
}

// Isosurfaces: the property's iso values, ascending (at most 8). Returns false for none.
bool PlanIsoValues(
  vtkTextureSliceVolumeMapper* mapper, vtkVolumeProperty* property, FramePlan& plan)
{
  std::vector<double>& isoValues = plan.IsoValues;
  vtkContourValues* contours = property->GetIsoSurfaceValues();
  for (int i = 0; contours && i < contours->GetNumberOfContours(); ++i)
  {
    if (std::isfinite(contours->GetValue(i)))
    {
      isoValues.push_back(contours->GetValue(i));
    }
  }
  std::sort(isoValues.begin(), isoValues.end());
  if (isoValues.empty())
  {
    return false;
  }
  if (isoValues.size() > 8)
  {
    vtkWarningWithObjectMacro(
      mapper, << isoValues.size() << " iso values: the first 8 (ascending) are drawn");
    isoValues.resize(8);
  }
  return true;
}

// The mask: binary in every blend mode; a label map for composite blending of one component
// (VTK's ray caster draws it nowhere else), post-classified.
void PlanMask(vtkTextureSliceVolumeMapper* mapper, vtkVolumeProperty* property,
  PlanWarnings& warned, FramePlan& plan)
{
  plan.MaskInput = mapper->GetMaskInput();
  plan.LabelMap =
    plan.MaskInput && mapper->GetMaskType() == vtkTextureSliceVolumeMapper::LabelMapMaskType;
  if (!plan.LabelMap)
  {
    return;
  }
  if (plan.Components > 1 || plan.ShaderBlend != SB_COMPOSITE)
  {
    if (!warned.LabelMapIgnored)
    {
      warned.LabelMapIgnored = true;
      vtkWarningWithObjectMacro(mapper,
        "A label-map mask applies to composite blending of one-component data (as VTK's ray "
        "caster draws it): the volume is drawn without the mask");
    }
    plan.MaskInput = nullptr;
    plan.LabelMap = false;
    return;
  }
  if (plan.PreIntegrate)
  {
    if (!warned.LabelMapPreIntegration)
    {
      warned.LabelMapPreIntegration = true;
      vtkWarningWithObjectMacro(mapper,
        "Pre-integration is not supported yet with a label-map mask: the volume is drawn "
        "post-classified");
    }
    plan.PreIntegrate = false;
    plan.GhostTexels = 1;
  }
  // The labels' gradient opacity (as VTK's ray caster: on labelled samples, the 1D table's on
  // the others) needs the gradients.
  plan.LabelGradientOpacity = property->HasLabelGradientOpacity();
  plan.Gradients = plan.Gradients || plan.LabelGradientOpacity;
}

// A 2D transfer function (TF_2D): the property's RGBA float image over the scalar range (x) and
// gradient magnitude (y, [0, a quarter of the range] per mean voxel spacing), as VTK's ray caster
// takes it; composite blending of one component (elsewhere the 1D functions are drawn, warned),
// post-classified, without a label map. False (an error named) for a missing or malformed image.
bool PlanTransfer2D(vtkTextureSliceVolumeMapper* mapper, vtkVolumeProperty* property,
  PlanWarnings& warned, FramePlan& plan)
{
  if (property->GetTransferFunctionMode() != vtkVolumeProperty::TF_2D)
  {
    return true;
  }
  if (plan.Components > 1 || plan.ShaderBlend != SB_COMPOSITE)
  {
    if (!warned.Transfer2DIgnored)
    {
      warned.Transfer2DIgnored = true;
      vtkWarningWithObjectMacro(mapper,
        "The volume property's 2D transfer function (TransferFunctionMode TF_2D) is drawn in "
        "composite blending of one-component data only (yet): the 1D colour and opacity "
        "functions are drawn");
    }
    return true;
  }
  vtkImageData* image = property->GetTransferFunction2D(0);
  if (!image)
  {
    vtkErrorWithObjectMacro(mapper,
      "The volume property's TransferFunctionMode is TF_2D but it has no 2D transfer function "
      "(vtkVolumeProperty::SetTransferFunction2D)");
    return false;
  }
  int dims[3];
  image->GetDimensions(dims);
  vtkDataArray* rgba = image->GetPointData()->GetScalars();
  if (dims[2] != 1 || dims[0] < 1 || dims[1] < 1 || !rgba || rgba->GetDataType() != VTK_FLOAT ||
    rgba->GetNumberOfComponents() != 4 ||
    rgba->GetNumberOfTuples() != static_cast<vtkIdType>(dims[0]) * dims[1])
  {
    vtkErrorWithObjectMacro(mapper,
      "The volume property's 2D transfer function must be a W x H x 1 image of 4-component "
      "float point scalars (RGBA), as VTK's ray caster takes it; it is "
        << dims[0] << " x " << dims[1] << " x " << dims[2] << " with "
        << (rgba ? std::to_string(rgba->GetNumberOfComponents()) + "-component " +
                 rgba->GetDataTypeAsString() + " scalars"
                 : std::string("no point scalars")));
    return false;
  }
  plan.Transfer2D = image;
  plan.GradientOpacity = false; // the 2D function holds it
  plan.Gradients = true;
  if (plan.PreIntegrate)
  {
    if (!warned.Transfer2DPreIntegration)
    {
      warned.Transfer2DPreIntegration = true;
      vtkWarningWithObjectMacro(mapper,
        "Pre-integration is not supported yet with a 2D transfer function: the volume is drawn "
        "post-classified");
    }
    plan.PreIntegrate = false;
    plan.GhostTexels = 1;
  }
  if (plan.LabelMap)
  {
    if (!warned.Transfer2DLabelMap)
    {
      warned.Transfer2DLabelMap = true;
      vtkWarningWithObjectMacro(mapper,
        "A label-map mask is not drawn with a 2D transfer function (yet): the volume is drawn "
        "through the 2D function without the mask");
    }
    plan.MaskInput = nullptr;
    plan.LabelMap = false;
  }
  return true;
}

// What VTK's GPU ray caster honours and this mapper does not yet, named once each (the frame is
// drawn without it).
void WarnUnsupported(
  vtkTextureSliceVolumeMapper* mapper, vtkVolumeProperty* property, PlanWarnings& warned)
{
  vtkPlaneCollection* planes = mapper->GetClippingPlanes();
  if (property->GetUseClippedVoxelIntensity() && planes && planes->GetNumberOfItems() > 0 &&
    !warned.ClippedVoxelIntensity)
  {
    warned.ClippedVoxelIntensity = true;
    vtkWarningWithObjectMacro(mapper,
      "The volume property's UseClippedVoxelIntensity is not supported yet: the clipped "
      "voxels are cut away");
  }
}
}

//------------------------------------------------------------------------------
int MakeFramePlan(vtkTextureSliceVolumeMapper* mapper, vtkVolumeProperty* property,
  PlanWarnings& warned, FramePlan& plan)
{
  plan.ShaderBlend = ShaderBlendOf(mapper);
  if (plan.ShaderBlend < 0 || !PlanInput(mapper, plan))
  {
    return PLAN_FAILED;
  }
  plan.AxisAligned = mapper->GetSlicingMode() == vtkTextureSliceVolumeMapper::AXIS_ALIGNED;
  WarnUnsupported(mapper, property, warned);
  if (plan.ShaderBlend == SB_SLICE && !PlanSlice(mapper, property, warned, plan))
  {
    return PLAN_FAILED;
  }
  if (!PlanComponents(mapper, property, warned, plan))
  {
    return PLAN_FAILED;
  }
  PlanMask(mapper, property, warned, plan);
  if (!PlanTransfer2D(mapper, property, warned, plan))
  {
    return PLAN_FAILED;
  }
  // None draws nothing, uploads nothing.
  if (plan.ShaderBlend == SB_ISOSURFACE && !PlanIsoValues(mapper, property, plan))
  {
    return PLAN_EMPTY;
  }
  return PLAN_READY;
}
}
