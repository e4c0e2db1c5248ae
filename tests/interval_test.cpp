// Interval results contain every point value; pruned tapes agree with the full tape
// inside their box; the sampler matches brute force.
#include <cstring>
#include <filesystem>
#include <random>

#include "hfx/batch.h"
#include "hfx/interval.h"
#include "hfx/sampler.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::test;

namespace {

// For random boxes: every point value lies in the interval; a point error implies may_fail;
// the pruned tape gives the same value (or the same error) as the full tape.
void check_tape(const std::shared_ptr<const Tape>& tape, double lo, double hi, unsigned seed, const std::string& what,
                int boxes = 60, int points = 40) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  IntervalEvaluator ie(tape);
  ScalarEvaluator full(tape);
  for (int b = 0; b < boxes; ++b) {
    std::vector<Interval> box(tape->x_dim);
    double size = std::pow(10.0, std::uniform_real_distribution<double>(-3, 0.5)(rng));
    for (Interval& iv : box) {
      double c = u(rng);
      iv = {c - size, c + size * std::uniform_real_distribution<double>(0, 2)(rng)};
    }
    bool may_fail = false;
    Interval F = ie.eval(box.data(), nullptr, &may_fail);
    auto pruned = ie.prune();
    ScalarEvaluator small(pruned);
    EXPECT_LE(pruned->size(), tape->size());
    for (int p = 0; p < points; ++p) {
      std::vector<double> x(tape->x_dim);
      for (int k = 0; k < tape->x_dim; ++k) {
        // corners too: the extremes of monotone functions
        int pick = rng() % 4;
        x[k] = pick == 0 ? box[k].lo : pick == 1 ? box[k].hi : std::uniform_real_distribution<double>(box[k].lo, box[k].hi)(rng);
      }
      double f, g;
      RuntimeError e1, e2;
      bool ok = full.eval(x.data(), nullptr, &f, nullptr, &e1);
      bool ok2 = small.eval(x.data(), nullptr, &g, nullptr, &e2);
      if (!ok) {
        EXPECT_TRUE(may_fail) << what << ": a point failed (" << e1.message << ") but the interval said it cannot";
        EXPECT_FALSE(ok2) << what << ": the pruned tape lost the error " << e1.message;
        continue;
      }
      ASSERT_TRUE(ok2) << what << ": the pruned tape failed: " << e2.message;
      EXPECT_EQ(f, g) << what << ": pruned tape differs";
      EXPECT_TRUE(F.contains(f)) << what << ": " << f << " not in [" << F.lo << ", " << F.hi << "]";
    }
  }
}

}  // namespace

TEST(Interval, EveryOpContainsItsPointValues) {
  const char* exprs[] = {
      "x[1] + x[2]", "x[1] - x[2]", "x[1] * x[2]", "x[1] * x[1]", "x[1] / x[2]", "-x[1]", "abs(x[1])",
      "sqrt(x[1])", "exp(x[1])", "log(x[1])", "logd(x[1])", "sin(x[1])", "cos(x[1] * 3)", "tan(x[1])",
      "asin(x[1] / 3)", "acos(x[1] / 3)", "atan(x[1])", "sinh(x[1])", "cosh(x[1])", "tanh(x[1])",
      "sign(x[1])", "ceil(x[1])", "floor(x[1])", "int(x[1])", "frac(x[1])", "max(x[1], x[2])",
      "min(x[1], x[2])", "atan2(x[1], x[2])", "mod(x[1] * 3, x[2])", "x[1] | x[2]", "x[1] & x[2]",
      "x[1] \\ x[2]", "x[1] ^ 2", "x[1] ^ 3", "x[1] ^ -2", "x[1] ^ 0.5", "x[1] ^ x[2]", "~x[1]",
      "hfSphere(x, c, 2)",
  };
  for (const char* e : exprs) {
    std::string text = std::string("my_model(x[3], a[1]) { array c[3]; c = [0.5, 0, 0]; my_model = ") + e + "; }";
    Compiled c = compile_text(text);
    ASSERT_TRUE(c.tape) << c.messages;
    check_tape(c.tape, -4, 4, 11, e);
  }
}

TEST(Interval, ConditionsSelectsAndLoads) {
  const char* models[] = {
      "my_model(x[3], a[1]) { if (x[1] > x[2] and x[3] < 1) then v = x[1]; else v = x[2] * 2; endif; my_model = v; }",
      "my_model(x[3], a[1]) { if (x[1] = 0 or not (x[2] /= 1)) then v = 1 / x[3]; else v = 0; endif; my_model = v; }",
      "my_model(x[3], a[1]) { array t[4]; t = [1, -2, 3, -4]; my_model = t[x[1]] * x[2]; }",
      "my_model(x[3], a[1]) { if (x[1] < 0) then t = 1; endif; my_model = t; }",
  };
  for (const char* m : models) {
    Compiled c = compile_text(m);
    ASSERT_TRUE(c.tape) << c.messages;
    check_tape(c.tape, -3, 5, 5, m);
  }
}

TEST(Interval, CorpusModels) {
  std::string dir = std::string(HFX_SHARED_DIR) + "/corpus/models";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "../shared/corpus is absent";
  for (auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".hf") continue;
    std::vector<Diagnostic> diags;
    auto program = Program::parse_file(e.path().string(), diags);
    if (!program) continue;
    CompileOptions o;
    if (program->objects()[program->default_object()].a_dim >= 1) o.a = {1};
    auto tape = compile(*program, program->default_object(), o, diags);
    ASSERT_TRUE(tape);
    check_tape(tape, -8, 8, 3, e.path().filename().string(), 20, 20);
  }
}

namespace {

// eval4() over four boxes gives bit for bit what eval() gives for each, and prune4(k)
// the same tape as prune() (boxes from tiny to overflowing, where inf - inf appears).
void check_four_wide(const std::shared_ptr<const Tape>& tape, double lo, double hi, unsigned seed, const std::string& what) {
  ASSERT_TRUE(IntervalEvaluator::four_wide(*tape)) << what;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  IntervalEvaluator one(tape), four(tape);
  for (int round = 0; round < 40; ++round) {
    std::vector<std::vector<Interval>> boxes(4, std::vector<Interval>(tape->x_dim));
    const Interval* x[4];
    for (int k = 0; k < 4; ++k) {
      double size = std::pow(10.0, std::uniform_real_distribution<double>(-4, round % 8 == 7 ? 300 : 0.5)(rng));
      for (Interval& iv : boxes[k]) {
        double c = u(rng);
        iv = {c - size, c + size * std::uniform_real_distribution<double>(0, 2)(rng)};
      }
      if (round % 5 == 4) boxes[k][0] = {boxes[k][0].lo, boxes[k][0].lo};  // a point in one axis
      x[k] = boxes[k].data();
    }
    Interval F4[4];
    bool may_fail4[4];
    four.eval4(x, nullptr, F4, may_fail4);
    for (int k = 0; k < 4; ++k) {
      bool may_fail = true;
      Interval F = one.eval(x[k], nullptr, &may_fail);
      EXPECT_EQ(may_fail, may_fail4[k]) << what << " box " << k;
      EXPECT_EQ(std::memcmp(&F, &F4[k], sizeof F), 0)
          << what << " box " << k << ": [" << F.lo << ", " << F.hi << "] vs [" << F4[k].lo << ", " << F4[k].hi << "]";
      EXPECT_EQ(disassemble(*one.prune()), disassemble(*four.prune4(k))) << what << " box " << k;
    }
  }
}

}  // namespace

// A straight-line tape that writes a register twice (not single assignment: prune() keeps
// its registers): a write ends the register's lifetime, so the first values of r3 and r4
// die; the decided min becomes a mov; the check that cannot fire goes, the sqrt that
// cannot fail stays for its value, disarmed.
TEST(Interval, PruningATapeThatReusesRegisters) {
  auto t = std::make_shared<Tape>();
  t->object_name = "reuse";
  t->x_dim = 2;
  t->constant_pool = std::make_shared<const std::vector<double>>(std::vector<double>{1.0});
  t->x_regs = {1, 2};
  t->strings = {"boom"};
  t->code = {
      {Op::Sin, 3, 1, -1, -1, kGuardAlways, -1},
      {Op::Add, 4, 1, 0, -1, kGuardAlways, -1},
      {Op::Mul, 3, 2, 2, -1, kGuardAlways, -1},
      {Op::Min, 4, 4, 3, -1, kGuardAlways, -1},
      {Op::AssertFinite, -1, 4, 0, -1, kGuardAlways, -1},
      {Op::Sqrt, 5, 1, -1, -1, kGuardAlways, -1},
      {Op::Add, 4, 4, 5, -1, kGuardAlways, -1},
  };
  t->num_regs = 6;
  t->f_reg = 4;
  t->family = 0x5e05e;
  const std::shared_ptr<const Tape> tape = t;
  IntervalEvaluator ie(tape);
  const Interval box[2] = {{5, 6}, {0, 1}};
  bool may_fail = true;
  ie.eval(box, nullptr, &may_fail);
  EXPECT_FALSE(may_fail);
  auto pruned = ie.prune();
  EXPECT_EQ(disassemble(*pruned),
            "; reuse: 4 instructions, 6 registers, 1 constants\n"
            "  r0 = 1\n  r1 = x[1]\n  r2 = x[2]\n"
            "  0: r3 = mul r2 r2\n  1: r4 = mov r3\n  2: r5 = sqrt r1\n  3: r4 = add r4 r5\n  F = r4\n");
  ASSERT_EQ(pruned->size(), 4u);
  EXPECT_EQ(pruned->code[2].guard, kGuardNever);
  ScalarEvaluator full(tape), small(pruned);
  for (double x1 : {5.0, 5.5, 6.0})
    for (double x2 : {0.0, 0.25, 1.0}) {
      const double x[2] = {x1, x2};
      double f = 0, g = 1;
      ASSERT_TRUE(full.eval(x, nullptr, &f, nullptr, nullptr));
      ASSERT_TRUE(small.eval(x, nullptr, &g, nullptr, nullptr));
      EXPECT_EQ(f, g) << x1 << " " << x2;
    }
}

TEST(Interval, FourBoxesAtOnceAsOneByOne) {
  const char* models[] = {
      "my_model(x[3], a[1]) { my_model = max(min(x[1] * x[2] - x[3], x[1] * x[1] + 1), -abs(x[2]) + x[3] * x[3]); }",
      "my_model(x[3], a[1]) { my_model = min(max(x[1], x[2] * 1e300), min(x[3] - x[1] * 1e300, x[2] + x[1] * 1e300)); }",
  };
  for (const char* m : models) {
    Compiled c = compile_text(m);
    ASSERT_TRUE(c.tape) << c.messages;
    check_four_wide(c.tape, -3, 3, 7, m);
  }
  EXPECT_FALSE(IntervalEvaluator::four_wide(*compile_text("my_model(x[3], a[1]) { my_model = x[1] / x[2]; }").tape));
  auto tape = prospero_tape();
  if (!tape) GTEST_SKIP() << "../shared/bench/prospero.vm is absent";
  check_four_wide(tape, -1, 1, 3, "prospero");
}

TEST(Sampler, ProsperoMatchesBruteForce) {
  if (!std::filesystem::exists(std::string(HFX_SHARED_DIR) + "/bench")) GTEST_SKIP() << "../shared/bench is absent";
  auto tape = prospero_tape();
  ASSERT_TRUE(tape);
  SliceRequest r;
  r.width = r.height = 1024;
  r.u0 = r.v0 = -1;
  r.u1 = r.v1 = 1;
  Slice s = sample_slice(tape, r);
  EXPECT_EQ(s.stats.inside, 132816);  // ../shared/bench/README.md
  EXPECT_GT(s.stats.culled, 0);
  EXPECT_LT(s.stats.tape_mean, tape->size() / 4.0);
  // Pixel by pixel against unpruned batch evaluation on a few rows.
  BatchEvaluator<float> batch(tape);
  std::vector<float> xs(1024), ys(1024), f(1024);
  for (int j = 0; j < 1024; j += 97) {
    for (int i = 0; i < 1024; ++i) {
      xs[i] = static_cast<float>(-1 + (i + 0.5) * 2.0 / 1024);
      ys[i] = static_cast<float>(1 - (j + 0.5) * 2.0 / 1024);
    }
    const float* x[2] = {xs.data(), ys.data()};
    batch.eval(1024, x, nullptr, f.data(), nullptr, nullptr);
    for (int i = 0; i < 1024; ++i) ASSERT_EQ(f[i] > 0, s.f[size_t(j) * 1024 + i] > 0) << "pixel " << i << "," << j;
  }
}

TEST(Sampler, ModelsMatchBruteForceWithAttributesAndErrors) {
  const char* models[] = {
      "my_model(x[3], a[1], s[3]) { array c[3]; c = [1, 0, 0]; f = hfSphere(x, c, 3) | hfSphere(x, c, 1.5);"
      " s[1] = x[1]; s[2] = x[2] / 10; my_model = f; }",
      "my_model(x[3], a[1]) { my_model = 4 - sqrt(x[1] * x[1] + x[2] * x[2]) + 1 / (x[1] - 2.5); }",
      "my_model(x[3], a[1]) { r = 0; n = 0; while (r < x[1] * x[1] + x[2] * x[2]) loop r = r + 1; n = n + 1;"
      " endloop; my_model = 10 - n; }",
  };
  for (const char* m : models) {
    Compiled c = compile_text(m);
    ASSERT_TRUE(c.tape) << c.messages;
    SliceRequest r;
    r.width = 200;
    r.height = 150;
    r.u0 = -6;
    r.u1 = 6;
    r.v0 = -5;
    r.v1 = 5;
    r.attributes = true;
    r.threads = 2;
    Slice s = sample_slice(c.tape, r);
    ScalarEvaluator ev(c.tape);
    long inside = 0;
    for (int j = 0; j < r.height; ++j)
      for (int i = 0; i < r.width; ++i) {
        double x[3] = {-6 + (i + 0.5) * 12.0 / 200, 5 - (j + 0.5) * 10.0 / 150, 0}, f;
        std::vector<double> sv(c.tape->s_dim);
        bool ok = ev.eval(x, nullptr, &f, sv.data(), nullptr);
        size_t q = size_t(j) * r.width + i;
        ASSERT_EQ(!ok, s.error[q] != 0) << m << " pixel " << i << "," << j;
        if (!ok) continue;
        inside += f > 0;
        ASSERT_EQ(f > 0, s.f[q] > 0) << m << " pixel " << i << "," << j << " f=" << f;
        if (f > 0) {
          for (int k = 0; k < c.tape->s_dim; ++k) EXPECT_NEAR(sv[k], s.s[q * c.tape->s_dim + k], 1e-5);
        }
      }
    EXPECT_EQ(inside, s.stats.inside) << m;
    if (s.stats.errors) {
      EXPECT_FALSE(s.first_error.empty());
    }
  }
}
