// Native library Calls over intervals: marshal the interval registers like the scalar
// evaluator does (call_args.h), run the function's interval form, widen what it returns.
#include "interval_call.h"

#include <vector>

#include "ir/call_args.h"
#include "ir/operands.h"
#include "hfx/library.h"
#include "ir/interval_math.h"

namespace hfx {

using namespace interval_math;

namespace {

bool single_values(const Tape& t, const Instr& in, const Interval* R) {
  bool all = true;
  for_each_reg(t, in, [&](int r) { if (r >= 0) all = all && R[r].lo == R[r].hi; }, [](int) {});
  return all;
}

}  // namespace

bool eval_interval_call(const Tape& t, const Instr& in, Interval* R, uint8_t* nan) {
  const lib::Function& fn = lib::functions()[in.a];
  // A check that a guard may mask (0 somewhere in the box; a NaN guard arms it) lets the
  // call's 'w' outputs through as the kernel left them, NaN included, and its value as 0.
  const bool maskable =
      in.guard == kGuardNever || (in.guard >= 0 && R[in.guard].lo <= 0 && R[in.guard].hi >= 0);
  thread_local std::vector<Interval> scratch;
  if (scratch.size() < static_cast<size_t>(in.c)) scratch.resize(in.c);
  lib::IntervalArg args[kMaxCallArgs];
  bool nan_in = false;
  gather_call_args(t, in, [&](int reg) { nan_in = nan_in || nan[reg]; return R[reg]; }, scratch.data(), args);
  if (!fn.interval || nan_in) {
    // No form, or an argument that may be NaN (which the forms do not see: the kernel may
    // turn it into any value or an error): anything, NaN included, and may fail.
    for_each_reg(t, in, [](int) {}, [&](int r) { if (r >= 0) R[r] = kAll, nan[r] = 1; });
    return true;
  }
  bool fail = false;
  Interval v;
  bool exact = single_values(t, in, R);
  thread_local std::vector<double> values;
  if (exact) {
    // Every argument is one value: the scalar kernel is exact.
    if (values.size() < static_cast<size_t>(in.c)) values.resize(in.c);
    lib::Arg point_args[kMaxCallArgs];
    gather_call_args(t, in, [&](int reg) { return R[reg].lo; }, values.data(), point_args);
    lib::Status status;
    v = point(fn.kernel(point_args, status));
    fail = status.error != nullptr;
    for (int i = 0; i < in.c; ++i) scratch[i] = point(values[i]);
  } else {
    v = fn.interval(args, fail);
  }
  if (fail && maskable) v = hull(v, point(0));
  // NaN endpoints mean "unknown"; one ulp outwards covers libm's non-monotone rounding.
  auto clean = [](Interval a) {
    if (std::isnan(a.lo)) a.lo = -kInf;
    if (std::isnan(a.hi)) a.hi = kInf;
    return widen(a);
  };
  // The table's guard makes a NaN value an error (library_table.cpp, texture_table.cpp):
  // the value is never NaN. The 'w' outputs are checked too where the error is raised;
  // where it may be masked they may be NaN (exactly known for single values).
  if (in.dst >= 0) R[in.dst] = clean(v), nan[in.dst] = 0;
  scatter_call_outputs(t, in, scratch.data(), [&](int reg, Interval value) {
    R[reg] = clean(value);
    nan[reg] = exact ? std::isnan(value.lo) : fail && maskable;
  });
  return fail;
}

}  // namespace hfx
