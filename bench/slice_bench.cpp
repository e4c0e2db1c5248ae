// The prospero challenge (../shared/bench/README.md): a 1024x1024 slice of a 7,866-op tape,
// by the quadtree sampler (1 and 2 threads) and by brute-force batches for comparison.
// Run: build/bench/hfx_bench --benchmark_filter='Prospero|Batch'
#include <benchmark/benchmark.h>

#include "hfx/batch.h"
#include "hfx/compile.h"
#include "hfx/program.h"
#include "hfx/sampler.h"

namespace {

std::shared_ptr<const hfx::Tape> prospero() {
  static std::shared_ptr<const hfx::Tape> tape = [] {
    std::vector<hfx::Diagnostic> diags;
    auto program = hfx::Program::parse_file(std::string(HFX_SHARED_DIR) + "/bench/prospero.vm", diags);
    return program ? hfx::compile(*program, 0, {}, diags) : nullptr;
  }();
  return tape;
}

void ProsperoQuadtree(benchmark::State& state) {
  auto tape = prospero();
  if (!tape) return state.SkipWithError("../shared/bench/prospero.vm not found");
  hfx::SliceRequest r;
  r.width = r.height = 1024;
  r.u0 = r.v0 = -1;
  r.u1 = r.v1 = 1;
  r.threads = static_cast<int>(state.range(0));
  hfx::SliceStats stats;
  for (auto _ : state) stats = hfx::sample_slice(tape, r).stats;
  state.counters["inside"] = static_cast<double>(stats.inside);
  state.counters["tape_mean"] = stats.tape_mean;
  state.counters["leaves"] = static_cast<double>(stats.leaves);
}
BENCHMARK(ProsperoQuadtree)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Argument: the SimdLevel of the batch lane loops (0 sse2, 1 avx2, 2 avx512).
template <class T>
void ProsperoBatchBruteForce(benchmark::State& state) {
  auto tape = prospero();
  if (!tape) return state.SkipWithError("../shared/bench/prospero.vm not found");
  const auto level = static_cast<hfx::SimdLevel>(state.range(0));
  if (!hfx::simd_level_supported(level)) return state.SkipWithError("this CPU lacks the instruction set");
  const hfx::SimdLevel saved = hfx::batch_simd_level();
  hfx::set_batch_simd_level(level);
  hfx::BatchEvaluator<T> ev(tape);
  hfx::set_batch_simd_level(saved);
  state.SetLabel(hfx::simd_level_name(level));
  const int n = 1024;
  std::vector<T> xs(n), ys(n), f(n);
  for (auto _ : state) {
    long inside = 0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        xs[i] = static_cast<T>(-1 + (2.0 * i + 1) / n);
        ys[i] = static_cast<T>(1 - (2.0 * j + 1) / n);
      }
      const T* x[2] = {xs.data(), ys.data()};
      ev.eval(n, x, nullptr, f.data(), nullptr, nullptr);
      for (int i = 0; i < n; ++i) inside += f[i] > 0;
    }
    state.counters["inside"] = static_cast<double>(inside);
  }
}
BENCHMARK(ProsperoBatchBruteForce<float>)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(ProsperoBatchBruteForce<double>)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
