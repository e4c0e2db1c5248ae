// Scalar semantics of every arithmetic op, shared by the evaluator and constant folding
// so that a folded value is exactly the value the evaluator would compute: op_kernels.h's
// kernels dispatched on a run-time op.
#pragma once
#include <cmath>
#include <limits>

#include "hfx/opcodes.h"
#include "ir/op_kernels.h"

namespace hfx::kernels {

inline double truth(double v) { return std::fabs(v) >= kEps ? 1.0 : 0.0; }

// Whether a check (is_check) passes for its operand v.
inline bool check_holds(Op op, double v) {
  if (op == Op::AssertNotNaN) return !std::isnan(v);
  if (op == Op::AssertFinite) return std::fabs(v) <= std::numeric_limits<double>::max();
  return v != 0;  // Op::Assert
}

// HyperFun's b^e (see docs/language.md); err is set on a domain error (the value is then 0).
inline double power(double b, double e, const char*& err) {
  if (const char* m = power_error(b, e)) {
    err = m;
    return 0.0;
  }
  return power_value(b, e);
}

// Unary and binary ops. `err` is set (to a static message) on a domain error.
#define HFX_APPLY_Value(e) \
  case Op::e:              \
    return apply_op<Op::e>(a, b, c, err);
#define HFX_APPLY_Check(e) case Op::e:
#define HFX_APPLY_Special(e) case Op::e:
#define HFX_APPLY(e, n, ar, fl, kind) HFX_APPLY_##kind(e)
// Always inlined: the scalar evaluator's loop is this switch (an out-of-line call per op costs it
// 30-50 %).
HFX_KERNEL double apply(Op op, double a, double b, double c, const char*& err) {
  switch (op) {
    HFX_OPCODES(HFX_APPLY)  // checks and special ops fall through to the error below
    break;
  }
  err = "internal error: not an arithmetic op";
  return 0;
}
#undef HFX_APPLY
#undef HFX_APPLY_Value
#undef HFX_APPLY_Check
#undef HFX_APPLY_Special

}  // namespace hfx::kernels
