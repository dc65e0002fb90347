// A libFuzzer harness for everything Lamina takes from outside: it builds vtkImageData from the
// fuzz bytes — any dimensions (0, negative, 2^31 - 1), any spacing and origin bits (0, NaN, Inf,
// negative), any scalar type and component count, point or cell data, a scalar count that need
// not match — and feeds it to vtkScalarTextureEncoder, the reference integrator and the slicing
// mapper in both modes (a 16 x 16 EGL window made once), then writes the bytes as a volume file
// of a chosen format and reads it through lamina-render's readers. Bad input must be reported,
// never crash or overflow. Built with clang (-DLAMINA_FUZZ=ON, scripts/fuzz.sh), run for a
// bounded time in CI on the seed corpus in Testing/Fuzz/corpus.
#include "LaminaScene.h"
#include "vtkHeadlessRenderWindowFactory.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkVolumeReferenceIntegrator.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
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
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>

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

struct Fixture
{
  vtkSmartPointer<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkTextureSliceVolumeMapper> Mapper;
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkColorTransferFunction> Color;
  vtkNew<vtkPiecewiseFunction> Opacity;
  Fixture()
  {
    vtkObject::GlobalWarningDisplayOff(); // bad input is reported: silence the reports
    this->Window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
    this->Window->SetSize(16, 16);
    this->Window->AddRenderer(this->Renderer);
    this->Color->AddRGBPoint(0.0, 1.0, 0.5, 0.2);
    this->Color->AddRGBPoint(1.0, 0.2, 0.5, 1.0);
    this->Opacity->AddPoint(0.0, 0.0);
    this->Opacity->AddPoint(1.0, 0.5);
    this->Property->SetColor(this->Color);
    this->Property->SetScalarOpacity(this->Opacity);
    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetProperty(this->Property);
    this->Renderer->AddVolume(this->Volume);
  }
};

Fixture& TheFixture()
{
  static Fixture f;
  return f;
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
  std::string error;
  vtkSmartPointer<vtkImageData> read = lamina::ReadVolume(path, error);
  std::remove(path.c_str());
  if (read)
  {
    lamina::ValidateVolume(read, path, error);
  }
  return 0;
}
