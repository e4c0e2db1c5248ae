// Internal: the space mappings, written once over the value type (generic.h) for the native
// kernels and the compiler's expansions. Each applies the inverse mapping to the point
// array (argument 0) in place and returns 1 (the original's convention); a point array
// shorter than 3 gives the sentinel and is left alone. Only the first three coordinates are
// touched.
#pragma once
#include "frep_primitives.h"

namespace hfx::lib::gen {

inline constexpr double kMapDone = 1.0;

// Rotate the pair (p, q) by angle t: p' = p cos t + q sin t, q' = -p sin t + q cos t.
template <class C>
void turn(C& c, int p, int q, Val<C> t) {
  const Val<C> cs = cos(t), sn = sin(t);
  const Val<C> xp = c.elem(0, p), xq = c.elem(0, q);
  c.set(0, p, xp * cs + xq * sn);
  c.set(0, q, -xp * sn + xq * cs);
}

// Rotation about axis k (0 = X, 1 = Y, 2 = Z): the rotated pair, in the original's order.
template <class C>
void rotate_about(C& c, int k, Val<C> t) {
  switch (k) {
    case 0: turn(c, 1, 2, t); break;   // y, z
    case 1: turn(c, 2, 0, t); break;   // z, x
    default: turn(c, 0, 1, t); break;  // x, y
  }
}

template <class C>
Val<C> shift3d(C& c) {
  if (c.size(0) < 3) return c.k(kSentinel);
  for (int i = 0; i < 3; ++i) c.set(0, i, c.elem(0, i) - c.value(1 + i));
  return c.k(kMapDone);
}

template <class C>
Val<C> scale3d(C& c) {
  if (c.size(0) < 3) return c.k(kSentinel);
  if (!c.check(!(c.value(1) == 0 || c.value(2) == 0 || c.value(3) == 0), "hfScale3D: a scale factor is zero"))
    return c.k(0);
  for (int i = 0; i < 3; ++i) c.set(0, i, c.elem(0, i) / c.value(1 + i));
  return c.k(kMapDone);
}

template <int K, class C>
Val<C> rotate3d(C& c) {
  if (c.size(0) < 3) return c.k(kSentinel);
  rotate_about(c, K, c.value(1));
  return c.k(kMapDone);
}

inline constexpr const char* kTwistSame[3] = {"hfTwistX: x1 equals x2", "hfTwistY: y1 equals y2",
                                              "hfTwistZ: z1 equals z2"};
inline constexpr const char* kTaperSame[3] = {"hfTaperX: x1 equals x2", "hfTaperY: y1 equals y2",
                                              "hfTaperZ: z1 equals z2"};

// hfTwist?(xt, c1, c2, t1, t2): the angle goes linearly from t1 at c1 to t2 at c2 along axis
// K (not clamped outside [c1, c2]).
template <int K, class C>
Val<C> twist(C& c) {
  if (c.size(0) < 3) return c.k(kSentinel);
  const Val<C> c1 = c.value(1), c2 = c.value(2), t1 = c.value(3), t2 = c.value(4);
  if (!c.check(!(c2 == c1), kTwistSame[K])) return c.k(0);
  const Val<C> t = (c.elem(0, K) - c1) / (c2 - c1);
  rotate_about(c, K, (1 - t) * t1 + t * t2);
  return c.k(kMapDone);
}

// hfStretch3D(xt, x0, sx, sy, sz): scaling about the point x0.
template <class C>
Val<C> stretch3d(C& c) {
  if (c.size(0) < 3 || c.size(1) < 3) return c.k(kSentinel);
  if (!c.check(!(c.value(2) == 0 || c.value(3) == 0 || c.value(4) == 0), "hfStretch3D: a scale factor is zero"))
    return c.k(0);
  for (int i = 0; i < 3; ++i) {
    const Val<C> o = c.elem(1, i);
    c.set(0, i, o + (c.elem(0, i) - o) / c.value(2 + i));
  }
  return c.k(kMapDone);
}

// hfTaper?(xt, c1, c2, s1, s2): the two coordinates other than K are divided by a scale that
// is s1 before c1, s2 after c2 and linear in between; a scale near 0 is replaced by 1.
template <int K, class C>
Val<C> taper(C& c) {
  if (c.size(0) < 3) return c.k(kSentinel);
  const Val<C> c1 = c.value(1), c2 = c.value(2), s1 = c.value(3), s2 = c.value(4), xk = c.elem(0, K);
  const auto below = xk < c1, above = xk > c2;
  // Between them (NaN coordinates land here too) c1 == c2 is an error.
  if (!c.check(!(!below && !above && c2 == c1), kTaperSame[K])) return c.k(0);
  Val<C> scale = c.pick(below, [&] { return s1; }, [&] {
    return c.pick(above, [&] { return s2; }, [&] {
      const Val<C> t = (xk - c1) / (c2 - c1);
      return (1 - t) * s1 + t * s2;
    });
  });
  scale = select(abs(scale) < kEps, c.k(1.0), scale);
  for (int i = 0; i < 3; ++i)
    if (i != K) c.set(0, i, c.elem(0, i) / scale);
  return c.k(kMapDone);
}

// hfSpaceMap*(xt, src, dst, ratio): for each triple i, points near dst_i are pulled back
// towards src_i with weight w(u), u = (xt - dst)/(ratio (1 + |dst - src|)) per axis.
template <bool Cubic, class C>
Val<C> space_map(C& c) {
  if (c.size(0) < 3) return c.k(kSentinel);
  const int n = c.size(1);
  if (n % 3 != 0 || c.size(2) < n || c.size(3) < n) return c.k(kSentinel);
  const char* msg = Cubic ? "hfSpaceMapCubic: a ratio is zero" : "hfSpaceMapExp: a ratio is zero";
  for (int i = 0; i < n; i += 3) {
    Val<C> dt[3], u2 = c.k(0);
    for (int j = 0; j < 3; ++j) {
      dt[j] = c.elem(2, i + j) - c.elem(1, i + j);
      const Val<C> den = c.elem(3, i + j) * (1.0 + sqrt(dt[j] * dt[j]));
      if (!c.check(!(den == 0), msg)) return c.k(0);
      const Val<C> u = (c.elem(0, j) - c.elem(2, i + j)) / den;
      u2 = add_nz(u2, u * u);
    }
    if constexpr (Cubic) {
      const Val<C> r = sqrt(u2);
      c.when(r <= 1.0, 0, [&] {  // else the triple is skipped
        const Val<C> w = (1 - r) * (1 - r) * (1 - r) / (1 + r);
        for (int j = 0; j < 3; ++j) c.set(0, j, c.elem(0, j) - w * dt[j]);
      });
    } else {
      const Val<C> w = exp(-u2);
      for (int j = 0; j < 3; ++j) c.set(0, j, c.elem(0, j) - w * dt[j]);
    }
  }
  return c.k(kMapDone);
}

}  // namespace hfx::lib::gen
