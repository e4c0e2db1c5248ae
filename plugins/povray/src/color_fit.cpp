// An OCIO conversion as something a POV-Ray function can compute: an affine map, or the
// sRGB-family decoding curve per channel followed by an affine map. The form is found by
// probing the converter and checked on probe colours (OCIO's own precision is float).
#include <cmath>
#include <cstdio>

#include "hfx/color.h"
#include "hfx/povray.h"

namespace hfx::pov {
namespace {

// OCIO's ExponentWithLinear (moncurve) decoding for gamma 2.4, offset 0.055 (hfx.ocio's
// sRGB): the curve the SDL helper PREFIX__decode writes out.
constexpr double kGamma = 2.4, kOffset = 0.055;
double decode(double v) {
  const double brk = kOffset / (kGamma - 1);
  const double slope = std::pow((brk + kOffset) / (1 + kOffset), kGamma) / brk;
  return v > brk ? std::pow((v + kOffset) / (1 + kOffset), kGamma) : v * slope;
}

constexpr double kProbes[][3] = {{0.5, 0.25, 0.75},
                                 {0.1, 0.9, 0.3},
                                 {0.02, 0.01, 0.03},
                                 {1, 1, 1},
                                 {0.8, 0.05, 0.4},
                                 {0.33, 0.66, 0.99},
                                 {0.0, 0.5, 1.0},
                                 {0.7, 0.7, 0.2},
                                 // Wide values too: a space like CIELab is affine near 0 only.
                                 {50, 20, -30},
                                 {90, -40, 60},
                                 {5, 5, 5},
                                 {2, 0.5, 1.5}};

double fit_error(const color::Converter& conv, const ColorFit& fit) {
  double worst = 0;
  for (const auto& p : kProbes) {
    double c[3] = {p[0], p[1], p[2]};
    conv.apply(c, 1);
    double g[3];
    for (int k = 0; k < 3; ++k) g[k] = fit.srgb_decode ? decode(p[k]) : p[k];
    for (int r = 0; r < 3; ++r) {
      double v = fit.b[r] + fit.m[r][0] * g[0] + fit.m[r][1] * g[1] + fit.m[r][2] * g[2];
      worst = std::max(worst, std::fabs(v - c[r]) / std::max(1.0, std::fabs(c[r])));
    }
  }
  return worst;
}

}  // namespace

std::string ColorFit::describe() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s3x3 matrix in the SDL functions (max difference from OCIO %.1e)",
                srgb_decode ? "sRGB decoding curve and a " : "", max_error);
  return buf;
}

std::optional<ColorFit> fit_color(const color::Converter& conv) {
  ColorFit fit;
  if (conv.is_noop()) return fit;
  // Both forms map 0 to b and the unit colours to b + M's columns (decode(0) = 0, decode(1) = 1).
  double zero[3] = {0, 0, 0};
  conv.apply(zero, 1);
  double cols[3][3];
  for (int j = 0; j < 3; ++j) {
    double e[3] = {0, 0, 0};
    e[j] = 1;
    conv.apply(e, 1);
    for (int r = 0; r < 3; ++r) cols[j][r] = e[r] - zero[r];
  }
  for (int r = 0; r < 3; ++r) {
    fit.b[r] = zero[r];
    for (int j = 0; j < 3; ++j) fit.m[r][j] = cols[j][r];
  }
  constexpr double kTolerance = 2e-4;
  for (bool dec : {false, true}) {
    fit.srgb_decode = dec;
    fit.max_error = fit_error(conv, fit);
    if (fit.max_error < kTolerance) return fit;
  }
  return std::nullopt;
}

}  // namespace hfx::pov

namespace hfx::pov {

std::string sdl_color_helpers(const std::string& P, const ColorFit& fit) {
  std::string s;
  const double brk = kOffset / (kGamma - 1);
  const double slope = std::pow((brk + kOffset) / (1 + kOffset), kGamma) / brk;
  std::string ps;
  std::string body =
      sdl_rename_params(P, "v",
                        "select(v-" + sdl_number(brk) + ",v*" + sdl_number(slope) + ",pow((v+" + sdl_number(kOffset) +
                            ")/" + sdl_number(1 + kOffset) + "," + sdl_number(kGamma) + "))",
                        &ps);
  s += "#declare " + P + "__decode = function(" + ps + ") { " + body + " }\n";
  for (int r = 0; r < 3; ++r) {
    std::string body = sdl_number(fit.b[r]);
    const char* names[3] = {"a", "b", "c"};
    for (int j = 0; j < 3; ++j) {
      if (fit.m[r][j] == 0) continue;
      std::string arg = fit.srgb_decode ? P + "__decode(" + names[j] + ")" : std::string(names[j]);
      body += "+" + sdl_number(fit.m[r][j]) + "*" + arg;
    }
    std::string b2 = sdl_rename_params(P, "a,b,c", P + "__clamp01(" + body + ")", &ps);
    s += "#declare " + P + "__mix" + std::to_string(r) + " = function(" + ps + ") { " + b2 + " }\n";
  }
  return s;
}

}  // namespace hfx::pov
