// Interval arithmetic over the tape, and pruning with the choices it records.
#include "hfx/interval.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "ir/operands.h"
#include "interval_call.h"
#include "ir/interval_math.h"
#include "ir/kernels.h"

namespace hfx {
namespace {

using namespace interval_math;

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

// The ops whose kernel returns 0 where it raises its error (kernels::apply).
bool returns_zero_on_error(Op op) {
  switch (op) {
    case Op::Log: case Op::Logd: case Op::Tan: case Op::Asin: case Op::Acos: case Op::Div: case Op::Pow: case Op::Mod:
      return true;
    default:
      return false;
  }
}

bool rounds(Op op) {
  switch (op) {
    case Op::Mov: case Op::Neg: case Op::Abs: case Op::Sign: case Op::Ceil: case Op::Floor: case Op::Int:
    case Op::Truth: case Op::Not: case Op::Max: case Op::Min: case Op::Lt: case Op::Gt: case Op::Le: case Op::Ge:
    case Op::Eq: case Op::Ne: case Op::And: case Op::Or: case Op::Select: case Op::Load: case Op::Mod:
      return false;
    default:
      return true;
  }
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
  decided_ = 0;
  uint8_t* choice_out = choice_.data();
  uint8_t* fail_out = can_fail_.data();
  const size_t n = t.code.size();
  for (size_t pc = 0; pc < n; ++pc) {
    const Instr& in = t.code[pc];
    // The arithmetic most tapes consist of, without the general path's bookkeeping (these
    // ops raise no errors). They are correctly rounded and monotone in each operand, so
    // endpoints computed in double contain every point value computed in double: no
    // outward rounding is needed (libm's functions below do need it).
    switch (in.op) {
      case Op::Add: {
        const Interval a = R[in.a], b = R[in.b];
        R[in.dst] = finite_or_whole({a.lo + b.lo, a.hi + b.hi});
        N[in.dst] = N[in.a] | N[in.b] | add_nan(a, b);
        choice_out[pc] = 0, fail_out[pc] = 0;
        continue;
      }
      case Op::Sub: {
        const Interval a = R[in.a], b = R[in.b];
        R[in.dst] = finite_or_whole({a.lo - b.hi, a.hi - b.lo});
        N[in.dst] = N[in.a] | N[in.b] | sub_nan(a, b);
        choice_out[pc] = 0, fail_out[pc] = 0;
        continue;
      }
      case Op::Mul: {
        const Interval a = R[in.a], b = R[in.b];
        if (in.a == in.b) {
          R[in.dst] = finite_or_whole(square(a));
          N[in.dst] = N[in.a];
        } else {
          R[in.dst] = finite_or_whole(mul(a, b));
          N[in.dst] = N[in.a] | N[in.b] | mul_nan(a, b);
        }
        choice_out[pc] = 0, fail_out[pc] = 0;
        continue;
      }
      case Op::Square:
        R[in.dst] = finite_or_whole(square(R[in.a]));
        N[in.dst] = N[in.a];
        choice_out[pc] = 0, fail_out[pc] = 0;
        continue;
      case Op::Neg:
        R[in.dst] = {-R[in.a].hi, -R[in.a].lo};
        N[in.dst] = N[in.a];
        choice_out[pc] = 0, fail_out[pc] = 0;
        continue;
      case Op::SqrtRaw: {
        Interval a = R[in.a];
        R[in.dst] = {std::sqrt(std::max(a.lo, 0.0)), std::sqrt(std::max(a.hi, 0.0))};
        N[in.dst] = N[in.a] | (a.lo < 0);  // sqrt of a negative value is NaN
        choice_out[pc] = 0, fail_out[pc] = 0;
        continue;
      }
      case Op::Max: {
        // a > b ? a : b: b where either is NaN, and b on a tie (max(+0, -0) is -0).
        Interval a = R[in.a], b = R[in.b];
        const uint8_t na = N[in.a], nb = N[in.b];
        uint8_t choice = !(na | nb) && a.lo >= b.hi && (a.lo != 0 || b.hi != 0) ? 1 : b.lo >= a.hi ? 2 : 0;
        R[in.dst] = {na ? b.lo : std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
        N[in.dst] = nb;
        choice_out[pc] = choice, fail_out[pc] = 0;
        decided_ += choice != 0;
        continue;
      }
      case Op::Min: {
        // a < b ? a : b: as max.
        Interval a = R[in.a], b = R[in.b];
        const uint8_t na = N[in.a], nb = N[in.b];
        uint8_t choice = !(na | nb) && a.hi <= b.lo && (a.hi != 0 || b.lo != 0) ? 1 : b.hi <= a.lo ? 2 : 0;
        R[in.dst] = {std::min(a.lo, b.lo), na ? b.hi : std::min(a.hi, b.hi)};
        N[in.dst] = nb;
        choice_out[pc] = choice, fail_out[pc] = 0;
        decided_ += choice != 0;
        continue;
      }
      default:
        break;
    }
    // Only the register operands (a Call's a, b, c are a function, an offset and a count).
    const int arity = op_info(in.op).arity;
    const bool ra = arity >= 1 && in.a >= 0, rb = arity >= 2 && in.b >= 0, rc = arity >= 3 && in.c >= 0;
    Interval a = ra ? R[in.a] : Interval{}, b = rb ? R[in.b] : Interval{}, c = rc ? R[in.c] : Interval{};
    // Whether each operand may be NaN, and whether the result may be (by default: where an
    // operand may be; the cases below that differ set it).
    const bool na = ra && N[in.a], nb = rb && N[in.b], nc = rc && N[in.c];
    bool nan = na || nb;
    bool fail = false;
    uint8_t choice = 0;
    Interval out = kAll;
    switch (in.op) {
      case Op::Mov: out = a; break;
      case Op::Neg: out = {-a.hi, -a.lo}; break;
      case Op::Abs: out = abs(a); break;
      case Op::Sqrt:
        fail = a.lo < 0;
        [[fallthrough]];
      case Op::SqrtRaw: {
        Interval m = in.op == Op::Sqrt ? abs(a) : Interval{std::max(a.lo, 0.0), std::max(a.hi, 0.0)};
        out = monotone(m, [](double v) { return std::sqrt(v); });
        if (in.op == Op::SqrtRaw) nan = na || a.lo < 0;
        break;
      }
      case Op::Square: out = square(a); break;
      case Op::Exp: out = monotone(a, [](double v) { return std::exp(v); }); break;
      case Op::Log:
      case Op::Logd:
        fail = a.lo <= 0;
        if (a.hi <= 0) {
          out = point(0);
        } else {
          double lo = a.lo > 0 ? (in.op == Op::Log ? std::log(a.lo) : std::log10(a.lo)) : -kInf;
          out = {lo, in.op == Op::Log ? std::log(a.hi) : std::log10(a.hi)};
          if (fail) out = hull(out, point(0));
        }
        break;
      case Op::Sin: out = sin_range(a), nan = na || may_be_inf(a); break;  // sin(inf) is NaN
      case Op::Cos: out = cos_range(a), nan = na || may_be_inf(a); break;
      case Op::Tan: {
        // Monotone between poles; a pole inside (or |cos| < EPS) may fail.
        double k = std::floor((a.lo + M_PI / 2) / M_PI);
        if (a.hi < -M_PI / 2 + M_PI * (k + 1) - 1e-5 && a.lo > -M_PI / 2 + M_PI * k + 1e-5) {
          out = {std::tan(a.lo), std::tan(a.hi)};
        } else {
          fail = true;
        }
        nan = na || may_be_inf(a);  // |cos(inf)| < EPS is false: tan(inf) is NaN
        break;
      }
      case Op::Asin:
      case Op::Acos: {
        fail = a.lo < -1 || a.hi > 1;
        Interval d{std::clamp(a.lo, -1.0, 1.0), std::clamp(a.hi, -1.0, 1.0)};
        out = in.op == Op::Asin ? Interval{std::asin(d.lo), std::asin(d.hi)} : Interval{std::acos(d.hi), std::acos(d.lo)};
        if (fail) out = hull(out, point(0));
        break;
      }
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
      case Op::Frac:
        if (std::trunc(a.lo) == std::trunc(a.hi) && (a.lo >= 0 || a.hi <= 0)) out = {a.lo - std::trunc(a.lo), a.hi - std::trunc(a.hi)};
        else out = {a.lo < 0 ? -1.0 : 0.0, a.hi > 0 ? 1.0 : 0.0};
        nan = na || may_be_inf(a);  // inf - trunc(inf)
        break;
      case Op::Truth: out = truth_of(truth(a), na), nan = false; break;
      case Op::Not: {
        Interval tr = truth_of(truth(a), na);
        out = {1 - tr.hi, 1 - tr.lo};
        nan = false;
        break;
      }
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
      case Op::Div: {
        Interval m = abs(b);
        fail = m.lo < kEps;
        if (b.lo > 0 || b.hi < 0) {
          double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
          out = {*std::min_element(q, q + 4), *std::max_element(q, q + 4)};
        }
        nan = nan || (may_be_inf(a) && may_be_inf(b));  // inf / inf (0 / 0 is the error above)
        break;
      }
      case Op::Pow:
        out = power(a, b, fail);
        nan = nan || (may_be_inf(b) && holds(a, 1));  // exp(inf * log 1)
        fail = fail || (nb && a.lo < 0);  // a NaN exponent is not an integer
        break;
      case Op::DivRaw:
        if (b.lo > 0 || b.hi < 0) {
          double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
          out = {*std::min_element(q, q + 4), *std::max_element(q, q + 4)};
        }
        nan = nan || (may_be_inf(a) && may_be_inf(b)) || (holds(a, 0) && holds(b, 0));
        break;
      case Op::PowRaw:
        if (is_point(b) && b.lo == std::floor(b.lo) && std::fabs(b.lo) <= 64) {
          bool unused = false;
          out = (b.lo >= 0 || a.lo > 0 || a.hi < 0) ? power(a, b, unused) : kAll;
          if (b.lo == 0) out = point(1);
        } else if (a.lo > 0) {
          double p[4] = {std::pow(a.lo, b.lo), std::pow(a.lo, b.hi), std::pow(a.hi, b.lo), std::pow(a.hi, b.hi)};
          out = {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
        } else if (a.lo >= 0 && b.lo > 0) {
          out = {0, std::max(std::pow(a.hi, b.lo), std::pow(a.hi, b.hi))};
        }
        // std::pow of a finite negative base and a finite exponent that is not an integer.
        nan = nan || (a.lo < 0 && a.hi > -kInf && !(is_point(b) && (b.lo == std::floor(b.lo) || std::isinf(b.lo))));
        break;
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
      case Op::Atan2: {
        // The angle of a box that avoids the origin and the cut (negative x axis) is
        // extreme at its corners.
        if (a.lo > 0 || a.hi < 0 || b.lo > 0) {
          double p[4] = {std::atan2(a.lo, b.lo), std::atan2(a.lo, b.hi), std::atan2(a.hi, b.lo), std::atan2(a.hi, b.hi)};
          out = {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
        } else {
          out = {-M_PI, M_PI};
        }
        break;
      }
      case Op::Mod: {
        Interval d = monotone(b, kernels::round_half_up);
        fail = d.lo <= 0 && d.hi >= 0;
        double m = std::max(std::fabs(d.lo), std::fabs(d.hi));
        Interval n = monotone(a, kernels::round_half_up);
        out = {n.lo >= 0 ? 0.0 : -m, n.hi <= 0 ? 0.0 : m};
        if (fail) out = hull(out, point(0));
        nan = nan || may_be_inf(a);  // fmod(inf, d)
        break;
      }
      // The R-functions (r_function() below the switch) are NaN where their first sum
      // (difference) may overflow to the sign the root then cancels: inf - inf.
      case Op::Union:
      case Op::UnionHypot: nan = nan || !(a.lo + b.lo > -kInf); break;  // below
      case Op::Inter: nan = nan || !(a.hi + b.hi < kInf); break;
      case Op::Diff: nan = nan || !(a.hi - b.lo < kInf); break;
      // Comparisons are 0 where an operand is NaN.
      case Op::Lt: out = a.hi < b.lo ? point(1) : (a.lo >= b.hi ? point(0) : kBool); break;
      case Op::Gt: out = a.lo > b.hi ? point(1) : (a.hi <= b.lo ? point(0) : kBool); break;
      case Op::Le: out = a.hi <= b.lo ? point(1) : (a.lo > b.hi ? point(0) : kBool); break;
      case Op::Ge: out = a.lo >= b.hi ? point(1) : (a.hi < b.lo ? point(0) : kBool); break;
      case Op::Eq:
      case Op::Ne: {
        // |a - b| < EPS: 0 where a - b is NaN (so Ne is 1 there).
        Interval d = finite_or_whole({a.lo - b.hi, a.hi - b.lo});
        Interval eq = (d.lo > -kEps && d.hi < kEps) ? point(1) : (abs(d).lo >= kEps ? point(0) : kBool);
        if (nan || sub_nan(a, b)) eq = hull(eq, point(0));
        out = in.op == Op::Eq ? eq : Interval{1 - eq.hi, 1 - eq.lo};
        nan = false;
        break;
      }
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
      case Op::Select:
        // a != 0 ? b : c: a NaN condition takes b.
        if (a.lo > 0 || a.hi < 0) choice = 2, out = b, nan = nb;
        else if (a.lo == 0 && a.hi == 0 && !na) choice = 3, out = c, nan = nc;
        else out = hull(b, c), nan = nb || nc;
        break;
      case Op::Assert:
        // Fires where a == 0 (not where a is NaN); kept where a may be NaN all the same.
        fail = (a.lo <= 0 && a.hi >= 0) || na;
        nan = false;
        break;
      // The fused checks (Emitter::assert_true): NaN is what they look for.
      case Op::AssertNotNaN:
        fail = na;
        nan = false;
        break;
      case Op::AssertFinite:
        fail = na || !finite(a);
        nan = false;
        break;
      case Op::Load: {
        // An index out of range (or NaN) is an error, and element 1 where it is masked.
        Interval k = monotone(a, kernels::round_half_up);
        fail = k.lo < 1 || k.hi > in.c || na;
        int lo = static_cast<int>(std::clamp(k.lo, 1.0, double(in.c))), hi = static_cast<int>(std::clamp(k.hi, 1.0, double(in.c)));
        out = R[t.extra[in.b + lo - 1]];
        nan = false;
        for (int i = lo; i <= hi; ++i) {
          const int32_t r = t.extra[in.b + i - 1];
          out = hull(out, R[r]);
          nan = nan || N[r];
        }
        if (fail) out = hull(out, R[t.extra[in.b]]), nan = nan || N[t.extra[in.b]];
        break;
      }
      case Op::Call: fail = eval_interval_call(t, in, R, N); break;
      case Op::JumpIfNot: case Op::Jump: case Op::LoopCheck: break;
    }
    if (in.op == Op::Union || in.op == Op::UnionHypot || in.op == Op::Inter || in.op == Op::Diff) out = r_function(in.op, a, b);
    // Comparisons: 0 where an operand is NaN.
    if (in.op == Op::Lt || in.op == Op::Gt || in.op == Op::Le || in.op == Op::Ge) {
      if (nan) out = hull(out, point(0));
      nan = false;
    }
    // Where a check may be masked (its guard 0 somewhere in the box), the failing points get
    // the kernel's 0.
    if (fail && returns_zero_on_error(in.op) &&
        (in.guard == kGuardNever || (in.guard >= 0 && holds(R[in.guard], 0))))
      out = hull(out, point(0));
    out = finite_or_whole(out);
    // Library functions round differently at different arguments (libm is not exactly
    // monotone): one ulp outwards keeps every point value inside.
    if (rounds(in.op)) out = widen(out);  // at least one ulp (nextafter is slow)
    // A guard that is 0 over the whole box disarms the check (a NaN guard arms it).
    if (fail && in.guard >= 0 && R[in.guard].lo == 0 && R[in.guard].hi == 0 && !N[in.guard]) fail = false;
    if (in.guard == kGuardNever) fail = false;
    choice_[pc] = choice;
    can_fail_[pc] = fail;
    decided_ += choice != 0 || ((op_info(in.op).flags & kOpErr) && in.op != Op::Call && !fail && in.guard != kGuardNever);
    any_fail |= fail && (op_info(in.op).flags & kOpErr);
    if (in.dst >= 0 && in.op != Op::Call) R[in.dst] = out, N[in.dst] = nan;
  }
  // The point evaluators report a NaN or infinite F or attribute as an error. An F that
  // may be infinite keeps the box from being culled by its sign; an attribute's infinity
  // is found where it is evaluated, at points (attributes never decide a cull), and the
  // attribute forms are often unbounded where every point value is finite.
  bool nan_out = N[t.f_reg] || !std::isfinite(R[t.f_reg].lo) || !std::isfinite(R[t.f_reg].hi);
  for (int32_t r : t.s_out_regs) nan_out |= N[r];
  if (may_fail) *may_fail = any_fail || nan_out;
  return R[t.f_reg];
}

std::shared_ptr<const Tape> IntervalEvaluator::prune() const {
  const Tape& t = *tape_;
  if (!evaluated_ || unbounded_) return tape_;
  // No branch decided and no check disarmed: the tape (already free of dead code) stays.
  if (decided_ == 0) return tape_;
  if (t.single_assignment) return prune_single_assignment(choice_.data(), 1);
  auto out = std::make_shared<Tape>(t.without_code());
  // Written by index into scratch sized once (push_back costs more than the work here).
  std::vector<Instr>& code = code_;
  if (code.size() < t.code.size()) code.resize(t.code.size());
  size_t m = 0;
  // Forward: a decided choice renames its result to the chosen operand (or, where
  // registers are reused, copies it); checks that cannot fire are disarmed.
  const bool rename = t.single_assignment;
  // Scratch kept between calls: only the entries touched here are reset, so pruning a
  // short tape does not cost the length of the original.
  std::vector<int32_t>& alias = alias_;
  std::vector<uint8_t>& live = live_;
  if (alias.size() < static_cast<size_t>(t.num_regs)) {
    size_t old = alias.size();
    alias.resize(t.num_regs);
    for (size_t r = old; r < alias.size(); ++r) alias[r] = static_cast<int32_t>(r);
    live.resize(t.num_regs, 0);
  }
  std::vector<int32_t>& renamed = renamed_;
  renamed.clear();
  auto simple = [](Op op) { return op_info(op).flags == 0 || op_info(op).flags == kOpBuiltin; };
  for (size_t pc = 0; pc < t.code.size(); ++pc) {
    Instr in = t.code[pc];
    if (rename) {
      if (simple(in.op)) {  // the common case, without the general operand walk
        int arity = op_info(in.op).arity;
        if (arity >= 1) in.a = alias[in.a];
        if (arity >= 2) in.b = alias[in.b];
        if (arity >= 3) in.c = alias[in.c];
      } else {
        for_each_reg(*out, in, [&](int32_t& r) { if (r >= 0) r = alias[r]; }, [](int32_t&) {});
      }
    }
    if (choice_[pc]) {
      int32_t src = choice_[pc] == 1 ? in.a : choice_[pc] == 2 ? in.b : in.c;
      if (rename) alias[in.dst] = src, renamed.push_back(in.dst);
      else code[m++] = {Op::Mov, in.dst, src, -1, -1, kGuardAlways, -1};
      continue;
    }
    if ((op_info(in.op).flags & kOpErr) && in.op != Op::Call && !can_fail_[pc]) {
      if (is_check(in.op)) continue;
      in.guard = kGuardNever;
    }
    code[m++] = in;
  }
  if (rename) {
    out->f_reg = alias[out->f_reg];
    for (int32_t& r : out->s_out_regs) r = alias[r];
    for (int32_t r : renamed) alias[r] = r;
  }
  // Backward liveness (registers are reused, so a write ends a lifetime): keep what the
  // outputs and the armed checks need.
  live[out->f_reg] = 1;
  for (int32_t r : out->s_out_regs) live[r] = 1;
  std::vector<uint8_t>& keep = keep_;
  keep.assign(m, 0);
  size_t kept = 0;
  for (size_t i = m; i-- > 0;) {
    Instr& in = code[i];
    if (simple(in.op)) {
      if (!live[in.dst]) continue;
      keep[i] = 1, ++kept;
      live[in.dst] = 0;
      int arity = op_info(in.op).arity;
      if (arity >= 1) live[in.a] = 1;
      if (arity >= 2) live[in.b] = 1;
      if (arity >= 3) live[in.c] = 1;
      continue;
    }
    bool needed = (op_info(in.op).flags & kOpErr) && in.op != Op::Call && in.guard != kGuardNever;
    for_each_reg(*out, in, [](int32_t&) {}, [&](int32_t& r) { if (r >= 0 && live[r]) needed = true; });
    if (!needed) continue;
    keep[i] = 1, ++kept;
    for_each_reg(*out, in, [](int32_t&) {}, [&](int32_t& r) { if (r >= 0) live[r] = 0; });
    for_each_reg(*out, in, [&](int32_t& r) { if (r >= 0) live[r] = 1; }, [](int32_t&) {});
  }
  out->code.resize(kept);
  for (size_t i = 0, k = 0; i < m; ++i)
    if (keep[i]) out->code[k++] = code[i];
  // Leave the scratch clean: what is still marked live is read by a kept instruction.
  for (Instr& in : out->code) {
    if (simple(in.op)) {
      int arity = op_info(in.op).arity;
      if (arity >= 1) live[in.a] = 0;
      if (arity >= 2) live[in.b] = 0;
      if (arity >= 3) live[in.c] = 0;
      continue;
    }
    for_each_reg(*out, in, [&](int32_t& r) { if (r >= 0) live[r] = 0; }, [&](int32_t& r) { if (r >= 0) live[r] = 0; });
  }
  live[out->f_reg] = 0;
  for (int32_t r : out->s_out_regs) live[r] = 0;
  return out;
}

// Per op: its arity when it reads only a, b, c, writes dst and raises no error (the ops
// pruning handles inline), else kComplex.
constexpr uint8_t kComplex = 0xff;
constexpr auto kSimpleArity = [] {
  std::array<uint8_t, kOpCount> t{};
  for (int i = 0; i < kOpCount; ++i) {
    unsigned f = kOpInfo[i].flags;
    t[i] = (f == 0 || f == kOpBuiltin) ? static_cast<uint8_t>(kOpInfo[i].arity) : kComplex;
  }
  return t;
}();

// Single assignment (no register is written twice): one backward pass marks what the
// outputs and the armed checks need, following a decided choice to its chosen operand only;
// one forward pass over the marked instructions renames and copies them. Dead code costs a
// few loads, which matters because most of a long tape dies in a small region. The result
// is single assignment too, with its registers renumbered densely after the constants
// (which stay where they are, shared by the family): the evaluators of a small region then
// touch a few kilobytes of registers, not ones spread over the whole tape's register file.
std::shared_ptr<const Tape> IntervalEvaluator::prune_single_assignment(const uint8_t* choice, size_t stride) const {
  const Tape& t = *tape_;
  const size_t n = t.code.size();
  std::vector<int32_t>& alias = alias_;
  std::vector<uint8_t>& live_v = live_;
  if (alias.size() < static_cast<size_t>(t.num_regs)) {
    size_t old = alias.size();
    alias.resize(t.num_regs);
    for (size_t r = old; r < alias.size(); ++r) alias[r] = static_cast<int32_t>(r);
    live_v.resize(t.num_regs, 0);
  }
  // A check that cannot fire in the box is disarmed (an Assert disappears).
  auto disarmed = [&](const Instr& in, size_t pc) {
    return (op_info(in.op).flags & kOpErr) && in.op != Op::Call && !can_fail_[pc];
  };
  // The backward pass lists the instructions it keeps (pc) and the decided choices it
  // renames away (~pc), last first; the forward pass walks that list only.
  if (order_.size() < n) order_.resize(n);
  int32_t* order = order_.data();
  size_t listed = 0;
  uint8_t* live = live_v.data();
  int32_t* al = alias.data();
  const Instr* code = t.code.data();
  live[t.f_reg] = 1;
  for (int32_t r : t.s_out_regs) live[r] = 1;
  size_t kept = 0;
  for (size_t pc = n; pc-- > 0;) {
    const Instr& in = code[pc];
    const uint8_t arity = kSimpleArity[static_cast<int>(in.op)];
    if (arity != kComplex) {
      if (!live[in.dst]) continue;
      if (uint8_t ch = choice[pc * stride]) {
        live[ch == 1 ? in.a : ch == 2 ? in.b : in.c] = 1;
        order[listed++] = ~static_cast<int32_t>(pc);
        continue;
      }
      order[listed++] = static_cast<int32_t>(pc), ++kept;
      if (arity >= 1) live[in.a] = 1;
      if (arity >= 2) live[in.b] = 1;
      if (arity >= 3) live[in.c] = 1;
      continue;
    }
    Instr copy = in;
    bool armed = (op_info(in.op).flags & kOpErr) && in.op != Op::Call && in.guard != kGuardNever;
    if (disarmed(in, pc)) {
      if (is_check(in.op)) continue;
      copy.guard = kGuardNever;
      armed = false;
    }
    bool needed = armed;
    for_each_reg(t, copy, [](int) {}, [&](int r) { if (r >= 0 && live[r]) needed = true; });
    if (!needed) continue;
    order[listed++] = static_cast<int32_t>(pc), ++kept;
    for_each_reg(t, copy, [&](int r) { if (r >= 0) live[r] = 1; }, [](int) {});
  }
  auto out = std::make_shared<Tape>(t.without_code());
  out->code.resize(kept);
  Instr* dst_code = out->code.data();
  // The original registers given new numbers, to reset alias[] at the end.
  std::vector<int32_t>& renamed = renamed_;
  // Every instruction renames its dst, a Call also the outputs of its 'w' arrays (in extra).
  const size_t most = n + t.extra.size() + t.x_regs.size() + t.s_in_regs.size();
  if (renamed.size() < most) renamed.resize(most);
  int32_t* ren = renamed.data();
  size_t nren = 0;
  int32_t next = static_cast<int32_t>(t.constants().size());
  auto fresh = [&](int32_t& r) {
    if (r < 0) return;
    al[r] = next;
    ren[nren++] = r;
    r = next++;
  };
  for (int32_t& r : out->x_regs) fresh(r);
  for (int32_t& r : out->s_in_regs) fresh(r);
  size_t k = 0;
  for (size_t i = listed; i-- > 0;) {
    const bool alias_only = order[i] < 0;
    const size_t pc = static_cast<size_t>(alias_only ? ~order[i] : order[i]);
    Instr in = code[pc];
    if (alias_only) {
      const uint8_t ch = choice[pc * stride];
      const int32_t src = ch == 1 ? in.a : ch == 2 ? in.b : in.c;
      live[src] = 0;
      al[in.dst] = al[src];
      ren[nren++] = in.dst;
      continue;
    }
    const uint8_t arity = kSimpleArity[static_cast<int>(in.op)];
    if (arity != kComplex) {
      if (arity >= 1) live[in.a] = 0, in.a = al[in.a];
      if (arity >= 2) live[in.b] = 0, in.b = al[in.b];
      if (arity >= 3) live[in.c] = 0, in.c = al[in.c];
      al[in.dst] = next;
      ren[nren++] = in.dst;
      in.dst = next++;
    } else {
      if (disarmed(in, pc)) in.guard = kGuardNever;
      for_each_reg(*out, in, [&](int32_t& r) { if (r >= 0) live[r] = 0, r = al[r]; }, fresh);
    }
    dst_code[k++] = in;
  }
  out->num_regs = next;
  live[t.f_reg] = 0;
  for (int32_t r : t.s_out_regs) live[r] = 0;
  out->f_reg = al[t.f_reg];
  for (int32_t& r : out->s_out_regs) r = al[r];
  for (size_t i = 0; i < nren; ++i) al[ren[i]] = ren[i];
  return out;
}

// --- Four boxes at once ----------------------------------------------------------------
// The quarters of a tile are evaluated over their parent's tape in one pass: one
// instruction dispatch and one operand lookup serve four ranges, and the lane loops below
// vectorise. Each lane computes exactly what eval() computes for its box (same
// expressions, same order), so choices, pruned tapes and culling are the same.

bool IntervalEvaluator::four_wide(const Tape& t) {
  if (!t.straight_line() || !t.single_assignment) return false;
  for (const Instr& in : t.code) {
    switch (in.op) {
      case Op::Add: case Op::Sub: case Op::Mul: case Op::Square: case Op::Neg: case Op::SqrtRaw:
      case Op::Max: case Op::Min: case Op::Mov: case Op::Abs:
        break;
      default:
        return false;
    }
  }
  return true;
}

namespace {
inline double nan_to(double v, double whole) { return std::isnan(v) ? whole : v; }
}  // namespace

void IntervalEvaluator::eval4(const Interval* const x[4], const Interval* s_in, Interval F[4], bool may_fail[4]) {
  const Tape& t = *tape_;
  evaluated_ = false;
  evaluated4_ = true;
  unbounded_ = false;
  if (!regs4_ready_ || regs4_family_ != t.family || regs4_.size() < static_cast<size_t>(t.num_regs)) {
    if (regs4_.size() < static_cast<size_t>(t.num_regs)) regs4_.resize(t.num_regs);
    nan4_.assign(regs4_.size(), Nan4{});
    constants4_finite_ = true;
    for (size_t i = 0; i < t.constants().size(); ++i) {
      const double v = t.constants()[i];
      const Interval r = std::isnan(v) ? kAll : point(v);
      constants4_finite_ = constants4_finite_ && std::isfinite(v);
      for (int k = 0; k < 4; ++k) regs4_[i].lo[k] = r.lo, regs4_[i].hi[k] = r.hi, nan4_[i].box[k] = std::isnan(v);
    }
    regs4_family_ = t.family;
    regs4_ready_ = true;
  }
  Ranges4* R = regs4_.data();
  Nan4* N = nan4_.data();
  // Without an infinite end anywhere (constants, boxes, results) and without sqrt_raw of a
  // range reaching below 0, nothing here can be NaN, and without a tie between the ends
  // min/max compare no zero signs: a first pass without the flags says whether that is so
  // (the usual case); otherwise a second pass keeps them.
  bool finite = constants4_finite_;
  auto input = [&](int reg, int k, Interval v) {
    N[reg].box[k] = std::isnan(v.lo) || std::isnan(v.hi);
    finite = finite && std::isfinite(v.lo) && std::isfinite(v.hi);
    v = finite_or_whole(v);
    R[reg].lo[k] = v.lo, R[reg].hi[k] = v.hi;
  };
  for (int i = 0; i < t.x_dim; ++i)
    for (int k = 0; k < 4; ++k) input(t.x_regs[i], k, x[k][i]);
  for (int i = 0; i < t.s_dim; ++i)
    for (int k = 0; k < 4; ++k) input(t.s_in_regs[i], k, s_in ? s_in[i] : point(0));
  const size_t n = t.code.size();
  choice4_.resize(4 * n);
  uint8_t* choice = choice4_.data();
  long decided[4] = {0, 0, 0, 0};
  // One pass; kNaN: with the flags, else returns false where it met what could make NaN.
  auto pass = [&](auto track) {
    constexpr bool kNaN = decltype(track)::value;
    // The sum of the widths of what add, sub, mul and square give: not finite once one of
    // them has an infinite end (a sum overflowing to inf only costs the second pass).
    double widths[4] = {0, 0, 0, 0};
    int special = 0;  // sqrt_raw below 0, a min/max tie, an op of no four-wide form
    for (int k = 0; k < 4; ++k) decided[k] = 0;
    for (size_t pc = 0; pc < n; ++pc) {
      const Instr& in = t.code[pc];
      Ranges4& d = R[in.dst];
      const Ranges4& a = R[in.a];
      [[maybe_unused]] Nan4& nd = N[in.dst];
      [[maybe_unused]] const Nan4 na = kNaN ? N[in.a] : Nan4{};
      uint8_t* ch = choice + 4 * pc;
      // max as eval(): a only where neither may be NaN and not on a tie at 0 (without ties,
      // a.lo >= b.hi is a.lo > b.hi); b where a may be NaN. min(a, b) is exactly
      // -max(-a, -b) (ties and NaN take b in both, negation is exact), so it runs the same
      // code on the mirrored ranges.
      auto minmax = [&](auto is_max) {
        constexpr bool kMax = decltype(is_max)::value;
        const Ranges4& b = R[in.b];
        [[maybe_unused]] const Nan4 nb = kNaN ? N[in.b] : Nan4{};
        for (int k = 0; k < 4; ++k) {
          const double alo = kMax ? a.lo[k] : -a.hi[k], ahi = kMax ? a.hi[k] : -a.lo[k];
          const double blo = kMax ? b.lo[k] : -b.hi[k], bhi = kMax ? b.hi[k] : -b.lo[k];
          const bool clean = !kNaN || !(na.box[k] | nb.box[k]);
          const bool na_k = kNaN && na.box[k];
          bool c1 = alo >= bhi;
          if constexpr (kNaN) c1 = c1 & clean & ((alo != 0) | (bhi != 0));
          else special |= alo == bhi;  // a tie: the second pass decides it
          const uint8_t c = c1 ? 1 : blo >= ahi ? 2 : 0;
          const double lo = na_k ? blo : std::max(alo, blo), hi = std::max(ahi, bhi);
          d.lo[k] = kMax ? lo : -hi, d.hi[k] = kMax ? hi : -lo;
          if constexpr (kNaN) nd.box[k] = nb.box[k];
          ch[k] = c;
          decided[k] += c != 0;
        }
      };
      switch (in.op) {
        case Op::Add: {
          const Ranges4& b = R[in.b];
          for (int k = 0; k < 4; ++k) {
            const double lo = a.lo[k] + b.lo[k], hi = a.hi[k] + b.hi[k];
            d.lo[k] = nan_to(lo, -kInf);
            d.hi[k] = nan_to(hi, kInf);
            if constexpr (!kNaN) widths[k] += d.hi[k] - d.lo[k];
          }
          if constexpr (kNaN) {
            const Nan4 nb = N[in.b];
            for (int k = 0; k < 4; ++k)
              nd.box[k] = na.box[k] | nb.box[k] | add_nan({a.lo[k], a.hi[k]}, {b.lo[k], b.hi[k]});
          }
          break;
        }
        case Op::Sub: {
          const Ranges4& b = R[in.b];
          if constexpr (kNaN) {
            const Nan4 nb = N[in.b];
            for (int k = 0; k < 4; ++k)
              nd.box[k] = na.box[k] | nb.box[k] | sub_nan({a.lo[k], a.hi[k]}, {b.lo[k], b.hi[k]});
          }
          for (int k = 0; k < 4; ++k) {
            const double lo = a.lo[k] - b.hi[k], hi = a.hi[k] - b.lo[k];
            d.lo[k] = nan_to(lo, -kInf);
            d.hi[k] = nan_to(hi, kInf);
            if constexpr (!kNaN) widths[k] += d.hi[k] - d.lo[k];
          }
          break;
        }
        case Op::Mul:
          if (in.a != in.b) {
            const Ranges4& b = R[in.b];
            if constexpr (kNaN) {
              const Nan4 nb = N[in.b];
              for (int k = 0; k < 4; ++k)
                nd.box[k] = na.box[k] | nb.box[k] | mul_nan({a.lo[k], a.hi[k]}, {b.lo[k], b.hi[k]});
            }
            double lo[4], hi[4];
            for (int k = 0; k < 4; ++k) {
              // mul(): the products' minimum and maximum, first one kept on ties (as min_element).
              const double p0 = mul0(a.lo[k], b.lo[k]), p1 = mul0(a.lo[k], b.hi[k]);
              const double p2 = mul0(a.hi[k], b.lo[k]), p3 = mul0(a.hi[k], b.hi[k]);
              double m = p0, M = p0;
              m = p1 < m ? p1 : m, M = M < p1 ? p1 : M;
              m = p2 < m ? p2 : m, M = M < p2 ? p2 : M;
              m = p3 < m ? p3 : m, M = M < p3 ? p3 : M;
              lo[k] = m, hi[k] = M;
            }
            for (int k = 0; k < 4; ++k) {
              d.lo[k] = nan_to(lo[k], -kInf), d.hi[k] = nan_to(hi[k], kInf);
              if constexpr (!kNaN) widths[k] += d.hi[k] - d.lo[k];
            }
            break;
          }
          [[fallthrough]];
        case Op::Square:
          for (int k = 0; k < 4; ++k) {
            // square(), without branches.
            const double l = a.lo[k], h = a.hi[k], l2 = l * l, h2 = h * h;
            const double lo = l >= 0 ? l2 : (h <= 0 ? h2 : 0.0);
            const double hi = l >= 0 ? h2 : (h <= 0 ? l2 : std::max(l2, h2));
            d.lo[k] = nan_to(lo, -kInf);
            d.hi[k] = nan_to(hi, kInf);
            if constexpr (!kNaN) widths[k] += d.hi[k] - d.lo[k];
          }
          if constexpr (kNaN) nd = na;
          break;
        case Op::Neg:
          for (int k = 0; k < 4; ++k) {
            const double lo = -a.hi[k], hi = -a.lo[k];
            d.lo[k] = lo, d.hi[k] = hi;
          }
          if constexpr (kNaN) nd = na;
          break;
        case Op::SqrtRaw:
          for (int k = 0; k < 4; ++k) {
            if constexpr (kNaN) nd.box[k] = na.box[k] | (a.lo[k] < 0);
            else special |= a.lo[k] < 0;
            d.lo[k] = std::sqrt(std::max(a.lo[k], 0.0));
            d.hi[k] = std::sqrt(std::max(a.hi[k], 0.0));
          }
          break;
        case Op::Mov:
          d = a;
          if constexpr (kNaN) nd = na;
          break;
        case Op::Abs:
          for (int k = 0; k < 4; ++k) {
            const Interval r = abs(Interval{a.lo[k], a.hi[k]});
            d.lo[k] = r.lo, d.hi[k] = r.hi;
          }
          if constexpr (kNaN) nd = na;
          break;
        case Op::Max: minmax(std::true_type{}); continue;
        case Op::Min: minmax(std::false_type{}); continue;
        default:
          // four_wide() admits no other op.
          for (int k = 0; k < 4; ++k) d.lo[k] = -kInf, d.hi[k] = kInf;
          if constexpr (kNaN) nd = Nan4{{1, 1, 1, 1}};
          else special = 1;
          break;
      }
      ch[0] = ch[1] = ch[2] = ch[3] = 0;
    }
    return special == 0 && std::isfinite(widths[0] + widths[1] + widths[2] + widths[3]);
  };
  const bool clean = finite && pass(std::false_type{});
  if (!clean) pass(std::true_type{});
  for (int k = 0; k < 4; ++k) {
    F[k] = {R[t.f_reg].lo[k], R[t.f_reg].hi[k]};
    decided4_[k] = decided[k];
    if (may_fail) {
      // As eval(): the ops here raise no errors, but a NaN or infinite F or attribute is one.
      const bool f_unbounded = !std::isfinite(R[t.f_reg].lo[k]) || !std::isfinite(R[t.f_reg].hi[k]);
      bool nan = (!clean && N[t.f_reg].box[k]) || f_unbounded;
      for (int32_t r : t.s_out_regs) nan |= !clean && N[r].box[k];
      may_fail[k] = nan;
    }
  }
}

std::shared_ptr<const Tape> IntervalEvaluator::prune4(int k) const {
  if (!evaluated4_ || decided4_[k] == 0) return tape_;
  // four_wide() tapes hold no op that can fail, so can_fail_ is not consulted.
  return prune_single_assignment(choice4_.data() + k, 4);
}

}  // namespace hfx
