// The geometry phase of a bake: the tape's surface F = 0 as an OpenVDB narrow-band level set.
// Internal to plugins/vdb_export (includes OpenVDB); hosts use hfx/vdb/bake.h.
//
//   hfx::BoxRequest box = hfx::BoxRequest::cube(-1.2, 1.2, 257);   // voxel size 2.4/256
//   openvdb::FloatGrid::Ptr surface = hfx::vdb::bake_level_set(tape, box);
//   // surface->getGridClass() == GRID_LEVEL_SET, negative inside, background 3 voxels
//
// How: sample_box culls the octree by intervals grown by the band's half width (a culled node
// has no surface within the band of any of its voxels) and batch-evaluates the 8^3 blocks
// that may hold band voxels, each with a one-point apron. Each block becomes one finished
// OpenVDB leaf on the sampler's thread: every voxel gets its distance from -F and its
// gradient inside the padded block (|F|/|grad F|, capped next to a sign change by the nearest
// axis crossing; F need not be a distance), active where inside the half width. Culled full
// blocks (and evaluated ones wholly inside, with no voxel in the band) become inside tiles;
// the leaves go into one tree, pruned. No voxel is looked up across leaves.
// Runtime-error points count as outside; the object is closed at the box's faces.
#pragma once
#include <openvdb/openvdb.h>

#include <functional>
#include <memory>
#include <string>

#include "hfx/sampler.h"
#include "hfx/tape.h"

namespace hfx::vdb {

struct LevelSetStats {
  BoxResult sample;             // the sampler's figures and first runtime error
  long active_voxels = 0;       // of the finished level set
  long band_leaves = 0;         // leaves of the band built (before pruning)
  double fill_ms = 0;           // sampling and the leaves' distances (sample.stats.eval_ms is inside)
  double rebuild_ms = 0;        // the tree from the leaves, pruning (and fast sweeping with Eikonal)
};

// How the band's distances are made: FirstOrder, |F|/|grad F| per voxel (fast; near CSG
// edges the distance to the nearer face's surface), or Eikonal, fast sweeping from the
// voxels next to the surface (tools::dilateSdf; exact at CSG edges, 5-10x slower).
enum class Redistance { FirstOrder, Eikonal };

// Progress in [0, 1]; called from any thread, often (the callee rate-limits its output).
using ProgressFn = std::function<void(double)>;

// The surface of the tape's F = 0 as a narrow-band level set (GRID_LEVEL_SET, negative inside,
// redistanced), voxel size box.h, index (0,0,0) at (box.x0, box.y0, box.z0).
openvdb::FloatGrid::Ptr bake_level_set(const std::shared_ptr<const hfx::Tape>& tape, const hfx::BoxRequest& box,
                                       float half_width_voxels = 3.0f, LevelSetStats* stats = nullptr,
                                       const ProgressFn& progress = {},
                                       Redistance redistance = Redistance::FirstOrder);

// The transform every grid of a bake shares: voxel size h (a double, so that index i maps
// to x0 + i*h exactly as the sampler places its points) and index (0,0,0) at (x0, y0, z0).
openvdb::math::Transform::Ptr box_transform(const hfx::BoxRequest& box);

// The box sampled as -F (negative inside), the first phase of the bake and of the polygoniser:
// one active leaf per evaluated block (runtime-error points and non-finite values hold
// `outside`), the `outside` background elsewhere, the transform of box_transform(box). The
// culled full blocks are listed, not filled: each caller fills them its own way.
struct SampledMinusF {
  openvdb::FloatGrid::Ptr grid;
  std::vector<openvdb::CoordBBox> full_blocks;
  hfx::BoxResult sampled;
};
// progress(fraction of the box's points sampled) from the sampler's threads, when given.
SampledMinusF sample_minus_f(const std::shared_ptr<const hfx::Tape>& tape, const hfx::BoxRequest& box, float outside,
                             const ProgressFn& progress = {});

}  // namespace hfx::vdb
