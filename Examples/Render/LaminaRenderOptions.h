// lamina-render's command line: the options of DESIGN.md, parsed strictly.
#ifndef LaminaRenderOptions_h
#define LaminaRenderOptions_h

#include <string>
#include <vector>

namespace lamina
{
struct RenderOptions
{
  std::string Input; // volume file; empty = the built-in default scene
  std::string Output = "lamina.png";
  std::string Mapper = "slice3d"; // slice2d|slice3d|gpu-raycast|cpu-raycast|reference
  int Width = 512;
  int Height = 512;
  double Azimuth = 0.0;
  double Elevation = 0.0;
  double Zoom = 1.0;
  bool Parallel = false;
  double SlicesPerVoxel = 1.0; // 0 = the mapper chooses
  double SampleDistance = 0.0; // 0 = min spacing / slices per voxel
  std::string Interpolation = "linear";
  double StackBlendBand = 2.0; // slice2d: degrees around a stack switch (0 = off)
  std::string Blend = "composite";
  std::vector<double> IsoValues;
  bool Shade = false;
  bool PreIntegration = false;
  bool NoSkipping = false;                // slicing: no empty-space skipping
  long long MaxMemory = 0;                // 0 = the mapper's default
  std::string TransferFunction;           // ParaView colour-map JSON
  std::string Components = "independent"; // multi-component data: independent|dependent
  double OpacityUnitDistance = 1.0;
  double Background[3] = { 0.0, 0.0, 0.0 };
  int Frames = 1;
  int Shrink = 1;      // subsample the volume by this factor (averaging)
  int Slabs = 0;       // slice3d: slices per thick polygon (0: the mapper's default)
  std::string Compare; // a reference image to compare the output with
  std::string Region;  // a region of interest (.vtu of tetrahedra, closed .vtp)
  std::string Mask;    // a binary mask, a volume file of the input's dimensions
  bool Stats = false;
  bool Profile = false; // slicing: each part of a frame timed (part_seconds in --stats)
  bool Help = false;
};

/// Parses argv; on a bad argument returns false with a message naming it in `error`.
bool ParseRenderOptions(int argc, char* argv[], RenderOptions& options, std::string& error);

/// The usage text.
std::string RenderUsage();
}

#endif
