// Liveness: the instructions of a tape that its outputs and its effects need. The rule of
// what is live is written once, here, for every pass that drops dead code: the compiler's
// DCE and geometry_tape (live_code, dce.cpp) and IntervalEvaluator::prune's two paths
// (interval_prune.cpp).
//
// The rule:
//  * the outputs are live (the caller marks their registers before the pass);
//  * an instruction is live when it is an effect or writes a live register. Effects are
//    control flow, a loop check and an armed error check: an op that may raise (kOpErr)
//    whose guard is not kGuardNever and which the pass has not disarmed (a library Call's
//    errors go with its outputs). A disarmed check disappears; another disarmed op stays
//    for its value, with guard kGuardNever (so no longer reading its guard register);
//  * where owners decide (Hooks::kOwnersDecide: the compiler's DCE), a check with an owner
//    (Instr::c >= 0, an expansion's output) is no effect of its own: it is live when its
//    owner is. A pruned tape has had its DCE: every check left in it is the tape's effect;
//  * a live instruction makes the registers it reads live; a decided choice (a min, max or
//    select whose operand k wins over a box; only plain ops decide) makes only its chosen
//    operand live.
//
// How registers flow (LiveFlow) is the caller's: code with jumps and loops has no order
// to follow, so a register is live everywhere or nowhere (every write of a live register
// is live) and backward passes repeat until nothing new is live; straight-line code is
// one backward pass, in which a write ends a register's lifetime where registers are
// reused and ends nothing in single assignment.
//
// Usage: the hooks say what a pass decides and collect what it keeps.
//   struct Hooks {
//     static constexpr bool kOwnersDecide = false;     // see above
//     uint8_t choice(size_t pc) const;                 // 0: undecided; 1, 2, 3: a, b or c wins
//     bool disarmed(const Instr& in, size_t pc) const; // this error op cannot fire (asked
//                                                      // of disarmable ops only)
//     void keep(size_t pc);                            // pc is live (last first)
//     void keep_choice(size_t pc);                     // pc is a live decided choice
//   } hooks{...};
//   live[t.f_reg] = 1;                                 // one byte per register, 0 elsewhere
//   mark_live<LiveFlow::kSingleAssignment>(t, live, hooks);
// Afterwards live[] marks at most the outputs and the registers the live instructions read
// (with kJumps also those they write): what a caller that keeps live[] as zeroed scratch
// resets.
// Every function is inline: each pass gets its own loop, as fast as one written for it.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "hfx/opcodes.h"
#include "hfx/tape.h"
#include "operands.h"

namespace hfx {

enum class LiveFlow {
  kJumps,             // jumps and loops: a register is live everywhere or nowhere
  kStraightLine,      // no jumps, registers reused: a write ends a lifetime
  kSingleAssignment,  // no jumps, no register written twice
};

// Per op: its arity when it is plain (is_plain: reads a, b, c, writes dst, raises no
// error), which the passes handle without the general operand walk; else kNotPlain.
// Internal linkage (constexpr, not inline): a table of the shared library's own, which
// the loops address directly rather than through the GOT.
inline constexpr uint8_t kNotPlain = 0xff;
constexpr auto kPlainArity = [] {
  std::array<uint8_t, kOpCount> arity{};
  for (int i = 0; i < kOpCount; ++i)
    arity[i] = is_plain(kOpInfo[i].op) ? static_cast<uint8_t>(kOpInfo[i].arity) : kNotPlain;
  return arity;
}();

// An op whose error check a pass may disarm: one that may raise, other than a library Call
// (whose errors go with its outputs).
constexpr bool disarmable(Op op) { return (op_info(op).flags & kOpErr) && op != Op::Call; }

// The operand a decided choice (1, 2, 3) passes on.
inline int32_t chosen_operand(const Instr& in, uint8_t choice) {
  return choice == 1 ? in.a : choice == 2 ? in.b : in.c;
}

// One backward pass over t.code. Returns whether a register became live that was not
// (what LiveFlow::kJumps repeats on).
template <LiveFlow kFlow, class Hooks>
bool mark_live_pass(const Tape& t, uint8_t* live, Hooks& hooks) {
  constexpr bool kJumps = kFlow == LiveFlow::kJumps;
  constexpr bool kKill = kFlow == LiveFlow::kStraightLine;
  bool grew = false;
  auto mark = [&](int32_t r) {
    if constexpr (kJumps) {
      if (r < 0 || live[r]) return;
      grew = true;
    }
    live[r] = 1;
  };
  const Instr* code = t.code.data();
  for (size_t pc = t.code.size(); pc-- > 0;) {
    const Instr& in = code[pc];
    const uint8_t arity = kPlainArity[static_cast<int>(in.op)];
    if (arity != kNotPlain) {  // the common case, without the general operand walk
      if (!live[in.dst]) continue;
      if constexpr (kKill) live[in.dst] = 0;
      if (const uint8_t ch = hooks.choice(pc)) {
        mark(chosen_operand(in, ch));
        hooks.keep_choice(pc);
        continue;
      }
      hooks.keep(pc);
      if (arity >= 1) mark(in.a);
      if (arity >= 2) mark(in.b);
      if (arity >= 3) mark(in.c);
      continue;
    }
    const unsigned flags = op_info(in.op).flags;
    Instr op = in;
    bool effect = (flags & kOpControl) || in.op == Op::LoopCheck;
    if (!effect && disarmable(in.op)) {
      if (hooks.disarmed(in, pc)) {
        if (is_check(in.op)) continue;
        op.guard = kGuardNever;
      }
      if (Hooks::kOwnersDecide && is_check(in.op) && in.c >= 0)
        effect = live[in.c] != 0;
      else
        effect = op.guard != kGuardNever;
    }
    bool needed = effect;
    for_each_reg(t, op, [](int) {}, [&](int r) { if (r >= 0 && live[r]) needed = true; });
    if (!needed) continue;
    hooks.keep(pc);
    if constexpr (kKill) for_each_reg(t, op, [](int) {}, [&](int r) { if (r >= 0) live[r] = 0; });
    if constexpr (kJumps)
      for_each_reg(t, op, mark, mark);
    else
      for_each_reg(t, op, [&](int r) { if (r >= 0) live[r] = 1; }, [](int) {});
  }
  return grew;
}

// The pass, repeated until nothing new is live where jumps and loops carry registers
// backwards (hooks.keep then sees an instruction once per pass).
template <LiveFlow kFlow, class Hooks>
void mark_live(const Tape& t, uint8_t* live, Hooks& hooks) {
  if constexpr (kFlow == LiveFlow::kJumps) {
    while (mark_live_pass<kFlow>(t, live, hooks)) {
    }
  } else {
    mark_live_pass<kFlow>(t, live, hooks);
  }
}

}  // namespace hfx
