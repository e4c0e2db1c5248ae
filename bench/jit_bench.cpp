// What compiling a tape to machine code costs (core/src/eval/batch_jit.h): small corpus
// models and prospero's 6,361-op tape, in float. Compare with the points per second the
// compiled kernels gain (BatchFloat/ with HFX_JIT=0 and without). Compiled kernels stay in
// the process's code arena, so the iterations are fixed.
// Run: build/bench/hfx_bench --benchmark_filter='^JitCompile/'
#include <benchmark/benchmark.h>

#include "bench_models.h"
#include "eval/batch_jit.h"

namespace {

void JitCompile(benchmark::State& state, const std::shared_ptr<const hfx::Tape>& tape) {
  if (!tape) return state.SkipWithError("model not found");
  if (!hfx::jit::supported()) return state.SkipWithError("no batch JIT in this build or on this CPU");
  size_t bytes = 0;
  for (auto _ : state) {
    auto kernel = hfx::jit::compile<float>(*tape);
    if (!kernel) return state.SkipWithError("the tape has ops the JIT does not compile");
    bytes = kernel->code_bytes;
  }
  state.counters["ops"] = static_cast<double>(tape->size());
  state.counters["code_bytes"] = static_cast<double>(bytes);
}

[[maybe_unused]] const int kRegistered = [] {
  const std::string shared = HFX_SHARED_DIR;
  for (const char* name : {"report_csg", "hfa_applet_default_torus_piriform", "bench_s4_gyroid", "bench_c1_gear"}) {
    auto tape = hfx::bench::load(shared + "/corpus/models/" + name + ".hf", true);
    benchmark::RegisterBenchmark((std::string("JitCompile/") + name).c_str(),
                                 [tape](benchmark::State& st) { JitCompile(st, tape); })
        ->Unit(benchmark::kMicrosecond)
        ->Iterations(2000);  // kernels are never freed: a bounded number
  }
  auto prospero = hfx::bench::load(shared + "/bench/prospero.vm", true);
  benchmark::RegisterBenchmark("JitCompile/prospero", [prospero](benchmark::State& st) { JitCompile(st, prospero); })
      ->Unit(benchmark::kMicrosecond)
      ->Iterations(50);
  return 0;
}();

}  // namespace
