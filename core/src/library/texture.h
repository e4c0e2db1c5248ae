// Internal: the hypervolume texturing library hfA_* (texture_*.cpp) and its table fragment
// (texture_table.cpp), merged into lib::functions() by library_table.cpp.
// Each kernel takes the HyperFun arguments in call order (args[0] = first argument).
#pragma once
#include <cmath>
#include <span>

#include "hfx/library.h"

namespace hfx::lib {

// The hfA_* entries, in the format of lib::functions().
std::span<const Function> texture_functions();

namespace tex {

// ---- attribute blending and interpolation (texture_blend.cpp)

// ---- patterns (texture_pattern.cpp)
double circles(Arg* a, Status& s);            // hfA_Circles(x, out, colors, thresholds)
double crackles(Arg* a, Status& s);           // hfA_Crackles(x, out, freq, colors, thresholds)

// ---- noise (texture_noise.cpp)
double noise_p(Arg* a, Status& s);            // hfA_NoiseP(x), in [0, 1]
double turbulence(Arg* a, Status& s);         // hfA_Turbulence(x, freq)

// Ken Perlin's "Improved Noise" (2002) with his reference permutation: in about [-1, 1],
// 0 at every integer lattice point; 0 for non-finite input.
double perlin(double x, double y, double z);
// (1 + perlin) / 2 clamped to [0, 1]: the value of hfA_NoiseP.
double perlin01(double x, double y, double z);
// Perlin's reference permutation of 0..255 (exposed for the tests).
std::span<const unsigned char, 256> perlin_permutation();

// ---- colour (texture_color.cpp)
double set_attributes(Arg* a, Status& s);     // hfA_SetAttributes(f, s, s1)
double rgb_to_hsv(Arg* a, Status& s);         // hfA_RGBToHSV(rgb, hsv)
double hsv_to_rgb(Arg* a, Status& s);         // hfA_HSVToRGB(hsv, rgb)
double rgb_to_hls(Arg* a, Status& s);         // hfA_RGBToHLS(rgb, hls)
double hls_to_rgb(Arg* a, Status& s);         // hfA_HLSToRGB(hls, rgb)

// ---- blending in a colour space (colour_spaces.h; texture_colorspace.cpp)
// The weight of c2 in hfA_BlendUnion's colour (docs/texturing.md).
double blend_union_weight(double f1, double f2);

// ---- scalar helpers (texture_math.cpp)

// ---- the batched forms of the kernels above (lanes.h, lanes_table.cpp)
void union_attr_lanes(const LaneCall& c);
void circles_lanes(const LaneCall& c);
void crackles_lanes(const LaneCall& c);
void noise_p_lanes(const LaneCall& c);
void turbulence_lanes(const LaneCall& c);
void set_attributes_lanes(const LaneCall& c);
void rgb_to_hsv_lanes(const LaneCall& c);
void hsv_to_rgb_lanes(const LaneCall& c);
void rgb_to_hls_lanes(const LaneCall& c);
void hls_to_rgb_lanes(const LaneCall& c);

// Shared helpers.
inline int min_size(const Arg& a, const Arg& b) { return a.size < b.size ? a.size : b.size; }
inline int min_size(const Arg& a, const Arg& b, const Arg& c) {
  const int ab = min_size(a, b);
  return ab < c.size ? ab : c.size;
}
inline bool has(const Arg& a, int n) { return a.data != nullptr && a.size >= n; }
// std::fmin / std::fmax with their unspecified case fixed: C lets fmin(+0, -0) be either, and
// gcc swaps the operands of these "commutative" calls at will, so the sign of a zero result
// changed with the compiler's register allocation. Here equal operands give b and a NaN
// operand gives the other one (glibc's rules); the compiler's expansions mirror these.
inline double fmin_ab(double a, double b) { return (a < b || std::isnan(b)) ? a : b; }
inline double fmax_ab(double a, double b) { return (a > b || std::isnan(b)) ? a : b; }
// Copies src into dst, as many elements as both hold.
inline void copy_into(Arg& dst, const Arg& src) {
  if (!dst.data || !src.data) return;
  const int n = min_size(dst, src);
  for (int i = 0; i < n; ++i) dst.data[i] = src.data[i];
}
// The i with e[i] <= t < e[i+1] (the first such), or -1 when there is none: t below the
// first entry, from the last one on, or NaN. The lookup tables then use the last row (the
// original's rule: the corpus shows t < e[0] taking the last colour, not the first).
inline int find_interval(const Arg& e, double t) {
  for (int i = 0; i + 1 < e.size; ++i)
    if (e.data[i] <= t && t < e.data[i + 1]) return i;
  return -1;
}
// t^2 (3 - 2t) of t clamped to [0, 1].
inline double smooth01(double t) {
  if (!(t > 0)) return 0;
  if (t >= 1) return 1;
  return t * t * (3 - 2 * t);
}

}  // namespace tex
}  // namespace hfx::lib
