// Marshalling of a native library Call's operands (layout in compiler.cpp: per parameter,
// 'r' one register, 's' a string index, 'a' a count and the element registers, 'w' the
// same followed by the registers that receive the new values). Shared by the evaluators.
#pragma once
#include <vector>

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
  const lib::Function& fn = lib::functions()[in.a];
  int p = in.b, nargs = 0;
  size_t used = 0;
  for (const char* k = fn.params; *k && nargs < kMaxCallArgs; ++k, ++nargs) {
    ArgT& arg = args[nargs];
    arg = {};
    if (*k == 'r') {
      slot(t.extra[p++], arg.value, false);
    } else if (*k == 's') {
      arg.text = t.strings[t.extra[p++]].c_str();
    } else {
      int n = t.extra[p++];
      arg.data = scratch + used;
      arg.size = n;
      for (int i = 0; i < n; ++i) slot(t.extra[p++], scratch[used + i], *k == 'w');
      used += n;
      if (*k == 'w') p += n;
    }
  }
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
  int p = in.b;
  size_t used = 0;
  for (const char* k = lib::functions()[in.a].params; *k; ++k) {
    if (*k == 'r' || *k == 's') {
      ++p;
      continue;
    }
    int n = t.extra[p++];
    p += n;
    if (*k == 'w')
      for (int i = 0; i < n; ++i) store(t.extra[p++], scratch[used + i]);
    used += n;
  }
}

}  // namespace hfx
