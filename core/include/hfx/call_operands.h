// The one decoder of a library Call's operands (a public part of the tape, beside hfx/tape.h
// and hfx/opcodes.h: the SDL writer reads them too). The compiler lays them out in Tape::extra
// from Instr::b, one entry per parameter of the function (lib::Function::params):
//   'r'  one register            's'  one string index (Tape::strings)
//   'a'  a count n, then the n element registers
//   'w'  the same, then the n registers that receive the kernel's new values
// Every pass that reads a Call (evaluators, liveness, renaming, the SDL writer, the
// compiler's own folding and lowering) walks them with for_each_call_param.
//
//   for_each_call_param(t, in, [&](const CallParam<const int32_t>& p) {
//     if (p.kind == 'r') use(p.regs[0]);
//   });
#pragma once
#include <cstdint>

#include "hfx/library.h"
#include "hfx/tape.h"

namespace hfx {

// One parameter's operands; Int is int32_t (to rename registers in place) or const int32_t.
template <class Int>
struct CallParam {
  char kind;  // 'r', 's', 'a' or 'w'
  int index;  // the parameter's position
  Int* regs;  // 'r': the register; 's': the string index; 'a', 'w': the n element registers
  int n;      // the element count ('r', 's': 1)
  Int* outs;  // 'w': the n output registers; otherwise nullptr
};

// Calls visit(const CallParam<Int>&) for each parameter in `params`, the operands starting
// at `operands`. Returns the number of operands read.
template <class Int, class Visit>
int for_each_call_param(const char* params, Int* operands, Visit&& visit) {
  Int* p = operands;
  int index = 0;
  for (const char* k = params; *k; ++k, ++index) {
    if (*k == 'r' || *k == 's') {
      visit(CallParam<Int>{*k, index, p, 1, nullptr});
      ++p;
      continue;
    }
    const int n = static_cast<int>(*p++);
    visit(CallParam<Int>{*k, index, p, n, *k == 'w' ? p + n : nullptr});
    p += *k == 'w' ? 2 * n : n;
  }
  return static_cast<int>(p - operands);
}

inline const char* call_params(const Instr& in) { return lib::functions()[in.a].params; }

template <class Visit>
void for_each_call_param(const Tape& t, const Instr& in, Visit&& visit) {
  for_each_call_param(call_params(in), t.extra.data() + in.b, visit);
}

template <class Visit>
void for_each_call_param(Tape& t, const Instr& in, Visit&& visit) {
  for_each_call_param(call_params(in), t.extra.data() + in.b, visit);
}

}  // namespace hfx
