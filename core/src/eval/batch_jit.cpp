// The tape compiler of batch_jit.h: the kernel's frame (loops over the batch, runs of vector
// math in loops of their own, the constants) and compile(); the other phases are in the
// files batch_jit_generator.h lists.
#include "batch_jit_generator.h"

namespace hfx::jit {

#ifdef HFX_JIT
namespace detail {

template <class T>
void Generator<T>::generate() {
  schedule();
  plan_uses();
  bool checks = false;
  for (const Instr& in : t_.code) checks |= (op_info(in.op).flags & kOpErr) && in.guard != kGuardNever;

  // rdi: register file, rsi: err, edx: n, rcx (then r12): the input arrays. r8/r9: this
  // vector's lanes of the register file and err; r13: its byte offset in the x arrays;
  // r10d: lanes left; eax: any error; k7: the lanes < n of this vector.
  // Runs of sin/cos get loops of their own over the batch (their long dependency chains
  // overlap only across independent vectors); the ops between them, loops through the
  // whole run with the values in registers.
  // ebx: lanes left including the padding up to a multiple of 16, which the lane loops
  // compute too (kPad): in double the last vector would otherwise leave 8 of them, and a
  // tape that reads a register before writing it would see other stale lanes next batch.
  push(rbx);
  push(r12);
  push(r13);
  push(r14);
  mov(r12, rcx);
  xor_(eax, eax);
  kxorw(k6, k6, k6);  // the lanes < n with a NaN in F or s[]
  std::fill(cursor_.begin(), cursor_.end(), 0);
  const int size = static_cast<int>(t_.code.size());
  const bool ends_in_math = is_trig(t_.code[order_[size - 1]].op);
  for (int b = 0; b < size + ends_in_math;) {
    if (b == size) {  // a loop of its own for the NaN test of the outputs
      emit_output_check_loop();
      break;
    }
    const bool trig = is_trig(t_.code[order_[b]].op);
    int e = b;
    while (e < size && is_trig(t_.code[order_[e]].op) == trig) ++e;
    Xbyak::Label loop, done;
    mov(r8, rdi);
    mov(r9, rsi);
    mov(r10d, edx);
    xor_(r13d, r13d);
    lea(ebx, ptr[rdx + 15]);
    and_(ebx, ~15);
    test(ebx, ebx);
    jle(done, T_NEAR);
    if (trig) {
      bool sincos_op = false;
      for (int p = b; p < e; ++p) sincos_op |= t_.code[order_[p]].op == Op::Sin || t_.code[order_[p]].op == Op::Cos;
      if (sincos_op) load_sincos_coefficients();
    }
    L(loop);
    if (checks || trig || direct_in_ || e == size) lane_mask();
    if (trig) emit_math_run(b, e);
    else emit_run(b, e);
    add(r8, 64);
    add(r13, 64);
    add(r9, kWidth * 4);
    sub(r10d, kWidth);
    sub(ebx, kWidth);
    jg(loop, T_NEAR);
    L(done);
    b = e;
  }
  Xbyak::Label clean;
  kortestw(k6, k6);
  jz(clean);
  or_(eax, 4);
  L(clean);
  epilogue();
  if (trig_) {
    L(bail_);  // a sin/cos argument beyond 2^20, ...: the lane loops run the batch
    mov(eax, 2);
    epilogue();
  }

  emit_constants();
}

// The loop body for the ops at positions [b, e) of a run without vector math: values in zmm
// registers, stored where they are read after the run.
template <class T>
void Generator<T>::emit_run(int b, int e) {
    for (int z = 0; z < 32; ++z) holds_[z] = -1, dirty_[z] = false, pinned_[z] = -1;
    std::fill(where_.begin(), where_.end(), -1);
    for (int pos = b; pos < e; ++pos) emit(pos);
    for (int z = scratch_; z < 32; ++z)  // values read after the run, still in registers
      if (holds_[z] >= 0 && dirty_[z]) store(holds_[z], z);
    if (e == static_cast<int>(t_.code.size())) check_outputs();
}

// The loop body for the vector math at positions [b, e): sin and cos of one operand share
// its range reduction; lone ones go in twos.
template <class T>
void Generator<T>::emit_math_run(int b, int e) {
      std::vector<uint8_t> done_op(e - b, 0);
    std::vector<Lone> lone;  // at most one waiting for a partner
    auto flush = [&]() {
      if (!lone.empty()) lone_sincos(lone);
      lone.clear();
    };
    for (int p = b; p < e; ++p) {
      if (done_op[p - b]) continue;
      const Instr& math = t_.code[order_[p]];
      if (math.op == Op::Exp || math.op == Op::PowRaw || math.op == Op::Atan) {
        flush();
        load(zmm14, math.a);
        if (math.op == Op::Exp) exp_f(zmm14, math.dst);
        else if (math.op == Op::Atan) atan_f(zmm14, math.a, math.dst);
        else pow_f(zmm14, math.dst, static_cast<float>(t_.constants()[math.b]));
        done_op[p - b] = 1;
        continue;
      }
      const int a = t_.code[order_[p]].a;
      std::vector<std::pair<int, uint64_t>> outs;  // dst, quarter
      for (int q = p; q < e; ++q) {
        const Instr& in = t_.code[order_[q]];
        if (done_op[q - b] || in.a != a || (in.op != Op::Sin && in.op != Op::Cos)) continue;
        done_op[q - b] = 1;
        outs.push_back({in.dst, in.op == Op::Cos ? 1 : 0});
      }
      if (outs.size() == 1) {
        // with the waiting one, unless it computes this one's operand
        if (!lone.empty() && lone[0].dst == a) flush();
        lone.push_back({a, outs[0].first, outs[0].second});
        if (lone.size() == 2) flush();
        continue;
      }
      flush();
      load(zmm14, a);
      sincos(zmm14, outs);
    }
    flush();
}

// The constants the code reads rip-relative, after it.
template <class T>
void Generator<T>::emit_constants() {
  align(64);
  auto bits = [&](double v) {
    if constexpr (kFloat) {
      float f = static_cast<float>(v);
      uint32_t u;
      std::memcpy(&u, &f, 4);
      dd(u);
    } else {
      uint64_t u;
      std::memcpy(&u, &v, 8);
      dq(u);
    }
  };
  auto mask = [&](uint64_t m) {
    if constexpr (kFloat) dd(static_cast<uint32_t>(m));
    else dq(m);
  };
  L(sign_); mask(kFloat ? 0x80000000u : 0x8000000000000000ull);
  L(abs_); mask(kFloat ? 0x7fffffffu : 0x7fffffffffffffffull);
  L(one_); bits(1.0);
  L(minus_one_); bits(-1.0);
  L(zero_); bits(0.0);
  L(eps_); bits(kEps);                                    // float(1e-6) in float, as the lane loops
  L(dbl_max_); bits(std::numeric_limits<double>::max());  // inf in float, as the lane loops
  L(ok_); dd(static_cast<uint32_t>(kBatchOk));
  align(8);
  for (size_t i = 0; i < pool_.size(); ++i) {
    L(pool_labels_[i]);
    if (pool_[i].size == 8) dq(pool_[i].bits);
    else dd(static_cast<uint32_t>(pool_[i].bits));
  }
}

// k6 |= the lanes < n (k7) where F or an s[] is not finite, from the zmm holding each or its
// register (zmm0 as scratch): finish() then skips its own scan when none is.
template <class T>
void Generator<T>::check_outputs() {
  std::vector<int> outs = {t_.f_reg};
  outs.insert(outs.end(), t_.s_out_regs.begin(), t_.s_out_regs.end());
  for (size_t i = 0; i < outs.size(); ++i) {
    const int r = outs[i];
    if (r < 0 || std::find(outs.begin(), outs.begin() + i, r) != outs.begin() + i) continue;
    Zmm z = zmm0;
    if (where_.empty() || where_[r] < 0) load(zmm0, r);
    else z = Zmm(where_[r]);
    // NaN (quiet 0x01, signalling 0x80) or +-inf (0x08, 0x10): not finite.
    if constexpr (kFloat) vfpclassps(k1 | k7, z, 0x99);
    else vfpclasspd(k1 | k7, z, 0x99);
    korw(k6, k6, k1);
  }
}

// The output check as a loop over the batch (when the tape ends in a vector-math run).
template <class T>
void Generator<T>::emit_output_check_loop() {
  std::fill(where_.begin(), where_.end(), -1);
  Xbyak::Label loop, done;
  mov(r8, rdi);
  mov(r10d, edx);
  xor_(r13d, r13d);
  test(r10d, r10d);
  jle(done, T_NEAR);
  L(loop);
  lane_mask();
  check_outputs();
  add(r8, 64);
  add(r13, 64);
  sub(r10d, kWidth);
  jg(loop, T_NEAR);
  L(done);
}

template <class T>
void Generator<T>::epilogue() {
  pop(r14);
  pop(r13);
  pop(r12);
  pop(rbx);
  vzeroupper();
  ret();
}

// k7: the lanes of this vector below n (r10d lanes are left; none in the padding).
template <class T>
void Generator<T>::lane_mask() {
  mov(r11d, kWidth);
  cmp(r10d, r11d);
  cmovl(r11d, r10d);
  xor_(ecx, ecx);
  test(r11d, r11d);
  cmovs(r11d, ecx);
  mov(ecx, (1u << kWidth) - 1);
  bzhi(ecx, ecx, r11d);
  kmovw(k7, ecx);
}

template void Generator<float>::generate();
template void Generator<double>::generate();
template void Generator<float>::emit_run(int, int);
template void Generator<double>::emit_run(int, int);
template void Generator<float>::emit_math_run(int, int);
template void Generator<double>::emit_math_run(int, int);
template void Generator<float>::emit_constants();
template void Generator<double>::emit_constants();
template void Generator<float>::check_outputs();
template void Generator<double>::check_outputs();
template void Generator<float>::emit_output_check_loop();
template void Generator<double>::emit_output_check_loop();
template void Generator<float>::epilogue();
template void Generator<double>::epilogue();
template void Generator<float>::lane_mask();
template void Generator<double>::lane_mask();

}  // namespace detail

namespace {

using namespace detail;

// pow's exponent register when it is a constant with a finite float value: the kernel
// bakes the value in (and Cache's key holds it).
bool baked_exponent(const Tape& t, const Instr& in) {
  return in.b >= 0 && in.b < static_cast<int>(t.constants().size()) &&
         std::isfinite(static_cast<float>(t.constants()[in.b]));
}

bool cpu_ok() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("bmi2");
}

}  // namespace

bool supported() {
  static const bool ok = cpu_ok();
  return ok;
}

template <class T>
std::unique_ptr<Kernel> compile(const Tape& t) {
  if (!supported() || !t.straight_line() || t.code.empty()) return nullptr;
  // disp32 addressing of every register
  if (static_cast<int64_t>(t.num_regs) * Generator<T>::kStride >= (int64_t{1} << 31)) return nullptr;
  bool trig = false;
  for (const Instr& in : t.code) {
    if (!compiled_op(in.op, std::is_same_v<T, float>)) return nullptr;
    if (in.op == Op::PowRaw && !baked_exponent(t, in)) return nullptr;
    // (exp never goes back to the lane loops; pow does for bases <= 0, Inf and NaN)
    trig |= (op_info(in.op).flags & kOpJitBail) != 0;
  }
  // A batch with a sin/cos argument beyond 2^20 goes back to the lane loops, which then read
  // the registers the compiled code may have written: not with registers read before the
  // tape writes them (their values would no longer be the previous batch's).
  if (trig && reads_before_writes(t)) return nullptr;
  try {
    thread_local std::vector<uint8_t> buffer;  // reused: no page faults per compile
    buffer.resize(std::max(buffer.size(), 4096 + 256 * t.code.size()));
    Generator<T> gen(t, buffer.size(), buffer.data());
    gen.generate();
    const void* code = copy_to_code_arena(gen.getCode(), gen.getSize());
    if (!code) return nullptr;
    auto k = std::make_unique<Kernel>();
    k->fn = reinterpret_cast<Kernel::Fn>(const_cast<void*>(code));
    k->code_bytes = gen.getSize();
    k->direct_inputs = gen.direct_inputs();
    return k;
  } catch (const Xbyak::Error&) {
    return nullptr;  // the lane loops run it
  }
}

#else  // no xbyak or not x86-64: nothing is compiled

bool supported() { return false; }
template <class T>
std::unique_ptr<Kernel> compile(const Tape&) {
  return nullptr;
}

#endif

template std::unique_ptr<Kernel> compile<float>(const Tape&);
template std::unique_ptr<Kernel> compile<double>(const Tape&);

}  // namespace hfx::jit
