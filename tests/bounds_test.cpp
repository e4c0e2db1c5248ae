// find_bounds: tight, conservative boxes for bounded models; Empty and Unbounded told apart.
#include <filesystem>

#include "hfx/bounds.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::test;

namespace {

Bounds bounds_of(const std::string& body, BoundsRequest req = {}) {
  Compiled c = compile_text("my_model(x[3], a[1]) { " + body + " }");
  EXPECT_TRUE(c.tape) << c.messages;
  return c.tape ? find_bounds(c.tape, req) : Bounds{};
}

// lo/hi contain [want_lo, want_hi] and exceed it by at most `slack` on every side.
void expect_tight(const Bounds& b, const double want_lo[3], const double want_hi[3], double slack) {
  ASSERT_EQ(b.status, Bounds::Found) << b.describe();
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(b.lo[a], want_lo[a]) << "axis " << a << ": " << b.describe();
    EXPECT_GE(b.hi[a], want_hi[a]) << "axis " << a << ": " << b.describe();
    EXPECT_GT(b.lo[a], want_lo[a] - slack) << "axis " << a << ": " << b.describe();
    EXPECT_LT(b.hi[a], want_hi[a] + slack) << "axis " << a << ": " << b.describe();
  }
}

TEST(Bounds, OffCentreSphereIsTight) {
  Bounds b = bounds_of("array c[3]; c = [0.5, -2, 3]; my_model = hfSphere(x, c, 1.5);");
  const double lo[3] = {-1.0, -3.5, 1.5}, hi[3] = {2.0, -0.5, 4.5};
  expect_tight(b, lo, hi, 0.01);
  EXPECT_GT(b.cells, 0);
  EXPECT_NE(b.describe().find("found"), std::string::npos);
}

TEST(Bounds, BlockAndUnionOfDistantParts) {
  // Two parts far apart: the box spans both.
  Bounds b = bounds_of(
      "array v[3], c[3]; v = [10, 20, 30]; c = [-40, 0, 0]; "
      "my_model = hfBlock(x, v, 1, 2, 3) | hfSphere(x, c, 2);");
  const double lo[3] = {-42, -2, -2}, hi[3] = {11, 22, 33};
  expect_tight(b, lo, hi, 0.1);
}

TEST(Bounds, TinyObjectInTheDefaultSearchBox) {
  Bounds b = bounds_of("array c[3]; c = [100, 0, 0]; my_model = hfSphere(x, c, 0.01);");
  const double lo[3] = {99.99, -0.01, -0.01}, hi[3] = {100.01, 0.01, 0.01};
  expect_tight(b, lo, hi, 0.001);
}

TEST(Bounds, EmptyModel) {
  Bounds b = bounds_of("my_model = -1 - x[1]*x[1];");
  EXPECT_EQ(b.status, Bounds::Empty) << b.describe();
}

TEST(Bounds, HalfSpaceIsUnbounded) {
  Bounds b = bounds_of("my_model = 1 - x[1];");
  EXPECT_EQ(b.status, Bounds::Unbounded) << b.describe();
  EXPECT_NE(b.describe().find("unbounded"), std::string::npos);
}

TEST(Bounds, SmallerSearchBoxCutsTheObject) {
  BoundsRequest req;
  for (int a = 0; a < 3; ++a) req.lo[a] = -0.5, req.hi[a] = 0.5;
  Bounds b = bounds_of("array c[3]; c = [0, 0, 0]; my_model = hfSphere(x, c, 1);", req);
  EXPECT_EQ(b.status, Bounds::Unbounded);
}

TEST(Bounds, TwoDimensionalModelIsUnboundedInZ) {
  Compiled c = compile_text("my_model(x[2], a[1]) { my_model = 1 - x[1]*x[1] - x[2]*x[2]; }");
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_EQ(find_bounds(c.tape, {}).status, Bounds::Unbounded);
}

TEST(Bounds, FrameOfAFourDimensionalModel) {
  // A sphere whose radius is the time x[4]: at t = 2 it spans [-2, 2].
  Compiled c = compile_text("my_model(x[4], a[1]) { my_model = x[4]*x[4] - x[1]*x[1] - x[2]*x[2] - x[3]*x[3]; }");
  ASSERT_TRUE(c.tape) << c.messages;
  BoundsRequest req;
  req.at = {0, 0, 0, 2};
  const double lo[3] = {-2, -2, -2}, hi[3] = {2, 2, 2};
  expect_tight(find_bounds(c.tape, req), lo, hi, 0.01);
}

TEST(Bounds, CorpusModelsContainTheirInsidePoints) {
  // Every corpus expectation point with F > 0 lies in the found box.
  const std::string dir = std::string(HFX_SHARED_DIR) + "/corpus/models";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no corpus at " << dir;
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".hf") continue;
    std::vector<Diagnostic> d;
    auto p = Program::parse_file(e.path().string(), d);
    if (!p) continue;
    auto tape = compile(*p, p->default_object(), {}, d);
    if (!tape || tape->x_dim != 3) continue;
    Bounds b = find_bounds(tape, {});
    if (b.status != Bounds::Found) continue;
    // Points on a grid over the box's surroundings: inside points must be in the box.
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j)
        for (int k = 0; k < 9; ++k) {
          double x[3];
          int idx[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            double m = 0.5 * (b.hi[a] - b.lo[a]) + 1;
            x[a] = b.lo[a] - m + (b.hi[a] - b.lo[a] + 2 * m) * idx[a] / 8.0;
          }
          Point pt = eval_at(*tape, {x[0], x[1], x[2]});
          if (pt.ok && pt.f >= 0)
            for (int a = 0; a < 3; ++a) {
              EXPECT_GE(x[a], b.lo[a]) << e.path() << ": " << b.describe();
              EXPECT_LE(x[a], b.hi[a]) << e.path() << ": " << b.describe();
            }
        }
    ++checked;
  }
  EXPECT_GT(checked, 3);
}

}  // namespace

TEST(Bounds, ExampleWithArrayWritingCalls) {
  // Fig. 8's attributes call library functions that write arrays in place ('w'): pruning
  // renames every register they write (this once overran a scratch array).
  std::vector<Diagnostic> d;
  auto p = Program::parse_file(std::string(HFX_SOURCE_DIR) + "/examples/paper_fig8_textured_union.hf", d);
  ASSERT_TRUE(p);
  auto tape = compile(*p, p->default_object(), {}, d);
  ASSERT_TRUE(tape);
  Bounds b = find_bounds(tape, {});
  ASSERT_EQ(b.status, Bounds::Found) << b.describe();
  EXPECT_LT(b.hi[0] - b.lo[0], 30);
}
