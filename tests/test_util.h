// Helpers shared by the tests: compile a model from text and evaluate it.
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hfx/compile.h"
#include "hfx/eval.h"
#include "hfx/program.h"

namespace hfx::test {

struct Compiled {
  std::shared_ptr<const Program> program;
  std::shared_ptr<const Tape> tape;
  std::vector<Diagnostic> diags;
  std::string messages;  // every diagnostic, formatted
};

inline Compiled compile_text(const std::string& text, CompileOptions options = {}, const std::string& name = "test.hf") {
  Compiled c;
  c.program = Program::parse(name, text, c.diags);
  if (c.program) c.tape = compile(*c.program, c.program->default_object(), options, c.diags);
  SourceFile file(name, text);
  for (const Diagnostic& d : c.diags) c.messages += format_diagnostic(file, d);
  return c;
}

struct Point {
  bool ok = false;
  double f = 0;
  std::vector<double> s;
  RuntimeError error;
};

inline Point eval_at(const Tape& tape, std::vector<double> x, std::vector<double> s_in = {}) {
  ScalarEvaluator ev(std::make_shared<Tape>(tape));
  Point p;
  x.resize(tape.x_dim, 0.0);
  s_in.resize(tape.s_dim, 0.0);
  p.s.resize(tape.s_dim);
  p.ok = ev.eval(x.data(), s_in.data(), &p.f, p.s.data(), &p.error);
  return p;
}

// Compiles `text` (which must compile) and evaluates it at x.
inline Point run(const std::string& text, std::vector<double> x = {0, 0, 0}, CompileOptions options = {}) {
  Compiled c = compile_text(text, options);
  EXPECT_TRUE(c.tape) << c.messages;
  if (!c.tape) return {};
  return eval_at(*c.tape, std::move(x));
}

// The prospero challenge tape of ../shared/bench, compiled; nullptr when it is absent.
inline std::shared_ptr<const Tape> prospero_tape() {
  std::vector<Diagnostic> d;
  auto p = Program::parse_file(std::string(HFX_SHARED_DIR) + "/bench/prospero.vm", d);
  return p ? compile(*p, 0, {}, d) : nullptr;
}

// What a batch evaluation gave at n points: F, s[1..s_dim], error codes and messages (the
// arrays BatchEvaluator::eval fills), for tests that compare two batch paths.
template <class T>
struct BatchOutcome {
  std::vector<T> f;
  std::vector<std::vector<T>> s;
  std::vector<int32_t> errors;
  std::vector<const char*> messages;
  BatchOutcome(size_t n, int s_dim) : f(n), s(s_dim, std::vector<T>(n)), errors(n), messages(n) {}
  std::vector<T*> s_pointers() {
    std::vector<T*> p;
    for (auto& col : s) p.push_back(col.data());
    return p;
  }
};

}  // namespace hfx::test
