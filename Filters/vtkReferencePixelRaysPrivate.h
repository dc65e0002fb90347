// What both reference integrators share to form an image: the ray through each pixel's centre,
// near to far clipping plane, and the image's rows traced in parallel, each thread with its own
// copies of the transfer functions. Private to the module (not installed).
#ifndef vtkReferencePixelRaysPrivate_h
#define vtkReferencePixelRaysPrivate_h

#include "vtkReferenceClassifierPrivate.h" // For Classifier, ClassifierCopy
#include "vtkSMPTools.h"                   // For vtkSMPTools::For

#include <vector>

#pragma GCC visibility push(hidden) // private to the library: none of it exported
namespace vtkReferenceIntegratorPrivate
{
/// A w x h image's rays: InvProj takes NDC to world (the inverse of the camera's composite
/// projection for the aspect w / h, -1 to 1 in depth).
struct PixelGrid
{
  double InvProj[16];
  int Width = 0;
  int Height = 0;
};

/// The ray through the centre of pixel (i, j): NDC ((i + 0.5) / w * 2 - 1, (j + 0.5) / h * 2 - 1)
/// unprojected at z = -1 (origin) and z = +1, dir the unit vector between them and tmax their
/// distance. False where the pixel has no ray (an end at infinity, a length 0 or not finite).
bool PixelRay(
  const PixelGrid& grid, int i, vtkIdType j, double origin[3], double dir[3], double& tmax);

/// Row j of `image` (premultiplied RGBA, 4 doubles a pixel, row 0 at the bottom): each pixel set
/// to 0, then tracer.Trace(origin, dir, tmax, rgba) where it has a ray.
template <class Tracer>
void TraceRow(const PixelGrid& grid, vtkIdType j, Tracer& tracer, double* image)
{
  const int w = grid.Width;
  for (int i = 0; i < w; ++i)
  {
    double* out = image + 4 * (static_cast<vtkIdType>(j) * w + i);
    out[0] = out[1] = out[2] = out[3] = 0.0;
    double origin[3];
    double dir[3];
    double tmax;
    if (PixelRay(grid, i, j, origin, dir, tmax))
    {
      tracer.Trace(origin, dir, tmax, out);
    }
  }
}

/// The vtkSMPTools functor over image rows: every thread copies the functions of `copies`
/// (Initialize) and builds a Tracer(shared, classifiers) of its own from its copies, which traces
/// the rows it is given (BeginRow(j) and EndRow(j) around each).
template <class Tracer>
class RowWorker
{
public:
  RowWorker(const PixelGrid& grid, double* image, const typename Tracer::Shared& shared,
    ClassifierCopy* const* copies, int ncopies)
    : Grid(grid)
    , Image(image)
    , Shared(shared)
    , Copies(copies)
    , NumCopies(ncopies)
  {
  }

  void Initialize()
  {
    for (int c = 0; c < this->NumCopies; ++c)
    {
      this->Copies[c]->Initialize();
    }
  }

  void operator()(vtkIdType rowBegin, vtkIdType rowEnd)
  {
    std::vector<Classifier> cl(static_cast<size_t>(this->NumCopies));
    for (int c = 0; c < this->NumCopies; ++c)
    {
      cl[c] = this->Copies[c]->Local();
    }
    Tracer tracer(this->Shared, cl.data());
    for (vtkIdType j = rowBegin; j < rowEnd; ++j)
    {
      tracer.BeginRow(j);
      TraceRow(this->Grid, j, tracer, this->Image);
      tracer.EndRow(j);
    }
  }

  void Reduce() {}

private:
  const PixelGrid& Grid;
  double* Image;
  const typename Tracer::Shared& Shared;
  ClassifierCopy* const* Copies;
  int NumCopies;
};

/// Every row of `image` (grid.Width x grid.Height pixels) traced in parallel, one row a task:
/// each pixel depends on nothing but its ray, so the image is the same for any number of threads.
template <class Tracer>
void TraceRows(const PixelGrid& grid, double* image, const typename Tracer::Shared& shared,
  ClassifierCopy* const* copies, int ncopies)
{
  RowWorker<Tracer> worker(grid, image, shared, copies, ncopies);
  vtkSMPTools::For(0, grid.Height, 1, worker);
}
}
#pragma GCC visibility pop

#endif
