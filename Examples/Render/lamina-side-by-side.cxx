// lamina-side-by-side: one picture of the same scene through every mapper, for the eye.
//
// Marschner-Lobb (41^3, f_M = 6, alpha = 0.25 on [-1, 1]^3), one camera, one headlight, in a
// 4 x 2 grid of viewports of one window:
//   top row, shaded composite:  slice2d (ours, axis-aligned) | slice3d (ours, view-aligned) |
//                               vtkGPUVolumeRayCastMapper | vtkFixedPointVolumeRayCastMapper
//   bottom row, isosurface 0.5: slice2d | slice3d | vtkGPUVolumeRayCastMapper |
//                               vtkFlyingEdges3D -> vtkPolyDataMapper (polygonal)
// Each at 2 slices (samples) per voxel, VTK's ray casters without automatic sample distances or
// jittering. Usage: lamina-side-by-side [-o OUT.png] [--size PANE] (default side-by-side.png,
// 256-pixel panes). Exit code 2 on a bad argument, 1 when a mapper fails to render.
#include "LaminaExampleArguments.h"
#include "vtkHeadlessRenderWindowFactory.h"
#include "vtkLaminaImageIO.h"
#include "vtkMarschnerLobbSource.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeMapper.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkFloatArray.h"
#include "vtkFlyingEdges3D.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace
{
// The colour map, and the two volume properties: the composite one's opacity ramp, the
// isosurface one's opaque surface at 0.5; both shaded.
struct Appearance
{
  vtkNew<vtkColorTransferFunction> Colour;
  vtkSmartPointer<vtkVolumeProperty> Volume;
  vtkSmartPointer<vtkVolumeProperty> Surface;
};

vtkSmartPointer<vtkVolumeProperty> MakeProperty(
  vtkColorTransferFunction* colour, vtkPiecewiseFunction* opacity, bool iso)
{
  auto p = vtkSmartPointer<vtkVolumeProperty>::New();
  p->SetColor(colour);
  p->SetScalarOpacity(opacity);
  p->SetInterpolationTypeToLinear();
  p->SetScalarOpacityUnitDistance(0.05);
  p->ShadeOn();
  p->SetAmbient(0.15);
  p->SetDiffuse(0.7);
  p->SetSpecular(0.3);
  p->SetSpecularPower(15.0);
  if (iso)
  {
    p->GetIsoSurfaceValues()->SetValue(0, 0.5);
  }
  return p;
}

void SetUpAppearance(Appearance& look)
{
  look.Colour->AddRGBPoint(0.0, 0.1, 0.3, 0.9);
  look.Colour->AddRGBPoint(0.5, 0.9, 0.8, 0.3);
  look.Colour->AddRGBPoint(1.0, 0.9, 0.2, 0.1);
  vtkNew<vtkPiecewiseFunction> volumeOpacity, surfaceOpacity;
  volumeOpacity->AddPoint(0.0, 0.0);
  volumeOpacity->AddPoint(0.45, 0.0);
  volumeOpacity->AddPoint(1.0, 0.5);
  surfaceOpacity->AddPoint(0.0, 1.0);
  surfaceOpacity->AddPoint(1.0, 1.0);
  look.Volume = MakeProperty(look.Colour, volumeOpacity, false);
  look.Surface = MakeProperty(look.Colour, surfaceOpacity, true);
}

// The camera all panes share: 6 units out, turned 30 degrees and raised 25.
void SetUpCamera(vtkCamera* camera)
{
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetPosition(0.0, 0.0, 6.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->Azimuth(30.0);
  camera->Elevation(25.0);
  camera->OrthogonalizeViewUp();
  camera->SetViewAngle(30.0);
}

// The polygonal pane: vtkFlyingEdges3D's isosurface at 0.5 in the colour map's colour there.
void AddContour(vtkRenderer* renderer, vtkImageData* image, vtkColorTransferFunction* colour)
{
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, 0.5);
  contour->ComputeNormalsOn();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(contour->GetOutputPort());
  mapper->ScalarVisibilityOff();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  double rgb[3];
  colour->GetColor(0.5, rgb);
  actor->GetProperty()->SetColor(rgb);
  actor->GetProperty()->SetAmbient(0.15);
  actor->GetProperty()->SetDiffuse(0.7);
  actor->GetProperty()->SetSpecular(0.3);
  actor->GetProperty()->SetSpecularPower(15.0);
  renderer->AddActor(actor);
}

// A column's volume mapper: 0 slice2d, 1 slice3d (both kept in `ours`), 2 VTK's GPU ray caster,
// 3 its fixed-point one; 2 samples per voxel.
vtkSmartPointer<vtkVolumeMapper> MakeMapper(
  int column, std::vector<vtkSmartPointer<vtkTextureSliceVolumeMapper>>& ours)
{
  if (column < 2)
  {
    auto slicer = vtkSmartPointer<vtkTextureSliceVolumeMapper>::New();
    if (column == 0)
    {
      slicer->SetSlicingModeToAxisAligned();
    }
    slicer->SetSlicesPerVoxel(2.0);
    ours.push_back(slicer);
    return slicer;
  }
  if (column == 2)
  {
    auto gpu = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
    gpu->SetAutoAdjustSampleDistances(0);
    gpu->SetLockSampleDistanceToInputSpacing(0);
    gpu->SetUseJittering(0);
    gpu->SetSampleDistance(0.025f);
    return gpu;
  }
  auto cpu = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
  cpu->SetAutoAdjustSampleDistances(0);
  cpu->SetLockSampleDistanceToInputSpacing(0);
  cpu->SetSampleDistance(0.025f);
  cpu->SetInteractiveSampleDistance(0.025f);
  cpu->SetImageSampleDistance(1.0f);
  return cpu;
}

// The 4 x 2 panes, each a renderer with the shared camera; the slicing mappers into `ours`.
void AddPanes(vtkRenderWindow* window, vtkImageData* image, const Appearance& look,
  vtkCamera* camera, std::vector<vtkSmartPointer<vtkTextureSliceVolumeMapper>>& ours)
{
  for (int row = 0; row < 2; ++row)
  {
    const bool iso = row == 1;
    for (int column = 0; column < 4; ++column)
    {
      vtkNew<vtkRenderer> renderer;
      renderer->SetViewport(column / 4.0, (1 - row) / 2.0, (column + 1) / 4.0, (2 - row) / 2.0);
      renderer->SetBackground(0.08, 0.08, 0.1);
      renderer->SetActiveCamera(camera);
      window->AddRenderer(renderer);
      if (iso && column == 3)
      {
        AddContour(renderer, image, look.Colour);
        continue;
      }
      vtkSmartPointer<vtkVolumeMapper> mapper = MakeMapper(column, ours);
      mapper->SetInputData(image);
      mapper->SetBlendMode(
        iso ? vtkVolumeMapper::ISOSURFACE_BLEND : vtkVolumeMapper::COMPOSITE_BLEND);
      vtkNew<vtkVolume> volume;
      volume->SetMapper(mapper);
      volume->SetProperty(iso ? look.Surface : look.Volume);
      renderer->AddVolume(volume);
    }
  }
}

// The 4 x 2 panes, each line.Size pixels square, drawn into line.Output.
int Draw(const lamina::ExampleCommandLine& line)
{
  const std::string& output = line.Output;
  const int pane = line.Size;
  vtkNew<vtkMarschnerLobbSource> source; // 41^3, f_M = 6, alpha = 0.25
  source->Update();
  vtkImageData* image = source->GetOutput();
  Appearance look;
  SetUpAppearance(look);

  vtkSmartPointer<vtkRenderWindow> window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
  if (!window)
  {
    std::cerr << "lamina-side-by-side: no render window could be created\n";
    return 1;
  }
  window->SetSize(4 * pane, 2 * pane);
  window->SetMultiSamples(0);
  vtkNew<vtkCamera> camera;
  SetUpCamera(camera);

  std::vector<vtkSmartPointer<vtkTextureSliceVolumeMapper>> ours;
  AddPanes(window, image, look, camera, ours);
  window->Render();
  for (auto& slicer : ours)
  {
    if (!slicer->GetLastRenderStatistics()->GetRendered())
    {
      std::cerr << "lamina-side-by-side: a slicing mapper did not render (see above)\n";
      return 1;
    }
  }
  vtkSmartPointer<vtkImageData> picture =
    vtkHeadlessRenderWindowFactory::CaptureRGBA(window, false); // opaque over the background
  vtkNew<vtkLaminaImageIO> io;
  if (!io->WriteImage(picture, output.c_str()))
  {
    return lamina::Usage(line, "-o '" + output + "': " + io->GetLastErrorMessage());
  }
  std::cout << output << "\n";
  return 0;
}
}

int main(int argc, char* argv[])
{
  return lamina::RunExample(argc, argv,
    { "lamina-side-by-side", "[-o OUT.png] [--size PANE]", "side-by-side.png", 256 }, Draw);
}
