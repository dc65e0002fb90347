#include "vtkTextureSliceVolumeMapper.h"

#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtkViewAlignedSliceGeometry.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

// The shaders, embedded at build time from Rendering/shaders/*.glsl.
#include "vtkTextureSliceChordFS.h"
#include "vtkTextureSliceFS.h"
#include "vtkTextureSliceResolveFS.h"
#include "vtkTextureSliceResolveVS.h"
#include "vtkTextureSliceVS.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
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
}

struct vtkTextureSliceVolumeMapper::Internals
{
  vtkNew<vtkTextureSliceRenderStatistics> Statistics;
  // One encoder, adaptor and table per component (at most 4): component i is looked up through
  // table i (see ComponentModes).
  vtkNew<vtkScalarTextureEncoder> Encoders[4];
  vtkNew<vtkTransferFunctionAdaptor> Adaptors[4];
  vtkNew<vtkViewAlignedSliceGeometry> Geometry;
  vtkNew<vtkPlaneCollection> GrownPlanes; // the clipping planes moved out, for the geometry
  vtkNew<vtkImageData> FloatResult;

  vtkNew<vtkTextureObject> VolumeTexture;
  vtkNew<vtkTextureObject> TableTextures[4];
  vtkNew<vtkTextureObject> DepthTexture;
  vtkNew<vtkOpenGLFramebufferObject> DepthFBO;
  vtkNew<vtkTextureObject> ChordTexture;
  vtkNew<vtkOpenGLFramebufferObject> ChordFBO;
  vtkNew<vtkTextureObject> AccumulationTexture;
  vtkNew<vtkOpenGLFramebufferObject> AccumulationFBO;
  vtkNew<vtkTextureObject> ResultTexture;
  vtkNew<vtkOpenGLFramebufferObject> ResultFBO;
  vtkNew<vtkOpenGLBufferObject> PositionVBO;
  vtkNew<vtkOpenGLBufferObject> BoxCoordVBO;
  vtkNew<vtkOpenGLVertexArrayObject> VAO;
  vtkShaderProgram* LastSliceProgram = nullptr;
  // The slice shader's variant for multi-component data.
  const std::string MultiComponentFS = [] {
    std::string fs = vtkTextureSliceFS;
    vtkShaderProgram::Substitute(fs, "//LAMINA::Defines", "#define LAMINA_MULTI_COMPONENT");
    return fs;
  }();
  std::unique_ptr<vtkOpenGLQuadHelper> Chords;
  std::unique_ptr<vtkOpenGLQuadHelper> Resolve;
  unsigned int TimerQuery = 0;
  vtkOpenGLRenderWindow* Context = nullptr;

  // What the volume texture holds, so that an unchanged input uploads nothing.
  vtkDataArray* UploadedArray = nullptr;
  vtkMTimeType UploadedArrayMTime = 0;
  int UploadedInterpolation = -1;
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
  std::vector<std::uint8_t> Interleaved; // the components' texels, interleaved for the upload
  bool WarnedDepth = false;
  int DepthFormat = -2; // what the depth texture was allocated as (see the depth capture)
  bool WarnedPlanes = false;

  // The encoder, adaptor and geometry report problems as ErrorEvents; the mapper catches them
  // and reports one error of its own that says why, so an observer on the mapper sees it all.
  vtkNew<vtkCallbackCommand> HelperErrors;
  std::string HelperError;

  Internals()
  {
    this->HelperErrors->SetClientData(this);
    this->HelperErrors->SetCallback([](vtkObject*, unsigned long, void* self, void* message) {
      static_cast<Internals*>(self)->HelperError =
        message ? static_cast<const char*>(message) : "unknown error";
    });
    for (int i = 0; i < 4; ++i)
    {
      this->Encoders[i]->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
      this->Adaptors[i]->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
    }
    this->Geometry->AddObserver(vtkCommand::ErrorEvent, this->HelperErrors);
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

  void Release(vtkWindow* window)
  {
    this->VolumeTexture->ReleaseGraphicsResources(window);
    for (auto& table : this->TableTextures)
    {
      table->ReleaseGraphicsResources(window);
    }
    this->DepthTexture->ReleaseGraphicsResources(window);
    this->DepthFBO->ReleaseGraphicsResources(window);
    this->ChordTexture->ReleaseGraphicsResources(window);
    this->ChordFBO->ReleaseGraphicsResources(window);
    this->AccumulationTexture->ReleaseGraphicsResources(window);
    this->AccumulationFBO->ReleaseGraphicsResources(window);
    this->ResultTexture->ReleaseGraphicsResources(window);
    this->ResultFBO->ReleaseGraphicsResources(window);
    this->PositionVBO->ReleaseGraphicsResources();
    this->BoxCoordVBO->ReleaseGraphicsResources();
    this->VAO->ReleaseGraphicsResources();
    for (auto* quad : { &this->Chords, &this->Resolve })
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
    this->LastSliceProgram = nullptr;
    this->UploadedArray = nullptr;
    for (auto& table : this->Tables)
    {
      table = TableState();
    }
    this->Context = nullptr;
  }

  // A float RGBA target of the viewport's size, cleared by the caller.
  static bool EnsureTarget(vtkOpenGLRenderWindow* win, vtkTextureObject* tex,
    vtkOpenGLFramebufferObject* fbo, int w, int h)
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
      if (!tex->Allocate2D(w, h, 4, VTK_FLOAT))
      {
        return false;
      }
      fbo->SetContext(win);
    }
    fbo->Bind(GL_FRAMEBUFFER);
    fbo->AddColorAttachment(0, tex);
    fbo->ActivateDrawBuffer(0);
    return fbo->CheckFrameBufferStatus(GL_FRAMEBUFFER) != 0;
  }
};

// What BuildSlices() hands to the passes.
struct vtkTextureSliceVolumeMapper::SliceFrame
{
  vtkNew<vtkMatrix4x4> IndexToWorld; // index -> world: the image's geometry and the prop matrix
  double Spacing = 1.0;              // world distance between slices
  double Box[6];                     // the volume in index coordinates (the point extent)
  double SlicingBox[6];              // the volume grown by one spacing
  double Crop[6];                    // the kept box (cropping) in index coordinates
  double Inverse[3][3];              // world directions -> index directions
  double Centre[3];                  // the volume centre (world): the model origin
  int NumberOfPlanes = 0;            // clipping planes
  std::vector<float> Positions;      // triangle vertices relative to the centre
  std::vector<float> BoxCoords;      // and their positions in the slicing box
};

//------------------------------------------------------------------------------
vtkTextureSliceVolumeMapper::vtkTextureSliceVolumeMapper()
  : Internal(new Internals)
{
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
vtkImageData* vtkTextureSliceVolumeMapper::GetFloatResult()
{
  return this->Internal->FloatResult;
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
// The volume texture: uploaded only when the data changed; the filter follows the interpolation.
bool vtkTextureSliceVolumeMapper::UploadVolume(vtkOpenGLRenderWindow* win, vtkDataArray* scalars,
  bool cellData, const int texDims[3], int interpolation)
{
  Internals& in = *this->Internal;
  const int components = scalars->GetNumberOfComponents();
  if (in.UploadedArray != scalars || in.UploadedArrayMTime != scalars->GetMTime() ||
    in.CellData != cellData || !in.VolumeTexture->GetHandle() ||
    in.VolumeTexture->GetContext() != win || texDims[0] != in.TextureDims[0] ||
    texDims[1] != in.TextureDims[1] || texDims[2] != in.TextureDims[2] ||
    components != in.UploadedComponents)
  {
    for (int i = 0; i < components; ++i)
    {
      if (!in.Encoders[i]->Encode(scalars, i))
      {
        vtkErrorMacro("The scalars cannot be uploaded: " << in.TakeHelperError());
        return false;
      }
    }
    const int texelBytes = in.Encoders[0]->GetBytesPerTexel();
    const vtkIdType tuples = scalars->GetNumberOfTuples();
    const vtkIdType bytes = tuples * components * texelBytes;
    if (bytes > this->MaxMemoryInBytes)
    {
      vtkErrorMacro("The volume needs " << bytes << " bytes of texture, above MaxMemoryInBytes "
                                        << this->MaxMemoryInBytes
                                        << " (bricking is not supported yet)");
      return false;
    }
    // Every component of one array has the same type, hence the same texel format.
    in.Interleaved.resize(static_cast<size_t>(bytes));
    for (int i = 0; i < components; ++i)
    {
      const std::uint8_t* texels = in.Encoders[i]->GetTexels().data();
      for (vtkIdType t = 0; t < tuples; ++t)
      {
        std::memcpy(&in.Interleaved[static_cast<size_t>((t * components + i) * texelBytes)],
          texels + t * texelBytes, static_cast<size_t>(texelBytes));
      }
    }
    static const unsigned int formats[3][4] = { { GL_R8, GL_RG8, GL_RGB8, GL_RGBA8 },
      { GL_R16, GL_RG16, GL_RGB16, GL_RGBA16 }, { GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F } };
    static const int types[3] = { VTK_UNSIGNED_CHAR, VTK_UNSIGNED_SHORT, VTK_FLOAT };
    const int format = in.Encoders[0]->GetFormat();
    vtkTextureObject* tex = in.VolumeTexture;
    tex->ReleaseGraphicsResources(win);
    tex->SetContext(win);
    tex->SetInternalFormat(formats[format][components - 1]);
    tex->SetWrapS(vtkTextureObject::ClampToEdge);
    tex->SetWrapT(vtkTextureObject::ClampToEdge);
    tex->SetWrapR(vtkTextureObject::ClampToEdge);
    if (!tex->Create3DFromRaw(texDims[0], texDims[1], texDims[2], components, types[format],
          in.Interleaved.data()))
    {
      vtkErrorMacro("Uploading the " << texDims[0] << " x " << texDims[1] << " x " << texDims[2]
                                     << " volume texture failed");
      in.UploadedArray = nullptr;
      return false;
    }
    in.Interleaved.clear();
    in.Interleaved.shrink_to_fit();
    in.UploadedArray = scalars;
    in.UploadedArrayMTime = scalars->GetMTime();
    in.UploadedComponents = components;
    in.CellData = cellData;
    std::copy(texDims, texDims + 3, in.TextureDims);
    in.UploadedInterpolation = -1;
    in.Statistics->SetVolumeBytesUploaded(bytes);
  }
  if (in.UploadedInterpolation != interpolation)
  {
    const int filter =
      interpolation == VTK_NEAREST_INTERPOLATION ? vtkTextureObject::Nearest : vtkTextureObject::Linear;
    in.VolumeTexture->SetMinificationFilter(filter);
    in.VolumeTexture->SetMagnificationFilter(filter);
    in.UploadedInterpolation = interpolation;
  }
  return true;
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
      vtkErrorMacro("The transfer function of component " << i
                                                           << " cannot be tabulated: "
                                                           << in.TakeHelperError());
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
      if (!tex->Create1DFromRaw(adaptor->GetTableSize(), 4, VTK_FLOAT,
            const_cast<float*>(adaptor->GetTable())))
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
  vtkOpenGLRenderWindow* win, int width, int height, int originX, int originY)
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
    format = stencilBits > 0         ? -1
      : componentType == GL_FLOAT    ? vtkTextureObject::Float32
      : depthBits <= 16              ? vtkTextureObject::Fixed16
      : depthBits <= 24              ? vtkTextureObject::Fixed24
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
bool vtkTextureSliceVolumeMapper::Resolve(vtkOpenGLRenderWindow* win, int shaderBlend,
  int table, const float valueToTable[2], int width, int height, int originX, int originY)
{
  Internals& in = *this->Internal;
  vtkOpenGLState* state = win->GetState();
  if (!in.Resolve)
  {
    in.Resolve.reset(
      new vtkOpenGLQuadHelper(win, vtkTextureSliceResolveVS, vtkTextureSliceResolveFS, ""));
  }
  else
  {
    win->GetShaderCache()->ReadyShaderProgram(in.Resolve->Program);
  }
  vtkShaderProgram* resolve = in.Resolve->Program;
  const bool ok = resolve && resolve->GetCompiled();
  // The float result target is made before any texture is activated: allocating a texture
  // binds it on the active unit.
  const bool keep = ok && this->KeepFloatResult &&
    Internals::EnsureTarget(win, in.ResultTexture, in.ResultFBO, width, height);
  if (ok)
  {
    in.AccumulationTexture->Activate();
    in.TableTextures[table]->Activate();
    resolve->SetUniformi("accumulation", in.AccumulationTexture->GetTextureUnit());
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
      vtkNew<vtkFloatArray> pixels;
      pixels->SetName("RGBA");
      pixels->SetNumberOfComponents(4);
      pixels->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
      in.ResultFBO->ActivateReadBuffer(0);
      glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, pixels->GetPointer(0));
      in.FloatResult->SetDimensions(width, height, 1);
      in.FloatResult->GetPointData()->SetScalars(pixels);
    }
    state->PopFramebufferBindings();
    state->PushFramebufferBindings(); // balanced by the pop below
    state->vtkglViewport(originX, originY, width, height);
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    state->vtkglDisable(GL_DEPTH_TEST);
    in.Resolve->Render();
    in.TableTextures[table]->Deactivate();
    in.AccumulationTexture->Deactivate();
  }
  return ok;
}

//------------------------------------------------------------------------------
// The slice polygons of this render, on the world lattice, cut from the volume grown by one
// slice spacing (clipping planes and cropping grown alike: the shaders cut exactly).
int vtkTextureSliceVolumeMapper::BuildSlices(
  vtkRenderer* ren, vtkVolume* vol, vtkImageData* input, const int dims[3], SliceFrame& f)
{
  Internals& in = *this->Internal;
  vtkMatrix4x4* indexToWorld = f.IndexToWorld;
  vtkMatrix4x4::Multiply4x4(vol->GetMatrix(), input->GetIndexToPhysicalMatrix(), indexToWorld);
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
  const double slicesPerVoxel = this->SlicesPerVoxel > 0.0 ? this->SlicesPerVoxel : 1.0;
  const double spacingWC = f.Spacing = minEdge / slicesPerVoxel;
  vtkCamera* camera = ren->GetActiveCamera();
  double* box = f.Box;
  const double extentBox[6] = { static_cast<double>(extent[0]), static_cast<double>(extent[1]),
    static_cast<double>(extent[2]), static_cast<double>(extent[3]),
    static_cast<double>(extent[4]), static_cast<double>(extent[5]) };
  std::copy(extentBox, extentBox + 6, box);
  if (box[0] == box[1] || box[2] == box[3] || box[4] == box[5])
  {
    // A point-data volume one sample thick encloses nothing (as for VTK's ray casters).
    return SLICES_NONE;
  }
  // World directions to index coordinates: the inverse of index-to-world's linear part.
  double linear[3][3];
  double(&inverse)[3][3] = f.Inverse;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      linear[r][c] = indexToWorld->GetElement(r, c);
    }
  }
  vtkMath::Invert3x3(linear, inverse);
  // The slicing box is the volume grown by one slice spacing on every side (in index units,
  // the spacing times the length of the inverse's row): every slab that reaches into a
  // pixel's chord then has a fragment there, and the shader clamps the slabs to the chord.
  double grow[3];
  for (int a = 0; a < 3; ++a)
  {
    grow[a] = spacingWC * vtkMath::Norm(inverse[a]);
  }
  double* slicingBox = f.SlicingBox;
  const double grown[6] = { box[0] - grow[0], box[1] + grow[0], box[2] - grow[1],
    box[3] + grow[1], box[4] - grow[2], box[5] + grow[2] };
  std::copy(grown, grown + 6, slicingBox);
  vtkViewAlignedSliceGeometry* geometry = in.Geometry;
  geometry->SetBoxBounds(slicingBox);
  geometry->SetBoxToWorldMatrix(indexToWorld);
  geometry->SetCamera(camera);
  geometry->SetSliceSpacing(spacingWC);
  // Clipping planes, moved out by one spacing for the polygons; the shader cuts exactly.
  const int numberOfPlanes = f.NumberOfPlanes =
    this->ClippingPlanes ? this->ClippingPlanes->GetNumberOfItems() : 0;
  while (in.GrownPlanes->GetNumberOfItems() > numberOfPlanes)
  {
    in.GrownPlanes->RemoveItem(in.GrownPlanes->GetNumberOfItems() - 1);
  }
  while (in.GrownPlanes->GetNumberOfItems() < numberOfPlanes)
  {
    vtkNew<vtkPlane> plane;
    in.GrownPlanes->AddItem(plane);
  }
  for (int i = 0; i < numberOfPlanes; ++i)
  {
    vtkPlane* plane = this->ClippingPlanes->GetItem(i);
    double normal[3], origin[3];
    plane->GetNormal(normal);
    plane->GetOrigin(origin);
    const double length = vtkMath::Norm(normal);
    for (int c = 0; c < 3 && length > 0.0; ++c)
    {
      origin[c] -= spacingWC * normal[c] / length;
    }
    in.GrownPlanes->GetItem(i)->SetNormal(normal);
    in.GrownPlanes->GetItem(i)->SetOrigin(origin);
  }
  geometry->SetClippingPlanes(numberOfPlanes > 0 ? in.GrownPlanes.GetPointer() : nullptr);
  geometry->SetCropping(this->Cropping != 0);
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
    const double grownCrop[6] = { crop[0] - grow[0], crop[1] + grow[0], crop[2] - grow[1],
      crop[3] + grow[1], crop[4] - grow[2], crop[5] + grow[2] };
    geometry->SetCroppingBox(grownCrop);
  }
  if (!geometry->Update())
  {
    vtkErrorMacro("The slice geometry could not be built: " << in.TakeHelperError());
    return SLICES_FAILED;
  }
  in.Statistics->SetSliceSpacing(spacingWC);
  if (geometry->GetNumberOfTriangles() == 0)
  {
    return SLICES_NONE; // nothing in view: a correct, empty picture
  }
  // Vertices relative to the box centre keep float precision far from the world origin; the
  // shift goes into the matrix (in double).
  double* centre = f.Centre;
  {
    const double mid[4] = { 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]),
      0.5 * (box[4] + box[5]), 1.0 };
    double c4[4];
    indexToWorld->MultiplyPoint(mid, c4);
    std::copy(c4, c4 + 3, centre);
  }
  geometry->ExpandTriangles(f.Positions, f.BoxCoords, centre);
  return SLICES_READY;

}

//------------------------------------------------------------------------------
void vtkTextureSliceVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  Internals& in = *this->Internal;
  vtkTextureSliceRenderStatistics* stats = in.Statistics;
  stats->Reset();
  in.FloatResult->Initialize();

  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  vtkVolumeProperty* property = vol ? vol->GetProperty() : nullptr;
  if (!win || !property)
  {
    vtkErrorMacro("Render needs an OpenGL render window and a volume with a property");
    return;
  }
  if (this->SlicingMode != VIEW_ALIGNED)
  {
    vtkErrorMacro("Axis-aligned slicing is not supported yet: set the slicing mode to view-aligned");
    return;
  }
  if (this->PreIntegration)
  {
    vtkErrorMacro("Pre-integration is not supported yet: turn PreIntegration off");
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
    default:
      vtkErrorMacro("Blend mode " << this->BlendMode << " is not supported yet (isosurface "
                                  << "and slice blends arrive later)");
      return;
  }
  if (property->GetShade(0))
  {
    vtkWarningMacro("Shading is not supported yet: the volume is drawn unshaded");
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
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || input->GetNumberOfPoints() < 1)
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
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(input, this->ScalarMode,
    this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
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
  const vtkIdType expected = static_cast<vtkIdType>(texDims[0]) * texDims[1] * texDims[2];
  if (scalars->GetNumberOfTuples() != expected)
  {
    vtkErrorMacro("The scalar array '" << (scalars->GetName() ? scalars->GetName() : "")
                                       << "' has " << scalars->GetNumberOfTuples()
                                       << " tuples where the volume needs " << expected);
    return;
  }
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
  if (components > 1 && shaderBlend != SB_COMPOSITE)
  {
    vtkErrorMacro("Multi-component data is rendered in composite blend mode only (yet)");
    return;
  }
  const int maxSize = vtkTextureObject::GetMaximumTextureSize3D(win);
  if (texDims[0] > maxSize || texDims[1] > maxSize || texDims[2] > maxSize)
  {
    vtkErrorMacro("The volume " << texDims[0] << " x " << texDims[1] << " x " << texDims[2]
                                << " exceeds GL_MAX_3D_TEXTURE_SIZE " << maxSize
                                << " (bricking is not supported yet)");
    return;
  }

  win->MakeCurrent();
  in.Context = win;
  vtkOpenGLState* state = win->GetState();

  if (!this->UploadVolume(win, scalars, cellData, texDims, property->GetInterpolationType()) ||
    !this->UploadTables(win, property, components, componentMode))
  {
    return;
  }
  // The table every pass can sample (a sampler never points at an empty unit).
  const int firstTable = componentMode == COMPONENTS_DEPENDENT_RGBA ? 3 : 0;
  const double unitDistance = property->GetScalarOpacityUnitDistance(0);

  // Slice geometry on the world lattice.
  SliceFrame frame;
  const int slices = this->BuildSlices(ren, vol, input, dims, frame);
  if (slices != SLICES_READY)
  {
    stats->SetRendered(slices == SLICES_NONE);
    return;
  }
  vtkCamera* camera = ren->GetActiveCamera();
  vtkViewAlignedSliceGeometry* geometry = in.Geometry;
  const double spacingWC = frame.Spacing;
  const double* box = frame.Box;
  const double* slicingBox = frame.SlicingBox;
  const double* crop = frame.Crop;
  const double(&inverse)[3][3] = frame.Inverse;
  const double* centre = frame.Centre;
  const int numberOfPlanes = frame.NumberOfPlanes;
  const std::vector<float>& positions = frame.Positions;
  const std::vector<float>& boxCoords = frame.BoxCoords;
  const vtkIdType numVertices = static_cast<vtkIdType>(positions.size() / 3);

  // Viewport.
  int width = 0, height = 0, originX = 0, originY = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &originX, &originY);
  if (width < 1 || height < 1)
  {
    return;
  }

  // State we change, restored on every return path below.
  vtkOpenGLState::ScopedglEnableDisable blendSaver(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthSaver(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable cullSaver(state, GL_CULL_FACE);
  vtkOpenGLState::ScopedglEnableDisable scissorSaver(state, GL_SCISSOR_TEST);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFuncSaver(state);
  vtkOpenGLState::ScopedglViewport viewportSaver(state);
  vtkOpenGLState::ScopedglDepthMask depthMaskSaver(state);
  vtkOpenGLState::ScopedglClearColor clearColorSaver(state);
  GLint blendEquationRGB = GL_FUNC_ADD, blendEquationAlpha = GL_FUNC_ADD;
  glGetIntegerv(GL_BLEND_EQUATION_RGB, &blendEquationRGB);
  glGetIntegerv(GL_BLEND_EQUATION_ALPHA, &blendEquationAlpha);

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
  const bool useDepth = this->CaptureSceneDepth(win, width, height, originX, originY);

  // The values both passes share: camera matrices (model = world shifted to the volume centre,
  // GL layout, so (WCDC * T)^T = T^T * WCDC^T), the slicing frame, the box maps, the planes.
  vtkMatrix4x4 *wcvc, *vcdc, *wcdc;
  vtkMatrix3x3* norms;
  static_cast<vtkOpenGLCamera*>(camera)->GetKeyMatrices(ren, wcvc, norms, vcdc, wcdc);
  vtkNew<vtkMatrix4x4> shiftT, mcdc;
  shiftT->SetElement(3, 0, centre[0]);
  shiftT->SetElement(3, 1, centre[1]);
  shiftT->SetElement(3, 2, centre[2]);
  vtkMatrix4x4::Multiply4x4(shiftT, wcdc, mcdc);
  double eye[3], dop[3];
  camera->GetPosition(eye);
  camera->GetDirectionOfProjection(dop);
  const double* n = geometry->GetSliceNormal();
  const float eyeF[3] = { static_cast<float>(eye[0] - centre[0]),
    static_cast<float>(eye[1] - centre[1]), static_cast<float>(eye[2] - centre[2]) };
  const float dopF[3] = { static_cast<float>(dop[0]), static_cast<float>(dop[1]),
    static_cast<float>(dop[2]) };
  const float normalF[3] = { static_cast<float>(n[0]), static_cast<float>(n[1]),
    static_cast<float>(n[2]) };
  const double nearDistance = camera->GetClippingRange()[0];
  const double farDistance = camera->GetClippingRange()[1];
  float nearPlane = 0.0f;
  {
    // The near plane's offset along the normal, from the volume centre.
    double nearPoint[3];
    for (int c = 0; c < 3; ++c)
    {
      nearPoint[c] = eye[c] + nearDistance * dop[c] - centre[c];
    }
    nearPlane = static_cast<float>(vtkMath::Dot(n, nearPoint));
  }
  // Slicing box -> volume box coordinates, world directions -> volume box, the kept box, and
  // volume box -> texture coordinates (point samples at texel centres).
  float boxScale[3], boxShift[3], low[3], high[3], rows[3][3], texScale[3], texShift[3];
  for (int r = 0; r < 3; ++r)
  {
    const double extentWidth = box[2 * r + 1] - box[2 * r];
    boxScale[r] = static_cast<float>((slicingBox[2 * r + 1] - slicingBox[2 * r]) / extentWidth);
    boxShift[r] = static_cast<float>((slicingBox[2 * r] - box[2 * r]) / extentWidth);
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
         (origin[2] - centre[2]) * normal[2]) / length);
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
  auto setFrameUniforms = [&](vtkShaderProgram* program) {
    program->SetUniform3f("directionToBox0", rows[0]);
    program->SetUniform3f("directionToBox1", rows[1]);
    program->SetUniform3f("directionToBox2", rows[2]);
    program->SetUniform3f("sliceNormalWC", normalF);
    program->SetUniform3f("eyeWC", eyeF);
    program->SetUniform3f("viewDirectionWC", dopF);
    program->SetUniformi("parallelProjection", camera->GetParallelProjection() ? 1 : 0);
  };

  state->PushFramebufferBindings();
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_CULL_FACE);
  state->vtkglDepthMask(GL_FALSE);
  // Both targets before any texture is activated (allocating binds on the active unit).
  bool ok = Internals::EnsureTarget(win, in.ChordTexture, in.ChordFBO, width, height) &&
    Internals::EnsureTarget(win, in.AccumulationTexture, in.AccumulationFBO, width, height);

  // Pass 1: every pixel's chord through the volume, once per frame.
  if (ok)
  {
    in.ChordFBO->Bind(GL_FRAMEBUFFER);
    in.ChordFBO->ActivateDrawBuffer(0);
    state->vtkglViewport(0, 0, width, height);
    state->vtkglDisable(GL_BLEND);
    state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
    if (!in.Chords)
    {
      in.Chords.reset(
        new vtkOpenGLQuadHelper(win, vtkTextureSliceResolveVS, vtkTextureSliceChordFS, ""));
    }
    else
    {
      win->GetShaderCache()->ReadyShaderProgram(in.Chords->Program);
    }
    vtkShaderProgram* chords = in.Chords->Program;
    ok = chords && chords->GetCompiled();
    if (ok)
    {
      in.DepthTexture->Activate();
      chords->SetUniformi("sceneDepth", in.DepthTexture->GetTextureUnit());
      chords->SetUniformi("useSceneDepth", useDepth ? 1 : 0);
      setFrameUniforms(chords);
      // The camera's own terms: its rotation (view -> world is the transpose of WCVC's
      // rotation; the GL-layout matrix holds that transpose) and the projection's rows
      // (P = VCDC, stored transposed).
      const char* viewRows[3] = { "viewToWorld0", "viewToWorld1", "viewToWorld2" };
      for (int r = 0; r < 3; ++r)
      {
        const float row[3] = { static_cast<float>(wcvc->GetElement(r, 0)),
          static_cast<float>(wcvc->GetElement(r, 1)), static_cast<float>(wcvc->GetElement(r, 2)) };
        chords->SetUniform3f(viewRows[r], row);
      }
      auto P = [vcdc](int r, int c) { return static_cast<float>(vcdc->GetElement(c, r)); };
      const float projectionX[4] = { P(0, 0), P(0, 1), P(0, 2), P(0, 3) };
      const float projectionY[4] = { P(1, 1), P(1, 2), P(1, 3), 0.0f };
      const float depthTerms[2] = { -P(2, 2), P(2, 3) };
      chords->SetUniform4f("projectionX", projectionX);
      chords->SetUniform4f("projectionY", projectionY);
      chords->SetUniform2f("depthTerms", depthTerms);
      chords->SetUniformf("nearDistance", static_cast<float>(nearDistance));
      chords->SetUniformf("farDistance", static_cast<float>(farDistance));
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
    }
  }

  // Pass 2: the slices, back to front, into the float accumulation target.
  if (ok)
  {
    in.AccumulationFBO->Bind(GL_FRAMEBUFFER);
    in.AccumulationFBO->ActivateDrawBuffer(0);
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
    if (shaderBlend == SB_COMPOSITE)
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

    vtkShaderProgram* program =
      win->GetShaderCache()->ReadyShaderProgram(vtkTextureSliceVS,
        components > 1 ? in.MultiComponentFS.c_str() : vtkTextureSliceFS, "");
    ok = program != nullptr;
    if (ok)
    {
      program->SetUniformMatrix("MCDCMatrix", mcdc);
      setFrameUniforms(program);
      program->SetUniform3f("texScale", texScale);
      program->SetUniform3f("texShift", texShift);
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
      program->SetUniformf("nearPlane", nearPlane);
      program->SetUniformf("sliceSpacing", static_cast<float>(spacingWC));
      program->SetUniformf("unitDistance", static_cast<float>(unitDistance));
      program->SetUniformi("blendMode", shaderBlend);

      in.VolumeTexture->Activate();
      in.ChordTexture->Activate();
      program->SetUniformi("volumeTexture", in.VolumeTexture->GetTextureUnit());
      program->SetUniformi("chords", in.ChordTexture->GetTextureUnit());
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
      in.PositionVBO->Upload(positions, vtkOpenGLBufferObject::ArrayBuffer);
      in.BoxCoordVBO->Upload(boxCoords, vtkOpenGLBufferObject::ArrayBuffer);
      in.VAO->AddAttributeArray(
        program, in.PositionVBO, "vertexMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
      in.VAO->AddAttributeArray(
        program, in.BoxCoordVBO, "boxCoord", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(numVertices));
      in.VAO->Release();

      in.ChordTexture->Deactivate();
      for (auto& table : in.TableTextures)
      {
        if (table->GetHandle() && table->GetTextureUnit() >= 0)
        {
          table->Deactivate();
        }
      }
      in.VolumeTexture->Deactivate();
      stats->SetSlicesDrawn(geometry->GetNumberOfSlices());
      stats->SetVerticesDrawn(numVertices);
      stats->SetBricksDrawn(1);
    }
  }

  // Resolve: the float result (when kept) and the blend into VTK's framebuffer.
  ok = ok &&
    this->Resolve(win, shaderBlend, firstTable, valueToTable, width, height, originX, originY);
  state->PopFramebufferBindings();
  state->vtkglBlendEquationSeparate(
    static_cast<unsigned int>(blendEquationRGB), static_cast<unsigned int>(blendEquationAlpha));

  if (timing)
  {
    glEndQuery(GL_TIME_ELAPSED);
    GLuint64 ns = 0;
    glGetQueryObjectui64v(in.TimerQuery, GL_QUERY_RESULT, &ns);
    stats->SetGPUTimeSeconds(static_cast<double>(ns) * 1e-9);
  }
  if (!ok)
  {
    vtkErrorMacro("The slicing passes could not be set up (float target or shaders failed)");
    return;
  }
  stats->SetRendered(true);
}

//------------------------------------------------------------------------------
void vtkTextureSliceVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SlicingMode: " << (this->SlicingMode == VIEW_ALIGNED ? "view-aligned" : "axis-aligned") << "\n";
  os << indent << "SlicesPerVoxel: " << this->SlicesPerVoxel << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "MaxMemoryInBytes: " << this->MaxMemoryInBytes << "\n";
  os << indent << "KeepFloatResult: " << this->KeepFloatResult << "\n";
  os << indent << "LastRenderStatistics:\n";
  this->Internal->Statistics->PrintSelf(os, indent.GetNextIndent());
}
