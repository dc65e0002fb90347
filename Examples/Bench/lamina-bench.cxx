// lamina-bench: run time against error, Lamina's slicing mapper beside VTK's ray casters.
//
// For each scene and window size it sweeps the settings of vtkTextureSliceVolumeMapper (mode,
// slices per voxel, interpolation) and of vtkGPUVolumeRayCastMapper and
// vtkFixedPointVolumeRayCastMapper (samples per voxel), and records for each, in one run: the
// median and spread of the frame time over a camera orbit after a warm-up frame (wall time, and
// GPU time from a GL_TIME_ELAPSED query around the frame), the process's peak memory, the
// texture bytes Lamina holds, and the error of the first orbit frame against the fp64 reference
// integrator (RMSE and max abs; Lamina's float output, VTK's 8-bit window). A roofline
// micro-benchmark gives the machine's time to draw and blend full-window quads sampling a 3D and
// a 2D-array texture with a trivial shader.
//
// Outputs in --out DIR: bench.csv and bench.json (every point, with the machine, GL renderer,
// date and settings), summary.md (per scene: for each VTK setting, the fastest Lamina setting at
// least as accurate and the ratio of their times; the roofline ratios), and per scene and size
// a picture plot-<scene>-<size>.png: error against time, log-log, one mark per setting, the
// Pareto front of each mapper as a line, drawn with VTK's own charts (vtkChartXY) offscreen.
//
// Usage: lamina-bench [--quick | --tiny] [--out DIR] [--frames N] [--scene NAME]...
//                     [--size N]... [--interpolation nearest|linear]
//        lamina-bench --skipping | --regions [--out DIR] [--frames N] [--size N]
//   (default: the full sweep, hours on a CPU renderer; --quick: a few minutes; --tiny: seconds,
//   for the smoke test; --quick sweeps wavelet-128, marschner-lobb and mri-ch2 unless --scene
//   names others). Exit code 2 on a bad argument, 1 on a rendering failure.
#include "vtkHeadlessRenderWindowFactory.h"
#include "vtkLaminaImageCompare.h"
#include "vtkMarschnerLobbSource.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkVolumeReferenceIntegrator.h"

#include "vtkAxis.h"
#include "vtkCamera.h"
#include "vtkChartLegend.h"
#include "vtkChartXY.h"
#include "vtkColorTransferFunction.h"
#include "vtkContextScene.h"
#include "vtkContextView.h"
#include "vtkContourValues.h"
#include "vtkCullerCollection.h"
#include "vtkDoubleArray.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkFloatArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPNGWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlot.h"
#include "vtkPlotPoints.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkRTAnalyticSource.h"
#include "vtkRegionOfInterestSurface.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkTextProperty.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"
#include "vtk_glew.h"

#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/utsname.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace
{
const double Pi = 3.14159265358979323846;

struct Options
{
  std::string Level = "full"; // full | quick | tiny
  std::string Out = "bench-out";
  int Frames = 0;                  // orbit frames after the warm-up (0: the level's default)
  std::vector<std::string> Scenes; // only these scenes (of the full set)
  std::vector<int> Sizes;          // only these window sizes
  std::vector<std::string> Interpolations; // only these interpolations
  bool Skipping = false;                   // the work-skipping experiment instead of the sweep
  bool Regions = false;                    // the region-of-interest experiment instead
};

struct Setting
{
  // slice2d | slice3d | gpu-raycast | cpu-raycast; slice2d-pre | slice3d-pre: pre-integrated
  std::string Mapper;
  double PerVoxel; // slices (samples) per voxel spacing; 0: the slicing mapper chooses
  std::string Interpolation;
  std::string Label() const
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
  bool Slicing() const { return this->Mapper.rfind("slice", 0) == 0; }
  bool AxisAligned() const { return this->Mapper.rfind("slice2d", 0) == 0; }
  bool PreIntegrated() const { return this->Slicing() && this->Mapper.size() > 7; }
};

struct Scene
{
  std::string Name;
  vtkSmartPointer<vtkImageData> Image;
  vtkSmartPointer<vtkVolumeProperty> Property[2]; // nearest, linear
};

struct Point
{
  std::string Scene;
  int Size = 0;
  Setting S;
  double MedianWall = 0, MinWall = 0, MaxWall = 0, MedianGPU = -1;
  double RMSE = 0, MaxError = 0;
  double PeakRSSMiB = 0, TextureMiB = -1;
  int Slices = -1;
  double CoveredPixels = 0;
  double ChosenPerVoxel = 0, EstimatedError = -1; // slicing: the still frame's, the estimate's
  // Slicing, linear interpolation: each orbit frame's time, covered RMSE against that frame's
  // own reference, and (automatic count) its choice, estimate and whether it estimated.
  std::vector<double> FrameWall, FrameCoveredRMSE, FrameChosen, FrameEstimate;
  std::vector<int> FrameEstimated;
  // The RMSE over the pixels the reference covers (the automatic slice count's target metric).
  double CoveredRMSE(int size) const;
};

// An RMSE over a size x size picture taken over the `covered` pixels only (all of them when none
// is covered).
double CoveredRMSE(double rmse, int size, double covered)
{
  return covered > 0 ? rmse * std::sqrt(static_cast<double>(size) * size / covered) : rmse;
}

double Point::CoveredRMSE(int size) const
{
  return ::CoveredRMSE(this->RMSE, size, this->CoveredPixels);
}

// The pixels a reference covers (alpha above zero).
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

vtkSmartPointer<vtkImageData> Wavelet(int n)
{
  vtkNew<vtkRTAnalyticSource> source;
  source->SetWholeExtent(-n / 2 + 1, n / 2, -n / 2 + 1, n / 2, -n / 2 + 1, n / 2);
  source->SetCenter(0.5, 0.5, 0.5);
  source->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(source->GetOutput());
  // The wavelet's features scale with its extent: keep them per voxel.
  return image;
}

vtkSmartPointer<vtkImageData> Field(
  int n, double lo, double hi, const std::function<double(double, double, double)>& f)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  const double h = (hi - lo) / (n - 1);
  image->SetOrigin(lo, lo, lo);
  image->SetSpacing(h, h, h);
  vtkNew<vtkFloatArray> s;
  s->SetName("f");
  s->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        s->SetValue((static_cast<vtkIdType>(k) * n + j) * n + i,
          static_cast<float>(f(lo + h * i, lo + h * j, lo + h * k)));
      }
    }
  }
  image->GetPointData()->SetScalars(s);
  return image;
}

// mricron-data's ch2.nii.gz (a T1 MRI, 181 x 217 x 181), or nullptr where it is not installed.
vtkSmartPointer<vtkImageData> ReadMRI()
{
  const char* mri = "/usr/share/mricron/templates/ch2.nii.gz";
  if (!std::ifstream(mri).good())
  {
    return nullptr;
  }
  vtkNew<vtkNIFTIImageReader> reader;
  reader->SetFileName(mri);
  reader->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(reader->GetOutput());
  return image;
}

// Six small Gaussian blobs in an empty 128^3 box.
vtkSmartPointer<vtkImageData> Sparse128()
{
  return Field(128, 0.0, 127.0,
    [](double x, double y, double z)
    {
      const double c[6][3] = { { 20, 30, 40 }, { 100, 25, 60 }, { 64, 64, 64 }, { 30, 100, 90 },
        { 95, 95, 20 }, { 70, 20, 110 } };
      double v = 0.0;
      for (const auto& p : c)
      {
        const double r2 =
          (x - p[0]) * (x - p[0]) + (y - p[1]) * (y - p[1]) + (z - p[2]) * (z - p[2]);
        v += std::exp(-r2 / 50.0);
      }
      return v;
    });
}

// A colour ramp and an opacity ramp over the scene's range (opacity per voxel spacing).
void MakeProperties(Scene& scene, double lowOpacityAt, double maxOpacity)
{
  double range[2];
  scene.Image->GetPointData()->GetScalars()->GetRange(range);
  const double w = range[1] - range[0];
  double* spacing = scene.Image->GetSpacing();
  for (int k = 0; k < 2; ++k)
  {
    vtkNew<vtkColorTransferFunction> colour;
    colour->AddRGBPoint(range[0], 0.23, 0.30, 0.75);
    colour->AddRGBPoint(range[0] + 0.5 * w, 0.87, 0.87, 0.87);
    colour->AddRGBPoint(range[1], 0.71, 0.02, 0.15);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(range[0], 0.0);
    opacity->AddPoint(range[0] + lowOpacityAt * w, 0.0);
    opacity->AddPoint(range[1], maxOpacity);
    auto p = vtkSmartPointer<vtkVolumeProperty>::New();
    p->SetColor(colour);
    p->SetScalarOpacity(opacity);
    p->SetScalarOpacityUnitDistance(std::min(spacing[0], std::min(spacing[1], spacing[2])));
    p->SetInterpolationType(k ? VTK_LINEAR_INTERPOLATION : VTK_NEAREST_INTERPOLATION);
    scene.Property[k] = p;
  }
}

std::vector<Scene> MakeScenes(const std::string& level, bool named)
{
  std::vector<Scene> scenes;
  auto add = [&](const std::string& name, vtkSmartPointer<vtkImageData> image, double lowAt,
               double maxOpacity)
  {
    Scene s;
    s.Name = name;
    s.Image = image;
    MakeProperties(s, lowAt, maxOpacity);
    scenes.push_back(s);
  };
  if (level == "tiny")
  {
    add("wavelet-32", Wavelet(32), 0.3, 0.15);
    return scenes;
  }
  add("wavelet-128", Wavelet(128), 0.3, 0.08);
  vtkNew<vtkMarschnerLobbSource> marschnerLobb; // 41^3, f_M = 6, alpha = 0.25
  marschnerLobb->Update();
  add("marschner-lobb", marschnerLobb->GetOutput(), 0.45, 0.5);
  if (auto image = ReadMRI())
  {
    add("mri-ch2", image, 0.15, 0.2);
  }
  if (level == "quick" && !named)
  {
    return scenes;
  }
  add("wavelet-256", Wavelet(256), 0.3, 0.05);
  // Sparse: six small Gaussian blobs in an empty 128^3 box (under 10% non-empty).
  add("sparse-128", Sparse128(), 0.05, 0.6);
  return scenes;
}

std::vector<Setting> MakeSettings(const std::string& level)
{
  std::vector<double> rates = { 0.125, 0.25, 0.5, 1, 2, 4, 8 };
  std::vector<std::string> interpolations = { "nearest", "linear" };
  std::vector<double> cpuRates = { 1, 2 };
  if (level == "quick")
  {
    rates = { 0.125, 0.25, 0.5, 1, 2, 4 };
    interpolations = { "linear" };
    cpuRates = { 1 };
  }
  else if (level == "tiny")
  {
    rates = { 1 };
    interpolations = { "linear" };
    cpuRates = { 1 };
  }
  std::vector<Setting> settings;
  for (const std::string& interpolation : interpolations)
  {
    // Every slicing setting before VTK's ray casters: frames drawn after those were seen to run
    // slower in the same window, whatever the setting.
    for (const char* mapper : { "slice2d", "slice3d" })
    {
      for (double r : rates)
      {
        settings.push_back({ mapper, r, interpolation });
      }
    }
    if (level != "tiny" && interpolation == "linear")
    {
      // Pre-integrated, and the mapper's own choice (SetSlicesPerVoxel(0), both schemes).
      for (const char* mapper : { "slice2d-pre", "slice3d-pre" })
      {
        for (double r : rates)
        {
          if (r >= 0.25 && r <= 4)
          {
            settings.push_back({ mapper, r, interpolation });
          }
        }
      }
      for (const char* mapper : { "slice2d", "slice3d", "slice2d-pre", "slice3d-pre" })
      {
        settings.push_back({ mapper, 0.0, interpolation });
      }
    }
    for (double r : rates)
    {
      settings.push_back({ "gpu-raycast", r, interpolation });
    }
    for (double r : cpuRates)
    {
      settings.push_back({ "cpu-raycast", r, interpolation });
    }
  }
  return settings;
}

// The orbit's azimuth at `step`, degrees.
double OrbitAzimuth(int step)
{
  return 30.0 + 10.0 * step;
}

// Camera on an orbit around the volume: azimuth OrbitAzimuth(step), elevation 20, perspective,
// at 2.5 bounding radii.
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

vtkSmartPointer<vtkVolumeMapper> MakeMapper(const Setting& s, vtkImageData* image)
{
  double* spacing = image->GetSpacing();
  const double minSpacing = std::min(spacing[0], std::min(spacing[1], spacing[2]));
  const float distance = static_cast<float>(minSpacing / s.PerVoxel);
  vtkSmartPointer<vtkVolumeMapper> mapper;
  if (s.Slicing())
  {
    auto m = vtkSmartPointer<vtkTextureSliceVolumeMapper>::New();
    m->SetSlicingMode(s.AxisAligned() ? vtkTextureSliceVolumeMapper::AXIS_ALIGNED
                                      : vtkTextureSliceVolumeMapper::VIEW_ALIGNED);
    m->SetSlicesPerVoxel(s.PerVoxel);
    m->SetPreIntegration(s.PreIntegrated());
    mapper = m;
  }
  else if (s.Mapper == "gpu-raycast")
  {
    auto m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
    m->SetAutoAdjustSampleDistances(0);
    m->SetLockSampleDistanceToInputSpacing(0);
    m->SetUseJittering(0);
    m->SetSampleDistance(distance);
    mapper = m;
  }
  else
  {
    auto m = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
    m->SetAutoAdjustSampleDistances(0);
    m->SetLockSampleDistanceToInputSpacing(0);
    m->SetSampleDistance(distance);
    m->SetInteractiveSampleDistance(distance);
    m->SetImageSampleDistance(1.0f);
    mapper = m;
  }
  mapper->SetInputData(image);
  return mapper;
}

// A headless size x size window (no multisampling, alpha planes) showing `renderer` over a
// transparent black background, or nullptr (with a message) where none can be made.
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

// One frame, timed: wall time to completion and GPU time from a GL_TIME_ELAPSED query around it.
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

// The roofline: seconds per fragment to draw and blend full-window quads sampling a 3D texture
// (or a 2D array) with a trivial shader into an RGBA32F target, as Lamina's slices are.
double Roofline(vtkOpenGLRenderWindow* window, int size, bool array)
{
  window->MakeCurrent();
  window->GetShaderCache()->ReleaseCurrentShader(); // VTK must not think its program is bound
  GLint alignment = 4;
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
  const int n = 64, quads = 128;
  std::vector<unsigned short> texels(static_cast<size_t>(n) * n * n);
  for (size_t i = 0; i < texels.size(); ++i)
  {
    texels[i] = static_cast<unsigned short>((i * 2654435761u) >> 16);
  }
  const GLenum target = array ? GL_TEXTURE_2D_ARRAY : GL_TEXTURE_3D;
  GLuint tex = 0, fbo = 0, colour = 0, vao = 0;
  glGenTextures(1, &tex);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(target, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(target, 0, GL_R16, n, n, n, 0, GL_RED, GL_UNSIGNED_SHORT, texels.data());
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glGenTextures(1, &colour);
  glBindTexture(GL_TEXTURE_2D, colour);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, size, size, 0, GL_RGBA, GL_FLOAT, nullptr);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
  glBindTexture(target, tex);
  const char* vs = "#version 150\nout vec2 uv;\nvoid main(){ vec2 p = vec2((gl_VertexID & 1) * "
                   "2 - 1, (gl_VertexID >> 1) * 2 - 1); uv = 0.5 * p + 0.5; gl_Position = "
                   "vec4(p, 0.0, 1.0); }\n";
  const std::string fs = std::string("#version 150\nin vec2 uv;\nout vec4 colour;\nuniform ") +
    (array ? "sampler2DArray" : "sampler3D") +
    " volume;\nuniform float r;\nvoid main(){ float s = texture(volume, vec3(uv, " +
    (array ? "r * 64.0" : "r") + ")).r; colour = vec4(s, s, s, s) * 0.01; }\n";
  auto compile = [](GLenum type, const char* source)
  {
    GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    return shader;
  };
  GLuint program = glCreateProgram();
  GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs.c_str());
  glAttachShader(program, v);
  glAttachShader(program, f);
  glLinkProgram(program);
  glUseProgram(program);
  glUniform1i(glGetUniformLocation(program, "volume"), 0);
  const GLint rLocation = glGetUniformLocation(program, "r");
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glViewport(0, 0, size, size);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glFinish();
  const auto t0 = std::chrono::steady_clock::now();
  for (int q = 0; q < quads; ++q)
  {
    glUniform1f(rLocation, (q + 0.5f) / quads);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }
  glFinish();
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  glDisable(GL_BLEND);
  glBindVertexArray(0);
  glDeleteVertexArrays(1, &vao);
  glUseProgram(0);
  glDeleteProgram(program);
  glDeleteShader(v);
  glDeleteShader(f);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &colour);
  glDeleteTextures(1, &tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  // VTK tracks some of this state itself: tell it to forget what it cached.
  window->GetState()->ResetGLActiveTexture();
  window->GetState()->ResetFramebufferBindings();
  window->GetState()->ResetGLViewportState();
  window->GetState()->ResetGLBlendFuncState();
  window->GetState()->ResetEnumState(GL_BLEND);
  window->GetState()->ResetEnumState(GL_DEPTH_TEST);
  window->GetState()->ResetEnumState(GL_SCISSOR_TEST);
  return seconds / (static_cast<double>(quads) * size * size);
}

// The Pareto front (fastest first): points no faster point beats in error.
std::vector<const Point*> Front(std::vector<const Point*> points)
{
  std::sort(points.begin(), points.end(),
    [](const Point* a, const Point* b) { return a->MedianWall < b->MedianWall; });
  std::vector<const Point*> front;
  double best = std::numeric_limits<double>::max();
  for (const Point* p : points)
  {
    if (p->RMSE < best)
    {
      front.push_back(p);
      best = p->RMSE;
    }
  }
  return front;
}

// Error against time, log-log, one mark per setting, each mapper's Pareto front as a line.
bool Plot(const std::vector<Point>& points, const std::string& title, const std::string& path)
{
  vtkNew<vtkContextView> view;
  vtkSmartPointer<vtkRenderWindow> window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
  if (!window)
  {
    return false;
  }
  window->SetSize(900, 600);
  view->SetRenderWindow(window);
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(title);
  chart->SetShowLegend(true);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("median frame time (s)");
  chart->GetAxis(vtkAxis::LEFT)->SetTitle("RMSE against the fp64 reference");
  chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(true);
  chart->GetAxis(vtkAxis::LEFT)->SetLogScale(true);
  const std::map<std::string, std::array<unsigned char, 3>> colours = {
    { "slice2d", { 0, 114, 178 } }, { "slice3d", { 213, 94, 0 } },
    { "slice2d-pre", { 86, 180, 233 } }, { "slice3d-pre", { 230, 159, 0 } },
    { "gpu-raycast", { 0, 158, 115 } }, { "cpu-raycast", { 120, 120, 120 } }
  };
  for (const auto& entry : colours)
  {
    std::vector<const Point*> mine;
    for (const Point& p : points)
    {
      if (p.S.Mapper == entry.first && p.RMSE > 0.0 && p.MedianWall > 0.0)
      {
        mine.push_back(&p);
      }
    }
    if (mine.empty())
    {
      continue;
    }
    const auto& c = entry.second;
    auto table = [](const std::vector<const Point*>& ps)
    {
      vtkNew<vtkTable> t;
      vtkNew<vtkDoubleArray> x, y;
      x->SetName("time");
      y->SetName("rmse");
      for (const Point* p : ps)
      {
        x->InsertNextValue(p->MedianWall);
        y->InsertNextValue(p->RMSE);
      }
      t->AddColumn(x);
      t->AddColumn(y);
      return vtkSmartPointer<vtkTable>(t);
    };
    auto marks = table(mine);
    vtkPlot* points2 = chart->AddPlot(vtkChart::POINTS);
    points2->SetInputData(marks, 0, 1);
    points2->SetColor(c[0], c[1], c[2], 255);
    points2->SetLabel(entry.first);
    static_cast<vtkPlotPoints*>(points2)->SetMarkerStyle(
      entry.first.rfind("slice", 0) == 0 ? vtkPlotPoints::CIRCLE : vtkPlotPoints::SQUARE);
    static_cast<vtkPlotPoints*>(points2)->SetMarkerSize(9.0);
    const std::vector<const Point*> frontPoints = Front(mine);
    if (frontPoints.size() < 2)
    {
      continue; // a front of one point is its mark
    }
    auto front = table(frontPoints);
    vtkPlot* line = chart->AddPlot(vtkChart::LINE);
    line->SetInputData(front, 0, 1);
    line->SetColor(c[0], c[1], c[2], 255);
    line->SetWidth(2.0);
    line->SetLabel(entry.first + " front");
  }
  window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(grab->GetOutputPort());
  writer->SetFileName(path.c_str());
  writer->Write();
  return writer->GetErrorCode() == 0;
}

// The work-skipping experiment (issue 8): for a sparse scene and dense ones, the slicing mapper
// (view-aligned, 1 slice per voxel, linear) with empty-space skipping on and off: median wall
// and GPU time over a camera orbit, the image difference between the two, the visible blocks and
// regions; the sparse scene also bricked under a budget (non-empty bricks); the frames that have
// nothing to draw (a transparent transfer function, the camera turned away from the volume, an
// isosurface without values) against a normal frame; and the volume bytes the orbit's camera
// moves uploaded. Writes skipping.csv and skipping.md.
int RunSkipping(const Options& o)
{
  const int size = o.Sizes.empty() ? 512 : o.Sizes[0];
  const int frames = o.Frames > 0 ? o.Frames : 5;
  struct Case
  {
    std::string Name;
    vtkSmartPointer<vtkImageData> Image;
    double LowAt, MaxOpacity;
    vtkIdType Budget;
  };
  std::vector<Case> cases;
  cases.push_back({ "sparse-128", Sparse128(), 0.05, 0.6, vtkIdType(1) << 30 });
  cases.push_back({ "sparse-128 bricked", cases.back().Image, 0.05, 0.6, vtkIdType(2) << 20 });
  cases.push_back({ "wavelet-128", Wavelet(128), 0.3, 0.08, vtkIdType(1) << 30 });
  if (auto image = ReadMRI())
  {
    cases.push_back({ "mri-ch2", image, 0.15, 0.2, vtkIdType(1) << 30 });
  }
  vtkNew<vtkRenderer> renderer;
  renderer->GetCullers()->RemoveAllItems(); // the mapper's own culling is measured
  vtkSmartPointer<vtkRenderWindow> window = MakeWindow(size, renderer);
  if (!window)
  {
    return 1;
  }
  window->Render();
  window->MakeCurrent();
  const std::string glRenderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  unsigned int query = 0;
  glGenQueries(1, &query);
  std::ofstream csv(o.Out + "/skipping.csv");
  csv << "scene,case,median_wall_s,median_gpu_s,visible_blocks,blocks,regions,bricks_drawn,"
         "bricks,volume_bytes_uploaded_after_first,rmse_vs_unskipped,max_vs_unskipped\n";
  std::ostringstream md;
  md << "# Work skipped (lamina-bench --skipping)\n\nMachine: " << glRenderer << ", " << size
     << "^2, perspective orbit of " << frames
     << " frames after a warm-up (10 degrees apart), slice3d, 1 slice per voxel, linear. Times "
        "are medians.\n\n"
     << "| scene | visible blocks | regions | bricks drawn | skipping off: wall / GPU s | on: "
        "wall / GPU s | speed-up (wall) | image on vs off: RMSE / max | bytes uploaded by camera "
        "moves |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  struct Run
  {
    double Wall = 0, GPU = 0;
    vtkSmartPointer<vtkImageData> First;
    int Visible = 0, Blocks = 0, Regions = 0, BricksDrawn = 0, Bricks = 0;
    long long UploadedAfterFirst = 0;
  };
  auto run = [&](const Case& c, vtkVolumeProperty* property, bool skipping,
               const std::function<void(vtkTextureSliceVolumeMapper*, vtkVolumeProperty*)>& tweak)
  {
    Run r;
    auto mapper = vtkSmartPointer<vtkTextureSliceVolumeMapper>::New();
    mapper->SetInputData(c.Image);
    mapper->SetEmptySpaceSkipping(skipping);
    mapper->SetMaxMemoryInBytes(c.Budget);
    mapper->AutoAdjustSlicesOff();
    mapper->KeepFloatResultOn();
    vtkNew<vtkVolumeProperty> p;
    p->DeepCopy(property);
    if (tweak)
    {
      tweak(mapper, p);
    }
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(p);
    renderer->AddVolume(volume);
    std::vector<double> walls, gpus;
    for (int f = 0; f <= frames; ++f)
    {
      Place(renderer->GetActiveCamera(), c.Image, f);
      if (tweak)
      {
        tweak(mapper, nullptr); // a camera change, where the case asks for one
      }
      double wall = 0, gpu = 0;
      TimedFrame(window, query, wall, gpu);
      vtkTextureSliceRenderStatistics* s = mapper->GetLastRenderStatistics();
      if (f == 0)
      {
        r.First = vtkSmartPointer<vtkImageData>::New();
        r.First->DeepCopy(mapper->GetFloatResult());
        r.Visible = s->GetVisibleBlocks();
        r.Blocks = s->GetNumberOfBlocks();
        r.Regions = s->GetRegionsDrawn();
        r.BricksDrawn = s->GetBricksDrawn();
        r.Bricks = s->GetNumberOfBricks();
        continue;
      }
      r.UploadedAfterFirst += s->GetVolumeBytesUploaded();
      walls.push_back(wall);
      gpus.push_back(gpu);
    }
    renderer->RemoveVolume(volume);
    mapper->ReleaseGraphicsResources(window);
    r.Wall = Median(walls);
    r.GPU = Median(gpus);
    return r;
  };
  double normalFrame = -1.0, normalGPU = -1.0;
  for (const Case& c : cases)
  {
    Scene scene;
    scene.Name = c.Name;
    scene.Image = c.Image;
    MakeProperties(scene, c.LowAt, c.MaxOpacity);
    const Run off = run(c, scene.Property[1], false, nullptr);
    const Run on = run(c, scene.Property[1], true, nullptr);
    vtkNew<vtkLaminaImageCompare> cmp;
    cmp->Compare(on.First, off.First);
    std::cerr << c.Name << ": off " << off.Wall << " s, on " << on.Wall << " s ("
              << off.Wall / on.Wall << "x), " << on.Visible << " of " << on.Blocks
              << " blocks visible, image RMSE " << cmp->GetRMSE() << " max "
              << cmp->GetMaxAbsError() << "\n";
    for (const auto& entry : { std::make_pair("off", &off), std::make_pair("on", &on) })
    {
      const Run& r = *entry.second;
      csv << c.Name << ",skipping " << entry.first << "," << r.Wall << "," << r.GPU << ","
          << r.Visible << "," << r.Blocks << "," << r.Regions << "," << r.BricksDrawn << ","
          << r.Bricks << "," << r.UploadedAfterFirst << ","
          << (entry.second == &on ? cmp->GetRMSE() : 0.0) << ","
          << (entry.second == &on ? cmp->GetMaxAbsError() : 0.0) << "\n";
    }
    md << "| " << c.Name << " | " << on.Visible << " of " << on.Blocks << " | " << on.Regions
       << " | " << on.BricksDrawn << " of " << on.Bricks << " | " << off.Wall << " / " << off.GPU
       << " | " << on.Wall << " / " << on.GPU << " | " << off.Wall / on.Wall << "x | "
       << cmp->GetRMSE() << " / " << cmp->GetMaxAbsError() << " | " << on.UploadedAfterFirst
       << " |\n";
    if (c.Name == "wavelet-128")
    {
      normalFrame = on.Wall;
      normalGPU = on.GPU;
    }
  }
  // Early termination off and on: the dense scenes, and the MRI with an opaque skin.
  md
    << "\n| early termination | off: wall / GPU s | on: wall / GPU s | speed-up (wall) | "
       "pixels terminated | image on vs off: RMSE / max |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const Case& c : cases)
  {
    if (c.Name != "wavelet-128" && c.Name != "mri-ch2")
    {
      continue;
    }
    for (double maxOpacity : { c.MaxOpacity, 1.0 })
    {
      if (c.Name == "wavelet-128" && maxOpacity == 1.0)
      {
        continue;
      }
      Scene scene;
      scene.Image = c.Image;
      MakeProperties(scene, c.LowAt, maxOpacity);
      long long terminated = 0;
      const Run off = run(c, scene.Property[1], true,
        [](vtkTextureSliceVolumeMapper* m, vtkVolumeProperty* p)
        {
          if (p)
          {
            m->EarlyTerminationOff();
          }
        });
      const Run on = run(c, scene.Property[1], true,
        [&](vtkTextureSliceVolumeMapper* m, vtkVolumeProperty* p)
        {
          if (!p)
          {
            terminated =
              std::max<long long>(terminated, m->GetLastRenderStatistics()->GetTerminatedPixels());
          }
        });
      vtkNew<vtkLaminaImageCompare> cmp;
      cmp->Compare(on.First, off.First);
      const std::string label = c.Name + (maxOpacity == 1.0 ? " opaque" : "");
      std::cerr << label << " early termination: off " << off.Wall << " s, on " << on.Wall << " s ("
                << off.Wall / on.Wall << "x), max " << cmp->GetMaxAbsError() << "\n";
      md << "| " << label << " | " << off.Wall << " / " << off.GPU << " | " << on.Wall << " / "
         << on.GPU << " | " << off.Wall / on.Wall << "x | " << terminated << " | " << cmp->GetRMSE()
         << " / " << cmp->GetMaxAbsError() << " |\n";
      csv << label << ",termination off," << off.Wall << "," << off.GPU << ",,,,,,,0,0\n";
      csv << label << ",termination on," << on.Wall << "," << on.GPU << ",,,,,,," << cmp->GetRMSE()
          << "," << cmp->GetMaxAbsError() << "\n";
    }
  }
  // Nothing to draw, on the wavelet.
  const Case& wavelet = cases[2];
  Scene scene;
  scene.Image = wavelet.Image;
  MakeProperties(scene, wavelet.LowAt, wavelet.MaxOpacity);
  md << "\n| nothing to draw (wavelet-128) | wall s | GPU s | of a normal frame (wall) |\n"
        "| --- | --- | --- | --- |\n| a normal frame | "
     << normalFrame << " | " << normalGPU << " | 1 |\n";
  const std::pair<const char*,
    std::function<void(vtkTextureSliceVolumeMapper*, vtkVolumeProperty*)>>
    nothing[] = {
      { "a transparent transfer function",
        [](vtkTextureSliceVolumeMapper*, vtkVolumeProperty* p)
        {
          if (p)
          {
            vtkNew<vtkPiecewiseFunction> none;
            none->AddPoint(-1e30, 0.0);
            none->AddPoint(1e30, 0.0);
            p->SetScalarOpacity(none);
          }
        } },
      { "the camera turned away",
        [&](vtkTextureSliceVolumeMapper*, vtkVolumeProperty* p)
        {
          if (!p)
          {
            renderer->GetActiveCamera()->Yaw(180.0);
          }
        } },
      { "an isosurface without values",
        [](vtkTextureSliceVolumeMapper* m, vtkVolumeProperty* p)
        {
          if (p)
          {
            m->SetBlendModeToIsoSurface();
            p->GetIsoSurfaceValues()->SetNumberOfContours(0);
          }
        } },
    };
  for (const auto& n : nothing)
  {
    const Run r = run(wavelet, scene.Property[1], true, n.second);
    std::cerr << n.first << ": " << r.Wall << " s (" << r.Wall / normalFrame
              << " of a normal frame)\n";
    csv << wavelet.Name << "," << n.first << "," << r.Wall << "," << r.GPU << "," << r.Visible
        << "," << r.Blocks << "," << r.Regions << "," << r.BricksDrawn << "," << r.Bricks << ","
        << r.UploadedAfterFirst << ",0,0\n";
    md << "| " << n.first << " | " << r.Wall << " | " << r.GPU << " | " << r.Wall / normalFrame
       << " |\n";
  }
  window->MakeCurrent();
  glDeleteQueries(1, &query);
  std::ofstream(o.Out + "/skipping.md") << md.str();
  std::cerr << "lamina-bench: wrote " << o.Out << "/skipping.csv and skipping.md\n";
  return 0;
}

// The region-of-interest experiment (issue 11): the wavelet 128^3 (slice3d, 2 slices per voxel,
// linear, dense: every block visible) drawn whole and inside spheres of shrinking radius about
// its centre (closed vtkPolyData regions): median wall and GPU time over a camera orbit, slices
// and vertices drawn, the crossings peeled, against the region's share of the volume. Writes
// regions.csv and regions.md.
int RunRegions(const Options& o)
{
  const int size = o.Sizes.empty() ? 512 : o.Sizes[0];
  const int frames = o.Frames > 0 ? o.Frames : 5;
  Scene scene;
  scene.Name = "wavelet-128";
  scene.Image = Wavelet(128);
  MakeProperties(scene, 0.3, 0.08);
  double b[6];
  scene.Image->GetBounds(b);
  const double centre[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double half = 0.5 * (b[1] - b[0]);
  const double boxVolume = (b[1] - b[0]) * (b[3] - b[2]) * (b[5] - b[4]);
  vtkNew<vtkRenderer> renderer;
  renderer->GetCullers()->RemoveAllItems();
  vtkSmartPointer<vtkRenderWindow> window = MakeWindow(size, renderer);
  if (!window)
  {
    return 1;
  }
  window->Render();
  window->MakeCurrent();
  const std::string glRenderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  unsigned int query = 0;
  glGenQueries(1, &query);
  std::ofstream csv(o.Out + "/regions.csv");
  csv << "region,volume_fraction,median_wall_s,median_gpu_s,slices,vertices,crossings\n";
  std::ostringstream md;
  md << "# Cost against the region of interest's volume (lamina-bench --regions)\n\nMachine: "
     << glRenderer << ", " << size << "^2, wavelet 128^3, slice3d, 2 slices per voxel, linear, "
     << "perspective orbit of " << frames
     << " frames after a warm-up (10 degrees apart); regions: spheres (vtkSphereSource, 64 x 64) "
        "about the volume centre. Times are medians.\n\n"
     << "| region | share of the volume | wall s | GPU s | wall / whole | slices | vertices | "
        "crossings a pixel |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  double whole = -1.0;
  for (const double fraction : { 0.0, 1.0, 0.8, 0.6, 0.4, 0.2 })
  {
    vtkSmartPointer<vtkPolyData> region;
    double share = 1.0;
    std::string name = "none (whole volume)";
    if (fraction > 0.0)
    {
      vtkNew<vtkSphereSource> sphere;
      sphere->SetCenter(centre[0], centre[1], centre[2]);
      sphere->SetRadius(fraction * half);
      sphere->SetThetaResolution(64);
      sphere->SetPhiResolution(64);
      sphere->Update();
      region = sphere->GetOutput();
      vtkNew<vtkRegionOfInterestSurface> surface;
      surface->SetRegion(region);
      if (!surface->Update())
      {
        return 1;
      }
      share = surface->GetEnclosedVolume() / boxVolume;
      std::ostringstream n;
      n << "sphere, radius " << fraction << " x half the box";
      name = n.str();
    }
    auto mapper = vtkSmartPointer<vtkTextureSliceVolumeMapper>::New();
    mapper->SetInputData(scene.Image);
    mapper->SetSlicesPerVoxel(2.0);
    mapper->AutoAdjustSlicesOff();
    mapper->SetRegionOfInterest(region);
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(scene.Property[1]);
    renderer->AddVolume(volume);
    std::vector<double> walls, gpus;
    int slices = 0, crossings = 0;
    vtkIdType vertices = 0;
    for (int f = 0; f <= frames; ++f)
    {
      Place(renderer->GetActiveCamera(), scene.Image, f);
      double wall = 0, gpu = 0;
      TimedFrame(window, query, wall, gpu);
      vtkTextureSliceRenderStatistics* st = mapper->GetLastRenderStatistics();
      if (!st->GetRendered())
      {
        std::cerr << "lamina-bench: the " << name << " frame failed\n";
        return 1;
      }
      if (f == 0)
      {
        slices = st->GetSlicesDrawn();
        vertices = st->GetVerticesDrawn();
        crossings = st->GetRegionLayers();
        continue;
      }
      walls.push_back(wall);
      gpus.push_back(gpu);
    }
    renderer->RemoveVolume(volume);
    mapper->ReleaseGraphicsResources(window);
    const double wall = Median(walls), gpu = Median(gpus);
    if (whole < 0.0)
    {
      whole = wall;
    }
    std::cerr << name << ": share " << share << ", " << wall << " s (" << wall / whole
              << " of the whole), " << slices << " slices\n";
    csv << '"' << name << "\"," << share << "," << wall << "," << gpu << "," << slices << ","
        << vertices << "," << crossings << "\n";
    md << "| " << name << " | " << std::setprecision(3) << share << " | " << wall << " | " << gpu
       << " | " << wall / whole << " | " << slices << " | " << vertices << " | " << crossings
       << " |\n";
  }
  window->MakeCurrent();
  glDeleteQueries(1, &query);
  std::ofstream(o.Out + "/regions.md") << md.str();
  std::cerr << "lamina-bench: wrote " << o.Out << "/regions.csv and regions.md\n";
  return 0;
}

int Usage(const std::string& message)
{
  std::cerr << "lamina-bench: " << message
            << "\nusage: lamina-bench [--quick | --tiny] [--out DIR] [--frames N] [--scene NAME]..."
               " [--size N]... [--interpolation nearest|linear]\n"
               "       lamina-bench --skipping [--out DIR] [--frames N] [--size N]\n"
               "       lamina-bench --regions [--out DIR] [--frames N] [--size N]\n"
               "scenes: wavelet-128 marschner-lobb mri-ch2 wavelet-256 sparse-128\n";
  return 2;
}
}

int main(int argc, char* argv[])
{
  Options o;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--quick" || a == "--tiny")
    {
      o.Level = a.substr(2);
    }
    else if (a == "--skipping")
    {
      o.Skipping = true;
    }
    else if (a == "--regions")
    {
      o.Regions = true;
    }
    else if (a == "--out" && i + 1 < argc)
    {
      o.Out = argv[++i];
    }
    else if (a == "--frames" && i + 1 < argc)
    {
      char* end = nullptr;
      const long n = std::strtol(argv[++i], &end, 10);
      if (!end || *end || n < 1 || n > 1000)
      {
        return Usage(std::string("--frames '") + argv[i] + "': expected 1..1000");
      }
      o.Frames = static_cast<int>(n);
    }
    else if (a == "--scene" && i + 1 < argc)
    {
      o.Scenes.push_back(argv[++i]);
    }
    else if (a == "--size" && i + 1 < argc)
    {
      char* end = nullptr;
      const long n = std::strtol(argv[++i], &end, 10);
      if (!end || *end || n < 16 || n > 8192)
      {
        return Usage(std::string("--size '") + argv[i] + "': expected 16..8192 pixels");
      }
      o.Sizes.push_back(static_cast<int>(n));
    }
    else if (a == "--interpolation" && i + 1 < argc)
    {
      const std::string v = argv[++i];
      if (v != "nearest" && v != "linear")
      {
        return Usage("--interpolation '" + v + "': expected nearest or linear");
      }
      o.Interpolations.push_back(v);
    }
    else
    {
      return Usage("unknown argument '" + a + "'");
    }
  }
  if (mkdir(o.Out.c_str(), 0755) != 0 && errno != EEXIST)
  {
    return Usage("--out '" + o.Out + "': cannot create the folder");
  }
  if (o.Skipping)
  {
    return RunSkipping(o);
  }
  if (o.Regions)
  {
    return RunRegions(o);
  }
  nlohmann::json meta;
  const int frames =
    o.Frames > 0 ? o.Frames : (o.Level == "full" ? 8 : (o.Level == "quick" ? 3 : 1));
  const std::vector<int> sizes = !o.Sizes.empty() ? o.Sizes
    : o.Level == "full"                           ? std::vector<int>{ 512, 1024 }
    : o.Level == "quick"                          ? std::vector<int>{ 512 }
                                                  : std::vector<int>{ 64 };
  std::vector<Scene> scenes;
  for (const Scene& s : MakeScenes(o.Level, !o.Scenes.empty()))
  {
    if (o.Scenes.empty() || std::find(o.Scenes.begin(), o.Scenes.end(), s.Name) != o.Scenes.end())
    {
      scenes.push_back(s);
    }
  }
  if (scenes.empty())
  {
    return Usage("--scene: none of the named scenes is in this level's set");
  }
  std::vector<Setting> settings;
  for (const Setting& s : MakeSettings(o.Level))
  {
    if (o.Interpolations.empty() ||
      std::find(o.Interpolations.begin(), o.Interpolations.end(), s.Interpolation) !=
        o.Interpolations.end())
    {
      settings.push_back(s);
    }
  }
  if (settings.empty())
  {
    return Usage("--interpolation: no setting of this level uses it");
  }
  meta["settings"] = nlohmann::json::array();
  for (const Setting& s : settings)
  {
    meta["settings"].push_back(s.Label());
  }

  std::vector<Point> points;
  {
    utsname u{};
    uname(&u);
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string line, model;
    while (std::getline(cpuinfo, line))
    {
      if (line.rfind("model name", 0) == 0)
      {
        model = line.substr(line.find(':') + 2);
        break;
      }
    }
    const std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    meta["date"] = date;
    meta["machine"] = std::string(u.nodename) + " " + u.machine + ", " + model + ", " +
      std::to_string(std::thread::hardware_concurrency()) + " threads";
    meta["level"] = o.Level;
    meta["frames_after_warmup"] = frames;
    meta["window_sizes"] = sizes;
  }
  const int total = static_cast<int>(scenes.size() * sizes.size() * settings.size());
  int done = 0;
  std::map<int, double> roofline3D, roofline2D;
  const auto start = std::chrono::steady_clock::now();
  for (const Scene& scene : scenes)
  {
    for (int size : sizes)
    {
      vtkNew<vtkRenderer> renderer;
      vtkSmartPointer<vtkRenderWindow> window = MakeWindow(size, renderer);
      if (!window)
      {
        return 1;
      }
      window->Render();
      auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window);
      if (!meta.contains("gl_renderer"))
      {
        window->MakeCurrent();
        meta["gl_renderer"] = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
        meta["gl_version"] = reinterpret_cast<const char*>(glGetString(GL_VERSION));
      }
      if (!roofline3D.count(size) && gl)
      {
        roofline3D[size] = Roofline(gl, size, false);
        roofline2D[size] = Roofline(gl, size, true);
        std::cerr << "roofline " << size << "^2: " << roofline3D[size] * 1e9
                  << " ns per fragment (3D texture), " << roofline2D[size] * 1e9 << " (2D array)\n";
      }
      unsigned int query = 0;
      window->MakeCurrent();
      glGenQueries(1, &query);
      // The reference of orbit frame `step` with property k (null when the integrator fails).
      auto renderReference = [&](int step, int k) -> vtkSmartPointer<vtkImageData>
      {
        Place(renderer->GetActiveCamera(), scene.Image, step);
        vtkNew<vtkVolumeReferenceIntegrator> ref;
        ref->SetInputData(scene.Image);
        ref->SetVolumeProperty(scene.Property[k]);
        ref->SetCamera(renderer->GetActiveCamera());
        ref->SetImageSize(size, size);
        if (!ref->Render())
        {
          std::cerr << "lamina-bench: the reference integrator failed on " << scene.Name << "\n";
          return nullptr;
        }
        auto image = vtkSmartPointer<vtkImageData>::New();
        image->DeepCopy(ref->GetOutput());
        return image;
      };
      // The references of the orbit's first frame, per interpolation, and the pixels they cover.
      vtkSmartPointer<vtkImageData> reference[2];
      double referenceCovered[2] = { 0.0, 0.0 };
      for (int k = 0; k < 2; ++k)
      {
        bool needed = false;
        for (const Setting& s : settings)
        {
          needed = needed || (s.Interpolation == "linear") == (k == 1);
        }
        if (!needed)
        {
          continue;
        }
        const auto t0 = std::chrono::steady_clock::now();
        reference[k] = renderReference(0, k);
        if (!reference[k])
        {
          return 1;
        }
        referenceCovered[k] = CountCovered(reference[k]);
        std::cerr << scene.Name << " " << size << "^2: reference (" << (k ? "linear" : "nearest")
                  << ") in "
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
                  << " s\n";
      }
      // With an automatic slice count in the sweep, the references of every orbit frame too
      // (linear interpolation): where the count lands is judged frame by frame, each frame
      // against the fixed settings' errors on that same frame.
      std::vector<vtkSmartPointer<vtkImageData>> frameReference;
      std::vector<double> frameCovered;
      bool automatic = false;
      for (const Setting& s : settings)
      {
        automatic = automatic || (s.Slicing() && s.PerVoxel == 0.0 && s.Interpolation == "linear");
      }
      for (int f = 1; automatic && f <= frames; ++f)
      {
        frameReference.push_back(renderReference(f, 1));
        if (!frameReference.back())
        {
          return 1;
        }
        frameCovered.push_back(CountCovered(frameReference.back()));
      }
      if (automatic)
      {
        std::cerr << scene.Name << " " << size << "^2: references of the " << frames
                  << " orbit frames\n";
      }
      for (const Setting& s : settings)
      {
        const int k = s.Interpolation == "linear" ? 1 : 0;
        vtkSmartPointer<vtkVolumeMapper> mapper = MakeMapper(s, scene.Image);
        auto* ours = vtkTextureSliceVolumeMapper::SafeDownCast(mapper);
        vtkNew<vtkVolume> volume;
        volume->SetMapper(mapper);
        volume->SetProperty(scene.Property[k]);
        renderer->AddVolume(volume);
        Point p;
        p.Scene = scene.Name;
        p.Size = size;
        p.S = s;
        // Warm-up (uploads, shader compilation), then the orbit.
        Place(renderer->GetActiveCamera(), scene.Image, 0);
        double wall = 0, gpu = 0;
        TimedFrame(window, query, wall, gpu);
        std::vector<double> walls, gpus;
        for (int f = 1; f <= frames; ++f)
        {
          Place(renderer->GetActiveCamera(), scene.Image, f);
          TimedFrame(window, query, wall, gpu);
          walls.push_back(wall);
          gpus.push_back(gpu);
          if (ours)
          {
            vtkTextureSliceRenderStatistics* st = ours->GetLastRenderStatistics();
            p.FrameChosen.push_back(st->GetSlicesPerVoxel());
            p.FrameEstimate.push_back(st->GetEstimatedError());
            p.FrameEstimated.push_back(st->GetSlicesEstimated() ? 1 : 0);
          }
        }
        p.FrameWall = walls;
        if (ours && k == 1 && !frameReference.empty())
        {
          // Each orbit frame's error, rendered again after the timing (the automatic count's
          // view cells are known by now: the same choices, nothing estimated).
          ours->KeepFloatResultOn();
          for (int f = 1; f <= frames; ++f)
          {
            Place(renderer->GetActiveCamera(), scene.Image, f);
            window->Render();
            vtkNew<vtkLaminaImageCompare> cmp;
            if (!cmp->Compare(ours->GetFloatResult(), frameReference[f - 1]))
            {
              std::cerr << "lamina-bench: " << s.Label() << ": frame " << f
                        << " cannot be compared\n";
              return 1;
            }
            p.FrameCoveredRMSE.push_back(CoveredRMSE(cmp->GetRMSE(), size, frameCovered[f - 1]));
          }
          ours->KeepFloatResultOff();
        }
        p.MedianWall = Median(walls);
        p.MinWall = *std::min_element(walls.begin(), walls.end());
        p.MaxWall = *std::max_element(walls.begin(), walls.end());
        p.MedianGPU = Median(gpus);
        // The error frame.
        Place(renderer->GetActiveCamera(), scene.Image, 0);
        vtkSmartPointer<vtkImageData> picture;
        if (ours)
        {
          ours->KeepFloatResultOn();
          window->Render();
          if (!ours->GetLastRenderStatistics()->GetRendered())
          {
            std::cerr << "lamina-bench: " << s.Label() << " did not render " << scene.Name << "\n";
            return 1;
          }
          picture = vtkSmartPointer<vtkImageData>::New();
          picture->DeepCopy(ours->GetFloatResult());
          p.Slices = ours->GetLastRenderStatistics()->GetSlicesDrawn();
          p.ChosenPerVoxel = ours->GetLastRenderStatistics()->GetSlicesPerVoxel();
          p.EstimatedError = ours->GetLastRenderStatistics()->GetEstimatedError();
          p.TextureMiB = (ours->GetLastRenderStatistics()->GetVolumeTextureBytes() +
                           (s.AxisAligned() ? 4.0 : 3.0) * 16.0 * size * size) /
            (1024.0 * 1024.0);
        }
        else
        {
          window->Render();
          picture = vtkHeadlessRenderWindowFactory::CaptureRGBA(window);
        }
        vtkNew<vtkLaminaImageCompare> cmp;
        if (!reference[k] || !cmp->Compare(picture, reference[k]))
        {
          std::cerr << "lamina-bench: " << s.Label() << ": the picture cannot be compared\n";
          return 1;
        }
        p.RMSE = cmp->GetRMSE();
        p.MaxError = cmp->GetMaxAbsError();
        p.CoveredPixels = referenceCovered[k];
        p.PeakRSSMiB = PeakRSSMiB();
        renderer->RemoveVolume(volume);
        mapper->ReleaseGraphicsResources(window);
        points.push_back(p);
        ++done;
        std::cerr << "[" << done << "/" << total << "] " << scene.Name << " " << size << "^2 "
                  << s.Label() << ": " << std::setprecision(3) << p.MedianWall << " s (GPU "
                  << p.MedianGPU << "), RMSE " << p.RMSE << ", max " << p.MaxError << "; "
                  << std::setprecision(4)
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
                  << " s elapsed\n";
      }
      window->MakeCurrent();
      glDeleteQueries(1, &query);
    }
  }

  // CSV and JSON.
  std::ofstream csv(o.Out + "/bench.csv");
  csv << "# lamina-bench " << meta["level"].get<std::string>() << ", "
      << meta["date"].get<std::string>() << ", " << meta["machine"].get<std::string>() << ", "
      << meta["gl_renderer"].get<std::string>() << "\n";
  csv << "scene,size,mapper,per_voxel,interpolation,median_wall_s,min_wall_s,max_wall_s,"
         "median_gpu_s,rmse,max_abs_error,peak_rss_mib,texture_mib,slices,covered_pixels,"
         "seconds_per_fragment\n";
  nlohmann::json json;
  json["meta"] = meta;
  json["roofline_s_per_fragment"] = nlohmann::json::object();
  for (const auto& r : roofline3D)
  {
    json["roofline_s_per_fragment"][std::to_string(r.first)] = { { "texture3d", r.second },
      { "array2d", roofline2D[r.first] } };
  }
  for (const Point& p : points)
  {
    const double perFragment = p.Slices > 0 && p.CoveredPixels > 0
      ? p.MedianGPU / (static_cast<double>(p.Slices) * p.CoveredPixels)
      : -1.0;
    csv << p.Scene << "," << p.Size << "," << p.S.Mapper << "," << p.S.PerVoxel << ","
        << p.S.Interpolation << "," << p.MedianWall << "," << p.MinWall << "," << p.MaxWall << ","
        << p.MedianGPU << "," << p.RMSE << "," << p.MaxError << "," << p.PeakRSSMiB << ","
        << p.TextureMiB << "," << p.Slices << "," << p.CoveredPixels << "," << perFragment << "\n";
    json["points"].push_back({ { "scene", p.Scene }, { "size", p.Size }, { "mapper", p.S.Mapper },
      { "per_voxel", p.S.PerVoxel }, { "interpolation", p.S.Interpolation },
      { "median_wall_s", p.MedianWall }, { "min_wall_s", p.MinWall }, { "max_wall_s", p.MaxWall },
      { "median_gpu_s", p.MedianGPU }, { "rmse", p.RMSE }, { "max_abs_error", p.MaxError },
      { "peak_rss_mib", p.PeakRSSMiB }, { "texture_mib", p.TextureMiB }, { "slices", p.Slices },
      { "covered_pixels", p.CoveredPixels }, { "seconds_per_fragment", perFragment },
      { "chosen_per_voxel", p.ChosenPerVoxel }, { "estimated_error", p.EstimatedError } });
  }
  std::ofstream(o.Out + "/bench.json") << json.dump(2) << "\n";

  // The summary and the pictures.
  std::ofstream md(o.Out + "/summary.md");
  md << "lamina-bench " << o.Level << ", " << meta["date"].get<std::string>() << "; "
     << meta["machine"].get<std::string>() << "; " << meta["gl_renderer"].get<std::string>()
     << "; median of " << frames << " orbit frames after a warm-up.\n\n";
  for (const Scene& scene : scenes)
  {
    for (int size : sizes)
    {
      std::vector<Point> mine;
      for (const Point& p : points)
      {
        if (p.Scene == scene.Name && p.Size == size)
        {
          mine.push_back(p);
        }
      }
      const std::string name = scene.Name + "-" + std::to_string(size);
      if (!Plot(mine, scene.Name + ", " + std::to_string(size) + "x" + std::to_string(size),
            o.Out + "/plot-" + name + ".png"))
      {
        std::cerr << "lamina-bench: the plot of " << name << " could not be written\n";
        return 1;
      }
      md << "### " << scene.Name << ", " << size << "²\n\n"
         << "| VTK setting | its time s | its RMSE | fastest Lamina setting at least as accurate "
            "| its time s | its RMSE | VTK time / Lamina time |\n"
         << "| --- | --- | --- | --- | --- | --- | --- |\n";
      for (const Point& v : mine)
      {
        if (v.S.Mapper.rfind("slice", 0) == 0)
        {
          continue;
        }
        const Point* best = nullptr;
        for (const Point& l : mine)
        {
          if (l.S.Mapper.rfind("slice", 0) == 0 && l.RMSE <= v.RMSE &&
            (!best || l.MedianWall < best->MedianWall))
          {
            best = &l;
          }
        }
        md << "| " << v.S.Label() << " | " << std::setprecision(3) << v.MedianWall << " | "
           << v.RMSE << " | ";
        if (best)
        {
          md << best->S.Label() << " | " << best->MedianWall << " | " << best->RMSE << " | "
             << std::setprecision(2) << v.MedianWall / best->MedianWall << " |\n";
        }
        else
        {
          md << "none | | | |\n";
        }
      }
      // Our time per fragment against the roofline (GPU time / (slices x covered pixels)).
      double bestRatio = 0.0;
      std::string bestLabel;
      for (const Point& l : mine)
      {
        if (l.Slices > 0 && l.CoveredPixels > 0 && l.MedianGPU > 0)
        {
          const double perFragment =
            l.MedianGPU / (static_cast<double>(l.Slices) * l.CoveredPixels);
          const double ratio =
            perFragment / (l.S.AxisAligned() ? roofline2D[size] : roofline3D[size]);
          if (bestLabel.empty() || ratio < bestRatio)
          {
            bestRatio = ratio;
            bestLabel = l.S.Label();
          }
        }
      }
      md << "\nRoofline (" << size << "²): " << std::setprecision(3) << roofline3D[size] * 1e9
         << " ns per fragment sampling a 3D texture, " << roofline2D[size] * 1e9
         << " ns a 2D array; Lamina's best time per fragment (GPU time / (slices × covered "
            "pixels)) is "
         << bestRatio << "× it (" << bestLabel << ").\n\n";
      // Where the automatic slice count lands: against the fastest fixed setting of the same
      // mapper whose error over the covered pixels meets the same target.
      const double target = vtkNew<vtkTextureSliceVolumeMapper>()->GetTargetError();
      bool header = false;
      for (const Point& a : mine)
      {
        if (!a.S.Slicing() || a.S.PerVoxel > 0.0)
        {
          continue;
        }
        if (!header)
        {
          md << "Automatic slice count (target RMSE " << target
             << " over the covered pixels):\n\n| mapper | chose /voxel | estimate | its RMSE "
                "(covered) | its time s | fastest fixed setting meeting the target | its time "
                "s | time ratio | slices ratio |\n| --- | --- | --- | --- | --- | --- | --- | --- "
                "| --- "
                "|\n";
          header = true;
        }
        const Point* best = nullptr;
        for (const Point& l : mine)
        {
          if (l.S.Mapper == a.S.Mapper && l.S.PerVoxel > 0.0 &&
            l.S.Interpolation == a.S.Interpolation && l.CoveredRMSE(size) <= target &&
            (!best || l.MedianWall < best->MedianWall))
          {
            best = &l;
          }
        }
        md << "| " << a.S.Mapper << " | " << a.ChosenPerVoxel << " | " << a.EstimatedError << " | "
           << a.CoveredRMSE(size) << " | " << a.MedianWall << " | ";
        if (best)
        {
          // The time ratio includes the estimator's work on the orbit's frames (a new view cell
          // every 18 degrees); the slices ratio is the choice against that setting's rate.
          md << best->S.Label() << " | " << best->MedianWall << " | "
             << a.MedianWall / best->MedianWall << " | " << a.ChosenPerVoxel / best->S.PerVoxel
             << " |\n";
        }
        else
        {
          md << "none in the sweep | | | |\n";
        }
      }
      if (header)
      {
        md << "\n";
      }
      // Frame by frame: each orbit frame's choice against the fastest fixed setting of the same
      // mapper whose error on that frame meets the target, both timed on that frame.
      header = false;
      for (const Point& a : mine)
      {
        if (!a.S.Slicing() || a.S.PerVoxel > 0.0 || a.FrameCoveredRMSE.empty())
        {
          continue;
        }
        if (!header)
        {
          md << "Frame by frame (each orbit frame against its own reference; the time includes "
                "the estimator's work where the frame entered a new view cell):\n\n| mapper | "
                "frame (azimuth) | chose /voxel | estimated | estimate | its RMSE (covered) | its "
                "time s | fastest fixed setting meeting the target there | its time s | time "
                "ratio | slices ratio |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | "
                "--- | --- |\n";
          header = true;
        }
        for (size_t f = 0; f < a.FrameCoveredRMSE.size(); ++f)
        {
          const Point* best = nullptr;
          for (const Point& l : mine)
          {
            if (l.S.Mapper == a.S.Mapper && l.S.PerVoxel > 0.0 &&
              l.S.Interpolation == a.S.Interpolation && f < l.FrameCoveredRMSE.size() &&
              l.FrameCoveredRMSE[f] <= target && (!best || l.FrameWall[f] < best->FrameWall[f]))
            {
              best = &l;
            }
          }
          md << "| " << a.S.Mapper << " | " << f + 1 << " ("
             << OrbitAzimuth(static_cast<int>(f) + 1) << "°) | " << a.FrameChosen[f] << " | "
             << (a.FrameEstimated[f] ? "yes" : "no") << " | " << a.FrameEstimate[f] << " | "
             << a.FrameCoveredRMSE[f] << " | " << a.FrameWall[f] << " | ";
          if (best)
          {
            md << best->S.Label() << " | " << best->FrameWall[f] << " | "
               << a.FrameWall[f] / best->FrameWall[f] << " | "
               << a.FrameChosen[f] / best->S.PerVoxel << " |\n";
          }
          else
          {
            md << "none in the sweep | | | |\n";
          }
        }
      }
      if (header)
      {
        md << "\n";
      }
    }
  }
  std::cerr << "lamina-bench: wrote " << o.Out << "/bench.csv, bench.json, summary.md and "
            << scenes.size() * sizes.size() << " plots in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s\n";
  return 0;
}
