// The registers an instruction reads and writes, in one place, for every pass that
// analyses or renames them (DCE, register allocation, pruning).
#pragma once
#include <cstdint>
#include <vector>

#include "hfx/call_operands.h"
#include "hfx/tape.h"

namespace hfx {

// Calls read(int32_t&) for each register the instruction reads (its guard included) and
// write(int32_t&) for each register it writes. The references may be modified to rename.
template <class Read, class Write>
void for_each_reg(Tape& t, Instr& in, Read read, Write write) {
  if (in.guard >= 0) read(in.guard);
  switch (in.op) {
    case Op::Call:
      for_each_call_param(t, in, [&](const CallParam<int32_t>& p) {
        if (p.kind == 's') return;
        for (int i = 0; i < p.n; ++i) read(p.regs[i]);
        if (p.outs)
          for (int i = 0; i < p.n; ++i) write(p.outs[i]);
      });
      write(in.dst);
      return;
    case Op::Load:
      read(in.a);
      for (int i = 0; i < in.c; ++i) read(t.extra[in.b + i]);
      write(in.dst);
      return;
    case Op::Assert:  // c: the register whose liveness keeps the check (-1: none)
    case Op::AssertNotNaN:
    case Op::AssertFinite:
      read(in.a);
      if (in.c >= 0) read(in.c);
      return;
    case Op::JumpIfNot: read(in.a); return;
    case Op::Jump: return;
    case Op::LoopCheck: return;  // the evaluator counts the point's trips itself
    HFX_VALUE_OP_CASES {
      int arity = op_info(in.op).arity;
      if (arity >= 1) read(in.a);
      if (arity >= 2) read(in.b);
      if (arity >= 3) read(in.c);
      write(in.dst);
    }
  }
}

// Read-only form for analyses.
template <class Read, class Write>
void for_each_reg(const Tape& t, const Instr& in, Read read, Write write) {
  Tape& mt = const_cast<Tape&>(t);
  Instr copy = in;
  for_each_reg(mt, copy, [&](int32_t& r) { read(static_cast<int>(r)); }, [&](int32_t& r) { write(static_cast<int>(r)); });
}

// Liveness for dead-code passes (the compiler's DCE, geometry_tape): liveness.h's rule over
// code with jumps and loops, owners deciding their checks. 1 per live instruction.
std::vector<uint8_t> live_code(const Tape& t, const std::vector<int>& outputs);

// The live instructions in order, jump targets moved with them.
std::vector<Instr> compact_code(const Tape& t, const std::vector<uint8_t>& live);

}  // namespace hfx
