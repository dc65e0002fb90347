// lamina-scene: OpenGL Volumizer's scene model in VTK (issue 11): a volume's geometry apart from
// its appearance, and several volumes in one scene, through one vtkTextureSliceVolumeMapper.
//
// The T1 MRI ch2 (mricron-data, 181 x 217 x 181) cut by a tetrahedral region of interest: its box
// as 2 x 2 x 2 hexahedra less the one towards the camera, tetrahedralized by VTK's
// vtkDataSetTriangleFilter; and a second, overlapping volume, a synthetic lesion (a Gaussian
// blob, 48^3, its own spacing and a rotation) half inside the cut, composited with the head in
// depth (a vtkTextureSliceMultiVolume); and a translucent surface, the lesion's outer isosurface
// (vtkFlyingEdges3D, opacity 0.3), composited in depth with both volumes by VTK's dual depth
// peeling for volumes. View-aligned, 2 slices per voxel, perspective.
// Usage: lamina-scene [-o OUT.png] [--size N] (default scene.png, 512 pixels). Exit code 2 on a
// bad argument, 1 when the MRI is missing or a frame fails.
#include "LaminaExampleArguments.h"
#include "LaminaVolumes.h"

#include "vtkHeadlessRenderWindowFactory.h"
#include "vtkLaminaImageIO.h"
#include "vtkRegionOfInterestSurface.h"
#include "vtkTextureSliceMultiVolume.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeMapper.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkFlyingEdges3D.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkThreshold.h"
#include "vtkTransform.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

namespace
{
// The box `b` as 2 x 2 x 2 hexahedra less the high corner's, as tetrahedra.
vtkSmartPointer<vtkUnstructuredGrid> CutAway(const double b[6])
{
  vtkNew<vtkImageData> cells;
  cells->SetDimensions(3, 3, 3);
  cells->SetOrigin(b[0], b[2], b[4]);
  cells->SetSpacing(0.5 * (b[1] - b[0]), 0.5 * (b[3] - b[2]), 0.5 * (b[5] - b[4]));
  vtkNew<vtkUnsignedCharArray> keep;
  keep->SetName("keep");
  keep->SetNumberOfTuples(8);
  for (vtkIdType c = 0; c < 8; ++c)
  {
    keep->SetValue(c, c == 7 ? 0 : 1);
  }
  cells->GetCellData()->SetScalars(keep);
  vtkNew<vtkThreshold> threshold;
  threshold->SetInputData(cells);
  threshold->SetLowerThreshold(0.5);
  threshold->SetUpperThreshold(1.5);
  threshold->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "keep");
  vtkNew<vtkDataSetTriangleFilter> tetrahedra;
  tetrahedra->SetInputConnection(threshold->GetOutputPort());
  return lamina::UpdatedCopy<vtkUnstructuredGrid>(tetrahedra);
}

// A Gaussian blob of n^3 points over [-1, 1]^3 (the lesion).
vtkSmartPointer<vtkImageData> Lesion(int n)
{
  return lamina::MakeField(n, -1.0, 1.0, "lesion",
    [](double x, double y, double z)
    {
      const double r2 = x * x / 0.5 + y * y / 0.3 + z * z / 0.4;
      return std::exp(-3.0 * r2);
    });
}

// The scene, drawn at line.Size pixels into line.Output.
int Draw(const lamina::ExampleCommandLine& line)
{
  const std::string& output = line.Output;
  const int size = line.Size;
  vtkSmartPointer<vtkImageData> head = lamina::ReadMRI();
  if (!head)
  {
    std::cerr << "lamina-scene: " << lamina::MRIPath << " is missing (install mricron-data)\n";
    return 1;
  }
  double bounds[6];
  head->GetBounds(bounds);
  double range[2];
  head->GetScalarRange(range);

  // The head: skin and grey matter fairly opaque (the cut shows the brain's sections), the rest
  // faint; the lesion hot.
  vtkNew<vtkColorTransferFunction> headColour;
  headColour->AddRGBPoint(range[0], 0.25, 0.2, 0.15);
  headColour->AddRGBPoint(range[0] + 0.35 * (range[1] - range[0]), 0.8, 0.6, 0.5);
  headColour->AddRGBPoint(range[1], 1.0, 0.95, 0.9);
  vtkNew<vtkPiecewiseFunction> headOpacity;
  headOpacity->AddPoint(range[0], 0.0);
  headOpacity->AddPoint(range[0] + 0.12 * (range[1] - range[0]), 0.0);
  headOpacity->AddPoint(range[0] + 0.3 * (range[1] - range[0]), 0.4);
  headOpacity->AddPoint(range[0] + 0.5 * (range[1] - range[0]), 0.05);
  headOpacity->AddPoint(range[1], 0.3);
  vtkNew<vtkVolumeProperty> headProperty;
  headProperty->SetColor(headColour);
  headProperty->SetScalarOpacity(headOpacity);
  headProperty->SetInterpolationTypeToLinear();
  headProperty->SetScalarOpacityUnitDistance(1.0);
  vtkNew<vtkColorTransferFunction> lesionColour;
  lesionColour->AddRGBPoint(0.0, 1.0, 0.5, 0.0);
  lesionColour->AddRGBPoint(1.0, 1.0, 0.1, 0.05);
  vtkNew<vtkPiecewiseFunction> lesionOpacity;
  lesionOpacity->AddPoint(0.0, 0.0);
  lesionOpacity->AddPoint(0.3, 0.0);
  lesionOpacity->AddPoint(1.0, 0.35);
  vtkNew<vtkVolumeProperty> lesionProperty;
  lesionProperty->SetColor(lesionColour);
  lesionProperty->SetScalarOpacity(lesionOpacity);
  lesionProperty->SetInterpolationTypeToLinear();
  lesionProperty->SetScalarOpacityUnitDistance(1.0);

  // The region: the head's box less the octant towards the camera, as tetrahedra.
  vtkSmartPointer<vtkUnstructuredGrid> region = CutAway(bounds);
  vtkNew<vtkRegionOfInterestSurface> surface;
  surface->SetRegion(region);
  if (!surface->Update())
  {
    std::cerr << "lamina-scene: the region of interest is not usable\n";
    return 1;
  }

  vtkNew<vtkTextureSliceVolumeMapper> mapper;
  mapper->SetInputData(0, head);
  auto lesion = Lesion(48);
  mapper->SetInputData(1, lesion);
  mapper->SetSlicesPerVoxel(2.0);
  mapper->SetRegionOfInterest(region);
  vtkNew<vtkVolume> headVolume, lesionVolume;
  headVolume->SetProperty(headProperty);
  lesionVolume->SetProperty(lesionProperty);
  // The lesion: about 40 mm across, turned, straddling the cut's inner corner.
  const double c[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]) };
  vtkNew<vtkTransform> place;
  place->Translate(c[0] + 4.0, c[1] + 6.0, c[2] + 4.0);
  place->RotateZ(30.0);
  place->RotateY(20.0);
  place->Scale(34.0, 34.0, 34.0);
  lesionVolume->SetUserTransform(place);
  // The translucent surface: the lesion's outer shell, placed as the lesion is.
  vtkNew<vtkFlyingEdges3D> shell;
  shell->SetInputData(lesion);
  shell->SetValue(0, 0.12);
  vtkNew<vtkPolyDataMapper> shellMapper;
  shellMapper->SetInputConnection(shell->GetOutputPort());
  shellMapper->ScalarVisibilityOff();
  vtkNew<vtkActor> shellActor;
  shellActor->SetMapper(shellMapper);
  shellActor->SetUserTransform(place);
  shellActor->GetProperty()->SetColor(0.35, 0.75, 1.0);
  shellActor->GetProperty()->SetOpacity(0.3);
  shellActor->GetProperty()->SetSpecular(0.4);
  vtkNew<vtkTextureSliceMultiVolume> scene;
  scene->SetMapper(mapper);
  scene->SetVolume(headVolume, 0);
  scene->SetVolume(lesionVolume, 1);

  vtkSmartPointer<vtkRenderWindow> window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
  if (!window)
  {
    std::cerr << "lamina-scene: no render window could be created\n";
    return 1;
  }
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.08, 0.09, 0.12);
  window->SetSize(size, size);
  window->SetMultiSamples(0);
  window->AddRenderer(renderer);
  renderer->AddVolume(scene);
  renderer->AddActor(shellActor);
  renderer->SetUseDepthPeeling(1);
  renderer->SetUseDepthPeelingForVolumes(1);
  renderer->SetMaximumNumberOfPeels(4);
  renderer->SetOcclusionRatio(0.0);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(c);
  camera->SetPosition(c[0] + 380.0, c[1] + 150.0, c[2] + 260.0);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCameraClippingRange();
  window->Render();
  vtkTextureSliceRenderStatistics* stats = mapper->GetLastRenderStatistics();
  if (!stats->GetRendered())
  {
    std::cerr << "lamina-scene: the frame was not drawn\n";
    return 1;
  }
  if (stats->GetPeelingStage() == 0)
  {
    std::cerr << "lamina-scene: the volumes were not drawn inside VTK's depth peeling\n";
    return 1;
  }
  std::cout << "lamina-scene: " << stats->GetNumberOfVolumes() << " volumes, "
            << stats->GetSlicesDrawn() << " slices, region of " << region->GetNumberOfCells()
            << " tetrahedra (" << surface->GetNumberOfTriangles() << " boundary triangles, up to "
            << stats->GetRegionLayers() << " crossings a pixel)\n";
  vtkSmartPointer<vtkImageData> picture =
    vtkHeadlessRenderWindowFactory::CaptureRGBA(window, false);
  vtkNew<vtkLaminaImageIO> io;
  if (!picture || !io->WriteImage(picture, output.c_str()))
  {
    std::cerr << "lamina-scene: cannot write " << output << "\n";
    return 1;
  }
  std::cout << "lamina-scene: wrote " << output << "\n";
  return 0;
}
}

int main(int argc, char* argv[])
{
  return lamina::RunExample(
    argc, argv, { "lamina-scene", "[-o OUT.png] [--size N]", "scene.png", 512 }, Draw);
}
