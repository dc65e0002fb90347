// A libFuzzer harness for everything Lamina takes from outside: it builds vtkImageData from the
// fuzz bytes — any dimensions (0, negative, 2^31 - 1), any spacing and origin bits (0, NaN, Inf,
// negative), any scalar type and component count, point or cell data, a scalar count that need
// not match — and feeds it to vtkScalarTextureEncoder, the reference integrator and the slicing
// mapper in both modes (a 16 x 16 EGL window made once), then writes the bytes as a volume file
// of a chosen format and reads it through lamina-render's readers. Bad input must be reported,
// never crash or overflow; a file read must yield only data it holds (CheckRead aborts, so that
// libFuzzer reports the input, when a read array is not its extent's size, or a promise of raw
// data is more than the file's bytes). Built with clang (-DLAMINA_FUZZ=ON, scripts/fuzz.sh), run
// for a bounded time in CI on the seed corpus in Testing/Fuzz/corpus.
#include "LaminaScene.h"
#include "LaminaVolumeChecks.h"
#include "LaminaVolumePipeline.h"
#include "vtkHeadlessRenderWindowFactory.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkVolumeReferenceIntegrator.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace
{
struct Reader
{
  const uint8_t* Data;
  size_t Size;
  size_t At = 0;
  template <typename T>
  T Take()
  {
    T v{};
    if (this->At + sizeof(T) <= this->Size)
    {
      std::memcpy(&v, this->Data + this->At, sizeof(T));
    }
    this->At += sizeof(T);
    return v;
  }
};

struct Fixture : lamina_test::VolumePipeline
{
  Fixture()
  {
    vtkObject::GlobalWarningDisplayOff(); // bad input is reported: silence the reports
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF); // ReadVolume's, which it captures
    this->Window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
    this->Window->SetSize(16, 16);
    this->Window->AddRenderer(this->Renderer);
    this->Color->AddRGBPoint(0.0, 1.0, 0.5, 0.2);
    this->Color->AddRGBPoint(1.0, 0.2, 0.5, 1.0);
    this->Opacity->AddPoint(0.0, 0.0);
    this->Opacity->AddPoint(1.0, 0.5);
    this->Connect();
  }
};

Fixture& TheFixture()
{
  static Fixture f;
  return f;
}

// A broken promise of the readers' checks: print it and abort, for libFuzzer to report.
void Broken(const std::string& path, const std::string& what)
{
  std::fprintf(stderr, "FuzzVolume: %s: %s\n", path.c_str(), what.c_str());
  std::abort();
}

uint64_t BytesFrom(const std::string& file, uint64_t offset, bool atEnd)
{
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.good() ? static_cast<std::streamoff>(in.tellg()) : 0;
  const uint64_t bytes = size > 0 ? static_cast<uint64_t>(size) : 0;
  return atEnd ? bytes : bytes - std::min(bytes, offset);
}

// What lamina-render does with a file: refuses it (exit 2) with a message naming it, or reads
// a volume holding only data the file holds: every array its extent's size, every raw promise
// within the file's bytes, no more values than bytes in a file of raw data, and a promise (a
// header check) for each format whose reader lamina-render checks first.
void CheckRead(const std::string& path, size_t size, vtkImageData* read,
  const std::vector<lamina::DataPromise>& promises, const std::string& error)
{
  if (!read)
  {
    if (error.find(path) == std::string::npos)
    {
      Broken(path, "refused without naming the file: " + error);
    }
    return;
  }
  struct Side
  {
    vtkDataSetAttributes* Data;
    vtkIdType Count;
  };
  for (const Side& side : { Side{ read->GetPointData(), read->GetNumberOfPoints() },
         Side{ read->GetCellData(), read->GetNumberOfCells() } })
  {
    for (int i = 0; i < side.Data->GetNumberOfArrays(); ++i)
    {
      if (side.Data->GetAbstractArray(i)->GetNumberOfTuples() != side.Count)
      {
        Broken(path,
          "an array of " + std::to_string(side.Data->GetAbstractArray(i)->GetNumberOfTuples()) +
            " tuples for an extent of " + std::to_string(side.Count));
      }
    }
  }
  bool raw = !promises.empty();
  for (const lamina::DataPromise& p : promises)
  {
    raw = raw && p.Encoding == lamina::DataPromise::Raw && p.DataFile == path;
    if (p.Encoding == lamina::DataPromise::Raw &&
      p.Bytes() > BytesFrom(p.DataFile, p.Offset, p.AtEnd))
    {
      Broken(path,
        "read, though " + p.Subject + " promises " + p.Describe() + " and " + p.DataFile +
          " holds " + std::to_string(BytesFrom(p.DataFile, p.Offset, p.AtEnd)));
    }
  }
  vtkDataArray* scalars = read->GetPointData()->GetScalars();
  scalars = scalars ? scalars : read->GetCellData()->GetScalars();
  const uint64_t values = scalars ? static_cast<uint64_t>(scalars->GetNumberOfValues()) : 0;
  if (raw && values > size)
  {
    Broken(path,
      std::to_string(values) + " values read from a file of " + std::to_string(size) +
        " bytes of raw data");
  }
  const std::string ext = path.substr(path.find_last_of('.'));
  if (promises.empty() && (ext == ".mha" || ext == ".nii" || ext == ".nrrd"))
  {
    Broken(path, "read with no promise from its header");
  }
}

const int Types[] = { VTK_CHAR, VTK_SIGNED_CHAR, VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_UNSIGNED_SHORT,
  VTK_INT, VTK_UNSIGNED_INT, VTK_LONG_LONG, VTK_UNSIGNED_LONG_LONG, VTK_FLOAT, VTK_DOUBLE };
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  Reader r{ data, size };
  int dims[3];
  for (int& d : dims)
  {
    d = r.Take<int32_t>();
  }
  double spacing[3], origin[3];
  for (double& s : spacing)
  {
    s = r.Take<double>();
  }
  for (double& o : origin)
  {
    o = r.Take<double>();
  }
  const uint8_t flags = r.Take<uint8_t>();
  const int type = Types[(flags & 0x0f) % 11];
  const int components = 1 + ((flags >> 4) & 0x3) + ((flags >> 6) & 0x1);
  const bool cellData = (flags >> 7) & 1;
  const uint8_t mode = r.Take<uint8_t>();
  const size_t header = r.At;
  if (header > size)
  {
    return 0;
  }

  // The image: dimensions as given (VTK takes them), scalars from the remaining bytes.
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims);
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  vtkSmartPointer<vtkDataArray> scalars;
  scalars.TakeReference(vtkDataArray::CreateDataArray(type));
  scalars->SetNumberOfComponents(components);
  const size_t bytes = size - header;
  const vtkIdType tuples =
    static_cast<vtkIdType>(bytes / (static_cast<size_t>(scalars->GetDataTypeSize()) * components));
  scalars->SetNumberOfTuples(tuples);
  if (tuples > 0)
  {
    std::memcpy(scalars->GetVoidPointer(0), data + header,
      static_cast<size_t>(tuples) * scalars->GetDataTypeSize() * components);
  }
  (cellData ? static_cast<vtkDataSetAttributes*>(image->GetCellData()) : image->GetPointData())
    ->SetScalars(scalars);

  vtkNew<vtkScalarTextureEncoder> encoder;
  encoder->GlobalWarningDisplayOff();
  encoder->Encode(scalars, 0);

  // The reference integrator on an 8 x 8 image, for small volumes of moderate anisotropy only:
  // it is exact, and its automatic step follows the smallest spacing, so its cost grows with
  // the volume's size and with the ratio of its largest to its smallest spacing.
  Fixture& f = TheFixture();
  double smallest = 1e300, largest = 0.0;
  for (double sp : spacing)
  {
    smallest = std::min(smallest, std::fabs(sp));
    largest = std::max(largest, std::fabs(sp));
  }
  if (tuples <= 4096 && largest <= 1e3 * smallest)
  {
    vtkNew<vtkCamera> camera;
    camera->SetPosition(0.0, 0.0, 50.0);
    vtkNew<vtkVolumeReferenceIntegrator> ref;
    ref->SetInputData(image);
    ref->SetVolumeProperty(f.Property);
    ref->SetCamera(camera);
    ref->SetImageSize(8, 8);
    ref->Render();
  }

  // The mapper, both modes, composite or another blend mode.
  f.Mapper->SetInputData(image);
  f.Mapper->SetSlicingMode(mode & 1 ? vtkTextureSliceVolumeMapper::AXIS_ALIGNED
                                    : vtkTextureSliceVolumeMapper::VIEW_ALIGNED);
  f.Mapper->SetBlendMode((mode >> 1) % 6);
  f.Mapper->SetSlicesPerVoxel(0.25 + ((mode >> 4) & 0x3));
  f.Property->SetShade((mode >> 6) & 1);
  f.Renderer->ResetCamera();
  f.Window->Render();

  // The bytes as a volume file of one of the readers' formats.
  static const char* const extensions[] = { ".vti", ".mha", ".nii", ".nrrd", ".vtk" };
  const std::string path =
    "/tmp/lamina-fuzz-" + std::to_string(getpid()) + extensions[(mode >> 5) % 5];
  {
    std::ofstream file(path, std::ios::binary);
    file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  // As lamina-render reads it: the readers' reports shown (to ReadVolume, which captures them).
  std::string error;
  std::vector<lamina::DataPromise> promises;
  vtkObject::GlobalWarningDisplayOn();
  vtkSmartPointer<vtkImageData> read = lamina::ReadVolume(path, error, &promises);
  vtkObject::GlobalWarningDisplayOff();
  CheckRead(path, size, read, promises, error);
  std::remove(path.c_str());
  if (read)
  {
    lamina::ValidateVolume(read, path, error);
  }
  return 0;
}
