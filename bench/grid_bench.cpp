// Grid points per second on every corpus case: the job the original interpreter's polygoniser
// and every hfx host do — F (and, for texturing, s[]) on a regular 3-D grid — done by the
// octree sampler (interval culling, pruned tapes, float batches at the leaves), 1 thread.
// The grid covers the box of the case's expected points with cubic cells, 128 points along
// its longest side; coordinates past the third are fixed at the box's centre.
// Run: build/bench/hfx_bench --benchmark_filter='Grid' --benchmark_min_time=0.2
// GridShape/CASE: F only (the polygoniser's job: every point's sign, values near the surface).
// GridTexture/CASE: s[] too at every inside point (full blocks are then evaluated as well).
// Counters: points = grid points, evaluated = fraction of them run through the batch evaluator.
#include <benchmark/benchmark.h>

#include <cmath>

#include "hfx/sampler.h"
#include "corpus_cases.h"

namespace {

using hfx::bench::CorpusCase;

hfx::BoxRequest grid_for(const CorpusCase& c, int longest) {
  hfx::BoxRequest r;
  double side = 0;
  for (int k = 0; k < 3; ++k) side = std::max(side, c.hi[k] - c.lo[k]);
  r.h = side / (longest - 1);
  int* n[3] = {&r.nx, &r.ny, &r.nz};
  double* o[3] = {&r.x0, &r.y0, &r.z0};
  for (int k = 0; k < 3; ++k) {
    *n[k] = std::max(2, static_cast<int>(std::ceil((c.hi[k] - c.lo[k]) / r.h)) + 1);
    *o[k] = c.lo[k];
  }
  r.at.assign(c.tape->x_dim, 0);
  for (int k = 3; k < c.tape->x_dim; ++k) r.at[k] = 0.5 * (c.lo[k] + c.hi[k]);
  r.threads = 1;
  return r;
}

void GridPoints(benchmark::State& state, const CorpusCase& c, bool attributes) {
  hfx::BoxRequest r = grid_for(c, 128);
  r.attributes = attributes;
  const double points = double(r.nx) * r.ny * r.nz;
  hfx::BoxStats stats;
  long evaluated = 0;
  for (auto _ : state) {
    evaluated = 0;
    stats = hfx::sample_box(c.tape, r, [&](const hfx::BoxBlock& b) {
              if (b.kind == hfx::BoxBlockKind::Evaluated) evaluated += long(b.ni) * b.nj * b.nk;
            }).stats;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * points));
  state.counters["points"] = points;
  state.counters["evaluated"] = evaluated / points;
  state.counters["tape"] = static_cast<double>(c.tape->size());
  state.counters["tape_mean"] = stats.tape_mean;
  state.counters["blocks"] = static_cast<double>(stats.blocks);
  state.counters["leaves"] = static_cast<double>(stats.leaves);
}

const bool kRegistered = [] {
  static const std::vector<CorpusCase> cases = hfx::bench::load_corpus();
  for (const CorpusCase& c : cases) {
    if (c.tape->x_dim < 3) continue;
    benchmark::RegisterBenchmark(("GridShape/" + c.name).c_str(),
                                 [&c](benchmark::State& st) { GridPoints(st, c, false); });
    benchmark::RegisterBenchmark(("GridTexture/" + c.name).c_str(),
                                 [&c](benchmark::State& st) { GridPoints(st, c, true); });
  }
  return true;
}();

}  // namespace
