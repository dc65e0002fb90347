#include "vtkTextureSliceFrame.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkCamera.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"

#include <algorithm>
#include <cmath>

namespace lamina
{
void BoxAxisOrder(int axis, int order[3])
{
  order[0] = 0;
  order[1] = 1;
  order[2] = 2;
  if (axis >= 0)
  {
    vtkAxisAlignedSliceGeometry::GetInPlaneAxes(axis, order[0], order[1]);
    order[2] = axis;
  }
}

double ColumnNorm(vtkMatrix4x4* m, int c)
{
  return std::sqrt(m->GetElement(0, c) * m->GetElement(0, c) +
    m->GetElement(1, c) * m->GetElement(1, c) + m->GetElement(2, c) * m->GetElement(2, c));
}

void EyeInIndex(vtkCamera* camera, vtkMatrix4x4* indexToWorld, const double (&inverse)[3][3],
  const double* box, double eyeIndex[3])
{
  double eye[3], view[3];
  camera->GetPosition(eye);
  camera->GetDirectionOfProjection(view);
  const bool parallel = camera->GetParallelProjection() != 0;
  for (int r = 0; r < 3; ++r)
  {
    eyeIndex[r] = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      const double d = parallel ? view[c] : eye[c] - indexToWorld->GetElement(c, 3);
      eyeIndex[r] += inverse[r][c] * d;
    }
    eyeIndex[r] -= parallel ? 0.0 : box[2 * r];
  }
}

void EstimatorViewDirection(
  vtkCamera* camera, vtkVolume* vol, vtkImageData* input, double direction[3])
{
  vtkNew<vtkMatrix4x4> indexToWorld, worldToIndex;
  vtkMatrix4x4::Multiply4x4(vol->GetMatrix(), input->GetIndexToPhysicalMatrix(), indexToWorld);
  vtkMatrix4x4::Invert(indexToWorld, worldToIndex);
  double world[3];
  if (camera->GetParallelProjection())
  {
    camera->GetDirectionOfProjection(world);
  }
  else
  {
    double eye[3], centre[3];
    camera->GetPosition(eye);
    const double* volumeCentre = vol->GetCenter();
    std::copy(volumeCentre, volumeCentre + 3, centre);
    for (int c = 0; c < 3; ++c)
    {
      world[c] = centre[c] - eye[c];
    }
  }
  double spacing[3];
  input->GetSpacing(spacing);
  for (int r = 0; r < 3; ++r)
  {
    direction[r] = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      direction[r] += worldToIndex->GetElement(r, c) * world[c];
    }
    direction[r] *= std::abs(spacing[r]);
  }
}

void MembershipBox(const vtkVolumeBrickLayout::Box& b, const double* box, const int order[3],
  float low[3], float high[3])
{
  for (int k = 0; k < 3; ++k)
  {
    const int c = order[k];
    const double extent = box[2 * c + 1] - box[2 * c];
    low[k] = b.Lo[c] == 0 ? -1e30f : static_cast<float>((b.Lo[c] + 1e-4) / extent);
    high[k] = b.Hi[c] >= extent ? 1e30f : static_cast<float>((b.Hi[c] + 1e-4) / extent);
  }
}

void TexelBox(const int first[3], const int last[3], const int texDims[3], bool cellData,
  const double* box, const int order[3], float low[3], float high[3])
{
  for (int k = 0; k < 3; ++k)
  {
    const int c = order[k];
    const double extent = box[2 * c + 1] - box[2 * c];
    const double shift = cellData ? 0.5 : 0.0;
    low[k] = first[c] == 0 ? -1e30f : static_cast<float>((first[c] + shift) / extent);
    high[k] = last[c] == texDims[c] - 1 ? 1e30f : static_cast<float>((last[c] + shift) / extent);
  }
}
//------------------------------------------------------------------------------
void CroppingInIndex(vtkImageData* input, const double box[6], const double planes[6], int flags,
  double crop[6], double cropPlanes[6], int& cropFlags)
{
  const double lo[3] = { planes[0], planes[2], planes[4] },
               hi[3] = { planes[1], planes[3], planes[5] };
  double ilo[3], ihi[3];
  input->TransformPhysicalPointToContinuousIndex(lo, ilo);
  input->TransformPhysicalPointToContinuousIndex(hi, ihi);
  for (int a = 0; a < 3; ++a)
  {
    crop[2 * a] = std::max(box[2 * a], std::min(ilo[a], ihi[a]));
    crop[2 * a + 1] = std::min(box[2 * a + 1], std::max(ilo[a], ihi[a]));
  }
  cropFlags = -1;
  if (flags == VTK_CROP_SUBVOLUME)
  {
    return;
  }
  // Other regions than the central one: the slabs are clamped to the regions kept (the
  // shader's cropping variant), the slicing box is their bounds.
  cropFlags = flags & ((1 << 27) - 1);
  std::copy(crop, crop + 6, cropPlanes);
  double kept[6] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (int r = 0; r < 27; ++r)
  {
    if (!(cropFlags & (1 << r)))
    {
      continue;
    }
    const int index[3] = { r % 3, (r / 3) % 3, r / 9 };
    for (int a = 0; a < 3; ++a)
    {
      // Region 0 from the box's face to the first plane, 1 between the planes, 2 beyond.
      const double from = index[a] == 0 ? box[2 * a] : cropPlanes[2 * a + index[a] - 1];
      const double to = index[a] == 2 ? box[2 * a + 1] : cropPlanes[2 * a + index[a]];
      kept[2 * a] = std::min(kept[2 * a], from);
      kept[2 * a + 1] = std::max(kept[2 * a + 1], to);
    }
  }
  if (cropFlags == 0)
  {
    std::fill(kept, kept + 6, box[0]); // nothing kept: an empty box
  }
  std::copy(kept, kept + 6, crop);
}
}
