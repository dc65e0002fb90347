#include "vtkVolumeReferenceIntegrator.h"

#include "vtkAbstractMapper.h" // For VTK_SCALAR_MODE_*
#include "vtkCamera.h"
#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkImplicitFunction.h"
#include "vtkLightCollection.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkReferencePixelRaysPrivate.h" // For TraceRows
#include "vtkReferenceRayWalkerPrivate.h" // For RayWalker
#include "vtkReferenceSetUpPrivate.h"     // For SetUpScene
#include "vtkRegionOfInterestSurface.h"
#include "vtkSpecularModelPrivate.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkVolumeReferenceIntegrator);

using namespace vtkReferenceIntegratorPrivate;

namespace
{
// One thread's tracer of the scene's rays (TraceRows): a ray walker classifying with the thread's
// copies of the transfer functions; the samples of each row counted.
class SceneTracer
{
public:
  struct Shared
  {
    const Scene* Sc;
    const MultiClassifier* Multi; // kind, weights and unit distances of multi-component data
    vtkIdType* RowSamples;
  };

  // cl: component 0's classifier, then those of components 0 to 3 of multi-component data, then
  // a label map's labels' (SetUp::Copies()).
  SceneTracer(const Shared& shared, const Classifier* cl)
    : RowSamples(shared.RowSamples)
    , Multi(*shared.Multi)
    , Labels(LabelClassifiers(*shared.Sc, cl))
    , Walker(*shared.Sc, cl[0], shared.Multi->N > 1 ? &this->Multi : nullptr, this->Labels.data())
  {
    for (int c = 0; c < 4; ++c)
    {
      this->Multi.Comp[c] = cl[1 + c];
    }
  }

  // Each label's classifier: its own functions mixed with the property's (cl[0]) by the blend
  // factor, or the property's.
  static std::vector<Classifier> LabelClassifiers(const Scene& sc, const Classifier* cl)
  {
    std::vector<Classifier> labels;
    for (int copy : sc.LabelCopy)
    {
      labels.push_back(copy < 0 ? cl[0] : cl[5 + copy]);
      if (copy >= 0 && sc.LabelBlend < 1.0)
      {
        labels.back().Base = cl;
        labels.back().Factor = sc.LabelBlend;
      }
    }
    return labels;
  }

  void BeginRow(vtkIdType) { this->Walker.Samples = 0; }
  void EndRow(vtkIdType j) { this->RowSamples[j] = this->Walker.Samples; }
  void Trace(const double origin[3], const double dir[3], double tmax, double rgba[4])
  {
    this->Walker.Trace(origin, dir, tmax, rgba);
  }

private:
  vtkIdType* RowSamples;
  MultiClassifier Multi;
  std::vector<Classifier> Labels;
  RayWalker Walker;
};
} // anonymous namespace

//------------------------------------------------------------------------------
vtkVolumeReferenceIntegrator::vtkVolumeReferenceIntegrator()
{
  for (int i = 0; i < 6; ++i)
  {
    this->ImplicitFieldBounds[i] = 0.0;
  }
  this->ScalarMode = VTK_SCALAR_MODE_DEFAULT;
  this->TwoSidedLighting = 1;
  this->SpecularModel = lamina::VTKSpecularModel();
  this->GradientStep = 0.0;
  this->ImageSize[0] = 64;
  this->ImageSize[1] = 64;
  this->BlendMode = vtkVolumeMapper::COMPOSITE_BLEND;
  this->StepSize = 0.0;
  this->LastStepSize = 0.0;
  this->AverageIPScalarRange[0] = VTK_FLOAT_MIN;
  this->AverageIPScalarRange[1] = VTK_FLOAT_MAX;
  this->ScalarRange[0] = 0.0;
  this->ScalarRange[1] = -1.0;
  this->NumberOfSamples = 0;
}

//------------------------------------------------------------------------------
vtkVolumeReferenceIntegrator::~vtkVolumeReferenceIntegrator() = default;

//------------------------------------------------------------------------------
void vtkVolumeReferenceIntegrator::SetInputData(vtkImageData* input)
{
  if (this->Input != input || (input && this->ImplicitField))
  {
    this->Input = input;
    if (input)
    {
      this->ImplicitField = nullptr;
    }
    this->Modified();
  }
}

vtkImageData* vtkVolumeReferenceIntegrator::GetInput()
{
  return this->Input;
}

//------------------------------------------------------------------------------
void vtkVolumeReferenceIntegrator::SetImplicitField(vtkImplicitFunction* f, const double bounds[6])
{
  this->ImplicitField = f;
  if (f)
  {
    this->Input = nullptr;
  }
  for (int i = 0; i < 6; ++i)
  {
    this->ImplicitFieldBounds[i] = (f && bounds) ? bounds[i] : 0.0;
  }
  this->Modified();
}

vtkImplicitFunction* vtkVolumeReferenceIntegrator::GetImplicitField()
{
  return this->ImplicitField;
}

//------------------------------------------------------------------------------
vtkImageData* vtkVolumeReferenceIntegrator::GetOutput()
{
  return this->Output;
}

//------------------------------------------------------------------------------
int vtkVolumeReferenceIntegrator::Render()
{
  // ---- validation and set-up: nothing below touches the output until everything is checked.
  Settings settings;
  settings.Input = this->Input;
  settings.ScalarMode = this->ScalarMode;
  settings.ImplicitField = this->ImplicitField;
  settings.ImplicitFieldBounds = this->ImplicitFieldBounds;
  settings.Property = this->VolumeProperty;
  std::copy(this->ImageSize, this->ImageSize + 2, settings.ImageSize);
  settings.VolumeMatrix = this->VolumeMatrix;
  settings.Camera = this->Camera;
  settings.RegionOfInterest = this->RegionOfInterest;
  settings.Cropping = this->Cropping != 0;
  settings.CroppingRegionPlanes = this->CroppingRegionPlanes;
  settings.CroppingRegionFlags = this->CroppingRegionFlags;
  settings.MaskInput = this->MaskInput;
  settings.MaskType = this->MaskType;
  settings.MaskBlendFactor = this->MaskBlendFactor;
  settings.Lights = this->Lights;
  settings.TwoSidedLighting = this->TwoSidedLighting != 0;
  settings.SpecularModel = this->SpecularModel;
  std::copy(
    this->AverageIPScalarRange, this->AverageIPScalarRange + 2, settings.AverageIPScalarRange);
  settings.GradientStep = this->GradientStep;
  settings.BlendMode = this->BlendMode;
  settings.StepSize = this->StepSize;
  std::copy(this->ScalarRange, this->ScalarRange + 2, settings.ScalarRange);
  SetUp su;
  std::ostringstream error;
  if (!SetUpScene(settings, this->RegionSurface, su, error))
  {
    vtkErrorMacro("Render: " << error.str());
    return 0;
  }
  const Scene& sc = su.Sc;
  const int w = settings.ImageSize[0];
  const int h = settings.ImageSize[1];

  // ---- integration
  vtkNew<vtkDoubleArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  double* out = rgba->GetPointer(0);
  std::fill(out, out + 4 * static_cast<vtkIdType>(w) * h, 0.0);
  std::vector<vtkIdType> rowSamples(static_cast<size_t>(h), 0);

  if (!su.Empty && !(sc.Mode == vtkVolumeMapper::ISOSURFACE_BLEND && sc.Iso.empty()))
  {
    (void)Rule(); // build the static rule before the threads start
    const SceneTracer::Shared shared{ &sc, &su.Multi, rowSamples.data() };
    const std::vector<ClassifierCopy*> copies = su.Copies();
    TraceRows<SceneTracer>(su.Pixels, out, shared, copies.data(), static_cast<int>(copies.size()));
  }

  vtkIdType samples = 0;
  for (vtkIdType s : rowSamples)
  {
    samples += s;
  }
  this->NumberOfSamples = samples;
  this->LastStepSize = sc.Step;

  this->Output->Initialize();
  this->Output->SetExtent(0, w - 1, 0, h - 1, 0, 0);
  this->Output->SetOrigin(0.0, 0.0, 0.0);
  this->Output->SetSpacing(1.0, 1.0, 1.0);
  this->Output->GetPointData()->SetScalars(rgba);
  this->Modified();
  return 1;
}

//------------------------------------------------------------------------------
void vtkVolumeReferenceIntegrator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Input: " << static_cast<void*>(this->Input.GetPointer()) << "\n";
  os << indent << "ScalarMode: " << this->ScalarMode << "\n";
  os << indent << "ImplicitField: " << static_cast<void*>(this->ImplicitField.GetPointer()) << "\n";
  os << indent << "ImplicitFieldBounds: (" << this->ImplicitFieldBounds[0] << ", "
     << this->ImplicitFieldBounds[1] << ", " << this->ImplicitFieldBounds[2] << ", "
     << this->ImplicitFieldBounds[3] << ", " << this->ImplicitFieldBounds[4] << ", "
     << this->ImplicitFieldBounds[5] << ")\n";
  os << indent << "VolumeProperty: " << static_cast<void*>(this->VolumeProperty.GetPointer())
     << "\n";
  os << indent << "VolumeMatrix: ";
  if (this->VolumeMatrix)
  {
    os << "\n";
    this->VolumeMatrix->PrintSelf(os, indent.GetNextIndent());
  }
  else
  {
    os << "(none: identity)\n";
  }
  os << indent << "MaskInput: " << static_cast<void*>(this->MaskInput.GetPointer()) << " (type "
     << this->MaskType << ", blend factor " << this->MaskBlendFactor << ")\n";
  os << indent << "Camera: " << static_cast<void*>(this->Camera.GetPointer()) << "\n";
  os << indent << "Lights: " << static_cast<void*>(this->Lights.GetPointer())
     << (this->Lights ? "" : " (none: a white headlight)") << "\n";
  os << indent << "TwoSidedLighting: " << this->TwoSidedLighting << "\n";
  os << indent
     << "SpecularModel: " << (this->SpecularModel == SPECULAR_PHONG ? "Phong" : "Blinn-Phong")
     << "\n";
  os << indent << "GradientStep: " << this->GradientStep
     << (this->GradientStep == 0.0 ? " (VTK's: n / (n - 1) samples)" : "") << "\n";
  os << indent << "ImageSize: " << this->ImageSize[0] << " x " << this->ImageSize[1] << "\n";
  os << indent << "BlendMode: " << this->BlendMode << "\n";
  os << indent << "StepSize: " << this->StepSize << (this->StepSize == 0.0 ? " (automatic)" : "")
     << "\n";
  os << indent << "LastStepSize: " << this->LastStepSize << "\n";
  os << indent << "AverageIPScalarRange: (" << this->AverageIPScalarRange[0] << ", "
     << this->AverageIPScalarRange[1] << ")\n";
  os << indent << "ScalarRange: (" << this->ScalarRange[0] << ", " << this->ScalarRange[1] << ")"
     << (this->ScalarRange[0] > this->ScalarRange[1] ? " (automatic)" : "") << "\n";
  os << indent << "Cropping: " << this->Cropping << " (planes " << this->CroppingRegionPlanes[0]
     << " " << this->CroppingRegionPlanes[1] << " " << this->CroppingRegionPlanes[2] << " "
     << this->CroppingRegionPlanes[3] << " " << this->CroppingRegionPlanes[4] << " "
     << this->CroppingRegionPlanes[5] << ", flags 0x" << std::hex << this->CroppingRegionFlags
     << std::dec << ")\n";
  os << indent << "NumberOfSamples: " << this->NumberOfSamples << "\n";
  os << indent << "Output: " << static_cast<void*>(this->Output.GetPointer()) << "\n";
}
