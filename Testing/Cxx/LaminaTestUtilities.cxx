#include "LaminaTestUtilities.h"
#include "vtkHeadlessRenderWindowFactory.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkStringOutputWindow.h"
#include "vtkWindowToImageFilter.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace lamina_test
{
vtkSmartPointer<vtkImageData> MakeConstantVolume(int dims, double value)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims, dims, dims);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName("density");
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(dims) * dims * dims);
  scalars->FillValue(static_cast<float>(value));
  image->GetPointData()->SetScalars(scalars);
  return image;
}

vtkSmartPointer<vtkImageData> MakeField(
  int dims, const char* name, const std::function<double(int, int, int)>& f)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims, dims, dims);
  vtkNew<vtkFloatArray> s;
  s->SetName(name);
  s->SetNumberOfTuples(static_cast<vtkIdType>(dims) * dims * dims);
  for (int k = 0; k < dims; ++k)
  {
    for (int j = 0; j < dims; ++j)
    {
      for (int i = 0; i < dims; ++i)
      {
        s->SetValue(
          (static_cast<vtkIdType>(k) * dims + j) * dims + i, static_cast<float>(f(i, j, k)));
      }
    }
  }
  image->GetPointData()->SetScalars(s);
  return image;
}

std::string OutputPath(const std::string& name)
{
  // ctest sets LAMINA_TEST_OUTPUT; a test run by hand writes to /tmp, never into the source tree.
  const char* dir = std::getenv("LAMINA_TEST_OUTPUT");
  const std::string folder =
    dir && *dir ? std::string(dir) : std::string("/tmp/lamina-test-output");
  ::mkdir(folder.c_str(), 0755);
  return folder + "/" + name;
}

vtkSmartPointer<vtkImageData> RenderRGBA(vtkRenderWindow* window)
{
  window->Render();
  return vtkHeadlessRenderWindowFactory::CaptureRGBA(window);
}

const std::string& RendererName()
{
  static const std::string name = []
  {
    vtkSmartPointer<vtkRenderWindow> window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
    auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window);
    if (!gl)
    {
      return std::string();
    }
    gl->SetSize(8, 8);
    gl->Render();
    // "OpenGL renderer string:  llvmpipe (LLVM 15.0.6, 256 bits)" and the rest of the report.
    const std::string report = gl->ReportCapabilities();
    const std::string key = "OpenGL renderer string:";
    const std::size_t at = report.find(key);
    if (at == std::string::npos)
    {
      return std::string();
    }
    std::size_t begin = report.find_first_not_of(' ', at + key.size());
    std::size_t end = report.find('\n', begin);
    return report.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
  }();
  return name;
}

bool OnLlvmpipe()
{
  return RendererName().find("llvmpipe") != std::string::npos;
}

double Bound(double llvmpipe, double other)
{
  return OnLlvmpipe() ? llvmpipe : other;
}

namespace
{
std::string Slurp(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}

CommandResult RenderCLI(const std::string& args)
{
  const char* exe = std::getenv("LAMINA_RENDER");
  CommandResult r;
  if (!exe || !*exe)
  {
    r.Err = "LAMINA_RENDER does not name the lamina-render executable";
    return r;
  }
  // Named per process and call: tests run in parallel share the output folder.
  static int calls = 0;
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(++calls);
  const std::string out = OutputPath("cli-" + tag + ".stdout");
  const std::string err = OutputPath("cli-" + tag + ".stderr");
  const std::string cmd = std::string(exe) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  r.Code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.Out = Slurp(out);
  r.Err = Slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

CaptureVTKOutput::CaptureVTKOutput()
  : Window(vtkSmartPointer<vtkStringOutputWindow>::New())
{
  vtkOutputWindow::SetInstance(this->Window);
}

CaptureVTKOutput::~CaptureVTKOutput()
{
  vtkOutputWindow::SetInstance(nullptr);
}

std::string CaptureVTKOutput::Text() const
{
  return this->Window->GetOutput();
}
}
