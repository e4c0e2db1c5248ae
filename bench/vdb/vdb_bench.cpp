// OpenVDB bakes in active voxels per second: the level set of a unit sphere model beside
// openvdb::tools::createLevelSetSphere on the same box and voxel size, its growth from 128^3
// to 1024^3 points, and the corpus models at 256^3 (level set alone, and a whole bake with
// density and a file). Its own binary, so that hfx_bench never compiles OpenVDB.
// Run: build/bench/vdb/hfx_vdb_bench --benchmark_filter=Sphere --benchmark_repetitions=5
//        --benchmark_enable_random_interleaving=true      (under taskset -c 1 for one thread)
// Interleaved at random, hfx and OpenVDB see the same load on a shared machine.
#include <benchmark/benchmark.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <filesystem>

#include "hfx/compile.h"
#include "hfx/program.h"
#include "hfx/vdb/bake.h"
#include "level_set.h"
#include "../bench_models.h"

namespace {

using hfx::bench::load;

const char* kSphere = "my_model(x[3], a[1]) { my_model = 1 - x[1]^2 - x[2]^2 - x[3]^2; }";
constexpr double kLo = -1.2, kHi = 1.2;

void set_counters(benchmark::State& state, double active) {
  state.counters["active_voxels"] = active;
  state.counters["voxels_per_s"] = benchmark::Counter(active, benchmark::Counter::kIsIterationInvariantRate);
}

// hfx: sample, fill leaves, rebuild the narrow band. Arg: points per axis.
void SphereLevelSet(benchmark::State& state) {
  static auto tape = load(kSphere, false);
  hfx::BoxRequest box = hfx::BoxRequest::cube(kLo, kHi, static_cast<int>(state.range(0)));
  hfx::vdb::LevelSetStats st;
  for (auto _ : state) {
    auto grid = hfx::vdb::bake_level_set(tape, box, 3.0f, &st);
    benchmark::DoNotOptimize(grid);
  }
  set_counters(state, double(st.active_voxels));
  state.counters["fill_ms"] = st.fill_ms;
  state.counters["rebuild_ms"] = st.rebuild_ms;
  state.counters["evaluated_leaves"] = double(st.sample.stats.leaves);
  state.counters["band_leaves"] = double(st.band_leaves);
}
BENCHMARK(SphereLevelSet)->Arg(128)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

// OpenVDB's analytic sphere on the same voxel size (radius 1, half width 3).
void SphereOpenVdb(benchmark::State& state) {
  openvdb::initialize();
  const float h = static_cast<float>((kHi - kLo) / (state.range(0) - 1));
  double active = 0;
  for (auto _ : state) {
    auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(1.0f, openvdb::Vec3f(0), h, 3.0f);
    active = double(grid->activeVoxelCount());
    benchmark::DoNotOptimize(grid);
  }
  set_counters(state, active);
}
BENCHMARK(SphereOpenVdb)->Arg(128)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

struct CorpusModel {
  const char* file;
  double lo, hi;
};
const CorpusModel kCorpus[] = {
    {"bench_s1_sphere.hf", -1.5, 1.5},   {"bench_s2_csg.hf", -1.5, 1.5},      {"bench_s3_blend.hf", -1.5, 1.5},
    {"bench_s4_gyroid.hf", -1.5, 1.5},   {"bench_s5_twist.hf", -1.5, 1.5},    {"bench_c1_gear.hf", -1.5, 1.5},
    {"bench_c2_colonnade.hf", -1.5, 1.5}, {"doc_sample_superell_torus_soft.hf", -11, 11},
};

// The level set of a corpus model. Arg: index into kCorpus, points per axis.
void CorpusLevelSet(benchmark::State& state) {
  const CorpusModel& m = kCorpus[state.range(0)];
  auto tape = load(std::string(HFX_SHARED_DIR) + "/corpus/models/" + m.file, true);
  if (!tape) return state.SkipWithError((std::string(m.file) + " not found in ../shared/corpus").c_str());
  state.SetLabel(m.file);
  hfx::BoxRequest box = hfx::BoxRequest::cube(m.lo, m.hi, static_cast<int>(state.range(1)));
  hfx::vdb::LevelSetStats st;
  for (auto _ : state) benchmark::DoNotOptimize(hfx::vdb::bake_level_set(tape, box, 3.0f, &st));
  set_counters(state, double(st.active_voxels));
  state.counters["fill_ms"] = st.fill_ms;
  state.counters["rebuild_ms"] = st.rebuild_ms;
}
BENCHMARK(CorpusLevelSet)
    ->ArgsProduct({benchmark::CreateDenseRange(0, 7, 1), {256}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A whole bake of a textured example (surface, density, colour; the file written).
void TexturedBake(benchmark::State& state) {
  auto tape = load(std::string(HFX_SOURCE_DIR) + "/examples/paper_fig8_textured_union.hf", true);
  if (!tape) return state.SkipWithError("examples/paper_fig8_textured_union.hf did not compile");
  hfx::vdb::BakeRequest req;
  const int n = static_cast<int>(state.range(0));
  req.box = hfx::BoxRequest::cube(-11, 11, n);
  req.maps = {{"color", {0, 1, 2}}};
  const std::string path = (std::filesystem::temp_directory_path() / "hfx_vdb_bench.vdb").string();
  hfx::vdb::BakeStats st;
  for (auto _ : state) st = hfx::vdb::bake_vdb(tape, req, path);
  std::filesystem::remove(path);
  set_counters(state, double(st.surface_voxels));
  state.counters["sample_ms"] = st.sample_ms;
  state.counters["rebuild_ms"] = st.rebuild_ms;
  state.counters["attribute_ms"] = st.attribute_ms;
  state.counters["write_ms"] = st.write_ms;
}
BENCHMARK(TexturedBake)->Arg(256)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
