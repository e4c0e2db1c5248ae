// The geometry phase: sampled blocks (with an apron) -> finished leaves of the band -> one tree.
#include "level_set.h"

#include "band_distance.h"

#include <openvdb/tools/ChangeBackground.h>
#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tree/LeafManager.h>
#include <tbb/concurrent_vector.h>
#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace hfx::vdb {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The share of the progress bar the sampling phase takes (with the leaves' distances, nearly
// all of a first-order bake; fast sweeping gets the rest).
double sample_share(Redistance redistance) { return redistance == Redistance::Eikonal ? 0.3 : 0.95; }

void check_box(const BoxRequest& box) {
  if (!(box.h > 0) || !std::isfinite(box.h))
    throw std::invalid_argument("the voxel size must be a positive number (got " + std::to_string(box.h) + ")");
  if (box.nx < 1 || box.ny < 1 || box.nz < 1) throw std::invalid_argument("the box must have at least one point per axis");
  if (!std::isfinite(box.x0) || !std::isfinite(box.y0) || !std::isfinite(box.z0))
    throw std::invalid_argument("the box's corner must be finite");
}

using Leaf = openvdb::FloatTree::LeafNodeType;
constexpr int kLeafDim = int(Leaf::DIM);
static_assert(kBandLeaf == kLeafDim && kBandVoxels == int(Leaf::SIZE), "band leaves must be OpenVDB leaves");

// One sampled block (with its apron) as one leaf of the band: the distances of
// band_distances, active where nearer than `width`, else inactive +-width.
struct BandLeafBuilder {
  int n[3];
  float width;  // the half width in model units
  float h;
  bool seeds_only;

  struct Built {
    std::unique_ptr<Leaf> leaf;  // null when no voxel is in the band
    bool all_inside = false;     // then: every voxel inside
  };

  Built build(const BoxBlock& b) const {
    alignas(64) float D[kBandVoxels];
    alignas(64) uint8_t act[kBandVoxels];
    const long inside = band_distances(b, n, width, h, seeds_only, D, act);
    long active = 0;
    for (int q = 0; q < kBandVoxels; ++q) active += act[q];
    Built out;
    if (active > 0 || (inside > 0 && inside < long(b.ni) * b.nj * b.nk)) {
      // Into the leaf's order (z fastest), the active voxels as its value mask.
      out.leaf = std::make_unique<Leaf>(openvdb::Coord(b.i0, b.j0, b.k0), width, false);
      float* values = out.leaf->buffer().data();
      Leaf::NodeMaskType& mask = out.leaf->getValueMask();
      for (int x = 0; x < kLeafDim; ++x) {
        uint64_t word = 0;
        for (int y = 0; y < kLeafDim; ++y)
          for (int z = 0; z < kLeafDim; ++z) {
            const int q = (z * kLeafDim + y) * kLeafDim + x;
            values[(x * kLeafDim + y) * kLeafDim + z] = D[q];
            word |= uint64_t(act[q]) << (y * kLeafDim + z);
          }
        mask.getWord<uint64_t>(x) = word;
      }
    } else {
      out.all_inside = inside > 0;
    }
    return out;
  }
};

// Replaces the values of `grid` by a band: active where nearer than `width`, else inactive
// with +-width; +-width become the background and the inactive values.
void to_band(openvdb::FloatGrid& grid, float width) {
  openvdb::tree::LeafManager<openvdb::FloatTree> leaves(grid.tree());
  leaves.foreach([width](Leaf& leaf, size_t) {
    for (auto it = leaf.beginValueAll(); it; ++it) {
      const float d = *it;
      if (std::fabs(d) < width) it.setValueOn();
      else leaf.setValueOff(it.pos(), d < 0 ? -width : width);
    }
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

SampledMinusF sample_minus_f(const std::shared_ptr<const Tape>& tape, const BoxRequest& box_in, float outside,
                             const ProgressFn& progress) {
  BoxRequest box = box_in;
  box.attributes = false;  // geometry only: full blocks are culled too
  // Every evaluated block is one leaf (origins are multiples of kBoxLeaf = 8, OpenVDB's leaf
  // size). Each thread fills its own tree; the trees own disjoint leaves and merge for free.
  static_assert(kBoxLeaf == openvdb::FloatTree::LeafNodeType::DIM, "sampler blocks must be OpenVDB leaves");
  tbb::enumerable_thread_specific<std::unique_ptr<openvdb::FloatTree>> trees(
      [&] { return std::make_unique<openvdb::FloatTree>(outside); });
  const double total_points = double(box.nx) * box.ny * box.nz;
  std::atomic<long long> done_points{0};
  tbb::concurrent_vector<openvdb::CoordBBox> full_blocks;
  SampledMinusF out;
  out.sampled = sample_box(tape, box, [&](const BoxBlock& b) {
    if (progress) progress(double(done_points += static_cast<long long>(b.ni) * b.nj * b.nk) / total_points);
    if (b.kind == BoxBlockKind::Full) {
      full_blocks.push_back(openvdb::CoordBBox(openvdb::Coord(b.i0, b.j0, b.k0),
                                               openvdb::Coord(b.i0 + b.ni - 1, b.j0 + b.nj - 1, b.k0 + b.nk - 1)));
      return;
    }
    if (b.kind == BoxBlockKind::Empty) return;  // the background is outside
    auto* leaf = trees.local()->touchLeaf(openvdb::Coord(b.i0, b.j0, b.k0));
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
  out.grid = openvdb::FloatGrid::create(outside);
  for (auto& t : trees) out.grid->tree().merge(*t);
  out.grid->setTransform(box_transform(box));
  out.full_blocks.assign(full_blocks.begin(), full_blocks.end());
  return out;
}

openvdb::FloatGrid::Ptr bake_level_set(const std::shared_ptr<const Tape>& tape, const BoxRequest& box_in,
                                       float half_width_voxels, LevelSetStats* stats, const ProgressFn& progress,
                                       Redistance redistance) {
  openvdb::initialize();
  check_box(box_in);
  if (!(half_width_voxels >= 1) || !(half_width_voxels <= 1000))
    throw std::invalid_argument("the narrow band's half width must be 1..1000 voxels");
  BoxRequest box = box_in;
  box.attributes = false;  // geometry only: full blocks are culled too
  // A node is culled only when F keeps its sign within the half width around it: then none
  // of its voxels is in the band, and every evaluated block is a candidate leaf of the band.
  // Its one-point apron gives the gradients and crossings at the leaf's faces.
  box.margin = static_cast<int>(std::ceil(half_width_voxels));
  box.apron = 1;
  static_assert(kBoxLeaf == Leaf::DIM, "sampler blocks must be OpenVDB leaves");
  auto t0 = Clock::now();
  // The half width in model units, rounded up to a float so that background / voxel size is
  // at least the half width (CheckLevelSet's test, in double).
  float width = static_cast<float>(half_width_voxels * box.h);
  if (double(width) / box.h < half_width_voxels) width = std::nextafter(width, std::numeric_limits<float>::max());

  // Sampling and the leaves, on the sampler's threads: each evaluated block becomes one
  // finished leaf of the band, or an inside tile, or nothing.
  struct Found {
    std::vector<std::unique_ptr<Leaf>> leaves;
    std::vector<openvdb::CoordBBox> inside;
  };
  tbb::enumerable_thread_specific<Found> found;
  const BandLeafBuilder builder{{box.nx, box.ny, box.nz}, width, static_cast<float>(box.h),
                                redistance == Redistance::Eikonal};
  const double total_points = double(box.nx) * box.ny * box.nz;
  std::atomic<long long> done_points{0};
  LevelSetStats local;
  local.sample = sample_box(tape, box, [&](const BoxBlock& b) {
    if (progress) {
      const long long done = done_points += static_cast<long long>(b.ni) * b.nj * b.nk;
      progress(sample_share(redistance) * double(done) / total_points);
    }
    if (b.kind == BoxBlockKind::Empty) return;  // the background is outside
    const openvdb::CoordBBox bb(openvdb::Coord(b.i0, b.j0, b.k0),
                                openvdb::Coord(b.i0 + b.ni - 1, b.j0 + b.nj - 1, b.k0 + b.nk - 1));
    Found& mine = found.local();
    if (b.kind == BoxBlockKind::Full) {
      mine.inside.push_back(bb);
      return;
    }
    BandLeafBuilder::Built leaf = builder.build(b);
    if (leaf.leaf) mine.leaves.push_back(std::move(leaf.leaf));
    else if (leaf.all_inside) mine.inside.push_back(bb);
  });
  local.fill_ms = ms_since(t0);
  auto check_cancel = [&] {
    if (box.cancel && box.cancel->load(std::memory_order_relaxed)) throw Cancelled();
  };
  check_cancel();

  // One tree: the leaves, then inside tiles on the culled full blocks (they never overlap a
  // leaf; everything else keeps the outside background), so every sign is known where it is
  // (no flood fill guessing across culled regions) and an object that crosses the box's
  // faces is closed there.
  auto t1 = Clock::now();
  openvdb::FloatGrid::Ptr surface = openvdb::FloatGrid::create(width);
  surface->setTransform(box_transform(box));  // before fast sweeping, which measures in it
  openvdb::FloatTree& tree = surface->tree();
  for (Found& f : found)
    for (auto& leaf : f.leaves) {
      tree.addLeaf(leaf.release());
      ++local.band_leaves;
    }
  for (Found& f : found)
    for (const openvdb::CoordBBox& bb : f.inside) tree.fill(bb, -width, /*active=*/false);
  if (redistance == Redistance::Eikonal && tree.activeVoxelCount() > 0) {
    // The seeds next to the surface, then fast sweeping (the Eikonal equation) over the band.
    if (progress) progress(sample_share(redistance));
    surface = openvdb::tools::dilateSdf(*surface, static_cast<int>(std::ceil(half_width_voxels)),
                                        openvdb::tools::NN_FACE_EDGE_VERTEX, 1);
    check_cancel();
    to_band(*surface, width);
  } else {
    openvdb::tools::pruneLevelSet(tree);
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
