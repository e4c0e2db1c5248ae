// Scalar semantics of every arithmetic op, shared by the evaluator and constant folding
// so that a folded value is exactly the value the evaluator would compute.
#pragma once
#include <cmath>
#include <limits>

#include "hfx/opcodes.h"

namespace hfx::kernels {

// HyperFun rounds indices and mod() operands half up.
inline double round_half_up(double v) { return std::floor(v + 0.5); }

// The messages of the ops' domain errors, one array each for every evaluator (scalar.cpp),
// so that the batch paths' message pointers compare equal.
extern const char kSqrtOfNegative[];
extern const char kLoopLimitMessage[];  // LoopCheck: Tape::loop_limit trips of all loops at a point
extern const char kDivisionByZero[];

inline double truth(double v) { return std::fabs(v) >= kEps ? 1.0 : 0.0; }

// Whether a check (is_check) passes for its operand v.
inline bool check_holds(Op op, double v) {
  if (op == Op::AssertNotNaN) return !std::isnan(v);
  if (op == Op::AssertFinite) return std::fabs(v) <= std::numeric_limits<double>::max();
  return v != 0;  // Op::Assert
}

// HyperFun's b^e (see docs/language.md): integer exponents by repeated multiplication.
inline double power(double b, double e, const char*& err) {
  if (std::fabs(b) < kEps) {
    if (e <= kEps) err = "zero raised to a non-positive power";
    return 0.0;
  }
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
  if (b < 0) {
    err = "negative value raised to a non-integer power";
    return 0.0;
  }
  return std::exp(e * std::log(b));
}

// Unary and binary ops. `err` is set (to a static message) on a domain error.
inline double apply(Op op, double a, double b, double c, const char*& err) {
  switch (op) {
    case Op::Mov: return a;
    case Op::Neg: return -a;
    case Op::Abs: return std::fabs(a);
    case Op::Sqrt:
      if (a < 0) err = kSqrtOfNegative;
      return std::sqrt(std::fabs(a));
    case Op::Exp: return std::exp(a);
    case Op::Log:
      if (a <= 0) { err = "logarithm of a non-positive value"; return 0; }
      return std::log(a);
    case Op::Logd:
      if (a <= 0) { err = "logarithm of a non-positive value"; return 0; }
      return std::log10(a);
    case Op::Sin: return std::sin(a);
    case Op::Cos: return std::cos(a);
    case Op::Tan:
      if (std::fabs(std::cos(a)) < kEps) { err = "tangent of an odd multiple of pi/2"; return 0; }
      return std::tan(a);
    case Op::Asin:
      if (std::fabs(a) > 1) { err = "asin of a value outside [-1, 1]"; return 0; }
      return std::asin(a);
    case Op::Acos:
      if (std::fabs(a) > 1) { err = "acos of a value outside [-1, 1]"; return 0; }
      return std::acos(a);
    case Op::Atan: return std::atan(a);
    case Op::Sinh: return std::sinh(a);
    case Op::Cosh: return std::cosh(a);
    case Op::Tanh: return std::tanh(a);
    case Op::Sign: return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0);
    case Op::Ceil: return std::ceil(a);
    case Op::Floor: return std::floor(a);
    case Op::Int: return std::trunc(a);
    case Op::Frac: return a - std::trunc(a);
    case Op::Square: return a * a;
    case Op::SqrtRaw: return std::sqrt(a);
    case Op::Truth: return truth(a);
    case Op::Not: return 1.0 - truth(a);
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div:
      if (std::fabs(b) < kEps) { err = kDivisionByZero; return 0; }
      return a / b;
    case Op::Pow: return power(a, b, err);
    case Op::DivRaw: return a / b;
    case Op::PowRaw: return std::pow(a, b);
    case Op::Max: return a > b ? a : b;
    case Op::Min: return a < b ? a : b;
    case Op::Atan2: return std::atan2(a, b);
    case Op::Mod: {
      double d = round_half_up(b);
      if (d == 0) { err = "mod by zero"; return 0; }
      return std::fmod(round_half_up(a), d);
    }
    case Op::Union: return a + b + std::sqrt(a * a + b * b);
    case Op::UnionHypot: return a + b + std::hypot(a, b);
    case Op::Inter: return a + b - std::sqrt(a * a + b * b);
    case Op::Diff: return a - b - std::sqrt(a * a + b * b);
    case Op::Lt: return a < b ? 1.0 : 0.0;
    case Op::Gt: return a > b ? 1.0 : 0.0;
    case Op::Le: return a <= b ? 1.0 : 0.0;
    case Op::Ge: return a >= b ? 1.0 : 0.0;
    case Op::Eq: return std::fabs(a - b) < kEps ? 1.0 : 0.0;
    case Op::Ne: return std::fabs(a - b) < kEps ? 0.0 : 1.0;
    case Op::And: return truth(a) * truth(b);
    case Op::Or: return (truth(a) + truth(b)) > 0 ? 1.0 : 0.0;
    case Op::Select: return a != 0 ? b : c;
    default: err = "internal error: not an arithmetic op"; return 0;
  }
}

}  // namespace hfx::kernels
