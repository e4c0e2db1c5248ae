// hfx::geometry_tape: the tape of F alone must give the whole tape's F (and its errors in F's
// code) at every point, without the calls only the attributes need; s[] passes through.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "hfx/batch.h"
#include "hfx/compile.h"
#include "test_util.h"

namespace {

using hfx::Op;
using hfx::Tape;

int calls(const Tape& t) {
  int n = 0;
  for (const auto& in : t.code) n += in.op == Op::Call;
  return n;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(GeometryTape, TexturedExampleKeepsFAndDropsTheTextureCalls) {
  const std::string text = read(std::string(HFX_SOURCE_DIR) + "/examples/paper_fig8_textured_union.hf");
  ASSERT_FALSE(text.empty());
  auto c = hfx::test::compile_text(text);
  ASSERT_TRUE(c.tape) << c.messages;
  auto geo = hfx::geometry_tape(c.tape);
  ASSERT_TRUE(geo);
  EXPECT_GT(calls(*c.tape), 0);
  EXPECT_EQ(calls(*geo), 0);  // every texture call feeds only s[]
  EXPECT_LT(geo->size(), c.tape->size());
  EXPECT_EQ(geo->family, c.tape->family);

  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-11, 11);
  for (int i = 0; i < 2000; ++i) {
    std::vector<double> x = {u(rng), u(rng), u(rng)};
    const auto full = hfx::test::eval_at(*c.tape, x);
    const auto only_f = hfx::test::eval_at(*geo, x);
    ASSERT_EQ(full.ok, only_f.ok);
    ASSERT_EQ(full.f, only_f.f) << x[0] << " " << x[1] << " " << x[2];
    for (double s : only_f.s) ASSERT_EQ(s, 0.0);  // s[] as it came in
  }
}

TEST(GeometryTape, SameFInBatchesAndErrorsOfFStay) {
  auto c = hfx::test::compile_text(R"(
my_model(x[3], a[1], s[2]) {
  array col[3], out[3];
  col = [1, 0, 0];
  out = [0, 0, 0];
  t = hfA_LookUpTable(x[1], out, col, col);
  s[1] = hfA_NoiseP(x) + out[1];
  s[2] = 2 / x[2];
  my_model = 1 / x[3] - x[1]^2;
}
)");
  ASSERT_TRUE(c.tape) << c.messages;
  auto geo = hfx::geometry_tape(c.tape);
  EXPECT_EQ(calls(*geo), 0);
  constexpr int n = 300;
  std::vector<double> xs[3];
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-2, 2);
  for (auto& v : xs)
    for (int i = 0; i < n; ++i) v.push_back(i % 50 == 0 ? 0.0 : u(rng));  // some zero divisors
  const double* x[3] = {xs[0].data(), xs[1].data(), xs[2].data()};
  std::vector<double> f_full(n), f_geo(n);
  std::vector<int32_t> e_full(n), e_geo(n);
  hfx::BatchEvaluator<double> full(c.tape), only_f(geo);
  full.eval(n, x, nullptr, f_full.data(), nullptr, e_full.data());
  only_f.eval(n, x, nullptr, f_geo.data(), nullptr, e_geo.data());
  int errors = 0;
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(f_full[i], f_geo[i]) << i;
    // The division in s[2] is an error check: it stays, as does F's own.
    ASSERT_EQ(e_full[i] == hfx::kBatchOk, e_geo[i] == hfx::kBatchOk) << i;
    errors += e_geo[i] != hfx::kBatchOk;
  }
  EXPECT_GT(errors, 0);
}

TEST(GeometryTape, ATapeWithoutAttributesIsReturnedAsIs) {
  auto c = hfx::test::compile_text("my_model(x[3], a[1]) { my_model = 1 - x[1]^2; }");
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_EQ(hfx::geometry_tape(c.tape).get(), c.tape.get());
}

}  // namespace
