#include "vtkTextureSliceBrickCache.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkScalarTextureEncoder.h"
#include "vtkTextureObject.h"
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
  if (it->second.Array)
  {
    it->second.Context->MakeCurrent();
    glDeleteTextures(1, &it->second.Array);
  }
  this->ResidentBytes -= it->second.Bytes;
  this->Resident.erase(it);
}

//------------------------------------------------------------------------------
vtkTextureObject* vtkTextureSliceBrickCache::Acquire(vtkOpenGLRenderWindow* window, int key,
  const int first[3], const int last[3], int interpolation, long long& uploaded, int& evicted)
{
  assert(this->Components > 0 && this->Encoders[0]);
  auto it = this->Resident.find(key);
  if (it != this->Resident.end() &&
    (!it->second.Texture || it->second.Texture->GetContext() != window ||
      !it->second.Texture->GetHandle() || !std::equal(first, first + 3, it->second.First) ||
      !std::equal(last, last + 3, it->second.Last)))
  {
    this->Evict(key);
    it = this->Resident.end();
  }
  if (it == this->Resident.end())
  {
    const long long bytes = this->BrickBytes(first, last);
    if (bytes > this->Budget)
    {
      vtkErrorMacro("A brick of " << (last[0] - first[0] + 1) << " x " << (last[1] - first[1] + 1)
                                  << " x " << (last[2] - first[2] + 1) << " texels needs " << bytes
                                  << " bytes, above the texture budget of " << this->Budget);
      return nullptr;
    }
    this->MakeRoom(bytes, evicted);
    // The brick's texels, components interleaved, x fastest.
    const int dims[3] = { last[0] - first[0] + 1, last[1] - first[1] + 1, last[2] - first[2] + 1 };
    const int texelBytes = this->Encoders[0]->GetBytesPerTexel();
    const size_t pixel = static_cast<size_t>(texelBytes) * this->Components;
    const bool whole = this->Components == 1 && std::equal(dims, dims + 3, this->Texels);
    const unsigned char* data = this->Encoders[0]->GetTexels().data();
    if (!whole)
    {
      this->Staging.resize(static_cast<size_t>(bytes));
      unsigned char* out = this->Staging.data();
      for (int k = first[2]; k <= last[2]; ++k)
      {
        for (int j = first[1]; j <= last[1]; ++j)
        {
          const size_t row =
            (static_cast<size_t>(k) * this->Texels[1] + static_cast<size_t>(j)) * this->Texels[0] +
            static_cast<size_t>(first[0]);
          for (int c = 0; c < this->Components; ++c)
          {
            const unsigned char* in = this->Encoders[c]->GetTexels().data() + row * texelBytes;
            if (this->Components == 1)
            {
              std::memcpy(out, in, static_cast<size_t>(dims[0]) * texelBytes);
              continue;
            }
            for (int i = 0; i < dims[0]; ++i)
            {
              std::memcpy(out + i * pixel + c * texelBytes,
                in + static_cast<size_t>(i) * texelBytes, static_cast<size_t>(texelBytes));
            }
          }
          out += static_cast<size_t>(dims[0]) * pixel;
        }
      }
      data = this->Staging.data();
    }
    static const unsigned int formats[3][4] = { { GL_R8, GL_RG8, GL_RGB8, GL_RGBA8 },
      { GL_R16, GL_RG16, GL_RGB16, GL_RGBA16 }, { GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F } };
    static const int types[3] = { VTK_UNSIGNED_CHAR, VTK_UNSIGNED_SHORT, VTK_FLOAT };
    const int format = this->Encoders[0]->GetFormat();
    Brick brick;
    brick.Texture = vtkSmartPointer<vtkTextureObject>::New();
    vtkTextureObject* tex = brick.Texture;
    tex->SetContext(window);
    tex->SetInternalFormat(formats[format][this->Components - 1]);
    tex->SetWrapS(vtkTextureObject::ClampToEdge);
    tex->SetWrapT(vtkTextureObject::ClampToEdge);
    tex->SetWrapR(vtkTextureObject::ClampToEdge);
    // vtkTextureObject sets the unpack alignment for its upload and binds the texture: the
    // caller's alignment and the unit's 3D binding are put back.
    GLint alignment = 4, binding = 0;
    glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
    glGetIntegerv(GL_TEXTURE_BINDING_3D, &binding);
    const bool ok = tex->Create3DFromRaw(
      dims[0], dims[1], dims[2], this->Components, types[format], const_cast<unsigned char*>(data));
    glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
    glBindTexture(GL_TEXTURE_3D, static_cast<GLuint>(binding));
    if (!whole)
    {
      this->Staging.clear();
      this->Staging.shrink_to_fit();
    }
    if (!ok)
    {
      vtkErrorMacro("Uploading a brick of " << dims[0] << " x " << dims[1] << " x " << dims[2]
                                            << " texels failed");
      tex->ReleaseGraphicsResources(window);
      return nullptr;
    }
    std::copy(first, first + 3, brick.First);
    std::copy(last, last + 3, brick.Last);
    brick.Bytes = bytes;
    this->ResidentBytes += bytes;
    uploaded += bytes;
    it = this->Resident.emplace(key, brick).first;
  }
  it->second.LastUse = ++this->Clock;
  const int filter = interpolation == VTK_NEAREST_INTERPOLATION ? vtkTextureObject::Nearest
                                                                : vtkTextureObject::Linear;
  it->second.Texture->SetMinificationFilter(filter);
  it->second.Texture->SetMagnificationFilter(filter);
  return it->second.Texture;
}

//------------------------------------------------------------------------------
bool vtkTextureSliceBrickCache::MakeRoom(long long bytes, int& evicted)
{
  while (this->ResidentBytes + bytes > this->Budget && !this->Resident.empty())
  {
    auto oldest = std::min_element(this->Resident.begin(), this->Resident.end(),
      [](const auto& a, const auto& b) { return a.second.LastUse < b.second.LastUse; });
    this->Evict(oldest->first);
    ++evicted;
  }
  return this->ResidentBytes + bytes <= this->Budget;
}

//------------------------------------------------------------------------------
unsigned int vtkTextureSliceBrickCache::AcquireStack(vtkOpenGLRenderWindow* window, int key,
  int axis, const int first[3], const int last[3], long long& uploaded, int& evicted)
{
  assert(this->Components > 0 && this->Encoders[0] && axis >= 0 && axis < 3);
  auto it = this->Resident.find(key);
  if (it != this->Resident.end() &&
    (it->second.Context != window || !it->second.Array ||
      !std::equal(first, first + 3, it->second.First) ||
      !std::equal(last, last + 3, it->second.Last)))
  {
    this->Evict(key);
    it = this->Resident.end();
  }
  if (it == this->Resident.end())
  {
    const long long bytes = this->BrickBytes(first, last);
    if (bytes > this->Budget)
    {
      vtkErrorMacro(
        "A stack brick of " << bytes << " bytes is above the texture budget of " << this->Budget);
      return 0;
    }
    this->MakeRoom(bytes, evicted);
    const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
    const int dims[3] = { last[0] - first[0] + 1, last[1] - first[1] + 1, last[2] - first[2] + 1 };
    const int texelBytes = this->Encoders[0]->GetBytesPerTexel();
    // Planes along the axis, rows along v, texels along u, components interleaved.
    this->Staging.resize(static_cast<size_t>(bytes));
    unsigned char* out = this->Staging.data();
    const size_t stride[3] = { 1, static_cast<size_t>(this->Texels[0]),
      static_cast<size_t>(this->Texels[0]) * this->Texels[1] };
    for (int p = first[axis]; p <= last[axis]; ++p)
    {
      for (int j = first[v]; j <= last[v]; ++j)
      {
        for (int i = first[u]; i <= last[u]; ++i)
        {
          const size_t id = p * stride[axis] + j * stride[v] + i * stride[u];
          for (int c = 0; c < this->Components; ++c)
          {
            std::memcpy(out, this->Encoders[c]->GetTexels().data() + id * texelBytes,
              static_cast<size_t>(texelBytes));
            out += texelBytes;
          }
        }
      }
    }
    static const unsigned int formats[3][4] = { { GL_R8, GL_RG8, GL_RGB8, GL_RGBA8 },
      { GL_R16, GL_RG16, GL_RGB16, GL_RGBA16 }, { GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F } };
    static const unsigned int pixelFormats[4] = { GL_RED, GL_RG, GL_RGB, GL_RGBA };
    static const unsigned int pixelTypes[3] = { GL_UNSIGNED_BYTE, GL_UNSIGNED_SHORT, GL_FLOAT };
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
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, static_cast<GLint>(formats[format][this->Components - 1]),
      dims[u], dims[v], dims[axis], 0, pixelFormats[this->Components - 1], pixelTypes[format],
      this->Staging.data());
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    const bool ok = glGetError() == GL_NO_ERROR;
    glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
    glBindTexture(GL_TEXTURE_2D_ARRAY, static_cast<GLuint>(binding));
    this->Staging.clear();
    this->Staging.shrink_to_fit();
    if (!ok)
    {
      glDeleteTextures(1, &handle);
      vtkErrorMacro("Uploading a stack brick of " << dims[u] << " x " << dims[v] << " x "
                                                  << dims[axis] << " texels failed");
      return 0;
    }
    Brick brick;
    brick.Array = handle;
    brick.Context = window;
    std::copy(first, first + 3, brick.First);
    std::copy(last, last + 3, brick.Last);
    brick.Bytes = bytes;
    this->ResidentBytes += bytes;
    uploaded += bytes;
    it = this->Resident.emplace(key, brick).first;
  }
  it->second.LastUse = ++this->Clock;
  return it->second.Array;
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
