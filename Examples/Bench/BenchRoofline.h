// lamina-bench's roofline micro-benchmark.
#ifndef BenchRoofline_h
#define BenchRoofline_h

class vtkOpenGLRenderWindow;

namespace lamina_bench
{
// The roofline: seconds per fragment to draw and blend full-window quads sampling a 3D texture
// (or a 2D array) with a trivial shader into an RGBA32F target, as Lamina's slices are.
double Roofline(vtkOpenGLRenderWindow* window, int size, bool array);
}

#endif
