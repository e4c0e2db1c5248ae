// The lane loops of the batch evaluator: each op runs over up to kLanes points in a tight
// loop that the compiler vectorises. Loops that could not be straightened run under lane
// masks. Included once per instruction-set level with HFX_BATCH_NS naming the namespace
// (batch_sse2.cpp, batch_avx2.cpp, batch_avx512.cpp), each compiled with its -march.
//
// Everything here must stay inside HFX_BATCH_NS or be inlined: an out-of-line inline
// function shared with other files (std::fill_n<double*...>, kernels::apply) would be one
// weak symbol for the whole program, and the linker could keep the AVX-512 copy for the
// baseline callers too (tests/simd_symbols.sh checks the objects define none). Hence plain
// loops, no std::vector, and the lane-by-lane ops called out of line in batch.cpp.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "batch_lanes.h"
#include "ir/kernels.h"
#include "ir/op_kernels.h"
#include "vec_math.h"

#ifndef HFX_BATCH_NS
#error "define HFX_BATCH_NS before including batch_run.h"
#endif

namespace hfx::HFX_BATCH_NS {

// d[i] = EXPR(va, vb, vc) for the nv lanes (n rounded up to kPad, see run()). Constant
// operands are read as scalars: a large tape's constants would otherwise fill the cache
// with broadcast copies.
#define HFX_LANES(EXPR)                                                           \
  {                                                                               \
    const bool ka = in.a >= 0 && in.a < nconst, kb = in.b >= 0 && in.b < nconst; \
    const T sa = ka ? a[0] : T(0), sb = kb ? b[0] : T(0);                        \
    auto body = [&](auto A_const, auto B_const) {                                 \
      constexpr bool KA = decltype(A_const)::value, KB = decltype(B_const)::value; \
      for (int i = 0; i < nv; ++i) {                                              \
        const T va = KA ? sa : a[i];                                              \
        const T vb = KB ? sb : b[i];                                              \
        const T vc = c[i];                                                        \
        (void)va;                                                                 \
        (void)vb;                                                                 \
        (void)vc;                                                                 \
        d[i] = (EXPR);                                                            \
      }                                                                           \
    };                                                                            \
    if (ka) {                                                                     \
      if (kb) body(std::true_type{}, std::true_type{});                           \
      else body(std::true_type{}, std::false_type{});                             \
    } else {                                                                      \
      if (kb) body(std::false_type{}, std::true_type{});                          \
      else body(std::false_type{}, std::false_type{});                            \
    }                                                                             \
  }

// d[i] = F(a[i]) over the nv lanes, F one of vec_math.h's float functions.
#define HFX_VEC_LANES(F)                        \
  {                                             \
    for (int i = 0; i < nv; ++i) d[i] = F(a[i]); \
  }

template <class T>
void finish(const Tape& t, int n, BatchLanes<T>& s, bool clean = false);

// p, as an expression that depends on the op O (see the sin/cos lanes in run()).
template <Op O, class P>
__attribute__((always_inline)) inline P dependent_on(P p) {
  return p;
}

// The elementwise loops run over nv = n rounded up to a multiple of kPad lanes, so that
// they have no remainder loop at any vector width; the padding lanes compute on stale
// values that no one reads (FP exceptions are masked) and stay out of masks and errors.
constexpr int kPad = 16;

// One batch's run of the tape: what the ops' loops share. A local of run(), handed to the
// per-kind functions below, which are inlined (the compiler keeps its fields in registers).
template <class T>
struct LaneRun {
  static constexpr int kLanes = BatchLanes<T>::kLanes;
  const Tape& t;
  BatchLanes<T>& s;
  T* R;
  int32_t* err;
  const char** msg;
  uint8_t* mask;
  int n, nv, nconst;
  int depth;  // loops being executed: s.loop_pc[0..depth)
};

// One instruction and its operands' lanes (a register's lanes, or R where there is none).
template <class T>
struct LaneOperands {
  const Instr& in;
  int pc;
  T* d;
  const T *a, *b, *c;
};

// Domain checks: one vectorised pass asks whether any lane is bad at all (the common answer
// is no); only then the branchy pass records errors lane by lane.
template <class T, class Bad>
__attribute__((always_inline)) inline void fail_where(LaneRun<T>& r, const Instr& in, int pc, const char* message,
                                                      Bad&& bad) {
  const int n = r.n, nv = r.nv;
  int any = 0;  // an int, not a bool: gcc vectorises this reduction only then
  for (int i = 0; i < nv; ++i) any |= bad(i) ? 1 : 0;
  if (!any) return;
  const T* g = in.guard >= 0 ? r.R + in.guard * r.kLanes : nullptr;
  for (int i = 0; i < n; ++i)
    if (r.err[i] == kBatchOk && r.mask[i] && (!g || g[i] != 0) && in.guard != kGuardNever && bad(i))
      r.err[i] = pc, r.msg[i] = message;
}

// Kind Value: an arithmetic op over the lanes, its kernel (ir/op_kernels.h) after its domain
// check, except where the lane loops have a form of their own: the float vector math of
// vec_math.h (branch-free, taking the constant registers' broadcast lanes as any other; the
// double lanes call libm, the reference), and the ops run point by point through the scalar
// kernels (run_scalar_op_lanes).
template <Op O, class T>
__attribute__((always_inline)) inline void value_lanes(LaneRun<T>& r, const LaneOperands<T>& o) {
  constexpr bool kVecMath = std::is_same_v<T, float>;
  const Tape& t = r.t;
  const Instr& in = o.in;
  const int pc = o.pc, n = r.n, nv = r.nv, nconst = r.nconst;
  T* d = o.d;
  const T *a = o.a, *b = o.b, *c = o.c;
  // The vector-math calls take float lanes: their operands made dependent on O, so that
  // clang checks them only where their branch is kept (T = float), as it checks a template's.
  const auto* fa = dependent_on<O>(a);
  const auto* fb = dependent_on<O>(b);
  auto* fd = dependent_on<O>(d);
  if constexpr (O == Op::Mov) {
    if (r.depth > 0) {  // in a loop: only the lanes still in it
      for (int i = 0; i < n; ++i) d[i] = r.mask[i] ? a[i] : d[i];
      return;
    }
  }
  if constexpr (kVecMath && O == Op::Exp) {
    HFX_VEC_LANES(vm::exp_f)
  } else if constexpr (kVecMath && O == Op::Atan) {
    HFX_VEC_LANES(vm::atan_f)
  } else if constexpr (kVecMath && O == Op::Sinh) {
    HFX_VEC_LANES(vm::sinh_f)
  } else if constexpr (kVecMath && O == Op::Cosh) {
    HFX_VEC_LANES(vm::cosh_f)
  } else if constexpr (kVecMath && O == Op::Tanh) {
    HFX_VEC_LANES(vm::tanh_f)
  } else if constexpr (kVecMath && (O == Op::Sin || O == Op::Cos)) {
    if (!vm::sincos_lanes(fa, fd, n, nv, O == Op::Cos)) HFX_LANES((kernels::value<O, T>(va, vb, vc)))  // |x| > 2^20: libm
  } else if constexpr (kVecMath && O == Op::PowRaw) {
    vm::pow_lanes(fa, fb, fd, n, nv, [](float x, float y) { return std::pow(x, y); });
  } else if constexpr (kVecMath && O == Op::Atan2) {
    vm::atan2_lanes(fa, fb, fd, n, nv, [](float y, float x) { return std::atan2(y, x); });
  } else if constexpr (kVecMath && (O == Op::Log || O == Op::Logd)) {
    // kernels::apply's rule: an error and 0 for a <= 0; NaN and +Inf through libm
    fail_where(r, in, pc, kernels::domain_error<O, T>(0, 0), [&](int i) { return kernels::domain_error<O, T>(a[i], b[i]) != nullptr; });
    if constexpr (O == Op::Log)
      vm::log_lanes(fa, fd, n, nv, false, [](float x) { return x <= 0 ? 0.0f : float(std::log(double(x))); });
    else
      vm::log_lanes(fa, fd, n, nv, true, [](float x) { return x <= 0 ? 0.0f : float(std::log10(double(x))); });
  } else if constexpr (kVecMath && O == Op::Pow) {
    if (!vm::hyperfun_pow_lanes(fa, fb, fd, n, nv, kEps)) run_scalar_op_lanes(t, in, pc, n, r.s);
  } else if constexpr (O == Op::Log || O == Op::Logd || O == Op::Pow || O == Op::Tan || O == Op::Asin ||
                       O == Op::Acos || O == Op::Mod) {
    run_scalar_op_lanes(t, in, pc, n, r.s);
  } else {
    if constexpr ((op_info(O).flags & kOpErr) != 0)  // the message of a failing operand
      fail_where(r, in, pc, kernels::domain_error<O, T>(-1, 0), [&](int i) { return kernels::domain_error<O, T>(a[i], b[i]) != nullptr; });
    HFX_LANES((kernels::value<O, T>(va, vb, vc)))
  }
}

// Kind Check: an assertion over the lanes, its message strings[b].
template <class T>
__attribute__((always_inline)) inline void check_lanes(LaneRun<T>& r, const LaneOperands<T>& o) {
  const T* a = o.a;
  const char* message = r.t.strings[o.in.b].c_str();
  const T dbl_max = static_cast<T>(std::numeric_limits<double>::max());  // inf in float
  switch (o.in.op) {
    case Op::Assert: fail_where(r, o.in, o.pc, message, [&](int i) { return a[i] == 0; }); break;
    case Op::AssertNotNaN: fail_where(r, o.in, o.pc, message, [&](int i) { return a[i] != a[i]; }); break;
    case Op::AssertFinite:  // in float the bound is T(DBL_MAX) = inf, as an unfused check's
      fail_where(r, o.in, o.pc, message, [&](int i) { return !(std::fabs(a[i]) <= dbl_max); });
      break;
    HFX_VALUE_OP_CASES HFX_SPECIAL_OP_CASES break;  // (not checks)
  }
}

// Load: dst = r[extra[b + round(a) - 1]] per lane; an index out of range is an error and
// takes element 1.
template <class T>
__attribute__((always_inline)) inline void load_lanes(LaneRun<T>& r, const LaneOperands<T>& o) {
  constexpr int kLanes = LaneRun<T>::kLanes;
  const Instr& in = o.in;
  const T* g = in.guard >= 0 ? r.R + in.guard * kLanes : nullptr;
  for (int i = 0; i < r.n; ++i) {
    double k = kernels::round_half_up(o.a[i]);
    if (!(k >= 1 && k <= in.c)) {
      if (r.err[i] == kBatchOk && r.mask[i] && (!g || g[i] != 0) && in.guard != kGuardNever)
        r.err[i] = o.pc, r.msg[i] = "array index out of range";
      k = 1;
    }
    o.d[i] = r.R[r.t.extra[in.b + static_cast<int>(k) - 1] * kLanes + i];
  }
}

// JumpIfNot at the head of a loop: the lanes whose condition a holds stay in it; the pc to
// go on from (the loop's exit once no lane is left).
template <class T>
__attribute__((always_inline)) inline int jump_if_not_lanes(LaneRun<T>& r, const LaneOperands<T>& o) {
  constexpr int kLanes = LaneRun<T>::kLanes;
  const int n = r.n, pc = o.pc;
  uint8_t* mask = r.mask;
  if (r.depth == 0 || r.s.loop_pc[r.depth - 1] != pc) {
    r.s.loop_pc[r.depth] = pc;
    uint8_t* saved = r.s.loop_saved + r.depth * kLanes;
    for (int i = 0; i < n; ++i) saved[i] = mask[i];
    ++r.depth;
  }
  bool any = false;
  for (int i = 0; i < n; ++i) {
    mask[i] = mask[i] && o.a[i] != 0 && r.err[i] == kBatchOk;
    any |= mask[i];
  }
  if (any) return pc;
  --r.depth;
  const uint8_t* saved = r.s.loop_saved + r.depth * kLanes;
  for (int i = 0; i < n; ++i) mask[i] = saved[i];
  return o.in.b - 1;
}

// Kind Special: Call, Load and the loops' ops. Returns the pc to go on from (+1).
template <class T>
__attribute__((always_inline)) inline int special_lanes(LaneRun<T>& r, const LaneOperands<T>& o) {
  switch (o.in.op) {
    case Op::Load: load_lanes(r, o); break;
    case Op::Call: run_call_lanes(r.t, o.in, o.pc, r.n, r.s); break;
    case Op::JumpIfNot: return jump_if_not_lanes(r, o);
    case Op::Jump: return o.in.b - 1;
    case Op::LoopCheck: {
      uint64_t* trips = r.s.trips;
      for (int i = 0; i < r.n; ++i) {
        if (!r.mask[i]) continue;
        if (++trips[i] > r.t.loop_limit && r.err[i] == kBatchOk) r.err[i] = o.pc, r.msg[i] = kernels::kLoopLimitMessage;
      }
      break;
    }
    HFX_VALUE_OP_CASES HFX_CHECK_OP_CASES break;  // (not special)
  }
  return o.pc;
}

// The whole tape as machine code (batch_jit.h), where s.jit holds it: true if it ran the
// batch; false if it handed it back (a sin/cos argument beyond 2^20, ...) with x and s in
// their registers for the lane loops.
template <class T>
__attribute__((always_inline)) inline bool run_compiled(const Tape& t, int n, int nv, BatchLanes<T>& s) {
  constexpr int kLanes = BatchLanes<T>::kLanes;
  int32_t* err = s.err;
  const int outcome = s.jit(s.regs, err, n, reinterpret_cast<const void* const*>(s.in));
  if (!(outcome & 2)) {
    if (outcome & 1)
      for (int i = 0; i < n; ++i)
        if (err[i] != kBatchOk) s.msg[i] = check_message(t, err[i]);
    finish(t, n, s, (outcome & 5) == 0);  // neither an error nor a NaN output: copy
    return true;
  }
  for (int i = 0; i < nv; ++i) err[i] = kBatchOk;
  if (s.in) {  // the lane loops read x and s from the registers
    for (int i = 0; i < t.x_dim; ++i) std::copy_n(s.in[i], n, s.regs + t.x_regs[i] * kLanes);
    for (int i = 0; i < t.s_dim; ++i) std::copy_n(s.in[t.x_dim + i], n, s.regs + t.s_in_regs[i] * kLanes);
  }
  return false;
}

template <class T>
void run(const Tape& t, int n, BatchLanes<T>& s) {
  constexpr int kLanes = BatchLanes<T>::kLanes;
  static_assert(kLanes % kPad == 0);
  static_assert(kLanes <= vm::Patches::kMax);
  const int nv = (n + kPad - 1) & ~(kPad - 1);
  T* R = static_cast<T*>(__builtin_assume_aligned(s.regs, 64));
  // (The arrays as locals: a store through uint8_t* may alias s's pointers, which the loops
  // would then load at every lane.)
  int32_t* err = s.err;
  uint8_t* mask = s.mask;
  for (int i = 0; i < nv; ++i) err[i] = kBatchOk;
  if (s.jit && run_compiled(t, n, nv, s)) return;
  for (int i = 0; i < nv; ++i) mask[i] = i < n;
  if (t.has_jumps)
    for (int i = 0; i < n; ++i) s.trips[i] = 0;
  LaneRun<T> r{t, s, R, err, s.msg, mask, n, nv, static_cast<int>(t.constants().size()), 0};
#define HFX_VALUE_LANES_Value(e) \
  case Op::e: value_lanes<Op::e>(r, o); break;
#define HFX_VALUE_LANES_Check(e)
#define HFX_VALUE_LANES_Special(e)
#define HFX_VALUE_LANES(e, n, ar, fl, kind) HFX_VALUE_LANES_##kind(e)
  const int size = static_cast<int>(t.code.size());
  for (int pc = 0; pc < size; ++pc) {
    const Instr& in = t.code[pc];
    const LaneOperands<T> o{in, pc, in.dst >= 0 ? R + in.dst * kLanes : nullptr, in.a >= 0 ? R + in.a * kLanes : R,
                            in.b >= 0 ? R + in.b * kLanes : R, in.c >= 0 ? R + in.c * kLanes : R};
    switch (in.op) {
      HFX_OPCODES(HFX_VALUE_LANES)
      HFX_CHECK_OP_CASES check_lanes(r, o); break;
      HFX_SPECIAL_OP_CASES pc = special_lanes(r, o); break;
    }
  }
  finish(t, n, s);
}

#undef HFX_LANES
#undef HFX_VEC_LANES
#undef HFX_VALUE_LANES
#undef HFX_VALUE_LANES_Value
#undef HFX_VALUE_LANES_Check
#undef HFX_VALUE_LANES_Special

// The batch's results: a point whose F or s[] is not finite gets kBatchNaN (in float only
// where its double value is not finite either), an error point F = 0 and s = 0.
// Whole-array passes with selects (no per-lane branches), so they vectorise; a batch
// without any error or non-finite value (the usual case) is copied out plainly. `clean`:
// the caller knows there is none (a compiled kernel tests its outputs as it computes them).
template <class T>
void finish(const Tape& t, int n, BatchLanes<T>& s, bool clean) {
  constexpr int kLanes = BatchLanes<T>::kLanes;
  T* R = s.regs;
  int32_t* e = s.err;
  T* fr = R + t.f_reg * kLanes;
  // v - v is 0 exactly for finite v (NaN for NaN and +-inf): one vectorisable test.
  auto finite = [](T v) { return v - v == T(0); };
  int bad = 0;  // an int: see fail_where
  if (!clean) {
    for (int k = 0; k < n; ++k) bad |= (e[k] != kBatchOk || !finite(fr[k])) ? 1 : 0;
    for (int i = 0; i < t.s_dim; ++i) {
      const T* sr = R + t.s_out_regs[i] * kLanes;
      for (int k = 0; k < n; ++k) bad |= !finite(sr[k]) ? 1 : 0;
    }
  }
  T* f = s.f + s.start;
  if (!bad) {
    for (int k = 0; k < n; ++k) f[k] = fr[k];
    if (s.s_out)
      for (int i = 0; i < t.s_dim; ++i) {
        const T* sr = R + t.s_out_regs[i] * kLanes;
        T* out = s.s_out[i] + s.start;
        for (int k = 0; k < n; ++k) out[k] = sr[k];
      }
    if (s.errors)
      for (int k = 0; k < n; ++k) s.errors[s.start + k] = kBatchOk;
    if (s.messages)
      for (int k = 0; k < n; ++k) s.messages[s.start + k] = nullptr;
    return;
  }
  const char** msg = s.msg;
  for (int k = 0; k < n; ++k)
    if (e[k] == kBatchOk && !finite(fr[k])) e[k] = kBatchNaN, msg[k] = std::isnan(fr[k]) ? kBatchNaNMessage : kBatchInfMessage;
  for (int i = 0; i < t.s_dim; ++i) {
    const T* sr = R + t.s_out_regs[i] * kLanes;
    for (int k = 0; k < n; ++k)
      if (e[k] == kBatchOk && !finite(sr[k])) e[k] = kBatchNaN, msg[k] = kBatchAttributeMessage;
  }
  if constexpr (std::is_same_v<T, float>) {
    for (int k = 0; k < n; ++k)
      if (e[k] == kBatchNaN && float_lane_in_double(t, s, k)) e[k] = kBatchOk;
  }
  for (int k = 0; k < n; ++k) f[k] = e[k] == kBatchOk ? fr[k] : T(0);
  if (s.s_out)
    for (int i = 0; i < t.s_dim; ++i) {
      const T* sr = R + t.s_out_regs[i] * kLanes;
      T* out = s.s_out[i] + s.start;
      for (int k = 0; k < n; ++k) out[k] = e[k] == kBatchOk ? sr[k] : T(0);
    }
  if (s.errors)
    for (int k = 0; k < n; ++k) s.errors[s.start + k] = e[k];
  if (s.messages)
    for (int k = 0; k < n; ++k) s.messages[s.start + k] = e[k] == kBatchOk ? nullptr : msg[k];
}

template void run<float>(const Tape&, int, BatchLanes<float>&);
template void run<double>(const Tape&, int, BatchLanes<double>&);

}  // namespace hfx::HFX_BATCH_NS
