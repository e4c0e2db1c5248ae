// The batch evaluator agrees with the scalar reference: values, attributes and errors.
#include <filesystem>
#include <random>

#include "hfx/batch.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::test;

namespace {

// Evaluates `tape` at `pts` (n points, AoS) both ways and compares.
void expect_agreement(const std::shared_ptr<const Tape>& tape, const std::vector<double>& pts, const std::string& what) {
  const int dim = tape->x_dim, k = tape->s_dim;
  const size_t n = pts.size() / dim;
  std::vector<std::vector<double>> xs(dim, std::vector<double>(n)), ss(k, std::vector<double>(n));
  for (size_t p = 0; p < n; ++p)
    for (int i = 0; i < dim; ++i) xs[i][p] = pts[p * dim + i];
  std::vector<const double*> xp;
  for (auto& v : xs) xp.push_back(v.data());
  std::vector<double*> sp;
  for (auto& v : ss) sp.push_back(v.data());
  std::vector<double> f(n);
  std::vector<int32_t> errors(n);
  std::vector<const char*> messages(n);
  BatchEvaluator<double> batch(tape);
  batch.eval(n, xp.data(), nullptr, f.data(), sp.data(), errors.data(), messages.data());

  std::vector<std::vector<float>> xf(dim, std::vector<float>(n));
  for (int i = 0; i < dim; ++i)
    for (size_t p = 0; p < n; ++p) xf[i][p] = static_cast<float>(xs[i][p]);
  std::vector<const float*> xfp;
  for (auto& v : xf) xfp.push_back(v.data());
  std::vector<float> ff(n);
  std::vector<int32_t> ferrors(n);
  BatchEvaluator<float> fbatch(tape);
  fbatch.eval(n, xfp.data(), nullptr, ff.data(), nullptr, ferrors.data());

  ScalarEvaluator scalar(tape);
  int float_checked = 0;
  for (size_t p = 0; p < n; ++p) {
    double fs;
    std::vector<double> s(k);
    RuntimeError err;
    bool ok = scalar.eval(&pts[p * dim], nullptr, &fs, s.data(), &err);
    ASSERT_EQ(ok, errors[p] == kBatchOk) << what << " point " << p << ": " << err.message << " / "
                                         << (messages[p] ? messages[p] : "");
    if (!ok) {
      EXPECT_EQ(err.message, messages[p]) << what;
      EXPECT_EQ(err.loc.line, batch_error_location(*tape, errors[p]).line) << what;
      EXPECT_EQ(err.loc.col, batch_error_location(*tape, errors[p]).col) << what;
      continue;
    }
    EXPECT_EQ(fs, f[p]) << what << " point " << p;
    for (int i = 0; i < k; ++i) EXPECT_EQ(s[i], ss[i][p]) << what << " s" << i + 1;
    // float: a relative tolerance where the function is well away from cancellation
    if (ferrors[p] == kBatchOk && std::fabs(fs) > 1e-3) {
      EXPECT_NEAR(ff[p], fs, 2e-3 * std::max(1.0, std::fabs(fs))) << what << " float, point " << p;
      ++float_checked;
    }
  }
}

std::vector<double> random_points(int dim, size_t n, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> pts(n * dim);
  for (double& v : pts) v = u(rng);
  return pts;
}

}  // namespace

TEST(Batch, CorpusModelsAgreeWithScalar) {
  std::string dir = std::string(HFX_SHARED_DIR) + "/corpus/models";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "../shared/corpus is absent";
  int models = 0;
  for (auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".hf") continue;
    std::vector<Diagnostic> diags;
    auto program = Program::parse_file(e.path().string(), diags);
    if (!program) continue;  // functions of later issues
    for (double a1 = 0; a1 <= 17; ++a1) {
      CompileOptions o;
      if (program->objects()[program->default_object()].a_dim >= 1) o.a = {a1};
      auto tape = compile(*program, program->default_object(), o, diags);
      ASSERT_TRUE(tape) << e.path();
      expect_agreement(tape, random_points(tape->x_dim, 300, -10, 10, 42), e.path().filename().string());
      if (o.a.empty()) break;
    }
    ++models;
  }
  EXPECT_GT(models, 10);
}

// Unlowered, every library function stays a native Call: the batch Call path (arguments
// laid out once per batch, lane values copied in) against the scalar one.
TEST(Batch, NativeCallsAgreeWithScalar) {
  std::string dir = std::string(HFX_SHARED_DIR) + "/corpus/models";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "../shared/corpus is absent";
  int calls = 0;
  for (auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".hf") continue;
    std::vector<Diagnostic> diags;
    auto program = Program::parse_file(e.path().string(), diags);
    if (!program) continue;
    for (double a1 = 0; a1 <= 17; ++a1) {
      CompileOptions o;
      o.lower = false;
      if (program->objects()[program->default_object()].a_dim >= 1) o.a = {a1};
      auto tape = compile(*program, program->default_object(), o, diags);
      ASSERT_TRUE(tape) << e.path();
      for (const Instr& in : tape->code) calls += in.op == Op::Call;
      expect_agreement(tape, random_points(tape->x_dim, 300, -10, 10, 43), e.path().filename().string() + " unlowered");
      if (o.a.empty()) break;
    }
  }
  EXPECT_GT(calls, 50);
}

TEST(Batch, ErrorsAndLoopsAgreeWithScalar) {
  const char* models[] = {
      "my_model(x[3], a[1]) { if (x[1] > 0) then v = 1 / x[2]; else v = sqrt(x[3]); endif; my_model = v; }",
      "my_model(x[3], a[1]) { r = 0; n = 0; while (r < x[1]) loop r = r + 0.7; n = n + 1; endloop;"
      " my_model = n + r; }",
      "my_model(x[3], a[1]) { i = 0; t = 0; while (i < x[1]) loop j = 0; while (j < x[2]) loop t = t + 1; j = j + 1;"
      " endloop; i = i + 1; endloop; my_model = t; }",
      "my_model(x[3], a[1]) { array v[3]; v = [1, 2, 3]; v[x[2]] = 7; my_model = v[x[1]] + log(x[3]); }",
      "my_model(x[3], a[1]) { r = 1; while (r > 0) loop r = r + x[1]; endloop; my_model = r; }",
      "my_model(x[3], a[1]) { my_model = x[1] ^ x[2] + mod(x[3], x[1]) + asin(x[2] / 4); }",
  };
  CompileOptions o;
  o.loop_limit = 1000;
  for (const char* text : models) {
    Compiled c = compile_text(text, o);
    ASSERT_TRUE(c.tape) << c.messages;
    expect_agreement(c.tape, random_points(3, 517, -4, 4, 7), text);
  }
}

TEST(Batch, Prospero) {
  if (!std::filesystem::exists(std::string(HFX_SHARED_DIR) + "/bench")) GTEST_SKIP() << "../shared/bench is absent";
  auto tape = prospero_tape();
  ASSERT_TRUE(tape);
  expect_agreement(tape, random_points(2, 2000, -1, 1, 3), "prospero");
}
