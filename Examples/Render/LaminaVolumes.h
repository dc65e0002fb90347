// Volumes the examples build (lamina-scene, lamina-bench): a function sampled on a cube, and the
// T1 MRI ch2 of mricron-data.
#ifndef LaminaVolumes_h
#define LaminaVolumes_h

#include "vtkSmartPointer.h"

#include <functional>
#include <string>

class vtkImageData;

namespace lamina
{
/// `f` sampled on n^3 points over the cube [lo, hi]^3 (spacing (hi - lo) / (n - 1)), as a float
/// point array named `name`.
vtkSmartPointer<vtkImageData> MakeField(int n, double lo, double hi, const std::string& name,
  const std::function<double(double, double, double)>& f);

/// mricron-data's ch2.nii.gz (a T1 MRI, 181 x 217 x 181).
extern const char* const MRIPath;

/// The MRI at MRIPath, or nullptr where it is not installed.
vtkSmartPointer<vtkImageData> ReadMRI();
}

#endif
