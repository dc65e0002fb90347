// vtkVolumeReferenceIntegrator::Render()'s checks and set-up (vtkReferenceSetUpPrivate.h), in the
// order Render() has always made them: the settings, the volume matrix, the field (an implicit
// function, or image data: geometry, scalars, components, values), the region of interest, the
// normalisation, the camera, the transfer functions and shading, and the step.
#include "vtkReferenceSetUpPrivate.h"

#include "vtkAbstractMapper.h" // For VTK_SCALAR_MODE_*
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkReferenceRayWalkerPrivate.h" // For CroppingPlanesInField
#include "vtkReferenceShadingPrivate.h"   // For SetUpShading
#include "vtkRegionOfInterestSurface.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace vtkReferenceIntegratorPrivate
{
namespace
{
//------------------------------------------------------------------------------
// What every input needs: a property, a camera, the image size, a blend mode, a step size and
// (composite, additive) a unit distance.
bool CheckSettings(const Settings& s, std::ostream& error)
{
  vtkVolumeProperty* prop = s.Property;
  if (!prop)
  {
    error << "no VolumeProperty set.";
    return false;
  }
  if (!s.Camera)
  {
    error << "no Camera set.";
    return false;
  }
  if (prop->GetTransferFunctionMode() == vtkVolumeProperty::TF_2D)
  {
    error << "a 2D transfer function (TransferFunctionMode TF_2D) is not integrated (yet).";
    return false;
  }
  const int w = s.ImageSize[0];
  const int h = s.ImageSize[1];
  if (w <= 0 || h <= 0)
  {
    error << "ImageSize " << w << " x " << h << " must be positive.";
    return false;
  }
  const int mode = s.BlendMode;
  if (mode != vtkVolumeMapper::COMPOSITE_BLEND &&
    mode != vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND &&
    mode != vtkVolumeMapper::MINIMUM_INTENSITY_BLEND &&
    mode != vtkVolumeMapper::AVERAGE_INTENSITY_BLEND && mode != vtkVolumeMapper::ADDITIVE_BLEND &&
    mode != vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    error << "BlendMode " << mode << " is not supported.";
    return false;
  }
  if (!(s.StepSize >= 0.0) || !IsFinite(s.StepSize))
  {
    error << "StepSize " << s.StepSize << " must be >= 0 (0 = automatic).";
    return false;
  }
  const double unit = prop->GetScalarOpacityUnitDistance(0);
  if ((mode == vtkVolumeMapper::COMPOSITE_BLEND || mode == vtkVolumeMapper::ADDITIVE_BLEND) &&
    (!(unit > 0.0) || !IsFinite(unit)))
  {
    error << "VolumeProperty ScalarOpacityUnitDistance " << unit << " must be positive.";
    return false;
  }
  return true;
}

// The volume (model -> world) matrix: identity when none is set.
bool ModelMatrix(const Settings& s, double mv[16], std::ostream& error)
{
  if (s.VolumeMatrix)
  {
    vtkMatrix4x4::DeepCopy(mv, s.VolumeMatrix);
  }
  else
  {
    vtkMatrix4x4::Identity(mv);
  }
  if (!AllFinite(mv, 16) || vtkMatrix4x4::Determinant(mv) == 0.0)
  {
    error << "VolumeMatrix is singular or not finite.";
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
// An implicit field: its box in model space, field space -> world (the volume matrix) and the
// automatic step (1/128 of the box's shortest edge in world units).
bool SetUpImplicit(const Settings& s, const double mv[16], SetUp& su, double f2w[16],
  double& autoStep, std::ostream& error)
{
  Scene& sc = su.Sc;
  const double* b = s.ImplicitFieldBounds;
  if (!AllFinite(b, 6) || b[0] > b[1] || b[2] > b[3] || b[4] > b[5])
  {
    error << "ImplicitField bounds (" << b[0] << ", " << b[1] << ", " << b[2] << ", " << b[3]
          << ", " << b[4] << ", " << b[5] << ") are not a valid box.";
    return false;
  }
  sc.Implicit = true;
  sc.Field = s.ImplicitField;
  std::copy(b, b + 6, sc.Box);
  su.Empty = b[0] == b[1] || b[2] == b[3] || b[4] == b[5];
  std::copy(mv, mv + 16, f2w);
  autoStep = std::numeric_limits<double>::max();
  for (int k = 0; k < 3; ++k)
  {
    const double ex = (b[2 * k + 1] - b[2 * k]) *
      std::sqrt(mv[k] * mv[k] + mv[4 + k] * mv[4 + k] + mv[8 + k] * mv[8 + k]);
    if (ex > 0.0)
    {
      autoStep = std::min(autoStep, ex / 128.0);
    }
  }
  return true;
}

//------------------------------------------------------------------------------
// Image data's geometry: points along every axis, a positive spacing, a finite origin, an
// invertible direction matrix and bounds of finite extent.
bool CheckGeometry(vtkImageData* input, std::ostream& error)
{
  int dims[3];
  input->GetDimensions(dims);
  int ext[6];
  input->GetExtent(ext);
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0)
  {
    error << "input vtkImageData is empty (dimensions " << dims[0] << " x " << dims[1] << " x "
          << dims[2] << ").";
    return false;
  }
  const double* sp = input->GetSpacing();
  for (int k = 0; k < 3; ++k)
  {
    if (!(sp[k] > 0.0) || !IsFinite(sp[k]))
    {
      error << "input vtkImageData spacing (" << sp[0] << ", " << sp[1] << ", " << sp[2]
            << ") must be positive and finite.";
      return false;
    }
  }
  const double* origin = input->GetOrigin();
  if (!AllFinite(origin, 3))
  {
    error << "input vtkImageData origin is not finite.";
    return false;
  }
  double dir[9];
  vtkMatrix3x3::DeepCopy(dir, input->GetDirectionMatrix());
  if (!AllFinite(dir, 9) || vtkMatrix3x3::Determinant(dir) == 0.0)
  {
    error << "input vtkImageData direction matrix is singular or not finite.";
    return false;
  }
  // The volume's extent in world units must itself be finite (a finite spacing times a large
  // extent can overflow): every ray parameter is computed from it.
  for (int k = 0; k < 3; ++k)
  {
    const double lo = origin[k] + ext[2 * k] * sp[k], hi = origin[k] + ext[2 * k + 1] * sp[k];
    if (!IsFinite(lo) || !IsFinite(hi) || !IsFinite(hi - lo) || std::fabs(hi) > 1e150 ||
      std::fabs(lo) > 1e150)
    {
      error << "input vtkImageData bounds along axis " << k << " (" << lo << ", " << hi
            << ") are not finite or beyond 1e150.";
      return false;
    }
  }
  return true;
}

// The scalars ScalarMode picks, and whether they are cell data.
bool FindScalars(
  vtkImageData* input, int scalarMode, vtkDataArray*& scalars, bool& cellData, std::ostream& error)
{
  scalars = nullptr;
  cellData = false;
  switch (scalarMode)
  {
    case VTK_SCALAR_MODE_DEFAULT:
      scalars = input->GetPointData()->GetScalars();
      if (!scalars)
      {
        scalars = input->GetCellData()->GetScalars();
        cellData = true;
      }
      break;
    case VTK_SCALAR_MODE_USE_POINT_DATA:
      scalars = input->GetPointData()->GetScalars();
      break;
    case VTK_SCALAR_MODE_USE_CELL_DATA:
      scalars = input->GetCellData()->GetScalars();
      cellData = true;
      break;
    default:
      error << "ScalarMode " << scalarMode
            << " is not supported (use DEFAULT, USE_POINT_DATA or USE_CELL_DATA).";
      return false;
  }
  if (!scalars)
  {
    error << "input vtkImageData has no "
          << (scalarMode == VTK_SCALAR_MODE_USE_POINT_DATA
                 ? "point"
                 : (scalarMode == VTK_SCALAR_MODE_USE_CELL_DATA ? "cell" : "point or cell"))
          << " scalars.";
    return false;
  }
  return true;
}

// The scalars' tuples and components against the blend mode and the property.
bool CheckComponents(
  vtkImageData* input, vtkDataArray* scalars, bool cellData, const Settings& s, std::ostream& error)
{
  vtkVolumeProperty* prop = s.Property;
  const int mode = s.BlendMode;
  if (scalars->GetNumberOfComponents() < 1)
  {
    error << "input scalars '" << (scalars->GetName() ? scalars->GetName() : "")
          << "' have no components.";
    return false;
  }
  const vtkIdType expected = cellData ? input->GetNumberOfCells() : input->GetNumberOfPoints();
  if (scalars->GetNumberOfTuples() != expected)
  {
    error << "input " << (cellData ? "cell" : "point") << " scalars '"
          << (scalars->GetName() ? scalars->GetName() : "") << "' have "
          << scalars->GetNumberOfTuples() << " tuples, expected " << expected << ".";
    return false;
  }

  const int ncomp = scalars->GetNumberOfComponents();
  const char* sname = scalars->GetName() ? scalars->GetName() : "";
  if (ncomp > 4)
  {
    error << "input scalars '" << sname << "' have " << ncomp
          << " components; at most 4 are supported.";
    return false;
  }
  if (ncomp > 1 && mode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    error << "multi-component input (scalars '" << sname << "', " << ncomp
          << " components) is only supported with COMPOSITE_BLEND, not "
          << "BlendMode " << mode << ".";
    return false;
  }
  if (ncomp > 1 && !prop->GetIndependentComponents())
  {
    if (ncomp == 3)
    {
      error << "3 dependent components (IndependentComponents off) are not "
               "supported (VTK supports 2 or 4 dependent components).";
      return false;
    }
    if (ncomp == 4 && scalars->GetDataType() != VTK_UNSIGNED_CHAR)
    {
      error << "4 dependent components (RGBA, IndependentComponents off) require "
               "unsigned char scalars, got "
            << scalars->GetDataTypeAsString() << ".";
      return false;
    }
  }
  if (ncomp > 1 && prop->GetIndependentComponents())
  {
    for (int c = 1; c < ncomp; ++c)
    {
      const double uc = prop->GetScalarOpacityUnitDistance(c);
      if (!(uc > 0.0) || !IsFinite(uc))
      {
        error << "VolumeProperty ScalarOpacityUnitDistance(" << c << ") " << uc
              << " must be positive.";
        return false;
      }
    }
  }
  return true;
}

// The values the rays read (every component, interleaved, for multi-component data) and the
// finite range of component 0.
void CopyValues(vtkDataArray* scalars, int ncomp, std::vector<double>& values, double dataRange[2])
{
  const vtkIdType nv = scalars->GetNumberOfTuples();
  if (ncomp > 1)
  {
    values.resize(static_cast<size_t>(nv) * ncomp);
    for (vtkIdType i = 0; i < nv; ++i)
    {
      for (int c = 0; c < ncomp; ++c)
      {
        values[static_cast<size_t>(i) * ncomp + c] = scalars->GetComponent(i, c);
      }
    }
  }
  else
  {
    values.resize(static_cast<size_t>(nv));
  }
  for (vtkIdType i = 0; i < nv; ++i)
  {
    const double v = scalars->GetComponent(i, 0);
    if (ncomp == 1)
    {
      values[static_cast<size_t>(i)] = v;
    }
    if (IsFinite(v))
    {
      if (dataRange[0] > dataRange[1])
      {
        dataRange[0] = dataRange[1] = v;
      }
      else
      {
        dataRange[0] = std::min(dataRange[0], v);
        dataRange[1] = std::max(dataRange[1], v);
      }
    }
  }
}

// Field space (0-based point indices) -> physical (origin, direction, spacing, extent) -> world
// (the volume matrix), and the automatic step: half the shortest index edge in world units.
void IndexToWorld(vtkImageData* input, const double mv[16], double f2w[16], double& autoStep)
{
  int ext[6];
  input->GetExtent(ext);
  const double* sp = input->GetSpacing();
  const double* origin = input->GetOrigin();
  double dir[9];
  vtkMatrix3x3::DeepCopy(dir, input->GetDirectionMatrix());
  double i2p[16];
  vtkMatrix4x4::Identity(i2p);
  for (int r = 0; r < 3; ++r)
  {
    double t = origin[r];
    for (int k = 0; k < 3; ++k)
    {
      i2p[4 * r + k] = dir[3 * r + k] * sp[k];
      t += dir[3 * r + k] * sp[k] * ext[2 * k];
    }
    i2p[4 * r + 3] = t;
  }
  vtkMatrix4x4::Multiply4x4(mv, i2p, f2w);
  autoStep = std::numeric_limits<double>::max();
  for (int k = 0; k < 3; ++k)
  {
    const double edge =
      std::sqrt(f2w[k] * f2w[k] + f2w[4 + k] * f2w[4 + k] + f2w[8 + k] * f2w[8 + k]);
    autoStep = std::min(autoStep, 0.5 * edge);
  }
}

// Image data: the checks above, then the values, the field's layout and its box in index space.
bool SetUpImage(const Settings& s, const double mv[16], SetUp& su, double f2w[16], double& autoStep,
  double dataRange[2], int& ncomp, std::ostream& error)
{
  vtkImageData* input = s.Input;
  if (!input)
  {
    error << "no input (neither SetInputData nor SetImplicitField was called).";
    return false;
  }
  vtkDataArray* scalars = nullptr;
  bool cellData = false;
  if (!CheckGeometry(input, error) || !FindScalars(input, s.ScalarMode, scalars, cellData, error) ||
    !CheckComponents(input, scalars, cellData, s, error))
  {
    return false;
  }
  ncomp = scalars->GetNumberOfComponents();
  int dims[3];
  input->GetDimensions(dims);
  su.Empty = dims[0] < 2 || dims[1] < 2 || dims[2] < 2;
  CopyValues(scalars, ncomp, su.Values, dataRange);
  Scene& sc = su.Sc;
  sc.Values = su.Values.data();
  sc.NComp = ncomp;
  std::copy(dims, dims + 3, sc.Dims);
  sc.CellData = cellData;
  sc.Linear = s.Property->GetInterpolationType() != VTK_NEAREST_INTERPOLATION;
  for (int k = 0; k < 3; ++k)
  {
    sc.Box[2 * k] = 0.0;
    sc.Box[2 * k + 1] = dims[k] - 1.0;
  }
  IndexToWorld(input, mv, f2w, autoStep);
  return true;
}

//------------------------------------------------------------------------------
// The region of interest, its surface made (kept in regionSurface between renders).
bool SetUpRegion(const Settings& s, vtkSmartPointer<vtkRegionOfInterestSurface>& regionSurface,
  Scene& sc, std::ostream& error)
{
  if (s.RegionOfInterest)
  {
    if (!regionSurface)
    {
      regionSurface = vtkSmartPointer<vtkRegionOfInterestSurface>::New();
    }
    regionSurface->SetRegion(s.RegionOfInterest);
    if (!regionSurface->Update())
    {
      error << "the region of interest cannot be used (see the error above).";
      return false;
    }
    sc.Region = regionSurface;
  }
  return true;
}

// Normalisation for the average and additive modes: the ScalarRange, or the data's range.
bool SetUpNormalisation(
  const Settings& s, const double dataRange[2], Scene& sc, std::ostream& error)
{
  const int mode = s.BlendMode;
  if (mode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND || mode == vtkVolumeMapper::ADDITIVE_BLEND)
  {
    double r[2] = { s.ScalarRange[0], s.ScalarRange[1] };
    if (r[0] > r[1])
    {
      if (sc.Implicit)
      {
        error << "ScalarRange must be set to use an ImplicitField with the "
                 "average or additive blend mode.";
        return false;
      }
      r[0] = dataRange[0];
      r[1] = dataRange[1];
    }
    if (r[0] > r[1] || !IsFinite(r[0]) || !IsFinite(r[1]))
    {
      r[0] = r[1] = 0.0; // no finite value at all: every sample is transparent anyway
    }
    sc.NormLo = r[0];
    sc.NormScale = (r[1] > r[0]) ? 1.0 / (r[1] - r[0]) : 0.0;
  }
  return true;
}

// Camera: NDC -> world.
bool SetUpCamera(const Settings& s, PixelGrid& pixels, std::ostream& error)
{
  const int w = s.ImageSize[0];
  const int h = s.ImageSize[1];
  double proj[16];
  vtkMatrix4x4::DeepCopy(
    proj, s.Camera->GetCompositeProjectionTransformMatrix(static_cast<double>(w) / h, -1, 1));
  if (!AllFinite(proj, 16) || vtkMatrix4x4::Determinant(proj) == 0.0)
  {
    error << "the Camera's projection is singular (check its clipping range).";
    return false;
  }
  vtkMatrix4x4::Invert(proj, pixels.InvProj);
  pixels.Width = w;
  pixels.Height = h;
  return true;
}

//------------------------------------------------------------------------------
// The multi-component classification (ncomp > 1, COMPOSITE_BLEND; `values` the samples,
// interleaved): kind, weights, unit distances and the functions of each used component, their break
// values in sc.CompBreaks. False, with the component in `bad`, when one has no scalar opacity or
// colour function.
bool SetUpMulti(Scene& sc, vtkVolumeProperty* prop, int ncomp, const std::vector<double>& values,
  vtkPiecewiseFunction* opacity, vtkColorTransferFunction* color, vtkPiecewiseFunction* gray,
  MultiClassifier& multi, ClassifierCopy comp[4], int& bad)
{
  multi.N = ncomp;
  if (prop->GetIndependentComponents())
  {
    multi.Kind = MultiIndependent;
    for (int c = 0; c < ncomp; ++c)
    {
      const double wc = prop->GetComponentWeight(c);
      multi.Weight[c] = (wc > 0.0 && IsFinite(wc)) ? wc : 0.0;
      multi.InvUnit[c] = 1.0 / prop->GetScalarOpacityUnitDistance(c);
      comp[c].Opacity = prop->GetScalarOpacity(c);
      if (prop->GetColorChannels(c) == 1)
      {
        comp[c].Gray = prop->GetGrayTransferFunction(c);
      }
      else
      {
        comp[c].Color = prop->GetRGBTransferFunction(c);
      }
      if (!comp[c].Opacity || (!comp[c].Color && !comp[c].Gray))
      {
        bad = c;
        return false;
      }
      if (multi.Weight[c] > 0.0) // a component of weight 0 is not seen at all
      {
        AddOpacityBreaks(comp[c].Opacity, sc.CompBreaks[c]);
        AddOpacityBreaks(comp[c].Gray, sc.CompBreaks[c]);
        AddColorBreaks(comp[c].Color, sc.CompBreaks[c]);
      }
    }
  }
  else
  {
    multi.Kind = ncomp == 2 ? MultiDependent2 : MultiDependent4;
    multi.InvUnit[0] = sc.InvUnit;
    comp[0].Opacity = opacity;
    if (ncomp == 2)
    {
      comp[0].Color = color;
      comp[0].Gray = gray;
      AddOpacityBreaks(gray, sc.CompBreaks[0]);
      AddColorBreaks(color, sc.CompBreaks[0]);
      AddOpacityBreaks(opacity, sc.CompBreaks[1]);
    }
    else
    {
      // VTK 9.1's reading of the opacity channel (MultiClassifier::AlphaShift): s3's finite
      // range, the function's breaks taken back to s3.
      double r0 = std::numeric_limits<double>::max(), r1 = -r0;
      for (size_t i = 3; i < values.size(); i += 4)
      {
        if (IsFinite(values[i]))
        {
          r0 = std::min(r0, values[i]);
          r1 = std::max(r1, values[i]);
        }
      }
      if (r1 >= r0)
      {
        multi.AlphaShift = r0;
        multi.AlphaScale = (r1 - r0) / 255.0;
      }
      std::vector<double> breaks;
      AddOpacityBreaks(opacity, breaks);
      for (const double x : breaks)
      {
        if (multi.AlphaScale > 0.0)
        {
          sc.CompBreaks[3].push_back((x - multi.AlphaShift) / multi.AlphaScale);
        }
      }
    }
  }
  for (int c = 0; c < ncomp; ++c)
  {
    FinishBreaks(sc.CompBreaks[c]);
  }
  return true;
}

// The transfer functions of component 0 (Get* create VTK's defaults when unset), the shading,
// the break values, the iso values and the classification of multi-component data.
bool SetUpFunctions(const Settings& s, int ncomp, SetUp& su, std::ostream& error)
{
  Scene& sc = su.Sc;
  vtkVolumeProperty* prop = s.Property;
  const int mode = s.BlendMode;
  vtkPiecewiseFunction* opacity = prop->GetScalarOpacity(0);
  vtkColorTransferFunction* color = nullptr;
  vtkPiecewiseFunction* gray = nullptr;
  if (prop->GetColorChannels(0) == 1)
  {
    gray = prop->GetGrayTransferFunction(0);
  }
  else
  {
    color = prop->GetRGBTransferFunction(0);
  }
  if (!opacity || (!color && !gray))
  {
    error << "VolumeProperty has no scalar opacity or colour function.";
    return false;
  }
  su.Functions[0].Opacity = opacity;
  su.Functions[0].Color = color;
  su.Functions[0].Gray = gray;
  if (prop->GetShade() &&
    (mode == vtkVolumeMapper::COMPOSITE_BLEND || mode == vtkVolumeMapper::ISOSURFACE_BLEND))
  {
    std::string reason;
    if (!SetUpShading(sc, prop, s.Lights, s.Camera, s.TwoSidedLighting, s.SpecularModel,
          s.GradientStep, ncomp, color, gray, reason))
    {
      error << reason;
      return false;
    }
  }

  AddOpacityBreaks(opacity, sc.Breaks);
  AddOpacityBreaks(gray, sc.Breaks);
  AddColorBreaks(color, sc.Breaks);
  if (mode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND)
  {
    sc.Breaks.push_back(sc.AvgRange[0]);
    sc.Breaks.push_back(sc.AvgRange[1]);
  }
  FinishBreaks(sc.Breaks);

  if (mode == vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    vtkContourValues* iso = prop->GetIsoSurfaceValues();
    const int niso = iso ? iso->GetNumberOfContours() : 0;
    for (int i = 0; i < niso; ++i)
    {
      const double v = iso->GetValue(i);
      if (IsFinite(v))
      {
        sc.Iso.push_back(v);
      }
    }
    std::sort(sc.Iso.begin(), sc.Iso.end());
    sc.Iso.erase(std::unique(sc.Iso.begin(), sc.Iso.end()), sc.Iso.end());
  }

  // Multi-component classification (COMPOSITE_BLEND only, checked with the components).
  int bad = -1;
  if (ncomp > 1 &&
    !SetUpMulti(sc, prop, ncomp, su.Values, opacity, color, gray, su.Multi, su.Functions + 1, bad))
  {
    error << "VolumeProperty has no scalar opacity or colour function for "
             "component "
          << bad << ".";
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
// The mask (image input only): its labels, and for a label map (one component, COMPOSITE_BLEND)
// the functions of every label with functions of its own, their break values added to the
// scene's.
bool SetUpMask(const Settings& s, int ncomp, SetUp& su, std::ostream& error)
{
  Scene& sc = su.Sc;
  if (s.ImplicitField)
  {
    error << "a mask applies to image input, not to an implicit field.";
    return false;
  }
  const bool labelMap = s.MaskType == lamina::MASK_LABEL_MAP;
  if (labelMap && (ncomp > 1 || s.BlendMode != vtkVolumeMapper::COMPOSITE_BLEND))
  {
    error << "a label-map mask applies to COMPOSITE_BLEND of one-component data (as VTK's ray "
             "caster draws it).";
    return false;
  }
  int texDims[3];
  for (int k = 0; k < 3; ++k)
  {
    texDims[k] = sc.CellData ? std::max(sc.Dims[k] - 1, 1) : sc.Dims[k];
  }
  std::string why;
  if (!lamina::ReadVolumeMask(s.MaskInput, texDims, sc.CellData, s.MaskType, su.Mask, why))
  {
    error << why;
    return false;
  }
  sc.Mask = su.Mask.Labels.data();
  std::copy(su.Mask.Dims, su.Mask.Dims + 3, sc.MaskDims);
  sc.MaskOffset = sc.CellData ? 0.0 : 0.5;
  sc.LabelMap = labelMap;
  sc.LabelBlend = s.MaskBlendFactor;
  if (!labelMap)
  {
    return true;
  }
  vtkVolumeProperty* prop = s.Property;
  int rows = 1;
  for (int l : prop->GetLabelMapLabels())
  {
    if (l > 0 && (prop->GetLabelColor(l) || prop->GetLabelScalarOpacity(l)))
    {
      rows = std::max(rows, l + 1);
    }
  }
  sc.LabelCopy.assign(static_cast<size_t>(rows), -1);
  for (int l = 1; l < rows; ++l)
  {
    vtkColorTransferFunction* color = prop->GetLabelColor(l);
    vtkPiecewiseFunction* opacity = prop->GetLabelScalarOpacity(l);
    if (!color && !opacity)
    {
      continue;
    }
    std::unique_ptr<ClassifierCopy> copy(new ClassifierCopy);
    copy->Opacity = opacity ? opacity : su.Functions[0].Opacity;
    copy->Color = color ? color : su.Functions[0].Color;
    copy->Gray = color ? nullptr : su.Functions[0].Gray;
    AddOpacityBreaks(copy->Opacity, sc.Breaks);
    AddOpacityBreaks(copy->Gray, sc.Breaks);
    AddColorBreaks(copy->Color, sc.Breaks);
    sc.LabelCopy[static_cast<size_t>(l)] = static_cast<int>(su.LabelFunctions.size());
    su.LabelFunctions.push_back(std::move(copy));
  }
  FinishBreaks(sc.Breaks);
  return true;
}
}

//------------------------------------------------------------------------------
std::vector<ClassifierCopy*> SetUp::Copies() const
{
  std::vector<ClassifierCopy*> copies;
  for (const ClassifierCopy& f : this->Functions)
  {
    copies.push_back(const_cast<ClassifierCopy*>(&f));
  }
  for (const auto& f : this->LabelFunctions)
  {
    copies.push_back(f.get());
  }
  return copies;
}

//------------------------------------------------------------------------------
bool SetUpScene(const Settings& s, vtkSmartPointer<vtkRegionOfInterestSurface>& regionSurface,
  SetUp& su, std::ostream& error)
{
  double mv[16];
  if (!CheckSettings(s, error) || !ModelMatrix(s, mv, error))
  {
    return false;
  }
  Scene& sc = su.Sc;
  const double unit = s.Property->GetScalarOpacityUnitDistance(0);
  sc.Mode = s.BlendMode;
  sc.InvUnit = (unit > 0.0 && IsFinite(unit)) ? 1.0 / unit : 1.0;
  sc.AvgRange[0] = s.AverageIPScalarRange[0];
  sc.AvgRange[1] = s.AverageIPScalarRange[1];

  double autoStep = 0.0;
  double dataRange[2] = { 0.0, -1.0 };
  double f2w[16]; // field space -> world
  int ncomp = 1;  // scalar components used
  if (s.ImplicitField ? !SetUpImplicit(s, mv, su, f2w, autoStep, error)
                      : !SetUpImage(s, mv, su, f2w, autoStep, dataRange, ncomp, error))
  {
    return false;
  }
  if (!AllFinite(f2w, 16) || vtkMatrix4x4::Determinant(f2w) == 0.0)
  {
    error << "the volume's model-to-world transform is singular.";
    return false;
  }
  vtkMatrix4x4::Invert(f2w, sc.W2F);
  vtkMatrix4x4::Invert(mv, sc.W2M);
  if (s.Cropping)
  {
    if (s.ImplicitField)
    {
      error << "cropping applies to image input, not to an implicit field.";
      return false;
    }
    const double* p = s.CroppingRegionPlanes;
    if (!AllFinite(p, 6))
    {
      error << "the cropping planes must be finite.";
      return false;
    }
    CroppingPlanesInField(s.Input, p, sc.CropPlanes);
    sc.Crop = true;
    sc.CropFlags = s.CroppingRegionFlags;
  }
  if (!SetUpRegion(s, regionSurface, sc, error) || !SetUpNormalisation(s, dataRange, sc, error) ||
    !SetUpCamera(s, su.Pixels, error) || !SetUpFunctions(s, ncomp, su, error) ||
    (s.MaskInput && !SetUpMask(s, ncomp, su, error)))
  {
    return false;
  }

  sc.Step = s.StepSize > 0.0 ? s.StepSize : autoStep;
  if (!(sc.Step > 0.0) || !IsFinite(sc.Step))
  {
    error << "could not determine a quadrature step (degenerate volume).";
    return false;
  }
  return true;
}
}
