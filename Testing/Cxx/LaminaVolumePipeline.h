// The pieces of one volume scene that the mapper tests' Scene (LaminaMapperTestScene.h) and the
// fuzz harness (Testing/Fuzz/FuzzVolume.cxx) both build: a window, a renderer, and a volume with
// the slice mapper, its property and the property's transfer functions. Needs no gtest.
#ifndef LaminaVolumePipeline_h
#define LaminaVolumePipeline_h

#include "vtkTextureSliceVolumeMapper.h"

#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

namespace lamina_test
{
struct VolumePipeline
{
  vtkSmartPointer<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkTextureSliceVolumeMapper> Mapper;
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkColorTransferFunction> Color;
  vtkNew<vtkPiecewiseFunction> Opacity;

  // The property on the transfer functions, the volume on the mapper and the property, in the
  // renderer.
  void Connect()
  {
    this->Property->SetColor(this->Color);
    this->Property->SetScalarOpacity(this->Opacity);
    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetProperty(this->Property);
    this->Renderer->AddVolume(this->Volume);
  }
};
}

#endif
