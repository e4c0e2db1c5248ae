// One leaf's first-order distances from -F on its padded block (see band_distance.h).
#include "band_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hfx::vdb {
namespace {

constexpr int kLeaf = kBandLeaf;
constexpr int kPad = kLeaf + 2;  // a side of the block with its apron
constexpr int kPadded = kPad * kPad * kPad;
// Strides of the padded block in the sampler's order (x fastest).
constexpr int kSx = 1, kSy = kPad, kSz = kPad * kPad;
constexpr float kBig = 1e30f;  // |-F| is clamped to this

// A whole leaf whose padded block lies in the grid: no one-sided cases, straight-line code
// the compiler vectorises along x (selects, no branches); an AVX2 copy takes a row of 8 at once
// where the CPU has it (chosen at load time, same results: no fused multiply-adds).
// Not under TSan: it instruments the clones' resolver, which the dynamic loader runs while it
// relocates the library, before TSan is set up (a crash before main).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define HFX_BAND_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define HFX_BAND_CLONES
#endif
HFX_BAND_CLONES long interior(const BoxBlock& b, float width, float h, float* distance, uint8_t* active) {
  alignas(64) float P[kPadded];
  const float outside = width;
  for (int q = 0; q < kPadded; ++q) {
    const float v = b.f[q];
    const bool ok = !b.error[q] && std::fabs(v) <= std::numeric_limits<float>::max();  // false for NaN
    const float c = v < -kBig ? -kBig : v > kBig ? kBig : v;
    P[q] = ok ? -c : outside;
  }
  const float cap = width / h;
  alignas(64) int32_t on[kBandVoxels];  // 32-bit like the floats, so that one vector width fits all
  for (int z = 0; z < kLeaf; ++z)
    for (int y = 0; y < kLeaf; ++y) {
      const float* __restrict c = P + (z + 1) * kSz + (y + 1) * kSy + 1;
      float* __restrict d_out = distance + (z * kLeaf + y) * kLeaf;
      int32_t* __restrict a_out = on + (z * kLeaf + y) * kLeaf;
      for (int x = 0; x < kLeaf; ++x) {
        const float v = c[x];
        const bool neg = v < 0;
        const float xm = c[x - kSx], xp = c[x + kSx], ym = c[x - kSy], yp = c[x + kSy], zm = c[x - kSz],
                    zp = c[x + kSz];
        const float gx = 0.5f * (xp - xm), gy = 0.5f * (yp - ym), gz = 0.5f * (zp - zm);
        const float g2 = gx * gx + gy * gy + gz * gz;
        // The nearest crossing along an axis: v / (v - n) is smallest for the neighbour n of
        // the other sign with the largest |n|, so one quotient does (none: no crossing).
        const float av = std::fabs(v);
        // |n| of each neighbour across a sign change, -1 for the others.
        const float cxm = (xm < 0) != neg ? std::fabs(xm) : -1.0f, cxp = (xp < 0) != neg ? std::fabs(xp) : -1.0f;
        const float cym = (ym < 0) != neg ? std::fabs(ym) : -1.0f, cyp = (yp < 0) != neg ? std::fabs(yp) : -1.0f;
        const float czm = (zm < 0) != neg ? std::fabs(zm) : -1.0f, czp = (zp < 0) != neg ? std::fabs(zp) : -1.0f;
        const float far = std::max(std::max(std::max(cxm, cxp), std::max(cym, cyp)), std::max(czm, czp));
        const float t = av / (av + far);  // av + far > 0 across a sign change, else unused
        const float q = av / std::sqrt(g2);  // inf or NaN where the gradient is 0: cap
        float dist = (g2 > 0) & (q < cap) ? q : cap;
        // (Both quotients appear in the conditions, so the compiler computes them in every
        // lane rather than branch around a division.)
        dist = ((far >= 0) & (t < dist) ? t : dist) * h;
        const bool a = dist < width;
        const float m = a ? dist : width;
        d_out[x] = neg ? -m : m;
        a_out[x] = a;
      }
    }
  long inside = 0;
  for (int q = 0; q < kBandVoxels; ++q) {
    active[q] = uint8_t(on[q]);
    inside += distance[q] < 0;
  }
  return inside;
}

// Any block: clipped at the grid's far faces, an apron outside the grid (one-sided
// differences there; the outside beyond closes the object), or seeds only.
long general(const BoxBlock& b, const int n[3], float width, float h, bool seeds_only, float* distance,
             uint8_t* active) {
  alignas(64) float P[kPadded];
  alignas(64) uint8_t in_grid[kPadded];
  const float outside = width;
  const int pi = b.ni + 2, pj = b.nj + 2, pk = b.nk + 2;
  for (int c = 0; c < pk; ++c) {
    const int k = b.k0 - 1 + c;
    for (int bj = 0; bj < pj; ++bj) {
      const int j = b.j0 - 1 + bj;
      const bool row_in = k >= 0 && k < n[2] && j >= 0 && j < n[1];
      const int src = (c * pj + bj) * pi;
      for (int a = 0; a < pi; ++a) {
        const int i = b.i0 - 1 + a;
        const bool in = row_in && i >= 0 && i < n[0];
        const float f = b.f[src + a];
        const bool bad = b.error[src + a] || !std::isfinite(f);
        const int dst = c * kSz + bj * kSy + a * kSx;
        P[dst] = !in || bad ? outside : -std::clamp(f, -kBig, kBig);
        in_grid[dst] = in;
      }
    }
  }
  const float cap = width / h;
  const int stride[3] = {kSx, kSy, kSz};
  std::fill(distance, distance + kBandVoxels, width);  // voxels beyond the grid: outside
  std::fill(active, active + kBandVoxels, uint8_t(0));
  long inside = 0;
  for (int z = 0; z < b.nk; ++z)
    for (int y = 0; y < b.nj; ++y)
      for (int x = 0; x < b.ni; ++x) {
        const int q = (z + 1) * kSz + (y + 1) * kSy + (x + 1) * kSx;
        const float v = P[q];
        const bool neg = v < 0;
        inside += neg;
        float g2 = 0, t = std::numeric_limits<float>::infinity();
        for (int s : stride) {
          const float vm = P[q - s], vp = P[q + s];
          const bool rm = in_grid[q - s], rp = in_grid[q + s];
          if ((vm < 0) != neg) t = std::min(t, v / (v - vm));
          if ((vp < 0) != neg) t = std::min(t, v / (v - vp));
          const float g = rm && rp ? 0.5f * (vp - vm) : rp ? vp - v : rm ? v - vm : 0.0f;
          g2 += g * g;
        }
        float dist = cap;
        if (!seeds_only || std::isfinite(t)) {
          dist = g2 > 0 ? std::fabs(v) / std::sqrt(g2) : cap;
          dist = std::min({dist, t, cap});
        }
        dist *= h;
        const int pos = (z * kLeaf + y) * kLeaf + x;
        const bool a = dist < width;
        distance[pos] = neg ? -(a ? dist : width) : (a ? dist : width);
        active[pos] = a;
      }
  return inside;
}

}  // namespace

long band_distances(const BoxBlock& b, const int n[3], float width, float h, bool seeds_only, float* distance,
                    uint8_t* active) {
  const bool whole = b.ni == kLeaf && b.nj == kLeaf && b.nk == kLeaf && b.i0 >= 1 && b.j0 >= 1 && b.k0 >= 1 &&
                     b.i0 + kLeaf < n[0] && b.j0 + kLeaf < n[1] && b.k0 + kLeaf < n[2];
  if (whole && !seeds_only) return interior(b, width, h, distance, active);
  return general(b, n, width, h, seeds_only, distance, active);
}

}  // namespace hfx::vdb
