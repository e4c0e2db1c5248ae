// Internal to the library-call expansions (lower*.cpp): a small op builder and the
// checks every expansion shares. Each expansion mirrors its kernel's arithmetic exactly.
#pragma once
#include <limits>
#include <utility>
#include <vector>

#include "hfx/color_transform.h"
#include "hfx/library.h"
#include "ir/emitter.h"
#include "lower.h"

namespace hfx::lowering {

// Emits ops under the call's guard and location; helpers are named after the C++ they mirror.
struct Ops {
  Emitter& em;
  int guard, loc;
  bool failed = false;  // an error that is certain at compile time: leave the call native
  const ColorTransform* colour = nullptr;  // the model's colour space, for the COLOUR rows

  int c(double v) { return em.constant(v); }
  int op(Op o, int a, int b = -1, int cc = -1) { return em.op(o, a, b, cc, guard, loc); }
  // IEEE a + b. The emitter folds 0 + b to b, which differs for b = -0 (0 + -0 = +0), so a
  // constant 0 operand becomes a select; add_nz is for terms that are never -0 (squares, sums
  // of them, positive kernels), where the folding is exact.
  int add(int a, int b) {
    double v;
    if (em.is_const(b, &v) && v == 0) std::swap(a, b);
    if (em.is_const(a, &v) && v == 0 && !em.is_const(b)) return select(exactly(b, c(0)), c(0), b);
    return op(Op::Add, a, b);
  }
  int add_nz(int a, int b) { return op(Op::Add, a, b); }
  int sub(int a, int b) { return op(Op::Sub, a, b); }
  int mul(int a, int b) { return op(Op::Mul, a, b); }
  int div(int a, int b) { return op(Op::DivRaw, a, b); }  // IEEE a / b
  int sq(int a) { return op(Op::Square, a); }              // a * a
  int sqrt(int a) { return op(Op::SqrtRaw, a); }           // std::sqrt
  int pow(int a, int b) { return op(Op::PowRaw, a, b); }   // std::pow
  int neg(int a) { return op(Op::Neg, a); }
  int abs(int a) { return op(Op::Abs, a); }
  int lt(int a, int b) { return op(Op::Lt, a, b); }
  int gt(int a, int b) { return op(Op::Gt, a, b); }
  int le(int a, int b) { return op(Op::Le, a, b); }
  int ge(int a, int b) { return op(Op::Ge, a, b); }
  int or_(int a, int b) { return op(Op::Or, a, b); }
  int and_(int a, int b) { return op(Op::And, a, b); }
  int not_(int a) { return op(Op::Not, a); }
  int select(int cond, int t, int f) { return op(Op::Select, cond, t, f); }
  // Exact `v == w` (Op::Eq has HyperFun's epsilon); NaN compares unequal as in C++.
  int exactly(int v, int w) { return and_(le(v, w), ge(v, w)); }
  // |v| < kEps, as the kernels test semi-axes.
  int tiny(int v) { return lt(abs(v), c(lib::kEps)); }
  // 1 unless v is NaN (infinities pass). The interval evaluator proves it over a box
  // where v cannot be NaN (it flags the values that may be), and pruning drops the check.
  int not_nan(int v) { return le(abs(v), c(std::numeric_limits<double>::infinity())); }
  // 1 where v is finite (for checks whose only failures are infinite operands).
  int finite(int v) { return le(abs(v), c(std::numeric_limits<double>::max())); }

  // The kernel raises `message` where ok is 0. A certain failure is left to the native call.
  void require(int ok, const char* message) {
    double v;
    if (em.is_const(ok, &v) && v == 0) failed = true;
    if (!failed) em.assert_true(ok, message, guard, loc);
  }
  // As require, for the outputs of an expansion: the check stays while one of them is live,
  // as a native call's errors go with the call (one Assert per output; constant outputs,
  // which are never NaN, keep no check: using only those drops it).
  void require_for(int ok, const char* message, const std::vector<int>& outputs) {
    double v;
    if (em.is_const(ok, &v) && v == 0) failed = true;
    if (failed) return;
    bool owned = false;
    for (int r : outputs)
      if (!em.is_const(r)) em.assert_true(ok, message, guard, loc, r), owned = true;
    if (!owned) em.assert_true(ok, message, guard, loc);
  }
  // guarded<K> in library_table.cpp: a NaN result is an error.
  void result_not_nan(int v) { require(not_nan(v), "library function: the result is not a number for these arguments"); }
};

// guarded<> in texture_table.cpp: neither the value nor any element of a 'w' array may be NaN.
// Sets result = value; true, for the expansion to return. The checks are kept while their
// outputs are live (Ops::require_for), as the native call would be: the value's alone, so
// that F reading the value (hfA_Union's) does not keep the colour code alive in geometry
// tapes, and the 'w' elements' while any of them is.
inline bool tex_done(Ops& o, int value, const std::vector<int>* out, int& result) {
  constexpr const char* kMessage = "texturing function: the result is not a number for these arguments";
  o.require_for(o.not_nan(value), kMessage, {value});
  if (out && !out->empty()) {
    int ok = o.not_nan((*out)[0]);
    for (size_t i = 1; i < out->size(); ++i) ok = o.and_(ok, o.not_nan((*out)[i]));
    o.require_for(ok, kMessage, *out);
  }
  result = value;
  return true;
}

using Args = std::vector<LoweredArg>;
// One expansion: fills `result` (F) or the 'w' elements; false leaves the call native.
using Lowering = bool (*)(Ops& o, Args& args, int& result);

}  // namespace hfx::lowering
