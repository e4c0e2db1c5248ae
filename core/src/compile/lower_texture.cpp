// Expansions of the simplest texturing kernels (texture_math.cpp, texture_color.cpp).
// hfA_Clamp and hfA_Wave stay native: std::fmin/fmax treat NaN and -0 unlike Op::Min/Max.
#include <cmath>

#include "lower_internal.h"

namespace hfx::lowering {
namespace {

// tex::smooth01: 0 unless t > 0, 1 from t >= 1, else t^2 (3 - 2t).
int smooth01(Ops& o, int t) {
  const int zero = o.c(0), one = o.c(1);
  return o.select(o.gt(t, zero), o.select(o.ge(t, one), one, o.mul(o.mul(t, t), o.sub(o.c(3), o.mul(o.c(2), t)))), zero);
}

}  // namespace

// (f < a) ? 0 : 1
bool lower_a_step(Ops& o, Args& a, int& result) {
  return tex_done(o, o.select(o.lt(a[0].value, a[1].value), o.c(0), o.c(1)), nullptr, result);
}

// (f < lo || f > hi) ? 0 : 1, hi first
bool lower_a_pulse(Ops& o, Args& a, int& result) {
  const int f = a[0].value, hi = a[1].value, lo = a[2].value;
  return tex_done(o, o.select(o.or_(o.lt(f, lo), o.gt(f, hi)), o.c(0), o.c(1)), nullptr, result);
}

bool lower_a_floor(Ops& o, Args& a, int& result) { return tex_done(o, o.op(Op::Int, a[0].value), nullptr, result); }

// 0 below fmin, 1 above fmax or for an empty range, else smooth01((f - fmin) / den).
bool lower_a_smooth_step(Ops& o, Args& a, int& result) {
  const int f = a[3].value, fmin = a[4].value, fmax = a[5].value;
  const int zero = o.c(0), one = o.c(1);
  const int den = o.sub(fmax, fmin);
  const int t = o.div(o.sub(f, fmin), den);
  const int v =
      o.select(o.lt(f, fmin), zero, o.select(o.gt(f, fmax), one, o.select(o.gt(den, zero), smooth01(o, t), one)));
  return tex_done(o, v, nullptr, result);
}

// x - trunc(x / b) * b, plus b if negative; 0 for b == 0 or a non-finite operand.
bool lower_a_modulo(Ops& o, Args& a, int& result) {
  const int x = a[0].value, b = a[1].value;
  const int zero = o.c(0);
  const int bad = o.or_(o.exactly(b, zero), o.not_(o.and_(o.finite(x), o.finite(b))));
  const int r = o.sub(x, o.mul(o.op(Op::Int, o.div(x, b)), b));
  const int v = o.select(bad, zero, o.select(o.lt(r, zero), o.add(r, b), r));
  return tex_done(o, v, nullptr, result);
}

// hfA_Lerp / hfA_Cerp (out, c1, c2, f, fmin, fmax): out = c1 for t < 0, c2 for t > 1, else
// (1 - w) c1 + w c2 with w = t or smooth01(t), each over the elements both (all three) hold.
template <bool Smooth>
bool lower_a_interpolate(Ops& o, Args& a, int& result) {
  auto& out = a[0].elements;
  const auto &c1 = a[1].elements, &c2 = a[2].elements;
  const int f = a[3].value, fmin = a[4].value, fmax = a[5].value;
  const int zero = o.c(0), one = o.c(1);
  const int den = o.sub(fmax, fmin);
  const int t = o.select(o.exactly(den, zero), o.select(o.lt(f, fmin), zero, one), o.div(o.sub(f, fmin), den));
  const int below = o.lt(t, zero), above = o.gt(t, one);
  const int w = Smooth ? smooth01(o, t) : t;
  const int w1 = o.sub(one, w);
  for (size_t i = 0; i < out.size(); ++i) {
    const int mixed = i < c1.size() && i < c2.size() ? o.add(o.mul(w1, c1[i]), o.mul(w, c2[i])) : out[i];
    out[i] = o.select(below, i < c1.size() ? c1[i] : out[i], o.select(above, i < c2.size() ? c2[i] : out[i], mixed));
  }
  return tex_done(o, t, &out, result);
}
template bool lower_a_interpolate<false>(Ops&, Args&, int&);
template bool lower_a_interpolate<true>(Ops&, Args&, int&);

// hfA_Union(f1, f2, out, c1, c2, mode) for a constant mode (union_attr in texture_blend.cpp):
// u = f1 + f2 + hypot(f1, f2); where u > -EPS, out takes c1 where only f1 >= 0, c2 where only
// f2 >= 0, elsewhere the mode's combination; each over the elements the arrays share.
bool lower_a_union(Ops& o, Args& a, int& result) {
  double m;
  if (!o.em.is_const(a[5].value, &m)) return false;  // a mode per point stays native
  const int f1 = a[0].value, f2 = a[1].value;
  auto& out = a[2].elements;
  const auto &c1 = a[3].elements, &c2 = a[4].elements;
  const int zero = o.c(0);
  const int u = o.add(o.add(f1, f2), o.op(Op::Hypot, f1, f2));
  const int near = o.gt(u, o.c(-lib::kEps));
  const int in1 = o.ge(f1, zero), in2 = o.ge(f2, zero);
  const int only1 = o.and_(in1, o.not_(in2)), only2 = o.and_(in2, o.not_(in1));
  const long mode = std::fabs(m) < 1e6 ? std::lround(m) : -1;  // -1: out unchanged
  // tex::fmin_ab / fmax_ab (texture.h): equal operands give q, a NaN operand the other one.
  auto fmin = [&](int p, int q) { return o.select(o.or_(o.lt(p, q), o.not_(o.not_nan(q))), p, q); };
  auto fmax = [&](int p, int q) { return o.select(o.or_(o.gt(p, q), o.not_(o.not_nan(q))), p, q); };
  for (size_t i = 0; i < out.size(); ++i) {
    const int old = out[i];
    const bool has1 = i < c1.size(), has2 = i < c2.size();
    const int v1 = has1 ? c1[i] : old, v2 = has2 ? c2[i] : old;
    int both = old;
    if (mode == 0) both = v1;
    else if (mode == 1) both = v2;
    else if (mode >= 2 && mode <= 5 && has1 && has2)
      both = mode == 2 ? o.add(v1, v2) : mode == 3 ? fmin(v1, v2) : mode == 4 ? fmax(v1, v2) : o.sub(v1, v2);
    out[i] = o.select(near, o.select(only1, v1, o.select(only2, v2, both)), old);
  }
  return tex_done(o, u, &out, result);
}

// Where f >= 0: s[1..3] = r, g, b (as far as s goes).
bool lower_a_set_color(Ops& o, Args& a, int& result) {
  auto& s = a[1].elements;
  const int on = o.ge(a[0].value, o.c(0));
  for (size_t i = 0; i < 3 && i < s.size(); ++i) s[i] = o.select(on, a[2 + i].value, s[i]);
  return tex_done(o, o.c(1), &s, result);
}

}  // namespace hfx::lowering
