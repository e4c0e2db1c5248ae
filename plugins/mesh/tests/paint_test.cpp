// paint.h: vertex colours equal the scalar evaluator's attributes after the colour module's
// conversion; --map parsing; runtime-error vertices; transforms and extra coordinates.
#include "hfx/mesh/paint.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hfx/color.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::mesh;

namespace {

// s[1..3] vary with position (beyond 0..1 here and there), s[4] an opacity, and a
// division that fails on the plane x = 0.5 when a[1] = 1.
const char* kModel = R"(
my_model(x[4], a[1], s[4])
{
  s[1] = 0.5 + 0.5*sin(3*x[1]);
  s[2] = x[2]*x[2] + 0.1*x[4];
  s[3] = 0.25 + 0.5*x[3];
  s[4] = 0.75;
  if (a[1] > 0.5) then
    s[4] = 1 / (x[1] - 0.5);
  endif;
  my_model = 1 - x[1]^2 - x[2]^2 - x[3]^2;
}
)";

Mesh scattered_points(int n) {
  Mesh m;
  for (int i = 0; i < n; ++i) {
    float t = float(i) / float(n);
    m.points.push_back({std::cos(17 * t) * 1.2f, std::sin(11 * t) * 0.9f, t * 2 - 1});
  }
  return m;
}

}  // namespace

TEST(Paint, ColoursEqualTheEvaluatorAfterConversion) {
  auto c = test::compile_text(kModel);
  ASSERT_TRUE(c.tape) << c.messages;
  color::Config config = color::Config::load();
  for (std::string target : {"sRGB", "lin_rec709", "ACEScg"}) {
    Mesh m = scattered_points(1000);  // several batches
    PaintRequest req;
    req.map = parse_color_map({}, 4, "my_model");
    req.at = {0, 0, 0, 0.3};
    color::Converter conv = config.converter("sRGB", target);
    req.converter = &conv;
    PaintResult r = paint_vertices(c.tape, m, req);
    EXPECT_EQ(r.errors, 0);
    ASSERT_EQ(m.color_channels, 3);
    for (size_t v = 0; v < m.points.size(); v += 37) {
      const auto& p = m.points[v];
      test::Point e = test::eval_at(*c.tape, {p[0], p[1], p[2], 0.3});
      ASSERT_TRUE(e.ok);
      double want[3] = {e.s[0], e.s[1], e.s[2]};
      conv.apply_one(want);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.colors[v * 3 + k], want[k], 1e-5) << target << " vertex " << v;
    }
  }
}

TEST(Paint, GreyOpacityAndErrors) {
  auto c = test::compile_text(kModel);
  ASSERT_TRUE(c.tape) << c.messages;
  // a[1] = 1: s[4] = 1/(x - 0.5) fails at x = 0.5 exactly.
  CompileOptions options;
  options.a = {1.0};
  std::vector<Diagnostic> d;
  auto tape = compile(*c.program, 0, options, d);
  ASSERT_TRUE(tape);
  Mesh m;
  m.points = {{0.5f, 0, 0}, {0.1f, 0.2f, 0.3f}, {0.5f, 1, 1}};
  PaintRequest req;
  req.map = parse_color_map({"s3=color", "s4=alpha"}, 4, "my_model");
  req.at.assign(4, 0.0);
  PaintResult r = paint_vertices(tape, m, req);
  ASSERT_EQ(m.color_channels, 4);
  EXPECT_EQ(r.errors, 2);
  EXPECT_NE(r.first_error.find("division"), std::string::npos) << r.first_error;
  EXPECT_GT(r.first_error_loc.line, 0);
  for (size_t v : {0u, 2u}) {
    EXPECT_EQ(m.colors[v * 4 + 0], 1.0f);
    EXPECT_EQ(m.colors[v * 4 + 1], 0.0f);
    EXPECT_EQ(m.colors[v * 4 + 2], 1.0f);
    EXPECT_EQ(m.colors[v * 4 + 3], 1.0f);
  }
  test::Point e = test::eval_at(*tape, {0.1, 0.2, 0.3, 0});
  ASSERT_TRUE(e.ok);
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(m.colors[4 + k], float(e.s[2]));  // grey from s3
  EXPECT_FLOAT_EQ(m.colors[7], float(e.s[3]));
  for (float x : m.colors) EXPECT_TRUE(std::isfinite(x));
}

TEST(Paint, TransformMapsMeshPointsToModelPoints) {
  auto c = test::compile_text(kModel);
  ASSERT_TRUE(c.tape) << c.messages;
  Mesh m;
  m.points = {{1, 2, 3}};
  PaintRequest req;
  req.map = parse_color_map({"s1,s2,s3=color"}, 4, "my_model");
  req.at.assign(4, 0.0);
  // Model point = (0.5 * x + 0.1, 0.5 * y, -z).
  req.transform = std::array<double, 12>{0.5, 0, 0, 0.1, 0, 0.5, 0, 0, 0, 0, -1, 0};
  paint_vertices(c.tape, m, req);
  test::Point e = test::eval_at(*c.tape, {0.6, 1.0, -3.0, 0});
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(m.colors[k], float(e.s[k]));
}

TEST(Paint, Threads) {
  auto c = test::compile_text(kModel);
  ASSERT_TRUE(c.tape) << c.messages;
  Mesh a = scattered_points(3000), b = a;
  PaintRequest req;
  req.map = parse_color_map({}, 4, "my_model");
  req.at.assign(4, 0.0);
  req.threads = 1;
  paint_vertices(c.tape, a, req);
  req.threads = 2;
  paint_vertices(c.tape, b, req);
  EXPECT_EQ(a.colors, b.colors);
}

TEST(Paint, MapParsing) {
  EXPECT_TRUE(parse_color_map({}, 2, "m").empty());  // fewer than three attributes: no default colour
  EXPECT_EQ(parse_color_map({}, 3, "m").color, (std::vector<int>{0, 1, 2}));
  ColorMap m = parse_color_map({"S3,s1,s2=Colour", "s2=opacity"}, 3, "m");
  EXPECT_EQ(m.color, (std::vector<int>{2, 0, 1}));
  EXPECT_EQ(m.opacity, 1);
  EXPECT_EQ(m.channels(), 4);
  auto error = [](std::vector<std::string> maps, int s_dim) -> std::string {
    try {
      parse_color_map(maps, s_dim, "obj");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error({"s1,s2,s3=color"}, 0).find("declares no s[]"), std::string::npos);
  EXPECT_NE(error({"s1,s2,s4=color"}, 3).find("s4 does not exist"), std::string::npos);
  EXPECT_NE(error({"s1,s2=color"}, 3).find("three attributes"), std::string::npos);
  EXPECT_NE(error({"s1"}, 3).find("needs a target"), std::string::npos);
  EXPECT_NE(error({"x1=color"}, 3).find("not an attribute"), std::string::npos);
  EXPECT_NE(error({"s1=temperature"}, 3).find("'color' and 'opacity' only"), std::string::npos);
  EXPECT_NE(error({"s1=color", "s2=color"}, 3).find("mapped twice"), std::string::npos);
  EXPECT_NE(error({"s1,s2=opacity"}, 3).find("one attribute"), std::string::npos);
}

TEST(Paint, TwoDimensionalModelsAreRefused) {
  auto c = test::compile_text("my_model(x[2], a[1], s[3]) { s[1] = 1; my_model = 1 - x[1]^2 - x[2]^2; }");
  ASSERT_TRUE(c.tape) << c.messages;
  Mesh m;
  m.points = {{0, 0, 0}};
  PaintRequest req;
  req.map = parse_color_map({}, 3, "my_model");
  EXPECT_THROW(paint_vertices(c.tape, m, req), std::invalid_argument);
}
