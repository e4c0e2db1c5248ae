// Pruning with the choices the interval evaluator recorded (interval.cpp, interval_eval4.cpp):
// decided branches renamed away, checks that cannot fire disarmed, dead code dropped.
#include <array>

#include "hfx/interval.h"
#include "ir/operands.h"

namespace hfx {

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
  for (size_t pc = 0; pc < t.code.size(); ++pc) {
    Instr in = t.code[pc];
    if (rename) {
      if (is_plain(in.op)) {  // the common case, without the general operand walk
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
    if (is_plain(in.op)) {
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
    if (is_plain(in.op)) {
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
    t[i] = is_plain(kOpInfo[i].op) ? static_cast<uint8_t>(kOpInfo[i].arity) : kComplex;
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

std::shared_ptr<const Tape> IntervalEvaluator::prune4(int k) const {
  if (!evaluated4_ || decided4_[k] == 0) return tape_;
  // four_wide() tapes hold no op that can fail, so can_fail_ is not consulted.
  return prune_single_assignment(choice4_.data() + k, 4);
}

}  // namespace hfx
