// Library calls expanded into tape ops, so that batch, interval and pruning passes see
// inside them (hfSphere becomes a handful of ops). A function without an expansion stays
// a native Call.
#pragma once
#include <string>
#include <vector>

#include "hfx/color_transform.h"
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
// `result` and returns true. Values must equal the native kernel's to the last bit. With
// `colour` (the colour space the model is authored in, not the language's sRGB) only the
// colour-space functions expand, over that space.
bool lower_call(Emitter& em, int fn, std::vector<LoweredArg>& args, int guard, int loc, int& result,
                const ColorTransform* colour = nullptr);

// True when a call of `fn` with these string arguments reads the colour space the model's RGB
// is authored in: hfA_RGBToLab and the other conversions, hfA_Mix / hfA_BlendUnion in Lab or
// OkLab (library/colour_spaces.h).
bool reads_color_space(int fn, const std::vector<std::string>& texts);

}  // namespace hfx
