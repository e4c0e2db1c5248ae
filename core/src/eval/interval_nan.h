// What the interval evaluator's general path (interval.cpp) and its four-wide path
// (interval_eval4.cpp) share: the ranges' ends, and where NaN appears.
#pragma once
#include <cmath>

#include "hfx/interval.h"
#include "ir/interval_math.h"

namespace hfx::interval_nan {

using namespace interval_math;

// A NaN end (inf - inf) becomes the whole line on that side.
inline Interval finite_or_whole(Interval o) {
  if (std::isnan(o.lo)) o.lo = -kInf;
  if (std::isnan(o.hi)) o.hi = kInf;
  return o;
}

// --- Where NaN appears ------------------------------------------------------------------
// Ranges hold no NaN, so beside each register a flag says whether it may be NaN at some
// point of the box (the range then bounds the values that are not). These say where an op
// makes NaN out of operands that are not NaN, exactly by the IEEE rules for the ranges'
// ends (a range holds +-inf only as an end); NaN operands are handled per op, by the
// point semantics in kernels.h (comparisons and truth give 0 for NaN, so do not pass it on).
inline bool holds(Interval a, double v) { return a.lo <= v && v <= a.hi; }
inline bool may_be_inf(Interval a) { return (a.lo == -kInf) | (a.hi == kInf); }
// inf + -inf
inline bool add_nan(Interval a, Interval b) { return ((a.hi == kInf) & (b.lo == -kInf)) | ((a.lo == -kInf) & (b.hi == kInf)); }
// inf - inf
inline bool sub_nan(Interval a, Interval b) { return ((a.hi == kInf) & (b.hi == kInf)) | ((a.lo == -kInf) & (b.lo == -kInf)); }
// 0 * inf
inline bool mul_nan(Interval a, Interval b) { return (holds(a, 0) & may_be_inf(b)) | (holds(b, 0) & may_be_inf(a)); }
// A value that may be NaN, seen by truth(): NaN is not >= EPS, so it counts as 0.
inline Interval truth_of(Interval t, bool nan) { return nan ? hull(t, point(0)) : t; }

}  // namespace hfx::interval_nan
