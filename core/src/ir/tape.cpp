#include "hfx/tape.h"

#include <cstdio>

#include "hfx/library.h"

namespace hfx {

Tape Tape::without_code() const {
  // Field by field: the tape is shared between threads, so nothing may be moved out of it.
  Tape t;
  t.source_name = source_name;
  t.object_name = object_name;
  t.x_dim = x_dim;
  t.s_dim = s_dim;
  t.num_regs = num_regs;
  t.constant_pool = constant_pool;
  t.x_regs = x_regs;
  t.s_in_regs = s_in_regs;
  t.f_reg = f_reg;
  t.s_out_regs = s_out_regs;
  t.extra = extra;
  t.locs = locs;
  t.strings = strings;
  t.loop_limit = loop_limit;
  t.family = family;
  t.single_assignment = single_assignment;
  t.has_jumps = has_jumps;
  return t;
}

std::string disassemble(const Tape& t) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "; %s: %zu instructions, %d registers, %zu constants\n", t.object_name.c_str(),
                t.code.size(), t.num_regs, t.constants().size());
  out += buf;
  for (size_t i = 0; i < t.constants().size(); ++i) {
    std::snprintf(buf, sizeof buf, "  r%zu = %.17g\n", i, t.constants()[i]);
    out += buf;
  }
  for (int i = 0; i < t.x_dim; ++i) out += "  r" + std::to_string(t.x_regs[i]) + " = x[" + std::to_string(i + 1) + "]\n";
  for (int i = 0; i < t.s_dim; ++i) out += "  r" + std::to_string(t.s_in_regs[i]) + " = s_in[" + std::to_string(i + 1) + "]\n";
  for (size_t pc = 0; pc < t.code.size(); ++pc) {
    const Instr& in = t.code[pc];
    const OpInfo& info = op_info(in.op);
    std::string line = std::to_string(pc) + ": ";
    switch (in.op) {
      case Op::Call: line += "r" + std::to_string(in.dst) + " = call " + lib::functions()[in.a].name + " (" + std::to_string(in.c) + " operands)"; break;
      case Op::Load: line += "r" + std::to_string(in.dst) + " = load [" + std::to_string(in.c) + "] r" + std::to_string(in.a); break;
      case Op::Assert:
      case Op::AssertNotNaN:
      case Op::AssertFinite:
        line += std::string(info.name) + " r" + std::to_string(in.a) + " \"" + t.strings[in.b] + "\"";
        if (in.c >= 0) line += " for r" + std::to_string(in.c);
        break;
      case Op::JumpIfNot: line += "jump_if_not r" + std::to_string(in.a) + " -> " + std::to_string(in.b); break;
      case Op::Jump: line += "jump -> " + std::to_string(in.b); break;
      case Op::LoopCheck: line += "loop_check"; break;
      HFX_VALUE_OP_CASES
        line += "r" + std::to_string(in.dst) + " = " + info.name;
        if (info.arity >= 1) line += " r" + std::to_string(in.a);
        if (info.arity >= 2) line += " r" + std::to_string(in.b);
        if (info.arity >= 3) line += " r" + std::to_string(in.c);
    }
    if (in.guard >= 0) line += "  if r" + std::to_string(in.guard);
    if (in.loc >= 0 && in.loc < static_cast<int>(t.locs.size()))
      line += "  @" + std::to_string(t.locs[in.loc].line) + ":" + std::to_string(t.locs[in.loc].col);
    out += "  " + line + "\n";
  }
  out += "  F = r" + std::to_string(t.f_reg) + "\n";
  for (int i = 0; i < t.s_dim; ++i) out += "  s[" + std::to_string(i + 1) + "] = r" + std::to_string(t.s_out_regs[i]) + "\n";
  return out;
}

std::string runtime_error_text(const Tape& tape, const std::string& message, SourceLoc loc) {
  std::string s = message.empty() ? "runtime error" : message;
  if (loc.line > 0) {
    // Appends one piece at a time (GCC 12 gives a false -Wrestrict on "lit" + string).
    s += " at ";
    s += tape.source_name;
    s += ':';
    s += std::to_string(loc.line);
    if (loc.col > 0) {
      s += ':';
      s += std::to_string(loc.col);
    }
  }
  return s;
}

}  // namespace hfx
