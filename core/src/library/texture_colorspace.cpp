// Perceptual colour spaces and colour blending in a chosen space: hfA_RGBToLab, LabToRGB,
// RGBToOkLab, OkLabToRGB, Mix and BlendUnion. Plain math, no OpenColorIO: the numbers agree
// with colorspaces/hfx.ocio (sRGB -> CIELab / OkLab) to float precision, which the tests check.
// RGB is the model's colour space: sRGB-encoded numbers, 0..1 in gamut.
#include <cmath>
#include <strings.h>

#include "color_lut.h"
#include "frep_blends.h"
#include "kernels.h"
#include "lanes.h"
#include "texture.h"

namespace hfx::lib::tex {

const char* const kColorSpaceChoices[] = {"RGB", "HLS", "Lab", "OkLab", nullptr};

namespace {

// ---- sRGB transfer: OCIO's ExponentWithLinear(gamma 2.4, offset 0.055), the continuous form
// of IEC 61966-2-1 (break at 0.055/1.4 = 0.0392857 instead of the rounded 0.04045), linear
// below the break (negatives included) so that the config and the language agree.
constexpr double kGamma = 2.4, kOffset = 0.055;
constexpr double kBreak = kOffset / (kGamma - 1);  // encoded value at the break
const double kLinBreak = std::pow((kBreak + kOffset) / (1 + kOffset), kGamma);
const double kSlope = kBreak / kLinBreak;  // encoded = slope * linear below the break (12.9232)

double decode(double v) { return v < kBreak ? v / kSlope : std::pow((v + kOffset) / (1 + kOffset), kGamma); }
double encode(double l) { return l < kLinBreak ? l * kSlope : (1 + kOffset) * std::pow(l, 1 / kGamma) - kOffset; }

// ---- linear Rec.709 / sRGB <-> XYZ (D65), from the primaries and white xy (as in hfx.ocio).
constexpr double kToXYZ[3][3] = {{0.412390799266, 0.357584339384, 0.180480788402},
                                 {0.212639005872, 0.715168678768, 0.072192315361},
                                 {0.019330818716, 0.119194779795, 0.950532152250}};
// The white: each row sum of kToXYZ (so that RGB white is exactly L = 100, a = b = 0).
constexpr double kWhite[3] = {kToXYZ[0][0] + kToXYZ[0][1] + kToXYZ[0][2], 1.0,
                              kToXYZ[2][0] + kToXYZ[2][1] + kToXYZ[2][2]};

// ---- Oklab (Ottosson 2020, from linear sRGB).
constexpr double kOkM1[3][3] = {{0.4122214708, 0.5363325363, 0.0514459929},
                                {0.2119034982, 0.6806995451, 0.1073969566},
                                {0.0883024619, 0.2817188376, 0.6299787005}};
constexpr double kOkM2[3][3] = {{0.2104542553, 0.7936177850, -0.0040720468},
                                {1.9779984951, -2.4285922050, 0.4505937099},
                                {0.0259040371, 0.7827717662, -0.8086757660}};
struct Mat3 {
  double m[3][3];
};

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

constexpr Mat3 kFromXYZ = inverse(kToXYZ);
constexpr Mat3 kOkM1Inv = inverse(kOkM1);
constexpr Mat3 kOkM2Inv = inverse(kOkM2);

void mul(const double m[3][3], const double in[3], double out[3]) {
  double r[3];
  for (int i = 0; i < 3; ++i) r[i] = m[i][0] * in[0] + m[i][1] * in[1] + m[i][2] * in[2];
  for (int i = 0; i < 3; ++i) out[i] = r[i];
}

// CIE f(t) and its inverse, with the linear toe below (6/29)^3.
constexpr double kEpsilon = 216.0 / 24389.0, kKappa = 24389.0 / 27.0;
double lab_f(double t) { return t > kEpsilon ? std::cbrt(t) : (kKappa * t + 16) / 116; }
double lab_f_inv(double f) { return f * f * f > kEpsilon ? f * f * f : (116 * f - 16) / kKappa; }

void rgb_to_lab3(const double rgb[3], double lab[3]) {
  double lin[3] = {decode(rgb[0]), decode(rgb[1]), decode(rgb[2])}, xyz[3];
  mul(kToXYZ, lin, xyz);
  const double fx = lab_f(xyz[0] / kWhite[0]), fy = lab_f(xyz[1] / kWhite[1]), fz = lab_f(xyz[2] / kWhite[2]);
  lab[0] = 116 * fy - 16;
  lab[1] = 500 * (fx - fy);
  lab[2] = 200 * (fy - fz);
}

void lab_to_rgb3(const double lab[3], double rgb[3]) {
  const double fy = (lab[0] + 16) / 116, fx = fy + lab[1] / 500, fz = fy - lab[2] / 200;
  double xyz[3] = {kWhite[0] * lab_f_inv(fx), kWhite[1] * lab_f_inv(fy), kWhite[2] * lab_f_inv(fz)}, lin[3];
  mul(kFromXYZ.m, xyz, lin);
  for (int i = 0; i < 3; ++i) rgb[i] = encode(lin[i]);
}

void rgb_to_oklab3(const double rgb[3], double lab[3]) {
  double lms[3] = {decode(rgb[0]), decode(rgb[1]), decode(rgb[2])};
  mul(kOkM1, lms, lms);
  for (double& v : lms) v = std::cbrt(v);  // odd: negatives mirrored, as OCIO's "mirror" style
  mul(kOkM2, lms, lab);
}

void oklab_to_rgb3(const double lab[3], double rgb[3]) {
  double lms[3];
  mul(kOkM2Inv.m, lab, lms);
  for (double& v : lms) v = v * v * v;
  mul(kOkM1Inv.m, lms, rgb);
  for (int i = 0; i < 3; ++i) rgb[i] = encode(rgb[i]);
}

// ---- HLS through the existing kernels (hue in degrees).
// Runs a (colour in, colour out) kernel on two triples.
void convert3(double (*kernel)(Arg*, Status&), const double in[3], double out[3]) {
  Arg a[2];
  a[0].data = const_cast<double*>(in), a[0].size = 3;  // read only: an 'a' argument
  a[1].data = out, a[1].size = 3;
  Status s;
  kernel(a, s);
}
void rgb_to_hls3(const double rgb[3], double hls[3]) { convert3(rgb_to_hls, rgb, hls); }
void hls_to_rgb3(const double hls[3], double rgb[3]) { convert3(hls_to_rgb, hls, rgb); }

enum class Space { RGB, HLS, Lab, OkLab, Unknown };

Space parse_space(const char* text) {
  if (!text) return Space::Unknown;
  for (int i = 0; kColorSpaceChoices[i]; ++i)
    if (strcasecmp(text, kColorSpaceChoices[i]) == 0) return static_cast<Space>(i);
  return Space::Unknown;
}

// HLS mix as the paper's Section 4.2: lightness and saturation linear, hue along the shorter
// arc (exactly opposite hues go the increasing way); a grey (s = 0) has no hue and takes the
// other colour's, so mixing towards grey or white does not sweep through the hues.
void mix_hls(const double c1[3], const double c2[3], double w, double out[3]) {
  double p[3], q[3], m[3];
  rgb_to_hls3(c1, p);
  rgb_to_hls3(c2, q);
  if (p[2] == 0) p[0] = q[0];
  if (q[2] == 0) q[0] = p[0];
  double dh = q[0] - p[0];
  if (dh > 180) dh -= 360;
  if (dh <= -180) dh += 360;
  m[0] = p[0] + w * dh;
  if (m[0] < 0) m[0] += 360;
  if (m[0] >= 360) m[0] -= 360;
  m[1] = (1 - w) * p[1] + w * q[1];
  m[2] = (1 - w) * p[2] + w * q[2];
  hls_to_rgb3(m, out);
}

// Mixes the first three elements in `space` through a perceptual space (to, from).
template <void (*To)(const double*, double*), void (*From)(const double*, double*)>
void mix_via(const double c1[3], const double c2[3], double w, double out[3]) {
  double p[3], q[3], m[3];
  To(c1, p);
  To(c2, q);
  for (int i = 0; i < 3; ++i) m[i] = (1 - w) * p[i] + w * q[i];
  From(m, out);
}

// out = c1 mixed with c2 by weight w (0 gives c1, 1 gives c2) in `space`: the first three
// elements as a colour, any further ones (e.g. opacity) linearly. Returns false (and sets the
// error) when the arrays are too short or the space is unknown.
bool mix_colors(Arg& out, const Arg& c1, const Arg& c2, double w, const char* space_text, const char* who,
                Status& s) {
  const Space space = parse_space(space_text);
  if (space == Space::Unknown) return s.error = who, false;
  if (!out.data || !c1.data || !c2.data) return true;
  const int n = min_size(out, c1, c2);
  int first = 0;
  if (space != Space::RGB) {
    if (n < 3) return s.error = "hfA_Mix/hfA_BlendUnion: HLS, Lab and OkLab need colours of 3 elements", false;
    double m[3];
    if (space == Space::HLS) mix_hls(c1.data, c2.data, w, m);
    if (space == Space::Lab) mix_via<rgb_to_lab3, lab_to_rgb3>(c1.data, c2.data, w, m);
    if (space == Space::OkLab) mix_via<rgb_to_oklab3, oklab_to_rgb3>(c1.data, c2.data, w, m);
    for (int i = 0; i < 3; ++i) out.data[i] = m[i];
    first = 3;
  }
  for (int i = first; i < n; ++i) out.data[i] = (1 - w) * c1.data[i] + w * c2.data[i];
  return true;
}

template <void (*F)(const double*, double*)>
double convert(Arg* a) {
  const Arg& in = a[0];
  Arg& out = a[1];
  if (!has(in, 3) || !has(out, 3)) return kSentinel;
  F(in.data, out.data);
  return 1;
}

}  // namespace

const SrgbConstants& srgb_constants() {
  static const SrgbConstants k = [] {
    SrgbConstants c{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) c.to_xyz[i][j] = kToXYZ[i][j], c.from_xyz[i][j] = kFromXYZ.m[i][j];
    for (int i = 0; i < 3; ++i) c.white[i] = kWhite[i];
    return c;
  }();
  return k;
}

const OklabConstants& oklab_constants() {
  static const OklabConstants k = [] {
    OklabConstants c{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        c.m1[i][j] = kOkM1[i][j], c.m2[i][j] = kOkM2[i][j], c.m1_inv[i][j] = kOkM1Inv.m[i][j],
        c.m2_inv[i][j] = kOkM2Inv.m[i][j];
    return c;
  }();
  return k;
}

double rgb_to_lab(Arg* a, Status&) { return convert<rgb_to_lab3>(a); }
double lab_to_rgb(Arg* a, Status&) { return convert<lab_to_rgb3>(a); }
double rgb_to_oklab(Arg* a, Status&) { return convert<rgb_to_oklab3>(a); }
double oklab_to_rgb(Arg* a, Status&) { return convert<oklab_to_rgb3>(a); }

// hfA_Mix(out, c1, c2, t, space): t clamped to [0, 1]; returns the clamped t.
double mix(Arg* a, Status& s) {
  const double t = a[3].value;
  const double w = t > 0 ? (t < 1 ? t : 1.0) : 0.0;  // NaN gives 0
  mix_colors(a[0], a[1], a[2], w, a[4].text, "hfA_Mix: unknown colour space (valid: RGB, HLS, Lab, OkLab)", s);
  return w;
}

double blend_union_weight(double f1, double f2) {
  const double p1 = f1 > 0 ? f1 : 0, p2 = f2 > 0 ? f2 : 0;
  if (p1 + p2 > 0) return std::isinf(p2) ? (std::isinf(p1) ? 0.5 : 1.0) : p2 / (p1 + p2);
  if (f1 + f2 < 0) return std::isinf(f1) ? (std::isinf(f2) ? 0.5 : 1.0) : f1 / (f1 + f2);
  return 0.5;  // f1 = f2 = 0: where both surfaces meet
}

// hfA_BlendUnion(f1, f2, out, c1, c2, a0, a1, a2, space): hfBlendUni's value; out = c1 mixed
// with c2 by blend_union_weight(f1, f2) in `space`.
double blend_union(Arg* a, Status& s) {
  if (a[6].value == 0 || a[7].value == 0) return s.error = "hfA_BlendUnion: a1 or a2 is zero", 0;
  const double v = gen::blend_value<false>(a[0].value, a[1].value, a[5].value, a[6].value, a[7].value);
  mix_colors(a[2], a[3], a[4], blend_union_weight(a[0].value, a[1].value), a[8].text,
             "hfA_BlendUnion: unknown colour space (valid: RGB, HLS, Lab, OkLab)", s);
  return v;
}

// The batched forms (lanes.h): the kernels above inlined into a loop over the lanes.
HFX_LANES_KERNEL(rgb_to_lab, Guard::Texture)
HFX_LANES_KERNEL(lab_to_rgb, Guard::Texture)
HFX_LANES_KERNEL(rgb_to_oklab, Guard::Texture)
HFX_LANES_KERNEL(oklab_to_rgb, Guard::Texture)
HFX_LANES_KERNEL(mix, Guard::Texture)
HFX_LANES_KERNEL(blend_union, Guard::Texture)

}  // namespace hfx::lib::tex
