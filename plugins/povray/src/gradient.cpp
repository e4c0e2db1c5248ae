// max_gradient for POV-Ray's isosurface: finite differences of F on a grid through the box.
// POV-Ray's root finder only looks near the surface (and warns when the value it finds is
// much smaller than the one set, or larger), so the shell around the surface is measured:
// the box sampler culls the empty and full parts by intervals and hands over the rest.
#include <algorithm>
#include <cmath>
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

ShellMax block_shell_gradient(const BoxBlock& b, double h) {
  ShellMax out;
  if (b.kind != BoxBlockKind::Evaluated || !b.f) return out;
  auto at = [&](int a, int c, int d) { return static_cast<size_t>((d * b.nj + c) * b.ni + a); };
  for (int k = 0; k + 1 < b.nk; ++k)
    for (int j = 0; j + 1 < b.nj; ++j)
      for (int i = 0; i + 1 < b.ni; ++i) {
        const size_t p = at(i, j, k), px = at(i + 1, j, k), py = at(i, j + 1, k), pz = at(i, j, k + 1);
        if (b.error && (b.error[p] || b.error[px] || b.error[py] || b.error[pz])) continue;
        const double f = b.f[p];
        const double gx = (b.f[px] - f) / h, gy = (b.f[py] - f) / h, gz = (b.f[pz] - f) / h;
        const double g = std::sqrt(gx * gx + gy * gy + gz * gz);
        const double near = std::min({std::fabs(f), std::fabs(double(b.f[px])), std::fabs(double(b.f[py])), std::fabs(double(b.f[pz]))});
        if (!(near <= 2 * h * g)) continue;
        ++out.cells;
        out.g = std::max(out.g, g);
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
  out.max_gradient = out.surface_gradient > 0 ? 1.1 * out.surface_gradient + 0.05 : 1;
  return out;
}

}  // namespace hfx::pov
