#include "vtkTransferFunctionAdaptor.h"

#include "vtkEmissionAbsorptionPrivate.h"

#include "vtkColorTransferFunction.h"
#include "vtkLookupTable.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSMPTools.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cassert>
#include <cmath>

vtkStandardNewMacro(vtkTransferFunctionAdaptor);

namespace
{
using namespace vtkEmissionAbsorptionPrivate; // the one definition of the optics

constexpr int MinimumTableSize = 256;

// Appends where a function's pieces meet: every node, and every segment's midpoint (where a
// midpoint/sharpness curve turns). A node of a vtkPiecewiseFunction is (x, y, midpoint,
// sharpness), NodeSize 4; of a vtkColorTransferFunction (x, r, g, b, midpoint, sharpness), 6.
template <int NodeSize, class Function>
void AddKinks(Function* f, std::vector<double>& kinks)
{
  for (int j = 0; f && j < f->GetSize(); ++j)
  {
    double v[NodeSize], w[NodeSize];
    f->GetNodeValue(j, v);
    kinks.push_back(v[0]);
    if (j + 1 < f->GetSize())
    {
      f->GetNodeValue(j + 1, w);
      kinks.push_back(v[0] + v[NodeSize - 2] * (w[0] - v[0]));
    }
  }
}
}

//------------------------------------------------------------------------------
vtkTransferFunctionAdaptor::vtkTransferFunctionAdaptor() = default;
vtkTransferFunctionAdaptor::~vtkTransferFunctionAdaptor() = default;

//------------------------------------------------------------------------------
void vtkTransferFunctionAdaptor::ClearInputs()
{
  this->Property = nullptr;
  this->Color = nullptr;
  this->Opacity = nullptr;
  this->Table = nullptr;
  this->Component = 0;
}

// Setting the inputs it already has changes nothing (a mapper sets them every frame).
void vtkTransferFunctionAdaptor::SetVolumeProperty(vtkVolumeProperty* property, int component)
{
  component = std::max(0, std::min(component, VTK_MAX_VRCOMP - 1));
  if (this->Property == property && this->Component == component && !this->Color &&
    !this->Opacity && !this->Table)
  {
    return;
  }
  this->ClearInputs();
  this->Property = property;
  this->Component = component;
  this->Modified();
}

void vtkTransferFunctionAdaptor::SetFunctions(
  vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity)
{
  if (this->Color == color && this->Opacity == opacity && !this->Property && !this->Table)
  {
    return;
  }
  this->ClearInputs();
  this->Color = color;
  this->Opacity = opacity;
  this->Modified();
}

void vtkTransferFunctionAdaptor::SetLookupTable(vtkLookupTable* table)
{
  if (this->Table == table && !this->Property && !this->Color && !this->Opacity)
  {
    return;
  }
  this->ClearInputs();
  this->Table = table;
  this->Modified();
}

vtkVolumeProperty* vtkTransferFunctionAdaptor::GetVolumeProperty() const
{
  return this->Property;
}

vtkLookupTable* vtkTransferFunctionAdaptor::GetLookupTable() const
{
  return this->Table;
}

//------------------------------------------------------------------------------
vtkMTimeType vtkTransferFunctionAdaptor::GetInputsMTime()
{
  vtkMTimeType t = this->GetMTime();
  // vtkVolumeProperty's MTime includes the functions it holds.
  if (this->Property)
  {
    t = std::max(t, this->Property->GetMTime());
  }
  if (this->Color)
  {
    t = std::max(t, this->Color->GetMTime());
  }
  if (this->Opacity)
  {
    t = std::max(t, this->Opacity->GetMTime());
  }
  if (this->Table)
  {
    t = std::max(t, this->Table->GetMTime());
  }
  return t;
}

bool vtkTransferFunctionAdaptor::NeedsUpdate()
{
  return this->BuildCount == 0 || this->GetInputsMTime() > this->BuildMTime;
}

//------------------------------------------------------------------------------
bool vtkTransferFunctionAdaptor::ResolveRange(double range[2]) const
{
  if (this->ScalarRange[0] < this->ScalarRange[1])
  {
    range[0] = this->ScalarRange[0];
    range[1] = this->ScalarRange[1];
    return true;
  }
  range[0] = VTK_DOUBLE_MAX;
  range[1] = -VTK_DOUBLE_MAX;
  auto merge = [range](const double* r)
  {
    range[0] = std::min(range[0], r[0]);
    range[1] = std::max(range[1], r[1]);
  };
  if (this->Table)
  {
    merge(this->Table->GetTableRange());
  }
  vtkColorTransferFunction* color = this->Color;
  vtkPiecewiseFunction* opacity = this->Opacity;
  vtkPiecewiseFunction* gray = nullptr;
  if (this->Property)
  {
    if (this->Property->GetColorChannels(this->Component) == 1)
    {
      gray = this->Property->GetGrayTransferFunction(this->Component);
    }
    else
    {
      color = this->Property->GetRGBTransferFunction(this->Component);
    }
    opacity = this->Property->GetScalarOpacity(this->Component);
  }
  if (color && color->GetSize() > 0)
  {
    merge(color->GetRange());
  }
  if (gray && gray->GetSize() > 0)
  {
    merge(gray->GetRange());
  }
  if (opacity && opacity->GetSize() > 0)
  {
    merge(opacity->GetRange());
  }
  return range[0] < range[1];
}

//------------------------------------------------------------------------------
void vtkTransferFunctionAdaptor::EvaluateFunctions(
  double s, double rgb[3], double& alpha, double& unit) const
{
  rgb[0] = rgb[1] = rgb[2] = 1.0;
  alpha = 1.0;
  unit = this->UnitDistance;
  if (this->Property)
  {
    vtkVolumeProperty* p = this->Property;
    if (p->GetColorChannels(this->Component) == 1)
    {
      rgb[0] = rgb[1] = rgb[2] = p->GetGrayTransferFunction(this->Component)->GetValue(s);
    }
    else
    {
      p->GetRGBTransferFunction(this->Component)->GetColor(s, rgb);
    }
    alpha = p->GetScalarOpacity(this->Component)->GetValue(s);
    unit = p->GetScalarOpacityUnitDistance(this->Component);
  }
  else if (this->Table)
  {
    this->Table->GetColor(s, rgb);
    alpha = this->Table->GetOpacity(s);
  }
  else
  {
    if (this->Color)
    {
      this->Color->GetColor(s, rgb);
    }
    if (this->Opacity)
    {
      alpha = this->Opacity->GetValue(s);
    }
  }
  for (int c = 0; c < 3; ++c)
  {
    rgb[c] = std::min(1.0, std::max(0.0, rgb[c]));
  }
  alpha = std::min(1.0, std::max(0.0, alpha));
}

void vtkTransferFunctionAdaptor::EvaluateOptics(double s, double colour[3], double& tau) const
{
  double alpha, unit;
  this->EvaluateFunctions(s, colour, alpha, unit);
  tau = Extinction(alpha, unit);
}

void vtkTransferFunctionAdaptor::EvaluateExact(double s, double rgba[4]) const
{
  double rgb[3], alpha, unit;
  this->EvaluateFunctions(s, rgb, alpha, unit);
  const double a = CorrectOpacity(alpha, this->SampleDistance / unit);
  for (int c = 0; c < 3; ++c)
  {
    rgba[c] = rgb[c] * a;
  }
  rgba[3] = a;
}

//------------------------------------------------------------------------------
// Pre-integration. Along a segment of length L the scalar runs linearly from s_f to s_b; the
// emission-absorption integral over it, front to back, is
//   alpha = 1 - exp(-int_0^L tau), C = int_0^L c tau exp(-int_0^t tau) dt,
// with the extinction tau(s) = -ln(1 - alpha_TF(s)) / unit distance (so that a constant scalar
// gives VTK's 1 - (1 - alpha_TF)^(L / unit)). Between two table nodes the segment spends
// k = L / |j - i| per node interval, so entry (i, j) is the front-to-back composite of the |j - i|
// node-interval steps from node i to node j, each of length k. For one k (one |j - i|) the
// entries are the windows of |j - i| consecutive steps: prefix and suffix composites over blocks
// of that length give every window with two OVER operations (van Herk / Gil-Werman), O(N) per
// |j - i| and O(N^2) for the table, every operation a sum of non-negative terms (stable).
namespace
{
// Every window of `d` consecutive steps (front to back): out[a] = steps[a] o ... o steps[a+d-1].
void SlidingComposites(const std::vector<Segment>& steps, int d, std::vector<Segment>& out)
{
  const int n = static_cast<int>(steps.size());
  assert(d >= 1 && d <= n);
  std::vector<Segment> prefix(n), suffix(n);
  for (int m = 0; m < n; ++m)
  {
    prefix[m] = (m % d == 0) ? steps[m] : Over(prefix[m - 1], steps[m]);
  }
  for (int m = n - 1; m >= 0; --m)
  {
    suffix[m] = (m % d == d - 1 || m == n - 1) ? steps[m] : Over(steps[m], suffix[m + 1]);
  }
  out.resize(n - d + 1);
  for (int a = 0; a + d <= n; ++a)
  {
    out[a] = (a % d == 0) ? suffix[a] : Over(suffix[a], prefix[a + d - 1]);
  }
}
}

void vtkTransferFunctionAdaptor::BuildPreIntegratedTable(int n, std::vector<float>& table) const
{
  assert(n >= 2);
  const double r0 = this->TableRange[0], h = (this->TableRange[1] - r0) / (n - 1.0);
  const double length = this->SampleDistance;
  constexpr int q = 16; // sub-samples per node interval (midpoints) for the steps
  // The functions at the nodes and at q midpoints of every node interval.
  auto sample = [this](double s)
  {
    Optics out;
    this->EvaluateOptics(s, out.Colour, out.Tau);
    return out;
  };
  std::vector<Optics> nodes(n), mids(static_cast<size_t>(n - 1) * q);
  for (int i = 0; i < n; ++i)
  {
    nodes[i] = sample(r0 + h * i);
  }
  for (int m = 0; m + 1 < n; ++m)
  {
    for (int r = 0; r < q; ++r)
    {
      mids[static_cast<size_t>(m) * q + r] = sample(r0 + h * (m + (r + 0.5) / q));
    }
  }

  table.assign(4 * static_cast<size_t>(n) * n, 0.0f);
  auto store = [&table, n](int front, int back, const Segment& seg)
  {
    float* t = table.data() + 4 * (static_cast<size_t>(back) * n + front);
    for (int c = 0; c < 3; ++c)
    {
      t[c] = static_cast<float>(seg.C[c]);
    }
    t[3] = static_cast<float>(seg.A);
  };
  for (int i = 0; i < n; ++i)
  {
    store(i, i, Constant(nodes[i], length));
  }
  // Every |back - front| = d on its own (in parallel; each writes its own entries).
  vtkSMPTools::For(1, n,
    [&](vtkIdType dFirst, vtkIdType dLast)
    {
      std::vector<Segment> up(n - 1), down(n - 1), windows;
      for (int d = static_cast<int>(dFirst); d < static_cast<int>(dLast); ++d)
      {
        const double k = length / d / q; // the length of one sub-sample
        for (int m = 0; m + 1 < n; ++m)
        {
          // Node m to m+1 (scalar rising), and node m+1 to m (falling), q pieces each.
          Segment rising, falling;
          for (int r = 0; r < q; ++r)
          {
            rising = Over(rising, Constant(mids[static_cast<size_t>(m) * q + r], k));
            falling = Over(falling, Constant(mids[static_cast<size_t>(m) * q + (q - 1 - r)], k));
          }
          up[m] = rising;
          // Front to back from the top node down: step t leaves node n-1-t.
          down[n - 2 - m] = falling;
        }
        SlidingComposites(up, d, windows);
        for (int i = 0; i + d < n; ++i)
        {
          store(i, i + d, windows[i]);
        }
        SlidingComposites(down, d, windows);
        for (int t = 0; t + d < n; ++t)
        {
          const int front = n - 1 - t;
          store(front, front - d, windows[t]);
        }
      }
    });
}

void vtkTransferFunctionAdaptor::EvaluateSegmentExact(
  double front, double back, double length, int steps, double rgba[4]) const
{
  // Midpoint pieces of constant colour and extinction, front to back.
  Segment total;
  for (int i = 0; i < steps; ++i)
  {
    Optics o;
    this->EvaluateOptics(front + (back - front) * (i + 0.5) / steps, o.Colour, o.Tau);
    total = Over(total, Constant(o, length / steps));
  }
  std::copy(total.C, total.C + 3, rgba);
  rgba[3] = total.A;
}

void vtkTransferFunctionAdaptor::MapSegment(double front, double back, double rgba[4]) const
{
  // Bilinear between the table's nodes, as a GL_LINEAR 2D texture samples it.
  const int n = this->GetPreIntegratedTableSize();
  assert(n >= 2);
  const double w = this->TableRange[1] - this->TableRange[0];
  auto coordinate = [&](double s, int& i0, double& f)
  {
    const double x = std::min(n - 1.0, std::max(0.0, (s - this->TableRange[0]) / w * (n - 1.0)));
    i0 = std::min(n - 2, static_cast<int>(x));
    f = x - i0;
  };
  int i, j;
  double fi, fj;
  coordinate(front, i, fi);
  coordinate(back, j, fj);
  const float* t = this->PreIntegrated.data();
  for (int c = 0; c < 4; ++c)
  {
    auto at = [&](int a, int b) { return t[4 * (static_cast<size_t>(b) * n + a) + c]; };
    rgba[c] = (1 - fj) * ((1 - fi) * at(i, j) + fi * at(i + 1, j)) +
      fj * ((1 - fi) * at(i, j + 1) + fi * at(i + 1, j + 1));
  }
}

//------------------------------------------------------------------------------
namespace
{
// n nodes spanning `range` at the centres of n texels: t(r0) = 0.5/n, t(r1) = (n - 0.5)/n.
void NodesAtTexelCentres(const double range[2], double n, double& scale, double& shift)
{
  scale = (n - 1.0) / (n * (range[1] - range[0]));
  shift = 0.5 / n - range[0] * scale;
}
}

void vtkTransferFunctionAdaptor::GetTextureCoordinateTransform(double& scale, double& shift) const
{
  const double width = this->TableRange[1] - this->TableRange[0];
  const double n = std::max(1, this->GetTableSize());
  if (this->Interpolate)
  {
    NodesAtTexelCentres(this->TableRange, n, scale, shift);
  }
  else
  {
    // Entries cover equal cells of the range, as vtkLookupTable indexes them.
    scale = 1.0 / width;
    shift = -this->TableRange[0] * scale;
  }
}

void vtkTransferFunctionAdaptor::GetPreIntegratedCoordinateTransform(
  double& scale, double& shift) const
{
  NodesAtTexelCentres(
    this->TableRange, std::max(2, this->GetPreIntegratedTableSize()), scale, shift);
}

//------------------------------------------------------------------------------
void vtkTransferFunctionAdaptor::MapScalar(double s, double rgba[4]) const
{
  const int n = this->GetTableSize();
  assert(n > 0 && "MapScalar needs a built table");
  double scale, shift;
  this->GetTextureCoordinateTransform(scale, shift);
  const double t = std::min(1.0, std::max(0.0, s * scale + shift)) * n; // in texels
  const float* v = this->Values.data();
  if (!this->Interpolate)
  {
    const int i = std::min(n - 1, static_cast<int>(std::floor(t)));
    std::copy(v + 4 * i, v + 4 * i + 4, rgba);
    return;
  }
  // GL linear filtering with clamp-to-edge.
  const double x = std::min(n - 1.0, std::max(0.0, t - 0.5));
  const int i0 = std::min(n - 1, static_cast<int>(std::floor(x)));
  const int i1 = std::min(n - 1, i0 + 1);
  const double f = x - i0;
  for (int c = 0; c < 4; ++c)
  {
    rgba[c] = (1.0 - f) * v[4 * i0 + c] + f * v[4 * i1 + c];
  }
}

//------------------------------------------------------------------------------
void vtkTransferFunctionAdaptor::SampleTable(
  int size, std::vector<float>& values, std::vector<float>* extinction) const
{
  values.resize(4 * static_cast<size_t>(size));
  if (extinction)
  {
    extinction->resize(values.size());
  }
  const double r0 = this->TableRange[0], width = this->TableRange[1] - this->TableRange[0];
  for (int i = 0; i < size; ++i)
  {
    const double s =
      this->Interpolate ? r0 + width * i / (size - 1.0) : r0 + width * (i + 0.5) / size;
    double rgba[4];
    this->EvaluateExact(s, rgba);
    std::copy(rgba, rgba + 4, values.begin() + 4 * i);
    if (extinction)
    {
      double rgb[3], alpha, unit;
      this->EvaluateFunctions(s, rgb, alpha, unit);
      std::copy(rgb, rgb + 3, extinction->begin() + 4 * i);
      (*extinction)[4 * i + 3] =
        static_cast<float>(alpha >= 1.0 ? 1e30 : OpticalDepth(alpha) * this->SampleDistance / unit);
    }
  }
}

namespace
{
// An interpolated extinction-table entry (r, g, b, tau) as the shader turns it into
// premultiplied colour and opacity.
void ExtinctionToPremultiplied(double rgba[4])
{
  const double a = -std::expm1(-rgba[3]);
  for (int c = 0; c < 3; ++c)
  {
    rgba[c] *= a;
  }
  rgba[3] = a;
}
}

//------------------------------------------------------------------------------
double vtkTransferFunctionAdaptor::MeasureError(
  const std::vector<float>& values, bool extinction) const
{
  // Interpolation between nodes i and i + 1 at fraction f, as the shader takes it.
  auto lookup = [&](int i, double f, double table[4])
  {
    for (int c = 0; c < 4; ++c)
    {
      table[c] = (1.0 - f) * values[4 * i + c] + f * values[4 * (i + 1) + c];
    }
    if (extinction)
    {
      ExtinctionToPremultiplied(table);
    }
  };
  // Linear interpolation between table nodes against the exact functions at 0, 1/4, 1/2, 3/4 of
  // each interval (float rounding at the nodes, the curvature between them).
  const int n = static_cast<int>(values.size() / 4);
  const double r0 = this->TableRange[0], width = this->TableRange[1] - this->TableRange[0];
  double worst = 0.0;
  for (int i = 0; i + 1 < n; ++i)
  {
    for (int q = 0; q < 4; ++q)
    {
      const double f = 0.25 * q;
      const double s = r0 + width * (i + f) / (n - 1.0);
      double exact[4], table[4];
      this->EvaluateExact(s, exact);
      lookup(i, f, table);
      for (int c = 0; c < 4; ++c)
      {
        worst = std::max(worst, std::fabs(table[c] - exact[c]));
      }
    }
  }
  // The functions' kinks fall between those points: every node, and every segment's midpoint
  // (where a midpoint/sharpness curve turns).
  std::vector<double> kinks;
  if (this->Property)
  {
    if (this->Property->GetColorChannels(this->Component) == 1)
    {
      AddKinks<4>(this->Property->GetGrayTransferFunction(this->Component), kinks);
    }
    else
    {
      AddKinks<6>(this->Property->GetRGBTransferFunction(this->Component), kinks);
    }
    AddKinks<4>(this->Property->GetScalarOpacity(this->Component), kinks);
  }
  else
  {
    AddKinks<6>(this->Color.GetPointer(), kinks);
    AddKinks<4>(this->Opacity.GetPointer(), kinks);
  }
  for (double s : kinks)
  {
    if (s < r0 || s > r0 + width)
    {
      continue;
    }
    const double x = (s - r0) / width * (n - 1.0);
    const int i = std::max(0, std::min(n - 2, static_cast<int>(std::floor(x))));
    const double f = x - i;
    double exact[4], table[4];
    this->EvaluateExact(s, exact);
    lookup(i, f, table);
    for (int c = 0; c < 4; ++c)
    {
      worst = std::max(worst, std::fabs(table[c] - exact[c]));
    }
  }
  return worst;
}

//------------------------------------------------------------------------------
bool vtkTransferFunctionAdaptor::InternalUpdate()
{
  if (!this->Property && !this->Table && !this->Color && !this->Opacity)
  {
    vtkErrorMacro("No input: set a volume property, functions or a lookup table");
    return false;
  }
  if (this->Property)
  {
    const bool gray = this->Property->GetColorChannels(this->Component) == 1;
    if ((gray && !this->Property->GetGrayTransferFunction(this->Component)) ||
      !this->Property->GetScalarOpacity(this->Component))
    {
      vtkErrorMacro(
        "The volume property has no transfer function for component " << this->Component);
      return false;
    }
  }
  const double unit = this->Property ? this->Property->GetScalarOpacityUnitDistance(this->Component)
                                     : this->UnitDistance;
  if (!(this->SampleDistance > 0.0) || !std::isfinite(this->SampleDistance))
  {
    vtkErrorMacro("SampleDistance " << this->SampleDistance << " must be finite and > 0");
    return false;
  }
  if (!(unit > 0.0) || !std::isfinite(unit))
  {
    vtkErrorMacro(
      "The unit distance (ScalarOpacityUnitDistance) " << unit << " must be finite and > 0");
    return false;
  }
  double range[2];
  if (!this->ResolveRange(range) || !std::isfinite(range[0]) || !std::isfinite(range[1]))
  {
    vtkErrorMacro("The scalar range ["
      << range[0] << ", " << range[1]
      << "] is empty: set ScalarRange or give the functions points");
    return false;
  }
  this->TableRange[0] = range[0];
  this->TableRange[1] = range[1];

  std::vector<float> values, extinction;
  if (this->Table)
  {
    this->Table->Build();
    this->Interpolate = false;
    this->SampleTable(
      static_cast<int>(std::max<vtkIdType>(1, this->Table->GetNumberOfTableValues())), values,
      nullptr);
    this->MaximumError = 0.0; // copied entry for entry: exact up to float rounding
    this->ExtinctionError = 0.0;
  }
  else
  {
    this->Interpolate = true;
    int size = std::min(MinimumTableSize, this->MaximumTableSize);
    for (;;)
    {
      this->SampleTable(size, values, &extinction);
      this->MaximumError = this->MeasureError(values);
      if (this->MaximumError <= this->Tolerance || size >= this->MaximumTableSize)
      {
        break;
      }
      size = std::min(2 * size, this->MaximumTableSize);
    }
    this->ExtinctionError = this->MeasureError(extinction, true);
  }
  this->Values.swap(values);
  this->ExtinctionValues.swap(extinction);
  if (this->PreIntegration)
  {
    this->BuildPreIntegratedTable(this->PreIntegrationTableSize, this->PreIntegrated);
  }
  else
  {
    this->PreIntegrated.clear();
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkTransferFunctionAdaptor::Update()
{
  if (!this->NeedsUpdate())
  {
    return true;
  }
  if (!this->InternalUpdate())
  {
    return false;
  }
  this->BuildMTime = this->GetInputsMTime();
  ++this->BuildCount;
  return true;
}

//------------------------------------------------------------------------------
void vtkTransferFunctionAdaptor::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "VolumeProperty: " << this->Property.GetPointer() << " (component "
     << this->Component << ")\n";
  os << indent << "Color: " << this->Color.GetPointer() << "\n";
  os << indent << "Opacity: " << this->Opacity.GetPointer() << "\n";
  os << indent << "LookupTable: " << this->Table.GetPointer() << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "UnitDistance: " << this->UnitDistance << "\n";
  os << indent << "ScalarRange: " << this->ScalarRange[0] << ", " << this->ScalarRange[1] << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "MaximumTableSize: " << this->MaximumTableSize << "\n";
  os << indent << "TableSize: " << this->GetTableSize() << "\n";
  os << indent << "TableRange: " << this->TableRange[0] << ", " << this->TableRange[1] << "\n";
  os << indent << "Interpolate: " << this->Interpolate << "\n";
  os << indent << "MaximumError: " << this->MaximumError << "\n";
  os << indent << "ExtinctionError: " << this->ExtinctionError << "\n";
  os << indent << "BuildCount: " << this->BuildCount << "\n";
}
