#include "vtkTextureSliceVolumeInput.h"

#include "vtkAxisAlignedSliceGeometry.h"
#include "vtkDataArray.h"
#include "vtkObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceGL.h"
#include "vtkTextureSliceHelperErrors.h"
#include "vtkTextureSliceRenderStatistics.h"
#include "vtkTextureSliceShaders.h"
#include "vtkTransferFunctionAdaptor.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>

namespace lamina
{
VolumeInput::VolumeInput(vtkObject* owner, HelperErrors& errors)
  : MapperPart(owner, errors)
{
  for (auto& encoder : this->Encoders)
  {
    errors.Watch(encoder);
  }
}

void VolumeInput::SetStacks(vtkOpenGLRenderWindow* win, bool stacks)
{
  if (this->LayoutForStacks != stacks)
  {
    this->BrickCache->ReleaseGraphicsResources(win);
    this->LayoutForStacks = stacks;
    this->LayoutBudget = -1; // lay out again for this mode's limits
  }
}

bool VolumeInput::PrepareBricks(vtkOpenGLRenderWindow* win, vtkDataArray* scalars, bool cellData,
  const int texDims[3], bool stacks, vtkIdType budget)
{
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
  if (this->UploadedArray != scalars || this->UploadedArrayMTime != scalars->GetMTime() ||
    this->CellData != cellData || !std::equal(texDims, texDims + 3, this->TextureDims) ||
    components != this->UploadedComponents)
  {
    this->StackTexelsReady = false; // the encoders now hold this array's texels
    this->UploadedArray = nullptr;
    for (int i = 0; i < components; ++i)
    {
      if (!this->Encoders[i]->Encode(scalars, i))
      {
        vtkErrorWithObjectMacro(
          this->Owner, "The scalars cannot be uploaded: " << this->Errors.Take());
        return false;
      }
    }
    this->UploadedArray = scalars;
    this->UploadedArrayMTime = scalars->GetMTime();
    this->UploadedComponents = components;
    this->CellData = cellData;
    std::copy(texDims, texDims + 3, this->TextureDims);
    newData = true;
  }
  if (newData || this->LayoutBudget != budget || this->LayoutTextureLimit != limit)
  {
    const long long texelBytes =
      static_cast<long long>(components) * this->Encoders[0]->GetBytesPerTexel();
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
        vtkErrorWithObjectMacro(this->Owner,
          "MaxMemoryInBytes " << budget << " cannot hold even one brick of " << block
                              << "^3 voxels (" << brickBytes()
                              << " bytes with its ghost texels): raise it");
        return false;
      }
    }
    if (!this->Layout->Configure(points, cellData, block, brick) ||
      !this->Layout->ComputeRanges(scalars, 0))
    {
      vtkErrorWithObjectMacro(
        this->Owner, "The volume cannot be split into bricks: " << this->Errors.Take());
      return false;
    }
    this->LayoutBudget = budget;
    this->LayoutTextureLimit = limit;
    this->ClassifiedFor.clear();
    ++this->LayoutGeneration;
  }
  vtkScalarTextureEncoder* encoders[4] = { this->Encoders[0], this->Encoders[1], this->Encoders[2],
    this->Encoders[3] };
  this->BrickCache->SetSource(encoders, components, texDims, this->LayoutGeneration);
  this->BrickCache->SetBudget(budget);
  return true;
}

void VolumeInput::ClassifyBlocks(int shaderBlend, const double* isoValues, int numberOfIsoValues,
  int components, bool preIntegration, bool emptySpaceSkipping, vtkTransferFunctionAdaptor* adaptor)
{
  std::vector<double> key = { static_cast<double>(shaderBlend), static_cast<double>(components),
    static_cast<double>(adaptor->GetBuildCount()), static_cast<double>(this->LayoutGeneration),
    emptySpaceSkipping ? 1.0 : 0.0, preIntegration ? 1.0 : 0.0 };
  key.insert(key.end(), isoValues, isoValues + numberOfIsoValues);
  if (key == this->ClassifiedFor)
  {
    return;
  }
  this->ClassifiedFor = key;
  // A pre-integrated slab integrates the field between its two ends, half a slice either side
  // of its sample: its block's range does not bound it (not classified yet: every block drawn).
  if (!emptySpaceSkipping || components > 1 || shaderBlend == SB_AVERAGE ||
    shaderBlend == SB_ADDITIVE || preIntegration)
  {
    this->Layout->ClassifyAllVisible();
    return;
  }
  if (shaderBlend == SB_ISOSURFACE)
  {
    // The encoder may round the data (to float): a margin of a millionth of the range.
    const double* range = this->Encoders[0]->GetFiniteRange();
    const double margin = 1e-6 * std::max(std::abs(range[0]), std::abs(range[1]));
    this->Layout->Classify(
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
  this->Layout->Classify(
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

bool VolumeInput::EnsureStacks(vtkDataArray* scalars, bool cellData, const int texDims[3],
  int required, vtkIdType budget, vtkTextureSliceRenderStatistics* stats)
{
  const int components = scalars->GetNumberOfComponents();
  if (this->StackArray != scalars || this->StackArrayMTime != scalars->GetMTime() ||
    this->StackCellData != cellData || this->StackComponents != components ||
    !std::equal(texDims, texDims + 3, this->StackDims))
  {
    this->ReleaseStacks();
    this->StackTexelsReady = false;
    this->StackArray = scalars;
    this->StackArrayMTime = scalars->GetMTime();
    this->StackCellData = cellData;
    this->StackComponents = components;
    std::copy(texDims, texDims + 3, this->StackDims);
  }
  int missing = 0, needed = 0;
  vtkIdType stackBytes = 0; // every stack holds the whole volume
  for (int a = 0; a < 3; ++a)
  {
    needed += (required >> a) & 1;
    if (((required >> a) & 1) && !this->Stacks[a].Handle)
    {
      missing |= 1 << a;
    }
    stackBytes = this->Stacks[a].Handle ? this->Stacks[a].Bytes : stackBytes;
  }
  if (missing && !this->StackTexelsReady)
  {
    for (int i = 0; i < components; ++i)
    {
      if (!this->Encoders[i]->Encode(scalars, i))
      {
        this->StackArray = nullptr;
        vtkErrorWithObjectMacro(
          this->Owner, "The scalars cannot be uploaded: " << this->Errors.Take());
        return false;
      }
    }
    this->StackTexelsReady = true;
  }
  const int texelBytes = this->Encoders[0]->GetBytesPerTexel();
  if (!stackBytes)
  {
    stackBytes = scalars->GetNumberOfTuples() * components * texelBytes;
  }
  // The budget, also when the stacks are already resident (it may have been lowered).
  if (needed * stackBytes > budget)
  {
    vtkErrorWithObjectMacro(this->Owner,
      "The " << needed << " stack" << (needed > 1 ? "s" : "") << " this view needs take "
             << needed * stackBytes << " bytes of texture, above MaxMemoryInBytes " << budget
             << " (bricking is not supported yet)");
    return false;
  }
  // Room: evict the stacks this view does not need, first-come first-out by axis.
  for (int b = 0; b < 3; ++b)
  {
    const vtkIdType incoming = missing ? stackBytes : 0;
    if (this->ResidentStackBytes() + incoming > budget && !((required >> b) & 1) &&
      this->Stacks[b].Handle)
    {
      glDeleteTextures(1, &this->Stacks[b].Handle);
      this->Stacks[b] = Stack();
    }
  }
  if (!missing)
  {
    return true;
  }
  GLint maxSize = 0, maxLayers = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
  const int format = this->Encoders[0]->GetFormat();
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
    ok = this->UploadStack(a, texDims, components, texelBytes, format, stackBytes, required, budget,
      maxSize, maxLayers, stats);
  }
  this->Interleaved.clear();
  this->Interleaved.shrink_to_fit();
  glPixelStorei(GL_UNPACK_ALIGNMENT, previousAlignment);
  glBindTexture(GL_TEXTURE_2D_ARRAY, static_cast<GLuint>(previousBinding));
  return ok;
}

bool VolumeInput::UploadStack(int a, const int texDims[3], int components, int texelBytes,
  int format, vtkIdType stackBytes, int required, vtkIdType budget, int maxSize, int maxLayers,
  vtkTextureSliceRenderStatistics* stats)
{
  int u, v;
  vtkAxisAlignedSliceGeometry::GetInPlaneAxes(a, u, v);
  if (texDims[u] > maxSize || texDims[v] > maxSize || texDims[a] > maxLayers)
  {
    vtkErrorWithObjectMacro(this->Owner,
      "Stack " << a << " needs " << texDims[a] << " layers of " << texDims[u] << " x " << texDims[v]
               << " texels, above GL_MAX_ARRAY_TEXTURE_LAYERS " << maxLayers
               << " or GL_MAX_TEXTURE_SIZE " << maxSize << " (bricking is not supported yet)");
    return false;
  }
  // Room: evict the stacks this view does not need.
  for (int b = 0; b < 3; ++b)
  {
    if (this->ResidentStackBytes() + stackBytes > budget && !((required >> b) & 1) &&
      this->Stacks[b].Handle)
    {
      glDeleteTextures(1, &this->Stacks[b].Handle);
      this->Stacks[b] = Stack();
    }
  }
  const std::uint8_t* texels[4] = {};
  for (int c = 0; c < components; ++c)
  {
    texels[c] = this->Encoders[c]->GetTexels().data();
  }
  GLenum error = GL_NO_ERROR;
  const unsigned int handle =
    UploadStackArray(texels, components, texelBytes, format, texDims, a, this->Interleaved, error);
  if (!handle)
  {
    vtkErrorWithObjectMacro(this->Owner,
      "Uploading stack " << a << " (" << texDims[a] << " layers of " << texDims[u] << " x "
                         << texDims[v] << ") failed: GL error " << error);
    return false;
  }
  this->Stacks[a].Handle = handle;
  this->Stacks[a].Bytes = stackBytes;
  stats->SetStacksUploaded(stats->GetStacksUploaded() | (1 << a));
  stats->SetVolumeBytesUploaded(stats->GetVolumeBytesUploaded() + stackBytes);
  return true;
}

vtkIdType VolumeInput::ResidentStackBytes() const
{
  return this->Stacks[0].Bytes + this->Stacks[1].Bytes + this->Stacks[2].Bytes;
}

void VolumeInput::ReleaseStacks()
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

void VolumeInput::Release(vtkWindow* window, bool current)
{
  if (current)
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
  this->UploadedArray = nullptr;
}
}
