/**
 * @class   vtkVolumeBrickLayout
 * @brief   Splits a volume into bricks (the units of texture memory) and finer blocks (the units
 *          of empty-space skipping), knows each block's scalar range, and merges the blocks a
 *          transfer function leaves visible into boxes ordered back to front for a view.
 *
 * Coordinates are the volume's *index coordinates* counted from the first point of its extent:
 * the volume spans [0, P_a - 1] along axis a, P_a its number of points. Texels are the points
 * (point data: texel i sits at index i) or the cells (cell data: texel i is centred at i + 0.5).
 * Blocks are BlockSize index units wide (the last one along an axis may be narrower); bricks are
 * whole numbers of blocks. Block and brick boxes share their faces with their neighbours.
 *
 * A block's range is the min and max of the finite texel values its samples can interpolate:
 * point data, the points of its closed box; cell data, the cells from one before its box to its
 * last (linear interpolation between cell centres reaches half a cell past the box). A sample
 * anywhere in a block's closed box, linear or nearest, is a convex combination of those texels,
 * so a transfer function that is transparent over the range is transparent at every sample of
 * the block. A block with no finite value has an empty range (min > max). Brick textures carry
 * `ghost` texels beyond that support on every inner side (GetBrickTexels()), one for gradients by
 * central differences.
 *
 * Classify() marks each block visible or not with a caller's predicate on its range (the mapper
 * asks its transfer function). The visible blocks are then merged into *regions* by a kd-tree
 * over the block grid: a node that spans more than one brick is split at a brick boundary, one
 * inside a brick at the middle block boundary of its longest axis, until a node is all visible
 * (a region) or all hidden (dropped). GetOrderedRegions() walks the tree for a view, far child
 * first at every split, which is a correct back-to-front (visibility) order of the regions for
 * any ray from the eye (perspective) or along the direction of projection (parallel): each split
 * plane separates everything on its two sides, and a ray crosses it once. The regions of one
 * brick come out consecutively.
 *
 * Supports: any extent (1 to 2^31 - 1 points per axis), 1..4 component scalars of any numeric
 * type (one component is classified), non-finite values (ignored in ranges).
 * Does not support: ranges of several components at once (classify one; multi-component data
 * is rendered unskipped), more than 2^31 - 1 blocks.
 */
#ifndef vtkVolumeBrickLayout_h
#define vtkVolumeBrickLayout_h

#include "LaminaVolumeSlicingModule.h" // for export macro
#include "vtkObject.h"
#include "vtkWrappingHints.h" // for VTK_SIZEHINT

#include <functional> // for the classification predicate
#include <vector>     // for the block tables

class vtkDataArray;

class LAMINAVOLUMESLICING_EXPORT vtkVolumeBrickLayout : public vtkObject
{
public:
  static vtkVolumeBrickLayout* New();
  vtkTypeMacro(vtkVolumeBrickLayout, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// A box in index coordinates: [Lo[a], Hi[a]] along each axis.
  struct Box
  {
    int Lo[3] = { 0, 0, 0 };
    int Hi[3] = { 0, 0, 0 };
  };
  /// A region to draw: a box of visible blocks inside one brick.
  struct Region
  {
    Box Bounds;
    int Brick = 0;
  };

  /**
   * The layout of a volume of `points` points per axis (each >= 1), texels at the points or at
   * the cells, blocks `blockSize` index units wide (>= 1) and bricks of `brickSize[a]` index
   * units (rounded up to whole blocks; >= 1). A flat axis (one point) has one block of width 0.
   * Clears ranges and classification. Returns false (with an error) on bad arguments.
   */
  bool Configure(const int points[3], bool cellData, int blockSize, const int brickSize[3]);

  ///@{
  /// The layout (after Configure()).
  int GetBlockSize() const { return this->BlockSize; }
  const int* GetBlocks() const VTK_SIZEHINT(3) { return this->Blocks; }
  const int* GetBricks() const VTK_SIZEHINT(3) { return this->Bricks; }
  const int* GetBrickBlocks() const VTK_SIZEHINT(3) { return this->BrickBlocks; }
  int GetNumberOfBlocks() const { return this->Blocks[0] * this->Blocks[1] * this->Blocks[2]; }
  int GetNumberOfBricks() const { return this->Bricks[0] * this->Bricks[1] * this->Bricks[2]; }
  Box GetBlockBox(int block) const;
  Box GetBrickBox(int brick) const;
  ///@}

  /**
   * The texels brick `brick` needs, first and last (inclusive) per axis: the support of its
   * blocks' samples plus `ghost` texels on every side, clamped to the volume.
   */
  void GetBrickTexels(int brick, int ghost, int first[3], int last[3]) const;

  /**
   * Each block's range of component `component` of `scalars` (P_0 P_1 P_2 tuples, or the cell
   * count for cell data, x fastest). One pass over the data. Returns false (with an error) when
   * the array does not match the layout.
   */
  bool ComputeRanges(vtkDataArray* scalars, int component);
  bool HasRanges() const { return !this->Ranges.empty(); }
  /// Block `block`'s min and max (min > max: no finite value).
  const double* GetBlockRange(int block) const VTK_SIZEHINT(2) { return &this->Ranges[2 * block]; }

  /**
   * Marks every block visible where `visible(min, max)` is true, and rebuilds the regions. A
   * block with an empty range is hidden without asking. Needs ComputeRanges().
   */
  void Classify(const std::function<bool(double, double)>& visible);
  /// Marks every block visible (data that is not classified), and rebuilds the regions.
  void ClassifyAllVisible();
  bool IsBlockVisible(int block) const { return this->Visible[block] != 0; }
  int GetNumberOfVisibleBlocks() const { return this->VisibleCount; }

  /**
   * The regions in back-to-front order for a view: `parallel` false, `eye` is the camera
   * position in index coordinates; true, it is the direction of projection in index
   * coordinates.
   */
  void GetOrderedRegions(bool parallel, const double eye[3], std::vector<Region>& out) const;
  /// The number of regions (leaves of the tree).
  int GetNumberOfRegions() const { return this->RegionCount; }

protected:
  vtkVolumeBrickLayout() = default;
  ~vtkVolumeBrickLayout() override = default;

private:
  vtkVolumeBrickLayout(const vtkVolumeBrickLayout&) = delete;
  void operator=(const vtkVolumeBrickLayout&) = delete;

  struct Node
  {
    int Lo[3], Hi[3]; // in blocks, half-open
    int Axis = -1;    // split axis; -1: a leaf (a region)
    int Split = 0;    // split position in blocks
    int Children[2] = { -1, -1 };
    int Brick = -1; // leaves: their brick
  };
  int Build(const int lo[3], const int hi[3]);
  int VisibleIn(const int lo[3], const int hi[3]) const;
  int BlockIndex(int i, int j, int k) const
  {
    return i + this->Blocks[0] * (j + this->Blocks[1] * k);
  }
  void Walk(int node, bool parallel, const double eye[3], std::vector<Region>& out) const;
  int BlockEdge(int axis, int b) const;

  int Points[3] = { 1, 1, 1 };
  bool CellData = false;
  int BlockSize = 1;
  int Blocks[3] = { 1, 1, 1 };
  int BrickBlocks[3] = { 1, 1, 1 };
  int Bricks[3] = { 1, 1, 1 };
  std::vector<double> Ranges;     // 2 per block
  std::vector<char> Visible;      // per block
  std::vector<int> VisiblePrefix; // 3D prefix sums of Visible, (B+1)^3
  int VisibleCount = 0;
  std::vector<Node> Nodes;
  int Root = -1;
  int RegionCount = 0;
};

#endif
