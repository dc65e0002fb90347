// The headless window routes: the factory picks the route LAMINA_WINDOW asks for, the window
// renders without VTK errors (no "GLEW could not be initialized"), and what it renders is right:
// VTK's GPU ray caster through a homogeneous box, face-on, against 1 - (1 - a)^(L/u).
#include "LaminaTestUtilities.h"
#include "vtkEGLHeadlessRenderWindow.h"
#include "vtkHeadlessRenderWindowFactory.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkLaminaImageIO.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

namespace
{
std::string ExpectedRoute()
{
  const char* env = std::getenv("LAMINA_WINDOW");
  return env ? env : "";
}

struct BoxScene
{
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkGPUVolumeRayCastMapper> Mapper;
  vtkNew<vtkVolumeProperty> Property;
  double Alpha = 0.1;   // opacity per unit distance
  double Length = 10.0; // 11 points with unit spacing: a box 10 units deep

  explicit BoxScene(vtkRenderWindow* window)
  {
    auto image = lamina_test::MakeConstantVolume(11, 1.0);
    this->Mapper->SetInputData(image);
    this->Mapper->SetAutoAdjustSampleDistances(0);
    this->Mapper->SetSampleDistance(0.05);
    this->Mapper->SetUseJittering(0);
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(0.0, 1.0, 1.0, 1.0);
    color->AddRGBPoint(2.0, 1.0, 1.0, 1.0);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0.0, this->Alpha);
    opacity->AddPoint(2.0, this->Alpha);
    this->Property->SetColor(color);
    this->Property->SetScalarOpacity(opacity);
    this->Property->SetScalarOpacityUnitDistance(1.0);
    this->Property->SetInterpolationTypeToLinear();
    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetProperty(this->Property);
    this->Renderer->AddVolume(this->Volume);
    this->Renderer->SetBackground(0, 0, 0);
    this->Renderer->SetBackgroundAlpha(0.0);
    window->AddRenderer(this->Renderer);
    window->SetSize(64, 64);
    window->SetAlphaBitPlanes(1);
    window->SetMultiSamples(0);
    this->Renderer->GetActiveCamera()->ParallelProjectionOn();
    this->Renderer->ResetCamera();
  }
};
}

TEST(HeadlessWindow, FactoryTakesTheRouteAskedFor)
{
  const std::string route = ExpectedRoute();
  ASSERT_TRUE(route == "egl" || route == "x" || route == "osmesa")
    << "run with LAMINA_WINDOW=egl, x or osmesa";
  EXPECT_EQ(route == "osmesa", vtkHeadlessRenderWindowFactory::HasOSMesa())
    << "the osmesa route is the one of a VTK built with OSMesa";
  auto window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
  ASSERT_NE(window, nullptr);
  if (route == "egl")
  {
    EXPECT_NE(vtkEGLHeadlessRenderWindow::SafeDownCast(window), nullptr);
    EXPECT_EQ(std::getenv("DISPLAY"), nullptr) << "the EGL route must not lean on an X server";
  }
  else if (route == "osmesa")
  {
    EXPECT_TRUE(window->IsA("vtkOSOpenGLRenderWindow")) << window->GetClassName();
    EXPECT_STREQ(vtkHeadlessRenderWindowFactory::DescribeRenderWindow(window), "osmesa");
  }
  else
  {
    EXPECT_TRUE(window->IsA("vtkXOpenGLRenderWindow")) << window->GetClassName();
  }
}

TEST(HeadlessWindow, RendersAHomogeneousBoxExactlyAndQuietly)
{
  lamina_test::CaptureVTKOutput capture;
  auto window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
  ASSERT_NE(window, nullptr);
  BoxScene scene(window);
  auto image = lamina_test::RenderRGBA(window);
  const std::string description = vtkHeadlessRenderWindowFactory::DescribeRenderWindow(window);
  std::cout << "window: " << description << "\n";
  if (ExpectedRoute() == "egl")
  {
    EXPECT_TRUE(description == "egl-surfaceless" || description == "egl-device") << description;
  }
  EXPECT_EQ(capture.Text(), "") << "VTK reported errors or warnings";

  vtkNew<vtkLaminaImageIO> io;
  io->WriteImage(
    image, lamina_test::OutputPath("HeadlessWindow-" + ExpectedRoute() + ".png").c_str());

  vtkDataArray* px = image->GetPointData()->GetScalars();
  const double exact = 1.0 - std::pow(1.0 - scene.Alpha, scene.Length / 1.0);
  // Centre pixel: white emission premultiplied over black is the opacity itself. Tolerance: the
  // 8-bit framebuffer (1/255) plus VTK's sampling of a 10-unit chord at 0.05 (at most one sample
  // more or less: 0.005 relative in optical depth).
  const vtkIdType centre = 32 * 64 + 32;
  for (int c = 0; c < 3; ++c)
  {
    EXPECT_NEAR(px->GetComponent(centre, c), exact, 0.01) << "channel " << c;
  }
  // Corner pixel: outside the box after ResetCamera's margin, so the background.
  EXPECT_NEAR(px->GetComponent(0, 0), 0.0, 1.0 / 255.0);
}

TEST(HeadlessWindow, RendersRepeatedlyAndAfterResize)
{
  auto window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
  ASSERT_NE(window, nullptr);
  BoxScene scene(window);
  auto first = lamina_test::RenderRGBA(window);
  auto second = lamina_test::RenderRGBA(window);
  vtkDataArray* a = first->GetPointData()->GetScalars();
  vtkDataArray* b = second->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < a->GetNumberOfTuples() * 4; ++i)
  {
    ASSERT_EQ(a->GetComponent(i / 4, i % 4), b->GetComponent(i / 4, i % 4)) << "value " << i;
  }
  window->SetSize(96, 80);
  auto resized = lamina_test::RenderRGBA(window);
  int dims[3];
  resized->GetDimensions(dims);
  EXPECT_EQ(dims[0], 96);
  EXPECT_EQ(dims[1], 80);
  const double exact = 1.0 - std::pow(1.0 - scene.Alpha, scene.Length);
  EXPECT_NEAR(resized->GetPointData()->GetScalars()->GetComponent(40 * 96 + 48, 0), exact, 0.01);
}

namespace
{
// Sets an environment variable for one scope, then puts the old value back.
class ScopedEnv
{
public:
  ScopedEnv(const char* name, const char* value)
    : Name(name)
  {
    const char* old = std::getenv(name);
    this->Had = old != nullptr;
    this->Old = old ? old : "";
    if (value)
    {
      setenv(name, value, 1);
    }
    else
    {
      unsetenv(name);
    }
  }
  ~ScopedEnv()
  {
    if (this->Had)
    {
      setenv(this->Name.c_str(), this->Old.c_str(), 1);
    }
    else
    {
      unsetenv(this->Name.c_str());
    }
  }

private:
  std::string Name, Old;
  bool Had = false;
};
}

TEST(HeadlessWindow, AutomaticRouteFollowsTheDisplay)
{
  lamina_test::CaptureVTKOutput capture; // the invalid value below warns on purpose
  ScopedEnv route("LAMINA_WINDOW", "auto");
  if (vtkHeadlessRenderWindowFactory::HasOSMesa())
  {
    // A VTK built with OSMesa: OSMesa whatever the display; EGL and X refused, naming why.
    ScopedEnv display("DISPLAY", ":4711");
    EXPECT_EQ(
      vtkHeadlessRenderWindowFactory::ResolveRoute(), vtkHeadlessRenderWindowFactory::ROUTE_OSMESA);
    for (const char* other : { "egl", "x" })
    {
      ScopedEnv forced("LAMINA_WINDOW", other);
      EXPECT_EQ(vtkHeadlessRenderWindowFactory::CreateRenderWindow(), nullptr) << other;
    }
    EXPECT_NE(capture.Text().find("built with OSMesa"), std::string::npos) << capture.Text();
    ScopedEnv bogus("LAMINA_WINDOW", "wayland");
    EXPECT_EQ(vtkHeadlessRenderWindowFactory::ResolveRoute(), -1);
    return;
  }
  {
    // A VTK without OSMesa refuses the osmesa route, naming what is missing.
    ScopedEnv forced("LAMINA_WINDOW", "osmesa");
    EXPECT_EQ(
      vtkHeadlessRenderWindowFactory::ResolveRoute(), vtkHeadlessRenderWindowFactory::ROUTE_OSMESA);
    EXPECT_EQ(vtkHeadlessRenderWindowFactory::CreateRenderWindow(), nullptr);
    EXPECT_NE(capture.Text().find("without OSMesa"), std::string::npos) << capture.Text();
  }
  {
    ScopedEnv display("DISPLAY", nullptr);
    EXPECT_EQ(
      vtkHeadlessRenderWindowFactory::ResolveRoute(), vtkHeadlessRenderWindowFactory::ROUTE_EGL);
  }
  {
    // A display no server answers: EGL, not VTK's X window (which would abort on it).
    ScopedEnv display("DISPLAY", ":4711");
    EXPECT_EQ(
      vtkHeadlessRenderWindowFactory::ResolveRoute(), vtkHeadlessRenderWindowFactory::ROUTE_EGL);
    ScopedEnv forced("LAMINA_WINDOW", "x");
    EXPECT_EQ(vtkHeadlessRenderWindowFactory::CreateRenderWindow(), nullptr);
  }
  if (ExpectedRoute() == "x")
  {
    // Under Xvfb the display answers, so auto picks X.
    EXPECT_EQ(
      vtkHeadlessRenderWindowFactory::ResolveRoute(), vtkHeadlessRenderWindowFactory::ROUTE_X);
  }
  ScopedEnv bogus("LAMINA_WINDOW", "wayland");
  EXPECT_EQ(vtkHeadlessRenderWindowFactory::ResolveRoute(), -1);
  EXPECT_EQ(vtkHeadlessRenderWindowFactory::CreateRenderWindow(), nullptr);
  EXPECT_NE(capture.Text().find("wayland"), std::string::npos) << "the warning names the value";
}

TEST(HeadlessWindow, EachEGLPlatformRendersTheSameImage)
{
  if (ExpectedRoute() != "egl")
  {
    GTEST_SKIP() << "EGL platforms are tested on the egl route";
  }
  // The device platform on Mesa's software device exercises the code path GPUs take.
  vtkSmartPointer<vtkImageData> images[2];
  std::string renderers[2];
  const int platforms[2] = { vtkEGLHeadlessRenderWindow::DEVICE,
    vtkEGLHeadlessRenderWindow::SURFACELESS };
  const char* names[2] = { "device", "surfaceless" };
  for (int i = 0; i < 2; ++i)
  {
    vtkNew<vtkEGLHeadlessRenderWindow> window;
    window->SetPlatform(platforms[i]);
    BoxScene scene(window);
    images[i] = lamina_test::RenderRGBA(window);
    EXPECT_STREQ(window->GetPlatformInUse(), names[i]);
    const std::string report = window->ReportCapabilities();
    const std::size_t at = report.find("OpenGL renderer string:");
    renderers[i] = at == std::string::npos ? "" : report.substr(at, report.find('\n', at) - at);
  }
  vtkDataArray* a = images[0]->GetPointData()->GetScalars();
  vtkDataArray* b = images[1]->GetPointData()->GetScalars();
  ASSERT_EQ(a->GetNumberOfTuples(), b->GetNumberOfTuples());
  // The box is there (not two equal empty pictures).
  int lit = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    lit += a->GetComponent(i, 0) > 0.1 ? 1 : 0;
  }
  EXPECT_GT(lit, a->GetNumberOfTuples() / 20) << "the box covers part of the window";
  std::cout << "device: " << renderers[0] << "; surfaceless: " << renderers[1] << "\n";
  if (renderers[0].empty() || renderers[0] != renderers[1])
  {
    // Two rasterizers (a GPU's device beside Mesa's software surfaceless platform) need not
    // agree bit for bit: both rendered the box, which is what this test can hold there.
    std::cout << "the platforms render through different GL renderers: not compared\n";
    return;
  }
  // The same rasterizer through both platforms: the same picture, bit for bit, every channel.
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      ASSERT_EQ(a->GetComponent(i, c), b->GetComponent(i, c)) << "pixel " << i << " c" << c;
    }
  }
}
