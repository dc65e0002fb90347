/**
 * @class   vtkViewAlignedSliceGeometry
 * @brief   The ordered slice polygons a view-aligned 3D-texture slicing renderer draws: the
 *          volume box cut by planes perpendicular to the view, back to front, on the CPU.
 *
 * The volume is an axis-aligned box in *box coordinates* (SetBoxBounds(); default the unit cube
 * [0,1]^3) and an affine 4x4 matrix from box to world coordinates (SetBoxToWorldMatrix(); it
 * carries spacing, the image's direction matrix, origin and the vtkVolume's prop matrix; it may
 * reflect, i.e. have a negative determinant). Box coordinates are whatever the caller chooses; a
 * mapper whose 3D texture holds N voxels along an axis, and which wants voxel centres on texel
 * centres, passes the continuous index extent [-0.5, N-0.5] (the cell box, never flat) with the
 * index-to-world matrix. Every output vertex carries its world position and its texture
 * coordinate: its position in the box normalized to [0,1]^3, (p - min) / (max - min), so a shader
 * samples the 3D texture with it directly.
 *
 * Slices lie on the world-anchored lattice of planes { x : x.n = k * SliceSpacing }, k an
 * integer and n the normalized SliceNormal (pointing from the volume towards the camera, i.e.
 * the negated direction of projection). The lattice is anchored at the world origin, not at the
 * box or the camera, so moving the camera or the volume along n does not make the slices swim.
 * Only planes strictly inside the box's extent along n are cut; a plane that only touches a face,
 * an edge or a corner (within the tolerance below) is not produced. Slices come back to front
 * (increasing x.n), each a convex polygon wound counter-clockwise seen from +n (from the camera),
 * with neither duplicate nor collinear vertices; slices left empty are dropped.
 *
 * Algorithm. The plane-box intersection follows Rezk-Salama et al., "Interactive Volume
 * Rendering on Standard PC Graphics Hardware Using Multi-Textures and Multi-Stage
 * Rasterization" (2000) and Tuvok's SBVRGeogen3D: the box corners are classified against the
 * plane, a corner on the plane is a vertex and every box edge the plane crosses gives one; the
 * 3..6 points are sorted by angle about their centroid in the plane. Each polygon is then clipped
 * against every clipping plane and the near plane with Sutherland-Hodgman (Sutherland & Hodgman,
 * "Reentrant Polygon Clipping", CACM 1974), which adds at most one vertex per plane: a slice has
 * 3..6 vertices, up to 6 + (number of clipping planes) + 1 after clipping.
 *
 * Numerics. All geometry is computed relative to the box centre (world offsets L (p - c) with L
 * the linear part of the matrix), so a volume far from the origin (1e9) keeps its polygon shapes
 * to machine precision and only the final world positions are rounded to the precision of their
 * magnitude. Plane offsets are k0*SliceSpacing + j*SliceSpacing with k0 the lattice index nearest
 * the box centre, so consecutive slices are exactly SliceSpacing apart up to rounding of the
 * box's size, not of its distance from the origin. The tolerance is relative: with S the sum of
 * the box's world edge lengths, a corner within 1e-12 S of a plane is on it, and vertices closer
 * than 1e-10 S to each other, or to the line through their neighbours, are merged. A box thinner
 * than 1e-12 S along one of its axes (e.g. the point extent [0, 0] of a one-slice volume, which
 * has zero thickness) is *flat*: it encloses no volume and yields no slices; Update() still
 * succeeds. Give such a volume its cell box [-0.5, 0.5] to slice it.
 *
 * Update() recomputes only when an input changed since the last computation (this object's
 * MTime, the matrix's and the clipping planes'); GetUpdateCount() counts the computations. Bad
 * input (a slice spacing <= 0 or NaN, a zero or NaN normal, a singular or non-affine matrix,
 * inverted or NaN bounds, a clipping plane with a zero normal, more slices than
 * MaximumNumberOfSlices) is reported with vtkErrorMacro naming it; Update() then returns false
 * and the output is empty.
 *
 * Supports: any affine box-to-world matrix (anisotropic spacing, oblique and reflecting
 * direction matrices, prop matrices), perspective and parallel cameras (SetCamera()), a camera
 * inside the volume (the near plane cuts the slices), clipping planes (vtkPlaneCollection, world
 * coordinates, VTK's convention: (x - origin).normal >= 0 is kept), a cropping sub-box in box
 * coordinates, a triangle-fan expansion for a vertex buffer.
 * Does not support: far-plane clipping, spherical (view-distance) shells, slice spacing that
 * varies with depth, bricking (one instance per brick, each with its brick's box and the same
 * lattice, keeps the slices of neighbouring bricks coplanar), VTK's 27-region cropping (only
 * the central sub-box).
 *
 * The matrix, the slice limit, the clipping planes, cropping, the vertex and triangle outputs and
 * Update()'s caching are vtkBoxSliceGeometry's and vtkSliceGeometry's.
 */
#ifndef vtkViewAlignedSliceGeometry_h
#define vtkViewAlignedSliceGeometry_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkBoxSliceGeometry.h"

#include <vector> // for the output arrays

class vtkCamera;

class LAMINAVOLUMESLICING_EXPORT vtkViewAlignedSliceGeometry : public vtkBoxSliceGeometry
{
public:
  static vtkViewAlignedSliceGeometry* New();
  vtkTypeMacro(vtkViewAlignedSliceGeometry, vtkBoxSliceGeometry);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The volume box in box coordinates: xmin, xmax, ymin, ymax, zmin, zmax, each min <= max.
   * Texture coordinates are normalized over this box. Default is 0, 1, 0, 1, 0, 1.
   */
  vtkSetVector6Macro(BoxBounds, double);
  vtkGetVector6Macro(BoxBounds, double);
  ///@}

  ///@{
  /**
   * The slicing normal in world coordinates, pointing from the volume towards the camera (the
   * camera's direction of projection negated); normalized by Update(). Default is 0, 0, 1.
   */
  vtkSetVector3Macro(SliceNormal, double);
  vtkGetVector3Macro(SliceNormal, double);
  ///@}

  ///@{
  /// The distance between slice planes in world units, > 0. Default is 1.
  vtkSetMacro(SliceSpacing, double);
  vtkGetMacro(SliceSpacing, double);
  ///@}

  ///@{
  /**
   * Clip the slices with the near plane: keep (x - NearPlaneOrigin).NearPlaneNormal >= 0, world
   * coordinates, the normal pointing away from the camera into the scene. Default is off, origin
   * 0, 0, 0 and normal 0, 0, -1.
   */
  vtkSetMacro(NearPlaneClipping, bool);
  vtkGetMacro(NearPlaneClipping, bool);
  vtkBooleanMacro(NearPlaneClipping, bool);
  vtkSetVector3Macro(NearPlaneOrigin, double);
  vtkGetVector3Macro(NearPlaneOrigin, double);
  vtkSetVector3Macro(NearPlaneNormal, double);
  vtkGetVector3Macro(NearPlaneNormal, double);
  ///@}

  /**
   * Take the view from a camera (perspective or parallel), copying it: SliceNormal = -direction
   * of projection d, near plane through position + near * d with normal d (near = the first
   * value of its clipping range), NearPlaneClipping on. Call again when the camera changed;
   * values that did not change do not count as a modification.
   */
  void SetCamera(vtkCamera* camera);

  ///@{
  /**
   * The slices of the last Update(), back to front. Slice i has GetSliceNumberOfVertices(i)
   * vertices starting at vertex GetSliceVertexOffset(i), lies on lattice plane
   * k = GetSlicePlaneIndex(i) and at plane offset x.n = GetSlicePlaneOffset(i) = k * spacing.
   * Consecutive slices are on consecutive planes except where a slice was dropped (clipped away
   * or degenerate). i must be in [0, GetNumberOfSlices()) (asserted).
   */
  int GetNumberOfSlices() const { return static_cast<int>(this->Slices.size()); }
  vtkIdType GetSliceVertexOffset(int slice) const { return this->SliceAt(slice).VertexOffset; }
  int GetSliceNumberOfVertices(int slice) const { return this->SliceAt(slice).NumberOfVertices; }
  long long GetSlicePlaneIndex(int slice) const { return this->SliceAt(slice).PlaneIndex; }
  double GetSlicePlaneOffset(int slice) const { return this->SliceAt(slice).PlaneOffset; }
  ///@}

  /**
   * The triangle list expanded for a vertex buffer without an index buffer: 9 floats of
   * positions and 9 of texture coordinates per triangle. Positions are written relative to
   * `origin` (nullptr: the world origin), so a caller can keep float precision for a volume far
   * from the origin and put the shift into its model matrix.
   */
  void ExpandTriangles(std::vector<float>& positions, std::vector<float>& textureCoordinates,
    const double origin[3] = nullptr) const;

protected:
  vtkViewAlignedSliceGeometry();
  ~vtkViewAlignedSliceGeometry() override;

  bool Compute() override;
  void ClearOutput() override;

  // Compute()'s steps, in its order, on the state of one computation (defined in the
  // .cxx): the inputs checked and the (cropped) box, the centre and the half-spaces, the lattice
  // planes, corners and in-plane basis, then each plane's polygon cut, clipped and appended.
  struct Setup;
  bool SetUpBox(Setup& s);
  bool SetUpHalfSpaces(Setup& s);
  bool SetUpLattice(Setup& s);
  void CutSlice(Setup& s, long long j);

  double BoxBounds[6] = { 0.0, 1.0, 0.0, 1.0, 0.0, 1.0 };
  double SliceNormal[3] = { 0.0, 0.0, 1.0 };
  double SliceSpacing = 1.0;
  bool NearPlaneClipping = false;
  double NearPlaneOrigin[3] = { 0.0, 0.0, 0.0 };
  double NearPlaneNormal[3] = { 0.0, 0.0, -1.0 };

  struct Slice
  {
    vtkIdType VertexOffset;
    int NumberOfVertices;
    long long PlaneIndex;
    double PlaneOffset;
  };
  std::vector<Slice> Slices;
  const Slice& SliceAt(int slice) const; // asserted in range

private:
  vtkViewAlignedSliceGeometry(const vtkViewAlignedSliceGeometry&) = delete;
  void operator=(const vtkViewAlignedSliceGeometry&) = delete;
};

#endif
