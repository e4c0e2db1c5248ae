// Internal: the texturing functions made of arithmetic and comparisons, written once over
// the value type (generic.h) for the native kernels (texture_math.cpp, texture_pattern.cpp,
// texture_blend.cpp, texture_noise.cpp) and the compiler's expansions.
#pragma once
#include <cmath>

#include "frep_primitives.h"

namespace hfx::lib::gen {


// glibc's std::fmin / std::fmax (minsd/maxsd plus a NaN fix): a where a < b (a > b) or b is
// NaN, else b, so equal values (also 0 and -0) give b. Not Op::Min/Max, which differ there.
template <class V>
V fmin_ab(V a, V b) {
  return select(a < b || is_nan(b), a, b);
}
template <class V>
V fmax_ab(V a, V b) {
  return select(a > b || is_nan(b), a, b);
}

// 0 unless t > 0, 1 from t >= 1, else t^2 (3 - 2t).
template <class C>
Val<C> smooth01(C& c, Val<C> t) {
  return c.pick(t > 0, [&] {
    return c.pick(t >= 1, [&] { return c.k(1); }, [&] { return t * t * (3 - 2 * t); });
  }, [&] { return c.k(0); });
}

// hfA_Clamp(f, a, b) = min(max(f, a), b) (b wins when a > b, as in the original).
template <class C>
Val<C> clamp(C& c) {
  return fmin_ab(fmax_ab(c.value(0), c.value(1)), c.value(2));
}

// hfA_Step(f, a): 0 below a, 1 from a on.
template <class C>
Val<C> step(C& c) {
  return select(c.value(0) < c.value(1), c.k(0.0), c.k(1.0));
}

// hfA_Pulse(f, p2, p3): 1 on [p3, p2], else 0 (the original's argument order: upper bound first).
template <class C>
Val<C> pulse(C& c) {
  const Val<C> f = c.value(0), hi = c.value(1), lo = c.value(2);
  return select(f < lo || f > hi, c.k(0.0), c.k(1.0));
}

// hfA_SmoothStep(s, smin, smax, f, fmin, fmax): the first three are ignored (as in the
// original); smoothstep of f on [fmin, fmax]: 0 below, 1 above, t^2 (3 - 2t) between.
template <class C>
Val<C> smooth_step(C& c) {
  const Val<C> f = c.value(3), fmin = c.value(4), fmax = c.value(5);
  return c.pick(f < fmin, [&] { return c.k(0); }, [&] {
    return c.pick(f > fmax, [&] { return c.k(1); }, [&] {
      const Val<C> den = fmax - fmin;
      // !(den > 0): f == fmin == fmax, the "from fmin on" side, no 0/0
      return c.pick(den > 0, [&] { return smooth01(c, (f - fmin) / den); }, [&] { return c.k(1); });
    });
  });
}

// hfA_Modulo(a, b) = a - trunc(a/b) b, plus b if that is negative (the original's (int) cast,
// done with trunc so huge quotients do not overflow). b = 0 gives 0.
template <class C>
Val<C> modulo(C& c) {
  const Val<C> x = c.value(0), b = c.value(1);
  return c.pick(b == 0 || !(is_finite(x) && is_finite(b)), [&] { return c.k(0); }, [&] {
    const Val<C> r = x - trunc(x / b) * b;
    return select(r < 0, r + b, r);
  });
}

// hfA_Floor(a): truncation toward zero, (int)a in the original (not floor for a < 0).
template <class C>
Val<C> floor_trunc(C& c) {
  return trunc(c.value(0));
}

// hfA_Wave(v, c1, c2, freq): (1 + sin(freq v))/2 mapped onto [min(c1, c2), max(c1, c2)].
template <class C>
Val<C> wave(C& c) {
  const Val<C> v = c.value(0), c1 = c.value(1), c2 = c.value(2), freq = c.value(3);
  const Val<C> t = 0.5 * (1 + sin(freq * v));
  const Val<C> lo = fmin_ab(c1, c2), hi = fmax_ab(c1, c2);
  return lo + t * (hi - lo);
}

// hfA_Gradient(v, c1, c2, vmin, vmax) = c1 + (c2 - c1) clamp((v - vmin)/(vmax - vmin), 0, 1):
// c1 at vmin, c2 at vmax, linear between (the paper's "linearly interpolated within an
// interval"). vmin == vmax is a step: c1 below, c2 from vmin on.
template <class C>
Val<C> gradient(C& c) {
  const Val<C> v = c.value(0), c1 = c.value(1), c2 = c.value(2), vmin = c.value(3), vmax = c.value(4);
  const Val<C> den = vmax - vmin;
  Val<C> t = c.pick(den == 0, [&] { return select(v < vmin, c.k(0.0), c.k(1.0)); }, [&] { return (v - vmin) / den; });
  t = select(t < 0, c.k(0), t);
  t = select(t > 1, c.k(1), t);
  return c1 + (c2 - c1) * t;
}

// hfA_NoiseG(x, freq, phase): Gardner's series with amplitude 1, scaled from its bounds
// [-k, k], k = (2.17/1.17)^3, to [0, 1].
template <class C>
Val<C> noise_g_scaled(C& c) {
  if (c.size(0) < 3) return c.k(kSentinel);
  const double k = std::pow(2.17 / 1.17, 3);
  const Val<C> ss = gardner_series(c.elem(0, 0), c.elem(0, 1), c.elem(0, 2), c.k(1.0), c.value(1), c.value(2));
  return (ss + k) / (2 * k);
}

}  // namespace hfx::lib::gen
