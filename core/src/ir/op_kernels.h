// What every arithmetic op (kind Value in opcodes.h) computes, written once as templates over
// the value type: value<O>(a, b, c) and domain_error<O>(a, b). The scalar evaluator and
// constant folding instantiate them for double (kernels.h's apply), the batch lane loops for
// float and double lanes (batch_run.h), so a folded value, a scalar value and a lane's value
// are one expression; the POV-Ray SDL writer for a symbolic value that builds SDL text
// (plugins/povray/src/sdl_value.h), hence the unqualified math calls and select(); the batch
// JIT for one that records the op's instructions in a constant evaluation
// (eval/batch_jit_value.h), hence value() is constexpr. The forms
// an evaluator needs besides (interval ranges, the float lanes' and the JIT's vector math)
// are that evaluator's entries, in switches that list every op.
//
// HFX_KERNEL: always inlined. The lane loops are compiled once per SIMD level, and an
// out-of-line copy would be one weak symbol for all of them (tests/simd_symbols.sh).
#pragma once
#include <cmath>
#include <type_traits>

#include "hfx/opcodes.h"

#define HFX_KERNEL inline __attribute__((always_inline))

namespace hfx::kernels {

// HyperFun rounds indices and mod() operands half up.
HFX_KERNEL double round_half_up(double v) { return std::floor(v + 0.5); }

// The messages of the ops' domain errors, one array each for every evaluator (scalar.cpp),
// so that the batch paths' message pointers compare equal.
extern const char kSqrtOfNegative[];
extern const char kLoopLimitMessage[];  // LoopCheck: Tape::loop_limit trips of all loops at a point
extern const char kDivisionByZero[];

// HyperFun's b^e (see docs/language.md) where power_error() is not raised: integer exponents
// by repeated multiplication.
HFX_KERNEL double power_value(double b, double e) {
  if (std::fabs(b) < kEps) return 0.0;
  if (e - std::floor(e) < kEps) {
    double k = round_half_up(std::fabs(e));
    double r = 1.0;
    if (k <= 64) {
      for (int i = 0; i < static_cast<int>(k); ++i) r *= b;
    } else {
      r = std::pow(b, k);
    }
    return e < 0 ? 1.0 / r : r;
  }
  if (b < 0) return 0.0;
  return std::exp(e * std::log(b));
}

HFX_KERNEL const char* power_error(double b, double e) {
  if (std::fabs(b) < kEps) return e <= kEps ? "zero raised to a non-positive power" : nullptr;
  if (e - std::floor(e) < kEps) return nullptr;
  return b < 0 ? "negative value raised to a non-integer power" : nullptr;
}

// c ? t : f, both / either condition (& and |, not && and ||: no branch per operand; the lanes
// vectorise either way) and a three-way choice: names a symbolic value type overloads, as it
// cannot ?:.
template <class V>
HFX_KERNEL V select(bool c, V t, V f) { return c ? t : f; }
HFX_KERNEL bool both(bool p, bool q) { return (int(p) & int(q)) != 0; }
HFX_KERNEL bool either(bool p, bool q) { return (int(p) | int(q)) != 0; }
// neg, zero or pos by the sign of a (zero where a is NaN).
template <class V>
HFX_KERNEL V by_sign(V a, V neg, V zero, V pos) { return a > 0 ? pos : (a < 0 ? neg : zero); }

// The value of op O at operands a, b, c (those past its arity are ignored). Ops that may
// raise an error: the value where they do not (kOpZeroOnError ops give 0 where they do).
template <Op O, class V>
HFX_KERNEL constexpr V value(V a, V b, V c) {
  // Unqualified: a symbolic V brings its own math calls (argument-dependent lookup).
  using std::fabs, std::sqrt, std::exp, std::log, std::log10, std::sin, std::cos, std::tan, std::asin, std::acos,
      std::atan, std::sinh, std::cosh, std::tanh, std::ceil, std::floor, std::trunc, std::pow, std::atan2, std::fmod,
      std::hypot;
  const V eps = static_cast<V>(kEps);
  switch (O) {
    case Op::Mov: return a;
    case Op::Neg: return -a;
    case Op::Abs: return fabs(a);
    case Op::Sqrt: return sqrt(fabs(a));
    case Op::Exp: return exp(a);
    case Op::Log: return log(a);
    case Op::Logd: return log10(a);
    case Op::Sin: return sin(a);
    case Op::Cos: return cos(a);
    case Op::Tan: return tan(a);
    case Op::Asin: return asin(a);
    case Op::Acos: return acos(a);
    case Op::Atan: return atan(a);
    case Op::Sinh: return sinh(a);
    case Op::Cosh: return cosh(a);
    case Op::Tanh: return tanh(a);
    case Op::Sign: return by_sign(a, V(-1), V(0), V(1));
    case Op::Ceil: return ceil(a);
    case Op::Floor: return floor(a);
    case Op::Int: return trunc(a);
    case Op::Frac: return a - trunc(a);
    case Op::Square: return a * a;
    case Op::SqrtRaw: return sqrt(a);
    case Op::Truth: return select(fabs(a) >= eps, V(1), V(0));
    case Op::Not: return select(fabs(a) >= eps, V(0), V(1));
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return a / b;
    case Op::Pow: return static_cast<V>(power_value(a, b));
    case Op::DivRaw: return a / b;
    case Op::PowRaw: return pow(a, b);
    case Op::Max: return select(a > b, a, b);
    case Op::Min: return select(a < b, a, b);
    case Op::Atan2: return atan2(a, b);
    case Op::Mod: return static_cast<V>(fmod(round_half_up(a), round_half_up(b)));
    case Op::Union: return a + b + sqrt(a * a + b * b);
    case Op::Inter: return a + b - sqrt(a * a + b * b);
    case Op::Diff: return a - b - sqrt(a * a + b * b);
    case Op::UnionHypot:  // in float through double, which cannot overflow (as glibc's hypotf)
      if constexpr (std::is_same_v<V, float>)
        return a + b + V(sqrt(double(a) * double(a) + double(b) * double(b)));
      else
        return a + b + hypot(a, b);
    case Op::Lt: return select(a < b, V(1), V(0));
    case Op::Gt: return select(a > b, V(1), V(0));
    case Op::Le: return select(a <= b, V(1), V(0));
    case Op::Ge: return select(a >= b, V(1), V(0));
    case Op::Eq: return select(fabs(a - b) < eps, V(1), V(0));
    case Op::Ne: return select(fabs(a - b) < eps, V(0), V(1));
    case Op::And: {  // a's truth first, as in (truth a) & (truth b)
      const auto p = fabs(a) >= eps, q = fabs(b) >= eps;
      return select(both(p, q), V(1), V(0));
    }
    case Op::Or: {
      const auto p = fabs(a) >= eps, q = fabs(b) >= eps;
      return select(either(p, q), V(1), V(0));
    }
    case Op::Select: return select(a != 0, b, c);
    HFX_CHECK_OP_CASES HFX_SPECIAL_OP_CASES return V(0);  // not arithmetic: each evaluator runs these itself
  }
  return V(0);
}

// The domain error op O raises at operands a, b (a static message), or nullptr. The ops
// that have one are the table's kOpErr value ops; one flagged without its rule here fails
// the static_assert, which names it.
template <Op O, class V>
HFX_KERNEL const char* domain_error(V a, V b) {
  const V eps = static_cast<V>(kEps);
  if constexpr ((op_info(O).flags & kOpErr) == 0 || op_info(O).kind != OpKind::Value) {
    return nullptr;  // no domain error; checks and special ops: each evaluator runs these itself
  } else if constexpr (O == Op::Sqrt) {
    return a < 0 ? kSqrtOfNegative : nullptr;
  } else if constexpr (O == Op::Log || O == Op::Logd) {
    return a <= 0 ? "logarithm of a non-positive value" : nullptr;
  } else if constexpr (O == Op::Tan) {
    return std::fabs(std::cos(a)) < eps ? "tangent of an odd multiple of pi/2" : nullptr;
  } else if constexpr (O == Op::Asin) {
    return std::fabs(a) > 1 ? "asin of a value outside [-1, 1]" : nullptr;
  } else if constexpr (O == Op::Acos) {
    return std::fabs(a) > 1 ? "acos of a value outside [-1, 1]" : nullptr;
  } else if constexpr (O == Op::Div) {
    return std::fabs(b) < eps ? kDivisionByZero : nullptr;
  } else if constexpr (O == Op::Pow) {
    return power_error(a, b);
  } else if constexpr (O == Op::Mod) {
    return round_half_up(b) == 0 ? "mod by zero" : nullptr;
  } else {
    static_assert(kMissingForm<O>, "an op flagged kOpErr needs its domain error here");
    return nullptr;
  }
}

// The scalar value of op O, with its error in err; 0 where a kOpZeroOnError op raises it.
template <Op O>
HFX_KERNEL double apply_op(double a, double b, double c, const char*& err) {
  if constexpr ((op_info(O).flags & kOpErr) != 0) {
    if (const char* e = domain_error<O>(a, b)) {
      err = e;
      if constexpr ((op_info(O).flags & kOpZeroOnError) != 0) return 0;
    }
  }
  return value<O>(a, b, c);
}

}  // namespace hfx::kernels
