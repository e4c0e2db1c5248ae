// The POV-Ray translator and splitter without POV-Ray: limits, names, numbers, obstacles.
// (Renders and values through real POV-Ray: tests/pov/*.sh.)
#include "hfx/povray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_util.h"

namespace hfx {
namespace {

const char* kChain = R"(
my_model(x[3], a[1])
{
  array c[3];
  f = -1;
  i = 0;
  while (i < 200) loop
    c[1] = i * 0.01; c[2] = 0; c[3] = 0;
    f = max(f, hfSphere(x, c, 0.05));
    i = i + 1;
  endloop;
  my_model = f;
}
)";

pov::SdlCode emit_f(const Tape& t, const pov::SdlLimits& lim) {
  pov::SdlGraph g = pov::translate_tape(t);
  return pov::emit_functions(g, g.f, "P_F", "P", {"x", "y", "z"}, "-($0)", lim);
}

TEST(PovSdl, NumbersAreExactAndFinite) {
  EXPECT_EQ(pov::sdl_number(0.1), "0.1");
  EXPECT_EQ(pov::sdl_number(-2.5), "(-2.5)");
  EXPECT_EQ(pov::sdl_number(INFINITY), "1e300");
  EXPECT_EQ(pov::sdl_number(-INFINITY), "(-1e300)");
  EXPECT_EQ(std::strtod(pov::sdl_number(1.0 / 3).c_str(), nullptr), 1.0 / 3);
}

TEST(PovSdl, LongChainsAreSplitUnderTheLimits) {
  auto c = test::compile_text(kChain);
  ASSERT_TRUE(c.tape) << c.messages;
  pov::SdlLimits lim;
  lim.max_depth = 16;
  pov::SdlCode code = emit_f(*c.tape, lim);
  EXPECT_GT(code.functions, 5);
  EXPECT_EQ(code.chain, code.functions);
  // No body nests deeper than the limit (plus the helper call around the last op).
  for (size_t p = code.text.find("{\n"); p != std::string::npos; p = code.text.find("{\n", p + 1)) {
    int depth = 0, worst = 0;
    for (size_t q = p + 2; q < code.text.size() && code.text[q] != '\n'; ++q) {
      if (code.text[q] == '(') worst = std::max(worst, ++depth);
      if (code.text[q] == ')') --depth;
    }
    EXPECT_LE(worst, 2 * lim.max_depth + 4);
  }
  EXPECT_EQ(code.text.find("nan"), std::string::npos);
  EXPECT_EQ(code.text.find("inf"), std::string::npos);
}

TEST(PovSdl, TooLongAChainIsAnErrorNamingDf3) {
  auto c = test::compile_text(kChain);
  ASSERT_TRUE(c.tape);
  pov::SdlLimits lim;
  lim.max_depth = 4;
  lim.max_chain = 10;
  try {
    emit_f(*c.tape, lim);
    FAIL() << "expected a PovError";
  } catch (const pov::PovError& e) {
    EXPECT_NE(std::string(e.what()).find("--mode df3"), std::string::npos) << e.what();
  }
}

TEST(PovSdl, TooManyLiveValuesIsAnErrorNamingDf3) {
  // Ten values used twice each, all alive at once.
  auto c = test::compile_text(R"(
my_model(x[3], a[1])
{
  p1 = x[1]+1; p2 = x[1]+2; p3 = x[1]+3; p4 = x[1]+4; p5 = x[1]+5;
  p6 = x[2]+1; p7 = x[2]+2; p8 = x[2]+3; p9 = x[2]+4; p10 = x[2]+5;
  my_model = sin(p1*p2*p3*p4*p5*p6*p7*p8*p9*p10) + p1/p2 + p3/p4 + p5/p6 + p7/p8 + p9/p10 + p2*p4*p6*p8*p10*p1*p3*p5*p7*p9;
}
)");
  ASSERT_TRUE(c.tape) << c.messages;
  pov::SdlLimits lim;
  lim.max_params = 6;
  EXPECT_THROW(emit_f(*c.tape, lim), pov::PovError);
  lim.max_params = 56;
  EXPECT_NO_THROW(emit_f(*c.tape, lim));
}

TEST(PovSdl, NativeCallsAndLoopsAreNamedObstacles) {
  auto loop = test::compile_text(R"(
my_model(x[3], a[1])
{
  v = x[1] * x[1] + 2;
  while (v > 0.1) loop v = v / 2; endloop;
  my_model = 1 - v;
}
)");
  ASSERT_TRUE(loop.tape) << loop.messages;
  std::string why = pov::sdl_obstacle(*loop.tape);
  EXPECT_NE(why.find("while loop"), std::string::npos) << why;
  EXPECT_NE(why.find("test.hf:5:"), std::string::npos) << why;
  EXPECT_THROW(pov::translate_tape(*loop.tape), pov::PovError);

  auto noise = test::compile_text(R"(
my_model(x[3], a[1], s[1]) { s[1] = hfA_NoiseP(x); my_model = 1 - x[1]*x[1]; }
)");
  ASSERT_TRUE(noise.tape) << noise.messages;
  why = pov::sdl_obstacle(*noise.tape);
  EXPECT_NE(why.find("hfA_NoiseP"), std::string::npos) << why;
  EXPECT_NE(why.find("--mode df3"), std::string::npos) << why;
}

TEST(PovSdl, ParameterNamesCarryThePrefix) {
  std::string ps;
  std::string body = pov::sdl_rename_params("Q", "a,b", "a+b*abs(a)+1e-06", &ps);
  EXPECT_EQ(ps, "Q_a,Q_b");
  EXPECT_EQ(body, "Q_a+Q_b*abs(Q_a)+1e-06");
  // Every helper's parameters are prefixed: none is a bare one-letter name.
  std::string h = pov::sdl_helpers("Q");
  EXPECT_EQ(h.find("function(a"), std::string::npos);
  EXPECT_NE(h.find("function(Q_a,Q_b)"), std::string::npos);
}

}  // namespace
}  // namespace hfx
