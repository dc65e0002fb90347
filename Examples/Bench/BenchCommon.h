// lamina-bench's shared pieces: the options, a setting, a scene, a measured point, and the frame
// machinery every experiment uses (the camera orbit, the headless window, the timed frame).
#ifndef BenchCommon_h
#define BenchCommon_h

#include "vtkSmartPointer.h"

#include <functional>
#include <string>
#include <vector>

class vtkCamera;
class vtkImageData;
class vtkRenderWindow;
class vtkRenderer;
class vtkVolumeProperty;

namespace lamina_bench
{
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
  std::string Label() const;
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
  double RMSE8 = 0; // the 8-bit window picture's (VTK's: its RMSE; Lamina's: beside its float)
  double PeakRSSMiB = 0, TextureMiB = -1;
  int Slices = -1;
  double CoveredPixels = 0;
  double ChosenPerVoxel = 0, EstimatedError = -1; // slicing: the still frame's, the estimate's
  // Slicing, linear interpolation: each orbit frame's time, covered RMSE against that frame's
  // own reference, and (automatic count) its choice, estimate and whether it estimated.
  std::vector<double> FrameWall, FrameCoveredRMSE, FrameChosen, FrameEstimate;
  std::vector<int> FrameEstimated;
  // Slicing: each part of a frame in milliseconds (SetProfileFrameParts; the median over the
  // orbit frames, rendered again after the timing), the part past them (VTK's own work and the
  // mapper's outside its passes) last; empty for VTK's mappers.
  std::vector<double> PartMs;
  double FragmentsShaded = -1; // the profiled frames' median (pipeline statistics), or -1
  // The RMSE over the pixels the reference covers (the automatic slice count's target metric).
  double CoveredRMSE(int size) const;
};

// An RMSE over a size x size picture taken over the `covered` pixels only (all of them when none
// is covered).
double CoveredRMSE(double rmse, int size, double covered);

// The pixels a reference covers (alpha above zero).
double CountCovered(vtkImageData* reference);

double Median(std::vector<double> v);

double PeakRSSMiB();

// The orbit's azimuth at `step`, degrees.
double OrbitAzimuth(int step);

// Camera on an orbit around the volume: azimuth OrbitAzimuth(step), elevation 20, perspective,
// at 2.5 bounding radii.
void Place(vtkCamera* camera, vtkImageData* image, int step);

// A headless size x size window (no multisampling, alpha planes) showing `renderer` over a
// transparent black background, or nullptr (with a message) where none can be made.
vtkSmartPointer<vtkRenderWindow> MakeWindow(int size, vtkRenderer* renderer);

// One frame, timed: wall time to completion and GPU time from a GL_TIME_ELAPSED query around it.
void TimedFrame(vtkRenderWindow* window, unsigned int query, double& wall, double& gpu);

// The experiments' window (--skipping, --regions): a renderer without VTK's cullers (the
// mapper's own culling is measured), its window drawn once, the GL renderer's name, and a timer
// query.
struct TimedWindow
{
  vtkSmartPointer<vtkRenderer> Renderer;
  vtkSmartPointer<vtkRenderWindow> Window;
  std::string GLRenderer;
  unsigned int Query = 0;
};

// Opens `timed` at size x size; false where no window can be made.
bool OpenTimedWindow(int size, TimedWindow& timed);

// Deletes the timer query.
void CloseTimedWindow(TimedWindow& timed);

// The median wall and GPU times of an orbit's frames 1..frames (frame 0 is the warm-up).
struct OrbitTimes
{
  double Wall = 0, GPU = 0;
};

// Draws frames 0..frames of the orbit around `image` in `timed`, each timed; `before(f)` runs
// after the camera is placed for frame f, `after(f)` after the frame (false: it failed, and the
// orbit stops there, returning false).
bool TimeOrbit(TimedWindow& timed, vtkImageData* image, int frames,
  const std::function<void(int)>& before, const std::function<bool(int)>& after, OrbitTimes& times);
}

#endif
