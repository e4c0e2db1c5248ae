// The tape compiler's code generator (batch_jit.h), shared by its phases, one file each:
// batch_jit.cpp (the kernel's frame: loops over the batch, constants; compile()),
// batch_jit_schedule.cpp (emission order and register allocation), batch_jit_ops.cpp (one
// block of instructions per tape op), batch_jit_vector_math.cpp (float sin, cos, exp, atan
// and pow), batch_jit_arena.cpp (executable memory) and batch_jit_cache.cpp (kernels found
// by content).
#pragma once
#include "batch_jit.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <span>
#include <type_traits>

#include "hfx/batch.h"

#if defined(HFX_HAVE_XBYAK) && defined(__x86_64__)
#define HFX_JIT 1
#include <xbyak/xbyak.h>

#include <deque>
// The float batch's sin/cos (vec_math.h), whose constants the compiled code uses: included
// in a namespace of its own, as batch_run.h does per level.
#define HFX_BATCH_NS batch_jit_math
#include "vec_math.h"
#undef HFX_BATCH_NS
#include "batch_jit_value.h"  // the ops' kernels as steps; the vcmp predicates

namespace hfx::jit::detail {

// Whether the compiler handles op (batch_jit_ops.cpp).
bool compiled_op(Op op, bool is_float);

using Xbyak::Opmask;
using Xbyak::Zmm;

bool reads_before_writes(const Tape& t);

// The executable address of a copy of code[0, size) in the process's code arena
// (batch_jit_arena.cpp), or nullptr.
const void* copy_to_code_arena(const uint8_t* code, size_t size);

template <class T>
class Generator : public Xbyak::CodeGenerator {
 public:
  static constexpr bool kFloat = std::is_same_v<T, float>;
  static constexpr int kWidth = 64 / sizeof(T);                               // lanes per zmm
  static constexpr int kStride = BatchEvaluator<T>::kLanes * sizeof(T);       // bytes per register

  // Writes into `buffer` (bytes long, ordinary memory; CodeArena makes it executable).
  Generator(const Tape& t, size_t bytes, uint8_t* buffer)
      : CodeGenerator(bytes, buffer), t_(t), nconst_(static_cast<int>(t.constants().size())) {
    direct_in_ = true;
    for (const Instr& in : t.code) {
      trig_ |= is_trig(in.op);
      if (in.op == Op::UnionHypot) scratch_ = 4;
      if (in.dst >= 0 && !is_check(in.op) && input_index(in.dst) >= 0) direct_in_ = false;
    }
    if (input_index(t.f_reg) >= 0) direct_in_ = false;
    for (int r : t.s_out_regs)
      if (input_index(r) >= 0) direct_in_ = false;
    // The padding lanes past n read zeros from the caller's arrays, where the lane loops
    // compute on what the input registers held: seen next batch through a register read before
    // the tape writes it.
    if (reads_before_writes(t)) direct_in_ = false;
  }
  // Whether the code reads x and s from the caller's arrays (Kernel::direct_inputs).
  bool direct_inputs() const { return direct_in_; }

  void generate();

 private:
  void emit_run(int b, int e);
  void emit_math_run(int b, int e);
  void emit_constants();
  void plan_uses();

  // The ops with loops of their own (vector math: long chains of dependent steps).
  static bool is_trig(Op op) { return (op_info(op).flags & kOpJitLoop) != 0; }

  void schedule();
  void check_outputs();
  void emit_output_check_loop();
  void epilogue();
  // r's place in the kernel's input arrays: x[0..x_dim), then s_in[0..s_dim); or -1.
  int input_index(int r) const {
    for (size_t i = 0; i < t_.x_regs.size(); ++i)
      if (t_.x_regs[i] == r) return static_cast<int>(i);
    for (size_t i = 0; i < t_.s_in_regs.size(); ++i)
      if (t_.s_in_regs[i] == r) return static_cast<int>(t_.x_regs.size() + i);
    return -1;
  }
  void lane_mask();
  void load(const Zmm& z, int r) {
    if (const int i = direct_in_ ? input_index(r) : -1; i >= 0) {
      // from the caller's array: lanes past n masked off (zeros, and no fault past its end)
      mov(r14, ptr[r12 + static_cast<int64_t>(i) * 8]);
      if constexpr (kFloat) vmovups(z | k7 | T_z, ptr[r14 + r13]);
      else vmovupd(z | k7 | T_z, ptr[r14 + r13]);
    } else if (r < nconst_) {  // constants: every lane holds the value; read one
      if constexpr (kFloat) vbroadcastss(z, ptr[rdi + static_cast<int64_t>(r) * kStride]);
      else vbroadcastsd(z, ptr[rdi + static_cast<int64_t>(r) * kStride]);
    } else if constexpr (kFloat) {
      vmovaps(z, home(r));
    } else {
      vmovapd(z, home(r));
    }
  }

  bool is_input(int r) const {
    for (int x : t_.x_regs) if (x == r) return true;
    for (int s : t_.s_in_regs) if (s == r) return true;
    return false;
  }
  static bool has_guard(const Instr& in) { return (op_info(in.op).flags & kOpErr) && in.guard >= 0; }

  int next_use(int r, int pc) {
    const std::vector<int>& u = uses_[r];
    size_t& c = cursor_[r];
    while (c < u.size() && u[c] <= pc) ++c;
    return c < u.size() ? u[c] : INT_MAX;
  }

  Xbyak::Address home(int r) { return ptr[r8 + static_cast<int64_t>(r) * kStride]; }
  void store(int r, int z) {
    if constexpr (kFloat) vmovaps(home(r), Zmm(z));
    else vmovapd(home(r), Zmm(z));
  }
  void forget(int z) {
    where_[holds_[z]] = -1;
    holds_[z] = -1;
    dirty_[z] = false;
  }
  int take(int pc);
  Zmm use(int r, int pc);
  void drop_dead(const Instr& in, int pc);
  Zmm define(int r, int pc);

  // ---- instruction selection (ps or pd).
  Xbyak::Address cst(const Xbyak::Label& l) { return ptr_b[rip + l]; }
  Xbyak::Address scalar(const Xbyak::Label& l) { return ptr[rip + l]; }
  void vadd(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vaddps(d, a, b); else vaddpd(d, a, b); }
  void vsub(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vsubps(d, a, b); else vsubpd(d, a, b); }
  void vmul(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vmulps(d, a, b); else vmulpd(d, a, b); }
  void vdiv(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vdivps(d, a, b); else vdivpd(d, a, b); }
  void vmax(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vmaxps(d, a, b); else vmaxpd(d, a, b); }
  void vmin(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vminps(d, a, b); else vminpd(d, a, b); }
  void vsqrt(const Zmm& d, const Zmm& a) { if constexpr (kFloat) vsqrtps(d, a); else vsqrtpd(d, a); }
  void vround(const Zmm& d, const Zmm& a, uint8_t mode) { if constexpr (kFloat) vrndscaleps(d, a, mode); else vrndscalepd(d, a, mode); }
  void vcmp(const Opmask& k, const Zmm& a, const Xbyak::Operand& b, uint8_t p) { if constexpr (kFloat) vcmpps(k, a, b, p); else vcmppd(k, a, b, p); }
  void vblend(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vblendmps(d, a, b); else vblendmpd(d, a, b); }
  void vbits_and(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vpandd(d, a, b); else vpandq(d, a, b); }
  void vbits_xor(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vpxord(d, a, b); else vpxorq(d, a, b); }
  void vset(const Zmm& d, const Xbyak::Label& l) { if constexpr (kFloat) vbroadcastss(d, scalar(l)); else vbroadcastsd(d, scalar(l)); }
  // d = k ? 1 : 0
  void one_where(const Zmm& d, const Opmask& k) { vset(d | k | T_z, one_); }

  void record(const Instr& in, int pc, const Zmm* guard);

  void emit(int pos);
  void emit_check(const Instr& in, int pc, const Zmm& A, const Zmm& B, const Zmm* guard);
  void emit_value(const Instr& in, const Zmm& D, const Zmm& A, const Zmm& B, const Zmm& C);
  template <Op O>
  void emit_steps(const Zmm& D, const Zmm& A, const Zmm& B, const Zmm& C);
  template <Op O, int I>
  void emit_step(const Zmm& D, const Zmm& A, const Zmm& B, const Zmm& C);
  // A constant of a kernel: its label if it has one of its own, else the pool's.
  const Xbyak::Label& constant(double v) {
    const uint64_t bits = std::bit_cast<uint64_t>(v);
    if (v == 1) return one_;
    if (v == -1) return minus_one_;
    if (bits == 0) return zero_;
    if (v == kEps) return eps_;
    if constexpr (kFloat) return pooled(std::bit_cast<uint32_t>(static_cast<float>(v)), 4);
    else return pooled(bits, 8);
  }
  void emit_union_hypot(const Zmm& D, const Zmm& A, const Zmm& B);
  // Constants of the sin/cos code, one table entry each.
  const Xbyak::Label& pooled(uint64_t bits, int size) {
    for (size_t i = 0; i < pool_.size(); ++i)
      if (pool_[i].bits == bits && pool_[i].size == size) return pool_labels_[i];
    pool_.push_back({bits, size});
    return pool_labels_.emplace_back();
  }
  Xbyak::Address d64(double v) { return ptr_b[rip + pooled(std::bit_cast<uint64_t>(v), 8)]; }
  Xbyak::Address i64(uint64_t v) { return ptr_b[rip + pooled(v, 8)]; }
  Xbyak::Address f32(float v) { return ptr_b[rip + pooled(std::bit_cast<uint32_t>(v), 4)]; }
  Xbyak::Address m64(double v) { return ptr[rip + pooled(std::bit_cast<uint64_t>(v), 8)]; }  // (for vbroadcastsd)

  // The registers of one half (8 doubles) of the sin/cos code.
  struct Half {
    Zmm x, k, n, r, z, q, p, c;
    Opmask odd, even;
  };
  void store_sincos(Zmm Half::*q, Zmm Half::*v, int dst);

  // The two halves' registers (zmm0-13 and zmm14/15 as c; k2-k5).
  Half halves[2] = {{zmm0, zmm1, zmm2, zmm3, zmm4, zmm5, zmm6, zmm14, k2, k3},
                    {zmm7, zmm8, zmm9, zmm10, zmm11, zmm12, zmm13, zmm15, k4, k5}};
  // f(h) for each half, one instruction at a time: the two chains interleave.
  template <class F>
  void both(F&& f) {
    for (Half& h : halves) f(h);
  }
  void widen(const Zmm& A);
  // The start of sincos_f and exp_d on x: k = x inv + kRound, n = k - kRound, and the
  // Cody-Waite reduction r = x - n c1 - n c2 - n c3 (x is scratch afterwards).
  void reduce(double inv, double c1, double c2, double c3) { reduce(inv, c1, c2, c3, halves); }
  void reduce(double inv, double c1, double c2, double c3, std::span<Half> hs);
  void store_halves(Zmm Half::*v, int dst);

  void exp_d();

  void exp_f(const Zmm& A, int dst);

  void atan_f(const Zmm& A, int a, int dst);

  void log_d();

  void pow_f(const Zmm& A, int dst, float y);

  void sincos(const Zmm& A, const std::vector<std::pair<int, uint64_t>>& outs);

  // The lone sin/cos polynomials' coefficients after the first, both sets, in zmm20-31
  // (free in the vector math's loops, which keep no tape values in registers): a blend
  // picks a lane's, where two broadcasts from memory (one masked) take longer.
  static constexpr int kCoefficientRegs = 20;
  static constexpr int kSteps = static_cast<int>(std::size(batch_jit_math::vm::kSinCoeffs)) - 1;
  Zmm sin_coefficient(int i) const { return Zmm(kCoefficientRegs + i - 1); }
  Zmm cos_coefficient(int i) const { return Zmm(kCoefficientRegs + kSteps + i - 1); }
  void load_sincos_coefficients();

  // A sin (quarter 0) or cos (quarter 1) that is its operand's only one.
  struct Lone {
    int a, dst;
    uint64_t quarter;
  };
  // The halves of up to two lone ops, five zmm each (zmm0-19): after the reduction the
  // polynomial p takes n's register, the coefficient c x's and the quadrant q is k itself.
  Half lone_halves_[4] = {{zmm0, zmm1, zmm2, zmm3, zmm4, zmm1, zmm2, zmm0, k2, k0},
                          {zmm5, zmm6, zmm7, zmm8, zmm9, zmm6, zmm7, zmm5, k3, k0},
                          {zmm10, zmm11, zmm12, zmm13, zmm14, zmm11, zmm12, zmm10, k4, k0},
                          {zmm15, zmm16, zmm17, zmm18, zmm19, zmm16, zmm17, zmm15, k5, k0}};
  template <class F>
  void each(std::span<Half> hs, F&& f) {
    for (Half& h : hs) f(h);
  }
  void lone_sincos(const std::vector<Lone>& ops);
  void lone_polynomials(const std::vector<Lone>& ops);

  void vset_reg(const Zmm& d, const Zmm& a) { if constexpr (kFloat) vmovaps(d, a); else vmovapd(d, a); }

  const Tape& t_;
  const int nconst_;
  std::vector<std::vector<int>> uses_;  // per register: the pcs reading it (end: live out)
  std::vector<size_t> cursor_;
  std::vector<int> where_;              // per register: its zmm, or -1
  std::vector<int> live_out_;
  std::vector<int> order_;              // emission order: position -> pc
  int holds_[32];                       // per zmm: its register, or -1
  bool dirty_[32];                      // computed, not yet in the register file
  int pinned_[32];                      // an operand of the op at this pc
  Xbyak::Label sign_, abs_, one_, minus_one_, zero_, eps_, dbl_max_, ok_, bail_;
  bool trig_ = false;
  bool direct_in_ = false;
  int scratch_ = 2;  // zmm0, zmm1; zmm0-3 with UnionHypot (the sin/cos loops use zmm0-15)
  struct Pooled {
    uint64_t bits;
    int size;
  };
  std::vector<Pooled> pool_;
  std::deque<Xbyak::Label> pool_labels_;
};

// The allocator's steps of every op (batch_jit_schedule.cpp plans them), inline: they run
// several times per op of every compiled tape.
// A free zmm, or the one whose value is read furthest ahead (stored first if computed).
template <class T>
inline int Generator<T>::take(int pc) {
  for (int z = scratch_; z < 32; ++z)
    if (holds_[z] < 0) return z;
  int best = -1, far = -1;
  for (int z = scratch_; z < 32; ++z) {
    if (pinned_[z] == pc) continue;
    const int u = next_use(holds_[z], pc);
    if (u > far) best = z, far = u;
  }
  if (dirty_[best]) store(holds_[best], best);
  forget(best);
  return best;
}

template <class T>
inline Zmm Generator<T>::use(int r, int pc) {
  int z = where_[r];
  if (z < 0) {
    z = take(pc);
    load(Zmm(z), r);
    holds_[z] = r, where_[r] = z, dirty_[z] = false;
  }
  pinned_[z] = pc;
  return Zmm(z);
}

// After the operands were read: drop the values read for the last time, and the old
// value of the register the op writes; then a zmm for the result.
template <class T>
inline void Generator<T>::drop_dead(const Instr& in, int pc) {
  const int arity = op_info(in.op).arity;
  const int regs[4] = {arity >= 1 ? in.a : -1, arity >= 2 ? in.b : -1, arity >= 3 ? in.c : -1,
                       has_guard(in) ? in.guard : -1};
  for (int r : regs)
    if (r >= 0 && where_[r] >= 0 && next_use(r, pc) == INT_MAX) forget(where_[r]);
}

template <class T>
inline Zmm Generator<T>::define(int r, int pc) {
  if (where_[r] >= 0) forget(where_[r]);
  const int z = take(pc);
  holds_[z] = r, where_[r] = z, dirty_[z] = true;
  pinned_[z] = pc;
  return Zmm(z);
}

}  // namespace hfx::jit::detail
#endif
