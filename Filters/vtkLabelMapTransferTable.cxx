#include "vtkLabelMapTransferTable.h"

#include "vtkColorTransferFunction.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <set>

vtkStandardNewMacro(vtkLabelMapTransferTable);

namespace
{
// One label's functions: its own where it has them, else the property's (component 0's).
struct LabelFunctions
{
  vtkColorTransferFunction* Color = nullptr;
  vtkPiecewiseFunction* Gray = nullptr;
  vtkPiecewiseFunction* Opacity = nullptr;

  LabelFunctions(vtkVolumeProperty* p, int label)
  {
    this->Color = label > 0 ? p->GetLabelColor(label) : nullptr;
    if (!this->Color)
    {
      if (p->GetColorChannels(0) == 1)
      {
        this->Gray = p->GetGrayTransferFunction(0);
      }
      else
      {
        this->Color = p->GetRGBTransferFunction(0);
      }
    }
    this->Opacity = label > 0 ? p->GetLabelScalarOpacity(label) : nullptr;
    if (!this->Opacity)
    {
      this->Opacity = p->GetScalarOpacity(0);
    }
  }

  void At(double s, double c[3], double& a) const
  {
    a = this->Opacity->GetValue(s);
    a = a > 0.0 ? (a < 1.0 ? a : 1.0) : 0.0; // NaN -> 0
    if (this->Color)
    {
      this->Color->GetColor(s, c);
    }
    else
    {
      c[0] = c[1] = c[2] = this->Gray->GetValue(s);
    }
  }
};

// Premultiplied RGBA at s: the property's functions (base), or a label's own mixed with them by
// the blend factor f as VTK's ray caster mixes them (the base colour black where its opacity
// is 0).
void Mixed(
  const LabelFunctions& base, const LabelFunctions* own, double f, double s, double rgba[4])
{
  double c[3], a;
  base.At(s, c, a);
  if (own)
  {
    double cl[3], al;
    own->At(s, cl, al);
    const double k0 = a > 0.0 ? 1.0 - f : 0.0;
    for (int k = 0; k < 3; ++k)
    {
      c[k] = k0 * c[k] + f * cl[k];
    }
    a = (1.0 - f) * a + f * al;
  }
  for (int k = 0; k < 3; ++k)
  {
    rgba[k] = std::min(1.0, std::max(0.0, c[k])) * a;
  }
  rgba[3] = a;
}

// The labels above 0 with functions of their own.
std::set<int> OwnLabels(vtkVolumeProperty* p)
{
  std::set<int> labels;
  for (int l : p->GetLabelMapLabels())
  {
    if (l > 0 && (p->GetLabelColor(l) || p->GetLabelScalarOpacity(l)))
    {
      labels.insert(l);
    }
  }
  return labels;
}
}

vtkLabelMapTransferTable::vtkLabelMapTransferTable() = default;
vtkLabelMapTransferTable::~vtkLabelMapTransferTable() = default;

void vtkLabelMapTransferTable::SetVolumeProperty(vtkVolumeProperty* property)
{
  if (this->VolumeProperty != property)
  {
    this->VolumeProperty = property;
    this->Modified();
  }
}

vtkVolumeProperty* vtkLabelMapTransferTable::GetVolumeProperty()
{
  return this->VolumeProperty;
}

std::vector<double> vtkLabelMapTransferTable::Key() const
{
  vtkVolumeProperty* p = this->VolumeProperty;
  std::vector<double> key = { this->ScalarRange[0], this->ScalarRange[1], this->BlendFactor,
    this->Tolerance, static_cast<double>(p->GetMTime()) };
  // Only the colour function in use: asking a property for the other kind makes it one (and
  // switches its colour channels to it).
  vtkObject* color = p->GetColorChannels(0) == 1
    ? static_cast<vtkObject*>(p->GetGrayTransferFunction(0))
    : static_cast<vtkObject*>(p->GetRGBTransferFunction(0));
  key.push_back(p->GetColorChannels(0));
  for (vtkObject* f : { color, static_cast<vtkObject*>(p->GetScalarOpacity(0)) })
  {
    key.push_back(f ? static_cast<double>(f->GetMTime()) : -1.0);
  }
  for (int l : p->GetLabelMapLabels())
  {
    key.push_back(l);
    vtkObject* c = p->GetLabelColor(l);
    vtkObject* o = p->GetLabelScalarOpacity(l);
    key.push_back(c ? static_cast<double>(c->GetMTime()) : -1.0);
    key.push_back(o ? static_cast<double>(o->GetMTime()) : -1.0);
  }
  return key;
}

bool vtkLabelMapTransferTable::Update()
{
  vtkVolumeProperty* p = this->VolumeProperty;
  if (!p)
  {
    vtkErrorMacro("No VolumeProperty set.");
    return false;
  }
  const double r0 = this->ScalarRange[0], r1 = this->ScalarRange[1];
  if (!(r0 < r1) || !std::isfinite(r0) || !std::isfinite(r1))
  {
    vtkErrorMacro("The scalar range [" << r0 << ", " << r1 << "] is empty.");
    return false;
  }
  if (!p->GetScalarOpacity(0) ||
    !(p->GetColorChannels(0) == 1 ? static_cast<vtkObject*>(p->GetGrayTransferFunction(0))
                                  : static_cast<vtkObject*>(p->GetRGBTransferFunction(0))))
  {
    vtkErrorMacro("The VolumeProperty has no scalar opacity or colour function.");
    return false;
  }
  std::vector<double> key = this->Key();
  if (key == this->BuiltFor)
  {
    return true;
  }
  const std::set<int> labels = OwnLabels(p);
  const int rows = labels.empty() ? 1 : *labels.rbegin() + 1;

  // The node count: the largest an adaptor chooses for the property's functions or a label's.
  int size = 2;
  vtkNew<vtkTransferFunctionAdaptor> adaptor;
  adaptor->SetScalarRange(r0, r1);
  adaptor->SetTolerance(this->Tolerance);
  std::vector<int> sized = { 0 };
  sized.insert(sized.end(), labels.begin(), labels.end());
  for (int l : sized)
  {
    const LabelFunctions f(p, l);
    vtkNew<vtkColorTransferFunction> grayAsColor;
    vtkColorTransferFunction* color = f.Color;
    if (!color)
    {
      // The gray function as a colour function of the same nodes, for the adaptor alone.
      double node[4];
      for (int i = 0; i < f.Gray->GetSize(); ++i)
      {
        f.Gray->GetNodeValue(i, node);
        grayAsColor->AddRGBPoint(node[0], node[1], node[1], node[1], node[2], node[3]);
      }
      color = grayAsColor;
    }
    adaptor->SetFunctions(color, f.Opacity);
    adaptor->SetUnitDistance(1.0);
    adaptor->SetSampleDistance(1.0);
    if (!adaptor->Update())
    {
      vtkErrorMacro("The functions of label " << l << " cannot be tabulated.");
      return false;
    }
    size = std::max(size, adaptor->GetTableSize());
  }

  std::vector<float> values(static_cast<size_t>(4) * size * rows);
  const LabelFunctions base(p, 0);
  const double f = this->BlendFactor;
  for (int l = 0; l < rows; ++l)
  {
    const bool own = labels.count(l) > 0;
    const LabelFunctions fl(p, own ? l : 0);
    float* row = values.data() + static_cast<size_t>(4) * size * l;
    for (int i = 0; i < size; ++i)
    {
      double rgba[4];
      Mixed(base, own ? &fl : nullptr, f, r0 + (r1 - r0) * i / (size - 1.0), rgba);
      std::copy(rgba, rgba + 4, row + 4 * i);
    }
  }
  this->Values.swap(values);
  this->Size = size;
  this->Rows = rows;
  this->BuiltFor.swap(key);
  ++this->BuildCount;
  return true;
}

void vtkLabelMapTransferTable::GetTextureCoordinateTransform(double& scale, double& shift) const
{
  const double n = std::max(1, this->Size);
  scale = (n - 1.0) / (n * (this->ScalarRange[1] - this->ScalarRange[0]));
  shift = 0.5 / n - this->ScalarRange[0] * scale;
}

void vtkLabelMapTransferTable::EvaluateExact(int label, double s, double rgba[4]) const
{
  vtkVolumeProperty* p = this->VolumeProperty;
  const LabelFunctions base(p, 0), fl(p, label);
  Mixed(base, OwnLabels(p).count(label) ? &fl : nullptr, this->BlendFactor, s, rgba);
}

void vtkLabelMapTransferTable::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "VolumeProperty: " << static_cast<void*>(this->VolumeProperty.GetPointer())
     << "\n";
  os << indent << "ScalarRange: " << this->ScalarRange[0] << ", " << this->ScalarRange[1] << "\n";
  os << indent << "BlendFactor: " << this->BlendFactor << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "Table: " << this->Rows << " rows of " << this->Size << " nodes\n";
}
