#include "vtkTextureSliceMultiVolumePass.h"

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
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

// The shader, embedded at build time from Rendering/shaders/vtkTextureSliceMultiFS.glsl.
#include "vtkTextureSliceMultiFS.h"

#include <algorithm>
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
