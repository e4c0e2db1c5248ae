// max_gradient for POV-Ray's isosurface: finite differences of F on a grid through the box.
// POV-Ray's root finder only looks near the surface (and warns when the value it finds is
// much smaller than the one set, or larger), so the shell around the surface is measured:
// the box sampler culls the empty and full parts by intervals and hands over the rest.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>

#include "hfx/povray.h"
#include "hfx/sampler.h"

namespace hfx::pov {
namespace {

// The largest gradient of cells within two cells of the surface in one evaluated block.
struct ShellMax {
  double g = 0;
  long cells = 0;
};

// Secant slopes |F(q) - F(p)| / |q - p| between neighbouring points along 13 directions (the
// axes, face and body diagonals), as POV-Ray measures slopes along its rays, for pairs near
// the surface (an end within two secants' rise of zero). Secants never exceed a Lipschitz
// constant, so kinks (min, max, abs) are not overestimated as a gradient-norm estimate
// from forward differences would; the directions leave at most ~10% of a smooth gradient
// unseen, which the margin covers.
ShellMax block_shell_gradient(const BoxBlock& b, double h) {
  ShellMax out;
  if (b.kind != BoxBlockKind::Evaluated || !b.f) return out;
  static const int dirs[13][3] = {{1, 0, 0}, {0, 1, 0},  {0, 0, 1}, {1, 1, 0},  {1, -1, 0}, {1, 0, 1},  {1, 0, -1},
                                  {0, 1, 1}, {0, 1, -1}, {1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {1, -1, -1}};
  auto at = [&](int a, int c, int d) { return static_cast<size_t>((d * b.nj + c) * b.ni + a); };
  for (int k = 0; k < b.nk; ++k)
    for (int j = 0; j < b.nj; ++j)
      for (int i = 0; i < b.ni; ++i) {
        const size_t p = at(i, j, k);
        if (b.error && b.error[p]) continue;
        const double f = b.f[p];
        for (const auto& d : dirs) {
          const int a = i + d[0], c = j + d[1], e = k + d[2];
          if (a < 0 || c < 0 || e < 0 || a >= b.ni || c >= b.nj || e >= b.nk) continue;
          const size_t q = at(a, c, e);
          if (b.error && b.error[q]) continue;
          const double len = h * std::sqrt(double(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
          const double rise = std::fabs(b.f[q] - f);
          if (!std::isfinite(rise)) continue;  // F overflowed (e.g. long chains of R-unions)
          const double near = std::min(std::fabs(f), std::fabs(double(b.f[q])));
          if (!(near <= 2 * rise)) continue;
          ++out.cells;
          out.g = std::max(out.g, rise / len);
        }
      }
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
  std::mutex m;
  for (const std::vector<double>& at : frames) {
    BoxRequest br;
    br.nx = static_cast<int>(std::ceil((req.hi[0] - req.lo[0]) / h)) + 1;
    br.ny = static_cast<int>(std::ceil((req.hi[1] - req.lo[1]) / h)) + 1;
    br.nz = static_cast<int>(std::ceil((req.hi[2] - req.lo[2]) / h)) + 1;
    br.x0 = req.lo[0], br.y0 = req.lo[1], br.z0 = req.lo[2];
    br.h = h;
    br.at = at;
    br.threads = req.threads;
    sample_box(tape, br, [&](const BoxBlock& b) {
      ShellMax s = block_shell_gradient(b, h);
      if (s.cells == 0) return;
      std::lock_guard<std::mutex> lock(m);
      out.cells += s.cells;
      out.surface_gradient = std::max(out.surface_gradient, s.g);
    });
  }
  // POV-Ray's own estimate runs a little above a grid's finite differences (it samples
  // closer to the steepest spots); the margin stays inside the band where it warns neither
  // "may contain holes" nor "faster rendering" (docs/povray.md).
  out.max_gradient = out.surface_gradient > 0 ? 1.09 * out.surface_gradient : 1;
  return out;
}

}  // namespace hfx::pov
