// The 3-D box sampler: an octree of power-of-two cubes of points over the grid, interval
// culling, tapes pruned per node, batch evaluation of 8x8x8 leaves, nodes on TBB threads.
#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hfx/batch.h"
#include "hfx/compile.h"
#include "hfx/eval.h"
#include "hfx/interval.h"
#include "hfx/sampler.h"
#include "leaf_kernels.h"
#include "tiles.h"

namespace hfx {
namespace {

constexpr int kParallelNode = 32;  // nodes this large hand their children to other threads

// out[q * D + m] = src[m][q]: the attribute columns interleaved per point (BoxBlock::s). With
// D known the compiler turns the loop into shuffles; it was a third of a textured bake.
template <int D>
void interleave_fixed(float* out, const std::vector<std::vector<float>>& src, size_t n) {
  const float* col[D];
  for (int m = 0; m < D; ++m) col[m] = src[m].data();
  for (size_t q = 0; q < n; ++q)
    for (int m = 0; m < D; ++m) out[q * D + m] = col[m][q];
}

void interleave(float* out, const std::vector<std::vector<float>>& src, int dim, size_t n) {
  switch (dim) {
    case 1: interleave_fixed<1>(out, src, n); return;
    case 2: interleave_fixed<2>(out, src, n); return;
    case 3: interleave_fixed<3>(out, src, n); return;
    case 4: interleave_fixed<4>(out, src, n); return;
    default:
      for (int m = 0; m < dim; ++m) {
        const float* c = src[m].data();
        for (size_t q = 0; q < n; ++q) out[q * dim + m] = c[q];
      }
  }
}

struct Worker {
  explicit Worker(const std::shared_ptr<const Tape>& tape) : interval(tape), batch(tape) {}
  IntervalEvaluator interval;
  BatchEvaluator<float> batch;
  std::vector<std::vector<float>> x, s_in, s;
  std::vector<float> f, s_out;
  std::vector<const float*> xs, sip;  // leaf() scratch: pointers into x and s_in
  std::vector<float*> sp;
  std::vector<Interval> box, s_box;   // node() scratch, unused once a node recurses
  std::vector<int32_t> err;
  std::vector<uint8_t> error;
  // fill_coordinates(): the leaf shape the axis arrays hold; per axis two arrays, the first
  // index along the axis each holds (INT_MIN: none) and the one used last.
  int shape[3] = {0, 0, 0};
  std::vector<float> axis_values[3][2];
  int axis_first[3][2] = {};
  int axis_recent[3] = {};
  bool error_dirty = false;  // error[] holds a 1 somewhere (else it is all zero)
  long blocks = 0, culled = 0, leaves = 0, tape_total = 0, inside = 0, errors = 0;
  long long first_error = LLONG_MAX;  // lowest linear index (k, j, i order) of an error point
};

struct Job {
  tbb::enumerable_thread_specific<Worker>& workers;
  const std::shared_ptr<const Tape>& tape;
  const BoxRequest& req;
  const BoxCallback& callback;
  int n[3];
  int margin, apron;
  sample::LeafKernels kernels;

  double fixed(int c) const { return sample::value_or_zero(req.at, c); }
  double s0(int m) const { return sample::value_or_zero(req.s_in, m); }
  double coord(int axis, int i) const { return (axis == 0 ? req.x0 : axis == 1 ? req.y0 : req.z0) + i * req.h; }

  // The node of `size` points per side at lo, clipped to the grid.
  void node(Worker& w, const std::shared_ptr<const Tape>& t, const int lo[3], int size) const {
    const Tape& root = *tape;
    int hi[3];
    for (int a = 0; a < 3; ++a) hi[a] = std::min(lo[a] + size, n[a]);
    for (int a = 0; a < 3; ++a)
      if (hi[a] <= req.region_lo[a] || lo[a] >= req.region_hi[a]) return;  // outside the region asked for
    w.box.resize(root.x_dim);
    for (int c = 0; c < root.x_dim; ++c) w.box[c] = {fixed(c), fixed(c)};
    for (int a = 0; a < 3; ++a) w.box[req.axis[a]] = {coord(a, lo[a] - margin), coord(a, hi[a] - 1 + margin)};
    w.s_box.resize(root.s_dim);
    for (int m = 0; m < root.s_dim; ++m) w.s_box[m] = {s0(m), s0(m)};
    if (req.cancel && req.cancel->load(std::memory_order_relaxed)) throw Cancelled();
    w.interval.retarget(t);
    bool may_fail = false;
    Interval F = w.interval.eval(w.box.data(), w.s_box.data(), &may_fail);
    ++w.blocks;
    bool empty = !may_fail && F.hi < -req.band;
    bool full = !may_fail && F.lo > req.band && !(req.attributes && root.s_dim > 0);
    if (empty || full) {
      ++w.culled;
      BoxBlock b;
      b.i0 = lo[0], b.j0 = lo[1], b.k0 = lo[2];
      b.ni = hi[0] - lo[0], b.nj = hi[1] - lo[1], b.nk = hi[2] - lo[2];
      b.kind = empty ? BoxBlockKind::Empty : BoxBlockKind::Full;
      b.value = static_cast<float>(empty ? std::max(F.hi, -1e30) : std::min(F.lo, 1e30));
      b.s_dim = root.s_dim;
      if (full) w.inside += long(b.ni) * b.nj * b.nk;
      callback(b);
      return;
    }
    std::shared_ptr<const Tape> pruned = w.interval.prune();
    if (size <= kBoxLeaf) {
      leaf(w, *pruned, lo, hi);
      return;
    }
    // Eight children (those inside the grid). `w` is not used after this point, so a thread
    // that runs another node while it waits in parallel_for may reuse it.
    const int half = size / 2;
    int children[8][3], count = 0;
    for (int c = 0; c < 8; ++c) {
      int q[3] = {lo[0] + (c & 1) * half, lo[1] + ((c >> 1) & 1) * half, lo[2] + ((c >> 2) & 1) * half};
      if (q[0] < n[0] && q[1] < n[1] && q[2] < n[2]) {
        std::copy(q, q + 3, children[count]);
        ++count;
      }
    }
    if (size >= kParallelNode) {
      tbb::parallel_for(0, count, [&](int c) { node(workers.local(), pruned, children[c], half); });
    } else {
      for (int c = 0; c < count; ++c) node(w, pruned, children[c], half);  // this thread's worker
    }
  }

  // The grid coordinates of a leaf of pi x pj x pk points (apron included) from lo - apron:
  // x_i repeats one row, x_j is constant along rows, x_k constant over planes. Each axis
  // keeps its arrays for the last two positions along it (the children of a node take two
  // positions on every axis), so most leaves only point the batch at arrays already filled.
  void fill_coordinates(Worker& w, const int lo[3], int pi, int pj, int pk) const {
    const int ap = apron;
    const size_t np = size_t(pi) * pj * pk;
    const bool same_shape = w.shape[0] == pi && w.shape[1] == pj && w.shape[2] == pk;
    if (!same_shape) {
      w.shape[0] = pi, w.shape[1] = pj, w.shape[2] = pk;
      for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 2; ++k) w.axis_first[a][k] = INT_MIN, w.axis_values[a][k].resize(np);
    }
    // Two axes on one coordinate would overwrite each other's values: then every leaf
    // writes all three into that coordinate's array, in order (the last axis wins, as it
    // did point by point).
    const bool distinct = req.axis[0] != req.axis[1] && req.axis[0] != req.axis[2] && req.axis[1] != req.axis[2];
    for (int a = 0; a < 3; ++a) {
      const int first = lo[a] - ap;
      float* x;
      if (distinct) {
        int k = w.axis_first[a][0] == first ? 0 : w.axis_first[a][1] == first ? 1 : -1;
        if (k >= 0) {
          w.axis_recent[a] = k;
          w.xs[req.axis[a]] = w.axis_values[a][k].data();
          continue;
        }
        k = 1 - w.axis_recent[a];  // the one used less recently
        w.axis_first[a][k] = first, w.axis_recent[a] = k;
        x = w.axis_values[a][k].data();
        w.xs[req.axis[a]] = x;
      } else {
        x = w.x[req.axis[a]].data();
      }
      const int side = a == 0 ? pi : a == 1 ? pj : pk;
      constexpr int kMaxSide = kBoxLeaf + 2 * kMaxApron;
      float c[kMaxSide];
      for (int q = 0; q < side; ++q) c[q] = static_cast<float>(coord(a, first + q));
      kernels.fill_axis(x, c, a, pi, pj, pk);
    }
  }

  void leaf(Worker& w, const Tape& t, const int lo[3], const int hi[3]) const {
    const Tape& root = *tape;
    const int ap = apron;
    const int ni = hi[0] - lo[0], nj = hi[1] - lo[1], nk = hi[2] - lo[2];
    const int pi = ni + 2 * ap, pj = nj + 2 * ap, pk = nk + 2 * ap;  // with the apron
    const size_t np = size_t(pi) * pj * pk;
    // Fixed coordinates never change, so their arrays are refilled only when the size does.
    if (w.x.size() != size_t(root.x_dim) || w.x[0].size() != np) {
      w.x.resize(root.x_dim);
      for (int c = 0; c < root.x_dim; ++c) w.x[c].assign(np, static_cast<float>(fixed(c)));
      w.xs.clear();
      for (auto& c : w.x) w.xs.push_back(c.data());
      w.shape[0] = 0;  // the axes' arrays are refilled
    }
    fill_coordinates(w, lo, pi, pj, pk);
    w.sip.clear();
    if (!req.s_in.empty()) {
      w.s_in.resize(root.s_dim);
      for (int m = 0; m < root.s_dim; ++m) {
        w.s_in[m].assign(np, static_cast<float>(s0(m)));
        w.sip.push_back(w.s_in[m].data());
      }
    }
    const bool want_s = req.attributes && root.s_dim > 0;
    w.s.resize(root.s_dim);
    w.sp.clear();
    for (auto& c : w.s) {
      c.resize(np);
      w.sp.push_back(c.data());
    }
    w.f.resize(np);
    w.err.resize(np);
    w.error.resize(np);
    w.batch.eval_pruned(t, np, w.xs.data(), w.sip.empty() ? nullptr : w.sip.data(), w.f.data(),
                        w.sp.empty() ? nullptr : w.sp.data(),
                        w.err.data());
    ++w.leaves;
    w.tape_total += static_cast<long>(t.size());
    // Errors are rare: one pass asks whether there is any and counts F > 0; only with
    // errors are they counted again.
    const int32_t* err = w.err.data();
    float* f = w.f.data();
    int positive = 0;
    const int32_t all = kernels.scan(err, f, np, &positive);
    const bool any_error = all != kBatchOk;
    uint8_t* error = w.error.data();  // local pointers: uint8_t stores may alias the vectors
    if (any_error) {
      for (size_t q = 0; q < np; ++q) error[q] = static_cast<uint8_t>(err[q] != kBatchOk);
      w.error_dirty = true;
    } else if (w.error_dirty) {
      std::fill(w.error.begin(), w.error.end(), uint8_t(0));
      w.error_dirty = false;
    }
    long inside = 0;
    if (ap == 0) {
      int count = positive;
      if (any_error) {
        count = 0;
        for (size_t q = 0; q < np; ++q) count += (error[q] ^ 1) & (f[q] > 0);
      }
      inside = count;
    } else {
      if (any_error)
        for (size_t q = 0; q < np; ++q)
          if (error[q]) f[q] = 0;  // the apron's errors are not counted below
      for (int c = ap; c < nk + ap; ++c)
        for (int b = ap; b < nj + ap; ++b) {
          const size_t row = (size_t(c) * pj + b) * pi;
          int count = 0;
          for (int a = ap; a < ni + ap; ++a) count += (error[row + a] ^ 1) & (f[row + a] > 0);
          inside += count;
        }
    }
    w.inside += inside;
    if (any_error) {
      for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j) {
          size_t p = (size_t(k - lo[2] + ap) * pj + (j - lo[1] + ap)) * pi + ap;
          for (int i = lo[0]; i < hi[0]; ++i, ++p)
            if (w.error[p]) {
              ++w.errors;
              w.first_error = std::min(w.first_error, (static_cast<long long>(k) * n[1] + j) * n[0] + i);
              w.f[p] = 0;
            }
        }
    }
    if (want_s) {
      w.s_out.resize(np * root.s_dim);
      interleave(w.s_out.data(), w.s, root.s_dim, np);
    }
    BoxBlock b;
    b.i0 = lo[0], b.j0 = lo[1], b.k0 = lo[2];
    b.ni = ni, b.nj = nj, b.nk = nk;
    b.apron = ap;
    b.f = w.f.data();
    b.s = want_s ? w.s_out.data() : nullptr;
    b.error = w.error.data();
    b.s_dim = root.s_dim;
    callback(b);
  }
};

}  // namespace

BoxRequest BoxRequest::cube(double lo, double hi, int n) {
  BoxRequest r;
  r.nx = r.ny = r.nz = std::max(n, 1);
  r.x0 = r.y0 = r.z0 = lo;
  r.h = n > 1 ? (hi - lo) / (n - 1) : 0;
  return r;
}

BoxResult sample_box(const std::shared_ptr<const Tape>& model_tape, const BoxRequest& req, const BoxCallback& callback) {
  // Without attributes only F is wanted: the code that computes only s[] is dropped.
  const std::shared_ptr<const Tape> tape = req.attributes ? model_tape : geometry_tape(model_tape);
  BoxResult out;
  auto t0 = std::chrono::steady_clock::now();
  // The sampler's own arena: a host's other threads are not limited by `threads`.
  tbb::task_arena arena(req.threads > 0 ? req.threads : tbb::task_arena::automatic);
  tbb::enumerable_thread_specific<Worker> workers([&] { return Worker(tape); });
  if (req.apron < 0 || req.apron > kMaxApron || req.margin < req.apron)
    throw std::invalid_argument("sample_box: the apron must be 0.." + std::to_string(kMaxApron) +
                                " and at most the margin");
  if (!(req.band >= 0) || !std::isfinite(req.band))
    throw std::invalid_argument("sample_box: the band must be a finite number >= 0");
  Job job{workers, tape, req, callback, {std::max(req.nx, 1), std::max(req.ny, 1), std::max(req.nz, 1)},
          req.margin, req.apron, sample::leaf_kernels()};
  // One root cube (a power of two times the leaf size): leaves then align with multiples of
  // kBoxLeaf, and every node inherits its parent's pruning.
  int size = kBoxLeaf;
  while (size < job.n[0] || size < job.n[1] || size < job.n[2]) size *= 2;
  const int origin[3] = {0, 0, 0};
  arena.execute([&] { job.node(workers.local(), tape, origin, size); });
  long tape_total = 0;
  long long first = LLONG_MAX;
  for (Worker& w : workers) {
    out.stats.blocks += w.blocks;
    out.stats.culled += w.culled;
    out.stats.leaves += w.leaves;
    out.stats.inside += w.inside;
    out.stats.errors += w.errors;
    tape_total += w.tape_total;
    first = std::min(first, w.first_error);
  }
  out.stats.tape_mean = out.stats.leaves ? double(tape_total) / out.stats.leaves : 0;
  out.stats.eval_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (first != LLONG_MAX) {
    // The reference evaluator gives the first error point's message.
    const int idx[3] = {static_cast<int>(first % job.n[0]), static_cast<int>(first / job.n[0] % job.n[1]),
                        static_cast<int>(first / (static_cast<long long>(job.n[0]) * job.n[1]))};
    std::vector<double> x(tape->x_dim);
    for (int c = 0; c < tape->x_dim; ++c) x[c] = job.fixed(c);
    for (int a = 0; a < 3; ++a) x[req.axis[a]] = job.coord(a, idx[a]);
    sample::describe_error(tape, x, req.s_in, &out.first_error, &out.first_error_loc);
  }
  return out;
}

BoxGrid sample_box_dense(const std::shared_ptr<const Tape>& tape, const BoxRequest& request) {
  BoxRequest req = request;
  req.apron = 0;  // the copy below reads the blocks' own points
  BoxGrid g;
  g.nx = std::max(req.nx, 1);
  g.ny = std::max(req.ny, 1);
  g.nz = std::max(req.nz, 1);
  g.s_dim = tape->s_dim;
  const size_t points = size_t(g.nx) * g.ny * g.nz;
  g.f.assign(points, 0.0f);
  g.s.assign(points * g.s_dim, 0.0f);
  g.error.assign(points, 0);
  // Blocks never overlap, so threads write disjoint parts of the arrays.
  BoxResult r = sample_box(tape, req, [&](const BoxBlock& b) {
    size_t p = 0;
    for (int k = b.k0; k < b.k0 + b.nk; ++k)
      for (int j = b.j0; j < b.j0 + b.nj; ++j) {
        const size_t row = (size_t(k) * g.ny + j) * g.nx;
        if (b.kind != BoxBlockKind::Evaluated) {
          std::fill(&g.f[row + b.i0], &g.f[row + b.i0 + b.ni], b.value);
          continue;
        }
        for (int i = b.i0; i < b.i0 + b.ni; ++i, ++p) {
          g.f[row + i] = b.f[p];
          g.error[row + i] = b.error[p];
          if (b.s)
            for (int m = 0; m < g.s_dim; ++m) g.s[(row + i) * g.s_dim + m] = b.s[p * g.s_dim + m];
        }
      }
  });
  g.first_error = std::move(r.first_error);
  g.first_error_loc = r.first_error_loc;
  g.stats = r.stats;
  return g;
}

}  // namespace hfx
