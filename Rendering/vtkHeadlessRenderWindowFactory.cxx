#include "vtkHeadlessRenderWindowFactory.h"

#include "vtkDataArray.h"
#include "vtkEGLHeadlessRenderWindow.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderingOpenGLConfigure.h" // VTK_OPENGL_HAS_OSMESA, VTK_USE_X
#include "vtkVersionMacros.h"
#include "vtkWindowToImageFilter.h"
#ifdef VTK_OPENGL_HAS_OSMESA
#include "vtkOSOpenGLRenderWindow.h"
#endif

#include <X11/Xlib.h> // to ask whether DISPLAY answers before VTK's X window aborts on it

#include <cstdlib>
#include <cstring>

vtkStandardNewMacro(vtkHeadlessRenderWindowFactory);

//------------------------------------------------------------------------------
bool vtkHeadlessRenderWindowFactory::IsXDisplayAvailable()
{
  const char* name = std::getenv("DISPLAY");
  if (!name || !*name)
  {
    return false;
  }
  Display* dpy = XOpenDisplay(name);
  if (!dpy)
  {
    return false;
  }
  XCloseDisplay(dpy);
  return true;
}

//------------------------------------------------------------------------------
bool vtkHeadlessRenderWindowFactory::HasOSMesa()
{
#ifdef VTK_OPENGL_HAS_OSMESA
  return true;
#else
  return false;
#endif
}

//------------------------------------------------------------------------------
int vtkHeadlessRenderWindowFactory::ResolveRoute()
{
  const char* env = std::getenv("LAMINA_WINDOW");
  if (!env || !*env || std::strcmp(env, "auto") == 0)
  {
    // A VTK built with OSMesa takes its GL entry points from OSMesa: its own window only.
    if (HasOSMesa())
    {
      return ROUTE_OSMESA;
    }
    return IsXDisplayAvailable() ? ROUTE_X : ROUTE_EGL;
  }
  if (std::strcmp(env, "x") == 0)
  {
    return ROUTE_X;
  }
  if (std::strcmp(env, "egl") == 0)
  {
    return ROUTE_EGL;
  }
  if (std::strcmp(env, "osmesa") == 0)
  {
    return ROUTE_OSMESA;
  }
  vtkGenericWarningMacro("LAMINA_WINDOW='" << env
                                           << "' is not one of auto, x, egl, osmesa: cannot "
                                              "choose a render window");
  return -1;
}

//------------------------------------------------------------------------------
const char* vtkHeadlessRenderWindowFactory::GetRouteName(int route)
{
  switch (route)
  {
    case ROUTE_X:
      return "x";
    case ROUTE_EGL:
      return "egl";
    case ROUTE_OSMESA:
      return "osmesa";
    case ROUTE_AUTO:
      return "auto";
    default:
      return "invalid";
  }
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkRenderWindow> vtkHeadlessRenderWindowFactory::CreateRenderWindow()
{
  const int route = ResolveRoute();
  if (route == ROUTE_OSMESA)
  {
#ifdef VTK_OPENGL_HAS_OSMESA
    vtkSmartPointer<vtkRenderWindow> window = vtkSmartPointer<vtkOSOpenGLRenderWindow>::New();
    window->SetOffScreenRendering(1);
    return window;
#else
    vtkGenericWarningMacro("LAMINA_WINDOW=osmesa but this VTK " << VTK_VERSION
                                                                << " was built without OSMesa "
                                                                   "(VTK_OPENGL_HAS_OSMESA): use "
                                                                   "egl or x");
    return nullptr;
#endif
  }
  if (HasOSMesa())
  {
    // GLEW in such a VTK loads GL through OSMesaGetProcAddress: an EGL or X context would get
    // OSMesa's entry points.
    vtkGenericWarningMacro("LAMINA_WINDOW=" << GetRouteName(route)
                                            << " but this VTK was built with OSMesa, whose GL "
                                               "entry points only an OSMesa context takes: use "
                                               "osmesa");
    return nullptr;
  }
  if (route == ROUTE_EGL)
  {
    return vtkSmartPointer<vtkEGLHeadlessRenderWindow>::New();
  }
  if (route == ROUTE_X)
  {
    if (!IsXDisplayAvailable())
    {
      const char* name = std::getenv("DISPLAY");
      vtkGenericWarningMacro("LAMINA_WINDOW=x but the X display '"
        << (name ? name : "") << "' does not accept a connection (start Xvfb, or use egl)");
      return nullptr;
    }
    vtkSmartPointer<vtkRenderWindow> window = vtkSmartPointer<vtkRenderWindow>::New();
    window->SetOffScreenRendering(1);
    return window;
  }
  return nullptr;
}

//------------------------------------------------------------------------------
const char* vtkHeadlessRenderWindowFactory::DescribeRenderWindow(vtkRenderWindow* window)
{
  if (!window)
  {
    return "none";
  }
  if (auto* egl = vtkEGLHeadlessRenderWindow::SafeDownCast(window))
  {
    const char* platform = egl->GetPlatformInUse();
    if (std::strcmp(platform, "device") == 0)
    {
      return "egl-device";
    }
    if (std::strcmp(platform, "surfaceless") == 0)
    {
      return "egl-surfaceless";
    }
    return "egl";
  }
  if (window->IsA("vtkXOpenGLRenderWindow"))
  {
    return "x";
  }
  if (window->IsA("vtkOSOpenGLRenderWindow"))
  {
    return "osmesa";
  }
  return window->GetClassName();
}

//------------------------------------------------------------------------------
void vtkHeadlessRenderWindowFactory::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Route now: " << GetRouteName(ResolveRoute()) << "\n";
}

//------------------------------------------------------------------------------
vtkRenderWindow* vtkHeadlessRenderWindowFactory::NewRenderWindow()
{
  vtkSmartPointer<vtkRenderWindow> window = CreateRenderWindow();
  if (window)
  {
    window->Register(nullptr); // the caller's reference
  }
  return window;
}

bool vtkHeadlessRenderWindowFactory::CaptureRGBAInto(
  vtkRenderWindow* window, vtkImageData* image, bool alpha)
{
  if (!window || !image)
  {
    vtkGenericWarningMacro("CaptureRGBAInto needs a window and an image (given "
      << (window ? "a window" : "no window") << " and " << (image ? "an image" : "no image")
      << ")");
    return false;
  }
  image->ShallowCopy(CaptureRGBA(window, alpha));
  return true;
}

vtkSmartPointer<vtkImageData> vtkHeadlessRenderWindowFactory::CaptureRGBA(
  vtkRenderWindow* window, bool alpha)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGBA();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  vtkImageData* raw = grab->GetOutput();
  int dims[3];
  raw->GetDimensions(dims);
  vtkDataArray* in = raw->GetPointData()->GetScalars();
  vtkNew<vtkFloatArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(in->GetNumberOfTuples());
  for (vtkIdType i = 0; i < in->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      rgba->SetComponent(i, c, in->GetComponent(i, c) / 255.0);
    }
    rgba->SetComponent(i, 3, alpha ? in->GetComponent(i, 3) / 255.0 : 1.0);
  }
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetDimensions(dims[0], dims[1], 1);
  out->GetPointData()->SetScalars(rgba);
  return out;
}
