#include "vtkLaminaImageCompare.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkLaminaImageCompare);

namespace
{
double Scale(vtkDataArray* a)
{
  return a->GetDataType() == VTK_UNSIGNED_CHAR ? 1.0 / 255.0 : 1.0;
}
}

//------------------------------------------------------------------------------
bool vtkLaminaImageCompare::Compare(vtkImageData* test, vtkImageData* reference,
  vtkImageData* mask, int firstComponent, int lastComponent)
{
  vtkDataArray* a = test ? test->GetPointData()->GetScalars() : nullptr;
  vtkDataArray* b = reference ? reference->GetPointData()->GetScalars() : nullptr;
  if (!a || !b)
  {
    vtkErrorMacro("Compare: the " << (!a ? "test" : "reference") << " image has no scalars");
    return false;
  }
  int da[3], db[3];
  test->GetDimensions(da);
  reference->GetDimensions(db);
  const int nc = a->GetNumberOfComponents();
  if (da[0] != db[0] || da[1] != db[1] || da[2] != db[2] || nc != b->GetNumberOfComponents())
  {
    vtkErrorMacro("Compare: test image " << da[0] << "x" << da[1] << "x" << da[2] << "x" << nc
                                         << " and reference " << db[0] << "x" << db[1] << "x"
                                         << db[2] << "x" << b->GetNumberOfComponents()
                                         << " differ in shape");
    return false;
  }
  const int c0 = firstComponent;
  const int c1 = lastComponent < 0 ? nc - 1 : lastComponent;
  if (c0 < 0 || c1 >= nc || c0 > c1)
  {
    vtkErrorMacro("Compare: component range [" << c0 << ", " << c1 << "] is outside [0, "
                                                << nc - 1 << "]");
    return false;
  }
  vtkDataArray* m = mask ? mask->GetPointData()->GetScalars() : nullptr;
  int dm[3] = { 0, 0, 0 };
  if (mask)
  {
    mask->GetDimensions(dm);
  }
  if (mask && (!m || dm[0] != da[0] || dm[1] != da[1] || dm[2] != da[2]))
  {
    vtkErrorMacro("Compare: the mask (" << dm[0] << "x" << dm[1] << "x" << dm[2]
                                        << ") does not match the images' dimensions");
    return false;
  }
  const double sa = Scale(a), sb = Scale(b);
  double maxErr = 0.0, sumSq = 0.0;
  vtkIdType count = 0;
  int where[3] = { 0, 0, 0 };
  const vtkIdType n = a->GetNumberOfTuples();
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (m && m->GetComponent(i, 0) == 0.0)
    {
      continue;
    }
    for (int c = c0; c <= c1; ++c)
    {
      const double va = a->GetComponent(i, c) * sa;
      const double vb = b->GetComponent(i, c) * sb;
      // A NaN on either side is the largest possible error, never a silent pass; the same
      // infinity on both sides is no difference (inf - inf would be NaN).
      const double d = (std::isnan(va) || std::isnan(vb)) ? std::numeric_limits<double>::infinity()
        : (va == vb)                                      ? 0.0
                                                          : std::fabs(va - vb);
      if (d > maxErr || (count == 0 && c == c0))
      {
        maxErr = d;
        where[0] = static_cast<int>(i % da[0]);
        where[1] = static_cast<int>((i / da[0]) % da[1]);
        where[2] = c;
      }
      sumSq += d * d;
      ++count;
    }
  }
  if (count == 0)
  {
    vtkErrorMacro("Compare: the mask selects no pixel");
    return false;
  }
  this->MaxAbsError = maxErr;
  this->NumberOfValues = count;
  const double mse = sumSq / static_cast<double>(count);
  this->RMSE = std::sqrt(mse);
  this->PSNR = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k)
  {
    this->MaxErrorLocation[k] = where[k];
  }
  this->Modified();
  return true;
}

//------------------------------------------------------------------------------
void vtkLaminaImageCompare::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaxAbsError: " << this->MaxAbsError << "\n";
  os << indent << "RMSE: " << this->RMSE << "\n";
  os << indent << "PSNR: " << this->PSNR << "\n";
  os << indent << "NumberOfValues: " << this->NumberOfValues << "\n";
  os << indent << "MaxErrorLocation: " << this->MaxErrorLocation[0] << ", "
     << this->MaxErrorLocation[1] << ", " << this->MaxErrorLocation[2] << "\n";
}
