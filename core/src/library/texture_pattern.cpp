// Procedural patterns: hfA_Wave, CheckerBoard, Circles, Crackles and Wall.
#include <cmath>

#include "lanes.h"
#include "texture.h"
#include "texture_math.h"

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

// floor(c / p) and the offset c - p floor(c / p) in [0, p).
inline double cell_of(double c, double p, double& local) {
  const double k = std::floor(c / p);
  local = c - k * p;
  return k;
}

}  // namespace

// hfA_Wave: written once over the value type in texture_math.h.
double wave(Arg* a, Status& s) { return gen::native<gen::wave>(a, s); }

// hfA_CheckerBoard(x, blk, gap, out, cBlock, cGap): space is cut into cells of size
// blk[i] + gap[i] along axis i, each starting with its block part; a point whose offset in its
// cell is strictly between 0 and blk[i] on all three axes takes cBlock, any other cGap.
// Colours are copied only when cBlock and cGap have the same size (as in the original).
double checker_board(Arg* a, Status&) {
  const Arg &x = a[0], &blk = a[1], &gap = a[2], &cb = a[4], &cg = a[5];
  Arg& out = a[3];
  if (!has(x, 3) || !has(blk, 3) || !has(gap, 3)) return kSentinel;
  if (cb.size != cg.size) return 1;
  bool inside = true;
  for (int i = 0; i < 3; ++i) {
    const double p = blk.data[i] + gap.data[i];
    if (!(p > 0)) return kSentinel;
    double local;
    cell_of(x.data[i], p, local);
    inside = inside && local > 0 && local < blk.data[i];
  }
  copy_into(out, inside ? cb : cg);
  return 1;
}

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

// hfA_Wall(x, bricks, space, out, cBrick, cSpace): a wall of bricks with mortar joints.
// bricks[1..3] are the brick sizes along x, y, z, space[1..3] the joint widths (negative
// values count as 0, so noise-perturbed sizes degrade gracefully); bricks[4], if present, is
// the stagger: the fraction of a period by which every other course (along y, and every other
// layer along z) is shifted along x; without it 0.5 (running bond); 0 gives a plain
// checker-board grid. Each period starts with its brick part. A point strictly inside a brick
// on all three axes takes cBrick and the call returns 1; in the mortar it takes cSpace and
// returns 0. Other elements of bricks and space are ignored. Sentinel (out untouched) when an
// array is too short or a period is shorter than EPS.
double wall(Arg* a, Status&) {
  const Arg &x = a[0], &bricks = a[1], &space = a[2], &cb = a[4], &cs = a[5];
  Arg& out = a[3];
  if (!has(x, 3) || !has(bricks, 3) || !has(space, 3)) return kSentinel;
  double b[3], p[3];
  for (int i = 0; i < 3; ++i) {
    b[i] = fmax_ab(bricks.data[i], 0.0);
    p[i] = b[i] + fmax_ab(space.data[i], 0.0);
    if (!(p[i] >= kEps)) return kSentinel;
  }
  const double stagger = bricks.size >= 4 ? bricks.data[3] : 0.5;
  double ly, lz;
  const double j = cell_of(x.data[1], p[1], ly), k = cell_of(x.data[2], p[2], lz);
  const double odd = std::fabs(std::fmod(j + k, 2.0));  // 1 on every other course / layer
  double lx;
  cell_of(x.data[0] + (odd == 1 ? stagger * p[0] : 0.0), p[0], lx);
  const bool brick = lx > 0 && lx < b[0] && ly > 0 && ly < b[1] && lz > 0 && lz < b[2];
  copy_into(out, brick ? cb : cs);
  return brick ? 1 : 0;
}

// The batched forms (lanes.h): the kernels above inlined into a loop over the lanes.
HFX_LANES_KERNEL(wave, Guard::Texture)
HFX_LANES_KERNEL(checker_board, Guard::Texture)
HFX_LANES_KERNEL(circles, Guard::Texture)
HFX_LANES_KERNEL(crackles, Guard::Texture)
HFX_LANES_KERNEL(wall, Guard::Texture)

}  // namespace hfx::lib::tex
