// The JIT's emission order and register allocator (batch_jit_generator.h): Belady over the
// straight-line code: when the 30 zmm registers are full, the value used furthest ahead goes
// back to its register-file slot.
#include "batch_jit_generator.h"

#ifdef HFX_JIT
namespace hfx::jit::detail {

// ---- the allocator: where each tape register's value is, and when it is read next.
template <class T>
void Generator<T>::plan_uses() {
  const size_t nregs = static_cast<size_t>(t_.num_regs);
  uses_.assign(nregs, {});
  where_.assign(nregs, -1);
  cursor_.assign(nregs, 0);
  std::vector<uint8_t> written(nregs, 0);
  const int end = static_cast<int>(t_.code.size());
  auto read = [&](int r, int pos) {
    if (r < 0) return;
    uses_[r].push_back(pos);
    // Read before the tape writes it (not a constant or input): keep the lane loops'
    // effect on the register file, its value for the next batch.
    if (r >= nconst_ && !written[r] && !is_input(r)) live_out_.push_back(r);
  };
  for (int pos = 0; pos < end; ++pos) {
    const Instr& in = t_.code[order_[pos]];
    const int arity = op_info(in.op).arity;
    if (arity >= 1) read(in.a, pos);
    if (arity >= 2) read(in.b, pos);
    if (arity >= 3) read(in.c, pos);
    if (has_guard(in)) read(in.guard, pos);
    if (in.dst >= 0 && !is_check(in.op)) written[in.dst] = 1;
  }
  live_out_.push_back(t_.f_reg);
  for (int r : t_.s_out_regs) live_out_.push_back(r);
  for (int r : live_out_)
    if (r >= 0 && (uses_[r].empty() || uses_[r].back() != end)) uses_[r].push_back(end);
}

// The emission order. In a single-assignment tape with sin/cos, the ops are grouped by
// the number of sin/cos on their longest path from the inputs (level): level 0's other
// ops, level 1's sin/cos, level 1's other ops, ... each group in tape order. So the
// sin/cos of one level share one loop over the batch (and sin x with cos x one range
// reduction) and the other ops form long runs. Operands stay before their users; ops
// that may raise errors keep their order among themselves (their levels are made
// non-decreasing), so the first error of a point is the same one.
template <class T>
void Generator<T>::schedule() {
  const int size = static_cast<int>(t_.code.size());
  order_.resize(size);
  for (int pc = 0; pc < size; ++pc) order_[pc] = pc;
  if (!trig_ || !t_.single_assignment) return;
  std::vector<int> level_of(static_cast<size_t>(t_.num_regs), 0), group(size);
  int err_level = 0;
  for (int pc = 0; pc < size; ++pc) {
    const Instr& in = t_.code[pc];
    const int arity = op_info(in.op).arity;
    int level = 0;
    const int regs[4] = {arity >= 1 ? in.a : -1, arity >= 2 ? in.b : -1, arity >= 3 ? in.c : -1,
                         has_guard(in) ? in.guard : -1};
    for (int r : regs)
      if (r >= 0) level = std::max(level, level_of[r]);
    if (is_trig(in.op)) ++level;
    if (op_info(in.op).flags & kOpErr) level = err_level = std::max(level, err_level);
    if (in.dst >= 0 && !is_check(in.op)) level_of[in.dst] = level;
    group[pc] = is_trig(in.op) ? 2 * level - 1 : 2 * level;
  }
  std::stable_sort(order_.begin(), order_.end(), [&](int x, int y) { return group[x] < group[y]; });
}

template void Generator<float>::plan_uses();
template void Generator<double>::plan_uses();
template void Generator<float>::schedule();
template void Generator<double>::schedule();

bool reads_before_writes(const Tape& t) {
  const int nconst = static_cast<int>(t.constants().size());
  std::vector<uint8_t> set(static_cast<size_t>(t.num_regs), 0);
  for (int r : t.x_regs) set[r] = 1;
  for (int r : t.s_in_regs) set[r] = 1;
  for (const Instr& in : t.code) {
    const int arity = op_info(in.op).arity;
    const int regs[3] = {arity >= 1 ? in.a : -1, arity >= 2 ? in.b : -1, arity >= 3 ? in.c : -1};
    for (int r : regs)
      if (r >= nconst && !set[r]) return true;
    if ((op_info(in.op).flags & kOpErr) && in.guard >= nconst && !set[in.guard]) return true;
    if (in.dst >= 0 && !is_check(in.op)) set[in.dst] = 1;
  }
  return false;
}

}  // namespace hfx::jit::detail
#endif
