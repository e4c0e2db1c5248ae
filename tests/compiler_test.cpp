// The compiler's passes (folding, unrolling, if-conversion, CSE, DCE, loops) and the
// scalar evaluator's runtime semantics.
#include <cmath>

#include "test_util.h"

using namespace hfx;
using namespace hfx::test;

static size_t count_op(const Tape& t, Op op) {
  size_t n = 0;
  for (const Instr& in : t.code) n += in.op == op;
  return n;
}

TEST(Compiler, FoldsConstantsCompletely) {
  Compiled c = compile_text("my_model(x[3], a[1]) { p = 2^3^2; q = sqrt(16) + max(1, 2); my_model = p + q; }");
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_EQ(c.tape->size(), 0u) << disassemble(*c.tape);
  EXPECT_DOUBLE_EQ(eval_at(*c.tape, {0, 0, 0}).f, 64 + 4 + 2);
}

TEST(Compiler, PartialEvaluationOfParameters) {
  // a[1] selects a branch at compile time: only one primitive is left in the tape.
  const char* model =
      "my_model(x[3], a[1]) { array c[3]; c = [0, 0, 0]; f = 0;"
      " if (a[1] = 1) then f = hfSphere(x, c, 2); endif;"
      " if (a[1] = 2) then f = x[1] * x[2] * x[3] * 7; endif;"
      " my_model = f; }";
  CompileOptions o1;
  o1.a = {1};
  o1.lower = false;  // hfSphere stays one native call
  Compiled c1 = compile_text(model, o1);
  ASSERT_TRUE(c1.tape) << c1.messages;
  EXPECT_EQ(c1.tape->size(), 1u) << disassemble(*c1.tape);
  EXPECT_DOUBLE_EQ(eval_at(*c1.tape, {1, 0, 0}).f, 3);
  CompileOptions o2;
  o2.a = {2};
  Compiled c2 = compile_text(model, o2);
  ASSERT_TRUE(c2.tape);
  EXPECT_EQ(count_op(*c2.tape, Op::Call), 0u);
  EXPECT_DOUBLE_EQ(eval_at(*c2.tape, {1, 2, 3}).f, 42);
}

TEST(Compiler, UnrollsStaticLoops) {
  Compiled c = compile_text(
      "my_model(x[3], a[1]) { t = 0; i = 1; while (i <= 10) loop t = t + x[1] * i; i = i + 1; endloop;"
      " my_model = t; }");
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_TRUE(c.tape->straight_line()) << disassemble(*c.tape);
  EXPECT_DOUBLE_EQ(eval_at(*c.tape, {2, 0, 0}).f, 2 * 55);
}

TEST(Compiler, KeepsDataDependentLoops) {
  Compiled c = compile_text(
      "my_model(x[3], a[1]) { r = 0; n = 0; while (r < x[1]) loop r = r + 0.5; n = n + 1; endloop; my_model = n; }");
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_FALSE(c.tape->straight_line());
  EXPECT_DOUBLE_EQ(eval_at(*c.tape, {2, 0, 0}).f, 4);
  EXPECT_DOUBLE_EQ(eval_at(*c.tape, {-1, 0, 0}).f, 0);
}

TEST(Compiler, LoopCarriedSwapIsAParallelMove) {
  Point p = run(
      "my_model(x[3], a[1]) { p = 1; q = 2; k = 0; while (k < x[1]) loop t = p; p = q; q = t; k = k + 1; endloop;"
      " my_model = p * 10 + q; }",
      {3, 0, 0});
  ASSERT_TRUE(p.ok) << p.error.message;
  EXPECT_DOUBLE_EQ(p.f, 21);  // three swaps
}

TEST(Compiler, RunawayLoopStopsAtTheLimit) {
  CompileOptions o;
  o.loop_limit = 1000;
  Point p = run("my_model(x[3], a[1]) { r = 0; while (r < x[1] + 1) loop r = r * 1; endloop; my_model = r; }", {0, 0, 0}, o);
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.error.message.find("iteration limit"), std::string::npos) << p.error.message;
  EXPECT_EQ(p.error.loc.line, 1);
}

TEST(Compiler, LoopThatNeverEndsIsReportedAtCompileTime) {
  Compiled c = compile_text("my_model(x[3], a[1]) { r = 1; while (r > 0) loop r = 1; endloop; my_model = r; }");
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_NE(c.messages.find("never ends"), std::string::npos) << c.messages;
  EXPECT_FALSE(eval_at(*c.tape, {0, 0, 0}).ok);
}

TEST(Compiler, IfConversionGuardsErrorsOfTheBranchNotTaken) {
  const char* model =
      "my_model(x[3], a[1]) { if (x[1] > 0) then v = 1 / x[2]; w = sqrt(x[2]); else v = 5; w = 0; endif;"
      " my_model = v + w; }";
  Compiled c = compile_text(model);
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_TRUE(c.tape->straight_line()) << disassemble(*c.tape);
  Point taken_ok = eval_at(*c.tape, {1, 4, 0});
  ASSERT_TRUE(taken_ok.ok);
  EXPECT_DOUBLE_EQ(taken_ok.f, 0.25 + 2);
  Point not_taken = eval_at(*c.tape, {-1, 0, 0});  // 1/0 and sqrt of a negative in the untaken branch
  ASSERT_TRUE(not_taken.ok) << not_taken.error.message;
  EXPECT_DOUBLE_EQ(not_taken.f, 5);
  Point taken_bad = eval_at(*c.tape, {1, 0, 0});
  EXPECT_FALSE(taken_bad.ok);
  EXPECT_NE(taken_bad.error.message.find("division by zero"), std::string::npos);
  EXPECT_EQ(taken_bad.error.loc.line, 1);
}

TEST(Compiler, UninitialisedOnOnePath) {
  Compiled c = compile_text("my_model(x[3], a[1]) { if (x[1] > 0) then t = 1; endif; my_model = t; }");
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_TRUE(eval_at(*c.tape, {1, 0, 0}).ok);
  Point p = eval_at(*c.tape, {-1, 0, 0});
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.error.message.find("before it is assigned"), std::string::npos) << p.error.message;
}

TEST(Compiler, RuntimeDomainErrors) {
  struct Case { const char* expr; double x; const char* message; };
  const Case cases[] = {
      {"1 / x[1]", 0, "division by zero"},        {"1 / x[1]", 1e-7, "division by zero"},
      {"sqrt(x[1])", -1, "square root"},          {"log(x[1])", 0, "logarithm"},
      {"logd(x[1])", -2, "logarithm"},            {"asin(x[1])", 1.5, "asin"},
      {"acos(x[1])", -1.5, "acos"},               {"tan(x[1])", 1.5707963267948966, "tangent"},
      {"x[1] ^ 0.5", -4, "negative value"},       {"x[1] ^ -1", 0, "zero raised"},
      {"mod(3, x[1])", 0.2, "mod by zero"},
  };
  for (const Case& k : cases) {
    Point p = run(std::string("my_model(x[3], a[1]) { my_model = ") + k.expr + "; }", {k.x, 0, 0});
    EXPECT_FALSE(p.ok) << k.expr << " at " << k.x;
    EXPECT_NE(p.error.message.find(k.message), std::string::npos) << k.expr << ": " << p.error.message;
  }
}

TEST(Compiler, PowerFollowsTheOriginal) {
  EXPECT_DOUBLE_EQ(run("my_model(x[3], a[1]) { my_model = x[1] ^ 3; }", {-2, 0, 0}).f, -8);
  EXPECT_DOUBLE_EQ(run("my_model(x[3], a[1]) { my_model = x[1] ^ -2; }", {-2, 0, 0}).f, 0.25);
  EXPECT_DOUBLE_EQ(run("my_model(x[3], a[1]) { my_model = x[1] ^ 2; }", {0, 0, 0}).f, 0);
  EXPECT_EQ(run("my_model(x[3], a[1]) { my_model = x[1] ^ 2; }", {5e-7, 0, 0}).f, 0);  // |b| < EPS: 0, not b*b
  EXPECT_EQ(run("my_model(x[3], a[1]) { my_model = x[1] ^ 5; }", {1.1, 0, 0}).f, 1.1 * 1.1 * 1.1 * 1.1 * 1.1);
  EXPECT_NEAR(run("my_model(x[3], a[1]) { my_model = x[1] ^ 0.5; }", {2, 0, 0}).f, std::sqrt(2.0), 1e-15);
  EXPECT_DOUBLE_EQ(run("my_model(x[3], a[1]) { my_model = -x[1]^2; }", {3, 0, 0}).f, 9);  // (-x)^2
}

TEST(Compiler, DynamicIndexAndRange) {
  const char* model = "my_model(x[3], a[1]) { array v[3]; v = [10, 20, 30]; v[x[2]] = 5; my_model = v[x[1]]; }";
  EXPECT_DOUBLE_EQ(run(model, {2, 1, 0}).f, 20);
  EXPECT_DOUBLE_EQ(run(model, {1.5, 2, 0}).f, 5);  // 1.5 rounds half up to 2
  Point p = run(model, {4, 1, 0});
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.error.message.find("out of range"), std::string::npos) << p.error.message;
  EXPECT_FALSE(run(model, {1, 0.2, 0}).ok);  // store index rounds to 0
}

TEST(Compiler, CommonSubexpressionsAreShared) {
  Compiled c = compile_text(
      "my_model(x[3], a[1]) { p = x[1]*x[1] + x[2]*x[2]; q = x[2]*x[2] + x[1]*x[1]; my_model = p - sqrt(q) + p; }");
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_EQ(count_op(*c.tape, Op::Mul), 2u) << disassemble(*c.tape);
  EXPECT_EQ(count_op(*c.tape, Op::Add), 2u) << disassemble(*c.tape);
}

TEST(Compiler, DeadCodeIsRemovedButErrorsAreKept) {
  Compiled c = compile_text(
      "my_model(x[3], a[1]) { unused = sin(x[1]) * cos(x[2]); checked = sqrt(x[3]); my_model = x[1]; }");
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_EQ(count_op(*c.tape, Op::Sin), 0u);
  EXPECT_EQ(count_op(*c.tape, Op::Sqrt), 1u);  // the original reports sqrt(-1) even if unused
  EXPECT_FALSE(eval_at(*c.tape, {1, 1, -1}).ok);
}

TEST(Compiler, SpaceMappingsModifyArraysInPlace) {
  Point p = run(
      "my_model(x[3], a[1]) { array xt[3], c[3]; xt[1] = x[1]; xt[2] = x[2]; xt[3] = x[3]; c = [0, 0, 0];"
      " t = hfShift3D(xt, 1, 2, 3); my_model = xt[1] * 100 + xt[2] * 10 + xt[3]; }",
      {1, 2, 3});
  ASSERT_TRUE(p.ok) << p.error.message;
  EXPECT_DOUBLE_EQ(p.f, 0);
}

TEST(Compiler, ObjectCallsCopySBack) {
  const char* model =
      "Paint(x[3], a[1], s[2]) { s[1] = x[1]; s[2] = s[2] + 1; Paint = 1; }"
      "my_model(x[3], a[1], s[2]) { array q[2]; q = [0, 5]; v = Paint(x, a, q); s[1] = q[1]; s[2] = q[2];"
      " my_model = v; }";
  Compiled c = compile_text(model);
  ASSERT_TRUE(c.tape) << c.messages;
  Point p = eval_at(*c.tape, {7, 0, 0});
  ASSERT_TRUE(p.ok);
  EXPECT_DOUBLE_EQ(p.s[0], 7);
  EXPECT_DOUBLE_EQ(p.s[1], 6);
}

// Name(x, a, sarr): the callee's s starts as a copy of sarr (unassigned elements stay
// unassigned) and is copied back, element by element.
TEST(Compiler, ObjectCallsCopySInAndBack) {
  const char* model =
      "Paint(x[3], a[1], s[3]) { s[2] = s[2] * 10 + s[1]; Paint = s[3]; }"
      "my_model(x[3], a[1], s[3]) { array q[3]; q = [1, 2, 3]; v = Paint(x, a, q); s[1] = q[1]; s[2] = q[2];"
      " s[3] = Paint(x, a, s) + v; my_model = v; }";
  Compiled c = compile_text(model);
  ASSERT_TRUE(c.tape) << c.messages;
  Point p = eval_at(*c.tape, {0, 0, 0}, {0, 0, 7});
  ASSERT_TRUE(p.ok) << p.error.message;
  EXPECT_DOUBLE_EQ(p.f, 3);
  // Paint(x, a, s) runs on s = (1, 21, 7): s[2] = 211, returns 7; then s[3] = 7 + 3.
  EXPECT_DOUBLE_EQ(p.s[0], 1);
  EXPECT_DOUBLE_EQ(p.s[1], 211);
  EXPECT_DOUBLE_EQ(p.s[2], 10);
  // A callee reading an element the caller never assigned: a runtime error in the callee.
  Compiled u = compile_text(
      "Rd(x[3], a[1], s[2]) { Rd = s[2]; }"
      "my_model(x[3], a[1]) { array q[2]; q[1] = 1; if (x[1] > 0) then q[2] = 2; endif; my_model = Rd(x, a, q); }");
  ASSERT_TRUE(u.tape) << u.messages;
  EXPECT_TRUE(eval_at(*u.tape, {1, 0, 0}).ok);
  Point bad = eval_at(*u.tape, {-1, 0, 0});
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.message.find("used before it is assigned"), std::string::npos) << bad.error.message;
}

// Name(x, a) with a callee of s[1] (or no s): it runs on the caller's own s[1], copied in
// and copied back.
TEST(Compiler, TwoArgumentCallsRunOnTheCallersS1) {
  const char* model =
      "Add(x[3], a[1], s[1]) { s[1] = s[1] + a[1]; Add = 1; }"
      "my_model(x[3], a[1], s[2]) { array k[1]; k = [5]; u = Add(x, k); u = Add(x, k); s[2] = s[1] * 2;"
      " my_model = u; }";
  Compiled c = compile_text(model);
  ASSERT_TRUE(c.tape) << c.messages;
  Point p = eval_at(*c.tape, {0, 0, 0}, {0.5, 100});
  ASSERT_TRUE(p.ok) << p.error.message;
  EXPECT_DOUBLE_EQ(p.s[0], 10.5);  // the incoming s[1] plus 5, twice
  EXPECT_DOUBLE_EQ(p.s[1], 21);
  // A caller without s has the cell s[1] too, at 0: the second call sees the first's value.
  Point q = run(
      "Add(x[3], a[1], s[1]) { s[1] = s[1] + a[1]; Add = s[1]; }"
      "my_model(x[3], a[1]) { array k[1]; k = [5]; u = Add(x, k); v = Add(x, k); my_model = u * 100 + v; }");
  ASSERT_TRUE(q.ok) << q.error.message;
  EXPECT_DOUBLE_EQ(q.f, 5 * 100 + 10);
  // Through a callee without s: Mid runs on the caller's s[1] and passes it on to Add.
  Point r = eval_at(*compile_text("Add(x[3], a[1], s[1]) { s[1] = s[1] + a[1]; Add = 1; }"
                                  "Mid(x[3], a[1]) { array k[1]; k = [3]; t = Add(x, k); t = Add(x, k); Mid = t; }"
                                  "my_model(x[3], a[1], s[1]) { v = Mid(x, a); my_model = v; }")
                         .tape,
                     {0, 0, 0}, {1});
  ASSERT_TRUE(r.ok) << r.error.message;
  EXPECT_DOUBLE_EQ(r.s[0], 7);
  // In a data-dependent if and in a loop that stays a loop (s[1] is carried).
  const char* loops =
      "Add(x[3], a[1], s[1]) { s[1] = s[1] + a[1]; Add = 1; }"
      "my_model(x[3], a[1], s[1]) { array k[1]; k = [2]; if (x[2] > 0) then t = Add(x, k); endif;"
      " n = 0; while (n < x[1]) loop t = Add(x, k); n = n + 1; endloop; my_model = n; }";
  Compiled l = compile_text(loops);
  ASSERT_TRUE(l.tape) << l.messages;
  EXPECT_FALSE(l.tape->straight_line());
  EXPECT_DOUBLE_EQ(eval_at(*l.tape, {3, 1, 0}).s[0], 8);
  EXPECT_DOUBLE_EQ(eval_at(*l.tape, {3, -1, 0}).s[0], 6);
  EXPECT_DOUBLE_EQ(eval_at(*l.tape, {0, -1, 0}, {0.25}).s[0], 0.25);
}

// Name(x, a, sarr) with a callee without s: its s size is 1, so sarr has one element; the
// callee's hidden s[1] starts from sarr[1] and is copied back into it. The callee cannot
// write s itself, so sarr[1] changes only through its own two-argument calls.
TEST(Compiler, ThreeArgumentCallsOfACalleeWithoutS) {
  const char* model =
      "Add(x[3], a[1], s[1]) { s[1] = s[1] + a[1]; Add = 1; }"
      "Mid(x[3], a[1]) { array k[1]; k = [3]; t = Add(x, k); Mid = t; }"
      "Sph(x[3], a[1]) { Sph = x[1]; }"
      "my_model(x[3], a[1], s[2]) { array q[1], r[1]; q = [10]; r = [4]; v = Mid(x, a, q); v = Mid(x, a, q);"
      " w = Sph(x, a, r); s[2] = q[1] * 100 + r[1]; my_model = v + w; }";
  Compiled c = compile_text(model);
  ASSERT_TRUE(c.tape) << c.messages;
  Point p = eval_at(*c.tape, {2, 0, 0}, {0.5, 0});
  ASSERT_TRUE(p.ok) << p.error.message;
  EXPECT_DOUBLE_EQ(p.f, 1 + 2);
  EXPECT_DOUBLE_EQ(p.s[0], 0.5);               // the caller's own s[1] is not the callee's here
  EXPECT_DOUBLE_EQ(p.s[1], (10 + 3 + 3) * 100 + 4);  // q[1] through Add twice; r[1] unchanged
  // Passing the caller's own one-element s.
  Point o = eval_at(*compile_text("Add(x[3], a[1], s[1]) { s[1] = s[1] + a[1]; Add = s[1]; }"
                                  "Mid(x[3], a[1]) { array k[1]; k = [3]; Mid = Add(x, k); }"
                                  "my_model(x[3], a[1], s[1]) { v = Mid(x, a, s); my_model = v * 10; }")
                         .tape,
                     {0, 0, 0}, {1});
  ASSERT_TRUE(o.ok) << o.error.message;
  EXPECT_DOUBLE_EQ(o.f, 40);
  EXPECT_DOUBLE_EQ(o.s[0], 4);
  // A two-element sarr is rejected before compiling.
  Compiled bad = compile_text("Sph(x[3], a[1]) { Sph = x[1]; }"
                              "my_model(x[3], a[1], s[2]) { my_model = Sph(x, a, s); }");
  EXPECT_FALSE(bad.tape);
  EXPECT_NE(bad.messages.find("wrong number of items in array"), std::string::npos) << bad.messages;
}

TEST(Compiler, AttributesStartFromTheGivenValuesAtEveryPoint) {
  Compiled c = compile_text("my_model(x[3], a[1], s[2]) { s[1] = s[1] + x[1]; my_model = 1; }");
  ASSERT_TRUE(c.tape) << c.messages;
  ScalarEvaluator ev(c.tape);
  double x[3] = {1, 0, 0}, s_in[2] = {10, 20}, s[2], f;
  ASSERT_TRUE(ev.eval(x, s_in, &f, s, nullptr));
  ASSERT_TRUE(ev.eval(x, s_in, &f, s, nullptr));
  EXPECT_DOUBLE_EQ(s[0], 11);  // not 12: nothing leaks from the previous point
  EXPECT_DOUBLE_EQ(s[1], 20);
  ASSERT_TRUE(ev.eval(x, nullptr, &f, s, nullptr));
  EXPECT_DOUBLE_EQ(s[0], 1);
}

TEST(Compiler, SignIsFixed) {
  EXPECT_DOUBLE_EQ(run("my_model(x[3], a[1]) { my_model = sign(x[1]); }", {-3, 0, 0}).f, -1);
  EXPECT_DOUBLE_EQ(run("my_model(x[3], a[1]) { my_model = sign(x[1]); }", {0, 0, 0}).f, 0);
  EXPECT_DOUBLE_EQ(run("my_model(x[3], a[1]) { my_model = mod(7.6, 3); }").f, 2);
}

TEST(Compiler, TooManyParameters) {
  CompileOptions o;
  o.a = {1, 2};
  Compiled c = compile_text("my_model(x[3], a[1]) { my_model = a[1]; }", o);
  EXPECT_FALSE(c.tape);
  EXPECT_NE(c.messages.find("takes 1 parameter"), std::string::npos) << c.messages;
}

TEST(VmReader, ReadsAFidgetTape) {
  std::vector<Diagnostic> d;
  auto p = Program::parse("circle.vm", "# a circle\n_0 var-x\n_1 var-y\n_2 square _0\n_3 square _1\n_4 add _2 _3\n"
                                       "_5 sqrt _4\n_6 const 0.5\n_7 sub _5 _6\n", d);
  ASSERT_TRUE(p);
  auto t = compile(*p, 0, {}, d);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->x_dim, 2);
  EXPECT_DOUBLE_EQ(eval_at(*t, {0, 0}).f, 0.5);  // F = -value: inside is positive
  EXPECT_DOUBLE_EQ(eval_at(*t, {1, 0}).f, -0.5);
}

TEST(VmReader, ReportsBadLines) {
  std::vector<Diagnostic> d;
  auto p = Program::parse("bad.vm", "_0 var-x\n_1 frobnicate _0\n_2 add _0 _9\n", d);
  EXPECT_FALSE(p);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].loc.line, 2);
  EXPECT_NE(d[0].message.find("frobnicate"), std::string::npos);
  EXPECT_EQ(d[1].loc.line, 3);
  EXPECT_EQ(d[0].loc.col, 4);  // the operation's column
  EXPECT_NE(d[1].message.find("'_9'"), std::string::npos) << d[1].message;
}

TEST(VmReader, CrlfTabsCommentsAndBadConstants) {
  std::vector<Diagnostic> d;
  auto p = Program::parse("ok.vm", "# c\r\n\t_0\tvar-x\r\n\r\n_1 const   2.5\r\n_2 mul _0 _1\r\n", d);
  ASSERT_TRUE(p);
  auto t = compile(*p, 0, {}, d);
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(eval_at(*t, {2, 0}).f, -5.0);
  d.clear();
  EXPECT_FALSE(Program::parse("bad.vm", "_0 const 1.5x\n_1 const\n_2\n", d));
  ASSERT_EQ(d.size(), 3u);
  EXPECT_NE(d[0].message.find("'1.5x'"), std::string::npos) << d[0].message;
  EXPECT_EQ(d[1].loc.line, 2);
  EXPECT_EQ(d[2].loc.line, 3);
  EXPECT_EQ(d[2].loc.col, 1);
}

TEST(VmReader, Prospero) {
  std::string path = std::string(HFX_SHARED_DIR) + "/bench/prospero.vm";
  std::vector<Diagnostic> d;
  auto p = Program::parse_file(path, d);
  if (!p && !d.empty() && d[0].message.find("cannot open") != std::string::npos)
    GTEST_SKIP() << "no " << path << " (../shared/bench is absent)";
  ASSERT_TRUE(p);
  auto t = compile(*p, 0, {}, d);
  ASSERT_TRUE(t);
  EXPECT_TRUE(t->straight_line());
  // A coarse 64x64 image over [-1,1]^2 at pixel centres: some inside, some outside.
  ScalarEvaluator ev(t);
  int inside = 0;
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i) {
      double x[2] = {-1 + (i + 0.5) / 32.0, 1 - (j + 0.5) / 32.0}, f;
      ASSERT_TRUE(ev.eval(x, nullptr, &f, nullptr, nullptr));
      inside += f > 0;
    }
  EXPECT_GT(inside, 200);
  EXPECT_LT(inside, 4096 - 200);
}

TEST(Compiler, AddingZeroKeepsIeeeSignedZeros) {
  // -0 + 0 is +0 in IEEE arithmetic (and in the original); atan2 tells the two apart.
  Point p = run("my_model(x[3], a[1]) { z = x[1] * 0; my_model = atan2(0, -z + 0); }", {1, 0, 0});
  ASSERT_TRUE(p.ok);
  EXPECT_EQ(p.f, 0.0);
}

TEST(Program, DeclaredColorspace) {
  Compiled c = compile_text("-- a model\n  --  ColorSpace:  ACEScg  \nmy_model(x[3], a[1]) { my_model = 1; }");
  ASSERT_TRUE(c.program) << c.messages;
  EXPECT_EQ(c.program->declared_colorspace(), "ACEScg");
  EXPECT_EQ(compile_text("my_model(x[3], a[1]) { my_model = 1; } -- colours in sRGB").program->declared_colorspace(), "");
}

// Tape::interpreted_nodes counts what a tree-walking interpreter evaluates per point,
// whatever the compiler folds away (bench/corpus_table.py estimates the original from it).
TEST(Compiler, InterpretedNodesCountWhatAnInterpreterEvaluates) {
  auto nodes = [](const std::string& body) {
    Compiled c = compile_text("my_model(x[3], a[1])\n{\n array c[4];\n" + body + "\n}\n");
    EXPECT_TRUE(c.tape) << c.messages;
    return c.tape ? static_cast<long>(c.tape->interpreted_nodes) : -1L;
  };
  // r = x[1] * 2: the statement, '*', x[1] and its index, 2; the result: r and its store.
  EXPECT_EQ(nodes("r = x[1] * 2;\n my_model = r;"), 7);
  // An array literal: the statement and a number and a store per element, even if unused.
  EXPECT_EQ(nodes("c = [1, 2, 3, 4];\n r = x[1] * 2;\n my_model = r;"), 7 + 9);
  // An unrolled loop: every iteration (condition i < n: 3 nodes, body i = i + 1: 4 nodes).
  const long three = nodes("i = 1; while (i < 4) loop i = i + 1; endloop;\n my_model = x[1] + i;");
  const long six = nodes("i = 1; while (i < 7) loop i = i + 1; endloop;\n my_model = x[1] + i;");
  EXPECT_EQ(six - three, 3 * 7);
  // A folded condition: only the branch taken; a data-dependent one: the cheaper branch.
  const long taken = nodes("if (a[1] = 0) then r = x[1]; else r = x[1] * x[2] * x[3]; endif;\n my_model = r;");
  const long other = nodes("if (a[1] = 1) then r = x[1]; else r = x[1] * x[2] * x[3]; endif;\n my_model = r;");
  EXPECT_EQ(other - taken, 6);  // two '*' and two x[k] with their indices
  const long dynamic = nodes("if (x[3] > 0) then r = x[1]; else r = x[1] * x[2] * x[3]; endif;\n my_model = r;");
  EXPECT_EQ(dynamic, taken);  // x[3] > 0 and a[1] = 0 are four nodes each
}
