// Private to Lamina (not installed, not wrapped).
// The region of interest (OpenGL Volumizer's volume geometry): its boundary surface, rebuilt
// when the region changes, and per pixel the boundary's crossings along a pass's slice normal
// (up to MaxLayers), depth-peeled into two float textures the slice shaders clamp every slab
// to. Owns its targets, buffers and query.
#ifndef vtkTextureSliceRegionPass_h
#define vtkTextureSliceRegionPass_h

#include "vtkNew.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkRegionOfInterestSurface.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtkTextureSliceHelperErrors.h" // for MapperPart

class vtkDataSet;
class vtkMatrix4x4;
class vtkObject;
class vtkOpenGLRenderWindow;
class vtkOpenGLState;
class vtkShaderProgram;
class vtkWindow;

namespace lamina
{
class RegionPass : public MapperPart
{
public:
  /// Warnings are reported on `owner` (the mapper), the surface's errors caught by `errors`.
  RegionPass(vtkObject* owner, HelperErrors& errors);

  /// The region (held, not copied), or nullptr.
  void SetRegion(vtkDataSet* region) { this->Region = region; }
  vtkDataSet* GetRegion() { return this->Region; }

  /// The region's boundary for this frame (rebuilt when the region changed); false, with the
  /// surface's error to take, when the region cannot be used. True without a region.
  bool Update();

  /// The boundary's bounds (data coordinates; after Update()).
  const double* GetBounds() { return this->Surface->GetBounds(); }

  /// Whether the eye (world) lies inside the region, whose data `propMatrix` places.
  bool EyeInside(vtkMatrix4x4* propMatrix, const double eye[3]);

  /// The region's crossings at every pixel: its boundary depth-peeled (each pass keeps the
  /// nearest crossing behind the last pass's), layer i into channel i % 4 of layer texture i / 4
  /// as an offset along `normal` (3e38 where a pixel has fewer). Depth clamping keeps the
  /// crossings between the eye and the near plane, so along a perspective ray the crossings
  /// start at the eye: where the eye lies inside the region, layer 0 is the eye's own offset
  /// (the same at every pixel) and peeling starts at layer 1; a parallel view rasterizes the
  /// whole line. A pass that draws nothing ends the peeling. `propMatrix` places the region's
  /// data in the world, `centre` is the model origin (world), `eye` the eye in model
  /// coordinates. Returns the number of layers, or -1 when the targets cannot be made. Leaves
  /// the framebuffer bindings to the caller and restores the colour mask and depth clamping; the
  /// caller restores depth test, mask and func.
  int Peel(vtkOpenGLRenderWindow* win, vtkMatrix4x4* propMatrix, const double centre[3],
    vtkMatrix4x4* mcdc, const double normal[3], const double eye[3], const double viewDirection[3],
    bool parallel, bool eyeInside, int width, int height);

  /// The slice program's "regionLayers0/1" and "regionLayerCount" (`layers` from Peel()),
  /// activated; Deactivate() after the draw.
  void Activate(vtkShaderProgram* program, int layers);
  void Deactivate();

  static constexpr int MaxLayers = 8;

  void Release(vtkWindow* window);

private:
  /// Peel()'s passes: the boundary drawn (`corners` corners) once per layer into its channel,
  /// after the eye's layer when `eyeInside`, until a pass draws nothing or MaxLayers are peeled;
  /// returns the number of layers.
  int PeelLayers(
    vtkShaderProgram* program, vtkOpenGLState* state, vtkIdType corners, bool eyeInside);

  vtkSmartPointer<vtkDataSet> Region;
  // Its boundary (data coordinates), uploaded relative to its bounds' centre; per pixel its
  // crossings (up to 8, four to a float texture), peeled with two depth textures in turn.
  vtkNew<vtkRegionOfInterestSurface> Surface;
  vtkNew<vtkTextureObject> Layers[2];
  vtkNew<vtkTextureObject> Depth[2];
  vtkNew<vtkOpenGLFramebufferObject> FBO;
  vtkNew<vtkOpenGLBufferObject> VBO;
  vtkNew<vtkOpenGLVertexArrayObject> VAO;
  int UploadedBuild = -1;        // the surface build whose boundary VBO holds
  double Shift[3] = { 0, 0, 0 }; // the uploaded corners are relative to this point
  unsigned int Query = 0;
  bool WarnedLayers = false;
};
}

#endif
