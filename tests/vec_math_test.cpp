// The float lanes' vector math (core/src/eval/vec_math.h) against libm: each function over
// a wide random sweep (every binade of float, both signs) and the special values (zeros,
// denormals, huge, Inf, NaN, the range-reduction limits), in ULPs of the float result
// against libm's double function rounded to float; then the batch evaluator's float ops
// against the scalar reference (values within an ULP, same NaN-ness and errors).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <iterator>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include "hfx/batch.h"
#include "test_util.h"

#define HFX_BATCH_NS vec_math_test
#include "eval/vec_math.h"

using namespace hfx;
using namespace hfx::test;
namespace vm = hfx::vec_math_test::vm;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();

// The distance of two floats in ULPs (0 for equal values, also +0 / -0; huge for NaN).
int64_t ulps(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b) ? 0 : INT64_MAX;
  auto order = [](float f) {
    int32_t i;
    std::memcpy(&i, &f, 4);
    return i < 0 ? int64_t(INT32_MIN) - i : int64_t(i);
  };
  return std::llabs(order(a) - order(b));
}

// Floats spread over every binade from the smallest denormal to FLT_MAX, both signs,
// plus the special values and the values around the functions' thresholds.
std::vector<float> sweep(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> any_bits(0, 0x7f7fffffu);  // finite, non-negative
  std::vector<float> v;
  for (size_t i = 0; i < n; ++i) {
    uint32_t b = any_bits(rng) | (i % 2 ? 0x80000000u : 0u);
    float f;
    std::memcpy(&f, &b, 4);
    v.push_back(f);
  }
  std::uniform_real_distribution<float> near(-30, 30);  // where models live
  for (size_t i = 0; i < n; ++i) v.push_back(near(rng));
  const float specials[] = {0.0f, -0.0f, 1e-45f, -1e-45f, 1e-40f, 1.17549435e-38f, 1e-20f, 1e-8f, 0.5f, -0.5f,
                            0.41421356f, 2.41421356f, 1.0f, -1.0f, 1.5707964f, 3.1415927f, -3.1415927f,
                            4.712389f, 88.72f, 88.73f, -103.9f, -104.0f, 89.5f, 200.0f, -200.0f, 700.0f,
                            1e6f, 0x1p20f, -0x1p20f, 1e30f, 3.4028235e38f, -3.4028235e38f, kInf, -kInf, kNaN};
  for (float f : specials) v.push_back(f), v.push_back(std::nextafter(f, kInf)), v.push_back(std::nextafter(f, -kInf));
  // floats next to multiples of pi/2 (where sin and cos are smallest)
  for (int k = 1; k < 200000; k += 37) {
    float f = static_cast<float>(k * 1.5707963267948966);
    v.push_back(f), v.push_back(std::nextafter(f, kInf)), v.push_back(std::nextafter(f, -kInf));
  }
  return v;
}

struct Report {
  int64_t max_ulps = 0;
  size_t compared = 0, inexact = 0;
  float worst = 0;
};

// fast(x) against libm's double function rounded to float, for the x in `xs` that `use`.
Report compare(const char* name, const std::vector<float>& xs, const std::function<float(float)>& fast,
               const std::function<double(double)>& ref) {
  Report r;
  for (float x : xs) {
    const float want = static_cast<float>(ref(x)), got = fast(x);
    EXPECT_EQ(std::isnan(want), std::isnan(got)) << name << "(" << x << ") = " << got << ", libm " << want;
    if (!std::isnan(want)) {
      EXPECT_EQ(std::signbit(want), std::signbit(got)) << name << "(" << x << ") sign";
    }
    const int64_t u = ulps(got, want);
    ++r.compared;
    r.inexact += u != 0;
    if (u > r.max_ulps) r.max_ulps = u, r.worst = x;
  }
  std::cout << name << ": " << r.compared << " values, max " << r.max_ulps << " ULP (at " << r.worst << "), "
            << r.inexact << " differ from libm's double result rounded to float\n";
  EXPECT_LE(r.max_ulps, 1) << name << " at " << r.worst;
  return r;
}

}  // namespace

TEST(VecMath, SinCosWithinAnUlpOfLibm) {
  std::vector<float> xs;
  for (float x : sweep(400000, 1))
    if (!(std::fabs(x) > vm::kTrigMax)) xs.push_back(x);  // beyond: libm for the batch
  compare("sin", xs, [](float x) { return vm::sincos_f(x, 0); }, [](double x) { return std::sin(x); });
  compare("cos", xs, [](float x) { return vm::sincos_f(x, 1); }, [](double x) { return std::cos(x); });
}

TEST(VecMath, ExpLogWithinAnUlpOfLibm) {
  const std::vector<float> xs = sweep(400000, 2);
  compare("exp", xs, vm::exp_f, [](double x) { return std::exp(x); });
  std::vector<float> pos;
  for (float x : xs)
    if (vm::log_regular(x)) pos.push_back(x);
  compare("log", pos, [](float x) { return vm::log_f(x, false); }, [](double x) { return std::log(x); });
  compare("log10", pos, [](float x) { return vm::log_f(x, true); }, [](double x) { return std::log10(x); });
}

TEST(VecMath, AtanAndHyperbolicWithinAnUlpOfLibm) {
  const std::vector<float> xs = sweep(400000, 3);
  compare("atan", xs, vm::atan_f, [](double x) { return std::atan(x); });
  compare("sinh", xs, vm::sinh_f, [](double x) { return std::sinh(x); });
  compare("cosh", xs, vm::cosh_f, [](double x) { return std::cosh(x); });
  compare("tanh", xs, vm::tanh_f, [](double x) { return std::tanh(x); });
}

TEST(VecMath, PowAndAtan2WithinAnUlpOfLibm) {
  const std::vector<float> xs = sweep(200000, 4), ys = sweep(200000, 5);
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> exponent(-8, 8), base(0, 4);
  Report pw, at;
  int64_t pmax = 0, amax = 0;
  size_t pin = 0, ain = 0, pn = 0, an = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    // pow: random bases with random exponents, and the sweep's pairs
    for (int k = 0; k < 2; ++k) {
      const float x = k ? std::fabs(xs[i]) : base(rng), y = k ? ys[i] : exponent(rng);
      if (!(vm::log_regular(x) && vm::finite(y))) continue;
      const float want = static_cast<float>(std::pow(double(x), double(y))), got = vm::pow_f(x, y);
      const int64_t u = ulps(got, want);
      ASSERT_FALSE(std::isnan(got)) << "pow(" << x << ", " << y << ")";
      pmax = std::max(pmax, u), pin += u != 0, ++pn;
      EXPECT_LE(u, 1) << "pow(" << x << ", " << y << ") = " << got << ", libm " << want;
      if (std::fabs(y) <= vm::kPowSmallY) {  // the unclamped variant gives the same bits
        EXPECT_EQ(ulps(vm::pow_small_f(x, y), got), 0) << "pow_small(" << x << ", " << y << ")";
      }
    }
    const float y = xs[i], x = ys[i];
    if (!vm::atan2_regular(y, x)) continue;
    const float want = static_cast<float>(std::atan2(double(y), double(x))), got = vm::atan2_f(y, x);
    const int64_t u = ulps(got, want);
    amax = std::max(amax, u), ain += u != 0, ++an;
    EXPECT_LE(u, 1) << "atan2(" << y << ", " << x << ") = " << got << ", libm " << want;
  }
  std::cout << "pow: " << pn << " values, max " << pmax << " ULP, " << pin << " differ from libm's double result rounded to float\n"
            << "atan2: " << an << " values, max " << amax << " ULP, " << ain << " differ from libm's double result rounded to float\n";
  EXPECT_GT(pn, xs.size());
  EXPECT_GT(an, xs.size() / 2);
}

// A batch whose exponents are all one small integer: products in double, within an ULP of
// libm everywhere (overflow to Inf and underflow to 0 included) and closer than e^(k ln x).
TEST(VecMath, PowOfAUniformSmallIntegerExponentMultiplies) {
  const std::vector<float> xs = sweep(20000, 7);
  constexpr int nv = 256;
  std::vector<float> a(nv), b(nv), d(nv);
  size_t n_values = 0, differ = 0;
  for (int k = -vm::kPowIntMax; k <= vm::kPowIntMax; ++k) {
    if (k == 0) continue;
    for (size_t start = 0; start < xs.size(); start += nv) {
      const int n = static_cast<int>(std::min<size_t>(nv, xs.size() - start));
      for (int i = 0; i < nv; ++i) a[i] = i < n ? xs[start + i] : 1.0f, b[i] = static_cast<float>(k);
      int got_k = 0;
      ASSERT_TRUE(vm::uniform_small_int(b.data(), n, got_k));
      ASSERT_EQ(got_k, k);
      vm::pow_lanes(a.data(), b.data(), d.data(), n, nv, [](float p, float q) { return std::pow(p, q); });
      for (int i = 0; i < n; ++i) {
        if (!vm::log_regular(a[i])) {  // negative, zero, Inf, NaN: powf's value
          EXPECT_EQ(ulps(d[i], std::pow(a[i], static_cast<float>(k))), 0) << "pow(" << a[i] << ", " << k << ")";
          continue;
        }
        const float want = static_cast<float>(std::pow(double(a[i]), double(k)));
        const int64_t u = ulps(d[i], want);
        EXPECT_LE(u, 1) << "pow(" << a[i] << ", " << k << ") = " << d[i] << ", libm " << want;
        ++n_values, differ += u != 0;
      }
    }
  }
  std::cout << "pow with integer exponents: " << n_values << " values, " << differ
            << " differ from libm's double result rounded to float\n";
  EXPECT_LT(differ, n_values / 10000);
  // not uniform, not an integer, too large, zero: the general path (e^(y ln x))
  int k = 0;
  b.assign(nv, 3.0f);
  b[5] = 3.5f;
  EXPECT_FALSE(vm::uniform_small_int(b.data(), nv, k));
  EXPECT_TRUE(vm::uniform_small_int(b.data(), 5, k));  // lanes past n do not count
  for (float e : {2.5f, 9.0f, -9.0f, 0.0f, -0.0f, kNaN, kInf}) {
    b.assign(nv, e);
    EXPECT_FALSE(vm::uniform_small_int(b.data(), nv, k)) << e;
  }
}

// The loops: libm where the fast path does not apply, results correct when d is an operand.
TEST(VecMath, LanesFallBackToLibmAndAllowInPlace) {
  constexpr int n = 37, nv = 48;
  std::vector<float> a(nv), b(nv), d(nv);
  for (int i = 0; i < nv; ++i) a[i] = 0.25f * (i - 20), b[i] = 0.5f * (i - 10);
  a[3] = kNaN, a[5] = -kInf, a[7] = kInf, a[9] = 0.0f, a[11] = -0.0f, b[13] = kNaN, b[15] = kInf, b[17] = 0.0f;
  std::vector<float> x = a;
  vm::pow_lanes(x.data(), b.data(), x.data(), n, nv, [](float p, float q) { return std::pow(p, q); });
  for (int i = 0; i < n; ++i) {
    const float want = std::pow(a[i], b[i]);
    EXPECT_TRUE(ulps(x[i], want) <= 1) << "pow(" << a[i] << ", " << b[i] << ") = " << x[i] << ", powf " << want;
  }
  // exponents within kPowSmallY: the loop without the clamp
  std::vector<float> small(nv);
  for (int i = 0; i < nv; ++i) small[i] = std::isfinite(b[i]) ? 0.25f * (i - 24) : b[i];
  x = a;
  vm::pow_lanes(x.data(), small.data(), x.data(), n, nv, [](float p, float q) { return std::pow(p, q); });
  for (int i = 0; i < n; ++i) {
    const float want = std::pow(a[i], small[i]);
    EXPECT_TRUE(ulps(x[i], want) <= 1) << "pow(" << a[i] << ", " << small[i] << ") = " << x[i] << ", powf " << want;
  }
  x = b;
  vm::atan2_lanes(a.data(), x.data(), x.data(), n, nv, [](float p, float q) { return std::atan2(p, q); });
  for (int i = 0; i < n; ++i) {
    const float want = std::atan2(a[i], b[i]);
    EXPECT_TRUE(ulps(x[i], want) <= 1) << "atan2(" << a[i] << ", " << b[i] << ") = " << x[i] << ", atan2f " << want;
  }
  x = a;
  vm::log_lanes(x.data(), x.data(), n, nv, false, [](float p) { return p <= 0 ? 0.0f : float(std::log(double(p))); });
  for (int i = 0; i < n; ++i) {
    const float want = a[i] <= 0 ? 0.0f : float(std::log(double(a[i])));
    EXPECT_TRUE(ulps(x[i], want) <= 1) << "log(" << a[i] << ") = " << x[i];
  }
  // sin/cos: a huge argument among the points hands the whole batch back to libm
  EXPECT_TRUE(vm::sincos_lanes(a.data(), d.data(), n, nv, 0));
  a[30] = 3e7f;
  EXPECT_FALSE(vm::sincos_lanes(a.data(), d.data(), n, nv, 0));
  a[30] = 0, a[40] = 3e7f;  // padding lanes do not count
  EXPECT_TRUE(vm::sincos_lanes(a.data(), d.data(), n, nv, 0));
}

// Through the float batch: every vectorised op against the scalar reference at points that
// include zeros, huge, tiny and negative values.
TEST(VecMath, FloatBatchOpsAgreeWithScalar) {
  const char* bodies[] = {"sin(x[1])",  "cos(x[1])",  "exp(x[1])",         "log(x[1])",  "logd(x[1])",
                          "atan(x[1])", "sinh(x[1])", "atan2(x[1], x[2])", "cosh(x[1])", "tanh(x[1])",
                          "x[1] ^ x[2]", "x[2] ^ 0.375"};
  std::vector<double> pts;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-10, 10);
  const double edge[] = {0, -0.0, 1e-30, -1e-30, 1e30, -1e30, 3e7, -3e7, 100, -100, 1, -1};
  for (double e : edge)
    for (double f : edge) pts.insert(pts.end(), {e, f, u(rng)});
  for (int i = 0; i < 600; ++i) pts.insert(pts.end(), {u(rng), u(rng), u(rng)});
  const size_t n = pts.size() / 3;
  int checked = 0;
  for (const char* body : bodies) {
    Compiled c = compile_text(std::string("my_model(x[3], a[1]) { my_model = ") + body + "; }");
    ASSERT_TRUE(c.tape) << c.messages;
    std::vector<std::vector<float>> xs(3, std::vector<float>(n));
    for (size_t p = 0; p < n; ++p)
      for (int k = 0; k < 3; ++k) xs[k][p] = static_cast<float>(pts[p * 3 + k]);
    const float* xp[3] = {xs[0].data(), xs[1].data(), xs[2].data()};
    std::vector<float> f(n);
    std::vector<int32_t> errors(n);
    std::vector<const char*> messages(n);
    BatchEvaluator<float> batch(c.tape);
    batch.eval(n, xp, nullptr, f.data(), nullptr, errors.data(), messages.data());
    ScalarEvaluator scalar(c.tape);
    for (size_t p = 0; p < n; ++p) {
      const double x[3] = {xs[0][p], xs[1][p], xs[2][p]};  // the float points, exactly
      double fs = 0;
      RuntimeError err;
      const bool ok = scalar.eval(x, nullptr, &fs, nullptr, &err);
      EXPECT_EQ(ok, errors[p] == kBatchOk) << body << " at " << x[0] << ", " << x[1] << ": " << err.message;
      if (!ok || errors[p] != kBatchOk) {  // a domain error, or NaN (kBatchNaN): the same message
        EXPECT_EQ(err.message, messages[p] ? messages[p] : "") << body << " at " << x[0] << ", " << x[1];
        continue;
      }
      // one rounding to float of the scalar's value, plus an ULP for the float path
      EXPECT_LE(ulps(f[p], static_cast<float>(fs)), 2) << body << " at " << x[0] << ", " << x[1] << ", " << x[2]
                                                       << ": " << f[p] << " vs " << fs;
      ++checked;
    }
  }
  EXPECT_GT(checked, 4000);
}

// Every SIMD level gives the portable level's bits for the vectorised ops, special points
// included (tests/simd_test.cpp does the same for the corpus models).
TEST(VecMath, EveryLevelGivesTheSameBits) {
  const SimdLevel saved = batch_simd_level();
  const char* bodies[] = {"sin(x[1]) + cos(x[2])", "exp(x[1]) - log(x[2]) + logd(x[3])", "atan(x[1]) * atan2(x[2], x[3])",
                          "sinh(x[1]) + cosh(x[2]) * tanh(x[3])", "x[1] ^ x[2] + x[3] ^ 1.5"};
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-12, 12);
  const float edge[] = {0.0f, -0.0f, 1e-40f, 1e30f, -1e30f, 3e7f, 88.8f, -104.0f, kInf, -kInf, kNaN};
  const size_t n = 777;
  std::vector<std::vector<float>> xs(3, std::vector<float>(n));
  for (size_t p = 0; p < n; ++p)
    for (int k = 0; k < 3; ++k) xs[k][p] = p % 5 == 0 ? edge[(p / 5 + k) % std::size(edge)] : u(rng);
  const float* xp[3] = {xs[0].data(), xs[1].data(), xs[2].data()};
  int compared = 0;
  for (const char* body : bodies) {
    Compiled c = compile_text(std::string("my_model(x[3], a[1]) { my_model = ") + body + "; }");
    ASSERT_TRUE(c.tape) << c.messages;
    auto run_at = [&](SimdLevel level, std::vector<float>& f, std::vector<int32_t>& errors) {
      set_batch_simd_level(level);
      BatchEvaluator<float> batch(c.tape);
      batch.eval(n, xp, nullptr, f.data(), nullptr, errors.data());
    };
    std::vector<float> f0(n), f1(n);
    std::vector<int32_t> e0(n), e1(n);
    run_at(SimdLevel::Portable, f0, e0);
    for (SimdLevel level : {SimdLevel::Avx2, SimdLevel::Avx512}) {
      if (!simd_level_supported(level)) continue;
      run_at(level, f1, e1);
      EXPECT_EQ(std::memcmp(f0.data(), f1.data(), n * sizeof(float)), 0) << body << " at " << simd_level_name(level);
      EXPECT_EQ(e0, e1) << body << " at " << simd_level_name(level);
      ++compared;
    }
  }
  set_batch_simd_level(saved);
  if (compared == 0) GTEST_SKIP() << "this CPU has only the portable level";
}
