// Run-time choice of the batch lane loops' instruction set: the CPU's best at start-up,
// or the one HFX_SIMD names; set_batch_simd_level changes it for evaluators built later.
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "batch_jit.h"
#include "batch_lanes.h"

namespace hfx {

namespace {

bool cpu_has(SimdLevel level) {
#if defined(__x86_64__)
  __builtin_cpu_init();  // this may run before libgcc's constructor (static initialisers)
#endif
  switch (level) {
    case SimdLevel::Portable: return true;
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
    case SimdLevel::Avx2: return __builtin_cpu_supports("x86-64-v3");
    case SimdLevel::Avx512: return __builtin_cpu_supports("x86-64-v4");
#elif defined(__x86_64__)
    case SimdLevel::Avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
    case SimdLevel::Avx512:
      return cpu_has(SimdLevel::Avx2) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512cd");
#endif
    default: return false;
  }
}

SimdLevel best_supported(SimdLevel at_most) {
  for (int l = static_cast<int>(at_most); l > 0; --l)
    if (simd_level_supported(static_cast<SimdLevel>(l))) return static_cast<SimdLevel>(l);
  return SimdLevel::Portable;
}

// The start-up level: HFX_SIMD if it names one (an unsupported one falls back, with a
// warning, as does an unknown name), else the best the CPU has.
SimdLevel initial_level() {
  const SimdLevel best = best_supported(SimdLevel::Avx512);
  const char* env = std::getenv("HFX_SIMD");
  if (!env || !*env) return best;
  SimdLevel asked;
  if (!std::strcmp(env, "sse2") || !std::strcmp(env, "portable")) asked = SimdLevel::Portable;
  else if (!std::strcmp(env, "avx2")) asked = SimdLevel::Avx2;
  else if (!std::strcmp(env, "avx512")) asked = SimdLevel::Avx512;
  else {
    std::fprintf(stderr, "hfx: warning: HFX_SIMD=%s is not one of sse2, avx2, avx512; using %s\n", env,
                 simd_level_name(best));
    return best;
  }
  SimdLevel level = best_supported(asked);
  if (level != asked)
    std::fprintf(stderr, "hfx: warning: HFX_SIMD=%s: this CPU or build lacks it; using %s\n", env,
                 simd_level_name(level));
  return level;
}

std::atomic<SimdLevel>& current_level() {
  static std::atomic<SimdLevel> level{initial_level()};
  return level;
}

}  // namespace

const char* simd_level_name(SimdLevel level) {
  switch (level) {
#if defined(__x86_64__)
    case SimdLevel::Portable: return "sse2";
#else
    case SimdLevel::Portable: return "portable";
#endif
    case SimdLevel::Avx2: return "avx2";
    case SimdLevel::Avx512: return "avx512";
  }
  return "?";
}

bool simd_level_supported(SimdLevel level) {
  static const bool has[3] = {true, cpu_has(SimdLevel::Avx2), cpu_has(SimdLevel::Avx512)};
  const int l = static_cast<int>(level);
  return l >= 0 && l < 3 && has[l];
}

SimdLevel batch_simd_level() { return current_level().load(std::memory_order_relaxed); }

SimdLevel set_batch_simd_level(SimdLevel level) {
  const SimdLevel chosen = best_supported(level);
  current_level().store(chosen, std::memory_order_relaxed);
  return chosen;
}

namespace {
std::atomic<bool>& jit_on() {
  static std::atomic<bool> on{[] {
    const char* env = std::getenv("HFX_JIT");
    return jit::supported() && !(env && !std::strcmp(env, "0"));
  }()};
  return on;
}
}  // namespace

bool batch_jit_supported() { return jit::supported(); }
bool batch_jit_enabled() { return jit_on().load(std::memory_order_relaxed); }
bool set_batch_jit(bool on) {
  jit_on().store(on && jit::supported(), std::memory_order_relaxed);
  return batch_jit_enabled();
}

template <class T>
BatchRunFn<T> batch_run_for(SimdLevel level) {
  switch (level) {
#if defined(__x86_64__)
    case SimdLevel::Avx512: return &batch_avx512::run<T>;
    case SimdLevel::Avx2: return &batch_avx2::run<T>;
#endif
    default: return &batch_portable::run<T>;
  }
}

template BatchRunFn<float> batch_run_for<float>(SimdLevel);
template BatchRunFn<double> batch_run_for<double>(SimdLevel);

}  // namespace hfx
