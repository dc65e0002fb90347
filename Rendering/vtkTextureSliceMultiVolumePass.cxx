#include "vtkTextureSliceMultiVolumePass.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkDualDepthPeelingPass.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMultiVolume.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkPlaneCollection.h"
#include "vtkRenderer.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkShaderProgram.h"
#include "vtkSliceCountEstimator.h"
#include "vtkTextureSliceBrickCache.h"
#include "vtkTextureSliceChordPass.h"
#include "vtkTextureSliceCompositePass.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceHelperErrors.h"
#include "vtkTextureSliceOutputPass.h"
#include "vtkTextureSliceProxyGeometry.h"
#include "vtkTextureSliceRegionPass.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceTables.h"
#include "vtkTextureSliceVolumeInput.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkTextureUnitManager.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkViewAlignedSliceGeometry.h"
#include "vtkVolume.h"
#include "vtkVolumeBrickLayout.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

// The shader, embedded at build time from Rendering/shaders/vtkTextureSliceMultiFS.glsl.
#include "vtkTextureSliceMultiFS.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace lamina
{
MultiVolumePass::Slot::Slot() = default;
MultiVolumePass::Slot::~Slot() = default;

//------------------------------------------------------------------------------
MultiVolumePass::MultiVolumePass(vtkTextureSliceVolumeMapper* owner, HelperErrors& errors,
  CompositePass& composite, ChordPass& chords, RegionPass& region, OutputPass& output,
  ProxyGeometry& proxy)
  : Owner(owner)
  , Errors(errors)
  , Composite(composite)
  , Chords(chords)
  , RegionOfInterest(region)
  , Output(output)
  , Proxy(proxy)
  , MultiFS(vtkTextureSliceMultiFS)
{
  for (Slot& slot : this->Slots)
  {
    this->Errors.Watch(slot.Encoder);
    this->Errors.Watch(slot.Adaptor);
    this->Errors.Watch(slot.SliceCount);
    this->Errors.Watch(slot.PreAdaptor);
    slot.PreAdaptor->PreIntegrationOn();
    slot.Bricks.reset(new VolumeInput(owner, errors));
  }
}

MultiVolumePass::~MultiVolumePass() = default;

//------------------------------------------------------------------------------
void MultiVolumePass::Release(vtkWindow* window, bool current)
{
  for (Slot& slot : this->Slots)
  {
    if (current)
    {
      ReleaseStack(slot);
    }
    slot.Stack = 0;
    slot.StackAxis = -1;
    slot.Bricks->Release(window, current);
    slot.Texture->ReleaseGraphicsResources(window);
    slot.Table->ReleaseGraphicsResources(window);
    slot.Chord->ReleaseGraphicsResources(window);
    slot.PreTable->ReleaseGraphicsResources(window);
    slot.PreBuild = -1;
    slot.Array = nullptr;
    slot.TableBuild = -1;
  }
  this->ChordFBO->ReleaseGraphicsResources(window);
}

//------------------------------------------------------------------------------
// The mapper's settings several volumes take: composite, maximum, minimum, average or additive
// blending.
bool MultiVolumePass::CheckSettings(vtkMultiVolume* multi)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  if (!multi->IsA("vtkTextureSliceMultiVolume") && !this->WarnedClass)
  {
    this->WarnedClass = true;
    vtkWarningWithObjectMacro(mapper,
      "A plain vtkMultiVolume asks vtkGPUVolumeRayCastMapper for its bounds; use "
      "vtkTextureSliceMultiVolume with this mapper (same API)");
  }
  const int blend = mapper->GetBlendMode();
  if (blend != SB_COMPOSITE && blend != SB_MIP && blend != SB_MINIP && blend != SB_AVERAGE &&
    blend != SB_ADDITIVE)
  {
    vtkErrorWithObjectMacro(mapper,
      "Several volumes are drawn in composite, maximum, minimum, average or additive blending "
      "(not in blend mode "
        << blend << ")");
    return false;
  }
  if (mapper->GetMaskInput() && !this->WarnedMask)
  {
    this->WarnedMask = true;
    vtkWarningWithObjectMacro(mapper,
      "The mask input is not applied to several volumes (a vtkMultiVolume): they are drawn "
      "unmasked");
  }
  vtkPlaneCollection* planes = mapper->GetClippingPlanes();
  if (planes && planes->GetNumberOfItems() > 8 && !this->WarnedPlanes)
  {
    this->WarnedPlanes = true;
    vtkWarningWithObjectMacro(mapper, << planes->GetNumberOfItems()
                                      << " clipping planes: several volumes are cut by the "
                                         "first 8 only");
  }
  return true;
}

//------------------------------------------------------------------------------
// Every connected input port's image, its vtkVolume, one-component point scalars and matrices.
bool MultiVolumePass::CollectInputs(vtkMultiVolume* multi, Items& items)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  for (int port = 0; port < mapper->GetNumberOfInputPorts(); ++port)
  {
    if (mapper->GetNumberOfInputConnections(port) == 0)
    {
      continue;
    }
    if (vtkAlgorithm* source = mapper->GetInputAlgorithm(port, 0))
    {
      source->Update();
    }
    auto* image = vtkImageData::SafeDownCast(mapper->GetInputDataObject(port, 0));
    if (!image)
    {
      vtkErrorWithObjectMacro(mapper, "Input port " << port << " is not vtkImageData");
      return false;
    }
    vtkVolume* volume = multi->GetVolume(port);
    if (!volume || !volume->GetProperty())
    {
      vtkErrorWithObjectMacro(mapper,
        "Input port " << port << " has no vtkVolume with a property in the "
                      << "vtkMultiVolume (SetVolume(volume, " << port << "))");
      return false;
    }
    auto item = std::unique_ptr<Item>(new Item);
    item->Port = port;
    item->Image = image;
    item->Volume = volume;
    image->GetDimensions(item->Dims);
    if (item->Dims[0] < 2 || item->Dims[1] < 2 || item->Dims[2] < 2)
    {
      vtkErrorWithObjectMacro(mapper,
        "Input port " << port << " (" << item->Dims[0] << " x " << item->Dims[1] << " x "
                      << item->Dims[2] << ") needs at least 2 points along every axis");
      return false;
    }
    int cellFlag = 0;
    item->Scalars = vtkAbstractMapper::GetScalars(image, mapper->GetScalarMode(),
      mapper->GetArrayAccessMode(), mapper->GetArrayId(), mapper->GetArrayName(), cellFlag);
    const vtkIdType points = static_cast<vtkIdType>(item->Dims[0]) * item->Dims[1] * item->Dims[2];
    if (!item->Scalars || cellFlag == 1 || item->Scalars->GetNumberOfComponents() != 1 ||
      item->Scalars->GetNumberOfTuples() != points)
    {
      vtkErrorWithObjectMacro(mapper,
        "Input port " << port << " needs one-component point scalars, one per point"
                      << " (several volumes take no cell data or components yet)");
      return false;
    }
    vtkMatrix4x4::Multiply4x4(
      volume->GetMatrix(), image->GetIndexToPhysicalMatrix(), item->IndexToWorld);
    double linear[3][3];
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        linear[r][c] = item->IndexToWorld->GetElement(r, c);
      }
    }
    vtkMath::Invert3x3(linear, item->Inverse);
    items.push_back(std::move(item));
  }
  if (items.empty())
  {
    vtkErrorWithObjectMacro(mapper, "The vtkMultiVolume's mapper has no input");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
// The world box around every volume, its centre the model origin; the slices. Returns a
// SliceResults.
int MultiVolumePass::Slice(vtkRenderer* ren, double minEdge, Frame& f)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  double world[6] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (const auto& item : f.Volumes)
  {
    int extent[6];
    item->Image->GetExtent(extent);
    for (int corner = 0; corner < 8; ++corner)
    {
      const double p[4] = { static_cast<double>(extent[corner & 1 ? 1 : 0]),
        static_cast<double>(extent[corner & 2 ? 3 : 2]),
        static_cast<double>(extent[corner & 4 ? 5 : 4]), 1.0 };
      double w[4];
      item->IndexToWorld->MultiplyPoint(p, w);
      for (int a = 0; a < 3; ++a)
      {
        world[2 * a] = std::min(world[2 * a], w[a]);
        world[2 * a + 1] = std::max(world[2 * a + 1], w[a]);
      }
    }
  }
  double spacing =
    minEdge / (mapper->GetSlicesPerVoxel() > 0.0 ? mapper->GetSlicesPerVoxel() : 1.0);
  if (!this->ChooseSpacing(ren, f, spacing))
  {
    return SLICES_FAILED;
  }
  const double slicesPerVoxel = minEdge / spacing;
  f.Spacing = spacing;
  for (int a = 0; a < 3; ++a)
  {
    f.Centre[a] = 0.5 * (world[2 * a] + world[2 * a + 1]);
  }
  vtkViewAlignedSliceGeometry* geometry = this->Proxy.GetViewAligned();
  vtkNew<vtkMatrix4x4> identity;
  geometry->SetBoxToWorldMatrix(identity);
  vtkCamera* camera = ren->GetActiveCamera();
  geometry->SetCamera(camera);
  f.Axis = -1;
  if (mapper->GetSlicingMode() == vtkTextureSliceVolumeMapper::AXIS_ALIGNED)
  {
    // Normal to the world axis nearest the view direction (in perspective the direction from
    // the eye to the world centre), towards the camera.
    double dir[3];
    camera->GetDirectionOfProjection(dir);
    if (!camera->GetParallelProjection())
    {
      const double* eye = camera->GetPosition();
      for (int a = 0; a < 3; ++a)
      {
        dir[a] = f.Centre[a] - eye[a];
      }
    }
    f.Axis = 0;
    for (int a = 1; a < 3; ++a)
    {
      f.Axis = std::abs(dir[a]) > std::abs(dir[f.Axis]) ? a : f.Axis;
    }
    double normal[3] = { 0.0, 0.0, 0.0 };
    normal[f.Axis] = dir[f.Axis] > 0.0 ? -1.0 : 1.0;
    geometry->SetSliceNormal(normal);
  }
  geometry->SetSliceSpacing(spacing);
  geometry->SetClippingPlanes(nullptr);
  geometry->SetCropping(false);
  const double grown[6] = { world[0] - spacing, world[1] + spacing, world[2] - spacing,
    world[3] + spacing, world[4] - spacing, world[5] + spacing };
  geometry->SetBoxBounds(grown);
  if (!geometry->Update())
  {
    vtkErrorWithObjectMacro(
      mapper, "The slice geometry could not be built: " << this->Errors.Take());
    return SLICES_FAILED;
  }
  vtkTextureSliceRenderStatistics* stats = f.Stats;
  stats->SetSliceSpacing(spacing);
  stats->SetSlicesPerVoxel(slicesPerVoxel);
  stats->SetNumberOfVolumes(static_cast<int>(f.Volumes.size()));
  stats->SetMajorAxis(f.Axis);
  if (geometry->GetNumberOfTriangles() == 0)
  {
    return SLICES_NONE;
  }
  geometry->GetSliceNormal(f.Normal);
  for (int a = 0; a < 3; ++a)
  {
    f.NormalF[a] = static_cast<float>(f.Normal[a]);
  }
  f.Bricked = false;
  for (const auto& item : f.Volumes)
  {
    f.Bricked = f.Bricked || this->Slots[item->Port].Bricked;
  }
  if (f.Bricked)
  {
    this->CutIntoBricks(f);
    return f.Positions.empty() ? SLICES_NONE : SLICES_READY;
  }
  std::vector<float> boxCoords; // each volume maps positions to its own texture
  geometry->ExpandTriangles(f.Positions, boxCoords, f.Centre);
  return SLICES_READY;
}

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

//------------------------------------------------------------------------------
// Each volume's chord (its box through its own matrix) into its chord target, and its map from
// model positions to texture coordinates.
bool MultiVolumePass::DrawChords(Frame& f, int segment)
{
  vtkOpenGLRenderWindow* win = f.Window;
  for (size_t v = 0; v < f.Volumes.size(); ++v)
  {
    const Item& item = *f.Volumes[v];
    int extent[6];
    item.Image->GetExtent(extent);
    double width3[3], origin[3];
    {
      // The model origin (the world centre) in this volume's index coordinates.
      vtkNew<vtkMatrix4x4> worldToIndex;
      vtkMatrix4x4::Invert(item.IndexToWorld, worldToIndex);
      const double c4[4] = { f.Centre[0], f.Centre[1], f.Centre[2], 1.0 };
      double i4[4];
      worldToIndex->MultiplyPoint(c4, i4);
      std::copy(i4, i4 + 3, origin);
    }
    float rows[3][3], boxOfOrigin[3];
    for (int r = 0; r < 3; ++r)
    {
      width3[r] = extent[2 * r + 1] - extent[2 * r];
      boxOfOrigin[r] = static_cast<float>((origin[r] - extent[2 * r]) / width3[r]);
      for (int c = 0; c < 3; ++c)
      {
        rows[r][c] = static_cast<float>(item.Inverse[r][c] / width3[r]);
      }
    }
    std::copy(origin, origin + 3, f.Volumes[v]->Origin);
    for (int r = 0; r < 3; ++r)
    {
      f.Volumes[v]->Origin[r] -= extent[2 * r];
    }
    const int first[3] = { 0, 0, 0 };
    const int last[3] = { item.Dims[0] - 1, item.Dims[1] - 1, item.Dims[2] - 1 };
    TextureRowsOf(item, first, last, f.TextureRows + 12 * v);
    this->ChordFBO->SetContext(win);
    this->ChordFBO->Bind(GL_FRAMEBUFFER);
    this->ChordFBO->AddColorAttachment(0, this->Slots[item.Port].Chord);
    this->ChordFBO->ActivateDrawBuffer(0);
    if (this->ChordFBO->CheckFrameBufferStatus(GL_FRAMEBUFFER) == 0)
    {
      return false;
    }
    vtkShaderProgram* chords = this->Chords.Begin(win, *f.Camera, f.UseDepth, f.Peeling,
      f.PeelStage, f.Segments == 2 ? segment : 0, f.Multi, f.Width, f.Height, f.ShaderPlanes);
    if (!chords)
    {
      return false;
    }
    const int xyz[3] = { 0, 1, 2 };
    SetSliceFrameUniforms(chords, rows, xyz, f.NormalF, f.Camera->EyeF, f.Camera->DopF, f.Parallel);
    const float low[3] = { 0.0f, 0.0f, 0.0f }, high[3] = { 1.0f, 1.0f, 1.0f };
    const bool cut = v == 0 && f.Cropped; // the kept box of volume 0
    SetChordBoxUniforms(chords, boxOfOrigin, cut ? f.KeptLow : low, cut ? f.KeptHigh : high,
      f.ShaderPlanes, f.Planes);
    if (v == 0)
    {
      std::copy(&rows[0][0], &rows[0][0] + 9, &f.BoxRows0[0][0]);
      std::copy(boxOfOrigin, boxOfOrigin + 3, f.BoxOfOrigin0);
    }
    this->Chords.End();
  }
  return true;
}

//------------------------------------------------------------------------------
// The accumulation target cleared and its blending set: composite OVER (premultiplied, back to
// front); the other blend modes a second target beside it (the second accumulation texture: the
// volumes' coverage or lengths), both MAX-blended (mip, minip, from the lowest float) or summed.
void MultiVolumePass::BeginBlending(Frame& f)
{
  vtkOpenGLState* state = f.Window->GetState();
  vtkOpenGLFramebufferObject* target = this->Composite.GetAccumulationFBO();
  target->Bind(GL_FRAMEBUFFER);
  state->vtkglEnable(GL_BLEND);
  if (f.ShaderBlend == SB_COMPOSITE)
  {
    target->ActivateDrawBuffer(0);
    state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
    state->vtkglBlendEquation(GL_FUNC_ADD);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    return;
  }
  target->AddColorAttachment(1, this->Composite.GetAccumulation(1));
  target->ActivateDrawBuffers(2);
  const bool extreme = f.ShaderBlend == SB_MIP || f.ShaderBlend == SB_MINIP;
  const float lowest = -1e30f, none[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
  const float start[4] = { lowest, lowest, lowest, lowest };
  glClearBufferfv(GL_COLOR, 0, extreme ? start : none);
  glClearBufferfv(GL_COLOR, 1, none);
  state->vtkglBlendEquation(extreme ? GL_MAX : GL_FUNC_ADD);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
}

// The second target detached again (the accumulation FBO draws to one target elsewhere).
void MultiVolumePass::EndBlending(Frame& f)
{
  if (f.ShaderBlend == SB_COMPOSITE)
  {
    return;
  }
  vtkOpenGLFramebufferObject* target = this->Composite.GetAccumulationFBO();
  target->ActivateDrawBuffer(0);
  target->RemoveColorAttachment(1);
}

//------------------------------------------------------------------------------
// The axis-aligned mode's stacks, each on a texture unit of its own (units[v], -1 where none
// was had), filtered as its property says; the layer counts and interpolation for the shader.
bool MultiVolumePass::BindStacks(Frame& f, vtkShaderProgram* program, int units[MaxVolumes])
{
  vtkOpenGLState* state = f.Window->GetState();
  float layers[MaxVolumes][2] = {};
  for (size_t v = 0; v < f.Volumes.size(); ++v)
  {
    const Item& item = *f.Volumes[v];
    units[v] = state->GetTextureUnitManager()->Allocate();
    if (units[v] < 0)
    {
      return false;
    }
    state->vtkglActiveTexture(GL_TEXTURE0 + units[v]);
    glBindTexture(GL_TEXTURE_2D_ARRAY, this->Slots[item.Port].Stack);
    const GLint filter = TextureFilter(item.Volume->GetProperty());
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, filter);
    layers[v][0] = static_cast<float>(item.Dims[item.StackAxis]);
    layers[v][1] = filter == GL_NEAREST ? 1.0f : 0.0f;
  }
  program->SetUniform2fv("layerCount", MaxVolumes, layers);
  program->SetUniformf("nearDistance", static_cast<float>(f.Camera->Near));
  return true;
}

// The units BindStacks had, their 2D-array binding cleared and given back.
void MultiVolumePass::UnbindStacks(Frame& f, const int units[MaxVolumes])
{
  vtkOpenGLState* state = f.Window->GetState();
  for (int v = 0; v < MaxVolumes; ++v)
  {
    if (units[v] >= 0)
    {
      state->vtkglActiveTexture(GL_TEXTURE0 + units[v]);
      glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
      state->GetTextureUnitManager()->Free(units[v]);
    }
  }
}

//------------------------------------------------------------------------------
// The slices, back to front, into the accumulation target(s) (BeginBlending); volume v on its
// own units (the samplers of absent volumes share volume 0's).
bool MultiVolumePass::DrawSlices(Frame& f)
{
  vtkOpenGLRenderWindow* win = f.Window;
  const int variant = (f.Axis >= 0 ? VARIANT_AXIS_ALIGNED : 0) | (f.Bricked ? VARIANT_REGIONS : 0) |
    (f.Region ? VARIANT_REGION_OF_INTEREST : 0) | (f.CropFlags >= 0 ? VARIANT_CROPPING : 0) |
    (f.PreIntegrate ? VARIANT_PREINTEGRATION : 0) | BlendVariant(f.ShaderBlend);
  vtkShaderProgram* program = win->GetShaderCache()->ReadyShaderProgram(
    this->Composite.GetSliceVS().Get(0).c_str(), this->MultiFS.Get(variant).c_str(), "");
  if (!program)
  {
    return false;
  }
  this->BeginBlending(f);
  this->SetSliceUniforms(f, program);
  if (f.CropFlags >= 0)
  {
    this->SetCroppingUniforms(f, program);
  }
  const char* volumes[4] = { "volume0", "volume1", "volume2", "volume3" };
  const char* chordNames[4] = { "chords0", "chords1", "chords2", "chords3" };
  const char* preTables[4] = { "preIntegrated0", "preIntegrated1", "preIntegrated2",
    "preIntegrated3" };
  int stackUnits[MaxVolumes] = { -1, -1, -1, -1 };
  if (f.Axis >= 0 && !this->BindStacks(f, program, stackUnits))
  {
    this->UnbindStacks(f, stackUnits);
    this->EndBlending(f);
    return false;
  }
  for (const auto& item : f.Volumes)
  {
    Slot& slot = this->Slots[item->Port];
    if (f.PreIntegrate)
    {
      slot.PreTable->Activate();
    }
    if (f.Axis < 0 && !slot.Bricked)
    {
      slot.Texture->Activate();
      const GLint filter = TextureFilter(item->Volume->GetProperty());
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
    }
    slot.Table->Activate();
    slot.Chord->Activate();
  }
  for (int v = 0; v < MaxVolumes; ++v)
  {
    const int shown = static_cast<size_t>(v) < f.Volumes.size() ? v : 0;
    const Slot& slot = this->Slots[f.Volumes[shown]->Port];
    if (!slot.Bricked || f.Axis >= 0)
    {
      program->SetUniformi(
        volumes[v], f.Axis < 0 ? slot.Texture->GetTextureUnit() : stackUnits[shown]);
    }
    program->SetUniformi(TableSamplers[v], slot.Table->GetTextureUnit());
    program->SetUniformi(chordNames[v], slot.Chord->GetTextureUnit());
    if (f.PreIntegrate)
    {
      program->SetUniformi(preTables[v], slot.PreTable->GetTextureUnit());
    }
  }
  if (f.PreIntegrate)
  {
    this->SetPreIntegrationUniforms(f, program);
  }
  if (f.Region)
  {
    this->RegionOfInterest.Activate(program, f.RegionLayers);
  }
  vtkOpenGLVertexArrayObject* vao = this->Composite.GetVAO();
  this->Composite.ProgramInUse(program);
  vao->Bind();
  this->Composite.GetPositionVBO()->Upload(f.Positions, vtkOpenGLBufferObject::ArrayBuffer);
  vao->AddAttributeArray(program, this->Composite.GetPositionVBO(), "vertexMC", 0,
    3 * sizeof(float), VTK_FLOAT, 3, false);
  bool drawn = true;
  if (f.Bricked)
  {
    drawn = this->DrawPieces(f, program, stackUnits);
  }
  else
  {
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(f.Positions.size() / 3));
  }
  vao->Release();
  this->EndBlending(f);
  this->UnbindStacks(f, stackUnits);
  for (const auto& item : f.Volumes)
  {
    if (f.Axis < 0 && !this->Slots[item->Port].Bricked)
    {
      this->Slots[item->Port].Texture->Deactivate();
    }
    this->Slots[item->Port].Table->Deactivate();
    this->Slots[item->Port].Chord->Deactivate();
    if (f.PreIntegrate)
    {
      this->Slots[item->Port].PreTable->Deactivate();
    }
  }
  if (f.Region)
  {
    this->RegionOfInterest.Deactivate();
  }
  f.Stats->SetSlicesDrawn(this->Proxy.GetViewAligned()->GetNumberOfSlices());
  f.Stats->SetPolygonsDrawn(f.Bricked ? static_cast<int>(f.Pieces.size())
                                      : this->Proxy.GetViewAligned()->GetNumberOfSlices());
  f.Stats->SetVerticesDrawn(static_cast<vtkIdType>(f.Positions.size() / 3));
  return drawn;
}

//------------------------------------------------------------------------------
void MultiVolumePass::Render(
  vtkRenderer* ren, vtkMultiVolume* multi, vtkTextureSliceRenderStatistics* stats)
{
  vtkTextureSliceVolumeMapper* mapper = this->Owner;
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!win)
  {
    vtkErrorWithObjectMacro(mapper, "Render needs an OpenGL render window");
    return;
  }
  Frame f;
  f.Window = win;
  f.Multi = multi;
  f.Stats = stats;
  f.ShaderBlend = mapper->GetBlendMode();
  f.PreIntegrate = mapper->GetPreIntegration() && f.ShaderBlend == SB_COMPOSITE;
  double minEdge = VTK_DOUBLE_MAX;
  if (!this->CheckSettings(multi))
  {
    return;
  }
  // A region of interest cuts the volume of port 0.
  if (!this->RegionOfInterest.Update())
  {
    vtkErrorWithObjectMacro(
      mapper, "The region of interest cannot be used: " << this->Errors.Take());
    return;
  }
  if (!this->CollectInputs(multi, f.Volumes) || !this->Upload(win, f.Volumes, stats, minEdge))
  {
    return;
  }
  const int slices = this->Slice(ren, minEdge, f);
  if (slices == SLICES_READY &&
    (!this->UploadTextures(f) || (f.PreIntegrate && !this->UploadPreIntegrated(f))))
  {
    return;
  }
  if (slices != SLICES_READY)
  {
    if (slices == SLICES_NONE)
    {
      stats->SetRendered(true);
      this->Output.EmptyResults(ren, false, mapper->GetKeepFloatResult());
    }
    return;
  }
  int originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&f.Width, &f.Height, &originX, &originY);
  if (f.Width < 1 || f.Height < 1)
  {
    return;
  }
  vtkOpenGLState* state = win->GetState();
  FrameStateGuard stateGuard(state);
  // Under dual depth peeling, as for one volume (see vtkTextureSliceCompositePass).
  vtkDualDepthPeelingPass* peeling = FindPeelingPass(multi);
  f.Peeling = peeling;
  f.PeelStage = PeelingStage(peeling);
  f.Segments = f.PeelStage == 1 || f.PeelStage == 2 ? 2 : 1;
  f.UseDepth =
    this->Chords.CaptureSceneDepth(win, f.Width, f.Height, originX, originY, f.PeelStage != 0);
  vtkCamera* camera = ren->GetActiveCamera();
  const CameraTerms cam(ren, camera, f.Centre);
  f.Camera = &cam;
  f.ShaderPlanes = ShaderClipPlanes(mapper->GetClippingPlanes(), f.Centre, f.Planes);
  this->CroppingTerms(f);
  f.Parallel = camera->GetParallelProjection() ? 1 : 0;
  BeginSlicingState(state);
  bool ok =
    this->Composite.PrepareTargets(win, f.Width, f.Height, f.ShaderBlend != SB_COMPOSITE, false);
  for (const auto& item : f.Volumes)
  {
    ok = ok && AllocateTarget(win, this->Slots[item->Port].Chord, f.Width, f.Height);
  }
  ok = ok && this->Chords.Prepare(win, f.Width, f.Height, false);
  // The region of interest's crossings (volume 0's), as in one volume's frames: once, whatever
  // the segments (the chord passes do not touch them).
  f.Region = this->RegionOfInterest.GetRegion() != nullptr && f.Volumes[0]->Port == 0;
  if (ok && f.Region)
  {
    vtkMatrix4x4* propMatrix = f.Volumes[0]->Volume->GetMatrix();
    const bool eyeInside = !f.Parallel && this->RegionOfInterest.EyeInside(propMatrix, cam.Eye);
    this->Composite.GetVAO()->Release();
    f.RegionLayers = this->RegionOfInterest.Peel(win, propMatrix, f.Centre, cam.MCDC, f.Normal,
      cam.EyeModel, cam.Dop, f.Parallel != 0, eyeInside, f.Width, f.Height);
    ok = f.RegionLayers >= 0;
    stats->SetRegionLayers(std::max(f.RegionLayers, 0));
  }
  // Every segment of the rays (one, or under depth peeling two): each volume's chord, the
  // slices.
  const float zeros[2] = { 0.0f, 0.0f };
  ResolveTerms resolve;
  resolve.ShaderBlend = f.ShaderBlend;
  resolve.Table = this->Slots[f.Volumes[0]->Port].Table;
  resolve.ValueToTable = zeros;
  if (f.ShaderBlend != SB_COMPOSITE)
  {
    resolve.Volumes = static_cast<int>(f.Volumes.size());
    resolve.Lengths = this->Composite.GetAccumulation(1);
    for (size_t v = 0; v < f.Volumes.size(); ++v)
    {
      const Slot& slot = this->Slots[f.Volumes[v]->Port];
      resolve.Tables[v] = slot.Table;
      ValueToTable(slot, resolve.ValueToTables[v]);
    }
  }
  resolve.Accumulation = resolve.Accumulation2 = this->Composite.GetAccumulation(0);
  resolve.Width = f.Width;
  resolve.Height = f.Height;
  resolve.KeepFloat = mapper->GetKeepFloatResult();
  for (int segment = 0; segment < f.Segments && ok; ++segment)
  {
    ok = this->DrawChords(f, segment) && this->DrawSlices(f);
    if (peeling)
    {
      ok = ok && this->Output.ResolveSegment(win, resolve, segment);
    }
  }
  ok = this->Output.Finish(
    win, resolve, peeling, multi, f.PeelStage, f.Segments, originX, originY, ok);
  stats->SetPeelingStage(f.PeelStage);
  if (!ok)
  {
    vtkErrorWithObjectMacro(mapper,
      "The slicing passes of several volumes could not be set up (float target or shaders "
      "failed)");
    return;
  }
  stats->SetRendered(true);
}
}
