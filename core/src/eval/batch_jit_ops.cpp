// The JIT's instruction selection: one block of AVX-512 instructions per tape op, domain
// checks first; an op's value is its kernel (op_kernels.h) recorded as steps
// (batch_jit_value.h), the lane loops' expressions op for op (batch_run.h).
#include "batch_jit_generator.h"

#include <utility>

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
// Written here: domain_error() gives a message per point, not a value to record.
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
// emit_math_run: vec_math.h's polynomials, where their kernels call libm).
constexpr bool emits_value(Op op) {
  const unsigned f = op_info(op).flags;
  return !is_check(op) && (f & (kOpJit | kOpJitFloat)) != 0 && (f & kOpJitLoop) == 0;
}

// D = the op's value from A, B, C: its kernel's steps (batch_jit_value.h). A kernel that
// calls what the JIT lacks fails to compile here, naming it.
template <class T>
void Generator<T>::emit_value(const Instr& in, const Zmm& D, const Zmm& A, const Zmm& B, const Zmm& C) {
  with_static_op(in.op, [&](auto op) {
    constexpr Op O = decltype(op)::value;
    if constexpr (!emits_value(O)) {
      throw Xbyak::Error(Xbyak::ERR_INTERNAL);  // compiled_op() admitted it
    } else if constexpr (O == Op::UnionHypot) {
      // Its float kernel computes in double (a conversion the steps lack): by hand.
      if constexpr (kFloat) emit_union_hypot(D, A, B);
    } else {
      emit_steps<O>(D, A, B, C);
    }
  });
}

// The instructions of op O's steps, each chosen at compile time (as if written out here:
// compiling a tape costs no more); zmm0 and zmm1 are the steps' scratch registers.
template <class T>
template <Op O>
void Generator<T>::emit_steps(const Zmm& D, const Zmm& A, const Zmm& B, const Zmm& C) {
  [&]<int... I>(std::integer_sequence<int, I...>) {
    (emit_step<O, I>(D, A, B, C), ...);
  }(std::make_integer_sequence<int, jit_value::kPlan<O>.size>());
}

template <class T>
template <Op O, int I>
void Generator<T>::emit_step(const Zmm& D, const Zmm& A, const Zmm& B, const Zmm& C) {
  using jit_value::Kind;
  constexpr jit_value::Step s = jit_value::kPlan<O>.steps[I];
  const Zmm* const reg[] = {&zmm0, &zmm1, &A, &B, &C, &D};  // by jit_value::Loc
  const Zmm &d = *reg[s.d], &x = *reg[s.x];
  const Opmask k(s.k);
  const auto y_operand = [&] {  // a constant y: broadcast from memory
    if constexpr (s.y == jit_value::kConst) return cst(constant(s.value));
    else return *reg[s.y];
  }();
  const Xbyak::Operand& y = y_operand;
  switch (s.kind) {
    case Kind::Copy: if (d.getIdx() != x.getIdx()) vset_reg(d, x); break;
    case Kind::Set: vset(d, constant(s.value)); break;
    case Kind::Neg: vbits_xor(d, x, cst(sign_)); break;
    case Kind::Abs: vbits_and(d, x, cst(abs_)); break;
    case Kind::Sqrt: vsqrt(d, x); break;
    case Kind::Round: vround(d, x, s.imm); break;
    case Kind::Add: vadd(d, x, y); break;
    case Kind::Sub: vsub(d, x, y); break;
    case Kind::Mul: vmul(d, x, y); break;
    case Kind::Div: vdiv(d, x, y); break;
    case Kind::Max: vmax(d, x, y); break;  // (x > y ? x : y) exactly, NaN and -0 included
    case Kind::Min: vmin(d, x, y); break;
    case Kind::Cmp: vcmp(s.kw ? k | Opmask(s.kw) : k, x, y, s.imm); break;
    case Kind::Both: kandw(k, k, Opmask(s.k + 1)); break;
    case Kind::Either: korw(k, k, Opmask(s.k + 1)); break;
    case Kind::OneWhere: one_where(d, k); break;
    case Kind::Sign:
      vcmp(k1, x, cst(zero_), kGtOQ), vcmp(k2, x, cst(zero_), kLtOQ);
      one_where(d, k1), vset(d | k2, minus_one_);
      break;
    case Kind::Select: vblend(d | k, x, y); break;
    case Kind::A: case Kind::B: case Kind::C: case Kind::Const: break;  // nodes, not steps
  }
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
