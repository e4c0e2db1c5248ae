// Internal: the colour-space functions written once over the value type (generic.h):
// hfA_RGBToLab, LabToRGB, RGBToOkLab, OkLabToRGB, Mix and BlendUnion, and the steps of a
// colour transform (hfx/color_transform.h). What a model's RGB numbers mean is a ColourSpace,
// which a definition gets from colour_space(c): natively the language's sRGB (the native
// kernels, texture_table.h's COLOUR rows), symbolically the transform of the colour space the
// model is authored in (the compiler's expansion, compile/lower_generic.h). Plain math, no
// OpenColorIO: the sRGB numbers agree with colorspaces/hfx.ocio to float precision.
//
// Beyond generic.h's vocabulary the definitions use c.text(i) (the 's' argument i),
// colour_space(c), mix_hls(c, p, q, w) (HLS mixing: natively texture_colorspace.cpp's, never
// expanded) and the free functions log, cube_root, constant_like and lut_step.
#pragma once
#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <string>
#include <strings.h>
#include <vector>

#include "color_lut.h"
#include "frep_blends.h"
#include "texture_math.h"

namespace hfx::lib::gen {

template <class V>
using Rgb = std::array<V, 3>;

// ---- the constants: linear Rec.709 / sRGB <-> XYZ (D65) from the primaries and white xy (as
// in hfx.ocio), Oklab's matrices (Ottosson 2020, from linear sRGB) and their exact inverses.
struct Mat3 {
  double m[3][3];
};

constexpr Mat3 mat3(const double a[3][3]) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = a[i][j];
  return r;
}

// The exact inverse (as OCIO inverts a matrix for the reverse direction): round trips then
// hold to rounding, which the published 10-digit inverses of Oklab would not (1e-6).
constexpr Mat3 inverse(const double a[3][3]) {
  const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1], c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2],
               c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
  const double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
  Mat3 r{};
  r.m[0][0] = c00 / det;
  r.m[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
  r.m[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
  r.m[1][0] = c01 / det;
  r.m[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
  r.m[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
  r.m[2][0] = c02 / det;
  r.m[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
  r.m[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
  return r;
}

constexpr Mat3 product(const double a[3][3], const double b[3][3]) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}

inline constexpr double kSrgbToXyz[3][3] = {{0.412390799266, 0.357584339384, 0.180480788402},
                                     {0.212639005872, 0.715168678768, 0.072192315361},
                                     {0.019330818716, 0.119194779795, 0.950532152250}};
inline constexpr Mat3 kSrgbFromXyz = inverse(kSrgbToXyz);
// The white: each row sum of kSrgbToXyz (so that RGB white is exactly L = 100, a = b = 0).
inline constexpr double kSrgbWhite[3] = {kSrgbToXyz[0][0] + kSrgbToXyz[0][1] + kSrgbToXyz[0][2], 1.0,
                                  kSrgbToXyz[2][0] + kSrgbToXyz[2][1] + kSrgbToXyz[2][2]};
// sRGB's transfer: OCIO's ExponentWithLinear(gamma 2.4, offset 0.055), the continuous form of
// IEC 61966-2-1 (break at 0.055/1.4 = 0.0392857 instead of the rounded 0.04045).
inline constexpr double kSrgbGamma = 2.4, kSrgbOffset = 0.055;

inline constexpr double kOkM1[3][3] = {{0.4122214708, 0.5363325363, 0.0514459929},
                                {0.2119034982, 0.6806995451, 0.1073969566},
                                {0.0883024619, 0.2817188376, 0.6299787005}};
inline constexpr double kOkM2[3][3] = {{0.2104542553, 0.7936177850, -0.0040720468},
                                {1.9779984951, -2.4285922050, 0.4505937099},
                                {0.0259040371, 0.7827717662, -0.8086757660}};
inline constexpr Mat3 kOkM1Inv = inverse(kOkM1);
inline constexpr Mat3 kOkM2Inv = inverse(kOkM2);

// ---- linear algebra

// row . v + offset, leaving out zero coefficients, unit factors and a zero offset (a config's
// matrices hold many: the tape gets fewer ops; the sum differs from the full one only in the
// sign of a zero result and where a left-out 0 would multiply an infinity).
template <class V>
V row_dot(const double* row, const Rgb<V>& v, double offset) {
  V r{};
  bool any = false;
  for (int j = 0; j < 3; ++j) {
    if (row[j] == 0) continue;
    const V term = row[j] == 1 ? v[j] : row[j] * v[j];
    r = any ? r + term : term;
    any = true;
  }
  if (!any) r = constant_like(v[0], 0.0);
  return offset == 0 ? r : r + offset;
}

// m v + offset (offset nullptr: none).
template <class V>
Rgb<V> matrix(const double* m, const Rgb<V>& v, const double* offset) {
  static constexpr double kZero[3] = {0, 0, 0};
  if (!offset) offset = kZero;
  return {row_dot(m, v, offset[0]), row_dot(m + 3, v, offset[1]), row_dot(m + 6, v, offset[2])};
}
// m v; m nullptr: v.
template <class V>
Rgb<V> matrix(const double (*m)[3], const Rgb<V>& v) {
  return m ? matrix(&m[0][0], v, nullptr) : v;
}

// sign(v) f(|v|)
template <class V, class F>
V mirrored(V v, F f) {
  const V p = f(abs(v));
  return select(v < 0, -p, p);
}

// ---- the steps of a colour transform, per channel, with OCIO's CPU semantics

// ExponentWithLinear(g, a): ((v + a) / (1 + a))^g above the break a / (g - 1), a line through
// 0 below it; encode is its exact inverse.
struct LinearToe {
  double g, a, brk, lin_brk, slope, one_a, inv_g;  // one_a = 1 + a, inv_g = 1 / g
};
inline LinearToe linear_toe(double g, double a) {
  const double brk = a / (g - 1), lin_brk = std::pow((brk + a) / (1 + a), g);
  return {g, a, brk, lin_brk, brk / lin_brk, 1 + a, 1 / g};
}
inline const LinearToe kSrgbToe = linear_toe(kSrgbGamma, kSrgbOffset);
template <class V>
V toe_decode(V v, const LinearToe& t) {
  return pick(v < t.brk, [&] { return v / t.slope; }, [&] { return pow((v + t.a) / t.one_a, t.g); });
}
template <class V>
V toe_encode(V l, const LinearToe& t) {
  return pick(l < t.lin_brk, [&] { return l * t.slope; }, [&] { return t.one_a * pow(l, t.inv_g) - t.a; });
}

using ColorKind = ColorStep::Kind;
using ColorNegative = ColorStep::Negative;

template <class V>
V exponent_step(const ColorStep& s, int c, V v) {
  const double g = s.gamma[c];
  if (s.negative == ColorNegative::Mirror) return mirrored(v, [&](V a) { return pow(a, g); });
  if (s.negative == ColorNegative::PassThru) return select(v < 0, v, pow(abs(v), g));
  return pow(select(v > 0, v, constant_like(v, 0.0)), g);
}

template <class V>
V toe_step(const ColorStep& s, int c, V v, bool inverse) {
  const LinearToe t = linear_toe(s.gamma[c], s.offset[c]);
  auto curve = [&](V x) { return inverse ? toe_encode(x, t) : toe_decode(x, t); };
  return s.negative == ColorNegative::Mirror ? mirrored(v, curve) : curve(v);
}

template <class V>
V log_step(const ColorStep& s, int c, V v) {
  const V x = s.lin_side_slope[c] * v + s.lin_side_offset[c];
  const V safe = select(x > FLT_MIN, x, constant_like(v, FLT_MIN));
  const V l = log(safe) / std::log(s.base);
  const V r = s.log_side_slope[c] * l + s.log_side_offset[c];
  if (!s.has_break) return r;
  const V line = s.linear_slope[c] * v + s.linear_offset[c];
  return select(v <= s.lin_side_break[c], line, r);
}

template <class V>
V anti_log_step(const ColorStep& s, int c, V v) {
  const V x = (v - s.log_side_offset[c]) / s.log_side_slope[c];
  const V r = (pow(s.base, x) - s.lin_side_offset[c]) / s.lin_side_slope[c];
  if (!s.has_break) return r;
  const double brk = log_step(s, c, s.lin_side_break[c]);  // the break on the log side
  const V line = (v - s.linear_offset[c]) / s.linear_slope[c];
  return select(v <= brk, line, r);
}

template <class V>
V range_step(const ColorStep& s, int c, V v) {
  V r = v * s.scale[c] + s.offset[c];
  if (s.has_lo) r = select(r > s.lo[c], r, constant_like(v, s.lo[c]));
  if (s.has_hi) r = select(r < s.hi[c], r, constant_like(v, s.hi[c]));
  return r;
}

// The LUT step (symbolically a call of hfA_ColorLut1D, compile/lower_generic.h).
inline double lut_step(const ColorStep& s, int c, double v) { return color_lut_lookup(s.lut[c], v, s.half_domain); }

// `steps` applied to v (apply_color_steps natively).
template <class V>
Rgb<V> apply_steps(const std::vector<ColorStep>& steps, Rgb<V> v) {
  for (const ColorStep& s : steps) {
    if (s.kind == ColorKind::Matrix) {
      v = matrix(s.m, v, s.offset);
      continue;
    }
    for (int c = 0; c < 3; ++c) {
      switch (s.kind) {
        case ColorKind::Matrix: break;
        case ColorKind::Exponent: v[c] = exponent_step(s, c, v[c]); break;
        case ColorKind::ExponentWithLinear: v[c] = toe_step(s, c, v[c], false); break;
        case ColorKind::ExponentWithLinearInverse: v[c] = toe_step(s, c, v[c], true); break;
        case ColorKind::Log: v[c] = log_step(s, c, v[c]); break;
        case ColorKind::AntiLog: v[c] = anti_log_step(s, c, v[c]); break;
        case ColorKind::Range: v[c] = range_step(s, c, v[c]); break;
        case ColorKind::Lut1D: v[c] = lut_step(s, c, v[c]); break;
      }
    }
  }
  return v;
}

// ---- what a model's RGB means: RGB <-> a linear space L, L <-> CIE XYZ (D65) and L <->
// Oklab's LMS, and the white Lab divides by.
struct ColourSpace {
  const ColorTransform* transform;  // RGB <-> L = XYZ; nullptr: the language's sRGB, L linear sRGB
  const double (*to_xyz)[3];        // L -> XYZ; nullptr: L is XYZ
  const double (*from_xyz)[3];
  Mat3 to_lms, from_lms;            // L -> LMS (Oklab's M1) and back
  const double* white;

  template <class V>
  Rgb<V> linear(const Rgb<V>& rgb) const {
    if (transform) return apply_steps(transform->to_xyz, rgb);
    return {toe_decode(rgb[0], kSrgbToe), toe_decode(rgb[1], kSrgbToe), toe_decode(rgb[2], kSrgbToe)};
  }
  template <class V>
  Rgb<V> encoded(const Rgb<V>& l) const {
    if (transform) return apply_steps(transform->from_xyz, l);
    return {toe_encode(l[0], kSrgbToe), toe_encode(l[1], kSrgbToe), toe_encode(l[2], kSrgbToe)};
  }
};

inline constexpr ColourSpace kLanguageSrgb{nullptr, kSrgbToXyz, kSrgbFromXyz.m, mat3(kOkM1), kOkM1Inv,
                                            kSrgbWhite};

// A config's colour space: its transform's steps to and from XYZ; Oklab's M1 takes linear
// sRGB, so over XYZ it is M1 (sRGB's XYZ -> RGB).
inline ColourSpace colour_space_of(const ColorTransform& t) {
  return {&t, nullptr, nullptr, product(kOkM1, kSrgbFromXyz.m), product(kSrgbToXyz, kOkM1Inv.m), t.white};
}

// The native kernels' colours: the language's sRGB.
inline const ColourSpace& colour_space(const NativeCtx&) { return kLanguageSrgb; }

// ---- CIELab (L in 0..100) and Oklab

// CIE f(t) and its inverse, with the linear toe below (6/29)^3.
inline constexpr double kLabEpsilon = 216.0 / 24389.0, kLabKappa = 24389.0 / 27.0;
template <class V>
V lab_f(V t) {
  return pick(t > kLabEpsilon, [&] { return cube_root(t); }, [&] { return (kLabKappa * t + 16) / 116; });
}
template <class V>
V lab_f_inv(V f) {
  const V f3 = f * f * f;
  return pick(f3 > kLabEpsilon, [&] { return f3; }, [&] { return (116 * f - 16) / kLabKappa; });
}

template <class V>
Rgb<V> to_lab(const ColourSpace& sp, const Rgb<V>& rgb) {
  const Rgb<V> xyz = matrix(sp.to_xyz, sp.linear(rgb));
  const V fx = lab_f(xyz[0] / sp.white[0]), fy = lab_f(xyz[1] / sp.white[1]), fz = lab_f(xyz[2] / sp.white[2]);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}
template <class V>
Rgb<V> from_lab(const ColourSpace& sp, const Rgb<V>& lab) {
  const V fy = (lab[0] + 16) / 116, fx = fy + lab[1] / 500, fz = fy - lab[2] / 200;
  const Rgb<V> xyz = {sp.white[0] * lab_f_inv(fx), sp.white[1] * lab_f_inv(fy), sp.white[2] * lab_f_inv(fz)};
  return sp.encoded(matrix(sp.from_xyz, xyz));
}

template <class V>
Rgb<V> to_oklab(const ColourSpace& sp, const Rgb<V>& rgb) {
  Rgb<V> lms = matrix(sp.to_lms.m, sp.linear(rgb));
  for (V& v : lms) v = mirrored(v, [](V a) { return cube_root(a); });  // as OCIO's "mirror" style
  return matrix(kOkM2, lms);
}
template <class V>
Rgb<V> from_oklab(const ColourSpace& sp, const Rgb<V>& lab) {
  Rgb<V> lms = matrix(kOkM2Inv.m, lab);
  for (V& v : lms) v = v * v * v;
  return sp.encoded(matrix(sp.from_lms.m, lms));
}

template <class V>
Rgb<V> to_space(const ColourSpace& sp, bool ok, const Rgb<V>& v) {
  return ok ? to_oklab(sp, v) : to_lab(sp, v);
}
template <class V>
Rgb<V> from_space(const ColourSpace& sp, bool ok, const Rgb<V>& v) {
  return ok ? from_oklab(sp, v) : from_lab(sp, v);
}

// ---- the conversions: (colour in, colour out); the sentinel, out untouched, for arrays
// shorter than 3 (left native when expanding).
template <bool ToSpace, bool Ok, class C>
Val<C> convert(C& c) {
  const bool sized = c.size(0) >= 3 && c.size(1) >= 3;
  if (!c.expandable(sized) || !sized) return c.k(kSentinel);
  const auto& sp = colour_space(c);
  const Rgb<Val<C>> in = {c.elem(0, 0), c.elem(0, 1), c.elem(0, 2)};
  const Rgb<Val<C>> r = ToSpace ? to_space(sp, Ok, in) : from_space(sp, Ok, in);
  for (int i = 0; i < 3; ++i) c.set(1, i, r[i]);
  return c.k(1);
}
template <class C>
Val<C> rgb_to_lab(C& c) {
  return convert<true, false>(c);
}
template <class C>
Val<C> lab_to_rgb(C& c) {
  return convert<false, false>(c);
}
template <class C>
Val<C> rgb_to_oklab(C& c) {
  return convert<true, true>(c);
}
template <class C>
Val<C> oklab_to_rgb(C& c) {
  return convert<false, true>(c);
}

// ---- blending in a colour space

// The names the space argument may take (any case), in the order of Space.
inline constexpr const char* kColourSpaceNames[] = {"RGB", "HLS", "Lab", "OkLab", nullptr};
enum class Space { RGB, HLS, Lab, OkLab, Unknown };

inline Space parse_space(const char* text) {
  if (!text) return Space::Unknown;
  for (int i = 0; kColourSpaceNames[i]; ++i)
    if (strcasecmp(text, kColourSpaceNames[i]) == 0) return static_cast<Space>(i);
  return Space::Unknown;
}

// True when a call of a COLOUR row with these 's' arguments reads the model's colour space:
// the conversions (no 's' argument) always, a blend in Lab or OkLab (RGB and HLS blends stay
// on the model's numbers).
inline bool reads_colour_space(const std::vector<std::string>& texts) {
  if (texts.empty()) return true;
  const Space s = parse_space(texts.back().c_str());
  return s == Space::Lab || s == Space::OkLab;
}

// Natively the HLS mix of the paper's Section 4.2 (texture_colorspace.cpp).
Rgb<double> mix_hls(NativeCtx&, const Rgb<double>& p, const Rgb<double>& q, double w);

// 'w' argument `out` = argument out + 1 mixed with out + 2 by weight w (0 gives the first) in
// the space `text` names: the first three elements as a colour, any further ones (e.g.
// opacity) linearly, over the elements all three hold. An unknown space is the error `who`;
// HLS, Lab and OkLab need 3 elements. Expanded in Lab and OkLab only.
template <class C>
void mix_colours(C& c, int out, Val<C> w, const char* text, const char* who) {
  using V = Val<C>;
  const Space space = parse_space(text);
  if (!c.check(space != Space::Unknown, who)) return;
  const int c1 = out + 1, c2 = out + 2;
  const int n = std::min({c.size(out), c.size(c1), c.size(c2)});
  if (!c.expandable(n >= 3 && (space == Space::Lab || space == Space::OkLab)) || n == 0) return;
  int first = 0;
  if (space != Space::RGB) {
    if (!c.check(n >= 3, "hfA_Mix/hfA_BlendUnion: HLS, Lab and OkLab need colours of 3 elements")) return;
    const Rgb<V> p = {c.elem(c1, 0), c.elem(c1, 1), c.elem(c1, 2)}, q = {c.elem(c2, 0), c.elem(c2, 1), c.elem(c2, 2)};
    Rgb<V> m;
    if (space == Space::HLS) {
      m = mix_hls(c, p, q, w);
    } else {
      const auto& sp = colour_space(c);
      const bool ok = space == Space::OkLab;
      const Rgb<V> a = to_space(sp, ok, p), b = to_space(sp, ok, q);
      const V w1 = 1 - w;
      for (int i = 0; i < 3; ++i) m[i] = w1 * a[i] + w * b[i];
      m = from_space(sp, ok, m);
    }
    for (int i = 0; i < 3; ++i) c.set(out, i, m[i]);
    first = 3;
  }
  const V w1 = 1 - w;
  for (int i = first; i < n; ++i) c.set(out, i, w1 * c.elem(c1, i) + w * c.elem(c2, i));
}

// hfA_Mix(out, c1, c2, t, space): t clamped to [0, 1] (NaN gives 0); returns the clamped t.
template <class C>
Val<C> mix(C& c) {
  const Val<C> t = c.value(3);
  const Val<C> w = select(t > 0, select(t < 1, t, constant_like(t, 1.0)), constant_like(t, 0.0));
  mix_colours(c, 0, w, c.text(4), "hfA_Mix: unknown colour space (valid: RGB, HLS, Lab, OkLab)");
  return w;
}

// The weight of c2 in hfA_BlendUnion's colour (docs/texturing.md): the relative influence of
// f2 where either holds the point, of f1 where neither does, 1/2 where both are 0.
template <class V>
V blend_union_weight(V f1, V f2) {
  const V zero = constant_like(f1, 0.0), half = constant_like(f1, 0.5), one = constant_like(f1, 1.0);
  const V p1 = select(f1 > 0, f1, zero), p2 = select(f2 > 0, f2, zero);
  const V sp = p1 + p2, sf = f1 + f2;
  return pick(sp > 0, [&] {
    return pick(abs(p2) > DBL_MAX, [&] { return select(abs(p1) > DBL_MAX, half, one); }, [&] { return p2 / sp; });
  }, [&] {
    return pick(sf < 0, [&] {
      return pick(abs(f1) > DBL_MAX, [&] { return select(abs(f2) > DBL_MAX, half, one); }, [&] { return f1 / sf; });
    }, [&] { return half; });
  });
}

// hfA_BlendUnion(f1, f2, out, c1, c2, a0, a1, a2, space): hfBlendUni's value; out = c1 mixed
// with c2 by blend_union_weight(f1, f2) in `space`.
template <class C>
Val<C> blend_union(C& c) {
  const Val<C> f1 = c.value(0), f2 = c.value(1), a0 = c.value(5), a1 = c.value(6), a2 = c.value(7);
  if (!c.check(!(a1 == 0 || a2 == 0), "hfA_BlendUnion: a1 or a2 is zero")) return c.k(0);
  const Val<C> v = blend_value<false>(f1, f2, a0, a1, a2);
  mix_colours(c, 2, blend_union_weight(f1, f2), c.text(8),
              "hfA_BlendUnion: unknown colour space (valid: RGB, HLS, Lab, OkLab)");
  return v;
}

}  // namespace hfx::lib::gen
