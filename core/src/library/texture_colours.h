// Internal: the texturing functions that write a colour array ('w' argument), written once
// over the value type (generic.h) for the native kernels (texture_color.cpp,
// texture_blend.cpp, texture_pattern.cpp) and the compiler's expansions: hfA_SetColor, Lerp,
// Cerp, Union, CheckerBoard and Wall. Each writes element by element what the original
// copies array by array: over the elements the arrays involved share.
#pragma once
#include <cmath>

#include "texture_math.h"

namespace hfx::lib::gen {

// Elements of array argument src into 'w' argument dst, as many as both hold.
template <class C>
void copy_into(C& c, int dst, int src) {
  for (int i = 0; i < c.size(dst) && i < c.size(src); ++i) c.set(dst, i, c.elem(src, i));
}

// hfA_SetColor(f, s, r, g, b): where f >= 0, s[1..3] = r, g, b (as far as s goes).
template <class C>
Val<C> set_color(C& c) {
  const auto on = c.value(0) >= 0;
  for (int i = 0; i < 3 && i < c.size(1); ++i) c.set(1, i, select(on, c.value(2 + i), c.elem(1, i)));
  return c.k(1);
}

// hfA_Lerp / hfA_Cerp(out, c1, c2, f, fmin, fmax): t = (f - fmin)/(fmax - fmin); out = c1
// below 0, c2 above 1, else (1 - w) c1 + w c2 with weight w = t (Smooth: smooth01(t)) over
// the elements all three hold. A zero-length interval is a step at fmin (t = 0 below it, 1
// from it on). Returns t.
template <bool Smooth, class C>
Val<C> interpolate(C& c) {
  const Val<C> f = c.value(3), fmin = c.value(4), fmax = c.value(5);
  const Val<C> den = fmax - fmin;
  const Val<C> t =
      c.pick(den == 0, [&] { return select(f < fmin, c.k(0.0), c.k(1.0)); }, [&] { return (f - fmin) / den; });
  const auto below = t < 0, above = t > 1;
  const int n1 = c.size(1), n2 = c.size(2);
  c.branch(below, 0, [&] { copy_into(c, 0, 1); }, [&] {
    c.branch(above, 0, [&] { copy_into(c, 0, 2); }, [&] {
      const Val<C> w = Smooth ? smooth01(c, t) : t;
      for (int i = 0; i < c.size(0) && i < n1 && i < n2; ++i) c.set(0, i, (1 - w) * c.elem(1, i) + w * c.elem(2, i));
    });
  });
  return t;
}

// hfA_Union(f1, f2, out, c1, c2, mode): returns the R-union f1 | f2. Near or inside it
// (union > -EPS) out takes c1 where only f1 holds the point, c2 where only f2 does, and where
// both or neither do the combination `mode`: 0 c1, 1 c2, 2 c1 + c2, 3 min, 4 max
// (componentwise), 5 c1 - c2 (hfx addition: Fig. 4's difference union). Elsewhere, or for
// another mode, out is left as it is. Expanded for a constant mode (a mode per point stays
// native).
template <class C>
Val<C> union_attr(C& c) {
  double m;
  if (!c.known(c.value(5), std::numeric_limits<double>::infinity(), m)) return c.k(0);
  const Val<C> f1 = c.value(0), f2 = c.value(1);
  const Val<C> u = r_union_hypot(f1, f2);  // hypot: no overflow for huge f
  const auto near = u > -kEps;
  const auto in1 = f1 >= 0, in2 = f2 >= 0;
  const auto only1 = in1 && !in2, only2 = in2 && !in1;
  c.when(near, 2, [&] {
    c.branch(only1, 2, [&] { copy_into(c, 2, 3); }, [&] {
      c.branch(only2, 2, [&] { copy_into(c, 2, 4); }, [&] {
        const long mode = std::fabs(m) < 1e6 ? std::lround(m) : -1;  // -1: out unchanged
        if (mode == 0) return copy_into(c, 2, 3);
        if (mode == 1) return copy_into(c, 2, 4);
        if (mode < 2 || mode > 5) return;
        for (int i = 0; i < c.size(2) && i < c.size(3) && i < c.size(4); ++i) {
          const Val<C> p = c.elem(3, i), q = c.elem(4, i);
          c.set(2, i, mode == 2 ? p + q : mode == 3 ? fmin_ab(p, q) : mode == 4 ? fmax_ab(p, q) : p - q);
        }
      });
    });
  });
  return u;
}

// The offset c - k p in the cell k = floor(c / p) (in [0, p)).
template <class V>
V cell_offset(V c, V p, V* k = nullptr) {
  const V cell = floor(c / p);
  if (k) *k = cell;
  return c - cell * p;
}

template <class V>
auto strictly_within(V v, V hi) {
  return v > 0 && v < hi;
}

// hfA_CheckerBoard(x, blk, gap, out, cBlock, cGap): space is cut into cells of size
// blk[i] + gap[i] along axis i, each starting with its block part; a point whose offset in its
// cell is strictly between 0 and blk[i] on all three axes takes cBlock, any other cGap.
// Colours are copied only when cBlock and cGap have the same size (as in the original); the
// sentinel, out untouched, for short arrays or a period not > 0.
template <class C>
Val<C> checker_board(C& c) {
  if (c.size(0) < 3 || c.size(1) < 3 || c.size(2) < 3) return c.k(kSentinel);
  if (c.size(4) != c.size(5)) return c.k(1);
  auto bad = c.truth(false), inside = c.truth(true);
  for (int i = 0; i < 3; ++i) {
    const Val<C> blk = c.elem(1, i), p = blk + c.elem(2, i);
    bad = bad || !(p > 0);
    inside = inside && strictly_within(cell_offset(c.elem(0, i), p), blk);
  }
  c.unless(bad, 3, [&] { c.branch(inside, 3, [&] { copy_into(c, 3, 4); }, [&] { copy_into(c, 3, 5); }); });
  return select(bad, c.k(kSentinel), c.k(1));
}

// hfA_Wall(x, bricks, space, out, cBrick, cSpace): a brick wall in the x-y plane, layered in
// z. bricks[1..3] are the brick sizes along x, y, z, space[1..3] the joint widths (negative
// values count as 0, so noise-perturbed sizes degrade gracefully); bricks[4], if present, is
// the stagger: the fraction of a period by which every other course (along y, and every other
// layer along z) is shifted along x; without it 0.5 (running bond); 0 gives a plain
// checker-board grid. Each period starts with its brick part. A point strictly inside a brick
// on all three axes takes cBrick and the call returns 1; in the mortar it takes cSpace and
// returns 0. Other elements of bricks and space are ignored. Sentinel (out untouched) when an
// array is too short or a period is shorter than EPS.
template <class C>
Val<C> wall(C& c) {
  if (c.size(0) < 3 || c.size(1) < 3 || c.size(2) < 3) return c.k(kSentinel);
  Val<C> b[3], p[3];
  auto bad = c.truth(false);
  for (int i = 0; i < 3; ++i) {
    b[i] = fmax_ab(c.elem(1, i), c.k(0.0));
    p[i] = b[i] + fmax_ab(c.elem(2, i), c.k(0.0));
    bad = bad || !(p[i] >= kEps);
  }
  const Val<C> stagger = c.size(1) >= 4 ? c.elem(1, 3) : c.k(0.5);
  Val<C> j, k;
  const Val<C> ly = cell_offset(c.elem(0, 1), p[1], &j), lz = cell_offset(c.elem(0, 2), p[2], &k);
  const Val<C> lx = cell_offset(c.elem(0, 0) + select(odd_integer(j + k), stagger * p[0], c.k(0.0)), p[0]);
  const auto brick = strictly_within(lx, b[0]) && strictly_within(ly, b[1]) && strictly_within(lz, b[2]);
  c.unless(bad, 3, [&] { c.branch(brick, 3, [&] { copy_into(c, 3, 4); }, [&] { copy_into(c, 3, 5); }); });
  return select(bad, c.k(kSentinel), c.num(brick));
}

}  // namespace hfx::lib::gen
