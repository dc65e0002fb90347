// The several-volume pass's bricks (vtkTextureSliceMultiVolumePass.h): each volume's map from
// model positions to its texels (a whole texture's or a brick's), the slices cut into pieces by
// the bricks of every bricked volume, and the pieces drawn with their bricks bound.
#include "vtkTextureSliceMultiVolumePass.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureSliceBrickCache.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceProxyGeometry.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceVolumeInput.h"
#include "vtkTextureUnitManager.h"
#include "vtkViewAlignedSliceGeometry.h"
#include "vtkVolume.h"
#include "vtkVolumeBrickLayout.h"
#include "vtk_glew.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace lamina
{
//------------------------------------------------------------------------------
// Volume `item`'s map from model positions to the texture coordinates of its texels first..last
// (the whole volume, or a brick's): a 3D texture's (x, y, z), or (s, t) in a plane and the plane
// coordinate along its stack axis (item.StackAxis >= 0). Texture coordinate r = (index - first +
// 1/2) / texels, index = Origin + inverse * p; the plane coordinate index - first.
void MultiVolumePass::TextureRowsOf(
  const Item& item, const int first[3], const int last[3], float rows[12])
{
  int order[3] = { 0, 1, 2 };
  if (item.StackAxis >= 0)
  {
    vtkAxisAlignedSliceGeometry::GetInPlaneAxes(item.StackAxis, order[0], order[1]);
    order[2] = item.StackAxis;
  }
  for (int k = 0; k < 3; ++k)
  {
    const int r = order[k];
    const bool plane = k == 2 && item.StackAxis >= 0;
    const double texels = plane ? 1.0 : last[r] - first[r] + 1;
    float* row = rows + 4 * k;
    for (int c = 0; c < 3; ++c)
    {
      row[c] = static_cast<float>(item.Inverse[r][c] / texels);
    }
    row[3] = static_cast<float>((item.Origin[r] - first[r] + (plane ? 0.0 : 0.5)) / texels);
  }
}

//------------------------------------------------------------------------------
// Bricks: every slice cut into pieces, one per brick of each bricked volume that meets it (the
// slice polygon clipped, Sutherland-Hodgman, to that brick's box grown by one index unit and
// unbounded at the volume's sides; the
// shader keeps each pixel in the one piece whose bricks hold it), fanned into triangles in model
// coordinates. The pieces of a slice are disjoint, so their order does not matter: every other
// slice takes them in reverse, so that a brick cache too small for the frame finds the bricks
// it used last first.
void MultiVolumePass::CutIntoBricks(Frame& f)
{
  using Point = std::array<double, 3>;
  using Polygon = std::vector<Point>;
  // Each bricked volume's bricks as six half-spaces a.x + w >= 0 (world).
  std::vector<std::vector<std::array<double, 24>>> cuts(f.Volumes.size());
  for (size_t v = 0; v < f.Volumes.size(); ++v)
  {
    const Item& item = *f.Volumes[v];
    if (!this->Slots[item.Port].Bricked)
    {
      continue;
    }
    int extent[6];
    item.Image->GetExtent(extent);
    vtkVolumeBrickLayout* layout = this->Slots[item.Port].Bricks->GetLayout();
    for (int b = 0; b < layout->GetNumberOfBricks(); ++b)
    {
      const vtkVolumeBrickLayout::Box box = layout->GetBrickBox(b);
      std::array<double, 24> planes;
      for (int r = 0; r < 3; ++r)
      {
        // index_r(x) = inverse_r . (x - t) - extent low, t the matrix's translation.
        double w = -extent[2 * r];
        for (int c = 0; c < 3; ++c)
        {
          w -= item.Inverse[r][c] * item.IndexToWorld->GetElement(c, 3);
        }
        for (int side = 0; side < 2; ++side)
        {
          const double sign = side == 0 ? 1.0 : -1.0;
          double* plane = planes.data() + 4 * (2 * r + side);
          for (int c = 0; c < 3; ++c)
          {
            plane[c] = sign * item.Inverse[r][c];
          }
          plane[3] = side == 0 ? w - (box.Lo[r] - 1.0) : box.Hi[r] + 1.0 - w;
          // A brick at the volume's side reaches to infinity there, so that the bricks of
          // each volume cover the whole slice (beyond its box it draws nothing, its chord
          // empty, while the other volumes do).
          if (side == 0 ? box.Lo[r] <= 0 : box.Hi[r] >= item.Dims[r] - 1)
          {
            std::fill(plane, plane + 4, 0.0);
            plane[3] = 1.0;
          }
        }
      }
      cuts[v].push_back(planes);
    }
  }
  auto clip = [](const Polygon& in, const double* plane)
  {
    Polygon out;
    for (size_t i = 0; i < in.size(); ++i)
    {
      const Point& p = in[i];
      const Point& q = in[(i + 1) % in.size()];
      const double dp = plane[0] * p[0] + plane[1] * p[1] + plane[2] * p[2] + plane[3];
      const double dq = plane[0] * q[0] + plane[1] * q[1] + plane[2] * q[2] + plane[3];
      if (dp >= 0.0)
      {
        out.push_back(p);
      }
      if ((dp >= 0.0) != (dq >= 0.0))
      {
        const double t = dp / (dp - dq);
        out.push_back(
          { p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2]) });
      }
    }
    return out;
  };
  vtkViewAlignedSliceGeometry* geometry = this->Proxy.GetViewAligned();
  const double* positions = geometry->GetPositions();
  f.Positions.clear();
  f.Pieces.clear();
  struct Cut
  {
    Polygon Shape;
    Piece Bricks;
  };
  for (int i = 0; i < geometry->GetNumberOfSlices(); ++i)
  {
    Cut whole;
    const vtkIdType offset = geometry->GetSliceVertexOffset(i);
    for (int k = 0; k < geometry->GetSliceNumberOfVertices(i); ++k)
    {
      const double* x = positions + 3 * (offset + k);
      whole.Shape.push_back({ x[0], x[1], x[2] });
    }
    std::vector<Cut> pieces{ whole };
    for (size_t v = 0; v < f.Volumes.size(); ++v)
    {
      if (cuts[v].empty())
      {
        continue;
      }
      std::vector<Cut> next;
      for (const Cut& piece : pieces)
      {
        for (size_t b = 0; b < cuts[v].size(); ++b)
        {
          Cut part{ piece.Shape, piece.Bricks };
          for (int h = 0; h < 6 && part.Shape.size() >= 3; ++h)
          {
            part.Shape = clip(part.Shape, cuts[v][b].data() + 4 * h);
          }
          if (part.Shape.size() >= 3)
          {
            part.Bricks.Brick[v] = static_cast<int>(b);
            next.push_back(part);
          }
        }
      }
      pieces.swap(next);
    }
    if (i % 2 == 1)
    {
      std::reverse(pieces.begin(), pieces.end());
    }
    for (Cut& piece : pieces)
    {
      piece.Bricks.First = static_cast<int>(f.Positions.size() / 3);
      for (size_t k = 1; k + 1 < piece.Shape.size(); ++k)
      {
        for (const Point* x : { &piece.Shape[0], &piece.Shape[k], &piece.Shape[k + 1] })
        {
          for (int a = 0; a < 3; ++a)
          {
            f.Positions.push_back(static_cast<float>((*x)[a] - f.Centre[a]));
          }
        }
      }
      piece.Bricks.Count = static_cast<int>(f.Positions.size() / 3) - piece.Bricks.First;
      f.Pieces.push_back(piece.Bricks);
    }
  }
  // The lattice's planes in model coordinates (the world lattice less the centre's offset).
  const double anchor = vtkMath::Dot(f.Centre, f.Normal);
  f.LatticePhase = static_cast<float>(-anchor - std::floor(-anchor / f.Spacing) * f.Spacing);
}

//------------------------------------------------------------------------------
// The pieces (bricks), each drawn with its bricks bound: each bricked volume's brick (a 3D brick,
// or axis-aligned a stack brick, from its cache) on a unit of that volume's own, its texture
// rows and its box (the pixels the piece keeps). Writes the bricks' statistics.
bool MultiVolumePass::DrawPieces(
  Frame& f, vtkShaderProgram* program, const int stackUnits[MaxVolumes])
{
  vtkOpenGLState* state = f.Window->GetState();
  const char* volumes[4] = { "volume0", "volume1", "volume2", "volume3" };
  int units[MaxVolumes] = { -1, -1, -1, -1 };
  float low[MaxVolumes][3], high[MaxVolumes][3], indexRows[4 * MaxVolumes * 3] = {};
  float layers[MaxVolumes][2] = {};
  int bricks = 0;
  for (size_t v = 0; v < f.Volumes.size(); ++v)
  {
    const Item& item = *f.Volumes[v];
    const Slot& slot = this->Slots[item.Port];
    std::fill(low[v], low[v] + 3, -1e30f);
    std::fill(high[v], high[v] + 3, 1e30f);
    for (int r = 0; r < 3; ++r)
    {
      float* row = indexRows + 4 * (3 * v + r);
      for (int c = 0; c < 3; ++c)
      {
        row[c] = static_cast<float>(item.Inverse[r][c]);
      }
      row[3] = static_cast<float>(item.Origin[r]);
    }
    if (f.Axis >= 0)
    {
      layers[v][0] = static_cast<float>(item.Dims[item.StackAxis]);
      layers[v][1] = TextureFilter(item.Volume->GetProperty()) == GL_NEAREST ? 1.0f : 0.0f;
    }
    if (slot.Bricked)
    {
      bricks += slot.Bricks->GetLayout()->GetNumberOfBricks();
      units[v] = f.Axis >= 0 ? stackUnits[v] : state->GetTextureUnitManager()->Allocate();
    }
  }
  program->SetUniform4fv("indexRows", 3 * MaxVolumes, reinterpret_cast<float(*)[4]>(indexRows));
  const float viewport[2] = { static_cast<float>(f.Width), static_cast<float>(f.Height) };
  program->SetUniform2f("viewportSize", viewport);
  program->SetUniformf("latticePhase", f.LatticePhase);
  SetPixelRayUniforms(program, f.Camera->WCVC, f.Camera->VCDC);
  for (size_t v = 0; v < f.Volumes.size(); ++v)
  {
    if (units[v] >= 0 && f.Axis < 0)
    {
      program->SetUniformi(volumes[v], units[v]);
    }
  }
  for (size_t v = f.Volumes.size(); v < MaxVolumes; ++v)
  {
    if (units[0] >= 0 && f.Axis < 0)
    {
      program->SetUniformi(volumes[v], units[0]);
    }
  }
  long long uploadedBytes = 0;
  int evicted = 0, uploads = 0;
  int bound[MaxVolumes] = { -1, -1, -1, -1 };
  bool ok = true;
  for (const Piece& piece : f.Pieces)
  {
    bool changed = false;
    for (size_t v = 0; v < f.Volumes.size() && ok; ++v)
    {
      const int b = piece.Brick[v];
      if (b < 0 || b == bound[v])
      {
        continue;
      }
      const Item& item = *f.Volumes[v];
      VolumeInput& input = *this->Slots[item.Port].Bricks;
      vtkVolumeBrickLayout* layout = input.GetLayout();
      int first[3], last[3];
      layout->GetBrickTexels(b, f.Ghost, first, last);
      const int key = 4 * b + (f.Axis >= 0 ? item.StackAxis : 3);
      uploads += input.GetBrickCache()->IsResident(key) ? 0 : 1;
      unsigned int handle = 0;
      if (f.Axis >= 0)
      {
        handle = input.GetBrickCache()->AcquireStack(
          f.Window, key, item.StackAxis, first, last, uploadedBytes, evicted);
      }
      else if (vtkTextureObject* brick =
                 input.GetBrickCache()->Acquire(f.Window, key, first, last, uploadedBytes, evicted))
      {
        handle = brick->GetHandle();
      }
      if (!handle)
      {
        ok = false;
        break;
      }
      const GLenum target = f.Axis >= 0 ? GL_TEXTURE_2D_ARRAY : GL_TEXTURE_3D;
      state->vtkglActiveTexture(GL_TEXTURE0 + units[v]);
      glBindTexture(target, handle);
      const GLint filter = TextureFilter(item.Volume->GetProperty());
      glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filter);
      glTexParameteri(target, GL_TEXTURE_MAG_FILTER, filter);
      TextureRowsOf(item, first, last, f.TextureRows + 12 * v);
      const vtkVolumeBrickLayout::Box box = layout->GetBrickBox(b);
      for (int r = 0; r < 3; ++r)
      {
        low[v][r] = box.Lo[r] > 0 ? static_cast<float>(box.Lo[r]) : -1e30f;
        high[v][r] = box.Hi[r] < item.Dims[r] - 1 ? static_cast<float>(box.Hi[r]) : 1e30f;
      }
      if (f.Axis >= 0)
      {
        layers[v][0] = static_cast<float>(last[item.StackAxis] - first[item.StackAxis] + 1);
      }
      bound[v] = b;
      changed = true;
    }
    if (!ok)
    {
      break;
    }
    if (changed)
    {
      program->SetUniform4fv(
        "textureRows", 3 * MaxVolumes, reinterpret_cast<float(*)[4]>(f.TextureRows));
      program->SetUniform3fv("brickLow", MaxVolumes, low);
      program->SetUniform3fv("brickHigh", MaxVolumes, high);
      if (f.Axis >= 0)
      {
        program->SetUniform2fv("layerCount", MaxVolumes, layers);
      }
    }
    glDrawArrays(GL_TRIANGLES, piece.First, piece.Count);
  }
  for (size_t v = 0; v < f.Volumes.size(); ++v)
  {
    if (units[v] >= 0)
    {
      state->vtkglActiveTexture(GL_TEXTURE0 + units[v]);
      glBindTexture(f.Axis >= 0 ? GL_TEXTURE_2D_ARRAY : GL_TEXTURE_3D, 0);
      if (f.Axis < 0)
      {
        state->GetTextureUnitManager()->Free(units[v]);
      }
    }
  }
  f.Stats->SetNumberOfBricks(bricks);
  f.Stats->SetBricksDrawn(bricks);
  f.Stats->SetBricksUploaded(uploads);
  f.Stats->SetBricksEvicted(evicted);
  f.Stats->SetVolumeBytesUploaded(
    f.Stats->GetVolumeBytesUploaded() + static_cast<vtkIdType>(uploadedBytes));
  return ok;
}
}
