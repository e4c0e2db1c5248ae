// Internal: hfA_LookUpTable, hfA_SmoothLookUpTable and hfA_Spline, written once over the value type
// (generic.h) for the native kernels (texture_blend.cpp) and the compiler's expansions.
// Array sizes are known when compiling, so the sentinel cases are decided there; the row a
// point takes may vary per point, so the expansion computes each candidate and a chain of
// selects picks the kernel's choice (exact at every point; an interval pass keeps the hull of
// the candidates it cannot rule out, and pruning drops the rest). Tables with more candidates
// than the limits below stay native calls.
#pragma once
#include "texture_colours.h"

namespace hfx::lib::gen {

// Most intervals (entries - 1) expanded, and most candidate elements (intervals x size(out)):
// a lookup costs ~4 ops per interval plus 1-4 per element and candidate.
inline constexpr int kMaxTableCandidates = 64;
inline constexpr int kMaxTableElements = 192;

// The arguments (t, out, colors, entries) both lookup tables take: colors in rows of
// size(out), entries[i] <= t < entries[i+1] the interval i that holds t. Row n - 1 of n
// entries outside every interval; colors may hold fewer rows (the last then).
template <class C, class Row>
Val<C> look_up(C& c, Row&& in_interval_row) {
  const int dim = c.size(1), n = c.size(3);
  if (dim <= 0 || n <= 0 || c.size(2) / dim <= 0) return c.k(kSentinel);
  if (!c.expandable(n - 1 <= kMaxTableCandidates && (n - 1) * dim <= kMaxTableElements)) return c.k(0);
  const int rows = c.size(2) / dim;
  auto row = [&](int i) { return i < rows ? i : rows - 1; };
  auto copy_row = [&](int r) {
    for (int k = 0; k < dim; ++k) c.set(1, k, c.elem(2, dim * r + k));
  };
  const Val<C> t = c.value(0);
  c.when(t <= t, 1, [&] {  // NaN t: out is left alone
    c.first(
        n - 1, 1, [&](int i) { return c.elem(3, i) <= t && t < c.elem(3, i + 1); },
        [&](int i) { in_interval_row(t, row, i); }, [&] { copy_row(row(n - 1)); });
  });
  return c.k(1);
}

// hfA_LookUpTable(t, out, colors, entries): row i for entries[i] <= t < entries[i+1].
template <class C>
Val<C> look_up_table(C& c) {
  return look_up(c, [&](Val<C>, auto&& row, int i) {
    for (int k = 0; k < c.size(1); ++k) c.set(1, k, c.elem(2, c.size(1) * row(i) + k));
  });
}

// hfA_SmoothLookUpTable: in interval i, the linear mix of rows i and i+1 by
// w = (t - entries[i])/(entries[i+1] - entries[i]) (> 0 there).
template <class C>
Val<C> smooth_look_up_table(C& c) {
  return look_up(c, [&](Val<C> t, auto&& row, int i) {
    const int dim = c.size(1), r0 = row(i), r1 = row(i + 1);
    const Val<C> e0 = c.elem(3, i), e1 = c.elem(3, i + 1);
    const Val<C> w = (t - e0) / (e1 - e0);
    // A plain Add: neither term is a constant, so nothing folds.
    for (int k = 0; k < dim; ++k) c.set(1, k, add_nz((1 - w) * c.elem(2, dim * r0 + k), w * c.elem(2, dim * r1 + k)));
  });
}

// Most spans (knot rows - 3) expanded, and most candidate elements (spans x size(out)): a
// spline span costs ~7 ops per element with constant knots, ~24 with varying ones.
inline constexpr int kMaxSplineSpans = 64;
inline constexpr int kMaxSplineElements = 64;

// hfA_Spline(out, knots, v, vmin, vmax): Catmull-Rom spline through the knot rows (each of
// size(out) values, at least 4 rows); v in [vmin, vmax] runs from knot 2 to knot n-1 (the
// first and last rows steer the ends); below vmin out = knot 1, above vmax out = knot n; out
// is left alone for NaN v. The sums are the expansion's plain Adds (add_nz).
template <class C>
Val<C> spline(C& c) {
  const int dim = c.size(0);
  if (dim <= 0) return c.k(kSentinel);
  const int nk = c.size(1) / dim;
  if (nk < 4) return c.k(kSentinel);
  const int spans = nk - 3;
  if (!c.expandable(spans <= kMaxSplineSpans && spans * dim <= kMaxSplineElements)) return c.k(0);
  const Val<C> v = c.value(2), vmin = c.value(3), vmax = c.value(4);
  auto knot = [&](int r, int i) { return c.elem(1, dim * r + i); };
  auto copy_row = [&](int r) {
    for (int i = 0; i < dim; ++i) c.set(0, i, knot(r, i));
  };
  c.branch(v < vmin, 0, [&] { copy_row(0); }, [&] {
    c.branch(v > vmax, 0, [&] { copy_row(nk - 1); }, [&] {
      c.when(v <= v, 0, [&] {
        const Val<C> den = vmax - vmin;
        const Val<C> t = select(den > 0, (v - vmin) / den, c.k(0));
        c.span(t * static_cast<double>(nk - 3), spans, 0, [&](int j, Val<C> u) {
          for (int i = 0; i < dim; ++i) {
            const Val<C> k0 = knot(j, i), k1 = knot(j + 1, i), k2 = knot(j + 2, i), k3 = knot(j + 3, i);
            const Val<C> c3 = add_nz(add_nz(-0.5 * k0, 1.5 * k1) - 1.5 * k2, 0.5 * k3);
            const Val<C> c2 = add_nz(k0 - 2.5 * k1, 2.0 * k2) - 0.5 * k3;
            const Val<C> c1 = add_nz(-0.5 * k0, 0.5 * k2);
            c.set(0, i, add_nz(add_nz(add_nz(c3 * u, c2) * u, c1) * u, k1));
          }
        });
      });
    });
  });
  return c.k(1);
}

}  // namespace hfx::lib::gen
