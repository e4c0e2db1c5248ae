// Branch-free sin, cos, exp, log, pow, atan, atan2, sinh, cosh and tanh for the float
// lanes of the batch evaluator: plain C++ loops that gcc vectorises at every instruction-set
// level, instead of libm called lane by lane.
//
// Each function takes a float, computes in double (Cody-Waite range reduction, polynomials
// with truncation errors below 2^-44 relative) and rounds once to float, so the result is
// almost always the correctly rounded float (vec_math_test.cpp measures it against libm).
// Only + - * / and bit operations are used, and -ffp-contract=off (core/CMakeLists.txt):
// every level gives the same bits. Points the fast path does not cover (sin/cos arguments
// beyond 2^20, pow and atan2 of zeros, negatives, infinities and NaNs, log of non-positive
// or non-finite values) go through libm as before, per batch or per lane (*_lanes below).
//
// Vectorising with gcc 12 and -ftrapping-math takes two habits: a ?: whose operands are
// computed is not if-converted (they could trap), and a double comparison cannot become
// a 64-bit mask at SSE2. So every decision is a float comparison made into a 32-bit bit
// select (sel) or a 0/1 factor (a * c + b * (1 - c) is exact for finite a, b).
//
// Like batch_run.h this is included once per level inside HFX_BATCH_NS, and everything is
// in that namespace, so the levels share no weak symbol (tests/simd_symbols.sh).
//
//   for (int i = 0; i < nv; ++i) d[i] = vm::atan_f(a[i]);
#pragma once
#include <cstddef>
#include <cstdint>
#include <iterator>

#ifndef HFX_BATCH_NS
#error "define HFX_BATCH_NS before including vec_math.h"
#endif

namespace hfx::HFX_BATCH_NS::vm {

#define HFX_VM inline __attribute__((always_inline))

HFX_VM uint64_t bits(double x) { return __builtin_bit_cast(uint64_t, x); }
HFX_VM double as_double(uint64_t u) { return __builtin_bit_cast(double, u); }
HFX_VM uint32_t bits(float x) { return __builtin_bit_cast(uint32_t, x); }
HFX_VM float as_float(uint32_t u) { return __builtin_bit_cast(float, u); }
HFX_VM float fabs_f(float x) { return as_float(bits(x) & 0x7fffffffu); }
// c ? a : b as a bit select (see above).
HFX_VM float sel(bool c, float a, float b) {
  const uint32_t m = 0u - static_cast<uint32_t>(c);
  return as_float((bits(a) & m) | (bits(b) & ~m));
}
// x with the sign of `sign` flipped in (for odd functions computed on |x|).
HFX_VM float with_sign_of(float x, float sign) { return as_float(bits(x) ^ (bits(sign) & 0x80000000u)); }
HFX_VM float to_float(double x) { return static_cast<float>(x); }
// |x| < inf, false for NaN.
HFX_VM bool finite(float x) { return fabs_f(x) < __builtin_inff(); }

// x + kRound - kRound is x rounded to the nearest integer for |x| < 2^51, and the low bits
// of x + kRound are that integer in two's complement.
constexpr double kRound = 0x1.8p52;

// pi/2 = kPio2a + kPio2b + kPio2c: kPio2a has 29 significant bits and kPio2b 24, so that
// n * kPio2a and n * kPio2b are exact for |n| < 2^24.
constexpr double kPio2 = 0x1.921fb54442d18p+0;
constexpr double kPio2a = __builtin_bit_cast(double, __builtin_bit_cast(uint64_t, kPio2) & ~((1ull << 24) - 1));
constexpr double kPio2b = kPio2 - kPio2a;
constexpr double kPio2c = 0x1.1a62633145c07p-54;  // pi/2 - kPio2
constexpr double kPio4 = 0x1.921fb54442d18p-1;
constexpr double kPi = 0x1.921fb54442d18p+1;
constexpr double k2OverPi = 0x1.45f306dc9c883p-1;
// sin/cos reduce accurately for |x| <= kTrigMax (|n| < 2^20); beyond it, libm.
constexpr float kTrigMax = 0x1p20f;

// ln 2 = kLn2a + kLn2b + kLn2c, kLn2a with 37 significant bits (n * kLn2a exact, |n| < 2^16).
constexpr double kLn2 = 0x1.62e42fefa39efp-1;
constexpr double kLn2a = __builtin_bit_cast(double, __builtin_bit_cast(uint64_t, kLn2) & ~((1ull << 16) - 1));
constexpr double kLn2b = kLn2 - kLn2a;
constexpr double kLn2c = 0x1.abc9e3b39803fp-56;  // ln 2 - kLn2
constexpr double kLog2e = 0x1.71547652b82fep+0;
constexpr double kInvLn10 = 0x1.bcb7b1526e50ep-2;

// c[0] z^(N-1) + ... + c[N-1] by Horner's rule, one rounding per step (the tables' negative
// coefficients make p z + (-c), which is exactly p z - c).
template <size_t N>
HFX_VM double horner(double z, const double (&c)[N]) {
  double p = c[0];
  for (size_t i = 1; i < N; ++i) p = p * z + c[i];
  return p;
}

// The polynomials' coefficients, highest power first (the fits are described where they
// are used: exp_d, log_d, atan_poly, sinh_small).
inline constexpr double kExpCoeffs[] = {
    0x1.72e12251fbba7p-19, 0x1.a17e155a6e44ap-16, 0x1.a01994b1f8691p-13, 0x1.6c162b9926943p-10,
    0x1.11111123c4d3fp-7, 0x1.55555588c80e5p-5, 0x1.5555555550d6ap-3, 0x1.ffffffffe744fp-2,
    0x1.0000000000006p+0, 0x1.000000000003dp+0};
inline constexpr double kLogCoeffs[] = {
    0x1.9194763aed89dp-4, 0x1.c620d3d63aee4p-4, 0x1.2494386cc53a1p-3, 0x1.9999962b4ed07p-3,
    0x1.5555555671929p-2, 0x1.fffffffffff12p-1};
inline constexpr double kAtanCoeffs[] = {
    -0x1.9ec1ac1391c13p-6, 0x1.9b9e37b2f1638p-5, -0x1.0a7bc4dc65f3bp-4, 0x1.3a4ec8d3a6dbap-4,
    -0x1.744e9f942507ep-4, 0x1.c71bca91633a8p-4, -0x1.249246f634ea7p-3, 0x1.999999922b9c0p-3,
    -0x1.5555555550687p-2, 0x1.ffffffffffff7p-1};
inline constexpr double kSinhCoeffs[] = {
    1.0 / 6227020800.0, 1.0 / 39916800.0, 1.0 / 362880.0, 1.0 / 5040.0, 1.0 / 120.0, 1.0 / 6.0};

// sin(r), cos(r) for |r| <= pi/4 (a little more is fine): Taylor to r^13 and r^14, whose
// truncation is below 2^-44 relative: sin r = r (1 + z S(z)) and cos r = 1 - z C(z), z = r^2.
// Both are computed as u = 1 + z P(z) with P's coefficients chosen per lane — S with a
// leading 0, or -C — and sin = r u, which is bit for bit the two separate polynomials
// (0 z + c = c; negating every coefficient negates each Horner step exactly) at half the
// work. sin as r u keeps the sign of a zero.
inline constexpr double kSinCoeffs[] = {
    0.0, 1.0 / 6227020800.0, -1.0 / 39916800.0, 1.0 / 362880.0, -1.0 / 5040.0, 1.0 / 120.0, -1.0 / 6.0};
inline constexpr double kCosCoeffsNegated[] = {
    -1.0 / 87178291200.0, 1.0 / 479001600.0, -1.0 / 3628800.0, 1.0 / 40320.0, -1.0 / 720.0, 1.0 / 24.0, -0.5};
static_assert(sizeof kSinCoeffs == sizeof kCosCoeffsNegated);

// m ? a : b for a mask m of all ones or all zeros.
HFX_VM double sel64(uint64_t m, double a, double b) { return as_double((bits(a) & m) | (bits(b) & ~m)); }

// sin(x) (quarter 0) or cos(x) = sin(x + pi/2) (quarter 1) for |x| <= kTrigMax; NaN and
// infinities give NaN.
HFX_VM float sincos_f(float xf, uint64_t quarter) {
  const double x = xf;
  const double k = x * k2OverPi + kRound;
  const double n = k - kRound;
  const uint64_t q = bits(k) + quarter;  // the quadrant in the low two bits
  double r = x - n * kPio2a;             // exact (Sterbenz)
  r = r - n * kPio2b;
  r = r - n * kPio2c;
  const uint64_t odd = 0 - (q & 1);  // all ones in quadrants 1 and 3: the cosine
  const double z = r * r;
  double p = sel64(odd, kCosCoeffsNegated[0], kSinCoeffs[0]);
  for (size_t i = 1; i < std::size(kSinCoeffs); ++i) p = p * z + sel64(odd, kCosCoeffsNegated[i], kSinCoeffs[i]);
  const double u = 1.0 + z * p;
  const double v = u * sel64(odd, 1.0, r);
  return to_float(as_double(bits(v) ^ ((q & 2) << 62)));  // quadrants 2 and 3: negated
}

// e^x for |x| <= 700 (callers clamp: e^±200 is already Inf and 0 in float).
HFX_VM double exp_d(double x) {
  const double k = x * kLog2e + kRound;
  const double n = k - kRound;
  double r = x - n * kLn2a;  // exact
  r = r - n * kLn2b;
  r = r - n * kLn2c;  // |r| <= ln2/2: a Chebyshev fit of degree 9 (mpmath chebyfit), below 2^-46
  const double p = horner(r, kExpCoeffs);
  const double scale = as_double((bits(k) + 1023) << 52);  // 2^n, |n| <= 1010
  return p * scale;
}

// e^x for a float; NaN stays NaN, overflow gives Inf and underflow 0 (or a denormal).
HFX_VM float exp_f(float x) {
  x = sel(x < -200.0f, -200.0f, x);
  x = sel(x > 200.0f, 200.0f, x);
  return to_float(exp_d(x));
}

// ln x for a positive finite normal double (every positive float is one).
HFX_VM double log_d(double x) {
  // x = 2^e m with m in [sqrt(1/2), sqrt(2)), by integer arithmetic (musl's log): the
  // offset puts the exponent of x / sqrt(1/2) in the top bits, 2^62 keeps it positive.
  constexpr uint64_t kOff = 0x3fe6a09e667f3bcdull;  // sqrt(1/2)
  const uint64_t u = bits(x);
  const uint64_t eb = (u - kOff + (1ull << 62)) >> 52;  // e + 1024
  const double m = as_double(u - ((eb - 1024) << 52));
  const double e = as_double(0x4330000000000000ull | eb) - 0x1p52 - 1024.0;
  // ln m = 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.172; atanh(s)/s as a Chebyshev fit
  // in z = s^2 (mpmath chebyfit, 6 terms), below 2^-45
  const double f = m - 1.0, s = f / (2.0 + f), z = s * s;
  const double p = horner(z, kLogCoeffs);
  const double lnm = 2.0 * s * p;
  return e * kLn2a + (lnm + e * (kLn2b + kLn2c));
}

// The float points with a fast ln: positive and finite.
HFX_VM bool log_regular(float x) { return (x > 0.0f) & (x < __builtin_inff()); }

// ln x (log10 x when `decimal`) for a log_regular x; others give garbage, see log_lanes.
HFX_VM float log_f(float x, bool decimal) {
  const double v = log_d(sel(log_regular(x), x, 1.0f));
  return to_float(decimal ? v * kInvLn10 : v);
}

// x^y for log_regular x and finite |y| <= kPowSmallY: e^(y ln x) without the clamp
// (|y ln x| <= 6.5 * 103.3 < 700 for every positive float x).
constexpr float kPowSmallY = 6.5f;
HFX_VM float pow_small_f(float x, float y) {
  const bool regular = log_regular(x) & finite(y);
  return to_float(exp_d(static_cast<double>(sel(regular, y, 0.0f)) * log_d(sel(regular, x, 1.0f))));
}

// x^y for log_regular x and finite y: e^(y ln x), the exponent clamped to +-200 (the float
// decisions and conversions of the clamp cost about a third of the time).
HFX_VM float pow_f(float x, float y) {
  const bool regular = log_regular(x) & finite(y);
  const double v = static_cast<double>(sel(regular, y, 0.0f)) * log_d(sel(regular, x, 1.0f));
  const float vf = to_float(v);
  const float inside = sel(fabs_f(vf) <= 200.0f, 1.0f, 0.0f);
  const float limit = sel(vf > 0.0f, 200.0f, -200.0f);
  return to_float(exp_d(v * inside + static_cast<double>(limit) * (1.0f - inside)));
}

// atan(u)/u for |u| <= tan(pi/8) as a polynomial in z = u^2: a Chebyshev fit (mpmath
// chebyfit, 10 terms, |error| < 1e-15).
HFX_VM double atan_poly(double u) {
  const double z = u * u;
  const double p = horner(z, kAtanCoeffs);
  return u * p;
}

// atan(t) for t >= 0 (not NaN): t <= tan(pi/8): atan(t); t <= tan(3pi/8):
// pi/4 + atan((t - 1) / (t + 1)); beyond: pi/2 + atan(-1 / t). One division, the case
// picked by 0/1 factors. `tf` is t rounded to float, for the decisions.
HFX_VM double atan_pos(double t, float tf) {
  const bool mid = tf > 0.41421356f, high = tf > 2.41421356f;
  const double num_t = sel(high, 0.0f, 1.0f), num_1 = sel(mid, -1.0f, 0.0f);
  const double den_t = sel(mid, 1.0f, 0.0f), den_1 = sel(high, 0.0f, 1.0f);
  const double eighths = sel(mid, 1.0f, 0.0f) + sel(high, 1.0f, 0.0f);  // of pi/4
  return eighths * kPio4 + atan_poly((num_t * t + num_1) / (den_t * t + den_1));
}

// atan(x) for any float; NaN stays NaN.
HFX_VM float atan_f(float x) {
  float ax = fabs_f(x);
  ax = sel(ax > 1e30f, 1e30f, ax);  // atan is pi/2 there in float; no 0 * Inf below
  return with_sign_of(to_float(atan_pos(ax, ax)), x);
}

// The points with a fast atan2: both operands finite and non-zero.
HFX_VM bool atan2_regular(float y, float x) {
  return (fabs_f(y) > 0.0f) & finite(y) & (fabs_f(x) > 0.0f) & finite(x);
}

// atan2(y, x) for atan2_regular operands; others give garbage, see atan2_lanes.
HFX_VM float atan2_f(float y, float x) {
  const bool regular = atan2_regular(y, x);
  const float ax = sel(regular, fabs_f(x), 1.0f), ay = sel(regular, fabs_f(y), 1.0f);
  const bool steep = ay > ax;
  const double t = static_cast<double>(sel(steep, ax, ay)) / static_cast<double>(sel(steep, ay, ax));  // in (0, 1]
  double a = atan_pos(t, to_float(t));
  // steep: pi/2 - a; then x < 0: pi - a; exact 0/±1 factors
  a = static_cast<double>(sel(steep, 1.0f, 0.0f)) * kPio2 + static_cast<double>(sel(steep, -1.0f, 1.0f)) * a;
  a = static_cast<double>(sel(x < 0.0f, 1.0f, 0.0f)) * kPi + static_cast<double>(sel(x < 0.0f, -1.0f, 1.0f)) * a;
  return with_sign_of(to_float(a), y);
}

// sinh x for |x| <= 0.5: the series to x^13, below 2^-50 (e^x - e^-x cancels there).
HFX_VM double sinh_small(double x) {
  const double z = x * x;
  const double p = horner(z, kSinhCoeffs);
  return x * (1.0 + z * p);
}

// sinh |x| from e = e^|x| (|x| <= 200).
HFX_VM double sinh_abs(double ax, float axf, double e) {
  const double small = sel(axf <= 0.5f, 1.0f, 0.0f);
  return small * sinh_small(ax) + (1.0 - small) * (0.5 * e - 0.5 / e);
}

HFX_VM float sinh_f(float x) {
  const float ax = sel(fabs_f(x) > 200.0f, 200.0f, fabs_f(x));
  return with_sign_of(to_float(sinh_abs(ax, ax, exp_d(ax))), x);
}
HFX_VM float cosh_f(float x) {
  const float ax = sel(fabs_f(x) > 200.0f, 200.0f, fabs_f(x));
  const double e = exp_d(ax);
  return to_float(0.5 * e + 0.5 / e);
}
HFX_VM float tanh_f(float x) {
  const float ax = sel(fabs_f(x) > 20.0f, 20.0f, fabs_f(x));  // tanh(20) is 1 in float
  const double e = exp_d(ax);
  return with_sign_of(to_float(sinh_abs(ax, ax, e) / (0.5 * e + 0.5 / e)), x);
}

// The loops. Lanes [0, n) hold the batch's points; [n, nv) is padding that computes on
// stale values that no one reads.

// Counts the lanes i < n whose |a[i]| is finite and above `limit`.
HFX_VM int count_beyond(const float* a, int n, float limit) {
  int count = 0;
  for (int i = 0; i < n; ++i) count += (fabs_f(a[i]) > limit) & finite(a[i]);
  return count;
}

// d[i] = sin(a[i]) (quarter 0) or cos(a[i]) (quarter 1); false, and nothing written, when
// some point's argument is beyond kTrigMax (the caller then uses libm for the batch).
HFX_VM bool sincos_lanes(const float* a, float* d, int n, int nv, uint64_t quarter) {
  if (count_beyond(a, n, kTrigMax) != 0) return false;
  for (int i = 0; i < nv; ++i) d[i] = sincos_f(a[i], quarter);
  return true;
}

// The lanes that go through libm: their results are computed before the vector loop
// overwrites d, which may be one of the operands.
struct Patches {
  static constexpr int kMax = 256;  // BatchLanes<float>::kLanes
  float value[kMax];
  int lane[kMax];
  int count = 0;
  HFX_VM void apply(float* d) const {
    for (int k = 0; k < count; ++k) d[lane[k]] = value[k];
  }
};

// How many of the lanes i < n are not `regular(i)`: a vectorised count that spares the
// branchy pass over the lanes when (as usual) there are none.
template <class Regular>
HFX_VM int count_irregular(int n, Regular&& regular) {
  int count = 0;
  for (int i = 0; i < n; ++i) count += !regular(i);
  return count;
}

// d[i] = ln a[i] (log10 when `decimal`), and `scalar(a[i])` where a[i] is not log_regular.
template <class Scalar>
HFX_VM void log_lanes(const float* a, float* d, int n, int nv, bool decimal, Scalar&& scalar) {
  Patches p;
  auto regular = [&](int i) { return log_regular(a[i]); };
  if (count_irregular(n, regular) != 0)
    for (int i = 0; i < n; ++i)
      if (!regular(i)) p.value[p.count] = scalar(a[i]), p.lane[p.count++] = i;
  if (decimal) {
    for (int i = 0; i < nv; ++i) d[i] = log_f(a[i], true);
  } else {
    for (int i = 0; i < nv; ++i) d[i] = log_f(a[i], false);
  }
  p.apply(d);
}

// A small integer exponent shared by the lanes of a batch (a superellipsoid's x^4, a
// blend's x^3: pow's exponent is usually a constant): x^k as products in double by the
// binary method (x^2 exact, each further product one rounding), at most kPowIntMax so that
// every positive float's power stays within double's normal range. Its error is below
// e^(k ln x)'s and it costs a few multiplications instead of a log and an exp.
constexpr int kPowIntMax = 8;

// Whether b[i] is the same integer k, 1 <= |k| <= kPowIntMax, for every i < n.
HFX_VM bool uniform_small_int(const float* b, int n, int& k) {
  if (n <= 0) return false;
  const uint32_t first = bits(b[0]);
  uint32_t differ = 0;
  for (int i = 0; i < n; ++i) differ |= bits(b[i]) ^ first;
  const float e = b[0];
  if (differ != 0 || !(__builtin_fabsf(e) <= kPowIntMax) || e != __builtin_truncf(e) || e == 0.0f) return false;
  k = static_cast<int>(e);
  return true;
}

// x^M by the binary method in double, 1 <= M <= kPowIntMax.
template <int M>
HFX_VM double pow_int_d(double x) {
  double r = 1.0, base = x;
  bool first = true;
#pragma GCC unroll 8
  for (int e = M; e != 0; e >>= 1) {
    if (e & 1) r = first ? base : r * base, first = false;
    if (e > 1) base = base * base;
  }
  return r;
}

// d[i] = a[i]^k (1/a[i]^|k| for k < 0) for the uniform_small_int exponent k.
template <int M>
HFX_VM void pow_int_loop(const float* a, float* d, int nv, bool reciprocal) {
  if (reciprocal) {
    for (int i = 0; i < nv; ++i) d[i] = to_float(1.0 / pow_int_d<M>(a[i]));
  } else {
    for (int i = 0; i < nv; ++i) d[i] = to_float(pow_int_d<M>(a[i]));
  }
}
HFX_VM void pow_int_lanes(const float* a, float* d, int nv, int k) {
  const bool reciprocal = k < 0;
  switch (reciprocal ? -k : k) {
    case 1: pow_int_loop<1>(a, d, nv, reciprocal); break;
    case 2: pow_int_loop<2>(a, d, nv, reciprocal); break;
    case 3: pow_int_loop<3>(a, d, nv, reciprocal); break;
    case 4: pow_int_loop<4>(a, d, nv, reciprocal); break;
    case 5: pow_int_loop<5>(a, d, nv, reciprocal); break;
    case 6: pow_int_loop<6>(a, d, nv, reciprocal); break;
    case 7: pow_int_loop<7>(a, d, nv, reciprocal); break;
    default: pow_int_loop<8>(a, d, nv, reciprocal); break;
  }
}
static_assert(kPowIntMax == 8, "pow_int_lanes has a case for each exponent");

// d[i] = pow(a[i], b[i]), and `scalar(a[i], b[i])` (powf, with its special values) where
// the base is not log_regular or the exponent not finite.
template <class Scalar>
HFX_VM void pow_lanes(const float* a, const float* b, float* d, int n, int nv, Scalar&& scalar) {
  Patches p;
  auto regular = [&](int i) { return log_regular(a[i]) & finite(b[i]); };
  if (count_irregular(n, regular) != 0)
    for (int i = 0; i < n; ++i)
      if (!regular(i)) p.value[p.count] = scalar(a[i], b[i]), p.lane[p.count++] = i;
  if (int k = 0; uniform_small_int(b, n, k)) {
    pow_int_lanes(a, d, nv, k);
  } else if (count_beyond(b, n, kPowSmallY) == 0) {  // the usual exponents: no clamp needed
    for (int i = 0; i < nv; ++i) d[i] = pow_small_f(a[i], b[i]);
  } else {
    for (int i = 0; i < nv; ++i) d[i] = pow_f(a[i], b[i]);
  }
  p.apply(d);
}

// HyperFun's b^e (kernels::power) where it is e^(e ln b): b >= EPS (so no error) and e not
// within EPS above an integer (so no repeated multiplication); false, and nothing written,
// when a point is not such (the caller then runs kernels::power on the batch).
HFX_VM bool hyperfun_pow_lanes(const float* a, const float* b, float* d, int n, int nv, double eps) {
  int other = 0;
  for (int i = 0; i < n; ++i) {
    const float frac = b[i] - __builtin_floorf(b[i]);  // exact
    other += !((static_cast<double>(a[i]) >= eps) & log_regular(a[i]) & finite(b[i]) & (static_cast<double>(frac) >= eps));
  }
  if (other != 0) return false;
  if (count_beyond(b, n, kPowSmallY) == 0) {
    for (int i = 0; i < nv; ++i) d[i] = pow_small_f(a[i], b[i]);
  } else {
    for (int i = 0; i < nv; ++i) d[i] = pow_f(a[i], b[i]);
  }
  return true;
}

// d[i] = atan2(a[i], b[i]), and `scalar(a[i], b[i])` (atan2f) for zeros, infinities, NaNs.
template <class Scalar>
HFX_VM void atan2_lanes(const float* a, const float* b, float* d, int n, int nv, Scalar&& scalar) {
  Patches p;
  auto regular = [&](int i) { return atan2_regular(a[i], b[i]); };
  if (count_irregular(n, regular) != 0)
    for (int i = 0; i < n; ++i)
      if (!regular(i)) p.value[p.count] = scalar(a[i], b[i]), p.lane[p.count++] = i;
  for (int i = 0; i < nv; ++i) d[i] = atan2_f(a[i], b[i]);
  p.apply(d);
}

#undef HFX_VM

}  // namespace hfx::HFX_BATCH_NS::vm
