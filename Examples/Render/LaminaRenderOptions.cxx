#include "LaminaRenderOptions.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

namespace lamina
{
namespace
{
bool Parse(const std::string& text, double& value)
{
  if (text.empty())
  {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return errno == 0 && end && *end == '\0' && std::isfinite(value);
}

bool Parse(const std::string& text, long long& value)
{
  if (text.empty())
  {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  value = std::strtoll(text.c_str(), &end, 10);
  return errno == 0 && end && *end == '\0';
}
}

std::string RenderUsage()
{
  return R"(usage: lamina-render [options] [VOLUME]

Renders a volume (.vti .mha .mhd .nii .nii.gz .nrrd .nhdr .vtk) or, with no VOLUME, the
built-in default scene (VTK's wavelet, 64^3) to an image.

  -o OUT                  output image: .png (8-bit RGB over the background), .exr/.tif/.tiff
                          (float RGBA, premultiplied)                     [lamina.png]
  --mapper M              slice2d | slice3d | gpu-raycast | cpu-raycast | reference
                                                                          [slice3d]
  --size WxH              image size in pixels                           [512x512]
  --azimuth DEG           camera azimuth after ResetCamera               [0]
  --elevation DEG         camera elevation after the azimuth             [0]
  --zoom F                camera zoom after the elevation                [1]
  --parallel              parallel (orthographic) projection
  --slices-per-voxel S    slices (or samples) per voxel spacing; 0 = the mapper chooses [1]
  --sample-distance D     ray-caster sample distance in world units [min spacing / S]
  --interpolation I       nearest | linear                               [linear]
  --stack-blend DEG       slice2d: half-width of the band around a stack switch where
                          two stacks are mixed, 0..45 (0 = off)         [2]
  --blend B               composite | mip | minip | average | additive | isosurface
                                                                          [composite]
  --iso V                 an isosurface value (repeatable; with --blend isosurface)
  --shade                 gradient shading
  --preintegration        pre-integrated transfer function (slicing mappers)
  --max-memory BYTES      texture memory budget (slicing mappers: bricks above it)
  --no-skipping           slice3d: draw every block, transparent ones too (no
                          empty-space skipping; the same image, for comparisons)
  --slabs K               slice3d: up to K slices per polygon (thick slabs, 1..16;
                          the same image within float rounding)       [mapper's]
  --tf FILE               ParaView colour-map JSON (RGBPoints, opacity Points); a list
                          of colour maps gives component i the i-th (else the first)
  --components C          multi-component data: independent (each component its own
                          functions, weight 1) | dependent (2 components: colour of
                          the first, opacity of the second; 4 unsigned char: RGBA)
                                                                          [independent]
  --region FILE           a region of interest: only its inside is drawn (a .vtu of
                          tetrahedra or a closed .vtp surface, in the volume's data
                          coordinates; slicing mappers and the reference)
  --mask FILE             a binary mask: the volume is drawn only where it is > 0 (a
                          volume file of the input's dimensions, shrunk as the input;
                          slicing mappers, gpu-raycast and the reference)
  --opacity-unit-distance D   ScalarOpacityUnitDistance                  [1]
  --background r,g,b      background colour, components in [0,1]         [0,0,0]
  --frames N              render N frames (timed)                        [1]
  --shrink N              subsample the volume N-fold on each axis (averaging)  [1]
  --compare REF           compare the picture (float, before a .png's rounding) with the
                          image REF: RMSE and max error, printed or in --stats
  --stats                 print the render statistics as JSON on stdout
  --profile               slicing mappers: time each part of every frame (set-up,
                          scene depth, chords, region, slices, termination, output;
                          glFinish between): part_seconds of the last frame in --stats
  -h, --help              this text

Exit codes: 0 success, 2 bad input (the message names it), 1 a rendering failure.
)";
}

namespace
{
using Handler = std::function<bool(const std::string&)>;

// A number above `lo` (loOpen) or from `lo` on.
Handler Number(std::string& error, const std::string& flag, double& out, double lo, bool loOpen)
{
  return [&error, flag, &out, lo, loOpen](const std::string& v)
  {
    double d;
    if (!Parse(v, d) || (loOpen ? !(d > lo) : !(d >= lo)))
    {
      error =
        flag + " '" + v + "': expected a number " + (loOpen ? "> " : ">= ") + std::to_string(lo);
      return false;
    }
    out = d;
    return true;
  };
}

// A number (T double) or whole number (T long long) in [lo, hi], given to `store`; otherwise
// the message "FLAG 'V': expected EXPECTED".
template <typename T, typename Store>
Handler Ranged(
  std::string& error, const std::string& flag, T lo, T hi, const std::string& expected, Store store)
{
  return [&error, flag, lo, hi, expected, store](const std::string& v)
  {
    T n;
    if (!Parse(v, n) || !(n >= lo && n <= hi))
    {
      error = flag + " '" + v + "': expected " + expected;
      return false;
    }
    store(n);
    return true;
  };
}

Handler Angle(std::string& error, const std::string& flag, double& out)
{
  return [&error, flag, &out](const std::string& v)
  {
    if (!Parse(v, out))
    {
      error = flag + " '" + v + "': expected a number of degrees";
      return false;
    }
    return true;
  };
}

Handler Choice(std::string& error, const std::string& flag, std::string& out,
  std::initializer_list<const char*> choices)
{
  std::string list;
  for (const char* c : choices)
  {
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  std::vector<std::string> allowed(choices.begin(), choices.end());
  return [&error, flag, &out, allowed, list](const std::string& v)
  {
    for (const auto& a : allowed)
    {
      if (v == a)
      {
        out = v;
        return true;
      }
    }
    error = flag + " '" + v + "': expected one of " + list;
    return false;
  };
}

Handler Text(std::string& error, const std::string& flag, std::string& out)
{
  return [&error, flag, &out](const std::string& v)
  {
    if (v.empty())
    {
      error = flag + ": an empty value";
      return false;
    }
    out = v;
    return true;
  };
}

// --size WxH.
Handler Size(std::string& error, RenderOptions& o)
{
  return [&error, &o](const std::string& v)
  {
    const size_t x = v.find('x');
    long long w = 0, h = 0;
    if (x == std::string::npos || !Parse(v.substr(0, x), w) || !Parse(v.substr(x + 1), h) ||
      w < 1 || h < 1 || w > 16384 || h > 16384)
    {
      error = "--size '" + v + "': expected WxH with 1 <= W, H <= 16384";
      return false;
    }
    o.Width = static_cast<int>(w);
    o.Height = static_cast<int>(h);
    return true;
  };
}

// --background r,g,b.
Handler Background(std::string& error, RenderOptions& o)
{
  return [&error, &o](const std::string& v)
  {
    std::stringstream in(v);
    std::string part;
    int n = 0;
    while (std::getline(in, part, ','))
    {
      double d;
      if (n >= 3 || !Parse(part, d) || d < 0.0 || d > 1.0)
      {
        n = -1;
        break;
      }
      o.Background[n++] = d;
    }
    if (n != 3)
    {
      error = "--background '" + v + "': expected r,g,b with each in [0,1]";
      return false;
    }
    return true;
  };
}

// The options that take a value, each with its parser (which writes into `o`).
std::map<std::string, Handler> ValuedOptions(RenderOptions& o, std::string& error)
{
  const double any = std::numeric_limits<double>::infinity();
  return {
    { "-o", Text(error, "-o", o.Output) },
    { "--mapper",
      Choice(error, "--mapper", o.Mapper,
        { "slice2d", "slice3d", "gpu-raycast", "cpu-raycast", "reference" }) },
    { "--size", Size(error, o) },
    { "--azimuth", Angle(error, "--azimuth", o.Azimuth) },
    { "--elevation", Angle(error, "--elevation", o.Elevation) },
    { "--zoom", Number(error, "--zoom", o.Zoom, 0.0, true) },
    { "--slices-per-voxel", Number(error, "--slices-per-voxel", o.SlicesPerVoxel, 0.0, false) },
    { "--sample-distance", Number(error, "--sample-distance", o.SampleDistance, 0.0, true) },
    { "--stack-blend",
      Ranged(error, "--stack-blend", 0.0, 45.0, "degrees in [0, 45]",
        [&o](double d) { o.StackBlendBand = d; }) },
    { "--interpolation",
      Choice(error, "--interpolation", o.Interpolation, { "nearest", "linear" }) },
    { "--blend",
      Choice(error, "--blend", o.Blend,
        { "composite", "mip", "minip", "average", "additive", "isosurface" }) },
    { "--iso",
      Ranged(error, "--iso", -any, any, "a number", [&o](double d) { o.IsoValues.push_back(d); }) },
    { "--max-memory",
      Ranged(error, "--max-memory", 1LL, std::numeric_limits<long long>::max(),
        "a positive number of bytes", [&o](long long b) { o.MaxMemory = b; }) },
    { "--tf", Text(error, "--tf", o.TransferFunction) },
    { "--components", Choice(error, "--components", o.Components, { "independent", "dependent" }) },
    { "--region", Text(error, "--region", o.Region) },
    { "--mask", Text(error, "--mask", o.Mask) },
    { "--opacity-unit-distance",
      Number(error, "--opacity-unit-distance", o.OpacityUnitDistance, 0.0, true) },
    { "--background", Background(error, o) },
    { "--frames",
      Ranged(error, "--frames", 1LL, 100000LL, "a whole number from 1 to 100000",
        [&o](long long n) { o.Frames = static_cast<int>(n); }) },
    { "--shrink",
      Ranged(error, "--shrink", 1LL, 1024LL, "a whole number from 1 to 1024",
        [&o](long long n) { o.Shrink = static_cast<int>(n); }) },
    { "--compare", Text(error, "--compare", o.Compare) },
    { "--slabs",
      Ranged(error, "--slabs", 1LL, 16LL, "a whole number from 1 to 16",
        [&o](long long n) { o.Slabs = static_cast<int>(n); }) },
  };
}
}

bool ParseRenderOptions(int argc, char* argv[], RenderOptions& o, std::string& error)
{
  const std::map<std::string, Handler> valued = ValuedOptions(o, error);
  const std::map<std::string, bool*> flags = { { "--parallel", &o.Parallel },
    { "--shade", &o.Shade }, { "--preintegration", &o.PreIntegration }, { "--stats", &o.Stats },
    { "--profile", &o.Profile }, { "--help", &o.Help }, { "--no-skipping", &o.NoSkipping },
    { "-h", &o.Help } };

  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto f = flags.find(arg);
    if (f != flags.end())
    {
      *f->second = true;
      continue;
    }
    auto v = valued.find(arg);
    if (v != valued.end())
    {
      if (i + 1 >= argc)
      {
        error = arg + ": a value is missing";
        return false;
      }
      if (!v->second(argv[++i]))
      {
        return false;
      }
      continue;
    }
    if (arg.size() > 1 && arg[0] == '-')
    {
      error = "unknown option '" + arg + "' (see --help)";
      return false;
    }
    if (!o.Input.empty())
    {
      error = "more than one input volume: '" + o.Input + "' and '" + arg + "'";
      return false;
    }
    o.Input = arg;
  }
  if (!o.IsoValues.empty() && o.Blend != "isosurface")
  {
    error = "--iso is given but --blend is '" + o.Blend + "', not isosurface";
    return false;
  }
  return true;
}
}
