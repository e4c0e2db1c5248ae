// Points per second on every corpus case (../shared/corpus/expect/*.tsv: a model, its object
// and a[] values): the reference scalar evaluator and the batch evaluator (float and double,
// 4096 random points per call inside the box of the case's expected points).
// Run: build/bench/hfx_bench --benchmark_filter='Scalar|Batch' --benchmark_min_time=0.2
// Counters: tape = ops on the tape, calls = native library Calls among them, nodes = the
// syntax nodes a tree-walking interpreter evaluates per point (Tape::interpreted_nodes).
// SimdFloat/LEVEL/CASE and SimdDouble/LEVEL/CASE: the batch evaluator with the lane loops
// of each instruction-set level this CPU supports, one after the other per case, e.g.
// build/bench/hfx_bench --benchmark_filter='Simd' --benchmark_min_time=0.1 --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <random>

#include "hfx/batch.h"
#include "hfx/eval.h"
#include "hfx/program.h"
#include "corpus_cases.h"

namespace {

using hfx::bench::CorpusCase;
using hfx::bench::load_corpus;

std::vector<std::vector<double>> random_points(const CorpusCase& c, size_t n) {
  std::mt19937 rng(1);
  std::vector<std::vector<double>> xs(c.tape->x_dim, std::vector<double>(n));
  for (int k = 0; k < c.tape->x_dim; ++k) {
    std::uniform_real_distribution<double> u(c.lo[k], c.hi[k]);
    for (double& v : xs[k]) v = u(rng);
  }
  return xs;
}

void counters(benchmark::State& state, const CorpusCase& c) {
  state.counters["tape"] = static_cast<double>(c.tape->size());
  state.counters["calls"] = c.calls;
  state.counters["nodes"] = static_cast<double>(c.tape->interpreted_nodes);
}

void ScalarPoints(benchmark::State& state, const CorpusCase& c) {
  hfx::ScalarEvaluator ev(c.tape);
  const size_t n = 4096;
  auto xs = random_points(c, n);
  std::vector<double> pts(n * c.tape->x_dim);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < c.tape->x_dim; ++k) pts[i * c.tape->x_dim + k] = xs[k][i];
  std::vector<double> s(c.tape->s_dim + 1);
  size_t i = 0;
  double f, sum = 0;
  for (auto _ : state) {
    ev.eval(&pts[c.tape->x_dim * (i++ & (n - 1))], nullptr, &f, s.data(), nullptr);
    sum += f;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
  counters(state, c);
}

// F and s[] for 4096 points per call.
template <class T>
void BatchPoints(benchmark::State& state, const CorpusCase& c, hfx::SimdLevel level) {
  const hfx::SimdLevel saved = hfx::batch_simd_level();
  hfx::set_batch_simd_level(level);
  hfx::BatchEvaluator<T> ev(c.tape);
  hfx::set_batch_simd_level(saved);
  const size_t n = 4096;
  auto xd = random_points(c, n);
  std::vector<std::vector<T>> xs(xd.size());
  for (size_t k = 0; k < xd.size(); ++k) xs[k].assign(xd[k].begin(), xd[k].end());
  std::vector<const T*> xp;
  for (auto& col : xs) xp.push_back(col.data());
  std::vector<T> f(n);
  std::vector<std::vector<T>> s(c.tape->s_dim, std::vector<T>(n));
  std::vector<T*> sp;
  for (auto& col : s) sp.push_back(col.data());
  for (auto _ : state) {
    ev.eval(n, xp.data(), nullptr, f.data(), sp.empty() ? nullptr : sp.data(), nullptr);
    benchmark::DoNotOptimize(f.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
  counters(state, c);
}

// Registered at start-up, one per corpus case and evaluator.
const bool kRegistered = [] {
  static const std::vector<CorpusCase> cases = load_corpus();
  for (const CorpusCase& c : cases) {
    benchmark::RegisterBenchmark(("ScalarPoints/" + c.name).c_str(), [&c](benchmark::State& st) { ScalarPoints(st, c); });
    const hfx::SimdLevel best = hfx::batch_simd_level();
    benchmark::RegisterBenchmark(("BatchDouble/" + c.name).c_str(),
                                 [&c, best](benchmark::State& st) { BatchPoints<double>(st, c, best); });
    benchmark::RegisterBenchmark(("BatchFloat/" + c.name).c_str(),
                                 [&c, best](benchmark::State& st) { BatchPoints<float>(st, c, best); });
  }
  for (const char* type : {"Float", "Double"})
    for (const CorpusCase& c : cases)
      for (hfx::SimdLevel level : {hfx::SimdLevel::Portable, hfx::SimdLevel::Avx2, hfx::SimdLevel::Avx512}) {
        if (!hfx::simd_level_supported(level)) continue;
        const std::string name = std::string("Simd") + type + "/" + hfx::simd_level_name(level) + "/" + c.name;
        if (type[0] == 'F')
          benchmark::RegisterBenchmark(name.c_str(), [&c, level](benchmark::State& st) { BatchPoints<float>(st, c, level); });
        else
          benchmark::RegisterBenchmark(name.c_str(), [&c, level](benchmark::State& st) { BatchPoints<double>(st, c, level); });
      }
  return true;
}();

}  // namespace
