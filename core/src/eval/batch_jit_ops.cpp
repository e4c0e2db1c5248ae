// The JIT's instruction selection: one block of AVX-512 instructions per tape op, the lane
// loops' expressions op for op (batch_run.h), domain checks first.
#include "batch_jit_generator.h"

#ifdef HFX_JIT
namespace hfx::jit::detail {

// Sin, cos, exp, atan, pow and UnionHypot only in float: the double batch calls libm (the
// reference's bits).
bool compiled_op(Op op, bool is_float) {
  const unsigned f = op_info(op).flags;
  return (f & kOpJit) || (is_float && (f & kOpJitFloat));
}

// k1 holds the failing lanes (already ANDed with k7): narrow them to the armed ones that
// have no error yet, and record pc there.
template <class T>
void Generator<T>::record(const Instr& in, int pc, const Zmm* guard) {
  if (guard) vcmp(k1 | k1, *guard, cst(zero_), kNeqUQ);
  Xbyak::Label none;
  if constexpr (kFloat) kortestw(k1, k1);
  else kortestb(k1, k1);
  jz(none, T_NEAR);
  if constexpr (kFloat) {
    vmovdqu32(zmm0, ptr[r9]);
    vpcmpeqd(k1 | k1, zmm0, ptr_b[rip + ok_]);
    mov(r11d, pc);
    vpbroadcastd(zmm0, r11d);
    vmovdqu32(ptr[r9] | k1, zmm0);
  } else {
    vmovdqu32(ymm0, ptr[r9]);
    vpcmpeqd(k1 | k1, ymm0, ptr_b[rip + ok_]);
    mov(r11d, pc);
    vpbroadcastd(ymm0, r11d);
    vmovdqu32(ptr[r9] | k1, ymm0);
  }
  or_(eax, 1);
  L(none);
  (void)in;
}

// The op at position pos of the emission order (order_[pos] is its pc, which error codes
// record); the allocator counts in positions.
template <class T>
void Generator<T>::emit(int pos) {
  const int pc = order_[pos];
  const Instr& in = t_.code[pc];
  const int arity = op_info(in.op).arity;
  const Zmm A = arity >= 1 ? use(in.a, pos) : zmm0;
  const Zmm B = arity >= 2 ? use(in.b, pos) : zmm0;
  const Zmm C = arity >= 3 ? use(in.c, pos) : zmm0;
  const bool armed = (op_info(in.op).flags & kOpErr) && in.guard != kGuardNever;
  Zmm G = zmm0;
  if (armed && in.guard >= 0) G = use(in.guard, pos);
  const Zmm* guard = armed && in.guard >= 0 ? &G : nullptr;
  if (armed) emit_check(in, pc, A, B, guard);  // the domain checks first
  drop_dead(in, pos);
  if (is_check(in.op)) return;
  const Zmm D = define(in.dst, pos);
  emit_value(in, D, A, B, C);
  if (next_use(in.dst, pos) == INT_MAX) forget(D.getIdx());  // a result no one reads
}

// The domain check of an armed op: k1 = its failing lanes < n, recorded (zmm0 and k1 only).
// The ops that have one are the table's (checked_op); check_message() gives their messages.
template <class T>
void Generator<T>::emit_check(const Instr& in, int pc, const Zmm& A, const Zmm& B, const Zmm* guard) {
  const Zmm t0 = zmm0;
  with_static_op(in.op, [&](auto op) {
    constexpr Op O = decltype(op)::value;
    if constexpr (checked_op(O)) {
      if constexpr (O == Op::Sqrt) {
        vcmp(k1 | k7, A, cst(zero_), kLtOQ);
      } else if constexpr (O == Op::Div) {
        vbits_and(t0, B, cst(abs_)), vcmp(k1 | k7, t0, cst(eps_), kLtOQ);
      } else if constexpr (O == Op::Assert) {
        vcmp(k1 | k7, A, cst(zero_), kEqOQ);
      } else if constexpr (O == Op::AssertNotNaN) {
        vcmp(k1 | k7, A, A, kUnordQ);
      } else if constexpr (O == Op::AssertFinite) {
        vbits_and(t0, A, cst(abs_)), vcmp(k1 | k7, t0, cst(dbl_max_), kNleUQ);
      } else {
        static_assert(kMissingForm<O>, "a compiled op that may raise an error needs its check here");
      }
      record(in, pc, guard);
    }
  });
}

// The ops emit_value() compiles: the arithmetic ops the table marks compiled (kOpJit,
// kOpJitFloat) but for those compiled as vector math in loops of their own (kOpJitLoop,
// emit_math_run).
constexpr bool emits_value(Op op) {
  const unsigned f = op_info(op).flags;
  return !is_check(op) && (f & (kOpJit | kOpJitFloat)) != 0 && (f & kOpJitLoop) == 0;
}

// D = the op's value from A, B, C: the lane loops' expressions, op for op (batch_run.h).
template <class T>
void Generator<T>::emit_value(const Instr& in, const Zmm& D, const Zmm& A, const Zmm& B, const Zmm& C) {
  const Zmm t0 = zmm0, t1 = zmm1;
  with_static_op(in.op, [&](auto op) {
    constexpr Op O = decltype(op)::value;
    if constexpr (!emits_value(O)) {
      throw Xbyak::Error(Xbyak::ERR_INTERNAL);  // compiled_op() admitted it
    } else if constexpr (O == Op::Mov) {
      if (D.getIdx() != A.getIdx()) vset_reg(D, A);
    } else if constexpr (O == Op::Neg) {
      vbits_xor(D, A, cst(sign_));
    } else if constexpr (O == Op::Abs) {
      vbits_and(D, A, cst(abs_));
    } else if constexpr (O == Op::Sqrt) {
      vbits_and(t0, A, cst(abs_)), vsqrt(D, t0);
    } else if constexpr (O == Op::SqrtRaw) {
      vsqrt(D, A);
    } else if constexpr (O == Op::Square) {
      vmul(D, A, A);
    } else if constexpr (O == Op::Sign) {
      vcmp(k1, A, cst(zero_), kGtOQ);
      vcmp(k2, A, cst(zero_), kLtOQ);
      one_where(D, k1);
      vset(D | k2, minus_one_);
    } else if constexpr (O == Op::Ceil) {
      vround(D, A, 0x0A);
    } else if constexpr (O == Op::Floor) {
      vround(D, A, 0x09);
    } else if constexpr (O == Op::Int) {
      vround(D, A, 0x0B);
    } else if constexpr (O == Op::Frac) {
      vround(t0, A, 0x0B), vsub(D, A, t0);
    } else if constexpr (O == Op::Truth) {
      vbits_and(t0, A, cst(abs_)), vcmp(k1, t0, cst(eps_), kGeOQ), one_where(D, k1);
    } else if constexpr (O == Op::Not) {
      vbits_and(t0, A, cst(abs_)), vcmp(k1, t0, cst(eps_), kNgeUQ), one_where(D, k1);
    } else if constexpr (O == Op::Add) {
      vadd(D, A, B);
    } else if constexpr (O == Op::Sub) {
      vsub(D, A, B);
    } else if constexpr (O == Op::Mul) {
      vmul(D, A, B);
    } else if constexpr (O == Op::Div || O == Op::DivRaw) {
      vdiv(D, A, B);
    } else if constexpr (O == Op::Max) {
      vmax(D, A, B);  // (A > B ? A : B) exactly, NaN and -0 included
    } else if constexpr (O == Op::Min) {
      vmin(D, A, B);
    } else if constexpr (O == Op::Union || O == Op::Inter || O == Op::Diff) {
      vmul(t0, A, A);
      vmul(t1, B, B);
      vadd(t0, t0, t1);
      vsqrt(t0, t0);
      if (O == Op::Diff) vsub(t1, A, B);
      else vadd(t1, A, B);
      if (O == Op::Union) vadd(D, t1, t0);
      else vsub(D, t1, t0);
    } else if constexpr (O == Op::UnionHypot) {  // a + b + float(sqrt(double(a)^2 + double(b)^2)), in float only
      if constexpr (kFloat) emit_union_hypot(D, A, B);
    } else if constexpr (O == Op::Lt) {
      vcmp(k1, A, B, kLtOQ), one_where(D, k1);
    } else if constexpr (O == Op::Gt) {
      vcmp(k1, A, B, kGtOQ), one_where(D, k1);
    } else if constexpr (O == Op::Le) {
      vcmp(k1, A, B, kLeOQ), one_where(D, k1);
    } else if constexpr (O == Op::Ge) {
      vcmp(k1, A, B, kGeOQ), one_where(D, k1);
    } else if constexpr (O == Op::Eq || O == Op::Ne) {
      vsub(t0, A, B);
      vbits_and(t0, t0, cst(abs_));
      vcmp(k1, t0, cst(eps_), O == Op::Eq ? kLtOQ : kNltUQ);
      one_where(D, k1);
    } else if constexpr (O == Op::And || O == Op::Or) {
      vbits_and(t0, A, cst(abs_));
      vbits_and(t1, B, cst(abs_));
      vcmp(k1, t0, cst(eps_), kGeOQ);
      if constexpr (O == Op::And) {
        vcmp(k1 | k1, t1, cst(eps_), kGeOQ);
      } else {
        vcmp(k2, t1, cst(eps_), kGeOQ);
        korw(k1, k1, k2);
      }
      one_where(D, k1);
    } else if constexpr (O == Op::Select) {
      vcmp(k1, A, cst(zero_), kNeqUQ), vblend(D | k1, C, B);
    } else {
      static_assert(kMissingForm<O>, "an op the table marks compiled (kOpJit, kOpJitFloat) needs its instructions here");
    }
  });
}

// a + b + float(sqrt(double(a)^2 + double(b)^2)): UnionHypot in float (zmm0-3).
template <class T>
void Generator<T>::emit_union_hypot(const Zmm& D, const Zmm& A, const Zmm& B) {
    vcvtps2pd(zmm0, Xbyak::Ymm(A.getIdx()));
    vextractf32x8(ymm1, A, 1);
    vcvtps2pd(zmm1, ymm1);
    vcvtps2pd(zmm2, Xbyak::Ymm(B.getIdx()));
    vextractf32x8(ymm3, B, 1);
    vcvtps2pd(zmm3, ymm3);
    for (int h = 0; h < 2; ++h) {
      const Zmm x(h), y(h + 2);
      vmulpd(x, x, x);
      vmulpd(y, y, y);
      vaddpd(x, x, y);
      vsqrtpd(x, x);
    }
    vcvtpd2ps(ymm0, zmm0);
    vcvtpd2ps(ymm1, zmm1);
    vinsertf32x8(zmm0, zmm0, ymm1, 1);
    vaddps(zmm1, A, B);
    vaddps(D, zmm1, zmm0);
}

template void Generator<float>::record(const Instr& in, int pc, const Zmm* guard);
template void Generator<double>::record(const Instr& in, int pc, const Zmm* guard);
template void Generator<float>::emit(int pos);
template void Generator<double>::emit(int pos);
template void Generator<float>::emit_check(const Instr&, int, const Zmm&, const Zmm&, const Zmm*);
template void Generator<double>::emit_check(const Instr&, int, const Zmm&, const Zmm&, const Zmm*);
template void Generator<float>::emit_value(const Instr&, const Zmm&, const Zmm&, const Zmm&, const Zmm&);
template void Generator<double>::emit_value(const Instr&, const Zmm&, const Zmm&, const Zmm&, const Zmm&);
template void Generator<float>::emit_union_hypot(const Zmm&, const Zmm&, const Zmm&);
template void Generator<double>::emit_union_hypot(const Zmm&, const Zmm&, const Zmm&);

}  // namespace hfx::jit::detail
#endif
