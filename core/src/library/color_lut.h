// The 1-D LUT tables of colour transforms (color_transform.cpp), shared by the compiler and
// the kernel hfA_ColorLut1D.
#pragma once
#include <cstring>
#include <vector>

#include "hfx/color_transform.h"
#include "hfx/library.h"

namespace hfx {

// Linear interpolation in `lut` (at least 2 entries) over [0, 1]; v is clamped, NaN reads 0.
// A half-domain table (65536 entries, one per half float bit pattern) interpolates between
// the two half floats around v (the one nearer zero and the next away from it), as OCIO's
// CPU path does; beyond the largest half (65504) it reads that one's entry, NaN reads +0's.
double color_lut_lookup(const std::vector<double>& lut, double v, bool half_domain = false);

// A registered table.
struct ColorLut {
  std::vector<double> table;
  bool half_domain = false;
  double lo = 0, hi = 0;  // the smallest and largest entries a lookup can read
};

namespace lib {

// The number of `table` in the process-wide registry (equal tables share one); -1 when full.
int register_color_lut(const std::vector<double>& table, bool half_domain = false);
// The table a key "lut#N" names, or nullptr.
const ColorLut* color_lut(const char* key);

namespace tex {

double color_lut_1d(Arg* a, Status& s);
void color_lut_1d_lanes(const LaneCall& c);

// True when `t` is the language's own sRGB, whose native kernels then give the values.
bool is_builtin_srgb(const ColorTransform& t);

}  // namespace tex
}  // namespace lib
}  // namespace hfx
