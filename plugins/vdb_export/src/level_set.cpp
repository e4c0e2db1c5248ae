// The geometry phase: sampled blocks -> leaves of -F -> a redistanced narrow-band level set.
#include "level_set.h"

#include <openvdb/tools/ChangeBackground.h>
#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tree/LeafManager.h>
#include <tbb/blocked_range.h>
#include <tbb/concurrent_vector.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "hfx/batch.h"
#include "hfx/interval.h"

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

// The culled leaves that border a sign change. Their voxels hold one tile value (+-band),
// not -F, and redistancing would place the surface wrongly (up to a voxel) on any edge from
// such a voxel to one of the other sign. Two cases: a culled leaf beside an evaluated leaf
// whose face has a voxel of the other sign, and full blocks beside empty ones.
std::vector<openvdb::Coord> border_leaves(const openvdb::FloatTree& tree,
                                          const std::vector<openvdb::CoordBBox>& full_blocks,
                                          const int n[3]) {
  std::vector<openvdb::Coord> out;
  auto in_grid = [&](const openvdb::Coord& o) {
    return o.x() >= 0 && o.y() >= 0 && o.z() >= 0 && o.x() < n[0] && o.y() < n[1] && o.z() < n[2];
  };
  for (auto it = tree.cbeginLeaf(); it; ++it) {
    const Leaf& leaf = *it;
    for (int a = 0; a < 3; ++a)
      for (int dir : {-1, 1}) {
        openvdb::Coord o = leaf.origin();
        o[a] += dir * kLeafDim;
        if (!in_grid(o) || tree.probeConstLeaf(o)) continue;
        const bool tile_inside = tree.getValue(o) < 0;
        bool change = false;
        openvdb::Coord c;
        c[a] = dir < 0 ? 0 : kLeafDim - 1;
        const int b = (a + 1) % 3, d = (a + 2) % 3;
        for (c[b] = 0; c[b] < kLeafDim && !change; ++c[b])
          for (c[d] = 0; c[d] < kLeafDim && !change; ++c[d])
            change = leaf.isValueOn(Leaf::coordToOffset(c)) && (leaf.getValue(Leaf::coordToOffset(c)) < 0) != tile_inside;
        if (change) out.push_back(o);
      }
  }
  for (const openvdb::CoordBBox& bb : full_blocks)
    for (int a = 0; a < 3; ++a)
      for (int dir : {-1, 1}) {
        // The leaves just outside this face of the block, and the block's own leaves along it.
        const int b = (a + 1) % 3, d = (a + 2) % 3;
        const int inner = dir < 0 ? bb.min()[a] : (bb.max()[a] & ~(kLeafDim - 1));
        const int outer = inner + dir * kLeafDim;
        for (int u = bb.min()[b]; u <= bb.max()[b]; u += kLeafDim)
          for (int v = bb.min()[d]; v <= bb.max()[d]; v += kLeafDim) {
            openvdb::Coord o;
            o[a] = outer, o[b] = u, o[d] = v;
            if (!in_grid(o) || tree.probeConstLeaf(o) || tree.getValue(o) < 0) continue;
            openvdb::Coord i = o;
            i[a] = inner;
            out.push_back(o);
            out.push_back(i);
          }
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Evaluates F at every grid point of the given leaves (as the sampler does: float batches,
// the tape pruned for the leaf) and stores -F there as active voxels.
void evaluate_leaves(const std::shared_ptr<const Tape>& tape, const BoxRequest& box, const int n[3],
                     const std::vector<openvdb::Coord>& origins, openvdb::FloatTree& tree, float outside) {
  const size_t kPoints = size_t(kLeafDim) * kLeafDim * kLeafDim;
  std::vector<float> values(origins.size() * kPoints, outside);
  std::vector<uint8_t> valid(origins.size() * kPoints, 0);
  struct Worker {
    explicit Worker(const std::shared_ptr<const Tape>& t) : interval(t), batch(t) {}
    IntervalEvaluator interval;
    BatchEvaluator<float> batch;
    std::vector<std::vector<float>> x;
    std::vector<const float*> xs;
    std::vector<Interval> ibox, is_in;
    std::vector<std::vector<float>> s;
    std::vector<float*> sp;
    std::vector<std::vector<float>> s_in;
    std::vector<const float*> sip;
    std::vector<float> f;
    std::vector<int32_t> err;
    std::vector<int> local;  // leaf offset of each evaluated point
  };
  auto value_or_zero = [](const std::vector<double>& v, int i) { return i < int(v.size()) ? v[i] : 0.0; };
  tbb::enumerable_thread_specific<Worker> workers([&] { return Worker(tape); });
  const Tape& root = *tape;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, origins.size()), [&](const tbb::blocked_range<size_t>& r) {
    Worker& w = workers.local();
    for (size_t li = r.begin(); li != r.end(); ++li) {
      const openvdb::Coord o = origins[li];
      int hi[3];
      for (int a = 0; a < 3; ++a) hi[a] = std::min(o[a] + kLeafDim, n[a]);
      auto coord = [&](int a, int i) { return (a == 0 ? box.x0 : a == 1 ? box.y0 : box.z0) + i * box.h; };
      w.ibox.resize(root.x_dim);
      for (int c = 0; c < root.x_dim; ++c) w.ibox[c] = {value_or_zero(box.at, c), value_or_zero(box.at, c)};
      for (int a = 0; a < 3; ++a) w.ibox[box.axis[a]] = {coord(a, o[a]), coord(a, hi[a] - 1)};
      w.is_in.resize(root.s_dim);
      for (int m = 0; m < root.s_dim; ++m) w.is_in[m] = {value_or_zero(box.s_in, m), value_or_zero(box.s_in, m)};
      w.interval.retarget(tape);
      bool may_fail = false;
      w.interval.eval(w.ibox.data(), w.is_in.data(), &may_fail);
      std::shared_ptr<const Tape> pruned = w.interval.prune();
      w.local.clear();
      w.x.assign(root.x_dim, {});
      for (int c = 0; c < root.x_dim; ++c) w.x[c].clear();
      for (int k = o[2]; k < hi[2]; ++k)
        for (int j = o[1]; j < hi[1]; ++j)
          for (int i = o[0]; i < hi[0]; ++i) {
            const int idx[3] = {i, j, k};
            for (int c = 0; c < root.x_dim; ++c) w.x[c].push_back(static_cast<float>(value_or_zero(box.at, c)));
            for (int a = 0; a < 3; ++a) w.x[box.axis[a]].back() = static_cast<float>(coord(a, idx[a]));
            w.local.push_back(int(Leaf::coordToOffset(openvdb::Coord(i - o[0], j - o[1], k - o[2]))));
          }
      const size_t np = w.local.size();
      w.xs.clear();
      for (auto& c : w.x) w.xs.push_back(c.data());
      w.s.assign(root.s_dim, std::vector<float>(np));
      w.sp.clear();
      for (auto& c : w.s) w.sp.push_back(c.data());
      w.sip.clear();
      if (!box.s_in.empty()) {
        w.s_in.assign(root.s_dim, {});
        for (int m = 0; m < root.s_dim; ++m) {
          w.s_in[m].assign(np, static_cast<float>(value_or_zero(box.s_in, m)));
          w.sip.push_back(w.s_in[m].data());
        }
      }
      w.f.resize(np);
      w.err.resize(np);
      w.batch.eval_pruned(*pruned, np, w.xs.data(), w.sip.empty() ? nullptr : w.sip.data(), w.f.data(),
                          w.sp.empty() ? nullptr : w.sp.data(), w.err.data());
      for (size_t q = 0; q < np; ++q) {
        const float f = w.f[q];
        const bool bad = w.err[q] != kBatchOk || !std::isfinite(f);
        values[li * kPoints + w.local[q]] = bad ? outside : -std::clamp(f, -1e30f, 1e30f);
        valid[li * kPoints + w.local[q]] = 1;
      }
    }
  });
  for (size_t li = 0; li < origins.size(); ++li) {
    Leaf* leaf = tree.touchLeaf(origins[li]);
    for (size_t q = 0; q < kPoints; ++q)
      if (valid[li * kPoints + q]) leaf->setValueOn(openvdb::Index(q), values[li * kPoints + q]);
  }
}


// Signed distances from -F: |F| / |grad F| at every evaluated voxel (central differences
// where both neighbours were evaluated, else one-sided), and at voxels next to a sign change
// capped by the distance to the nearest crossing along an axis (the surface can only be
// closer; the cap keeps CSG creases right, where the gradient estimate fails). Clamped to
// +-width and written to buffer 1 of `leaves`. A first-order redistancing at O(1) per voxel,
// as createLevelSetSphere costs for its sphere.
// With seeds_only, only the voxels next to a sign change get a distance (the seeds of fast
// sweeping); the others keep +-width.
void estimate_distances(const openvdb::FloatGrid& grid, openvdb::tree::LeafManager<openvdb::FloatTree>& leaves,
                        float width, bool faces_only = false, bool seeds_only = false) {
  const float h = static_cast<float>(grid.voxelSize()[0]);
  constexpr openvdb::Index kStride[3] = {kLeafDim * kLeafDim, kLeafDim, 1};  // offset of +1 along x, y, z
  constexpr int kShift[3] = {2 * Leaf::LOG2DIM, Leaf::LOG2DIM, 0};
  leaves.foreach([&](Leaf& leaf, size_t li) {
    auto acc = grid.getConstUnsafeAccessor();
    float* out = leaves.getBuffer(li, 1).data();
    const float* in = leaf.buffer().data();
    const Leaf::NodeMaskType& on = leaf.getValueMask();
    for (openvdb::Index pos = 0; pos < Leaf::SIZE; ++pos) {
      const float v = in[pos];
      const bool inside = v < 0;
      out[pos] = inside ? -width : width;
      if (!on.isOn(pos)) continue;
      int local[3];
      bool face = false;
      for (int a = 0; a < 3; ++a) {
        local[a] = int(pos >> kShift[a]) & (kLeafDim - 1);
        face |= local[a] == 0 || local[a] == kLeafDim - 1;
      }
      if (faces_only && !face) continue;
      float g2 = 0, t_min = std::numeric_limits<float>::infinity();
      for (int a = 0; a < 3; ++a) {
        // Neighbours inside the leaf straight from its buffer; across its faces through the tree.
        float vm, vp;
        bool real_m, real_p;
        if (local[a] > 0) {
          vm = in[pos - kStride[a]];
          real_m = on.isOn(pos - kStride[a]);
        } else {
          openvdb::Coord m = leaf.offsetToGlobalCoord(pos);
          m[a] -= 1;
          real_m = acc.probeValue(m, vm);
        }
        if (local[a] < kLeafDim - 1) {
          vp = in[pos + kStride[a]];
          real_p = on.isOn(pos + kStride[a]);
        } else {
          openvdb::Coord p = leaf.offsetToGlobalCoord(pos);
          p[a] += 1;
          real_p = acc.probeValue(p, vp);
        }
        if ((vm < 0) != inside) t_min = std::min(t_min, v / (v - vm));
        if ((vp < 0) != inside) t_min = std::min(t_min, v / (v - vp));
        const float g = real_m && real_p ? 0.5f * (vp - vm) : real_p ? vp - v : real_m ? v - vm : 0.0f;
        g2 += g * g;
      }
      if (seeds_only && !std::isfinite(t_min)) continue;
      float d = g2 > 0 ? std::fabs(v) / std::sqrt(g2) : width / h;
      d = std::min({d, t_min, width / h}) * h;
      out[pos] = inside ? -d : d;
    }
  });
}

// The culled leaves the band reaches into: beside a leaf whose face has a voxel nearer the
// surface than `width` (buffer 1 of `leaves`).
std::vector<openvdb::Coord> band_leaves(const openvdb::FloatTree& tree,
                                        openvdb::tree::LeafManager<openvdb::FloatTree>& leaves, float width,
                                        const int n[3]) {
  std::vector<std::vector<openvdb::Coord>> found(leaves.leafCount());
  leaves.foreach([&](Leaf& leaf, size_t li) {
    const float* d = leaves.getBuffer(li, 1).data();
    for (int a = 0; a < 3; ++a)
      for (int dir : {-1, 1}) {
        openvdb::Coord o = leaf.origin();
        o[a] += dir * kLeafDim;
        if (o.x() < 0 || o.y() < 0 || o.z() < 0 || o.x() >= n[0] || o.y() >= n[1] || o.z() >= n[2]) continue;
        if (tree.probeConstLeaf(o)) continue;
        bool near = false;
        openvdb::Coord c;
        c[a] = dir < 0 ? 0 : kLeafDim - 1;
        const int b = (a + 1) % 3, e = (a + 2) % 3;
        for (c[b] = 0; c[b] < kLeafDim && !near; ++c[b])
          for (c[e] = 0; c[e] < kLeafDim && !near; ++c[e]) near = std::fabs(d[Leaf::coordToOffset(c)]) < width;
        if (near) found[li].push_back(o);
      }
  });
  std::vector<openvdb::Coord> out;
  for (auto& f : found) out.insert(out.end(), f.begin(), f.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Replaces -F by the distances of buffer 1: active where nearer than `width`, else inactive
// with +-width; +-width become the background and the inactive values.
void to_band(openvdb::FloatGrid& grid, openvdb::tree::LeafManager<openvdb::FloatTree>& leaves, float width,
             bool swap = true) {
  if (swap) leaves.swapLeafBuffer(1);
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
  auto t0 = Clock::now();
  const float outside = static_cast<float>(half_width_voxels * box.h);

  LevelSetStats local;
  SampledMinusF sampled = sample_minus_f(tape, box, outside, [&](double done) {
    if (progress) progress(kSampleShare * done);
  });
  local.sample = std::move(sampled.sampled);
  openvdb::FloatGrid::Ptr raw = sampled.grid;
  const std::vector<openvdb::CoordBBox>& full_blocks = sampled.full_blocks;
  local.fill_ms = ms_since(t0);

  auto t1 = Clock::now();
  // Culled regions hold no leaves. Full ones get an inside value as inactive tiles (they never
  // overlap a leaf); empty ones and everything outside the box keep the outside background.
  // Every sign is then known where it is (no flood fill guessing across culled regions), and
  // an object that crosses the box's faces is closed there.
  for (const openvdb::CoordBBox& bb : full_blocks) raw->tree().fill(bb, -outside, /*active=*/false);
  const int n[3] = {box.nx, box.ny, box.nz};
  const std::vector<openvdb::Coord> border = border_leaves(raw->tree(), full_blocks, n);
  evaluate_leaves(tape, box, n, border, raw->tree(), outside);
  local.border_leaves = static_cast<long>(border.size());
  openvdb::FloatGrid::Ptr surface;
  if (raw->tree().activeVoxelCount() == 0) {
    surface = openvdb::FloatGrid::create(outside);  // no surface in the box
    surface->setTransform(box_transform(box));
  } else {
    if (redistance == Redistance::Eikonal) {
      // Seeds next to the surface, then fast sweeping (the Eikonal equation) over the band.
      if (progress) progress(kSampleShare);
      {
        openvdb::tree::LeafManager<openvdb::FloatTree> leaves(raw->tree(), 1);
        estimate_distances(*raw, leaves, outside, /*faces_only=*/false, /*seeds_only=*/true);
        to_band(*raw, leaves, outside);
      }
      if (progress) progress(kSampleShare + 0.3 * (1 - kSampleShare));
      surface = openvdb::tools::dilateSdf(*raw, static_cast<int>(std::ceil(half_width_voxels)),
                                          openvdb::tools::NN_FACE_EDGE_VERTEX, 1);
      openvdb::tree::LeafManager<openvdb::FloatTree> leaves(surface->tree());
      to_band(*surface, leaves, outside, /*swap=*/false);
    } else {
      // Distances from -F and its gradient; the culled leaves the band reaches into are
      // evaluated too, then the distances are estimated again over all leaves.
      if (progress) progress(kSampleShare);
      {
        openvdb::tree::LeafManager<openvdb::FloatTree> leaves(raw->tree(), 1);
        estimate_distances(*raw, leaves, outside, /*faces_only=*/true);
        const std::vector<openvdb::Coord> reach = band_leaves(raw->tree(), leaves, outside, n);
        evaluate_leaves(tape, box, n, reach, raw->tree(), outside);
        local.border_leaves += static_cast<long>(reach.size());
      }
      if (progress) progress(kSampleShare + 0.5 * (1 - kSampleShare));
      openvdb::tree::LeafManager<openvdb::FloatTree> leaves(raw->tree(), 1);
      estimate_distances(*raw, leaves, outside);
      to_band(*raw, leaves, outside);
      surface = raw;
    }
    surface->setTransform(box_transform(box));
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
