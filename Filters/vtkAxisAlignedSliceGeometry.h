/**
 * @class   vtkAxisAlignedSliceGeometry
 * @brief   The quads an axis-aligned 2D-texture slicing renderer draws: the stack most parallel
 *          to the view (the major axis), back to front, with the voxel planes each quad samples,
 *          on the CPU.
 *
 * The CPU half of 2D-texture slicing as in Rezk-Salama, Engel, Bauer, Greiner and Ertl,
 * "Interactive Volume Rendering on Standard PC Graphics Hardware Using Multi-Textures and
 * Multi-Stage Rasterization" (Graphics Hardware 2000), and Tuvok's SBVRGeogen2D: the volume holds
 * three stacks of 2D textures, one normal to each index axis i, j, k; a frame draws the stack of
 * the major axis as quads parallel to its voxel planes, and a quad between two planes blends them
 * (bilinear in the plane, linear across: trilinear from two 2D textures). The view-aligned
 * sibling is vtkViewAlignedSliceGeometry; this class follows its conventions.
 *
 * Box and plane coordinates. The volume has Dimensions N_a voxel planes along index axis a (a =
 * 0, 1, 2). *Box coordinates* are continuous index coordinates counted from the first point of
 * the image's extent; SetBoxToWorldMatrix() maps them to world (an affine 4x4 carrying spacing,
 * direction matrix, origin, the extent's start and the vtkVolume's prop matrix; it may reflect).
 * - Point data (default): plane p lies at box coordinate p; the box is [0, N_a - 1]. With N_a = 1
 *   the box has zero thickness along a (see "Axes with one plane").
 * - Cell data (CellDataOn()): N_a is the number of cells and the box is [0, N_a], the image's
 *   point extent; plane p (the cell values) lies at the cell centre p + 0.5.
 * The *plane coordinate* t along an axis is the box coordinate in units of planes: t = b (point
 * data) or b - 0.5 (cell data), so plane p is at t = p in both flavours; the box spans t in
 * [0, N_a - 1] (point) or [-0.5, N_a - 0.5] (cell), centred on c_a = (N_a - 1) / 2.
 *
 * The major axis. Stack a's quads are the world planes t_a = const; their unit world normal n_a
 * is M^-T e_a normalized (M the linear part of the matrix; it points towards increasing t_a; with
 * orthogonal columns, as every vtkImageData direction matrix gives, it is M e_a normalized). The
 * *selection direction* v is the camera's direction of projection for a parallel camera, and for
 * a perspective camera the direction from the eye e to the centre C of the (uncropped) box;
 * with R the radius of the box's bounding sphere and D = |C - e| < R (the eye near or inside the
 * volume, where that direction says little about what is seen) it is (C - e) / R + (1 - D / R) dop
 * normalized, which tends to the direction of projection dop as the eye nears the centre and is
 * continuous at D = R. The per-axis cosines are |n_a . v| (GetAxisCosines()). The major axis is
 * the *lowest-index* axis whose cosine is within a relative 1e-9 of the largest: a view on an
 * exact diagonal, or within ~1e-9 of one (a camera oscillating by 1e-12 about it), always gets
 * the lowest tied axis. The rule is stateless (no hysteresis), so the same camera always gives
 * the same stacks whatever the history: every frame, every render of a parallel job, every cache
 * state agree. The second axis is the best of the two others, by the same rule.
 *
 * The blend band (no popping). With theta_a = the angle between v and n_a, the view is
 * x = |theta_major - theta_second| / 2 from the switch (for a view turning in the plane of two
 * orthogonal stack normals, exactly its angle from the 45-degree switch). GetBlendWeight() is
 * w = 0.5 (1 - smoothstep(x / BlendBand)) for x < BlendBand and 0 outside, smoothstep(u) =
 * u^2 (3 - 2u): 0.5 at the switch, decreasing monotonically and C1-smoothly to 0 at the band's
 * edge, symmetric about the switch; BlendBand = 0 gives w = 0 always. A mapper that draws (1 - w) *
 * major stack + w * second stack has an image continuous across the switch, where major and
 * second trade places at w = 0.5. Only two stacks blend: next to the cube diagonal the third
 * stack is left out. GetRequiredStacks() says which stacks a frame needs.
 *
 * The lattice. Along the slicing axis a (the major axis, or SetForcedAxis()) the quads are the
 * K lattice positions t_m = c_a + (2m - (K - 1)) / (2S), m = 0..K-1, S = SlicesPerVoxel, spaced
 * exactly 1/S apart and symmetric about the box centre; they depend on N_a, S and the flavour
 * only, never on the camera, so a view from the opposite side gets the same quads in reverse
 * order.
 * - Point data: K = floor((N_a - 1) S) + 1, the most points 1/S apart that fit in [0, N_a - 1];
 *   the first and last quads lie (N_a - 1 - (K - 1)/S) / 2 (< 1/(2S)) inside the end planes, on
 *   them when (N_a - 1) S is an integer. S = 1 gives N_a quads on the N_a voxel planes; S = 8
 *   gives 8 (N_a - 1) + 1 quads including every plane; S = 0.5 gives floor((N_a - 1)/2) + 1 quads,
 *   on every other plane when N_a is odd and midway between planes when it is even.
 * - Cell data: K = max(1, floor(N_a S)), the centres of K slabs 1/S thick centred in the box
 *   [-0.5, N_a - 0.5]: S = 1 gives the N_a cell centres, S = 8 gives 8 N_a quads, S = 0.5 gives
 *   max(1, floor(N_a / 2)) quads (slab centres: midway between two planes for even N_a).
 * Cropping keeps the lattice positions inside the cropped range (within the tolerance), never
 * moving them.
 *
 * Plane indices. A quad at t samples the planes clamped to the data, tc = clamp(t, 0, N_a - 1):
 * with linear interpolation p0 = floor(tc), p1 = min(p0 + 1, N_a - 1), weight w = tc - p0 (a
 * shader blends (1 - w) tex[p0] + w tex[p1]; w = 0 on a voxel plane, so S = 1 gives w = 0
 * everywhere; beyond the end planes, as cell data's outer half-voxels, the end plane is taken,
 * as a clamp-to-edge sampler would). With nearest interpolation p0 = p1 = round(tc), a tie
 * (tc exactly half-way) going to the plane nearer the centre c_a (the lower one at the centre
 * itself), so nearest sampling is symmetric about the centre but for a quad exactly on a
 * half-integer centre; w = 0.
 *
 * Order, winding, clipping. Quads come back to front: with a parallel camera in decreasing t_a
 * when n_a . dop > 0 and in increasing t_a otherwise. With a perspective camera, t_e being the
 * eye's plane coordinate, first the quads below the eye (t < t_e) in increasing t, then those
 * above (t > t_e) in decreasing t: a ray from the eye meets only one of the two groups, so each
 * pixel sees its quads back to front; a quad whose plane passes through the eye (within the
 * tolerance) covers no pixel and is dropped. Each quad is a convex polygon wound counter-
 * clockwise seen from the camera (also with a reflecting matrix), clipped with Sutherland-Hodgman
 * (Sutherland & Hodgman, CACM 1974) against the clipping planes and the camera's near plane: 4
 * vertices, 3..4 + (clipping planes) + 1 after clipping; none lies between the eye and the near
 * plane.
 * Vertices carry world positions and box-normalized texture coordinates (s, t, r): s, t along the
 * in-plane axes (GetInPlaneAxes(): the two other axes, lower index first, as the 2D textures of
 * the stack are laid out) and r along the slicing axis, each b / W_a with W_a the box's width
 * (N_a - 1 for point data, N_a for cell data) and 0.5 on a zero-width axis. For GL texel centres of
 * an N-texel texture, point data sample at s (N - 1)/N + 0.5/N; cell data at s itself.
 *
 * Spacing. GetQuadSpacing() is the world distance between consecutive quad planes, 1 / (S |M^-T
 * e_a|), which is |M e_a| / S when M's columns are orthogonal. A ray of direction d crosses it
 * over GetQuadSpacing() / |n_a . d|: the per-pixel opacity correction.
 *
 * Axes with one plane (point data, N_a = 1). The box is flat along a: the stack normal to a is one
 * quad (t = 0, p0 = p1 = 0) and the two other stacks have zero thickness along a, so their quads
 * would be segments of zero area: they produce no quads. Such a volume is therefore always drawn
 * with the stack normal to a: when exactly one axis has one plane it is the major axis whatever
 * the view (the cosines are still reported), with no second stack (GetSecondAxis() = -1, w = 0).
 * With two or three such axes no stack has area: no quads, Update() succeeds. Cell data is never
 * flat (a cell is one voxel thick).
 *
 * Numerics and caching. Geometry is computed relative to the box centre and tolerances are
 * relative to S_w, the sum of the box's world edge lengths (1e-12 S_w for on-plane tests, 1e-10
 * S_w for merging vertices), so volumes far from the origin or tiny ones keep their shapes.
 * Update() computes only when an input changed since the last computation (this object's MTime,
 * the matrix's, the clipping planes'); GetUpdateCount() counts those computations. The quads
 * are rebuilt only when they would change: GetQuadUpdateCount() counts rebuilds. A camera move
 * that keeps the slicing axis, the side of every quad relative to the eye and leaves the near
 * plane clear of the box (all of it in front, or all behind) refreshes only the view values
 * (cosines, major and second axes, blend weight): the quads, their order and every output array
 * stay as they were, so a mapper can keep its vertex buffer. A near plane cutting the box
 * (camera inside or next to the volume) rebuilds on every camera change.
 *
 * Bad input (Dimensions < 1, SlicesPerVoxel <= 0 or not finite, BlendBand outside [0, 45] or
 * NaN, a negative or non-finite QuadMargin, a singular, non-affine or non-finite matrix, no
 * camera, a non-finite camera, an inverted CroppingBox, a clipping plane with a zero normal,
 * more quads on any stack with area than MaximumNumberOfSlices) is reported with vtkErrorMacro
 * naming it; Update() then returns false and the output is empty (no quads, major and second axes
 * -1, no stacks required).
 *
 * Supports: point and cell data, any affine box-to-world matrix (anisotropic, rotated, sheared,
 * reflecting), parallel and perspective cameras, a camera inside the volume, over- and
 * subsampling, nearest and linear interpolation, cropping (a sub-box in box coordinates),
 * clipping planes (vtkPlaneCollection, world coordinates, (x - origin).normal >= 0 is kept), a
 * forced slicing axis (SetForcedAxis(); a second instance forced to GetSecondAxis() gives the
 * blend's second stack), a triangle expansion for a vertex buffer.
 * Does not support: a three-stack blend at the cube diagonal, hysteresis, per-quad slab
 * thickness at the ends of the stack (the quads are equally spaced; a mapper that tiles each
 * ray's chord handles the ends), VTK's 27-region cropping (only the central sub-box), GL.
 *
 * The matrix, the clipping planes, cropping, the vertex and triangle outputs and Update()'s
 * caching are vtkBoxSliceGeometry's and vtkSliceGeometry's; MaximumNumberOfSlices counts the
 * quads (after cropping) of every stack with area, so that the check does not depend on the view.
 */
#ifndef vtkAxisAlignedSliceGeometry_h
#define vtkAxisAlignedSliceGeometry_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkBoxSliceGeometry.h"

#include <vector> // for the output arrays

class vtkCamera;

class LAMINAVOLUMESLICING_EXPORT vtkAxisAlignedSliceGeometry : public vtkBoxSliceGeometry
{
public:
  static vtkAxisAlignedSliceGeometry* New();
  vtkTypeMacro(vtkAxisAlignedSliceGeometry, vtkBoxSliceGeometry);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The number of voxel planes along each index axis, each >= 1: the point dimensions for point
   * data, the cell dimensions for cell data. Default is 2, 2, 2 (the box [0,1]^3 of point data).
   */
  vtkSetVector3Macro(Dimensions, int);
  vtkGetVector3Macro(Dimensions, int);
  ///@}

  ///@{
  /**
   * Whether the planes are cell values (box [0, N_a], planes at cell centres) rather than point
   * values (box [0, N_a - 1], planes at integer box coordinates). Default is off (point data).
   */
  vtkSetMacro(CellData, bool);
  vtkGetMacro(CellData, bool);
  vtkBooleanMacro(CellData, bool);
  ///@}

  ///@{
  /**
   * Quads per voxel-plane spacing along the slicing axis, finite and > 0: 1 = one per voxel
   * plane, 8 = oversampling, 0.5 = every other plane. Default is 1.
   */
  vtkSetMacro(SlicesPerVoxel, double);
  vtkGetMacro(SlicesPerVoxel, double);
  ///@}

  ///@{
  /**
   * VTK_NEAREST_INTERPOLATION (each quad takes its nearest plane) or VTK_LINEAR_INTERPOLATION
   * (each quad blends its two neighbouring planes). Default is linear.
   */
  vtkSetClampMacro(InterpolationType, int, VTK_NEAREST_INTERPOLATION, VTK_LINEAR_INTERPOLATION);
  vtkGetMacro(InterpolationType, int);
  void SetInterpolationTypeToNearest() { this->SetInterpolationType(VTK_NEAREST_INTERPOLATION); }
  void SetInterpolationTypeToLinear() { this->SetInterpolationType(VTK_LINEAR_INTERPOLATION); }
  ///@}

  ///@{
  /**
   * The half-width of the blend band around a major-axis switch, in degrees, in [0, 45]; 0 turns
   * blending off. Default is 2.
   */
  vtkSetMacro(BlendBand, double);
  vtkGetMacro(BlendBand, double);
  ///@}

  ///@{
  /**
   * The axis whose quads are built: -1 (the major axis) or 0, 1, 2 (that stack, whatever the
   * view). The view values (major and second axes, blend weight) are computed either way.
   * Default is -1.
   */
  vtkSetClampMacro(ForcedAxis, int, -1, 2);
  vtkGetMacro(ForcedAxis, int);
  ///@}

  /**
   * Take the view from a camera (copied, not held): its direction of projection, position,
   * projection (parallel or perspective) and near plane (position + near * dop, near the first
   * value of its clipping range, normal dop). Call again when the camera changed; values that did
   * not change do not count as a modification. nullptr forgets the camera (Update() then reports
   * that there is none). There is no camera until this is called.
   */
  void SetCamera(vtkCamera* camera);

  ///@{
  /**
   * How far each quad reaches beyond the (cropped) box along its two in-plane axes, in box
   * coordinates per axis, finite and >= 0: QuadMargin[u] on both sides along u, QuadMargin[v]
   * along v (the slicing axis's own value is unused; the lattice is never extended). Texture
   * coordinates follow the vertices (outside [0, 1] on the margin). A mapper that clamps each
   * quad's slab to the pixel's chord through the box grows the quads so that a ray entering
   * through a side face still meets the quad of every slab it crosses. Default is 0, 0, 0.
   */
  vtkSetVector3Macro(QuadMargin, double);
  vtkGetVector3Macro(QuadMargin, double);
  ///@}

  ///@{
  /**
   * Fit each quad's margin to its slab (default off): a quad then reaches beyond the box only
   * as far as the part of the (cropped) box between the half-way planes to its neighbours (out
   * to the box's face for the first and the last quad) projects onto the quad's plane from the
   * camera (along the direction of projection for a parallel one), and never beyond QuadMargin:
   * every pixel whose ray crosses that slab still meets the quad, and none other does. The
   * margin is QuadMargin as without it where the camera's plane along the slicing axis, or the
   * near plane, meets the box, or with clipping planes (their grown half-spaces would take the
   * first or last quad away). A mapper that clamps each slab to the pixel's chord draws the same
   * picture from fewer fragments; coarse stacks (few quads, wide slabs) shed the most.
   */
  vtkSetMacro(FitQuadsToSlabs, bool);
  vtkGetMacro(FitQuadsToSlabs, bool);
  vtkBooleanMacro(FitQuadsToSlabs, bool);
  ///@}

  ///@{
  /// How many times Update() rebuilt the quads (GetUpdateCount(): how many times it computed).
  vtkGetMacro(QuadUpdateCount, int);
  ///@}

  ///@{
  /**
   * The view values of the last Update(): the major axis (0, 1, 2; -1 after a failure), the
   * second axis (-1 when there is none), the second stack's blend weight in [0, 0.5], the
   * per-axis cosines |n_a . v|, the selection direction v (unit, world), and the stacks a frame
   * needs as a bit mask (bit a set: stack a): the major axis, plus the second when the blend
   * weight is > 0.
   */
  int GetMajorAxis() const { return this->MajorAxis; }
  int GetSecondAxis() const { return this->SecondAxis; }
  double GetBlendWeight() const { return this->BlendWeight; }
  const double* GetAxisCosines() const VTK_SIZEHINT(3) { return this->AxisCosines; }
  double GetAxisCosine(int axis) const;
  const double* GetSelectionDirection() const VTK_SIZEHINT(3) { return this->SelectionDirection; }
  int GetRequiredStacks() const { return this->RequiredStacks; }
  bool IsStackRequired(int axis) const { return (this->RequiredStacks >> axis) & 1; }
  ///@}

  /// The unit world normal of stack `axis` (towards increasing index) after a successful Update().
  void GetStackNormal(int axis, double normal[3]) const;

  /// The two in-plane axes of stack `axis`, lower index first (s along u, t along v).
  static void GetInPlaneAxes(int axis, int& u, int& v);

  /**
   * The lattice's quad count K along an axis of `planes` texture planes at `slicesPerVoxel`
   * (see the class description: point data floor((planes - 1) S) + 1, cell data
   * max(1, floor(planes S)), within a relative 1e-9 of an integer counting up).
   */
  static double GetLatticeCount(int planes, bool cellData, double slicesPerVoxel);

  /**
   * The second stack's mix weight for a view `majorAngle` and `secondAngle` degrees from the two
   * stacks' normals and a blend band of `blendBand` degrees (the class description's w).
   */
  static double ComputeBlendWeight(double majorAngle, double secondAngle, double blendBand);

  ///@{
  /**
   * The quads of the last Update(), for stack GetSlicingAxis() (-1 when there are none to
   * build), back to front. Quad i has GetQuadNumberOfVertices(i) vertices from vertex
   * GetQuadVertexOffset(i), lies at plane coordinate GetQuadPosition(i) (lattice position
   * GetQuadLatticeIndex(i), 0..K-1), and samples planes GetQuadPlane0/1(i) with weight
   * GetQuadPlaneWeight(i). i must be in [0, GetNumberOfQuads()) (asserted).
   */
  int GetSlicingAxis() const { return this->SlicingAxis; }
  double GetQuadSpacing() const { return this->QuadSpacing; }
  int GetNumberOfQuads() const { return static_cast<int>(this->Quads.size()); }
  vtkIdType GetQuadVertexOffset(int quad) const { return this->QuadAt(quad).VertexOffset; }
  int GetQuadNumberOfVertices(int quad) const { return this->QuadAt(quad).NumberOfVertices; }
  double GetQuadPosition(int quad) const { return this->QuadAt(quad).Position; }
  long long GetQuadLatticeIndex(int quad) const { return this->QuadAt(quad).LatticeIndex; }
  int GetQuadPlane0(int quad) const { return this->QuadAt(quad).Plane0; }
  int GetQuadPlane1(int quad) const { return this->QuadAt(quad).Plane1; }
  double GetQuadPlaneWeight(int quad) const { return this->QuadAt(quad).Weight; }
  ///@}

  /**
   * The triangle list expanded for a vertex buffer without an index buffer, 9 floats per
   * triangle in each array: positions relative to `origin` (nullptr: the world origin; a caller
   * keeps float precision far from the origin by putting the shift into its model matrix),
   * texture coordinates (s, t, r), and the quad's plane attributes (p0, p1, w) repeated on each
   * of its vertices (plane indices are exact in float up to 2^24).
   */
  void ExpandTriangles(std::vector<float>& positions, std::vector<float>& textureCoordinates,
    std::vector<float>& planes, const double origin[3] = nullptr) const;

protected:
  vtkAxisAlignedSliceGeometry();
  ~vtkAxisAlignedSliceGeometry() override;

  bool Compute() override;
  void ClearOutput() override;

  // Compute()'s steps, in its order, on the state of one computation (defined in
  // vtkAxisAlignedSliceGeometryPrivate.h): the settings, matrix and camera checked; the (cropped)
  // box, its centre and stack normals; the lattices; the clipping planes' half-spaces; the
  // selection direction and the axes; which quads the view keeps (false: the cached quads stand);
  // the quads built (vtkAxisAlignedSliceQuads.cxx), one EmitQuad() each.
  struct Setup;
  bool CheckInputs(Setup& s);
  bool SetUpBox(Setup& s);
  bool SetUpLattices(Setup& s);
  bool SetUpHalfSpaces(Setup& s);
  void SelectAxes(Setup& s);
  bool PlaceQuads(Setup& s);
  void BuildQuads(Setup& s);
  void PrepareFit(Setup& s);
  void QuadRectangle(
    const Setup& s, double b, double a0, double a1, double us[2], double vs[2]) const;
  void EmitQuad(Setup& s, long long index, double facing);

  // Inputs.
  int Dimensions[3] = { 2, 2, 2 };
  bool CellData = false;
  double SlicesPerVoxel = 1.0;
  int InterpolationType = VTK_LINEAR_INTERPOLATION;
  double BlendBand = 2.0;
  int ForcedAxis = -1;
  bool HasCamera = false;
  bool ParallelProjection = false;
  double DirectionOfProjection[3] = { 0.0, 0.0, -1.0 };
  double EyePosition[3] = { 0.0, 0.0, 1.0 };
  double NearDistance = 0.0;
  double QuadMargin[3] = { 0.0, 0.0, 0.0 };
  bool FitQuadsToSlabs = false;

  // View outputs.
  int MajorAxis = -1;
  int SecondAxis = -1;
  double BlendWeight = 0.0;
  double AxisCosines[3] = { 0.0, 0.0, 0.0 };
  double SelectionDirection[3] = { 0.0, 0.0, 0.0 };
  double StackNormals[3][3] = { { 0.0, 0.0, 0.0 }, { 0.0, 0.0, 0.0 }, { 0.0, 0.0, 0.0 } };
  int RequiredStacks = 0;

  // Quad outputs.
  struct Quad
  {
    vtkIdType VertexOffset;
    int NumberOfVertices;
    double Position;
    long long LatticeIndex;
    int Plane0;
    int Plane1;
    double Weight;
  };
  int SlicingAxis = -1;
  double QuadSpacing = 0.0;
  std::vector<Quad> Quads;
  const Quad& QuadAt(int quad) const; // asserted in range

  // Caching.
  int QuadUpdateCount = 0;
  std::vector<double> QuadInputs; // the non-camera inputs the quads were built from
  long long QuadViewKey[5] = { -1, -1, -1, -1, -1 }; // what of the view the quads depend on
  bool QuadsValid = false;

private:
  vtkAxisAlignedSliceGeometry(const vtkAxisAlignedSliceGeometry&) = delete;
  void operator=(const vtkAxisAlignedSliceGeometry&) = delete;
};

#endif
