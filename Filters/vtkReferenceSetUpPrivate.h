// vtkVolumeReferenceIntegrator::Render()'s checks and set-up: every setting and input checked
// before anything is integrated, and from them the scene, the pixel rays and the transfer
// functions each thread copies. Private to the module (not installed).
#ifndef vtkReferenceSetUpPrivate_h
#define vtkReferenceSetUpPrivate_h

#include "vtkReferenceClassifierPrivate.h" // For ClassifierCopy, MultiClassifier
#include "vtkReferencePixelRaysPrivate.h"  // For PixelGrid
#include "vtkReferenceScenePrivate.h"      // For Scene
#include "vtkSmartPointer.h"               // For the region's surface
#include "vtkVolumeMaskPrivate.h"          // For VolumeMaskLabels

#include <memory>

#include <ostream>
#include <vector>

class vtkCamera;
class vtkDataSet;
class vtkImageData;
class vtkImplicitFunction;
class vtkLightCollection;
class vtkMatrix4x4;
class vtkRegionOfInterestSurface;
class vtkVolumeProperty;

#pragma GCC visibility push(hidden) // private to the library: none of it exported
namespace vtkReferenceIntegratorPrivate
{
/// vtkVolumeReferenceIntegrator's settings, as Render() hands them over (see its header).
struct Settings
{
  vtkImageData* Input = nullptr;
  int ScalarMode = 0;
  vtkImplicitFunction* ImplicitField = nullptr;
  const double* ImplicitFieldBounds = nullptr;
  vtkVolumeProperty* Property = nullptr;
  int ImageSize[2] = { 0, 0 };
  vtkMatrix4x4* VolumeMatrix = nullptr;
  vtkCamera* Camera = nullptr;
  vtkDataSet* RegionOfInterest = nullptr;
  bool Cropping = false;
  const double* CroppingRegionPlanes = nullptr;
  int CroppingRegionFlags = 0;
  vtkImageData* MaskInput = nullptr;
  int MaskType = 0;
  double MaskBlendFactor = 1.0;
  vtkLightCollection* Lights = nullptr;
  bool TwoSidedLighting = true;
  int SpecularModel = 0; // vtkVolumeReferenceIntegrator::SpecularModels
  double AverageIPScalarRange[2] = { 0.0, 0.0 };
  double GradientStep = 0.0;
  int BlendMode = 0;
  double StepSize = 0.0;
  double ScalarRange[2] = { 0.0, -1.0 };
};

/// What Render() integrates.
struct SetUp
{
  Scene Sc;
  std::vector<double> Values; // the field's values (Sc.Values points here)
  PixelGrid Pixels;
  bool Empty = false; // a volume of zero thickness: a transparent image
  MultiClassifier Multi;
  // The transfer functions each thread copies: [0] component 0's, [1 + c] component c's for
  // multi-component data.
  ClassifierCopy Functions[5];
  // A mask: its labels (Sc.Mask points here) and, for a label map, the functions of each label
  // with functions of its own, in the order of Sc.LabelCopy.
  lamina::VolumeMaskLabels Mask;
  std::vector<std::unique_ptr<ClassifierCopy>> LabelFunctions;
  // Every copy a thread makes: Functions, then LabelFunctions.
  std::vector<ClassifierCopy*> Copies() const;
};

/// Checks the settings and builds `setup` from them (`regionSurface` keeps the region of
/// interest's surface between renders). False at the first setting or input that cannot be
/// rendered, with what is wrong in `error` (a sentence, to follow "Render: ").
bool SetUpScene(const Settings& settings,
  vtkSmartPointer<vtkRegionOfInterestSurface>& regionSurface, SetUp& setup, std::ostream& error);
}
#pragma GCC visibility pop

#endif
