// Procedural patterns: hfA_Circles and Crackles (hfA_Wave, CheckerBoard and Wall are in
// texture_math.h and texture_colours.h).
#include <cmath>

#include "lanes.h"
#include "texture.h"

namespace hfx::lib::tex {
namespace {

// Copies row r of `table` (rows of size(out)) into out.
void put_row(Arg& out, const Arg& table, int r) {
  for (int i = 0; i < out.size; ++i) out.data[i] = table.data[out.size * r + i];
}

// Circles and Crackles: as hfA_LookUpTable, row i for thr[i] <= v < thr[i+1], else the last
// (clamped to the rows present).
double select_row(double v, Arg& out, const Arg& colors, const Arg& thr) {
  if (!out.data || !colors.data || !thr.data || out.size <= 0 || thr.size <= 0) return kSentinel;
  const int rows = colors.size / out.size;
  if (rows <= 0) return kSentinel;
  if (!(v == v)) return 1;
  int i = find_interval(thr, v);
  if (i < 0) i = thr.size - 1;
  put_row(out, colors, i < rows ? i : rows - 1);
  return 1;
}

}  // namespace

// hfA_Circles(x, out, colors, thresholds): concentric shells about the origin; v = frac of
// |x| (fmod(|x|, 1)) picks a colour row by the thresholds. (The original also wrote 1.1 one
// past the end of thresholds; hfx does not.)
double circles(Arg* a, Status&) {
  const Arg& x = a[0];
  if (!has(x, 3)) return kSentinel;
  const double r = std::sqrt(x.data[0] * x.data[0] + x.data[1] * x.data[1] + x.data[2] * x.data[2]);
  return select_row(std::isfinite(r) ? std::fmod(r, 1.0) : 0.0, a[1], a[2], a[3]);
}

// hfA_Crackles(x, out, freq, colors, thresholds): v = frac(N(p) + N(2p) + N(4p)), p = freq x,
// N = hfA_NoiseP, picks a colour row by the thresholds: contour bands of fractal noise.
double crackles(Arg* a, Status&) {
  const Arg& x = a[0];
  if (!has(x, 3)) return kSentinel;
  const double f = a[2].value;
  double s = 0;
  for (double k = 1; k <= 4; k *= 2) s += perlin01(k * f * x.data[0], k * f * x.data[1], k * f * x.data[2]);
  return select_row(s - std::floor(s), a[1], a[3], a[4]);
}

// The batched forms (lanes.h): the kernels above inlined into a loop over the lanes.
HFX_LANES_KERNEL(circles, Guard::Texture)
HFX_LANES_KERNEL(crackles, Guard::Texture)

}  // namespace hfx::lib::tex
