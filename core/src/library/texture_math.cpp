// Scalar helpers of the texturing library: clamp, step, pulse, smoothstep, modulo, floor.
#include <cmath>

#include "lanes.h"
#include "texture.h"

namespace hfx::lib::tex {

// hfA_Clamp(f, a, b) = min(max(f, a), b) (b wins when a > b, as in the original).
double clamp(Arg* a, Status&) {
  const double f = a[0].value, lo = a[1].value, hi = a[2].value;
  return fmin_ab(fmax_ab(f, lo), hi);
}

// hfA_Step(f, a): 0 below a, 1 from a on.
double step(Arg* a, Status&) { return a[0].value < a[1].value ? 0.0 : 1.0; }

// hfA_Pulse(f, p2, p3): 1 on [p3, p2], else 0 (the original's argument order: upper bound first).
double pulse(Arg* a, Status&) {
  const double f = a[0].value, hi = a[1].value, lo = a[2].value;
  return (f < lo || f > hi) ? 0.0 : 1.0;
}

// hfA_SmoothStep(s, smin, smax, f, fmin, fmax): the first three are ignored (as in the
// original); smoothstep of f on [fmin, fmax]: 0 below, 1 above, t^2 (3 - 2t) between.
double smooth_step(Arg* a, Status&) {
  const double f = a[3].value, fmin = a[4].value, fmax = a[5].value;
  if (f < fmin) return 0;
  if (f > fmax) return 1;
  const double den = fmax - fmin;
  if (!(den > 0)) return 1;  // f == fmin == fmax: the "from fmin on" side, no 0/0
  return smooth01((f - fmin) / den);
}

// hfA_Modulo(a, b) = a - trunc(a/b) b, plus b if that is negative (the original's (int) cast,
// done with trunc so huge quotients do not overflow). b = 0 gives 0.
double modulo(Arg* a, Status&) {
  const double x = a[0].value, b = a[1].value;
  if (b == 0 || !std::isfinite(x) || !std::isfinite(b)) return 0;
  double r = x - std::trunc(x / b) * b;
  if (r < 0) r += b;
  return r;
}

// hfA_Floor(a): truncation toward zero, (int)a in the original (not floor for a < 0).
double floor_trunc(Arg* a, Status&) {
  return std::trunc(a[0].value);
}

// The batched forms (lanes.h): the kernels above inlined into a loop over the lanes.
HFX_LANES_KERNEL(clamp, Guard::Texture)
HFX_LANES_KERNEL(step, Guard::Texture)
HFX_LANES_KERNEL(pulse, Guard::Texture)
HFX_LANES_KERNEL(smooth_step, Guard::Texture)
HFX_LANES_KERNEL(modulo, Guard::Texture)
HFX_LANES_KERNEL(floor_trunc, Guard::Texture)

}  // namespace hfx::lib::tex
