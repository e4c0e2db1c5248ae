// Sema: name resolution (refs, scalar slots) and every semantic error and warning.
#include <gtest/gtest.h>

#include "hfx/library.h"
#include "hfx/opcodes.h"
#include "hfx/program.h"
#include "lang/ast.h"
#include "lang/frontend.h"
#include "lang/lexer.h"

using namespace hfx;
using ast::Expr;
using ast::Ref;
using ast::Stmt;

namespace {

// "m(x[3], a[1]) { " is 16 characters: the body starts at column 17.
const std::string P = "m(x[3], a[1]) { ";

struct Checked {
  std::unique_ptr<ast::Module> module;
  std::vector<Diagnostic> diags;
};

std::string list(const std::vector<Diagnostic>& d) {
  std::string s;
  for (const Diagnostic& x : d)
    s += std::string(x.severity == Severity::Error ? "E " : "W ") + std::to_string(x.loc.line) + ":" +
         std::to_string(x.loc.col) + ": " + x.message + " [" + x.hint + "]\n";
  return s;
}

Checked check(const std::string& src) {
  Checked c;
  SourceFile f("t.hf", src);
  c.module = parse_module(f, c.diags);
  EXPECT_FALSE(has_errors(c.diags)) << "syntax error in test program:\n" << src << "\n" << list(c.diags);
  check_module(*c.module, f, c.diags);
  return c;
}

// Exactly one diagnostic of `sev`, containing `text` at line:col; returns it.
Diagnostic expect_one(const std::string& src, Severity sev, const std::string& text, int line, int col) {
  Checked c = check(src);
  int n = 0;
  Diagnostic found;
  bool ok = false;
  for (const Diagnostic& d : c.diags) {
    if (d.severity != sev) continue;
    ++n;
    if (d.message.find(text) != std::string::npos && d.loc.line == line && d.loc.col == col) {
      found = d;
      ok = true;
    }
  }
  EXPECT_TRUE(ok) << "want '" << text << "' at " << line << ":" << col << " in:\n" << src << "\ngot:\n" << list(c.diags);
  EXPECT_EQ(n, 1) << src << "\n" << list(c.diags);
  return found;
}
Diagnostic expect_error(const std::string& src, const std::string& text, int line, int col) {
  return expect_one(src, Severity::Error, text, line, col);
}
Diagnostic expect_warning(const std::string& src, const std::string& text, int line, int col) {
  return expect_one(src, Severity::Warning, text, line, col);
}
void expect_clean(const std::string& src) {
  Checked c = check(src);
  EXPECT_TRUE(c.diags.empty()) << src << "\n" << list(c.diags);
}

}  // namespace

TEST(Sema, ResolvesNames) {
  Checked c = check(
      "sph(x[3], a[4], s[2]) { array c[3]; c[1] = a[1]; c[2] = a[2]; c[3] = a[3]; sph = hfSphere(x, c, a[4]); }\n"
      "my_model(x[3], a[1], s[2]) {\n"
      "  array ctr[3], aa[4];\n"
      "  ctr = [0, 0, 0]; aa = [0, 0, 0, 1];\n"
      "  r = 2; q = r * 3;\n"
      "  if q > 1 then r = sqrt(q); w = max(r, q); endif;\n"
      "  s[1] = r;\n"
      "  my_model = (SPH(x, aa, s) | hfSphere(x, ctr, r)) + w;\n"
      "}\n");
  ASSERT_FALSE(has_errors(c.diags)) << list(c.diags);
  const ast::Object& o = c.module->objects[1];
  EXPECT_EQ(o.scalars, (std::vector<std::string>{"r", "q", "w"}));
  // r = 2
  EXPECT_EQ(o.body[2].ref, Ref::Scalar);
  EXPECT_EQ(o.body[2].ref_index, 0);
  // q = r * 3
  EXPECT_EQ(o.body[3].ref_index, 1);
  EXPECT_EQ(o.body[3].value->args[0]->ref, Ref::Scalar);
  EXPECT_EQ(o.body[3].value->args[0]->ref_index, 0);
  // ctr = [...], aa = [...]
  EXPECT_EQ(o.body[0].ref, Ref::Array);
  EXPECT_EQ(o.body[0].ref_index, 0);
  EXPECT_EQ(o.body[1].ref_index, 1);
  // if: sqrt and max
  const Stmt& iff = o.body[4];
  EXPECT_EQ(iff.body[0].value->ref, Ref::Builtin);
  EXPECT_EQ(iff.body[0].value->ref_index, static_cast<int>(Op::Sqrt));
  EXPECT_EQ(iff.body[1].value->ref_index, static_cast<int>(Op::Max));
  EXPECT_EQ(iff.body[1].ref_index, 2);
  // s[1] = r
  EXPECT_EQ(o.body[5].ref, Ref::S);
  // result: (sph(x, aa, s) | hfSphere(x, ctr, r)) + w
  const Expr& add = *o.result;
  const Expr& uni = *add.args[0];
  const Expr& call = *uni.args[0];
  EXPECT_EQ(call.ref, Ref::Object);
  EXPECT_EQ(call.ref_index, 0);
  EXPECT_EQ(call.args[0]->ref, Ref::X);
  EXPECT_EQ(call.args[1]->ref, Ref::Array);
  EXPECT_EQ(call.args[1]->ref_index, 1);
  EXPECT_EQ(call.args[2]->ref, Ref::S);
  const Expr& lib = *uni.args[1];
  EXPECT_EQ(lib.ref, Ref::Library);
  EXPECT_EQ(lib.ref_index, lib::find("hfSphere"));
  EXPECT_EQ(lib.args[2]->ref, Ref::Scalar);
  EXPECT_EQ(add.args[1]->ref, Ref::Scalar);
  EXPECT_EQ(add.args[1]->ref_index, 2);
  // In the first object: c[1] = a[1]
  const ast::Object& s0 = c.module->objects[0];
  EXPECT_EQ(s0.body[0].ref, Ref::Array);
  EXPECT_EQ(s0.body[0].value->ref, Ref::A);
  EXPECT_TRUE(s0.scalars.empty());
}

TEST(Sema, IndexRefs) {
  Checked c = check(P + "array c[2]; c[1] = x[2] + a[1]; m = c[2]; }");
  ASSERT_TRUE(c.diags.empty()) << list(c.diags);
  const ast::Object& o = c.module->objects[0];
  EXPECT_EQ(o.body[0].ref, Ref::Array);
  EXPECT_EQ(o.body[0].value->args[0]->ref, Ref::X);
  EXPECT_EQ(o.body[0].value->args[1]->ref, Ref::A);
  EXPECT_EQ(o.result->ref, Ref::Array);
  EXPECT_EQ(o.result->ref_index, 0);
}

TEST(Sema, ObjectNamesAreCaseInsensitive) {
  expect_clean("ColorSphere(x[3], a[1]) { colorsphere = 1; }\nM(x[3], a[1]) { m = COLORSPHERE(x, a); }");
}

TEST(SemaErrors, UsedBeforeAssigned) {
  Diagnostic d = expect_error(P + "t = u; u = 1; m = t; }", "variable 'u' is used before it is assigned", 1, 21);
  EXPECT_NE(d.hint.find("line 1"), std::string::npos);
  d = expect_error(P + "m = zz; }", "variable 'zz' is used before it is assigned", 1, 21);
  EXPECT_NE(d.hint.find("never assigned"), std::string::npos);
  expect_error(P + "t = t + 1; m = t; }", "variable 't' is used before it is assigned", 1, 21);
  // Assigned in a branch lexically earlier: fine (a run-time check remains).
  expect_clean(P + "if x[1] > 0 then t = 1; endif; m = t; }");
  // Only one message per variable.
  expect_error(P + "t = q + q; m = q; }", "variable 'q' is used before", 1, 21);
}

TEST(SemaErrors, Arrays) {
  Diagnostic d = expect_error(P + "t = c[1]; m = t; }", "array 'c' is not declared", 1, 21);
  EXPECT_NE(d.hint.find("array c[N];"), std::string::npos);
  expect_error(P + "m = hfSphere(x, ctr, 1); }", "array 'ctr' is not declared", 1, 33);
  expect_error(P + "x[1] = 2; m = 1; }", "cannot assign to 'x': the parameter arrays x and a are read-only", 1, 17);
  expect_error(P + "a = [1]; m = 1; }", "cannot assign to 'a'", 1, 17);
  expect_error(P + "x = 1; m = 1; }", "cannot assign to 'x'", 1, 17);
  expect_error(P + "array c[2]; c = 1; m = 1; }", "'c' is an array; assign an element", 1, 29);
  expect_error(P + "t = 1; u = t[1]; m = u; }", "'t' is a scalar variable, not an array", 1, 28);
  expect_error(P + "t = 1; t[1] = 2; m = t; }", "'t' is a scalar variable, not an array", 1, 24);
  expect_error(P + "array c[3]; c = [1, 2]; m = 1; }", "array 'c' has 3 elements but the literal has 2", 1, 29);
  expect_error(P + "array c[3]; t = c[4]; m = t; }", "index 4 is out of range: 'c' has 3 elements", 1, 35);
  expect_error(P + "array c[3]; c[0] = 1; m = 1; }", "index 0 is out of range", 1, 31);
  expect_error(P + "array c[3]; c[-1] = 1; m = 1; }", "index -1 is out of range", 1, 31);
  expect_error(P + "m = x[4]; }", "index 4 is out of range: 'x' has 3 elements", 1, 23);
  expect_clean(P + "array c[3]; c[3.4] = 1; c[0.5] = 2; m = c[1]; }");
  expect_error(P + "array c[3]; c[3.5] = 1; m = 1; }", "index 3.5 is out of range", 1, 31);
  d = expect_error(P + "array c[2], c[3]; m = 1; }", "array 'c' is declared twice", 1, 29);
  EXPECT_NE(d.hint.find("line 1"), std::string::npos);
  expect_error(P + "array x[2]; m = 1; }", "'x' is a parameter array and cannot be declared again", 1, 23);
  expect_error(P + "array c[2]; m = c; }", "array 'c' is used as a number", 1, 33);
  expect_error(P + "m = x; }", "array 'x' is used as a number", 1, 21);
}

TEST(SemaErrors, NameClashes) {
  expect_error(P + "array hfSphere[3]; m = 1; }", "the array name 'hfSphere' is the name of a function", 1, 23);
  expect_error(P + "sqrt = 1; m = 1; }", "'sqrt' is the name of a function and cannot be a variable", 1, 17);
  expect_error(P + "HFSPHERE = 1; m = 1; }", "'HFSPHERE' is the name of a function", 1, 17);
  expect_error("hfSphere(x[3], a[1]) { hfSphere = 1; }", "the object name 'hfSphere' is the name of a library function", 1,
               1);
  expect_error("sin(x[3], a[1]) { sin = 1; }", "is the name of a built-in function", 1, 1);
  Diagnostic d = expect_error("m(x[3], a[1]) { m = 1; }\nM(x[3], a[1]) { m = 2; }", "object 'M' is defined twice", 2, 1);
  EXPECT_NE(d.hint.find("line 1"), std::string::npos);
  expect_error(P + "array m[2]; m = 1; }", "the array 'm' has the name of its object", 1, 23);
  expect_error(P + "t = sqrt; m = 1; }", "'sqrt' is a function; call it", 1, 21);
}

TEST(SemaErrors, AttributesNeedS) {
  Diagnostic d = expect_error(P + "s[1] = 1; m = 1; }", "'s' is used but object 'm' declares no s[] parameter", 1, 17);
  EXPECT_NE(d.hint.find("m(x[3], a[1], s[3])"), std::string::npos);
  expect_error(P + "s = [1]; m = 1; }", "declares no s[] parameter", 1, 17);
  expect_error(P + "m = s[1]; }", "declares no s[] parameter", 1, 21);
  expect_clean("m(x[3], a[1], s[2]) { s[1] = 1; s = [1, 2]; m = s[2]; }");
  expect_error("m(x[3], a[1], s[2]) { s = 1; m = 1; }", "'s' is an array; assign an element", 1, 23);
  expect_error("m(x[3], a[1], s[2]) { s[3] = 1; m = 1; }", "index 3 is out of range: 's' has 2 elements", 1, 25);
}

TEST(SemaErrors, Functions) {
  Diagnostic d = expect_error(P + "array c[3]; m = hfSpher(x, c, 1); }", "unknown function 'hfSpher'", 1, 33);
  EXPECT_EQ(d.hint, "did you mean 'hfSphere'?");
  d = expect_error(P + "m = SQTR(2); }", "unknown function 'SQTR'", 1, 21);
  EXPECT_EQ(d.hint, "did you mean 'sqrt'?");
  d = expect_error(P + "m = qwertyuiop(2); }", "unknown function 'qwertyuiop'", 1, 21);
  EXPECT_EQ(d.hint.find("did you mean"), std::string::npos);

  d = expect_error(P + "array c[3]; m = hfSphere(x, c); }", "'hfSphere' takes 3 arguments, got 2", 1, 33);
  EXPECT_NE(d.hint.find("hfSphere(x[3], center[3], R)"), std::string::npos);
  d = expect_error(P + "m = sqrt(1, 2); }", "'sqrt' takes 1 argument, got 2", 1, 21);
  EXPECT_NE(d.hint.find("sqrt(v)"), std::string::npos);
  expect_error(P + "m = atan2(1); }", "'atan2' takes 2 arguments, got 1", 1, 21);

  d = expect_error(P + "array c[3]; m = hfSphere(x, c, c); }",
                   "argument 3 of 'hfSphere' must be a number, but 'c' is an array", 1, 48);
  EXPECT_NE(d.hint.find("hfSphere(x[3], center[3], R)"), std::string::npos);
  expect_error(P + "m = sqrt(x); }", "argument 1 of 'sqrt' must be a number, but 'x' is an array", 1, 26);
  expect_error(P + "array c[3]; m = hfSphere(x[1], c, 1); }",
               "argument 1 of 'hfSphere' must be an array (x, a, s or a declared array), found an expression", 1, 42);
}

TEST(SemaErrors, ArrayArgumentIsScalar) {
  expect_error(P + "t = 1; m = hfSphere(x, t, 1); }", "argument 2 of 'hfSphere' must be an array, but 't' is a scalar", 1,
               40);
}

TEST(SemaErrors, Strings) {
  expect_error(P + "t = \"abc\"; m = t; }", "a string is only allowed as a text argument of a library function", 1, 21);
  expect_error(P + "m = sqrt(\"a\"); }", "argument 1 of 'sqrt' must be a number, not a string", 1, 26);
  expect_error(P + "array c[3]; m = hfSphere(x, c, \"r\"); }", "argument 3 of 'hfSphere' must be a number, not a string", 1,
               48);
  expect_error(P + "array c[3]; m = hfSphere(\"x\", c, 1); }", "argument 1 of 'hfSphere' must be an array", 1, 42);
}

TEST(SemaErrors, ObjectCalls) {
  const std::string sph = "sph(x[3], a[2]) { sph = a[1]; }\n";
  expect_clean(sph + "m(x[3], a[2]) { m = sph(x, a); }");
  expect_error(P + "m = m(x, a); }", "object 'm' cannot call itself", 1, 21);
  Diagnostic d = expect_error(P + "m = later(x, a); }\nlater(x[3], a[1]) { later = 1; }",
                              "object 'later' is defined after 'm'; an object can only call objects defined before it", 1,
                              21);
  EXPECT_NE(d.hint.find("move 'later' above 'm'"), std::string::npos);
  expect_error(sph + "m(x[3], a[2]) { m = sph(x); }", "object 'sph' is called with 1 argument; it takes 2 or 3 arrays", 2,
               21);
  expect_error(sph + "m(x[3], a[2]) { m = sph(x, a, a, a); }", "called with 4 arguments", 2, 21);
  expect_error(sph + "m(x[3], a[2]) { m = sph(x, a[1]); }", "argument 2 of object 'sph' must be an array name", 2, 28);
  expect_error(sph + "m(x[3], a[2]) { m = sph(x, q); }", "array 'q' is not declared", 2, 28);
}

// Object calls: x, a and s arrays of exactly the callee's sizes ("wrong number of items in
// array", at the argument); Name(x, a) only for a callee with s[1] or no s.
TEST(SemaErrors, ObjectCallArraySizes) {
  const std::string sph = "sph(x[3], a[2]) { sph = a[1]; }\n";
  Diagnostic d = expect_error(sph + "m(x[2], a[2]) { m = sph(x, a); }",
                              "wrong number of items in array: the x array passed to 'sph' has 2 elements, but "
                              "'sph' declares x[3]",
                              2, 25);
  EXPECT_NE(d.hint.find("pass an array of exactly 3 elements"), std::string::npos) << d.hint;
  expect_error(sph + "m(x[4], a[2]) { m = sph(x, a); }", "the x array passed to 'sph' has 4 elements", 2, 25);
  expect_error(sph + "m(x[3], a[1]) { m = sph(x, a); }",
               "wrong number of items in array: the a array passed to 'sph' has 1 element, but 'sph' declares a[2]", 2,
               28);
  // A larger a array is an error too (not truncated), at that argument.
  d = expect_error(sph + "m(x[3], a[5]) {\n  m = sph(x,   a);\n}",
                   "wrong number of items in array: the a array passed to 'sph' has 5 elements, but 'sph' declares a[2]",
                   3, 16);
  EXPECT_NE(d.hint.find("exactly 2 elements"), std::string::npos) << d.hint;
  EXPECT_NE(d.hint.find("'array t[2];'"), std::string::npos) << d.hint;
  expect_error(sph + "m(x[3], a[1]) { array p[3]; p = [1, 2, 3]; m = sph(x, p); }",
               "the a array passed to 'sph' has 3 elements, but 'sph' declares a[2]", 2, 55);
  expect_clean(sph + "m(x[3], a[1]) { array p[2]; p = [1, 2]; m = sph(x, p); }");

  const std::string col = "col(x[3], a[1], s[3]) { s[1] = 1; col = 1; }\n";
  expect_clean(col + "m(x[3], a[1], s[3]) { m = col(x, a, s); }");
  expect_error(col + "m(x[3], a[1], s[4]) { m = col(x, a, s); }",
               "wrong number of items in array: the s array passed to 'col' has 4 elements, but 'col' declares s[3]", 2,
               37);
  expect_error(col + "m(x[3], a[1], s[2]) { m = col(x, a, s); }", "the s array passed to 'col' has 2 elements", 2, 37);
  // Two arguments: the callee would run on the caller's s[1] alone.
  d = expect_error(col + "m(x[3], a[1], s[3]) { m = col(x, a); }",
                   "wrong number of items in array: 'col' declares s[3], but a call without an s array gives it one "
                   "attribute, the caller's s[1]",
                   2, 27);
  EXPECT_NE(d.hint.find("col(x, a, sarr)"), std::string::npos) << d.hint;
  expect_error(col + "m(x[3], a[1]) { m = col(x, a); }", "'col' declares s[3]", 2, 21);
  // ... which a callee with s[1] or without s accepts, from a caller with or without s.
  const std::string one = "one(x[3], a[1], s[1]) { s[1] = s[1] + 1; one = 1; }\n";
  expect_clean(one + "m(x[3], a[1], s[2]) { m = one(x, a); }");
  expect_clean(one + "m(x[3], a[1]) { m = one(x, a); }");
  expect_clean(one + "m(x[3], a[1], s[2]) { array t[1]; t = [0]; m = one(x, a, t); }");
  expect_error(one + "m(x[3], a[1], s[2]) { m = one(x, a, s); }", "the s array passed to 'one' has 2 elements", 2, 37);
  expect_clean(sph + "m(x[3], a[2], s[4]) { m = sph(x, a); }");
  // A callee without s has s size 1: three arguments with a one-element sarr (its hidden
  // s[1]), from a caller with or without s; any other size is the same error.
  expect_clean(sph + "m(x[3], a[2], s[1]) { m = sph(x, a, s); }");
  expect_clean(sph + "m(x[3], a[2]) { array t[1]; t = [0]; m = sph(x, a, t); }");
  d = expect_error(sph + "m(x[3], a[2], s[2]) { m = sph(x, a, s); }",
                   "wrong number of items in array: the s array passed to 'sph' has 2 elements, but 'sph' declares "
                   "no s[], so its s has 1 element (s[1])",
                   2, 37);
  EXPECT_NE(d.hint.find("pass an array of exactly 1 element"), std::string::npos) << d.hint;
  expect_error(sph + "m(x[3], a[2]) { array t[3]; t = [0, 0, 0]; m = sph(x, a, t); }",
               "the s array passed to 'sph' has 3 elements", 2, 58);
}

TEST(SemaErrors, OwnNameAndParameters) {
  expect_error(P + "t = m + 1; m = t; }", "the object's name 'm' can only be used as the target of the final assignment",
               1, 21);
  expect_error(P + "m[1] = 1; m = 1; }", "the object's name 'm' is not an array", 1, 17);
  Diagnostic d = expect_error("m() { m = 1; }", "object 'm' has no x[n] parameter", 1, 1);
  EXPECT_NE(d.hint.find("m(x[3], a[1])"), std::string::npos);
  d = expect_error("m(x[2]) { m = 1; }", "object 'm' has no a[m] parameter", 1, 1);
  EXPECT_NE(d.hint.find("a[1]"), std::string::npos);
}

TEST(SemaErrors, SeveralInOneRun) {
  Checked c = check(P + "t = u;\n array_q = c[1];\n x[1] = 1;\n m = nofun(1); }");
  std::vector<int> lines;
  for (const Diagnostic& d : c.diags) lines.push_back(d.loc.line);
  EXPECT_EQ(lines, (std::vector<int>{1, 2, 3, 4})) << list(c.diags);
}

TEST(SemaWarnings, UnaryBeforePower) {
  Diagnostic d = expect_warning(P + "m = -x[1]^2; }", "'-' applies before '^': -x^2 is (-x)^2 here", 1, 21);
  EXPECT_NE(d.hint.find("-(x^2)"), std::string::npos);
  expect_warning(P + "m = 1 + ~x[1]^2; }", "'~' applies before '^'", 1, 25);
  expect_clean(P + "m = -(x[1]^2); }");
  expect_clean(P + "m = (-x[1])^2; }");
  expect_clean(P + "m = 2^-x[1]; }");
}

TEST(SemaWarnings, MixedLevelOneOperators) {
  Diagnostic d = expect_warning(P + "m = x[1] | x[2] & x[3]; }",
                                "'|' and '&' have the same precedence: p | q & r is (p | q) & r", 1, 33);
  EXPECT_NE(d.hint.find("parentheses"), std::string::npos);
  expect_warning(P + "m = 1 - x[1] | x[2]; }", "'-' and '|' have the same precedence", 1, 30);
  expect_warning(P + "m = x[1] | x[2] + 1; }", "'|' and '+' have the same precedence", 1, 33);
  expect_warning(P + "m = x[1] \\ x[2] | 1; }", "'\\' and '|'", 1, 33);
  expect_clean(P + "m = x[1] + x[2] - 1; }");
  expect_clean(P + "m = x[1] | x[2] | 1; }");
  expect_clean(P + "m = (x[1] | x[2]) & x[3]; }");
  expect_clean(P + "m = x[1] | (x[2] & x[3]); }");
  expect_clean(P + "m = x[1] * 2 | x[2]; }");
}

TEST(SemaWarnings, ProductIsIntersection) {
  Diagnostic d = expect_warning(P + "m = x[1] @ x[2]; }", "'@' is evaluated as the intersection '&'", 1, 26);
  EXPECT_NE(d.hint.find("'&'"), std::string::npos);
}

TEST(Sema, ProgramParseRejectsErrorsKeepsWarnings) {
  std::vector<Diagnostic> d;
  auto p = Program::parse("t.hf", P + "m = -x[1]^2; }", d);
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].severity, Severity::Warning);
  d.clear();
  EXPECT_EQ(Program::parse("t.hf", P + "m = q; }", d), nullptr);
  d.clear();
  EXPECT_EQ(Program::parse("t.hf", "", d), nullptr);
  EXPECT_EQ(d[0].message, "the file contains no object");
}

TEST(Sema, StopsAfterTooManyErrors) {
  std::string src = P;
  for (int i = 0; i < 80; ++i) src += "v" + std::to_string(i) + " = undefined" + std::to_string(i) + ";\n";
  src += "m = 1; }";
  Checked c = check(src);
  ASSERT_FALSE(c.diags.empty());
  EXPECT_EQ(c.diags.size(), static_cast<size_t>(kMaxErrors) + 1) << list(c.diags);
  EXPECT_EQ(c.diags.back().message, kTooManyErrors);
}
