// Conformance against ../shared/corpus: the original interpreter's values of f and s[] at
// thousands of points (see corpus/README.md). One test case per expect/* and expect/next/*
// file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "hfx/batch.h"
#include "hfx/compile.h"
#include "hfx/eval.h"
#include "hfx/interval.h"
#include "hfx/program.h"
#include "hfx/source.h"
#include "hfx/tape.h"
#include "corpus.h"

namespace {

using namespace hfx::corpus;
namespace fs = std::filesystem;

class Conformance : public ::testing::TestWithParam<CorpusCase> {};

TEST_P(Conformance, MatchesOriginalInterpreter) {
  const CorpusCase& c = GetParam();
  if (c.file.empty())
    GTEST_SKIP() << "conformance corpus not found at " << kCorpus.string()
                 << " (expected ../shared/corpus beside the project; set -DHFX_SHARED_DIR=...)";

  const bool parse_only = c.file.extension() == ".parseonly";
  Expectation e;
  std::string problem = read_expectation(c.file, parse_only, e);
  ASSERT_TRUE(problem.empty()) << c.file.string() << ": " << problem;

  const fs::path model_path = kCorpus / "models" / e.keys["model"];
  bool ok = false;
  const std::string text = read_text(model_path, ok);
  ASSERT_TRUE(ok) << "cannot read the model " << model_path.string() << " named by " << c.file.string();
  // Everything that goes wrong is collected here and reported at once.
  std::vector<std::string> failures;
  auto finish = [&]() {
    if (failures.empty()) return;
    std::ostringstream all;
    all << c.file.filename().string() << " (model " << e.keys["model"] << ", object " << e.keys["object"]
        << ", a=" << e.keys["a"] << "):";
    for (const std::string& f : failures) all << "\n  " << f;
    ADD_FAILURE() << all.str();
  };

  std::vector<hfx::Diagnostic> diags;
  auto program = hfx::Program::parse(model_path.string(), text, diags);
  if (!program) {
    hfx::SourceFile file(model_path.string(), text);
    std::string msg = "does not parse:\n";
    for (const auto& d : diags) msg += hfx::format_diagnostic(file, d);
    failures.push_back(msg);
    return finish();
  }

  const std::string object_name = e.keys["object"];
  const int object = program->find_object(object_name);
  if (object < 0) {
    failures.push_back("the model has no object '" + object_name + "'");
    return finish();
  }

  hfx::CompileOptions options;
  if (!parse_doubles(e.keys["a"], options.a)) {
    failures.push_back("bad a= in the header: '" + e.keys["a"] + "'");
    return finish();
  }
  diags.clear();
  auto tape = hfx::compile(*program, object, options, diags);
  if (!tape) {
    std::string msg = "does not compile:\n";
    for (const auto& d : diags) msg += hfx::format_diagnostic(program->source(), d);
    failures.push_back(msg);
    return finish();
  }
  if (tape->x_dim != e.dim) {
    failures.push_back("the object has x[" + std::to_string(tape->x_dim) +
                       "], the corpus says dim=" + std::to_string(e.dim));
    return finish();
  }

  const int s_dim = tape->s_dim;
  std::vector<double> s_in(std::max(1, s_dim), 0.0);
  if (e.keys.count("sin")) {
    std::vector<double> v;
    if (!parse_doubles(e.keys["sin"], v)) {
      failures.push_back("bad sin= in the header: '" + e.keys["sin"] + "'");
      return finish();
    }
    for (size_t i = 0; i < v.size() && i < s_in.size(); ++i) s_in[i] = v[i];
  }

  hfx::ScalarEvaluator evaluator(tape);
  std::vector<double> s_out(std::max(1, s_dim), 0.0);

  // Every evaluation path must give the corpus values: the scalar reference, the batch
  // evaluator (double), and the tape pruned for the box around all the points.
  const size_t n = e.rows.size();
  std::vector<std::vector<double>> xs(e.dim, std::vector<double>(n)), bs(s_dim, std::vector<double>(n));
  std::vector<std::vector<double>> s_in_soa(s_dim, std::vector<double>(n));
  std::vector<hfx::Interval> box(e.dim, {INFINITY, -INFINITY});
  for (size_t r = 0; r < n; ++r)
    for (int i = 0; i < e.dim; ++i) {
      xs[i][r] = e.rows[r].x[i];
      box[i] = {std::min(box[i].lo, xs[i][r]), std::max(box[i].hi, xs[i][r])};
    }
  for (int i = 0; i < s_dim; ++i) std::fill(s_in_soa[i].begin(), s_in_soa[i].end(), s_in[i]);
  std::vector<const double*> xp, sip;
  std::vector<double*> sp;
  for (auto& v : xs) xp.push_back(v.data());
  for (auto& v : s_in_soa) sip.push_back(v.data());
  for (auto& v : bs) sp.push_back(v.data());
  std::vector<double> bf(n);
  std::vector<int32_t> berr(n);
  std::vector<const char*> bmsg(n);
  hfx::BatchEvaluator<double> batch(tape);
  batch.eval(n, xp.data(), s_dim > 0 ? sip.data() : nullptr, bf.data(), sp.data(), berr.data(), bmsg.data());
  std::vector<hfx::Interval> s_box(std::max(1, s_dim));
  for (int i = 0; i < s_dim; ++i) s_box[i] = {s_in[i], s_in[i]};
  hfx::IntervalEvaluator intervals(tape);
  if (n > 0) intervals.eval(box.data(), s_box.data(), nullptr);
  hfx::ScalarEvaluator pruned(n > 0 ? intervals.prune() : tape);
  const char* kPaths[] = {"scalar", "batch", "pruned"};

  // The worst mismatch, measured as |got - exp| / max(1, |exp|).
  double worst = 0;
  std::string worst_text;
  int mismatches = 0, compared = 0, unexpected_errors = 0, missing_errors = 0;
  std::vector<std::string> first_errors;

  for (int path = 0; path < 3; ++path)
  for (size_t r = 0; r < n; ++r) {
    const Expectation::Row& row = e.rows[r];
    double f = 0;
    std::fill(s_out.begin(), s_out.end(), 0.0);
    hfx::RuntimeError error;
    bool success;
    if (path == 1) {
      success = berr[r] == hfx::kBatchOk;
      f = bf[r];
      for (int i = 0; i < s_dim; ++i) s_out[i] = bs[i][r];
      if (!success) error.message = std::string("[batch] ") + (bmsg[r] ? bmsg[r] : "");
    } else {
      hfx::ScalarEvaluator& ev = path == 0 ? evaluator : pruned;
      success = ev.eval(row.x.data(), s_dim > 0 ? s_in.data() : nullptr, &f, s_out.data(), &error);
      if (!success && path == 2) error.message = "[pruned] " + error.message;
    }

    if (parse_only) {
      if (!success) {
        ++unexpected_errors;
        if (first_errors.size() < 3)
          first_errors.push_back("runtime error '" + error.message + "' at " + point_text(row.x));
      } else if (!std::isfinite(f)) {
        ++unexpected_errors;
        if (first_errors.size() < 3) first_errors.push_back("f is not finite at " + point_text(row.x));
      }
      continue;
    }
    if (row.err) {
      if (success) {
        ++missing_errors;
        if (first_errors.size() < 3)
          first_errors.push_back("expected the runtime error '" + row.message + "' at " + point_text(row.x) +
                                 " (line " + std::to_string(row.line) + ") but got f = " + number_text(f));
      }
      continue;
    }
    if (!success) {
      ++unexpected_errors;
      if (first_errors.size() < 3)
        first_errors.push_back("unexpected runtime error '" + error.message + "' (model line " +
                               std::to_string(error.loc.line) + ") at " + point_text(row.x) + " (line " +
                               std::to_string(row.line) + ")");
      continue;
    }
    for (size_t k = 0; k < row.fs.size(); ++k) {
      const double expected = row.fs[k];
      // The corpus prints s1 = 0 for objects without s[].
      const double got = k == 0 ? f : (static_cast<int>(k) <= s_dim ? s_out[k - 1] : 0.0);
      const double scale = std::max(1.0, std::fabs(expected));
      const double err = std::fabs(got - expected) / scale;
      ++compared;
      const bool bad = !(err <= 1e-9);  // NaN counts as a mismatch
      if (bad) ++mismatches;
      if (bad && (worst_text.empty() || !(err <= worst))) {
        worst = err;
        std::ostringstream s;
        s.precision(17);
        s << "[" << kPaths[path] << "] " << (k == 0 ? std::string("f") : "s" + std::to_string(k)) << " at "
          << point_text(row.x) << " (line "
          << row.line << "): got " << got << ", expected " << expected << ", |diff| = " << std::fabs(got - expected);
        worst_text = s.str();
      }
    }
  }

  if (parse_only) {
    if (unexpected_errors) {
      std::string msg = std::to_string(unexpected_errors) + " of " + std::to_string(e.rows.size()) +
                        " parse-only points did not evaluate to a number:";
      for (const auto& t : first_errors) msg += "\n    " + t;
      failures.push_back(msg);
    }
    return finish();
  }
  if (mismatches)
    failures.push_back(std::to_string(mismatches) + " of " + std::to_string(compared) +
                       " values differ by more than 1e-9 * max(1, |expected|); worst: " + worst_text);
  if (unexpected_errors || missing_errors) {
    std::string msg = std::to_string(unexpected_errors) + " unexpected runtime errors, " +
                      std::to_string(missing_errors) + " missing runtime errors (ERR rows); first:";
    for (const auto& t : first_errors) msg += "\n    " + t;
    failures.push_back(msg);
  }
  finish();
}

INSTANTIATE_TEST_SUITE_P(Corpus, Conformance, ::testing::ValuesIn(list_cases()),
                         [](const ::testing::TestParamInfo<CorpusCase>& info) { return info.param.name; });

}  // namespace
