// Native library Calls over intervals: marshal the interval registers like the scalar
// evaluator does (call_args.h), run the function's interval form, widen what it returns.
#include "interval_call.h"

#include <vector>

#include "call_args.h"
#include "compile/operands.h"
#include "hfx/library.h"
#include "interval_math.h"

namespace hfx {

using namespace interval_math;

namespace {

bool single_values(const Tape& t, const Instr& in, const Interval* R) {
  bool all = true;
  for_each_reg(t, in, [&](int r) { if (r >= 0) all = all && R[r].lo == R[r].hi; }, [](int) {});
  return all;
}

}  // namespace

bool eval_interval_call(const Tape& t, const Instr& in, Interval* R) {
  const lib::Function& fn = lib::functions()[in.a];
  if (!fn.interval) {
    for_each_reg(t, in, [](int) {}, [&](int r) { if (r >= 0) R[r] = kAll; });
    return true;
  }
  thread_local std::vector<Interval> scratch;
  if (scratch.size() < static_cast<size_t>(in.c)) scratch.resize(in.c);
  lib::IntervalArg args[kMaxCallArgs];
  gather_call_args(t, in, [&](int reg) { return R[reg]; }, scratch.data(), args);
  bool fail = false;
  Interval v;
  if (single_values(t, in, R)) {
    // Every argument is one value: the scalar kernel is exact.
    thread_local std::vector<double> values;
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
  // NaN endpoints mean "unknown"; one ulp outwards covers libm's non-monotone rounding.
  auto clean = [](Interval a) {
    if (std::isnan(a.lo)) a.lo = -kInf;
    if (std::isnan(a.hi)) a.hi = kInf;
    return widen(a);
  };
  if (in.dst >= 0) R[in.dst] = clean(v);
  scatter_call_outputs(t, in, scratch.data(), [&](int reg, Interval value) { R[reg] = clean(value); });
  return fail;
}

}  // namespace hfx
