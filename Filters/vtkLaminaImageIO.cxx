#include "vtkLaminaImageIO.h"

#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

vtkStandardNewMacro(vtkLaminaImageIO);

namespace
{
std::string Extension(const std::string& path)
{
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos)
  {
    return std::string();
  }
  std::string ext = path.substr(dot + 1);
  std::transform(
    ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}
}

//------------------------------------------------------------------------------
void vtkLaminaImageIO::Fail(const std::string& message)
{
  this->LastErrorMessage = message;
  vtkErrorMacro(<< message);
}

//------------------------------------------------------------------------------
bool vtkLaminaImageIO::WriteImage(vtkImageData* image, const char* path)
{
  this->LastErrorMessage.clear();
  if (!path || !*path)
  {
    this->Fail("WriteImage: no file name given");
    return false;
  }
  const std::string file(path);
  vtkDataArray* scalars = image ? image->GetPointData()->GetScalars() : nullptr;
  int dims[3] = { 0, 0, 0 };
  if (image)
  {
    image->GetDimensions(dims);
  }
  if (!scalars || dims[0] < 1 || dims[1] < 1 || dims[2] != 1)
  {
    this->Fail("WriteImage '" + file + "': the image must be W x H x 1 with point scalars");
    return false;
  }
  const int nc = scalars->GetNumberOfComponents();
  if (nc < 1 || nc > 4)
  {
    this->Fail(
      "WriteImage '" + file + "': " + std::to_string(nc) + " components; 1 to 4 are supported");
    return false;
  }
  const std::string ext = Extension(file);
  const bool eightBit = ext == "png" || ext == "jpg" || ext == "jpeg";
  const bool isChar = scalars->GetDataType() == VTK_UNSIGNED_CHAR;

  auto out = OIIO::ImageOutput::create(file);
  if (!out)
  {
    this->Fail("WriteImage '" + file + "': no image format for extension '" + ext +
      "' (use .png, .exr, .tif)");
    return false;
  }
  const int w = dims[0], h = dims[1];
  // 8-bit files hold what a viewer shows: premultiplied RGB is the image over black, and an
  // 8-bit alpha channel would be read as straight (unassociated) alpha, so it is left out.
  const int fileChannels = (eightBit && nc == 4) ? 3 : nc;
  OIIO::ImageSpec spec(
    w, h, fileChannels, eightBit || isChar ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  if (fileChannels == 4)
  {
    spec.alpha_channel = 3;
  }
  // Pixels flipped to upright rows; 8-bit targets get values in [0,1] rounded to 1/255.
  std::vector<float> fpix;
  std::vector<unsigned char> cpix;
  const size_t n = static_cast<size_t>(w) * h * fileChannels;
  if (spec.format == OIIO::TypeDesc::UINT8)
  {
    cpix.resize(n);
  }
  else
  {
    fpix.resize(n);
  }
  for (int y = 0; y < h; ++y)
  {
    const int fy = h - 1 - y;
    for (int x = 0; x < w; ++x)
    {
      const vtkIdType src = static_cast<vtkIdType>(y) * w + x;
      const size_t dst = (static_cast<size_t>(fy) * w + x) * fileChannels;
      for (int c = 0; c < fileChannels; ++c)
      {
        const double v = scalars->GetComponent(src, c);
        if (!cpix.empty())
        {
          const double scaled = isChar ? v : std::round(std::min(1.0, std::max(0.0, v)) * 255.0);
          cpix[dst + c] = static_cast<unsigned char>(std::isfinite(scaled) ? scaled : 0.0);
        }
        else
        {
          fpix[dst + c] = static_cast<float>(v);
        }
      }
    }
  }
  // Written beside the target and renamed over it once complete and readable, so a failed
  // write (a full disk: some of OpenImageIO's writers report success anyway) never leaves a
  // broken file or silently loses the image.
  const std::string tmp = file + ".tmp" + std::to_string(::getpid()) + "." + ext;
  bool ok = out->open(tmp, spec) &&
    out->write_image(cpix.empty() ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8,
      cpix.empty() ? static_cast<const void*>(fpix.data())
                   : static_cast<const void*>(cpix.data())) &&
    out->close();
  std::string why = ok ? std::string() : out->geterror();
  if (ok)
  {
    auto check = OIIO::ImageInput::open(tmp);
    ok = check && check->spec().width == w && check->spec().height == h &&
      check->spec().nchannels == fileChannels;
    if (!ok)
    {
      why = "the written file does not read back (disk full?)";
    }
  }
  if (ok && std::rename(tmp.c_str(), file.c_str()) != 0)
  {
    ok = false;
    why = std::string("cannot move it into place: ") + std::strerror(errno);
  }
  if (!ok)
  {
    std::remove(tmp.c_str());
    this->Fail("WriteImage '" + file + "': " + (why.empty() ? "write failed" : why));
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkLaminaImageIO::ReadImageInto(const char* path, vtkImageData* image)
{
  if (!image)
  {
    this->Fail("ReadImageInto needs an image to read into");
    return false;
  }
  vtkSmartPointer<vtkImageData> read = this->ReadImage(path);
  if (!read)
  {
    return false;
  }
  image->ShallowCopy(read);
  return true;
}

vtkSmartPointer<vtkImageData> vtkLaminaImageIO::ReadImage(const char* path)
{
  this->LastErrorMessage.clear();
  const std::string file(path ? path : "");
  // Only regular files: a device such as /dev/zero would make a reader read forever.
  struct stat info;
  if (::stat(file.c_str(), &info) != 0 || !S_ISREG(info.st_mode))
  {
    this->Fail("ReadImage '" + file + "': no such regular file");
    return nullptr;
  }
  auto in = OIIO::ImageInput::open(file);
  if (!in)
  {
    const std::string why = OIIO::geterror();
    this->Fail("ReadImage '" + file + "': " + (why.empty() ? "cannot open" : why));
    return nullptr;
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  if (w < 1 || h < 1 || nc < 1 || nc > 4 || spec.depth > 1)
  {
    this->Fail("ReadImage '" + file + "': unsupported shape " + std::to_string(w) + "x" +
      std::to_string(h) + " with " + std::to_string(nc) + " channels");
    return nullptr;
  }
  std::vector<float> pix(static_cast<size_t>(w) * h * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, pix.data()))
  {
    this->Fail("ReadImage '" + file + "': " + in->geterror());
    return nullptr;
  }
  in->close();

  vtkNew<vtkFloatArray> array;
  array->SetName("Pixels");
  array->SetNumberOfComponents(nc);
  array->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  float* dst = array->GetPointer(0);
  for (int y = 0; y < h; ++y)
  {
    std::copy_n(pix.data() + static_cast<size_t>(h - 1 - y) * w * nc, static_cast<size_t>(w) * nc,
      dst + static_cast<size_t>(y) * w * nc);
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(w, h, 1);
  image->GetPointData()->SetScalars(array);
  return image;
}

//------------------------------------------------------------------------------
void vtkLaminaImageIO::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "LastErrorMessage: " << this->LastErrorMessage << "\n";
}
