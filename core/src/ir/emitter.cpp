#include "emitter.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "kernels.h"

namespace hfx {

Emitter::Emitter() {
  scopes_.emplace_back();
  false_ = constant(0.0);
  true_ = constant(1.0);
}

int Emitter::constant(double v) {
  if (v == 0) v = 0.0;  // -0 and 0 share a register
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  auto it = const_regs_.find(bits);
  if (it != const_regs_.end()) return it->second;
  int r = fresh();
  is_const_[r] = 1;
  value_[r] = v;
  const_regs_.emplace(bits, r);
  return r;
}

bool Emitter::is_const(int reg, double* value) const {
  if (reg < 0 || !is_const_[reg]) return false;
  if (value) *value = value_[reg];
  return true;
}

bool Emitter::is_bool(int reg) const {
  return reg >= 0 && (is_bool_[reg] || (is_const_[reg] && (value_[reg] == 0 || value_[reg] == 1)));
}

int Emitter::fresh() {
  is_bool_.push_back(0);
  is_const_.push_back(0);
  value_.push_back(0);
  def_.push_back(-1);
  return tape_.num_regs++;
}

int Emitter::lookup(const Key& k) const {
  for (auto s = scopes_.rbegin(); s != scopes_.rend(); ++s) {
    auto it = s->find(k);
    if (it != s->end()) return it->second;
  }
  return -1;
}

void Emitter::remember(const Key& k, int reg) { scopes_.back().emplace(k, reg); }

void Emitter::push_scope() { scopes_.emplace_back(); }
void Emitter::pop_scope() { scopes_.pop_back(); }

int Emitter::emit(Instr in) {
  if (in.dst >= 0 && !is_check(in.op) && in.op != Op::Call) def_[in.dst] = static_cast<int>(tape_.code.size());
  tape_.code.push_back(in);
  return static_cast<int>(tape_.code.size()) - 1;
}

// Algebraic identities that hold for every double the model can produce: the register
// that o(a, b, c) equals (ka, kb, kc: a, b, c are the constants va, vb, vc), or -1.
int Emitter::identity(Op o, int a, int b, int c, bool ka, bool kb, bool kc, double va, double vb, double vc) {
  return with_static_op(o, [&](auto op_o) -> int {
    constexpr Op O = decltype(op_o)::value;
    if constexpr (O == Op::Mov) {
      return a;
    } else if constexpr (O == Op::Sub) {
      // No `x + 0 -> x` (Add): IEEE gives -0 + 0 = +0, and the sign of a zero shows in atan2.
      if (kb && vb == 0) return a;
    } else if constexpr (O == Op::Mul) {
      if (ka && va == 1) return b;
      if (kb && vb == 1) return a;
    } else if constexpr (O == Op::Div) {
      if (kb && vb == 1) return a;
    } else if constexpr (O == Op::Pow) {
      // A constant positive integer exponent: HyperFun's repeated multiplication, spelt
      // out (bit-equal to kernels::power, and visible to intervals and pruning): b^k is
      // b*b*...*b, and 0 where |b| < EPS.
      if (kb && vb > kEps && vb - std::floor(vb) < kEps && kernels::round_half_up(vb) <= 16) {
        int k = static_cast<int>(kernels::round_half_up(vb));
        int r = a;
        for (int i = 1; i < k; ++i) r = op(Op::Mul, r, a);
        int tiny = op(Op::Lt, op(Op::Abs, a), constant(kEps));
        return op(Op::Select, tiny, false_, r);
      }
    } else if constexpr (O == Op::Select) {
      if (ka) return va != 0 ? b : c;
      if (b == c) return b;
      if (kb && kc && vb == 1 && vc == 0) return a;  // a is already 0 or 1
    } else if constexpr (O == Op::Truth) {
      if (is_bool(a)) return a;  // comparisons already give 0 or 1
    } else if constexpr (O == Op::And) {
      if (ka) return va != 0 ? op(Op::Truth, b) : false_;
      if (kb) return vb != 0 ? op(Op::Truth, a) : false_;
      if (a == b) return op(Op::Truth, a);
    } else if constexpr (O == Op::Or) {
      if (ka) return va != 0 ? true_ : op(Op::Truth, b);
      if (kb) return vb != 0 ? true_ : op(Op::Truth, a);
    }
    return -1;
  });
}

int Emitter::op(Op o, int a, int b, int c, int guard, int loc) {
  const OpInfo& info = op_info(o);
  bool can_fail = info.flags & kOpErr;
  if (can_fail && guard >= 0 && is_const(guard)) {
    if (value_[guard] == 0) {
      // Never raised: the value only matters on a path that is not taken.
      can_fail = false;
    } else {
      guard = -1;
    }
  }
  // Constant folding: all operands known.
  double va = 0, vb = 0, vc = 0;
  bool ka = is_const(a, &va), kb = info.arity < 2 || is_const(b, &vb), kc = info.arity < 3 || is_const(c, &vc);
  if (ka && kb && kc) {
    const char* err = nullptr;
    double v = kernels::apply(o, va, vb, vc, err);
    // An overflow (1e308 * 10) is not folded: the op stays in the tape with its place, where
    // the evaluators find it if the value reaches F or s[] (a non-finite result is an error).
    const bool overflow = !std::isfinite(v) && std::isfinite(va) && std::isfinite(vb) && std::isfinite(vc);
    if ((!err || !can_fail) && !(overflow && !err)) return constant(err ? 0.0 : v);
  }
  if (int r = identity(o, a, b, c, ka, kb, kc, va, vb, vc); r >= 0) return r;
  // Commutative ops share one key for both operand orders.
  if ((o == Op::Add || o == Op::Mul || o == Op::Max || o == Op::Min || o == Op::Union || o == Op::Inter ||
       o == Op::Eq || o == Op::Ne || o == Op::And || o == Op::Or) && a > b)
    std::swap(a, b);
  Key key{(uint64_t(uint8_t(o)) << 56) ^ (uint64_t(uint32_t(a)) << 24) ^ uint64_t(uint32_t(b)),
          (uint64_t(uint32_t(c)) << 32) | uint32_t(can_fail ? guard : -2)};
  if (int r = lookup(key); r >= 0) return r;
  int dst = fresh();
  emit({o, dst, a, b, c, can_fail ? guard : -1, loc});
  if (!can_fail && (info.flags & kOpErr)) tape_.code.back().guard = kGuardNever;
  if ((op_info(o).flags & kOpBool) || (o == Op::Select && is_bool(b) && is_bool(c))) is_bool_[dst] = 1;
  remember(key, dst);
  return dst;
}

void Emitter::mov(int dst, int src) { emit({Op::Mov, dst, src, -1, -1, -1, -1}); }

void Emitter::assert_true(int cond, const std::string& message, int guard, int loc, int owner) {
  if (is_const(cond) && value_[cond] != 0) return;
  if (guard >= 0 && is_const(guard)) {
    if (value_[guard] == 0) return;
    guard = -1;
  }
  int msg = add_string(message);
  // The library expansions' `le(abs(v), inf) and le(abs(w), DBL_MAX) and ...` becomes one
  // check per value. Sound only if nothing between the first instruction read and here
  // rewrites a register (a loop's mov) or jumps.
  std::vector<std::pair<Op, int>> parts;
  int first = static_cast<int>(tape_.code.size());
  bool straight = split_checks(cond, parts, first);
  for (size_t i = first; straight && i < tape_.code.size(); ++i) {
    const Op o = tape_.code[i].op;
    straight = o != Op::Mov && !(op_info(o).flags & kOpControl) && o != Op::LoopCheck;
  }
  if (!straight) parts.assign(1, {Op::Assert, cond});
  for (auto [op, operand] : parts) emit_check(op, operand, msg, guard, loc, owner);
}

bool Emitter::split_checks(int cond, std::vector<std::pair<Op, int>>& parts, int& first) const {
  if (is_const(cond)) {
    if (value_[cond] != 0) return true;
    parts.push_back({Op::Assert, cond});
    return true;
  }
  const int d = def_[cond];
  if (d < 0) return false;
  const Instr& in = tape_.code[d];
  first = std::min(first, d);
  if (in.op == Op::And) {
    // truth(a) && truth(b): only operands that are 0 or 1 split into `assert a; assert b`.
    if (!is_bool(in.a) || !is_bool(in.b)) return false;
    return split_checks(in.a, parts, first) && split_checks(in.b, parts, first);
  }
  double bound;
  if (in.op == Op::Le && is_const(in.b, &bound) && def_[in.a] >= 0 && tape_.code[def_[in.a]].op == Op::Abs) {
    const int abs_at = def_[in.a];
    const int v = tape_.code[abs_at].a;
    if (bound == INFINITY || bound == std::numeric_limits<double>::max()) {
      first = std::min(first, abs_at);
      parts.push_back({bound == INFINITY ? Op::AssertNotNaN : Op::AssertFinite, v});
      return true;
    }
  }
  if (!is_bool(cond)) return false;
  parts.push_back({Op::Assert, cond});
  return true;
}

void Emitter::emit_check(Op op, int operand, int msg, int guard, int loc, int owner) {
  if (op == Op::Assert && is_const(operand) && value_[operand] != 0) return;
  Key key{(uint64_t(uint8_t(op)) << 56) ^ (uint64_t(uint32_t(operand)) << 24) ^ uint64_t(uint32_t(msg)),
          uint32_t(guard) ^ (uint64_t(uint32_t(owner)) << 32)};
  if (lookup(key) >= 0) return;
  emit({op, -1, operand, msg, owner, guard, loc});
  remember(key, 0);
}

int Emitter::call(int fn, const std::vector<int32_t>& operands, const std::vector<int>& outputs, int guard, int loc,
                  bool shareable) {
  if (guard >= 0 && is_const(guard)) guard = value_[guard] == 0 ? kGuardNever : kGuardAlways;
  uint64_t h = 1469598103934665603ull;
  for (int32_t v : operands) h = (h ^ uint32_t(v)) * 1099511628211ull;
  Key key{(uint64_t(uint8_t(Op::Call)) << 56) ^ (uint64_t(uint32_t(fn)) << 24) ^ (h >> 40), h ^ uint32_t(guard)};
  if (shareable && outputs.empty()) {
    if (int r = lookup(key); r >= 0) return r;
  }
  int dst = fresh();
  int offset = static_cast<int>(tape_.extra.size());
  tape_.extra.insert(tape_.extra.end(), operands.begin(), operands.end());
  emit({Op::Call, dst, fn, offset, static_cast<int>(operands.size()), guard, loc});
  if (shareable && outputs.empty()) remember(key, dst);
  return dst;
}

int Emitter::load(int index, const std::vector<int32_t>& elements, int guard, int loc) {
  if (guard >= 0 && is_const(guard)) guard = value_[guard] == 0 ? kGuardNever : kGuardAlways;
  int dst = fresh();
  int offset = static_cast<int>(tape_.extra.size());
  tape_.extra.insert(tape_.extra.end(), elements.begin(), elements.end());
  emit({Op::Load, dst, index, offset, static_cast<int>(elements.size()), guard, loc});
  return dst;
}

int Emitter::jump_if_not(int cond) { return emit({Op::JumpIfNot, -1, cond, -1, -1, -1, -1}); }
void Emitter::jump(int target) { emit({Op::Jump, -1, -1, target, -1, -1, -1}); }
void Emitter::patch(int instr, int target) { tape_.code[instr].b = target; }

void Emitter::loop_check(int loc) {
  emit({Op::LoopCheck, -1, -1, -1, -1, -1, loc});
}

int Emitter::add_loc(SourceLoc loc) {
  tape_.locs.push_back(loc);
  return static_cast<int>(tape_.locs.size()) - 1;
}

int Emitter::add_string(const std::string& s) {
  auto it = string_ids_.find(s);
  if (it != string_ids_.end()) return it->second;
  tape_.strings.push_back(s);
  int id = static_cast<int>(tape_.strings.size()) - 1;
  string_ids_.emplace(s, id);
  return id;
}

}  // namespace hfx
