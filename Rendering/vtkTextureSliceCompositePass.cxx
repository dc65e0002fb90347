#include "vtkTextureSliceCompositePass.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkCamera.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkShaderProgram.h"
#include "vtkTextureSliceBrickCache.h"
#include "vtkTextureSliceChordPass.h"
#include "vtkTextureSliceFrame.h"
#include "vtkTextureSliceFramePlan.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceMask.h"
#include "vtkTextureSliceOutputPass.h"
#include "vtkTextureSliceRegionPass.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceShading.h"
#include "vtkTextureSliceTables.h"
#include "vtkTextureSliceTerminationPass.h"
#include "vtkTextureSliceVolumeInput.h"
#include "vtkTextureSliceVolumeMapper.h"
#include "vtkTextureUnitManager.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkVolumeBrickLayout.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

// The shaders, embedded at build time from Rendering/shaders/*.glsl.
#include "vtkTextureSliceFS.h"
#include "vtkTextureSliceVS.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace lamina
{

namespace
{
// The frame's uniforms of a pass: the slice shader of a stack takes box coordinates in its
// texture order (in-plane axes first, then the slicing axis).
void SetPassFrameUniforms(vtkShaderProgram* program, const CompositeFrame& c,
  const SliceFrame::Pass& pass, const float normalF[3], bool inPlaneOrder)
{
  int order[3];
  BoxAxisOrder(inPlaneOrder ? pass.Axis : -1, order);
  SetSliceFrameUniforms(program, c.Slice.Rows, order, normalF, c.Terms->EyeF, c.Terms->DopF,
    c.Camera->GetParallelProjection() ? 1 : 0);
  if (c.Frame->CropFlags >= 0)
  {
    // The cropping planes and each box coordinate's weight in a region's index (1, 3, 9 for x,
    // y, z), in the order the shader's box coordinates come.
    float low[3], high[3], weights[3];
    for (int k = 0; k < 3; ++k)
    {
      low[k] = c.Slice.CropLow[order[k]];
      high[k] = c.Slice.CropHigh[order[k]];
      weights[k] = order[k] == 0 ? 1.0f : (order[k] == 1 ? 3.0f : 9.0f);
    }
    program->SetUniform3f("cropLow", low);
    program->SetUniform3f("cropHigh", high);
    program->SetUniform3f("cropWeights", weights);
    program->SetUniformi("cropFlags", c.Frame->CropFlags);
  }
}

}

//------------------------------------------------------------------------------
std::array<vtkScalarTextureEncoder*, 4> ComponentEncoders(CompositeFrame& c)
{
  return { c.Input->GetEncoder(0), c.Input->GetEncoder(1), c.Input->GetEncoder(2),
    c.Input->GetEncoder(3) };
}

//------------------------------------------------------------------------------
void ComputeSliceTerms(vtkTextureSliceVolumeMapper* owner, vtkPlaneCollection* clippingPlanes,
  bool& warnedPlanes, CompositeFrame& c)
{
  const SliceFrame& frame = *c.Frame;
  const FramePlan& plan = *c.Plan;
  SliceTerms& t = c.Slice;
  const double* box = frame.Box;
  for (int r = 0; r < 3; ++r)
  {
    const double extentWidth = box[2 * r + 1] - box[2 * r];
    if (!plan.AxisAligned)
    {
      t.BoxScale[r] =
        static_cast<float>((frame.SlicingBox[2 * r + 1] - frame.SlicingBox[2 * r]) / extentWidth);
      t.BoxShift[r] = static_cast<float>((frame.SlicingBox[2 * r] - box[2 * r]) / extentWidth);
    }
    t.Low[r] = static_cast<float>((frame.Crop[2 * r] - box[2 * r]) / extentWidth);
    t.High[r] = static_cast<float>((frame.Crop[2 * r + 1] - box[2 * r]) / extentWidth);
    if (frame.CropFlags >= 0)
    {
      t.CropLow[r] = static_cast<float>((frame.CropPlanes[2 * r] - box[2 * r]) / extentWidth);
      t.CropHigh[r] = static_cast<float>((frame.CropPlanes[2 * r + 1] - box[2 * r]) / extentWidth);
    }
    for (int col = 0; col < 3; ++col)
    {
      t.Rows[r][col] = static_cast<float>(frame.Inverse[r][col] / extentWidth);
    }
    const int texels = plan.TexDims[r];
    t.TexScale[r] = plan.CellData ? 1.0f : static_cast<float>((texels - 1.0) / texels);
    t.TexShift[r] = plan.CellData ? 0.0f : static_cast<float>(0.5 / texels);
  }
  // Clipping planes, for the per-pixel chord (the geometry clips the polygons).
  const int numberOfPlanes = frame.NumberOfPlanes;
  if (numberOfPlanes > 8 && !warnedPlanes)
  {
    warnedPlanes = true;
    vtkWarningWithObjectMacro(owner, << numberOfPlanes << " clipping planes: the slabs at the cut "
                                     << "are sized for the first 8 only");
  }
  t.ShaderPlanes =
    ShaderClipPlanes(numberOfPlanes > 0 ? clippingPlanes : nullptr, frame.Centre, t.Planes);
  // Texel value -> data value (the encoder) -> transfer-function table coordinate (adaptor), for
  // every component that is looked up; per component unit distance and weight.
  for (int i = 0; i < 4; ++i)
  {
    if (!c.Tables->HasTable(i, c.Window) || i >= plan.Components)
    {
      continue;
    }
    const double vScale = c.Input->GetEncoder(i)->GetValueScale();
    const double vShift = c.Input->GetEncoder(i)->GetValueShift();
    double tScale, tShift;
    c.Tables->GetAdaptor(i)->GetTextureCoordinateTransform(tScale, tShift);
    double aScale = 1.0, aShift = 0.0; // data value -> the opacity function's argument
    if (plan.ComponentMode == COMPONENTS_DEPENDENT_RGBA && i == 3)
    {
      // As VTK 9.1's GPU ray caster reads dependent RGBA: the opacity channel's s/255 in a table
      // spanning its finite range [r0, r1] (the argument r0 + (r1 - r0) s/255).
      const double* r = c.Input->GetEncoder(3)->GetFiniteRange();
      aScale = (r[1] - r[0]) / 255.0;
      aShift = r[0];
    }
    t.ValueToTables[i][0] = static_cast<float>(vScale * aScale * tScale);
    t.ValueToTables[i][1] = static_cast<float>((vShift * aScale + aShift) * tScale + tShift);
    t.UnitDistances[i] = static_cast<float>(c.Property->GetScalarOpacityUnitDistance(i));
    t.Weights[i] = static_cast<float>(c.Property->GetComponentWeight(i));
  }
  t.VScale = c.Input->GetEncoder(0)->GetValueScale();
  t.VShift = c.Input->GetEncoder(0)->GetValueShift();
}

//------------------------------------------------------------------------------
CompositePass::CompositePass()
  : SliceFS(vtkTextureSliceFS)
  , SliceVS(vtkTextureSliceVS)
{
}

CompositePass::~CompositePass() = default;

//------------------------------------------------------------------------------
bool CompositePass::PrepareTargets(
  vtkOpenGLRenderWindow* win, int width, int height, bool twoStacks, bool keepDepth)
{
  return EnsureTarget(win, this->AccumulationTexture, this->AccumulationFBO, width, height) &&
    (!twoStacks ||
      EnsureTarget(win, this->AccumulationTexture2, this->AccumulationFBO2, width, height)) &&
    (!keepDepth || AllocateTarget(win, this->IsoDepthTexture, width, height));
}

//------------------------------------------------------------------------------
void CompositePass::ProgramInUse(vtkShaderProgram* program)
{
  if (program != this->LastSliceProgram)
  {
    this->VAO->ShaderProgramChanged(); // before Bind(): it drops the old program's bindings
    this->LastSliceProgram = program;
  }
}

//------------------------------------------------------------------------------
void CompositePass::Release(vtkWindow* window)
{
  this->IsoDepthTexture->ReleaseGraphicsResources(window);
  this->AccumulationTexture->ReleaseGraphicsResources(window);
  this->AccumulationFBO->ReleaseGraphicsResources(window);
  this->AccumulationTexture2->ReleaseGraphicsResources(window);
  this->AccumulationFBO2->ReleaseGraphicsResources(window);
  this->PositionVBO->ReleaseGraphicsResources();
  this->BoxCoordVBO->ReleaseGraphicsResources();
  this->PlanesVBO->ReleaseGraphicsResources();
  this->RegionLowVBO->ReleaseGraphicsResources();
  this->RegionHighVBO->ReleaseGraphicsResources();
  this->SlabsVBO->ReleaseGraphicsResources();
  this->VAO->ReleaseGraphicsResources();
  this->LastSliceProgram = nullptr;
}

//------------------------------------------------------------------------------
bool CompositePass::Draw(CompositeFrame& c, int run)
{
  assert(c.Clock && "the frame's clock is set (a no-op one when not profiling)");
  const SliceFrame& frame = *c.Frame;
  const FramePlan& plan = *c.Plan;
  PassState s;
  s.Segment = run / frame.NumberOfPasses;
  s.P = run % frame.NumberOfPasses;
  s.Pass = &frame.Passes[s.P];
  for (int i = 0; i < 3; ++i)
  {
    s.NormalF[i] = static_cast<float>(s.Pass->Normal[i]);
  }
  // Pass 1: every pixel's chord through the volume, along this pass's slice normal; pass 1b: the
  // region of interest's crossings at every pixel, along it.
  using Stats = vtkTextureSliceRenderStatistics;
  if (!this->DrawChords(c, s))
  {
    return false;
  }
  c.Clock->Mark(Stats::PART_CHORDS);
  if (!this->PeelRegion(c, s))
  {
    return false;
  }
  if (frame.Region)
  {
    c.Clock->Mark(Stats::PART_REGION);
  }
  // Pass 2: the slices, back to front, into this pass's float accumulation target.
  this->BeginTarget(c, s);
  if (!this->ReadyProgram(c, s))
  {
    return false;
  }
  this->SetGeometryUniforms(c, s);
  this->SetValueUniforms(c, s);
  if (!this->BindTextures(c, s))
  {
    return false;
  }
  this->BindAttributes(c, s);
  bool ok = true;
  if (plan.AxisAligned && !c.StackBricks)
  {
    // Thick quads lie on their group's back-most plane, where the near and far planes may cut
    // what the group's other quads would show: GL does not clip them there (the shader cuts each
    // slab at the near plane itself; a slab beyond the far plane is still in the volume).
    const bool clampDepth = !s.Pass->Slabs.empty();
    const GLboolean wasClamped = glIsEnabled(GL_DEPTH_CLAMP);
    if (clampDepth && !wasClamped)
    {
      glEnable(GL_DEPTH_CLAMP);
    }
    c.Clock->BeginFragments();
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(s.NumVertices));
    c.Clock->EndFragments();
    if (clampDepth && !wasClamped)
    {
      glDisable(GL_DEPTH_CLAMP);
    }
  }
  else if (plan.AxisAligned)
  {
    ok = this->DrawStackBricks(c, s);
  }
  else
  {
    ok = this->DrawBricks(c, s);
  }
  this->VAO->Release();
  if (s.DepthTarget)
  {
    this->ReadDepth(c, s);
  }
  this->UnbindTextures(c, s);
  c.SlicesDrawn += s.Pass->Slices;
  c.PolygonsDrawn += s.Pass->Polygons;
  c.VerticesDrawn += s.NumVertices;
  c.Clock->Mark(Stats::PART_SLICES);
  if (c.Peeling && s.P == frame.NumberOfPasses - 1)
  {
    ok = ok && c.Output->ResolveSegment(c.Window, c.Resolve, s.Segment);
    c.Clock->Mark(Stats::PART_OUTPUT);
  }
  return ok;
}

//------------------------------------------------------------------------------
bool CompositePass::DrawChords(CompositeFrame& c, PassState& s)
{
  c.Chords->BindTarget();
  vtkShaderProgram* chords = c.Chords->Begin(c.Window, *c.Terms, c.UseDepth, c.Peeling, c.PeelStage,
    c.Segments == 2 ? s.Segment : 0, c.Volume, c.Width, c.Height, c.Slice.ShaderPlanes);
  if (!chords)
  {
    return false;
  }
  SetPassFrameUniforms(chords, c, *s.Pass, s.NormalF, false);
  const float centreInBox[3] = { 0.5f, 0.5f, 0.5f }; // the model origin is the box centre
  SetChordBoxUniforms(
    chords, centreInBox, c.Slice.Low, c.Slice.High, c.Slice.ShaderPlanes, c.Slice.Planes);
  c.Chords->End();
  return true;
}

//------------------------------------------------------------------------------
bool CompositePass::PeelRegion(CompositeFrame& c, PassState& s)
{
  const SliceFrame& frame = *c.Frame;
  if (!frame.Region)
  {
    return true;
  }
  this->VAO->Release();
  s.RegionLayers = c.Region->Peel(c.Window, frame.PropMatrix, frame.Centre, c.Terms->MCDC,
    s.Pass->Normal, c.Terms->EyeModel, c.Terms->Dop, c.Camera->GetParallelProjection() != 0,
    c.EyeInRegion, c.Width, c.Height);
  if (s.RegionLayers < 0)
  {
    return false;
  }
  c.Stats->SetRegionLayers(std::max(c.Stats->GetRegionLayers(), s.RegionLayers));
  return true;
}

//------------------------------------------------------------------------------
void CompositePass::BeginTarget(CompositeFrame& c, PassState& s)
{
  vtkOpenGLState* state = c.Window->GetState();
  const int shaderBlend = c.Plan->ShaderBlend;
  vtkOpenGLFramebufferObject* target = s.P == 0 ? this->AccumulationFBO : this->AccumulationFBO2;
  s.Target = target;
  target->Bind(GL_FRAMEBUFFER);
  target->ActivateDrawBuffer(0);
  const float lowest = -std::numeric_limits<float>::max();
  if (shaderBlend == SB_MIP || shaderBlend == SB_MINIP)
  {
    state->vtkglClearColor(lowest, 0.0f, 0.0f, 0.0f);
  }
  else
  {
    state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  }
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  state->vtkglEnable(GL_BLEND);
  if (c.FrontToBack)
  {
    // Front to back: premultiplied UNDER (the same picture as OVER back to front), tested
    // against the termination depth (cleared to far; the slices lie at 0.5) where there are
    // draws to stop between.
    state->vtkglBlendEquation(GL_FUNC_ADD);
    state->vtkglBlendFuncSeparate(GL_ONE_MINUS_DST_ALPHA, GL_ONE, GL_ONE_MINUS_DST_ALPHA, GL_ONE);
    if (c.Terminate)
    {
      target->AddDepthAttachment(c.Termination->GetDepth());
      state->vtkglDepthMask(GL_TRUE);
      state->vtkglClearDepth(1.0);
      state->vtkglClear(GL_DEPTH_BUFFER_BIT);
      state->vtkglDepthMask(GL_FALSE);
      state->vtkglEnable(GL_DEPTH_TEST);
      state->vtkglDepthFunc(GL_LESS);
    }
  }
  else if (shaderBlend == SB_COMPOSITE || shaderBlend == SB_ISOSURFACE)
  {
    state->vtkglBlendEquation(GL_FUNC_ADD);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  else if (shaderBlend == SB_MIP || shaderBlend == SB_MINIP)
  {
    state->vtkglBlendEquation(GL_MAX);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
  }
  else
  {
    state->vtkglBlendEquation(GL_FUNC_ADD);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
  }
  s.DepthTarget = c.KeepDepth && s.P == 0;
  if (s.DepthTarget)
  {
    // The second target: the front-most crossing's view depth, MIN-blended (GL 4.0's
    // per-buffer blending; buffer 1 is set back to buffer 0's state after the draw).
    target->AddColorAttachment(1, this->IsoDepthTexture);
    target->ActivateDrawBuffers(2);
    const float far[4] = { 1e30f, 0.0f, 0.0f, 0.0f };
    glClearBufferfv(GL_COLOR, 1, far);
    glBlendEquationi(1, GL_MIN);
    glBlendFunci(1, GL_ONE, GL_ONE);
  }
}

//------------------------------------------------------------------------------
// What a program compiles in beyond its variant: the shading and its lights, the iso values'
// count (llvmpipe runs the untaken side of a branch on a uniform, and whole loops up to a
// uniform bound).
namespace
{
std::string ProgramConstants(const CompositeFrame& c, const SliceFrame::Pass& pass)
{
  const FramePlan& plan = *c.Plan;
  std::string constants = plan.Gradients
    ? ShadingDefines(c.Renderer, plan.Shading, plan.GradientOpacity, plan.SpecularModel)
    : "";
  if (plan.LabelMap && plan.LabelGradientOpacity)
  {
    constants += "#define LAMINA_LABEL_GRADIENT_OPACITY\n";
  }
  if (plan.ShaderBlend == SB_ISOSURFACE)
  {
    constants += "#define LAMINA_ISO_VALUES " + std::to_string(plan.IsoValues.size()) + "\n";
  }
  if (!pass.Slabs.empty()) // thick polygons: the most slices one stands for
  {
    constants += "#define LAMINA_THICK " + std::to_string(pass.SlabsPerPolygon) + "\n";
  }
  return constants;
}
}

bool CompositePass::ReadyProgram(CompositeFrame& c, PassState& s)
{
  const FramePlan& plan = *c.Plan;
  const bool axisAligned = plan.AxisAligned;
  s.Program = c.Window->GetShaderCache()->ReadyShaderProgram(
    this->SliceVS.Get(axisAligned ? VARIANT_AXIS_ALIGNED : 0).c_str(),
    this->SliceFS
      .Get((plan.Components > 1 ? VARIANT_MULTI_COMPONENT : 0) |
          (axisAligned ? VARIANT_AXIS_ALIGNED : 0) |
          (plan.ShaderBlend == SB_ISOSURFACE ? VARIANT_ISOSURFACE : 0) |
          (plan.Gradients ? VARIANT_GRADIENTS : 0) | (s.Pass->UseRegions ? VARIANT_REGIONS : 0) |
          (plan.PreIntegrate ? VARIANT_PREINTEGRATION : 0) |
          (c.Extinction ? VARIANT_EXTINCTION : 0) |
          (c.Frame->CropFlags >= 0 ? VARIANT_CROPPING : 0) |
          (c.Frame->ThinAxis >= 0 ? VARIANT_THIN : 0) |
          (c.Frame->Region ? VARIANT_REGION_OF_INTEREST : 0) | (c.Mask ? VARIANT_MASK : 0) |
          (c.Mask && plan.LabelMap ? VARIANT_LABEL_MAP : 0) |
          (plan.Transfer2D ? VARIANT_TRANSFER_2D : 0) | BlendVariant(plan.ShaderBlend),
        ProgramConstants(c, *s.Pass))
      .c_str(),
    "");
  return s.Program != nullptr;
}

//------------------------------------------------------------------------------
// The camera, the slices and the maps from box to texture coordinates.
void CompositePass::SetGeometryUniforms(CompositeFrame& c, PassState& s)
{
  const FramePlan& plan = *c.Plan;
  const SliceFrame::Pass& pass = *s.Pass;
  const SliceTerms& t = c.Slice;
  vtkShaderProgram* program = s.Program;
  program->SetUniformMatrix("MCDCMatrix", c.Terms->MCDC);
  program->SetUniformi("constantDepth", c.FrontToBack ? 1 : 0);
  SetPassFrameUniforms(program, c, pass, s.NormalF, plan.AxisAligned);
  if (plan.AxisAligned)
  {
    int u, v;
    vtkAxisAlignedSliceGeometry::GetInPlaneAxes(pass.Axis, u, v);
    const float stackScale[3] = { t.TexScale[u], t.TexScale[v], 1.0f };
    const float stackShift[3] = { t.TexShift[u], t.TexShift[v], 0.0f };
    program->SetUniform3f("texScale", stackScale);
    program->SetUniform3f("texShift", stackShift);
    const int a = pass.Axis;
    const int* texDims = plan.TexDims;
    const float layerMap[2] = { static_cast<float>(plan.CellData ? texDims[a] : texDims[a] - 1),
      plan.CellData ? -0.5f : 0.0f };
    program->SetUniform2f("layerMap", layerMap);
    program->SetUniformf("layerCount", static_cast<float>(texDims[a]));
    program->SetUniformf("layerBase", 0.0f);
    program->SetUniformi(
      "nearestPlanes", c.Property->GetInterpolationType() == VTK_NEAREST_INTERPOLATION ? 1 : 0);
    program->SetUniform2f("quadRange", pass.QuadRange);
    program->SetUniformf("nearDistance", static_cast<float>(c.Terms->Near));
  }
  else
  {
    program->SetUniform3f("texScale", t.TexScale);
    program->SetUniform3f("texShift", t.TexShift);
    // The near plane's offset along the normal, from the volume centre.
    program->SetUniformf("nearPlane", NearPlaneOffset(*c.Terms, pass.Normal, c.Frame->Centre));
    // The slice lattice's phase relative to the volume centre, for the membership test.
    const double phase = -std::fmod(vtkMath::Dot(pass.Normal, c.Frame->Centre), pass.Spacing);
    program->SetUniformf("latticePhase", static_cast<float>(phase));
  }
  if (pass.UseRegions)
  {
    // The pixel's ray from the camera's own terms (as the chord pass), for the membership test.
    SetPixelRayUniforms(program, c.Terms->WCVC, c.Terms->VCDC);
    const float viewportSize[2] = { static_cast<float>(c.Width), static_cast<float>(c.Height) };
    program->SetUniform2f("viewportSize", viewportSize);
  }
  program->SetUniform3f("boxCoordScale", t.BoxScale);
  program->SetUniform3f("boxCoordShift", t.BoxShift);
}

//------------------------------------------------------------------------------
// Texel values to the tables, the blend's terms, the iso values, pre-integration, gradients.
void CompositePass::SetValueUniforms(CompositeFrame& c, PassState& s)
{
  const FramePlan& plan = *c.Plan;
  const SliceTerms& t = c.Slice;
  vtkShaderProgram* program = s.Program;
  const double vScale = t.VScale, vShift = t.VShift;
  program->SetUniform2f("valueToTable", t.ValueToTables[0]);
  program->SetUniformi("numberOfComponents", plan.Components);
  program->SetUniformi("componentMode", plan.ComponentMode);
  program->SetUniform2fv("valueToTables", 4, t.ValueToTables);
  program->SetUniform1fv("unitDistances", 4, t.UnitDistances);
  program->SetUniform1fv("componentWeights", 4, t.Weights);
  const double* range = c.Input->GetEncoder(0)->GetFiniteRange();
  const double w = range[1] > range[0] ? range[1] - range[0] : 1.0;
  const float valueToUnit[2] = { static_cast<float>(vScale / w),
    static_cast<float>((vShift - range[0]) / w) };
  program->SetUniform2f("valueToUnit", valueToUnit);
  const double* avg = c.Mapper->GetAverageIPScalarRange();
  const float averageRange[2] = { static_cast<float>(std::max(-1e30, (avg[0] - range[0]) / w)),
    static_cast<float>(std::min(1e30, (avg[1] - range[0]) / w)) };
  program->SetUniform2f("averageRange", averageRange);
  if (plan.ShaderBlend == SB_SLICE || c.Frame->ThinAxis >= 0)
  {
    // The slice plane (or a volume one sample thick's own) in the model frame (from the volume
    // centre) and its normal.
    const bool thin = plan.ShaderBlend != SB_SLICE;
    const double* o = thin ? c.Frame->ThinOrigin : plan.SliceOrigin;
    const double* n = thin ? c.Frame->ThinNormal : plan.SliceNormal;
    float origin[3], normal[3];
    for (int k = 0; k < 3; ++k)
    {
      origin[k] = static_cast<float>(o[k] - c.Frame->Centre[k]);
      normal[k] = static_cast<float>(n[k]);
    }
    program->SetUniform3f("slicePlaneOrigin", origin);
    program->SetUniform3f("slicePlaneNormal", normal);
  }
  if (plan.ShaderBlend == SB_ISOSURFACE)
  {
    float isoTexels[8] = { 0, 0, 0, 0, 0, 0, 0, 0 };
    for (size_t i = 0; i < plan.IsoValues.size(); ++i)
    {
      isoTexels[i] = static_cast<float>((plan.IsoValues[i] - vShift) / vScale);
    }
    program->SetUniform1fv("isoValues", 8, isoTexels);
  }
  program->SetUniformf("sliceSpacing", static_cast<float>(s.Pass->Spacing));
  if (plan.PreIntegrate)
  {
    // Texel value -> data value -> the pre-integrated table's coordinate.
    double scale, shift;
    vtkTransferFunctionAdaptor* preAdaptor = c.Tables->GetPreIntegratedAdaptor();
    assert(preAdaptor && "the pre-integrated table is uploaded before the draw");
    preAdaptor->GetPreIntegratedCoordinateTransform(scale, shift);
    const float valueToPreTable[2] = { static_cast<float>(vScale * scale),
      static_cast<float>(vShift * scale + shift) };
    program->SetUniform2f("valueToPreTable", valueToPreTable);
    program->SetUniformf(
      "preIntegrationLength", static_cast<float>(preAdaptor->GetSampleDistance()));
  }
  program->SetUniformf("unitDistance", static_cast<float>(c.UnitDistance));
  if (plan.Gradients && plan.AxisAligned) // view-aligned: per brick
  {
    SetGradientUniforms(program, c.Renderer, c.Property, *c.Frame, s.Pass->Axis, plan.TexDims,
      plan.CellData, plan.Shading, ComponentEncoders(c).data(), plan.Components);
  }
}

//------------------------------------------------------------------------------
// The volume: this pass's stack on a unit of its own (the view-aligned bricks are bound one
// after the other as they are drawn); the chords, the region, the tables.
bool CompositePass::BindTextures(CompositeFrame& c, PassState& s)
{
  const FramePlan& plan = *c.Plan;
  vtkOpenGLState* state = c.Window->GetState();
  vtkShaderProgram* program = s.Program;
  if (plan.AxisAligned)
  {
    s.StackUnit = state->GetTextureUnitManager()->Allocate();
    if (s.StackUnit < 0)
    {
      return false;
    }
    state->vtkglActiveTexture(GL_TEXTURE0 + s.StackUnit);
    glGetIntegerv(GL_TEXTURE_BINDING_2D_ARRAY, &s.PreviousStack);
    if (!c.StackBricks)
    {
      glBindTexture(GL_TEXTURE_2D_ARRAY, c.Input->GetStack(s.Pass->Axis));
      const GLint filter = TextureFilter(c.Property);
      glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, filter);
      glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, filter);
    }
    program->SetUniformi("stackTexture", s.StackUnit);
  }
  c.Chords->GetTarget()->Activate();
  program->SetUniformi("chords", c.Chords->GetTarget()->GetTextureUnit());
  if (c.Frame->Region)
  {
    c.Region->Activate(program, s.RegionLayers);
  }
  if (plan.Gradients)
  {
    // Multi-component data: components 1..3 share component 0's table where they have none.
    const char* names[4] = { "gradientOpacityTable", "gradientOpacityTable1",
      "gradientOpacityTable2", "gradientOpacityTable3" };
    const int tables = GradientTables(plan);
    for (int i = 0; i < tables; ++i)
    {
      c.Tables->GetGradientTable(i)->Activate();
    }
    for (int i = 0; i < (plan.Components > 1 ? 4 : 1); ++i)
    {
      program->SetUniformi(
        names[i], c.Tables->GetGradientTable(i < tables ? i : 0)->GetTextureUnit());
    }
  }
  if (plan.Transfer2D)
  {
    c.Tables->GetTransfer2D()->Activate();
    program->SetUniformi("transfer2D", c.Tables->GetTransfer2D()->GetTextureUnit());
  }
  if (plan.PreIntegrate)
  {
    c.Tables->GetPreIntegratedTable()->Activate();
    program->SetUniformi("preIntegratedTable", c.Tables->GetPreIntegratedTable()->GetTextureUnit());
  }
  c.Tables->Activate(program, c.Window, c.FirstTable, plan.Components, c.Extinction);
  if (c.Mask)
  {
    int order[3]; // the shader's box coordinates (axis-aligned: the stack's order)
    BoxAxisOrder(plan.AxisAligned ? s.Pass->Axis : -1, order);
    c.Mask->Activate(program, plan, *c.Frame, order, c.Slice.VScale, c.Slice.VShift);
  }
  return true;
}

//------------------------------------------------------------------------------
// The slices' vertices, a vec3 each attribute.
void CompositePass::BindAttributes(CompositeFrame& c, PassState& s)
{
  const SliceFrame::Pass& pass = *s.Pass;
  vtkShaderProgram* program = s.Program;
  this->ProgramInUse(program);
  this->VAO->Bind();
  auto attribute = [&](
                     vtkOpenGLBufferObject* vbo, const std::vector<float>& values, const char* name)
  {
    vbo->Upload(values, vtkOpenGLBufferObject::ArrayBuffer);
    this->VAO->AddAttributeArray(program, vbo, name, 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
  };
  attribute(this->PositionVBO, pass.Positions, "vertexMC");
  attribute(this->BoxCoordVBO, pass.BoxCoords, "boxCoord");
  // A quad's own planes, where its program samples on the quad (the composite, additive and
  // average blends; MIP, MinIP and isosurfaces sample across the slab only).
  if (c.Plan->AxisAligned && program->IsAttributeUsed("planes"))
  {
    attribute(this->PlanesVBO, pass.Planes, "planes");
  }
  if (!pass.Slabs.empty()) // thick polygons: the slices each stands for
  {
    this->SlabsVBO->Upload(pass.Slabs, vtkOpenGLBufferObject::ArrayBuffer);
    this->VAO->AddAttributeArray(
      program, this->SlabsVBO, "slabGroup", 0, 2 * sizeof(float), VTK_FLOAT, 2, false);
  }
  if (pass.UseRegions) // each vertex's region (or brick), for the membership test
  {
    attribute(this->RegionLowVBO, pass.RegionLow, "regionLow");
    attribute(this->RegionHighVBO, pass.RegionHigh, "regionHigh");
  }
  s.NumVertices = static_cast<vtkIdType>(pass.Positions.size() / 3);
}

//------------------------------------------------------------------------------
// The isosurfaces' front-most crossing depth into the depth result (infinity where there is
// none); the second target's blending back to the first's, the target detached.
void CompositePass::ReadDepth(CompositeFrame& c, PassState& s)
{
  const int width = c.Width, height = c.Height;
  vtkOpenGLFramebufferObject* target = s.Target;
  vtkNew<vtkFloatArray> depths;
  depths->SetName("Depth");
  depths->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
  target->ActivateReadBuffer(1);
  glReadPixels(0, 0, width, height, GL_RED, GL_FLOAT, depths->GetPointer(0));
  for (vtkIdType i = 0; i < depths->GetNumberOfTuples(); ++i)
  {
    if (!(depths->GetValue(i) < 1e29f))
    {
      depths->SetValue(i, std::numeric_limits<float>::infinity()); // no crossing here
    }
  }
  c.Output->GetDepthResult()->SetDimensions(width, height, 1);
  c.Output->GetDepthResult()->GetPointData()->SetScalars(depths);
  glBlendEquationi(1, GL_FUNC_ADD);
  if (c.FrontToBack)
  {
    glBlendFuncSeparatei(1, GL_ONE_MINUS_DST_ALPHA, GL_ONE, GL_ONE_MINUS_DST_ALPHA, GL_ONE);
  }
  else
  {
    glBlendFunci(1, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  target->ActivateReadBuffer(0);
  target->ActivateDrawBuffer(0);
  target->RemoveColorAttachment(1);
}

//------------------------------------------------------------------------------
void CompositePass::UnbindTextures(CompositeFrame& c, PassState& s)
{
  const FramePlan& plan = *c.Plan;
  c.Chords->GetTarget()->Deactivate();
  if (c.Frame->Region)
  {
    c.Region->Deactivate();
  }
  if (plan.Gradients)
  {
    for (int i = 0; i < GradientTables(plan); ++i)
    {
      c.Tables->GetGradientTable(i)->Deactivate();
    }
  }
  if (plan.PreIntegrate)
  {
    c.Tables->GetPreIntegratedTable()->Deactivate();
  }
  if (plan.Transfer2D)
  {
    c.Tables->GetTransfer2D()->Deactivate();
  }
  c.Tables->Deactivate();
  if (c.Mask)
  {
    c.Mask->Deactivate();
  }
  if (plan.AxisAligned)
  {
    vtkOpenGLState* state = c.Window->GetState();
    state->vtkglActiveTexture(GL_TEXTURE0 + s.StackUnit);
    glBindTexture(GL_TEXTURE_2D_ARRAY, static_cast<GLuint>(s.PreviousStack));
    state->GetTextureUnitManager()->Free(s.StackUnit);
    c.StacksDrawn |= 1 << s.Pass->Axis;
  }
}
}
