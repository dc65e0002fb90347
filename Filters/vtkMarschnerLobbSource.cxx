#include "vtkMarschnerLobbSource.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkMarschnerLobbSource);

namespace
{
const double Pi = 3.14159265358979323846;
}

//------------------------------------------------------------------------------
vtkMarschnerLobbSource::vtkMarschnerLobbSource()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
double vtkMarschnerLobbSource::Evaluate(
  double x, double y, double z, double frequency, double alpha)
{
  const double r = std::sqrt(x * x + y * y);
  return ((1.0 - std::sin(Pi * z / 2.0)) +
           alpha * (1.0 + std::cos(2.0 * Pi * frequency * std::cos(Pi * r / 2.0)))) /
    (2.0 * (1.0 + alpha));
}

//------------------------------------------------------------------------------
int vtkMarschnerLobbSource::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int n = std::max(this->Dimensions, 2);
  const int extent[6] = { 0, n - 1, 0, n - 1, 0, n - 1 };
  const double h = 2.0 / (n - 1);
  const double spacing[3] = { h, h, h }, origin[3] = { -1.0, -1.0, -1.0 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 1);
  return 1;
}

//------------------------------------------------------------------------------
void vtkMarschnerLobbSource::ExecuteDataWithInformation(vtkDataObject* output, vtkInformation*)
{
  vtkImageData* image = vtkImageData::SafeDownCast(output);
  if (!image)
  {
    return;
  }
  if (this->Dimensions < 2 || !std::isfinite(this->Frequency) || !std::isfinite(this->Alpha) ||
    this->Alpha <= -1.0)
  {
    vtkErrorMacro(<< "Dimensions must be >= 2 and Frequency, Alpha finite (Alpha > -1); got "
                  << this->Dimensions << ", " << this->Frequency << ", " << this->Alpha);
    image->Initialize();
    return;
  }
  const int n = this->Dimensions;
  const double h = 2.0 / (n - 1);
  image->SetDimensions(n, n, n);
  image->SetOrigin(-1.0, -1.0, -1.0);
  image->SetSpacing(h, h, h);
  vtkNew<vtkFloatArray> rho;
  rho->SetName("rho");
  rho->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  float* out = rho->GetPointer(0);
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        *out++ = static_cast<float>(
          Evaluate(-1.0 + h * i, -1.0 + h * j, -1.0 + h * k, this->Frequency, this->Alpha));
      }
    }
  }
  image->GetPointData()->SetScalars(rho);
}

//------------------------------------------------------------------------------
void vtkMarschnerLobbSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Dimensions: " << this->Dimensions << "\n";
  os << indent << "Frequency: " << this->Frequency << "\n";
  os << indent << "Alpha: " << this->Alpha << "\n";
}
