// Internal: the classic FRep primitives (quadrics, tori, cones, superellipsoid, blobs), the
// distance primitives, Gardner's noise and the sawtooth, written once over the value type
// (generic.h): the native kernels and the compiler's expansions are both made from these.
// All return f > 0 inside; bad array sizes give the sentinel, as in the original.
#pragma once
#include <numbers>

#include "generic.h"

namespace hfx::lib::gen {

template <class C>
using Val = typename C::V;

// x - center, when x has exactly 3 elements and center at least 3; false: the sentinel.
template <class C>
bool delta(C& c, Val<C> d[3]) {
  if (c.size(0) != 3 || c.size(1) < 3) return false;
  for (int i = 0; i < 3; ++i) d[i] = c.elem(0, i) - c.elem(1, i);
  return true;
}

// The coordinate along axis k and the two others, in increasing axis order.
template <class V>
void split(const V d[3], int k, V& along, V& p, V& q) {
  along = d[k];
  p = d[k == 0 ? 1 : 0];
  q = d[k == 2 ? 1 : 2];
}

template <class V>
V sum3_nz(V a, V b, V c) {
  return add_nz(add_nz(a, b), c);
}

// The sentinel where `bad` (radii the kernel rejects), else value().
template <class C, class F>
Val<C> unless_bad(C& c, auto bad, F&& value) {
  return c.pick(bad, [&] { return c.k(kSentinel); }, value);
}

template <class C>
Val<C> sphere(C& c) {
  Val<C> d[3];
  if (!delta(c, d)) return c.k(kSentinel);
  return sq(c.value(2)) - sum3_nz(sq(d[0]), sq(d[1]), sq(d[2]));
}

// A semi-axis below EPS in size gives the sentinel, as in the original.
template <class C>
Val<C> ellipsoid(C& c) {
  Val<C> d[3];
  if (!delta(c, d)) return c.k(kSentinel);
  const Val<C> ra = c.value(2), rb = c.value(3), rc = c.value(4);
  return unless_bad(c, abs(ra) < kEps || abs(rb) < kEps || abs(rc) < kEps,
                    [&] { return 1 - sq(d[0] / ra) - sq(d[1] / rb) - sq(d[2] / rc); });
}

template <int K, class C>
Val<C> cylinder(C& c) {
  Val<C> d[3], along, p, q;
  if (!delta(c, d)) return c.k(kSentinel);
  split(d, K, along, p, q);
  return sq(c.value(2)) - add_nz(sq(p), sq(q));
}

template <int K, class C>
Val<C> ell_cyl(C& c) {
  Val<C> d[3], along, p, q;
  if (!delta(c, d)) return c.k(kSentinel);
  const Val<C> ra = c.value(2), rb = c.value(3);
  split(d, K, along, p, q);
  return unless_bad(c, abs(ra) < kEps || abs(rb) < kEps, [&] { return 1 - sq(p / ra) - sq(q / rb); });
}

template <int K, class C>
Val<C> torus(C& c) {
  Val<C> d[3], along, p, q;
  if (!delta(c, d)) return c.k(kSentinel);
  const Val<C> R = c.value(2), r0 = c.value(3);
  split(d, K, along, p, q);
  return sq(r0) - sum3_nz(sq(d[0]), sq(d[1]), sq(d[2])) - sq(R) + 2 * R * sqrt(add_nz(sq(p), sq(q)));
}

template <class V>
V ell_cone_value(const V d[3], int k, V ra, V rb) {
  V along, p, q;
  split(d, k, along, p, q);
  return sq(along) - sq(p / ra) - sq(q / rb);
}

inline constexpr const char* kConeZero[3] = {"hfConeX: R is zero", "hfConeY: R is zero", "hfConeZ: R is zero"};
inline constexpr const char* kEllConeZero[3] = {"hfEllConeX: a semi-axis is zero", "hfEllConeY: a semi-axis is zero",
                                                "hfEllConeZ: a semi-axis is zero"};

template <int K, class C>
Val<C> cone(C& c) {
  Val<C> d[3];
  if (!delta(c, d)) return c.k(kSentinel);
  const Val<C> R = c.value(2);
  if (!c.check(!(R == 0), kConeZero[K])) return c.k(0);
  return ell_cone_value(d, K, R, R);
}

template <int K, class C>
Val<C> ell_cone(C& c) {
  Val<C> d[3];
  if (!delta(c, d)) return c.k(kSentinel);
  const Val<C> ra = c.value(2), rb = c.value(3);
  if (!c.check(!(ra == 0 || rb == 0), kEllConeZero[K])) return c.k(0);
  return ell_cone_value(d, K, ra, rb);
}

template <class C>
Val<C> superell(C& c) {
  Val<C> d[3];
  if (!delta(c, d)) return c.k(kSentinel);
  const Val<C> ra = c.value(2), rb = c.value(3), rc = c.value(4), s1 = c.value(5), s2 = c.value(6);
  return unless_bad(c,
                    abs(ra) < kEps || abs(rb) < kEps || abs(rc) < kEps || abs(s1) < kEps || abs(s2) < kEps, [&] {
                      const Val<C> p = 2.0 / s2;
                      const Val<C> xp = pow(abs(d[0] / ra), p);
                      const Val<C> yp = pow(abs(d[1] / rb), p);
                      const Val<C> zp = pow(abs(d[2] / rc), 2.0 / s1);
                      return 1.0 - pow(xp + yp, s2 / s1) - zp;
                    });
}

// The blob families take the centres as three arrays; the count is the size of x0 (as in
// the original) and the other per-blob arrays must be at least as long.
template <class C>
bool blob_arrays(C& c, int n_arrays, int& count) {
  if (c.size(0) != 3 || c.size(1) <= 0) return false;
  count = c.size(1);
  for (int i = 2; i <= n_arrays; ++i)
    if (c.size(i) < count) return false;
  return true;
}

template <class C>
Val<C> blob_dist2(C& c, int i) {
  return sum3_nz(sq(c.elem(0, 0) - c.elem(1, i)), sq(c.elem(0, 1) - c.elem(2, i)), sq(c.elem(0, 2) - c.elem(3, i)));
}

// hfBlobby(x, x0, y0, z0, a, b, T): sum b exp(-a r^2) - T. A term is -0 where b < 0 and exp
// underflows: `+`, not add_nz.
template <class C>
Val<C> blobby(C& c) {
  int n;
  if (!blob_arrays(c, 5, n)) return c.k(kSentinel);
  Val<C> sum = c.k(0);
  for (int i = 0; i < n; ++i) sum = sum + c.elem(5, i) * exp(-c.elem(4, i) * blob_dist2(c, i));
  return sum - c.value(6);
}

// hfMetaball(x, x0, y0, z0, b, d, T): Nishimura's piecewise quadratic; balls with d <= 0
// are ignored.
template <class C>
Val<C> metaball(C& c) {
  int n;
  if (!blob_arrays(c, 5, n)) return c.k(kSentinel);
  Val<C> sum = c.k(0);
  for (int i = 0; i < n; ++i) {
    const Val<C> b = c.elem(4, i), d = c.elem(5, i);
    auto keep = [&] { return sum; };
    sum = c.pick(d > 0, [&] {
      const Val<C> r = sqrt(blob_dist2(c, i));
      const Val<C> rd = r / d;
      return c.pick(r <= d / 3.0, [&] { return sum + b * (1 - 3.0 * rd * rd); }, [&] {
        return c.pick(r < d, [&] { return sum + 1.5 * b * (1 - rd) * (1 - rd); }, keep);
      });
    }, keep);
  }
  return sum - c.value(6);
}

// hfSoft(x, x0, y0, z0, d, T): Wyvill's soft objects, zero beyond r = d. The terms are
// never -0 (1 - ... rounds to +0 at best).
template <class C>
Val<C> soft(C& c) {
  int n;
  if (!blob_arrays(c, 4, n)) return c.k(kSentinel);
  Val<C> sum = c.k(0);
  for (int i = 0; i < n; ++i) {
    const Val<C> r2 = blob_dist2(c, i), d = c.elem(4, i);
    const auto inside = sqrt(r2) <= d;
    // 0/0 at the centre. Inside, d >= 0 (or the compare is false): d == 0 is !(d > 0).
    if (!c.check(!inside || d > 0, "hfSoft: a radius of influence is zero")) return c.k(0);
    sum = c.pick(inside, [&] {
      const Val<C> r4 = r2 * r2, d2 = d * d, d4 = d2 * d2;
      return add_nz(sum, 1 - 22.0 * r2 / (9.0 * d2) + 17.0 * r4 / (9.0 * d4) - 4.0 * r4 * r2 / (9.0 * d4 * d2));
    }, [&] { return sum; });
  }
  return sum - c.value(5);
}

// Gardner's sine series at (x0, x1, x2) with amplitude a1: the product over the axes of
// a1 sin(freq x) plus a second, phase-coupled harmonic (x couples to sin(freq z), y to x,
// z to y). Behind hfNoiseG and hfA_NoiseG.
template <class V>
V gardner_series(V x0, V x1, V x2, V a1, V freq, V phase) {
  const V fx = freq * x0, fy = freq * x1, fz = freq * x2;
  const V sx = sin(fx), sy = sin(fy), sz = sin(fz);
  const V a1d = a1 / 1.17;
  const V sx2 = a1d * sin(fx / 1.35 + phase * sz);
  const V sy2 = a1d * sin(fy / 1.35 + phase * sx);
  const V sz2 = a1d * sin(fz / 1.35 + phase * sy);
  return (a1 * sx + sx2) * (a1 * sy + sy2) * (a1 * sz + sz2);
}

template <class C>
Val<C> noise_g(C& c) {
  if (c.size(0) != 3) return c.k(kSentinel);
  return gardner_series(c.elem(0, 0), c.elem(0, 1), c.elem(0, 2), c.value(1), c.value(2), c.value(3));
}

// hfSawtooth(t, n, a, f) = (2/(a pi)) (1/2 - sum_{i=1}^{n-1} sin(2 pi i f t)/i); 0 for n <= 1.
// Expanded for a constant n of at most 65 (64 terms).
template <class C>
Val<C> sawtooth(C& c) {
  const Val<C> t = c.value(0), amp = c.value(2), f = c.value(3);
  double nr;
  if (!c.known(c.value(1), 65, nr)) return c.k(0);
  if (!(nr >= 2)) return c.k(0.0);  // (int) n <= 1, also NaN
  constexpr double kMaxTerms = 1e7;  // bounds the loop: beyond this the series is meaningless anyway
  if (!c.check(!(nr > kMaxTerms), "hfSawtooth: too many terms (n > 1e7)")) return c.k(0);
  if (!c.check(!(amp == 0), "hfSawtooth: a is zero")) return c.k(0);
  const int n = static_cast<int>(nr);
  Val<C> res = c.k(0.5);
  for (int i = 1; i < n; ++i) {
    const double di = i;
    res = res - sin(2 * std::numbers::pi * di * f * t) / di;
  }
  return res * (2 / (amp * std::numbers::pi));
}

// hfBlock(x, vertex, dx, dy, dz): the box with minimum corner vertex, the R-intersection of
// its three slabs; negative edges give the sentinel. The formula is NaN exactly where a slab
// term or an intersection is infinite or NaN: result_check says so for the expansion, which
// uses Op::Inter (it keeps intervals tight); natively the table's guard sees the NaN.
template <class C>
Val<C> block(C& c) {
  if (c.size(0) != 3 || c.size(1) < 3) return c.k(kSentinel);
  const auto bad = c.value(2) < 0 || c.value(3) < 0 || c.value(4) < 0;
  Val<C> t[3];
  for (int i = 0; i < 3; ++i) {
    const Val<C> x = c.elem(0, i), v = c.elem(1, i);
    t[i] = (x - v) * (v + c.value(2 + i) - x);
  }
  const Val<C> f = r_inter_alpha0(t[0], t[1]);
  const Val<C> f2 = r_inter_alpha0(f, t[2]);
  const auto ok = ((is_finite(t[0]) && is_finite(t[1])) && (is_finite(f) && is_finite(t[2]))) && not_nan(f2);
  if (!c.result_check(bad || ok)) return c.k(0);
  return select(bad, c.k(kSentinel), f2);
}

// ---- distance primitives: p, q are the axes (k+1)%3, (k+2)%3.

// Double cone about axis K with slope R: minus the distance to the cone's surface.
template <int K, class C>
Val<C> d_cone(C& c) {
  Val<C> d[3];
  if (!delta(c, d)) return c.k(kSentinel);
  const Val<C> t = atan(c.value(2));
  const Val<C> p = d[(K + 1) % 3], q = d[(K + 2) % 3];
  const Val<C> dist = sqrt(add_nz(q * q, p * p)) * cos(t) - abs(d[K]) * sin(t);
  return -dist;
}

// Torus about axis K: r0 - distance to the core circle of radius R.
template <int K, class C>
Val<C> d_torus(C& c) {
  Val<C> d[3];
  if (!delta(c, d)) return c.k(kSentinel);
  const Val<C> R = c.value(2), r0 = c.value(3);
  const Val<C> p = d[(K + 1) % 3], q = d[(K + 2) % 3];
  const Val<C> ring = sqrt(add_nz(p * p, q * q)) - R;
  return -(sqrt(add_nz(ring * ring, d[K] * d[K])) - r0);
}

// hfDCylinder(x, center, u, R): infinite cylinder of radius R about the line center + t u;
// the distance to the line is |u x (center - x)| / |u|.
template <class C>
Val<C> d_cylinder(C& c) {
  if (c.size(0) != 3 || c.size(1) < 3 || c.size(2) < 3) return c.k(kSentinel);
  // Read in place (copies into arrays cost the native kernel a store-forwarding stall).
  auto u = [&](int i) { return c.elem(2, i); };
  const Val<C> w[3] = {c.elem(1, 0) - c.elem(0, 0), c.elem(1, 1) - c.elem(0, 1), c.elem(1, 2) - c.elem(0, 2)};
  const Val<C> cp[3] = {u(1) * w[2] - w[1] * u(2), u(2) * w[0] - u(0) * w[2], u(0) * w[1] - u(1) * w[0]};
  const Val<C> num = sum3_nz(cp[0] * cp[0], cp[1] * cp[1], cp[2] * cp[2]);
  const Val<C> den = sum3_nz(u(0) * u(0), u(1) * u(1), u(2) * u(2));
  // den is a sum of squares: == 0 is <= 0 (NaN compares false in both).
  if (!c.check(!(den <= 0), "hfDCylinder: the axis vector u is zero")) return c.k(0);
  return c.value(3) - sqrt(num / den);
}

}  // namespace hfx::lib::gen
