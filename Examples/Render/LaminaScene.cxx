#include "LaminaScene.h"
#include "LaminaVolumeChecks.h"
#include "LaminaVolumes.h"

#include "vtkAlgorithm.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDataSetReader.h"
#include "vtkErrorCode.h"
#include "vtkImageData.h"
#include "vtkMetaImageReader.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkNrrdReader.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkRegionOfInterestSurface.h"
#include "vtkStringOutputWindow.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLUnstructuredGridReader.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

namespace lamina
{
namespace
{
bool EndsWith(const std::string& s, const std::string& suffix)
{
  if (s.size() < suffix.size())
  {
    return false;
  }
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
    [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; });
}

// Captures what VTK's readers print while reading, so the CLI can report it in one message.
class CaptureOutput
{
public:
  CaptureOutput()
  {
    this->Previous = vtkOutputWindow::GetInstance();
    this->Previous->Register(nullptr);
    vtkOutputWindow::SetInstance(this->Window);
  }
  ~CaptureOutput()
  {
    vtkOutputWindow::SetInstance(this->Previous);
    this->Previous->UnRegister(nullptr);
  }
  std::string Text() const { return this->Window->GetOutput(); }

private:
  vtkNew<vtkStringOutputWindow> Window;
  vtkOutputWindow* Previous = nullptr;
};

// Captures what MetaIO prints to std::cerr while reading ("data not read completely").
class CaptureStandardError
{
public:
  CaptureStandardError()
    : Previous(std::cerr.rdbuf(this->Buffer.rdbuf()))
  {
  }
  ~CaptureStandardError() { std::cerr.rdbuf(this->Previous); }
  CaptureStandardError(const CaptureStandardError&) = delete;
  CaptureStandardError& operator=(const CaptureStandardError&) = delete;
  std::string Text() const { return this->Buffer.str(); }

private:
  std::ostringstream Buffer;
  std::streambuf* Previous;
};

std::string FirstLine(const std::string& text)
{
  // VTK messages look like "ERROR: In file, line N\nclass (0x..): message", or without the
  // class for a generic warning; keep the message.
  std::string best;
  size_t start = 0;
  while (start < text.size())
  {
    size_t end = text.find('\n', start);
    std::string line = text.substr(start, end == std::string::npos ? end : end - start);
    const size_t colon = line.find("): ");
    if (colon != std::string::npos)
    {
      return line.substr(colon + 3);
    }
    if (best.empty() && !line.empty() && line.find(", line ") == std::string::npos)
    {
      best = line;
    }
    if (end == std::string::npos)
    {
      break;
    }
    start = end + 1;
  }
  return best;
}

// The attributes' scalars; without them, their first array, made the scalars (nullptr when they
// hold no array, or the first is not a data array).
vtkDataArray* ScalarsOrFirstArray(vtkDataSetAttributes* attributes)
{
  vtkDataArray* scalars = attributes->GetScalars();
  if (!scalars && attributes->GetNumberOfArrays() > 0)
  {
    scalars = attributes->GetArray(0);
    if (scalars)
    {
      attributes->SetScalars(scalars);
    }
  }
  return scalars;
}
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> ReadRegion(const std::string& path, std::string& error)
{
  const std::string what = "--region '" + path + "'";
  const bool grid = EndsWith(path, ".vtu"), surface = EndsWith(path, ".vtp");
  if (!grid && !surface)
  {
    error = what + ": expected a .vtu (tetrahedra) or a .vtp (a closed surface)";
    return nullptr;
  }
  if (!std::ifstream(path).good())
  {
    error = what + ": cannot open the file";
    return nullptr;
  }
  CaptureOutput capture;
  vtkSmartPointer<vtkDataSet> region;
  unsigned long code = 0;
  if (grid)
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    code = reader->GetErrorCode();
    region = reader->GetOutput();
  }
  else
  {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    code = reader->GetErrorCode();
    region = reader->GetOutput();
  }
  const std::string reported = FirstLine(capture.Text());
  if (code != 0 || !reported.empty())
  {
    error = what + ": cannot be read" + (reported.empty() ? "" : ": " + reported);
    return nullptr;
  }
  if (region->GetNumberOfCells() == 0)
  {
    error = what + ": holds no cells";
    return nullptr;
  }
  vtkNew<vtkRegionOfInterestSurface> boundary;
  boundary->SetRegion(region);
  if (!boundary->Update())
  {
    error = what + ": not a region of interest: " + FirstLine(capture.Text());
    return nullptr;
  }
  return region;
}

//------------------------------------------------------------------------------
bool ValidateVolume(vtkImageData* image, const std::string& what, std::string& error)
{
  if (!image)
  {
    error = what + ": no image data";
    return false;
  }
  int dims[3];
  image->GetDimensions(dims);
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || image->GetNumberOfPoints() < 1)
  {
    error = what + ": an empty volume (dimensions " + std::to_string(dims[0]) + " x " +
      std::to_string(dims[1]) + " x " + std::to_string(dims[2]) + ")";
    return false;
  }
  double spacing[3];
  image->GetSpacing(spacing);
  for (double s : spacing)
  {
    if (!std::isfinite(s) || s == 0.0)
    {
      error = what + ": spacing " + std::to_string(spacing[0]) + ", " + std::to_string(spacing[1]) +
        ", " + std::to_string(spacing[2]) + " is not finite and nonzero";
      return false;
    }
  }
  vtkDataArray* scalars = ScalarsOrFirstArray(image->GetPointData());
  if (scalars)
  {
    if (scalars->GetNumberOfTuples() != image->GetNumberOfPoints())
    {
      error = what + ": the scalar array has " + std::to_string(scalars->GetNumberOfTuples()) +
        " values for " + std::to_string(image->GetNumberOfPoints()) + " points";
      return false;
    }
    return true;
  }
  vtkDataArray* cells = ScalarsOrFirstArray(image->GetCellData());
  if (!cells)
  {
    error = what + ": no numeric scalar array on points or cells";
    return false;
  }
  if (cells->GetNumberOfTuples() != image->GetNumberOfCells() || image->GetNumberOfCells() < 1)
  {
    error = what + ": the cell scalar array has " + std::to_string(cells->GetNumberOfTuples()) +
      " values for " + std::to_string(image->GetNumberOfCells()) + " cells";
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
namespace
{
// A reader R of `path`, once it says it can read the file (else "not a FORMAT file (bad header)")
// and `checkHeader` (a header check of LaminaVolumeChecks.h, which sets `error`) passes.
template <typename R>
vtkSmartPointer<vtkAlgorithm> CheckedReader(const std::string& path, const std::string& what,
  const char* format, std::string& error, const std::function<bool()>& checkHeader)
{
  auto r = vtkSmartPointer<R>::New();
  if (!r->CanReadFile(path.c_str()))
  {
    error = what + ": not a " + format + " file (bad header)";
    return nullptr;
  }
  if (!checkHeader())
  {
    return nullptr;
  }
  r->SetFileName(path.c_str());
  return r;
}

// The reader for the file's format, made after the header checks that need no reader (see
// LaminaVolumeChecks.h), which append what the header promises.
vtkSmartPointer<vtkAlgorithm> MakeReader(const std::string& path, const std::string& what,
  std::vector<DataPromise>& promises, std::string& error)
{
  if (EndsWith(path, ".vti"))
  {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(path.c_str());
    return r;
  }
  if (EndsWith(path, ".mha") || EndsWith(path, ".mhd"))
  {
    if (!ReadMetaImageHeader(path, what, promises, error))
    {
      return nullptr;
    }
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    r->SetFileName(path.c_str());
    return r;
  }
  if (EndsWith(path, ".nii") || EndsWith(path, ".nii.gz"))
  {
    return CheckedReader<vtkNIFTIImageReader>(
      path, what, "NIfTI", error, [&] { return CheckNIFTIDataType(path, what, error); });
  }
  if (EndsWith(path, ".nrrd") || EndsWith(path, ".nhdr"))
  {
    return CheckedReader<vtkNrrdReader>(
      path, what, "NRRD", error, [&] { return ReadNrrdHeader(path, what, promises, error); });
  }
  if (EndsWith(path, ".vtk"))
  {
    if (!ReadLegacyHeader(path, what, promises, error))
    {
      return nullptr;
    }
    auto r = vtkSmartPointer<vtkDataSetReader>::New();
    r->SetFileName(path.c_str());
    return r;
  }
  error = what + ": unknown volume format (expected .vti .mha .mhd .nii .nii.gz .nrrd .nhdr .vtk)";
  return nullptr;
}

// The reader's own header pass (no voxel data read), and the checks that need what it parsed.
bool ReadInformation(vtkAlgorithm* reader, const std::string& path, const std::string& what,
  std::vector<DataPromise>& promises, std::string& error)
{
  std::string messages;
  {
    CaptureOutput capture;
    reader->UpdateInformation();
    messages = capture.Text();
  }
  if (messages.find("ERROR") != std::string::npos)
  {
    error = what + ": the file is corrupt or truncated: " + FirstLine(messages);
    return false;
  }
  if (auto* nifti = vtkNIFTIImageReader::SafeDownCast(reader))
  {
    return ReadNIFTIHeader(nifti, path, what, promises, error);
  }
  if (auto* xml = vtkXMLImageDataReader::SafeDownCast(reader))
  {
    return ReadXMLImageHeader(xml, path, what, promises, error);
  }
  return true;
}

// What tells of a failed read that the reader let pass: an error printed, an error code, the
// legacy reader's and vtkImageReader's warnings of short reads, MetaIO's on std::cerr.
std::string ReadFailure(vtkAlgorithm* reader, const std::string& messages, const std::string& cerr)
{
  for (const char* sign : { "ERROR", "Error reading", "File operation failed" })
  {
    if (messages.find(sign) != std::string::npos)
    {
      return FirstLine(messages);
    }
  }
  if (cerr.find("not read completely") != std::string::npos)
  {
    return FirstLine(cerr);
  }
  if (reader->GetErrorCode() != vtkErrorCode::NoError)
  {
    return vtkErrorCode::GetStringFromErrorCode(reader->GetErrorCode());
  }
  return std::string();
}
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkImageData> ReadVolume(
  const std::string& path, std::string& error, std::vector<DataPromise>* promised)
{
  const std::string what = "input '" + path + "'";
  if (!std::ifstream(path, std::ios::binary).good())
  {
    error = what + ": no such file, or it cannot be read";
    return nullptr;
  }
  // Every header promise checked against the file and the memory limit before the reader
  // allocates for it.
  std::vector<DataPromise> promises;
  vtkSmartPointer<vtkAlgorithm> reader = MakeReader(path, what, promises, error);
  const bool promising = reader && ReadInformation(reader, path, what, promises, error);
  if (promised)
  {
    *promised = promises;
  }
  if (!promising || !CheckPromises(promises, what, error))
  {
    return nullptr;
  }

  std::string messages, printed;
  vtkSmartPointer<vtkImageData> image;
  {
    CaptureOutput capture;
    CaptureStandardError cerr;
    reader->Update();
    messages = capture.Text();
    printed = cerr.Text();
    image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  }
  if (!image)
  {
    error = what + ": does not hold image data (vtkImageData / structured points)";
    if (!messages.empty())
    {
      error += ": " + FirstLine(messages);
    }
    return nullptr;
  }
  const std::string failure = ReadFailure(reader, messages, printed);
  if (!failure.empty())
  {
    error = what + ": the file is corrupt or truncated: " + failure +
      (promises.empty() ? std::string()
                        : " (" + Promised(promises) + "; " + HeldBy(promises.front()) + ")");
    return nullptr;
  }
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->ShallowCopy(image);
  if (!ValidateVolume(copy, what, error) || !CheckReadVolume(copy, promises, what, error))
  {
    return nullptr;
  }
  return copy;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkImageData> MakeDefaultVolume()
{
  return Wavelet(64);
}

//------------------------------------------------------------------------------
void SetDefaultTransferFunction(vtkVolumeProperty* property, const double range[2], int component)
{
  const double r0 = range[0], r1 = range[1], w = r1 - r0;
  vtkNew<vtkColorTransferFunction> color;
  color->SetColorSpaceToDiverging();
  color->AddRGBPoint(r0, 0.231, 0.298, 0.753);
  color->AddRGBPoint(r0 + 0.5 * w, 0.865, 0.865, 0.865);
  color->AddRGBPoint(r1, 0.706, 0.016, 0.150);
  property->SetColor(component, color);
  property->SetScalarOpacity(component, DefaultOpacity(range));
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkPiecewiseFunction> DefaultOpacity(const double range[2])
{
  const double r0 = range[0], r1 = range[1], w = r1 - r0;
  auto opacity = vtkSmartPointer<vtkPiecewiseFunction>::New();
  opacity->AddPoint(r0, 0.0);
  opacity->AddPoint(r0 + 0.35 * w, 0.0);
  opacity->AddPoint(r1, 0.25);
  return opacity;
}

//------------------------------------------------------------------------------
bool ReadParaViewColorMap(
  const std::string& path, vtkVolumeProperty* property, std::string& error, int component)
{
  const std::string what = "--tf '" + path + "'";
  std::ifstream in(path);
  if (!in.good())
  {
    error = what + ": no such file, or it cannot be read";
    return false;
  }
  nlohmann::json doc;
  try
  {
    doc = nlohmann::json::parse(in);
  }
  catch (const nlohmann::json::exception& e)
  {
    error = what + ": malformed JSON: " + e.what();
    return false;
  }
  if (doc.is_array())
  {
    if (doc.empty())
    {
      error = what + ": an empty list, expected a colour map object";
      return false;
    }
    doc = doc.size() > static_cast<size_t>(component) ? doc[component] : doc[0];
  }
  if (!doc.is_object())
  {
    error = what + ": expected a JSON object with \"RGBPoints\"";
    return false;
  }
  auto numbers = [&](const char* key, size_t stride, std::vector<double>& out)
  {
    const auto it = doc.find(key);
    if (it == doc.end())
    {
      return true;
    }
    if (!it->is_array() || it->empty() || it->size() % stride != 0)
    {
      error = what + ": \"" + key + "\" must be a non-empty list of " + std::to_string(stride) +
        "-tuples of numbers";
      return false;
    }
    for (const auto& v : *it)
    {
      if (!v.is_number() || !std::isfinite(v.get<double>()))
      {
        error = what + ": \"" + key + "\" holds a value that is not a finite number";
        return false;
      }
      out.push_back(v.get<double>());
    }
    return true;
  };
  std::vector<double> rgb, points;
  if (!numbers("RGBPoints", 4, rgb) || !numbers("Points", 4, points))
  {
    return false;
  }
  if (rgb.empty())
  {
    error = what + ": no \"RGBPoints\"";
    return false;
  }
  vtkNew<vtkColorTransferFunction> color;
  const std::string space = doc.value("ColorSpace", std::string("RGB"));
  if (space == "HSV")
  {
    color->SetColorSpaceToHSV();
  }
  else if (space == "Lab" || space == "CIELAB")
  {
    color->SetColorSpaceToLab();
  }
  else if (space == "Diverging")
  {
    color->SetColorSpaceToDiverging();
  }
  else if (space == "RGB")
  {
    color->SetColorSpaceToRGB();
  }
  else
  {
    error = what + ": unknown \"ColorSpace\" '" + space + "' (RGB, HSV, Lab, Diverging)";
    return false;
  }
  for (size_t i = 0; i < rgb.size(); i += 4)
  {
    for (int c = 1; c < 4; ++c)
    {
      if (rgb[i + c] < 0.0 || rgb[i + c] > 1.0)
      {
        error = what + ": RGBPoints colour " + std::to_string(rgb[i + c]) + " is outside [0,1]";
        return false;
      }
    }
    color->AddRGBPoint(rgb[i], rgb[i + 1], rgb[i + 2], rgb[i + 3]);
  }
  property->SetColor(component, color);
  if (points.empty())
  {
    double range[2];
    color->GetRange(range);
    if (!(range[0] < range[1]))
    {
      range[1] = range[0] + 1.0;
    }
    vtkNew<vtkColorTransferFunction> keep;
    keep->DeepCopy(color);
    SetDefaultTransferFunction(property, range, component);
    property->SetColor(component, keep); // the file's colours, the default opacity ramp
    return true;
  }
  vtkNew<vtkPiecewiseFunction> opacity;
  for (size_t i = 0; i < points.size(); i += 4)
  {
    const double y = points[i + 1], mid = points[i + 2], sharp = points[i + 3];
    if (y < 0.0 || y > 1.0 || mid < 0.0 || mid > 1.0 || sharp < 0.0 || sharp > 1.0)
    {
      error = what + ": opacity point " + std::to_string(i / 4) +
        " needs opacity, midpoint and sharpness in [0,1]";
      return false;
    }
    opacity->AddPoint(points[i], y, mid, sharp);
  }
  property->SetScalarOpacity(component, opacity);
  return true;
}
}
