// Attribute assignment and colour-model conversions: hfA_SetAttributes,
// RGBToHSV, HSVToRGB, RGBToHLS, HLSToRGB. Hue is in degrees, everything else in [0, 1] for
// colours in gamut; out-of-gamut input goes through the same formulas (no clamping).
#include <cmath>

#include "lanes.h"
#include "texture.h"

namespace hfx::lib::tex {
namespace {

// Hue in degrees of an RGB triple with max mx and chroma d > 0, by the sector of the largest
// component, ties picking red, then green: in [-60, 300], negative (in (-60, 0)) where red is
// largest and b > g. hfA_RGBToHSV returns it so, as the original does; hfA_RGBToHLS wraps it.
double sector_hue(double r, double g, double b, double mx, double d) {
  if (r == mx) return 60 * ((g - b) / d);
  if (g == mx) return 60 * ((b - r) / d + 2);
  return 60 * ((r - g) / d + 4);
}

// h wrapped into [0, 360).
double wrap_hue(double h) {
  if (!std::isfinite(h)) return 0;
  h = std::fmod(h, 360.0);
  if (h < 0) h += 360;
  return h >= 360 ? 0 : h;
}

// Foley and van Dam's HLS helper: the value of one channel whose hue is h degrees away.
double hls_channel(double m1, double m2, double h) {
  h = wrap_hue(h);
  if (h < 60) return m1 + (m2 - m1) * h / 60;
  if (h < 180) return m2;
  if (h < 240) return m1 + (m2 - m1) * (240 - h) / 60;
  return m1;
}

// Writes (v0, v1, v2) into out, as many as it holds.
void emit(Arg& out, double v0, double v1, double v2) {
  const double v[3] = {v0, v1, v2};
  for (int i = 0; i < 3 && i < out.size; ++i) out.data[i] = v[i];
}

}  // namespace

// hfA_SetAttributes(f, s, s1): where f >= 0, s = s1 (over the shorter of the two).
double set_attributes(Arg* a, Status&) {
  if (a[0].value >= 0) copy_into(a[1], a[2]);
  return 1;
}

// hfA_RGBToHSV(rgb, hsv): v = max, s = (max - min)/max (0 when max <= 0), h in degrees
// (0 for a grey), not wrapped: in (-60, 0) where red is largest and b > g.
double rgb_to_hsv(Arg* a, Status&) {
  const Arg& in = a[0];
  Arg& out = a[1];
  if (!has(in, 3) || !out.data) return kSentinel;
  const double r = in.data[0], g = in.data[1], b = in.data[2];
  const double mx = std::fmax(r, std::fmax(g, b)), mn = std::fmin(r, std::fmin(g, b));
  const double d = mx - mn;
  emit(out, d > 0 ? sector_hue(r, g, b, mx, d) : 0, mx > 0 ? d / mx : 0, mx);
  return 1;
}

// hfA_HSVToRGB(hsv, rgb): h wrapped to [0, 360); the triangular hue ramp of each channel
// clipped to 1, then rgb = (1 - s + s ramp) v.
double hsv_to_rgb(Arg* a, Status&) {
  const Arg& in = a[0];
  Arg& out = a[1];
  if (!has(in, 3) || !out.data) return kSentinel;
  const double h = wrap_hue(in.data[0]), s = in.data[1], v = in.data[2];
  double r, g, b;
  if (h < 120) {
    r = (120 - h) / 60, g = h / 60, b = 0;
  } else if (h < 240) {
    r = 0, g = (240 - h) / 60, b = (h - 120) / 60;
  } else {
    r = (h - 240) / 60, g = 0, b = (360 - h) / 60;
  }
  r = std::fmin(r, 1.0), g = std::fmin(g, 1.0), b = std::fmin(b, 1.0);
  emit(out, (1 - s + s * r) * v, (1 - s + s * g) * v, (1 - s + s * b) * v);
  return 1;
}

// hfA_RGBToHLS(rgb, hls) (hfx, from the paper): the standard HLS double hexcone.
// l = (max + min)/2; s = (max - min)/(max + min) for l <= 1/2, else (max - min)/(2 - max - min)
// (0 for a grey or a zero denominator); h in degrees [0, 360): the HSV hue plus 360 where
// that is negative (0 for a grey).
double rgb_to_hls(Arg* a, Status&) {
  const Arg& in = a[0];
  Arg& out = a[1];
  if (!has(in, 3) || !out.data) return kSentinel;
  const double r = in.data[0], g = in.data[1], b = in.data[2];
  const double mx = std::fmax(r, std::fmax(g, b)), mn = std::fmin(r, std::fmin(g, b));
  const double d = mx - mn, l = (mx + mn) / 2;
  double h = 0, s = 0;
  if (d > 0) {
    h = sector_hue(r, g, b, mx, d);
    if (h < 0) h += 360;
    const double den = l <= 0.5 ? mx + mn : 2 - mx - mn;
    s = den != 0 ? d / den : 0;
  }
  emit(out, h, l, s);
  return 1;
}

// hfA_HLSToRGB(hls, rgb) (hfx, from the paper): inverse of hfA_RGBToHLS. h wrapped to
// [0, 360); m2 = l (1 + s) for l <= 1/2, else l + s - l s; m1 = 2 l - m2; each channel is
// m1 + (m2 - m1) ramp(h'), h' = h + 120 (red), h (green), h - 120 (blue), with ramp 0..1 over
// [0, 60), 1 over [60, 180), 1..0 over [180, 240), 0 over [240, 360); s = 0 gives grey l.
double hls_to_rgb(Arg* a, Status&) {
  const Arg& in = a[0];
  Arg& out = a[1];
  if (!has(in, 3) || !out.data) return kSentinel;
  const double h = wrap_hue(in.data[0]), l = in.data[1], s = in.data[2];
  if (s == 0) {
    emit(out, l, l, l);
    return 1;
  }
  const double m2 = l <= 0.5 ? l * (1 + s) : l + s - l * s;
  const double m1 = 2 * l - m2;
  emit(out, hls_channel(m1, m2, h + 120), hls_channel(m1, m2, h), hls_channel(m1, m2, h - 120));
  return 1;
}

// The batched forms (lanes.h): the kernels above inlined into a loop over the lanes.
HFX_LANES_KERNEL(set_attributes, Guard::Texture)
HFX_LANES_KERNEL(rgb_to_hsv, Guard::Texture)
HFX_LANES_KERNEL(hsv_to_rgb, Guard::Texture)
HFX_LANES_KERNEL(rgb_to_hls, Guard::Texture)
HFX_LANES_KERNEL(hls_to_rgb, Guard::Texture)

}  // namespace hfx::lib::tex
