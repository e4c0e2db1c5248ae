// Internal: the convolution surfaces of points and segments with the Cauchy kernel
// 1/(1 + S^2 r^2)^2 (McCormack & Sherstyuk), written once over the value type (generic.h)
// for the native kernels and the compiler's expansions; result = field - T. The arcs,
// triangles and meshes are native only (frep_convolution.cpp).
#pragma once
#include "frep_primitives.h"

namespace hfx::lib::gen {

template <class V>
struct P3 {
  V x, y, z;
};

template <class C>
P3<Val<C>> point_of(C& c, int arg, int k) {
  return {c.elem(arg, k), c.elem(arg, k + 1), c.elem(arg, k + 2)};
}
template <class V>
P3<V> minus(const P3<V>& a, const P3<V>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
// a . b; a . a, a sum of squares, is never -0: add_nz.
template <class V>
V dot(const P3<V>& a, const P3<V>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class V>
V dot_self(const P3<V>& a) {
  return sum3_nz(a.x * a.x, a.y * a.y, a.z * a.z);
}
template <class V>
V length(const P3<V>& a) {
  return sqrt(dot_self(a));
}

// Field of one segment b->e of length l (> 0) with kernel width S (!= 0) at point x.
template <class V>
V segment_field(const P3<V>& x, const P3<V>& b, const P3<V>& e, V S) {
  const P3<V> be = minus(e, b);
  const V l = length(be);
  const P3<V> u = {be.x / l, be.y / l, be.z / l};
  const P3<V> d = minus(x, b);
  const V xx = dot(d, u);
  const V d2 = dot_self(d);
  const V S2 = S * S;
  const V p2 = 1 + S2 * (d2 - xx * xx);
  const V p = sqrt(p2);
  const V q2 = 1 + S2 * (d2 + l * l - 2 * l * xx);
  return xx / (2 * p2 * (p2 + S2 * xx * xx)) + (l - xx) / (2 * p2 * q2) +
         (atan(S * xx / p) + atan(S * (l - xx) / p)) / (2 * S * p2 * p);
}

// hfConvPoint(x, vect, S, T): N = size(S) points, vect holds their 3N coordinates. The
// terms are positive (or NaN): add_nz.
template <class C>
Val<C> conv_point(C& c) {
  if (c.size(0) != 3) return c.k(kSentinel);
  const int n = c.size(2);
  if (c.size(1) < 3 * n) return c.k(kSentinel);
  const P3<Val<C>> x = point_of(c, 0, 0);
  Val<C> f = c.k(0);
  for (int i = 0; i < n; ++i) {
    const Val<C> S = c.elem(2, i);
    f = add_nz(f, 1 / sq(1 + S * S * dot_self(minus(point_of(c, 1, 3 * i), x))));
  }
  return f - c.value(3);
}

// The sum of the fields of segments i = 0..n-1 from begin(i) to end(i) of widths S(i),
// minus T, with the kernel's checks in its order.
template <class C, class B, class E, class W>
Val<C> conv_segments(C& c, int n, B&& begin, E&& end, W&& width, Val<C> T, const char* len_msg,
                     const char* s_msg) {
  const P3<Val<C>> x = point_of(c, 0, 0);
  Val<C> f = c.k(0);
  for (int i = 0; i < n; ++i) {
    const P3<Val<C>> b = begin(i), e = end(i);
    const Val<C> S = width(i);
    if (!c.check(!(length(minus(e, b)) <= 0), len_msg)) return c.k(0);  // a length: == 0 is <= 0
    if (!c.check(!(S == 0), s_msg)) return c.k(0);
    f = add_nz(f, segment_field(x, b, e, S));  // positive terms
  }
  return f - T;
}

// hfConvLine(x, begin, end, S, T): N = size(S) segments begin_i -> end_i.
template <class C>
Val<C> conv_line(C& c) {
  if (c.size(0) != 3) return c.k(kSentinel);
  const int n = c.size(3);
  if (c.size(1) < 3 * n || c.size(2) < 3 * n) return c.k(kSentinel);
  return conv_segments(
      c, n, [&](int i) { return point_of(c, 1, 3 * i); }, [&](int i) { return point_of(c, 2, 3 * i); },
      [&](int i) { return c.elem(3, i); }, c.value(4), "hfConvLine: a segment has zero length",
      "hfConvLine: a kernel width S is zero");
}

// hfConvCurve(x, vect, S, T): the polyline through the points of vect, N = size(S) segments.
template <class C>
Val<C> conv_curve(C& c) {
  if (c.size(0) != 3) return c.k(kSentinel);
  const int n = c.size(2);
  if (c.size(1) < 3 * (n + 1)) return c.k(kSentinel);
  return conv_segments(
      c, n, [&](int i) { return point_of(c, 1, 3 * i); }, [&](int i) { return point_of(c, 1, 3 * (i + 1)); },
      [&](int i) { return c.elem(2, i); }, c.value(3), "hfConvCurve: a segment has zero length",
      "hfConvCurve: a kernel width S is zero");
}

// hfConvLineR(x, begin, end, R): segments with S = 1 (1/R when R < 1); the threshold is the
// field of a segment at distance R from it, so the surface passes at about radius R; the
// running sum is clamped at 1. N = size(end)/3; the threshold uses the last segment's length.
template <class C>
Val<C> conv_line_r(C& c) {
  if (c.size(0) != 3) return c.k(kSentinel);
  const int n = c.size(2) / 3;
  if (n <= 0 || c.size(1) < 3 * n) return c.k(kSentinel);
  const Val<C> R = c.value(3);
  if (!c.check(!(R == 0), "hfConvLineR: R is zero")) return c.k(0);
  const Val<C> S = select(R < 1, 1 / R, c.k(1.0));
  const P3<Val<C>> x = point_of(c, 0, 0);
  Val<C> f = c.k(0), T = c.k(0);
  for (int i = 0; i < n; ++i) {
    const P3<Val<C>> b = point_of(c, 1, 3 * i), e = point_of(c, 2, 3 * i);
    const Val<C> l = length(minus(e, b));
    if (!c.check(!(l <= 0), "hfConvLineR: a segment has zero length")) return c.k(0);  // == 0 is <= 0
    const Val<C> pT = sqrt(1 + S * S * R * R);
    const Val<C> qT2 = 1 + S * S * (R * R + l * l);
    T = l / (2.0 * pT * pT * qT2) + atan(S * l / pT) / (2.0 * S * pT * pT * pT);
    f = c.pick(f < 1.0, [&] {
      const Val<C> g = add_nz(f, segment_field(x, b, e, S));  // positive terms
      return select(g > 1.0, c.k(1.0), g);
    }, [&] { return f; });
  }
  return f - T;
}

}  // namespace hfx::lib::gen
