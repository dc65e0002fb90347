#include "LaminaExampleArguments.h"

#include <cstdlib>
#include <iostream>

namespace lamina
{
bool ParseOutputAndSize(int argc, char* argv[], std::string& output, int& size, std::string& error)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc)
    {
      output = argv[++i];
    }
    else if (a == "--size" && i + 1 < argc)
    {
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (!end || *end || v < 16 || v > 4096)
      {
        error = std::string("--size '") + argv[i] + "': expected 16..4096 pixels";
        return false;
      }
      size = static_cast<int>(v);
    }
    else
    {
      error = "unknown argument '" + a + "'";
      return false;
    }
  }
  return true;
}

int Usage(const ExampleCommandLine& line, const std::string& message)
{
  std::cerr << line.Program << ": " << message << "\nusage: " << line.Program << " " << line.Options
            << "\n";
  return 2;
}

int RunExample(int argc, char* argv[], ExampleCommandLine line,
  const std::function<int(const ExampleCommandLine&)>& draw)
{
  std::string error;
  if (!ParseOutputAndSize(argc, argv, line.Output, line.Size, error))
  {
    return Usage(line, error);
  }
  return draw(line);
}
}
