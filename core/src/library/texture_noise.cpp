// Solid noise for texturing: Perlin's noise (hfA_NoiseP) and turbulence (hfA_Turbulence)
// (Gardner's series, hfA_NoiseG, is in texture_math.h).
//
// The original filled Perlin's gradient tables from rand() seeded by the clock, so its values
// changed from run to run. hfx uses Ken Perlin's "Improved Noise" (SIGGRAPH 2002) with the
// fixed permutation he published with it: the same numbers on every machine and every run.
#include <cmath>

#include "kernels.h"
#include "lanes.h"
#include "texture.h"

namespace hfx::lib::tex {
namespace {

// Ken Perlin's reference permutation of 0..255 ("Improved Noise", 2002).
constexpr unsigned char kPerm[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103, 30,  69,  142,
    8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203,
    117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175, 74,  165,
    71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,
    55,  46,  245, 40,  244, 102, 143, 54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,
    18,  169, 200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250,
    124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,  182, 189,
    28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,  228, 251, 34,
    242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,
    181, 199, 106, 157, 184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114,
    67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};

inline int perm(int i) { return kPerm[i & 255]; }

inline double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
inline double mix(double t, double a, double b) { return a + t * (b - a); }

// The dot product of (x, y, z) with one of Perlin's 12 edge gradients (16 with repeats).
inline double grad(int hash, double x, double y, double z) {
  const int h = hash & 15;
  const double u = h < 8 ? x : y;
  const double v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
  return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

// The lattice cell of c modulo 256 and the offset inside it, for any finite c (no int
// overflow for huge coordinates).
inline int cell(double c, double& frac) {
  const double fl = std::floor(c);
  frac = c - fl;
  double m = std::fmod(fl, 256.0);
  if (m < 0) m += 256.0;
  return static_cast<int>(m);
}


}  // namespace

std::span<const unsigned char, 256> perlin_permutation() { return std::span<const unsigned char, 256>(kPerm); }

double perlin(double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return 0;
  const int X = cell(x, x), Y = cell(y, y), Z = cell(z, z);
  const double u = fade(x), v = fade(y), w = fade(z);
  const int A = perm(X) + Y, AA = perm(A) + Z, AB = perm(A + 1) + Z;
  const int B = perm(X + 1) + Y, BA = perm(B) + Z, BB = perm(B + 1) + Z;
  return mix(w,
             mix(v, mix(u, grad(perm(AA), x, y, z), grad(perm(BA), x - 1, y, z)),
                 mix(u, grad(perm(AB), x, y - 1, z), grad(perm(BB), x - 1, y - 1, z))),
             mix(v, mix(u, grad(perm(AA + 1), x, y, z - 1), grad(perm(BA + 1), x - 1, y, z - 1)),
                 mix(u, grad(perm(AB + 1), x, y - 1, z - 1), grad(perm(BB + 1), x - 1, y - 1, z - 1))));
}

double perlin01(double x, double y, double z) {
  const double n = 0.5 * (1 + perlin(x, y, z));
  return n < 0 ? 0 : n > 1 ? 1 : n;  // guards the documented [0, 1] against any excursion of P
}

// hfA_NoiseP(x): Perlin noise at (x1, x2, x3), in [0, 1] (0.5 on the integer lattice).
double noise_p(Arg* a, Status&) {
  if (!has(a[0], 3)) return kSentinel;
  const double* x = a[0].data;
  return perlin01(x[0], x[1], x[2]);
}

// hfA_Turbulence(x, freq) = sum over f = freq, freq/2, freq/4, ... while f >= 1 of
// |2 NoiseP(f x) - 1| / f; 0 when freq < 1; in [0, 2).
double turbulence(Arg* a, Status&) {
  if (!has(a[0], 3)) return kSentinel;
  const double* x = a[0].data;
  double freq = a[1].value;
  if (!std::isfinite(freq)) return 0;
  double sum = 0;
  for (; freq >= 1; freq *= 0.5) sum += std::fabs(2 * perlin01(freq * x[0], freq * x[1], freq * x[2]) - 1) / freq;
  return sum;
}

// The batched forms (lanes.h): the kernels above inlined into a loop over the lanes.
HFX_LANES_KERNEL(noise_p, Guard::Texture)
HFX_LANES_KERNEL(turbulence, Guard::Texture)

}  // namespace hfx::lib::tex
