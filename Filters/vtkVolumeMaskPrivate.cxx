#include "vtkVolumeMaskPrivate.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkPointData.h"

#include <cmath>
#include <sstream>

namespace lamina
{
bool ReadVolumeMask(vtkImageData* mask, const int texDims[3], bool cellData, int maskType,
  VolumeMaskLabels& out, std::string& error)
{
  std::ostringstream why;
  if (maskType != MASK_BINARY && maskType != MASK_LABEL_MAP)
  {
    why << "the mask type " << maskType << " is neither binary (0) nor a label map (1).";
    error = why.str();
    return false;
  }
  vtkDataArray* scalars =
    cellData ? mask->GetCellData()->GetScalars() : mask->GetPointData()->GetScalars();
  if (!scalars)
  {
    why << "the mask input has no " << (cellData ? "cell" : "point")
        << " scalars (the volume's are " << (cellData ? "cell" : "point") << " data).";
    error = why.str();
    return false;
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    why << "the mask input's scalars \"" << (scalars->GetName() ? scalars->GetName() : "")
        << "\" have " << scalars->GetNumberOfComponents() << " components; a mask has one.";
    error = why.str();
    return false;
  }
  int dims[3];
  mask->GetDimensions(dims);
  for (int k = 0; k < 3; ++k)
  {
    dims[k] = cellData ? std::max(dims[k] - 1, 1) : dims[k];
  }
  if (dims[0] != texDims[0] || dims[1] != texDims[1] || dims[2] != texDims[2])
  {
    why << "the mask input is " << dims[0] << " x " << dims[1] << " x " << dims[2] << " "
        << (cellData ? "cells" : "points") << ", the volume " << texDims[0] << " x " << texDims[1]
        << " x " << texDims[2] << " (a mask has one value per volume sample).";
    error = why.str();
    return false;
  }
  const vtkIdType n = static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2];
  if (scalars->GetNumberOfTuples() != n)
  {
    why << "the mask input's scalars have " << scalars->GetNumberOfTuples() << " values for " << n
        << " samples.";
    error = why.str();
    return false;
  }
  out.Labels.resize(static_cast<size_t>(n));
  std::copy(dims, dims + 3, out.Dims);
  out.MaxLabel = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = scalars->GetComponent(i, 0);
    int label = 0;
    if (maskType == MASK_BINARY)
    {
      label = v > 0.0 ? 1 : 0;
    }
    else
    {
      if (!(v >= 0.0 && v <= 65535.0 && v == std::floor(v)))
      {
        const vtkIdType x = i % dims[0], y = (i / dims[0]) % dims[1], z = i / dims[0] / dims[1];
        why << "the label map's value " << v << " at sample (" << x << ", " << y << ", " << z
            << ") is not a label (an integer from 0 to 65535).";
        error = why.str();
        return false;
      }
      label = static_cast<int>(v);
    }
    out.Labels[static_cast<size_t>(i)] = static_cast<unsigned short>(label);
    out.MaxLabel = std::max(out.MaxLabel, label);
  }
  return true;
}
}
