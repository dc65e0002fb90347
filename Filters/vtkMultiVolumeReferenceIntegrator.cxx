#include "vtkMultiVolumeReferenceIntegrator.h"

#include "vtkAbstractMapper.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkEmissionAbsorptionPrivate.h" // For Extinction
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkReferencePixelRaysPrivate.h" // For TraceRows, Classifier
#include "vtkReferenceRayWalkerPrivate.h" // For CropIntervals, CroppingPlanesInField
#include "vtkRegionOfInterestSurface.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"
#include "vtkVolumeReferenceIntegrator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkMultiVolumeReferenceIntegrator);

namespace
{
using vtkEmissionAbsorptionPrivate::Extinction;
using vtkReferenceIntegratorPrivate::Classifier;
using vtkReferenceIntegratorPrivate::ClassifierCopy;

// One volume as the rays read it.
struct Field
{
  double W2I[12];             // world -> continuous index (from the extent's first point)
  double Hi[3];               // the box in those indices: [0, Hi]
  int Dims[3];                // points
  std::vector<double> Values; // point values, x fastest
  bool Linear = true;
  double Unit = 1.0;
  vtkPiecewiseFunction* Opacity = nullptr; // the property's (copied per thread)
  vtkColorTransferFunction* Color = nullptr;
  vtkPiecewiseFunction* Gray = nullptr;
  vtkSmartPointer<vtkRegionOfInterestSurface> Region; // or none
  double W2D[12];                                     // world -> data (the region's space)
  bool Crop = false;                                  // cropping: kept regions only
  double CropPlanes[6];                               // ... its planes in index space
  int CropFlags = 0;

  double Sample(const double p[3]) const
  {
    if (!this->Linear)
    {
      vtkIdType idx[3];
      for (int a = 0; a < 3; ++a)
      {
        idx[a] = std::min<vtkIdType>(this->Dims[a] - 1,
          std::max<vtkIdType>(0, static_cast<vtkIdType>(std::floor(p[a] + 0.5))));
      }
      return this
        ->Values[static_cast<size_t>((idx[2] * this->Dims[1] + idx[1]) * this->Dims[0] + idx[0])];
    }
    vtkIdType i0[3];
    double f[3];
    for (int a = 0; a < 3; ++a)
    {
      const double c = std::min(std::max(p[a], 0.0), this->Hi[a]);
      i0[a] = std::min<vtkIdType>(this->Dims[a] - 2, static_cast<vtkIdType>(std::floor(c)));
      f[a] = c - static_cast<double>(i0[a]);
    }
    const vtkIdType sx = 1, sy = this->Dims[0],
                    sz = static_cast<vtkIdType>(this->Dims[0]) * this->Dims[1];
    const double* v = this->Values.data() + i0[2] * sz + i0[1] * sy + i0[0];
    auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
    const double c00 = lerp(v[0], v[sx], f[0]), c10 = lerp(v[sy], v[sy + sx], f[0]);
    const double c01 = lerp(v[sz], v[sz + sx], f[0]), c11 = lerp(v[sz + sy], v[sz + sy + sx], f[0]);
    return lerp(lerp(c00, c10, f[1]), lerp(c01, c11, f[1]), f[2]);
  }
};

// One thread's tracer of the volumes' rays (TraceRows): every volume's chord and parts of the ray
// and the cell faces along it cut the ray; between the cuts the midpoint rule of Step, every
// volume classified with the thread's copies of its transfer functions.
class MultiTracer
{
public:
  struct Shared
  {
    const std::vector<Field>* Fields;
    double Step;
  };

  MultiTracer(const Shared& shared, const Classifier* cl)
    : Fields(*shared.Fields)
    , Step(shared.Step)
    , Cl(cl)
    , Tin(this->Fields.size())
    , Tout(this->Fields.size())
    , O(3 * this->Fields.size())
    , D(3 * this->Fields.size())
    , Parts(this->Fields.size())
  {
  }

  void BeginRow(vtkIdType) {}
  void EndRow(vtkIdType) {}
  void Trace(const double origin[3], const double dir[3], double tmax, double rgba[4])
  {
    if (this->Cut(origin, dir, tmax))
    {
      this->Integrate(rgba);
    }
  }

private:
  bool Cut(const double origin[3], const double dir[3], double tmax);
  void Integrate(double rgba[4]);

  const std::vector<Field>& Fields;
  const double Step;
  const Classifier* Cl; // one a volume
  std::vector<double> Cuts, Tin, Tout, O, D;
  std::vector<std::vector<double>> Parts; // each volume's parts of the ray (regions, cropping)
  std::vector<double> Kept;               // scratch of the cropping's cut
};

// Each volume's chord and cell faces along the ray, sorted in Cuts; false where there are none.
bool MultiTracer::Cut(const double origin[3], const double dir[3], double tmax)
{
  const std::vector<Field>& fields = this->Fields;
  const size_t n = fields.size();
  std::vector<double>& cuts = this->Cuts;
  std::vector<double>& tin = this->Tin;
  std::vector<double>& tout = this->Tout;
  std::vector<double>& o = this->O;
  std::vector<double>& d = this->D;
  std::vector<std::vector<double>>& parts = this->Parts;
  cuts.clear();
  for (size_t v = 0; v < n; ++v)
  {
    const Field& f = fields[v];
    double a = 0.0, b = tmax;
    for (int k = 0; k < 3; ++k)
    {
      const double* r = f.W2I + 4 * k;
      o[3 * v + k] = r[0] * origin[0] + r[1] * origin[1] + r[2] * origin[2] + r[3];
      d[3 * v + k] = r[0] * dir[0] + r[1] * dir[1] + r[2] * dir[2];
      const double ok0 = o[3 * v + k], dk = d[3 * v + k];
      if (dk == 0.0)
      {
        if (ok0 < 0.0 || ok0 > f.Hi[k])
        {
          b = -1.0;
        }
        continue;
      }
      double t1 = (0.0 - ok0) / dk, t2 = (f.Hi[k] - ok0) / dk;
      if (t1 > t2)
      {
        std::swap(t1, t2);
      }
      a = std::max(a, t1);
      b = std::min(b, t2);
    }
    tin[v] = a;
    tout[v] = b;
    if (!(a < b))
    {
      continue;
    }
    parts[v].assign({ a, b });
    if (f.Region)
    {
      double od[3], dd[3];
      for (int k = 0; k < 3; ++k)
      {
        const double* r = f.W2D + 4 * k;
        od[k] = r[0] * origin[0] + r[1] * origin[1] + r[2] * origin[2] + r[3];
        dd[k] = r[0] * dir[0] + r[1] * dir[1] + r[2] * dir[2];
      }
      f.Region->GetIntervals(od, dd, a, b, parts[v]);
    }
    if (f.Crop)
    {
      vtkReferenceIntegratorPrivate::CropIntervals(
        f.CropPlanes, f.CropFlags, &o[3 * v], &d[3 * v], parts[v], this->Kept);
    }
    cuts.insert(cuts.end(), parts[v].begin(), parts[v].end());
    const double offset = f.Linear ? 0.0 : 0.5;
    for (int k = 0; k < 3; ++k)
    {
      const double dk = d[3 * v + k];
      if (dk == 0.0)
      {
        continue;
      }
      const double pa = o[3 * v + k] + dk * a, pb = o[3 * v + k] + dk * b;
      for (double m = std::floor(std::min(pa, pb) - offset) + 1.0; m + offset < std::max(pa, pb);
           m += 1.0)
      {
        cuts.push_back((m + offset - o[3 * v + k]) / dk);
      }
    }
  }
  if (cuts.empty())
  {
    return false;
  }
  std::sort(cuts.begin(), cuts.end());
  return true;
}

// The midpoint rule between the cuts, front to back, every volume's extinction and emission
// summed at each sample point.
void MultiTracer::Integrate(double rgba[4])
{
  const std::vector<Field>& fields = this->Fields;
  const size_t n = fields.size();
  const std::vector<double>& cuts = this->Cuts;
  const std::vector<double>& tin = this->Tin;
  const std::vector<double>& tout = this->Tout;
  const std::vector<double>& o = this->O;
  const std::vector<double>& d = this->D;
  const std::vector<std::vector<double>>& parts = this->Parts;
  double I[3] = { 0.0, 0.0, 0.0 }, T = 1.0;
  bool done = false;
  for (size_t c = 0; c + 1 < cuts.size() && !done; ++c)
  {
    const double a = cuts[c], b = cuts[c + 1];
    if (!(b > a))
    {
      continue;
    }
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a) / this->Step)));
    const double h = (b - a) / steps;
    for (int s = 0; s < steps && !done; ++s)
    {
      const double t = a + (s + 0.5) * h;
      double mu = 0.0, E[3] = { 0.0, 0.0, 0.0 };
      for (size_t v = 0; v < n && !done; ++v)
      {
        if (!(t >= tin[v] && t <= tout[v]))
        {
          continue;
        }
        bool inside = false;
        for (size_t q = 0; q + 1 < parts[v].size() && !inside; q += 2)
        {
          inside = t >= parts[v][q] && t <= parts[v][q + 1];
        }
        if (!inside)
        {
          continue;
        }
        const Field& f = fields[v];
        const double p[3] = { o[3 * v] + t * d[3 * v], o[3 * v + 1] + t * d[3 * v + 1],
          o[3 * v + 2] + t * d[3 * v + 2] };
        const double value = f.Sample(p);
        if (!std::isfinite(value))
        {
          continue;
        }
        const double alpha = this->Cl[v].Alpha(value);
        double rgb[3];
        this->Cl[v].Rgb(value, rgb);
        if (alpha >= 1.0)
        {
          // Opaque here: the rest of the light comes from this point.
          for (int k = 0; k < 3; ++k)
          {
            I[k] += T * rgb[k];
          }
          T = 0.0;
          done = true;
          break;
        }
        if (alpha <= 0.0)
        {
          continue;
        }
        const double m = Extinction(alpha, f.Unit);
        mu += m;
        for (int k = 0; k < 3; ++k)
        {
          E[k] += m * rgb[k];
        }
      }
      if (done || !(mu > 0.0))
      {
        continue;
      }
      const double absorbed = -std::expm1(-mu * h);
      for (int k = 0; k < 3; ++k)
      {
        I[k] += T * absorbed * E[k] / mu;
      }
      T *= 1.0 - absorbed;
      done = T < 1e-12;
    }
  }
  rgba[0] = I[0];
  rgba[1] = I[1];
  rgba[2] = I[2];
  rgba[3] = 1.0 - T;
}

// Volume v of the integrator's inputs (`in`, its Input) made into a Field: its values, world ->
// index and world -> data transforms, interpolation, unit distance, region and transfer
// functions; finest becomes the shortest index edge in world units so far. False, with the
// reason in `error`, on input that cannot be rendered.
template <class In>
bool SetUpField(const In& in, size_t v, Field& f, double& finest, std::ostream& error)
{
  if (!in.Image || !in.Property)
  {
    error << "volume " << v << " has no image or no property";
    return false;
  }
  vtkDataArray* scalars = in.Image->GetPointData()->GetScalars();
  in.Image->GetDimensions(f.Dims);
  const vtkIdType points = static_cast<vtkIdType>(f.Dims[0]) * f.Dims[1] * f.Dims[2];
  if (!scalars || scalars->GetNumberOfComponents() != 1 || scalars->GetNumberOfTuples() != points ||
    f.Dims[0] < 2 || f.Dims[1] < 2 || f.Dims[2] < 2)
  {
    error << "volume " << v
          << " needs one-component point scalars on at least 2 points along every axis";
    return false;
  }
  f.Values.resize(static_cast<size_t>(points));
  for (vtkIdType p = 0; p < points; ++p)
  {
    f.Values[static_cast<size_t>(p)] = scalars->GetComponent(p, 0);
  }
  for (int a = 0; a < 3; ++a)
  {
    f.Hi[a] = f.Dims[a] - 1.0;
  }
  // World -> index from the extent's first point: (volume matrix * index-to-physical)^-1.
  vtkNew<vtkMatrix4x4> toWorld, toIndex;
  if (in.Matrix)
  {
    vtkMatrix4x4::Multiply4x4(in.Matrix, in.Image->GetIndexToPhysicalMatrix(), toWorld);
  }
  else
  {
    toWorld->DeepCopy(in.Image->GetIndexToPhysicalMatrix());
  }
  if (toWorld->Determinant() == 0.0)
  {
    error << "volume " << v << "'s index-to-world transform is singular";
    return false;
  }
  vtkMatrix4x4::Invert(toWorld, toIndex);
  int extent[6];
  in.Image->GetExtent(extent);
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      f.W2I[4 * r + c] = toIndex->GetElement(r, c);
    }
    f.W2I[4 * r + 3] -= extent[2 * r];
    const double edge = std::sqrt(toWorld->GetElement(0, r) * toWorld->GetElement(0, r) +
      toWorld->GetElement(1, r) * toWorld->GetElement(1, r) +
      toWorld->GetElement(2, r) * toWorld->GetElement(2, r));
    finest = std::min(finest, edge);
  }
  f.Linear = in.Property->GetInterpolationType() != VTK_NEAREST_INTERPOLATION;
  f.Unit = in.Property->GetScalarOpacityUnitDistance(0);
  if (!(f.Unit > 0.0))
  {
    error << "volume " << v << "'s ScalarOpacityUnitDistance " << f.Unit << " must be positive";
    return false;
  }
  if (in.Region)
  {
    f.Region = vtkSmartPointer<vtkRegionOfInterestSurface>::New();
    f.Region->SetRegion(in.Region);
    if (!f.Region->Update())
    {
      error << "volume " << v << "'s region of interest cannot be used";
      return false;
    }
    vtkNew<vtkMatrix4x4> toData;
    if (in.Matrix)
    {
      vtkMatrix4x4::Invert(in.Matrix, toData);
    }
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        f.W2D[4 * r + c] = toData->GetElement(r, c);
      }
    }
  }
  f.Opacity = in.Property->GetScalarOpacity(0);
  if (in.Property->GetColorChannels(0) == 1)
  {
    f.Gray = in.Property->GetGrayTransferFunction(0);
  }
  else
  {
    f.Color = in.Property->GetRGBTransferFunction(0);
  }
  return true;
}
}

//------------------------------------------------------------------------------
vtkMultiVolumeReferenceIntegrator::vtkMultiVolumeReferenceIntegrator() = default;
vtkMultiVolumeReferenceIntegrator::~vtkMultiVolumeReferenceIntegrator() = default;

void vtkMultiVolumeReferenceIntegrator::AddVolume(
  vtkImageData* image, vtkVolumeProperty* property, vtkMatrix4x4* matrix)
{
  this->Volumes.push_back({ image, property, matrix, nullptr });
  this->Modified();
}

void vtkMultiVolumeReferenceIntegrator::SetRegionOfInterest(int index, vtkDataSet* region)
{
  if (index < 0 || index >= static_cast<int>(this->Volumes.size()))
  {
    vtkErrorMacro(
      "SetRegionOfInterest: no volume " << index << " (there are " << this->Volumes.size() << ")");
    return;
  }
  this->Volumes[static_cast<size_t>(index)].Region = region;
  this->Modified();
}

void vtkMultiVolumeReferenceIntegrator::RemoveAllVolumes()
{
  this->Volumes.clear();
  this->Modified();
}

vtkImageData* vtkMultiVolumeReferenceIntegrator::GetOutput()
{
  return this->Output;
}

//------------------------------------------------------------------------------
int vtkMultiVolumeReferenceIntegrator::Render()
{
  if (this->Volumes.empty() || this->Volumes.size() > 8)
  {
    vtkErrorMacro("Render: add 1 to 8 volumes (there are " << this->Volumes.size() << ")");
    return 0;
  }
  if (!this->Camera)
  {
    vtkErrorMacro("Render: no camera");
    return 0;
  }
  const int w = this->ImageSize[0], h = this->ImageSize[1];
  if (w < 1 || h < 1)
  {
    vtkErrorMacro("Render: ImageSize " << w << " x " << h << " must be positive");
    return 0;
  }
  if (this->BlendMode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    return this->RenderEachAlone();
  }
  std::vector<Field> fields(this->Volumes.size());
  double finest = std::numeric_limits<double>::max();
  for (size_t v = 0; v < this->Volumes.size(); ++v)
  {
    std::ostringstream error;
    if (!SetUpField(this->Volumes[v], v, fields[v], finest, error))
    {
      vtkErrorMacro("Render: " << error.str());
      return 0;
    }
  }
  if (this->Cropping)
  {
    Field& f = fields[0];
    f.Crop = true;
    f.CropFlags = this->CroppingRegionFlags;
    vtkReferenceIntegratorPrivate::CroppingPlanesInField(
      this->Volumes[0].Image, this->CroppingRegionPlanes, f.CropPlanes);
  }
  vtkReferenceIntegratorPrivate::PixelGrid grid;
  vtkMatrix4x4::DeepCopy(grid.InvProj,
    this->Camera->GetCompositeProjectionTransformMatrix(static_cast<double>(w) / h, -1, 1));
  vtkMatrix4x4::Invert(grid.InvProj, grid.InvProj);
  grid.Width = w;
  grid.Height = h;
  const MultiTracer::Shared shared{ &fields, finest / this->StepsPerVoxel };
  std::vector<std::unique_ptr<ClassifierCopy>> functions;
  std::vector<ClassifierCopy*> copies;
  for (size_t v = 0; v < fields.size(); ++v)
  {
    functions.emplace_back(new ClassifierCopy);
    functions[v]->Opacity = fields[v].Opacity;
    functions[v]->Color = fields[v].Color;
    functions[v]->Gray = fields[v].Gray;
    copies.push_back(functions[v].get());
  }
  vtkNew<vtkDoubleArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  vtkReferenceIntegratorPrivate::TraceRows<MultiTracer>(
    grid, rgba->GetPointer(0), shared, copies.data(), static_cast<int>(copies.size()));
  this->Output->Initialize();
  this->Output->SetDimensions(w, h, 1);
  this->Output->GetPointData()->SetScalars(rgba);
  return 1;
}

//------------------------------------------------------------------------------
int vtkMultiVolumeReferenceIntegrator::RenderEachAlone()
{
  const int mode = this->BlendMode;
  if (mode != vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND &&
    mode != vtkVolumeMapper::MINIMUM_INTENSITY_BLEND &&
    mode != vtkVolumeMapper::AVERAGE_INTENSITY_BLEND && mode != vtkVolumeMapper::ADDITIVE_BLEND)
  {
    vtkErrorMacro("Render: BlendMode " << mode
                                       << " is not one several volumes take (composite, maximum, "
                                          "minimum, average or additive intensity)");
    return 0;
  }
  const int w = this->ImageSize[0], h = this->ImageSize[1];
  const vtkIdType values = 4 * static_cast<vtkIdType>(w) * h;
  vtkNew<vtkDoubleArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  rgba->Fill(0.0);
  double* sum = rgba->GetPointer(0);
  for (size_t v = 0; v < this->Volumes.size(); ++v)
  {
    const Input& in = this->Volumes[v];
    vtkNew<vtkVolumeReferenceIntegrator> alone;
    alone->SetInputData(in.Image);
    alone->SetVolumeProperty(in.Property);
    alone->SetVolumeMatrix(in.Matrix);
    alone->SetRegionOfInterest(in.Region);
    alone->SetCamera(this->Camera);
    alone->SetImageSize(w, h);
    alone->SetBlendMode(mode);
    alone->SetAverageIPScalarRange(this->AverageIPScalarRange);
    if (v == 0 && this->Cropping)
    {
      alone->CroppingOn();
      alone->SetCroppingRegionPlanes(this->CroppingRegionPlanes);
      alone->SetCroppingRegionFlags(this->CroppingRegionFlags);
    }
    if (!in.Image || !in.Property || !alone->Render())
    {
      vtkErrorMacro("Render: volume " << v
                                      << " cannot be integrated (an image, a property and "
                                         "one-component point scalars are needed)");
      return 0;
    }
    const double* picture =
      vtkDoubleArray::SafeDownCast(alone->GetOutput()->GetPointData()->GetScalars())->GetPointer(0);
    for (vtkIdType i = 0; i < values; ++i)
    {
      sum[i] += picture[i];
    }
  }
  for (vtkIdType i = 0; i < values; ++i)
  {
    sum[i] = std::min(1.0, std::max(0.0, sum[i]));
  }
  this->Output->Initialize();
  this->Output->SetDimensions(w, h, 1);
  this->Output->GetPointData()->SetScalars(rgba);
  return 1;
}

//------------------------------------------------------------------------------
void vtkMultiVolumeReferenceIntegrator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Volumes: " << this->Volumes.size() << "\n";
  os << indent << "ImageSize: " << this->ImageSize[0] << " x " << this->ImageSize[1] << "\n";
  os << indent << "StepsPerVoxel: " << this->StepsPerVoxel << "\n";
  os << indent << "BlendMode: " << this->BlendMode << "\n";
  os << indent << "Cropping: " << this->Cropping << " (flags " << this->CroppingRegionFlags
     << ")\n";
  os << indent << "AverageIPScalarRange: (" << this->AverageIPScalarRange[0] << ", "
     << this->AverageIPScalarRange[1] << ")\n";
}
