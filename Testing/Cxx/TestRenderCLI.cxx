// lamina-render end to end: every input format through VTK's readers, the stats JSON, and every
// kind of bad input answered with exit code 2 and a message naming the input. Runs the real
// executable (path in LAMINA_RENDER) with the reference mapper, which needs no GL context.
#include "LaminaTestUtilities.h"
#include "vtkLaminaImageIO.h"

#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMetaImageWriter.h"
#include "vtkNIFTIImageWriter.h"
#include "vtkNew.h"
#include "vtkPlaneSource.h"
#include "vtkPointData.h"
#include "vtkStructuredPointsWriter.h"
#include "vtkXMLImageDataWriter.h"
#include "vtkXMLPolyDataWriter.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace
{
using lamina_test::CommandResult;
using lamina_test::RenderCLI;

// A small ramp volume: value = x + 2y + 3z on 12 x 5 x 4 points, spacing (1, 1.5, 2). (12, not
// fewer than 10, along x: vtkNrrdReader takes a fastest axis of 9 or less for components.)
vtkSmartPointer<vtkImageData> MakeRamp()
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(12, 5, 4);
  image->SetSpacing(1.0, 1.5, 2.0);
  vtkNew<vtkFloatArray> s;
  s->SetName("ramp");
  s->SetNumberOfTuples(image->GetNumberOfPoints());
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 12; ++x)
        s->SetValue((z * 5 + y) * 12 + x, static_cast<float>(x + 2 * y + 3 * z));
  image->GetPointData()->SetScalars(s);
  return image;
}

std::string WriteRampVTI(const std::string& name)
{
  const std::string file = lamina_test::OutputPath(name);
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetInputData(MakeRamp());
  w->SetFileName(file.c_str());
  EXPECT_EQ(w->Write(), 1);
  return file;
}

void ExpectBadInput(const std::string& args, const std::string& mustMention)
{
  const CommandResult r = RenderCLI(args);
  EXPECT_EQ(r.Code, 2) << args << "\nstderr: " << r.Err;
  EXPECT_NE(r.Err.find(mustMention), std::string::npos)
    << "the message should name '" << mustMention << "': " << r.Err;
  EXPECT_EQ(r.Err.find("Segmentation"), std::string::npos);
}
}

TEST(RenderCLI, DefaultSceneWithStats)
{
  const std::string png = lamina_test::OutputPath("cli-default-reference.png");
  std::remove(png.c_str());
  const CommandResult r = RenderCLI("--mapper reference --size 96x64 --stats -o " + png);
  ASSERT_EQ(r.Code, 0) << r.Err;
  const auto stats = nlohmann::json::parse(r.Out);
  EXPECT_EQ(stats["mapper"], "reference");
  EXPECT_EQ(stats["input"], "default:wavelet-64");
  EXPECT_EQ(stats["dimensions"], nlohmann::json({ 64, 64, 64 }));
  EXPECT_EQ(stats["image_size"], nlohmann::json({ 96, 64 }));
  EXPECT_EQ(stats["frames"], 1);
  EXPECT_EQ(stats["frame_times_s"].size(), 1u);
  EXPECT_GT(stats["reference_samples"].get<long long>(), 0);
  // The picture: 3 channels (PNG holds RGB over the background), not black.
  vtkNew<vtkLaminaImageIO> io;
  auto image = io->ReadImage(png.c_str());
  ASSERT_NE(image, nullptr);
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(dims[0], 96);
  EXPECT_EQ(dims[1], 64);
  double range[2];
  image->GetPointData()->GetScalars()->GetRange(range, 0);
  EXPECT_GT(range[1], 0.1) << "the default scene rendered black";
}

// --compare against an 8-bit RGB .png (what lamina-render, ParaView or VTK write over a
// background): the picture's colour over the same background, so the same scene compares within
// the PNG's rounding and another background does not.
TEST(RenderCLI, CompareWithRGBPNG)
{
  const std::string png = lamina_test::OutputPath("cli-compare-reference.png");
  const std::string base = "--mapper reference --size 48x40 ";
  ASSERT_EQ(RenderCLI(base + "-o " + png).Code, 0);
  const std::string out = " -o " + lamina_test::OutputPath("cli-compare-test.png");
  const CommandResult same = RenderCLI(base + "--stats --compare " + png + out);
  ASSERT_EQ(same.Code, 0) << same.Err;
  const auto s = nlohmann::json::parse(same.Out)["compare"];
  EXPECT_EQ(s["components"], 3);
  EXPECT_LE(s["max_abs_error"].get<double>(), 0.5 / 255.0 + 1e-6) << "more than the rounding";
  EXPECT_GT(s["max_abs_error"].get<double>(), 0.0) << "the float picture is not the PNG's bytes";
  const CommandResult white = RenderCLI(base + "--stats --background 1,1,1 --compare " + png + out);
  ASSERT_EQ(white.Code, 0) << white.Err;
  EXPECT_GT(nlohmann::json::parse(white.Out)["compare"]["rmse"].get<double>(), 0.5);
}

TEST(RenderCLI, ReadsEveryFormat)
{
  auto ramp = MakeRamp();
  const std::string base = lamina_test::OutputPath("cli-ramp");
  {
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetInputData(ramp);
    w->SetFileName((base + ".vti").c_str());
    ASSERT_EQ(w->Write(), 1);
  }
  {
    vtkNew<vtkMetaImageWriter> w;
    w->SetInputData(ramp);
    w->SetFileName((base + ".mhd").c_str());
    w->SetCompression(false);
    w->Write();
    w->SetFileName((base + ".mha").c_str());
    w->Write();
  }
  {
    vtkNew<vtkNIFTIImageWriter> w;
    w->SetInputData(ramp);
    w->SetFileName((base + ".nii.gz").c_str());
    w->Write();
  }
  {
    vtkNew<vtkStructuredPointsWriter> w;
    w->SetInputData(ramp);
    w->SetFileName((base + ".vtk").c_str());
    w->SetFileTypeToBinary();
    ASSERT_EQ(w->Write(), 1);
  }
  {
    // VTK has no NRRD writer; a detached header with raw little-endian floats is the format.
    std::ofstream raw(base + ".raw", std::ios::binary);
    vtkDataArray* s = ramp->GetPointData()->GetScalars();
    for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
    {
      const float v = static_cast<float>(s->GetTuple1(i));
      raw.write(reinterpret_cast<const char*>(&v), sizeof v);
    }
    std::ofstream nhdr(base + ".nhdr");
    nhdr
      << "NRRD0004\ntype: float\ndimension: 3\nsizes: 12 5 4\nspacings: 1 1.5 2\n"
         "kinds: domain domain domain\nendian: little\nencoding: raw\ndata file: cli-ramp.raw\n\n";
  }
  for (const char* ext : { ".vti", ".mhd", ".mha", ".nii.gz", ".vtk", ".nhdr" })
  {
    const std::string file = base + ext;
    const CommandResult r = RenderCLI("--mapper reference --size 32x32 --stats -o " +
      lamina_test::OutputPath("cli-ramp.exr") + " " + file);
    ASSERT_EQ(r.Code, 0) << file << ": " << r.Err;
    const auto stats = nlohmann::json::parse(r.Out);
    EXPECT_EQ(stats["dimensions"], nlohmann::json({ 12, 5, 4 })) << file;
    EXPECT_DOUBLE_EQ(stats["scalar_range"][0].get<double>(), 0.0) << file;
    EXPECT_DOUBLE_EQ(stats["scalar_range"][1].get<double>(), 11.0 + 8.0 + 9.0) << file;
    // Sample distance = the smallest spacing (1) / slices per voxel (1).
    EXPECT_DOUBLE_EQ(stats["sample_distance"].get<double>(), 1.0) << file;
  }
}

TEST(RenderCLI, RealMRI)
{
  const std::string mri = "/usr/share/mricron/templates/ch2.nii.gz";
  // scripts/setup.sh installs mricron-data: a missing file is a broken set-up, not a skip.
  ASSERT_TRUE(std::ifstream(mri).good()) << mri << " is missing: install mricron-data";
  const CommandResult r = RenderCLI("--mapper reference --size 48x48 --stats --azimuth 30 -o " +
    lamina_test::OutputPath("cli-ch2-reference.png") + " " + mri);
  ASSERT_EQ(r.Code, 0) << r.Err;
  const auto stats = nlohmann::json::parse(r.Out);
  EXPECT_EQ(stats["dimensions"], nlohmann::json({ 181, 217, 181 }));
}

TEST(RenderCLI, ParaViewColorMap)
{
  const std::string tf = lamina_test::OutputPath("cli-tf.json");
  std::ofstream(tf) << R"([{"Name": "test", "ColorSpace": "RGB",
    "RGBPoints": [0, 1, 0, 0, 28, 0, 0, 1],
    "Points": [0, 0, 0.5, 0, 28, 1, 0.5, 0]}])";
  const std::string exr = lamina_test::OutputPath("cli-tf.exr");
  const CommandResult r = RenderCLI("--mapper reference --size 16x16 --parallel -o " + exr +
    " --tf " + tf + " " + WriteRampVTI("cli-tf-ramp.vti"));
  ASSERT_EQ(r.Code, 0) << r.Err;
  vtkNew<vtkLaminaImageIO> io;
  auto image = io->ReadImage(exr.c_str());
  ASSERT_NE(image, nullptr);
  // Premultiplied RGBA: colour never exceeds alpha; green is never in the map.
  vtkDataArray* px = image->GetPointData()->GetScalars();
  ASSERT_EQ(px->GetNumberOfComponents(), 4);
  double maxAlpha = 0.0;
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i)
  {
    const double a = px->GetComponent(i, 3);
    maxAlpha = std::max(maxAlpha, a);
    EXPECT_LE(px->GetComponent(i, 0), a + 1e-6);
    EXPECT_LE(px->GetComponent(i, 2), a + 1e-6);
    EXPECT_NEAR(px->GetComponent(i, 1), 0.0, 1e-6);
  }
  EXPECT_GT(maxAlpha, 0.5);
}

// --region: refused with exit code 2 and the file named when it is missing, of another kind, not
// XML, or not a closed region; VTK's ray casters take none. (The pictures: RenderPeers.)
TEST(RenderCLI, BadRegionExitsWithTwoAndNamesIt)
{
  const std::string png = " -o " + lamina_test::OutputPath("cli-region.png");
  vtkNew<vtkPlaneSource> plane; // an open surface
  plane->Update();
  const std::string open = lamina_test::OutputPath("cli-region-open.vtp");
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(plane->GetOutput());
  writer->SetFileName(open.c_str());
  ASSERT_EQ(writer->Write(), 1);
  const std::string garbage = lamina_test::OutputPath("cli-region-garbage.vtu");
  std::ofstream(garbage) << "not XML\n";
  const std::string base = "--mapper reference --size 8x8" + png + " --region ";
  ExpectBadInput(base + open,
    "--region '" + open +
      "': not a region of interest: The region's "
      "boundary is not closed");
  ExpectBadInput(base + garbage, "--region '" + garbage + "': cannot be read");
  ExpectBadInput(
    base + "/nonexistent/region.vtp", "--region '/nonexistent/region.vtp': cannot open");
  ExpectBadInput(base + "region.stl", "expected a .vtu (tetrahedra) or a .vtp (a closed surface)");
  ExpectBadInput("--mapper gpu-raycast" + png + " --region " + open,
    "--region: VTK's ray casters take no region of interest");
}

TEST(RenderCLI, BadMaskExitsWithTwoAndNamesIt)
{
  const std::string png = " -o " + lamina_test::OutputPath("cli-mask.png");
  vtkNew<vtkImageData> small; // the default volume is 64^3
  small->SetDimensions(10, 10, 10);
  small->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  const std::string vti = lamina_test::OutputPath("cli-mask-small.vti");
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(small);
  writer->SetFileName(vti.c_str());
  ASSERT_EQ(writer->Write(), 1);
  const std::string base = "--mapper reference --size 8x8" + png + " --mask ";
  ExpectBadInput(base + vti,
    "--mask '" + vti +
      "': 10 x 10 x 10 point samples, the volume has 64 x 64 x 64 (a mask has one value per "
      "volume sample)");
  ExpectBadInput(base + "/nonexistent/mask.vti", "/nonexistent/mask.vti");
  ExpectBadInput("--mapper cpu-raycast" + png + " --mask " + vti,
    "--mask: vtkFixedPointVolumeRayCastMapper takes no mask");
}

TEST(RenderCLI, BadComponentsExitWithTwoAndNameThem)
{
  const std::string png = " -o " + lamina_test::OutputPath("cli-components.png");
  vtkNew<vtkImageData> three;
  three->SetDimensions(6, 6, 6);
  three->AllocateScalars(VTK_FLOAT, 3);
  auto* values = static_cast<float*>(three->GetScalarPointer());
  for (int i = 0; i < 6 * 6 * 6 * 3; ++i)
  {
    values[i] = static_cast<float>(i % 7);
  }
  const std::string vti = lamina_test::OutputPath("cli-three-components.vti");
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(three);
  writer->SetFileName(vti.c_str());
  ASSERT_EQ(writer->Write(), 1);
  const std::string base = " --size 8x8" + png + " " + vti;
  ExpectBadInput("--components some" + base, "--components 'some'");
  ExpectBadInput("--mapper reference --components dependent" + base,
    "--components dependent: input '" + vti + "' (3 float components)");
  ExpectBadInput("--mapper slice3d --blend mip" + base, "is drawn in composite blending only");
  ExpectBadInput("--mapper reference --shade" + base,
    "--shade: the reference integrator does not shade multi-component data");
  ExpectBadInput("--mapper slice3d --preintegration" + base, "is not pre-integrated");
}

TEST(RenderCLI, BadInputExitsWithTwoAndNamesIt)
{
  const std::string out = " -o " + lamina_test::OutputPath("cli-bad.png");
  const std::string ref = " --mapper reference --size 8x8";
  ExpectBadInput(ref + out + " /no/such/volume.vti", "/no/such/volume.vti");
  ExpectBadInput(ref + out + " --bogus", "--bogus");
  ExpectBadInput(ref + " --size 0x10" + out, "--size '0x10'");
  ExpectBadInput(ref + " --size -5x5" + out, "--size '-5x5'");
  ExpectBadInput(" --size 10" + out, "--size '10'");
  ExpectBadInput(ref + " --zoom -1" + out, "--zoom");
  ExpectBadInput(ref + " --frames 0" + out, "--frames");
  ExpectBadInput(ref + " --background 1,2" + out, "--background");
  ExpectBadInput(ref + " --mapper warp" + out, "--mapper 'warp'");
  ExpectBadInput(ref + " -o picture.gif", "picture.gif");
  ExpectBadInput(ref + out + " --tf", "--tf");
  ExpectBadInput(ref + out + " --shrink 0", "--shrink '0'");
  ExpectBadInput(ref + out + " --stack-blend 60", "--stack-blend '60'");
  ExpectBadInput(ref + out + " --compare /no/such/reference.exr", "/no/such/reference.exr");
  ExpectBadInput(ref + out + " --shrink 200", "--shrink 200");

  // Corrupt files of each reader's format.
  for (const char* ext : { ".vti", ".mha", ".nii", ".nrrd", ".vtk" })
  {
    const std::string junk = lamina_test::OutputPath(std::string("cli-junk") + ext);
    std::ofstream(junk) << "this is not a volume file\n\x01\x02\x03";
    ExpectBadInput(ref + out + " " + junk, junk);
  }
  // A NRRD header with no end of line (VTK's reader would loop forever on it; the fuzz harness
  // found it): refused, promptly.
  const std::string endless = lamina_test::OutputPath("cli-endless.nrrd");
  std::ofstream(endless, std::ios::binary) << "NRRD0004\x01\x02 no end of line";
  ExpectBadInput(ref + out + " " + endless, "the header has no end");
  // A NUL inside the first line (VTK's reader parses the header only up to it, then repeats that
  // line forever, though a blank line follows in the file; the fuzz harness found it), and a
  // detached header whose last line has no line end: refused. A header with CRLF line ends and a
  // blank line ends is read.
  const std::string nul = lamina_test::OutputPath("cli-nul.nrrd");
  {
    std::ofstream file(nul, std::ios::binary);
    file << "NRRD0004 ";
    file.put('\0');
    file << "x\ntype: float\n\n";
  }
  ExpectBadInput(ref + out + " " + nul, "the header has no end");
  const std::string open = lamina_test::OutputPath("cli-open.nhdr");
  std::ofstream(open, std::ios::binary) << "NRRD0004\ntype: float\ndimension: 3";
  ExpectBadInput(ref + out + " " + open, "the header has no end");
  // A header that ends but names no sizes or type (VTK's reader then reads from no file; the
  // fuzz harness found it), and one naming a detached data file that is missing: refused.
  const std::string bare = lamina_test::OutputPath("cli-bare.nrrd");
  std::ofstream(bare, std::ios::binary) << "NRRD0004\n# nothing else\n\n";
  ExpectBadInput(ref + out + " " + bare, "it needs a dimension");
  const std::string detached = lamina_test::OutputPath("cli-detached.nhdr");
  std::ofstream(detached, std::ios::binary)
    << "NRRD0004\ntype: float\ndimension: 3\nsizes: 12 12 12\nencoding: raw\n"
       "data file: missing.raw\n\n";
  ExpectBadInput(ref + out + " " + detached, "missing.raw' cannot be read");
  const std::string crlf = lamina_test::OutputPath("cli-crlf.nrrd");
  {
    std::ofstream file(crlf, std::ios::binary);
    file << "NRRD0004\r\ntype: unsigned char\r\ndimension: 3\r\nsizes: 12 12 12\r\n"
            "encoding: raw\r\n\r\n";
    for (int i = 0; i < 12 * 12 * 12; ++i)
    {
      file.put(static_cast<char>(i % 251));
    }
  }
  EXPECT_EQ(RenderCLI(ref + out + " " + crlf).Code, 0) << "a CRLF header is read";
  // A MetaImage header key longer than MetaIO's 255-character buffer (VTK's reader would overflow
  // it; the fuzz harness found it): refused.
  const std::string longKey = lamina_test::OutputPath("cli-long-key.mha");
  std::ofstream(longKey, std::ios::binary) << std::string(300, 'K') << " = 1\nNDims = 3\n";
  ExpectBadInput(ref + out + " " + longKey, "header key is longer than 200");
  // Malformed and wrong-shaped colour maps.
  const std::string bad = lamina_test::OutputPath("cli-bad.json");
  std::ofstream(bad) << "{ \"RGBPoints\": [0, 1, 0, ";
  ExpectBadInput(ref + out + " --tf " + bad, "malformed JSON");
  const std::string odd = lamina_test::OutputPath("cli-odd.json");
  std::ofstream(odd) << R"({"RGBPoints": [0, 1, 0]})";
  ExpectBadInput(ref + out + " --tf " + odd, "RGBPoints");
  ExpectBadInput(ref + out + " --tf /no/such/map.json", "/no/such/map.json");

  // An empty volume: a well-formed .vti with no points.
  const std::string empty = lamina_test::OutputPath("cli-empty.vti");
  std::ofstream(empty) << R"(<?xml version="1.0"?>
<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <ImageData WholeExtent="0 -1 0 -1 0 -1" Origin="0 0 0" Spacing="1 1 1">
    <Piece Extent="0 -1 0 -1 0 -1"><PointData></PointData><CellData></CellData></Piece>
  </ImageData>
</VTKFile>
)";
  ExpectBadInput(ref + out + " " + empty, empty);
}

namespace
{
std::string FileText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const std::string& path, const std::string& bytes)
{
  std::ofstream(path, std::ios::binary) << bytes;
}

// A copy of `from` keeping its first `keep` bytes.
std::string Cut(const std::string& from, const std::string& to, size_t keep)
{
  WriteText(to, FileText(from).substr(0, keep));
  return to;
}

// Every refusal: exit code 2, no crash, a message naming the file and each of `mentions` (the
// promise, and what the file holds).
void ExpectRefused(const std::string& file, const std::vector<std::string>& mentions)
{
  const CommandResult r = RenderCLI(
    "--mapper reference --size 8x8 -o " + lamina_test::OutputPath("cli-hostile.png") + " " + file);
  EXPECT_EQ(r.Code, 2) << file << "\nstderr: " << r.Err;
  EXPECT_NE(r.Err.find("input '" + file + "'"), std::string::npos) << r.Err;
  for (const std::string& m : mentions)
  {
    EXPECT_NE(r.Err.find(m), std::string::npos)
      << "the message should name '" << m << "': " << r.Err;
  }
  EXPECT_EQ(r.Err.find("bad_alloc"), std::string::npos) << r.Err;
}

void ExpectRendered(const std::string& file)
{
  const CommandResult r = RenderCLI(
    "--mapper reference --size 8x8 -o " + lamina_test::OutputPath("cli-intact.png") + " " + file);
  EXPECT_EQ(r.Code, 0) << file << " (intact) should render: " << r.Err;
}

std::string MetaImageHeader(const std::string& dims, const std::string& type, bool compressed)
{
  return "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n" +
    std::string(compressed ? "CompressedData = True\n" : "") + "DimSize = " + dims +
    "\nElementType = " + type + "\nElementDataFile = LOCAL\n";
}

// The ramp's 960 bytes of little-endian floats.
std::string RampBytes()
{
  auto ramp = MakeRamp();
  vtkDataArray* s = ramp->GetPointData()->GetScalars();
  std::string bytes;
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
  {
    const float v = static_cast<float>(s->GetTuple1(i));
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  return bytes;
}

const char* const RampFloat32 = "12 x 5 x 4 points x 1 component x 4 bytes (Float32) = 960 bytes";
const char* const RampFloat = "12 x 5 x 4 points x 1 component x 4 bytes (float) = 960 bytes";
const char* const RampValues = "12 x 5 x 4 values x 1 component x 4 bytes (float) = 960 bytes";

// The hostile-file tests: their files are named from `base`, cli-hostile in the output folder.
class HostileFile : public ::testing::Test
{
protected:
  const std::string base = lamina_test::OutputPath("cli-hostile");
};
}

// Headers promising more data than the file holds (MetaIO read garbage, the XML and legacy
// readers half-filled arrays, all exiting 0) or more than memory holds (std::bad_alloc, exit
// 134): refused before the reader allocates, with the promise and what the file holds.
TEST_F(HostileFile, TruncatedOrOversizedMetaImageIsRefused)
{
  // 64^3 floats promised, 1,000 bytes there; 3000^3 and 100000^3 bytes, 100 there.
  WriteText(
    base + "-64.mha", MetaImageHeader("64 64 64", "MET_FLOAT", false) + std::string(1000, 'x'));
  ExpectRefused(base + "-64.mha",
    { "64 x 64 x 64 points x 1 component x 4 bytes (MET_FLOAT) = 1048576 bytes",
      "holds 1000 bytes after its" });
  WriteText(base + "-3000.mha",
    MetaImageHeader("3000 3000 3000", "MET_UCHAR", false) + std::string(100, 'x'));
  ExpectRefused(base + "-3000.mha",
    { "3000 x 3000 x 3000 points x 1 component x 1 byte (MET_UCHAR) = 27000000000 bytes",
      "holds 100 bytes" });
  WriteText(base + "-100000.mha",
    MetaImageHeader("100000 100000 100000", "MET_UCHAR", false) + std::string(100, 'x'));
  ExpectRefused(base + "-100000.mha", { "= 1000000000000000 bytes", "holds 100 bytes" });
  // Compressed: bounded by the memory limit before inflating, then by what the data inflate to.
  WriteText(base + "-100000z.mha",
    MetaImageHeader("100000 100000 100000", "MET_UCHAR", true) + std::string(100, 'x'));
  ExpectRefused(base + "-100000z.mha",
    { "too large", "= 1000000000000000 bytes", "more than lamina-render reads",
      "holds 100 bytes" });
  vtkNew<vtkMetaImageWriter> w;
  w->SetInputData(MakeRamp());
  w->SetFileName((base + "-z.mha").c_str());
  w->SetCompression(true);
  w->Write();
  ExpectRendered(base + "-z.mha");
  // Cut in half: shorter than its CompressedDataSize; without it, inflating short.
  const std::string z = FileText(base + "-z.mha");
  const std::string halfZ =
    Cut(base + "-z.mha", base + "-z-half.mha", z.size() - (z.size() - z.find("LOCAL\n") - 6) / 2);
  ExpectRefused(
    halfZ, { "CompressedDataSize promises", "bytes of compressed data, but the file holds" });
  std::string unsized = FileText(halfZ);
  unsized.erase(unsized.find("CompressedDataSize"),
    unsized.find('\n', unsized.find("CompressedDataSize")) + 1 -
      unsized.find("CompressedDataSize"));
  WriteText(base + "-z-unsized.mha", unsized);
  ExpectRefused(base + "-z-unsized.mha",
    { "the header promises 12 x 5 x 4 points x 1 component x 4 bytes (MET_FLOAT) = 960 bytes",
      "of compressed data after its", "which inflate to" });
  // A detached raw file too short, and the intact pair.
  w->SetCompression(false);
  w->SetFileName((base + "-detached.mhd").c_str());
  w->SetRAWFileName((base + "-detached.raw").c_str());
  w->Write();
  ExpectRendered(base + "-detached.mhd");
  Cut(base + "-detached.raw", base + "-detached.raw", 100);
  ExpectRefused(base + "-detached.mhd",
    { "12 x 5 x 4 points x 1 component x 4 bytes (MET_FLOAT) = 960 bytes",
      "its data file '" + base + "-detached.raw' holds 100 bytes" });
}

TEST_F(HostileFile, TruncatedXMLImageDataIsRefused)
{
  // Appended raw data, uncompressed (VTK's reader read half an array, silently) and compressed.
  for (const bool compressed : { false, true })
  {
    const std::string file = base + (compressed ? "-z.vti" : "-raw.vti");
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetInputData(MakeRamp());
    w->SetFileName(file.c_str());
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    w->SetHeaderTypeToUInt64();
    if (!compressed)
    {
      w->SetCompressorTypeToNone();
    }
    ASSERT_EQ(w->Write(), 1);
    ExpectRendered(file);
    const std::string text = FileText(file);
    const size_t data = text.find('_', text.find("<AppendedData")) + 1; // the block header
    const std::string half =
      Cut(file, base + (compressed ? "-z-half.vti" : "-raw-half.vti"), (data + text.size()) / 2);
    if (compressed)
    {
      ExpectRefused(half,
        { std::string("the array 'ramp' of piece 0 promises ") + RampFloat32, "compressed block",
          "where the file holds" });
    }
    else
    {
      const size_t held = (data + text.size()) / 2 - (data + 8);
      ExpectRefused(half,
        { std::string("the array 'ramp' of piece 0 promises ") + RampFloat32,
          "the file holds " + std::to_string(held) + " bytes from byte " +
            std::to_string(data + 8) });
    }
  }
  // Appended base64 data cut short, and inline base64 data cut short in well-formed XML.
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetInputData(MakeRamp());
  w->SetCompressorTypeToNone();
  w->SetFileName((base + "-base64.vti").c_str());
  w->SetDataModeToAppended();
  ASSERT_EQ(w->Write(), 1);
  ExpectRendered(base + "-base64.vti");
  const std::string appended = FileText(base + "-base64.vti");
  Cut(base + "-base64.vti", base + "-base64-half.vti", appended.size() - 700);
  ExpectRefused(base + "-base64-half.vti", { RampFloat32, "base64 characters" });
  w->SetFileName((base + "-inline.vti").c_str());
  w->SetDataModeToBinary();
  ASSERT_EQ(w->Write(), 1);
  ExpectRendered(base + "-inline.vti");
  std::string inlined = FileText(base + "-inline.vti");
  const size_t from = inlined.find('>', inlined.find("<DataArray")) + 1;
  const size_t to = inlined.find("</DataArray>");
  inlined.erase(from + (to - from) / 2, (to - from) / 2 / 4 * 4);
  WriteText(base + "-inline-short.vti", inlined);
  ExpectRefused(base + "-inline-short.vti", { RampFloat32, "base64 characters in its element" });
  // A piece reaching outside the whole extent, its data all there (VTK's reader rendered the
  // whole extent's part and leaked the arrays it read, found by the fuzz harness).
  std::string outside = FileText(base + "-inline.vti");
  const size_t whole = outside.find("WholeExtent=\"0 11 0 4 0 3\"");
  ASSERT_NE(whole, std::string::npos);
  outside.replace(whole, 26, "WholeExtent=\"0 11 0 2 0 3\"");
  WriteText(base + "-outside.vti", outside);
  ExpectRefused(base + "-outside.vti",
    { "piece 0's extent 0 11 0 4 0 3 is not inside the whole extent 0 11 0 2 0 3" });
  // Two pieces side by side along x, ascii: both whole, the volume renders; the second cut short,
  // VTK's reader reads it a slice at a time and fails (and leaks its array iterators, found by the
  // fuzz harness: Testing/Sanitizers/lsan.supp), and the file is refused naming the piece.
  auto twoPieces = [](const std::string& second)
  {
    const std::string array = "<PointData Scalars=\"s\"><DataArray type=\"Float32\" Name=\"s\" "
                              "format=\"ascii\">";
    return "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\">"
           "<ImageData WholeExtent=\"0 3 0 1 0 1\" Origin=\"0 0 0\" Spacing=\"1 1 1\">"
           "<Piece Extent=\"0 1 0 1 0 1\">" +
      array + "0 1 2 3 4 5 6 7</DataArray></PointData></Piece><Piece Extent=\"1 3 0 1 0 1\">" +
      array + second + "</DataArray></PointData></Piece></ImageData></VTKFile>\n";
  };
  WriteText(base + "-pieces.vti", twoPieces("0 1 2 3 4 5 6 7 8 9 10 11"));
  ExpectRendered(base + "-pieces.vti");
  WriteText(base + "-pieces-short.vti", twoPieces("0 1 2"));
  ExpectRefused(base + "-pieces-short.vti", { "Error reading extent 1 3 0 1 0 1 from piece 1" });
}

TEST_F(HostileFile, TruncatedNIfTIIsRefused)
{
  vtkNew<vtkNIFTIImageWriter> w;
  w->SetInputData(MakeRamp());
  w->SetFileName((base + ".nii").c_str());
  w->Write();
  w->SetFileName((base + ".nii.gz").c_str());
  w->Write();
  ExpectRendered(base + ".nii");
  ExpectRendered(base + ".nii.gz");
  // 352 bytes of header, 960 of data: 480 of them kept.
  Cut(base + ".nii", base + "-half.nii", 352 + 480);
  ExpectRefused(
    base + "-half.nii", { RampFloat, "the file holds 480 bytes after its 352-byte header" });
  const size_t gz = FileText(base + ".nii.gz").size();
  Cut(base + ".nii.gz", base + "-half.nii.gz", gz / 2);
  ExpectRefused(base + "-half.nii.gz",
    { RampFloat,
      "the file holds " + std::to_string(gz / 2) + " bytes of compressed data, which inflate to" });
  // A datatype VTK's reader does not know (it read past its type table: a crash, found by the
  // fuzz harness).
  std::string unknown = FileText(base + ".nii");
  unknown[70] = '\xcb';
  unknown[71] = '\xcb';
  WriteText(base + "-datatype.nii", unknown);
  ExpectRefused(base + "-datatype.nii", { "datatype -13365 is not one VTK's reader knows" });
  // A dimension of 0 (dim[3], bytes 46-47): VTK's reader allocated nothing and still read the
  // rows into it (a write to address 0, found by the fuzz harness).
  std::string flat = FileText(base + ".nii");
  flat[46] = '\0';
  flat[47] = '\0';
  WriteText(base + "-flat.nii", flat);
  ExpectRefused(base + "-flat.nii", { "an empty volume (the NIfTI header's dimension 3 is 0)" });
}

TEST_F(HostileFile, TruncatedNrrdIsRefused)
{
  const std::string header =
    "NRRD0004\ntype: float\ndimension: 3\nsizes: 12 5 4\nendian: little\nencoding: raw\n";
  const std::string bytes = RampBytes();
  WriteText(base + ".nrrd", header + "\n" + bytes);
  ExpectRendered(base + ".nrrd");
  WriteText(base + "-short.nrrd", header + "\n" + bytes.substr(0, 100));
  ExpectRefused(base + "-short.nrrd",
    { RampValues,
      "the file holds 100 bytes after its " + std::to_string(header.size() + 1) + "-byte header" });
  // A detached header whose data file is short.
  WriteText(base + "-detached.raw", bytes);
  WriteText(base + "-detached.nhdr", header + "data file: cli-hostile-detached.raw\n\n");
  ExpectRendered(base + "-detached.nhdr");
  WriteText(base + "-detached.raw", bytes.substr(0, 100));
  ExpectRefused(base + "-detached.nhdr",
    { RampValues, "its data file '" + base + "-detached.raw' holds 100 bytes" });
}

TEST_F(HostileFile, TruncatedLegacyVTKIsRefused)
{
  vtkNew<vtkStructuredPointsWriter> w;
  w->SetInputData(MakeRamp());
  w->SetFileName((base + ".vtk").c_str());
  w->SetFileTypeToBinary();
  ASSERT_EQ(w->Write(), 1);
  ExpectRendered(base + ".vtk");
  // Binary scalars cut short: 480 of the 960 bytes.
  const std::string text = FileText(base + ".vtk");
  const size_t data = text.find('\n', text.find("LOOKUP_TABLE")) + 1;
  Cut(base + ".vtk", base + "-half.vtk", data + 480);
  ExpectRefused(base + "-half.vtk",
    { RampFloat, "the file holds 480 bytes after its " + std::to_string(data) + "-byte header" });
  // Text: too few numbers for their bytes to hold them all, and too few in as many bytes (which
  // the reader finds, with a warning only).
  const std::string header = "# vtk DataFile Version 3.0\nramp\nASCII\nDATASET STRUCTURED_POINTS\n"
                             "DIMENSIONS 12 5 4\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 240\n"
                             "SCALARS ramp float 1\nLOOKUP_TABLE default\n";
  std::string full, few;
  for (int i = 0; i < 240; ++i)
  {
    full += std::to_string(i % 29) + ".25 ";
    few += i < 200 ? std::to_string(i % 29) + ".25 " : "";
  }
  WriteText(base + "-ascii.vtk", header + full);
  ExpectRendered(base + "-ascii.vtk");
  WriteText(base + "-ascii-short.vtk", header + "1 2 3\n");
  ExpectRefused(base + "-ascii-short.vtk",
    { RampFloat, "as 240 numbers in text, which take 479 bytes or more", "holds 6 bytes" });
  WriteText(base + "-ascii-few.vtk", header + few);
  ExpectRefused(base + "-ascii-few.vtk",
    { "corrupt or truncated", RampFloat,
      "the file holds " + std::to_string(few.size()) + " bytes" });
  // POINT_DATA promising other than DIMENSIONS does.
  std::string mismatch = header;
  mismatch.replace(mismatch.find("POINT_DATA 240"), 14, "POINT_DATA 100000000000");
  WriteText(base + "-mismatch.vtk", mismatch + full);
  ExpectRefused(base + "-mismatch.vtk",
    { "POINT_DATA 100000000000 is not the 240 points of its DIMENSIONS 12 5 4" });
}
