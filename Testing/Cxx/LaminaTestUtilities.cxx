#include "LaminaTestUtilities.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkStringOutputWindow.h"
#include "vtkWindowToImageFilter.h"

#include <cstdlib>

namespace lamina_test
{
vtkSmartPointer<vtkImageData> MakeConstantVolume(int dims, double value)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims, dims, dims);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName("density");
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(dims) * dims * dims);
  scalars->FillValue(static_cast<float>(value));
  image->GetPointData()->SetScalars(scalars);
  return image;
}

std::string OutputPath(const std::string& name)
{
  const char* dir = std::getenv("LAMINA_TEST_OUTPUT");
  return (dir && *dir ? std::string(dir) + "/" : std::string()) + name;
}

vtkSmartPointer<vtkImageData> RenderRGBA(vtkRenderWindow* window)
{
  window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGBA();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  vtkImageData* raw = grab->GetOutput();
  int dims[3];
  raw->GetDimensions(dims);
  vtkDataArray* in = raw->GetPointData()->GetScalars();
  vtkNew<vtkFloatArray> rgba;
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(in->GetNumberOfTuples());
  for (vtkIdType i = 0; i < in->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < 4; ++c)
    {
      rgba->SetComponent(i, c, in->GetComponent(i, c) / 255.0);
    }
  }
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetDimensions(dims[0], dims[1], 1);
  out->GetPointData()->SetScalars(rgba);
  return out;
}

CaptureVTKOutput::CaptureVTKOutput()
  : Window(vtkSmartPointer<vtkStringOutputWindow>::New())
{
  vtkOutputWindow::SetInstance(this->Window);
}

CaptureVTKOutput::~CaptureVTKOutput()
{
  vtkOutputWindow::SetInstance(nullptr);
}

std::string CaptureVTKOutput::Text() const
{
  return this->Window->GetOutput();
}
}
