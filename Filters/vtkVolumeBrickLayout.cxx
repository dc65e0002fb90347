#include "vtkVolumeBrickLayout.h"

#include "vtkDataArray.h"
#include "vtkObjectFactory.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkVolumeBrickLayout);

namespace
{
// The texels a block [lo, hi] (index units) interpolates along one axis of `texels` texels.
void Support(bool cellData, int texels, int lo, int hi, int& first, int& last)
{
  first = cellData ? std::max(0, lo - 1) : lo;
  last = cellData ? std::min(hi, texels - 1) : hi;
  last = std::max(first, std::min(last, texels - 1));
}

template <typename T>
void BlockRanges(const T* data, int components, int component, const int texels[3],
  const std::vector<int> (&blockLo)[3], const std::vector<int> (&blockHi)[3], const int blocks[3],
  std::vector<double>& ranges)
{
  // Per row (j, k): the min and max of each block column range along x, then merged into every
  // block whose support holds that row (at most two along each axis).
  std::vector<double> rowMin(static_cast<size_t>(blocks[0])), rowMax(rowMin.size());
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < texels[2]; ++k)
  {
    for (int j = 0; j < texels[1]; ++j)
    {
      std::fill(rowMin.begin(), rowMin.end(), inf);
      std::fill(rowMax.begin(), rowMax.end(), -inf);
      const T* row = data +
        (static_cast<size_t>(k) * texels[1] + static_cast<size_t>(j)) * texels[0] * components +
        component;
      for (int i = 0; i < texels[0]; ++i)
      {
        const double v = static_cast<double>(row[static_cast<size_t>(i) * components]);
        if (!std::isfinite(v))
        {
          continue;
        }
        for (int b = blockLo[0][i]; b <= blockHi[0][i]; ++b)
        {
          rowMin[b] = std::min(rowMin[b], v);
          rowMax[b] = std::max(rowMax[b], v);
        }
      }
      for (int bk = blockLo[2][k]; bk <= blockHi[2][k]; ++bk)
      {
        for (int bj = blockLo[1][j]; bj <= blockHi[1][j]; ++bj)
        {
          double* r = &ranges[2 * (static_cast<size_t>(bk) * blocks[1] + bj) * blocks[0]];
          for (int bi = 0; bi < blocks[0]; ++bi)
          {
            r[2 * bi] = std::min(r[2 * bi], rowMin[bi]);
            r[2 * bi + 1] = std::max(r[2 * bi + 1], rowMax[bi]);
          }
        }
      }
    }
  }
}
}

//------------------------------------------------------------------------------
bool vtkVolumeBrickLayout::Configure(
  const int points[3], bool cellData, int blockSize, const int brickSize[3])
{
  if (blockSize < 1 || brickSize[0] < 1 || brickSize[1] < 1 || brickSize[2] < 1)
  {
    vtkErrorMacro("Block size " << blockSize << " and brick size " << brickSize[0] << " x "
                                << brickSize[1] << " x " << brickSize[2] << " must be positive");
    return false;
  }
  long long count = 1;
  for (int a = 0; a < 3; ++a)
  {
    if (points[a] < 1 || (cellData && points[a] < 2))
    {
      vtkErrorMacro("Axis " << a << " has " << points[a] << " points; "
                            << (cellData ? "cell data needs at least 2" : "at least 1 is needed"));
      return false;
    }
    const long long width = points[a] - 1;
    this->Blocks[a] = static_cast<int>(std::max(1LL, (width + blockSize - 1) / blockSize));
    this->BrickBlocks[a] = std::max(1, (brickSize[a] + blockSize - 1) / blockSize);
    this->BrickBlocks[a] = std::min(this->BrickBlocks[a], this->Blocks[a]);
    this->Bricks[a] = (this->Blocks[a] + this->BrickBlocks[a] - 1) / this->BrickBlocks[a];
    count *= this->Blocks[a];
  }
  if (count > std::numeric_limits<int>::max() / 2)
  {
    vtkErrorMacro("Block size " << blockSize << " gives " << count << " blocks: too many");
    return false;
  }
  std::copy(points, points + 3, this->Points);
  this->CellData = cellData;
  this->BlockSize = blockSize;
  this->Ranges.clear();
  this->Visible.clear();
  this->VisiblePrefix.clear();
  this->VisibleCount = 0;
  this->Nodes.clear();
  this->Root = -1;
  this->RegionCount = 0;
  this->Modified();
  return true;
}

//------------------------------------------------------------------------------
int vtkVolumeBrickLayout::BlockEdge(int axis, int b) const
{
  return static_cast<int>(
    std::min(static_cast<long long>(b) * this->BlockSize, this->Points[axis] - 1LL));
}

//------------------------------------------------------------------------------
vtkVolumeBrickLayout::Box vtkVolumeBrickLayout::GetBlockBox(int block) const
{
  const int b[3] = { block % this->Blocks[0], (block / this->Blocks[0]) % this->Blocks[1],
    block / (this->Blocks[0] * this->Blocks[1]) };
  Box box;
  for (int a = 0; a < 3; ++a)
  {
    box.Lo[a] = this->BlockEdge(a, b[a]);
    box.Hi[a] = this->BlockEdge(a, b[a] + 1);
  }
  return box;
}

//------------------------------------------------------------------------------
vtkVolumeBrickLayout::Box vtkVolumeBrickLayout::GetBrickBox(int brick) const
{
  const int b[3] = { brick % this->Bricks[0], (brick / this->Bricks[0]) % this->Bricks[1],
    brick / (this->Bricks[0] * this->Bricks[1]) };
  Box box;
  for (int a = 0; a < 3; ++a)
  {
    box.Lo[a] = this->BlockEdge(a, b[a] * this->BrickBlocks[a]);
    box.Hi[a] = this->BlockEdge(a, std::min(this->Blocks[a], (b[a] + 1) * this->BrickBlocks[a]));
  }
  return box;
}

//------------------------------------------------------------------------------
void vtkVolumeBrickLayout::GetBrickTexels(int brick, int ghost, int first[3], int last[3]) const
{
  const Box box = this->GetBrickBox(brick);
  for (int a = 0; a < 3; ++a)
  {
    const int texels = this->CellData ? this->Points[a] - 1 : this->Points[a];
    Support(this->CellData, texels, box.Lo[a], box.Hi[a], first[a], last[a]);
    first[a] = std::max(0, first[a] - ghost);
    last[a] = std::min(texels - 1, last[a] + ghost);
  }
}

//------------------------------------------------------------------------------
bool vtkVolumeBrickLayout::ComputeRanges(vtkDataArray* scalars, int component)
{
  int texels[3];
  long long tuples = 1;
  for (int a = 0; a < 3; ++a)
  {
    texels[a] = this->CellData ? this->Points[a] - 1 : this->Points[a];
    tuples *= texels[a];
  }
  if (!scalars || component < 0 || component >= scalars->GetNumberOfComponents() ||
    scalars->GetNumberOfTuples() != tuples)
  {
    vtkErrorMacro("The scalars (" << (scalars ? scalars->GetNumberOfTuples() : 0)
                                  << " tuples) do not match the layout's " << tuples
                                  << " texels, or component " << component << " is missing");
    return false;
  }
  // Per texel along each axis: the blocks whose support holds it.
  std::vector<int> blockLo[3], blockHi[3];
  for (int a = 0; a < 3; ++a)
  {
    blockLo[a].assign(static_cast<size_t>(texels[a]), std::numeric_limits<int>::max());
    blockHi[a].assign(static_cast<size_t>(texels[a]), -1);
    for (int b = 0; b < this->Blocks[a]; ++b)
    {
      int first, last;
      Support(
        this->CellData, texels[a], this->BlockEdge(a, b), this->BlockEdge(a, b + 1), first, last);
      for (int t = first; t <= last; ++t)
      {
        blockLo[a][t] = std::min(blockLo[a][t], b);
        blockHi[a][t] = std::max(blockHi[a][t], b);
      }
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  this->Ranges.assign(2 * static_cast<size_t>(this->GetNumberOfBlocks()), 0.0);
  for (size_t b = 0; b < this->Ranges.size(); b += 2)
  {
    this->Ranges[b] = inf;
    this->Ranges[b + 1] = -inf;
  }
  const int components = scalars->GetNumberOfComponents();
  void* raw = scalars->GetVoidPointer(0);
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro(BlockRanges(static_cast<const VTK_TT*>(raw), components, component, texels,
      blockLo, blockHi, this->Blocks, this->Ranges));
    default:
      vtkErrorMacro("Scalars of type " << scalars->GetDataTypeAsString() << " are not supported");
      this->Ranges.clear();
      return false;
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkVolumeBrickLayout::Classify(const std::function<bool(double, double)>& visible)
{
  assert(this->HasRanges());
  const int n = this->GetNumberOfBlocks();
  this->Visible.assign(static_cast<size_t>(n), 0);
  for (int b = 0; b < n; ++b)
  {
    const double* r = this->GetBlockRange(b);
    this->Visible[b] = r[0] <= r[1] && visible(r[0], r[1]) ? 1 : 0;
  }
  this->Build({}, {});
}

//------------------------------------------------------------------------------
void vtkVolumeBrickLayout::ClassifyAllVisible()
{
  this->Visible.assign(static_cast<size_t>(this->GetNumberOfBlocks()), 1);
  this->Build({}, {});
}

//------------------------------------------------------------------------------
int vtkVolumeBrickLayout::VisibleIn(const int lo[3], const int hi[3]) const
{
  const int nx = this->Blocks[0] + 1, ny = this->Blocks[1] + 1;
  auto at = [&](int i, int j, int k)
  { return this->VisiblePrefix[static_cast<size_t>(i + nx * (j + ny * static_cast<size_t>(k)))]; };
  return at(hi[0], hi[1], hi[2]) - at(lo[0], hi[1], hi[2]) - at(hi[0], lo[1], hi[2]) -
    at(hi[0], hi[1], lo[2]) + at(lo[0], lo[1], hi[2]) + at(lo[0], hi[1], lo[2]) +
    at(hi[0], lo[1], lo[2]) - at(lo[0], lo[1], lo[2]);
}

//------------------------------------------------------------------------------
int vtkVolumeBrickLayout::Build(const int lo[3], const int hi[3])
{
  if (!lo)
  {
    // The whole tree: prefix sums first, then the root.
    const int nx = this->Blocks[0] + 1, ny = this->Blocks[1] + 1, nz = this->Blocks[2] + 1;
    this->VisiblePrefix.assign(static_cast<size_t>(nx) * ny * nz, 0);
    for (int k = 1; k < nz; ++k)
    {
      for (int j = 1; j < ny; ++j)
      {
        for (int i = 1; i < nx; ++i)
        {
          auto idx = [&](int a, int b, int c)
          { return static_cast<size_t>(a + nx * (b + ny * c)); };
          this->VisiblePrefix[idx(i, j, k)] = this->Visible[this->BlockIndex(i - 1, j - 1, k - 1)] +
            this->VisiblePrefix[idx(i - 1, j, k)] + this->VisiblePrefix[idx(i, j - 1, k)] +
            this->VisiblePrefix[idx(i, j, k - 1)] - this->VisiblePrefix[idx(i - 1, j - 1, k)] -
            this->VisiblePrefix[idx(i - 1, j, k - 1)] - this->VisiblePrefix[idx(i, j - 1, k - 1)] +
            this->VisiblePrefix[idx(i - 1, j - 1, k - 1)];
        }
      }
    }
    const int zero[3] = { 0, 0, 0 };
    this->VisibleCount = this->VisibleIn(zero, this->Blocks);
    this->Nodes.clear();
    this->RegionCount = 0;
    this->Root = this->VisibleCount > 0 ? this->Build(zero, this->Blocks) : -1;
    this->Modified();
    return this->Root;
  }
  const int visible = this->VisibleIn(lo, hi);
  assert(visible > 0);
  Node node;
  std::copy(lo, lo + 3, node.Lo);
  std::copy(hi, hi + 3, node.Hi);
  // The brick a node lies in, or the axis with the most bricks it spans.
  int brickAxis = -1, mostBricks = 1, brick[3];
  for (int a = 0; a < 3; ++a)
  {
    const int first = lo[a] / this->BrickBlocks[a];
    const int last = (hi[a] - 1) / this->BrickBlocks[a];
    brick[a] = first;
    if (last - first + 1 > mostBricks)
    {
      mostBricks = last - first + 1;
      brickAxis = a;
    }
  }
  const long long cells = static_cast<long long>(hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  if (brickAxis < 0 && visible == cells)
  {
    node.Brick = brick[0] + this->Bricks[0] * (brick[1] + this->Bricks[1] * brick[2]);
    this->Nodes.push_back(node);
    ++this->RegionCount;
    return static_cast<int>(this->Nodes.size()) - 1;
  }
  if (brickAxis >= 0)
  {
    const int a = brickAxis;
    const int first = lo[a] / this->BrickBlocks[a];
    node.Axis = a;
    node.Split = (first + mostBricks / 2) * this->BrickBlocks[a];
  }
  else
  {
    int a = 0;
    for (int c = 1; c < 3; ++c)
    {
      a = hi[c] - lo[c] > hi[a] - lo[a] ? c : a;
    }
    assert(hi[a] - lo[a] > 1);
    node.Axis = a;
    node.Split = lo[a] + (hi[a] - lo[a]) / 2;
  }
  const int index = static_cast<int>(this->Nodes.size());
  this->Nodes.push_back(node);
  int lowHi[3] = { hi[0], hi[1], hi[2] }, highLo[3] = { lo[0], lo[1], lo[2] };
  lowHi[node.Axis] = node.Split;
  highLo[node.Axis] = node.Split;
  const int low = this->VisibleIn(lo, lowHi) > 0 ? this->Build(lo, lowHi) : -1;
  const int high = this->VisibleIn(highLo, hi) > 0 ? this->Build(highLo, hi) : -1;
  this->Nodes[index].Children[0] = low;
  this->Nodes[index].Children[1] = high;
  return index;
}

//------------------------------------------------------------------------------
void vtkVolumeBrickLayout::Walk(
  int node, bool parallel, const double eye[3], std::vector<Region>& out) const
{
  if (node < 0)
  {
    return;
  }
  const Node& n = this->Nodes[node];
  if (n.Axis < 0)
  {
    Region r;
    r.Brick = n.Brick;
    for (int a = 0; a < 3; ++a)
    {
      r.Bounds.Lo[a] = this->BlockEdge(a, n.Lo[a]);
      r.Bounds.Hi[a] = this->BlockEdge(a, n.Hi[a]);
    }
    out.push_back(r);
    return;
  }
  // The far side first: perspective, the side the eye is not on; parallel, the side the view
  // looks towards.
  const double plane = this->BlockEdge(n.Axis, n.Split);
  const bool highFirst = parallel ? eye[n.Axis] > 0.0 : eye[n.Axis] < plane;
  this->Walk(n.Children[highFirst ? 1 : 0], parallel, eye, out);
  this->Walk(n.Children[highFirst ? 0 : 1], parallel, eye, out);
}

//------------------------------------------------------------------------------
void vtkVolumeBrickLayout::GetOrderedRegions(
  bool parallel, const double eye[3], std::vector<Region>& out) const
{
  out.clear();
  this->Walk(this->Root, parallel, eye, out);
}

//------------------------------------------------------------------------------
void vtkVolumeBrickLayout::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Points: " << this->Points[0] << " " << this->Points[1] << " " << this->Points[2]
     << (this->CellData ? " (cell data)" : "") << "\n";
  os << indent << "BlockSize: " << this->BlockSize << "\n";
  os << indent << "Blocks: " << this->Blocks[0] << " " << this->Blocks[1] << " " << this->Blocks[2]
     << "\n";
  os << indent << "Bricks: " << this->Bricks[0] << " " << this->Bricks[1] << " " << this->Bricks[2]
     << " of " << this->BrickBlocks[0] << " " << this->BrickBlocks[1] << " " << this->BrickBlocks[2]
     << " blocks\n";
  os << indent << "VisibleBlocks: " << this->VisibleCount << "\n";
  os << indent << "Regions: " << this->RegionCount << "\n";
}
