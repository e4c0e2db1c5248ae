// The expansion of hfA_Spline (texture_blend.cpp), written apart from its kernel (the lookup
// tables come from their one definition in library/texture_tables.h). Array sizes are known
// when compiling, so the sentinel cases are decided here; the span a point takes may vary per
// point, so each candidate's value is computed and a chain of selects picks the kernel's choice
// (exact at every point; an interval pass keeps the hull of the candidates it cannot rule
// out, and pruning drops the rest). Tables with more candidates than the limits below stay
// native calls.
#include "lower_internal.h"

namespace hfx::lowering {
namespace {

// Most spans (knot rows - 3) expanded, and most candidate elements (spans x size(out)): a
// spline span costs ~7 ops per element with constant knots, ~24 with varying ones.
constexpr int kMaxCandidates = 64;
constexpr int kMaxSplineElements = 64;

int add(Ops& o, int a, int b) { return o.op(Op::Add, a, b); }  // IEEE a + b (never folded)

// 1 unless v is NaN, as v <= v: unlike Ops::not_nan, which intervals always prove (an
// interval never holds NaN; inf - inf becomes the whole line), this stays undecided on a
// non-degenerate interval, so pruning keeps the NaN case, which here is a value, not an error.
int is_number(Ops& o, int v) { return o.le(v, v); }

// kSentinel with out left alone (unusable arrays).
bool sentinel(Ops& o, std::vector<int>& out, int& result) { return tex_done(o, o.c(lib::kSentinel), &out, result); }

}  // namespace

// hfA_Spline(out, knots, v, vmin, vmax): knot row 0 below vmin, the last above vmax, out
// left alone for NaN v, else the Catmull-Rom segment span = min(floor(xs), nk - 4) (0 for a
// NaN xs) at u = xs - span, xs = t (nk - 3), t = (v - vmin) / (vmax - vmin) (0 if not > 0).
// The span is the largest j <= nk - 4 with xs >= j (floor(xs) >= j exactly then); its
// constant register keeps span = 0 a +0, as the kernel's int, so that u = xs - 0 = xs.
bool lower_a_spline(Ops& o, Args& a, int& result) {
  auto& out = a[0].elements;
  const auto& knots = a[1].elements;
  const int v = a[2].value, vmin = a[3].value, vmax = a[4].value;
  const int dim = static_cast<int>(out.size());
  if (dim <= 0) return sentinel(o, out, result);
  const int nk = static_cast<int>(knots.size()) / dim;
  if (nk < 4) return sentinel(o, out, result);
  const int spans = nk - 3;
  if (spans > kMaxCandidates || spans * dim > kMaxSplineElements) return false;
  auto knot = [&](int r, int i) { return knots[dim * r + i]; };
  const int zero = o.c(0);
  const int den = o.sub(vmax, vmin);
  const int t = o.select(o.gt(den, zero), o.div(o.sub(v, vmin), den), zero);
  const int xs = o.mul(t, o.c(nk - 3));
  std::vector<int> value(dim);
  for (int j = 0; j < spans; ++j) {
    const int take = j == 0 ? -1 : o.ge(xs, o.c(j));
    const int u = o.sub(xs, o.c(j));
    for (int i = 0; i < dim; ++i) {
      const int k0 = knot(j, i), k1 = knot(j + 1, i), k2 = knot(j + 2, i), k3 = knot(j + 3, i);
      const int c3 = add(o, o.sub(add(o, o.mul(o.c(-0.5), k0), o.mul(o.c(1.5), k1)), o.mul(o.c(1.5), k2)),
                         o.mul(o.c(0.5), k3));
      const int c2 = o.sub(add(o, o.sub(k0, o.mul(o.c(2.5), k1)), o.mul(o.c(2.0), k2)), o.mul(o.c(0.5), k3));
      const int c1 = add(o, o.mul(o.c(-0.5), k0), o.mul(o.c(0.5), k2));
      const int p = add(o, o.mul(add(o, o.mul(add(o, o.mul(c3, u), c2), u), c1), u), k1);
      value[i] = j == 0 ? p : o.select(take, p, value[i]);
    }
  }
  const int below = o.lt(v, vmin), above = o.gt(v, vmax), number = is_number(o, v);
  for (int i = 0; i < dim; ++i)
    out[i] = o.select(below, knot(0, i), o.select(above, knot(nk - 1, i), o.select(number, value[i], out[i])));
  return tex_done(o, o.c(1), &out, result);
}

}  // namespace hfx::lowering
