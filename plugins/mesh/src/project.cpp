// project.h: Newton steps towards F = 0, one batch of vertices per task.
#include "hfx/mesh/project.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include "hfx/batch.h"
#include "progress_meter.h"

namespace hfx::mesh {

namespace {

constexpr size_t kBlock = BatchEvaluator<double>::kLanes / 4;  // 4 evaluations per vertex

struct Worker {
  BatchEvaluator<double> eval;
  std::vector<double> x, f;
  std::vector<int32_t> codes;
  explicit Worker(const std::shared_ptr<const Tape>& t) : eval(t) {}
};

// One Newton step of a vertex at p towards F = 0, from f = F at p and at p + delta e1..e3:
// p moves by at most max_step and stays within max_distance of origin. False (p unchanged)
// where the vertex is done: no usable gradient, a step below the float precision of the
// coordinates, or one that would leave max_distance.
bool newton_step(const double* f, double delta, double max_step, double max_distance,
                 const std::array<double, 3>& origin, std::array<double, 3>& p) {
  double g[3] = {(f[1] - f[0]) / delta, (f[2] - f[0]) / delta, (f[3] - f[0]) / delta};
  double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  if (!(g2 > 0) || !std::isfinite(g2)) return false;
  double step[3], len = 0;
  for (int k = 0; k < 3; ++k) step[k] = -f[0] * g[k] / g2, len += step[k] * step[k];
  len = std::sqrt(len);
  if (len < max_step * 1e-6) return false;
  double scale = len > max_step ? max_step / len : 1.0;
  std::array<double, 3> q;
  double dist = 0;
  for (int k = 0; k < 3; ++k) q[k] = p[k] + scale * step[k], dist += (q[k] - origin[k]) * (q[k] - origin[k]);
  if (std::sqrt(dist) > max_distance) return false;
  p = q;
  return true;
}

}  // namespace

ProjectResult project_to_surface(const std::shared_ptr<const Tape>& tape, std::vector<std::array<float, 3>>& points,
                                 const ProjectRequest& req) {
  auto start = std::chrono::steady_clock::now();
  ProjectResult result;
  if (!(req.max_step > 0) || tape->x_dim < 3) return result;
  const double max_distance = req.max_distance > 0 ? req.max_distance : 2 * req.max_step;
  const double delta = req.max_step * 1e-4;  // forward-difference step
  const int xd = tape->x_dim;
  const size_t n = points.size();
  std::atomic<long> moved{0}, stuck{0};
  std::mutex stats_mutex;
  double before = 0, after = 0;

  tbb::enumerable_thread_specific<Worker> workers([&] { return Worker(tape); });
  detail::ProgressMeter meter(req.progress, "projecting", double(n));
  meter.start();
  auto run_block = [&](size_t b) {
    Worker& w = workers.local();
    const size_t lo = b * kBlock, m = std::min(kBlock, n - lo);
    req.progress.check();
    const size_t stride = 4 * kBlock;
    w.x.assign(size_t(xd) * stride, 0.0);
    w.f.resize(stride);
    w.codes.resize(stride);
    std::vector<const double*> xs(xd);
    for (int k = 0; k < xd; ++k) {
      xs[k] = w.x.data() + size_t(k) * stride;
      if (k >= 3) std::fill_n(w.x.data() + size_t(k) * stride, stride, k < int(req.at.size()) ? req.at[k] : 0.0);
    }
    std::vector<std::array<double, 3>> p(m), origin(m);
    std::vector<double> last_f(m, INFINITY);
    std::vector<std::array<double, 3>> last_p(m);
    for (size_t i = 0; i < m; ++i)
      for (int k = 0; k < 3; ++k) p[i][k] = origin[i][k] = last_p[i][k] = points[lo + i][k];
    double block_before = 0, block_after = 0;
    // Each pass evaluates only the vertices still moving (lanes 4j..4j+3 of the j-th of them:
    // p, p + delta e1, p + delta e2, p + delta e3).
    std::vector<size_t> live(m);
    for (size_t i = 0; i < m; ++i) live[i] = i;
    for (int it = 0; it <= req.iterations && !live.empty(); ++it) {
      for (size_t j = 0; j < live.size(); ++j)
        for (int c = 0; c < 4; ++c)
          for (int k = 0; k < 3; ++k) w.x[size_t(k) * stride + 4 * j + c] = p[live[j]][k] + (c == k + 1 ? delta : 0.0);
      w.eval.eval(4 * live.size(), xs.data(), nullptr, w.f.data(), nullptr, w.codes.data());
      size_t kept = 0;
      for (size_t j = 0; j < live.size(); ++j) {
        const size_t i = live[j];
        const double* f = &w.f[4 * j];
        bool ok = true;
        for (int c = 0; c < 4; ++c) ok = ok && w.codes[4 * j + c] == kBatchOk && std::isfinite(f[c]);
        if (it == 0) block_before = std::max(block_before, ok ? std::fabs(f[0]) : 0.0);
        // Keep the step only if |F| went down; otherwise go back to the last point and stop.
        if (!ok || !(std::fabs(f[0]) < last_f[i])) {
          p[i] = last_p[i];
          continue;
        }
        last_f[i] = std::fabs(f[0]);
        last_p[i] = p[i];
        if (it == req.iterations || f[0] == 0) continue;
        if (!newton_step(f, delta, req.max_step, max_distance, origin[i], p[i])) continue;
        live[kept++] = i;
      }
      live.resize(kept);
    }
    long block_moved = 0;
    for (size_t i = 0; i < m; ++i) {
      bool changed = false;
      for (int k = 0; k < 3; ++k) {
        float v = static_cast<float>(last_p[i][k]);
        changed = changed || v != points[lo + i][k];
        points[lo + i][k] = v;
      }
      block_moved += changed;
      block_after = std::max(block_after, std::isfinite(last_f[i]) ? last_f[i] : 0.0);
    }
    moved += block_moved;
    stuck += long(m) - block_moved;
    {
      std::lock_guard<std::mutex> lock(stats_mutex);
      before = std::max(before, block_before);
      after = std::max(after, block_after);
    }
    meter.add(double(m));
  };
  const size_t blocks = (n + kBlock - 1) / kBlock;
  auto run_all = [&] { tbb::parallel_for(size_t(0), blocks, run_block); };
  if (req.threads > 0)
    tbb::task_arena(req.threads).execute(run_all);
  else
    run_all();
  meter.finish();
  result.moved = moved;
  result.stuck = stuck;
  result.max_abs_f_before = before;
  result.max_abs_f_after = after;
  result.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hfx::mesh
