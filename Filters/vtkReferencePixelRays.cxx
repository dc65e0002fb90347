#include "vtkReferencePixelRaysPrivate.h"

#include "vtkReferenceQuadraturePrivate.h" // For IsFinite

#include <algorithm>
#include <cmath>

namespace vtkReferenceIntegratorPrivate
{
//------------------------------------------------------------------------------
bool PixelRay(
  const PixelGrid& grid, int i, vtkIdType j, double origin[3], double dir[3], double& tmax)
{
  const int w = grid.Width;
  const int h = grid.Height;
  const double* m = grid.InvProj;
  const double y = (static_cast<double>(j) + 0.5) / h * 2.0 - 1.0;
  const double x = (i + 0.5) / w * 2.0 - 1.0;
  double ends[2][3];
  for (int e = 0; e < 2; ++e)
  {
    const double ndc[4] = { x, y, e == 0 ? -1.0 : 1.0, 1.0 };
    double p[4];
    for (int r = 0; r < 4; ++r)
    {
      p[r] =
        m[4 * r] * ndc[0] + m[4 * r + 1] * ndc[1] + m[4 * r + 2] * ndc[2] + m[4 * r + 3] * ndc[3];
    }
    if (p[3] == 0.0 || !IsFinite(p[3]))
    {
      return false;
    }
    for (int k = 0; k < 3; ++k)
    {
      ends[e][k] = p[k] / p[3];
    }
  }
  std::copy(ends[0], ends[0] + 3, origin);
  for (int k = 0; k < 3; ++k)
  {
    dir[k] = ends[1][k] - ends[0][k];
  }
  tmax = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  if (!(tmax > 0.0) || !IsFinite(tmax))
  {
    return false;
  }
  for (int k = 0; k < 3; ++k)
  {
    dir[k] /= tmax;
  }
  return true;
}
}
