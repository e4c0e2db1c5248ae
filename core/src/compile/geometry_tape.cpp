// The tape of F alone: what a geometry pass (level set, mesh, inside test) needs. The
// attribute code a model computes beside F (texture calls, colour tables, noise) is often
// most of its tape; a sampler that only reads F would evaluate it at every point for
// nothing.
#include <vector>

#include "hfx/compile.h"
#include "ir/operands.h"

namespace hfx {

std::shared_ptr<const Tape> geometry_tape(const std::shared_ptr<const Tape>& tape) {
  if (!tape || tape->s_dim == 0) return tape;
  const Tape& t = *tape;
  // F is the only output; error checks stay with what they read (live_code, operands.h),
  // except an expansion's checks of outputs that F does not need (they go with them).
  const std::vector<uint8_t> live = live_code(t, {t.f_reg});
  // Same registers and constants (so it stays in the tape's family: the interval and
  // batch evaluators of the tape run it as they run a pruned one); s[] passes through.
  auto out = std::make_shared<Tape>(t.without_code());
  out->code = compact_code(t, live);
  out->has_jumps = false;
  for (const Instr& in : out->code) out->has_jumps |= in.op == Op::Jump || in.op == Op::JumpIfNot;
  out->s_out_regs = out->s_in_regs;
  return out;
}

}  // namespace hfx
