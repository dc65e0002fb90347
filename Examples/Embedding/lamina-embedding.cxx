// The smallest VTK program that uses Lamina: vtkTextureSliceVolumeMapper where a
// vtkGPUVolumeRayCastMapper would stand, in a headless window; the transfer function's table
// from Lamina's adaptor, the picture written with Lamina's image I/O.
//   lamina-embedding [OUT.png]
#include "vtkHeadlessRenderWindowFactory.h"
#include "vtkLaminaImageIO.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkTransferFunctionAdaptor.h"

#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRTAnalyticSource.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include <iostream>

int main(int argc, char* argv[])
{
  const char* out = argc > 1 ? argv[1] : "lamina-embedding.png";

  vtkNew<vtkRTAnalyticSource> wavelet;
  wavelet->SetWholeExtent(-15, 16, -15, 16, -15, 16);

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(40.0, 0.2, 0.3, 0.8);
  color->AddRGBPoint(280.0, 0.9, 0.2, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(40.0, 0.0);
  opacity->AddPoint(280.0, 0.3);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();

  // The table a slicing shader samples, accurate to 1e-4 of the functions.
  vtkNew<vtkTransferFunctionAdaptor> adaptor;
  adaptor->SetVolumeProperty(property);
  if (!adaptor->Update())
  {
    return 1;
  }
  std::cout << "transfer function table: " << adaptor->GetTableSize() << " entries, error "
            << adaptor->GetMaximumError() << "\n";

  vtkNew<vtkTextureSliceVolumeMapper> mapper;
  mapper->SetInputConnection(wavelet->GetOutputPort());
  mapper->SetSlicingModeToViewAligned();
  mapper->SetSlicesPerVoxel(2.0);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  auto window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
  if (!window)
  {
    return 1;
  }
  window->SetSize(256, 256);
  window->AddRenderer(renderer);
  renderer->ResetCamera();
  window->Render();
  std::cout << "slices drawn: " << mapper->GetLastRenderStatistics()->GetSlicesDrawn() << "\n";

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->Update();
  // Something must have been drawn: the wavelet covers the middle of the window.
  double range[2];
  grab->GetOutput()->GetPointData()->GetScalars()->GetRange(range, 0);
  std::cout << "window: " << vtkHeadlessRenderWindowFactory::DescribeRenderWindow(window)
            << ", red channel range " << range[0] << " .. " << range[1] << "\n";
  vtkNew<vtkLaminaImageIO> io;
  if (!io->WriteImage(grab->GetOutput(), out) || range[1] <= 0.0)
  {
    std::cerr << "lamina-embedding: nothing rendered or not written\n";
    return 1;
  }
  return 0;
}
