// Interval arithmetic over the tape (the four-wide form in interval_eval4.cpp, pruning with
// the choices it records in interval_prune.cpp).
#include "hfx/interval.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "interval_call.h"
#include "ir/interval_math.h"
#include "interval_nan.h"
#include "ir/kernels.h"

namespace hfx {
namespace {

using namespace interval_math;
using namespace interval_nan;

Interval truth(Interval a) {
  Interval m = abs(a);
  if (m.lo >= kEps) return point(1);
  if (m.hi < kEps) return point(0);
  return kBool;
}
// HyperFun's b^e (kernels::power).
Interval power(Interval b, Interval e, bool& fail) {
  if (is_point(e) && e.lo - std::floor(e.lo) < kEps) {
    double k = kernels::round_half_up(std::fabs(e.lo));
    Interval r;
    if (std::fmod(k, 2) == 0) {
      Interval m = abs(b);
      r = {std::pow(m.lo, k), std::pow(m.hi, k)};
    } else {
      r = {std::pow(b.lo, k), std::pow(b.hi, k)};
    }
    // Widen by a few ulps: repeated multiplication rounds differently from pow.
    r = {r.lo - std::fabs(r.lo) * 1e-12, r.hi + std::fabs(r.hi) * 1e-12};
    if (abs(b).lo < kEps) r = hull(r, point(0));  // |b| < EPS gives 0
    if (e.lo < 0) {
      if (r.lo <= 0 && r.hi >= 0) {
        fail = fail || (abs(b).lo < kEps && e.lo <= kEps);
        return kAll;
      }
      return {1 / r.hi, 1 / r.lo};
    }
    if (e.lo <= kEps && abs(b).lo < kEps) fail = true;
    return r;
  }
  if (!(b.lo >= kEps && e.lo > -kInf && e.hi < kInf)) {
    fail = true;
    return kAll;
  }
  // exp(e log b): monotone in each argument on b > 0.
  Interval l = monotone(b, [](double v) { return std::log(v); });
  Interval p = mul(e, l);
  Interval r = monotone(p, [](double v) { return std::exp(v); });
  r = {r.lo * (1 - 1e-12), r.hi * (1 + 1e-12)};
  // The kernel takes an exponent within EPS above an integer n as n (b^n by multiplication).
  const double n0 = std::floor(e.lo), n1 = std::floor(e.hi);
  if (n1 - n0 > 4) {
    fail = true;
    return kAll;
  }
  for (double n = n0; n <= n1; ++n)
    if (n + kEps > e.lo) r = hull(r, power(b, point(n), fail));
  return r;
}

// The R-functions are non-decreasing in each argument (Diff: non-increasing in b), so their
// ends are their values at the box's corners, give or take the rounding of the kernel's
// sum of terms up to |a| + |b| each (which may cancel: -0.5 + 0.33 is rounded as 0.5 is),
// unless the squares under the root may overflow (union(-2e307, -2e307) is inf, union(0,
// 0) is 0): then the ranges of the terms, added in the kernel's order.
Interval r_function(Op op, Interval a, Interval b) {
  const Interval ma = abs(a), mb = abs(b);
  const bool hyp = op == Op::UnionHypot;
  const double top = hyp ? std::hypot(ma.hi, mb.hi) : ma.hi * ma.hi + mb.hi * mb.hi;
  if (top < kInf) {
    const char* e = nullptr;
    Interval r = op == Op::Diff ? Interval{kernels::apply(op, a.lo, b.hi, 0, e), kernels::apply(op, a.hi, b.lo, 0, e)}
                                : Interval{kernels::apply(op, a.lo, b.lo, 0, e), kernels::apply(op, a.hi, b.hi, 0, e)};
    const double tol = 1.5e-15 * (ma.hi + mb.hi);  // twice 3 roundings of 2^-53 (2 |a| + 2 |b|)
    return {r.lo - tol, r.hi + tol};
  }
  const Interval root = hyp ? Interval{std::hypot(ma.lo, mb.lo), top} : sqrt_pos(add(square(a), square(b)));
  const Interval lin = finite_or_whole(op == Op::Diff ? sub(a, b) : add(a, b));
  return op == Op::Inter || op == Op::Diff ? sub(lin, root) : add(lin, root);
}



// The arithmetic most tapes consist of, without the general path's bookkeeping (these
// ops raise no errors). They are correctly rounded and monotone in each operand, so
// endpoints computed in double contain every point value computed in double: no
// outward rounding is needed (libm's functions below do need it). Writes the result and
// returns its choice; -1: an op of the general path.
// (Inlined, as general_op: a call per instruction costs a fifth of the evaluation.)
__attribute__((always_inline)) inline int fast_op(const Instr& in, Interval* R, uint8_t* N) {
  return with_static_op(in.op, [&](auto op) __attribute__((always_inline)) -> int {
    constexpr Op O = decltype(op)::value;
    if constexpr (O == Op::Add) {
      const Interval a = R[in.a], b = R[in.b];
      R[in.dst] = finite_or_whole({a.lo + b.lo, a.hi + b.hi});
      N[in.dst] = N[in.a] | N[in.b] | add_nan(a, b);
      return 0;
    } else if constexpr (O == Op::Sub) {
      const Interval a = R[in.a], b = R[in.b];
      R[in.dst] = finite_or_whole({a.lo - b.hi, a.hi - b.lo});
      N[in.dst] = N[in.a] | N[in.b] | sub_nan(a, b);
      return 0;
    } else if constexpr (O == Op::Mul) {
      const Interval a = R[in.a], b = R[in.b];
      if (in.a == in.b) {
        R[in.dst] = finite_or_whole(square(a));
        N[in.dst] = N[in.a];
      } else {
        R[in.dst] = finite_or_whole(mul(a, b));
        N[in.dst] = N[in.a] | N[in.b] | mul_nan(a, b);
      }
      return 0;
    } else if constexpr (O == Op::Square) {
      R[in.dst] = finite_or_whole(square(R[in.a]));
      N[in.dst] = N[in.a];
      return 0;
    } else if constexpr (O == Op::Neg) {
      R[in.dst] = {-R[in.a].hi, -R[in.a].lo};
      N[in.dst] = N[in.a];
      return 0;
    } else if constexpr (O == Op::SqrtRaw) {
      Interval a = R[in.a];
      R[in.dst] = {std::sqrt(std::max(a.lo, 0.0)), std::sqrt(std::max(a.hi, 0.0))};
      N[in.dst] = N[in.a] | (a.lo < 0);  // sqrt of a negative value is NaN
      return 0;
    } else if constexpr (O == Op::Max) {
      // a > b ? a : b: b where either is NaN, and b on a tie (max(+0, -0) is -0).
      Interval a = R[in.a], b = R[in.b];
      const uint8_t na = N[in.a], nb = N[in.b];
      uint8_t choice = !(na | nb) && a.lo >= b.hi && (a.lo != 0 || b.hi != 0) ? 1 : b.lo >= a.hi ? 2 : 0;
      R[in.dst] = {na ? b.lo : std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
      N[in.dst] = nb;
      return choice;
    } else if constexpr (O == Op::Min) {
      // a < b ? a : b: as max.
      Interval a = R[in.a], b = R[in.b];
      const uint8_t na = N[in.a], nb = N[in.b];
      uint8_t choice = !(na | nb) && a.hi <= b.lo && (a.hi != 0 || b.lo != 0) ? 1 : b.hi <= a.lo ? 2 : 0;
      R[in.dst] = {std::min(a.lo, b.lo), na ? b.hi : std::min(a.hi, b.hi)};
      N[in.dst] = nb;
      return choice;
    } else {
      return -1;  // the general path
    }
  });
}

// The range of an op of the general path, whether it may be NaN (by default: where an
// operand may be; the ops that differ set it), may fail, and its choice.
struct OpRange {
  Interval out = kAll;
  bool nan = false;
  bool fail = false;
  uint8_t choice = 0;
};

// The ranges of the ops whose rule takes more than a line (general_op below).
inline void log_range(Op op, Interval a, OpRange& r) {
  r.fail = a.lo <= 0;
  if (a.hi <= 0) {
    r.out = point(0);
  } else {
    double lo = a.lo > 0 ? (op == Op::Log ? std::log(a.lo) : std::log10(a.lo)) : -kInf;
    r.out = {lo, op == Op::Log ? std::log(a.hi) : std::log10(a.hi)};
    if (r.fail) r.out = hull(r.out, point(0));
  }
}
inline void tan_range(Interval a, bool na, OpRange& r) {
  // Monotone between poles; a pole inside (or |cos| < EPS) may fail.
  double k = std::floor((a.lo + M_PI / 2) / M_PI);
  if (a.hi < -M_PI / 2 + M_PI * (k + 1) - 1e-5 && a.lo > -M_PI / 2 + M_PI * k + 1e-5) {
    r.out = {std::tan(a.lo), std::tan(a.hi)};
  } else {
    r.fail = true;
  }
  r.nan = na || may_be_inf(a);  // |cos(inf)| < EPS is false: tan(inf) is NaN
}
inline void asin_acos_range(Op op, Interval a, OpRange& r) {
  r.fail = a.lo < -1 || a.hi > 1;
  Interval d{std::clamp(a.lo, -1.0, 1.0), std::clamp(a.hi, -1.0, 1.0)};
  r.out = op == Op::Asin ? Interval{std::asin(d.lo), std::asin(d.hi)} : Interval{std::acos(d.hi), std::acos(d.lo)};
  if (r.fail) r.out = hull(r.out, point(0));
}
inline void frac_range(Interval a, bool na, OpRange& r) {
  if (std::trunc(a.lo) == std::trunc(a.hi) && (a.lo >= 0 || a.hi <= 0)) r.out = {a.lo - std::trunc(a.lo), a.hi - std::trunc(a.hi)};
  else r.out = {a.lo < 0 ? -1.0 : 0.0, a.hi > 0 ? 1.0 : 0.0};
  r.nan = na || may_be_inf(a);  // inf - trunc(inf)
}
// a / b where b keeps its sign over the box (else the whole line).
inline void quotient_range(Interval a, Interval b, OpRange& r) {
  if (b.lo > 0 || b.hi < 0) {
    double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
    r.out = {*std::min_element(q, q + 4), *std::max_element(q, q + 4)};
  }
}
inline void pow_raw_range(Interval a, Interval b, OpRange& r) {
  if (is_point(b) && b.lo == std::floor(b.lo) && std::fabs(b.lo) <= 64) {
    bool unused = false;
    r.out = (b.lo >= 0 || a.lo > 0 || a.hi < 0) ? power(a, b, unused) : kAll;
    if (b.lo == 0) r.out = point(1);
  } else if (a.lo > 0) {
    double p[4] = {std::pow(a.lo, b.lo), std::pow(a.lo, b.hi), std::pow(a.hi, b.lo), std::pow(a.hi, b.hi)};
    r.out = {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
  } else if (a.lo >= 0 && b.lo > 0) {
    r.out = {0, std::max(std::pow(a.hi, b.lo), std::pow(a.hi, b.hi))};
  }
  // std::pow of a finite negative base and a finite exponent that is not an integer.
  r.nan = r.nan || (a.lo < 0 && a.hi > -kInf && !(is_point(b) && (b.lo == std::floor(b.lo) || std::isinf(b.lo))));
}
inline void atan2_range(Interval a, Interval b, OpRange& r) {
  // The angle of a box that avoids the origin and the cut (negative x axis) is
  // extreme at its corners.
  if (a.lo > 0 || a.hi < 0 || b.lo > 0) {
    double p[4] = {std::atan2(a.lo, b.lo), std::atan2(a.lo, b.hi), std::atan2(a.hi, b.lo), std::atan2(a.hi, b.hi)};
    r.out = {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
  } else {
    r.out = {-M_PI, M_PI};
  }
}
inline void mod_range(Interval a, Interval b, OpRange& r) {
  Interval d = monotone(b, kernels::round_half_up);
  r.fail = d.lo <= 0 && d.hi >= 0;
  double m = std::max(std::fabs(d.lo), std::fabs(d.hi));
  Interval n = monotone(a, kernels::round_half_up);
  r.out = {n.lo >= 0 ? 0.0 : -m, n.hi <= 0 ? 0.0 : m};
  if (r.fail) r.out = hull(r.out, point(0));
  r.nan = r.nan || may_be_inf(a);  // fmod(inf, d)
}
inline void eq_ne_range(Op op, Interval a, Interval b, OpRange& r) {
  // |a - b| < EPS: 0 where a - b is NaN (so Ne is 1 there).
  Interval d = finite_or_whole({a.lo - b.hi, a.hi - b.lo});
  Interval eq = (d.lo > -kEps && d.hi < kEps) ? point(1) : (abs(d).lo >= kEps ? point(0) : kBool);
  if (r.nan || sub_nan(a, b)) eq = hull(eq, point(0));
  r.out = op == Op::Eq ? eq : Interval{1 - eq.hi, 1 - eq.lo};
  r.nan = false;
}
// A comparison's range where an operand may be NaN: it gives 0 there.
inline void compare_nan(OpRange& r) {
  if (r.nan) r.out = hull(r.out, point(0));
  r.nan = false;
}
inline void load_range(const Tape& t, const Instr& in, const Interval* R, const uint8_t* N, Interval a, bool na, OpRange& r) {
  // An index out of range (or NaN) is an error, and element 1 where it is masked.
  Interval k = monotone(a, kernels::round_half_up);
  r.fail = k.lo < 1 || k.hi > in.c || na;
  int lo = static_cast<int>(std::clamp(k.lo, 1.0, double(in.c))), hi = static_cast<int>(std::clamp(k.hi, 1.0, double(in.c)));
  r.out = R[t.extra[in.b + lo - 1]];
  r.nan = false;
  for (int i = lo; i <= hi; ++i) {
    const int32_t reg = t.extra[in.b + i - 1];
    r.out = hull(r.out, R[reg]);
    r.nan = r.nan || N[reg];
  }
  if (r.fail) r.out = hull(r.out, R[t.extra[in.b]]), r.nan = r.nan || N[t.extra[in.b]];
}

// The general path's rules of the ops of each kind (and arity), before the masking,
// rounding and guard rules that IntervalEvaluator::eval applies to all of them. Each lists
// its own ops and the other groups by opcodes.h's generated case lists.
__attribute__((always_inline)) inline void unary_range(Op op, Interval a, bool na, OpRange& r) {
  Interval& out = r.out;
  bool& nan = r.nan;
  switch (op) {
    case Op::Mov: out = a; break;
    case Op::Neg: out = {-a.hi, -a.lo}; break;
    case Op::Abs: out = abs(a); break;
    case Op::Sqrt:
      r.fail = a.lo < 0;
      out = monotone(abs(a), [](double v) { return std::sqrt(v); });
      break;
    case Op::SqrtRaw:
      out = monotone(Interval{std::max(a.lo, 0.0), std::max(a.hi, 0.0)}, [](double v) { return std::sqrt(v); });
      nan = na || a.lo < 0;
      break;
    case Op::Square: out = square(a); break;
    case Op::Exp: out = monotone(a, [](double v) { return std::exp(v); }); break;
    case Op::Log: case Op::Logd: log_range(op, a, r); break;
    case Op::Sin: out = sin_range(a), nan = na || may_be_inf(a); break;  // sin(inf) is NaN
    case Op::Cos: out = cos_range(a), nan = na || may_be_inf(a); break;
    case Op::Tan: tan_range(a, na, r); break;
    case Op::Asin: case Op::Acos: asin_acos_range(op, a, r); break;
    case Op::Atan: out = monotone(a, [](double v) { return std::atan(v); }); break;
    case Op::Sinh: out = monotone(a, [](double v) { return std::sinh(v); }); break;
    case Op::Tanh: out = monotone(a, [](double v) { return std::tanh(v); }); break;
    case Op::Cosh: {
      Interval m = abs(a);
      out = {std::cosh(m.lo), std::cosh(m.hi)};
      break;
    }
    case Op::Sign:
      out = {a.lo > 0 ? 1.0 : (a.lo < 0 ? -1.0 : 0.0), a.hi > 0 ? 1.0 : (a.hi < 0 ? -1.0 : 0.0)};
      if (na) out = hull(out, point(0)), nan = false;  // sign(NaN) is 0
      break;
    case Op::Ceil: out = monotone(a, [](double v) { return std::ceil(v); }); break;
    case Op::Floor: out = monotone(a, [](double v) { return std::floor(v); }); break;
    case Op::Int: out = monotone(a, [](double v) { return std::trunc(v); }); break;
    case Op::Frac: frac_range(a, na, r); break;
    case Op::Truth: out = truth_of(truth(a), na), nan = false; break;
    case Op::Not: {
      Interval tr = truth_of(truth(a), na);
      out = {1 - tr.hi, 1 - tr.lo};
      nan = false;
      break;
    }
    HFX_BINARY_VALUE_OP_CASES HFX_TERNARY_VALUE_OP_CASES HFX_CHECK_OP_CASES HFX_SPECIAL_OP_CASES break;
  }
}

// (Mul: in.a == in.b is a square.)
__attribute__((always_inline)) inline void binary_range(const Instr& in, Interval a, Interval b, bool na, bool nb,
                                                        OpRange& r) {
  Interval& out = r.out;
  bool& nan = r.nan;
  bool& fail = r.fail;
  uint8_t& choice = r.choice;
  switch (in.op) {
    case Op::Add: out = {a.lo + b.lo, a.hi + b.hi}, nan = nan || add_nan(a, b); break;
    case Op::Sub: out = {a.lo - b.hi, a.hi - b.lo}, nan = nan || sub_nan(a, b); break;
    case Op::Mul:
      if (in.a == in.b) {
        out = square(a);
      } else {
        out = mul(a, b);
        nan = nan || mul_nan(a, b);
      }
      break;
    case Op::Div:
      fail = abs(b).lo < kEps;
      quotient_range(a, b, r);
      nan = nan || (may_be_inf(a) && may_be_inf(b));  // inf / inf (0 / 0 is the error above)
      break;
    case Op::Pow:
      out = power(a, b, fail);
      nan = nan || (may_be_inf(b) && holds(a, 1));  // exp(inf * log 1)
      fail = fail || (nb && a.lo < 0);  // a NaN exponent is not an integer
      break;
    case Op::DivRaw:
      quotient_range(a, b, r);
      nan = nan || (may_be_inf(a) && may_be_inf(b)) || (holds(a, 0) && holds(b, 0));
      break;
    case Op::PowRaw: pow_raw_range(a, b, r); break;
    case Op::Max:
      if (!nan && a.lo >= b.hi && (a.lo != 0 || b.hi != 0)) choice = 1;
      else if (b.lo >= a.hi) choice = 2;
      out = {na ? b.lo : std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
      nan = nb;
      break;
    case Op::Min:
      if (!nan && a.hi <= b.lo && (a.hi != 0 || b.lo != 0)) choice = 1;
      else if (b.hi <= a.lo) choice = 2;
      out = {std::min(a.lo, b.lo), na ? b.hi : std::min(a.hi, b.hi)};
      nan = nb;
      break;
    case Op::Atan2: atan2_range(a, b, r); break;
    case Op::Mod: mod_range(a, b, r); break;
    // The R-functions are NaN where their first sum (difference) may overflow to the sign
    // the root then cancels: inf - inf.
    case Op::Union:
    case Op::UnionHypot:
      nan = nan || !(a.lo + b.lo > -kInf);
      out = r_function(in.op, a, b);
      break;
    case Op::Inter:
      nan = nan || !(a.hi + b.hi < kInf);
      out = r_function(in.op, a, b);
      break;
    case Op::Diff:
      nan = nan || !(a.hi - b.lo < kInf);
      out = r_function(in.op, a, b);
      break;
    // Comparisons are 0 where an operand is NaN.
    case Op::Lt: out = a.hi < b.lo ? point(1) : (a.lo >= b.hi ? point(0) : kBool), compare_nan(r); break;
    case Op::Gt: out = a.lo > b.hi ? point(1) : (a.hi <= b.lo ? point(0) : kBool), compare_nan(r); break;
    case Op::Le: out = a.hi <= b.lo ? point(1) : (a.lo > b.hi ? point(0) : kBool), compare_nan(r); break;
    case Op::Ge: out = a.lo >= b.hi ? point(1) : (a.hi < b.lo ? point(0) : kBool), compare_nan(r); break;
    case Op::Eq: case Op::Ne: eq_ne_range(in.op, a, b, r); break;
    case Op::And: {
      Interval ta = truth_of(truth(a), na), tb = truth_of(truth(b), nb);
      out = {std::min(ta.lo, tb.lo), std::min(ta.hi, tb.hi)};
      nan = false;
      break;
    }
    case Op::Or: {
      Interval ta = truth_of(truth(a), na), tb = truth_of(truth(b), nb);
      out = {std::max(ta.lo, tb.lo), std::max(ta.hi, tb.hi)};
      nan = false;
      break;
    }
    HFX_UNARY_VALUE_OP_CASES HFX_TERNARY_VALUE_OP_CASES HFX_CHECK_OP_CASES HFX_SPECIAL_OP_CASES break;
  }
}

__attribute__((always_inline)) inline void ternary_range(Op op, Interval a, Interval b, Interval c, bool na, bool nb,
                                                         bool nc, OpRange& r) {
  switch (op) {
    case Op::Select:
      // a != 0 ? b : c: a NaN condition takes b.
      if (a.lo > 0 || a.hi < 0) r.choice = 2, r.out = b, r.nan = nb;
      else if (a.lo == 0 && a.hi == 0 && !na) r.choice = 3, r.out = c, r.nan = nc;
      else r.out = hull(b, c), r.nan = nb || nc;
      break;
    HFX_UNARY_VALUE_OP_CASES HFX_BINARY_VALUE_OP_CASES HFX_CHECK_OP_CASES HFX_SPECIAL_OP_CASES break;
  }
}

__attribute__((always_inline)) inline void check_range(Op op, Interval a, bool na, OpRange& r) {
  switch (op) {
    case Op::Assert:
      // Fires where a == 0 (not where a is NaN); kept where a may be NaN all the same.
      r.fail = (a.lo <= 0 && a.hi >= 0) || na;
      break;
    // The fused checks (Emitter::assert_true): NaN is what they look for.
    case Op::AssertNotNaN: r.fail = na; break;
    case Op::AssertFinite: r.fail = na || !finite(a); break;
    HFX_VALUE_OP_CASES HFX_SPECIAL_OP_CASES break;
  }
  r.nan = false;
}

__attribute__((always_inline)) inline void special_range(const Tape& t, const Instr& in, Interval* R, uint8_t* N,
                                                         Interval a, bool na, OpRange& r) {
  switch (in.op) {
    case Op::Load: load_range(t, in, R, N, a, na, r); break;
    case Op::Call: r.fail = eval_interval_call(t, in, R, N); break;
    case Op::JumpIfNot: case Op::Jump: case Op::LoopCheck: break;
    HFX_VALUE_OP_CASES HFX_CHECK_OP_CASES break;
  }
}

// The general path's rule of an op (nan by default: where an operand may be).
__attribute__((always_inline)) inline OpRange general_op(const Tape& t, const Instr& in, Interval* R, uint8_t* N,
                                                         Interval a, Interval b, Interval c, bool na, bool nb, bool nc) {
  OpRange r;
  r.nan = na || nb;
  switch (in.op) {
    HFX_UNARY_VALUE_OP_CASES unary_range(in.op, a, na, r); break;
    HFX_BINARY_VALUE_OP_CASES binary_range(in, a, b, na, nb, r); break;
    HFX_TERNARY_VALUE_OP_CASES ternary_range(in.op, a, b, c, na, nb, nc, r); break;
    HFX_CHECK_OP_CASES check_range(in.op, a, na, r); break;
    HFX_SPECIAL_OP_CASES special_range(t, in, R, N, a, na, r); break;
  }
  return r;
}

}  // namespace

IntervalEvaluator::IntervalEvaluator(std::shared_ptr<const Tape> tape) { retarget(std::move(tape)); }

void IntervalEvaluator::retarget(std::shared_ptr<const Tape> tape) {
  bool same_family = tape_ && tape_->family == tape->family && regs_.size() >= static_cast<size_t>(tape->num_regs);
  tape_ = std::move(tape);
  if (!same_family) {
    regs_.resize(tape_->num_regs);
    nan_.assign(tape_->num_regs, 0);
    for (size_t i = 0; i < tape_->constants().size(); ++i) {
      const double v = tape_->constants()[i];
      regs_[i] = std::isnan(v) ? kAll : point(v);
      nan_[i] = std::isnan(v);
    }
  }
  // eval() writes every entry.
  choice_.resize(tape_->code.size());
  can_fail_.resize(tape_->code.size());
  evaluated_ = false;
  evaluated4_ = false;
}

Interval IntervalEvaluator::attribute(int i) const { return unbounded_ ? kAll : regs_[tape_->s_out_regs[i]]; }

Interval IntervalEvaluator::range(int reg) const { return unbounded_ ? kAll : regs_[reg]; }

bool IntervalEvaluator::may_be_nan(int reg) const { return unbounded_ || nan_[reg]; }

Interval IntervalEvaluator::eval(const Interval* x, const Interval* s_in, bool* may_fail) {
  const Tape& t = *tape_;
  evaluated_ = true;
  evaluated4_ = false;
  unbounded_ = !t.straight_line();
  if (unbounded_) {
    if (may_fail) *may_fail = true;
    return kAll;
  }
  Interval* R = regs_.data();
  uint8_t* N = nan_.data();
  // The box's ranges (a NaN end: unknown, may be NaN).
  auto input = [&](int reg, Interval v) {
    N[reg] = std::isnan(v.lo) || std::isnan(v.hi);
    R[reg] = finite_or_whole(v);
  };
  for (int i = 0; i < t.x_dim; ++i) input(t.x_regs[i], x[i]);
  for (int i = 0; i < t.s_dim; ++i) input(t.s_in_regs[i], s_in ? s_in[i] : point(0));
  bool any_fail = false;
  long decided = 0;  // decided_, counted in a register
  uint8_t* choice_out = choice_.data();
  uint8_t* fail_out = can_fail_.data();
  const size_t n = t.code.size();
  for (size_t pc = 0; pc < n; ++pc) {
    const Instr& in = t.code[pc];
    if (const int choice = fast_op(in, R, N); choice >= 0) {
      choice_out[pc] = static_cast<uint8_t>(choice), fail_out[pc] = 0;
      decided += choice != 0;
      continue;
    }
    // Only the register operands (a Call's a, b, c are a function, an offset and a count).
    const int arity = op_info(in.op).arity;
    const bool ra = arity >= 1 && in.a >= 0, rb = arity >= 2 && in.b >= 0, rc = arity >= 3 && in.c >= 0;
    Interval a = ra ? R[in.a] : Interval{}, b = rb ? R[in.b] : Interval{}, c = rc ? R[in.c] : Interval{};
    const bool na = ra && N[in.a], nb = rb && N[in.b], nc = rc && N[in.c];  // may be NaN
    auto [out, nan, fail, choice] = general_op(t, in, R, N, a, b, c, na, nb, nc);
    // Where a check may be masked (its guard 0 somewhere in the box), the failing points get
    // the kernel's 0.
    if (fail && (op_info(in.op).flags & kOpZeroOnError) &&
        (in.guard == kGuardNever || (in.guard >= 0 && holds(R[in.guard], 0))))
      out = hull(out, point(0));
    out = finite_or_whole(out);
    // Library functions round differently at different arguments (libm is not exactly
    // monotone): one ulp outwards keeps every point value inside.
    if (!(op_info(in.op).flags & kOpExact)) out = widen(out);  // at least one ulp (nextafter is slow)
    // A guard that is 0 over the whole box disarms the check (a NaN guard arms it).
    if (fail && in.guard >= 0 && R[in.guard].lo == 0 && R[in.guard].hi == 0 && !N[in.guard]) fail = false;
    if (in.guard == kGuardNever) fail = false;
    choice_[pc] = choice;
    can_fail_[pc] = fail;
    decided += choice != 0 || ((op_info(in.op).flags & kOpErr) && in.op != Op::Call && !fail && in.guard != kGuardNever);
    any_fail |= fail && (op_info(in.op).flags & kOpErr);
    if (in.dst >= 0 && in.op != Op::Call) R[in.dst] = out, N[in.dst] = nan;
  }
  decided_ = decided;
  // The point evaluators report a NaN or infinite F or attribute as an error. An F that
  // may be infinite keeps the box from being culled by its sign; an attribute's infinity
  // is found where it is evaluated, at points (attributes never decide a cull), and the
  // attribute forms are often unbounded where every point value is finite.
  bool nan_out = N[t.f_reg] || !std::isfinite(R[t.f_reg].lo) || !std::isfinite(R[t.f_reg].hi);
  for (int32_t r : t.s_out_regs) nan_out |= N[r];
  if (may_fail) *may_fail = any_fail || nan_out;
  return R[t.f_reg];
}

}  // namespace hfx