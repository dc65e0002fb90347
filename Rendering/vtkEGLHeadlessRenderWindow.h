/**
 * @class   vtkEGLHeadlessRenderWindow
 * @brief   A render window on an EGL context, for rendering with no X server.
 *
 * vtkEGLHeadlessRenderWindow is a vtkGenericOpenGLRenderWindow whose OpenGL context Lamina creates
 * itself through EGL, so that VTK renders on a machine with no display at all: a headless server,
 * a container, a CI runner. It picks the EGL platform that fits the machine:
 *
 * - `EGL_PLATFORM_DEVICE_EXT` on a hardware device (an NVIDIA or Mesa hardware driver that
 *   enumerates devices), chosen first when one exists;
 * - `EGL_PLATFORM_SURFACELESS_MESA` otherwise (Mesa's llvmpipe on the CPU).
 *
 * The context is OpenGL 3.2 core or later and has no surface: VTK draws into its own framebuffer
 * objects and the image stays in the window's display framebuffer, where vtkWindowToImageFilter,
 * GetPixelData() and friends read it. Frame() blits nowhere (there is no screen).
 *
 * Debian's VTK 9.1 loads GL through a GLX-only GLEW: glewInit() loads every core entry point and
 * then fails with GLEW_ERROR_NO_GLX_DISPLAY because no GLX display is current. This class accepts
 * exactly that failure (after checking that the core entry points were loaded and the context is
 * 3.2 or later) instead of letting VTK log "GLEW could not be initialized".
 *
 * Supports: offscreen rendering at any size, repeated renders, resizing, several windows in one
 * process (each with its own context), choosing the platform and device by API or environment
 * (`LAMINA_EGL_PLATFORM=device|surfaceless`, `LAMINA_EGL_DEVICE=<index>`).
 * Does not support: on-screen display, interactors that need native events, stereo.
 *
 * @sa vtkHeadlessRenderWindowFactory
 */
#ifndef vtkEGLHeadlessRenderWindow_h
#define vtkEGLHeadlessRenderWindow_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkGenericOpenGLRenderWindow.h"

#include <memory> // for std::unique_ptr

class LAMINAVOLUMESLICING_EXPORT vtkEGLHeadlessRenderWindow : public vtkGenericOpenGLRenderWindow
{
public:
  static vtkEGLHeadlessRenderWindow* New();
  vtkTypeMacro(vtkEGLHeadlessRenderWindow, vtkGenericOpenGLRenderWindow);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The EGL platforms this window can use.
  enum PlatformType
  {
    AUTO = 0,        ///< a hardware device if one exists, else surfaceless Mesa
    DEVICE = 1,      ///< EGL_PLATFORM_DEVICE_EXT
    SURFACELESS = 2, ///< EGL_PLATFORM_SURFACELESS_MESA
  };

  ///@{
  /**
   * The platform to create the context on. Default is AUTO, or what the environment variable
   * LAMINA_EGL_PLATFORM says (`device`, `surfaceless`). Takes effect when the context is created.
   */
  vtkSetClampMacro(Platform, int, AUTO, SURFACELESS);
  vtkGetMacro(Platform, int);
  ///@}

  ///@{
  /**
   * Index of the EGL device to use on the device platform; -1 picks the first hardware device
   * that initializes. Default is -1, or the environment variable LAMINA_EGL_DEVICE. (The
   * accessors are vtkRenderWindow's SetDeviceIndex()/GetDeviceIndex().)
   */
  ///@}

  /**
   * The platform the context was created on: "device", "surfaceless", or "none" before a
   * context exists (or when creating one failed).
   */
  const char* GetPlatformInUse() const;

  /**
   * Create the EGL context now (Render() does it on demand). Returns true when a context exists.
   * On failure it reports why with vtkErrorMacro and rendering does nothing.
   */
  bool InitializeContext();

  ///@{
  /// vtkRenderWindow / vtkOpenGLRenderWindow overrides backed by the EGL context.
  void Initialize() override;
  void Finalize() override;
  void Render() override;
  void MakeCurrent() override;
  void ReleaseCurrent() override;
  bool IsCurrent() override;
  int SupportsOpenGL() override;
  vtkTypeBool IsDirect() override;
  void* GetGenericContext() override;
  void* GetGenericDisplayId() override;
  ///@}

protected:
  vtkEGLHeadlessRenderWindow();
  ~vtkEGLHeadlessRenderWindow() override;

  void OpenGLInitContext() override;

  int Platform;

private:
  vtkEGLHeadlessRenderWindow(const vtkEGLHeadlessRenderWindow&) = delete;
  void operator=(const vtkEGLHeadlessRenderWindow&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
