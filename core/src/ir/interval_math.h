// Interval arithmetic helpers shared by the interval evaluator (interval.cpp) and the
// interval forms of the library functions (src/library/interval_*.cpp).
// Every result contains f(v) for every v in the arguments; endpoints of functions that
// libm rounds are widened by widen() at the end of an op or kernel, not here.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

#include "hfx/interval.h"

namespace hfx::interval_math {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Interval kAll{-kInf, kInf};
constexpr Interval kBool{0, 1};

inline Interval hull(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }
inline Interval point(double v) { return {v, v}; }
inline bool is_point(Interval a) { return a.lo == a.hi; }
inline bool finite(Interval a) { return std::isfinite(a.lo) && std::isfinite(a.hi); }

// Products of endpoints; 0 * inf is taken as 0 (the limit inside a bounded box).
inline double mul0(double a, double b) { return (a == 0 || b == 0) ? 0.0 : a * b; }
inline Interval mul(Interval a, Interval b) {
  double p[4] = {mul0(a.lo, b.lo), mul0(a.lo, b.hi), mul0(a.hi, b.lo), mul0(a.hi, b.hi)};
  return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}
inline Interval square(Interval a) {
  if (a.lo >= 0) return {a.lo * a.lo, a.hi * a.hi};
  if (a.hi <= 0) return {a.hi * a.hi, a.lo * a.lo};
  return {0, std::max(a.lo * a.lo, a.hi * a.hi)};
}
inline Interval abs(Interval a) {
  if (a.lo >= 0) return a;
  if (a.hi <= 0) return {-a.hi, -a.lo};
  return {0, std::max(-a.lo, a.hi)};
}
inline Interval add(Interval a, Interval b) { return {a.lo + b.lo, a.hi + b.hi}; }
inline Interval sub(Interval a, Interval b) { return {a.lo - b.hi, a.hi - b.lo}; }
inline Interval neg(Interval a) { return {-a.hi, -a.lo}; }
inline Interval scale(Interval a, double k) { return k >= 0 ? Interval{a.lo * k, a.hi * k} : Interval{a.hi * k, a.lo * k}; }
// a / b; all of the reals when b may be 0.
inline Interval div(Interval a, Interval b) {
  if (!(b.lo > 0 || b.hi < 0)) return kAll;
  double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
  return {*std::min_element(q, q + 4), *std::max_element(q, q + 4)};
}
// sqrt of the non-negative part (the caller decides what a negative argument means).
inline Interval sqrt_pos(Interval a) { return {std::sqrt(std::max(a.lo, 0.0)), std::sqrt(std::max(a.hi, 0.0))}; }
inline Interval min(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)}; }
inline Interval max(Interval a, Interval b) { return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)}; }

// Range of sin or cos over [lo, hi]: the endpoint values, and +-1 where a peak lies
// inside (`peak` is where the function is 1: pi/2 for sin, 0 for cos).
template <class F>
Interval periodic_range(Interval a, F f, double peak) {
  if (!(a.hi - a.lo < 2 * M_PI)) return {-1, 1};
  double lo = std::min(f(a.lo), f(a.hi)), hi = std::max(f(a.lo), f(a.hi));
  double k = std::ceil((a.lo - peak) / (2 * M_PI));
  if (peak + 2 * M_PI * k <= a.hi) hi = 1;
  k = std::ceil((a.lo - peak + M_PI) / (2 * M_PI));
  if (peak - M_PI + 2 * M_PI * k <= a.hi) lo = -1;
  return {lo, hi};
}
inline Interval sin_range(Interval a) { return periodic_range(a, [](double v) { return std::sin(v); }, M_PI / 2); }
inline Interval cos_range(Interval a) { return periodic_range(a, [](double v) { return std::cos(v); }, 0.0); }
template <class F>
Interval monotone(Interval a, F f) {
  return {f(a.lo), f(a.hi)};
}

// Outwards by a relative `rel` plus an absolute `abs_tol`: room for the rounding of a
// formula evaluated in a different order (or by a different algorithm) than the kernel.
// An end at the far infinity (lo = +inf: every value overflowed) steps to the largest
// double (inf - inf would make it NaN).
inline Interval widen(Interval a, double rel = 2.3e-16, double abs_tol = 5e-324) {
  constexpr double kMax = std::numeric_limits<double>::max();
  return {a.lo == kInf ? kMax : a.lo - std::fabs(a.lo) * rel - abs_tol,
          a.hi == -kInf ? -kMax : a.hi + std::fabs(a.hi) * rel + abs_tol};
}

}  // namespace hfx::interval_math
