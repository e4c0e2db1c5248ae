// Marshalling of a native library Call's operands (decoded by call_operands.h) into the
// kernel's arguments and back. Shared by the evaluators.
#pragma once
#include <vector>

#include "hfx/call_operands.h"
#include "hfx/library.h"
#include "hfx/tape.h"

namespace hfx {

inline constexpr int kMaxCallArgs = 16;

// Lays out args[] for `in`: 's' texts, array pointers into `scratch` (large enough: in.c
// elements) and sizes; calls slot(reg, place, written) for every 'r' value and array
// element, `place` being where its value goes (written: an element of a 'w' array, which
// the kernel overwrites). Returns the argument count.
// ArgT is lib::Arg (Elem double) or lib::IntervalArg (Elem Interval).
template <class ArgT, class Elem, class Slot>
int layout_call_args(const Tape& t, const Instr& in, Elem* scratch, ArgT* args, Slot slot) {
  int nargs = 0;
  size_t used = 0;
  for_each_call_param(t, in, [&](const CallParam<const int32_t>& p) {
    if (p.index >= kMaxCallArgs) return;
    ArgT& arg = args[p.index];
    arg = {};
    ++nargs;
    if (p.kind == 'r') {
      slot(p.regs[0], arg.value, false);
    } else if (p.kind == 's') {
      arg.text = t.strings[p.regs[0]].c_str();
    } else {
      arg.data = scratch + used;
      arg.size = p.n;
      for (int i = 0; i < p.n; ++i) slot(p.regs[i], scratch[used + i], p.outs != nullptr);
      used += p.n;
    }
  });
  return nargs;
}

// Fills args[] for `in`, reading register values with value(reg) and copying array
// elements into `scratch` (large enough: in.c elements). Returns the argument count.
template <class ArgT, class Elem, class Value>
int gather_call_args(const Tape& t, const Instr& in, Value value, Elem* scratch, ArgT* args) {
  return layout_call_args(t, in, scratch, args, [&](int reg, Elem& place, bool) { place = value(reg); });
}

// Hands the modified arrays ('w') back: store(reg, value) for each output register.
template <class Elem, class Store>
void scatter_call_outputs(const Tape& t, const Instr& in, const Elem* scratch, Store store) {
  size_t used = 0;
  for_each_call_param(t, in, [&](const CallParam<const int32_t>& p) {
    if (p.kind == 'r' || p.kind == 's') return;
    if (p.outs)
      for (int i = 0; i < p.n; ++i) store(p.outs[i], scratch[used + i]);
    used += p.n;
  });
}

}  // namespace hfx
