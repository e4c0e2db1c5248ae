// The native side of the colour-space functions that colour_spaces.h does not write generically:
// the HLS mix of hfA_Mix / hfA_BlendUnion (built on the HLS kernels of texture_color.cpp) and
// the blend weight for the tests.
#include "colour_spaces.h"
#include "texture.h"

namespace hfx::lib {
namespace {

// Runs a (colour in, colour out) kernel on a triple.
gen::Rgb<double> convert3(double (*kernel)(Arg*, Status&), gen::Rgb<double> in) {
  gen::Rgb<double> out{};
  Arg a[2];
  a[0].data = in.data(), a[0].size = 3;
  a[1].data = out.data(), a[1].size = 3;
  Status s;
  kernel(a, s);
  return out;
}

}  // namespace

// HLS mix as the paper's Section 4.2: lightness and saturation linear, hue along the shorter
// arc (exactly opposite hues go the increasing way); a grey (s = 0) has no hue and takes the
// other colour's, so mixing towards grey or white does not sweep through the hues.
gen::Rgb<double> gen::mix_hls(NativeCtx&, const Rgb<double>& c1, const Rgb<double>& c2, double w) {
  Rgb<double> p = convert3(tex::rgb_to_hls, c1), q = convert3(tex::rgb_to_hls, c2), m;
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
  return convert3(tex::hls_to_rgb, m);
}

double tex::blend_union_weight(double f1, double f2) { return gen::blend_union_weight(f1, f2); }

}  // namespace hfx::lib
