// The tape compiler of batch_jit.h: xbyak emits AVX-512 code, one block of instructions per
// tape op, with a register allocator over the straight-line code (Belady: when the 30 zmm
// registers are full, the value used furthest ahead goes back to its register-file slot).
#include "batch_jit.h"

#include <climits>
#include <cstdlib>
#include <mutex>
#include <cstring>
#include <limits>
#include <type_traits>

#include "hfx/batch.h"

#if defined(HFX_HAVE_XBYAK) && defined(__x86_64__)
#define HFX_JIT 1
#include <xbyak/xbyak.h>
#endif

namespace hfx::jit {

#ifdef HFX_JIT
namespace {

bool compiled_op(Op op) {
  switch (op) {
    case Op::Mov: case Op::Neg: case Op::Abs: case Op::Sqrt: case Op::SqrtRaw: case Op::Square:
    case Op::Sign: case Op::Ceil: case Op::Floor: case Op::Int: case Op::Frac: case Op::Truth:
    case Op::Not: case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::DivRaw:
    case Op::Max: case Op::Min: case Op::Union: case Op::Inter: case Op::Diff: case Op::Lt:
    case Op::Gt: case Op::Le: case Op::Ge: case Op::Eq: case Op::Ne: case Op::And: case Op::Or:
    case Op::Select: case Op::Assert: case Op::AssertNotNaN: case Op::AssertFinite:
      return true;
    default:
      return false;
  }
}

// vcmpps/vcmppd predicates (quiet: the lane loops' C++ comparisons never trap either).
enum : uint8_t {
  kEqOQ = 0x00, kUnordQ = 0x03, kNeqUQ = 0x04, kLtOQ = 0x11, kLeOQ = 0x12,
  kNltUQ = 0x15, kNleUQ = 0x16, kNgeUQ = 0x19, kGeOQ = 0x1D, kGtOQ = 0x1E,
};

using Xbyak::Opmask;
using Xbyak::Zmm;

template <class T>
class Generator : public Xbyak::CodeGenerator {
 public:
  static constexpr bool kFloat = std::is_same_v<T, float>;
  static constexpr int kWidth = 64 / sizeof(T);                               // lanes per zmm
  static constexpr int kStride = BatchEvaluator<T>::kLanes * sizeof(T);       // bytes per register
  static constexpr int kScratch = 2;                                          // zmm0, zmm1

  Generator(const Tape& t, size_t bytes)
      : CodeGenerator(bytes, Xbyak::DontSetProtectRWE), t_(t), nconst_(static_cast<int>(t.constants().size())) {}

  void generate() {
    plan_uses();
    bool checks = false;
    for (const Instr& in : t_.code) checks |= (op_info(in.op).flags & kOpErr) && in.guard != kGuardNever;

    // rdi: register file, rsi: err, edx: n. r8/r9: this vector's lanes of both;
    // r10d: lanes left; eax: any error; k7: the lanes < n of this vector.
    Xbyak::Label loop, done;
    xor_(eax, eax);
    mov(r8, rdi);
    mov(r9, rsi);
    mov(r10d, edx);
    test(r10d, r10d);
    jle(done, T_NEAR);
    L(loop);
    if (checks) {
      mov(r11d, kWidth);
      cmp(r10d, r11d);
      cmovl(r11d, r10d);
      mov(ecx, (1u << kWidth) - 1);
      bzhi(ecx, ecx, r11d);
      kmovw(k7, ecx);
    }
    for (int z = 0; z < 32; ++z) holds_[z] = -1, dirty_[z] = false, pinned_[z] = -1;
    std::fill(where_.begin(), where_.end(), -1);
    std::fill(cursor_.begin(), cursor_.end(), 0);
    for (int pc = 0; pc < static_cast<int>(t_.code.size()); ++pc) emit(pc);
    for (int z = kScratch; z < 32; ++z)  // live-out values still in registers
      if (holds_[z] >= 0 && dirty_[z]) store(holds_[z], z);
    add(r8, 64);
    add(r9, kWidth * 4);
    sub(r10d, kWidth);
    jg(loop, T_NEAR);
    L(done);
    vzeroupper();
    ret();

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
  }

 private:
  // ---- the allocator: where each tape register's value is, and when it is read next.
  void plan_uses() {
    const size_t nregs = static_cast<size_t>(t_.num_regs);
    uses_.assign(nregs, {});
    where_.assign(nregs, -1);
    cursor_.assign(nregs, 0);
    std::vector<uint8_t> written(nregs, 0);
    const int end = static_cast<int>(t_.code.size());
    auto read = [&](int r, int pc) {
      if (r < 0) return;
      uses_[r].push_back(pc);
      // Read before the tape writes it (not a constant or input): keep the lane loops'
      // effect on the register file, its value for the next batch.
      if (r >= nconst_ && !written[r] && !is_input(r)) live_out_.push_back(r);
    };
    for (int pc = 0; pc < end; ++pc) {
      const Instr& in = t_.code[pc];
      const int arity = op_info(in.op).arity;
      if (arity >= 1) read(in.a, pc);
      if (arity >= 2) read(in.b, pc);
      if (arity >= 3) read(in.c, pc);
      if (has_guard(in)) read(in.guard, pc);
      if (in.dst >= 0 && !is_check(in.op)) written[in.dst] = 1;
    }
    live_out_.push_back(t_.f_reg);
    for (int r : t_.s_out_regs) live_out_.push_back(r);
    for (int r : live_out_)
      if (r >= 0 && (uses_[r].empty() || uses_[r].back() != end)) uses_[r].push_back(end);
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
  // A free zmm, or the one whose value is read furthest ahead (stored first if computed).
  int take(int pc) {
    for (int z = kScratch; z < 32; ++z)
      if (holds_[z] < 0) return z;
    int best = -1, far = -1;
    for (int z = kScratch; z < 32; ++z) {
      if (pinned_[z] == pc) continue;
      const int u = next_use(holds_[z], pc);
      if (u > far) best = z, far = u;
    }
    if (dirty_[best]) store(holds_[best], best);
    forget(best);
    return best;
  }
  Zmm use(int r, int pc) {
    int z = where_[r];
    if (z < 0) {
      z = take(pc);
      if (r < nconst_) {  // constants: every lane holds the value; read one
        if constexpr (kFloat) vbroadcastss(Zmm(z), ptr[rdi + static_cast<int64_t>(r) * kStride]);
        else vbroadcastsd(Zmm(z), ptr[rdi + static_cast<int64_t>(r) * kStride]);
      } else if constexpr (kFloat) {
        vmovaps(Zmm(z), home(r));
      } else {
        vmovapd(Zmm(z), home(r));
      }
      holds_[z] = r, where_[r] = z, dirty_[z] = false;
    }
    pinned_[z] = pc;
    return Zmm(z);
  }
  // After the operands were read: drop the values read for the last time, and the old
  // value of the register the op writes; then a zmm for the result.
  void drop_dead(const Instr& in, int pc) {
    const int arity = op_info(in.op).arity;
    const int regs[4] = {arity >= 1 ? in.a : -1, arity >= 2 ? in.b : -1, arity >= 3 ? in.c : -1,
                         has_guard(in) ? in.guard : -1};
    for (int r : regs)
      if (r >= 0 && where_[r] >= 0 && next_use(r, pc) == INT_MAX) forget(where_[r]);
  }
  Zmm define(int r, int pc) {
    if (where_[r] >= 0) forget(where_[r]);
    const int z = take(pc);
    holds_[z] = r, where_[r] = z, dirty_[z] = true;
    pinned_[z] = pc;
    return Zmm(z);
  }

  // ---- instruction selection (ps or pd).
  Xbyak::Address cst(const Xbyak::Label& l) { return ptr_b[rip + l]; }
  Xbyak::Address scalar(const Xbyak::Label& l) { return ptr[rip + l]; }
  void vadd(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vaddps(d, a, b); else vaddpd(d, a, b); }
  void vsub(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vsubps(d, a, b); else vsubpd(d, a, b); }
  void vmul(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vmulps(d, a, b); else vmulpd(d, a, b); }
  void vdiv(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vdivps(d, a, b); else vdivpd(d, a, b); }
  void vmax(const Zmm& d, const Zmm& a, const Zmm& b) { if constexpr (kFloat) vmaxps(d, a, b); else vmaxpd(d, a, b); }
  void vmin(const Zmm& d, const Zmm& a, const Zmm& b) { if constexpr (kFloat) vminps(d, a, b); else vminpd(d, a, b); }
  void vsqrt(const Zmm& d, const Zmm& a) { if constexpr (kFloat) vsqrtps(d, a); else vsqrtpd(d, a); }
  void vround(const Zmm& d, const Zmm& a, uint8_t mode) { if constexpr (kFloat) vrndscaleps(d, a, mode); else vrndscalepd(d, a, mode); }
  void vcmp(const Opmask& k, const Zmm& a, const Xbyak::Operand& b, uint8_t p) { if constexpr (kFloat) vcmpps(k, a, b, p); else vcmppd(k, a, b, p); }
  void vblend(const Zmm& d, const Zmm& a, const Zmm& b) { if constexpr (kFloat) vblendmps(d, a, b); else vblendmpd(d, a, b); }
  void vbits_and(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vpandd(d, a, b); else vpandq(d, a, b); }
  void vbits_xor(const Zmm& d, const Zmm& a, const Xbyak::Operand& b) { if constexpr (kFloat) vpxord(d, a, b); else vpxorq(d, a, b); }
  void vset(const Zmm& d, const Xbyak::Label& l) { if constexpr (kFloat) vbroadcastss(d, scalar(l)); else vbroadcastsd(d, scalar(l)); }
  // d = k ? 1 : 0
  void one_where(const Zmm& d, const Opmask& k) { vset(d | k | T_z, one_); }

  // k1 holds the failing lanes (already ANDed with k7): narrow them to the armed ones that
  // have no error yet, and record pc there.
  void record(const Instr& in, int pc, const Zmm* guard) {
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

  void emit(int pc) {
    const Instr& in = t_.code[pc];
    const int arity = op_info(in.op).arity;
    const Zmm A = arity >= 1 ? use(in.a, pc) : zmm0;
    const Zmm B = arity >= 2 ? use(in.b, pc) : zmm0;
    const Zmm C = arity >= 3 ? use(in.c, pc) : zmm0;
    const bool armed = (op_info(in.op).flags & kOpErr) && in.guard != kGuardNever;
    Zmm G = zmm0;
    if (armed && in.guard >= 0) G = use(in.guard, pc);
    const Zmm* guard = armed && in.guard >= 0 ? &G : nullptr;
    const Zmm t0 = zmm0, t1 = zmm1;

    // The domain checks first (they use zmm0 and k1 only).
    switch (in.op) {
      case Op::Sqrt:
        if (armed) vcmp(k1 | k7, A, cst(zero_), kLtOQ), record(in, pc, guard);
        break;
      case Op::Div:
        if (armed) vbits_and(t0, B, cst(abs_)), vcmp(k1 | k7, t0, cst(eps_), kLtOQ), record(in, pc, guard);
        break;
      case Op::Assert:
        if (armed) vcmp(k1 | k7, A, cst(zero_), kEqOQ), record(in, pc, guard);
        break;
      case Op::AssertNotNaN:
        if (armed) vcmp(k1 | k7, A, A, kUnordQ), record(in, pc, guard);
        break;
      case Op::AssertFinite:
        if (armed) vbits_and(t0, A, cst(abs_)), vcmp(k1 | k7, t0, cst(dbl_max_), kNleUQ), record(in, pc, guard);
        break;
      default:
        break;
    }
    drop_dead(in, pc);
    if (is_check(in.op)) return;
    const Zmm D = define(in.dst, pc);

    // The lane loops' expressions, op for op (batch_run.h).
    switch (in.op) {
      case Op::Mov: if (D.getIdx() != A.getIdx()) vset_reg(D, A); break;
      case Op::Neg: vbits_xor(D, A, cst(sign_)); break;
      case Op::Abs: vbits_and(D, A, cst(abs_)); break;
      case Op::Sqrt: vbits_and(t0, A, cst(abs_)); vsqrt(D, t0); break;
      case Op::SqrtRaw: vsqrt(D, A); break;
      case Op::Square: vmul(D, A, A); break;
      case Op::Sign:
        vcmp(k1, A, cst(zero_), kGtOQ);
        vcmp(k2, A, cst(zero_), kLtOQ);
        one_where(D, k1);
        vset(D | k2, minus_one_);
        break;
      case Op::Ceil: vround(D, A, 0x0A); break;
      case Op::Floor: vround(D, A, 0x09); break;
      case Op::Int: vround(D, A, 0x0B); break;
      case Op::Frac: vround(t0, A, 0x0B); vsub(D, A, t0); break;
      case Op::Truth: vbits_and(t0, A, cst(abs_)); vcmp(k1, t0, cst(eps_), kGeOQ); one_where(D, k1); break;
      case Op::Not: vbits_and(t0, A, cst(abs_)); vcmp(k1, t0, cst(eps_), kNgeUQ); one_where(D, k1); break;
      case Op::Add: vadd(D, A, B); break;
      case Op::Sub: vsub(D, A, B); break;
      case Op::Mul: vmul(D, A, B); break;
      case Op::Div: case Op::DivRaw: vdiv(D, A, B); break;
      case Op::Max: vmax(D, A, B); break;  // (A > B ? A : B) exactly, NaN and -0 included
      case Op::Min: vmin(D, A, B); break;
      case Op::Union: case Op::Inter: case Op::Diff:
        vmul(t0, A, A);
        vmul(t1, B, B);
        vadd(t0, t0, t1);
        vsqrt(t0, t0);
        if (in.op == Op::Diff) vsub(t1, A, B);
        else vadd(t1, A, B);
        if (in.op == Op::Union) vadd(D, t1, t0);
        else vsub(D, t1, t0);
        break;
      case Op::Lt: vcmp(k1, A, B, kLtOQ); one_where(D, k1); break;
      case Op::Gt: vcmp(k1, A, B, kGtOQ); one_where(D, k1); break;
      case Op::Le: vcmp(k1, A, B, kLeOQ); one_where(D, k1); break;
      case Op::Ge: vcmp(k1, A, B, kGeOQ); one_where(D, k1); break;
      case Op::Eq: case Op::Ne:
        vsub(t0, A, B);
        vbits_and(t0, t0, cst(abs_));
        vcmp(k1, t0, cst(eps_), in.op == Op::Eq ? kLtOQ : kNltUQ);
        one_where(D, k1);
        break;
      case Op::And: case Op::Or:
        vbits_and(t0, A, cst(abs_));
        vbits_and(t1, B, cst(abs_));
        vcmp(k1, t0, cst(eps_), kGeOQ);
        if (in.op == Op::And) {
          vcmp(k1 | k1, t1, cst(eps_), kGeOQ);
        } else {
          vcmp(k2, t1, cst(eps_), kGeOQ);
          korw(k1, k1, k2);
        }
        one_where(D, k1);
        break;
      case Op::Select: vcmp(k1, A, cst(zero_), kNeqUQ); vblend(D | k1, C, B); break;
      default: throw Xbyak::Error(Xbyak::ERR_INTERNAL);  // compiled_op() admitted it
    }
    if (next_use(in.dst, pc) == INT_MAX) forget(D.getIdx());  // a result no one reads
  }
  void vset_reg(const Zmm& d, const Zmm& a) { if constexpr (kFloat) vmovaps(d, a); else vmovapd(d, a); }

  const Tape& t_;
  const int nconst_;
  std::vector<std::vector<int>> uses_;  // per register: the pcs reading it (end: live out)
  std::vector<size_t> cursor_;
  std::vector<int> where_;              // per register: its zmm, or -1
  std::vector<int> live_out_;
  int holds_[32];                       // per zmm: its register, or -1
  bool dirty_[32];                      // computed, not yet in the register file
  int pinned_[32];                      // an operand of the op at this pc
  Xbyak::Label sign_, abs_, one_, minus_one_, zero_, eps_, dbl_max_, ok_;
};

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
  for (const Instr& in : t.code)
    if (!compiled_op(in.op)) return nullptr;
  try {
    auto gen = std::make_shared<Generator<T>>(t, 4096 + 256 * t.code.size());
    gen->generate();
    gen->setProtectModeRE();
    auto k = std::make_unique<Kernel>();
    k->fn = gen->template getCode<Kernel::Fn>();
    k->code_bytes = gen->getSize();
    k->code = gen;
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

namespace {

// CRC32-C of the code's fields in three independent chains (the samplers hash every leaf's
// pruned tape: this is a few cycles per instruction). Only called where supported(), i.e.
// on CPUs with SSE4.2.
__attribute__((target("sse4.2"))) uint64_t hash_of(const Tape& t) {
  auto pack = [](int32_t lo, int32_t hi) {
    return static_cast<uint32_t>(lo) | static_cast<uint64_t>(static_cast<uint32_t>(hi)) << 32;
  };
  uint64_t h0 = t.code.size(), h1 = static_cast<uint32_t>(t.f_reg), h2 = static_cast<uint32_t>(t.num_regs);
  for (const Instr& in : t.code) {
    h0 = __builtin_ia32_crc32di(h0, pack(static_cast<int32_t>(in.op), in.dst));
    h1 = __builtin_ia32_crc32di(h1, pack(in.a, in.b));
    h2 = __builtin_ia32_crc32di(h2, pack(in.c, in.guard));
  }
  for (int32_t r : t.x_regs) h0 = __builtin_ia32_crc32di(h0, static_cast<uint32_t>(r));
  for (int32_t r : t.s_in_regs) h1 = __builtin_ia32_crc32di(h1, static_cast<uint32_t>(r));
  for (int32_t r : t.s_out_regs) h2 = __builtin_ia32_crc32di(h2, static_cast<uint32_t>(r));
  return (h0 << 32 | h1) ^ (h2 * 0x9e3779b97f4a7c15ull);
}

template <class Key>
bool same(const Key& k, const Tape& t) {
  if (k.code.size() != t.code.size() || k.f_reg != t.f_reg || k.num_regs != t.num_regs || k.x_regs != t.x_regs ||
      k.s_in_regs != t.s_in_regs || k.s_out_regs != t.s_out_regs)
    return false;
  for (size_t i = 0; i < k.code.size(); ++i) {
    const Instr &x = k.code[i], &y = t.code[i];
    if (x.op != y.op || x.dst != y.dst || x.a != y.a || x.b != y.b || x.c != y.c || x.guard != y.guard) return false;
  }
  return true;
}

template <class Key>
Key key_of(const Tape& t) {
  return {t.code, t.x_regs, t.s_in_regs, t.s_out_regs, t.f_reg, t.num_regs};
}

// The kernels compiled so far in this process, for each T. Emptied when it reaches
// kMaxEntries (kernels in use stay alive through their evaluators' shared_ptrs).
template <class T>
struct Store {
  std::mutex lock;
  std::unordered_multimap<uint64_t, std::pair<typename Cache<T>::Key, std::shared_ptr<const Kernel>>> kernels;

  static Store& get() {
    static Store store;
    return store;
  }
  std::shared_ptr<const Kernel> find(uint64_t h, const Tape& t) {
    std::lock_guard<std::mutex> g(lock);
    for (auto [it, end] = kernels.equal_range(h); it != end; ++it)
      if (same(it->second.first, t)) return it->second.second;
    return nullptr;
  }
  std::shared_ptr<const Kernel> find_or_compile(uint64_t h, const Tape& t) {
    if (auto k = find(h, t)) return k;
    std::shared_ptr<const Kernel> k = compile<T>(t);  // outside the lock: another thread may too
    if (!k) return nullptr;
    std::lock_guard<std::mutex> g(lock);
    if (kernels.size() >= Cache<T>::kMaxEntries) kernels.clear();
    kernels.emplace(h, std::make_pair(key_of<typename Cache<T>::Key>(t), k));
    return k;
  }
};

}  // namespace

template <class T>
const Kernel* Cache<T>::find(const Tape& t, size_t n) {
  if (!supported() || !t.straight_line() || t.code.empty()) return nullptr;
  const uint64_t h = hash_of(t);
  Entry* e = nullptr;
  for (auto [it, end] = entries_.equal_range(h); it != end; ++it)
    if (same(it->second.key, t)) {
      e = &it->second;
      break;
    }
  if (!e) {
    if (entries_.size() >= kMaxEntries) return nullptr;
    Entry fresh;
    fresh.key = key_of<Key>(t);
    fresh.kernel = Store<T>::get().find(h, t);  // compiled by another evaluator
    e = &entries_.emplace(h, std::move(fresh))->second;
  }
  if (e->kernel) return e->kernel.get();
  e->points += n;
  if (e->tried || e->points < kCompileAfter) return nullptr;
  e->tried = true;
  e->kernel = Store<T>::get().find_or_compile(h, t);
  return e->kernel.get();
}

template class Cache<float>;
template class Cache<double>;

}  // namespace hfx::jit
