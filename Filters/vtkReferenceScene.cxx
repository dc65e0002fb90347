#include "vtkReferenceScenePrivate.h"

#include <cmath>
#include <limits>

namespace vtkReferenceIntegratorPrivate
{
//------------------------------------------------------------------------------
void ValueStrides(const Scene& sc, vtkIdType stride[3])
{
  const int nx = sc.Dims[0];
  const int ny = sc.Dims[1];
  stride[0] = 1;
  stride[1] = sc.CellData ? (nx - 1) : nx;
  stride[2] =
    sc.CellData ? static_cast<vtkIdType>(nx - 1) * (ny - 1) : static_cast<vtkIdType>(nx) * ny;
}

//------------------------------------------------------------------------------
double FieldAt(const Scene& sc, const double q[3])
{
  const int* n = sc.Dims;
  vtkIdType stride[3];
  ValueStrides(sc, stride);
  vtkIdType i0[3];
  vtkIdType i1[3];
  double f[3];
  for (int k = 0; k < 3; ++k)
  {
    const double x = FiniteClamp(q[k], n[k] - 1.0);
    int c0;
    int c1;
    f[k] = 0.0;
    if (!sc.Linear)
    {
      const double fi = sc.CellData ? std::floor(x) : std::floor(x + 0.5);
      c0 = c1 = static_cast<int>(FiniteClamp(fi, sc.CellData ? n[k] - 2.0 : n[k] - 1.0));
    }
    else if (!sc.CellData)
    {
      c0 = static_cast<int>(FiniteClamp(std::floor(x), n[k] - 2.0));
      c1 = c0 + 1;
      f[k] = std::min(std::max(x - c0, 0.0), 1.0);
    }
    else if (n[k] - 1 >= 2)
    {
      c0 = static_cast<int>(FiniteClamp(std::floor(x - 0.5), n[k] - 3.0));
      c1 = c0 + 1;
      f[k] = std::min(std::max(x - (c0 + 0.5), 0.0), 1.0);
    }
    else
    {
      c0 = c1 = 0;
    }
    i0[k] = c0 * stride[k];
    i1[k] = c1 * stride[k];
  }
  double v[8];
  for (int c = 0; c < 8; ++c)
  {
    v[c] =
      sc.Values[((c & 1) ? i1[0] : i0[0]) + ((c & 2) ? i1[1] : i0[1]) + ((c & 4) ? i1[2] : i0[2])];
    if (!IsFinite(v[c]))
    {
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
  double e[4];
  for (int c = 0; c < 4; ++c)
  {
    e[c] = v[2 * c] + (v[2 * c + 1] - v[2 * c]) * f[0];
  }
  const double y0 = e[0] + (e[1] - e[0]) * f[1];
  const double y1 = e[2] + (e[3] - e[2]) * f[1];
  return y0 + (y1 - y0) * f[2];
}

//------------------------------------------------------------------------------
bool WorldGradient(const Scene& sc, const double q[3], double g[3])
{
  const Shading& sh = sc.Sh;
  double gi[3];
  for (int i = 0; i < 3; ++i)
  {
    double p[3] = { q[0], q[1], q[2] };
    p[i] = q[i] + sh.H[i];
    const double up = FieldAt(sc, p);
    p[i] = q[i] - sh.H[i];
    const double down = FieldAt(sc, p);
    gi[i] = (up - down) / (2.0 * sh.H[i]);
  }
  for (int j = 0; j < 3; ++j)
  {
    g[j] = sh.G2W[3 * j] * gi[0] + sh.G2W[3 * j + 1] * gi[1] + sh.G2W[3 * j + 2] * gi[2];
  }
  const double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  return g2 > 0.0 && IsFinite(g2);
}

//------------------------------------------------------------------------------
bool PieceGradient(const ShadedSegment& seg, const double q[3], double g[3])
{
  if (seg.Fixed)
  {
    std::copy(seg.FixedG, seg.FixedG + 3, g);
    return seg.FixedValid;
  }
  return WorldGradient(*seg.Sc, q, g);
}

//------------------------------------------------------------------------------
void TrilinearCell(const Scene& sc, const vtkIdType stride[3], const double p0[3],
  const double d[3], double t0, double t1, double tm, vtkIdType i0[3], vtkIdType i1[3],
  double fa[3], double fd[3])
{
  const int* n = sc.Dims;
  for (int k = 0; k < 3; ++k)
  {
    const double pm = p0[k] + d[k] * tm;
    double base;
    int c0;
    int c1;
    if (!sc.CellData)
    {
      c0 = static_cast<int>(FiniteClamp(std::floor(pm), n[k] - 2.0));
      c1 = c0 + 1;
      base = c0;
    }
    else
    {
      const int nc = n[k] - 1;
      if (nc >= 2)
      {
        c0 = static_cast<int>(FiniteClamp(std::floor(pm - 0.5), nc - 2.0));
        c1 = c0 + 1;
      }
      else
      {
        c0 = c1 = 0;
      }
      base = c0 + 0.5;
    }
    double f0 = p0[k] + d[k] * t0 - base;
    double f1 = p0[k] + d[k] * t1 - base;
    f0 = std::min(std::max(f0, 0.0), 1.0);
    f1 = std::min(std::max(f1, 0.0), 1.0);
    if (c0 == c1)
    {
      f0 = f1 = 0.0;
    }
    i0[k] = c0 * stride[k];
    i1[k] = c1 * stride[k];
    fa[k] = f0;
    fd[k] = f1 - f0;
  }
}

//------------------------------------------------------------------------------
void BuildCubic(const double fa[3], const double fd[3], const double v[8], CubicSegment& seg)
{
  double ex[4][2];
  for (int bc = 0; bc < 4; ++bc)
  {
    const double lo = v[2 * bc];
    const double hi = v[2 * bc + 1];
    ex[bc][0] = lo + (hi - lo) * fa[0];
    ex[bc][1] = (hi - lo) * fd[0];
  }
  double gy[2][3];
  for (int c = 0; c < 2; ++c)
  {
    const double* lo = ex[2 * c];
    const double* hi = ex[2 * c + 1];
    const double w0 = fa[1];
    const double w1 = fd[1];
    // lo + (hi - lo) * (w0 + w1 u)
    const double d0 = hi[0] - lo[0];
    const double d1 = hi[1] - lo[1];
    gy[c][0] = lo[0] + d0 * w0;
    gy[c][1] = lo[1] + d1 * w0 + d0 * w1;
    gy[c][2] = d1 * w1;
  }
  const double w0 = fa[2];
  const double w1 = fd[2];
  const double d0 = gy[1][0] - gy[0][0];
  const double d1 = gy[1][1] - gy[0][1];
  const double d2 = gy[1][2] - gy[0][2];
  seg.C[0] = gy[0][0] + d0 * w0;
  seg.C[1] = gy[0][1] + d1 * w0 + d0 * w1;
  seg.C[2] = gy[0][2] + d2 * w0 + d1 * w1;
  seg.C[3] = d2 * w1;
}
}

namespace vtkReferenceIntegratorPrivate
{
//------------------------------------------------------------------------------
int Scene::MaskAt(const double p[3]) const
{
  vtkIdType id = 0, stride = 1;
  for (int k = 0; k < 3; ++k)
  {
    const double n = this->MaskDims[k];
    const double i = FiniteClamp(std::floor(p[k] + this->MaskOffset), n - 1.0);
    id += static_cast<vtkIdType>(i) * stride;
    stride *= this->MaskDims[k];
  }
  return this->Mask[id];
}
}
