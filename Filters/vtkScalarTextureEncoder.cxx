#include "vtkScalarTextureEncoder.h"

#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkObjectFactory.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>

vtkStandardNewMacro(vtkScalarTextureEncoder);

//------------------------------------------------------------------------------
namespace
{
int BytesOfFormat(int format)
{
  return format == vtkScalarTextureEncoder::UNORM8
    ? 1
    : (format == vtkScalarTextureEncoder::UNORM16 ? 2 : 4);
}
}

int vtkScalarTextureEncoder::GetBytesPerTexel() const
{
  return BytesOfFormat(this->TexelFormat);
}

//------------------------------------------------------------------------------
int vtkScalarTextureEncoder::FormatForType(int dataType)
{
  switch (dataType)
  {
    case VTK_UNSIGNED_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_CHAR:
      return UNORM8;
    case VTK_UNSIGNED_SHORT:
    case VTK_SHORT:
      return UNORM16;
    default:
      return FLOAT32;
  }
}

//------------------------------------------------------------------------------
int vtkScalarTextureEncoder::BytesPerTexelForType(int dataType)
{
  return BytesOfFormat(FormatForType(dataType));
}

//------------------------------------------------------------------------------
bool vtkScalarTextureEncoder::Encode(vtkDataArray* array, int component)
{
  if (!array)
  {
    vtkErrorMacro("Encode: no scalar array");
    return false;
  }
  const int nc = array->GetNumberOfComponents();
  if (component < 0 || component >= nc)
  {
    vtkErrorMacro("Encode: component " << component << " of array '"
                                       << (array->GetName() ? array->GetName() : "(unnamed)")
                                       << "' which has " << nc << " components");
    return false;
  }
  const vtkIdType n = array->GetNumberOfTuples();
  if (n < 1)
  {
    vtkErrorMacro("Encode: array '" << (array->GetName() ? array->GetName() : "(unnamed)")
                                    << "' has no values");
    return false;
  }
  const int type = array->GetDataType();
  auto tuples = vtk::DataArrayTupleRange(array);

  switch (type)
  {
    case VTK_UNSIGNED_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_CHAR:
    case VTK_UNSIGNED_SHORT:
    case VTK_SHORT:
    {
      const bool wide = type == VTK_UNSIGNED_SHORT || type == VTK_SHORT;
      const bool isSigned =
        type == VTK_SHORT || type == VTK_SIGNED_CHAR || (type == VTK_CHAR && CHAR_MIN < 0);
      const double offset = isSigned ? (wide ? 32768.0 : 128.0) : 0.0;
      const double full = wide ? 65535.0 : 255.0;
      this->TexelFormat = FormatForType(type);
      this->Texels.resize(static_cast<size_t>(n) * (wide ? 2 : 1));
      double lo = std::numeric_limits<double>::max(), hi = -lo;
      for (vtkIdType i = 0; i < n; ++i)
      {
        const double v = tuples[i][component];
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        const double u = v + offset; // exact, in [0, full]
        if (wide)
        {
          const std::uint16_t t = static_cast<std::uint16_t>(u);
          std::memcpy(&this->Texels[2 * static_cast<size_t>(i)], &t, 2);
        }
        else
        {
          this->Texels[static_cast<size_t>(i)] = static_cast<std::uint8_t>(u);
        }
      }
      this->ValueScale = full;
      this->ValueShift = -offset;
      this->FiniteRange[0] = lo;
      this->FiniteRange[1] = hi;
      this->NumberOfNonFinite = 0;
      break;
    }
    case VTK_INT:
    case VTK_UNSIGNED_INT:
    case VTK_LONG:
    case VTK_UNSIGNED_LONG:
    case VTK_LONG_LONG:
    case VTK_UNSIGNED_LONG_LONG:
    case VTK_ID_TYPE:
    case VTK_FLOAT:
    case VTK_DOUBLE:
    {
      double lo = std::numeric_limits<double>::max(), hi = -lo;
      vtkIdType bad = 0;
      for (vtkIdType i = 0; i < n; ++i)
      {
        const double v = tuples[i][component];
        if (!std::isfinite(v))
        {
          ++bad;
          continue;
        }
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      const bool any = bad < n;
      const double shift = any ? lo : 0.0;
      const double width = any ? hi - lo : 0.0;
      const double scale = width > 0.0 ? 1.0 / width : 1.0;
      this->TexelFormat = FormatForType(type);
      this->Texels.resize(static_cast<size_t>(n) * 4);
      const float nan = std::numeric_limits<float>::quiet_NaN();
      for (vtkIdType i = 0; i < n; ++i)
      {
        const double v = tuples[i][component];
        const float t = std::isfinite(v) ? static_cast<float>((v - shift) * scale) : nan;
        std::memcpy(&this->Texels[4 * static_cast<size_t>(i)], &t, 4);
      }
      this->ValueScale = 1.0 / scale;
      this->ValueShift = shift;
      this->FiniteRange[0] = any ? lo : 0.0;
      this->FiniteRange[1] = any ? hi : 0.0;
      this->NumberOfNonFinite = bad;
      break;
    }
    default:
      vtkErrorMacro("Encode: array '" << (array->GetName() ? array->GetName() : "(unnamed)")
                                      << "' has type " << array->GetDataTypeAsString()
                                      << ", which is not a numeric scalar type");
      return false;
  }
  this->Modified();
  return true;
}

//------------------------------------------------------------------------------
void vtkScalarTextureEncoder::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Format: " << this->TexelFormat << "\n";
  os << indent << "Texels: " << this->Texels.size() << " bytes\n";
  os << indent << "ValueScale: " << this->ValueScale << "\n";
  os << indent << "ValueShift: " << this->ValueShift << "\n";
  os << indent << "FiniteRange: " << this->FiniteRange[0] << ", " << this->FiniteRange[1] << "\n";
  os << indent << "NumberOfNonFinite: " << this->NumberOfNonFinite << "\n";
}
