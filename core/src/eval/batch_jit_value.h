// The JIT's value type for the op kernels (core/src/ir/op_kernels.h): its arithmetic,
// comparisons, select() and math calls record an expression DAG instead of computing, so that
// kernels::value<O>(a, b, c) instantiated with it, in a constant evaluation, is op O's
// instructions: kPlan<O>, the steps Generator::emit_steps (batch_jit_ops.cpp) emits.
//
// Recording folds the forms that are one instruction or a fixed sequence: select(a > b, a, b)
// is vmax and select(a < b, a, b) vmin (exactly those, NaN and -0 included), select(m, 1, 0)
// a broadcast of 1 under mask m and select(m, 0, 1) that under the opposite comparison,
// by_sign(a, -1, 0, 1) Sign's two compares; -a is an xor with the sign bit, fabs an and.
// The plan evaluates each node after its operands, the operand that needs more scratch
// registers first (Sethi-Ullman), keeps intermediate values in zmm0 and zmm1 (the scratch
// registers the allocator leaves, batch_jit_generator.h) and masks in k1 and k2, and writes
// the result into the op's destination D with its last step, after every read of A, B and C
// (D may be one of them). The walk is a tree's: a computed node read twice would be computed
// twice (the kernels of the compiled ops read only their operands more than once).
//
// What the JIT cannot compile stops the C++ compilation: the constant evaluation of kPlan<O>
// reaches a call of a function named after it (exp_is_not_a_jit_primitive,
// kernel_needs_a_third_scratch_register, ...), which the compiler names. An op whose kernel
// uses only what is here needs nothing else in the JIT.
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>
#include <utility>

#include "hfx/opcodes.h"
#include "ir/op_kernels.h"

namespace hfx::jit::detail {

// vcmpps/vcmppd predicates (quiet: the lane loops' C++ comparisons never trap either); the
// opposite of predicate p, unordered operands included, is p ^ 4.
enum : uint8_t {
  kEqOQ = 0x00, kUnordQ = 0x03, kNeqUQ = 0x04, kLtOQ = 0x11, kLeOQ = 0x12,
  kNltUQ = 0x15, kNleUQ = 0x16, kNgeUQ = 0x19, kGeOQ = 0x1D, kGtOQ = 0x1E,
};

namespace jit_value {

// A node of a recorded kernel and a step of its plan: one kind for both.
enum class Kind : uint8_t {
  A, B, C, Const,               // nodes only: the operands, a constant
  Copy, Set,                    // steps only: d = x (a register), d = a constant
  Neg, Abs, Sqrt, Round,        // d = f(x); Round: vrndscale's mode in imm
  Add, Sub, Mul, Div, Max, Min, // d = x op y
  Cmp,                          // mask k = x pred y (pred in imm); a step under mask kw if set
  Both, Either,                 // masks x & y, x | y; the steps: k = k op k+1
  OneWhere,                     // d = mask ? 1 : 0
  Sign,                         // d = -1, 0 or 1 by the sign of x (zero where NaN; k1, k2)
  Select,                       // node: x ? y : z; step: d = k ? y : x
};

struct Node {
  Kind kind = Kind::Const;
  int8_t x = -1, y = -1, z = -1;  // operand nodes
  uint8_t imm = 0;
  double value = 0;  // Const
};

inline constexpr int kMaxNodes = 32;

// Never defined: a call of one in the constant evaluation of kPlan<O> is the compile error.
void kernel_too_large_for_the_jit();
void kernel_computes_on_constants_alone();  // fold them in the kernel
void kernel_needs_a_third_scratch_register();
void kernel_needs_a_third_mask_register();
void by_sign_other_than_minus_one_zero_one_is_not_a_jit_primitive();

// The recording: nodes in the order made (A, B and C first), and the kernel's result.
struct Dag {
  Node nodes[kMaxNodes] = {};
  int size = 0;
  int root = -1;

  constexpr int add(Kind k, int x = -1, int y = -1, int z = -1, uint8_t imm = 0, double value = 0) {
    if (size == kMaxNodes) kernel_too_large_for_the_jit();
    nodes[size] = {k, static_cast<int8_t>(x), static_cast<int8_t>(y), static_cast<int8_t>(z), imm, value};
    return size++;
  }
  constexpr int constant(double v) {
    for (int i = 0; i < size; ++i)
      if (nodes[i].kind == Kind::Const && std::bit_cast<uint64_t>(nodes[i].value) == std::bit_cast<uint64_t>(v)) return i;
    return add(Kind::Const, -1, -1, -1, 0, v);
  }
};

// A value of the kernel: a node of a recording, or a constant not yet used by one.
class Value {
 public:
  constexpr explicit Value(double v) : value_(v) {}
  constexpr Value(Dag* dag, int node) : dag_(dag), node_(node) {}
  constexpr Dag* dag() const { return dag_; }
  constexpr int node(Dag& d) const { return dag_ ? node_ : d.constant(value_); }
  constexpr bool is(double v) const { return !dag_ && std::bit_cast<uint64_t>(value_) == std::bit_cast<uint64_t>(v); }

 private:
  Dag* dag_ = nullptr;
  int node_ = -1;
  double value_ = 0;
};

// A condition: a comparison, or both / either of two.
struct Mask {
  Dag* dag;
  int node;
};

constexpr Dag& dag_of(const Value& a, const Value& b) {
  if (!a.dag() && !b.dag()) kernel_computes_on_constants_alone();
  return a.dag() ? *a.dag() : *b.dag();
}
constexpr Value unary(Kind k, const Value& a, uint8_t imm = 0) {
  Dag& d = dag_of(a, a);
  return {&d, d.add(k, a.node(d), -1, -1, imm)};
}
constexpr Value binary(Kind k, const Value& a, const Value& b) {
  Dag& d = dag_of(a, b);
  const int x = a.node(d);
  return {&d, d.add(k, x, b.node(d))};
}
constexpr Mask compare(uint8_t pred, const Value& a, const Value& b) {
  Dag& d = dag_of(a, b);
  const int x = a.node(d);
  return {&d, d.add(Kind::Cmp, x, b.node(d), -1, pred)};
}

constexpr Value operator-(const Value& a) { return unary(Kind::Neg, a); }
constexpr Value operator+(const Value& a, const Value& b) { return binary(Kind::Add, a, b); }
constexpr Value operator-(const Value& a, const Value& b) { return binary(Kind::Sub, a, b); }
constexpr Value operator*(const Value& a, const Value& b) { return binary(Kind::Mul, a, b); }
constexpr Value operator/(const Value& a, const Value& b) { return binary(Kind::Div, a, b); }
constexpr Mask operator<(const Value& a, const Value& b) { return compare(kLtOQ, a, b); }
constexpr Mask operator>(const Value& a, const Value& b) { return compare(kGtOQ, a, b); }
constexpr Mask operator<=(const Value& a, const Value& b) { return compare(kLeOQ, a, b); }
constexpr Mask operator>=(const Value& a, const Value& b) { return compare(kGeOQ, a, b); }
constexpr Mask operator==(const Value& a, const Value& b) { return compare(kEqOQ, a, b); }
constexpr Mask operator!=(const Value& a, const Value& b) { return compare(kNeqUQ, a, b); }
constexpr Mask operator!=(const Value& a, double b) { return a != Value(b); }  // Select's a != 0
constexpr Mask both(Mask p, Mask q) { return {p.dag, p.dag->add(Kind::Both, p.node, q.node)}; }
constexpr Mask either(Mask p, Mask q) { return {p.dag, p.dag->add(Kind::Either, p.node, q.node)}; }

constexpr Value fabs(const Value& a) { return unary(Kind::Abs, a); }
constexpr Value sqrt(const Value& a) { return unary(Kind::Sqrt, a); }
// vrndscale's modes: toward +inf, -inf and zero, without the precision exception
constexpr Value ceil(const Value& a) { return unary(Kind::Round, a, 0x0A); }
constexpr Value floor(const Value& a) { return unary(Kind::Round, a, 0x09); }
constexpr Value trunc(const Value& a) { return unary(Kind::Round, a, 0x0B); }

constexpr Value select(Mask m, const Value& t, const Value& f) {
  Dag& d = *m.dag;
  const Node c = d.nodes[m.node];
  if (t.is(1) && f.is(0)) return {&d, d.add(Kind::OneWhere, m.node)};
  if (t.is(0) && f.is(1) && c.kind == Kind::Cmp)
    return {&d, d.add(Kind::OneWhere, d.add(Kind::Cmp, c.x, c.y, -1, c.imm ^ 4))};
  const int tn = t.node(d), fn = f.node(d);
  if (c.kind == Kind::Cmp && c.x == tn && c.y == fn && (c.imm == kGtOQ || c.imm == kLtOQ))
    return {&d, d.add(c.imm == kGtOQ ? Kind::Max : Kind::Min, tn, fn)};
  return {&d, d.add(Kind::Select, m.node, tn, fn)};
}

constexpr Value by_sign(const Value& a, const Value& neg, const Value& zero, const Value& pos) {
  if (!neg.is(-1) || !zero.is(0) || !pos.is(1)) by_sign_other_than_minus_one_zero_one_is_not_a_jit_primitive();
  return unary(Kind::Sign, a);
}

// The math calls of the kernels the JIT has no instructions for.
#define HFX_JIT_LACKS_1(f)          \
  void f##_is_not_a_jit_primitive(); \
  template <int = 0>                 \
  constexpr Value f(const Value& a) { return f##_is_not_a_jit_primitive(), a; }
#define HFX_JIT_LACKS_2(f)          \
  void f##_is_not_a_jit_primitive(); \
  template <int = 0>                 \
  constexpr Value f(const Value& a, const Value&) { return f##_is_not_a_jit_primitive(), a; }
HFX_JIT_LACKS_1(exp) HFX_JIT_LACKS_1(log) HFX_JIT_LACKS_1(log10) HFX_JIT_LACKS_1(sin) HFX_JIT_LACKS_1(cos)
HFX_JIT_LACKS_1(tan) HFX_JIT_LACKS_1(asin) HFX_JIT_LACKS_1(acos) HFX_JIT_LACKS_1(atan) HFX_JIT_LACKS_1(sinh)
HFX_JIT_LACKS_1(cosh) HFX_JIT_LACKS_1(tanh) HFX_JIT_LACKS_1(round_half_up)
HFX_JIT_LACKS_2(pow) HFX_JIT_LACKS_2(atan2) HFX_JIT_LACKS_2(fmod) HFX_JIT_LACKS_2(hypot) HFX_JIT_LACKS_2(power_value)
#undef HFX_JIT_LACKS_1
#undef HFX_JIT_LACKS_2

// Where a step reads or writes a value: the scratch registers zmm0 and zmm1, the op's
// operands A, B and C, its destination D, or a constant's broadcast from memory.
enum Loc : int8_t { kT0, kT1, kA, kB, kC, kD, kConst };

struct Step {
  Kind kind = Kind::Copy;
  int8_t d = kD, x = kA, y = kA;  // Locs (x is a register; Set's constant is value)
  uint8_t imm = 0;
  int8_t k = 0, kw = 0;  // the mask written (Cmp, Both, Either) or read (OneWhere, Select); Cmp's write mask
  double value = 0;      // a constant y, or Set's
};

inline constexpr int kMaxSteps = 16;

struct Plan {
  Step steps[kMaxSteps] = {};
  int size = 0;
};

// A place of a value while the plan is made: a Loc, and the constant if it is kConst.
struct Place {
  int8_t loc;
  double value = 0;
};

class Planner {
 public:
  constexpr explicit Planner(const Dag& g) : g_(g) {}
  constexpr Plan run() {
    value(g_.root, kD);
    return plan_;
  }

 private:
  // The scratch registers node n takes (its result's included): a trial plan's peak.
  constexpr int need(int n, bool mem) const {
    Planner trial(g_);
    trial.value(n, -1, mem);
    return trial.peak_;
  }
  constexpr int8_t alloc() {
    for (int8_t r : {kT0, kT1})
      if (free_ & (1 << r)) {
        free_ &= ~(1 << r);
        peak_ = std::max(peak_, 2 - std::popcount(static_cast<unsigned>(free_)));
        return r;
      }
    kernel_needs_a_third_scratch_register();
    return kT0;
  }
  static constexpr bool scratch(const Place& p) { return p.loc == kT0 || p.loc == kT1; }
  constexpr void release(const Place& p) {
    if (scratch(p)) free_ |= 1 << p.loc;
  }
  constexpr void step(Step s) {
    if (plan_.size == kMaxSteps) kernel_too_large_for_the_jit();
    plan_.steps[plan_.size++] = s;
  }

  // Evaluates node n into dst (D for the result), or where it is or a scratch register when
  // dst < 0 (a constant stays in memory with mem).
  constexpr Place value(int n, int dst, bool mem = false) {
    const Node& e = g_.nodes[n];
    switch (e.kind) {
      case Kind::A: case Kind::B: case Kind::C: {
        const Place r{static_cast<int8_t>(kA + static_cast<int>(e.kind) - static_cast<int>(Kind::A))};
        return dst < 0 ? r : result({.kind = Kind::Copy, .x = r.loc}, dst, r, r);
      }
      case Kind::Const:
        if (dst < 0 && mem) return {kConst, e.value};
        return result({.kind = Kind::Set, .value = e.value}, dst, {kA}, {kA});
      case Kind::Neg: case Kind::Abs: case Kind::Sqrt: case Kind::Round: case Kind::Sign: {
        const Place x = value(e.x, -1);
        return result({.kind = e.kind, .x = x.loc, .imm = e.imm}, dst, x, x);
      }
      case Kind::Add: case Kind::Sub: case Kind::Mul: case Kind::Div: case Kind::Max: case Kind::Min: {
        const auto [x, y] = operands(e.x, e.y);
        return result({.kind = e.kind, .x = x.loc, .y = y.loc, .value = y.value}, dst, x, y);
      }
      case Kind::OneWhere:
        compares(e.x);
        return result({.kind = Kind::OneWhere, .k = 1}, dst, {kA}, {kA});
      case Kind::Select: {  // f (z) is vblendm's register source, t (y) its second
        const auto [f, t] = operands(e.z, e.y);
        compares(e.x);
        return result({.kind = Kind::Select, .x = f.loc, .y = t.loc, .k = 1, .value = t.value}, dst, f, t);
      }
      case Kind::Cmp: case Kind::Both: case Kind::Either: case Kind::Copy: case Kind::Set: break;  // not values
    }
    return {kD};
  }
  // A register operand x and an operand y that may be a constant in memory, the one that
  // needs more scratch registers first.
  constexpr std::pair<Place, Place> operands(int x, int y) {
    if (need(y, true) > need(x, false)) {
      const Place py = value(y, -1, true);
      return {value(x, -1), py};
    }
    const Place px = value(x, -1);
    return {px, value(y, -1, true)};
  }
  // Step s into dst, else into operand x's or y's scratch register, else a free one.
  constexpr Place result(Step s, int dst, const Place& x, const Place& y) {
    s.d = dst >= 0 ? static_cast<int8_t>(dst) : scratch(x) ? x.loc : scratch(y) ? y.loc : alloc();
    step(s);
    if (x.loc != s.d) release(x);
    if (y.loc != s.d) release(y);
    return {s.d};
  }
  // Mask m into k1: the operands of all its compares, then the compares.
  constexpr void compares(int m) {
    compare_operands(m);
    mask(m, 1, 0);
  }
  constexpr void compare_operands(int m) {
    const Node& e = g_.nodes[m];
    if (e.kind != Kind::Cmp) return compare_operands(e.x), compare_operands(e.y);
    cmp_x_[m] = value(e.x, -1);
    cmp_y_[m] = value(e.y, -1, true);
  }
  // Mask m into k (under mask kw); k + 1 for the second of two.
  constexpr void mask(int m, int8_t k, int8_t kw) {
    if (k > 2) kernel_needs_a_third_mask_register();
    const Node& e = g_.nodes[m];
    if (e.kind == Kind::Cmp) {
      const Place &x = cmp_x_[m], &y = cmp_y_[m];
      step({.kind = Kind::Cmp, .x = x.loc, .y = y.loc, .imm = e.imm, .k = k, .kw = kw, .value = y.value});
      return release(x), release(y);
    }
    mask(e.x, k, 0);
    if (e.kind == Kind::Both && g_.nodes[e.y].kind == Kind::Cmp) return mask(e.y, k, k);  // and: under mask k
    mask(e.y, static_cast<int8_t>(k + 1), 0);
    step({.kind = e.kind, .k = k});
  }

  const Dag& g_;
  Plan plan_;
  int free_ = (1 << kT0) | (1 << kT1);
  int peak_ = 0;  // scratch registers in use at most
  Place cmp_x_[kMaxNodes] = {}, cmp_y_[kMaxNodes] = {};
};

template <Op O>
constexpr Plan plan() {
  Dag d;
  const Value a(&d, d.add(Kind::A)), b(&d, d.add(Kind::B)), c(&d, d.add(Kind::C));
  d.root = kernels::value<O>(a, b, c).node(d);
  return Planner(d).run();
}

// Op O's kernel as the steps of its instructions.
template <Op O>
inline constexpr Plan kPlan = plan<O>();

}  // namespace jit_value
}  // namespace hfx::jit::detail
