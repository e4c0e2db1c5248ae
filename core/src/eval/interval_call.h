// Interval evaluation of a native library Call (interval.cpp's Op::Call).
#pragma once
#include "hfx/interval.h"
#include "hfx/tape.h"

namespace hfx {

// Writes the ranges of the call's result and 'w' outputs into R (the interval registers)
// from the ranges of its arguments; returns whether the call may raise an error somewhere
// in them. A function without an interval form gives all of the reals and may fail.
bool eval_interval_call(const Tape& t, const Instr& in, Interval* R);

}  // namespace hfx
