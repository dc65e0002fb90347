// The command line of the example programs that draw one fixed scene (lamina-side-by-side,
// lamina-scene): -o OUT and --size PIXELS.
#ifndef LaminaExampleArguments_h
#define LaminaExampleArguments_h

#include <functional>
#include <string>

namespace lamina
{
/**
 * Reads `-o OUT` into `output` and `--size N` (16..4096 pixels) into `size`, leaving them as they
 * are when not given. Returns false with a message in `error` on a bad size or any other argument
 * (an option without its value counts as an unknown argument).
 */
bool ParseOutputAndSize(int argc, char* argv[], std::string& output, int& size, std::string& error);

/// An example's command line: the program's name, the options its usage line names, and what
/// -o and --size set (the defaults until ParseOutputAndSize reads them).
struct ExampleCommandLine
{
  std::string Program;
  std::string Options;
  std::string Output;
  int Size;
};

/// Prints "PROGRAM: MESSAGE" and the usage line on stderr; returns 2, the exit code of a bad
/// argument.
int Usage(const ExampleCommandLine& line, const std::string& message);

/**
 * The main() of an example that draws one fixed scene: reads -o and --size into `line`; on a bad
 * argument prints Usage's message and returns 2, else returns what `draw` returns.
 */
int RunExample(int argc, char* argv[], ExampleCommandLine line,
  const std::function<int(const ExampleCommandLine&)>& draw);
}

#endif
