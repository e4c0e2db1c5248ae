// Internal: the hypervolume texturing table (hfA_*), one row per function: HyperFun name,
// parameter kinds (a constant below: one char each, 'r' real, 'a' array, 'w' array it
// modifies, 's' string), signature for messages, one-line summary, the definition, the
// interval form (interval_texture.cpp; nullptr: none) and the batched kernel (lanes.h):
//   GENERIC(..., def, interval, lanes)   written once over the value type (texture_math.h,
//                                        texture_colours.h, texture_tables.h): the native
//                                        kernel and the compiler's expansion (compile/lower.cpp);
//                                        lanes by_point: the kernel run lane by lane
//   COLOUR(..., def, interval, choices)  written once over the value type and the colour space
//                                        (colour_spaces.h): the native kernel for the
//                                        language's sRGB, the expansion for the colour space
//                                        a model is authored in (compile/lower.cpp; none in
//                                        sRGB); lanes by point; choices as NATIVE's
//   NATIVE(..., kernel, interval, lanes, choices)  a native kernel of texture.h only; choices:
//                                        the values its 's' parameter accepts (nullptr: any)
// lib::functions() appends these rows to the FRep ones (library_table.cpp). Names, argument
// order and semantics follow the original's registration table where it has the function;
// hfA_Gradient, hfA_Wall, hfA_RGBToHLS and hfA_HLSToRGB are specified from the paper
// (docs/texturing.md).
#pragma once

namespace hfx::lib::texture_params {
// Parameter strings with linkage, so that the texturing guard (a template) can see them.
inline constexpr char kUnion[] = "rrwaar";
inline constexpr char kR1[] = "r";
inline constexpr char kR2[] = "rr";
inline constexpr char kR3[] = "rrr";
inline constexpr char kR4[] = "rrrr";
inline constexpr char kR5[] = "rrrrr";
inline constexpr char kR6[] = "rrrrrr";
inline constexpr char kA[] = "a";
inline constexpr char kAR[] = "ar";
inline constexpr char kARR[] = "arr";
inline constexpr char kAW[] = "aw";
inline constexpr char kPattern[] = "aaawaa";  // CheckerBoard, Wall
inline constexpr char kCircles[] = "awaa";
inline constexpr char kCrackles[] = "awraa";
inline constexpr char kTable[] = "rwaa";
inline constexpr char kLerp[] = "waarrr";
inline constexpr char kSpline[] = "warrr";
inline constexpr char kSetColor[] = "rwrrr";
inline constexpr char kSetAttr[] = "rwa";
inline constexpr char kMix[] = "waars";
inline constexpr char kBlendUnion[] = "rrwaarrrs";
inline constexpr char kRS[] = "rs";

// The index of the 'w' parameter (every texturing function has at most one), -1: none.
constexpr int out_index(const char* params) {
  for (int i = 0; params[i]; ++i)
    if (params[i] == 'w') return i;
  return -1;
}
}  // namespace hfx::lib::texture_params

// clang-format off
#define HFX_TEXTURE_FUNCTIONS(GENERIC, COLOUR, NATIVE) \
  /* --- operations on attribute arrays */ \
  GENERIC("hfA_Union", kUnion, "hfA_Union(f1, f2, out[], c1[], c2[], mode)", "returns f1 | f2; out = c1 or c2 where one object holds the point, else by mode: 0 c1, 1 c2, 2 c1+c2, 3 min, 4 max, 5 c1-c2", union_attr, texture_forms::union_attr, tex::union_attr_lanes) \
  GENERIC("hfA_Lerp", kLerp, "hfA_Lerp(out[], c1[], c2[], f, fmin, fmax)", "out = linear mix of c1 and c2 by t = (f-fmin)/(fmax-fmin) (c1 below 0, c2 above 1); returns t", interpolate<false>, nullptr, by_point) \
  GENERIC("hfA_Cerp", kLerp, "hfA_Cerp(out[], c1[], c2[], f, fmin, fmax)", "as hfA_Lerp with the smoothstep weight t^2(3-2t); returns t", interpolate<true>, nullptr, by_point) \
  GENERIC("hfA_Spline", kSpline, "hfA_Spline(out[], knots[], v, vmin, vmax)", "Catmull-Rom spline through knot rows of size(out) (at least 4) over [vmin, vmax]", spline, texture_forms::spline, by_point) \
  GENERIC("hfA_LookUpTable", kTable, "hfA_LookUpTable(t, out[], colors[], entries[])", "out = colour row i for entries[i] <= t < entries[i+1]", look_up_table, texture_forms::look_up<false>, by_point) \
  GENERIC("hfA_SmoothLookUpTable", kTable, "hfA_SmoothLookUpTable(t, out[], colors[], entries[])", "out = linear mix of colour rows i, i+1 for entries[i] <= t < entries[i+1]", smooth_look_up_table, texture_forms::look_up<true>, by_point) \
  GENERIC("hfA_SetColor", kSetColor, "hfA_SetColor(f, s[], r, g, b)", "where f >= 0: s[1..3] = r, g, b", set_color, nullptr, by_point) \
  NATIVE("hfA_SetAttributes", kSetAttr, "hfA_SetAttributes(f, s[], s1[])", "where f >= 0: s = s1", set_attributes, texture_forms::set_attributes, tex::set_attributes_lanes, nullptr) \
  /* --- attribute values */ \
  GENERIC("hfA_Gradient", kR5, "hfA_Gradient(v, c1, c2, vmin, vmax)", "c1 at vmin to c2 at vmax, linear, clamped outside", gradient, texture_forms::gradient, by_point) \
  GENERIC("hfA_Wave", kR4, "hfA_Wave(v, c1, c2, freq)", "(1 + sin(freq v))/2 mapped onto [min(c1,c2), max(c1,c2)]", wave, texture_forms::wave, by_point) \
  GENERIC("hfA_NoiseG", kARR, "hfA_NoiseG(x[3], freq, phase)", "Gardner's solid noise scaled to [0, 1]", noise_g_scaled, texture_forms::noise_g, by_point) \
  NATIVE("hfA_NoiseP", kA, "hfA_NoiseP(x[3])", "Perlin's improved noise scaled to [0, 1] (fixed reference permutation)", noise_p, texture_forms::noise_p, tex::noise_p_lanes, nullptr) \
  NATIVE("hfA_Turbulence", kAR, "hfA_Turbulence(x[3], freq)", "sum of |2 NoiseP(f x) - 1|/f over f = freq, freq/2, ... >= 1", turbulence, texture_forms::turbulence, tex::turbulence_lanes, nullptr) \
  /* --- patterns */ \
  GENERIC("hfA_CheckerBoard", kPattern, "hfA_CheckerBoard(x[3], blk[3], gap[3], out[], cBlock[], cGap[])", "3-D grid of blocks blk with gaps gap: out = cBlock in a block, cGap in a gap", checker_board, texture_forms::checker_board, by_point) \
  GENERIC("hfA_Wall", kPattern, "hfA_Wall(x[3], bricks[3|4], space[3], out[], cBrick[], cSpace[])", "brick wall (stagger bricks[4], default 1/2): out = cBrick in a brick (returns 1), cSpace in the mortar (returns 0)", wall, texture_forms::wall, by_point) \
  NATIVE("hfA_Circles", kCircles, "hfA_Circles(x[3], out[], colors[], thresholds[])", "concentric shells: colour row chosen by frac(|x|) against the thresholds", circles, texture_forms::circles, tex::circles_lanes, nullptr) \
  NATIVE("hfA_Crackles", kCrackles, "hfA_Crackles(x[3], out[], freq, colors[], thresholds[])", "noise bands: colour row chosen by frac of a 3-octave Perlin sum against the thresholds", crackles, texture_forms::crackles, tex::crackles_lanes, nullptr) \
  /* --- colour models (hue in degrees) */ \
  NATIVE("hfA_RGBToHSV", kAW, "hfA_RGBToHSV(rgb[3], hsv[3])", "RGB to HSV, h in degrees", rgb_to_hsv, texture_forms::rgb_to_hsv, tex::rgb_to_hsv_lanes, nullptr) \
  NATIVE("hfA_HSVToRGB", kAW, "hfA_HSVToRGB(hsv[3], rgb[3])", "HSV (h in degrees) to RGB", hsv_to_rgb, texture_forms::hsv_to_rgb, tex::hsv_to_rgb_lanes, nullptr) \
  NATIVE("hfA_RGBToHLS", kAW, "hfA_RGBToHLS(rgb[3], hls[3])", "RGB to HLS (h in degrees, l, s)", rgb_to_hls, texture_forms::rgb_to_hls, tex::rgb_to_hls_lanes, nullptr) \
  NATIVE("hfA_HLSToRGB", kAW, "hfA_HLSToRGB(hls[3], rgb[3])", "HLS (h in degrees, l, s) to RGB", hls_to_rgb, texture_forms::hls_to_rgb, tex::hls_to_rgb_lanes, nullptr) \
  /* --- perceptual colour spaces (rgb sRGB-encoded; Lab D65, L in 0..100) and blending in a space */ \
  COLOUR("hfA_RGBToLab", kAW, "hfA_RGBToLab(rgb[3], lab[3])", "sRGB to CIELab (D65 white, L in 0..100)", rgb_to_lab, texture_forms::convert, nullptr) \
  COLOUR("hfA_LabToRGB", kAW, "hfA_LabToRGB(lab[3], rgb[3])", "CIELab (D65 white, L in 0..100) to sRGB", lab_to_rgb, texture_forms::convert, nullptr) \
  COLOUR("hfA_RGBToOkLab", kAW, "hfA_RGBToOkLab(rgb[3], lab[3])", "sRGB to Oklab (L in 0..1)", rgb_to_oklab, texture_forms::convert, nullptr) \
  COLOUR("hfA_OkLabToRGB", kAW, "hfA_OkLabToRGB(lab[3], rgb[3])", "Oklab (L in 0..1) to sRGB", oklab_to_rgb, texture_forms::convert, nullptr) \
  COLOUR("hfA_Mix", kMix, "hfA_Mix(out[], c1[], c2[], t, \"RGB\"|\"HLS\"|\"Lab\"|\"OkLab\")", "out = c1 mixed with c2 by t in [0, 1] in the named colour space; returns the clamped t", mix, texture_forms::mix, gen::kColourSpaceNames) \
  COLOUR("hfA_BlendUnion", kBlendUnion, "hfA_BlendUnion(f1, f2, out[], c1[], c2[], a0, a1, a2, \"RGB\"|\"HLS\"|\"Lab\"|\"OkLab\")", "returns hfBlendUni(f1, f2, a0, a1, a2); out = c1 mixed with c2 by the relative influence of f1 and f2 in the named colour space", blend_union, texture_forms::blend_union, gen::kColourSpaceNames) \
  /* the LUT step of a model's colour transform (docs/color.md); the compiler emits it, models do not call it */ \
  NATIVE("hfA_ColorLut1D", kRS, "hfA_ColorLut1D(v, table)", "internal: linear interpolation in a 1-D LUT of a colour transform", color_lut_1d, texture_forms::color_lut_1d, tex::color_lut_1d_lanes, nullptr) \
  /* --- scalar helpers */ \
  GENERIC("hfA_Clamp", kR3, "hfA_Clamp(f, a, b)", "min(max(f, a), b)", clamp, texture_forms::clamp, by_point) \
  GENERIC("hfA_Step", kR2, "hfA_Step(f, a)", "0 for f < a, else 1", step, nullptr, by_point) \
  GENERIC("hfA_Pulse", kR3, "hfA_Pulse(f, hi, lo)", "1 for lo <= f <= hi, else 0", pulse, nullptr, by_point) \
  GENERIC("hfA_SmoothStep", kR6, "hfA_SmoothStep(s, smin, smax, f, fmin, fmax)", "smoothstep of f on [fmin, fmax] (the first three are ignored)", smooth_step, nullptr, by_point) \
  GENERIC("hfA_Modulo", kR2, "hfA_Modulo(a, b)", "a - trunc(a/b) b, plus b if negative", modulo, nullptr, by_point) \
  GENERIC("hfA_Floor", kR1, "hfA_Floor(a)", "truncation toward zero (as the original's (int) cast)", floor_trunc, nullptr, by_point)
// clang-format on
