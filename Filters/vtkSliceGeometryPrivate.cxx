// The checks and bookkeeping vtkViewAlignedSliceGeometry, vtkAxisAlignedSliceGeometry and
// vtkTetrahedralSliceGeometry share (declared in vtkSliceGeometryPrivate.h).
#include "vtkSliceGeometryPrivate.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkObject.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"

#include <string>

namespace vtkSliceGeometryPrivate
{
bool ReadBoxToWorldMatrix(vtkObject* self, vtkMatrix4x4* matrix, double singularTolerance,
  double m[16], Frame& frame, Vec3 column[3], double& det)
{
  if (matrix)
  {
    std::copy(&matrix->Element[0][0], &matrix->Element[0][0] + 16, m);
  }
  else
  {
    vtkMatrix4x4::Identity(m);
  }
  if (!AllFinite(m, 16))
  {
    vtkErrorWithObjectMacro(self, << "BoxToWorldMatrix has a non-finite element");
    return false;
  }
  if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0)
  {
    vtkErrorWithObjectMacro(self, << "BoxToWorldMatrix is not affine: its last row is " << m[12]
                                  << " " << m[13] << " " << m[14] << " " << m[15]
                                  << ", not 0 0 0 1");
    return false;
  }
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      frame.L[i][j] = m[4 * i + j];
      column[j][i] = m[4 * i + j];
    }
  }
  det = Dot(column[0], Cross(column[1], column[2]));
  if (!(std::fabs(det) > singularTolerance * Norm(column[0]) * Norm(column[1]) * Norm(column[2])))
  {
    vtkErrorWithObjectMacro(self, << "BoxToWorldMatrix is singular (determinant " << det << ")");
    return false;
  }
  return true;
}

void SetCentreWorld(Frame& frame, const double m[16])
{
  for (int i = 0; i < 3; ++i)
  {
    frame.CentreWorld[i] = frame.L[i][0] * frame.CentreBox[0] + frame.L[i][1] * frame.CentreBox[1] +
      frame.L[i][2] * frame.CentreBox[2] + m[4 * i + 3];
  }
}

bool CheckCroppingBox(vtkObject* self, const double crop[6])
{
  if (!AllFinite(crop, 6) || crop[0] > crop[1] || crop[2] > crop[3] || crop[4] > crop[5])
  {
    vtkErrorWithObjectMacro(
      self, << "CroppingBox must be finite with min <= max on every axis, got " << crop[0] << " "
            << crop[1] << " " << crop[2] << " " << crop[3] << " " << crop[4] << " " << crop[5]);
    return false;
  }
  return true;
}

bool MakeCheckedHalfSpace(vtkObject* self, const Frame& frame, const double origin[3],
  const double normal[3], double size, double onPlaneTolerance, const char* what, HalfSpace& h)
{
  Vec3 unit;
  if (!AllFinite(origin, 3) || !Normalize(normal, unit))
  {
    vtkErrorWithObjectMacro(
      self, << what << " must have a finite origin and a finite, non-zero normal, got "
            << "origin " << origin[0] << " " << origin[1] << " " << origin[2] << " normal "
            << normal[0] << " " << normal[1] << " " << normal[2]);
    return false;
  }
  h = MakeHalfSpace(frame, origin, unit, size, onPlaneTolerance);
  return true;
}

bool AppendClippingHalfSpaces(vtkObject* self, vtkPlaneCollection* planes, const Frame& frame,
  double size, double onPlaneTolerance, std::vector<HalfSpace>& halfSpaces,
  std::vector<double>* inputs)
{
  if (!planes)
  {
    return true;
  }
  vtkCollectionSimpleIterator it;
  planes->InitTraversal(it);
  int index = 0;
  while (vtkPlane* plane = planes->GetNextPlane(it))
  {
    const double* origin = plane->GetOrigin();
    const double* normal = plane->GetNormal();
    const std::string what = "ClippingPlanes plane " + std::to_string(index++);
    HalfSpace h;
    if (!MakeCheckedHalfSpace(self, frame, origin, normal, size, onPlaneTolerance, what.c_str(), h))
    {
      return false;
    }
    halfSpaces.push_back(h);
    if (inputs)
    {
      inputs->insert(inputs->end(), origin, origin + 3);
      inputs->insert(inputs->end(), normal, normal + 3);
    }
  }
  return true;
}

void ReadCamera(vtkCamera* camera, double dop[3], double position[3], double& nearDistance)
{
  camera->GetDirectionOfProjection(dop);
  camera->GetPosition(position);
  nearDistance = camera->GetClippingRange()[0];
}

vtkMTimeType GetInputsMTime(vtkMTimeType t, vtkMatrix4x4* matrix, vtkPlaneCollection* planes)
{
  if (matrix)
  {
    t = std::max(t, matrix->GetMTime());
  }
  if (planes)
  {
    t = std::max(t, planes->GetMTime());
    vtkCollectionSimpleIterator it;
    planes->InitTraversal(it);
    while (vtkPlane* plane = planes->GetNextPlane(it))
    {
      t = std::max(t, plane->GetMTime());
    }
  }
  return t;
}
} // namespace vtkSliceGeometryPrivate
