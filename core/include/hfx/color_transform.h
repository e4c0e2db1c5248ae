// What a model's RGB numbers mean, as data: the chain of steps from the colour space the
// model is authored in to CIE XYZ (D65) and back, and the white that Lab divides by. The
// colour module (hfx_color) builds it from an OpenColorIO config; the compiler turns it into
// tape ops for hfA_RGBToLab, hfA_Mix(..., "Lab" | "OkLab") and their friends. hfx_core knows
// no OCIO: this header is all it sees of a config. See docs/color.md.
#pragma once
#include <string>
#include <vector>

namespace hfx {

// One step of a colour transform, applied to (r, g, b), with OpenColorIO's CPU semantics for
// the transform of the same name (forward direction; the colour module turns an inverse OCIO
// transform into the forward step of the inverse where one exists).
struct ColorStep {
  enum class Kind {
    Matrix,              // out = m * in + offset
    Exponent,            // per channel in^gamma; negatives by `negative`
    ExponentWithLinear,  // per channel: encoded -> linear, ((in + offset) / (1 + offset))^gamma above the
                         // break offset / (gamma - 1), a line through 0 below it (negatives by `negative`)
    ExponentWithLinearInverse,  // linear -> encoded, the exact inverse of ExponentWithLinear
    Log,                 // per channel log_side_slope * log_base(max(lin_side_slope * in + lin_side_offset,
                         // FLT_MIN)) + log_side_offset; below lin_side_break (if has_break) the line
                         // linear_slope * in + linear_offset
    AntiLog,             // the inverse of Log
    Range,               // per channel in * scale + offset, clamped to [lo, hi] where has_lo / has_hi
    Lut1D,               // per channel: linear interpolation in `lut[c]` over [0, 1] (input clamped), or
                         // with half_domain, between the entries of the two half floats around the input
  };
  enum class Negative { Clamp, Mirror, PassThru, Linear };

  Kind kind = Kind::Matrix;
  double m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double offset[3] = {0, 0, 0};       // Matrix, ExponentWithLinear, Range
  double gamma[3] = {1, 1, 1};        // Exponent, ExponentWithLinear
  Negative negative = Negative::Clamp;
  double base = 2;                    // Log
  double log_side_slope[3] = {1, 1, 1}, log_side_offset[3] = {0, 0, 0};
  double lin_side_slope[3] = {1, 1, 1}, lin_side_offset[3] = {0, 0, 0};
  bool has_break = false;
  double lin_side_break[3] = {0, 0, 0}, linear_slope[3] = {1, 1, 1}, linear_offset[3] = {0, 0, 0};
  double scale[3] = {1, 1, 1};        // Range
  bool has_lo = false, has_hi = false;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  std::vector<double> lut[3];         // Lut1D: at least 2 entries per channel
  bool half_domain = false;           // Lut1D: 65536 entries indexed by the bits of a half float
};

struct ColorTransform {
  std::string description;           // for messages, e.g. "'ACEScg' in /path/hfx.ocio"
  std::vector<ColorStep> to_xyz;     // model RGB -> CIE XYZ (D65)
  std::vector<ColorStep> from_xyz;   // CIE XYZ (D65) -> model RGB
  double white[3] = {0.950455927, 1, 1.089057751};  // XYZ of the config's scene-linear white
};

// True when `t` is the language's own sRGB (hfx.ocio's sRGB: ExponentWithLinear 2.4 / 0.055
// and the sRGB matrix): the native kernels then give the values, bit for bit as without one.
bool is_language_srgb(const ColorTransform& t);

// Applies `steps` to one triple in double precision, with the arithmetic of the tape ops the
// compiler makes of them.
void apply_color_steps(const std::vector<ColorStep>& steps, double rgb[3]);

}  // namespace hfx
