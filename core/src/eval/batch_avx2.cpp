// The batch lane loops for x86-64-v3 (AVX2; -march set in core/CMakeLists.txt), used
// when the CPU has it (simd_level.cpp).
#if defined(__x86_64__)
#define HFX_BATCH_NS batch_avx2
#include "batch_run.h"
#endif
