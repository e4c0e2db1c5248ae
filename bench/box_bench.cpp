// The 3-D box sampler in points per second: a unit sphere and the superell/torus/soft
// corpus model at 256^3, on 1 and 2 threads, with a counting (sparse-host-like) callback.
// Run: build/bench/hfx_bench --benchmark_filter='Box'
#include <benchmark/benchmark.h>

#include <atomic>

#include "hfx/compile.h"
#include "hfx/program.h"
#include "hfx/sampler.h"
#include "bench_models.h"

namespace {

using hfx::bench::load;

void run(benchmark::State& state, const std::shared_ptr<const hfx::Tape>& tape, double lo, double hi) {
  hfx::BoxRequest r = hfx::BoxRequest::cube(lo, hi, 256);
  r.threads = static_cast<int>(state.range(0));
  hfx::BoxStats stats;
  std::atomic<long> evaluated{0};
  for (auto _ : state) {
    stats = hfx::sample_box(tape, r, [&](const hfx::BoxBlock& b) {
              if (b.kind == hfx::BoxBlockKind::Evaluated) evaluated.fetch_add(1, std::memory_order_relaxed);
            }).stats;
  }
  const double points = 256.0 * 256 * 256;
  state.counters["points_per_s"] = benchmark::Counter(points, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["inside"] = static_cast<double>(stats.inside);
  state.counters["leaves"] = static_cast<double>(stats.leaves);
  state.counters["culled"] = static_cast<double>(stats.culled);
  state.counters["tape_mean"] = stats.tape_mean;
}

void BoxSphere256(benchmark::State& state) {
  static auto tape = load("my_model(x[3], a[1]) { my_model = 1 - x[1]^2 - x[2]^2 - x[3]^2; }", false);
  if (!tape) return state.SkipWithError("sphere did not compile");
  run(state, tape, -1.2, 1.2);
}
BENCHMARK(BoxSphere256)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BoxSuperellTorusSoft256(benchmark::State& state) {
  static auto tape = load(std::string(HFX_SHARED_DIR) + "/corpus/models/doc_sample_superell_torus_soft.hf", true);
  if (!tape) return state.SkipWithError("../shared/corpus/models/doc_sample_superell_torus_soft.hf not found");
  run(state, tape, -11, 11);
}
BENCHMARK(BoxSuperellTorusSoft256)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
