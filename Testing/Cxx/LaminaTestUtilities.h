// Shared helpers of Lamina's C++ tests: scene builders, render-and-read-back, error capture.
#ifndef LaminaTestUtilities_h
#define LaminaTestUtilities_h

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include "vtkWeakPointer.h"

#include <functional>
#include <string>

class vtkImageData;
class vtkRenderWindow;
class vtkRenderer;
class vtkStringOutputWindow;

namespace lamina_test
{
/// A dims^3 image of point scalars all equal to `value`, unit spacing, origin 0.
vtkSmartPointer<vtkImageData> MakeConstantVolume(int dims, double value);

/// A dims^3 image of float point scalars named `name`, f(i, j, k) at point (i, j, k), unit
/// spacing, origin 0.
vtkSmartPointer<vtkImageData> MakeField(
  int dims, const char* name, const std::function<double(int, int, int)>& f);

/// A path in the folder tests write into (LAMINA_TEST_OUTPUT, else /tmp/lamina-test-output).
std::string OutputPath(const std::string& name);

/// Renders the window and reads it back as a W x H x 1 float RGBA image in [0, 1].
vtkSmartPointer<vtkImageData> RenderRGBA(vtkRenderWindow* window);

/// The GL renderer string of the headless route the tests render through (one small headless
/// window asked once per process; empty when no window can be made).
const std::string& RendererName();

/// Whether that renderer is Mesa's llvmpipe, where every image bound of the suite was measured.
bool OnLlvmpipe();

/// The bound of an image test: `llvmpipe` (a small, stated factor over what llvmpipe measures,
/// the factor's reason beside each call) there; `other` on any other renderer, where a GPU's
/// texture filtering (weights rounded to 8 bits), its fp32 blending order and its rasterisation
/// rules legitimately move pixels: that bound is the generic ACCURACY.md figure the test asked
/// before it was tightened (or the value stated beside the call).
double Bound(double llvmpipe, double other);

/// What a command printed and how it ended.
struct CommandResult
{
  int Code = -1; ///< exit code, -1 when killed by a signal
  std::string Out;
  std::string Err;
};

/// Runs lamina-render (the executable named by LAMINA_RENDER) with shell-quoted `args`.
CommandResult RenderCLI(const std::string& args);

/// Counts vtkCommand::ErrorEvent on an object (which then prints nothing) and keeps the last
/// message.
struct ErrorObserver
{
  int Count = 0;
  std::string Message;
  vtkNew<vtkCallbackCommand> Command;
  vtkWeakPointer<vtkObject> Observed;
  unsigned long Tag = 0;

  ErrorObserver(const ErrorObserver&) = delete;
  ErrorObserver& operator=(const ErrorObserver&) = delete;
  // Detached when it goes (the observed object may outlive it: its callback points here).
  ~ErrorObserver()
  {
    if (this->Observed)
    {
      this->Observed->RemoveObserver(this->Tag);
    }
  }

  explicit ErrorObserver(vtkObject* observed)
    : Observed(observed)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback(
      [](vtkObject*, unsigned long, void* clientData, void* callData)
      {
        auto* self = static_cast<ErrorObserver*>(clientData);
        ++self->Count;
        self->Message = callData ? static_cast<const char*>(callData) : "";
      });
    this->Tag = observed->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
};

/// Captures everything VTK reports (errors, warnings) while it lives; restores on destruction.
class CaptureVTKOutput
{
public:
  CaptureVTKOutput();
  ~CaptureVTKOutput();
  std::string Text() const;

private:
  vtkSmartPointer<vtkStringOutputWindow> Window;
};
}

#endif
