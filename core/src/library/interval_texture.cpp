// Interval forms of the hfA_* texturing functions that stay native calls. The values that
// decide geometry (returned numbers, errors) are tight; colours written to 'w' arrays are
// bounded by the rows or colours they can come from, or left unbounded where a colour space
// conversion has no simple range.
#include <cmath>
#include <strings.h>

#include <vector>

#include "color_lut.h"
#include "interval_forms.h"
#include "texture.h"

namespace hfx::lib::texture_forms {

using namespace iform;

constexpr double kTame = 1e30;  // far below where the colour formulas could overflow

// out[k] may keep its old value or take `v`.
void may_set(IntervalArg& out, int k, Interval v, bool keep_possible) {
  out.data[k] = keep_possible ? hull(out.data[k], v) : v;
}

// Conversions with no simple range: the written elements are unknown (but the kernel
// cannot fail for tame input).
void unknown_colour(IntervalArg& out, int n) {
  for (int k = 0; k < n && k < out.size; ++k) out.data[k] = kAll;
}

// ---- hfA_Union(f1, f2, out, c1, c2, mode)
Interval union_attr(IntervalArg* a, bool& fail) {
  const Interval f1 = a[0].value, f2 = a[1].value;
  IntervalArg &out = a[2], &c1 = a[3], &c2 = a[4];
  fail |= !tame(a, "rrwaar", 1e300);
  // f1 + f2 + hypot(f1, f2) is non-decreasing in both.
  const Interval u = r_setop(f1, f2, true);
  if (!out.data || !(u.hi > -kEps)) return u;
  bool keep = u.lo <= -kEps;  // outside the union: out untouched
  std::vector<Interval> v(out.size, kNone);
  auto copy_from = [&](const IntervalArg& c) {
    for (int k = 0; k < out.size; ++k) v[k] = k < c.size ? hull(v[k], c.data[k]) : hull(v[k], out.data[k]);
  };
  if (f1.hi >= 0 && f2.lo < 0) copy_from(c1);
  if (f2.hi >= 0 && f1.lo < 0) copy_from(c2);
  if ((f1.hi >= 0 && f2.hi >= 0) || (f1.lo < 0 && f2.lo < 0)) {
    const Interval m = a[5].value;
    if (!(m.lo > -1e6 && m.hi < 1e6)) keep = true;
    const long lo = std::lround(std::max(m.lo, -1e6)), hi = std::lround(std::min(m.hi, 1e6));
    if (lo < 0 || hi > 5) keep = true;
    for (long mode = std::max(lo, 0L); mode <= std::min(hi, 5L); ++mode) {
      if (mode == 0) copy_from(c1);
      if (mode == 1) copy_from(c2);
      if (mode < 2) continue;
      const int n = std::min({out.size, c1.size, c2.size});
      for (int k = 0; k < out.size; ++k) {
        if (k >= n) {
          v[k] = hull(v[k], out.data[k]);
          continue;
        }
        const Interval p = c1.data[k], q = c2.data[k];
        const Interval r = mode == 2 ? add(p, q) : mode == 3 ? min(p, q) : mode == 4 ? max(p, q) : sub(p, q);
        v[k] = hull(v[k], r);
      }
    }
  }
  for (int k = 0; k < out.size; ++k)
    out.data[k] = keep ? hull(out.data[k], v[k]) : (v[k].lo <= v[k].hi ? v[k] : out.data[k]);
  return u;
}

// ---- hfA_Spline(out, knots, v, vmin, vmax)
Interval spline(IntervalArg* a, bool& fail) {
  IntervalArg &out = a[0], &knots = a[1];
  const Interval v = a[2].value, vmin = a[3].value, vmax = a[4].value;
  const int dim = out.size;
  if (!out.data || !knots.data || dim <= 0 || knots.size / dim < 4) return point(kSentinel);
  fail |= !tame(a, "warrr", 1e100);
  const int nk = knots.size / dim;
  std::vector<Interval> r(dim, kNone);
  auto row = [&](int i) {
    for (int k = 0; k < dim; ++k) r[k] = hull(r[k], knots.data[dim * i + k]);
  };
  if (v.lo < vmin.hi) row(0);
  if (v.hi > vmax.lo) row(nk - 1);
  if (v.hi >= vmin.lo && v.lo <= vmax.hi) {
    // t = (v - vmin)/(vmax - vmin) in [0, 1] here (0 for an empty range).
    const Interval den = sub(vmax, vmin);
    Interval t = den.lo > 0 ? div(sub(v, vmin), den) : Interval{0, 1};
    t = {std::clamp(t.lo, 0.0, 1.0), std::clamp(t.hi, 0.0, 1.0)};
    const Interval xs = scale(t, nk - 3);
    const int s_lo = std::clamp(static_cast<int>(std::floor(xs.lo)), 0, nk - 4);
    const int s_hi = std::clamp(static_cast<int>(std::floor(xs.hi)), 0, nk - 4);
    for (int span = s_lo; span <= s_hi; ++span) {
      const Interval u = {std::clamp(xs.lo - span, 0.0, 1.0), std::clamp(xs.hi - span, 0.0, 1.0)};
      for (int k = 0; k < dim; ++k) {
        const Interval k0 = knots.data[dim * span + k], k1 = knots.data[dim * (span + 1) + k];
        const Interval k2 = knots.data[dim * (span + 2) + k], k3 = knots.data[dim * (span + 3) + k];
        const Interval c3 = add(add(scale(k0, -0.5), scale(k1, 1.5)), add(scale(k2, -1.5), scale(k3, 0.5)));
        const Interval c2 = add(add(k0, scale(k1, -2.5)), add(scale(k2, 2.0), scale(k3, -0.5)));
        const Interval c1 = add(scale(k0, -0.5), scale(k2, 0.5));
        const Interval p = add(mul(add(mul(add(mul(c3, u), c2), u), c1), u), k1);
        r[k] = hull(r[k], widen(p, 1e-14));
      }
    }
  }
  for (int k = 0; k < dim; ++k) out.data[k] = r[k];
  return point(1);
}

// ---- the lookup tables (t, out, colors, entries)
template <bool Smooth>
Interval look_up(IntervalArg* a, bool& fail) {
  const Interval t = a[0].value;
  IntervalArg &out = a[1], &colors = a[2], &e = a[3];
  const int dim = out.size;
  if (!out.data || !colors.data || !e.data || dim <= 0 || e.size <= 0 || colors.size / dim <= 0)
    return point(kSentinel);
  fail |= !tame(a, "rwaa", 1e300);
  const int rows = colors.size / dim;
  auto row = [&](int i) { return i < rows ? i : rows - 1; };
  std::vector<Interval> r(dim, kNone);
  auto put = [&](int i) {
    for (int k = 0; k < dim; ++k) r[k] = hull(r[k], colors.data[dim * row(i) + k]);
  };
  bool surely_inside = false;  // every t lies in some e[i] <= t < e[i+1]
  for (int i = 0; i + 1 < e.size; ++i) {
    if (!(t.hi >= e.data[i].lo && t.lo < e.data[i + 1].hi)) continue;
    if (e.data[i].hi <= t.lo && t.hi < e.data[i + 1].lo) surely_inside = true;
    if (!Smooth) {
      put(i);
      continue;
    }
    // w = (t - e[i]) / (e[i+1] - e[i]) in [0, 1) on this branch.
    Interval w = {0, 1};
    const Interval den = sub(e.data[i + 1], e.data[i]);
    if (den.lo > 0) {
      const Interval q = div(sub(t, e.data[i]), den);
      w = {std::clamp(q.lo, 0.0, 1.0), std::clamp(q.hi, 0.0, 1.0)};
    }
    for (int k = 0; k < dim; ++k)
      r[k] = hull(r[k], lerp(w, colors.data[dim * row(i) + k], colors.data[dim * row(i + 1) + k]));
  }
  if (!surely_inside) put(e.size - 1);
  for (int k = 0; k < dim; ++k) out.data[k] = r[k];
  return point(1);
}

// ---- hfA_SetAttributes(f, s, s1)
Interval set_attributes(IntervalArg* a, bool& fail) {
  fail |= !tame(a, "rwa", 1e300);
  const Interval f = a[0].value;
  if (f.hi >= 0 && a[1].data && a[2].data)
    for (int k = 0; k < std::min(a[1].size, a[2].size); ++k) may_set(a[1], k, a[2].data[k], f.lo < 0);
  return point(1);
}

// ---- hfA_Gradient(v, c1, c2, vmin, vmax) = (1 - t) c1 + t c2, t clamped to [0, 1]
Interval gradient(IntervalArg* a, bool& fail) {
  fail |= !tame(a, "rrrrr", 1e300);
  const Interval v = a[0].value, vmin = a[3].value, vmax = a[4].value;
  const Interval den = sub(vmax, vmin);
  Interval t = {0, 1};
  if (den.lo > 0 || den.hi < 0) {
    const Interval q = div(sub(v, vmin), den);
    t = {std::clamp(q.lo, 0.0, 1.0), std::clamp(q.hi, 0.0, 1.0)};
  }
  return lerp(t, a[1].value, a[2].value);
}

// ---- hfA_Wave(v, c1, c2, freq) = lo + t (hi - lo), t = (1 + sin(freq v))/2
Interval wave(IntervalArg* a, bool& fail) {
  fail |= !tame(a, "rrrr", 1e150);
  const Interval s = sin_range(mul(a[3].value, a[0].value));
  const Interval t = {std::max(0.0, 0.5 * (1 + s.lo) - 1e-16), std::min(1.0, 0.5 * (1 + s.hi) + 1e-16)};
  return lerp(t, min(a[1].value, a[2].value), max(a[1].value, a[2].value));
}

// ---- noise: Gardner's series by its formula, bounded by [-c, c]; Perlin and turbulence
// by their known ranges.
Interval noise_g(IntervalArg* a, bool& fail) {
  if (!a[0].data || a[0].size < 3) return point(kSentinel);
  fail |= !tame(a, "arr", 1e300);
  const Interval freq = a[1].value, phase = a[2].value;
  Interval f[3], s[3];
  for (int i = 0; i < 3; ++i) f[i] = mul(freq, a[0].data[i]), s[i] = sin_range(f[i]);
  const double a1d = 1.0 / 1.17;
  auto second = [&](Interval fi, Interval sj) {
    return scale(sin_range(add(scale(fi, 1 / 1.35), mul(phase, sj))), a1d);
  };
  const Interval p = mul(mul(add(s[0], second(f[0], s[2])), add(s[1], second(f[1], s[0]))), add(s[2], second(f[2], s[1])));
  const double c = std::pow(2.17 / 1.17, 3);
  const Interval ss = {std::max(p.lo, -c), std::min(p.hi, c)};
  return widen({(ss.lo + c) / (2 * c), (ss.hi + c) / (2 * c)}, 1e-15, 1e-15);
}

Interval noise_p(IntervalArg* a, bool&) {
  if (!a[0].data || a[0].size < 3) return point(kSentinel);
  return {0, 1};
}

Interval turbulence(IntervalArg* a, bool&) {
  if (!a[0].data || a[0].size < 3) return point(kSentinel);
  if (a[1].value.hi < 1) return point(0);
  return {0, 2};  // sum of terms <= 1/f over f >= 1 halving: below 2/f_last <= 2
}

// ---- patterns: the returned value is fixed (or brick / mortar); out takes one of the
// colours offered.
void copy_choices(IntervalArg& out, const IntervalArg& c1, const IntervalArg& c2) {
  if (!out.data) return;
  for (int k = 0; k < out.size; ++k) {
    Interval v = kNone;
    for (const IntervalArg* c : {&c1, &c2}) v = hull(v, c->data && k < c->size ? c->data[k] : out.data[k]);
    out.data[k] = v;
  }
}

Interval checker_board(IntervalArg* a, bool& fail) {
  const IntervalArg &x = a[0], &blk = a[1], &gap = a[2];
  if (x.size < 3 || blk.size < 3 || gap.size < 3) return point(kSentinel);
  fail |= !tame(a, "aaawaa", 1e300);
  if (a[4].size != a[5].size) return point(1);
  bool maybe_bad = false, surely_bad = false;
  for (int i = 0; i < 3; ++i) {
    const Interval p = add(blk.data[i], gap.data[i]);
    maybe_bad |= !(p.lo > 0);
    surely_bad |= !(p.hi > 0);
  }
  if (surely_bad) return point(kSentinel);
  copy_choices(a[3], a[4], a[5]);
  return maybe_bad ? Interval{kSentinel, 1} : point(1);
}

Interval wall(IntervalArg* a, bool& fail) {
  const IntervalArg &x = a[0], &bricks = a[1], &space = a[2];
  if (x.size < 3 || bricks.size < 3 || space.size < 3) return point(kSentinel);
  fail |= !tame(a, "aaawaa", 1e300);
  bool maybe_bad = false, surely_bad = false;
  for (int i = 0; i < 3; ++i) {
    const Interval p = add(max(bricks.data[i], point(0)), max(space.data[i], point(0)));
    maybe_bad |= !(p.lo >= kEps);
    surely_bad |= !(p.hi >= kEps);
  }
  if (surely_bad) return point(kSentinel);
  copy_choices(a[3], a[4], a[5]);
  return maybe_bad ? Interval{kSentinel, 1} : Interval{0, 1};
}

// Circles and Crackles: a colour row chosen by a value the thresholds classify.
Interval select_row(IntervalArg& out, const IntervalArg& colors, const IntervalArg& thr) {
  if (!out.data || !colors.data || !thr.data || out.size <= 0 || thr.size <= 0 || colors.size / out.size <= 0)
    return point(kSentinel);
  const int rows = colors.size / out.size;
  for (int k = 0; k < out.size; ++k) {
    Interval v = kNone;
    for (int r = 0; r < rows && r < thr.size; ++r) v = hull(v, colors.data[out.size * r + k]);
    out.data[k] = v;
  }
  return point(1);
}

Interval circles(IntervalArg* a, bool& fail) {
  if (a[0].size < 3) return point(kSentinel);
  fail |= !tame(a, "awaa", 1e300);
  return select_row(a[1], a[2], a[3]);
}

Interval crackles(IntervalArg* a, bool& fail) {
  if (a[0].size < 3) return point(kSentinel);
  fail |= !tame(a, "awraa", 1e300);
  return select_row(a[1], a[3], a[4]);
}

// ---- colour models
Interval rgb_to_hsv(IntervalArg* a, bool& fail) {
  const IntervalArg& in = a[0];
  IntervalArg& out = a[1];
  if (in.size < 3 || !out.data) return point(kSentinel);
  fail |= !tame(a, "aw", kTame);
  const Interval r = in.data[0], g = in.data[1], b = in.data[2];
  const bool gamut = r.lo >= 0 && g.lo >= 0 && b.lo >= 0;
  // The hue is not wrapped (texture_color.cpp): 60 (g - b)/d in [-60, 60] where red is
  // largest, [60, 180] for green, [180, 300] for blue (|g - b| <= d, also in rounding).
  const Interval v[3] = {{-60, 300}, gamut ? Interval{0, 1} : kAll, max(r, max(g, b))};
  for (int k = 0; k < 3 && k < out.size; ++k) out.data[k] = v[k];
  return point(1);
}

Interval hsv_to_rgb(IntervalArg* a, bool& fail) {
  const IntervalArg& in = a[0];
  IntervalArg& out = a[1];
  if (in.size < 3 || !out.data) return point(kSentinel);
  fail |= !tame(a, "aw", kTame);
  // (1 - s + s ramp) v with each channel's ramp in [0, 1]: linear in ramp.
  const Interval s = in.data[1], v = in.data[2];
  const Interval lo = sub(point(1), s);  // ramp 0
  const Interval hi = point(1);          // ramp 1: 1 - s + s
  const Interval ch = widen(mul(hull(lo, hi), v), 1e-15, 0);
  for (int k = 0; k < 3 && k < out.size; ++k) out.data[k] = ch;
  return point(1);
}

Interval rgb_to_hls(IntervalArg* a, bool& fail) {
  const IntervalArg& in = a[0];
  IntervalArg& out = a[1];
  if (in.size < 3 || !out.data) return point(kSentinel);
  fail |= !tame(a, "aw", kTame);
  const Interval r = in.data[0], g = in.data[1], b = in.data[2];
  const Interval l = scale(add(max(r, max(g, b)), min(r, min(g, b))), 0.5);
  const bool gamut = r.lo >= 0 && g.lo >= 0 && b.lo >= 0 && r.hi <= 1 && g.hi <= 1 && b.hi <= 1;
  const Interval v[3] = {{0, 360}, l, gamut ? Interval{0, 1} : kAll};
  for (int k = 0; k < 3 && k < out.size; ++k) out.data[k] = v[k];
  return point(1);
}

Interval hls_to_rgb(IntervalArg* a, bool& fail) {
  const IntervalArg& in = a[0];
  IntervalArg& out = a[1];
  if (in.size < 3 || !out.data) return point(kSentinel);
  fail |= !tame(a, "aw", kTame);
  // Each channel is m1 + (m2 - m1) ramp, ramp in [0, 1]: between m1 and m2 (or l for s = 0).
  const Interval l = in.data[1], s = in.data[2];
  Interval m2 = kNone;
  if (l.lo <= 0.5) m2 = hull(m2, mul(l, add(point(1), s)));
  if (l.hi > 0.5) m2 = hull(m2, sub(add(l, s), mul(l, s)));
  const Interval m1 = sub(scale(l, 2), m2);
  const Interval ch = widen(hull(hull(m1, m2), l), 1e-15, 0);
  for (int k = 0; k < 3 && k < out.size; ++k) out.data[k] = ch;
  return point(1);
}

// Lab and Oklab: no simple range.
Interval convert(IntervalArg* a, bool& fail) {
  if (a[0].size < 3 || a[1].size < 3) return point(kSentinel);
  fail |= !tame(a, "aw", kTame);
  unknown_colour(a[1], 3);
  return point(1);
}

bool is_rgb(const char* text) { return text && strcasecmp(text, "RGB") == 0; }

// The colours out takes in hfA_Mix and hfA_BlendUnion: c1 mixed with c2 by w.
void mix_colours(IntervalArg& out, const IntervalArg& c1, const IntervalArg& c2, Interval w, const char* space,
                 bool& fail) {
  if (!out.data || !c1.data || !c2.data) return;
  const int n = std::min({out.size, c1.size, c2.size});
  int first = 0;
  if (!is_rgb(space)) {
    if (n < 3) {
      fail = true;  // the kernel's error for every point
      return;
    }
    unknown_colour(out, 3);
    first = 3;
  }
  for (int k = first; k < n; ++k) out.data[k] = lerp(w, c1.data[k], c2.data[k]);
}

Interval mix(IntervalArg* a, bool& fail) {
  fail |= !tame(a, "waars", kTame);
  const Interval t = a[3].value;
  const Interval w = {std::clamp(t.lo, 0.0, 1.0), std::clamp(t.hi, 0.0, 1.0)};
  mix_colours(a[0], a[1], a[2], w, a[4].text, fail);
  return w;
}

Interval blend_union(IntervalArg* a, bool& fail) {
  fail |= !tame(a, "rrwaarrrs", kTame);
  const Interval f1 = a[0].value, f2 = a[1].value, a0 = a[5].value, a1 = a[6].value, a2 = a[7].value;
  if (!(a1.lo > 0 || a1.hi < 0) || !(a2.lo > 0 || a2.hi < 0)) fail = true;  // "a1 or a2 is zero"
  // R-union (non-decreasing in both) plus a0 / (1 + (f1/a1)^2 + (f2/a2)^2), the latter in
  // a0 * (0, 1].
  const Interval u = r_setop(f1, f2, true);
  const Interval den = add(point(1), add(square(div(f1, a1)), square(div(f2, a2))));
  const Interval inv = finite(den) ? Interval{1 / den.hi, 1 / den.lo} : Interval{0, 1};
  const Interval v = widen(add(u, mul(a0, inv)), 1e-15, 0);
  mix_colours(a[2], a[3], a[4], {0, 1}, a[8].text, fail);
  return v;
}

// ---- hfA_Clamp(f, a, b) = fmin(fmax(f, a), b): non-decreasing in each argument.
Interval clamp(IntervalArg* a, bool&) {
  const Interval f = a[0].value, lo = a[1].value, hi = a[2].value;
  return {std::fmin(std::fmax(f.lo, lo.lo), hi.lo), std::fmin(std::fmax(f.hi, lo.hi), hi.hi)};
}

// hfA_ColorLut1D: the smallest and largest entries between the ones the clamped input range
// reaches (a NaN input reads the first entry, so a range that may be NaN includes it).
Interval color_lut_1d(IntervalArg* a, bool& fail) {
  const ColorLut* found = color_lut(a[1].text);
  if (!found) return fail = true, Interval{-HUGE_VAL, HUGE_VAL};
  if (found->half_domain) return {found->lo, found->hi};  // every entry a lookup may read
  const std::vector<double>* lut = &found->table;
  const double last = static_cast<double>(lut->size() - 1);
  const Interval v = a[0].value;
  const bool may_nan = !(v.lo <= v.hi);
  const double lo = may_nan ? 0.0 : std::fmin(std::fmax(v.lo, 0.0), 1.0) * last;
  const double hi = may_nan ? last : std::fmin(std::fmax(v.hi, 0.0), 1.0) * last;
  const size_t i0 = static_cast<size_t>(std::floor(lo)), i1 = static_cast<size_t>(std::ceil(hi));
  Interval r{(*lut)[i0], (*lut)[i0]};
  for (size_t i = i0 + 1; i <= i1 && i < lut->size(); ++i) r.lo = std::fmin(r.lo, (*lut)[i]), r.hi = std::fmax(r.hi, (*lut)[i]);
  if (may_nan) r.lo = std::fmin(r.lo, (*lut)[0]), r.hi = std::fmax(r.hi, (*lut)[0]);
  return r;
}

template Interval look_up<false>(IntervalArg* a, bool& fail);
template Interval look_up<true>(IntervalArg* a, bool& fail);

}  // namespace hfx::lib::texture_forms
