// The tape of F alone: what a geometry pass (level set, mesh, inside test) needs. The
// attribute code a model computes beside F (texture calls, colour tables, noise) is often
// most of its tape; a sampler that only reads F would evaluate it at every point for
// nothing.
#include <vector>

#include "hfx/compile.h"
#include "operands.h"

namespace hfx {

std::shared_ptr<const Tape> geometry_tape(const std::shared_ptr<const Tape>& tape) {
  if (!tape || tape->s_dim == 0) return tape;
  const Tape& t = *tape;
  const size_t n = t.code.size();
  // Liveness as in the compiler's DCE (dce.cpp), with F as the only output: every
  // definition of a live register is live, and so are the instructions with an effect
  // (error checks other than Calls, control flow), whatever they feed.
  std::vector<std::vector<int>> defs(t.num_regs);
  for (size_t i = 0; i < n; ++i)
    for_each_reg(t, t.code[i], [](int) {}, [&](int r) { if (r >= 0) defs[r].push_back(static_cast<int>(i)); });
  std::vector<uint8_t> live(n, 0), live_reg(t.num_regs, 0);
  std::vector<int> work;
  auto mark_reg = [&](int r) {
    if (r >= 0 && !live_reg[r]) {
      live_reg[r] = 1;
      for (int d : defs[r]) work.push_back(d);
    }
  };
  mark_reg(t.f_reg);
  for (size_t i = 0; i < n; ++i) {
    const Instr& in = t.code[i];
    const unsigned flags = op_info(in.op).flags;
    const bool effect = (flags & kOpControl) || in.op == Op::LoopCheck ||
                        ((flags & kOpErr) && in.op != Op::Call && in.guard != kGuardNever);
    if (effect) work.push_back(static_cast<int>(i));
  }
  while (!work.empty()) {
    const int i = work.back();
    work.pop_back();
    if (live[i]) continue;
    live[i] = 1;
    for_each_reg(t, t.code[i], mark_reg, mark_reg);
  }

  // Same registers and constants (so it stays in the tape's family: the interval and
  // batch evaluators of the tape run it as they run a pruned one); s[] passes through.
  auto out = std::make_shared<Tape>(t.without_code());
  std::vector<int> new_index(n + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    new_index[i] = static_cast<int>(out->code.size());
    if (live[i]) out->code.push_back(t.code[i]);
  }
  new_index[n] = static_cast<int>(out->code.size());
  out->has_jumps = false;
  for (Instr& in : out->code)
    if (in.op == Op::Jump || in.op == Op::JumpIfNot) {
      in.b = new_index[in.b];
      out->has_jumps = true;
    }
  out->s_out_regs = out->s_in_regs;
  return out;
}

}  // namespace hfx
