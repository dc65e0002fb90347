// lamina-bench's experiments beside the sweep: --skipping (BenchSkipping.cxx) and --regions
// (BenchRegions.cxx); and the sweep itself (BenchSweep.cxx).
#ifndef BenchExperiments_h
#define BenchExperiments_h

#include "BenchCommon.h"

namespace lamina_bench
{
// The work-skipping experiment (issue 8): for a sparse scene and dense ones, the slicing mapper
// (view-aligned, 1 slice per voxel, linear) with empty-space skipping on and off: median wall
// and GPU time over a camera orbit, the image difference between the two, the visible blocks and
// regions; the sparse scene also bricked under a budget (non-empty bricks); the frames that have
// nothing to draw (a transparent transfer function, the camera turned away from the volume, an
// isosurface without values) against a normal frame; and the volume bytes the orbit's camera
// moves uploaded. Writes skipping.csv and skipping.md.
int RunSkipping(const Options& o);

// The region-of-interest experiment (issue 11): the wavelet 128^3 (slice3d, 2 slices per voxel,
// linear, dense: every block visible) drawn whole and inside spheres of shrinking radius about
// its centre (closed vtkPolyData regions): median wall and GPU time over a camera orbit, slices
// and vertices drawn, the crossings peeled, against the region's share of the volume. Writes
// regions.csv and regions.md.
int RunRegions(const Options& o);

// The sweep: every scene, window size and setting of the level; writes bench.csv, bench.json,
// summary.md and the plots.
int RunSweep(const Options& o);
}

#endif
