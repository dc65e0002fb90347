// lamina-bench's command line.
#ifndef BenchOptions_h
#define BenchOptions_h

#include "BenchCommon.h"

#include <string>

namespace lamina_bench
{
// Prints `message` and the usage to stderr; returns 2 (the exit code of a bad argument).
int Usage(const std::string& message);

// Reads the arguments into `o`; false (with `rc` the exit code, after a message) on a bad one.
bool ParseOptions(int argc, char* argv[], Options& o, int& rc);
}

#endif
