// The colour transform of a model's colour space as data (hfx/color_transform.h): its steps in
// double precision (apply_color_steps: colour_spaces.h's, the tape ops' own arithmetic), the
// 1-D LUT kernel that tapes call for a LUT step, and the test that a transform is the
// language's own sRGB (whose native kernels then stay).
#include "hfx/color_transform.h"

#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <mutex>

#include "color_lut.h"
#include "colour_spaces.h"
#include "lanes.h"
#include "texture.h"

namespace hfx {
namespace {

constexpr double kHalfMax = 65504;

// The bit pattern of the half float of largest magnitude not above |v| (|v| <= kHalfMax),
// without the sign bit.
unsigned half_bits_toward_zero(double a) {
  if (a < std::ldexp(1.0, -14)) return static_cast<unsigned>(std::floor(std::ldexp(a, 24)));  // subnormal steps 2^-24
  int e;
  const double m = std::frexp(a, &e);  // a = m 2^e, m in [0.5, 1)
  const unsigned mantissa = static_cast<unsigned>(std::floor((2 * m - 1) * 1024));
  return (static_cast<unsigned>(e - 1 + 15) << 10) | mantissa;
}

// The value of a half float bit pattern without the sign bit (exponent 31 excluded).
double half_value(unsigned bits) {
  const unsigned e = bits >> 10, m = bits & 1023;
  return e == 0 ? std::ldexp(static_cast<double>(m), -24) : std::ldexp(1 + m / 1024.0, static_cast<int>(e) - 15);
}

double half_lookup(const std::vector<double>& lut, double v) {
  if (v != v) return lut[0];
  const unsigned sign = v < 0 ? 0x8000u : 0u;
  const double a = std::fmin(std::fabs(v), kHalfMax);
  const unsigned lo = half_bits_toward_zero(a);
  const double va = half_value(lo);
  if (va == a) return lut[sign | lo];
  const unsigned hi = lo + 1;
  const double f = (a - va) / (half_value(hi) - va);
  return lut[sign | lo] + f * (lut[sign | hi] - lut[sign | lo]);
}

}  // namespace

double color_lut_lookup(const std::vector<double>& lut, double v, bool half_domain) {
  if (half_domain) return half_lookup(lut, v);
  const int n = static_cast<int>(lut.size());
  const double t = v > 0 ? (v < 1 ? v : 1.0) : 0.0;  // NaN reads the first entry
  const double x = t * (n - 1);
  int i = static_cast<int>(x);
  if (i > n - 2) i = n - 2;
  const double f = x - i;
  return lut[i] + f * (lut[i + 1] - lut[i]);
}

void apply_color_steps(const std::vector<ColorStep>& steps, double rgb[3]) {
  const lib::gen::Rgb<double> r = lib::gen::apply_steps(steps, lib::gen::Rgb<double>{rgb[0], rgb[1], rgb[2]});
  for (int i = 0; i < 3; ++i) rgb[i] = r[i];
}

namespace lib {
namespace {

// The tables of the LUT steps of compiled tapes, by number; a tape names its table with the
// text "lut#N" (a string argument), so that copies and pruned tapes share it. Tables live as
// long as the process (a config has few) and equal tables share a number.
constexpr int kMaxLuts = 4096;
std::atomic<const ColorLut*> g_luts[kMaxLuts];
std::atomic<int> g_lut_count{0};
std::mutex g_lut_mutex;

}  // namespace

int register_color_lut(const std::vector<double>& table, bool half_domain) {
  if (table.size() < 2 || (half_domain && table.size() != 65536)) return -1;
  std::lock_guard<std::mutex> lock(g_lut_mutex);
  const int n = g_lut_count.load();
  for (int i = 0; i < n; ++i)
    if (g_luts[i].load()->half_domain == half_domain && g_luts[i].load()->table == table) return i;
  if (n >= kMaxLuts) return -1;
  auto* lut = new ColorLut{table, half_domain, table[0], table[0]};
  for (size_t i = 0; i < table.size(); ++i) {
    if (half_domain && ((i >> 10) & 31) == 31) continue;  // infinities and NaNs: never read
    lut->lo = std::fmin(lut->lo, table[i]), lut->hi = std::fmax(lut->hi, table[i]);
  }
  g_luts[n].store(lut);
  g_lut_count.store(n + 1);
  return n;
}

const ColorLut* color_lut(const char* key) {
  if (!key || std::strncmp(key, "lut#", 4) != 0) return nullptr;
  char* end = nullptr;
  const long i = std::strtol(key + 4, &end, 10);
  if (end == key + 4 || *end || i < 0 || i >= g_lut_count.load()) return nullptr;
  return g_luts[i].load();
}

namespace tex {

// hfA_ColorLut1D(v, table): the LUT step of a colour transform (not for models to call).
double color_lut_1d(Arg* a, Status& s) {
  const ColorLut* lut = color_lut(a[1].text);
  if (!lut) return s.error = "hfA_ColorLut1D: no such table (an internal function of colour transforms)", 0;
  return color_lut_lookup(lut->table, a[0].value, lut->half_domain);
}

HFX_LANES_KERNEL(color_lut_1d, Guard::Texture)

// The language's sRGB: ExponentWithLinear(2.4, 0.055) then the sRGB matrix, the white its
// row sums (colour_spaces.h) — equal to the tenth digit.
bool is_builtin_srgb(const ColorTransform& t) {
  using K = ColorStep::Kind;
  auto close = [](double a, double b) { return std::fabs(a - b) <= 1e-10 * (1 + std::fabs(b)); };
  auto is_curve = [&](const ColorStep& s, K kind) {
    if (s.kind != kind || s.negative != ColorStep::Negative::Linear) return false;
    for (int c = 0; c < 3; ++c)
      if (!close(s.gamma[c], gen::kSrgbGamma) || !close(s.offset[c], gen::kSrgbOffset)) return false;
    return true;
  };
  auto is_matrix = [&](const ColorStep& s, const double (*m)[3]) {
    if (s.kind != K::Matrix) return false;
    for (int i = 0; i < 9; ++i)
      if (!close(s.m[i], m[i / 3][i % 3])) return false;
    for (double o : s.offset)
      if (o != 0) return false;
    return true;
  };
  if (t.to_xyz.size() != 2 || t.from_xyz.size() != 2) return false;
  if (!is_curve(t.to_xyz[0], K::ExponentWithLinear) || !is_matrix(t.to_xyz[1], gen::kSrgbToXyz)) return false;
  if (!is_matrix(t.from_xyz[0], gen::kSrgbFromXyz.m) || !is_curve(t.from_xyz[1], K::ExponentWithLinearInverse))
    return false;
  for (int c = 0; c < 3; ++c)
    if (!close(t.white[c], gen::kSrgbWhite[c])) return false;
  return true;
}

}  // namespace tex
}  // namespace lib

bool is_language_srgb(const ColorTransform& t) { return lib::tex::is_builtin_srgb(t); }

}  // namespace hfx
