// lamina-bench's sweep (BenchExperiments.h): every scene, window size and setting of the level.
#include "BenchSweep.h"
#include "BenchExperiments.h"
#include "BenchOptions.h"
#include "BenchRoofline.h"
#include "BenchScenes.h"

#include "vtkHeadlessRenderWindowFactory.h"
#include "vtkLaminaImageCompare.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkVolumeReferenceIntegrator.h"

#include "vtkCamera.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace lamina_bench
{
namespace
{
// The level's frames, sizes, scenes and settings, as the options narrow them; false (with `rc`
// Usage's exit code) where they leave no scene or no setting.
bool PlanSweep(const Options& o, Sweep& sweep, int& rc)
{
  sweep.Frames = o.Frames > 0 ? o.Frames : (o.Level == "full" ? 8 : (o.Level == "quick" ? 3 : 1));
  sweep.Sizes = !o.Sizes.empty() ? o.Sizes
    : o.Level == "full"          ? std::vector<int>{ 512, 1024 }
    : o.Level == "quick"         ? std::vector<int>{ 512 }
                                 : std::vector<int>{ 64 };
  for (const Scene& s : MakeScenes(o.Level, !o.Scenes.empty()))
  {
    if (o.Scenes.empty() || std::find(o.Scenes.begin(), o.Scenes.end(), s.Name) != o.Scenes.end())
    {
      sweep.Scenes.push_back(s);
    }
  }
  if (sweep.Scenes.empty())
  {
    rc = Usage("--scene: none of the named scenes is in this level's set");
    return false;
  }
  for (const Setting& s : MakeSettings(o.Level))
  {
    if (o.Interpolations.empty() ||
      std::find(o.Interpolations.begin(), o.Interpolations.end(), s.Interpolation) !=
        o.Interpolations.end())
    {
      sweep.Settings.push_back(s);
    }
  }
  if (sweep.Settings.empty())
  {
    rc = Usage("--interpolation: no setting of this level uses it");
    return false;
  }
  sweep.Meta["settings"] = nlohmann::json::array();
  for (const Setting& s : sweep.Settings)
  {
    sweep.Meta["settings"].push_back(s.Label());
  }
  return true;
}

// The machine, the date and the sweep's shape into the metadata.
void DescribeMachine(const Options& o, Sweep& sweep)
{
  nlohmann::json& meta = sweep.Meta;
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
  meta["frames_after_warmup"] = sweep.Frames;
  meta["window_sizes"] = sweep.Sizes;
}

// One scene at one window size: its window, timer query, and the references its settings are
// compared with.
struct Stage
{
  const Scene* S = nullptr;
  int Size = 0;
  int Frames = 0;
  vtkSmartPointer<vtkRenderer> Renderer;
  vtkSmartPointer<vtkRenderWindow> Window;
  unsigned int Query = 0;
  // The references of the orbit's first frame, per interpolation, and the pixels they cover.
  vtkSmartPointer<vtkImageData> Reference[2];
  double ReferenceCovered[2] = { 0.0, 0.0 };
  // With an automatic slice count in the sweep, the references of every orbit frame too.
  std::vector<vtkSmartPointer<vtkImageData>> FrameReference;
  std::vector<double> FrameCovered;
};

// The reference of orbit frame `step` with property k (null when the integrator fails).
vtkSmartPointer<vtkImageData> RenderReference(Stage& st, int step, int k)
{
  const Scene& scene = *st.S;
  Place(st.Renderer->GetActiveCamera(), scene.Image, step);
  vtkNew<vtkVolumeReferenceIntegrator> ref;
  ref->SetInputData(scene.Image);
  ref->SetVolumeProperty(scene.Property[k]);
  ref->SetCamera(st.Renderer->GetActiveCamera());
  ref->SetImageSize(st.Size, st.Size);
  if (!ref->Render())
  {
    std::cerr << "lamina-bench: the reference integrator failed on " << scene.Name << "\n";
    return nullptr;
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(ref->GetOutput());
  return image;
}

// The stage's window, the GL renderer into the metadata (once), the roofline at its size (once);
// false where no window can be made.
bool OpenStage(Sweep& sweep, Stage& st)
{
  st.Renderer = vtkSmartPointer<vtkRenderer>::New();
  st.Window = MakeWindow(st.Size, st.Renderer);
  if (!st.Window)
  {
    return false;
  }
  st.Window->Render();
  auto* gl = vtkOpenGLRenderWindow::SafeDownCast(st.Window);
  if (!sweep.Meta.contains("gl_renderer"))
  {
    st.Window->MakeCurrent();
    sweep.Meta["gl_renderer"] = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    sweep.Meta["gl_version"] = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  }
  const int size = st.Size;
  if (!sweep.Roofline3D.count(size) && gl)
  {
    sweep.Roofline3D[size] = Roofline(gl, size, false);
    sweep.Roofline2D[size] = Roofline(gl, size, true);
    std::cerr << "roofline " << size << "^2: " << sweep.Roofline3D[size] * 1e9
              << " ns per fragment (3D texture), " << sweep.Roofline2D[size] * 1e9
              << " (2D array)\n";
  }
  st.Window->MakeCurrent();
  glGenQueries(1, &st.Query);
  return true;
}

// The stage's references: the first frame's per interpolation the settings use, and with an
// automatic slice count in the sweep, every orbit frame's too (linear interpolation): where the
// count lands is judged frame by frame, each frame against the fixed settings' errors on that
// same frame. False where the integrator fails.
bool RenderReferences(const std::vector<Setting>& settings, Stage& st)
{
  const Scene& scene = *st.S;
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
    st.Reference[k] = RenderReference(st, 0, k);
    if (!st.Reference[k])
    {
      return false;
    }
    st.ReferenceCovered[k] = CountCovered(st.Reference[k]);
    std::cerr << scene.Name << " " << st.Size << "^2: reference (" << (k ? "linear" : "nearest")
              << ") in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s\n";
  }
  bool automatic = false;
  for (const Setting& s : settings)
  {
    automatic = automatic || (s.Slicing() && s.PerVoxel == 0.0 && s.Interpolation == "linear");
  }
  for (int f = 1; automatic && f <= st.Frames; ++f)
  {
    st.FrameReference.push_back(RenderReference(st, f, 1));
    if (!st.FrameReference.back())
    {
      return false;
    }
    st.FrameCovered.push_back(CountCovered(st.FrameReference.back()));
  }
  if (automatic)
  {
    std::cerr << scene.Name << " " << st.Size << "^2: references of the " << st.Frames
              << " orbit frames\n";
  }
  return true;
}

// The warm-up (uploads, shader compilation), then the orbit, timed; the slicing mapper's choices
// frame by frame.
void TimeSetting(Stage& st, vtkTextureSliceVolumeMapper* ours, Point& p, std::vector<double>& walls,
  std::vector<double>& gpus)
{
  Place(st.Renderer->GetActiveCamera(), st.S->Image, 0);
  double wall = 0, gpu = 0;
  TimedFrame(st.Window, st.Query, wall, gpu);
  for (int f = 1; f <= st.Frames; ++f)
  {
    Place(st.Renderer->GetActiveCamera(), st.S->Image, f);
    TimedFrame(st.Window, st.Query, wall, gpu);
    walls.push_back(wall);
    gpus.push_back(gpu);
    if (ours)
    {
      vtkTextureSliceRenderStatistics* stats = ours->GetLastRenderStatistics();
      p.FrameChosen.push_back(stats->GetSlicesPerVoxel());
      p.FrameEstimate.push_back(stats->GetEstimatedError());
      p.FrameEstimated.push_back(stats->GetSlicesEstimated() ? 1 : 0);
    }
  }
  p.FrameWall = walls;
}

// Each orbit frame's error, rendered again after the timing (the automatic count's view cells
// are known by now: the same choices, nothing estimated); false where a frame cannot be
// compared.
bool FrameErrors(Stage& st, vtkTextureSliceVolumeMapper* ours, const Setting& s, Point& p)
{
  ours->KeepFloatResultOn();
  for (int f = 1; f <= st.Frames; ++f)
  {
    Place(st.Renderer->GetActiveCamera(), st.S->Image, f);
    st.Window->Render();
    vtkNew<vtkLaminaImageCompare> cmp;
    if (!cmp->Compare(ours->GetFloatResult(), st.FrameReference[f - 1]))
    {
      std::cerr << "lamina-bench: " << s.Label() << ": frame " << f << " cannot be compared\n";
      return false;
    }
    p.FrameCoveredRMSE.push_back(CoveredRMSE(cmp->GetRMSE(), st.Size, st.FrameCovered[f - 1]));
  }
  ours->KeepFloatResultOff();
  return true;
}

// Each part of the orbit frames (the mapper's profile, glFinish between its parts), rendered
// again after the timing: the median of each part, and of the frame's wall time past them.
void FrameParts(Stage& st, vtkTextureSliceVolumeMapper* ours, Point& p)
{
  using Stats = vtkTextureSliceRenderStatistics;
  std::vector<std::vector<double>> parts(Stats::NUMBER_OF_PARTS + 1);
  std::vector<double> fragments;
  ours->ProfileFramePartsOn();
  for (int f = 1; f <= st.Frames; ++f)
  {
    Place(st.Renderer->GetActiveCamera(), st.S->Image, f);
    double wall = 0, gpu = 0;
    TimedFrame(st.Window, st.Query, wall, gpu);
    double rest = wall;
    for (int k = 0; k < Stats::NUMBER_OF_PARTS; ++k)
    {
      const double seconds = ours->GetLastRenderStatistics()->GetPartSeconds(k);
      parts[k].push_back(1e3 * seconds);
      rest -= seconds;
    }
    parts.back().push_back(1e3 * rest);
    fragments.push_back(static_cast<double>(ours->GetLastRenderStatistics()->GetFragmentsShaded()));
  }
  p.FragmentsShaded = Median(fragments);
  ours->ProfileFramePartsOff();
  for (const std::vector<double>& part : parts)
  {
    p.PartMs.push_back(Median(part));
  }
}

// The error frame (the orbit's first) against the reference; false where it fails.
bool ErrorFrame(Stage& st, vtkTextureSliceVolumeMapper* ours, const Setting& s, int k, Point& p)
{
  const int size = st.Size;
  Place(st.Renderer->GetActiveCamera(), st.S->Image, 0);
  vtkSmartPointer<vtkImageData> picture;
  if (ours)
  {
    ours->KeepFloatResultOn();
    st.Window->Render();
    if (!ours->GetLastRenderStatistics()->GetRendered())
    {
      std::cerr << "lamina-bench: " << s.Label() << " did not render " << st.S->Name << "\n";
      return false;
    }
    picture = vtkSmartPointer<vtkImageData>::New();
    picture->DeepCopy(ours->GetFloatResult());
    // The same frame as the window shows it, 8 bits a channel, as VTK's error is measured.
    vtkSmartPointer<vtkImageData> window8 = vtkHeadlessRenderWindowFactory::CaptureRGBA(st.Window);
    vtkNew<vtkLaminaImageCompare> cmp8;
    if (!st.Reference[k] || !cmp8->Compare(window8, st.Reference[k]))
    {
      std::cerr << "lamina-bench: " << s.Label() << ": the 8-bit picture cannot be compared\n";
      return false;
    }
    p.RMSE8 = cmp8->GetRMSE();
    p.Slices = ours->GetLastRenderStatistics()->GetSlicesDrawn();
    p.ChosenPerVoxel = ours->GetLastRenderStatistics()->GetSlicesPerVoxel();
    p.EstimatedError = ours->GetLastRenderStatistics()->GetEstimatedError();
    p.TextureMiB = (ours->GetLastRenderStatistics()->GetVolumeTextureBytes() +
                     (s.AxisAligned() ? 4.0 : 3.0) * 16.0 * size * size) /
      (1024.0 * 1024.0);
  }
  else
  {
    st.Window->Render();
    picture = vtkHeadlessRenderWindowFactory::CaptureRGBA(st.Window);
  }
  vtkNew<vtkLaminaImageCompare> cmp;
  if (!st.Reference[k] || !cmp->Compare(picture, st.Reference[k]))
  {
    std::cerr << "lamina-bench: " << s.Label() << ": the picture cannot be compared\n";
    return false;
  }
  p.RMSE = cmp->GetRMSE();
  p.MaxError = cmp->GetMaxAbsError();
  if (!ours)
  {
    p.RMSE8 = p.RMSE;
  }
  p.CoveredPixels = st.ReferenceCovered[k];
  return true;
}

// One setting on the stage: its times, errors and memory; false where it fails.
bool MeasureSetting(Stage& st, const Setting& s, Point& p)
{
  const int k = s.Interpolation == "linear" ? 1 : 0;
  vtkSmartPointer<vtkVolumeMapper> mapper = MakeMapper(s, st.S->Image);
  auto* ours = vtkTextureSliceVolumeMapper::SafeDownCast(mapper);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(st.S->Property[k]);
  st.Renderer->AddVolume(volume);
  p.Scene = st.S->Name;
  p.Size = st.Size;
  p.S = s;
  std::vector<double> walls, gpus;
  TimeSetting(st, ours, p, walls, gpus);
  if (ours && k == 1 && !st.FrameReference.empty() && !FrameErrors(st, ours, s, p))
  {
    return false;
  }
  if (ours)
  {
    FrameParts(st, ours, p);
  }
  p.MedianWall = Median(walls);
  p.MinWall = *std::min_element(walls.begin(), walls.end());
  p.MaxWall = *std::max_element(walls.begin(), walls.end());
  p.MedianGPU = Median(gpus);
  if (!ErrorFrame(st, ours, s, k, p))
  {
    return false;
  }
  p.PeakRSSMiB = PeakRSSMiB();
  st.Renderer->RemoveVolume(volume);
  mapper->ReleaseGraphicsResources(st.Window);
  return true;
}

// Every setting on one scene at one size, into sweep.Points; false where one fails.
bool MeasureStage(Sweep& sweep, const Scene& scene, int size, int total, int& done)
{
  Stage st;
  st.S = &scene;
  st.Size = size;
  st.Frames = sweep.Frames;
  if (!OpenStage(sweep, st) || !RenderReferences(sweep.Settings, st))
  {
    return false;
  }
  for (const Setting& s : sweep.Settings)
  {
    Point p;
    if (!MeasureSetting(st, s, p))
    {
      return false;
    }
    sweep.Points.push_back(p);
    ++done;
    std::cerr
      << "[" << done << "/" << total << "] " << scene.Name << " " << size << "^2 " << s.Label()
      << ": " << std::setprecision(3) << p.MedianWall << " s (GPU " << p.MedianGPU << "), RMSE "
      << p.RMSE << ", max " << p.MaxError << "; " << std::setprecision(4)
      << std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep.Start).count()
      << " s elapsed\n";
  }
  st.Window->MakeCurrent();
  glDeleteQueries(1, &st.Query);
  return true;
}
}

int RunSweep(const Options& o)
{
  Sweep sweep;
  int rc = 0;
  if (!PlanSweep(o, sweep, rc))
  {
    return rc;
  }
  DescribeMachine(o, sweep);
  const int total =
    static_cast<int>(sweep.Scenes.size() * sweep.Sizes.size() * sweep.Settings.size());
  int done = 0;
  sweep.Start = std::chrono::steady_clock::now();
  for (const Scene& scene : sweep.Scenes)
  {
    for (int size : sweep.Sizes)
    {
      if (!MeasureStage(sweep, scene, size, total, done))
      {
        return 1;
      }
    }
  }
  return WriteReport(o, sweep) ? 0 : 1;
}
}
