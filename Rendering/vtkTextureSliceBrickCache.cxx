#include "vtkTextureSliceBrickCache.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceGL.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cassert>
#include <cstring>

vtkStandardNewMacro(vtkTextureSliceBrickCache);

vtkTextureSliceBrickCache::vtkTextureSliceBrickCache() = default;

vtkTextureSliceBrickCache::~vtkTextureSliceBrickCache()
{
  // Textures still resident release themselves when their context is gone; the mapper releases
  // them in its context first (ReleaseGraphicsResources()).
  this->Resident.clear();
}

//------------------------------------------------------------------------------
void vtkTextureSliceBrickCache::SetSource(vtkScalarTextureEncoder* const* encoders, int components,
  const int texels[3], unsigned long generation)
{
  assert(components >= 1 && components <= 4);
  if (generation != this->Generation || components != this->Components ||
    !std::equal(texels, texels + 3, this->Texels))
  {
    this->ReleaseGraphicsResources(nullptr);
  }
  std::copy(encoders, encoders + components, this->Encoders);
  this->Components = components;
  std::copy(texels, texels + 3, this->Texels);
  this->Generation = generation;
}

//------------------------------------------------------------------------------
long long vtkTextureSliceBrickCache::BrickBytes(const int first[3], const int last[3]) const
{
  const int texelBytes = this->Encoders[0] ? this->Encoders[0]->GetBytesPerTexel() : 1;
  return static_cast<long long>(last[0] - first[0] + 1) * (last[1] - first[1] + 1) *
    (last[2] - first[2] + 1) * this->Components * texelBytes;
}

//------------------------------------------------------------------------------
void vtkTextureSliceBrickCache::Evict(int key)
{
  auto it = this->Resident.find(key);
  assert(it != this->Resident.end());
  if (it->second.Texture)
  {
    it->second.Texture->ReleaseGraphicsResources(it->second.Texture->GetContext());
  }
  if (it->second.Array && it->second.Context)
  {
    it->second.Context->MakeCurrent();
    glDeleteTextures(1, &it->second.Array);
  }
  this->ResidentBytes -= it->second.Bytes;
  this->Resident.erase(it);
}

//------------------------------------------------------------------------------
vtkTextureSliceBrickCache::Brick* vtkTextureSliceBrickCache::Find(
  int key, vtkOpenGLRenderWindow* window, bool array, const int first[3], const int last[3])
{
  auto it = this->Resident.find(key);
  if (it == this->Resident.end())
  {
    return nullptr;
  }
  const Brick& b = it->second;
  const bool valid =
    array ? b.Array != 0 : b.Texture && b.Texture->GetHandle() && b.Texture->GetContext() == window;
  if (valid && b.Context == window && std::equal(first, first + 3, b.First) &&
    std::equal(last, last + 3, b.Last))
  {
    it->second.LastUse = ++this->Clock;
    return &it->second;
  }
  this->Evict(key); // stale: another context, kind or box
  return nullptr;
}

//------------------------------------------------------------------------------
bool vtkTextureSliceBrickCache::Reserve(
  const int first[3], const int last[3], long long& bytes, int& evicted)
{
  bytes = this->BrickBytes(first, last);
  if (bytes > this->Budget)
  {
    vtkErrorMacro("A brick of " << (last[0] - first[0] + 1) << " x " << (last[1] - first[1] + 1)
                                << " x " << (last[2] - first[2] + 1) << " texels needs " << bytes
                                << " bytes, above the texture budget of " << this->Budget);
    return false;
  }
  this->MakeRoom(bytes, evicted);
  return true;
}

//------------------------------------------------------------------------------
const unsigned char* vtkTextureSliceBrickCache::Gather(
  int axis, const int first[3], const int last[3], long long bytes)
{
  const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
  const int texelBytes = this->Encoders[0]->GetBytesPerTexel();
  const bool whole = this->Components == 1 && axis == 2 && first[0] == 0 && first[1] == 0 &&
    first[2] == 0 && last[0] == this->Texels[0] - 1 && last[1] == this->Texels[1] - 1 &&
    last[2] == this->Texels[2] - 1;
  if (whole)
  {
    return this->Encoders[0]->GetTexels().data(); // the encoder's own texels, in this order
  }
  this->Staging.resize(static_cast<size_t>(bytes));
  unsigned char* out = this->Staging.data();
  const size_t stride[3] = { 1, static_cast<size_t>(this->Texels[0]),
    static_cast<size_t>(this->Texels[0]) * this->Texels[1] };
  const size_t rowTexels = static_cast<size_t>(last[u] - first[u] + 1);
  for (int p = first[axis]; p <= last[axis]; ++p)
  {
    for (int j = first[v]; j <= last[v]; ++j)
    {
      const size_t row = p * stride[axis] + j * stride[v] + first[u] * stride[u];
      if (this->Components == 1 && u == 0)
      {
        // One component along x: the row is contiguous.
        std::memcpy(
          out, this->Encoders[0]->GetTexels().data() + row * texelBytes, rowTexels * texelBytes);
        out += rowTexels * texelBytes;
        continue;
      }
      for (size_t i = 0; i < rowTexels; ++i)
      {
        const size_t id = row + i * stride[u];
        for (int c = 0; c < this->Components; ++c)
        {
          std::memcpy(out, this->Encoders[c]->GetTexels().data() + id * texelBytes,
            static_cast<size_t>(texelBytes));
          out += texelBytes;
        }
      }
    }
  }
  return this->Staging.data();
}

//------------------------------------------------------------------------------
void vtkTextureSliceBrickCache::Insert(int key, Brick brick, vtkOpenGLRenderWindow* window,
  const int first[3], const int last[3], long long bytes, long long& uploaded)
{
  this->Staging.clear();
  this->Staging.shrink_to_fit();
  brick.Context = window;
  std::copy(first, first + 3, brick.First);
  std::copy(last, last + 3, brick.Last);
  brick.Bytes = bytes;
  brick.LastUse = ++this->Clock;
  this->ResidentBytes += bytes;
  uploaded += bytes;
  this->Resident.emplace(key, brick);
}

//------------------------------------------------------------------------------
vtkTextureObject* vtkTextureSliceBrickCache::Acquire(vtkOpenGLRenderWindow* window, int key,
  const int first[3], const int last[3], long long& uploaded, int& evicted)
{
  assert(this->Components > 0 && this->Encoders[0]);
  if (Brick* resident = this->Find(key, window, false, first, last))
  {
    return resident->Texture;
  }
  long long bytes = 0;
  if (!this->Reserve(first, last, bytes, evicted))
  {
    return nullptr;
  }
  // The brick's texels, components interleaved, x fastest.
  const unsigned char* data = this->Gather(2, first, last, bytes);
  const int dims[3] = { last[0] - first[0] + 1, last[1] - first[1] + 1, last[2] - first[2] + 1 };
  Brick brick;
  brick.Texture = vtkSmartPointer<vtkTextureObject>::New();
  vtkTextureObject* tex = brick.Texture;
  const bool ok =
    lamina::Upload3D(window, tex, this->Encoders[0]->GetFormat(), this->Components, dims, data);
  if (!ok)
  {
    this->Staging.clear();
    vtkErrorMacro("Uploading a brick of " << dims[0] << " x " << dims[1] << " x " << dims[2]
                                          << " texels failed");
    tex->ReleaseGraphicsResources(window);
    return nullptr;
  }
  this->Insert(key, brick, window, first, last, bytes, uploaded);
  return tex;
}

//------------------------------------------------------------------------------
void vtkTextureSliceBrickCache::MakeRoom(long long bytes, int& evicted)
{
  while (this->ResidentBytes + bytes > this->Budget && !this->Resident.empty())
  {
    auto oldest = std::min_element(this->Resident.begin(), this->Resident.end(),
      [](const auto& a, const auto& b) { return a.second.LastUse < b.second.LastUse; });
    this->Evict(oldest->first);
    ++evicted;
  }
}

//------------------------------------------------------------------------------
unsigned int vtkTextureSliceBrickCache::AcquireStack(vtkOpenGLRenderWindow* window, int key,
  int axis, const int first[3], const int last[3], long long& uploaded, int& evicted)
{
  assert(this->Components > 0 && this->Encoders[0] && axis >= 0 && axis < 3);
  if (Brick* resident = this->Find(key, window, true, first, last))
  {
    return resident->Array;
  }
  long long bytes = 0;
  if (!this->Reserve(first, last, bytes, evicted))
  {
    return 0;
  }
  // Planes along the axis, rows along v, texels along u, components interleaved.
  const unsigned char* data = this->Gather(axis, first, last, bytes);
  const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
  const int dims[3] = { last[0] - first[0] + 1, last[1] - first[1] + 1, last[2] - first[2] + 1 };
  const int format = this->Encoders[0]->GetFormat();
  GLint alignment = 4, binding = 0;
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
  glGetIntegerv(GL_TEXTURE_BINDING_2D_ARRAY, &binding);
  while (glGetError() != GL_NO_ERROR)
  {
  }
  GLuint handle = 0;
  glGenTextures(1, &handle);
  glBindTexture(GL_TEXTURE_2D_ARRAY, handle);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0,
    static_cast<GLint>(lamina::kInternalFormats[format][this->Components - 1]), dims[u], dims[v],
    dims[axis], 0, lamina::kPixelFormats[this->Components - 1], lamina::kPixelTypes[format], data);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  const bool ok = glGetError() == GL_NO_ERROR;
  glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  glBindTexture(GL_TEXTURE_2D_ARRAY, static_cast<GLuint>(binding));
  if (!ok)
  {
    this->Staging.clear();
    glDeleteTextures(1, &handle);
    vtkErrorMacro("Uploading a stack brick of " << dims[u] << " x " << dims[v] << " x "
                                                << dims[axis] << " texels failed");
    return 0;
  }
  Brick brick;
  brick.Array = handle;
  this->Insert(key, brick, window, first, last, bytes, uploaded);
  return handle;
}

//------------------------------------------------------------------------------
void vtkTextureSliceBrickCache::ReleaseGraphicsResources(vtkWindow* window)
{
  for (auto& entry : this->Resident)
  {
    if (entry.second.Texture)
    {
      entry.second.Texture->ReleaseGraphicsResources(
        window ? window : entry.second.Texture->GetContext());
    }
    if (entry.second.Array && entry.second.Context)
    {
      entry.second.Context->MakeCurrent();
      glDeleteTextures(1, &entry.second.Array);
    }
  }
  this->Resident.clear();
  this->ResidentBytes = 0;
}

//------------------------------------------------------------------------------
void vtkTextureSliceBrickCache::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Budget: " << this->Budget << "\n";
  os << indent << "ResidentBricks: " << this->Resident.size() << " (" << this->ResidentBytes
     << " bytes)\n";
}
