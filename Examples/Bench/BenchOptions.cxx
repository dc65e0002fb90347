#include "BenchOptions.h"

#include <cstdlib>
#include <iostream>

namespace lamina_bench
{
namespace
{
// `text` as a decimal integer in [lo, hi]; false where it is not one.
bool ReadInteger(const char* text, long lo, long hi, int& value)
{
  char* end = nullptr;
  const long n = std::strtol(text, &end, 10);
  if (!end || *end || n < lo || n > hi)
  {
    return false;
  }
  value = static_cast<int>(n);
  return true;
}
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

bool ParseOptions(int argc, char* argv[], Options& o, int& rc)
{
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
      int n = 0;
      if (!ReadInteger(argv[++i], 1, 1000, n))
      {
        rc = Usage(std::string("--frames '") + argv[i] + "': expected 1..1000");
        return false;
      }
      o.Frames = n;
    }
    else if (a == "--scene" && i + 1 < argc)
    {
      o.Scenes.push_back(argv[++i]);
    }
    else if (a == "--size" && i + 1 < argc)
    {
      int n = 0;
      if (!ReadInteger(argv[++i], 16, 8192, n))
      {
        rc = Usage(std::string("--size '") + argv[i] + "': expected 16..8192 pixels");
        return false;
      }
      o.Sizes.push_back(n);
    }
    else if (a == "--interpolation" && i + 1 < argc)
    {
      const std::string v = argv[++i];
      if (v != "nearest" && v != "linear")
      {
        rc = Usage("--interpolation '" + v + "': expected nearest or linear");
        return false;
      }
      o.Interpolations.push_back(v);
    }
    else
    {
      rc = Usage("unknown argument '" + a + "'");
      return false;
    }
  }
  return true;
}
}
