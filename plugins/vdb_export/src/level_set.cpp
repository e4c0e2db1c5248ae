// The geometry phase: sampled blocks -> leaves of -F -> a redistanced narrow-band level set.
#include "level_set.h"

#include <openvdb/tools/ChangeBackground.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tree/LeafManager.h>
#include <openvdb/util/NullInterrupter.h>
#include <tbb/concurrent_vector.h>
#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace hfx::vdb {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The share of the progress bar the sampling phase takes (the rebuild gets the rest).
constexpr double kSampleShare = 0.6;

// levelSetRebuild reports its progress through an interrupter.
struct RebuildProgress : openvdb::util::NullInterrupter {
  const ProgressFn& progress;
  explicit RebuildProgress(const ProgressFn& p) : progress(p) {}
  bool wasInterrupted(int percent = -1) override {
    if (progress && percent >= 0) progress(kSampleShare + (1 - kSampleShare) * percent / 100.0);
    return false;
  }
};

void check_box(const BoxRequest& box) {
  if (!(box.h > 0) || !std::isfinite(box.h))
    throw std::invalid_argument("the voxel size must be a positive number (got " + std::to_string(box.h) + ")");
  if (box.nx < 1 || box.ny < 1 || box.nz < 1) throw std::invalid_argument("the box must have at least one point per axis");
  if (!std::isfinite(box.x0) || !std::isfinite(box.y0) || !std::isfinite(box.z0))
    throw std::invalid_argument("the box's corner must be finite");
}

// Deactivates the voxels at or beyond `width` from the surface (setting them to +-width) and
// makes `width` the background: a band of exactly that half width.
void trim_band(openvdb::FloatGrid& grid, float width) {
  openvdb::tree::LeafManager<openvdb::FloatTree> leaves(grid.tree());
  leaves.foreach([width](openvdb::FloatTree::LeafNodeType& leaf, size_t) {
    for (auto it = leaf.beginValueOn(); it; ++it)
      if (std::fabs(*it) >= width) leaf.setValueOff(it.pos(), *it < 0 ? -width : width);
  });
  openvdb::tools::changeLevelSetBackground(grid.tree(), width);
  openvdb::tools::pruneLevelSet(grid.tree());
}

}  // namespace

openvdb::math::Transform::Ptr box_transform(const BoxRequest& box) {
  auto xform = openvdb::math::Transform::createLinearTransform(box.h);
  xform->postTranslate(openvdb::Vec3d(box.x0, box.y0, box.z0));
  return xform;
}

openvdb::FloatGrid::Ptr bake_level_set(const std::shared_ptr<const Tape>& tape, const BoxRequest& box_in,
                                       float half_width_voxels, LevelSetStats* stats, const ProgressFn& progress) {
  openvdb::initialize();
  check_box(box_in);
  if (!(half_width_voxels >= 1) || !(half_width_voxels <= 1000))
    throw std::invalid_argument("the narrow band's half width must be 1..1000 voxels");
  BoxRequest box = box_in;
  box.attributes = false;  // geometry only: full blocks are culled too
  auto t0 = Clock::now();
  const float outside = static_cast<float>(half_width_voxels * box.h);

  // Every evaluated block is one leaf (origins are multiples of kBoxLeaf = 8, OpenVDB's leaf
  // size). Each thread fills its own tree; the trees own disjoint leaves and merge for free.
  static_assert(kBoxLeaf == openvdb::FloatTree::LeafNodeType::DIM, "sampler blocks must be OpenVDB leaves");
  tbb::enumerable_thread_specific<std::unique_ptr<openvdb::FloatTree>> trees(
      [&] { return std::make_unique<openvdb::FloatTree>(outside); });
  const double total_points = double(box.nx) * box.ny * box.nz;
  std::atomic<long long> done_points{0};
  LevelSetStats local;
  // Culled full blocks: recorded, and filled with an inside value once the leaves are merged.
  tbb::concurrent_vector<openvdb::CoordBBox> full_blocks;
  local.sample = sample_box(tape, box, [&](const BoxBlock& b) {
    if (progress) {
      long long done = done_points += static_cast<long long>(b.ni) * b.nj * b.nk;
      progress(kSampleShare * double(done) / total_points);
    }
    if (b.kind == BoxBlockKind::Full) {
      full_blocks.push_back(openvdb::CoordBBox(openvdb::Coord(b.i0, b.j0, b.k0),
                                               openvdb::Coord(b.i0 + b.ni - 1, b.j0 + b.nj - 1, b.k0 + b.nk - 1)));
      return;
    }
    if (b.kind == BoxBlockKind::Empty) return;  // the background is outside
    openvdb::FloatTree& tree = *trees.local();
    auto* leaf = tree.touchLeaf(openvdb::Coord(b.i0, b.j0, b.k0));
    size_t p = 0;
    for (int c = 0; c < b.nk; ++c)
      for (int q = 0; q < b.nj; ++q)
        for (int a = 0; a < b.ni; ++a, ++p) {
          // -F: negative inside as level sets are. Error points (and any non-finite F) count
          // as outside, so that no NaN reaches the grid.
          float f = b.f[p];
          float v = (b.error[p] || !std::isfinite(f)) ? outside : -std::clamp(f, -1e30f, 1e30f);
          leaf->setValueOn(openvdb::FloatTree::LeafNodeType::coordToOffset(openvdb::Coord(a, q, c)), v);
        }
  });
  auto raw = openvdb::FloatGrid::create(outside);
  for (auto& t : trees) raw->tree().merge(*t);
  raw->setTransform(box_transform(box));
  local.fill_ms = ms_since(t0);

  auto t1 = Clock::now();
  // Culled regions hold no leaves. Full ones get an inside value as inactive tiles (they never
  // overlap a leaf); empty ones and everything outside the box keep the outside background.
  // Every sign is then known where it is (no flood fill guessing across culled regions), and
  // an object that crosses the box's faces is closed there.
  for (const openvdb::CoordBBox& bb : full_blocks) raw->tree().fill(bb, -outside, /*active=*/false);
  RebuildProgress interrupter(progress);
  openvdb::FloatGrid::Ptr surface;
  if (raw->tree().activeVoxelCount() == 0) {
    surface = openvdb::FloatGrid::create(outside);  // no surface in the box
    surface->setTransform(box_transform(box));
  } else {
    // One voxel wider than asked, then trimmed: the voxels at the edge of the band keep exact
    // distances (the rebuild's own outermost layer is less accurate, and CheckLevelSet's
    // gradient test fails at a few of its voxels).
    surface = openvdb::tools::levelSetRebuild(*raw, 0.0f, half_width_voxels + 1, half_width_voxels + 1, nullptr,
                                              &interrupter);
    trim_band(*surface, outside);
  }
  surface->setGridClass(openvdb::GRID_LEVEL_SET);
  surface->setName("surface");
  local.rebuild_ms = ms_since(t1);
  local.active_voxels = static_cast<long>(surface->activeVoxelCount());
  if (progress) progress(1.0);
  if (stats) *stats = std::move(local);
  return surface;
}

}  // namespace hfx::vdb
