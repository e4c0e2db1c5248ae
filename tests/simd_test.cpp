// Every instruction-set level of the batch lane loops that this machine supports gives the
// portable level's results bit for bit (values, attributes, error codes and messages), in
// float and in double; the level can be forced and falls back when unsupported.
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "hfx/batch.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::test;

namespace {

constexpr SimdLevel kLevels[] = {SimdLevel::Portable, SimdLevel::Avx2, SimdLevel::Avx512};

// Restores the start-up level when a test ends.
struct LevelGuard {
  SimdLevel saved = batch_simd_level();
  ~LevelGuard() { set_batch_simd_level(saved); }
};

template <class T>
using Outcome = BatchOutcome<T>;

// Evaluates `tape` at the SoA points `xs` with the lane loops of `level`.
template <class T>
Outcome<T> run_at(SimdLevel level, const std::shared_ptr<const Tape>& tape, const std::vector<std::vector<double>>& xs) {
  EXPECT_EQ(set_batch_simd_level(level), level);
  const size_t n = xs[0].size();
  std::vector<std::vector<T>> xt(xs.size());
  std::vector<const T*> xp;
  for (size_t k = 0; k < xs.size(); ++k) {
    xt[k].assign(xs[k].begin(), xs[k].end());
    xp.push_back(xt[k].data());
  }
  Outcome<T> o(n, tape->s_dim);
  std::vector<T*> sp = o.s_pointers();
  BatchEvaluator<T> batch(tape);
  batch.eval(n, xp.data(), nullptr, o.f.data(), sp.empty() ? nullptr : sp.data(), o.errors.data(), o.messages.data());
  return o;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Every supported level against the portable one; returns the number of levels compared.
template <class T>
int expect_levels_agree(const std::shared_ptr<const Tape>& tape, const std::vector<std::vector<double>>& xs,
                        const std::string& what) {
  const Outcome<T> ref = run_at<T>(SimdLevel::Portable, tape, xs);
  int compared = 0;
  for (SimdLevel level : kLevels) {
    if (level == SimdLevel::Portable || !simd_level_supported(level)) continue;
    const Outcome<T> got = run_at<T>(level, tape, xs);
    const std::string where = what + " at " + simd_level_name(level) + (sizeof(T) == 4 ? " (float)" : " (double)");
    EXPECT_TRUE(same_bits(ref.f, got.f)) << where << ": F differs";
    for (size_t i = 0; i < ref.s.size(); ++i) EXPECT_TRUE(same_bits(ref.s[i], got.s[i])) << where << ": s" << i + 1;
    EXPECT_EQ(ref.errors, got.errors) << where;
    // The texts, not the pointers: a literal may exist once per object file (ASan builds).
    auto texts = [](const std::vector<const char*>& m) {
      std::vector<std::string> t;
      for (const char* p : m) t.push_back(p ? p : "(none)");
      return t;
    };
    EXPECT_EQ(texts(ref.messages), texts(got.messages)) << where;
    ++compared;
  }
  return compared;
}

std::vector<std::vector<double>> random_points(int dim, size_t n, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<std::vector<double>> xs(dim, std::vector<double>(n));
  for (auto& col : xs)
    for (double& v : col) v = u(rng);
  return xs;
}

}  // namespace

TEST(Simd, LevelNamesAndFallback) {
  LevelGuard guard;
  EXPECT_TRUE(simd_level_supported(SimdLevel::Portable));
  EXPECT_STREQ(simd_level_name(SimdLevel::Avx2), "avx2");
  EXPECT_STREQ(simd_level_name(SimdLevel::Avx512), "avx512");
  // AVX-512 implies AVX2 (x86-64-v4 contains v3); an unsupported level falls back.
  if (simd_level_supported(SimdLevel::Avx512)) {
    EXPECT_TRUE(simd_level_supported(SimdLevel::Avx2));
  }
  const SimdLevel got = set_batch_simd_level(SimdLevel::Avx512);
  EXPECT_TRUE(simd_level_supported(got));
  EXPECT_EQ(got == SimdLevel::Avx512, simd_level_supported(SimdLevel::Avx512));
  EXPECT_EQ(batch_simd_level(), got);
  EXPECT_EQ(set_batch_simd_level(SimdLevel::Portable), SimdLevel::Portable);
  EXPECT_EQ(batch_simd_level(), SimdLevel::Portable);
}

TEST(Simd, CorpusModelsBitIdenticalAtEveryLevel) {
  LevelGuard guard;
  std::string dir = std::string(HFX_SHARED_DIR) + "/corpus/models";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "../shared/corpus is absent";
  if (!simd_level_supported(SimdLevel::Avx2)) GTEST_SKIP() << "this CPU has only the portable level";
  int models = 0, compared = 0;
  for (auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".hf") continue;
    std::vector<Diagnostic> diags;
    auto program = Program::parse_file(e.path().string(), diags);
    if (!program) continue;
    for (double a1 = 0; a1 <= 17; ++a1) {
      CompileOptions o;
      if (program->objects()[program->default_object()].a_dim >= 1) o.a = {a1};
      for (bool lower : {true, false}) {  // unlowered: every library function a native Call
        o.lower = lower;
        auto tape = compile(*program, program->default_object(), o, diags);
        ASSERT_TRUE(tape) << e.path();
        // 600 points: two full batches and a partial one
        auto xs = random_points(tape->x_dim, 600, -10, 10, 11);
        const std::string what =
            e.path().filename().string() + " a=" + std::to_string(int(a1)) + (lower ? "" : " unlowered");
        compared += expect_levels_agree<double>(tape, xs, what);
        compared += expect_levels_agree<float>(tape, xs, what);
      }
      if (o.a.empty()) break;
    }
    ++models;
  }
  EXPECT_GT(models, 10);
  EXPECT_GT(compared, 2 * models);
}

TEST(Simd, ErrorsLoopsAndCallsBitIdenticalAtEveryLevel) {
  LevelGuard guard;
  if (!simd_level_supported(SimdLevel::Avx2)) GTEST_SKIP() << "this CPU has only the portable level";
  const char* models[] = {
      "my_model(x[3], a[1]) { if (x[1] > 0) then v = 1 / x[2]; else v = sqrt(x[3]); endif; my_model = v; }",
      "my_model(x[3], a[1]) { i = 0; t = 0; while (i < x[1]) loop j = 0; while (j < x[2]) loop t = t + 1; j = j + 1;"
      " endloop; i = i + 1; endloop; my_model = t; }",
      "my_model(x[3], a[1]) { array v[3]; v = [1, 2, 3]; v[x[2]] = 7; my_model = v[x[1]] + log(x[3]); }",
      "my_model(x[3], a[1]) { r = 1; while (r > 0) loop r = r + x[1]; endloop; my_model = r; }",
      "my_model(x[3], a[1]) { my_model = x[1] ^ x[2] + mod(x[3], x[1]) + asin(x[2] / 4) + sin(x[1]) * exp(x[3])"
      " + atan2(x[1], x[2]) + tanh(x[3]) + x[1] ^ 0.37; }",
      "my_model(x[3], a[1]) { array c[3]; c = [0.1, 0.2, 0.3]; q = hfSphere(x, c, 2);"
      " my_model = hfBlendUni(q, hfEllCylZ(x, c, 1, 2), 1, 1, 1) - floor(x[1]) + frac(x[2]); }",
  };
  CompileOptions o;
  o.loop_limit = 1000;
  for (const char* text : models)
    for (bool lower : {true, false}) {
      o.lower = lower;
      Compiled c = compile_text(text, o);
      ASSERT_TRUE(c.tape) << c.messages;
      auto xs = random_points(3, 517, -4, 4, 7);
      EXPECT_GT(expect_levels_agree<double>(c.tape, xs, text), 0);
      EXPECT_GT(expect_levels_agree<float>(c.tape, xs, text), 0);
    }
}

TEST(Simd, ProsperoBitIdenticalAtEveryLevel) {
  LevelGuard guard;
  if (!std::filesystem::exists(std::string(HFX_SHARED_DIR) + "/bench")) GTEST_SKIP() << "../shared/bench is absent";
  if (!simd_level_supported(SimdLevel::Avx2)) GTEST_SKIP() << "this CPU has only the portable level";
  auto tape = prospero_tape();
  ASSERT_TRUE(tape);
  auto xs = random_points(2, 1000, -1, 1, 5);
  EXPECT_GT(expect_levels_agree<double>(tape, xs, "prospero"), 0);
  EXPECT_GT(expect_levels_agree<float>(tape, xs, "prospero"), 0);
}
