#include "vtkTextureSliceVolumeMapper.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDualDepthPeelingPass.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiVolume.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderPass.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkRegionOfInterestSurface.h"
#include "vtkRenderer.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkShaderProgram.h"
#include "vtkSliceCountEstimator.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceBrickCache.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureUnitManager.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkViewAlignedSliceGeometry.h"
#include "vtkVolume.h"
#include "vtkVolumeBrickLayout.h"
#include "vtkVolumeProperty.h"
#include "vtkWeakPointer.h"
#include "vtk_glew.h"

// The shaders, embedded at build time from Rendering/shaders/*.glsl.
#include "vtkTextureSliceChordFS.h"
#include "vtkTextureSliceFS.h"
#include "vtkTextureSliceMultiFS.h"
#include "vtkTextureSliceOccluderFS.h"
#include "vtkTextureSliceOccluderVS.h"
#include "vtkTextureSlicePeelFS.h"
#include "vtkTextureSlicePixelRay.h"
#include "vtkTextureSliceRegionClamp.h"
#include "vtkTextureSliceRegionFS.h"
#include "vtkTextureSliceRegionVS.h"
#include "vtkTextureSliceResolveFS.h"
#include "vtkTextureSliceResolveVS.h"
#include "vtkTextureSliceTerminateFS.h"
#include "vtkTextureSliceVS.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkTextureSliceVolumeMapper);

namespace
{
// Shader blend-mode codes (see vtkTextureSliceFS.glsl).
enum ShaderBlend
{
  SB_COMPOSITE = 0,
  SB_MIP = 1,
  SB_MINIP = 2,
  SB_ADDITIVE = 3,
  SB_AVERAGE = 4,
  SB_ISOSURFACE = 5,
};

// BuildSlices() results.
enum SliceResults
{
  SLICES_FAILED = 0, ///< bad input or geometry: an error was reported
  SLICES_NONE = 1,   ///< nothing to draw: the picture is correct and empty
  SLICES_READY = 2,  ///< slices to draw
};

// How the components of the scalars are classified (the shader's componentMode).
enum ComponentModes
{
  COMPONENTS_INDEPENDENT = 0,    ///< one, or each component with its own functions and weight
  COMPONENTS_DEPENDENT_TWO = 1,  ///< colour of component 0, opacity of component 1
  COMPONENTS_DEPENDENT_RGBA = 2, ///< unsigned char RGB directly, opacity of component 3
};

double ColumnNorm(vtkMatrix4x4* m, int c)
{
  return std::sqrt(m->GetElement(0, c) * m->GetElement(0, c) +
    m->GetElement(1, c) * m->GetElement(1, c) + m->GetElement(2, c) * m->GetElement(2, c));
}

// The texture formats of the encoder's texel formats (8-bit, 16-bit, float), by component count.
const unsigned int kInternalFormats[3][4] = { { GL_R8, GL_RG8, GL_RGB8, GL_RGBA8 },
  { GL_R16, GL_RG16, GL_RGB16, GL_RGBA16 }, { GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F } };
const unsigned int kPixelFormats[4] = { GL_RED, GL_RG, GL_RGB, GL_RGBA };
const unsigned int kPixelTypes[3] = { GL_UNSIGNED_BYTE, GL_UNSIGNED_SHORT, GL_FLOAT };

// Shader variants (#defines at "//LAMINA::Defines").
enum ShaderVariant
{
  VARIANT_MULTI_COMPONENT = 1,
  VARIANT_AXIS_ALIGNED = 2,
  VARIANT_ISOSURFACE = 4,
  VARIANT_GRADIENTS = 8,
  VARIANT_REGIONS = 16,
  VARIANT_PREINTEGRATION = 32,
  VARIANT_REGION_OF_INTEREST = 64,
};

// The eye (perspective) or the direction of projection (parallel) in a volume's index coordinates
// counted from the first point of its extent `box`, for vtkVolumeBrickLayout's region order.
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

// The camera's direction through the volume's centre (parallel: the direction of projection) in
// vtkSliceCountEstimator's frame: the index axes, scaled by the spacing.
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

// A region's (or brick's) box for the shaders' membership test, in box coordinates (0..1 over
// the volume `box`) with its axes in the order `order`: the inner faces a ten-thousandth of a voxel
// up (a sample exactly on a face, as axis views give, belongs to one side however it is rounded),
// the faces on the volume's own faces open.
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

// Where a brick of texels first..last holds the field (point samples at texel centres; cell
// texels centred half a cell in), box coordinates with axes in the order `order`, open at the
// volume's faces where the volume itself ends.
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

// VTK's dual depth peeling with volumes (vtkRenderer::UseDepthPeelingForVolumes and translucent
// geometry in the scene) calls the mapper once per stage and peel with a part of every ray to
// draw: the pass in the volume's property keys (vtkOpenGLRenderPass::RenderPasses()), and its
// stage (protected in VTK 9.1, read through a member pointer a subclass may take): 1
// initializing depth, 2 peeling, 3 alpha blending, 0 not peeling.
struct PeelingPassStage : public vtkDualDepthPeelingPass
{
  static int Of(vtkDualDepthPeelingPass* pass)
  {
    switch (pass->*(&PeelingPassStage::CurrentStage))
    {
      case InitializingDepth:
        return 1;
      case Peeling:
        return 2;
      case AlphaBlending:
        return 3;
      default:
        return 0;
    }
  }
};

vtkDualDepthPeelingPass* FindPeelingPass(vtkProp* prop)
{
  vtkInformation* keys = prop ? prop->GetPropertyKeys() : nullptr;
  if (!keys || !keys->Has(vtkOpenGLRenderPass::RenderPasses()))
  {
    return nullptr;
  }
  for (int i = 0; i < keys->Length(vtkOpenGLRenderPass::RenderPasses()); ++i)
  {
    auto* pass =
      vtkDualDepthPeelingPass::SafeDownCast(keys->Get(vtkOpenGLRenderPass::RenderPasses(), i));
    if (pass && PeelingPassStage::Of(pass) != 0)
    {
      return pass;
    }
  }
  return nullptr;
}

// What every pass takes from the camera for a model origin at `centre` (world): VTK's key
// matrices, model -> clip (world shifted to the centre, GL layout, so (WCDC * T)^T = T^T *
// WCDC^T), the eye and the direction of projection (and their float forms relative to the
// centre), the clipping range.
struct CameraTerms
{
  vtkMatrix4x4 *WCVC = nullptr, *VCDC = nullptr, *WCDC = nullptr;
  vtkNew<vtkMatrix4x4> MCDC;
  double Eye[3], Dop[3], EyeModel[3];
  float EyeF[3], DopF[3];
  double Near, Far;

  CameraTerms(vtkRenderer* ren, vtkCamera* camera, const double centre[3])
  {
    vtkMatrix3x3* norms;
    static_cast<vtkOpenGLCamera*>(camera)->GetKeyMatrices(
      ren, this->WCVC, norms, this->VCDC, this->WCDC);
    vtkNew<vtkMatrix4x4> shiftT;
    for (int c = 0; c < 3; ++c)
    {
      shiftT->SetElement(3, c, centre[c]);
    }
    vtkMatrix4x4::Multiply4x4(shiftT, this->WCDC, this->MCDC);
    camera->GetPosition(this->Eye);
    camera->GetDirectionOfProjection(this->Dop);
    for (int c = 0; c < 3; ++c)
    {
      this->EyeModel[c] = this->Eye[c] - centre[c];
      this->EyeF[c] = static_cast<float>(this->EyeModel[c]);
      this->DopF[c] = static_cast<float>(this->Dop[c]);
    }
    this->Near = camera->GetClippingRange()[0];
    this->Far = camera->GetClippingRange()[1];
  }
};

// The GL state a frame changes, restored when it goes out of scope (every return path).
struct FrameStateGuard
{
  vtkOpenGLState* State;
  vtkOpenGLState::ScopedglEnableDisable Blend, Depth, Cull, Scissor;
  vtkOpenGLState::ScopedglBlendFuncSeparate BlendFunc;
  vtkOpenGLState::ScopedglViewport Viewport;
  vtkOpenGLState::ScopedglDepthMask DepthMask;
  vtkOpenGLState::ScopedglClearColor ClearColor;
  GLint BlendEquationRGB = GL_FUNC_ADD, BlendEquationAlpha = GL_FUNC_ADD, DepthFunc = GL_LESS;
  GLdouble ClearDepth = 1.0;

  explicit FrameStateGuard(vtkOpenGLState* state)
    : State(state)
    , Blend(state, GL_BLEND)
    , Depth(state, GL_DEPTH_TEST)
    , Cull(state, GL_CULL_FACE)
    , Scissor(state, GL_SCISSOR_TEST)
    , BlendFunc(state)
    , Viewport(state)
    , DepthMask(state)
    , ClearColor(state)
  {
    glGetIntegerv(GL_BLEND_EQUATION_RGB, &this->BlendEquationRGB);
    glGetIntegerv(GL_BLEND_EQUATION_ALPHA, &this->BlendEquationAlpha);
    glGetIntegerv(GL_DEPTH_FUNC, &this->DepthFunc);
    glGetDoublev(GL_DEPTH_CLEAR_VALUE, &this->ClearDepth);
  }

  ~FrameStateGuard()
  {
    this->State->vtkglBlendEquationSeparate(static_cast<unsigned int>(this->BlendEquationRGB),
      static_cast<unsigned int>(this->BlendEquationAlpha));
    this->State->vtkglDepthFunc(static_cast<unsigned int>(this->DepthFunc));
    this->State->vtkglClearDepth(this->ClearDepth);
  }
};

// The camera's own terms of vtkTextureSlicePixelRay.glsl: its rotation (view -> world is the
// transpose of WCVC's rotation; the GL-layout matrix holds that transpose) and the projection's
// rows (P = VCDC, stored transposed).
void SetPixelRayUniforms(vtkShaderProgram* program, vtkMatrix4x4* wcvc, vtkMatrix4x4* vcdc)
{
  const char* viewRows[3] = { "viewToWorld0", "viewToWorld1", "viewToWorld2" };
  for (int r = 0; r < 3; ++r)
  {
    const float row[3] = { static_cast<float>(wcvc->GetElement(r, 0)),
      static_cast<float>(wcvc->GetElement(r, 1)), static_cast<float>(wcvc->GetElement(r, 2)) };
    program->SetUniform3f(viewRows[r], row);
  }
  auto P = [vcdc](int r, int c) { return static_cast<float>(vcdc->GetElement(c, r)); };
  const float projectionX[4] = { P(0, 0), P(0, 1), P(0, 2), P(0, 3) };
  const float projectionY[4] = { P(1, 1), P(1, 2), P(1, 3), 0.0f };
  program->SetUniform4f("projectionX", projectionX);
  program->SetUniform4f("projectionY", projectionY);
}

// The chord pass's camera terms: the pixel ray's, the depth terms (z_ndc of a view distance)
// and the clipping range.
void SetChordCameraUniforms(vtkShaderProgram* chords, vtkMatrix4x4* wcvc, vtkMatrix4x4* vcdc,
  double nearDistance, double farDistance)
{
  SetPixelRayUniforms(chords, wcvc, vcdc);
  auto P = [vcdc](int r, int c) { return static_cast<float>(vcdc->GetElement(c, r)); };
  const float depthTerms[2] = { -P(2, 2), P(2, 3) };
  chords->SetUniform2f("depthTerms", depthTerms);
  chords->SetUniformf("nearDistance", static_cast<float>(nearDistance));
  chords->SetUniformf("farDistance", static_cast<float>(farDistance));
}

// A full-screen quad program (the resolve vertex shader, fragment shader `fs`): made on first use,
// else made current again; null when it does not compile.
vtkShaderProgram* ReadyQuad(
  std::unique_ptr<vtkOpenGLQuadHelper>& quad, vtkOpenGLRenderWindow* win, const char* fs)
{
  if (!quad)
  {
    quad.reset(new vtkOpenGLQuadHelper(win, vtkTextureSliceResolveVS, fs, ""));
  }
  else
  {
    win->GetShaderCache()->ReadyShaderProgram(quad->Program);
  }
  vtkShaderProgram* program = quad->Program;
  return program && program->GetCompiled() ? program : nullptr;
}

// A shader with "//LAMINA::Defines" replaced by the #defines of a variant.
std::string WithDefines(const char* source, int variant)
{
  std::string defines;
  if (variant & VARIANT_MULTI_COMPONENT)
  {
    defines += "#define LAMINA_MULTI_COMPONENT\n";
  }
  if (variant & VARIANT_AXIS_ALIGNED)
  {
    defines += "#define LAMINA_AXIS_ALIGNED\n";
  }
  if (variant & VARIANT_ISOSURFACE)
  {
    defines += "#define LAMINA_ISOSURFACE\n";
  }
  if (variant & VARIANT_GRADIENTS)
  {
    defines += "#define LAMINA_GRADIENTS\n";
  }
  if (variant & VARIANT_REGIONS)
  {
    defines += "#define LAMINA_REGIONS\n";
  }
  if (variant & VARIANT_PREINTEGRATION)
  {
    defines += "#define LAMINA_PREINTEGRATION\n";
  }
  if (variant & VARIANT_REGION_OF_INTEREST)
  {
    defines += "#define LAMINA_REGION_OF_INTEREST\n";
  }
  std::string shader = source;
  vtkShaderProgram::Substitute(shader, "//LAMINA::Defines", defines);
  vtkShaderProgram::Substitute(shader, "//LAMINA::PixelRay", vtkTextureSlicePixelRay);
  vtkShaderProgram::Substitute(shader, "//LAMINA::RegionClamp", vtkTextureSliceRegionClamp);
  return shader;
}
}

struct vtkTextureSliceVolumeMapper::Internals
{
  vtkNew<vtkTextureSliceRenderStatistics> Statistics;
  // One encoder, adaptor and table per component (at most 4): component i is looked up through
  // table i (see ComponentModes).
  vtkNew<vtkScalarTextureEncoder> Encoders[4];
  vtkNew<vtkTransferFunctionAdaptor> Adaptors[4];
  vtkNew<vtkViewAlignedSliceGeometry> Geometry;
  // The axis-aligned mode's quads: the major axis's stack, and the second stack near a switch.
  vtkNew<vtkAxisAlignedSliceGeometry> StackGeometry[2];
  vtkNew<vtkPlaneCollection> GrownPlanes; // the clipping planes moved out, for the geometry
  vtkNew<vtkImageData> FloatResult;
  vtkNew<vtkImageData> DepthResult;
  vtkNew<vtkTextureObject> IsoDepthTexture; // the accumulation's second target (isosurfaces)

  // The view-aligned mode's volume: bricks (one when the volume fits) cut from the encoders'
  // texels, resident in a least-recently-used cache bounded by MaxMemoryInBytes, and blocks with
  // their scalar ranges for empty-space skipping (see PrepareBricks(), ClassifyBlocks()).
  vtkNew<vtkTextureSliceBrickCache> BrickCache;
  vtkNew<vtkVolumeBrickLayout> Layout;
  unsigned long LayoutGeneration = 0;
  long long LayoutBudget = -1;
  int LayoutTextureLimit = 0;
  std::vector<double> ClassifiedFor; // what the blocks were last classified for
  vtkNew<vtkTextureObject> TableTextures[4];
  vtkNew<vtkTextureObject> DepthTexture;
  vtkNew<vtkOpenGLFramebufferObject> DepthFBO;
  vtkNew<vtkTextureObject> ChordTexture;
  vtkNew<vtkOpenGLFramebufferObject> ChordFBO;
  vtkNew<vtkTextureObject> AccumulationTexture;
  vtkNew<vtkOpenGLFramebufferObject> AccumulationFBO;
  vtkNew<vtkTextureObject> AccumulationTexture2; // the second stack's, near a stack switch
  vtkNew<vtkOpenGLFramebufferObject> AccumulationFBO2;
  vtkNew<vtkTextureObject> ResultTexture;
  vtkNew<vtkOpenGLFramebufferObject> ResultFBO;
  vtkNew<vtkOpenGLBufferObject> PositionVBO;
  vtkNew<vtkOpenGLBufferObject> BoxCoordVBO;
  vtkNew<vtkOpenGLBufferObject> PlanesVBO;
  vtkNew<vtkOpenGLBufferObject> RegionLowVBO;  // view-aligned: each vertex's region, low and
  vtkNew<vtkOpenGLBufferObject> RegionHighVBO; // high corners in box coordinates
  vtkNew<vtkOpenGLVertexArrayObject> VAO;
  vtkShaderProgram* LastSliceProgram = nullptr;
  // The slice shaders' variants: [multi-component][axis-aligned] fragment, [axis-aligned] vertex.
  std::map<int, std::string> SliceFS, SliceVS, MultiFS; // by variant, made on first use
  const std::string& Shader(std::map<int, std::string>& cache, const char* source, int variant)
  {
    auto it = cache.find(variant);
    if (it == cache.end())
    {
      it = cache.emplace(variant, WithDefines(source, variant)).first;
    }
    return it->second;
  }
  std::unique_ptr<vtkOpenGLQuadHelper> Chords;
  std::unique_ptr<vtkOpenGLQuadHelper> Resolve;
  unsigned int TimerQuery = 0;
  // The window the GL objects above live in. Weak: a window deleted before the mapper (ParaView
  // deletes its views before their representations) takes its objects with it, and the mapper
  // must not make a dead context current.
  vtkWeakPointer<vtkOpenGLRenderWindow> Context;

  // What the encoders' texels and the bricks were made from, so that an unchanged input
  // encodes and uploads nothing.
  vtkDataArray* UploadedArray = nullptr;
  vtkMTimeType UploadedArrayMTime = 0;
  int TextureDims[3] = { 0, 0, 0 };
  bool CellData = false;
  struct TableState // what a table texture holds
  {
    int Build = -1;
    std::vector<float> Values;
    bool Interpolate = true;
  };
  TableState Tables[4];
  int UploadedComponents = 0;
  // The axis-aligned mode's stacks: stack a is a 2D texture array with one layer per voxel plane
  // along axis a, uploaded when a view first needs it (see EnsureStacks()).
  struct Stack
  {
    unsigned int Handle = 0;
    vtkIdType Bytes = 0;
  };
  Stack Stacks[3];
  vtkDataArray* StackArray = nullptr; // what the stacks (and the encoders' texels) were made from
  vtkMTimeType StackArrayMTime = 0;
  bool StackCellData = false;
  int StackDims[3] = { 0, 0, 0 };
  int StackComponents = 0;
  bool StackTexelsReady = false;         // the encoders hold this data's texels
  std::vector<std::uint8_t> Interleaved; // the components' texels, interleaved for the upload
  bool WarnedDepth = false;
  int DepthFormat = -2; // what the depth texture was allocated as (see the depth capture)
  bool WarnedPlanes = false;
  bool WarnedGradients = false;
  bool WarnedStackBudget = false;
  bool LayoutForStacks = false; // the layout's limits are the stacks' (axis-aligned mode)
  // Early termination (front-to-back composite): pixels whose opacity reached VTK's threshold get
  // depth 0 in a depth target the slices are tested against (drawn at depth 0.5).
  static constexpr int TerminationInterval = 16; // slices between termination tests
  vtkNew<vtkTextureObject> TerminationDepth;
  vtkNew<vtkOpenGLFramebufferObject> TerminationFBO;
  std::unique_ptr<vtkOpenGLQuadHelper> Terminate;
  unsigned int SamplesQuery = 0;
  // Occlusion queries per brick (front to back): the brick's box against the termination depth.
  unsigned int OcclusionQuery = 0;
  vtkNew<vtkOpenGLBufferObject> OccluderVBO;
  vtkNew<vtkOpenGLVertexArrayObject> OccluderVAO;
  vtkIdType LastTerminatedPixels = -1; // the last front-to-back frame's count (-1: none yet)
  // The region of interest: its boundary (data coordinates), uploaded relative to its bounds'
  // centre; per pixel its crossings (up to 8, four to a float texture), peeled with two depth
  // textures in turn.
  vtkSmartPointer<vtkDataSet> Region;
  vtkNew<vtkRegionOfInterestSurface> RegionSurface;
  vtkNew<vtkTextureObject> RegionLayers[2];
  vtkNew<vtkTextureObject> RegionDepth[2];
  vtkNew<vtkOpenGLFramebufferObject> RegionFBO;
  vtkNew<vtkOpenGLBufferObject> RegionVBO;
  vtkNew<vtkOpenGLVertexArrayObject> RegionVAO;
  int RegionUploadedBuild = -1;        // the surface build whose boundary RegionVBO holds
  double RegionShift[3] = { 0, 0, 0 }; // the uploaded corners are relative to this point
  unsigned int RegionQuery = 0;
  bool WarnedRegionLayers = false;
  static constexpr int MaxRegionLayers = 8;

  // The region's boundary for this frame (rebuilt when the region changed); false, with the
  // helper's error to take, when the region cannot be used.
  bool UpdateRegion()
  {
    this->RegionSurface->SetRegion(this->Region);
    return !this->Region || this->RegionSurface->Update();
  }

  // Whether the eye (world) lies inside the region, whose data the prop matrix places.
  bool EyeInRegion(vtkMatrix4x4* propMatrix, const double eye[3])
  {
    vtkNew<vtkMatrix4x4> worldToData;
    vtkMatrix4x4::Invert(propMatrix, worldToData);
    const double eye4[4] = { eye[0], eye[1], eye[2], 1.0 };
    double eyeData[4];
    worldToData->MultiplyPoint(eye4, eyeData);
    return this->RegionSurface->IsInside(eyeData);
  }
  // Several volumes (vtkMultiVolume): per input port its encoder, adaptor (its table goes into
  // TableTextures[port]), 3D texture and chord target.
  struct MultiSlot
  {
    vtkNew<vtkScalarTextureEncoder> Encoder;
    vtkNew<vtkTransferFunctionAdaptor> Adaptor;
    vtkNew<vtkTextureObject> Texture;
    vtkNew<vtkTextureObject> Chord;
    vtkDataArray* Array = nullptr; // what Texture was made from
    vtkMTimeType ArrayMTime = 0;
    int TableBuild = -1; // the adaptor build TableTextures[port] holds
  };
  static constexpr int MaxVolumes = 4;
  MultiSlot Multi[MaxVolumes];
  vtkNew<vtkOpenGLFramebufferObject> MultiChordFBO;
  bool WarnedMultiVolumeClass = false;
  // Dual depth peeling: the segments of a call, resolved, and the pass that writes them out.
  vtkNew<vtkTextureObject> SegmentTextures[2];
  vtkNew<vtkOpenGLFramebufferObject> SegmentFBOs[2];
  std::unique_ptr<vtkOpenGLQuadHelper> Peel;
  bool WarnedMultiUnsupported = false;
  bool WarnedMultiSliceCount = false;
  // Interaction: this frame's slice-count factor, and the GPU time a full-quality frame took
  // (estimated from the last measured frame, time proportional to the slices).
  double Reduction = 1.0;
  double FullFrameSeconds = -1.0;
  vtkNew<vtkTextureObject> GradientTable; // gradient opacity over [0, a quarter of the range]
  // Pre-integration: the adaptors of component 0 for segments of the full-quality slice spacing
  // (the last few spacings, so that an automatic slice count changing with the view does not
  // rebuild its tables), the one in use, its 2D table on the GPU and the build and adaptor that
  // table was uploaded from.
  std::vector<vtkSmartPointer<vtkTransferFunctionAdaptor>> PreAdaptors;
  vtkTransferFunctionAdaptor* PreAdaptor = nullptr;
  vtkTransferFunctionAdaptor* PreIntegratedResident = nullptr;
  // SetSlicesPerVoxel(0): the estimator's choice; the still frame's slices per voxel either way.
  vtkNew<vtkSliceCountEstimator> SliceCount;
  double StillSlicesPerVoxel = 1.0;
  vtkNew<vtkTextureObject> PreIntegratedTexture;
  int PreIntegratedBuild = -1;
  bool WarnedPreIntegration = false;
  std::vector<float> GradientTableValues;
  static constexpr int GradientTableSize = 1024;

  // The encoder, adaptor and geometry report problems as ErrorEvents; the mapper catches them
  // and reports one error of its own that says why, so an observer on the mapper sees it all.
  vtkNew<vtkCallbackCommand> HelperErrors;
  std::string HelperError;

  Internals()
  {
    this->HelperErrors->SetClientData(this);
    this->HelperErrors->SetCallback(
      [](vtkObject*, unsigned long, void* self, void* message)
      {
        static_cast<Internals*>(self)->HelperError =
          message ? static_cast<const char*>(message) : "unknown error";
      });
    for (int i = 0; i < 4; ++i)
    {
      this->Encoders[i]->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
      this->Adaptors[i]->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
    }
    this->Geometry->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
    this->SliceCount->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
    this->RegionSurface->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
    for (MultiSlot& slot : this->Multi)
    {
      slot.Encoder->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
      slot.Adaptor->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
    }
    for (auto& geometry : this->StackGeometry)
    {
      geometry->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
    }
  }

  // The clipping planes moved out by `distance` along their normals, for the slice geometry
  // (the shaders cut exactly at the planes themselves).
  void GrowPlanes(vtkPlaneCollection* planes, int count, double distance)
  {
    while (this->GrownPlanes->GetNumberOfItems() > count)
    {
      this->GrownPlanes->RemoveItem(this->GrownPlanes->GetNumberOfItems() - 1);
    }
    while (this->GrownPlanes->GetNumberOfItems() < count)
    {
      vtkNew<vtkPlane> plane;
      this->GrownPlanes->AddItem(plane);
    }
    for (int i = 0; i < count; ++i)
    {
      vtkPlane* plane = planes->GetItem(i);
      double normal[3], origin[3];
      plane->GetNormal(normal);
      plane->GetOrigin(origin);
      const double length = vtkMath::Norm(normal);
      for (int c = 0; c < 3 && length > 0.0; ++c)
      {
        origin[c] -= distance * normal[c] / length;
      }
      this->GrownPlanes->GetItem(i)->SetNormal(normal);
      this->GrownPlanes->GetItem(i)->SetOrigin(origin);
    }
  }

  std::string TakeHelperError()
  {
    std::string message;
    message.swap(this->HelperError);
    // VTK's messages carry "ERROR: In file, line N\nclass (0x...): "; keep the sentence.
    const size_t colon = message.rfind("): ");
    if (colon != std::string::npos)
    {
      message = message.substr(colon + 3);
    }
    while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
    {
      message.pop_back();
    }
    return message;
  }

  // The stacks' textures (the context must be current).
  void ReleaseStacks()
  {
    for (Stack& stack : this->Stacks)
    {
      if (stack.Handle)
      {
        glDeleteTextures(1, &stack.Handle);
      }
      stack = Stack();
    }
  }

  vtkIdType ResidentStackBytes() const
  {
    return this->Stacks[0].Bytes + this->Stacks[1].Bytes + this->Stacks[2].Bytes;
  }

  void Release(vtkWindow* window)
  {
    if (this->Context)
    {
      this->ReleaseStacks();
    }
    for (Stack& stack : this->Stacks)
    {
      stack = Stack();
    }
    this->StackArray = nullptr;
    this->StackTexelsReady = false;
    this->BrickCache->ReleaseGraphicsResources(window);
    for (auto& table : this->TableTextures)
    {
      table->ReleaseGraphicsResources(window);
    }
    this->DepthTexture->ReleaseGraphicsResources(window);
    this->IsoDepthTexture->ReleaseGraphicsResources(window);
    this->GradientTable->ReleaseGraphicsResources(window);
    this->GradientTableValues.clear();
    this->PreIntegratedTexture->ReleaseGraphicsResources(window);
    this->PreIntegratedBuild = -1;
    this->PreIntegratedResident = nullptr;
    this->DepthFBO->ReleaseGraphicsResources(window);
    this->ChordTexture->ReleaseGraphicsResources(window);
    this->ChordFBO->ReleaseGraphicsResources(window);
    this->AccumulationTexture->ReleaseGraphicsResources(window);
    this->AccumulationFBO->ReleaseGraphicsResources(window);
    this->AccumulationTexture2->ReleaseGraphicsResources(window);
    this->AccumulationFBO2->ReleaseGraphicsResources(window);
    this->ResultTexture->ReleaseGraphicsResources(window);
    this->TerminationDepth->ReleaseGraphicsResources(window);
    this->TerminationFBO->ReleaseGraphicsResources(window);
    this->ResultFBO->ReleaseGraphicsResources(window);
    this->PositionVBO->ReleaseGraphicsResources();
    this->BoxCoordVBO->ReleaseGraphicsResources();
    this->PlanesVBO->ReleaseGraphicsResources();
    this->RegionLowVBO->ReleaseGraphicsResources();
    this->RegionHighVBO->ReleaseGraphicsResources();
    this->VAO->ReleaseGraphicsResources();
    for (auto* quad : { &this->Chords, &this->Resolve, &this->Terminate, &this->Peel })
    {
      if (*quad)
      {
        (*quad)->ReleaseGraphicsResources(window);
        quad->reset();
      }
    }
    if (this->TimerQuery)
    {
      glDeleteQueries(1, &this->TimerQuery);
      this->TimerQuery = 0;
    }
    if (this->SamplesQuery)
    {
      glDeleteQueries(1, &this->SamplesQuery);
      this->SamplesQuery = 0;
    }
    if (this->OcclusionQuery)
    {
      glDeleteQueries(1, &this->OcclusionQuery);
      this->OcclusionQuery = 0;
    }
    this->OccluderVBO->ReleaseGraphicsResources();
    this->OccluderVAO->ReleaseGraphicsResources();
    for (int i = 0; i < 2; ++i)
    {
      this->RegionLayers[i]->ReleaseGraphicsResources(window);
      this->RegionDepth[i]->ReleaseGraphicsResources(window);
    }
    this->RegionFBO->ReleaseGraphicsResources(window);
    this->RegionVBO->ReleaseGraphicsResources();
    this->RegionVAO->ReleaseGraphicsResources();
    this->RegionUploadedBuild = -1;
    for (MultiSlot& slot : this->Multi)
    {
      slot.Texture->ReleaseGraphicsResources(window);
      slot.Chord->ReleaseGraphicsResources(window);
      slot.Array = nullptr;
      slot.TableBuild = -1;
    }
    this->MultiChordFBO->ReleaseGraphicsResources(window);
    for (int i = 0; i < 2; ++i)
    {
      this->SegmentTextures[i]->ReleaseGraphicsResources(window);
      this->SegmentFBOs[i]->ReleaseGraphicsResources(window);
    }
    if (this->RegionQuery)
    {
      glDeleteQueries(1, &this->RegionQuery);
      this->RegionQuery = 0;
    }
    this->LastSliceProgram = nullptr;
    this->UploadedArray = nullptr;
    for (auto& table : this->Tables)
    {
      table = TableState();
    }
    this->Context = nullptr;
  }

  // A float RGBA texture of the viewport's size (kept while the size holds).
  static bool AllocateTarget(vtkOpenGLRenderWindow* win, vtkTextureObject* tex, int w, int h)
  {
    if (tex->GetContext() != win || static_cast<int>(tex->GetWidth()) != w ||
      static_cast<int>(tex->GetHeight()) != h || !tex->GetHandle())
    {
      tex->SetContext(win);
      tex->SetInternalFormat(GL_RGBA32F);
      tex->SetFormat(GL_RGBA);
      tex->SetDataType(GL_FLOAT);
      tex->SetMinificationFilter(vtkTextureObject::Nearest);
      tex->SetMagnificationFilter(vtkTextureObject::Nearest);
      tex->SetWrapS(vtkTextureObject::ClampToEdge);
      tex->SetWrapT(vtkTextureObject::ClampToEdge);
      return tex->Allocate2D(w, h, 4, VTK_FLOAT);
    }
    return true;
  }

  // A float RGBA target of the viewport's size, cleared by the caller.
  static bool EnsureTarget(vtkOpenGLRenderWindow* win, vtkTextureObject* tex,
    vtkOpenGLFramebufferObject* fbo, int w, int h)
  {
    if (!AllocateTarget(win, tex, w, h))
    {
      return false;
    }
    fbo->SetContext(win);
    fbo->Bind(GL_FRAMEBUFFER);
    fbo->AddColorAttachment(0, tex);
    fbo->ActivateDrawBuffer(0);
    return fbo->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
  }
};

// What PrepareFrame() and BuildSlices() or BuildStacks() hand to the passes.
struct vtkTextureSliceVolumeMapper::SliceFrame
{
  vtkNew<vtkMatrix4x4> IndexToWorld; // index -> world: the image's geometry and the prop matrix
  vtkNew<vtkMatrix4x4> PropMatrix;   // data -> world: the vtkVolume's matrix
  double Spacing = 1.0;              // view-aligned: world distance between slices
  double Box[6];                     // the volume in index coordinates (the point extent)
  double SlicingBox[6];              // view-aligned: the volume grown by one spacing
  double Crop[6];                    // the kept box (cropping) in index coordinates
  bool Cropped = false;              // Crop is smaller than Box (cropping, a region's bounds)
  bool Region = false;               // a region of interest is drawn
  double Inverse[3][3];              // world directions -> index directions
  double Centre[3];                  // the volume centre (world): the model origin
  int NumberOfPlanes = 0;            // clipping planes
  // One pass per stack drawn (axis-aligned: the major axis's, and the second one's near a
  // switch, mixed with weight SecondWeight), or the one pass of the view-aligned slices.
  struct Pass
  {
    int Axis = -1;                  // the stack (axis-aligned) or -1 (view-aligned)
    double Normal[3] = { 0, 0, 1 }; // unit normal of the slices
    double Spacing = 1.0;           // world distance between slices
    int Slices = 0;
    std::vector<float> Positions;  // triangle vertices relative to the centre
    std::vector<float> BoxCoords;  // their positions in the slicing box (view-aligned) or the
                                   // box, in-plane axes first (axis-aligned)
    std::vector<float> Planes;     // axis-aligned: each quad's planes p0, p1 and weight
    std::vector<float> RegionLow;  // view-aligned: each vertex's region in box coordinates
    std::vector<float> RegionHigh; // (a sample counts where low <= p < high)
    struct Draw                    // view-aligned: consecutive vertices of one brick
    {
      int Brick = 0;
      vtkIdType First = 0;
      vtkIdType Count = 0;
    };
    std::vector<Draw> Draws;
    bool UseRegions = false;       // view-aligned: several regions or bricks (the membership test)
    float QuadRange[2] = { 0, 0 }; // axis-aligned: offsets of the first and last quad
  };
  Pass Passes[2];
  int NumberOfPasses = 0;
  bool FrontToBack = false; // view-aligned composite: front to back, with early termination
  double SecondWeight = 0.0;
};

//------------------------------------------------------------------------------
vtkTextureSliceVolumeMapper::vtkTextureSliceVolumeMapper()
  : Internal(new Internals)
{
  // Port 0 is the volume; ports 1..3 the further volumes of a vtkMultiVolume (VTK's convention,
  // as vtkGPUVolumeRayCastMapper's).
  this->SetNumberOfInputPorts(Internals::MaxVolumes);
}

void vtkTextureSliceVolumeMapper::SetInputData(int port, vtkImageData* image)
{
  this->SetInputDataObject(port, image);
}

int vtkTextureSliceVolumeMapper::FillInputPortInformation(int port, vtkInformation* info)
{
  const int ok = this->Superclass::FillInputPortInformation(port, info);
  if (port > 0)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return ok;
}

//------------------------------------------------------------------------------
vtkTextureSliceVolumeMapper::~vtkTextureSliceVolumeMapper()
{
  if (this->Internal->Context)
  {
    this->ReleaseGraphicsResources(this->Internal->Context);
  }
}

//------------------------------------------------------------------------------
vtkTextureSliceRenderStatistics* vtkTextureSliceVolumeMapper::GetLastRenderStatistics()
{
  return this->Internal->Statistics;
}

//------------------------------------------------------------------------------
void vtkTextureSliceVolumeMapper::SetRegionOfInterest(vtkDataSet* region)
{
  if (this->Internal->Region != region)
  {
    this->Internal->Region = region;
    this->Modified();
  }
}

vtkDataSet* vtkTextureSliceVolumeMapper::GetRegionOfInterest()
{
  return this->Internal->Region;
}

vtkMTimeType vtkTextureSliceVolumeMapper::GetMTime()
{
  const vtkMTimeType own = this->Superclass::GetMTime();
  vtkDataSet* region = this->Internal->Region;
  return region ? std::max(own, region->GetMTime()) : own;
}

vtkImageData* vtkTextureSliceVolumeMapper::GetFloatResult()
{
  return this->Internal->FloatResult;
}

//------------------------------------------------------------------------------
vtkImageData* vtkTextureSliceVolumeMapper::GetDepthResult()
{
  return this->Internal->DepthResult;
}

//------------------------------------------------------------------------------
void vtkTextureSliceVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Internal->Context)
  {
    this->Internal->Context->MakeCurrent();
  }
  this->Internal->Release(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

//------------------------------------------------------------------------------
// The view-aligned mode's volume in main memory: the encoders' texels (made only when the data
// changed), its layout in bricks and blocks (one brick when the volume fits GL's 3D texture size
// and MaxMemoryInBytes; otherwise bricks of at most an eighth of the budget, so that several stay
// resident) and the blocks' scalar ranges. Bricks are uploaded later, when a frame draws them.
bool vtkTextureSliceVolumeMapper::PrepareBricks(vtkOpenGLRenderWindow* win, vtkDataArray* scalars,
  bool cellData, const int texDims[3], bool stacks)
{
  Internals& in = *this->Internal;
  const int components = scalars->GetNumberOfComponents();
  // The largest brick edge: a 3D texture's, or (stacks) a 2D array's size and layer count.
  int limit = vtkTextureObject::GetMaximumTextureSize3D(win);
  if (stacks)
  {
    GLint size = 0, layers = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &size);
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &layers);
    limit = std::min(size, layers);
  }
  bool newData = false;
  if (in.UploadedArray != scalars || in.UploadedArrayMTime != scalars->GetMTime() ||
    in.CellData != cellData || !std::equal(texDims, texDims + 3, in.TextureDims) ||
    components != in.UploadedComponents)
  {
    in.StackTexelsReady = false; // the encoders now hold this array's texels
    in.UploadedArray = nullptr;
    for (int i = 0; i < components; ++i)
    {
      if (!in.Encoders[i]->Encode(scalars, i))
      {
        vtkErrorMacro("The scalars cannot be uploaded: " << in.TakeHelperError());
        return false;
      }
    }
    in.UploadedArray = scalars;
    in.UploadedArrayMTime = scalars->GetMTime();
    in.UploadedComponents = components;
    in.CellData = cellData;
    std::copy(texDims, texDims + 3, in.TextureDims);
    newData = true;
  }
  if (newData || in.LayoutBudget != this->MaxMemoryInBytes || in.LayoutTextureLimit != limit)
  {
    const long long texelBytes =
      static_cast<long long>(components) * in.Encoders[0]->GetBytesPerTexel();
    const long long budget = this->MaxMemoryInBytes;
    int points[3], brick[3];
    long long whole = texelBytes;
    bool fits = true;
    for (int a = 0; a < 3; ++a)
    {
      points[a] = cellData ? texDims[a] + 1 : texDims[a];
      brick[a] = std::max(1, points[a] - 1);
      whole *= texDims[a];
      fits = fits && texDims[a] <= limit;
    }
    // Blocks: 8 index units, doubled until there are at most 4096 of them (the regions' slice
    // geometry is built on the CPU each frame).
    int block = 8;
    auto blocks = [&](int a) { return std::max(1LL, (points[a] + block - 2LL) / block); };
    while (blocks(0) * blocks(1) * blocks(2) > 4096)
    {
      block *= 2;
    }
    if (!fits || whole > budget)
    {
      // Halve the longest brick edge (in whole blocks) until a brick with its ghost texels takes
      // at most an eighth of the budget and fits the texture size.
      // Ghost texels: the support's one plus three on each side (isosurfaces need three).
      auto brickTexels = [&](int a) { return static_cast<long long>(brick[a]) + 7; };
      auto brickBytes = [&]()
      { return brickTexels(0) * brickTexels(1) * brickTexels(2) * texelBytes; };
      while (brickBytes() > budget / 8 || brickTexels(0) > limit || brickTexels(1) > limit ||
        brickTexels(2) > limit)
      {
        int a = 0;
        for (int c = 1; c < 3; ++c)
        {
          a = brick[c] > brick[a] ? c : a;
        }
        if (brick[a] <= block)
        {
          break; // the smallest brick: it must fit the budget itself (below)
        }
        brick[a] = std::max(block, ((brick[a] + 1) / 2 + block - 1) / block * block);
      }
      if (brickBytes() > budget)
      {
        vtkErrorMacro("MaxMemoryInBytes " << budget << " cannot hold even one brick of " << block
                                          << "^3 voxels (" << brickBytes()
                                          << " bytes with its ghost texels): raise it");
        return false;
      }
    }
    if (!in.Layout->Configure(points, cellData, block, brick) ||
      !in.Layout->ComputeRanges(scalars, 0))
    {
      vtkErrorMacro("The volume cannot be split into bricks: " << in.TakeHelperError());
      return false;
    }
    in.LayoutBudget = budget;
    in.LayoutTextureLimit = limit;
    in.ClassifiedFor.clear();
    ++in.LayoutGeneration;
  }
  vtkScalarTextureEncoder* encoders[4] = { in.Encoders[0], in.Encoders[1], in.Encoders[2],
    in.Encoders[3] };
  in.BrickCache->SetSource(encoders, components, texDims, in.LayoutGeneration);
  in.BrickCache->SetBudget(this->MaxMemoryInBytes);
  return true;
}

//------------------------------------------------------------------------------
// Which blocks the frame must draw, from their scalar ranges and what the blend mode makes of
// them: composite, a block whose range meets a nonzero opacity in the table (entries around the
// range's ends included: the table is interpolated); maximum intensity, a block whose maximum
// reaches the lowest scalar of nonzero opacity (a ray's maximum below it is transparent either
// way); minimum intensity alike from above; isosurfaces, a block whose range holds an iso value.
// Additive and average intensity (every pixel the volume covers is opaque in them, drawn or
// not) and multi-component data are not classified: every block is drawn. Re-classified only when
// the table, the blend mode or the iso values change.
void vtkTextureSliceVolumeMapper::ClassifyBlocks(int shaderBlend, const double* isoValues,
  int numberOfIsoValues, int components, bool preIntegration)
{
  Internals& in = *this->Internal;
  vtkTransferFunctionAdaptor* adaptor = in.Adaptors[0];
  std::vector<double> key = { static_cast<double>(shaderBlend), static_cast<double>(components),
    static_cast<double>(adaptor->GetBuildCount()), static_cast<double>(in.LayoutGeneration),
    this->EmptySpaceSkipping ? 1.0 : 0.0, preIntegration ? 1.0 : 0.0 };
  key.insert(key.end(), isoValues, isoValues + numberOfIsoValues);
  if (key == in.ClassifiedFor)
  {
    return;
  }
  in.ClassifiedFor = key;
  // A pre-integrated slab integrates the field between its two ends, half a slice either side
  // of its sample: its block's range does not bound it (not classified yet: every block drawn).
  if (!this->EmptySpaceSkipping || components > 1 || shaderBlend == SB_AVERAGE ||
    shaderBlend == SB_ADDITIVE || preIntegration)
  {
    in.Layout->ClassifyAllVisible();
    return;
  }
  if (shaderBlend == SB_ISOSURFACE)
  {
    // The encoder may round the data (to float): a margin of a millionth of the range.
    const double* range = in.Encoders[0]->GetFiniteRange();
    const double margin = 1e-6 * std::max(std::abs(range[0]), std::abs(range[1]));
    in.Layout->Classify(
      [&](double lo, double hi)
      {
        for (int i = 0; i < numberOfIsoValues; ++i)
        {
          if (isoValues[i] >= lo - margin && isoValues[i] <= hi + margin)
          {
            return true;
          }
        }
        return false;
      });
    return;
  }
  // Table entries with nonzero opacity, counted up to each entry.
  const int n = adaptor->GetTableSize();
  const float* table = adaptor->GetTable();
  std::vector<int> opaque(static_cast<size_t>(n) + 1, 0);
  int firstOpaque = n, lastOpaque = -1;
  for (int i = 0; i < n; ++i)
  {
    const bool o = table[4 * i + 3] > 0.0f;
    opaque[i + 1] = opaque[i] + (o ? 1 : 0);
    firstOpaque = o ? std::min(firstOpaque, i) : firstOpaque;
    lastOpaque = o ? i : lastOpaque;
  }
  double tScale, tShift;
  adaptor->GetTextureCoordinateTransform(tScale, tShift);
  // The entries a value's lookup can touch: the two nearest texel centres, and one more each
  // side for rounding.
  auto entry = [&](double v, bool upper)
  {
    const double x = (v * tScale + tShift) * n - 0.5;
    const double e = upper ? std::ceil(x) + 1.0 : std::floor(x) - 1.0;
    return static_cast<int>(std::max(0.0, std::min(n - 1.0, std::isfinite(e) ? e : 0.0)));
  };
  const bool ascending = tScale >= 0.0;
  in.Layout->Classify(
    [&](double lo, double hi)
    {
      int a = entry(ascending ? lo : hi, false), b = entry(ascending ? hi : lo, true);
      if (shaderBlend == SB_MIP)
      {
        return ascending ? b >= firstOpaque : a <= lastOpaque;
      }
      if (shaderBlend == SB_MINIP)
      {
        return ascending ? a <= lastOpaque : b >= firstOpaque;
      }
      return opaque[b + 1] - opaque[a] > 0;
    });
}

//------------------------------------------------------------------------------
// The transfer-function tables, one per component that is looked up (see ComponentModes):
// opacity for the unit distance (exponent 1; the shader corrects it per pixel for the real
// segment length). A rebuilt table that came out the same as the one on the GPU (a property
// change that does not touch the functions, such as the interpolation) is not uploaded again.
bool vtkTextureSliceVolumeMapper::UploadTables(
  vtkOpenGLRenderWindow* win, vtkVolumeProperty* property, int components, int mode)
{
  Internals& in = *this->Internal;
  const double unit0 = property->GetScalarOpacityUnitDistance(0);
  bool used[4] = { false, false, false, false };
  if (mode == COMPONENTS_DEPENDENT_TWO)
  {
    // Colour of component 0 (opaque, so the table holds the colour itself), opacity of 1.
    in.Adaptors[0]->SetFunctions(property->GetRGBTransferFunction(0), nullptr);
    in.Adaptors[0]->SetUnitDistance(1.0);
    in.Adaptors[0]->SetSampleDistance(1.0);
    in.Adaptors[1]->SetFunctions(nullptr, property->GetScalarOpacity(0));
    in.Adaptors[1]->SetUnitDistance(unit0);
    in.Adaptors[1]->SetSampleDistance(unit0);
    used[0] = used[1] = true;
  }
  else if (mode == COMPONENTS_DEPENDENT_RGBA)
  {
    // Colour straight from components 0..2; opacity of component 3.
    in.Adaptors[3]->SetFunctions(nullptr, property->GetScalarOpacity(0));
    in.Adaptors[3]->SetUnitDistance(unit0);
    in.Adaptors[3]->SetSampleDistance(unit0);
    used[3] = true;
  }
  else
  {
    for (int i = 0; i < components; ++i)
    {
      in.Adaptors[i]->SetVolumeProperty(property, i);
      in.Adaptors[i]->SetSampleDistance(property->GetScalarOpacityUnitDistance(i));
      used[i] = true;
    }
  }
  vtkIdType bytes = 0;
  for (int i = 0; i < 4; ++i)
  {
    if (!used[i])
    {
      continue;
    }
    vtkTransferFunctionAdaptor* adaptor = in.Adaptors[i];
    Internals::TableState& table = in.Tables[i];
    if (!adaptor->Update())
    {
      vtkErrorMacro("The transfer function of component "
        << i << " cannot be tabulated: " << in.TakeHelperError());
      return false;
    }
    const size_t tableFloats = static_cast<size_t>(adaptor->GetTableSize()) * 4;
    const bool changed = table.Build != adaptor->GetBuildCount() &&
      (table.Values.size() != tableFloats || table.Interpolate != adaptor->GetInterpolate() ||
        !std::equal(table.Values.begin(), table.Values.end(), adaptor->GetTable()));
    table.Build = adaptor->GetBuildCount();
    vtkTextureObject* tex = in.TableTextures[i];
    if (changed || !tex->GetHandle() || tex->GetContext() != win)
    {
      tex->ReleaseGraphicsResources(win);
      tex->SetContext(win);
      tex->SetInternalFormat(GL_RGBA32F);
      tex->SetWrapS(vtkTextureObject::ClampToEdge);
      const int filter =
        adaptor->GetInterpolate() ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
      tex->SetMinificationFilter(filter);
      tex->SetMagnificationFilter(filter);
      if (!tex->Create1DFromRaw(
            adaptor->GetTableSize(), 4, VTK_FLOAT, const_cast<float*>(adaptor->GetTable())))
      {
        vtkErrorMacro("Uploading the transfer-function table of component " << i << " failed");
        table = Internals::TableState();
        return false;
      }
      table.Values.assign(adaptor->GetTable(), adaptor->GetTable() + tableFloats);
      table.Interpolate = adaptor->GetInterpolate();
      bytes += static_cast<vtkIdType>(tableFloats * sizeof(float));
    }
  }
  in.Statistics->SetTransferFunctionBytesUploaded(bytes);
  return true;
}

//------------------------------------------------------------------------------
// The opaque pass's depth into a texture. It always exists (the shaders' depth sampler must
// never share a unit with the volume sampler), and is filled by a copy, or by a blit where the
// framebuffer is multisampled. Returns whether it holds the scene's depth.
bool vtkTextureSliceVolumeMapper::CaptureSceneDepth(
  vtkOpenGLRenderWindow* win, int width, int height, int originX, int originY, bool allocateOnly)
{
  Internals& in = *this->Internal;
  vtkOpenGLState* state = win->GetState();
  bool useDepth = false;
  vtkTextureObject* depth = in.DepthTexture;
  GLint drawFBO = 0, samples = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &drawFBO);
  glGetIntegerv(GL_SAMPLES, &samples);
  // A blit (the multisampled case) needs the source's depth format exactly: read it off the
  // framebuffer's depth attachment. A copy converts, so float depth serves otherwise.
  int format = vtkTextureObject::Float32; // a depth format, or -1: 24-bit depth + 8 stencil
  if (samples > 1)
  {
    GLint depthBits = 0, stencilBits = 0, componentType = GL_FLOAT;
    glGetFramebufferAttachmentParameteriv(
      GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &depthBits);
    glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
      GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE, &stencilBits);
    glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
      GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &componentType);
    format = stencilBits > 0      ? -1
      : componentType == GL_FLOAT ? vtkTextureObject::Float32
      : depthBits <= 16           ? vtkTextureObject::Fixed16
      : depthBits <= 24           ? vtkTextureObject::Fixed24
                                  : vtkTextureObject::Fixed32;
  }
  if (depth->GetContext() != win || static_cast<int>(depth->GetWidth()) != width ||
    static_cast<int>(depth->GetHeight()) != height || !depth->GetHandle() ||
    format != in.DepthFormat)
  {
    depth->ReleaseGraphicsResources(win);
    depth->SetContext(win);
    if (format < 0)
    {
      depth->AllocateDepthStencil(width, height);
    }
    else
    {
      depth->AllocateDepth(width, height, format);
    }
    depth->SetMinificationFilter(vtkTextureObject::Nearest);
    depth->SetMagnificationFilter(vtkTextureObject::Nearest);
    in.DepthFormat = format;
  }
  if (allocateOnly)
  {
    return false; // the texture exists for the samplers; it holds no depth
  }
  while (glGetError() != GL_NO_ERROR)
  {
  }
  state->PushFramebufferBindings();
  if (samples <= 1)
  {
    state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, drawFBO);
    depth->CopyFromFrameBuffer(originX, originY, 0, 0, width, height);
  }
  else
  {
    in.DepthFBO->SetContext(win);
    in.DepthFBO->Bind(GL_DRAW_FRAMEBUFFER);
    in.DepthFBO->AddDepthAttachment(depth); // a depth-stencil texture's depth, too
    state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, drawFBO);
    glBlitFramebuffer(originX, originY, originX + width, originY + height, 0, 0, width, height,
      GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  }
  useDepth = glGetError() == GL_NO_ERROR;
  state->PopFramebufferBindings();
  if (!useDepth && !in.WarnedDepth)
  {
    in.WarnedDepth = true;
    vtkWarningMacro("The framebuffer's depth could not be read: opaque geometry will not hide "
                    "the volume");
  }
  return useDepth;
}

//------------------------------------------------------------------------------
// The resolve pass: the accumulation target to premultiplied RGBA, written to the float result
// target (when kept) and read back, then blended once into VTK's framebuffer. Called with the
// mapper's own framebuffer bindings pushed over VTK's: it pops them to reach VTK's framebuffer
// and pushes again, so the caller's final pop stays balanced.
bool vtkTextureSliceVolumeMapper::Resolve(vtkOpenGLRenderWindow* win, int shaderBlend, int table,
  const float valueToTable[2], double secondWeight, int width, int height, int originX, int originY,
  vtkTextureObject* intoTexture, vtkOpenGLFramebufferObject* intoFBO)
{
  Internals& in = *this->Internal;
  vtkOpenGLState* state = win->GetState();
  vtkShaderProgram* resolve = ReadyQuad(in.Resolve, win, vtkTextureSliceResolveFS);
  const bool ok = resolve != nullptr;
  // The float result target is made before any texture is activated: allocating a texture
  // binds it on the active unit.
  // Into a target of the caller's (a depth-peeling segment): resolved there only.
  const bool into = intoTexture != nullptr;
  const bool keep = ok && (into || this->KeepFloatResult) &&
    (into ? Internals::EnsureTarget(win, intoTexture, intoFBO, width, height)
          : Internals::EnsureTarget(win, in.ResultTexture, in.ResultFBO, width, height));
  if (ok)
  {
    in.AccumulationTexture->Activate();
    vtkTextureObject* second = secondWeight > 0.0 ? in.AccumulationTexture2.GetPointer()
                                                  : in.AccumulationTexture.GetPointer();
    if (secondWeight > 0.0)
    {
      second->Activate();
    }
    in.TableTextures[table]->Activate();
    resolve->SetUniformi("accumulation", in.AccumulationTexture->GetTextureUnit());
    resolve->SetUniformi("accumulation2", second->GetTextureUnit());
    resolve->SetUniformf("secondWeight", static_cast<float>(secondWeight));
    resolve->SetUniformi("transferFunction", in.TableTextures[table]->GetTextureUnit());
    resolve->SetUniformi("blendMode", shaderBlend);
    resolve->SetUniform2f("valueToTable", valueToTable);
    state->vtkglBlendEquation(GL_FUNC_ADD);
    if (keep)
    {
      state->vtkglViewport(0, 0, width, height);
      state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
      state->vtkglClear(GL_COLOR_BUFFER_BIT);
      state->vtkglDisable(GL_BLEND);
      in.Resolve->Render();
    }
    if (keep && !into)
    {
      vtkNew<vtkFloatArray> pixels;
      pixels->SetName("RGBA");
      pixels->SetNumberOfComponents(4);
      pixels->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
      in.ResultFBO->ActivateReadBuffer(0);
      glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, pixels->GetPointer(0));
      in.FloatResult->SetDimensions(width, height, 1);
      in.FloatResult->GetPointData()->SetScalars(pixels);
    }
    if (!into)
    {
      state->PopFramebufferBindings();
      state->PushFramebufferBindings(); // balanced by the pop below
      state->vtkglViewport(originX, originY, width, height);
      state->vtkglEnable(GL_BLEND);
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      state->vtkglDisable(GL_DEPTH_TEST);
      in.Resolve->Render();
    }
    in.TableTextures[table]->Deactivate();
    if (secondWeight > 0.0)
    {
      second->Deactivate();
    }
    in.AccumulationTexture->Deactivate();
  }
  return ok;
}

//------------------------------------------------------------------------------
// What both modes share: the index-to-world matrix, the box in index coordinates, the inverse
// directions, the kept (cropped) box and the model origin. Returns false for a point-data volume
// one sample thick (it encloses nothing, as for VTK's ray casters).
bool vtkTextureSliceVolumeMapper::PrepareFrame(
  vtkVolume* vol, vtkImageData* input, const int dims[3], SliceFrame& f)
{
  vtkMatrix4x4* indexToWorld = f.IndexToWorld;
  vtkMatrix4x4::Multiply4x4(vol->GetMatrix(), input->GetIndexToPhysicalMatrix(), indexToWorld);
  f.PropMatrix->DeepCopy(vol->GetMatrix());
  int extent[6];
  input->GetExtent(extent);
  double minEdge = std::numeric_limits<double>::max();
  for (int a = 0; a < 3; ++a)
  {
    if (dims[a] > 1)
    {
      minEdge = std::min(minEdge, ColumnNorm(indexToWorld, a));
    }
  }
  if (minEdge == std::numeric_limits<double>::max())
  {
    minEdge = ColumnNorm(indexToWorld, 0);
  }
  const double slicesPerVoxel = this->Internal->StillSlicesPerVoxel * this->Internal->Reduction;
  f.Spacing = minEdge / slicesPerVoxel;
  double* box = f.Box;
  for (int i = 0; i < 6; ++i)
  {
    box[i] = static_cast<double>(extent[i]);
  }
  if (box[0] == box[1] || box[2] == box[3] || box[4] == box[5])
  {
    return false;
  }
  // World directions to index coordinates: the inverse of index-to-world's linear part.
  double linear[3][3];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      linear[r][c] = indexToWorld->GetElement(r, c);
    }
  }
  vtkMath::Invert3x3(linear, f.Inverse);
  f.NumberOfPlanes = this->ClippingPlanes ? this->ClippingPlanes->GetNumberOfItems() : 0;
  double* crop = f.Crop;
  std::copy(box, box + 6, crop);
  if (this->Cropping)
  {
    // VTK's cropping planes are in the data's physical coordinates: take them to index space
    // (exact for axis-aligned direction matrices, the bounding sub-box otherwise).
    const double* p = this->CroppingRegionPlanes;
    double lo[3] = { p[0], p[2], p[4] }, hi[3] = { p[1], p[3], p[5] };
    double ilo[3], ihi[3];
    input->TransformPhysicalPointToContinuousIndex(lo, ilo);
    input->TransformPhysicalPointToContinuousIndex(hi, ihi);
    for (int a = 0; a < 3; ++a)
    {
      crop[2 * a] = std::max(box[2 * a], std::min(ilo[a], ihi[a]));
      crop[2 * a + 1] = std::min(box[2 * a + 1], std::max(ilo[a], ihi[a]));
    }
  }
  f.Cropped = this->Cropping != 0;
  f.Region = this->Internal->Region != nullptr;
  if (f.Region)
  {
    // Only the region's bounds are sliced (its corners in index space; the shaders clamp every
    // slab to the region itself). A region beside the volume draws nothing.
    const double* b = this->Internal->RegionSurface->GetBounds();
    double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
    double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
    for (int corner = 0; corner < 8; ++corner)
    {
      double p[3] = { b[corner & 1 ? 1 : 0], b[corner & 2 ? 3 : 2], b[corner & 4 ? 5 : 4] }, ip[3];
      input->TransformPhysicalPointToContinuousIndex(p, ip);
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], ip[a]);
        hi[a] = std::max(hi[a], ip[a]);
      }
    }
    for (int a = 0; a < 3; ++a)
    {
      crop[2 * a] = std::max(crop[2 * a], lo[a]);
      crop[2 * a + 1] = std::min(crop[2 * a + 1], hi[a]);
      if (!(crop[2 * a] < crop[2 * a + 1]))
      {
        return false;
      }
    }
    f.Cropped = true;
  }
  // Vertices relative to the box centre keep float precision far from the world origin; the
  // shift goes into the matrix (in double).
  const double mid[4] = { 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.5 * (box[4] + box[5]),
    1.0 };
  double c4[4];
  indexToWorld->MultiplyPoint(mid, c4);
  std::copy(c4, c4 + 3, f.Centre);
  return true;
}

//------------------------------------------------------------------------------
// The view-aligned slice polygons of this render, on the world lattice: for every region of
// visible blocks (vtkVolumeBrickLayout, back to front), in view and inside the cropping box, its
// slices cut from the region grown by one slice spacing (clipping planes and cropping grown
// alike: the shaders cut exactly). A fragment's slab counts only where its sample lies in the
// fragment's region (each vertex carries it), so the slabs still tile every ray exactly once,
// drawn by the region that holds the sample; a sample in a hidden block has zero opacity, so the
// image is the one the whole volume gives.
int vtkTextureSliceVolumeMapper::BuildSlices(vtkRenderer* ren, SliceFrame& f)
{
  Internals& in = *this->Internal;
  vtkTextureSliceRenderStatistics* stats = in.Statistics;
  const double spacingWC = f.Spacing;
  const double* box = f.Box;
  // The slicing box is the volume grown by one slice spacing on every side (in index units,
  // the spacing times the length of the inverse's row): every slab that reaches into a
  // pixel's chord then has a fragment there, and the shader clamps the slabs to the chord.
  double grow[3];
  for (int a = 0; a < 3; ++a)
  {
    grow[a] = spacingWC * vtkMath::Norm(f.Inverse[a]);
  }
  double* slicingBox = f.SlicingBox;
  for (int a = 0; a < 3; ++a)
  {
    slicingBox[2 * a] = box[2 * a] - grow[a];
    slicingBox[2 * a + 1] = box[2 * a + 1] + grow[a];
  }
  stats->SetSliceSpacing(spacingWC);
  vtkCamera* camera = ren->GetActiveCamera();
  const bool parallel = camera->GetParallelProjection() != 0;
  double eyeIndex[3];
  EyeInIndex(camera, f.IndexToWorld, f.Inverse, box, eyeIndex);
  std::vector<vtkVolumeBrickLayout::Region> regions;
  in.Layout->GetOrderedRegions(parallel, eyeIndex, regions);
  // A brick whose regions fill most of their bounding box draws the box as one region instead:
  // the few hidden blocks inside cost less than the margins of many regions (their samples have
  // zero opacity, so the image is the same).
  {
    std::vector<vtkVolumeBrickLayout::Region> merged;
    for (size_t first = 0; first < regions.size();)
    {
      size_t last = first;
      vtkVolumeBrickLayout::Region hull = regions[first];
      double filled = 0.0;
      while (last < regions.size() && regions[last].Brick == regions[first].Brick)
      {
        const vtkVolumeBrickLayout::Box& b = regions[last].Bounds;
        filled += double(b.Hi[0] - b.Lo[0]) * (b.Hi[1] - b.Lo[1]) * (b.Hi[2] - b.Lo[2]);
        for (int a = 0; a < 3; ++a)
        {
          hull.Bounds.Lo[a] = std::min(hull.Bounds.Lo[a], b.Lo[a]);
          hull.Bounds.Hi[a] = std::max(hull.Bounds.Hi[a], b.Hi[a]);
        }
        ++last;
      }
      const vtkVolumeBrickLayout::Box& b = hull.Bounds;
      const double volume = double(b.Hi[0] - b.Lo[0]) * (b.Hi[1] - b.Lo[1]) * (b.Hi[2] - b.Lo[2]);
      if (last - first > 1 && filled > 0.75 * volume)
      {
        merged.push_back(hull);
      }
      else
      {
        merged.insert(merged.end(), regions.begin() + first, regions.begin() + last);
      }
      first = last;
    }
    regions.swap(merged);
  }
  // The view frustum (planes facing inwards) culls whole regions.
  double frustum[24];
  camera->GetFrustumPlanes(ren->GetTiledAspectRatio(), frustum);
  vtkViewAlignedSliceGeometry* geometry = in.Geometry;
  geometry->SetBoxToWorldMatrix(f.IndexToWorld);
  geometry->SetCamera(camera);
  geometry->SetSliceSpacing(spacingWC);
  in.GrowPlanes(this->ClippingPlanes, f.NumberOfPlanes, spacingWC);
  geometry->SetClippingPlanes(f.NumberOfPlanes > 0 ? in.GrownPlanes.GetPointer() : nullptr);
  geometry->SetCropping(f.Cropped);
  const double* crop = f.Crop;
  if (f.Cropped)
  {
    const double grownCrop[6] = { crop[0] - grow[0], crop[1] + grow[0], crop[2] - grow[1],
      crop[3] + grow[1], crop[4] - grow[2], crop[5] + grow[2] };
    geometry->SetCroppingBox(grownCrop);
  }
  SliceFrame::Pass& pass = f.Passes[0];
  pass = SliceFrame::Pass();
  pass.Axis = -1;
  pass.Spacing = spacingWC;
  f.NumberOfPasses = 0;
  std::vector<float> positions, boxCoords;
  int regionsDrawn = 0, bricksDrawn = 0;
  std::vector<char> brickDrawn(static_cast<size_t>(in.Layout->GetNumberOfBricks()), 0);
  if (f.FrontToBack)
  {
    std::reverse(regions.begin(), regions.end());
  }
  for (const vtkVolumeBrickLayout::Region& region : regions)
  {
    double lo[3], hi[3];
    bool empty = false;
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = box[2 * a] + region.Bounds.Lo[a];
      hi[a] = box[2 * a] + region.Bounds.Hi[a];
      empty = empty || std::min(hi[a], crop[2 * a + 1]) < std::max(lo[a], crop[2 * a]);
    }
    // Outside the frustum: all eight corners (world) behind one of its planes.
    double corners[8][4];
    for (int corner = 0; corner < 8 && !empty; ++corner)
    {
      const double p[4] = { corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1],
        corner & 4 ? hi[2] : lo[2], 1.0 };
      f.IndexToWorld->MultiplyPoint(p, corners[corner]);
    }
    for (int plane = 0; plane < 6 && !empty; ++plane)
    {
      const double* e = frustum + 4 * plane;
      bool outside = true;
      for (int corner = 0; corner < 8 && outside; ++corner)
      {
        const double* w = corners[corner];
        // The region's corner grown by a slice spacing still counts (its slabs reach out).
        outside = e[0] * w[0] + e[1] * w[1] + e[2] * w[2] + e[3] <
          -spacingWC * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
      }
      empty = outside;
    }
    if (empty)
    {
      continue;
    }
    const double regionBox[6] = { lo[0] - grow[0], hi[0] + grow[0], lo[1] - grow[1],
      hi[1] + grow[1], lo[2] - grow[2], hi[2] + grow[2] };
    geometry->SetBoxBounds(regionBox);
    if (!geometry->Update())
    {
      vtkErrorMacro("The slice geometry could not be built: " << in.TakeHelperError());
      return SLICES_FAILED;
    }
    if (geometry->GetNumberOfTriangles() == 0)
    {
      continue;
    }
    geometry->GetSliceNormal(pass.Normal);
    geometry->ExpandTriangles(positions, boxCoords, f.Centre);
    // Region box coordinates -> the slicing box's; the region for the membership test.
    const size_t vertices = positions.size() / 3;
    float low[3], high[3];
    const int xyz[3] = { 0, 1, 2 };
    MembershipBox(region.Bounds, box, xyz, low, high);
    for (size_t v = 0; v < vertices; ++v)
    {
      for (int a = 0; a < 3; ++a)
      {
        const double b =
          regionBox[2 * a] + boxCoords[3 * v + a] * (regionBox[2 * a + 1] - regionBox[2 * a]);
        boxCoords[3 * v + a] =
          static_cast<float>((b - slicingBox[2 * a]) / (slicingBox[2 * a + 1] - slicingBox[2 * a]));
      }
    }
    // The slices' vertex ranges (a slice of n vertices is n - 2 triangles), in drawing order:
    // back to front, or front to back in draws of at most TerminationInterval slices (the
    // termination test runs between draws).
    std::vector<std::pair<size_t, size_t>> ranges;
    for (int slice = 0, at = 0; slice < geometry->GetNumberOfSlices(); ++slice)
    {
      const int n = 3 * (geometry->GetSliceNumberOfVertices(slice) - 2);
      ranges.emplace_back(at, at + n);
      at += n;
    }
    if (f.FrontToBack)
    {
      std::reverse(ranges.begin(), ranges.end());
    }
    int inDraw = 0;
    for (const auto& range : ranges)
    {
      const vtkIdType first = static_cast<vtkIdType>(pass.Positions.size() / 3);
      pass.Positions.insert(pass.Positions.end(), positions.begin() + 3 * range.first,
        positions.begin() + 3 * range.second);
      pass.BoxCoords.insert(pass.BoxCoords.end(), boxCoords.begin() + 3 * range.first,
        boxCoords.begin() + 3 * range.second);
      for (size_t v = range.first; v < range.second; ++v)
      {
        pass.RegionLow.insert(pass.RegionLow.end(), low, low + 3);
        pass.RegionHigh.insert(pass.RegionHigh.end(), high, high + 3);
      }
      if (pass.Draws.empty() || pass.Draws.back().Brick != region.Brick ||
        (f.FrontToBack && inDraw == Internals::TerminationInterval))
      {
        SliceFrame::Pass::Draw draw;
        draw.Brick = region.Brick;
        draw.First = first;
        pass.Draws.push_back(draw);
        inDraw = 0;
      }
      pass.Draws.back().Count += static_cast<vtkIdType>(range.second - range.first);
      ++inDraw;
    }
    pass.Slices += geometry->GetNumberOfSlices();
    ++regionsDrawn;
    bricksDrawn += brickDrawn[region.Brick] ? 0 : 1;
    brickDrawn[region.Brick] = 1;
  }
  pass.UseRegions = regionsDrawn > 1 || in.Layout->GetNumberOfBricks() > 1;
  stats->SetRegionsDrawn(regionsDrawn);
  stats->SetBricksDrawn(bricksDrawn);
  stats->SetBricksSkipped(in.Layout->GetNumberOfBricks() - bricksDrawn);
  stats->SetNumberOfBricks(in.Layout->GetNumberOfBricks());
  stats->SetVisibleBlocks(in.Layout->GetNumberOfVisibleBlocks());
  stats->SetNumberOfBlocks(in.Layout->GetNumberOfBlocks());
  if (pass.Draws.empty())
  {
    return SLICES_NONE; // nothing in view or nothing visible: a correct, empty picture
  }
  f.NumberOfPasses = 1;
  return SLICES_READY;
}

//------------------------------------------------------------------------------
// The axis-aligned quads of this render: the major axis's stack, and near a stack switch the
// second stack too (mixed in the resolve). Each quad reaches beyond the box by the margin a ray
// of this view needs to meet it within its slab, and the clipping planes are grown by a quad
// spacing: the shader clamps every slab to the pixel's chord.
int vtkTextureSliceVolumeMapper::BuildStacks(vtkRenderer* ren, vtkImageData* input,
  const int texDims[3], bool cellData, int interpolation, SliceFrame& f)
{
  Internals& in = *this->Internal;
  vtkCamera* camera = ren->GetActiveCamera();
  const double S = in.StillSlicesPerVoxel * in.Reduction;
  // Box coordinates count from the first point of the extent.
  int extent[6];
  input->GetExtent(extent);
  vtkNew<vtkMatrix4x4> shift, boxToWorld;
  for (int a = 0; a < 3; ++a)
  {
    shift->SetElement(a, 3, extent[2 * a]);
  }
  vtkMatrix4x4::Multiply4x4(f.IndexToWorld, shift, boxToWorld);
  // World distance between voxel planes. SlicesPerVoxel counts per smallest voxel spacing, as in
  // the view-aligned mode: stack a gets S * (its plane distance / the smallest) quads per voxel
  // plane, so every stack's quads are the same world distance apart (with anisotropic voxels a
  // stack of sparse planes is not sampled more coarsely along the ray).
  double planeDistance[3], smallest = std::numeric_limits<double>::max();
  for (int a = 0; a < 3; ++a)
  {
    planeDistance[a] = 1.0 / vtkMath::Norm(f.Inverse[a]);
    if (texDims[a] > 1 || cellData)
    {
      smallest = std::min(smallest, planeDistance[a]);
    }
  }
  if (smallest == std::numeric_limits<double>::max())
  {
    smallest = planeDistance[0];
  }
  double rate[3], quadSpacing[3];
  for (int a = 0; a < 3; ++a)
  {
    rate[a] = S * planeDistance[a] / smallest;
    quadSpacing[a] = smallest / S;
  }
  in.GrowPlanes(this->ClippingPlanes, f.NumberOfPlanes, smallest / S);
  const double cropBox[6] = { f.Crop[0] - extent[0], f.Crop[1] - extent[0], f.Crop[2] - extent[2],
    f.Crop[3] - extent[2], f.Crop[4] - extent[4], f.Crop[5] - extent[4] };
  // The margin stack a needs: half a quad spacing times the steepest ray's tangent against the
  // stack normal, plus half a spacing (parallel: the one direction; perspective: the rays to the
  // kept box's corners, the extremes of the tangent over the box), capped at a tangent of 16.
  double eye[3], dop[3];
  camera->GetPosition(eye);
  camera->GetDirectionOfProjection(dop);
  auto margin = [&](int axis, double out[3])
  {
    double n[3] = { f.Inverse[axis][0], f.Inverse[axis][1], f.Inverse[axis][2] };
    vtkMath::Normalize(n);
    double tangent = 0.0;
    auto steepest = [&tangent](const double d[3], const double normal[3])
    {
      const double length = vtkMath::Norm(d);
      const double c = length > 0.0 ? std::fabs(vtkMath::Dot(d, normal)) / length : 1.0;
      tangent =
        std::max(tangent, c > 1.0 / 16.0 ? std::sqrt(std::max(0.0, 1.0 - c * c)) / c : 16.0);
    };
    if (camera->GetParallelProjection())
    {
      steepest(dop, n);
    }
    else
    {
      for (int i = 0; i < 8; ++i)
      {
        const double corner[4] = { f.Crop[(i & 1) ? 1 : 0], f.Crop[(i & 2) ? 3 : 2],
          f.Crop[(i & 4) ? 5 : 4], 1.0 };
        double w[4];
        f.IndexToWorld->MultiplyPoint(corner, w);
        const double d[3] = { w[0] - eye[0], w[1] - eye[1], w[2] - eye[2] };
        steepest(d, n);
      }
    }
    const double world = quadSpacing[axis] * (0.5 * tangent + 0.5);
    for (int c = 0; c < 3; ++c)
    {
      out[c] = c == axis ? 0.0 : world * vtkMath::Norm(f.Inverse[c]);
    }
  };
  for (auto& geometry : in.StackGeometry)
  {
    geometry->SetDimensions(const_cast<int*>(texDims));
    geometry->SetCellData(cellData);
    geometry->SetBoxToWorldMatrix(boxToWorld);
    geometry->SetSlicesPerVoxel(S);
    // The geometry counts every axis at the one rate it is given: the mapper checks the slicing
    // axis's own count instead (below), against the view-aligned mode's limit.
    geometry->SetMaximumNumberOfSlices(1 << 24);
    geometry->SetInterpolationType(interpolation);
    geometry->SetBlendBand(this->StackBlendBand);
    geometry->SetCamera(camera);
    geometry->SetClippingPlanes(f.NumberOfPlanes > 0 ? in.GrownPlanes.GetPointer() : nullptr);
    geometry->SetCropping(f.Cropped);
    geometry->SetCroppingBox(const_cast<double*>(cropBox));
  }
  // At most as many quads per stack as the view-aligned mode allows slices.
  const double maximumQuads = in.Geometry->GetMaximumNumberOfSlices();
  for (int a = 0; a < 3; ++a)
  {
    const double planes = cellData ? texDims[a] : texDims[a] - 1.0;
    if (planes * rate[a] + 1.0 > maximumQuads)
    {
      vtkErrorMacro("Stack " << a << " would have " << planes * rate[a] + 1.0 << " quads at "
                             << in.StillSlicesPerVoxel
                             << " slices per smallest voxel spacing, above " << maximumQuads
                             << " (lower SlicesPerVoxel)");
      return SLICES_FAILED;
    }
  }
  vtkAxisAlignedSliceGeometry* major = in.StackGeometry[0];
  vtkAxisAlignedSliceGeometry* second = in.StackGeometry[1];
  major->SetForcedAxis(-1);
  bool ok = major->Update();
  if (ok && major->GetSlicingAxis() >= 0)
  {
    double m[3];
    margin(major->GetSlicingAxis(), m);
    major->SetQuadMargin(m);
    major->SetSlicesPerVoxel(rate[major->GetSlicingAxis()]);
    major->SetForcedAxis(major->GetSlicingAxis()); // the rate is that axis's
    ok = major->Update();
  }
  const double weight = ok ? major->GetBlendWeight() : 0.0;
  const int secondAxis = ok ? major->GetSecondAxis() : -1;
  if (ok && weight > 0.0 && secondAxis >= 0)
  {
    double m[3];
    margin(secondAxis, m);
    second->SetForcedAxis(secondAxis);
    second->SetQuadMargin(m);
    second->SetSlicesPerVoxel(rate[secondAxis]);
    ok = second->Update();
  }
  if (!ok)
  {
    vtkErrorMacro("The stack geometry could not be built: " << in.TakeHelperError());
    return SLICES_FAILED;
  }
  in.Statistics->SetMajorAxis(major->GetMajorAxis());
  in.Statistics->SetSecondStackWeight(weight > 0.0 && secondAxis >= 0 ? weight : 0.0);
  f.NumberOfPasses = 0;
  f.SecondWeight = 0.0;
  vtkAxisAlignedSliceGeometry* drawn[2] = { major,
    weight > 0.0 && secondAxis >= 0 ? second : nullptr };
  int triangles = 0;
  for (vtkAxisAlignedSliceGeometry* geometry : drawn)
  {
    if (!geometry || geometry->GetSlicingAxis() < 0)
    {
      continue;
    }
    SliceFrame::Pass& pass = f.Passes[f.NumberOfPasses++];
    pass.Axis = geometry->GetSlicingAxis();
    geometry->GetStackNormal(pass.Axis, pass.Normal);
    pass.Spacing = geometry->GetQuadSpacing();
    pass.Slices = geometry->GetNumberOfQuads();
    geometry->ExpandTriangles(pass.Positions, pass.BoxCoords, pass.Planes, f.Centre);
    triangles += static_cast<int>(geometry->GetNumberOfTriangles());
    double low = std::numeric_limits<double>::max(), high = -low;
    for (int q = 0; q < geometry->GetNumberOfQuads(); ++q)
    {
      const double* x = geometry->GetPositions() + 3 * geometry->GetQuadVertexOffset(q);
      const double d = (x[0] - f.Centre[0]) * pass.Normal[0] +
        (x[1] - f.Centre[1]) * pass.Normal[1] + (x[2] - f.Centre[2]) * pass.Normal[2];
      low = std::min(low, d);
      high = std::max(high, d);
    }
    pass.QuadRange[0] = static_cast<float>(low);
    pass.QuadRange[1] = static_cast<float>(high);
  }
  if (f.NumberOfPasses == 2)
  {
    f.SecondWeight = weight;
  }
  else if (f.NumberOfPasses == 1 && drawn[0]->GetSlicingAxis() < 0)
  {
    f.SecondWeight = 0.0;
  }
  in.Statistics->SetSliceSpacing(f.NumberOfPasses > 0 ? f.Passes[0].Spacing : 0.0);
  return triangles > 0 ? SLICES_READY : SLICES_NONE;
}

//------------------------------------------------------------------------------
// The axis-aligned mode above the stacks' limits or the budget: each pass's quads drawn brick by
// brick (bricks with a visible block, back to front), a brick taking the quads whose plane lies
// within a quad spacing (and the interpolation's reach) of its extent along the stack axis. A
// slab counts in the brick that holds its sample (each vertex carries the brick's box, in the
// stack's texture order), so the slabs tile every ray as with whole stacks.
int vtkTextureSliceVolumeMapper::SplitStacksIntoBricks(
  vtkRenderer* ren, bool cellData, SliceFrame& f)
{
  Internals& in = *this->Internal;
  vtkTextureSliceRenderStatistics* stats = in.Statistics;
  const double* box = f.Box;
  vtkCamera* camera = ren->GetActiveCamera();
  double eyeIndex[3];
  EyeInIndex(camera, f.IndexToWorld, f.Inverse, box, eyeIndex);
  std::vector<vtkVolumeBrickLayout::Region> regions;
  in.Layout->GetOrderedRegions(camera->GetParallelProjection() != 0, eyeIndex, regions);
  std::vector<int> bricks; // with a visible block, back to front
  for (const vtkVolumeBrickLayout::Region& region : regions)
  {
    if (bricks.empty() || bricks.back() != region.Brick)
    {
      bricks.push_back(region.Brick);
    }
  }
  vtkAxisAlignedSliceGeometry* geometries[2] = { in.StackGeometry[0], in.StackGeometry[1] };
  int slices = 0;
  for (int p = 0; p < f.NumberOfPasses; ++p)
  {
    SliceFrame::Pass& pass = f.Passes[p];
    const int a = pass.Axis;
    int u, v;
    vtkAxisAlignedSliceGeometry::GetInPlaneAxes(a, u, v);
    vtkAxisAlignedSliceGeometry* geometry =
      geometries[0]->GetSlicingAxis() == a ? geometries[0] : geometries[1];
    // Each quad's expanded vertices.
    std::vector<size_t> quadStart(static_cast<size_t>(geometry->GetNumberOfQuads()) + 1, 0);
    for (int q = 0; q < geometry->GetNumberOfQuads(); ++q)
    {
      quadStart[q + 1] =
        quadStart[q] + 3 * static_cast<size_t>(geometry->GetQuadNumberOfVertices(q) - 2);
    }
    std::vector<float> positions, boxCoords, planes, low, high;
    pass.Draws.clear();
    const double reach = geometry->GetQuadSpacing() * vtkMath::Norm(f.Inverse[a]) + 2.0;
    const int order[3] = { u, v, a };
    for (int brick : bricks)
    {
      const vtkVolumeBrickLayout::Box b = in.Layout->GetBrickBox(brick);
      float lo[3], hi[3];
      MembershipBox(b, box, order, lo, hi);
      SliceFrame::Pass::Draw draw;
      draw.Brick = brick;
      draw.First = static_cast<vtkIdType>(positions.size() / 3);
      for (int q = 0; q < geometry->GetNumberOfQuads(); ++q)
      {
        // The quad's plane in index units along the axis (cell planes sit at cell centres).
        const double plane = geometry->GetQuadPosition(q) + (cellData ? 0.5 : 0.0);
        if (plane < b.Lo[a] - reach || plane > b.Hi[a] + reach)
        {
          continue;
        }
        const size_t first = quadStart[q], last = quadStart[q + 1];
        positions.insert(
          positions.end(), pass.Positions.begin() + 3 * first, pass.Positions.begin() + 3 * last);
        boxCoords.insert(
          boxCoords.end(), pass.BoxCoords.begin() + 3 * first, pass.BoxCoords.begin() + 3 * last);
        planes.insert(
          planes.end(), pass.Planes.begin() + 3 * first, pass.Planes.begin() + 3 * last);
        for (size_t i = first; i < last; ++i)
        {
          low.insert(low.end(), lo, lo + 3);
          high.insert(high.end(), hi, hi + 3);
        }
        ++slices;
      }
      draw.Count = static_cast<vtkIdType>(positions.size() / 3) - draw.First;
      if (draw.Count > 0)
      {
        pass.Draws.push_back(draw);
      }
    }
    pass.Positions.swap(positions);
    pass.BoxCoords.swap(boxCoords);
    pass.Planes.swap(planes);
    pass.RegionLow.swap(low);
    pass.RegionHigh.swap(high);
    pass.UseRegions = true;
  }
  stats->SetNumberOfBricks(in.Layout->GetNumberOfBricks());
  stats->SetBricksDrawn(static_cast<int>(bricks.size()));
  stats->SetBricksSkipped(in.Layout->GetNumberOfBricks() - static_cast<int>(bricks.size()));
  stats->SetVisibleBlocks(in.Layout->GetNumberOfVisibleBlocks());
  stats->SetNumberOfBlocks(in.Layout->GetNumberOfBlocks());
  stats->SetRegionsDrawn(static_cast<int>(bricks.size()));
  return f.Passes[0].Draws.empty() ? SLICES_NONE : SLICES_READY;
}

//------------------------------------------------------------------------------
// The stacks a view needs, each uploaded once: stack a is a 2D texture array, one layer per
// voxel plane along axis a, texels along its in-plane axes (lower index first). All stacks
// resident count against MaxMemoryInBytes; a stack this view does not need is evicted to make
// room. Sets unit filters for the interpolation.
bool vtkTextureSliceVolumeMapper::EnsureStacks(
  vtkDataArray* scalars, bool cellData, const int texDims[3], int required)
{
  Internals& in = *this->Internal;
  const int components = scalars->GetNumberOfComponents();
  if (in.StackArray != scalars || in.StackArrayMTime != scalars->GetMTime() ||
    in.StackCellData != cellData || in.StackComponents != components ||
    !std::equal(texDims, texDims + 3, in.StackDims))
  {
    in.ReleaseStacks();
    in.StackTexelsReady = false;
    in.StackArray = scalars;
    in.StackArrayMTime = scalars->GetMTime();
    in.StackCellData = cellData;
    in.StackComponents = components;
    std::copy(texDims, texDims + 3, in.StackDims);
  }
  int missing = 0, needed = 0;
  vtkIdType stackBytes = 0; // every stack holds the whole volume
  for (int a = 0; a < 3; ++a)
  {
    needed += (required >> a) & 1;
    if (((required >> a) & 1) && !in.Stacks[a].Handle)
    {
      missing |= 1 << a;
    }
    stackBytes = in.Stacks[a].Handle ? in.Stacks[a].Bytes : stackBytes;
  }
  if (missing && !in.StackTexelsReady)
  {
    for (int i = 0; i < components; ++i)
    {
      if (!in.Encoders[i]->Encode(scalars, i))
      {
        in.StackArray = nullptr;
        vtkErrorMacro("The scalars cannot be uploaded: " << in.TakeHelperError());
        return false;
      }
    }
    in.StackTexelsReady = true;
  }
  const int texelBytes = in.Encoders[0]->GetBytesPerTexel();
  if (!stackBytes)
  {
    stackBytes = scalars->GetNumberOfTuples() * components * texelBytes;
  }
  // The budget, also when the stacks are already resident (it may have been lowered).
  if (needed * stackBytes > this->MaxMemoryInBytes)
  {
    vtkErrorMacro("The " << needed << " stack" << (needed > 1 ? "s" : "")
                         << " this view needs take " << needed * stackBytes
                         << " bytes of texture, above MaxMemoryInBytes " << this->MaxMemoryInBytes
                         << " (bricking is not supported yet)");
    return false;
  }
  // Room: evict the stacks this view does not need, first-come first-out by axis.
  for (int b = 0; b < 3; ++b)
  {
    const vtkIdType incoming = missing ? stackBytes : 0;
    if (in.ResidentStackBytes() + incoming > this->MaxMemoryInBytes && !((required >> b) & 1) &&
      in.Stacks[b].Handle)
    {
      glDeleteTextures(1, &in.Stacks[b].Handle);
      in.Stacks[b] = Internals::Stack();
    }
  }
  if (!missing)
  {
    return true;
  }
  GLint maxSize = 0, maxLayers = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
  const int format = in.Encoders[0]->GetFormat();
  GLint previousBinding = 0, previousAlignment = 4;
  glGetIntegerv(GL_TEXTURE_BINDING_2D_ARRAY, &previousBinding);
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &previousAlignment);
  bool ok = true;
  for (int a = 0; a < 3 && ok; ++a)
  {
    if (!((missing >> a) & 1))
    {
      continue;
    }
    int u, v;
    vtkAxisAlignedSliceGeometry::GetInPlaneAxes(a, u, v);
    if (texDims[u] > maxSize || texDims[v] > maxSize || texDims[a] > maxLayers)
    {
      vtkErrorMacro("Stack " << a << " needs " << texDims[a] << " layers of " << texDims[u] << " x "
                             << texDims[v] << " texels, above GL_MAX_ARRAY_TEXTURE_LAYERS "
                             << maxLayers << " or GL_MAX_TEXTURE_SIZE " << maxSize
                             << " (bricking is not supported yet)");
      ok = false;
      break;
    }
    // Room: evict the stacks this view does not need.
    for (int b = 0; b < 3; ++b)
    {
      if (in.ResidentStackBytes() + stackBytes > this->MaxMemoryInBytes && !((required >> b) & 1) &&
        in.Stacks[b].Handle)
      {
        glDeleteTextures(1, &in.Stacks[b].Handle);
        in.Stacks[b] = Internals::Stack();
      }
    }
    // The planes normal to axis a, texels along u then v, components interleaved.
    in.Interleaved.resize(static_cast<size_t>(stackBytes));
    const vtkIdType stride[3] = { 1, texDims[0], static_cast<vtkIdType>(texDims[0]) * texDims[1] };
    std::uint8_t* out = in.Interleaved.data();
    for (int p = 0; p < texDims[a]; ++p)
    {
      for (int j = 0; j < texDims[v]; ++j)
      {
        const vtkIdType row = p * stride[a] + j * stride[v];
        for (int i = 0; i < texDims[u]; ++i)
        {
          const vtkIdType id = row + i * stride[u];
          for (int c = 0; c < components; ++c)
          {
            std::memcpy(out, in.Encoders[c]->GetTexels().data() + id * texelBytes,
              static_cast<size_t>(texelBytes));
            out += texelBytes;
          }
        }
      }
    }
    while (glGetError() != GL_NO_ERROR)
    {
    }
    GLuint handle = 0;
    glGenTextures(1, &handle);
    glBindTexture(GL_TEXTURE_2D_ARRAY, handle);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0,
      static_cast<GLint>(kInternalFormats[format][components - 1]), texDims[u], texDims[v],
      texDims[a], 0, kPixelFormats[components - 1], kPixelTypes[format], in.Interleaved.data());
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, 0);
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR)
    {
      glDeleteTextures(1, &handle);
      vtkErrorMacro("Uploading stack " << a << " (" << texDims[a] << " layers of " << texDims[u]
                                       << " x " << texDims[v] << ") failed: GL error " << error);
      ok = false;
      break;
    }
    in.Stacks[a].Handle = handle;
    in.Stacks[a].Bytes = stackBytes;
    in.Statistics->SetStacksUploaded(in.Statistics->GetStacksUploaded() | (1 << a));
    in.Statistics->SetVolumeBytesUploaded(in.Statistics->GetVolumeBytesUploaded() + stackBytes);
  }
  in.Interleaved.clear();
  in.Interleaved.shrink_to_fit();
  glPixelStorei(GL_UNPACK_ALIGNMENT, previousAlignment);
  glBindTexture(GL_TEXTURE_2D_ARRAY, static_cast<GLuint>(previousBinding));
  return ok;
}

//------------------------------------------------------------------------------
// The pre-integrated table of component 0 for slabs of `segmentLength` (world units), uploaded as
// a 2D float texture (bilinear, clamped) when the transfer function or the length changed.
bool vtkTextureSliceVolumeMapper::UploadPreIntegratedTable(
  vtkOpenGLRenderWindow* win, vtkVolumeProperty* property, double segmentLength)
{
  Internals& in = *this->Internal;
  // The cached adaptor for this length (most recently used first), or a new one in place of the
  // least recently used.
  constexpr size_t kCachedLengths = 4;
  auto& cache = in.PreAdaptors;
  auto found = std::find_if(cache.begin(), cache.end(),
    [segmentLength](const vtkSmartPointer<vtkTransferFunctionAdaptor>& a)
    { return a->GetSampleDistance() == segmentLength; });
  if (found == cache.end())
  {
    if (cache.size() >= kCachedLengths)
    {
      cache.pop_back();
    }
    auto created = vtkSmartPointer<vtkTransferFunctionAdaptor>::New();
    created->AddObserver(vtkCommand::ErrorEvent, in.HelperErrors);
    created->SetSampleDistance(segmentLength);
    created->PreIntegrationOn();
    cache.insert(cache.begin(), created);
  }
  else
  {
    std::rotate(cache.begin(), found, found + 1);
  }
  vtkTransferFunctionAdaptor* adaptor = cache.front();
  in.PreAdaptor = adaptor;
  adaptor->SetVolumeProperty(property, 0);
  if (!adaptor->Update())
  {
    vtkErrorMacro("The transfer function cannot be pre-integrated: " << in.TakeHelperError());
    return false;
  }
  vtkTextureObject* tex = in.PreIntegratedTexture;
  if (in.PreIntegratedResident == adaptor && in.PreIntegratedBuild == adaptor->GetBuildCount() &&
    tex->GetHandle() && tex->GetContext() == win)
  {
    return true;
  }
  const int n = adaptor->GetPreIntegratedTableSize();
  tex->ReleaseGraphicsResources(win);
  tex->SetContext(win);
  tex->SetInternalFormat(GL_RGBA32F);
  tex->SetWrapS(vtkTextureObject::ClampToEdge);
  tex->SetWrapT(vtkTextureObject::ClampToEdge);
  tex->SetMinificationFilter(vtkTextureObject::Linear);
  tex->SetMagnificationFilter(vtkTextureObject::Linear);
  if (!tex->Create2DFromRaw(
        n, n, 4, VTK_FLOAT, const_cast<float*>(adaptor->GetPreIntegratedTable())))
  {
    vtkErrorMacro("Uploading the pre-integrated table (" << n << "x" << n << ") failed");
    in.PreIntegratedBuild = -1;
    in.PreIntegratedResident = nullptr;
    return false;
  }
  in.PreIntegratedBuild = adaptor->GetBuildCount();
  in.PreIntegratedResident = adaptor;
  in.Statistics->SetTransferFunctionBytesUploaded(
    in.Statistics->GetTransferFunctionBytesUploaded() +
    static_cast<vtkIdType>(n) * n * 4 * static_cast<vtkIdType>(sizeof(float)));
  return true;
}

//------------------------------------------------------------------------------
// The gradient-opacity table: the property's gradient opacity function over gradient magnitudes
// [0, a quarter of the scalar range] (VTK's ray caster's table range; larger magnitudes take the
// last entry), uploaded when it changes. Without gradient opacity it is one entry of 1 (the
// shader's sampler must still point at a 1D texture).
bool vtkTextureSliceVolumeMapper::UploadGradientTable(
  vtkOpenGLRenderWindow* win, vtkVolumeProperty* property, bool gradientOpacity)
{
  Internals& in = *this->Internal;
  std::vector<float> values(gradientOpacity ? Internals::GradientTableSize : 1, 1.0f);
  if (gradientOpacity)
  {
    const double* range = in.Encoders[0]->GetFiniteRange();
    const double width = range[1] > range[0] ? range[1] - range[0] : 1.0;
    property->GetGradientOpacity(0)->GetTable(
      0.0, 0.25 * width, Internals::GradientTableSize, values.data());
  }
  vtkTextureObject* tex = in.GradientTable;
  if (values == in.GradientTableValues && tex->GetHandle() && tex->GetContext() == win)
  {
    return true;
  }
  tex->ReleaseGraphicsResources(win);
  tex->SetContext(win);
  tex->SetInternalFormat(GL_R32F);
  tex->SetWrapS(vtkTextureObject::ClampToEdge);
  tex->SetMinificationFilter(vtkTextureObject::Linear);
  tex->SetMagnificationFilter(vtkTextureObject::Linear);
  if (!tex->Create1DFromRaw(static_cast<unsigned int>(values.size()), 1, VTK_FLOAT, values.data()))
  {
    vtkErrorMacro("Uploading the gradient-opacity table failed");
    in.GradientTableValues.clear();
    return false;
  }
  in.GradientTableValues = values;
  in.Statistics->SetTransferFunctionBytesUploaded(
    in.Statistics->GetTransferFunctionBytesUploaded() +
    static_cast<vtkIdType>(values.size() * sizeof(float)));
  return true;
}

//------------------------------------------------------------------------------
// The slice shader's gradient uniforms for one pass: one-voxel steps and the map from index
// differences to world gradients (in the pass's texture order: in-plane axes, then the slicing
// axis, for a stack), the gradient-opacity table's scale, the property's Phong coefficients and
// the renderer's lights that are on (at most 6).
void vtkTextureSliceVolumeMapper::SetGradientUniforms(vtkShaderProgram* program, vtkRenderer* ren,
  vtkVolumeProperty* property, const SliceFrame& f, int axis, const int texDims[3], bool cellData,
  bool gradientOpacity, bool shading)
{
  Internals& in = *this->Internal;
  int order[3] = { 0, 1, 2 };
  if (axis >= 0)
  {
    vtkAxisAlignedSliceGeometry::GetInPlaneAxes(axis, order[0], order[1]);
    order[2] = axis;
  }
  float step[3];
  for (int k = 0; k < 3; ++k)
  {
    const int a = order[k];
    // Texel space (3D texture, a stack's in-plane axes): 1/N; a stack's r: one plane of the box.
    const bool planeAxis = axis >= 0 && k == 2;
    const double planes = planeAxis ? (cellData ? texDims[a] : texDims[a] - 1.0) : texDims[a];
    step[k] = static_cast<float>(1.0 / std::max(1.0, planes));
  }
  program->SetUniform3f("gradientStep", step);
  const char* rows[3] = { "gradientToWorld0", "gradientToWorld1", "gradientToWorld2" };
  for (int c = 0; c < 3; ++c)
  {
    const float row[3] = { static_cast<float>(f.Inverse[order[0]][c]),
      static_cast<float>(f.Inverse[order[1]][c]), static_cast<float>(f.Inverse[order[2]][c]) };
    program->SetUniform3f(rows[c], row);
  }
  program->SetUniformf("texelToValue", static_cast<float>(in.Encoders[0]->GetValueScale()));
  program->SetUniformi("gradientOpacity", gradientOpacity ? 1 : 0);
  {
    // VTK's ray caster looks the table up at |gradient| times the mean voxel spacing.
    const double* range = in.Encoders[0]->GetFiniteRange();
    const double width = range[1] > range[0] ? range[1] - range[0] : 1.0;
    const double meanSpacing = (ColumnNorm(f.IndexToWorld, 0) + ColumnNorm(f.IndexToWorld, 1) +
                                 ColumnNorm(f.IndexToWorld, 2)) /
      3.0;
    const double n = Internals::GradientTableSize;
    const float toTable[2] = { static_cast<float>(meanSpacing / (0.25 * width) * (n - 1) / n),
      static_cast<float>(0.5 / n) };
    program->SetUniform2f("gradientToTable", toTable);
  }
  program->SetUniformi("shade", shading ? 1 : 0);
  program->SetUniformf("ambient", static_cast<float>(property->GetAmbient(0)));
  program->SetUniformf("diffuse", static_cast<float>(property->GetDiffuse(0)));
  program->SetUniformf("specular", static_cast<float>(property->GetSpecular(0)));
  program->SetUniformf("specularPower", static_cast<float>(property->GetSpecularPower(0)));
  program->SetUniformi("twoSidedLighting", ren->GetTwoSidedLighting() ? 1 : 0);
  int kinds[6] = { 0, 0, 0, 0, 0, 0 };
  float diffuseColours[6][3], specularColours[6][3], directions[6][3], positions[6][3],
    attenuations[6][3], cones[6], exponents[6];
  int count = 0;
  vtkCollectionSimpleIterator it;
  vtkLightCollection* lights = ren->GetLights();
  lights->InitTraversal(it);
  while (vtkLight* light = lights->GetNextLight(it))
  {
    if (!light->GetSwitch() || count == 6)
    {
      continue;
    }
    const double intensity = light->GetIntensity();
    double position[3], focal[3];
    light->GetTransformedPosition(position);
    light->GetTransformedFocalPoint(focal);
    double direction[3] = { focal[0] - position[0], focal[1] - position[1],
      focal[2] - position[2] };
    vtkMath::Normalize(direction);
    for (int c = 0; c < 3; ++c)
    {
      diffuseColours[count][c] = static_cast<float>(light->GetDiffuseColor()[c] * intensity);
      specularColours[count][c] = static_cast<float>(light->GetSpecularColor()[c] * intensity);
      directions[count][c] = static_cast<float>(direction[c]);
      positions[count][c] = static_cast<float>(position[c] - f.Centre[c]);
      attenuations[count][c] = static_cast<float>(light->GetAttenuationValues()[c]);
    }
    kinds[count] = light->LightTypeIsHeadlight() ? 0 : (light->GetPositional() ? 2 : 1);
    cones[count] = light->GetPositional() && light->GetConeAngle() < 90.0
      ? static_cast<float>(std::cos(vtkMath::RadiansFromDegrees(light->GetConeAngle())))
      : -2.0f;
    exponents[count] = static_cast<float>(light->GetExponent());
    ++count;
  }
  program->SetUniformi("numberOfLights", count);
  if (count > 0)
  {
    program->SetUniform1iv("lightKind", count, kinds);
    program->SetUniform3fv("lightDiffuseColour", count, diffuseColours);
    program->SetUniform3fv("lightSpecularColour", count, specularColours);
    program->SetUniform3fv("lightDirection", count, directions);
    program->SetUniform3fv("lightPosition", count, positions);
    program->SetUniform3fv("lightAttenuation", count, attenuations);
    program->SetUniform1fv("lightConeCosine", count, cones);
    program->SetUniform1fv("lightExponent", count, exponents);
  }
}

//------------------------------------------------------------------------------
// The factor this frame's slice count is multiplied by. VTK's interactors raise the window's
// DesiredUpdateRate while the user interacts (vtkRenderWindowInteractor: 15 frames a second) and
// drop it to the StillUpdateRate when done; the renderer allocates each prop its share of
// 1 / rate. An interactive frame (under a second allocated) draws fewer slices: the allocation
// over the GPU time a full-quality frame took (measured by the GL_TIME_ELAPSED query, scaled to
// full quality), at least 1/16. A still frame draws every slice.
double vtkTextureSliceVolumeMapper::InteractiveReduction(vtkVolume* vol)
{
  Internals& in = *this->Internal;
  const double allocated = vol->GetAllocatedRenderTime();
  if (!this->AutoAdjustSlices || !(allocated < 1.0) || !(in.FullFrameSeconds > 0.0))
  {
    return 1.0;
  }
  return std::max(1.0 / 16.0, std::min(1.0, allocated / in.FullFrameSeconds));
}

//------------------------------------------------------------------------------
// The occlusion query of one brick (front-to-back composite, the accumulation target bound with
// the termination depth): its box grown by a slice spacing, drawn at the slices' depth with
// colour writes off. Returns whether any sample passed (the brick may still show). Leaves the
// slice program and its vertex array unbound: the caller binds them again.
bool vtkTextureSliceVolumeMapper::BrickVisible(
  vtkOpenGLRenderWindow* win, int brick, const SliceFrame& f, vtkMatrix4x4* mcdc)
{
  Internals& in = *this->Internal;
  vtkOpenGLState* state = win->GetState();
  in.VAO->Release();
  vtkShaderProgram* occluder = win->GetShaderCache()->ReadyShaderProgram(
    vtkTextureSliceOccluderVS, vtkTextureSliceOccluderFS, "");
  if (!occluder)
  {
    return true; // no query: draw the brick
  }
  const vtkVolumeBrickLayout::Box b = in.Layout->GetBrickBox(brick);
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
  {
    const double grow = f.Spacing * vtkMath::Norm(f.Inverse[a]);
    lo[a] = f.Box[2 * a] + b.Lo[a] - grow;
    hi[a] = f.Box[2 * a] + b.Hi[a] + grow;
  }
  // The 12 triangles of the box's faces, model coordinates (world relative to the centre).
  static const int faces[6][4] = { { 0, 2, 6, 4 }, { 1, 5, 7, 3 }, { 0, 4, 5, 1 }, { 2, 3, 7, 6 },
    { 0, 1, 3, 2 }, { 4, 6, 7, 5 } };
  double corners[8][3];
  for (int c = 0; c < 8; ++c)
  {
    const double p[4] = { c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2],
      1.0 };
    double w[4];
    f.IndexToWorld->MultiplyPoint(p, w);
    for (int k = 0; k < 3; ++k)
    {
      corners[c][k] = w[k] - f.Centre[k];
    }
  }
  std::vector<float> vertices;
  for (const auto& face : faces)
  {
    for (int corner : { face[0], face[1], face[2], face[0], face[2], face[3] })
    {
      for (int k = 0; k < 3; ++k)
      {
        vertices.push_back(static_cast<float>(corners[corner][k]));
      }
    }
  }
  occluder->SetUniformMatrix("MCDCMatrix", mcdc);
  in.OccluderVAO->Bind();
  in.OccluderVBO->Upload(vertices, vtkOpenGLBufferObject::ArrayBuffer);
  in.OccluderVAO->AddAttributeArray(
    occluder, in.OccluderVBO, "vertexMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
  if (!in.OcclusionQuery)
  {
    glGenQueries(1, &in.OcclusionQuery);
  }
  GLboolean mask[4] = { GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE };
  glGetBooleanv(GL_COLOR_WRITEMASK, mask);
  state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glBeginQuery(GL_ANY_SAMPLES_PASSED, in.OcclusionQuery);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size() / 3));
  glEndQuery(GL_ANY_SAMPLES_PASSED);
  state->vtkglColorMask(mask[0], mask[1], mask[2], mask[3]);
  in.OccluderVAO->Release();
  GLuint any = 1;
  glGetQueryObjectuiv(in.OcclusionQuery, GL_QUERY_RESULT, &any);
  return any != 0;
}

//------------------------------------------------------------------------------
// The chord pass's start, into the bound chord target: cleared, the program ready with the scene
// depth (activated: the caller deactivates it after the draw) and, under dual depth peeling, the
// pass's stage, the call's segment and the pass's textures. nullptr when the program failed.
vtkShaderProgram* vtkTextureSliceVolumeMapper::BeginChordPass(vtkOpenGLRenderWindow* win,
  bool useDepth, vtkDualDepthPeelingPass* peeling, int stage, int segment, vtkVolume* vol,
  int width, int height)
{
  Internals& in = *this->Internal;
  vtkOpenGLState* state = win->GetState();
  state->vtkglViewport(0, 0, width, height);
  state->vtkglDisable(GL_BLEND);
  state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  win->GetShaderCache()->ReadyShaderProgram(in.Chords->Program);
  vtkShaderProgram* chords = in.Chords->Program;
  if (!chords || !chords->GetCompiled())
  {
    return nullptr;
  }
  in.DepthTexture->Activate();
  chords->SetUniformi("sceneDepth", in.DepthTexture->GetTextureUnit());
  chords->SetUniformi("useSceneDepth", useDepth ? 1 : 0);
  chords->SetUniformi("ddpStage", stage);
  chords->SetUniformi("ddpSegment", segment);
  if (peeling)
  {
    peeling->SetShaderParameters(chords, this, vol);
  }
  return chords;
}

//------------------------------------------------------------------------------
// Under dual depth peeling: the call's resolved segments written into the pass's targets, with
// the pass's blending (maximum while initializing and peeling, OVER while alpha blending: the
// outputs are final values, see vtkTextureSlicePeelFS.glsl). Called with VTK's (the pass's)
// framebuffer bound.
bool vtkTextureSliceVolumeMapper::WritePeelSegments(vtkOpenGLRenderWindow* win,
  vtkDualDepthPeelingPass* peeling, vtkVolume* vol, int stage, int segments, int width, int height)
{
  Internals& in = *this->Internal;
  vtkOpenGLState* state = win->GetState();
  vtkShaderProgram* program = ReadyQuad(in.Peel, win, vtkTextureSlicePeelFS);
  if (!program)
  {
    return false;
  }
  vtkTextureObject* front = in.SegmentTextures[0];
  vtkTextureObject* back = segments == 2 ? in.SegmentTextures[1].GetPointer() : front;
  front->Activate();
  if (back != front)
  {
    back->Activate();
  }
  program->SetUniformi("segment0", front->GetTextureUnit());
  program->SetUniformi("segment1", back->GetTextureUnit());
  program->SetUniformi("ddpStage", stage);
  peeling->SetShaderParameters(program, this, vol);
  state->vtkglViewport(0, 0, width, height);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglEnable(GL_BLEND);
  if (stage == 3)
  {
    state->vtkglBlendEquation(GL_FUNC_ADD);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  else
  {
    state->vtkglBlendEquation(GL_MAX);
  }
  in.Peel->Render();
  if (back != front)
  {
    back->Deactivate();
  }
  front->Deactivate();
  return true;
}

//------------------------------------------------------------------------------
// The region of interest's crossings at every pixel: its boundary depth-peeled (each pass keeps
// the nearest crossing behind the last pass's), layer i into channel i % 4 of RegionLayers[i / 4]
// as an offset along `normal` (3e38 where a pixel has fewer). Depth clamping keeps the crossings
// between the eye and the near plane, so along a perspective ray the crossings start at the eye:
// where the eye lies inside the region, layer 0 is the eye's own offset (the same at every
// pixel) and peeling starts at layer 1; a parallel view rasterizes the whole line. A pass that
// draws nothing ends the peeling. Returns the number of layers, or -1 when the targets cannot
// be made. Leaves the mapper's framebuffer bindings to the caller and
// restores the colour mask and depth clamping; the caller restores depth test, mask and func.
int vtkTextureSliceVolumeMapper::PeelRegion(vtkOpenGLRenderWindow* win, const SliceFrame& f,
  vtkMatrix4x4* mcdc, const double normal[3], const double eye[3], const double viewDirection[3],
  bool parallel, bool eyeInside, int width, int height)
{
  Internals& in = *this->Internal;
  vtkOpenGLState* state = win->GetState();
  vtkRegionOfInterestSurface* surface = in.RegionSurface;
  for (int i = 0; i < 2; ++i)
  {
    if (!Internals::AllocateTarget(win, in.RegionLayers[i], width, height))
    {
      return -1;
    }
    vtkTextureObject* depth = in.RegionDepth[i];
    if (depth->GetContext() != win || static_cast<int>(depth->GetWidth()) != width ||
      static_cast<int>(depth->GetHeight()) != height || !depth->GetHandle())
    {
      depth->ReleaseGraphicsResources(win);
      depth->SetContext(win);
      depth->SetWrapS(vtkTextureObject::ClampToEdge);
      depth->SetWrapT(vtkTextureObject::ClampToEdge);
      if (!depth->AllocateDepth(width, height, vtkTextureObject::Float32))
      {
        return -1;
      }
    }
  }
  vtkOpenGLFramebufferObject* fbo = in.RegionFBO;
  fbo->SetContext(win);
  fbo->Bind(GL_FRAMEBUFFER);
  const float eyeOffset = static_cast<float>(vtkMath::Dot(eye, normal));
  for (int i = 0; i < 2; ++i)
  {
    const float none[4] = { i == 0 && eyeInside ? eyeOffset : 3e38f, 3e38f, 3e38f, 3e38f };
    fbo->AddColorAttachment(0, in.RegionLayers[i]);
    fbo->ActivateDrawBuffer(0);
    glClearBufferfv(GL_COLOR, 0, none);
  }
  vtkShaderProgram* program =
    win->GetShaderCache()->ReadyShaderProgram(vtkTextureSliceRegionVS, vtkTextureSliceRegionFS, "");
  if (!program)
  {
    return -1;
  }
  in.VAO->Release();
  in.RegionVAO->Bind();
  // The boundary relative to its bounds' centre (float precision far from the origin).
  const double* b = surface->GetBounds();
  const double shift[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const vtkIdType corners = 3 * surface->GetNumberOfTriangles();
  if (in.RegionUploadedBuild != surface->GetBuildCount() || in.RegionShift[0] != shift[0] ||
    in.RegionShift[1] != shift[1] || in.RegionShift[2] != shift[2])
  {
    std::vector<float> vertices(static_cast<size_t>(3 * corners));
    const double* c = surface->GetTriangleCorners();
    for (vtkIdType i = 0; i < 3 * corners; ++i)
    {
      vertices[static_cast<size_t>(i)] = static_cast<float>(c[i] - shift[i % 3]);
    }
    in.RegionVBO->Upload(vertices, vtkOpenGLBufferObject::ArrayBuffer);
    in.RegionUploadedBuild = surface->GetBuildCount();
    std::copy(shift, shift + 3, in.RegionShift);
  }
  in.RegionVAO->AddAttributeArray(
    program, in.RegionVBO, "vertexDC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
  // Data -> model: the prop matrix, shifted to the volume centre, from the corners' shift; GL
  // layout (transposed).
  vtkNew<vtkMatrix4x4> dataToModel;
  dataToModel->DeepCopy(f.PropMatrix);
  for (int r = 0; r < 3; ++r)
  {
    double t = dataToModel->GetElement(r, 3) - f.Centre[r];
    for (int c = 0; c < 3; ++c)
    {
      t += dataToModel->GetElement(r, c) * shift[c];
    }
    dataToModel->SetElement(r, 3, t);
  }
  // The region's view distances over its bounds (corners through the same map), for the depth.
  double sLow = VTK_DOUBLE_MAX, sHigh = -VTK_DOUBLE_MAX;
  for (int corner = 0; corner < 8; ++corner)
  {
    const double p[4] = { b[corner & 1 ? 1 : 0] - shift[0], b[corner & 2 ? 3 : 2] - shift[1],
      b[corner & 4 ? 5 : 4] - shift[2], 1.0 };
    double m[4];
    dataToModel->MultiplyPoint(p, m);
    const double sv = (m[0] - eye[0]) * viewDirection[0] + (m[1] - eye[1]) * viewDirection[1] +
      (m[2] - eye[2]) * viewDirection[2];
    sLow = std::min(sLow, sv);
    sHigh = std::max(sHigh, sv);
  }
  if (!parallel)
  {
    sLow = std::max(sLow, 0.0);
  }
  const double margin = 1e-3 * (sHigh - sLow) + 1e-12;
  sLow -= margin;
  sHigh += margin;
  dataToModel->Transpose();
  program->SetUniformMatrix("dataToModel", dataToModel);
  program->SetUniformMatrix("MCDCMatrix", mcdc);
  const float normalF[3] = { static_cast<float>(normal[0]), static_cast<float>(normal[1]),
    static_cast<float>(normal[2]) };
  const float eyeF[3] = { static_cast<float>(eye[0]), static_cast<float>(eye[1]),
    static_cast<float>(eye[2]) };
  const float dopF[3] = { static_cast<float>(viewDirection[0]),
    static_cast<float>(viewDirection[1]), static_cast<float>(viewDirection[2]) };
  program->SetUniform3f("sliceNormalWC", normalF);
  program->SetUniform3f("eyeWC", eyeF);
  program->SetUniform3f("viewDirectionWC", dopF);
  const float depthMap[2] = { static_cast<float>(sLow), static_cast<float>(1.0 / (sHigh - sLow)) };
  program->SetUniform2f("depthMap", depthMap);

  GLboolean mask[4] = { GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE };
  glGetBooleanv(GL_COLOR_WRITEMASK, mask);
  const GLboolean depthClamp = glIsEnabled(GL_DEPTH_CLAMP);
  glEnable(GL_DEPTH_CLAMP);
  state->vtkglDisable(GL_BLEND);
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglDepthFunc(GL_LESS);
  state->vtkglDepthMask(GL_TRUE);
  state->vtkglClearDepth(1.0);
  if (!in.RegionQuery)
  {
    glGenQueries(1, &in.RegionQuery);
  }
  const int firstPeeled = eyeInside ? 1 : 0;
  int layers = firstPeeled;
  const int maxLayers = Internals::MaxRegionLayers;
  for (int i = firstPeeled; i <= maxLayers; ++i)
  {
    // Pass maxLayers only asks whether a pixel has more crossings (colour writes off).
    const bool probe = i == maxLayers;
    fbo->AddColorAttachment(0, in.RegionLayers[std::min(i, maxLayers - 1) / 4]);
    fbo->AddDepthAttachment(in.RegionDepth[i % 2]);
    fbo->ActivateDrawBuffer(0);
    state->vtkglClear(GL_DEPTH_BUFFER_BIT);
    const int channel = i % 4;
    state->vtkglColorMask(!probe && channel == 0, !probe && channel == 1, !probe && channel == 2,
      !probe && channel == 3);
    program->SetUniformi("firstLayer", i == firstPeeled ? 1 : 0);
    vtkTextureObject* previous = in.RegionDepth[(i + 1) % 2];
    if (i > firstPeeled)
    {
      previous->Activate();
      program->SetUniformi("previousDepth", previous->GetTextureUnit());
    }
    glBeginQuery(GL_ANY_SAMPLES_PASSED, in.RegionQuery);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(corners));
    glEndQuery(GL_ANY_SAMPLES_PASSED);
    if (i > firstPeeled)
    {
      previous->Deactivate();
    }
    GLuint any = 0;
    glGetQueryObjectuiv(in.RegionQuery, GL_QUERY_RESULT, &any);
    if (!any)
    {
      break;
    }
    if (probe)
    {
      if (!in.WarnedRegionLayers)
      {
        in.WarnedRegionLayers = true;
        vtkWarningMacro("The region of interest's boundary crosses some pixels' rays more than "
          << maxLayers << " times: the parts beyond the " << maxLayers
          << "th crossing are not drawn");
      }
      break;
    }
    layers = i + 1;
  }
  fbo->RemoveDepthAttachment();
  state->vtkglColorMask(mask[0], mask[1], mask[2], mask[3]);
  if (!depthClamp)
  {
    glDisable(GL_DEPTH_CLAMP);
  }
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  in.RegionVAO->Release();
  return layers;
}

//------------------------------------------------------------------------------
// A frame with nothing to draw: with KeepFloatResult, a transparent float result of the
// viewport's size (and, for isosurfaces, a depth result of +inf), made on the CPU.
void vtkTextureSliceVolumeMapper::EmptyResults(vtkRenderer* ren, bool isosurface)
{
  Internals& in = *this->Internal;
  int width = 0, height = 0, originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &originX, &originY);
  if (!this->KeepFloatResult || width < 1 || height < 1)
  {
    return;
  }
  vtkNew<vtkFloatArray> pixels;
  pixels->SetName("RGBA");
  pixels->SetNumberOfComponents(4);
  pixels->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
  pixels->Fill(0.0);
  in.FloatResult->SetDimensions(width, height, 1);
  in.FloatResult->GetPointData()->SetScalars(pixels);
  if (isosurface)
  {
    vtkNew<vtkFloatArray> depths;
    depths->SetName("Depth");
    depths->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
    depths->Fill(std::numeric_limits<float>::infinity());
    in.DepthResult->SetDimensions(width, height, 1);
    in.DepthResult->GetPointData()->SetScalars(depths);
  }
}

//------------------------------------------------------------------------------
void vtkTextureSliceVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  Internals& in = *this->Internal;
  vtkTextureSliceRenderStatistics* stats = in.Statistics;
  stats->Reset();
  in.FloatResult->Initialize();
  in.DepthResult->Initialize();

  if (auto* multi = vtkMultiVolume::SafeDownCast(vol))
  {
    this->RenderMultiVolume(ren, multi);
    return;
  }
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  vtkVolumeProperty* property = vol ? vol->GetProperty() : nullptr;
  if (!win || !property)
  {
    vtkErrorMacro("Render needs an OpenGL render window and a volume with a property");
    return;
  }
  int shaderBlend = SB_COMPOSITE;
  switch (this->BlendMode)
  {
    case COMPOSITE_BLEND:
      shaderBlend = SB_COMPOSITE;
      break;
    case MAXIMUM_INTENSITY_BLEND:
      shaderBlend = SB_MIP;
      break;
    case MINIMUM_INTENSITY_BLEND:
      shaderBlend = SB_MINIP;
      break;
    case ADDITIVE_BLEND:
      shaderBlend = SB_ADDITIVE;
      break;
    case AVERAGE_INTENSITY_BLEND:
      shaderBlend = SB_AVERAGE;
      break;
    case ISOSURFACE_BLEND:
      shaderBlend = SB_ISOSURFACE;
      break;
    default:
      vtkErrorMacro("Blend mode " << this->BlendMode << " is not supported yet (the slice blend "
                                  << "arrives later)");
      return;
  }

  // The input: image data with scalars, a real extent and a usable spacing.
  if (this->GetInputAlgorithm())
  {
    this->GetInputAlgorithm()->Update();
  }
  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  if (!input)
  {
    vtkErrorMacro("The input is not vtkImageData");
    return;
  }
  int dims[3];
  input->GetDimensions(dims);
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1)
  {
    vtkErrorMacro("The input volume is empty (dimensions " << dims[0] << " x " << dims[1] << " x "
                                                           << dims[2] << ")");
    return;
  }
  double spacing[3];
  input->GetSpacing(spacing);
  for (int a = 0; a < 3; ++a)
  {
    if (!std::isfinite(spacing[a]) || spacing[a] == 0.0)
    {
      vtkErrorMacro("The input spacing " << spacing[0] << ", " << spacing[1] << ", " << spacing[2]
                                         << " must be finite and nonzero");
      return;
    }
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro("The input has no scalars to render (scalar mode " << this->ScalarMode << ")");
    return;
  }
  const bool cellData = cellFlag == 1;
  int texDims[3];
  for (int a = 0; a < 3; ++a)
  {
    texDims[a] = cellData ? std::max(1, dims[a] - 1) : dims[a];
  }
  // The voxel count in 64 bits, checked: dimensions up to 2^31 - 1 each must not overflow.
  long long expected = 0;
  if (__builtin_mul_overflow(static_cast<long long>(texDims[0]), texDims[1], &expected) ||
    __builtin_mul_overflow(expected, static_cast<long long>(texDims[2]), &expected))
  {
    vtkErrorMacro("The input volume " << dims[0] << " x " << dims[1] << " x " << dims[2]
                                      << " has more voxels than a 64-bit count holds");
    return;
  }
  if (scalars->GetNumberOfTuples() != expected)
  {
    vtkErrorMacro("The scalar array '" << (scalars->GetName() ? scalars->GetName() : "") << "' has "
                                       << scalars->GetNumberOfTuples()
                                       << " tuples where the volume needs " << expected);
    return;
  }
  const bool axisAligned = this->SlicingMode == AXIS_ALIGNED;
  // Components: one; independent (each with its own functions and weight, VTK's weighted mix);
  // dependent two (colour of the first, opacity of the second) or four (unsigned char RGBA).
  const int components = scalars->GetNumberOfComponents();
  int componentMode = COMPONENTS_INDEPENDENT;
  if (components > 4)
  {
    vtkErrorMacro("The scalars have " << components << " components; at most 4 are supported");
    return;
  }
  if (components > 1 && !property->GetIndependentComponents())
  {
    if (components == 2 && property->GetColorChannels(0) == 3)
    {
      componentMode = COMPONENTS_DEPENDENT_TWO;
    }
    else if (components == 4 && scalars->GetDataType() == VTK_UNSIGNED_CHAR)
    {
      componentMode = COMPONENTS_DEPENDENT_RGBA;
    }
    else
    {
      vtkErrorMacro("Dependent components need 2 components and an RGB colour function, or 4 "
                    "unsigned char components (RGBA); got "
        << components << " " << scalars->GetDataTypeAsString() << " components");
      return;
    }
  }
  // Gradients: shading (composite and isosurfaces, as VTK's ray caster) and gradient opacity.
  const bool surfaceBlend = shaderBlend == SB_COMPOSITE || shaderBlend == SB_ISOSURFACE;
  const bool shading = property->GetShade(0) && surfaceBlend;
  const bool gradientOpacity =
    property->HasGradientOpacity(0) && !property->GetDisableGradientOpacity(0) && surfaceBlend;
  bool gradients = shading || gradientOpacity;
  if (gradients && components > 1)
  {
    if (!in.WarnedGradients)
    {
      in.WarnedGradients = true;
      vtkWarningMacro("Shading and gradient opacity of multi-component data are not supported "
                      "yet: the volume is drawn without them");
    }
    gradients = false;
  }
  if (components > 1 && shaderBlend != SB_COMPOSITE)
  {
    vtkErrorMacro("Multi-component data is rendered in composite blend mode only (yet)");
    return;
  }
  // Pre-integration: composite blending of one-component data, both modes (the other blend
  // modes do not integrate the transfer function along the ray).
  const bool preIntegrate = this->PreIntegration && shaderBlend == SB_COMPOSITE && components == 1;
  if (this->PreIntegration && !preIntegrate && shaderBlend == SB_COMPOSITE &&
    !in.WarnedPreIntegration)
  {
    in.WarnedPreIntegration = true;
    vtkWarningMacro("Pre-integration is not supported yet for multi-component data: the volume "
                    "is drawn post-classified");
  }
  // Ghost texels of a brick beyond the samples' support: one for gradients; three for
  // isosurfaces, whose crossing search spans a slab that may reach past the brick, and for
  // pre-integration, which samples the slab's two ends.
  const int ghostTexels = shaderBlend == SB_ISOSURFACE || preIntegrate ? 3 : 1;
  // Isosurfaces: the property's iso values, ascending (at most 8); none draws nothing, uploads
  // nothing.
  std::vector<double> isoValues;
  if (shaderBlend == SB_ISOSURFACE)
  {
    vtkContourValues* contours = property->GetIsoSurfaceValues();
    for (int i = 0; contours && i < contours->GetNumberOfContours(); ++i)
    {
      if (std::isfinite(contours->GetValue(i)))
      {
        isoValues.push_back(contours->GetValue(i));
      }
    }
    std::sort(isoValues.begin(), isoValues.end());
    if (isoValues.empty())
    {
      stats->SetRendered(true); // an isosurface with no values: a correct, empty picture
      this->EmptyResults(ren, true);
      return;
    }
    if (isoValues.size() > 8)
    {
      vtkWarningMacro(<< isoValues.size() << " iso values: the first 8 (ascending) are drawn");
      isoValues.resize(8);
    }
  }

  win->MakeCurrent();
  in.Context = win;
  vtkOpenGLState* state = win->GetState();
  vtkOpenGLState::ScopedglActiveTexture activeTextureSaver(state);
  const int interpolation = property->GetInterpolationType();

  // The volume's layout in bricks (one when it fits; in the axis-aligned mode bricks of stacks
  // are only used above the stacks' limits or the budget). Each mode holds only its own volume
  // textures: the 3D bricks, the whole stacks, or the stack bricks.
  if (in.LayoutForStacks != axisAligned)
  {
    in.BrickCache->ReleaseGraphicsResources(win);
    in.LayoutForStacks = axisAligned;
    in.LayoutBudget = -1; // lay out again for this mode's limits
  }
  // The region of interest's boundary (rebuilt when the region changed).
  if (!in.UpdateRegion())
  {
    vtkErrorMacro("The region of interest cannot be used: " << in.TakeHelperError());
    return;
  }
  if (!this->PrepareBricks(win, scalars, cellData, texDims, axisAligned) ||
    !this->UploadTables(win, property, components, componentMode))
  {
    return;
  }
  const bool stackBricks = axisAligned && in.Layout->GetNumberOfBricks() > 1;
  if (!axisAligned || stackBricks)
  {
    in.ReleaseStacks();
  }
  else if (in.BrickCache->GetNumberOfResidentBricks() > 0)
  {
    in.BrickCache->ReleaseGraphicsResources(win);
  }
  this->ClassifyBlocks(shaderBlend, isoValues.data(), static_cast<int>(isoValues.size()),
    componentMode == COMPONENTS_INDEPENDENT ? components : 2, preIntegrate);
  // The table every pass can sample (a sampler never points at an empty unit).
  const int firstTable = componentMode == COMPONENTS_DEPENDENT_RGBA ? 3 : 0;
  const double unitDistance = property->GetScalarOpacityUnitDistance(0);

  // Slice geometry: view-aligned slices on the world lattice, or the stacks' quads.
  SliceFrame frame;
  int slices = SLICES_NONE;
  frame.FrontToBack = !axisAligned && this->EarlyTermination &&
    (shaderBlend == SB_COMPOSITE || shaderBlend == SB_ISOSURFACE);
  in.Reduction = this->InteractiveReduction(vol);
  stats->SetSliceReduction(in.Reduction);
  in.StillSlicesPerVoxel = this->SlicesPerVoxel > 0.0 ? this->SlicesPerVoxel : 1.0;
  if (this->SlicesPerVoxel <= 0.0 && shaderBlend == SB_COMPOSITE && components == 1)
  {
    // The fewest slices that meet the target error for this data and transfer function.
    in.SliceCount->SetInput(input, scalars, cellData);
    in.SliceCount->SetVolumeProperty(property);
    in.SliceCount->SetTargetError(this->TargetError);
    in.SliceCount->SetPreIntegration(preIntegrate);
    in.SliceCount->SetAxisAligned(axisAligned);
    in.SliceCount->SetStackBlendBand(this->StackBlendBand);
    // An interactive frame (fewer slices for the allocated time) keeps the view of the last
    // estimate: a view moving into new cells is estimated when the motion stops.
    const bool interactive = in.Reduction < 1.0;
    if (!interactive || in.SliceCount->GetBuildCount() == 0)
    {
      double view[3];
      EstimatorViewDirection(ren->GetActiveCamera(), vol, input, view);
      if (vtkMath::Norm(view) > 0.0)
      {
        in.SliceCount->SetViewDirection(view);
      }
      else
      {
        in.SliceCount->ClearViewDirection(); // the eye at the volume's centre
      }
    }
    const int estimates = in.SliceCount->GetBuildCount();
    if (!in.SliceCount->Update())
    {
      vtkErrorMacro("The slice count cannot be chosen: " << in.TakeHelperError());
      return;
    }
    in.StillSlicesPerVoxel = in.SliceCount->GetSlicesPerVoxel();
    stats->SetSlicesChosen(true);
    stats->SetSlicesEstimated(in.SliceCount->GetBuildCount() != estimates);
    stats->SetEstimatedError(in.SliceCount->GetEstimatedError());
  }
  stats->SetSlicesPerVoxel(in.StillSlicesPerVoxel);
  if (this->PrepareFrame(vol, input, dims, frame))
  {
    slices = axisAligned ? this->BuildStacks(ren, input, texDims, cellData, interpolation, frame)
                         : this->BuildSlices(ren, frame);
  }
  // The pre-integrated table holds segments of the full-quality slice spacing (interactive
  // frames with fewer slices correct its entries for their longer slabs, as for every slab
  // whose length is not the table's): a camera move or an interaction rebuilds nothing.
  if (slices == SLICES_READY && preIntegrate &&
    !this->UploadPreIntegratedTable(win, property, frame.Spacing / in.Reduction))
  {
    return;
  }
  if (slices == SLICES_READY && axisAligned && !stackBricks && frame.NumberOfPasses == 2)
  {
    // Two stacks near a switch that the budget cannot hold together: the major one alone.
    const double stackBytes = static_cast<double>(scalars->GetNumberOfTuples()) * components *
      vtkScalarTextureEncoder::BytesPerTexelForType(scalars->GetDataType());
    if (2.0 * stackBytes > static_cast<double>(this->MaxMemoryInBytes))
    {
      if (!in.WarnedStackBudget)
      {
        in.WarnedStackBudget = true;
        vtkWarningMacro("MaxMemoryInBytes " << this->MaxMemoryInBytes << " holds one stack of "
                                            << static_cast<long long>(stackBytes)
                                            << " bytes, not two: near a stack switch only the "
                                               "major stack is drawn (the image may jump there)");
      }
      frame.NumberOfPasses = 1;
      frame.SecondWeight = 0.0;
      stats->SetSecondStackWeight(0.0);
    }
  }
  if (slices == SLICES_READY && stackBricks)
  {
    slices = this->SplitStacksIntoBricks(ren, cellData, frame);
  }
  if (slices == SLICES_READY && axisAligned && !stackBricks)
  {
    int required = 0;
    for (int p = 0; p < frame.NumberOfPasses; ++p)
    {
      required |= 1 << frame.Passes[p].Axis;
    }
    if (!this->EnsureStacks(scalars, cellData, texDims, required))
    {
      slices = SLICES_FAILED;
    }
  }
  // The gradient-opacity table spans the encoded data's range: made once the encoders hold it.
  if (slices == SLICES_READY && gradients &&
    !this->UploadGradientTable(win, property, gradientOpacity))
  {
    slices = SLICES_FAILED;
  }
  stats->SetVolumeTextureBytes(
    axisAligned && !stackBricks ? in.ResidentStackBytes() : in.BrickCache->GetResidentBytes());
  if (slices != SLICES_READY)
  {
    stats->SetRendered(slices == SLICES_NONE);
    if (slices == SLICES_NONE)
    {
      this->EmptyResults(ren, shaderBlend == SB_ISOSURFACE);
    }
    return;
  }
  vtkCamera* camera = ren->GetActiveCamera();
  const double* box = frame.Box;
  const double* slicingBox = frame.SlicingBox;
  const double* crop = frame.Crop;
  const double(&inverse)[3][3] = frame.Inverse;
  const double* centre = frame.Centre;
  const int numberOfPlanes = frame.NumberOfPlanes;

  // Viewport.
  int width = 0, height = 0, originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &originX, &originY);
  if (width < 1 || height < 1)
  {
    return;
  }

  // State we change, restored on every return path below.
  FrameStateGuard stateGuard(state);

  // GPU time of our own passes (skipped when the application has a time query running).
  GLint activeQuery = 0;
  glGetQueryiv(GL_TIME_ELAPSED, GL_CURRENT_QUERY, &activeQuery);
  const bool timing = activeQuery == 0;
  if (timing)
  {
    if (!in.TimerQuery)
    {
      glGenQueries(1, &in.TimerQuery);
    }
    glBeginQuery(GL_TIME_ELAPSED, in.TimerQuery);
  }

  // The opaque pass's depth, for occlusion by geometry.
  // Under dual depth peeling the pass's depths bound every ray (opaque geometry included); each
  // segment a call draws is sliced and resolved into a target of its own, then written the way
  // the pass takes it.
  vtkDualDepthPeelingPass* peeling = FindPeelingPass(vol);
  const int peelStage = peeling ? PeelingPassStage::Of(peeling) : 0;
  const int segments = peelStage == 1 || peelStage == 2 ? 2 : 1;
  const bool useDepth =
    this->CaptureSceneDepth(win, width, height, originX, originY, peelStage != 0);

  // The values every pass shares: camera terms, the box maps, the planes.
  const CameraTerms cam(ren, camera, centre);
  vtkMatrix4x4 *wcvc = cam.WCVC, *vcdc = cam.VCDC;
  vtkMatrix4x4* mcdc = cam.MCDC;
  const double *eye = cam.Eye, *dop = cam.Dop, *eyeModel = cam.EyeModel;
  const float *eyeF = cam.EyeF, *dopF = cam.DopF;
  const double nearDistance = cam.Near, farDistance = cam.Far;
  // A perspective eye inside the region of interest starts its rays' first part (the peeled
  // crossings begin at the eye; a parallel view has the whole line).
  const bool eyeInRegion =
    frame.Region && !camera->GetParallelProjection() && in.EyeInRegion(frame.PropMatrix, eye);
  // Volume box -> world directions, the kept box, volume box -> texture coordinates (point
  // samples at texel centres), slicing box -> volume box (view-aligned).
  float boxScale[3] = { 1, 1, 1 }, boxShift[3] = { 0, 0, 0 }, low[3], high[3], rows[3][3],
        texScale[3], texShift[3];
  for (int r = 0; r < 3; ++r)
  {
    const double extentWidth = box[2 * r + 1] - box[2 * r];
    if (!axisAligned)
    {
      boxScale[r] = static_cast<float>((slicingBox[2 * r + 1] - slicingBox[2 * r]) / extentWidth);
      boxShift[r] = static_cast<float>((slicingBox[2 * r] - box[2 * r]) / extentWidth);
    }
    low[r] = static_cast<float>((crop[2 * r] - box[2 * r]) / extentWidth);
    high[r] = static_cast<float>((crop[2 * r + 1] - box[2 * r]) / extentWidth);
    for (int c = 0; c < 3; ++c)
    {
      rows[r][c] = static_cast<float>(inverse[r][c] / extentWidth);
    }
    const int texels = texDims[r];
    texScale[r] = cellData ? 1.0f : static_cast<float>((texels - 1.0) / texels);
    texShift[r] = cellData ? 0.0f : static_cast<float>(0.5 / texels);
  }
  // Clipping planes, for the per-pixel chord (the geometry clips the polygons).
  float planes[8][4];
  int shaderPlanes = 0;
  if (numberOfPlanes > 8 && !in.WarnedPlanes)
  {
    in.WarnedPlanes = true;
    vtkWarningMacro(<< numberOfPlanes << " clipping planes: the slabs at the cut are sized "
                    << "for the first 8 only");
  }
  for (int i = 0; i < numberOfPlanes && shaderPlanes < 8; ++i)
  {
    vtkPlane* plane = this->ClippingPlanes->GetItem(i);
    double normal[3], origin[3];
    plane->GetNormal(normal);
    plane->GetOrigin(origin);
    const double length = vtkMath::Norm(normal);
    if (!(length > 0.0))
    {
      continue;
    }
    for (int c = 0; c < 3; ++c)
    {
      planes[shaderPlanes][c] = static_cast<float>(normal[c] / length);
    }
    planes[shaderPlanes][3] = static_cast<float>(
      -((origin[0] - centre[0]) * normal[0] + (origin[1] - centre[1]) * normal[1] +
        (origin[2] - centre[2]) * normal[2]) /
      length);
    ++shaderPlanes;
  }
  // Texel value -> data value (the encoder) -> transfer-function table coordinate (adaptor), for
  // every component that is looked up; per component unit distance and weight.
  float valueToTables[4][2] = { { 0, 0 }, { 0, 0 }, { 0, 0 }, { 0, 0 } };
  float unitDistances[4] = { 1, 1, 1, 1 }, weights[4] = { 0, 0, 0, 0 };
  for (int i = 0; i < 4; ++i)
  {
    if (!in.TableTextures[i]->GetHandle() || in.TableTextures[i]->GetContext() != win ||
      i >= components)
    {
      continue;
    }
    const double vScale = in.Encoders[i]->GetValueScale();
    const double vShift = in.Encoders[i]->GetValueShift();
    double tScale, tShift;
    in.Adaptors[i]->GetTextureCoordinateTransform(tScale, tShift);
    valueToTables[i][0] = static_cast<float>(vScale * tScale);
    valueToTables[i][1] = static_cast<float>(vShift * tScale + tShift);
    unitDistances[i] = static_cast<float>(property->GetScalarOpacityUnitDistance(i));
    weights[i] = static_cast<float>(property->GetComponentWeight(i));
  }
  const float* valueToTable = valueToTables[0];
  const double vScale = in.Encoders[0]->GetValueScale(), vShift = in.Encoders[0]->GetValueShift();

  state->PushFramebufferBindings();
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_CULL_FACE);
  state->vtkglDepthMask(GL_FALSE);
  // Every target before any texture is activated (allocating binds on the active unit).
  const bool twoStacks = frame.NumberOfPasses == 2;
  bool ok = Internals::EnsureTarget(win, in.ChordTexture, in.ChordFBO, width, height) &&
    Internals::EnsureTarget(win, in.AccumulationTexture, in.AccumulationFBO, width, height) &&
    (!twoStacks ||
      Internals::EnsureTarget(win, in.AccumulationTexture2, in.AccumulationFBO2, width, height));
  // Isosurfaces kept as float results also keep the front-most crossing's depth.
  const bool keepDepth = shaderBlend == SB_ISOSURFACE && this->KeepFloatResult;
  ok = ok && (!keepDepth || Internals::AllocateTarget(win, in.IsoDepthTexture, width, height));
  const bool terminate = frame.FrontToBack;
  if (ok && terminate)
  {
    vtkTextureObject* depth = in.TerminationDepth;
    if (depth->GetContext() != win || static_cast<int>(depth->GetWidth()) != width ||
      static_cast<int>(depth->GetHeight()) != height || !depth->GetHandle())
    {
      depth->ReleaseGraphicsResources(win);
      depth->SetContext(win);
      depth->SetWrapS(vtkTextureObject::ClampToEdge);
      depth->SetWrapT(vtkTextureObject::ClampToEdge);
      ok = depth->AllocateDepth(width, height, vtkTextureObject::Float32);
    }
    if (ok)
    {
      in.TerminationFBO->SetContext(win);
      in.TerminationFBO->Bind(GL_FRAMEBUFFER);
      in.TerminationFBO->AddDepthAttachment(depth);
      in.TerminationFBO->DeactivateDrawBuffers();
      ok = in.TerminationFBO->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
    }
    if (ok && !in.Terminate)
    {
      in.Terminate.reset(
        new vtkOpenGLQuadHelper(win, vtkTextureSliceResolveVS, vtkTextureSliceTerminateFS, ""));
    }
    ok = ok && in.Terminate->Program && in.Terminate->Program->GetCompiled();
  }
  if (ok && !in.Chords)
  {
    in.Chords.reset(new vtkOpenGLQuadHelper(
      win, vtkTextureSliceResolveVS, WithDefines(vtkTextureSliceChordFS, 0).c_str(), ""));
  }
  int slicesDrawn = 0, stacksDrawn = 0;
  vtkIdType verticesDrawn = 0;
  // Every pass (stack) of every segment of the rays (one, or under depth peeling two).
  for (int run = 0; run < segments * frame.NumberOfPasses && ok; ++run)
  {
    const int segment = run / frame.NumberOfPasses;
    const int p = run % frame.NumberOfPasses;
    const SliceFrame::Pass& pass = frame.Passes[p];
    const float normalF[3] = { static_cast<float>(pass.Normal[0]),
      static_cast<float>(pass.Normal[1]), static_cast<float>(pass.Normal[2]) };
    auto setFrameUniforms = [&](vtkShaderProgram* program, bool inPlaneOrder)
    {
      // The slice shader of a stack takes box coordinates in its texture order: in-plane axes
      // first, then the slicing axis.
      int order[3] = { 0, 1, 2 };
      if (inPlaneOrder)
      {
        vtkAxisAlignedSliceGeometry::GetInPlaneAxes(pass.Axis, order[0], order[1]);
        order[2] = pass.Axis;
      }
      program->SetUniform3f("directionToBox0", rows[order[0]]);
      program->SetUniform3f("directionToBox1", rows[order[1]]);
      program->SetUniform3f("directionToBox2", rows[order[2]]);
      program->SetUniform3f("sliceNormalWC", normalF);
      program->SetUniform3f("eyeWC", eyeF);
      program->SetUniform3f("viewDirectionWC", dopF);
      program->SetUniformi("parallelProjection", camera->GetParallelProjection() ? 1 : 0);
    };

    // Pass 1: every pixel's chord through the volume, along this pass's slice normal.
    in.ChordFBO->Bind(GL_FRAMEBUFFER);
    in.ChordFBO->ActivateDrawBuffer(0);
    vtkShaderProgram* chords = this->BeginChordPass(
      win, useDepth, peeling, peelStage, segments == 2 ? segment : 0, vol, width, height);
    ok = chords != nullptr;
    if (!ok)
    {
      break;
    }
    setFrameUniforms(chords, false);
    SetChordCameraUniforms(chords, wcvc, vcdc, nearDistance, farDistance);
    const float centreInBox[3] = { 0.5f, 0.5f, 0.5f }; // the model origin is the box centre
    chords->SetUniform3f("boxOfOrigin", centreInBox);
    chords->SetUniform3f("boxLow", low);
    chords->SetUniform3f("boxHigh", high);
    chords->SetUniformi("numberOfClipPlanes", shaderPlanes);
    if (shaderPlanes > 0)
    {
      chords->SetUniform4fv("clipPlanes", shaderPlanes, planes);
    }
    in.Chords->Render();
    in.DepthTexture->Deactivate();

    // Pass 1b: the region of interest's crossings at every pixel, along this pass's normal.
    int regionLayers = 0;
    if (frame.Region)
    {
      regionLayers = this->PeelRegion(win, frame, mcdc, pass.Normal, eyeModel, dop,
        camera->GetParallelProjection() != 0, eyeInRegion, width, height);
      ok = regionLayers >= 0;
      if (!ok)
      {
        break;
      }
      stats->SetRegionLayers(std::max(stats->GetRegionLayers(), regionLayers));
    }

    // Pass 2: the slices, back to front, into this pass's float accumulation target.
    vtkOpenGLFramebufferObject* target = p == 0 ? in.AccumulationFBO : in.AccumulationFBO2;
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
    if (terminate)
    {
      // Front to back: premultiplied UNDER (the same picture as OVER back to front), tested
      // against the termination depth (cleared to far; the slices lie at 0.5).
      state->vtkglBlendEquation(GL_FUNC_ADD);
      state->vtkglBlendFuncSeparate(GL_ONE_MINUS_DST_ALPHA, GL_ONE, GL_ONE_MINUS_DST_ALPHA, GL_ONE);
      target->AddDepthAttachment(in.TerminationDepth);
      state->vtkglDepthMask(GL_TRUE);
      state->vtkglClearDepth(1.0);
      state->vtkglClear(GL_DEPTH_BUFFER_BIT);
      state->vtkglDepthMask(GL_FALSE);
      state->vtkglEnable(GL_DEPTH_TEST);
      state->vtkglDepthFunc(GL_LESS);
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
    const bool depthTarget = keepDepth && p == 0;
    if (depthTarget)
    {
      // The second target: the front-most crossing's view depth, MIN-blended (GL 4.0's
      // per-buffer blending; buffer 1 is set back to buffer 0's state after the draw).
      target->AddColorAttachment(1, in.IsoDepthTexture);
      target->ActivateDrawBuffers(2);
      const float far[4] = { 1e30f, 0.0f, 0.0f, 0.0f };
      glClearBufferfv(GL_COLOR, 1, far);
      glBlendEquationi(1, GL_MIN);
      glBlendFunci(1, GL_ONE, GL_ONE);
    }

    vtkShaderProgram* program = win->GetShaderCache()->ReadyShaderProgram(
      in.Shader(in.SliceVS, vtkTextureSliceVS, axisAligned ? VARIANT_AXIS_ALIGNED : 0).c_str(),
      in.Shader(in.SliceFS, vtkTextureSliceFS,
          (components > 1 ? VARIANT_MULTI_COMPONENT : 0) |
            (axisAligned ? VARIANT_AXIS_ALIGNED : 0) |
            (shaderBlend == SB_ISOSURFACE ? VARIANT_ISOSURFACE : 0) |
            (gradients ? VARIANT_GRADIENTS : 0) | (pass.UseRegions ? VARIANT_REGIONS : 0) |
            (preIntegrate ? VARIANT_PREINTEGRATION : 0) |
            (frame.Region ? VARIANT_REGION_OF_INTEREST : 0))
        .c_str(),
      "");
    ok = program != nullptr;
    if (!ok)
    {
      break;
    }
    program->SetUniformMatrix("MCDCMatrix", mcdc);
    program->SetUniformi("constantDepth", terminate ? 1 : 0);
    setFrameUniforms(program, axisAligned);
    if (axisAligned)
    {
      int u, v;
      vtkAxisAlignedSliceGeometry::GetInPlaneAxes(pass.Axis, u, v);
      const float stackScale[3] = { texScale[u], texScale[v], 1.0f };
      const float stackShift[3] = { texShift[u], texShift[v], 0.0f };
      program->SetUniform3f("texScale", stackScale);
      program->SetUniform3f("texShift", stackShift);
      const int a = pass.Axis;
      const float layerMap[2] = { static_cast<float>(cellData ? texDims[a] : texDims[a] - 1),
        cellData ? -0.5f : 0.0f };
      program->SetUniform2f("layerMap", layerMap);
      program->SetUniformf("layerCount", static_cast<float>(texDims[a]));
      program->SetUniformf("layerBase", 0.0f);
      program->SetUniformi("nearestPlanes", interpolation == VTK_NEAREST_INTERPOLATION ? 1 : 0);
      program->SetUniform2f("quadRange", pass.QuadRange);
      program->SetUniformf("nearDistance", static_cast<float>(nearDistance));
    }
    else
    {
      program->SetUniform3f("texScale", texScale);
      program->SetUniform3f("texShift", texShift);
      // The near plane's offset along the normal, from the volume centre.
      double nearPoint[3];
      for (int c = 0; c < 3; ++c)
      {
        nearPoint[c] = eye[c] + nearDistance * dop[c] - centre[c];
      }
      program->SetUniformf("nearPlane", static_cast<float>(vtkMath::Dot(pass.Normal, nearPoint)));
      // The slice lattice's phase relative to the volume centre, for the membership test.
      const double phase = -std::fmod(vtkMath::Dot(pass.Normal, centre), pass.Spacing);
      program->SetUniformf("latticePhase", static_cast<float>(phase));
    }
    if (pass.UseRegions)
    {
      // The pixel's ray from the camera's own terms (as the chord pass), for the membership test.
      SetPixelRayUniforms(program, wcvc, vcdc);
      const float viewportSize[2] = { static_cast<float>(width), static_cast<float>(height) };
      program->SetUniform2f("viewportSize", viewportSize);
    }
    program->SetUniform3f("boxCoordScale", boxScale);
    program->SetUniform3f("boxCoordShift", boxShift);
    program->SetUniform2f("valueToTable", valueToTable);
    program->SetUniformi("numberOfComponents", components);
    program->SetUniformi("componentMode", componentMode);
    program->SetUniform2fv("valueToTables", 4, valueToTables);
    program->SetUniform1fv("unitDistances", 4, unitDistances);
    program->SetUniform1fv("componentWeights", 4, weights);
    const double* range = in.Encoders[0]->GetFiniteRange();
    const double w = range[1] > range[0] ? range[1] - range[0] : 1.0;
    const float valueToUnit[2] = { static_cast<float>(vScale / w),
      static_cast<float>((vShift - range[0]) / w) };
    program->SetUniform2f("valueToUnit", valueToUnit);
    const double* avg = this->GetAverageIPScalarRange();
    const float averageRange[2] = { static_cast<float>(std::max(-1e30, (avg[0] - range[0]) / w)),
      static_cast<float>(std::min(1e30, (avg[1] - range[0]) / w)) };
    program->SetUniform2f("averageRange", averageRange);
    if (shaderBlend == SB_ISOSURFACE)
    {
      float isoTexels[8] = { 0, 0, 0, 0, 0, 0, 0, 0 };
      for (size_t i = 0; i < isoValues.size(); ++i)
      {
        isoTexels[i] = static_cast<float>((isoValues[i] - vShift) / vScale);
      }
      program->SetUniformi("numberOfIsoValues", static_cast<int>(isoValues.size()));
      program->SetUniform1fv("isoValues", 8, isoTexels);
    }
    program->SetUniformf("sliceSpacing", static_cast<float>(pass.Spacing));
    if (preIntegrate)
    {
      // Texel value -> data value -> the pre-integrated table's coordinate.
      double scale, shift;
      assert(in.PreAdaptor && "the pre-integrated table is uploaded before the draw");
      in.PreAdaptor->GetPreIntegratedCoordinateTransform(scale, shift);
      const float valueToPreTable[2] = { static_cast<float>(vScale * scale),
        static_cast<float>(vShift * scale + shift) };
      program->SetUniform2f("valueToPreTable", valueToPreTable);
      program->SetUniformf(
        "preIntegrationLength", static_cast<float>(in.PreAdaptor->GetSampleDistance()));
    }
    program->SetUniformf("unitDistance", static_cast<float>(unitDistance));
    program->SetUniformi("blendMode", shaderBlend);
    if (gradients && axisAligned) // view-aligned: per brick, below
    {
      this->SetGradientUniforms(
        program, ren, property, frame, pass.Axis, texDims, cellData, gradientOpacity, shading);
    }

    // The volume: this pass's stack on a unit of its own (the view-aligned bricks are bound one
    // after the other below).
    int stackUnit = -1;
    GLint previousStack = 0;
    if (axisAligned)
    {
      stackUnit = state->GetTextureUnitManager()->Allocate();
      ok = stackUnit >= 0;
      if (!ok)
      {
        break;
      }
      state->vtkglActiveTexture(GL_TEXTURE0 + stackUnit);
      glGetIntegerv(GL_TEXTURE_BINDING_2D_ARRAY, &previousStack);
      if (!stackBricks)
      {
        glBindTexture(GL_TEXTURE_2D_ARRAY, in.Stacks[pass.Axis].Handle);
        const GLint filter = interpolation == VTK_NEAREST_INTERPOLATION ? GL_NEAREST : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, filter);
      }
      program->SetUniformi("stackTexture", stackUnit);
    }
    in.ChordTexture->Activate();
    program->SetUniformi("chords", in.ChordTexture->GetTextureUnit());
    if (frame.Region)
    {
      in.RegionLayers[0]->Activate();
      program->SetUniformi("regionLayers0", in.RegionLayers[0]->GetTextureUnit());
      in.RegionLayers[1]->Activate();
      program->SetUniformi("regionLayers1", in.RegionLayers[1]->GetTextureUnit());
      program->SetUniformi("regionLayerCount", regionLayers);
    }
    if (gradients)
    {
      in.GradientTable->Activate();
      program->SetUniformi("gradientOpacityTable", in.GradientTable->GetTextureUnit());
    }
    if (preIntegrate)
    {
      in.PreIntegratedTexture->Activate();
      program->SetUniformi("preIntegratedTable", in.PreIntegratedTexture->GetTextureUnit());
    }
    const char* samplers[4] = { "transferFunction", "transferFunction1", "transferFunction2",
      "transferFunction3" };
    in.TableTextures[firstTable]->Activate();
    for (int i = 0; i < 4; ++i)
    {
      // Tables of this render; a sampler without one shares the first table's unit.
      const bool own = i != firstTable && i < components && in.TableTextures[i]->GetHandle() &&
        in.TableTextures[i]->GetContext() == win;
      if (own)
      {
        in.TableTextures[i]->Activate();
      }
      program->SetUniformi(samplers[i],
        (own || i == firstTable ? in.TableTextures[i] : in.TableTextures[firstTable])
          ->GetTextureUnit());
    }

    if (program != in.LastSliceProgram)
    {
      in.VAO->ShaderProgramChanged(); // before Bind(): it drops the old program's bindings
      in.LastSliceProgram = program;
    }
    in.VAO->Bind();
    // A vec3 per vertex.
    auto attribute =
      [&](vtkOpenGLBufferObject* vbo, const std::vector<float>& values, const char* name)
    {
      vbo->Upload(values, vtkOpenGLBufferObject::ArrayBuffer);
      in.VAO->AddAttributeArray(program, vbo, name, 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
    };
    attribute(in.PositionVBO, pass.Positions, "vertexMC");
    attribute(in.BoxCoordVBO, pass.BoxCoords, "boxCoord");
    if (axisAligned && shaderBlend != SB_ISOSURFACE) // isosurfaces do not use the planes
    {
      attribute(in.PlanesVBO, pass.Planes, "planes");
    }
    if (pass.UseRegions) // each vertex's region (or brick), for the membership test
    {
      attribute(in.RegionLowVBO, pass.RegionLow, "regionLow");
      attribute(in.RegionHighVBO, pass.RegionHigh, "regionHigh");
    }
    const vtkIdType numVertices = static_cast<vtkIdType>(pass.Positions.size() / 3);
    if (axisAligned && !stackBricks)
    {
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(numVertices));
    }
    else if (axisAligned)
    {
      // Stack bricks, back to front: each brick's stack for this axis on the pass's unit, its
      // in-plane texture map, its layers and its box for the membership test.
      const int a = pass.Axis;
      int u, v;
      vtkAxisAlignedSliceGeometry::GetInPlaneAxes(a, u, v);
      const int order[3] = { u, v, a };
      long long uploaded = 0;
      int evicted = 0, uploads = 0;
      const double phase = std::fmod(static_cast<double>(pass.QuadRange[0]), pass.Spacing);
      program->SetUniformf("latticePhase", static_cast<float>(phase));
      for (const SliceFrame::Pass::Draw& draw : pass.Draws)
      {
        int first[3], last[3];
        in.Layout->GetBrickTexels(draw.Brick, ghostTexels, first, last);
        const int key = 4 * draw.Brick + a;
        const bool resident = in.BrickCache->IsResident(key);
        const unsigned int handle =
          in.BrickCache->AcquireStack(win, key, a, first, last, uploaded, evicted);
        if (!handle)
        {
          ok = false;
          break;
        }
        uploads += resident ? 0 : 1;
        state->vtkglActiveTexture(GL_TEXTURE0 + stackUnit);
        glBindTexture(GL_TEXTURE_2D_ARRAY, handle);
        const GLint filter = interpolation == VTK_NEAREST_INTERPOLATION ? GL_NEAREST : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, filter);
        int brickDims[3], gradientDims[3];
        for (int c = 0; c < 3; ++c)
        {
          brickDims[c] = last[c] - first[c] + 1;
          gradientDims[c] = c == a ? texDims[c] : brickDims[c];
        }
        float validLow[3], validHigh[3];
        TexelBox(first, last, texDims, cellData, box, order, validLow, validHigh);
        const float stackScale[3] = { static_cast<float>(
                                        (box[2 * u + 1] - box[2 * u]) / brickDims[u]),
          static_cast<float>((box[2 * v + 1] - box[2 * v]) / brickDims[v]), 1.0f };
        const float stackShift[3] = { static_cast<float>(
                                        ((cellData ? 0.0 : 0.5) - first[u]) / brickDims[u]),
          static_cast<float>(((cellData ? 0.0 : 0.5) - first[v]) / brickDims[v]), 0.0f };
        program->SetUniform3f("texScale", stackScale);
        program->SetUniform3f("texShift", stackShift);
        const float layerMap[2] = { static_cast<float>(cellData ? texDims[a] : texDims[a] - 1),
          static_cast<float>((cellData ? -0.5 : 0.0) - first[a]) };
        program->SetUniform2f("layerMap", layerMap);
        program->SetUniformf("layerCount", static_cast<float>(brickDims[a]));
        program->SetUniformf("layerBase", static_cast<float>(first[a]));
        program->SetUniform3f("brickLow", validLow);
        program->SetUniform3f("brickHigh", validHigh);
        if (gradients)
        {
          this->SetGradientUniforms(
            program, ren, property, frame, a, gradientDims, cellData, gradientOpacity, shading);
        }
        glDrawArrays(
          GL_TRIANGLES, static_cast<GLint>(draw.First), static_cast<GLsizei>(draw.Count));
      }
      stats->SetVolumeBytesUploaded(stats->GetVolumeBytesUploaded() + uploaded);
      stats->SetBricksUploaded(stats->GetBricksUploaded() + uploads);
      stats->SetBricksEvicted(stats->GetBricksEvicted() + evicted);
      stats->SetVolumeTextureBytes(in.BrickCache->GetResidentBytes());
    }
    else
    {
      // Termination tests between draws pay where pixels do terminate: when the last frame had
      // at least 1% of the viewport's pixels terminate (or this is the first such frame).
      const bool testTermination = terminate &&
        (in.LastTerminatedPixels < 0 ||
          in.LastTerminatedPixels * 100 >= static_cast<vtkIdType>(width) * height);
      // Brick by brick, back to front: each brick's texture (uploaded now if it is not
      // resident; the cache may evict bricks drawn before) and its map from box to texture
      // coordinates.
      // The termination test: pixels that reached the threshold get depth 0 (after the last
      // draw counted: the statistics' TerminatedPixels).
      bool counted = false;
      auto runTermination = [&](bool count)
      {
        if (count)
        {
          if (!in.SamplesQuery)
          {
            glGenQueries(1, &in.SamplesQuery);
          }
          glBeginQuery(GL_SAMPLES_PASSED, in.SamplesQuery);
        }
        in.VAO->Release();
        in.TerminationFBO->Bind(GL_FRAMEBUFFER);
        state->vtkglDisable(GL_BLEND);
        state->vtkglDepthFunc(GL_ALWAYS);
        state->vtkglDepthMask(GL_TRUE);
        win->GetShaderCache()->ReadyShaderProgram(in.Terminate->Program);
        in.AccumulationTexture->Activate();
        in.Terminate->Program->SetUniformi(
          "accumulation", in.AccumulationTexture->GetTextureUnit());
        in.Terminate->Program->SetUniformf(
          "threshold", static_cast<float>(this->EarlyTerminationOpacity));
        in.Terminate->Render();
        in.AccumulationTexture->Deactivate();
        if (count)
        {
          glEndQuery(GL_SAMPLES_PASSED);
          GLuint samples = 0;
          glGetQueryObjectuiv(in.SamplesQuery, GL_QUERY_RESULT, &samples);
          stats->SetTerminatedPixels(static_cast<vtkIdType>(samples));
          in.LastTerminatedPixels = static_cast<vtkIdType>(samples);
        }
        state->vtkglDepthMask(GL_FALSE);
        state->vtkglDepthFunc(GL_LESS);
        state->vtkglEnable(GL_BLEND);
        target->Bind(GL_FRAMEBUFFER);
        if (depthTarget)
        {
          target->ActivateDrawBuffers(2);
        }
        else
        {
          target->ActivateDrawBuffer(0);
        }
        win->GetShaderCache()->ReadyShaderProgram(program);
        in.VAO->Bind();
      };
      long long uploaded = 0;
      int evicted = 0, uploads = 0, occluded = 0, skippedBrick = -1;
      for (const SliceFrame::Pass::Draw& draw : pass.Draws)
      {
        if (draw.Brick == skippedBrick)
        {
          continue;
        }
        // A later brick, front to back, with the termination depth up to date: its box is
        // queried first, and a brick whose every pixel has terminated is skipped whole.
        if (testTermination && &draw != &pass.Draws.front() && draw.Brick != (&draw - 1)->Brick)
        {
          const bool visible = this->BrickVisible(win, draw.Brick, frame, mcdc);
          win->GetShaderCache()->ReadyShaderProgram(program);
          in.VAO->Bind();
          if (!visible)
          {
            skippedBrick = draw.Brick;
            ++occluded;
            continue;
          }
        }
        int first[3], last[3];
        in.Layout->GetBrickTexels(draw.Brick, ghostTexels, first, last);
        const int key = 4 * draw.Brick + 3; // (stack bricks use 4 * brick + axis)
        const bool resident = in.BrickCache->IsResident(key);
        vtkTextureObject* brick = in.BrickCache->Acquire(win, key, first, last, uploaded, evicted);
        if (!brick)
        {
          ok = false;
          break;
        }
        uploads += resident ? 0 : 1;
        int brickDims[3];
        float brickScale[3], brickShift[3];
        for (int a = 0; a < 3; ++a)
        {
          brickDims[a] = last[a] - first[a] + 1;
          brickScale[a] = static_cast<float>((box[2 * a + 1] - box[2 * a]) / brickDims[a]);
          brickShift[a] = static_cast<float>(((cellData ? 0.0 : 0.5) - first[a]) / brickDims[a]);
        }
        program->SetUniform3f("texScale", brickScale);
        program->SetUniform3f("texShift", brickShift);
        // Where this brick's texture holds the field.
        const int xyz[3] = { 0, 1, 2 };
        float validLow[3], validHigh[3];
        TexelBox(first, last, texDims, cellData, box, xyz, validLow, validHigh);
        program->SetUniform3f("brickLow", validLow);
        program->SetUniform3f("brickHigh", validHigh);
        if (gradients)
        {
          this->SetGradientUniforms(
            program, ren, property, frame, -1, brickDims, cellData, gradientOpacity, shading);
        }
        // The brick on a unit of its own, that unit's binding put back after the draw.
        const int brickUnit = state->GetTextureUnitManager()->Allocate();
        if (brickUnit < 0)
        {
          ok = false;
          break;
        }
        state->vtkglActiveTexture(GL_TEXTURE0 + brickUnit);
        GLint previousBrick = 0;
        glGetIntegerv(GL_TEXTURE_BINDING_3D, &previousBrick);
        glBindTexture(GL_TEXTURE_3D, brick->GetHandle());
        const GLint filter = interpolation == VTK_NEAREST_INTERPOLATION ? GL_NEAREST : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
        program->SetUniformi("volumeTexture", brickUnit);
        glDrawArrays(
          GL_TRIANGLES, static_cast<GLint>(draw.First), static_cast<GLsizei>(draw.Count));
        state->vtkglActiveTexture(GL_TEXTURE0 + brickUnit);
        glBindTexture(GL_TEXTURE_3D, static_cast<GLuint>(previousBrick));
        state->GetTextureUnitManager()->Free(brickUnit);
        const bool lastDraw = &draw == &pass.Draws.back();
        if (terminate && (lastDraw || testTermination))
        {
          runTermination(lastDraw);
          counted = counted || lastDraw;
        }
      }
      if (terminate && !counted)
      {
        runTermination(true); // the last brick was occluded: count all the same
      }
      stats->SetVolumeBytesUploaded(uploaded);
      stats->SetBricksUploaded(uploads);
      stats->SetBricksEvicted(evicted);
      stats->SetBricksOccluded(occluded);
      stats->SetBricksDrawn(stats->GetBricksDrawn() - occluded);
      stats->SetBricksSkipped(stats->GetBricksSkipped() + occluded);
      stats->SetVolumeTextureBytes(in.BrickCache->GetResidentBytes());
      if (terminate)
      {
        state->vtkglDisable(GL_DEPTH_TEST);
        target->RemoveDepthAttachment();
      }
    }
    in.VAO->Release();
    if (depthTarget)
    {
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
      in.DepthResult->SetDimensions(width, height, 1);
      in.DepthResult->GetPointData()->SetScalars(depths);
      glBlendEquationi(1, GL_FUNC_ADD);
      if (terminate)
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

    in.ChordTexture->Deactivate();
    if (frame.Region)
    {
      in.RegionLayers[0]->Deactivate();
      in.RegionLayers[1]->Deactivate();
    }
    if (gradients)
    {
      in.GradientTable->Deactivate();
    }
    if (preIntegrate)
    {
      in.PreIntegratedTexture->Deactivate();
    }
    for (auto& table : in.TableTextures)
    {
      if (table->GetHandle() && table->GetTextureUnit() >= 0)
      {
        table->Deactivate();
      }
    }
    if (axisAligned)
    {
      state->vtkglActiveTexture(GL_TEXTURE0 + stackUnit);
      glBindTexture(GL_TEXTURE_2D_ARRAY, static_cast<GLuint>(previousStack));
      state->GetTextureUnitManager()->Free(stackUnit);
      stacksDrawn |= 1 << pass.Axis;
    }
    slicesDrawn += pass.Slices;
    verticesDrawn += numVertices;
    if (peeling && p == frame.NumberOfPasses - 1)
    {
      ok = ok &&
        this->Resolve(win, shaderBlend == SB_ISOSURFACE ? SB_COMPOSITE : shaderBlend, firstTable,
          valueToTable, twoStacks ? frame.SecondWeight : 0.0, width, height, 0, 0,
          in.SegmentTextures[segment], in.SegmentFBOs[segment]);
    }
  }
  if (ok)
  {
    stats->SetGradientsUsed(gradients);
    stats->SetSlicesDrawn(slicesDrawn);
    stats->SetVerticesDrawn(verticesDrawn);
    stats->SetStacksDrawn(stacksDrawn);
    if (axisAligned && !stackBricks)
    {
      stats->SetBricksDrawn(1);
      stats->SetNumberOfBricks(1);
    }
  }

  // Resolve: the float result (when kept) and the blend into VTK's framebuffer; under depth
  // peeling, the segments into the pass's targets.
  if (peeling)
  {
    state->PopFramebufferBindings();
    ok = ok && this->WritePeelSegments(win, peeling, vol, peelStage, segments, width, height);
  }
  else
  {
    ok = ok &&
      this->Resolve(win, shaderBlend == SB_ISOSURFACE ? SB_COMPOSITE : shaderBlend, firstTable,
        valueToTable, twoStacks ? frame.SecondWeight : 0.0, width, height, originX, originY);
    state->PopFramebufferBindings();
  }
  stats->SetPeelingStage(peelStage);

  if (timing)
  {
    glEndQuery(GL_TIME_ELAPSED);
    GLuint64 ns = 0;
    glGetQueryObjectui64v(in.TimerQuery, GL_QUERY_RESULT, &ns);
    stats->SetGPUTimeSeconds(static_cast<double>(ns) * 1e-9);
    in.FullFrameSeconds = stats->GetGPUTimeSeconds() / in.Reduction;
  }
  if (!ok)
  {
    vtkErrorMacro("The slicing passes could not be set up (float target or shaders failed)");
    return;
  }
  stats->SetRendered(true);
}

//------------------------------------------------------------------------------
// Several volumes in one scene (a vtkMultiVolume: input port i drawn with the vtkVolume of port
// i, its property and its matrix). One set of view-aligned slices through the world box around
// them all, on the world lattice at the finest volume's spacing; every slab holds each volume
// that reaches into it, clamped to that volume's own chord, and the media add up in it
// (vtkTextureSliceMultiFS.glsl), so overlapping volumes interleave exactly in depth. Composite,
// one-component point data, each volume in one 3D texture.
void vtkTextureSliceVolumeMapper::RenderMultiVolume(vtkRenderer* ren, vtkMultiVolume* multi)
{
  Internals& in = *this->Internal;
  vtkTextureSliceRenderStatistics* stats = in.Statistics;
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!win)
  {
    vtkErrorMacro("Render needs an OpenGL render window");
    return;
  }
  if (!multi->IsA("vtkTextureSliceMultiVolume") && !in.WarnedMultiVolumeClass)
  {
    in.WarnedMultiVolumeClass = true;
    vtkWarningMacro("A plain vtkMultiVolume asks vtkGPUVolumeRayCastMapper for its bounds; use "
                    "vtkTextureSliceMultiVolume with this mapper (same API)");
  }
  if (this->BlendMode != COMPOSITE_BLEND)
  {
    vtkErrorMacro("Several volumes are drawn in composite blend mode only (blend mode "
      << this->BlendMode << ")");
    return;
  }
  if (this->SlicingMode != VIEW_ALIGNED)
  {
    vtkErrorMacro("Several volumes need the view-aligned slicing mode");
    return;
  }
  if ((this->Cropping || (this->ClippingPlanes && this->ClippingPlanes->GetNumberOfItems() > 0) ||
        this->PreIntegration) &&
    !in.WarnedMultiUnsupported)
  {
    in.WarnedMultiUnsupported = true;
    vtkWarningMacro("Cropping, clipping planes and pre-integration are not applied to several "
                    "volumes yet: they are drawn whole, post-classified");
  }
  // A region of interest cuts the volume of port 0.
  if (!in.UpdateRegion())
  {
    vtkErrorMacro("The region of interest cannot be used: " << in.TakeHelperError());
    return;
  }
  struct Item
  {
    int Port;
    vtkImageData* Image;
    vtkVolume* Volume;
    vtkDataArray* Scalars;
    int Dims[3];
    vtkNew<vtkMatrix4x4> IndexToWorld;
    double Inverse[3][3];
  };
  std::vector<std::unique_ptr<Item>> items;
  for (int port = 0; port < this->GetNumberOfInputPorts(); ++port)
  {
    if (this->GetNumberOfInputConnections(port) == 0)
    {
      continue;
    }
    if (vtkAlgorithm* source = this->GetInputAlgorithm(port, 0))
    {
      source->Update();
    }
    auto* image = vtkImageData::SafeDownCast(this->GetInputDataObject(port, 0));
    if (!image)
    {
      vtkErrorMacro("Input port " << port << " is not vtkImageData");
      return;
    }
    vtkVolume* volume = multi->GetVolume(port);
    if (!volume || !volume->GetProperty())
    {
      vtkErrorMacro("Input port " << port << " has no vtkVolume with a property in the "
                                  << "vtkMultiVolume (SetVolume(volume, " << port << "))");
      return;
    }
    auto item = std::unique_ptr<Item>(new Item);
    item->Port = port;
    item->Image = image;
    item->Volume = volume;
    image->GetDimensions(item->Dims);
    if (item->Dims[0] < 2 || item->Dims[1] < 2 || item->Dims[2] < 2)
    {
      vtkErrorMacro("Input port " << port << " (" << item->Dims[0] << " x " << item->Dims[1]
                                  << " x " << item->Dims[2]
                                  << ") needs at least 2 points along every axis");
      return;
    }
    int cellFlag = 0;
    item->Scalars = vtkAbstractMapper::GetScalars(
      image, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
    const vtkIdType points = static_cast<vtkIdType>(item->Dims[0]) * item->Dims[1] * item->Dims[2];
    if (!item->Scalars || cellFlag == 1 || item->Scalars->GetNumberOfComponents() != 1 ||
      item->Scalars->GetNumberOfTuples() != points)
    {
      vtkErrorMacro("Input port " << port << " needs one-component point scalars, one per point"
                                  << " (several volumes take no cell data or components yet)");
      return;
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
    vtkErrorMacro("The vtkMultiVolume's mapper has no input");
    return;
  }

  // Textures and tables (uploaded when the data or the transfer function changed).
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
  long long textureBytes = 0;
  vtkIdType uploaded = 0;
  double minEdge = VTK_DOUBLE_MAX;
  for (const auto& item : items)
  {
    Internals::MultiSlot& slot = in.Multi[item->Port];
    textureBytes += static_cast<long long>(item->Scalars->GetNumberOfTuples()) *
      vtkScalarTextureEncoder::BytesPerTexelForType(item->Scalars->GetDataType());
    if (item->Dims[0] > maxSize || item->Dims[1] > maxSize || item->Dims[2] > maxSize ||
      textureBytes > this->MaxMemoryInBytes)
    {
      vtkErrorMacro("Input port " << item->Port << " (" << item->Dims[0] << " x " << item->Dims[1]
                                  << " x " << item->Dims[2] << ") does not fit "
                                  << (textureBytes > this->MaxMemoryInBytes
                                         ? "MaxMemoryInBytes beside the other volumes"
                                         : "one 3D texture")
                                  << " (several volumes are not bricked yet)");
      return;
    }
    if (slot.Array != item->Scalars || slot.ArrayMTime != item->Scalars->GetMTime() ||
      !slot.Texture->GetHandle() || slot.Texture->GetContext() != win)
    {
      slot.Array = nullptr;
      if (!slot.Encoder->Encode(item->Scalars, 0))
      {
        vtkErrorMacro("The scalars of input port "
          << item->Port << " cannot be uploaded: " << in.TakeHelperError());
        return;
      }
      static const int types[3] = { VTK_UNSIGNED_CHAR, VTK_UNSIGNED_SHORT, VTK_FLOAT };
      const int format = slot.Encoder->GetFormat();
      vtkTextureObject* tex = slot.Texture;
      tex->ReleaseGraphicsResources(win);
      tex->SetContext(win);
      tex->SetInternalFormat(kInternalFormats[format][0]);
      tex->SetWrapS(vtkTextureObject::ClampToEdge);
      tex->SetWrapT(vtkTextureObject::ClampToEdge);
      tex->SetWrapR(vtkTextureObject::ClampToEdge);
      GLint alignment = 4, binding = 0;
      glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
      glGetIntegerv(GL_TEXTURE_BINDING_3D, &binding);
      const bool ok = tex->Create3DFromRaw(item->Dims[0], item->Dims[1], item->Dims[2], 1,
        types[format], const_cast<std::uint8_t*>(slot.Encoder->GetTexels().data()));
      glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
      glBindTexture(GL_TEXTURE_3D, static_cast<GLuint>(binding));
      if (!ok)
      {
        vtkErrorMacro("Uploading the volume of input port " << item->Port << " failed");
        return;
      }
      slot.Array = item->Scalars;
      slot.ArrayMTime = item->Scalars->GetMTime();
      uploaded += static_cast<vtkIdType>(slot.Encoder->GetTexels().size());
    }
    vtkVolumeProperty* property = item->Volume->GetProperty();
    vtkTransferFunctionAdaptor* adaptor = slot.Adaptor;
    adaptor->SetVolumeProperty(property, 0);
    adaptor->SetSampleDistance(property->GetScalarOpacityUnitDistance(0));
    if (!adaptor->Update())
    {
      vtkErrorMacro("The transfer function of input port "
        << item->Port << " cannot be tabulated: " << in.TakeHelperError());
      return;
    }
    vtkTextureObject* table = in.TableTextures[item->Port];
    if (slot.TableBuild != adaptor->GetBuildCount() || !table->GetHandle() ||
      table->GetContext() != win)
    {
      table->ReleaseGraphicsResources(win);
      table->SetContext(win);
      table->SetInternalFormat(GL_RGBA32F);
      table->SetWrapS(vtkTextureObject::ClampToEdge);
      const int filter =
        adaptor->GetInterpolate() ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
      table->SetMinificationFilter(filter);
      table->SetMagnificationFilter(filter);
      if (!table->Create1DFromRaw(
            adaptor->GetTableSize(), 4, VTK_FLOAT, const_cast<float*>(adaptor->GetTable())))
      {
        vtkErrorMacro(
          "Uploading the transfer-function table of input port " << item->Port << " failed");
        return;
      }
      slot.TableBuild = adaptor->GetBuildCount();
      in.Tables[item->Port] = Internals::TableState(); // the one-volume path uploads its own again
    }
    for (int a = 0; a < 3; ++a)
    {
      minEdge = std::min(minEdge, ColumnNorm(item->IndexToWorld, a));
    }
  }
  in.UploadedArray = nullptr; // the one-volume path's tables and textures are not these
  stats->SetVolumeBytesUploaded(uploaded);
  stats->SetVolumeTextureBytes(textureBytes);

  // The world box around every volume, its centre the model origin; the slices.
  double world[6] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX,
    VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (const auto& item : items)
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
  if (this->SlicesPerVoxel <= 0.0 && !in.WarnedMultiSliceCount)
  {
    in.WarnedMultiSliceCount = true;
    vtkWarningMacro("The automatic slice count is for one volume: several are drawn at one slice "
                    "per voxel");
  }
  const double slicesPerVoxel = this->SlicesPerVoxel > 0.0 ? this->SlicesPerVoxel : 1.0;
  const double spacing = minEdge / slicesPerVoxel;
  const double centre[3] = { 0.5 * (world[0] + world[1]), 0.5 * (world[2] + world[3]),
    0.5 * (world[4] + world[5]) };
  vtkCamera* camera = ren->GetActiveCamera();
  vtkViewAlignedSliceGeometry* geometry = in.Geometry;
  vtkNew<vtkMatrix4x4> identity;
  geometry->SetBoxToWorldMatrix(identity);
  geometry->SetCamera(camera);
  geometry->SetSliceSpacing(spacing);
  geometry->SetClippingPlanes(nullptr);
  geometry->SetCropping(false);
  const double grown[6] = { world[0] - spacing, world[1] + spacing, world[2] - spacing,
    world[3] + spacing, world[4] - spacing, world[5] + spacing };
  geometry->SetBoxBounds(grown);
  if (!geometry->Update())
  {
    vtkErrorMacro("The slice geometry could not be built: " << in.TakeHelperError());
    return;
  }
  stats->SetSliceSpacing(spacing);
  stats->SetSlicesPerVoxel(slicesPerVoxel);
  stats->SetNumberOfVolumes(static_cast<int>(items.size()));
  if (geometry->GetNumberOfTriangles() == 0)
  {
    stats->SetRendered(true);
    this->EmptyResults(ren, false);
    return;
  }
  std::vector<float> positions, boxCoords; // each volume maps positions to its own texture
  geometry->ExpandTriangles(positions, boxCoords, centre);
  double normal[3];
  geometry->GetSliceNormal(normal);

  int width = 0, height = 0, originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &originX, &originY);
  if (width < 1 || height < 1)
  {
    return;
  }
  vtkOpenGLState* state = win->GetState();
  FrameStateGuard stateGuard(state);
  // Under dual depth peeling, as for one volume (see Render()).
  vtkDualDepthPeelingPass* peeling = FindPeelingPass(multi);
  const int peelStage = peeling ? PeelingPassStage::Of(peeling) : 0;
  const int segments = peelStage == 1 || peelStage == 2 ? 2 : 1;
  const bool useDepth =
    this->CaptureSceneDepth(win, width, height, originX, originY, peelStage != 0);
  const CameraTerms cam(ren, camera, centre);
  vtkMatrix4x4 *wcvc = cam.WCVC, *vcdc = cam.VCDC;
  vtkMatrix4x4* mcdc = cam.MCDC;
  const double *eye = cam.Eye, *dop = cam.Dop;
  const float *eyeF = cam.EyeF, *dopF = cam.DopF;
  const float normalF[3] = { static_cast<float>(normal[0]), static_cast<float>(normal[1]),
    static_cast<float>(normal[2]) };
  const double nearDistance = cam.Near, farDistance = cam.Far;
  const int parallel = camera->GetParallelProjection() ? 1 : 0;

  state->PushFramebufferBindings();
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_CULL_FACE);
  state->vtkglDepthMask(GL_FALSE);
  bool ok = Internals::EnsureTarget(win, in.AccumulationTexture, in.AccumulationFBO, width, height);
  for (const auto& item : items)
  {
    ok = ok && Internals::AllocateTarget(win, in.Multi[item->Port].Chord, width, height);
  }
  if (ok && !in.Chords)
  {
    in.Chords.reset(new vtkOpenGLQuadHelper(
      win, vtkTextureSliceResolveVS, WithDefines(vtkTextureSliceChordFS, 0).c_str(), ""));
  }
  // The region of interest's crossings (volume 0's), as in one volume's frames: once, whatever
  // the segments (the chord passes do not touch them).
  int regionLayers = 0;
  const bool region = in.Region != nullptr && items[0]->Port == 0;
  if (ok && region)
  {
    SliceFrame f;
    f.PropMatrix->DeepCopy(items[0]->Volume->GetMatrix());
    std::copy(centre, centre + 3, f.Centre);
    const bool eyeInside = !parallel && in.EyeInRegion(f.PropMatrix, eye);
    regionLayers = this->PeelRegion(
      win, f, mcdc, normal, cam.EyeModel, dop, parallel != 0, eyeInside, width, height);
    ok = regionLayers >= 0;
    stats->SetRegionLayers(std::max(regionLayers, 0));
  }
  // Every segment of the rays (one, or under depth peeling two): each volume's chord, the
  // slices.
  for (int segment = 0; segment < segments && ok; ++segment)
  {
    // Each volume's chord: its box through its own matrix.
    float rows[Internals::MaxVolumes][3][3];
    float textureRows[4 * Internals::MaxVolumes * 3] = {};
    for (size_t v = 0; v < items.size() && ok; ++v)
    {
      const Item& item = *items[v];
      int extent[6];
      item.Image->GetExtent(extent);
      double width3[3], origin[3];
      {
        // The model origin (the world centre) in this volume's index coordinates.
        vtkNew<vtkMatrix4x4> worldToIndex;
        vtkMatrix4x4::Invert(item.IndexToWorld, worldToIndex);
        const double c4[4] = { centre[0], centre[1], centre[2], 1.0 };
        double i4[4];
        worldToIndex->MultiplyPoint(c4, i4);
        std::copy(i4, i4 + 3, origin);
      }
      float boxOfOrigin[3];
      for (int r = 0; r < 3; ++r)
      {
        width3[r] = extent[2 * r + 1] - extent[2 * r];
        boxOfOrigin[r] = static_cast<float>((origin[r] - extent[2 * r]) / width3[r]);
        for (int c = 0; c < 3; ++c)
        {
          rows[v][r][c] = static_cast<float>(item.Inverse[r][c] / width3[r]);
        }
        // Texture coordinate r = (index - extent low + 1/2) / points: index = origin + inverse * p.
        const double points = item.Dims[r];
        float* row = textureRows + 4 * (3 * v + r);
        for (int c = 0; c < 3; ++c)
        {
          row[c] = static_cast<float>(item.Inverse[r][c] / points);
        }
        row[3] = static_cast<float>((origin[r] - extent[2 * r] + 0.5) / points);
      }
      in.MultiChordFBO->SetContext(win);
      in.MultiChordFBO->Bind(GL_FRAMEBUFFER);
      in.MultiChordFBO->AddColorAttachment(0, in.Multi[item.Port].Chord);
      in.MultiChordFBO->ActivateDrawBuffer(0);
      ok = in.MultiChordFBO->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
      if (!ok)
      {
        break;
      }
      vtkShaderProgram* chords = this->BeginChordPass(
        win, useDepth, peeling, peelStage, segments == 2 ? segment : 0, multi, width, height);
      ok = chords != nullptr;
      if (!ok)
      {
        break;
      }
      chords->SetUniform3f("directionToBox0", rows[v][0]);
      chords->SetUniform3f("directionToBox1", rows[v][1]);
      chords->SetUniform3f("directionToBox2", rows[v][2]);
      chords->SetUniform3f("sliceNormalWC", normalF);
      chords->SetUniform3f("eyeWC", eyeF);
      chords->SetUniform3f("viewDirectionWC", dopF);
      chords->SetUniformi("parallelProjection", parallel);
      SetChordCameraUniforms(chords, wcvc, vcdc, nearDistance, farDistance);
      const float low[3] = { 0.0f, 0.0f, 0.0f }, high[3] = { 1.0f, 1.0f, 1.0f };
      chords->SetUniform3f("boxOfOrigin", boxOfOrigin);
      chords->SetUniform3f("boxLow", low);
      chords->SetUniform3f("boxHigh", high);
      chords->SetUniformi("numberOfClipPlanes", 0);
      in.Chords->Render();
      in.DepthTexture->Deactivate();
    }

    // The slices, back to front, OVER into the accumulation target.
    vtkShaderProgram* program = nullptr;
    if (ok)
    {
      in.AccumulationFBO->Bind(GL_FRAMEBUFFER);
      in.AccumulationFBO->ActivateDrawBuffer(0);
      state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
      state->vtkglClear(GL_COLOR_BUFFER_BIT);
      state->vtkglEnable(GL_BLEND);
      state->vtkglBlendEquation(GL_FUNC_ADD);
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      program = win->GetShaderCache()->ReadyShaderProgram(
        in.Shader(in.SliceVS, vtkTextureSliceVS, 0).c_str(),
        in.Shader(in.MultiFS, vtkTextureSliceMultiFS, region ? VARIANT_REGION_OF_INTEREST : 0)
          .c_str(),
        "");
      ok = program != nullptr;
    }
    if (ok)
    {
      program->SetUniformMatrix("MCDCMatrix", mcdc);
      program->SetUniformi("constantDepth", 0);
      const float one[3] = { 1.0f, 1.0f, 1.0f }, zero[3] = { 0.0f, 0.0f, 0.0f };
      program->SetUniform3f("boxCoordScale", one);
      program->SetUniform3f("boxCoordShift", zero);
      program->SetUniform3f("texScale", one);
      program->SetUniform3f("texShift", zero);
      program->SetUniformi("numberOfVolumes", static_cast<int>(items.size()));
      program->SetUniform4fv(
        "textureRows", 3 * Internals::MaxVolumes, reinterpret_cast<float(*)[4]>(textureRows));
      float valueToTables[Internals::MaxVolumes][2] = {};
      float units[Internals::MaxVolumes] = { 1, 1, 1, 1 };
      for (size_t v = 0; v < items.size(); ++v)
      {
        const Internals::MultiSlot& slot = in.Multi[items[v]->Port];
        double tScale, tShift;
        slot.Adaptor->GetTextureCoordinateTransform(tScale, tShift);
        valueToTables[v][0] = static_cast<float>(slot.Encoder->GetValueScale() * tScale);
        valueToTables[v][1] = static_cast<float>(slot.Encoder->GetValueShift() * tScale + tShift);
        units[v] =
          static_cast<float>(items[v]->Volume->GetProperty()->GetScalarOpacityUnitDistance(0));
      }
      program->SetUniform2fv("valueToTable", Internals::MaxVolumes, valueToTables);
      program->SetUniform1fv("unitDistance", Internals::MaxVolumes, units);
      program->SetUniform3f("eyeWC", eyeF);
      program->SetUniform3f("viewDirectionWC", dopF);
      program->SetUniformi("parallelProjection", parallel);
      program->SetUniform3f("sliceNormalWC", normalF);
      program->SetUniformf("sliceSpacing", static_cast<float>(spacing));
      double nearPoint[3];
      for (int c = 0; c < 3; ++c)
      {
        nearPoint[c] = eye[c] + nearDistance * dop[c] - centre[c];
      }
      program->SetUniformf("nearPlane", static_cast<float>(vtkMath::Dot(normal, nearPoint)));
      // Volume v on its own units; the samplers of absent volumes share volume 0's.
      const char* volumes[4] = { "volume0", "volume1", "volume2", "volume3" };
      const char* tables[4] = { "table0", "table1", "table2", "table3" };
      const char* chordNames[4] = { "chords0", "chords1", "chords2", "chords3" };
      for (size_t v = 0; v < items.size(); ++v)
      {
        const int port = items[v]->Port;
        in.Multi[port].Texture->Activate();
        const GLint filter =
          items[v]->Volume->GetProperty()->GetInterpolationType() == VTK_NEAREST_INTERPOLATION
          ? GL_NEAREST
          : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
        in.TableTextures[port]->Activate();
        in.Multi[port].Chord->Activate();
      }
      for (int v = 0; v < Internals::MaxVolumes; ++v)
      {
        const int port = items[static_cast<size_t>(v) < items.size() ? v : 0]->Port;
        program->SetUniformi(volumes[v], in.Multi[port].Texture->GetTextureUnit());
        program->SetUniformi(tables[v], in.TableTextures[port]->GetTextureUnit());
        program->SetUniformi(chordNames[v], in.Multi[port].Chord->GetTextureUnit());
      }
      if (region)
      {
        in.RegionLayers[0]->Activate();
        program->SetUniformi("regionLayers0", in.RegionLayers[0]->GetTextureUnit());
        in.RegionLayers[1]->Activate();
        program->SetUniformi("regionLayers1", in.RegionLayers[1]->GetTextureUnit());
        program->SetUniformi("regionLayerCount", regionLayers);
      }
      if (program != in.LastSliceProgram)
      {
        in.VAO->ShaderProgramChanged();
        in.LastSliceProgram = program;
      }
      in.VAO->Bind();
      in.PositionVBO->Upload(positions, vtkOpenGLBufferObject::ArrayBuffer);
      in.VAO->AddAttributeArray(
        program, in.PositionVBO, "vertexMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(positions.size() / 3));
      in.VAO->Release();
      for (const auto& item : items)
      {
        in.Multi[item->Port].Texture->Deactivate();
        in.TableTextures[item->Port]->Deactivate();
        in.Multi[item->Port].Chord->Deactivate();
      }
      if (region)
      {
        in.RegionLayers[0]->Deactivate();
        in.RegionLayers[1]->Deactivate();
      }
      stats->SetSlicesDrawn(geometry->GetNumberOfSlices());
      stats->SetVerticesDrawn(static_cast<vtkIdType>(positions.size() / 3));
    }
    if (peeling)
    {
      const float none[2] = { 0.0f, 0.0f };
      ok = ok &&
        this->Resolve(win, SB_COMPOSITE, items[0]->Port, none, 0.0, width, height, 0, 0,
          in.SegmentTextures[segment], in.SegmentFBOs[segment]);
    }
  }
  if (peeling)
  {
    state->PopFramebufferBindings();
    ok = ok && this->WritePeelSegments(win, peeling, multi, peelStage, segments, width, height);
  }
  else
  {
    const float valueToTable0[2] = { 0.0f, 0.0f };
    ok = ok &&
      this->Resolve(
        win, SB_COMPOSITE, items[0]->Port, valueToTable0, 0.0, width, height, originX, originY);
    state->PopFramebufferBindings();
  }
  stats->SetPeelingStage(peelStage);
  if (!ok)
  {
    vtkErrorMacro("The slicing passes of several volumes could not be set up (float target or "
                  "shaders failed)");
    return;
  }
  stats->SetRendered(true);
}

//------------------------------------------------------------------------------
void vtkTextureSliceVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent
     << "SlicingMode: " << (this->SlicingMode == VIEW_ALIGNED ? "view-aligned" : "axis-aligned")
     << "\n";
  os << indent << "SlicesPerVoxel: " << this->SlicesPerVoxel << "\n";
  os << indent << "StackBlendBand: " << this->StackBlendBand << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "TargetError: " << this->TargetError << "\n";
  os << indent << "MaxMemoryInBytes: " << this->MaxMemoryInBytes << "\n";
  os << indent << "KeepFloatResult: " << this->KeepFloatResult << "\n";
  os << indent << "EmptySpaceSkipping: " << this->EmptySpaceSkipping << "\n";
  os << indent << "AutoAdjustSlices: " << this->AutoAdjustSlices << "\n";
  os << indent << "EarlyTermination: " << this->EarlyTermination << " at opacity "
     << this->EarlyTerminationOpacity << "\n";
  os << indent << "LastRenderStatistics:\n";
  this->Internal->Statistics->PrintSelf(os, indent.GetNextIndent());
}
