#include "vtkEGLHeadlessRenderWindow.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLState.h"
#include "vtk_glew.h" // glewInit and its error codes

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cassert>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace
{
// EGL displays are per-process singletons: several windows may share one, so the display is
// terminated only when the last window that initialized it lets go.
std::mutex DisplayMutex;
std::map<EGLDisplay, int>& DisplayUsers()
{
  // Never destroyed: a window that is itself a static (an application's, a fuzz harness's)
  // releases its display during static destruction, after a plain static map would be gone.
  static auto* users = new std::map<EGLDisplay, int>;
  return *users;
}

// An EGL error code as 0x...: VTK's message streams take no manipulators.
std::string HexCode(EGLint code)
{
  std::ostringstream s;
  s << "0x" << std::hex << code;
  return s.str();
}

int PlatformFromEnvironment()
{
  const char* env = std::getenv("LAMINA_EGL_PLATFORM");
  if (env && std::strcmp(env, "device") == 0)
  {
    return vtkEGLHeadlessRenderWindow::DEVICE;
  }
  if (env && std::strcmp(env, "surfaceless") == 0)
  {
    return vtkEGLHeadlessRenderWindow::SURFACELESS;
  }
  return vtkEGLHeadlessRenderWindow::AUTO;
}

int DeviceFromEnvironment()
{
  const char* env = std::getenv("LAMINA_EGL_DEVICE");
  return env && *env ? std::atoi(env) : -1;
}

bool HasExtension(const char* list, const char* name)
{
  if (!list)
  {
    return false;
  }
  const size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + 1, name))
  {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
    {
      return true;
    }
  }
  return false;
}
}

struct vtkEGLHeadlessRenderWindow::Internals
{
  EGLDisplay Display = EGL_NO_DISPLAY;
  EGLContext Context = EGL_NO_CONTEXT;
  const char* PlatformName = "none";
  bool Failed = false; // creation failed once: report it once, do not retry every frame

  // Try one display: initialize it, make a core context, keep it on success.
  bool TryDisplay(EGLDisplay dpy, std::string& why)
  {
    if (dpy == EGL_NO_DISPLAY)
    {
      why += " (no display)";
      return false;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(dpy, &major, &minor))
    {
      why += " (eglInitialize failed)";
      return false;
    }
    {
      std::lock_guard<std::mutex> lock(DisplayMutex);
      DisplayUsers()[dpy]++;
    }
    const char* exts = eglQueryString(dpy, EGL_EXTENSIONS);
    if (!HasExtension(exts, "EGL_KHR_surfaceless_context"))
    {
      why += " (no EGL_KHR_surfaceless_context)";
      this->Release(dpy);
      return false;
    }
    if (!eglBindAPI(EGL_OPENGL_API))
    {
      why += " (eglBindAPI(EGL_OPENGL_API) failed)";
      this->Release(dpy);
      return false;
    }
    const EGLint configAttribs[] = { EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_RED_SIZE, 8,
      EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_NONE };
    EGLConfig config = nullptr;
    EGLint numConfigs = 0;
    if (!eglChooseConfig(dpy, configAttribs, &config, 1, &numConfigs) || numConfigs < 1)
    {
      // Surfaceless Mesa may expose no config that matches; a context without one is fine
      // with EGL_KHR_no_config_context.
      config = nullptr;
      if (!HasExtension(exts, "EGL_KHR_no_config_context"))
      {
        why += " (no RGBA8 OpenGL config)";
        this->Release(dpy);
        return false;
      }
    }
    const EGLint contextAttribs[] = { EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2,
      EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE };
    EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, contextAttribs);
    if (ctx == EGL_NO_CONTEXT)
    {
      why += " (no OpenGL 3.2 core context)";
      this->Release(dpy);
      return false;
    }
    this->Display = dpy;
    this->Context = ctx;
    return true;
  }

  static void Release(EGLDisplay dpy)
  {
    std::lock_guard<std::mutex> lock(DisplayMutex);
    auto it = DisplayUsers().find(dpy);
    if (it != DisplayUsers().end() && --it->second == 0)
    {
      DisplayUsers().erase(it);
      eglTerminate(dpy);
    }
  }

  void Destroy()
  {
    if (this->Context != EGL_NO_CONTEXT)
    {
      if (eglGetCurrentContext() == this->Context)
      {
        eglMakeCurrent(this->Display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      }
      eglDestroyContext(this->Display, this->Context);
      this->Context = EGL_NO_CONTEXT;
      Release(this->Display);
    }
    this->Display = EGL_NO_DISPLAY;
    this->PlatformName = "none";
  }
};

vtkStandardNewMacro(vtkEGLHeadlessRenderWindow);

//------------------------------------------------------------------------------
vtkEGLHeadlessRenderWindow::vtkEGLHeadlessRenderWindow()
  : Platform(PlatformFromEnvironment())
  , Internal(new Internals)
{
  this->DeviceIndex = DeviceFromEnvironment(); // vtkRenderWindow's member, our default
  // There is no screen: the image stays in VTK's display framebuffer.
  this->FrameBlitMode = NoBlit;
  this->ShowWindow = false;
  this->UseOffScreenBuffers = true;
  this->OwnContext = 1;
  this->SetWindowName("Lamina EGL headless");
}

//------------------------------------------------------------------------------
vtkEGLHeadlessRenderWindow::~vtkEGLHeadlessRenderWindow()
{
  this->Finalize();
}

//------------------------------------------------------------------------------
const char* vtkEGLHeadlessRenderWindow::GetPlatformInUse() const
{
  return this->Internal->PlatformName;
}

//------------------------------------------------------------------------------
bool vtkEGLHeadlessRenderWindow::InitializeContext()
{
  Internals& in = *this->Internal;
  if (in.Context != EGL_NO_CONTEXT)
  {
    return true;
  }
  if (in.Failed)
  {
    return false;
  }

  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
    eglGetProcAddress("eglGetPlatformDisplayEXT"));
  auto queryDevices =
    reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto queryDeviceString =
    reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (!getPlatformDisplay)
  {
    vtkErrorMacro("EGL has no eglGetPlatformDisplayEXT: cannot create a headless context");
    in.Failed = true;
    return false;
  }

  std::string why;
  bool ok = false;
  if (this->Platform != SURFACELESS && queryDevices)
  {
    EGLDeviceEXT devices[32];
    EGLint numDevices = 0;
    if (queryDevices(32, devices, &numDevices) && numDevices > 0)
    {
      for (EGLint i = 0; i < numDevices && !ok; ++i)
      {
        if (this->DeviceIndex >= 0 && i != this->DeviceIndex)
        {
          continue;
        }
        // On AUTO, Mesa's software device is left to the surfaceless platform below.
        const char* devExts =
          queryDeviceString ? queryDeviceString(devices[i], EGL_EXTENSIONS) : nullptr;
        if (this->Platform == AUTO && this->DeviceIndex < 0 &&
          HasExtension(devExts, "EGL_MESA_device_software"))
        {
          continue;
        }
        why += " device " + std::to_string(i);
        ok = in.TryDisplay(getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr), why);
      }
    }
    else
    {
      why += " (no EGL devices)";
    }
    if (ok)
    {
      in.PlatformName = "device";
    }
  }
  if (!ok && this->Platform != DEVICE)
  {
    why += " surfaceless";
    ok = in.TryDisplay(
      getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr), why);
    if (ok)
    {
      in.PlatformName = "surfaceless";
    }
  }
  if (!ok)
  {
    vtkErrorMacro("Could not create an EGL OpenGL 3.2 core context; tried:" << why);
    in.Failed = true;
    return false;
  }
  this->Mapped = 1;
  return true;
}

//------------------------------------------------------------------------------
void vtkEGLHeadlessRenderWindow::Initialize()
{
  if (this->InitializeContext())
  {
    this->MakeCurrent();
    if (!this->Initialized)
    {
      this->OpenGLInit();
    }
  }
}

//------------------------------------------------------------------------------
void vtkEGLHeadlessRenderWindow::Finalize()
{
  if (this->Internal->Context != EGL_NO_CONTEXT)
  {
    this->MakeCurrent();
    // Renderers, mappers and textures free their GL objects while the context is current.
    this->ReleaseGraphicsResources(this);
    this->Internal->Destroy();
  }
  this->Mapped = 0;
}

//------------------------------------------------------------------------------
void vtkEGLHeadlessRenderWindow::Render()
{
  // vtkGenericOpenGLRenderWindow::Render initializes GL before making the context current:
  // make sure there is a current context first.
  this->Initialize();
  if (this->Internal->Context == EGL_NO_CONTEXT)
  {
    return;
  }
  this->Superclass::Render();
}

//------------------------------------------------------------------------------
void vtkEGLHeadlessRenderWindow::MakeCurrent()
{
  Internals& in = *this->Internal;
  if (in.Context != EGL_NO_CONTEXT && eglGetCurrentContext() != in.Context)
  {
    if (!eglMakeCurrent(in.Display, EGL_NO_SURFACE, EGL_NO_SURFACE, in.Context))
    {
      vtkErrorMacro("eglMakeCurrent failed (EGL error " << HexCode(eglGetError()) << ")");
    }
  }
}

//------------------------------------------------------------------------------
void vtkEGLHeadlessRenderWindow::ReleaseCurrent()
{
  Internals& in = *this->Internal;
  if (in.Context != EGL_NO_CONTEXT && eglGetCurrentContext() == in.Context)
  {
    eglMakeCurrent(in.Display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
}

//------------------------------------------------------------------------------
bool vtkEGLHeadlessRenderWindow::IsCurrent()
{
  return this->Internal->Context != EGL_NO_CONTEXT &&
    eglGetCurrentContext() == this->Internal->Context;
}

//------------------------------------------------------------------------------
int vtkEGLHeadlessRenderWindow::SupportsOpenGL()
{
  return this->InitializeContext() ? 1 : 0;
}

//------------------------------------------------------------------------------
vtkTypeBool vtkEGLHeadlessRenderWindow::IsDirect()
{
  return this->Internal->Context != EGL_NO_CONTEXT ? 1 : 0;
}

//------------------------------------------------------------------------------
void* vtkEGLHeadlessRenderWindow::GetGenericContext()
{
  return this->Internal->Context;
}

//------------------------------------------------------------------------------
void* vtkEGLHeadlessRenderWindow::GetGenericDisplayId()
{
  return this->Internal->Display;
}

//------------------------------------------------------------------------------
void vtkEGLHeadlessRenderWindow::OpenGLInitContext()
{
  if (!this->Initialized)
  {
    // GLEW loads the core entry points, then asks GLX for a display that does not exist.
    const GLenum result = glewInit();
    if (result != GLEW_OK && result != GLEW_ERROR_NO_GLX_DISPLAY)
    {
      vtkErrorMacro("GLEW could not load OpenGL on the EGL context: "
        << reinterpret_cast<const char*>(glewGetErrorString(result)));
      return;
    }
    if (!GLEW_VERSION_3_2 || !glGenFramebuffers || !glBlitFramebuffer)
    {
      vtkErrorMacro("The EGL context does not provide OpenGL 3.2 core entry points");
      return;
    }
    // What vtkOpenGLRenderWindow::OpenGLInitContext does once GLEW succeeded.
    this->GlewInitValid = true;
    this->Initialized = true;
    GLfloat lineWidthRange[2] = { 1.0f, 1.0f };
    glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, lineWidthRange);
    this->MaximumHardwareLineWidth = glGetError() == GL_NO_ERROR ? lineWidthRange[1] : 1.0f;
  }
  // Initialized is set: the superclass only records the context creation time.
  this->Superclass::OpenGLInitContext();
}

//------------------------------------------------------------------------------
void vtkEGLHeadlessRenderWindow::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Platform: " << this->Platform << "\n";
  os << indent << "DeviceIndex: " << this->DeviceIndex << "\n";
  os << indent << "PlatformInUse: " << this->GetPlatformInUse() << "\n";
}
