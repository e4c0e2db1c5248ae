// The fast evaluation paths straight against the conformance corpus (../shared/corpus): for
// every case, with its own a[] and incoming s[] (the `sin=` key), all its points through the
// batch evaluator in float and in double, each with the batch JIT off (the lane loops) and on
// (after enough points that the tape is compiled, where it can be), and through the interval
// evaluator on the degenerate box of each point. conformance_test.cpp checks the scalar
// evaluator, the double batch and the pruned tape; this file the paths the samplers use.
//
// Tolerances:
// * double batch (lane loops and JIT): the corpus's own, |got - exp| <= 1e-9 max(1, |exp|).
// * float batch: |got - exp| <= 1e-4 max(1, |exp|). Float carries 24 bits (2^-24 = 6e-8
//   relative): rounding the coordinates and constants alone moves a value by about 6e-8
//   times its condition number, and every op adds an ulp of its operands. The corpus models
//   chain up to a few hundred ops through sqrt, exp, pow, trigonometry, R-functions (which
//   cancel where f1 ~ -f2) and field sums whose terms are larger than their total; the worst
//   compared value was off by 2.5e-5 (doc_sample_superell_torus_soft, f = 0.17 from
//   hfTorusY's r0^2 - |d|^2 - R^2 + 2R sqrt(..), terms of about 26 that cancel: some 16 float
//   ulps of 26), so 1e-4 leaves a margin of 4 and still catches a wrong op, sign, branch or
//   constant (errors of 1e-2 and more).
// * float skip rule (the same for every case, no per-case tuning): a value is compared in
//   float only where it is well-conditioned at float precision, judged by the double scalar
//   evaluator (itself held to 1e-9 by conformance_test.cpp) at probes around the point: its
//   coordinates rounded to float, and moved by 4, 2, 1, 1/2, ... 1/16 float ulps (relative
//   2^-24 each) in every combination of signs (a geometric series of radii, so that a band
//   narrower than the largest step is found too, e.g. hfA_Union's -1e-6 < f < 0). A point is
//   skipped where some probe changes its outcome (an error or not); a value (f or one s_k)
//   where some probe moves it beyond the float tolerance. There the expected value itself
//   jumps under perturbations the size of float's rounding (an attribute decided by the sign
//   of f at a near-surface point, a point placed on a threshold or on a tie of hfA_RGBToHSV,
//   an error boundary), and float cannot be held to it. The rule covers ERR rows in float as
//   well; in double nothing is skipped. On the corpus it skips 1 point (of 11,163) and 401
//   more values (of 28,792): attributes at the near-surface points of attr_union_wave,
//   attr_toolbox.a6 and the ColorSphere cases, threshold points of attr_toolbox, hsv_sectors'
//   ties and greys, a point of calls_s_passing beside its error boundary.
// * intervals: at the box [x, x] the range of F (and of each attribute) must contain the
//   expected value, widened by the double tolerance (the interval evaluator rounds as the
//   scalar one does, not outward); an ERR row must be reported as possibly failing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "corpus.h"
#include "eval/batch_jit.h"
#include "hfx/batch.h"
#include "hfx/compile.h"
#include "hfx/eval.h"
#include "hfx/interval.h"
#include "hfx/program.h"
#include "hfx/source.h"
#include "hfx/tape.h"

namespace {

using namespace hfx;
using namespace hfx::corpus;

constexpr double kDoubleTol = 1e-9;
constexpr double kFloatTol = 1e-4;
constexpr double kProbeUlps = 4;  // the float skip rule's largest perturbation, in float ulps

double rel_error(double got, double expected) { return std::fabs(got - expected) / std::max(1.0, std::fabs(expected)); }

// A corpus case, read and compiled.
struct Loaded {
  Expectation e;
  bool parse_only = false;
  std::shared_ptr<const Tape> tape;
  std::vector<double> s_in;  // the incoming s (zeros unless the case has sin=)
  std::string problem;       // non-empty: could not be loaded
};

Loaded load(const CorpusCase& c) {
  Loaded l;
  l.parse_only = c.file.extension() == ".parseonly";
  l.problem = read_expectation(c.file, l.parse_only, l.e);
  if (!l.problem.empty()) return l;
  const fs::path model = kCorpus / "models" / l.e.keys["model"];
  bool ok = false;
  const std::string text = read_text(model, ok);
  if (!ok) return l.problem = "cannot read " + model.string(), l;
  std::vector<Diagnostic> diags;
  auto program = Program::parse(model.string(), text, diags);
  if (!program) return l.problem = "does not parse", l;
  const int object = program->find_object(l.e.keys["object"]);
  if (object < 0) return l.problem = "no object " + l.e.keys["object"], l;
  CompileOptions options;
  if (!parse_doubles(l.e.keys["a"], options.a)) return l.problem = "bad a=", l;
  l.tape = compile(*program, object, options, diags);
  if (!l.tape) return l.problem = "does not compile", l;
  if (l.tape->x_dim != l.e.dim) return l.problem = "dim= differs from the object's x", l;
  l.s_in.assign(l.tape->s_dim, 0.0);
  if (l.e.keys.count("sin")) {
    std::vector<double> v;
    if (!parse_doubles(l.e.keys["sin"], v)) return l.problem = "bad sin=", l;
    for (size_t i = 0; i < v.size() && i < l.s_in.size(); ++i) l.s_in[i] = v[i];
  }
  return l;
}

// f, s1..sk as the corpus lists them (s1 = 0 for an object without s).
std::vector<double> outcome_values(double f, const std::vector<double>& s, size_t count) {
  std::vector<double> v(count, 0.0);
  if (count > 0) v[0] = f;
  for (size_t k = 1; k < count && k - 1 < s.size(); ++k) v[k] = s[k - 1];
  return v;
}

// The float skip rule (see the top of the file), per value: stable[0] whether the row's
// outcome (a value or a runtime error) holds at every probe, stable[1 + k] whether value k
// (f, s1, ...) stays within the float tolerance of the expected one at every probe.
std::vector<uint8_t> stable_in_float(ScalarEvaluator& ev, const Loaded& l, const Expectation::Row& row) {
  const int dim = l.e.dim;
  const int s_dim = l.tape->s_dim;
  std::vector<std::vector<double>> probes;
  std::vector<double> rounded(row.x);
  for (double& v : rounded) v = static_cast<double>(static_cast<float>(v));
  probes.push_back(rounded);
  // Directions: every sign combination for up to 4 coordinates; beyond, all up, all down
  // and each coordinate alone. Each at kProbeUlps, half that, ... down to 1/16 ulp, so that a
  // band narrower than the largest step (hfA_Union's -1e-6 < f < 0, say) is found too.
  std::vector<std::vector<double>> directions;
  if (dim <= 4) {
    for (int mask = 0; mask < (1 << dim); ++mask) {
      std::vector<double> d(dim);
      for (int i = 0; i < dim; ++i) d[i] = (mask >> i) & 1 ? 1 : -1;
      directions.push_back(d);
    }
  } else {
    for (double sign : {1.0, -1.0}) {
      directions.push_back(std::vector<double>(dim, sign));
      for (int i = 0; i < dim; ++i) {
        std::vector<double> d(dim, 0.0);
        d[i] = sign;
        directions.push_back(d);
      }
    }
  }
  for (double ulps = kProbeUlps; ulps >= 1.0 / 16; ulps /= 2)
    for (const std::vector<double>& d : directions) {
      std::vector<double> p(row.x);
      for (int i = 0; i < dim; ++i) p[i] *= 1 + d[i] * ulps * std::ldexp(1.0, -24);
      probes.push_back(p);
    }
  std::vector<uint8_t> stable(1 + row.fs.size(), 1);
  std::vector<double> s(std::max(1, s_dim));
  for (const std::vector<double>& p : probes) {
    double f = 0;
    const bool ok = ev.eval(p.data(), s_dim > 0 ? l.s_in.data() : nullptr, &f, s.data(), nullptr) && std::isfinite(f);
    if (ok == row.err) stable[0] = 0;
    if (!ok || row.err) continue;
    const std::vector<double> got = outcome_values(f, std::vector<double>(s.begin(), s.begin() + s_dim), row.fs.size());
    for (size_t k = 0; k < row.fs.size(); ++k)
      if (!(rel_error(got[k], row.fs[k]) <= kFloatTol)) stable[1 + k] = 0;
  }
  return stable;
}

// One batch run of all the rows; with the JIT on, after a warm-up run of enough copies of
// the rows that the tape is compiled (jit::Cache::kCompileAfter points), if it can be.
template <class T>
struct BatchRun {
  std::vector<T> f;
  std::vector<std::vector<T>> s;
  std::vector<int32_t> errors;
};

template <class T>
BatchRun<T> run_batch(const Loaded& l, bool jit) {
  const bool was = batch_jit_enabled();
  set_batch_jit(jit);
  BatchEvaluator<T> ev(l.tape);
  set_batch_jit(was);
  const int dim = l.e.dim, s_dim = l.tape->s_dim;
  const size_t n = l.e.rows.size();
  auto columns = [&](size_t count) {
    std::vector<std::vector<T>> x(dim, std::vector<T>(count)), s(s_dim, std::vector<T>(count));
    for (size_t r = 0; r < count; ++r) {
      for (int i = 0; i < dim; ++i) x[i][r] = static_cast<T>(l.e.rows[r % n].x[i]);
      for (int i = 0; i < s_dim; ++i) s[i][r] = static_cast<T>(l.s_in[i]);
    }
    return std::make_pair(x, s);
  };
  auto eval = [&](size_t count, BatchRun<T>& out) {
    auto [x, s_in] = columns(count);
    out.f.assign(count, 0);
    out.s.assign(s_dim, std::vector<T>(count));
    out.errors.assign(count, 0);
    std::vector<const T*> xp, sp;
    std::vector<T*> op;
    for (auto& c : x) xp.push_back(c.data());
    for (auto& c : s_in) sp.push_back(c.data());
    for (auto& c : out.s) op.push_back(c.data());
    ev.eval(count, xp.data(), s_dim > 0 ? sp.data() : nullptr, out.f.data(), s_dim > 0 ? op.data() : nullptr,
            out.errors.data());
  };
  BatchRun<T> out;
  if (jit) eval(std::max(n, size_t(jit::Cache<T>::kCompileAfter)), out);
  eval(n, out);
  return out;
}

// The worst errors over the whole corpus, printed when the suite ends.
struct Summary {
  std::mutex m;
  double worst[4] = {0, 0, 0, 0};  // float lanes, float JIT, double lanes, double JIT
  std::string where[4];
  long compared[4] = {0, 0, 0, 0};
  long skipped_rows = 0, skipped_values = 0, rows = 0, jit_cases[2] = {0, 0}, cases = 0;
  void note(int path, double err, const std::string& w) {
    std::lock_guard<std::mutex> g(m);
    if (err > worst[path]) worst[path] = err, where[path] = w;
  }
};
Summary& summary() {
  static Summary s;
  return s;
}
const char* kPathNames[] = {"float lanes", "float JIT", "double lanes", "double JIT"};

class SummaryPrinter : public ::testing::Environment {
 public:
  void TearDown() override {
    Summary& s = summary();
    if (s.cases == 0) return;
    std::cout << "[ corpus fast paths ] " << s.cases << " cases, " << s.rows << " points; skipped in float by the "
              << "conditioning rule: " << s.skipped_rows << " points and " << s.skipped_values
              << " more values; tapes the JIT compiles: " << s.jit_cases[0] << " (float), " << s.jit_cases[1]
              << " (double)\n";
    for (int p = 0; p < 4; ++p)
      std::cout << "  " << kPathNames[p] << ": " << s.compared[p] << " values, worst |got - exp|/max(1, |exp|) = "
                << s.worst[p] << (s.where[p].empty() ? "" : " (" + s.where[p] + ")") << "\n";
  }
};
[[maybe_unused]] const auto* const kSummary = ::testing::AddGlobalTestEnvironment(new SummaryPrinter);

class CorpusFastPaths : public ::testing::TestWithParam<CorpusCase> {};

TEST_P(CorpusFastPaths, BatchFloatDoubleJitAndIntervals) {
  const CorpusCase& c = GetParam();
  if (c.file.empty()) GTEST_SKIP() << "conformance corpus not found at " << kCorpus.string();
  const Loaded l = load(c);
  ASSERT_TRUE(l.problem.empty()) << c.file.string() << ": " << l.problem;
  const int s_dim = l.tape->s_dim;
  const size_t n = l.e.rows.size();
  const std::string name = c.file.filename().string();
  {
    std::lock_guard<std::mutex> g(summary().m);
    ++summary().cases;
    summary().rows += static_cast<long>(n);
    if (batch_jit_supported() && jit::compile<float>(*l.tape)) ++summary().jit_cases[0];
    if (batch_jit_supported() && jit::compile<double>(*l.tape)) ++summary().jit_cases[1];
  }

  // The float skip rule, once per row.
  ScalarEvaluator reference(l.tape);
  std::vector<std::vector<uint8_t>> float_ok(n);
  long skipped_rows = 0, skipped_values = 0;
  if (!l.parse_only)
    for (size_t r = 0; r < n; ++r) {
      float_ok[r] = stable_in_float(reference, l, l.e.rows[r]);
      skipped_rows += !float_ok[r][0];
      if (float_ok[r][0]) skipped_values += static_cast<long>(std::count(float_ok[r].begin() + 1, float_ok[r].end(), 0));
    }
  // A guard on the rule: one that skipped most of a case would test nothing there.
  const long per_row = 1 + l.e.sdim;
  EXPECT_LT(skipped_rows * per_row + skipped_values, static_cast<long>(n) * per_row / 2)
      << name << ": the float conditioning rule skips " << skipped_rows << " points and " << skipped_values << " values";
  {
    std::lock_guard<std::mutex> g(summary().m);
    summary().skipped_rows += skipped_rows;
    summary().skipped_values += skipped_values;
  }

  auto check = [&](int path, const auto& run) {
    const bool is_float = path < 2;
    const double tol = is_float ? kFloatTol : kDoubleTol;
    int bad = 0;
    long compared = 0;
    for (size_t r = 0; r < n; ++r) {
      const Expectation::Row& row = l.e.rows[r];
      const bool ok = run.errors[r] == kBatchOk;
      std::string at = name + " line " + std::to_string(row.line) + " " + point_text(row.x);
      if (l.parse_only) {
        if (!ok && bad++ < 3) ADD_FAILURE() << kPathNames[path] << ": runtime error at parse-only point " << at;
        continue;
      }
      if (is_float && !float_ok[r][0]) continue;
      if (row.err) {
        if (ok && bad++ < 3) ADD_FAILURE() << kPathNames[path] << ": expected a runtime error at " << at;
        continue;
      }
      if (!ok) {
        if (bad++ < 3) ADD_FAILURE() << kPathNames[path] << ": unexpected runtime error (code " << run.errors[r] << ") at " << at;
        continue;
      }
      std::vector<double> s(s_dim);
      for (int i = 0; i < s_dim; ++i) s[i] = static_cast<double>(run.s[i][r]);
      const std::vector<double> got = outcome_values(static_cast<double>(run.f[r]), s, row.fs.size());
      for (size_t k = 0; k < row.fs.size(); ++k) {
        if (is_float && !float_ok[r][1 + k]) continue;
        const double err = rel_error(got[k], row.fs[k]);
        ++compared;
        const std::string what = (k == 0 ? std::string("f") : "s" + std::to_string(k)) + " at " + at;
        summary().note(path, std::isnan(err) ? INFINITY : err, what);
        if (!(err <= tol) && bad++ < 3)
          ADD_FAILURE() << kPathNames[path] << ": " << what << ": got " << number_text(got[k]) << ", expected "
                        << number_text(row.fs[k]) << " (error " << err << ", tolerance " << tol << ")";
      }
    }
    {
      std::lock_guard<std::mutex> g(summary().m);
      summary().compared[path] += compared;
    }
    EXPECT_EQ(bad, 0) << kPathNames[path] << " on " << name << ": " << bad << " points fail";
  };
  check(0, run_batch<float>(l, false));
  check(1, run_batch<float>(l, true));
  check(2, run_batch<double>(l, false));
  check(3, run_batch<double>(l, true));

  // Intervals at each point's degenerate box.
  if (l.parse_only) return;
  IntervalEvaluator intervals(l.tape);
  std::vector<Interval> box(l.e.dim), s_box(std::max(1, s_dim));
  for (int i = 0; i < s_dim; ++i) s_box[i] = {l.s_in[i], l.s_in[i]};
  int bad = 0;
  for (const Expectation::Row& row : l.e.rows) {
    for (int i = 0; i < l.e.dim; ++i) box[i] = {row.x[i], row.x[i]};
    bool may_fail = false;
    const Interval F = intervals.eval(box.data(), s_box.data(), &may_fail);
    const std::string at = name + " line " + std::to_string(row.line) + " " + point_text(row.x);
    if (row.err) {
      if (!may_fail && bad++ < 3) ADD_FAILURE() << "intervals: an ERR row not reported as possibly failing at " << at;
      continue;
    }
    for (size_t k = 0; k < row.fs.size(); ++k) {
      if (k > static_cast<size_t>(s_dim)) break;  // s1 = 0 of an object without s
      const Interval range = k == 0 ? F : intervals.attribute(static_cast<int>(k) - 1);
      const double slack = kDoubleTol * std::max(1.0, std::fabs(row.fs[k]));
      if (!(row.fs[k] >= range.lo - slack && row.fs[k] <= range.hi + slack) && bad++ < 3)
        ADD_FAILURE() << "intervals: " << (k == 0 ? std::string("F") : "s" + std::to_string(k)) << " range ["
                      << number_text(range.lo) << ", " << number_text(range.hi) << "] does not contain "
                      << number_text(row.fs[k]) << " at " << at;
    }
  }
  EXPECT_EQ(bad, 0) << "intervals on " << name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, CorpusFastPaths, ::testing::ValuesIn(list_cases()),
                         [](const ::testing::TestParamInfo<CorpusCase>& info) { return info.param.name; });

}  // namespace
