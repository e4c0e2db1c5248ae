// Pruning with the choices the interval evaluator recorded (interval.cpp, interval_eval4.cpp):
// decided branches renamed away, checks that cannot fire disarmed, dead code dropped. What
// is live is ir/liveness.h's rule; this file builds the pruned tape from what it keeps.
#include "hfx/interval.h"
#include "ir/liveness.h"
#include "ir/operands.h"

namespace hfx {

namespace {

// What the box decided, for the liveness pass; lists the instructions it keeps (pc) and the
// decided choices (~pc), last first, so that the forward pass walks that list only.
struct BoxHooks {
  static constexpr bool kOwnersDecide = false;
  const uint8_t* choices;
  size_t stride;
  const uint8_t* can_fail;
  int32_t* order;
  size_t listed = 0;
  size_t kept = 0;  // without the decided choices
  uint8_t choice(size_t pc) const { return choices[pc * stride]; }
  bool disarmed(const Instr&, size_t pc) const { return !can_fail[pc]; }
  void keep(size_t pc) { order[listed++] = static_cast<int32_t>(pc), ++kept; }
  void keep_choice(size_t pc) { order[listed++] = ~static_cast<int32_t>(pc); }
};

// An error op other than a Call that cannot fire in the box: it stays for its value only.
bool disarmed_op(const Instr& in, const uint8_t* can_fail, size_t pc) {
  return disarmable(in.op) && !can_fail[pc];
}

// Scratch kept between calls and left clean (alias[] the identity, live[] zero): pruning a
// short tape then does not cost the length of the original.
[[gnu::always_inline]] inline void size_scratch(const Tape& t, std::vector<int32_t>& alias, std::vector<uint8_t>& live,
                                                std::vector<int32_t>& order) {
  if (alias.size() < static_cast<size_t>(t.num_regs)) {
    size_t old = alias.size();
    alias.resize(t.num_regs);
    for (size_t r = old; r < alias.size(); ++r) alias[r] = static_cast<int32_t>(r);
    live.resize(t.num_regs, 0);
  }
  if (order.size() < t.code.size()) order.resize(t.code.size());
}

}  // namespace

std::shared_ptr<const Tape> IntervalEvaluator::prune() const {
  const Tape& t = *tape_;
  if (!evaluated_ || unbounded_) return tape_;
  // No branch decided and no check disarmed: the tape (already free of dead code) stays.
  if (decided_ == 0) return tape_;
  if (t.single_assignment) return prune_single_assignment(choice_.data(), 1);
  // Registers are reused (a write ends a lifetime), so the registers stay as they are and a
  // decided choice becomes a copy of its chosen operand.
  size_scratch(t, alias_, live_, order_);
  uint8_t* live = live_.data();
  live[t.f_reg] = 1;
  for (int32_t r : t.s_out_regs) live[r] = 1;
  BoxHooks hooks{choice_.data(), 1, can_fail_.data(), order_.data()};
  mark_live<LiveFlow::kStraightLine>(t, live, hooks);
  auto out = std::make_shared<Tape>(t.without_code());
  out->code.resize(hooks.listed);
  Instr* dst_code = out->code.data();
  for (size_t i = hooks.listed, k = 0; i-- > 0;) {
    const bool copy = hooks.order[i] < 0;
    const size_t pc = static_cast<size_t>(copy ? ~hooks.order[i] : hooks.order[i]);
    Instr in = t.code[pc];
    if (copy)
      in = {Op::Mov, in.dst, chosen_operand(in, choice_[pc]), -1, -1, kGuardAlways, -1};
    else if (disarmed_op(in, can_fail_.data(), pc))
      in.guard = kGuardNever;
    dst_code[k++] = in;
  }
  // Leave the scratch clean: what is still marked live is an output or read by a kept
  // instruction.
  for (Instr& in : out->code) {
    if (const uint8_t arity = kPlainArity[static_cast<int>(in.op)]; arity != kNotPlain) {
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

// Single assignment (no register is written twice): one backward pass marks what is live
// (liveness.h: a decided choice follows its chosen operand only); one forward pass over the
// marked instructions renames and copies them. Dead code costs a
// few loads, which matters because most of a long tape dies in a small region. The result
// is single assignment too, with its registers renumbered densely after the constants
// (which stay where they are, shared by the family): the evaluators of a small region then
// touch a few kilobytes of registers, not ones spread over the whole tape's register file.
std::shared_ptr<const Tape> IntervalEvaluator::prune_single_assignment(const uint8_t* choice, size_t stride) const {
  const Tape& t = *tape_;
  const size_t n = t.code.size();
  size_scratch(t, alias_, live_, order_);
  uint8_t* live = live_.data();
  int32_t* al = alias_.data();
  const Instr* code = t.code.data();
  live[t.f_reg] = 1;
  for (int32_t r : t.s_out_regs) live[r] = 1;
  BoxHooks hooks{choice, stride, can_fail_.data(), order_.data()};
  mark_live<LiveFlow::kSingleAssignment>(t, live, hooks);
  const int32_t* order = hooks.order;
  const size_t listed = hooks.listed, kept = hooks.kept;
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
      const int32_t src = chosen_operand(in, choice[pc * stride]);
      live[src] = 0;
      al[in.dst] = al[src];
      ren[nren++] = in.dst;
      continue;
    }
    const uint8_t arity = kPlainArity[static_cast<int>(in.op)];
    if (arity != kNotPlain) {
      if (arity >= 1) live[in.a] = 0, in.a = al[in.a];
      if (arity >= 2) live[in.b] = 0, in.b = al[in.b];
      if (arity >= 3) live[in.c] = 0, in.c = al[in.c];
      al[in.dst] = next;
      ren[nren++] = in.dst;
      in.dst = next++;
    } else {
      if (disarmed_op(in, can_fail_.data(), pc)) in.guard = kGuardNever;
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
