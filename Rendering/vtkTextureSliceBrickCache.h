/**
 * @class   vtkTextureSliceBrickCache
 * @brief   Texture memory as a cache of volume bricks: 3D textures cut from texels held in main
 *          memory, uploaded when a frame first needs them and kept, least recently used first
 *          out, while a byte budget allows (as SGI's OpenGL Volumizer paged its bricks).
 *
 * The source is a volume's encoded texels (vtkScalarTextureEncoder, one encoder per component,
 * all of one format), SetSource(); a brick is a box of those texels, first to last per axis.
 * Acquire() returns a brick's texture, uploading it (its components interleaved) when it is not
 * resident; to make room it first evicts the least recently used bricks, which may include
 * bricks already drawn earlier in the same frame, so a frame whose bricks do not fit together
 * still draws them all, one after the other. A source with a new generation (new data, a new
 * layout) drops every brick.
 *
 * Supports: 1..4 components of 8-bit, 16-bit normalized or 32-bit float texels, clamp-to-edge
 * textures (the caller sets the filter when it binds one).
 * Does not support: sharing bricks between contexts (one context per cache), compressed or
 * sparse textures.
 */
#ifndef vtkTextureSliceBrickCache_h
#define vtkTextureSliceBrickCache_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h" // for the textures
#include "vtkWeakPointer.h"  // for the bricks' context

#include <map>    // for the resident bricks
#include <vector> // for the staging buffer

class vtkOpenGLRenderWindow;
class vtkScalarTextureEncoder;
class vtkTextureObject;
class vtkWindow;

class LAMINAVOLUMESLICING_EXPORT vtkTextureSliceBrickCache : public vtkObject
{
public:
  static vtkTextureSliceBrickCache* New();
  vtkTypeMacro(vtkTextureSliceBrickCache, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * The texels bricks are cut from: `components` encoders (held, not copied) of a volume of
   * `texels` texels per axis. A `generation` other than the last one drops every brick.
   */
  void SetSource(vtkScalarTextureEncoder* const* encoders, int components, const int texels[3],
    unsigned long generation);

  /// The most bytes resident bricks may hold. Default 1 GiB.
  vtkSetMacro(Budget, long long);
  vtkGetMacro(Budget, long long);

  /// The bytes a brick of these texels takes.
  long long BrickBytes(const int first[3], const int last[3]) const;

  /**
   * The texture of brick `key` (texels first..last inclusive), uploaded (and room made for it)
   * when not resident. The context must be current; the caller binds the texture and sets its
   * filter. Adds the bytes uploaded and the bricks evicted. Returns nullptr (with an error) when
   * the brick alone exceeds the budget or the upload fails.
   */
  vtkTextureObject* Acquire(vtkOpenGLRenderWindow* window, int key, const int first[3],
    const int last[3], long long& uploaded, int& evicted);

  /**
   * The axis-aligned mode's brick: stack `axis` of brick `key` (texels first..last inclusive) as
   * a 2D texture array, one layer per texel plane along `axis`, texels along the other two axes
   * (lower index first), components interleaved; uploaded when not resident, as Acquire(). The
   * key must differ from every 3D brick's. Returns the texture name, or 0 (with an error).
   */
  unsigned int AcquireStack(vtkOpenGLRenderWindow* window, int key, int axis, const int first[3],
    const int last[3], long long& uploaded, int& evicted);

  /// Whether brick `key` is resident now.
  bool IsResident(int key) const { return this->Resident.count(key) != 0; }
  long long GetResidentBytes() const { return this->ResidentBytes; }
  int GetNumberOfResidentBricks() const { return static_cast<int>(this->Resident.size()); }

  /// Drops every brick (their textures are released in `window`'s context when given).
  void ReleaseGraphicsResources(vtkWindow* window);

protected:
  vtkTextureSliceBrickCache();
  ~vtkTextureSliceBrickCache() override;

private:
  vtkTextureSliceBrickCache(const vtkTextureSliceBrickCache&) = delete;
  void operator=(const vtkTextureSliceBrickCache&) = delete;

  struct Brick
  {
    vtkSmartPointer<vtkTextureObject> Texture; // a 3D brick
    unsigned int Array = 0;                    // or a stack (GL_TEXTURE_2D_ARRAY)
    // The window the brick lives in; null once that window is deleted (its textures went with it).
    vtkWeakPointer<vtkOpenGLRenderWindow> Context;
    int First[3] = { 0, 0, 0 };
    int Last[3] = { 0, 0, 0 };
    long long Bytes = 0;
    unsigned long long LastUse = 0;
  };
  void Evict(int key);
  void MakeRoom(long long bytes, int& evicted);
  // The resident brick `key` if it still holds these texels in this context (a 2D array or a 3D
  // texture as `array` says), marked used; a stale one is evicted and nullptr returned.
  Brick* Find(
    int key, vtkOpenGLRenderWindow* window, bool array, const int first[3], const int last[3]);
  // The brick's bytes, and room for them; false (with an error) when it alone exceeds the budget.
  bool Reserve(const int first[3], const int last[3], long long& bytes, int& evicted);
  // The texels first..last in a 2D array's order for stack `axis`: planes along the axis, rows
  // along the higher other axis, texels along the lower (axis 2: a 3D texture's order),
  // components interleaved; the encoder's own texels where they already are in that order.
  const unsigned char* Gather(int axis, const int first[3], const int last[3], long long bytes);
  // Records an uploaded brick: its texels, bytes, context and use.
  void Insert(int key, Brick brick, vtkOpenGLRenderWindow* window, const int first[3],
    const int last[3], long long bytes, long long& uploaded);

  vtkScalarTextureEncoder* Encoders[4] = { nullptr, nullptr, nullptr, nullptr };
  int Components = 0;
  int Texels[3] = { 0, 0, 0 };
  unsigned long Generation = 0;
  long long Budget = 1LL << 30;
  std::map<int, Brick> Resident;
  long long ResidentBytes = 0;
  unsigned long long Clock = 0;
  std::vector<unsigned char> Staging;
};

#endif
