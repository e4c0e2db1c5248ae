// Internal: the interval forms of the native library functions (interval_frep.cpp,
// interval_texture.cpp), attached to lib::functions() by name in library_table.cpp.
// Each returns the range of its function over the argument intervals (see
// lib::IntervalKernel); the evaluator widens the results by an ulp afterwards.
#pragma once
#include <span>
#include <string_view>

#include "ir/interval_math.h"
#include "hfx/library.h"

namespace hfx::lib {

struct IntervalForm {
  std::string_view name;
  IntervalKernel kernel;
};

std::span<const IntervalForm> frep_interval_forms();
std::span<const IntervalForm> texture_interval_forms();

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
