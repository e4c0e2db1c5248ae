// max_gradient for POV-Ray's isosurface: finite differences of F on a grid through the box.
// POV-Ray uses the value as a Lipschitz bound along the whole ray inside contained_by, so
// the isosurface function is F clamped to +-band and the bound is measured for that clamped
// function over every point where it is not flat (povray.h). Two passes of the box sampler:
// the surface slope (intervals leave only the shell at the zero set), then the band.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "hfx/batch.h"
#include "hfx/compile.h"
#include "hfx/povray.h"
#include "hfx/sampler.h"

namespace hfx::pov {
namespace {

// The axes, the face and the body diagonals: one of each pair of opposite directions.
constexpr int kDirs[13][3] = {{1, 0, 0}, {0, 1, 0},  {0, 0, 1}, {1, 1, 0},  {1, -1, 0}, {1, 0, 1},  {1, 0, -1},
                              {0, 1, 1}, {0, 1, -1}, {1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {1, -1, -1}};

// A grid point where a steep secant starts (world coordinates, frame), for refinement.
struct Steep {
  double g = 0;
  double p[3] = {0, 0, 0};
  int frame = 0;
};

// The steepest points seen, at most kKeep of them.
constexpr size_t kKeep = 128;
struct SlopeMax {
  double g = 0;
  long cells = 0;
  std::vector<Steep> steep;  // a min-heap on g
  void offer(const Steep& s) {
    auto later = [](const Steep& a, const Steep& b) { return a.g > b.g; };
    if (steep.size() < kKeep) {
      steep.push_back(s);
      std::push_heap(steep.begin(), steep.end(), later);
    } else if (s.g > steep.front().g) {
      std::pop_heap(steep.begin(), steep.end(), later);
      steep.back() = s;
      std::push_heap(steep.begin(), steep.end(), later);
    }
  }
  void merge(const SlopeMax& o) {
    g = std::max(g, o.g);
    cells += o.cells;
    for (const Steep& s : o.steep) offer(s);
  }
};

struct GridFrame {
  double x0[3];
  double h;
  int n[3];
  int frame;
};

// Secant slopes |c(F(q)) - c(F(p))| / |q - p| between neighbouring grid points along the 13
// directions, as POV-Ray measures slopes along its rays. Secants never exceed a Lipschitz
// constant, so kinks (min, max, abs) are not overestimated as forward-difference gradient
// norms would be; the directions leave at most ~10% of a smooth gradient unseen, which the
// margin covers.
//   band == 0: c is the identity and only pairs at the surface count (an end within two
//              secants' rise of zero): the surface slope.
//   band  > 0: c clamps to +-band; every pair counts (a pair beyond the band on one side
//              rises by 0). The block carries an apron of one point, so pairs that cross
//              into the next block are measured too; pairs leaving the grid are not.
SlopeMax block_slopes(const BoxBlock& b, const GridFrame& grid, double band) {
  SlopeMax out;
  if (b.kind != BoxBlockKind::Evaluated || !b.f) return out;
  const int ap = b.apron;
  const int pi = b.ni + 2 * ap, pj = b.nj + 2 * ap;
  auto at = [&](int a, int c, int d) { return static_cast<size_t>(((d + ap) * pj + (c + ap)) * pi + (a + ap)); };
  auto clamp = [&](double v) { return band > 0 ? std::clamp(v, -band, band) : v; };
  const int lo[3] = {b.i0, b.j0, b.k0};
  const int lim[3] = {b.ni, b.nj, b.nk};
  for (int k = 0; k < b.nk; ++k)
    for (int j = 0; j < b.nj; ++j)
      for (int i = 0; i < b.ni; ++i) {
        const size_t p = at(i, j, k);
        if (b.error && b.error[p]) continue;
        const double f = clamp(b.f[p]);
        double best = 0;
        for (const auto& d : kDirs) {
          const int q3[3] = {i + d[0], j + d[1], k + d[2]};
          bool ok = true;
          for (int a = 0; a < 3; ++a) {
            const int g = lo[a] + q3[a];
            ok = ok && q3[a] >= -ap && q3[a] < lim[a] + ap && g >= 0 && g < grid.n[a];
          }
          if (!ok) continue;
          const size_t q = at(q3[0], q3[1], q3[2]);
          if (b.error && b.error[q]) continue;
          const double rise = std::fabs(clamp(b.f[q]) - f);
          if (!std::isfinite(rise)) continue;  // F overflowed (e.g. long chains of R-unions)
          if (band == 0 && !(std::min(std::fabs(f), std::fabs(double(b.f[q]))) <= 2 * rise)) continue;
          ++out.cells;
          best = std::max(best, rise / (grid.h * std::sqrt(double(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]))));
        }
        out.g = std::max(out.g, best);
        if (band > 0 && best > 0 && (out.steep.size() < kKeep || best > out.steep.front().g)) {
          Steep s;
          s.g = best;
          const int c3[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) s.p[a] = grid.x0[a] + (lo[a] + c3[a]) * grid.h;
          s.frame = grid.frame;
          out.offer(s);
        }
      }
  return out;
}

// The largest slope over all frames, sampling with `band` (0: the shell at the surface).
SlopeMax sample_slopes(const std::shared_ptr<const Tape>& tape, const GradientRequest& req,
                       const std::vector<std::vector<double>>& frames, double h, double band) {
  SlopeMax out;
  std::mutex m;
  for (size_t fi = 0; fi < frames.size(); ++fi) {
    BoxRequest br;
    br.nx = static_cast<int>(std::ceil((req.hi[0] - req.lo[0]) / h)) + 1;
    br.ny = static_cast<int>(std::ceil((req.hi[1] - req.lo[1]) / h)) + 1;
    br.nz = static_cast<int>(std::ceil((req.hi[2] - req.lo[2]) / h)) + 1;
    br.x0 = req.lo[0], br.y0 = req.lo[1], br.z0 = req.lo[2];
    br.h = h;
    br.at = frames[fi];
    br.threads = req.threads;
    br.cancel = req.cancel;
    if (band > 0) br.band = band, br.margin = 1, br.apron = 1;
    const GridFrame grid{{br.x0, br.y0, br.z0}, h, {br.nx, br.ny, br.nz}, static_cast<int>(fi)};
    sample_box(tape, br, [&](const BoxBlock& b) {
      SlopeMax s = block_slopes(b, grid, band);
      if (s.cells == 0) return;
      std::lock_guard<std::mutex> lock(m);
      out.merge(s);
    });
  }
  return out;
}

// Secants of the clamped F on a grid `refine` times finer around each steep point (a cube
// reaching one coarse cell beyond it on every side, so the secants of every coarse pair the
// point starts are re-measured at the finer spacing), inside the box only. A smooth F whose
// slope changes within a cell is steeper at some point than any coarse secant shows;
// POV-Ray's solver, which halves its intervals, meets those slopes.
SlopeMax refine_slopes(const std::shared_ptr<const Tape>& tape, const GradientRequest& req,
                       const std::vector<std::vector<double>>& frames, const std::vector<Steep>& steep, double h,
                       double band) {
  constexpr int kRefine = 8, kSide = 2 * kRefine + 1;
  constexpr size_t kPoints = size_t(kSide) * kSide * kSide;
  const double hf = h / kRefine;
  const std::shared_ptr<const Tape> geo = geometry_tape(tape);
  SlopeMax out;
  std::mutex m;
  tbb::task_arena arena(req.threads > 0 ? req.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, steep.size()), [&](const tbb::blocked_range<size_t>& r) {
      BatchEvaluator<double> batch(geo);
      std::vector<std::vector<double>> x(geo->x_dim, std::vector<double>(kPoints));
      std::vector<const double*> xs;
      for (auto& c : x) xs.push_back(c.data());
      std::vector<double> f(kPoints);
      std::vector<int32_t> err(kPoints);
      std::vector<uint8_t> inside(kPoints);
      SlopeMax local;
      for (size_t c = r.begin(); c != r.end(); ++c) {
        if (req.cancel && req.cancel->load(std::memory_order_relaxed)) throw Cancelled();
        const Steep& s = steep[c];
        const std::vector<double>& at = frames[s.frame];
        for (int d = 3; d < geo->x_dim; ++d) std::fill(x[d].begin(), x[d].end(), d < int(at.size()) ? at[d] : 0.0);
        for (int k = 0; k < kSide; ++k)
          for (int j = 0; j < kSide; ++j)
            for (int i = 0; i < kSide; ++i) {
              const size_t p = (size_t(k) * kSide + j) * kSide + i;
              const int idx[3] = {i, j, k};
              bool in = true;
              for (int a = 0; a < 3; ++a) {
                x[a][p] = s.p[a] + (idx[a] - kRefine) * hf;
                in = in && x[a][p] >= req.lo[a] && x[a][p] <= req.hi[a];
              }
              inside[p] = in;
            }
        batch.eval(kPoints, xs.data(), nullptr, f.data(), nullptr, err.data());
        for (int k = 0; k < kSide; ++k)
          for (int j = 0; j < kSide; ++j)
            for (int i = 0; i < kSide; ++i) {
              const size_t p = (size_t(k) * kSide + j) * kSide + i;
              if (!inside[p] || err[p] != kBatchOk) continue;
              const double fp = std::clamp(f[p], -band, band);
              for (const auto& d : kDirs) {
                const int a = i + d[0], b = j + d[1], e = k + d[2];
                if (a < 0 || b < 0 || e < 0 || a >= kSide || b >= kSide || e >= kSide) continue;
                const size_t q = (size_t(e) * kSide + b) * kSide + a;
                if (!inside[q] || err[q] != kBatchOk) continue;
                const double rise = std::fabs(std::clamp(f[q], -band, band) - fp);
                if (!std::isfinite(rise)) continue;
                ++local.cells;
                local.g = std::max(local.g, rise / (hf * std::sqrt(double(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]))));
              }
            }
      }
      std::lock_guard<std::mutex> lock(m);
      out.g = std::max(out.g, local.g);
      out.cells += local.cells;
    });
  });
  return out;
}

}  // namespace

GradientResult measure_max_gradient(const std::shared_ptr<const Tape>& tape, const GradientRequest& req) {
  GradientResult out;
  double side = 0;
  for (int a = 0; a < 3; ++a) side = std::max(side, req.hi[a] - req.lo[a]);
  const int res = std::max(8, req.res);
  const double h = side / (res - 1);
  std::vector<std::vector<double>> frames = req.at;
  if (frames.empty()) frames.push_back(std::vector<double>(tape->x_dim, 0.0));
  out.surface_gradient = sample_slopes(tape, req, frames, h, 0).g;
  // The band: wide enough that POV-Ray's solver, which can only discard a stretch of ray
  // shorter than 2 band / max_gradient where the function is flat, takes few steps there;
  // narrow enough that the slopes stay those of the surface (docs/povray.md, bench/).
  const double cells = std::max(1.0, req.band_cells);
  out.band = out.surface_gradient > 0 ? cells * h * out.surface_gradient : 1;
  if (!std::isfinite(out.band) || out.band > 1e30) out.band = 1e30;
  SlopeMax s = sample_slopes(tape, req, frames, h, out.band);
  out.grid_gradient = s.g;
  SlopeMax fine = refine_slopes(tape, req, frames, s.steep, h, out.band);
  out.band_gradient = std::max(s.g, fine.g);
  out.cells = s.cells + fine.cells;
  // POV-Ray's own estimate runs a little above a grid's finite differences (it samples
  // closer to the steepest spots); the margin stays inside the band where it warns neither
  // "may contain holes" nor "faster rendering" (docs/povray.md).
  out.max_gradient = out.band_gradient > 0 ? 1.09 * out.band_gradient : 1;
  return out;
}

}  // namespace hfx::pov
