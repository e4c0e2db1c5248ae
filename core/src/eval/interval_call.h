// Interval evaluation of a native library Call (interval.cpp's Op::Call).
#pragma once
#include <cstdint>

#include "hfx/interval.h"
#include "hfx/tape.h"

namespace hfx {

// Writes the ranges of the call's result and 'w' outputs into R (the interval registers)
// and whether they may be NaN into nan[] (IntervalEvaluator's flags) from those of its
// arguments; returns whether the call may raise an error somewhere in them. A function
// without an interval form, or an argument that may be NaN, gives anything (NaN too) and
// may fail.
bool eval_interval_call(const Tape& t, const Instr& in, Interval* R, uint8_t* nan);

}  // namespace hfx
