// The expansions written apart from their kernels: hfBlock (as Op::Inter), the blends (as
// Op::Union / Op::Inter) and the convolution surfaces. The other primitives, the distance
// primitives, hfNoiseG and hfSawtooth are expanded from their one definition in
// library/frep_primitives.h (lower.cpp).
#include <array>

#include "library/frep_primitives.h"
#include "lower_generic.h"

namespace hfx::lowering {
namespace {

using lib::kSentinel;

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

}  // namespace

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

int gardner_series(Ops& o, const std::vector<int>& x, int a1, int freq, int phase) {
  auto v = [&](int r) { return Sym{r, &o}; };
  return lib::gen::gardner_series(v(x[0]), v(x[1]), v(x[2]), v(a1), v(freq), v(phase)).r;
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

template bool lower_blend<false>(Ops&, Args&, int&);
template bool lower_blend<true>(Ops&, Args&, int&);

}  // namespace hfx::lowering
