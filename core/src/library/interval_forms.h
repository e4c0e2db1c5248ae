// Internal: the interval forms of the native library functions (interval_frep.cpp,
// interval_texture.cpp), named in the rows of the library's tables.
// Each returns the range of its function over the argument intervals (see
// lib::IntervalKernel); the evaluator widens the results by an ulp afterwards.
#pragma once
#include "ir/interval_math.h"
#include "hfx/library.h"

namespace hfx::lib {

// The forms, named in the rows of frep_table.h and texture_table.h.
namespace frep_forms {
Interval d_ellipsoid(IntervalArg* a, bool& fail);
Interval d_uni(IntervalArg* a, bool& fail);
Interval d_int(IntervalArg* a, bool& fail);
Interval d_sub(IntervalArg* a, bool& fail);
Interval d_blend_uni(IntervalArg* a, bool& fail);
Interval d_blend_int(IntervalArg* a, bool& fail);
Interval bezier_volume(IntervalArg* a, bool& fail);
Interval conv_arc(IntervalArg* a, bool& fail);
Interval conv_triangle(IntervalArg* a, bool& fail);
Interval conv_mesh(IntervalArg* a, bool& fail);
}  // namespace frep_forms

namespace texture_forms {
Interval union_attr(IntervalArg* a, bool& fail);
Interval spline(IntervalArg* a, bool& fail);
template <bool Smooth>
Interval look_up(IntervalArg* a, bool& fail);
Interval set_attributes(IntervalArg* a, bool& fail);
Interval gradient(IntervalArg* a, bool& fail);
Interval wave(IntervalArg* a, bool& fail);
Interval noise_g(IntervalArg* a, bool& fail);
Interval noise_p(IntervalArg* a, bool& fail);
Interval turbulence(IntervalArg* a, bool& fail);
Interval checker_board(IntervalArg* a, bool& fail);
Interval wall(IntervalArg* a, bool& fail);
Interval circles(IntervalArg* a, bool& fail);
Interval crackles(IntervalArg* a, bool& fail);
Interval rgb_to_hsv(IntervalArg* a, bool& fail);
Interval hsv_to_rgb(IntervalArg* a, bool& fail);
Interval rgb_to_hls(IntervalArg* a, bool& fail);
Interval hls_to_rgb(IntervalArg* a, bool& fail);
Interval convert(IntervalArg* a, bool& fail);  // the Lab / OkLab conversions
Interval mix(IntervalArg* a, bool& fail);
Interval blend_union(IntervalArg* a, bool& fail);
Interval clamp(IntervalArg* a, bool& fail);
Interval color_lut_1d(IntervalArg* a, bool& fail);
}  // namespace texture_forms

namespace iform {

using namespace interval_math;

// Every element of every real and array argument of `params` lies within +-limit: the
// formulas of a kernel whose only errors are NaN from overflow (inf - inf) cannot fail then.
inline bool tame(const IntervalArg* a, const char* params, double limit) {
  for (int i = 0; params[i]; ++i) {
    if (params[i] == 'r') {
      if (!(a[i].value.lo >= -limit && a[i].value.hi <= limit)) return false;
    } else if (params[i] != 's') {
      for (int k = 0; k < a[i].size; ++k)
        if (!(a[i].data[k].lo >= -limit && a[i].data[k].hi <= limit)) return false;
    }
  }
  return true;
}

// Range of (1 - w) p + w q over intervals: linear in each of w, p and q, so extreme at the
// corners.
inline Interval lerp(Interval w, Interval p, Interval q) {
  Interval r{kInf, -kInf};
  for (double wv : {w.lo, w.hi})
    for (double pv : {p.lo, p.hi})
      for (double qv : {q.lo, q.hi}) {
        double v = (1 - wv) * pv + wv * qv;
        r = {std::min(r.lo, v), std::max(r.hi, v)};
      }
  // The kernels write the mix in other orders (p + w (q - p)): room for their rounding.
  double m = std::max({std::fabs(p.lo), std::fabs(p.hi), std::fabs(q.lo), std::fabs(q.hi)});
  return {r.lo - 4e-16 * m, r.hi + 4e-16 * m};
}

// The R-union x + y + sqrt(x^2 + y^2) and R-intersection x + y - sqrt(x^2 + y^2) are
// non-decreasing in both; near 0 they cancel, so the room for rounding is absolute.
inline Interval r_setop(Interval x, Interval y, bool uni) {
  auto f = [uni](double a, double b) { return uni ? a + b + std::hypot(a, b) : a + b - std::hypot(a, b); };
  const double tol = 8e-16 * (std::max(std::fabs(x.lo), std::fabs(x.hi)) + std::max(std::fabs(y.lo), std::fabs(y.hi)));
  return {f(x.lo, y.lo) - tol, f(x.hi, y.hi) + tol};
}

// The empty interval, grown by hull() as branches turn out to be reachable.
inline constexpr Interval kNone{kInf, -kInf};

}  // namespace iform
}  // namespace hfx::lib
