#include "LaminaScene.h"

#include "vtkAlgorithm.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDataSetReader.h"
#include "vtkImageData.h"
#include "vtkMetaImageReader.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkNrrdReader.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRTAnalyticSource.h"
#include "vtkStringOutputWindow.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLImageDataReader.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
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

std::string FirstLine(const std::string& text)
{
  // VTK messages look like "ERROR: In file, line N\nclass (0x..): message"; keep the message.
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
    if (best.empty() && !line.empty())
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
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (!scalars && image->GetPointData()->GetNumberOfArrays() > 0)
  {
    scalars = image->GetPointData()->GetArray(0);
    if (scalars)
    {
      image->GetPointData()->SetScalars(scalars);
    }
  }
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
  vtkDataArray* cells = image->GetCellData()->GetScalars();
  if (!cells && image->GetCellData()->GetNumberOfArrays() > 0)
  {
    cells = image->GetCellData()->GetArray(0);
    if (cells)
    {
      image->GetCellData()->SetScalars(cells);
    }
  }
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
vtkSmartPointer<vtkImageData> ReadVolume(const std::string& path, std::string& error)
{
  const std::string what = "input '" + path + "'";
  if (!std::ifstream(path, std::ios::binary).good())
  {
    error = what + ": no such file, or it cannot be read";
    return nullptr;
  }
  vtkSmartPointer<vtkAlgorithm> reader;
  if (EndsWith(path, ".vti"))
  {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (EndsWith(path, ".mha") || EndsWith(path, ".mhd"))
  {
    // VTK 9.1's MetaIO copies every header key into a 255-character buffer without a bound, and
    // overflows it on a longer key (found by the fuzz harness): keys (the text before each '=',
    // across line ends) must be short. The header ends with the ElementDataFile line.
    {
      std::ifstream file(path, std::ios::binary);
      std::string head(65536, '\0');
      file.read(&head[0], static_cast<std::streamsize>(head.size()));
      head.resize(static_cast<size_t>(file.gcount()));
      bool inKey = true;
      std::string key;
      for (char c : head)
      {
        if (inKey && c == '=')
        {
          inKey = false;
          const size_t a = key.find_first_not_of(" \t\r\n"), b = key.find_last_not_of(" \t\r\n");
          if (a != std::string::npos && key.substr(a, b - a + 1) == "ElementDataFile")
          {
            break; // the data (or its file name) follows
          }
        }
        else if (inKey)
        {
          key += c;
          if (key.size() > 200)
          {
            error = what + ": not a MetaImage file (a header key is longer than 200 characters)";
            return nullptr;
          }
        }
        else if (c == '\n')
        {
          inKey = true;
          key.clear();
        }
      }
    }
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (EndsWith(path, ".nii") || EndsWith(path, ".nii.gz"))
  {
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
    if (!r->CanReadFile(path.c_str()))
    {
      error = what + ": not a NIfTI file (bad header)";
      return nullptr;
    }
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (EndsWith(path, ".nrrd") || EndsWith(path, ".nhdr"))
  {
    auto r = vtkSmartPointer<vtkNrrdReader>::New();
    if (!r->CanReadFile(path.c_str()))
    {
      error = what + ": not a NRRD file (bad header)";
      return nullptr;
    }
    // VTK 9.1's vtkNrrdReader loops forever unless every getline() of its header loop can end:
    // the header it parses (the file's first 4 MB up to the first NUL byte, cut after the first
    // blank line, "\n\n" or "\n\r\n") must end with a line end, or its last line repeats
    // forever (found by the fuzz harness: a NUL in the first line; a header ending without one).
    {
      std::ifstream file(path, std::ios::binary);
      std::string head(0x400000 - 1, '\0');
      file.read(&head[0], static_cast<std::streamsize>(head.size()));
      head.resize(static_cast<size_t>(file.gcount()));
      head.resize(std::min(head.size(), head.find('\0')));
      for (size_t at = head.find('\n', 1); at != std::string::npos; at = head.find('\n', at + 1))
      {
        if (head.compare(at, 2, "\n\n") == 0 || head.compare(at, 3, "\n\r\n") == 0)
        {
          head.resize(at + (head[at + 1] == '\n' ? 2 : 3));
          break;
        }
      }
      if (head.empty() || head.back() != '\n')
      {
        error = what + ": not a NRRD file (the header has no end)";
        return nullptr;
      }
      // The fields VTK's reader needs and does not check (without them it reads from no file:
      // found by the fuzz harness): a dimension of 1 to 4, that many positive sizes, a type and
      // an encoding; data in the file itself (a detached "data file" is not read here).
      std::map<std::string, std::string> fields;
      std::istringstream lines(head);
      std::string line;
      std::getline(lines, line); // the magic line
      while (std::getline(lines, line))
      {
        if (!line.empty() && line.back() == '\r')
        {
          line.pop_back();
        }
        const size_t colon = line.find(": ");
        if (!line.empty() && line[0] != '#' && colon != std::string::npos)
        {
          fields[line.substr(0, colon)] = line.substr(colon + 2);
        }
      }
      const int dimension = std::atoi(fields["dimension"].c_str());
      std::istringstream sizeList(fields["sizes"]);
      int sizes = 0;
      bool positive = true;
      for (long long n = 0; sizeList >> n;)
      {
        positive = positive && n > 0;
        ++sizes;
      }
      if (dimension < 1 || dimension > 4 || sizes != dimension || !positive ||
        fields["type"].empty() || fields["encoding"].empty())
      {
        error = what + ": not a NRRD file lamina-render reads (it needs a dimension of 1 to 4, " +
          "as many positive sizes, a type and an encoding)";
        return nullptr;
      }
      // A detached data file must be one file that exists (VTK's reader reads a missing one
      // from no stream); its lists and patterns are not read here.
      const std::string dataFile =
        fields.count("data file") ? fields["data file"] : fields["datafile"];
      if (!dataFile.empty())
      {
        const size_t slash = path.find_last_of('/');
        const std::string full = dataFile[0] == '/' || slash == std::string::npos
          ? dataFile
          : path.substr(0, slash + 1) + dataFile;
        if (dataFile.find(' ') != std::string::npos || dataFile.rfind("LIST", 0) == 0)
        {
          error = what + ": a NRRD data file list or pattern is not read (one data file only)";
          return nullptr;
        }
        if (!std::ifstream(full).good())
        {
          error = what + ": its NRRD data file '" + full + "' cannot be read";
          return nullptr;
        }
      }
    }
    r->SetFileName(path.c_str());
    reader = r;
  }
  else if (EndsWith(path, ".vtk"))
  {
    auto r = vtkSmartPointer<vtkDataSetReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  else
  {
    error =
      what + ": unknown volume format (expected .vti .mha .mhd .nii .nii.gz .nrrd .nhdr .vtk)";
    return nullptr;
  }

  std::string messages;
  vtkSmartPointer<vtkImageData> image;
  {
    CaptureOutput capture;
    reader->Update();
    messages = capture.Text();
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
  if (messages.find("ERROR") != std::string::npos)
  {
    error = what + ": the file is corrupt or truncated: " + FirstLine(messages);
    return nullptr;
  }
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->ShallowCopy(image);
  if (!ValidateVolume(copy, what, error))
  {
    return nullptr;
  }
  return copy;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkImageData> MakeDefaultVolume()
{
  vtkNew<vtkRTAnalyticSource> wavelet;
  wavelet->SetWholeExtent(-31, 32, -31, 32, -31, 32);
  wavelet->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->ShallowCopy(wavelet->GetOutput());
  return image;
}

//------------------------------------------------------------------------------
void SetDefaultTransferFunction(vtkVolumeProperty* property, const double range[2])
{
  const double r0 = range[0], r1 = range[1], w = r1 - r0;
  vtkNew<vtkColorTransferFunction> color;
  color->SetColorSpaceToDiverging();
  color->AddRGBPoint(r0, 0.231, 0.298, 0.753);
  color->AddRGBPoint(r0 + 0.5 * w, 0.865, 0.865, 0.865);
  color->AddRGBPoint(r1, 0.706, 0.016, 0.150);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(r0, 0.0);
  opacity->AddPoint(r0 + 0.35 * w, 0.0);
  opacity->AddPoint(r1, 0.25);
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
}

//------------------------------------------------------------------------------
bool ReadParaViewColorMap(const std::string& path, vtkVolumeProperty* property, std::string& error)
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
    doc = doc[0];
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
  property->SetColor(color);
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
    SetDefaultTransferFunction(property, range);
    property->SetColor(keep); // the file's colours, the default opacity ramp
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
  property->SetScalarOpacity(opacity);
  return true;
}
}
