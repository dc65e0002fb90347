// vtkAxisAlignedSliceGeometry's view and quads: the selection direction, the major and second
// axes and the blend weight, which quads of the slicing axis the view keeps, and the quads built,
// clipped and appended (Compute()'s last steps; vtkAxisAlignedSliceGeometry.cxx sets them
// up), with the quads' accessors and the expanded triangle list.
#include "vtkAxisAlignedSliceGeometry.h"

#include "vtkAxisAlignedSliceGeometryPrivate.h" // the tolerances, Lattice, Setup
#include "vtkMath.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <initializer_list>

using namespace vtkAxisAlignedSlicePrivate;

//------------------------------------------------------------------------------
void vtkAxisAlignedSliceGeometry::SelectAxes(Setup& s)
{
  const int* dims = this->Dimensions;
  const Frame& frame = s.Map;
  const Vec3* column = s.Column;
  const Vec3* normal = s.Normal;
  const double* width = s.Width;
  const Vec3& dop = s.Dop;
  // --- The view: selection direction, cosines, major and second axes, blend weight. ---
  s.Eye = { this->EyePosition[0], this->EyePosition[1], this->EyePosition[2] };
  const Vec3& eye = s.Eye;
  Vec3 selection = dop;
  if (!this->ParallelProjection)
  {
    // The bounding-sphere radius: half the longest of the box's diagonals.
    double radius = 0.0;
    for (int signs = 0; signs < 4; ++signs)
    {
      Vec3 diagonal = { 0.0, 0.0, 0.0 };
      for (int a = 0; a < 3; ++a)
      {
        const double sign = (a > 0 && (signs & (1 << (a - 1)))) ? -width[a] : width[a];
        for (int c = 0; c < 3; ++c)
        {
          diagonal[c] += column[a][c] * sign;
        }
      }
      radius = std::max(radius, 0.5 * Norm(diagonal));
    }
    const Vec3 toCentre = Sub(frame.CentreWorld, eye);
    const double distance = Norm(toCentre);
    // Outside the sphere the unit direction to the centre; inside, that direction scaled by
    // D / R plus (1 - D / R) dop; the direction of projection where this (nearly) vanishes.
    Vec3 raw = dop;
    if (distance > 0.0 && distance >= radius)
    {
      raw = { toCentre[0] / distance, toCentre[1] / distance, toCentre[2] / distance };
    }
    else if (radius > 0.0)
    {
      const double blend = 1.0 - distance / radius;
      raw = { toCentre[0] / radius + blend * dop[0], toCentre[1] / radius + blend * dop[1],
        toCentre[2] / radius + blend * dop[2] };
    }
    if (!(Norm(raw) > 1e-6) || !Normalize(raw.data(), selection))
    {
      selection = dop;
    }
  }
  double angle[3];
  for (int a = 0; a < 3; ++a)
  {
    this->AxisCosines[a] = std::fabs(Dot(normal[a], selection));
    angle[a] = std::atan2(Norm(Cross(normal[a], selection)), this->AxisCosines[a]) * kDegrees;
    std::copy(normal[a].begin(), normal[a].end(), this->StackNormals[a]);
  }
  std::copy(selection.begin(), selection.end(), this->SelectionDirection);
  const double* cosine = this->AxisCosines;
  // The lowest-index axis among `candidates` whose cosine is within kTieTolerance of the best.
  auto best = [cosine](std::initializer_list<int> candidates)
  {
    double top = 0.0;
    for (int a : candidates)
    {
      top = std::max(top, cosine[a]);
    }
    for (int a : candidates)
    {
      if (cosine[a] >= top * (1.0 - kTieTolerance))
      {
        return a;
      }
    }
    return *candidates.begin();
  };
  const int flatAxes = static_cast<int>(!this->CellData && dims[0] == 1) +
    static_cast<int>(!this->CellData && dims[1] == 1) +
    static_cast<int>(!this->CellData && dims[2] == 1);
  if (flatAxes == 1)
  {
    this->MajorAxis = dims[0] == 1 ? 0 : (dims[1] == 1 ? 1 : 2); // point data here
    this->SecondAxis = -1;
    this->BlendWeight = 0.0;
  }
  else
  {
    this->MajorAxis = best({ 0, 1, 2 });
    const int o1 = (this->MajorAxis + 1) % 3, o2 = (this->MajorAxis + 2) % 3;
    this->SecondAxis = best({ std::min(o1, o2), std::max(o1, o2) });
    this->BlendWeight =
      ComputeBlendWeight(angle[this->MajorAxis], angle[this->SecondAxis], this->BlendBand);
  }
  this->RequiredStacks = (1 << this->MajorAxis) |
    (this->BlendWeight > 0.0 && this->SecondAxis >= 0 ? (1 << this->SecondAxis) : 0);
}

//------------------------------------------------------------------------------
bool vtkAxisAlignedSliceGeometry::PlaceQuads(Setup& s)
{
  const Frame& frame = s.Map;
  const Vec3* normal = s.Normal;
  const double* planeDistance = s.PlaneDistance;
  const double* lo = s.Lo;
  const double* hi = s.Hi;
  const Vec3& dop = s.Dop;
  const Vec3& eye = s.Eye;
  const double size = s.Size;
  const double offset = s.Offset;
  const bool empty = s.Empty;
  // --- The quads of the slicing axis: what of the view they depend on. ---
  s.Axis = this->ForcedAxis >= 0 ? this->ForcedAxis : this->MajorAxis;
  const int axis = s.Axis;
  const Lattice& lat = s.Lattices[axis];
  const long long m0 = s.First[axis], m1 = s.Last[axis];
  const double tTolerance = kOnPlaneTolerance * size / planeDistance[axis];
  // Quads m0..below-1 are below the eye (t < t_e), above..m1 above it (t > t_e); between them,
  // a quad through the eye is dropped.
  long long& below = s.Below;
  long long& above = s.Above;
  below = m0;
  above = m1 + 1;
  if (m1 >= m0)
  {
    if (this->ParallelProjection)
    {
      const bool awayIncreasing = Dot(normal[axis], dop) > 0.0; // the eye at t = -infinity
      below = awayIncreasing ? m0 : m1 + 1;
      above = below;
    }
    else
    {
      // The eye's plane coordinate: row `axis` of L^-1 is n_axis / planeDistance.
      const Vec3 d = Sub(eye, frame.CentreWorld);
      const double tEye =
        frame.CentreBox[axis] - offset + Dot(normal[axis], d) / planeDistance[axis];
      below = lat.FirstAtLeast(tEye - tTolerance, m0, m1);
      above = lat.FirstAbove(tEye + tTolerance, m0, m1);
    }
  }
  // The near plane: clear of the (cropped) box in front (0), behind it all (1), or cutting (2).
  const double nearOrigin[3] = { eye[0] + this->NearDistance * dop[0],
    eye[1] + this->NearDistance * dop[1], eye[2] + this->NearDistance * dop[2] };
  s.NearPlane = MakeHalfSpace(frame, nearOrigin, dop, size, kOnPlaneTolerance);
  const HalfSpace& nearPlane = s.NearPlane;
  int& nearState = s.NearState;
  nearState = 0;
  if (!empty)
  {
    int front = 0, behind = 0;
    for (int i = 0; i < 8; ++i)
    {
      const Vec3 corner = { (i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1],
        (i & 4) ? hi[2] : lo[2] };
      const double dist = Dot(frame.ToOffset(corner), nearPlane.Normal) + nearPlane.Constant;
      front += dist > nearPlane.Tolerance ? 1 : 0;
      behind += dist < -nearPlane.Tolerance ? 1 : 0;
    }
    nearState = front == 8 ? 0 : (behind == 8 ? 1 : 2);
  }
  const long long key[5] = { axis, below, above, nearState, s.HasArea[axis] && !empty ? 1 : 0 };
  std::copy(key, key + 5, s.Key);

  this->SlicingAxis = axis;
  this->QuadSpacing = planeDistance[axis] / s.S;
  if (this->QuadsValid && nearState != 2 && !this->FitQuadsToSlabs &&
    s.Inputs == this->QuadInputs && std::equal(key, key + 5, this->QuadViewKey))
  {
    return false; // the quads would come out the same: keep them
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkAxisAlignedSliceGeometry::BuildQuads(Setup& s)
{
  const int axis = s.Axis;
  const long long m0 = s.First[axis], m1 = s.Last[axis];
  const long long below = s.Below, above = s.Above;
  const int nearState = s.NearState;
  // --- Build the quads. ---
  ++this->QuadUpdateCount;
  this->Quads.clear();
  this->Positions.clear();
  this->TextureCoordinates.clear();
  this->TriangleIndices.clear();
  this->QuadInputs = s.Inputs;
  std::copy(s.Key, s.Key + 5, this->QuadViewKey);
  this->QuadsValid = true;
  if (!s.HasArea[axis] || s.Empty || m1 < m0 || nearState == 1)
  {
    return;
  }
  if (nearState == 2)
  {
    s.HalfSpaces.push_back(s.NearPlane);
  }

  InPlaneAxes(axis, s.U, s.V);
  // The rectangle's corners in the order (u lo, v lo), (u hi, v lo), (u hi, v hi), (u lo, v hi)
  // turn about M e_u x M e_v = det M^-T (e_u x e_v), which is +-det n_axis (minus for axis 1,
  // where e_u x e_v = e0 x e2 = -e1).
  s.BaseTurn = (s.Det > 0.0 ? 1.0 : -1.0) * (axis == 1 ? -1.0 : 1.0);
  s.MergeTolerance = kMergeTolerance * s.Size;
  this->PrepareFit(s);
  s.Polygon.reserve(12);
  s.Scratch.reserve(12);
  // Below the eye (seen from +n): increasing t; then above it (seen from -n): decreasing t.
  for (long long i = m0; i < below; ++i)
  {
    this->EmitQuad(s, i, 1.0);
  }
  for (long long i = m1; i >= above; --i)
  {
    this->EmitQuad(s, i, -1.0);
  }
}

//------------------------------------------------------------------------------
// FitQuadsToSlabs: the camera in box coordinates, where the fit holds (see the header).
void vtkAxisAlignedSliceGeometry::PrepareFit(Setup& s)
{
  s.Fit = false;
  if (!this->FitQuadsToSlabs || s.NearState != 0 || !s.HalfSpaces.empty())
  {
    return;
  }
  const Frame& frame = s.Map;
  double inverse[3][3];
  vtkMath::Invert3x3(frame.L, inverse);
  auto toBox = [&inverse](const Vec3& d)
  {
    Vec3 r;
    for (int i = 0; i < 3; ++i)
    {
      r[i] = inverse[i][0] * d[0] + inverse[i][1] * d[1] + inverse[i][2] * d[2];
    }
    return r;
  };
  const int axis = s.Axis;
  if (this->ParallelProjection)
  {
    s.DopBox = toBox(s.Dop);
    s.Fit = std::fabs(s.DopBox[axis]) > 1e-9 * Norm(s.DopBox);
  }
  else
  {
    const Vec3 d = toBox(Sub(s.Eye, frame.CentreWorld));
    s.EyeBox = { frame.CentreBox[0] + d[0], frame.CentreBox[1] + d[1], frame.CentreBox[2] + d[2] };
    const double tolerance = 1e-6 * std::max(1.0, s.Hi[axis] - s.Lo[axis]);
    s.Fit = s.EyeBox[axis] < s.Lo[axis] - tolerance || s.EyeBox[axis] > s.Hi[axis] + tolerance;
  }
}

//------------------------------------------------------------------------------
// The in-plane rectangle of the quad at box coordinate b on the slicing axis: the box's (the
// cropped one's) grown by QuadMargin, or fitted to what its slab [a0, a1] of the box projects to.
void vtkAxisAlignedSliceGeometry::QuadRectangle(
  const Setup& s, double b, double a0, double a1, double us[2], double vs[2]) const
{
  const int axis = s.Axis, u = s.U, v = s.V;
  const double* g = this->QuadMargin;
  us[0] = s.Lo[u] - g[u];
  us[1] = s.Hi[u] + g[u];
  vs[0] = s.Lo[v] - g[v];
  vs[1] = s.Hi[v] + g[v];
  if (!s.Fit)
  {
    return;
  }
  double lowU = s.Lo[u], highU = s.Hi[u], lowV = s.Lo[v], highV = s.Hi[v];
  for (int i = 0; i < 8; ++i)
  {
    Vec3 p;
    p[u] = (i & 1) ? s.Hi[u] : s.Lo[u];
    p[v] = (i & 2) ? s.Hi[v] : s.Lo[v];
    p[axis] = (i & 4) ? a1 : a0;
    // Where the pixel's ray through corner p meets the quad's plane.
    Vec3 x;
    if (this->ParallelProjection)
    {
      const double k = (b - p[axis]) / s.DopBox[axis];
      x = { p[0] + k * s.DopBox[0], p[1] + k * s.DopBox[1], p[2] + k * s.DopBox[2] };
    }
    else
    {
      const Vec3& e = s.EyeBox;
      const double k = (b - e[axis]) / (p[axis] - e[axis]);
      x = { e[0] + k * (p[0] - e[0]), e[1] + k * (p[1] - e[1]), e[2] + k * (p[2] - e[2]) };
    }
    lowU = std::min(lowU, x[u]);
    highU = std::max(highU, x[u]);
    lowV = std::min(lowV, x[v]);
    highV = std::max(highV, x[v]);
  }
  // A twentieth of a voxel more, for the rasteriser's rounding at the rectangle's edges.
  const double slack = 0.05;
  us[0] = std::max(us[0], lowU - slack);
  us[1] = std::min(us[1], highU + slack);
  vs[0] = std::max(vs[0], lowV - slack);
  vs[1] = std::min(vs[1], highV + slack);
}

//------------------------------------------------------------------------------
void vtkAxisAlignedSliceGeometry::EmitQuad(Setup& s, long long index, double facing)
{
  const int axis = s.Axis;
  const int u = s.U, v = s.V;
  const int n = this->Dimensions[axis];
  const Lattice& lat = s.Lattices[axis];
  const Frame& frame = s.Map;
  const double* lo = s.Lo;
  const double* hi = s.Hi;
  const double* width = s.Width;
  const Vec3* normal = s.Normal;
  const double offset = s.Offset;
  const double baseTurn = s.BaseTurn;
  std::vector<Vertex>& polygon = s.Polygon;
  const double t = lat.Position(index);
  const double b = t + offset;
  // The quad's slab: half-way to its neighbours, out to the box's faces past the first and the
  // last quad of the lattice.
  const double half = 0.5 / lat.SlicesPerVoxel;
  const double a0 = index == s.First[axis] ? lo[axis] : std::max(lo[axis], b - half);
  const double a1 = index == s.Last[axis] ? hi[axis] : std::min(hi[axis], b + half);
  double ur[2], vr[2];
  this->QuadRectangle(s, b, a0, a1, ur, vr);
  const double us[4] = { ur[0], ur[1], ur[1], ur[0] };
  const double vs[4] = { vr[0], vr[0], vr[1], vr[1] };
  polygon.resize(4);
  for (int i = 0; i < 4; ++i)
  {
    const int k = baseTurn * facing > 0.0 ? i : 3 - i;
    Vec3 p;
    p[axis] = b;
    p[u] = us[k];
    p[v] = vs[k];
    polygon[i].Box = p;
    polygon[i].Offset = frame.ToOffset(p);
  }
  for (const HalfSpace& h : s.HalfSpaces)
  {
    ClipPolygon(polygon, h, frame, s.Scratch);
    if (polygon.empty())
    {
      return;
    }
  }
  const Vec3 turn = { facing * normal[axis][0], facing * normal[axis][1],
    facing * normal[axis][2] };
  RemoveDegenerateVertices(polygon, turn, s.MergeTolerance);
  if (polygon.empty())
  {
    return;
  }

  Quad quad;
  quad.VertexOffset = this->GetNumberOfVertices();
  quad.NumberOfVertices = static_cast<int>(polygon.size());
  quad.Position = t;
  quad.LatticeIndex = index;
  const double tc = Clamp(t, 0.0, n - 1.0);
  const double floorT = std::floor(tc);
  if (this->InterpolationType == VTK_LINEAR_INTERPOLATION)
  {
    quad.Plane0 = static_cast<int>(floorT);
    quad.Plane1 = std::min(quad.Plane0 + 1, n - 1);
    quad.Weight = tc - floorT;
  }
  else
  {
    const double fraction = tc - floorT;
    double nearest = fraction < 0.5 ? floorT : floorT + 1.0;
    if (fraction == 0.5)
    {
      nearest = tc < lat.Centre ? floorT + 1.0 : floorT; // the tie goes towards the centre
    }
    quad.Plane0 = quad.Plane1 = std::min(static_cast<int>(nearest), n - 1);
    quad.Weight = 0.0;
  }
  for (const Vertex& p : polygon)
  {
    for (int c = 0; c < 3; ++c)
    {
      this->Positions.push_back(frame.CentreWorld[c] + p.Offset[c]);
    }
    for (int c : { u, v, axis })
    {
      this->TextureCoordinates.push_back(width[c] > 0.0 ? p.Box[c] / width[c] : 0.5);
    }
  }
  AppendFan(this->TriangleIndices, quad.VertexOffset, quad.NumberOfVertices);
  this->Quads.push_back(quad);
}

//------------------------------------------------------------------------------
void vtkAxisAlignedSliceGeometry::ExpandTriangles(std::vector<float>& positions,
  std::vector<float>& textureCoordinates, std::vector<float>& planes, const double origin[3]) const
{
  this->ExpandVertices(positions, textureCoordinates, origin);
  const size_t count = this->TriangleIndices.size();
  planes.resize(count * 3);
  size_t index = 0;
  for (const Quad& quad : this->Quads)
  {
    const size_t corners = 3 * static_cast<size_t>(quad.NumberOfVertices - 2);
    for (size_t k = 0; k < corners; ++k, ++index)
    {
      planes[3 * index] = static_cast<float>(quad.Plane0);
      planes[3 * index + 1] = static_cast<float>(quad.Plane1);
      planes[3 * index + 2] = static_cast<float>(quad.Weight);
    }
  }
  assert(index == count);
}

const vtkAxisAlignedSliceGeometry::Quad& vtkAxisAlignedSliceGeometry::QuadAt(int quad) const
{
  assert(quad >= 0 && quad < static_cast<int>(this->Quads.size()));
  return this->Quads[quad];
}
