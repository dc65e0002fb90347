#include "BenchCommon.h"

#include "vtkHeadlessRenderWindowFactory.h"

#include "vtkCamera.h"
#include "vtkCullerCollection.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtk_glew.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

namespace lamina_bench
{
namespace
{
const double Pi = 3.14159265358979323846;
}

std::string Setting::Label() const
{
  std::ostringstream s;
  s << this->Mapper << " ";
  if (this->PerVoxel > 0.0)
  {
    s << this->PerVoxel << "/voxel ";
  }
  else
  {
    s << "auto ";
  }
  s << this->Interpolation;
  return s.str();
}

double CoveredRMSE(double rmse, int size, double covered)
{
  return covered > 0 ? rmse * std::sqrt(static_cast<double>(size) * size / covered) : rmse;
}

double Point::CoveredRMSE(int size) const
{
  return lamina_bench::CoveredRMSE(this->RMSE, size, this->CoveredPixels);
}

double CountCovered(vtkImageData* reference)
{
  double covered = 0.0;
  vtkDataArray* ra = reference->GetPointData()->GetScalars();
  for (vtkIdType t = 0; t < ra->GetNumberOfTuples(); ++t)
  {
    covered += ra->GetComponent(t, 3) > 0.0 ? 1.0 : 0.0;
  }
  return covered;
}

double Median(std::vector<double> v)
{
  if (v.empty())
  {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double PeakRSSMiB()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0; // KiB on Linux
}

double OrbitAzimuth(int step)
{
  return 30.0 + 10.0 * step;
}

void Place(vtkCamera* camera, vtkImageData* image, int step)
{
  double b[6];
  image->GetBounds(b);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double r = 0.5 *
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
      (b[5] - b[4]) * (b[5] - b[4]));
  const double az = OrbitAzimuth(step) * Pi / 180.0, el = 20.0 * Pi / 180.0;
  const double d = 2.5 * r / std::sin(15.0 * Pi / 180.0) * 0.5;
  camera->SetFocalPoint(c);
  camera->SetPosition(c[0] + d * std::sin(az) * std::cos(el), c[1] + d * std::sin(el),
    c[2] + d * std::cos(az) * std::cos(el));
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->SetViewAngle(30.0);
  camera->SetClippingRange(0.5 * (d - r), d + 2.0 * r);
}

vtkSmartPointer<vtkRenderWindow> MakeWindow(int size, vtkRenderer* renderer)
{
  vtkSmartPointer<vtkRenderWindow> window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
  if (!window)
  {
    std::cerr << "lamina-bench: no render window could be created\n";
    return nullptr;
  }
  window->SetSize(size, size);
  window->SetMultiSamples(0);
  window->SetAlphaBitPlanes(1);
  renderer->SetBackground(0.0, 0.0, 0.0);
  renderer->SetBackgroundAlpha(0.0);
  window->AddRenderer(renderer);
  return window;
}

void TimedFrame(vtkRenderWindow* window, unsigned int query, double& wall, double& gpu)
{
  window->MakeCurrent();
  glBeginQuery(GL_TIME_ELAPSED, query);
  const auto t0 = std::chrono::steady_clock::now();
  window->Render();
  window->MakeCurrent();
  glEndQuery(GL_TIME_ELAPSED);
  glFinish();
  wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  GLuint64 ns = 0;
  glGetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
  gpu = static_cast<double>(ns) * 1e-9;
}

bool OpenTimedWindow(int size, TimedWindow& timed)
{
  timed.Renderer = vtkSmartPointer<vtkRenderer>::New();
  timed.Renderer->GetCullers()->RemoveAllItems(); // the mapper's own culling is measured
  timed.Window = MakeWindow(size, timed.Renderer);
  if (!timed.Window)
  {
    return false;
  }
  timed.Window->Render();
  timed.Window->MakeCurrent();
  timed.GLRenderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  glGenQueries(1, &timed.Query);
  return true;
}

void CloseTimedWindow(TimedWindow& timed)
{
  timed.Window->MakeCurrent();
  glDeleteQueries(1, &timed.Query);
}

bool TimeOrbit(TimedWindow& timed, vtkImageData* image, int frames,
  const std::function<void(int)>& before, const std::function<bool(int)>& after, OrbitTimes& times)
{
  std::vector<double> walls, gpus;
  for (int f = 0; f <= frames; ++f)
  {
    Place(timed.Renderer->GetActiveCamera(), image, f);
    if (before)
    {
      before(f);
    }
    double wall = 0, gpu = 0;
    TimedFrame(timed.Window, timed.Query, wall, gpu);
    if (!after(f))
    {
      return false;
    }
    if (f == 0)
    {
      continue;
    }
    walls.push_back(wall);
    gpus.push_back(gpu);
  }
  times.Wall = Median(walls);
  times.GPU = Median(gpus);
  return true;
}
}
