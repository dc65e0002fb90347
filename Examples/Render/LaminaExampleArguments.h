// The command line of the example programs that draw one fixed scene (lamina-side-by-side,
// lamina-scene): -o OUT and --size PIXELS.
#ifndef LaminaExampleArguments_h
#define LaminaExampleArguments_h

#include <string>

namespace lamina
{
/**
 * Reads `-o OUT` into `output` and `--size N` (16..4096 pixels) into `size`, leaving them as they
 * are when not given. Returns false with a message in `error` on a bad size or any other argument
 * (an option without its value counts as an unknown argument).
 */
bool ParseOutputAndSize(int argc, char* argv[], std::string& output, int& size, std::string& error);
}

#endif
