// Expansions of the primitives of frep_primitives.cpp and frep_distance.cpp.
#include <array>
#include <numbers>

#include "lower_internal.h"

namespace hfx::lowering {
namespace {

using lib::kSentinel;

// kern::delta: x - center when x has exactly 3 elements and center at least 3.
bool delta(Ops& o, const Args& a, int d[3]) {
  if (a[0].elements.size() != 3 || a[1].elements.size() < 3) return false;
  for (int i = 0; i < 3; ++i) d[i] = o.sub(a[0].elements[i], a[1].elements[i]);
  return true;
}

// kern::split: the coordinate along axis K and the two others (in increasing axis order).
void split(const int d[3], int k, int& along, int& p, int& q) {
  along = d[k];
  p = d[k == 0 ? 1 : 0];
  q = d[k == 2 ? 1 : 2];
}

// The value, or the sentinel where the kernel rejects its radii; then the NaN check.
bool finish(Ops& o, int bad, int value, int& result) {
  result = bad < 0 ? value : o.select(bad, o.c(kSentinel), value);
  o.result_not_nan(result);
  return true;
}

bool sentinel(Ops& o, int& result) {
  result = o.c(kSentinel);
  return true;
}

int sum3(Ops& o, int a, int b, int c) { return o.add(o.add(a, b), c); }
// (a + b) + c of squares, which are never -0.
int sum3_nz(Ops& o, int a, int b, int c) { return o.add_nz(o.add_nz(a, b), c); }

// kern::dist2 of the blob families: sq(x - x0[i]) + sq(y - y0[i]) + sq(z - z0[i]).
int blob_dist2(Ops& o, const Args& a, size_t i) {
  const auto& x = a[0].elements;
  return sum3_nz(o, o.sq(o.sub(x[0], a[1].elements[i])), o.sq(o.sub(x[1], a[2].elements[i])),
              o.sq(o.sub(x[2], a[3].elements[i])));
}

// kern::blob_arrays: x a point, x0 non-empty, the next arrays at least as long as x0.
bool blob_arrays(const Args& a, int n_arrays, size_t& count) {
  if (a[0].elements.size() != 3 || a[1].elements.empty()) return false;
  count = a[1].elements.size();
  for (int i = 2; i <= n_arrays; ++i)
    if (a[i].elements.size() < count) return false;
  return true;
}

}  // namespace

bool lower_sphere(Ops& o, Args& a, int& result) {
  int d[3];
  if (!delta(o, a, d)) return sentinel(o, result);
  return finish(o, -1, o.sub(o.sq(a[2].value), sum3_nz(o, o.sq(d[0]), o.sq(d[1]), o.sq(d[2]))), result);
}

bool lower_ellipsoid(Ops& o, Args& a, int& result) {
  int d[3];
  if (!delta(o, a, d)) return sentinel(o, result);
  const int ra = a[2].value, rb = a[3].value, rc = a[4].value;
  const int bad = o.or_(o.or_(o.tiny(ra), o.tiny(rb)), o.tiny(rc));
  int v = o.sub(o.c(1), o.sq(o.div(d[0], ra)));
  v = o.sub(v, o.sq(o.div(d[1], rb)));
  v = o.sub(v, o.sq(o.div(d[2], rc)));
  return finish(o, bad, v, result);
}

template <int K>
bool lower_cylinder(Ops& o, Args& a, int& result) {
  int d[3], along, p, q;
  if (!delta(o, a, d)) return sentinel(o, result);
  split(d, K, along, p, q);
  return finish(o, -1, o.sub(o.sq(a[2].value), o.add_nz(o.sq(p), o.sq(q))), result);
}

template <int K>
bool lower_ell_cyl(Ops& o, Args& a, int& result) {
  int d[3], along, p, q;
  if (!delta(o, a, d)) return sentinel(o, result);
  const int ra = a[2].value, rb = a[3].value;
  split(d, K, along, p, q);
  const int v = o.sub(o.sub(o.c(1), o.sq(o.div(p, ra))), o.sq(o.div(q, rb)));
  return finish(o, o.or_(o.tiny(ra), o.tiny(rb)), v, result);
}

template <int K>
bool lower_torus(Ops& o, Args& a, int& result) {
  int d[3], along, p, q;
  if (!delta(o, a, d)) return sentinel(o, result);
  const int R = a[2].value, r0 = a[3].value;
  split(d, K, along, p, q);
  // sq(r0) - (sq(dx) + sq(dy) + sq(dz)) - sq(R) + 2 * R * sqrt(sq(p) + sq(q))
  const int v = o.sub(o.sub(o.sq(r0), sum3_nz(o, o.sq(d[0]), o.sq(d[1]), o.sq(d[2]))), o.sq(R));
  return finish(o, -1, o.add(v, o.mul(o.mul(o.c(2), R), o.sqrt(o.add_nz(o.sq(p), o.sq(q))))), result);
}

// With ALPHA = 0 the kernel's f = a + b - sqrt(|a*a + b*b - 2*0*a*b|) equals Op::Inter
// wherever a and b are finite (the 0*a*b term is +-0 and a*a + b*b >= 0); where one is not,
// that term is NaN and the kernel reports a NaN result. Inter keeps the intervals tight.
bool lower_block(Ops& o, Args& a, int& result) {
  if (a[0].elements.size() != 3 || a[1].elements.size() < 3) return sentinel(o, result);
  const auto& x = a[0].elements;
  const auto& v = a[1].elements;
  int t[3];
  for (int i = 0; i < 3; ++i) t[i] = o.mul(o.sub(x[i], v[i]), o.sub(o.add(v[i], a[2 + i].value), x[i]));
  const int bad = o.or_(o.or_(o.lt(a[2].value, o.c(0)), o.lt(a[3].value, o.c(0))), o.lt(a[4].value, o.c(0)));
  const int f = o.op(Op::Inter, t[0], t[1]);
  const int f2 = o.op(Op::Inter, f, t[2]);
  // NaN exactly where the kernel's is: an infinite slab term or an (already NaN) Inter.
  int ok = o.and_(o.and_(o.finite(t[0]), o.finite(t[1])), o.and_(o.finite(f), o.finite(t[2])));
  ok = o.and_(ok, o.not_nan(f2));
  result = o.select(bad, o.c(kSentinel), f2);
  o.require(o.or_(bad, ok), "library function: the result is not a number for these arguments");
  return true;
}

namespace {
// kern::ell_cone: sq(along) - sq(p / ra) - sq(q / rb).
int ell_cone(Ops& o, const int d[3], int k, int ra, int rb) {
  int along, p, q;
  split(d, k, along, p, q);
  return o.sub(o.sub(o.sq(along), o.sq(o.div(p, ra))), o.sq(o.div(q, rb)));
}
constexpr const char* kConeMsg[3] = {"hfConeX: R is zero", "hfConeY: R is zero", "hfConeZ: R is zero"};
constexpr const char* kEllConeMsg[3] = {"hfEllConeX: a semi-axis is zero", "hfEllConeY: a semi-axis is zero",
                                        "hfEllConeZ: a semi-axis is zero"};
}  // namespace

template <int K>
bool lower_cone(Ops& o, Args& a, int& result) {
  int d[3];
  if (!delta(o, a, d)) return sentinel(o, result);
  const int R = a[2].value;
  o.require(o.not_(o.exactly(R, o.c(0))), kConeMsg[K]);
  return finish(o, -1, ell_cone(o, d, K, R, R), result);
}

template <int K>
bool lower_ell_cone(Ops& o, Args& a, int& result) {
  int d[3];
  if (!delta(o, a, d)) return sentinel(o, result);
  const int ra = a[2].value, rb = a[3].value;
  o.require(o.not_(o.or_(o.exactly(ra, o.c(0)), o.exactly(rb, o.c(0)))), kEllConeMsg[K]);
  return finish(o, -1, ell_cone(o, d, K, ra, rb), result);
}

bool lower_superell(Ops& o, Args& a, int& result) {
  int d[3];
  if (!delta(o, a, d)) return sentinel(o, result);
  const int ra = a[2].value, rb = a[3].value, rc = a[4].value, s1 = a[5].value, s2 = a[6].value;
  const int bad = o.or_(o.or_(o.or_(o.or_(o.tiny(ra), o.tiny(rb)), o.tiny(rc)), o.tiny(s1)), o.tiny(s2));
  const int p = o.div(o.c(2.0), s2);
  const int xp = o.pow(o.abs(o.div(d[0], ra)), p);
  const int yp = o.pow(o.abs(o.div(d[1], rb)), p);
  const int zp = o.pow(o.abs(o.div(d[2], rc)), o.div(o.c(2.0), s1));
  const int v = o.sub(o.sub(o.c(1.0), o.pow(o.add(xp, yp), o.div(s2, s1))), zp);
  return finish(o, bad, v, result);
}

// sum += b[i] * exp(-a[i] * r2); sum - T. A term is -0 where b < 0 and exp underflows.
bool lower_blobby(Ops& o, Args& a, int& result) {
  size_t n;
  if (!blob_arrays(a, 5, n)) return sentinel(o, result);
  int sum = o.c(0);
  for (size_t i = 0; i < n; ++i)
    sum = o.add(sum, o.mul(a[5].elements[i], o.op(Op::Exp, o.mul(o.neg(a[4].elements[i]), blob_dist2(o, a, i)))));
  return finish(o, -1, o.sub(sum, a[6].value), result);
}

// Nishimura's pieces as selects, in the kernel's branch order (b < 0 can give -0 terms).
bool lower_metaball(Ops& o, Args& a, int& result) {
  size_t n;
  if (!blob_arrays(a, 5, n)) return sentinel(o, result);
  int sum = o.c(0);
  for (size_t i = 0; i < n; ++i) {
    const int b = a[4].elements[i], d = a[5].elements[i];
    const int r = o.sqrt(blob_dist2(o, a, i));
    const int rd = o.div(r, d);
    const int inner = o.mul(b, o.sub(o.c(1), o.mul(o.mul(o.c(3.0), rd), rd)));
    const int one_rd = o.sub(o.c(1), rd);
    const int outer = o.mul(o.mul(o.mul(o.c(1.5), b), one_rd), one_rd);
    const int v = o.select(o.le(r, o.div(d, o.c(3.0))), o.add(sum, inner),
                           o.select(o.lt(r, d), o.add(sum, outer), sum));
    sum = o.select(o.gt(d, o.c(0)), v, sum);
  }
  return finish(o, -1, o.sub(sum, a[6].value), result);
}

// The terms are never -0 (1 - ... rounds to +0 at best): add_nz.
bool lower_soft(Ops& o, Args& a, int& result) {
  size_t n;
  if (!blob_arrays(a, 4, n)) return sentinel(o, result);
  int sum = o.c(0);
  for (size_t i = 0; i < n; ++i) {
    const int r2 = blob_dist2(o, a, i), d = a[4].elements[i];
    const int inside = o.le(o.sqrt(r2), d);
    // Inside, d >= 0 (or the compare is false), so d == 0 is !(d > 0).
    o.require(o.or_(o.not_(inside), o.gt(d, o.c(0))), "hfSoft: a radius of influence is zero");
    const int r4 = o.mul(r2, r2), d2 = o.mul(d, d), d4 = o.mul(d2, d2);
    int t = o.sub(o.c(1), o.div(o.mul(o.c(22.0), r2), o.mul(o.c(9.0), d2)));
    t = o.add(t, o.div(o.mul(o.c(17.0), r4), o.mul(o.c(9.0), d4)));
    t = o.sub(t, o.div(o.mul(o.mul(o.c(4.0), r4), r2), o.mul(o.mul(o.c(9.0), d4), d2)));
    sum = o.select(inside, o.add_nz(sum, t), sum);
  }
  return finish(o, -1, o.sub(sum, a[5].value), result);
}

int gardner_series(Ops& o, const std::vector<int>& x, int a1, int freq, int phase) {
  const int fx = o.mul(freq, x[0]), fy = o.mul(freq, x[1]), fz = o.mul(freq, x[2]);
  const int sx = o.op(Op::Sin, fx), sy = o.op(Op::Sin, fy), sz = o.op(Op::Sin, fz);
  const int a1d = o.div(a1, o.c(1.17));
  auto second = [&](int f, int s) { return o.mul(a1d, o.op(Op::Sin, o.add(o.div(f, o.c(1.35)), o.mul(phase, s)))); };
  const int sx2 = second(fx, sz), sy2 = second(fy, sx), sz2 = second(fz, sy);
  return o.mul(o.mul(o.add(o.mul(a1, sx), sx2), o.add(o.mul(a1, sy), sy2)), o.add(o.mul(a1, sz), sz2));
}

bool lower_noise_g(Ops& o, Args& a, int& result) {
  if (a[0].elements.size() != 3) return sentinel(o, result);
  return finish(o, -1, gardner_series(o, a[0].elements, a[1].value, a[2].value, a[3].value), result);
}

// hfSawtooth(t, n, a, f): unrolled when n is a compile-time constant of at most 64 terms.
bool lower_sawtooth(Ops& o, Args& a, int& result) {
  double nr;
  if (!o.em.is_const(a[1].value, &nr)) return false;
  if (!(nr >= 2)) {
    result = o.c(0.0);
    return true;
  }
  if (nr > 65) return false;  // long series (and the n > 1e7 error) stay native
  const int t = a[0].value, amp = a[2].value, f = a[3].value;
  o.require(o.not_(o.exactly(amp, o.c(0))), "hfSawtooth: a is zero");
  const int n = static_cast<int>(nr);
  const int two_pi = o.c(2 * std::numbers::pi);
  int res = o.c(0.5);
  for (int i = 1; i < n; ++i) {
    const int di = o.c(i);
    res = o.sub(res, o.div(o.op(Op::Sin, o.mul(o.mul(o.mul(two_pi, di), f), t)), di));
  }
  return finish(o, -1, o.mul(res, o.div(o.c(2), o.mul(amp, o.c(std::numbers::pi)))), result);
}

// ---- distance primitives (frep_distance.cpp); p, q are axes (K+1)%3, (K+2)%3 there.
template <int K>
bool lower_d_cone(Ops& o, Args& a, int& result) {
  int d[3];
  if (!delta(o, a, d)) return sentinel(o, result);
  const int t = o.op(Op::Atan, a[2].value);
  const int p = d[(K + 1) % 3], q = d[(K + 2) % 3];
  const int dist = o.sub(o.mul(o.sqrt(o.add_nz(o.mul(q, q), o.mul(p, p))), o.op(Op::Cos, t)),
                         o.mul(o.abs(d[K]), o.op(Op::Sin, t)));
  return finish(o, -1, o.neg(dist), result);
}

template <int K>
bool lower_d_torus(Ops& o, Args& a, int& result) {
  int d[3];
  if (!delta(o, a, d)) return sentinel(o, result);
  const int p = d[(K + 1) % 3], q = d[(K + 2) % 3];
  const int ring = o.sub(o.sqrt(o.add_nz(o.mul(p, p), o.mul(q, q))), a[2].value);
  return finish(o, -1, o.neg(o.sub(o.sqrt(o.add_nz(o.mul(ring, ring), o.mul(d[K], d[K]))), a[3].value)), result);
}

bool lower_d_cylinder(Ops& o, Args& a, int& result) {
  if (a[0].elements.size() != 3 || a[1].elements.size() < 3 || a[2].elements.size() < 3) return sentinel(o, result);
  const auto& x = a[0].elements;
  const auto& c = a[1].elements;
  const auto& u = a[2].elements;
  const int w[3] = {o.sub(c[0], x[0]), o.sub(c[1], x[1]), o.sub(c[2], x[2])};
  const int cp[3] = {o.sub(o.mul(u[1], w[2]), o.mul(w[1], u[2])), o.sub(o.mul(u[2], w[0]), o.mul(u[0], w[2])),
                     o.sub(o.mul(u[0], w[1]), o.mul(u[1], w[0]))};
  const int num = sum3_nz(o, o.mul(cp[0], cp[0]), o.mul(cp[1], cp[1]), o.mul(cp[2], cp[2]));
  const int den = sum3_nz(o, o.mul(u[0], u[0]), o.mul(u[1], u[1]), o.mul(u[2], u[2]));
  // den is a sum of squares: == 0 is <= 0 (NaN compares false in both).
  o.require(o.not_(o.le(den, o.c(0))), "hfDCylinder: the axis vector u is zero");
  return finish(o, -1, o.sub(a[3].value, o.sqrt(o.div(num, den))), result);
}

// ---- blends (frep_blends.cpp): R-union/intersection (the Union/Inter ops compute
// f1 + f2 +- sqrt(f1*f1 + f2*f2) exactly so) + a0 / (1 + (f1/a1)^2 + (f2/a2)^2).
template <bool Int>
bool lower_blend(Ops& o, Args& a, int& result) {
  const int f1 = a[0].value, f2 = a[1].value, a0 = a[2].value, a1 = a[3].value, a2 = a[4].value;
  o.require(o.not_(o.or_(o.exactly(a1, o.c(0)), o.exactly(a2, o.c(0)))),
            Int ? "hfBlendInt: a1 or a2 is zero" : "hfBlendUni: a1 or a2 is zero");
  const int q1 = o.div(f1, a1), q2 = o.div(f2, a2);
  const int t = o.div(a0, o.add(o.add(o.c(1), o.mul(q1, q1)), o.mul(q2, q2)));
  return finish(o, -1, o.add(o.op(Int ? Op::Inter : Op::Union, f1, f2), t), result);
}

// ---- convolution (frep_convolution.cpp)
// Convolution terms are positive (or NaN): add_nz.
bool lower_conv_point(Ops& o, Args& a, int& result) {
  if (a[0].elements.size() != 3) return sentinel(o, result);
  const size_t n = a[2].elements.size();
  if (a[1].elements.size() < 3 * n) return sentinel(o, result);
  const auto& x = a[0].elements;
  int f = o.c(0);
  for (size_t i = 0; i < n; ++i) {
    const int S = a[2].elements[i];
    int d[3];
    for (int j = 0; j < 3; ++j) d[j] = o.sub(a[1].elements[3 * i + j], x[j]);
    const int dd = sum3_nz(o, o.mul(d[0], d[0]), o.mul(d[1], d[1]), o.mul(d[2], d[2]));
    f = o.add_nz(f, o.div(o.c(1), o.sq(o.add(o.c(1), o.mul(o.mul(S, S), dd)))));
  }
  return finish(o, -1, o.sub(f, a[3].value), result);
}

namespace {
int dot(Ops& o, const int u[3], const int v[3]) {
  return sum3(o, o.mul(u[0], v[0]), o.mul(u[1], v[1]), o.mul(u[2], v[2]));
}
int dot_self(Ops& o, const int u[3]) { return sum3_nz(o, o.mul(u[0], u[0]), o.mul(u[1], u[1]), o.mul(u[2], u[2])); }
// kern::segment_field, term by term.
int segment_field(Ops& o, const int x[3], const int b[3], const int e[3], int S) {
  const int be[3] = {o.sub(e[0], b[0]), o.sub(e[1], b[1]), o.sub(e[2], b[2])};
  const int l = o.sqrt(dot_self(o, be));
  const int u[3] = {o.div(be[0], l), o.div(be[1], l), o.div(be[2], l)};
  const int d[3] = {o.sub(x[0], b[0]), o.sub(x[1], b[1]), o.sub(x[2], b[2])};
  const int xx = dot(o, d, u);
  const int d2 = dot_self(o, d);
  const int S2 = o.mul(S, S);
  const int one = o.c(1), two = o.c(2);
  const int p2 = o.add(one, o.mul(S2, o.sub(d2, o.mul(xx, xx))));
  const int p = o.sqrt(p2);
  const int q2 = o.add(one, o.mul(S2, o.sub(o.add(d2, o.mul(l, l)), o.mul(o.mul(two, l), xx))));
  const int l_xx = o.sub(l, xx);
  const int t1 = o.div(xx, o.mul(o.mul(two, p2), o.add(p2, o.mul(o.mul(S2, xx), xx))));
  const int t2 = o.div(l_xx, o.mul(o.mul(two, p2), q2));
  const int at = o.add(o.op(Op::Atan, o.div(o.mul(S, xx), p)), o.op(Op::Atan, o.div(o.mul(S, l_xx), p)));
  const int t3 = o.div(at, o.mul(o.mul(o.mul(two, S), p2), p));
  return o.add(o.add(t1, t2), t3);
}
}  // namespace

namespace {
using P3 = std::array<int, 3>;
P3 point_at(const std::vector<int>& v, size_t k) { return {v[k], v[k + 1], v[k + 2]}; }

// The sum of segment fields b[i] -> e[i] of widths S[i], minus T, with the kernel's checks in
// its order; a check that fails for certain (constants) leaves the call native.
bool conv_segments(Ops& o, const Args& a, const std::vector<P3>& b, const std::vector<P3>& e, const std::vector<int>& S,
                   int T, const char* len_msg, const char* s_msg, int& result) {
  const int x[3] = {a[0].elements[0], a[0].elements[1], a[0].elements[2]};
  const size_t n = S.size();
  std::vector<int> len_ok(n), s_ok(n);
  for (size_t i = 0; i < n; ++i) {
    const int be[3] = {o.sub(e[i][0], b[i][0]), o.sub(e[i][1], b[i][1]), o.sub(e[i][2], b[i][2])};
    len_ok[i] = o.not_(o.le(o.sqrt(dot_self(o, be)), o.c(0)));  // a length: == 0 is <= 0
    s_ok[i] = o.not_(o.exactly(S[i], o.c(0)));
    double v;
    if ((o.em.is_const(len_ok[i], &v) && v == 0) || (o.em.is_const(s_ok[i], &v) && v == 0)) return false;
  }
  int f = o.c(0);
  for (size_t i = 0; i < n; ++i) {
    o.require(len_ok[i], len_msg);
    o.require(s_ok[i], s_msg);
    f = o.add_nz(f, segment_field(o, x, b[i].data(), e[i].data(), S[i]));  // positive terms: 0 + t is t
  }
  return finish(o, -1, o.sub(f, T), result);
}
}  // namespace

// hfConvLine(x, begin, end, S, T): N = size(S) segments begin_i -> end_i.
bool lower_conv_line(Ops& o, Args& a, int& result) {
  if (a[0].elements.size() != 3) return sentinel(o, result);
  const size_t n = a[3].elements.size();
  if (a[1].elements.size() < 3 * n || a[2].elements.size() < 3 * n) return sentinel(o, result);
  std::vector<P3> b, e;
  for (size_t i = 0; i < n; ++i) b.push_back(point_at(a[1].elements, 3 * i)), e.push_back(point_at(a[2].elements, 3 * i));
  return conv_segments(o, a, b, e, a[3].elements, a[4].value, "hfConvLine: a segment has zero length",
                       "hfConvLine: a kernel width S is zero", result);
}

// hfConvCurve(x, vect, S, T): the polyline through vect, N = size(S) segments.
bool lower_conv_curve(Ops& o, Args& a, int& result) {
  if (a[0].elements.size() != 3) return sentinel(o, result);
  const size_t n = a[2].elements.size();
  if (a[1].elements.size() < 3 * (n + 1)) return sentinel(o, result);
  std::vector<P3> b, e;
  for (size_t i = 0; i < n; ++i)
    b.push_back(point_at(a[1].elements, 3 * i)), e.push_back(point_at(a[1].elements, 3 * (i + 1)));
  return conv_segments(o, a, b, e, a[2].elements, a[3].value, "hfConvCurve: a segment has zero length",
                       "hfConvCurve: a kernel width S is zero", result);
}

// Segments with S = 1 (1/R for R < 1); T is the field of the last segment at distance R;
// f stops growing once it reaches 1 and is clamped there.
bool lower_conv_line_r(Ops& o, Args& a, int& result) {
  if (a[0].elements.size() != 3) return sentinel(o, result);
  const size_t n = a[2].elements.size() / 3;
  if (n == 0 || a[1].elements.size() < 3 * n) return sentinel(o, result);
  const int R = a[3].value, one = o.c(1), two = o.c(2.0);
  o.require(o.not_(o.exactly(R, o.c(0))), "hfConvLineR: R is zero");
  const int S = o.select(o.lt(R, one), o.div(one, R), one);
  const int x[3] = {a[0].elements[0], a[0].elements[1], a[0].elements[2]};
  int f = o.c(0), T = o.c(0);
  for (size_t i = 0; i < n; ++i) {
    const int b[3] = {a[1].elements[3 * i], a[1].elements[3 * i + 1], a[1].elements[3 * i + 2]};
    const int e[3] = {a[2].elements[3 * i], a[2].elements[3 * i + 1], a[2].elements[3 * i + 2]};
    const int be[3] = {o.sub(e[0], b[0]), o.sub(e[1], b[1]), o.sub(e[2], b[2])};
    const int l = o.sqrt(dot_self(o, be));
    o.require(o.not_(o.le(l, o.c(0))), "hfConvLineR: a segment has zero length");
    const int SS = o.mul(S, S);
    const int pT = o.sqrt(o.add(one, o.mul(o.mul(SS, R), R)));
    const int qT2 = o.add(one, o.mul(SS, o.add(o.mul(R, R), o.mul(l, l))));
    T = o.add(o.div(l, o.mul(o.mul(o.mul(two, pT), pT), qT2)),
              o.div(o.op(Op::Atan, o.div(o.mul(S, l), pT)), o.mul(o.mul(o.mul(o.mul(two, S), pT), pT), pT)));
    const int g = o.add_nz(f, segment_field(o, x, b, e, S));  // positive terms: 0 + t is t
    f = o.select(o.lt(f, one), o.select(o.gt(g, one), one, g), f);
  }
  return finish(o, -1, o.sub(f, T), result);
}

template bool lower_cylinder<0>(Ops&, Args&, int&);
template bool lower_cylinder<1>(Ops&, Args&, int&);
template bool lower_cylinder<2>(Ops&, Args&, int&);
template bool lower_ell_cyl<0>(Ops&, Args&, int&);
template bool lower_ell_cyl<1>(Ops&, Args&, int&);
template bool lower_ell_cyl<2>(Ops&, Args&, int&);
template bool lower_torus<0>(Ops&, Args&, int&);
template bool lower_torus<1>(Ops&, Args&, int&);
template bool lower_torus<2>(Ops&, Args&, int&);
template bool lower_cone<0>(Ops&, Args&, int&);
template bool lower_cone<1>(Ops&, Args&, int&);
template bool lower_cone<2>(Ops&, Args&, int&);
template bool lower_ell_cone<0>(Ops&, Args&, int&);
template bool lower_ell_cone<1>(Ops&, Args&, int&);
template bool lower_ell_cone<2>(Ops&, Args&, int&);
template bool lower_d_cone<0>(Ops&, Args&, int&);
template bool lower_d_cone<1>(Ops&, Args&, int&);
template bool lower_d_cone<2>(Ops&, Args&, int&);
template bool lower_d_torus<0>(Ops&, Args&, int&);
template bool lower_d_torus<1>(Ops&, Args&, int&);
template bool lower_d_torus<2>(Ops&, Args&, int&);
template bool lower_blend<false>(Ops&, Args&, int&);
template bool lower_blend<true>(Ops&, Args&, int&);

}  // namespace hfx::lowering
