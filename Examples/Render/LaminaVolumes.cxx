#include "LaminaVolumes.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRTAnalyticSource.h"

#include <fstream>

namespace lamina
{
const char* const MRIPath = "/usr/share/mricron/templates/ch2.nii.gz";

//------------------------------------------------------------------------------
vtkSmartPointer<vtkImageData> MakeField(int n, double lo, double hi, const std::string& name,
  const std::function<double(double, double, double)>& f)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  const double h = (hi - lo) / (n - 1);
  image->SetOrigin(lo, lo, lo);
  image->SetSpacing(h, h, h);
  vtkNew<vtkFloatArray> s;
  s->SetName(name.c_str());
  s->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        s->SetValue((static_cast<vtkIdType>(k) * n + j) * n + i,
          static_cast<float>(f(lo + h * i, lo + h * j, lo + h * k)));
      }
    }
  }
  image->GetPointData()->SetScalars(s);
  return image;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkImageData> Wavelet(int n, double centre)
{
  vtkNew<vtkRTAnalyticSource> source;
  source->SetWholeExtent(-n / 2 + 1, n / 2, -n / 2 + 1, n / 2, -n / 2 + 1, n / 2);
  source->SetCenter(centre, centre, centre);
  return UpdatedCopy<vtkImageData>(source);
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkImageData> ReadMRI()
{
  if (!std::ifstream(MRIPath).good())
  {
    return nullptr;
  }
  vtkNew<vtkNIFTIImageReader> reader;
  reader->SetFileName(MRIPath);
  return UpdatedCopy<vtkImageData>(reader);
}
}
