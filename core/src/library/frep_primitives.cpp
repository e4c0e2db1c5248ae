// hfBlock: the box of the classic primitives whose expansion (compile/lower_primitives.cpp)
// is written separately, as Op::Inter with the checks that give the formula's NaN. The other
// primitives are written once over the value type in frep_primitives.h.
#include <cmath>

#include "kernels.h"

namespace hfx::lib::kern {

double block(Arg* a, Status&) {
  if (!is_point(a[0]) || !has(a[1], 3)) return kSentinel;
  const double* x = a[0].data;
  const double* v = a[1].data;
  const double dx = a[2].value, dy = a[3].value, dz = a[4].value;
  if (dx < 0 || dy < 0 || dz < 0) return kSentinel;
  const double xt = (x[0] - v[0]) * (v[0] + dx - x[0]);
  const double yt = (x[1] - v[1]) * (v[1] + dy - x[1]);
  const double zt = (x[2] - v[2]) * (v[2] + dz - x[2]);
  // R-intersection of the three slabs with the global ALPHA (0: the usual R-function).
  if (kAlpha == 1.0) return std::fmin(std::fmin(xt, yt), zt);
  double f = xt + yt - std::sqrt(std::fabs(xt * xt + yt * yt - 2 * kAlpha * xt * yt));
  f = f + zt - std::sqrt(std::fabs(f * f + zt * zt - 2 * kAlpha * f * zt));
  return f;
}

}  // namespace hfx::lib::kern
