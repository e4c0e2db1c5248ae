// The POV-Ray translator and splitter without POV-Ray: limits, names, numbers, obstacles.
// (Renders and values through real POV-Ray: tests/pov/*.sh.)
#include "hfx/povray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sdl_value.h"  // plugins/povray/src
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

bool is_arithmetic(Op op) {
  switch (op) {
    HFX_VALUE_OP_CASES return true;
    default: return false;
  }
}

// Each arithmetic op's SDL form is its kernel (ir/op_kernels.h) over sdl::Value: what POV-Ray
// spells otherwise (select for ?:, guards where IEEE gives NaN, 0/1 comparisons), and every
// form reads each operand once (POV-Ray functions have no local variables) or is a call of
// a helper whose body is the kernel.
TEST(PovSdl, ArithmeticOpsAreTheirKernels) {
  using pov::sdl::Value;
  const double two = 2;
  const Value a = Value::operand(0, 10, false, nullptr), b = Value::operand(1, 11, false, nullptr),
              c = Value::operand(2, 12, false, nullptr), k = Value::operand(1, 13, true, &two);
  auto text = [&](Op op, const Value& second) { return pov::sdl::kernel(op, a, second, c).node_text(); };
  EXPECT_EQ(text(Op::Sign, b), "select($0,-1,0,1)");
  EXPECT_EQ(text(Op::Max, b), "max($0,$1)");
  EXPECT_EQ(text(Op::Not, b), "(abs($0)<1e-06)");
  EXPECT_EQ(text(Op::Ne, b), "(abs($0-$1)>=1e-06)");
  EXPECT_EQ(text(Op::And, b), "((abs($0)>=1e-06)*(abs($1)>=1e-06))");
  EXPECT_EQ(text(Op::Select, b), "select(-abs($0),$1,$2)");
  EXPECT_EQ(text(Op::Sqrt, b), "sqrt(abs($0))");
  EXPECT_EQ(text(Op::SqrtRaw, b), "sqrt(max($0,0))");
  EXPECT_EQ(text(Op::DivRaw, b), "@__divraw($0,$1)");
  EXPECT_EQ(text(Op::DivRaw, k), "($0/$1)");
  EXPECT_EQ(text(Op::PowRaw, k), "pow($0,$1)");
  EXPECT_EQ(pov::sdl::kernel_helper_body(Op::Union), "a+b+sqrt(a*a+b*b)");
  EXPECT_EQ(pov::sdl::kernel_helper_body(Op::Mod), "@__mod1(floor(a+0.5),floor(b+0.5))");
  EXPECT_EQ(pov::sdl::kernel_helper_body(Op::UnionHypot), pov::sdl::kernel_helper_body(Op::Union));
  for (int i = 0; i < kOpCount; ++i) {
    const Op op = static_cast<Op>(i);
    if (!is_arithmetic(op) || pov::sdl::kernel_helper(op)) continue;
    const Value r = pov::sdl::kernel(op, a, b, c);
    for (int j = 0; j < op_info(op).arity && !r.is_operand(); ++j)
      EXPECT_EQ(r.uses(j), 1) << op_info(op).name << ": " << r.node_text();
  }
}

}  // namespace
}  // namespace hfx

namespace hfx {
namespace {

// max_gradient bounds the clamped isosurface function over the whole box: for R^2 - r^2 the
// clamped function's steepest slope is 2 sqrt(1 + band) at the band's outer edge, more than
// the surface's 2 and growing with the box as the issue's holes did (a 2x box has slope 4
// in its corners without the clamp).
TEST(PovGradient, BoundsTheClampedFunctionOverTheWholeBox) {
  auto tape = test::compile_text("my_model(x[3], a[1]) { array c[3]; c = [0, 0, 0]; my_model = hfSphere(x, c, 1); }").tape;
  ASSERT_TRUE(tape);
  for (double side : {1.2, 2.0}) {
    pov::GradientRequest r;
    for (int a = 0; a < 3; ++a) r.lo[a] = -side, r.hi[a] = side;
    r.res = 64;
    pov::GradientResult g = pov::measure_max_gradient(tape, r);
    const double h = 2 * side / 63;
    // Secants of pairs with an end within two rises of zero (diagonals of up to sqrt(3) h).
    EXPECT_GT(g.surface_gradient, 1.9) << side;
    EXPECT_LT(g.surface_gradient, 2 * (1 + 6 * h)) << side;
    EXPECT_NEAR(g.band, 8 * h * g.surface_gradient, 1e-12);
    const double lipschitz = 2 * std::sqrt(1 + g.band);
    EXPECT_GE(g.max_gradient, lipschitz) << side;
    EXPECT_LE(g.max_gradient, 1.1 * 1.09 * lipschitz) << side;
    EXPECT_GE(g.band_gradient, g.grid_gradient);
  }
}

// A slope that changes within a grid cell: the surface x = 0 with slope 1 and, inside the
// band (8 cells of h = 4/63 at slope 1), a step rising 0.02 over 0.008 at x = 0.1 (slope
// 3.5 there). The grid's secants average it away; the refinement finds it.
TEST(PovGradient, RefinementFindsSlopesThinnerThanACell) {
  auto tape = test::compile_text(
                  "my_model(x[3], a[1]) { t = (x[1] - 0.1) / 0.004; if (t < -1) then t = -1; endif;"
                  " if (t > 1) then t = 1; endif; my_model = x[1] + 0.01 * t; }")
                  .tape;
  ASSERT_TRUE(tape);
  pov::GradientRequest r;
  for (int a = 0; a < 3; ++a) r.lo[a] = -2, r.hi[a] = 2;
  r.res = 64;
  pov::GradientResult g = pov::measure_max_gradient(tape, r);
  EXPECT_LT(g.grid_gradient, 2.0);  // a cell of 0.063 spreads the step's 0.02 rise
  EXPECT_GT(g.band_gradient, 2.5);  // the refined grid (cells of 0.008) sees most of 3.5
  EXPECT_GE(g.max_gradient, 1.09 * g.band_gradient - 1e-12);
}

}  // namespace
}  // namespace hfx
