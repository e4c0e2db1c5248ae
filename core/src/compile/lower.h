// Library calls expanded into tape ops, so that batch, interval and pruning passes see
// inside them (hfSphere becomes a handful of ops). A function without an expansion stays
// a native Call.
#pragma once
#include <string>
#include <vector>

#include "ir/emitter.h"

namespace hfx {

// One argument of the call, in HyperFun order.
struct LoweredArg {
  int value = -1;             // 'r': its register
  std::vector<int> elements;  // 'a' / 'w': registers of the array's elements; for 'w' the
                              // expansion replaces them with the registers of the new values
  std::string text;           // 's'
};

// If library function `fn` (index into lib::functions()) has an expansion, emits it with
// `em` (runtime errors raised under `guard`, reported at `loc`), stores F's register in
// `result` and returns true. Values must equal the native kernel's to the last bit.
bool lower_call(Emitter& em, int fn, std::vector<LoweredArg>& args, int guard, int loc, int& result);

}  // namespace hfx
