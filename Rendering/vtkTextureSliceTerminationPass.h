// Private to Lamina (not installed, not wrapped).
// Early termination of the view-aligned front-to-back composite: pixels whose opacity reached the
// threshold get depth 0 in a depth target the slices are tested against (drawn at depth 0.5),
// tested every Interval slices; and occlusion queries that skip a brick whose every pixel has
// terminated. Owns its depth target, quad, queries and the occluder's buffers; writes the
// statistic TerminatedPixels.
#ifndef vtkTextureSliceTerminationPass_h
#define vtkTextureSliceTerminationPass_h

#include "vtkNew.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkTextureObject.h"
#include "vtkType.h"
#include "vtkVolumeBrickLayout.h"

#include <memory>

class vtkMatrix4x4;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkTextureSliceRenderStatistics;
class vtkWindow;

namespace lamina
{
struct SliceFrame;

class TerminationPass
{
public:
  TerminationPass();
  ~TerminationPass();
  TerminationPass(const TerminationPass&) = delete;
  TerminationPass& operator=(const TerminationPass&) = delete;

  /// Slices between termination tests.
  static constexpr int Interval = 16;

  /// The depth target of the viewport's size and the termination program; false when either
  /// cannot be made.
  bool Prepare(vtkOpenGLRenderWindow* win, int width, int height);
  vtkTextureObject* GetDepth() { return this->Depth; }

  /// Whether tests between draws pay: the last front-to-back frame had at least 1% of the
  /// viewport's pixels terminate (or there was none yet).
  bool TestBetweenDraws(int width, int height) const;

  /// The test: pixels whose opacity in `accumulation` reached `threshold` get depth 0; with
  /// `count`, their number becomes the statistic TerminatedPixels (and the next frame's
  /// TestBetweenDraws()). Binds its own framebuffer and program; leaves blending on, depth
  /// writes off and the depth test GL_LESS: the caller binds its target, program and vertex
  /// array again.
  void Run(vtkOpenGLRenderWindow* win, vtkTextureObject* accumulation, double threshold, bool count,
    vtkTextureSliceRenderStatistics* stats);

  /// The occlusion query of brick box `b` (the accumulation target bound with the termination
  /// depth): the box grown by a slice spacing, drawn at the slices' depth with colour writes
  /// off. Returns whether any sample passed (the brick may still show). Call with no vertex array
  /// bound; leaves its own program current: the caller binds its program and vertex array again.
  bool BrickVisible(vtkOpenGLRenderWindow* win, const vtkVolumeBrickLayout::Box& b,
    const SliceFrame& f, vtkMatrix4x4* mcdc);

  void Release(vtkWindow* window);

private:
  vtkNew<vtkTextureObject> Depth;
  vtkNew<vtkOpenGLFramebufferObject> FBO;
  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
  unsigned int SamplesQuery = 0;
  // Occlusion queries per brick (front to back): the brick's box against the termination depth.
  unsigned int OcclusionQuery = 0;
  vtkNew<vtkOpenGLBufferObject> OccluderVBO;
  vtkNew<vtkOpenGLVertexArrayObject> OccluderVAO;
  vtkIdType LastTerminatedPixels = -1; // the last front-to-back frame's count (-1: none yet)
};
}

#endif
