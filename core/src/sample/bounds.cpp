// find_bounds: six best-first searches, one per face of the box. The search for, say, the
// largest x keeps the octree cells that intervals cannot prove empty in a queue ordered by
// their largest x and always splits the first; so it only ever looks at the object's
// extreme front, never at its volume. A coarse pass over the search
// box finds a first box; a second pass inside that box makes it tight.
#include <tbb/task_arena.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <queue>

#include "hfx/bounds.h"
#include "hfx/compile.h"
#include "hfx/interval.h"
#include "hfx/progress.h"
#include "tiles.h"

namespace hfx {
namespace {

// A cell of the search, not proved empty, with the tape pruned for it.
struct Cell {
  double reach;  // how far it extends in the searched direction
  double lo[3], hi[3];
  int level;
  std::shared_ptr<const Tape> tape;
  bool operator<(const Cell& o) const { return reach < o.reach; }
};

struct Search {
  const BoundsRequest& req;
  const std::shared_ptr<const Tape>& tape;
  int axis;     // 0..2: which request axis this search extends
  double sign;  // +1: largest coordinate, -1: smallest
  int depth;
  IntervalEvaluator interval;
  std::vector<Interval> box, s_box;
  long cells = 0;

  Search(const BoundsRequest& r, const std::shared_ptr<const Tape>& t, int a, double s, int d)
      : req(r), tape(t), axis(a), sign(s), depth(d), interval(t) {
    box.resize(t->x_dim);
    for (int c = 0; c < t->x_dim; ++c) box[c] = {sample::value_or_zero(r.at, c), sample::value_or_zero(r.at, c)};
    s_box.resize(t->s_dim);
    for (int m = 0; m < t->s_dim; ++m) s_box[m] = {sample::value_or_zero(r.s_in, m), sample::value_or_zero(r.s_in, m)};
  }

  // Evaluates the cell; pushes it (with its pruned tape) unless intervals prove it empty.
  void consider(std::priority_queue<Cell>& queue, const std::shared_ptr<const Tape>& t, const double lo[3],
                const double hi[3], int level) {
    for (int a = 0; a < 3; ++a)
      if (req.axis[a] < tape->x_dim) box[req.axis[a]] = {lo[a], hi[a]};
    interval.retarget(t);
    bool may_fail = false;
    Interval F = interval.eval(box.data(), s_box.data(), &may_fail);
    ++cells;
    if (!may_fail && F.hi < 0) return;
    Cell c;
    c.reach = sign > 0 ? hi[axis] : -lo[axis];
    for (int a = 0; a < 3; ++a) c.lo[a] = lo[a], c.hi[a] = hi[a];
    c.level = level;
    c.tape = level < depth ? interval.prune() : t;
    queue.push(std::move(c));
  }

  // Best first: always split the cell that reaches furthest; the first finest cell to come
  // out of the queue is the extreme. Past the budget, the furthest open cell's reach is the
  // (conservative) answer. -inf: nothing occupied.
  double run(const double lo[3], const double hi[3], long budget) {
    std::priority_queue<Cell> queue;
    consider(queue, tape, lo, hi, 0);
    while (!queue.empty()) {
      Cell c = queue.top();
      queue.pop();
      if (c.level == depth || cells >= budget) return c.reach;
      if (req.cancel && req.cancel->load(std::memory_order_relaxed)) throw Cancelled();
      double mid[3];
      for (int a = 0; a < 3; ++a) mid[a] = 0.5 * (c.lo[a] + c.hi[a]);
      for (int child = 0; child < 8; ++child) {
        double clo[3], chi[3];
        for (int a = 0; a < 3; ++a) {
          bool upper = child & (1 << a);
          clo[a] = upper ? mid[a] : c.lo[a];
          chi[a] = upper ? c.hi[a] : mid[a];
        }
        consider(queue, c.tape, clo, chi, c.level + 1);
      }
    }
    return -INFINITY;
  }
};

// Interval cells per search: enough to follow any front to depth 10; models whose
// intervals are loose along a whole face stop there with a slightly larger box.
constexpr long kCellBudget = 20000;

// One pass: the six extremes inside [lo, hi]. Returns false when nothing is occupied.
bool pass(const std::shared_ptr<const Tape>& tape, const BoundsRequest& req, const double lo[3], const double hi[3],
          double out_lo[3], double out_hi[3], long& cells) {
  double best[6];
  long counts[6];
  tbb::parallel_for(0, 6, [&](int k) {
    Search s(req, tape, k / 2, k % 2 ? 1.0 : -1.0, std::clamp(req.depth, 1, 30));
    best[k] = s.run(lo, hi, kCellBudget);
    counts[k] = s.cells;
  });
  for (int k = 0; k < 6; ++k) cells += counts[k];
  for (int a = 0; a < 3; ++a) {
    if (best[2 * a] == -INFINITY || best[2 * a + 1] == -INFINITY) return false;
    out_lo[a] = -best[2 * a];
    out_hi[a] = best[2 * a + 1];
  }
  return true;
}

Bounds find_bounds_here(const std::shared_ptr<const Tape>& tape, const BoundsRequest& request) {
  Bounds b;
  for (int a = 0; a < 3; ++a)
    if (!(request.lo[a] < request.hi[a])) return b;  // an empty search box holds nothing

  // A coordinate the tape does not have cannot bound the object.
  bool missing_axis = false;
  for (int a = 0; a < 3; ++a) missing_axis |= request.axis[a] < 0 || request.axis[a] >= tape->x_dim;

  double lo[3], hi[3];
  if (!pass(tape, request, request.lo, request.hi, lo, hi, b.cells)) return b;
  bool at_face = false;
  for (int a = 0; a < 3; ++a) at_face |= lo[a] <= request.lo[a] || hi[a] >= request.hi[a];
  if (at_face || missing_axis) {
    b.status = Bounds::Unbounded;
    for (int a = 0; a < 3; ++a) b.lo[a] = lo[a], b.hi[a] = hi[a];
    return b;
  }
  // Tighten: the box found contains everything, so search again inside it, as finely as
  // rel_tolerance asks, until it stops shrinking (a tiny object in a huge search box takes
  // a few rounds).
  BoundsRequest fine = request;
  double tol = std::clamp(request.rel_tolerance, 1e-9, 0.5);
  fine.depth = std::max(1, static_cast<int>(std::ceil(std::log2(1.0 / tol))));
  for (int round = 0; round < 6; ++round) {
    double tlo[3], thi[3];
    if (!pass(tape, fine, lo, hi, tlo, thi, b.cells)) break;
    double shrink = 0;
    for (int a = 0; a < 3; ++a) {
      shrink = std::max(shrink, (thi[a] - tlo[a]) / (hi[a] - lo[a]));
      lo[a] = tlo[a], hi[a] = thi[a];
    }
    if (shrink > 0.5) break;  // this round's cells were already fine enough
  }
  b.status = Bounds::Found;
  for (int a = 0; a < 3; ++a) b.lo[a] = lo[a], b.hi[a] = hi[a];
  return b;
}

}  // namespace

Bounds find_bounds(const std::shared_ptr<const Tape>& model_tape, const BoundsRequest& request) {
  // Only F bounds the object: the attributes' code, often most of a textured model's tape,
  // is dropped (their error checks stay: a cell where one may fire is not proved empty).
  const std::shared_ptr<const Tape> tape = geometry_tape(model_tape);
  // The search's own arena: a host's other threads are not limited by `threads`.
  tbb::task_arena arena(request.threads > 0 ? request.threads : tbb::task_arena::automatic);
  Bounds b;
  arena.execute([&] { b = find_bounds_here(tape, request); });
  return b;
}


std::string Bounds::describe() const {
  if (status == Empty) return "bounds: the object is empty in the search box (F < 0 everywhere)";
  char buf[256];
  std::snprintf(buf, sizeof buf, "bounds: x %.6g..%.6g, y %.6g..%.6g, z %.6g..%.6g (%s)", lo[0], hi[0], lo[1], hi[1],
                lo[2], hi[2], status == Found ? "found by interval culling" : "unbounded: reaches the search box");
  return buf;
}

}  // namespace hfx
