// Unit tests of vtkLaminaImageIO (PNG / EXR / TIFF through OpenImageIO) and vtkLaminaImageCompare
// (max abs error, RMSE, PSNR). Files go to LAMINA_TEST_OUTPUT. Every expectation is exact or a
// closed form computed here; each tolerance says what it absorbs.
#include "vtkLaminaImageCompare.h"
#include "vtkLaminaImageIO.h"

#include "LaminaTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"

// The test target links the module, not OpenImageIO itself (the module links it privately), so
// reading files with OpenImageIO directly is compiled only where the build defines
// LAMINA_TEST_WITH_OIIO and links OpenImageIO into this test. Without it, the file layout is
// checked on files parsed here by hand: the PNG header (IHDR) and binary PPM pixels.
#ifdef LAMINA_TEST_WITH_OIIO
#include <OpenImageIO/imageio.h>
#endif

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace
{
// OpenImageIO turns an 8-bit value k into a float by its own arithmetic (k·(1/255) or k/255):
// the result may differ from the double k/255 by the float rounding, ≤ 2^-24 ≈ 6e-8.
constexpr double kByteToFloat = 1e-7;

template <class ArrayT>
vtkSmartPointer<vtkImageData> MakeImage(
  int w, int h, int nc, const std::function<double(int, int, int)>& value)
{
  vtkNew<ArrayT> a;
  a->SetNumberOfComponents(nc);
  a->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      for (int c = 0; c < nc; ++c)
      {
        a->SetComponent(static_cast<vtkIdType>(y) * w + x, c, value(x, y, c));
      }
    }
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(w, h, 1);
  image->GetPointData()->SetScalars(a);
  return image;
}

// Distinct values for every pixel and channel of a w×h×4 float image, scattered (not monotone)
// over [-0.25, 1.25], plus a few that only a float format keeps: large, tiny, negative, 0.5.
double FloatPattern(int w, int h, int x, int y, int c)
{
  const int n = w * h * 4;
  const int index = ((y * w + x) * 4 + c);
  if (index == 0)
  {
    return 1.0e6;
  }
  if (index == 1)
  {
    return -3.5e3;
  }
  if (index == 2)
  {
    return 1.0e-20;
  }
  if (index == 3)
  {
    return 0.5; // 127.5 in 8 bits: std::round gives 128
  }
  const long scattered = (static_cast<long>(index) * 7919) % n; // 7919 is prime: a bijection
  return static_cast<float>(-0.25 + 1.5 * scattered / (n - 1.0));
}

// Where the files go: lamina_test::OutputPath under ctest (LAMINA_TEST_OUTPUT). Run by hand
// without it, a folder under the system's temporary directory rather than the working directory
// (which may be a source tree).
std::string Out(const std::string& name)
{
  const char* dir = std::getenv("LAMINA_TEST_OUTPUT");
  if (dir && *dir)
  {
    return lamina_test::OutputPath(name);
  }
  const fs::path folder = fs::temp_directory_path() / "lamina-TestImageIO";
  fs::create_directories(folder);
  return (folder / name).string();
}

bool Exists(const std::string& path)
{
  std::error_code ec;
  return fs::exists(fs::symlink_status(path, ec));
}

void Remove(const std::string& path)
{
  std::error_code ec;
  fs::remove(path, ec);
}

int Dim(vtkImageData* image, int i)
{
  int d[3];
  image->GetDimensions(d);
  return d[i];
}

using lamina_test::ErrorObserver;

std::vector<unsigned char> ReadBytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::vector<unsigned char>(
    (std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The PNG header as stored: width, height, bit depth, colour type (0 gray, 2 RGB, 4 gray+alpha,
// 6 RGBA). IHDR is always the first chunk, uncompressed, at byte 8.
struct PNGHeader
{
  bool Valid = false;
  unsigned Width = 0, Height = 0;
  int BitDepth = 0, ColorType = -1;
};
PNGHeader ReadPNGHeader(const std::string& path)
{
  const std::vector<unsigned char> b = ReadBytes(path);
  PNGHeader h;
  static const unsigned char signature[8] = { 137, 80, 78, 71, 13, 10, 26, 10 };
  if (b.size() < 33 || !std::equal(signature, signature + 8, b.begin()) ||
    std::string(b.begin() + 12, b.begin() + 16) != "IHDR")
  {
    return h;
  }
  auto be32 = [&](size_t i)
  {
    return (unsigned(b[i]) << 24) | (unsigned(b[i + 1]) << 16) | (unsigned(b[i + 2]) << 8) |
      b[i + 3];
  };
  h.Valid = true;
  h.Width = be32(16);
  h.Height = be32(20);
  h.BitDepth = b[24];
  h.ColorType = b[25];
  return h;
}

// A binary PPM (P6) / PGM (P5) as stored: its header, then rows from the top of the picture.
bool ReadPNM(const std::string& path, int& w, int& h, int& nc, std::vector<unsigned char>& pixels)
{
  const std::vector<unsigned char> b = ReadBytes(path);
  size_t i = 0;
  auto token = [&]()
  {
    std::string t;
    while (i < b.size())
    {
      if (b[i] == '#')
      {
        while (i < b.size() && b[i] != '\n')
        {
          ++i;
        }
      }
      else if (std::isspace(b[i]))
      {
        if (!t.empty())
        {
          break;
        }
        ++i;
      }
      else
      {
        t += static_cast<char>(b[i++]);
      }
    }
    return t;
  };
  const std::string magic = token();
  if (magic != "P6" && magic != "P5")
  {
    return false;
  }
  nc = magic == "P6" ? 3 : 1;
  w = std::stoi(token());
  h = std::stoi(token());
  const int maxval = std::stoi(token());
  ++i; // the single whitespace after maxval
  const size_t n = static_cast<size_t>(w) * h * nc;
  if (maxval != 255 || b.size() < i + n)
  {
    return false;
  }
  pixels.assign(b.begin() + i, b.begin() + i + n);
  return true;
}

#ifdef LAMINA_TEST_WITH_OIIO
// Reads a file with OpenImageIO directly, as stored (file row 0 first, i.e. the top row).
bool ReadRaw(const std::string& path, OIIO::TypeDesc type, void* data, OIIO::ImageSpec& spec)
{
  auto in = OIIO::ImageInput::open(path);
  if (!in)
  {
    return false;
  }
  spec = in->spec();
  if (data && !in->read_image(0, 0, 0, spec.nchannels, type, data))
  {
    return false;
  }
  return in->close();
}
#endif

// The float round trips: a 37 x 23 RGBA image of FloatPattern (its scalars `src`) and the
// reader/writer.
class FloatImageIO : public ::testing::Test
{
protected:
  const int w = 37, h = 23;
  vtkSmartPointer<vtkImageData> image = MakeImage<vtkFloatArray>(
    w, h, 4, [&](int x, int y, int c) { return FloatPattern(w, h, x, y, c); });
  vtkDataArray* src = image->GetPointData()->GetScalars();
  vtkNew<vtkLaminaImageIO> io;
};
} // namespace

//------------------------------------------------------------------------------
// 1. Round trips.
TEST_F(FloatImageIO, FloatRoundTripExactThroughEXRAndTIFF)
{
  for (const char* name :
    { "TestImageIO_rgba.exr", "TestImageIO_rgba.tif", "TestImageIO_rgba.tiff" })
  {
    SCOPED_TRACE(name);
    const std::string path = Out(name);
    Remove(path);
    ASSERT_TRUE(io->WriteImage(image, path.c_str())) << io->GetLastErrorMessage();
    EXPECT_STREQ(io->GetLastErrorMessage(), "");
    auto back = io->ReadImage(path.c_str());
    ASSERT_NE(back, nullptr) << io->GetLastErrorMessage();
    EXPECT_STREQ(io->GetLastErrorMessage(), "");
    EXPECT_EQ(Dim(back, 0), w);
    EXPECT_EQ(Dim(back, 1), h);
    EXPECT_EQ(Dim(back, 2), 1);
    vtkDataArray* dst = back->GetPointData()->GetScalars();
    ASSERT_EQ(dst->GetNumberOfComponents(), 4);
    ASSERT_EQ(dst->GetDataType(), VTK_FLOAT);
    int mismatches = 0;
    for (vtkIdType i = 0; i < src->GetNumberOfTuples(); ++i)
    {
      for (int c = 0; c < 4; ++c)
      {
        // Exactly: 32-bit float in, 32-bit float out, premultiplied alpha kept as stored.
        if (dst->GetComponent(i, c) != src->GetComponent(i, c) && mismatches++ < 5)
        {
          ADD_FAILURE() << "pixel " << i % w << "," << i / w << " channel " << c << ": wrote "
                        << src->GetComponent(i, c) << ", read " << dst->GetComponent(i, c);
        }
      }
    }
    EXPECT_EQ(mismatches, 0);

#ifdef LAMINA_TEST_WITH_OIIO
    // The file itself is upright, RGBA, float: file row 0 is VTK row h − 1.
    OIIO::ImageSpec spec;
    std::vector<float> raw(static_cast<size_t>(w) * h * 4);
    ASSERT_TRUE(ReadRaw(path, OIIO::TypeDesc::FLOAT, raw.data(), spec)) << OIIO::geterror();
    EXPECT_EQ(spec.nchannels, 4);
    EXPECT_EQ(spec.format, OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(spec.alpha_channel, 3);
    for (int fy : { 0, h - 1 })
    {
      const int y = h - 1 - fy;
      for (int x : { 0, w - 1 })
      {
        for (int c = 0; c < 4; ++c)
        {
          EXPECT_EQ(raw[(static_cast<size_t>(fy) * w + x) * 4 + c],
            static_cast<float>(FloatPattern(w, h, x, y, c)));
        }
      }
    }
#endif
  }
}

TEST_F(FloatImageIO, FloatToPNGIsRGBRoundedTo8Bits)
{
  const std::string path = Out("TestImageIO_rgba.png");
  Remove(path);
  ASSERT_TRUE(io->WriteImage(image, path.c_str())) << io->GetLastErrorMessage();
  auto back = io->ReadImage(path.c_str());
  ASSERT_NE(back, nullptr) << io->GetLastErrorMessage();
  EXPECT_EQ(Dim(back, 0), w);
  EXPECT_EQ(Dim(back, 1), h);
  vtkDataArray* dst = back->GetPointData()->GetScalars();
  ASSERT_EQ(dst->GetNumberOfComponents(), 3); // RGB only: the premultiplied image over black
  int mismatches = 0;
  for (vtkIdType i = 0; i < src->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      const double v = src->GetComponent(i, c);
      const double k = std::round(std::min(1.0, std::max(0.0, v)) * 255.0);
      const double got = dst->GetComponent(i, c);
      if ((std::round(got * 255.0) != k || std::fabs(got - k / 255.0) > kByteToFloat) &&
        mismatches++ < 5)
      {
        ADD_FAILURE() << "pixel " << i % w << "," << i / w << " channel " << c << ": wrote " << v
                      << ", expected " << k << "/255, read " << got;
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(std::round(dst->GetComponent(0, 0) * 255.0), 255.0); // 1e6 clamped to 1
  EXPECT_EQ(dst->GetComponent(0, 1), 0.0);                       // -3500 clamped to 0
  EXPECT_EQ(dst->GetComponent(0, 2), 0.0);                       // 1e-20 rounds to 0
  // The file: 8-bit RGB (colour type 2, no alpha channel), W × H as given.
  const PNGHeader header = ReadPNGHeader(path);
  ASSERT_TRUE(header.Valid);
  EXPECT_EQ(header.Width, static_cast<unsigned>(w));
  EXPECT_EQ(header.Height, static_cast<unsigned>(h));
  EXPECT_EQ(header.BitDepth, 8);
  EXPECT_EQ(header.ColorType, 2);
}

TEST(ImageIO, UnsignedCharThroughPNGExactlyAndUpright)
{
  const int w = 37, h = 23;
  // Distinct in each channel along its axis, and asymmetric: R encodes x, G encodes the VTK row.
  auto rgb = MakeImage<vtkUnsignedCharArray>(w, h, 3,
    [](int x, int y, int c)
    { return c == 0 ? 6 * x : (c == 1 ? 11 * y : (x * 7 + y * 13) % 256); });
  auto gray =
    MakeImage<vtkUnsignedCharArray>(w, h, 1, [&](int x, int y, int) { return (y * w + x) % 256; });
  vtkNew<vtkLaminaImageIO> io;
  for (auto* image : { rgb.Get(), gray.Get() })
  {
    vtkDataArray* src = image->GetPointData()->GetScalars();
    const int nc = src->GetNumberOfComponents();
    SCOPED_TRACE(std::to_string(nc) + " channels");
    const std::string path = Out("TestImageIO_uchar" + std::to_string(nc) + ".png");
    Remove(path);
    ASSERT_TRUE(io->WriteImage(image, path.c_str())) << io->GetLastErrorMessage();

    // Through vtkLaminaImageIO: exactly k/255, VTK rows as written.
    auto back = io->ReadImage(path.c_str());
    ASSERT_NE(back, nullptr) << io->GetLastErrorMessage();
    vtkDataArray* dst = back->GetPointData()->GetScalars();
    ASSERT_EQ(dst->GetNumberOfComponents(), nc);
    int mismatches = 0;
    for (vtkIdType i = 0; i < src->GetNumberOfTuples(); ++i)
    {
      for (int c = 0; c < nc; ++c)
      {
        const double k = src->GetComponent(i, c);
        const double got = dst->GetComponent(i, c);
        if ((std::round(got * 255.0) != k || std::fabs(got - k / 255.0) > kByteToFloat) &&
          mismatches++ < 5)
        {
          ADD_FAILURE() << "pixel " << i % w << "," << i / w << " channel " << c << ": wrote " << k
                        << ", read " << got * 255.0 << "/255";
        }
      }
    }
    EXPECT_EQ(mismatches, 0);

    // The PNG header as stored: 8-bit gray (colour type 0) or RGB (2), W × H.
    const PNGHeader header = ReadPNGHeader(path);
    ASSERT_TRUE(header.Valid);
    EXPECT_EQ(header.Width, static_cast<unsigned>(w));
    EXPECT_EQ(header.Height, static_cast<unsigned>(h));
    EXPECT_EQ(header.BitDepth, 8);
    EXPECT_EQ(header.ColorType, nc == 3 ? 2 : 0);

    // Upright files: file row fy (from the top) holds VTK row h − 1 − fy.
    auto expectUpright = [&](const std::vector<unsigned char>& raw, const char* what)
    {
      int wrong = 0;
      for (int fy = 0; fy < h; ++fy)
      {
        for (int x = 0; x < w; ++x)
        {
          for (int c = 0; c < nc; ++c)
          {
            const vtkIdType vtkIndex = static_cast<vtkIdType>(h - 1 - fy) * w + x;
            if (raw[(static_cast<size_t>(fy) * w + x) * nc + c] != src->GetComponent(vtkIndex, c) &&
              wrong++ < 5)
            {
              ADD_FAILURE() << what << ": file row " << fy << " x " << x << " channel " << c;
            }
          }
        }
      }
      EXPECT_EQ(wrong, 0) << what;
    };
    // The writer's row order is the same code for every format; a binary PNM, readable here
    // byte for byte, shows it on a real file.
    const std::string pnm = Out(std::string("TestImageIO_uchar") + (nc == 3 ? ".ppm" : ".pgm"));
    ASSERT_TRUE(io->WriteImage(image, pnm.c_str())) << io->GetLastErrorMessage();
    int pw = 0, ph = 0, pc = 0;
    std::vector<unsigned char> raw;
    ASSERT_TRUE(ReadPNM(pnm, pw, ph, pc, raw)) << pnm;
    ASSERT_EQ(pw, w);
    ASSERT_EQ(ph, h);
    ASSERT_EQ(pc, nc);
    expectUpright(raw, "PNM");
    if (nc == 3)
    {
      // Spelled out for the asymmetric RGB image: the top row of the file is VTK's last row.
      EXPECT_EQ(raw[1], 11 * (h - 1));                                   // top-left G
      EXPECT_EQ(raw[(static_cast<size_t>(h - 1) * w) * 3 + 1], 0);       // bottom-left G: row 0
      EXPECT_EQ(raw[(static_cast<size_t>(w) - 1) * 3 + 0], 6 * (w - 1)); // x is not mirrored
    }
#ifdef LAMINA_TEST_WITH_OIIO
    // The PNG itself, decoded by OpenImageIO as stored.
    OIIO::ImageSpec spec;
    std::vector<unsigned char> png(static_cast<size_t>(w) * h * nc);
    ASSERT_TRUE(ReadRaw(path, OIIO::TypeDesc::UINT8, png.data(), spec)) << OIIO::geterror();
    ASSERT_EQ(spec.width, w);
    ASSERT_EQ(spec.height, h);
    ASSERT_EQ(spec.nchannels, nc);
    expectUpright(png, "PNG");
#endif
  }
}

//------------------------------------------------------------------------------
// 2. Errors: false / nullptr, a message naming the file, nothing left behind.
TEST(ImageIO, WriteErrorsLeaveNoFile)
{
  auto image =
    MakeImage<vtkFloatArray>(5, 4, 4, [](int x, int y, int c) { return 0.1 * (x + y + c); });
  vtkNew<vtkLaminaImageIO> io;
  ErrorObserver errors(io);

  struct Case
  {
    const char* What;
    std::string Path;
    vtkImageData* Image;
  };
  auto volume = vtkSmartPointer<vtkImageData>::New();
  volume->SetDimensions(3, 3, 3);
  volume->AllocateScalars(VTK_FLOAT, 1);
  auto five = MakeImage<vtkFloatArray>(5, 4, 5, [](int, int, int) { return 0.5; });
  fs::remove_all(Out("TestImageIO_no_such_dir"));
  const std::vector<Case> cases = {
    { "unknown extension", Out("TestImageIO_bad.qqqz"), image },
    { "no extension", Out("TestImageIO_noext"), image },
    { "folder that does not exist", Out("TestImageIO_no_such_dir/x.png"), image },
    { "folder that does not exist (exr)", Out("TestImageIO_no_such_dir/x.exr"), image },
    { "a 3D image", Out("TestImageIO_volume.png"), volume },
    { "five components", Out("TestImageIO_five.exr"), five },
    { "no image", Out("TestImageIO_null.png"), nullptr },
  };
  int expectedErrors = 0;
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.What);
    Remove(c.Path);
    EXPECT_FALSE(io->WriteImage(c.Image, c.Path.c_str()));
    EXPECT_EQ(errors.Count, ++expectedErrors);
    const std::string message = io->GetLastErrorMessage();
    EXPECT_NE(message.find(c.Path), std::string::npos) << message;
    EXPECT_FALSE(Exists(c.Path)) << "a file was left behind";
  }
  EXPECT_FALSE(io->WriteImage(image, nullptr));
  EXPECT_FALSE(io->WriteImage(image, ""));
  EXPECT_STRNE(io->GetLastErrorMessage(), "");

  // A write that fails after the file was opened (the device is full: the path is a link to
  // /dev/full, where every write fails with ENOSPC). Either WriteImage() reports the failure and
  // leaves no file, or it succeeded and the path holds the image (e.g. written elsewhere and
  // renamed over the link) — never "true" with the data lost.
  if (Exists("/dev/full"))
  {
    for (const char* name :
      { "TestImageIO_full.png", "TestImageIO_full.exr", "TestImageIO_full.tif" })
    {
      SCOPED_TRACE(name);
      const std::string path = Out(name);
      Remove(path);
      std::error_code ec;
      fs::create_symlink("/dev/full", path, ec);
      if (ec)
      {
        continue;
      }
      if (io->WriteImage(image, path.c_str()))
      {
        // (Never read the link itself: /dev/full reads as endless zeros.)
        if (!fs::is_regular_file(fs::symlink_status(path)))
        {
          ADD_FAILURE() << "WriteImage returned true, but everything went to the full device: "
                           "the image is lost and no error was reported";
          Remove(path);
          continue;
        }
        vtkNew<vtkLaminaImageIO> reader;
        auto back = reader->ReadImage(path.c_str());
        EXPECT_NE(back, nullptr) << "WriteImage returned true on a full device, and the file "
                                    "does not hold the image: "
                                 << reader->GetLastErrorMessage();
        if (back)
        {
          EXPECT_EQ(Dim(back, 0), 5);
          EXPECT_EQ(Dim(back, 1), 4);
        }
      }
      else
      {
        EXPECT_NE(std::string(io->GetLastErrorMessage()).find(path), std::string::npos)
          << io->GetLastErrorMessage();
        EXPECT_FALSE(Exists(path)) << "a half-written file was left behind";
      }
      Remove(path);
    }
  }

  // A success clears the message.
  const std::string ok = Out("TestImageIO_ok.exr");
  EXPECT_TRUE(io->WriteImage(image, ok.c_str()));
  EXPECT_STREQ(io->GetLastErrorMessage(), "");
}

TEST(ImageIO, ReadErrorsReturnNull)
{
  vtkNew<vtkLaminaImageIO> io;
  ErrorObserver errors(io);
  int expectedErrors = 0;
  auto expectFailure = [&](const std::string& path)
  {
    EXPECT_EQ(io->ReadImage(path.c_str()), nullptr);
    EXPECT_EQ(errors.Count, ++expectedErrors);
    const std::string message = io->GetLastErrorMessage();
    EXPECT_NE(message.find(path), std::string::npos) << message;
  };

  {
    SCOPED_TRACE("missing file");
    const std::string path = Out("TestImageIO_missing.png");
    Remove(path);
    expectFailure(path);
    EXPECT_FALSE(Exists(path));
  }
  {
    SCOPED_TRACE("garbage bytes named .png");
    const std::string path = Out("TestImageIO_garbage.png");
    {
      std::ofstream f(path, std::ios::binary | std::ios::trunc);
      for (int i = 0; i < 4096; ++i)
      {
        f.put(static_cast<char>((i * 37 + 11) & 0xff));
      }
    }
    expectFailure(path);
  }
  {
    SCOPED_TRACE("a PNG cut short");
    const std::string good = Out("TestImageIO_tocut.png");
    auto image = MakeImage<vtkUnsignedCharArray>(
      64, 64, 3, [](int x, int y, int c) { return (x * 97 + y * 31 + c * 53) % 256; });
    ASSERT_TRUE(io->WriteImage(image, good.c_str())) << io->GetLastErrorMessage();
    std::ifstream in(good, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 200u);
    const std::string path = Out("TestImageIO_truncated.png");
    {
      std::ofstream f(path, std::ios::binary | std::ios::trunc);
      f.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    }
    expectFailure(path);
  }
  {
    SCOPED_TRACE("a folder");
    const std::string path = Out("TestImageIO_folder.png");
    fs::create_directories(path);
    expectFailure(path);
  }
  EXPECT_EQ(io->ReadImage(nullptr), nullptr);
  EXPECT_STRNE(io->GetLastErrorMessage(), "");
}

//------------------------------------------------------------------------------
// 3. vtkLaminaImageCompare: closed-form metrics on small hand-made images.
TEST(ImageCompare, ClosedFormMetrics)
{
  // 3×2, one component, dyadic values (exact in float and in every difference):
  //   test − reference = { 0, −1/4, 1/8, 0, 1/2, 0 } in VTK order (x fastest, row 0 first).
  const float t[6] = { 0.5f, 0.25f, 1.0f, 0.0f, 0.75f, 0.125f };
  const float r[6] = { 0.5f, 0.5f, 0.875f, 0.0f, 0.25f, 0.125f };
  auto test = MakeImage<vtkFloatArray>(3, 2, 1, [&](int x, int y, int) { return t[y * 3 + x]; });
  auto ref = MakeImage<vtkFloatArray>(3, 2, 1, [&](int x, int y, int) { return r[y * 3 + x]; });
  vtkNew<vtkLaminaImageCompare> cmp;
  ASSERT_TRUE(cmp->Compare(test, ref));
  const double mse = (0.0625 + 0.015625 + 0.25) / 6.0;
  EXPECT_EQ(cmp->GetMaxAbsError(), 0.5);
  EXPECT_EQ(cmp->GetNumberOfValues(), 6);
  // 1e-15: one rounding of sqrt / log10 of exactly computed dyadic sums.
  EXPECT_NEAR(cmp->GetRMSE(), std::sqrt(mse), 1e-15);
  EXPECT_NEAR(cmp->GetPSNR(), 10.0 * std::log10(1.0 / mse), 1e-13);
  EXPECT_EQ(cmp->GetMaxErrorLocation()[0], 1); // the 0.5 is at x 1, row 1
  EXPECT_EQ(cmp->GetMaxErrorLocation()[1], 1);
  EXPECT_EQ(cmp->GetMaxErrorLocation()[2], 0);
  // Symmetric in its arguments.
  ASSERT_TRUE(cmp->Compare(ref, test));
  EXPECT_EQ(cmp->GetMaxAbsError(), 0.5);
  EXPECT_NEAR(cmp->GetRMSE(), std::sqrt(mse), 1e-15);

  // 2×2 RGBA: the largest difference in channel 2 of pixel (1, 0), alpha differs elsewhere.
  auto a = MakeImage<vtkFloatArray>(2, 2, 4, [](int, int, int) { return 0.5; });
  auto b = MakeImage<vtkFloatArray>(2, 2, 4,
    [](int x, int y, int c)
    {
      if (x == 1 && y == 0 && c == 2)
      {
        return 0.5 - 0.375;
      }
      if (c == 3)
      {
        return 0.5 + 0.0625 * (1 + x + 2 * y); // alpha off by 1/16, 2/16, 3/16, 4/16
      }
      return 0.5;
    });
  ASSERT_TRUE(cmp->Compare(a, b));
  EXPECT_EQ(cmp->GetMaxAbsError(), 0.375);
  EXPECT_EQ(cmp->GetNumberOfValues(), 16);
  EXPECT_EQ(cmp->GetMaxErrorLocation()[0], 1);
  EXPECT_EQ(cmp->GetMaxErrorLocation()[1], 0);
  EXPECT_EQ(cmp->GetMaxErrorLocation()[2], 2);
  const double sumAlpha = (1.0 + 4.0 + 9.0 + 16.0) / 256.0;
  EXPECT_NEAR(cmp->GetRMSE(), std::sqrt((0.140625 + sumAlpha) / 16.0), 1e-15);

  // Alpha only (component range [3, 3]): 4 values, the largest 4/16 at pixel (1, 1).
  ASSERT_TRUE(cmp->Compare(a, b, nullptr, 3, 3));
  EXPECT_EQ(cmp->GetNumberOfValues(), 4);
  EXPECT_EQ(cmp->GetMaxAbsError(), 0.25);
  EXPECT_EQ(cmp->GetMaxErrorLocation()[0], 1);
  EXPECT_EQ(cmp->GetMaxErrorLocation()[1], 1);
  EXPECT_EQ(cmp->GetMaxErrorLocation()[2], 3);
  EXPECT_NEAR(cmp->GetRMSE(), std::sqrt(sumAlpha / 4.0), 1e-15);
  EXPECT_NEAR(cmp->GetPSNR(), 10.0 * std::log10(4.0 / sumAlpha), 1e-13);
  // Colour only ([0, 2]): 12 values, one of them nonzero.
  ASSERT_TRUE(cmp->Compare(a, b, nullptr, 0, 2));
  EXPECT_EQ(cmp->GetNumberOfValues(), 12);
  EXPECT_EQ(cmp->GetMaxAbsError(), 0.375);
  EXPECT_NEAR(cmp->GetRMSE(), std::sqrt(0.140625 / 12.0), 1e-15);

  // A mask: pixel (1, 0) excluded (also a nonzero mask value other than 1 counts).
  auto mask = MakeImage<vtkUnsignedCharArray>(
    2, 2, 1, [](int x, int y, int) { return (x == 1 && y == 0) ? 0 : 7; });
  ASSERT_TRUE(cmp->Compare(a, b, mask));
  EXPECT_EQ(cmp->GetNumberOfValues(), 12);
  EXPECT_EQ(cmp->GetMaxAbsError(), 0.25); // alpha of (1, 1)
  EXPECT_EQ(cmp->GetMaxErrorLocation()[0], 1);
  EXPECT_EQ(cmp->GetMaxErrorLocation()[1], 1);
  EXPECT_EQ(cmp->GetMaxErrorLocation()[2], 3);
  EXPECT_NEAR(cmp->GetRMSE(), std::sqrt((1.0 + 9.0 + 16.0) / 256.0 / 12.0), 1e-15);
}

TEST(ImageCompare, UnsignedCharIsScaledBy255)
{
  // uchar {0, 51, 255, 128} against float {0, 0.2, 1, 0.5}: only 128/255 − 1/2 = 1/510 remains.
  const unsigned char u[4] = { 0, 51, 255, 128 };
  const double f[4] = { 0.0, 0.2, 1.0, 0.5 };
  auto test = MakeImage<vtkUnsignedCharArray>(4, 1, 1, [&](int x, int, int) { return u[x]; });
  auto ref = MakeImage<vtkFloatArray>(4, 1, 1, [&](int x, int, int) { return f[x]; });
  auto refDouble = MakeImage<vtkDoubleArray>(4, 1, 1, [&](int x, int, int) { return f[x]; });
  vtkNew<vtkLaminaImageCompare> cmp;
  for (auto* reference : { ref.Get(), refDouble.Get() })
  {
    ASSERT_TRUE(cmp->Compare(test, reference));
    // 1e-8: 0.2 and 0.5 as float vs 51/255 and 128/255 in double (float rounding ≤ 1.5e-8).
    EXPECT_NEAR(cmp->GetMaxAbsError(), 1.0 / 510.0, 1e-8);
    EXPECT_EQ(cmp->GetMaxErrorLocation()[0], 3);
    EXPECT_NEAR(cmp->GetRMSE(), std::sqrt(1.0 / (510.0 * 510.0) / 4.0), 1e-8);
    EXPECT_NEAR(cmp->GetPSNR(), 10.0 * std::log10(4.0 * 510.0 * 510.0), 1e-4); // ≈ 60.17 dB
  }
  // uchar against uchar: both on the [0, 1] scale, one step is 1/255.
  auto test2 = MakeImage<vtkUnsignedCharArray>(
    4, 1, 1, [&](int x, int, int) { return u[x] + (x == 1 ? 1 : 0); });
  ASSERT_TRUE(cmp->Compare(test, test2));
  EXPECT_NEAR(cmp->GetMaxAbsError(), 1.0 / 255.0, 1e-15); // 1e-15: double division
  EXPECT_EQ(cmp->GetMaxErrorLocation()[0], 1);
}

TEST(ImageCompare, IdenticalAndNonFinite)
{
  auto a = MakeImage<vtkFloatArray>(
    4, 3, 4, [](int x, int y, int c) { return 0.1 * x + 0.2 * y + 0.05 * c; });
  vtkNew<vtkLaminaImageCompare> cmp;
  ASSERT_TRUE(cmp->Compare(a, a));
  EXPECT_EQ(cmp->GetMaxAbsError(), 0.0);
  EXPECT_EQ(cmp->GetRMSE(), 0.0);
  EXPECT_TRUE(std::isinf(cmp->GetPSNR()) && cmp->GetPSNR() > 0.0);

  // NaN in either image, anywhere (also the first value): an infinite error, never a pass.
  for (int where : { 0, 17 })
  {
    for (bool inTest : { true, false })
    {
      SCOPED_TRACE(
        "NaN at value " + std::to_string(where) + (inTest ? " of test" : " of reference"));
      auto b = MakeImage<vtkFloatArray>(
        4, 3, 4, [](int x, int y, int c) { return 0.1 * x + 0.2 * y + 0.05 * c; });
      b->GetPointData()->GetScalars()->SetComponent(where / 4, where % 4, std::nan(""));
      ASSERT_TRUE(inTest ? cmp->Compare(b, a) : cmp->Compare(a, b));
      EXPECT_EQ(cmp->GetMaxAbsError(), std::numeric_limits<double>::infinity());
      EXPECT_EQ(cmp->GetRMSE(), std::numeric_limits<double>::infinity());
      EXPECT_FALSE(cmp->GetPSNR() > 0.0); // −inf: no threshold passes it
      EXPECT_EQ(cmp->GetMaxErrorLocation()[0], (where / 4) % 4);
      EXPECT_EQ(cmp->GetMaxErrorLocation()[1], (where / 4) / 4);
      EXPECT_EQ(cmp->GetMaxErrorLocation()[2], where % 4);
    }
  }
  // +Inf against a finite value: infinite.
  auto inf = MakeImage<vtkFloatArray>(
    4, 3, 4, [](int x, int y, int c) { return 0.1 * x + 0.2 * y + 0.05 * c; });
  inf->GetPointData()->GetScalars()->SetComponent(5, 1, std::numeric_limits<double>::infinity());
  ASSERT_TRUE(cmp->Compare(inf, a));
  EXPECT_EQ(cmp->GetMaxAbsError(), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(cmp->GetPSNR() > 0.0);

  // The same +Inf on both sides: whatever the verdict, the metrics must be numbers and agree
  // with each other (here inf − inf = NaN must not turn into "identical" PSNR with a NaN RMSE).
  for (int where : { 0, 17 })
  {
    SCOPED_TRACE("+Inf on both sides at value " + std::to_string(where));
    auto p = MakeImage<vtkFloatArray>(
      4, 3, 4, [](int x, int y, int c) { return 0.1 * x + 0.2 * y + 0.05 * c; });
    auto q = MakeImage<vtkFloatArray>(
      4, 3, 4, [](int x, int y, int c) { return 0.1 * x + 0.2 * y + 0.05 * c; });
    p->GetPointData()->GetScalars()->SetComponent(
      where / 4, where % 4, std::numeric_limits<double>::infinity());
    q->GetPointData()->GetScalars()->SetComponent(
      where / 4, where % 4, std::numeric_limits<double>::infinity());
    ASSERT_TRUE(cmp->Compare(p, q));
    EXPECT_FALSE(std::isnan(cmp->GetMaxAbsError())) << cmp->GetMaxAbsError();
    EXPECT_FALSE(std::isnan(cmp->GetRMSE())) << cmp->GetRMSE();
    EXPECT_FALSE(std::isnan(cmp->GetPSNR())) << cmp->GetPSNR();
    EXPECT_EQ(std::isinf(cmp->GetPSNR()) && cmp->GetPSNR() > 0.0, cmp->GetRMSE() == 0.0)
      << "PSNR " << cmp->GetPSNR() << " with RMSE " << cmp->GetRMSE();
  }
}

TEST(ImageCompare, InvalidComparisonsFail)
{
  auto img32 = MakeImage<vtkFloatArray>(3, 2, 4, [](int x, int, int) { return 0.25 * x; });
  auto img23 = MakeImage<vtkFloatArray>(2, 3, 4, [](int x, int, int) { return 0.25 * x; });
  auto img32rgb = MakeImage<vtkFloatArray>(3, 2, 3, [](int x, int, int) { return 0.25 * x; });
  auto noScalars = vtkSmartPointer<vtkImageData>::New();
  noScalars->SetDimensions(3, 2, 1);
  auto emptyMask = MakeImage<vtkUnsignedCharArray>(3, 2, 1, [](int, int, int) { return 0; });
  auto transposedMask = MakeImage<vtkUnsignedCharArray>(2, 3, 1, [](int, int, int) { return 1; });
  auto smallMask = MakeImage<vtkUnsignedCharArray>(2, 2, 1, [](int, int, int) { return 1; });

  vtkNew<vtkLaminaImageCompare> cmp;
  ErrorObserver errors(cmp);
  struct Case
  {
    const char* What;
    std::function<bool()> Run;
  };
  const std::vector<Case> cases = {
    { "3x2 against 2x3", [&] { return cmp->Compare(img32, img23); } },
    { "4 against 3 components", [&] { return cmp->Compare(img32, img32rgb); } },
    { "no test image", [&] { return cmp->Compare(nullptr, img32); } },
    { "no reference scalars", [&] { return cmp->Compare(img32, noScalars); } },
    { "empty mask", [&] { return cmp->Compare(img32, img32, emptyMask); } },
    { "mask of another size", [&] { return cmp->Compare(img32, img32, smallMask); } },
    { "mask 2x3 for 3x2 images", [&] { return cmp->Compare(img32, img32, transposedMask); } },
    { "component 4 of 4", [&] { return cmp->Compare(img32, img32, nullptr, 4, 4); } },
    { "first > last component", [&] { return cmp->Compare(img32, img32, nullptr, 2, 1); } },
    { "negative component", [&] { return cmp->Compare(img32, img32, nullptr, -1, 2); } },
  };
  int expected = 0;
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.What);
    EXPECT_FALSE(c.Run());
    EXPECT_EQ(errors.Count, ++expected) << "no error reported";
    expected = errors.Count;
  }
}
