// The interval evaluator on four boxes at once (IntervalEvaluator::eval4).
#include <algorithm>
#include <cmath>

#include "hfx/interval.h"
#include "interval_nan.h"

namespace hfx {

using namespace interval_math;
using namespace interval_nan;

// --- Four boxes at once ----------------------------------------------------------------
// The quarters of a tile are evaluated over their parent's tape in one pass: one
// instruction dispatch and one operand lookup serve four ranges, and the lane loops below
// vectorise. Each lane computes exactly what eval() computes for its box (same
// expressions, same order), so choices, pruned tapes and culling are the same.

bool IntervalEvaluator::four_wide(const Tape& t) {
  if (!t.straight_line() || !t.single_assignment) return false;
  for (const Instr& in : t.code)
    if (!(op_info(in.op).flags & kOpFourWide)) return false;
  return true;
}

namespace {
inline double nan_to(double v, double whole) { return std::isnan(v) ? whole : v; }

// One pass of eval4 over the code: with kNaN the NaN flags, else without them, noting where
// something could make NaN (the caller then runs the pass with them).
template <bool kNaN, class Ranges, class Nans>
struct FourWidePass {
  Ranges* R;
  Nans* N;
  uint8_t* choice;
  long* decided;
  // The sum of the widths of what add, sub, mul and square give: not finite once one of
  // them has an infinite end (a sum overflowing to inf only costs the second pass).
  double widths[4] = {0, 0, 0, 0};
  int special = 0;  // sqrt_raw below 0, a min/max tie, an op of no four-wide form

  // max as eval(): a only where neither may be NaN and not on a tie at 0 (without ties,
  // a.lo >= b.hi is a.lo > b.hi); b where a may be NaN. min(a, b) is exactly
  // -max(-a, -b) (ties and NaN take b in both, negation is exact), so it runs the same
  // code on the mirrored ranges.
  template <bool kMax>
  void minmax(const Instr& in, Ranges& d, const Ranges& a, [[maybe_unused]] Nans& nd, [[maybe_unused]] const Nans& na, uint8_t* ch) {
    const Ranges& b = R[in.b];
    [[maybe_unused]] const Nans nb = kNaN ? N[in.b] : Nans{};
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
  }
  void add(const Instr& in, Ranges& d, const Ranges& a, [[maybe_unused]] Nans& nd, [[maybe_unused]] const Nans& na) {
    const Ranges& b = R[in.b];
    for (int k = 0; k < 4; ++k) {
      const double lo = a.lo[k] + b.lo[k], hi = a.hi[k] + b.hi[k];
      d.lo[k] = nan_to(lo, -kInf);
      d.hi[k] = nan_to(hi, kInf);
      if constexpr (!kNaN) widths[k] += d.hi[k] - d.lo[k];
    }
    if constexpr (kNaN) {
      const Nans nb = N[in.b];
      for (int k = 0; k < 4; ++k)
        nd.box[k] = na.box[k] | nb.box[k] | add_nan({a.lo[k], a.hi[k]}, {b.lo[k], b.hi[k]});
    }
  }
  void sub(const Instr& in, Ranges& d, const Ranges& a, [[maybe_unused]] Nans& nd, [[maybe_unused]] const Nans& na) {
    const Ranges& b = R[in.b];
    if constexpr (kNaN) {
      const Nans nb = N[in.b];
      for (int k = 0; k < 4; ++k)
        nd.box[k] = na.box[k] | nb.box[k] | sub_nan({a.lo[k], a.hi[k]}, {b.lo[k], b.hi[k]});
    }
    for (int k = 0; k < 4; ++k) {
      const double lo = a.lo[k] - b.hi[k], hi = a.hi[k] - b.lo[k];
      d.lo[k] = nan_to(lo, -kInf);
      d.hi[k] = nan_to(hi, kInf);
      if constexpr (!kNaN) widths[k] += d.hi[k] - d.lo[k];
    }
  }
  void mul(const Instr& in, Ranges& d, const Ranges& a, [[maybe_unused]] Nans& nd, [[maybe_unused]] const Nans& na) {
    const Ranges& b = R[in.b];
    if constexpr (kNaN) {
      const Nans nb = N[in.b];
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
  }
  void square(const Instr& in, Ranges& d, const Ranges& a, [[maybe_unused]] Nans& nd, [[maybe_unused]] const Nans& na) {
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
  }
  void neg(const Instr& in, Ranges& d, const Ranges& a, [[maybe_unused]] Nans& nd, [[maybe_unused]] const Nans& na) {
    for (int k = 0; k < 4; ++k) {
      const double lo = -a.hi[k], hi = -a.lo[k];
      d.lo[k] = lo, d.hi[k] = hi;
    }
    if constexpr (kNaN) nd = na;
  }
  void sqrt_raw(const Instr& in, Ranges& d, const Ranges& a, [[maybe_unused]] Nans& nd, [[maybe_unused]] const Nans& na) {
    for (int k = 0; k < 4; ++k) {
      if constexpr (kNaN) nd.box[k] = na.box[k] | (a.lo[k] < 0);
      else special |= a.lo[k] < 0;
      d.lo[k] = std::sqrt(std::max(a.lo[k], 0.0));
      d.hi[k] = std::sqrt(std::max(a.hi[k], 0.0));
    }
  }
  void mov(const Instr& in, Ranges& d, const Ranges& a, [[maybe_unused]] Nans& nd, [[maybe_unused]] const Nans& na) {
    d = a;
    if constexpr (kNaN) nd = na;
  }
  void abs(const Instr& in, Ranges& d, const Ranges& a, [[maybe_unused]] Nans& nd, [[maybe_unused]] const Nans& na) {
    for (int k = 0; k < 4; ++k) {
      const Interval r = interval_math::abs(Interval{a.lo[k], a.hi[k]});
      d.lo[k] = r.lo, d.hi[k] = r.hi;
    }
    if constexpr (kNaN) nd = na;
  }
  // The four-wide ops only (four_wide()); returns whether nothing could have made NaN.
  bool run(const Tape& t) {
    for (int k = 0; k < 4; ++k) decided[k] = 0;
    const size_t n = t.code.size();
    for (size_t pc = 0; pc < n; ++pc) {
      const Instr& in = t.code[pc];
      Ranges& d = R[in.dst];
      const Ranges& a = R[in.a];
      Nans& nd = N[in.dst];
      const Nans na = kNaN ? N[in.a] : Nans{};
      uint8_t* ch = choice + 4 * pc;
      // The ops of the table's kOpFourWide; four_wide() admits no other (true: a choice made).
      const bool chose = with_static_op(in.op, [&](auto op) __attribute__((always_inline)) {
        constexpr Op O = decltype(op)::value;
        if constexpr ((op_info(O).flags & kOpFourWide) == 0) {
          for (int k = 0; k < 4; ++k) d.lo[k] = -kInf, d.hi[k] = kInf;
          if constexpr (kNaN) nd = Nans{{1, 1, 1, 1}};
          else special = 1;
        } else if constexpr (O == Op::Add) {
          add(in, d, a, nd, na);
        } else if constexpr (O == Op::Sub) {
          sub(in, d, a, nd, na);
        } else if constexpr (O == Op::Mul) {
          if (in.a != in.b) mul(in, d, a, nd, na);
          else square(in, d, a, nd, na);
        } else if constexpr (O == Op::Square) {
          square(in, d, a, nd, na);
        } else if constexpr (O == Op::Neg) {
          neg(in, d, a, nd, na);
        } else if constexpr (O == Op::SqrtRaw) {
          sqrt_raw(in, d, a, nd, na);
        } else if constexpr (O == Op::Mov) {
          mov(in, d, a, nd, na);
        } else if constexpr (O == Op::Abs) {
          abs(in, d, a, nd, na);
        } else if constexpr (O == Op::Max || O == Op::Min) {
          minmax<O == Op::Max>(in, d, a, nd, na, ch);
          return true;
        } else {
          static_assert(kMissingForm<O>, "an op the table marks kOpFourWide needs its four-wide form here");
        }
        return false;
      });
      if (chose) continue;
      ch[0] = ch[1] = ch[2] = ch[3] = 0;
    }
    return special == 0 && std::isfinite(widths[0] + widths[1] + widths[2] + widths[3]);
  }
};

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
    FourWidePass<decltype(track)::value, Ranges4, Nan4> p{R, N, choice, decided};
    return p.run(t);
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

}  // namespace hfx
