// Volumes the examples build (lamina-scene, lamina-bench, lamina-render's default scene), which
// the tests' scenes use too (the LaminaExampleVolumes library): a function sampled on a cube,
// VTK's wavelet, Gaussian blobs, and the T1 MRI ch2 of mricron-data.
#ifndef LaminaVolumes_h
#define LaminaVolumes_h

#include "vtkAlgorithm.h"
#include "vtkSmartPointer.h"

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>

class vtkImageData;

namespace lamina
{
/// Updates `algorithm` and returns a deep copy of its output, a `T` (the copy outlives the
/// algorithm).
template <typename T>
vtkSmartPointer<T> UpdatedCopy(vtkAlgorithm* algorithm)
{
  algorithm->Update();
  auto copy = vtkSmartPointer<T>::New();
  copy->DeepCopy(algorithm->GetOutputDataObject(0));
  return copy;
}

/// `f` sampled on n^3 points over the cube [lo, hi]^3 (spacing (hi - lo) / (n - 1)), as a float
/// point array named `name`.
vtkSmartPointer<vtkImageData> MakeField(int n, double lo, double hi, const std::string& name,
  const std::function<double(double, double, double)>& f);

/// VTK's wavelet (vtkRTAnalyticSource) on n^3 points, spacing 1, extent -n/2 + 1 .. n/2 on each
/// axis, its centre at (centre, centre, centre).
vtkSmartPointer<vtkImageData> Wavelet(int n, double centre = 0.0);

/// The sum of the Gaussian blobs exp(-r^2 / width) at (x, y, z), r its distance to each of the
/// `centres`.
template <std::size_t N>
double GaussianBlobs(double x, double y, double z, const double (&centres)[N][3], double width)
{
  double v = 0.0;
  for (const auto& p : centres)
  {
    const double r2 = (x - p[0]) * (x - p[0]) + (y - p[1]) * (y - p[1]) + (z - p[2]) * (z - p[2]);
    v += std::exp(-r2 / width);
  }
  return v;
}

/// mricron-data's ch2.nii.gz (a T1 MRI, 181 x 217 x 181).
extern const char* const MRIPath;

/// The MRI at MRIPath, or nullptr where it is not installed.
vtkSmartPointer<vtkImageData> ReadMRI();
}

#endif
