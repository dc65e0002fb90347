/**
 * @class   vtkHeadlessRenderWindowFactory
 * @brief   Makes the render window that works on this machine: X when there is a display, EGL
 *          when there is none, OSMesa where VTK was built with it.
 *
 * Offscreen VTK programs (regression tests, batch renderers, the lamina-render CLI) call
 * CreateRenderWindow() instead of vtkRenderWindow::New(). The route is chosen by the
 * environment variable `LAMINA_WINDOW`:
 *
 * - `x`: VTK's own window from the object factory (vtkXOpenGLRenderWindow on Debian), rendering
 *   offscreen; needs a reachable X server (a desktop or Xvfb);
 * - `egl`: vtkEGLHeadlessRenderWindow, no X server needed;
 * - `osmesa`: VTK's own vtkOSOpenGLRenderWindow, where VTK was built with OSMesa
 *   (`VTK_OPENGL_HAS_OSMESA`: Lamina's third flavour, scripts/setup-osmesa.sh);
 * - unset or `auto`: `osmesa` where VTK was built with OSMesa; else `x` when `DISPLAY` names an
 *   X server that accepts a connection, else `egl`.
 *
 * A VTK built with OSMesa loads its GL entry points through OSMesa (its GLEW): there `x` and
 * `egl` are refused with an error, as `osmesa` is in a VTK without it.
 *
 * Supports: the three routes above, forced or automatic.
 */
#ifndef vtkHeadlessRenderWindowFactory_h
#define vtkHeadlessRenderWindowFactory_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h"  // for the return value
#include "vtkWrappingHints.h" // for VTK_WRAPEXCLUDE

class vtkImageData;
class vtkRenderWindow;

class LAMINAVOLUMESLICING_EXPORT vtkHeadlessRenderWindowFactory : public vtkObject
{
public:
  static vtkHeadlessRenderWindowFactory* New();
  vtkTypeMacro(vtkHeadlessRenderWindowFactory, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Window routes.
  enum Route
  {
    ROUTE_AUTO = 0,   ///< X if a display answers, else EGL
    ROUTE_X = 1,      ///< VTK's own (X) window, offscreen
    ROUTE_EGL = 2,    ///< vtkEGLHeadlessRenderWindow
    ROUTE_OSMESA = 3, ///< VTK's vtkOSOpenGLRenderWindow (a VTK built with OSMesa)
  };

  /// Whether this VTK was built with OSMesa (VTK_OPENGL_HAS_OSMESA).
  static bool HasOSMesa();

  /**
   * The route that CreateRenderWindow() takes now: LAMINA_WINDOW forced, or ROUTE_AUTO resolved
   * against the X server named by DISPLAY. Never returns ROUTE_AUTO. Returns -1 (with an error)
   * for an unknown LAMINA_WINDOW value.
   */
  static int ResolveRoute();

  /// Name of a route: "x", "egl", "osmesa", "auto".
  static const char* GetRouteName(int route);

  /**
   * A new offscreen render window on the resolved route, or nullptr (with an error naming the
   * reason) when LAMINA_WINDOW is invalid or `x` is forced with no reachable X server.
   */
  VTK_WRAPEXCLUDE static vtkSmartPointer<vtkRenderWindow> CreateRenderWindow();

  /**
   * CreateRenderWindow() as a new reference the caller owns (Delete() it): what Python calls
   * (VTK's wrappers cannot return a vtkSmartPointer; Python owns the window it gets).
   */
  VTK_NEWINSTANCE static vtkRenderWindow* NewRenderWindow();

  /**
   * A description of the window's route: "egl-device", "egl-surfaceless", "x", "osmesa", or the
   * class name for any other window. For EGL windows the platform is known once the window has
   * rendered.
   */
  static const char* DescribeRenderWindow(vtkRenderWindow* window);

  /// True when DISPLAY names an X server that accepts a connection.
  static bool IsXDisplayAvailable();

  /**
   * The window's current back-buffer pixels (no re-render) as a float RGBA image in [0, 1], row
   * 0 at the bottom: RGB as drawn (premultiplied over the background), A the window's alpha as
   * read back (ask for alpha bit planes for a meaningful one), or 1 when `alpha` is false.
   */
  VTK_WRAPEXCLUDE static vtkSmartPointer<vtkImageData> CaptureRGBA(
    vtkRenderWindow* window, bool alpha = true);

  /// CaptureRGBA() into the caller's `image` (what Python calls). False if there is no window.
  static bool CaptureRGBAInto(vtkRenderWindow* window, vtkImageData* image, bool alpha = true);

protected:
  vtkHeadlessRenderWindowFactory() = default;
  ~vtkHeadlessRenderWindowFactory() override = default;

private:
  vtkHeadlessRenderWindowFactory(const vtkHeadlessRenderWindowFactory&) = delete;
  void operator=(const vtkHeadlessRenderWindowFactory&) = delete;
};

#endif
