// lamina-bench's pictures: error against time, drawn with VTK's charts offscreen.
#ifndef BenchPlot_h
#define BenchPlot_h

#include "BenchCommon.h"

#include <string>
#include <vector>

namespace lamina_bench
{
// The Pareto front (fastest first): points no faster point beats in error.
std::vector<const Point*> Front(std::vector<const Point*> points);

// Error against time, log-log, one mark per setting, each mapper's Pareto front as a line.
bool Plot(const std::vector<Point>& points, const std::string& title, const std::string& path);
}

#endif
