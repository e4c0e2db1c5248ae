// Expansions of the texturing kernels written apart from them: CheckerBoard, Wall, Lerp, Cerp,
// Union and SetColor (texture_pattern.cpp, texture_blend.cpp, texture_color.cpp). std::fmin
// and std::fmax, which treat NaN and -0 unlike Op::Min/Max, are spelt out with selects. The
// scalar ones (Clamp, Step, Wave, Gradient, NoiseG, ...) come from their one definition in
// library/texture_math.h (lower.cpp).
#include <cmath>

#include "lower_internal.h"

namespace hfx::lowering {
namespace {

using lib::kSentinel;

// tex::smooth01: 0 unless t > 0, 1 from t >= 1, else t^2 (3 - 2t).
int smooth01(Ops& o, int t) {
  const int zero = o.c(0), one = o.c(1);
  return o.select(o.gt(t, zero), o.select(o.ge(t, one), one, o.mul(o.mul(t, t), o.sub(o.c(3), o.mul(o.c(2), t)))), zero);
}

int is_nan(Ops& o, int v) { return o.not_(o.not_nan(v)); }

// tex::fmin_ab / fmax_ab (texture.h; glibc's std::fmin / fmax: minsd/maxsd plus a NaN fix):
// a where a < b (a > b) or b is NaN, else b, so equal values (also 0 and -0) give b.
int fmin(Ops& o, int a, int b) { return o.select(o.or_(o.lt(a, b), is_nan(o, b)), a, b); }
int fmax(Ops& o, int a, int b) { return o.select(o.or_(o.gt(a, b), is_nan(o, b)), a, b); }

// tex::cell_of (texture_pattern.cpp): the offset c - k p in the cell k = floor(c / p).
int cell_offset(Ops& o, int c, int p, int* k = nullptr) {
  const int cell = o.op(Op::Floor, o.div(c, p));
  if (k) *k = cell;
  return o.sub(c, o.mul(cell, p));
}

// 0 < v < hi
int strictly_within(Ops& o, int v, int hi) { return o.and_(o.gt(v, o.c(0)), o.lt(v, hi)); }

}  // namespace

// hfA_CheckerBoard(x, blk, gap, out, cBlock, cGap): out = cBlock where the offset in the cell
// of size blk[i] + gap[i] lies in (0, blk[i]) on every axis, else cGap (only when both colours
// have the same size); the sentinel, out untouched, for short arrays or a period not > 0.
bool lower_a_checker_board(Ops& o, Args& a, int& result) {
  const auto &x = a[0].elements, &blk = a[1].elements, &gap = a[2].elements;
  const auto &cb = a[4].elements, &cg = a[5].elements;
  auto& out = a[3].elements;
  if (x.size() < 3 || blk.size() < 3 || gap.size() < 3) return tex_done(o, o.c(kSentinel), &out, result);
  if (cb.size() != cg.size()) return tex_done(o, o.c(1), &out, result);
  int bad = o.c(0), inside = o.c(1);
  for (int i = 0; i < 3; ++i) {
    const int p = o.add(blk[i], gap[i]);
    bad = o.or_(bad, o.not_(o.gt(p, o.c(0))));
    inside = o.and_(inside, strictly_within(o, cell_offset(o, x[i], p), blk[i]));
  }
  for (size_t i = 0; i < out.size() && i < cb.size(); ++i) out[i] = o.select(bad, out[i], o.select(inside, cb[i], cg[i]));
  return tex_done(o, o.select(bad, o.c(kSentinel), o.c(1)), &out, result);
}

// hfA_Wall(x, bricks, space, out, cBrick, cSpace): as tex::wall. Its odd course test
// fabs(fmod(j + k, 2)) == 1 on the integer n = j + k (a sum of floors; inf or NaN at worst) is
// |n/2 - trunc(n/2)| == 1/2: n/2 is exact, and every n beyond 2^53 is even for both.
bool lower_a_wall(Ops& o, Args& a, int& result) {
  const auto &x = a[0].elements, &bricks = a[1].elements, &space = a[2].elements;
  const auto &cb = a[4].elements, &cs = a[5].elements;
  auto& out = a[3].elements;
  if (x.size() < 3 || bricks.size() < 3 || space.size() < 3) return tex_done(o, o.c(kSentinel), &out, result);
  const int zero = o.c(0);
  int b[3], p[3], bad = zero;
  for (int i = 0; i < 3; ++i) {
    b[i] = fmax(o, bricks[i], zero);
    p[i] = o.add(b[i], fmax(o, space[i], zero));
    bad = o.or_(bad, o.not_(o.ge(p[i], o.c(lib::kEps))));
  }
  const int stagger = bricks.size() >= 4 ? bricks[3] : o.c(0.5);
  int j, k;
  const int ly = cell_offset(o, x[1], p[1], &j), lz = cell_offset(o, x[2], p[2], &k);
  const int odd = o.exactly(o.abs(o.op(Op::Frac, o.div(o.add(j, k), o.c(2)))), o.c(0.5));
  const int lx = cell_offset(o, o.add(x[0], o.select(odd, o.mul(stagger, p[0]), zero)), p[0]);
  const int brick =
      o.and_(o.and_(strictly_within(o, lx, b[0]), strictly_within(o, ly, b[1])), strictly_within(o, lz, b[2]));
  for (size_t i = 0; i < out.size() && (i < cb.size() || i < cs.size()); ++i) {
    const int in_brick = i < cb.size() ? cb[i] : out[i], in_mortar = i < cs.size() ? cs[i] : out[i];
    out[i] = o.select(bad, out[i], o.select(brick, in_brick, in_mortar));
  }
  return tex_done(o, o.select(bad, o.c(kSentinel), brick), &out, result);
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
  const int u = o.op(Op::UnionHypot, f1, f2);  // monotone: exact intervals at the corners
  const int near = o.gt(u, o.c(-lib::kEps));
  const int in1 = o.ge(f1, zero), in2 = o.ge(f2, zero);
  const int only1 = o.and_(in1, o.not_(in2)), only2 = o.and_(in2, o.not_(in1));
  const long mode = std::fabs(m) < 1e6 ? std::lround(m) : -1;  // -1: out unchanged
  for (size_t i = 0; i < out.size(); ++i) {
    const int old = out[i];
    const bool has1 = i < c1.size(), has2 = i < c2.size();
    const int v1 = has1 ? c1[i] : old, v2 = has2 ? c2[i] : old;
    int both = old;
    if (mode == 0) both = v1;
    else if (mode == 1) both = v2;
    else if (mode >= 2 && mode <= 5 && has1 && has2)
      both = mode == 2 ? o.add(v1, v2) : mode == 3 ? fmin(o, v1, v2) : mode == 4 ? fmax(o, v1, v2) : o.sub(v1, v2);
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
