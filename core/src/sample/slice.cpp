#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>

#include "hfx/batch.h"
#include "hfx/eval.h"
#include "hfx/interval.h"
#include "hfx/sampler.h"
#include "leaf_kernels.h"
#include "tiles.h"

namespace hfx {
namespace {

constexpr int kLeafTile = 16;       // tiles this small are evaluated point by point
constexpr int kParallelTile = 64;  // tiles this large split across threads

struct Worker {
  explicit Worker(const std::shared_ptr<const Tape>& tape) : interval(tape) {}
  IntervalEvaluator interval;
  // Built at the first leaf, not with the worker: its register file (the whole tape's
  // constants broadcast into every lane) is most of a worker's start-up, and the root's
  // passes, which run on one thread before the work splits, do not need it.
  std::optional<BatchEvaluator<float>> batch;
  BatchEvaluator<float>& leaf_batch(const std::shared_ptr<const Tape>& tape) {
    if (!batch) batch.emplace(tape);
    return *batch;
  }
  std::vector<std::vector<float>> x, s, s_in;
  std::vector<const float*> xp, sip;  // leaf() scratch: pointers into x and s_in
  std::vector<float*> sp;
  std::vector<Interval> box, s_box;   // tile() scratch
  std::vector<Interval> box4;         // quarters() scratch: the four boxes
  std::vector<float> f;
  std::vector<int32_t> err;
  // leaf(): the tile origin and width the u and v arrays hold (-1: none; the height is
  // fixed by the array size, which resets them)
  int filled_u = -1, filled_w = 0, filled_v = -1, filled_vw = 0;
  long errors = 0;  // leaf points with an error (sample_slice looks for the first only then)
  long tiles = 0, culled = 0, leaves = 0, tape_total = 0, inside = 0;
};

struct Job {
  tbb::enumerable_thread_specific<Worker>& workers;
  const std::shared_ptr<const Tape>& tape;
  const SliceRequest& req;
  Slice& out;
  double du, dv;
  bool four_wide;  // the tape's quarters can be interval-evaluated four at a time
  sample::LeafKernels kernels;
  double u(int i) const { return req.u0 + (i + 0.5) * du; }
  double v(int j) const { return req.v1 - (j + 0.5) * dv; }

  // The box of the tile [i0, i1) x [j0, j1) into x[0 .. x_dim).
  void tile_box(Interval* x, int i0, int j0, int i1, int j1) const {
    for (int k = 0; k < tape->x_dim; ++k) {
      double a = sample::value_or_zero(req.at, k);
      x[k] = {a, a};
    }
    x[req.axis_u] = {u(i0), u(i1 - 1)};
    x[req.axis_v] = {v(j1 - 1), v(j0)};
  }
  void fill_s_box(Worker& w) const {
    w.s_box.resize(tape->s_dim);
    for (int k = 0; k < tape->s_dim; ++k) {
      double a = sample::value_or_zero(req.s_in, k);
      w.s_box[k] = {a, a};
    }
  }

  // Counts the tile and fills it when its range F decides it; true then.
  bool settle(Worker& w, Interval F, bool may_fail, int i0, int j0, int i1, int j1) const {
    ++w.tiles;
    bool empty = !may_fail && F.hi < 0;
    bool full = !may_fail && F.lo > 0 && !(req.attributes && tape->s_dim > 0);
    if (!empty && !full) return false;
    ++w.culled;
    float value = static_cast<float>(empty ? std::max(F.hi, -1e30) : std::min(F.lo, 1e30));
    for (int j = j0; j < j1; ++j) std::fill(&out.f[size_t(j) * out.width + i0], &out.f[size_t(j) * out.width + i1], value);
    if (full) w.inside += long(i1 - i0) * (j1 - j0);
    return true;
  }

  // Interval-evaluates one tile with its parent's tape `t`, then fills, samples or splits it.
  void tile(Worker& w, const std::shared_ptr<const Tape>& t, int i0, int j0, int i1, int j1) const {
    // Worker scratch: not used once the tile recurses.
    w.box.resize(tape->x_dim);
    tile_box(w.box.data(), i0, j0, i1, j1);
    fill_s_box(w);
    if (req.cancel && req.cancel->load(std::memory_order_relaxed)) throw Cancelled();
    w.interval.retarget(t);
    bool may_fail = false;
    Interval F = w.interval.eval(w.box.data(), w.s_box.data(), &may_fail);
    if (settle(w, F, may_fail, i0, j0, i1, j1)) return;
    descend(w, w.interval.prune(), i0, j0, i1, j1);
  }

  // A tile that intervals did not decide, with its pruned tape: a leaf, or four quarters.
  void descend(Worker& w, const std::shared_ptr<const Tape>& pruned, int i0, int j0, int i1, int j1) const {
    if (i1 - i0 <= kLeafTile && j1 - j0 <= kLeafTile) {
      leaf(w, *pruned, i0, j0, i1, j1);
      return;
    }
    // Quarter the tile (only along sides longer than a leaf). Large tiles hand their
    // quarters to other threads; `w` is not used after that point, so a thread that runs
    // another tile while it waits may reuse it.
    int im = i1 - i0 > kLeafTile ? (i0 + i1) / 2 : i1, jm = j1 - j0 > kLeafTile ? (j0 + j1) / 2 : j1;
    std::array<std::array<int, 4>, 4> quarters = {{{i0, j0, im, jm}, {im, j0, i1, jm}, {i0, jm, im, j1}, {im, jm, i1, j1}}};
    auto valid = [](const std::array<int, 4>& q) { return q[0] < q[2] && q[1] < q[3]; };
    const bool parallel = i1 - i0 >= kParallelTile || j1 - j0 >= kParallelTile;
    if (!four_wide) {
      auto run = [&](const std::array<int, 4>& q) {
        if (valid(q)) tile(workers.local(), pruned, q[0], q[1], q[2], q[3]);
      };
      if (parallel) tbb::parallel_for(0, 4, [&](int k) { run(quarters[k]); });
      else for (const auto& q : quarters) run(q);
      return;
    }
    // The four quarters in one interval pass over this tile's tape (an empty quarter, at
    // the edge of an odd-sized image, gets the first one's box and is skipped).
    const int xd = tape->x_dim;
    w.box4.resize(4 * size_t(xd));
    const Interval* boxes[4];
    for (int k = 0; k < 4; ++k) {
      const auto& q = valid(quarters[k]) ? quarters[k] : quarters[0];
      tile_box(&w.box4[size_t(k) * xd], q[0], q[1], q[2], q[3]);
      boxes[k] = &w.box4[size_t(k) * xd];
    }
    fill_s_box(w);
    w.interval.retarget(pruned);
    Interval F[4];
    bool may_fail[4];  // F may be NaN (these tapes raise no errors)
    w.interval.eval4(boxes, w.s_box.data(), F, may_fail);
    std::array<std::shared_ptr<const Tape>, 4> next;
    for (int k = 0; k < 4; ++k) {
      const auto& q = quarters[k];
      if (!valid(q) || settle(w, F[k], may_fail[k], q[0], q[1], q[2], q[3])) continue;
      next[k] = w.interval.prune4(k);
    }
    auto run = [&](int k) {
      const auto& q = quarters[k];
      if (next[k]) descend(workers.local(), next[k], q[0], q[1], q[2], q[3]);
    };
    if (parallel) tbb::parallel_for(0, 4, run);
    else for (int k = 0; k < 4; ++k) run(k);
  }

  void leaf(Worker& w, const Tape& t, int i0, int j0, int i1, int j1) const {
    const Tape& root = *tape;
    const int tw = i1 - i0;
    const size_t n = size_t(tw) * (j1 - j0);
    // Fixed coordinates never change: their arrays are refilled only when the size does.
    // The u row and the v values are rewritten only when the tile moved along that axis
    // (two of the four quarters of a tile share each).
    if (w.x.size() != size_t(root.x_dim) || w.x[0].size() != n) {
      w.x.resize(root.x_dim);
      for (int k = 0; k < root.x_dim; ++k) w.x[k].assign(n, static_cast<float>(sample::value_or_zero(req.at, k)));
      w.filled_u = w.filled_v = -1;
    }
    float* xu = w.x[req.axis_u].data();
    float* xv = w.x[req.axis_v].data();
    const bool distinct = req.axis_u != req.axis_v;  // else both are written, v last, as before
    if (!distinct || w.filled_u != i0 || w.filled_w != tw) {
      for (int i = 0; i < tw; ++i) xu[i] = static_cast<float>(u(i0 + i));
      for (int j = j0 + 1; j < j1; ++j) std::copy_n(xu, tw, xu + size_t(j - j0) * tw);
      w.filled_u = distinct ? i0 : -1, w.filled_w = tw;
      if (!distinct) w.filled_v = -1;
    }
    if (!distinct || w.filled_v != j0 || w.filled_vw != tw) {
      for (int j = j0; j < j1; ++j) std::fill_n(xv + size_t(j - j0) * tw, tw, static_cast<float>(v(j)));
      w.filled_v = distinct ? j0 : -1, w.filled_vw = tw;
    }
    w.xp.clear();
    for (auto& c : w.x) w.xp.push_back(c.data());
    w.sip.clear();
    if (!req.s_in.empty()) {
      w.s_in.resize(root.s_dim);
      for (int k = 0; k < root.s_dim; ++k) {
        w.s_in[k].assign(n, static_cast<float>(sample::value_or_zero(req.s_in, k)));
        w.sip.push_back(w.s_in[k].data());
      }
    }
    w.s.resize(root.s_dim);
    w.sp.clear();
    for (auto& c : w.s) {
      c.resize(n);
      w.sp.push_back(c.data());
    }
    w.f.resize(n);
    w.err.resize(n);
    w.leaf_batch(tape).eval_pruned(t, n, w.xp.data(), w.sip.empty() ? nullptr : w.sip.data(), w.f.data(), w.sp.data(),
                        w.err.data());
    ++w.leaves;
    w.tape_total += static_cast<long>(t.size());
    // Errors are rare: one scan asks whether the leaf has any and counts F > 0; without,
    // the rows are copied and out.error (zero from the start, every pixel is written once)
    // is left alone.
    int positive = 0;
    const bool any_error = kernels.scan(w.err.data(), w.f.data(), n, &positive) != kBatchOk;
    long inside = any_error ? 0 : positive;
    for (int j = j0; j < j1; ++j) {
      const size_t p0 = size_t(j - j0) * tw, q0 = size_t(j) * out.width + i0;
      const float* f = w.f.data() + p0;
      const int32_t* err = w.err.data() + p0;
      float* of = out.f.data() + q0;
      uint8_t* oe = out.error.data() + q0;
      if (!any_error) {
        std::copy_n(f, tw, of);
      } else {
        for (int i = 0; i < tw; ++i) {
          of[i] = f[i];
          oe[i] = err[i] != kBatchOk;
          inside += (err[i] == kBatchOk) & (f[i] > 0);
          w.errors += err[i] != kBatchOk;
        }
      }
      for (int k = 0; k < root.s_dim; ++k)
        for (int i = 0; i < tw; ++i) out.s[(q0 + i) * root.s_dim + k] = w.s[k][p0 + i];
    }
    w.inside += inside;
  }
};

}  // namespace

Slice sample_slice(const std::shared_ptr<const Tape>& tape, const SliceRequest& req) {
  Slice out;
  out.width = std::max(req.width, 1);
  out.height = std::max(req.height, 1);
  out.s_dim = tape->s_dim;
  const size_t pixels = size_t(out.width) * out.height;
  out.f.assign(pixels, 0.0f);
  out.s.assign(pixels * out.s_dim, 0.0f);
  out.error.assign(pixels, 0);
  auto t0 = std::chrono::steady_clock::now();
  // The sampler's own arena: a host's other threads are not limited by `threads`.
  tbb::task_arena arena(req.threads > 0 ? req.threads : tbb::task_arena::automatic);
  tbb::enumerable_thread_specific<Worker> workers([&] { return Worker(tape); });
  Job job{workers, tape, req, out, (req.u1 - req.u0) / out.width, (req.v1 - req.v0) / out.height,
          IntervalEvaluator::four_wide(*tape), sample::leaf_kernels()};
  // One root: the whole tape is evaluated once, and every quarter inherits its pruning.
  // The root's passes run on one thread before the work splits; a task spawned first lets
  // the other threads start (a fresh process creates them now) and build their evaluators
  // meanwhile, instead of after the split. Small images never split: no task.
  const bool splits = out.width >= kParallelTile || out.height >= kParallelTile;
  arena.execute([&] {
    tbb::task_group warm_up;
    if (splits && arena.max_concurrency() > 1) warm_up.run([&] { workers.local().leaf_batch(tape); });
    try {
      job.tile(workers.local(), tape, 0, 0, out.width, out.height);
    } catch (...) {
      warm_up.wait();
      throw;
    }
    warm_up.wait();
  });
  long tape_total = 0, errors = 0;
  for (Worker& w : workers) {
    errors += w.errors;
    out.stats.tiles += w.tiles;
    out.stats.culled += w.culled;
    out.stats.leaves += w.leaves;
    out.stats.inside += w.inside;
    tape_total += w.tape_total;
  }
  out.stats.tape_mean = out.stats.leaves ? double(tape_total) / out.stats.leaves : 0;
  out.stats.eval_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // Errors: count them and ask the reference evaluator for the first one's message (culled
  // tiles have none, so without errors at the leaves there is nothing to look for).
  for (size_t q = 0; errors > 0 && q < pixels; ++q) {
    if (!out.error[q]) continue;
    if (out.stats.errors++ == 0) {
      std::vector<double> x(tape->x_dim);
      for (int k = 0; k < tape->x_dim; ++k) x[k] = k < static_cast<int>(req.at.size()) ? req.at[k] : 0.0;
      x[req.axis_u] = job.u(static_cast<int>(q % out.width));
      x[req.axis_v] = job.v(static_cast<int>(q / out.width));
      sample::describe_error(tape, x, req.s_in, &out.first_error, &out.first_error_loc);
    }
  }
  return out;
}

}  // namespace hfx
