// The geometry phase: sampled blocks -> leaves of -F -> a redistanced narrow-band level set.
#include "level_set.h"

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

// The share of the progress bar the sampling phase takes (redistancing gets the rest).
constexpr double kSampleShare = 0.6;


void check_box(const BoxRequest& box) {
  if (!(box.h > 0) || !std::isfinite(box.h))
    throw std::invalid_argument("the voxel size must be a positive number (got " + std::to_string(box.h) + ")");
  if (box.nx < 1 || box.ny < 1 || box.nz < 1) throw std::invalid_argument("the box must have at least one point per axis");
  if (!std::isfinite(box.x0) || !std::isfinite(box.y0) || !std::isfinite(box.z0))
    throw std::invalid_argument("the box's corner must be finite");
}



using Leaf = openvdb::FloatTree::LeafNodeType;
constexpr int kLeafDim = int(Leaf::DIM);
constexpr int kPad = kLeafDim + 2;  // a block with its one-point apron

// One sampled block (with its apron) as one leaf of the band. -F on the padded block (points
// outside the grid, runtime errors and non-finite values count as outside, so no NaN gets in
// and the object is closed at the box's faces); then at every voxel |F| / |grad F| (central
// differences where both neighbours are in the grid, else one-sided), next to a sign change
// capped by the distance to the nearest crossing along an axis (the surface can only be
// closer; the cap keeps CSG creases right, where the gradient estimate fails), clamped to the
// half width. A first-order redistancing at O(1) per voxel, as createLevelSetSphere costs for
// its sphere. Active where nearer than `width`, else inactive +-width. With seeds_only, only
// the voxels next to a sign change get a distance (the seeds of fast sweeping).
struct BandLeafBuilder {
  int n[3];
  float outside;    // -F where it is unknown or outside the grid
  float width;      // the half width in model units (= outside)
  float h;
  bool seeds_only;

  struct Built {
    std::unique_ptr<Leaf> leaf;  // null when no voxel is in the band
    bool all_inside = false;     // no voxel in the band and every voxel inside
  };

  // The padded block in the leaf's order (x slowest, z fastest): voxel (x, y, z) of the leaf
  // at ((x+1)*kPad + y+1)*kPad + z+1.
  static constexpr int kSx = kPad * kPad, kSy = kPad, kSz = 1;

  Built build(const BoxBlock& b) const {
    alignas(64) float P[kPad * kPad * kPad];
    alignas(64) uint8_t in_grid[kPad * kPad * kPad];
    const int pi = b.ni + 2, pj = b.nj + 2, pk = b.nk + 2;
    bool all_in = b.ni == kLeafDim && b.nj == kLeafDim && b.nk == kLeafDim;
    for (int c = 0; c < pk; ++c) {
      const int k = b.k0 - 1 + c;
      for (int bj = 0; bj < pj; ++bj) {
        const int j = b.j0 - 1 + bj;
        const bool row_in = k >= 0 && k < n[2] && j >= 0 && j < n[1];
        const size_t src = (size_t(c) * pj + bj) * pi;
        for (int a = 0; a < pi; ++a) {
          const int i = b.i0 - 1 + a;
          const bool in = row_in && i >= 0 && i < n[0];
          const float f = b.f[src + a];
          const bool bad = b.error[src + a] || !std::isfinite(f);
          const int dst = a * kSx + bj * kSy + c;
          P[dst] = !in || bad ? outside : -std::clamp(f, -1e30f, 1e30f);
          in_grid[dst] = in;
          all_in &= in;
        }
      }
    }
    alignas(64) float D[Leaf::SIZE];
    uint64_t on[Leaf::SIZE / 64];
    long active = 0, inside = 0;
    if (all_in && !seeds_only) interior(P, D, on, active, inside);
    else general(b, P, in_grid, D, on, active, inside);
    Built out;
    if (active > 0 || (inside > 0 && inside < long(b.ni) * b.nj * b.nk)) {
      out.leaf = std::make_unique<Leaf>(openvdb::Coord(b.i0, b.j0, b.k0), width, false);
      std::copy(D, D + Leaf::SIZE, out.leaf->buffer().data());
      for (openvdb::Index w = 0; w < Leaf::SIZE / 64; ++w) out.leaf->getValueMask().getWord<uint64_t>(w) = on[w];
    } else {
      out.all_inside = inside > 0;
    }
    return out;
  }

  // A whole leaf whose apron is in the grid: no one-sided cases, a loop the compiler
  // vectorises along z.
  void interior(const float* P, float* D, uint64_t* on, long& active, long& inside) const {
    const float cap = width / h, inf = std::numeric_limits<float>::infinity();
    for (int x = 0; x < kLeafDim; ++x) {
      uint64_t word = 0;
      for (int y = 0; y < kLeafDim; ++y) {
        const float* c = P + (x + 1) * kSx + (y + 1) * kSy + 1;
        float* d_out = D + x * kLeafDim * kLeafDim + y * kLeafDim;
        uint8_t act[kLeafDim], ins[kLeafDim];
        for (int z = 0; z < kLeafDim; ++z) {
          const float v = c[z];
          const bool neg = v < 0;
          const float xm = c[z - kSx], xp = c[z + kSx], ym = c[z - kSy], yp = c[z + kSy], zm = c[z - kSz],
                      zp = c[z + kSz];
          const float gx = 0.5f * (xp - xm), gy = 0.5f * (yp - ym), gz = 0.5f * (zp - zm);
          const float g2 = gx * gx + gy * gy + gz * gz;
          float t = inf;
          t = (xm < 0) != neg ? std::min(t, v / (v - xm)) : t;
          t = (xp < 0) != neg ? std::min(t, v / (v - xp)) : t;
          t = (ym < 0) != neg ? std::min(t, v / (v - ym)) : t;
          t = (yp < 0) != neg ? std::min(t, v / (v - yp)) : t;
          t = (zm < 0) != neg ? std::min(t, v / (v - zm)) : t;
          t = (zp < 0) != neg ? std::min(t, v / (v - zp)) : t;
          float dist = g2 > 0 ? std::fabs(v) / std::sqrt(g2) : cap;
          dist = std::min(std::min(dist, t), cap) * h;
          const bool a = dist < width;
          const float m = a ? dist : width;
          d_out[z] = neg ? -m : m;
          act[z] = a;
          ins[z] = neg;
        }
        for (int z = 0; z < kLeafDim; ++z) {
          word |= uint64_t(act[z]) << (y * kLeafDim + z);
          active += act[z];
          inside += ins[z];
        }
      }
      on[x] = word;
    }
  }

  // Any block: clipped at the grid's far faces, an apron outside the grid (one-sided
  // differences there; the outside beyond closes the object), or seeds only.
  void general(const BoxBlock& b, const float* P, const uint8_t* in_grid, float* D, uint64_t* on, long& active,
               long& inside) const {
    const float cap = width / h;
    const int stride[3] = {kSx, kSy, kSz};
    std::fill(D, D + Leaf::SIZE, width);  // voxels beyond the grid: outside
    std::fill(on, on + Leaf::SIZE / 64, uint64_t(0));
    for (int x = 0; x < b.ni; ++x)
      for (int y = 0; y < b.nj; ++y)
        for (int z = 0; z < b.nk; ++z) {
          const int q = (x + 1) * kSx + (y + 1) * kSy + (z + 1) * kSz;
          const float v = P[q];
          const bool neg = v < 0;
          inside += neg;
          float g2 = 0, t = std::numeric_limits<float>::infinity();
          for (int s : stride) {
            const float vm = P[q - s], vp = P[q + s];
            const bool rm = in_grid[q - s], rp = in_grid[q + s];
            if ((vm < 0) != neg) t = std::min(t, v / (v - vm));
            if ((vp < 0) != neg) t = std::min(t, v / (v - vp));
            const float g = rm && rp ? 0.5f * (vp - vm) : rp ? vp - v : rm ? v - vm : 0.0f;
            g2 += g * g;
          }
          float dist = cap;
          if (!seeds_only || std::isfinite(t)) {
            dist = g2 > 0 ? std::fabs(v) / std::sqrt(g2) : cap;
            dist = std::min({dist, t, cap});
          }
          dist *= h;
          const int pos = x * kLeafDim * kLeafDim + y * kLeafDim + z;
          if (dist < width) {
            D[pos] = neg ? -dist : dist;
            on[x] |= uint64_t(1) << (pos & 63);
            ++active;
          } else {
            D[pos] = neg ? -width : width;
          }
        }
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
  const float width = static_cast<float>(half_width_voxels * box.h);

  // Sampling and the leaves, on the sampler's threads: each evaluated block becomes one
  // finished leaf of the band, or an inside tile, or nothing.
  struct Found {
    std::vector<std::unique_ptr<Leaf>> leaves;
    std::vector<openvdb::CoordBBox> inside;
  };
  tbb::enumerable_thread_specific<Found> found;
  const BandLeafBuilder builder{{box.nx, box.ny, box.nz}, width, width, static_cast<float>(box.h),
                                redistance == Redistance::Eikonal};
  const double total_points = double(box.nx) * box.ny * box.nz;
  std::atomic<long long> done_points{0};
  LevelSetStats local;
  local.sample = sample_box(tape, box, [&](const BoxBlock& b) {
    if (progress)
      progress(kSampleShare * double(done_points += static_cast<long long>(b.ni) * b.nj * b.nk) / total_points);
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
    if (progress) progress(kSampleShare + 0.3 * (1 - kSampleShare));
    surface = openvdb::tools::dilateSdf(*surface, static_cast<int>(std::ceil(half_width_voxels)),
                                        openvdb::tools::NN_FACE_EDGE_VERTEX, 1);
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
