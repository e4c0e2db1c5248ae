// The batch lane loops for x86-64-v4 (AVX-512 F/BW/CD/DQ/VL, 512-bit vectors; -march set
// in core/CMakeLists.txt), used when the CPU has it (simd_level.cpp).
#if defined(__x86_64__)
#define HFX_BATCH_NS batch_avx512
#include "batch_run.h"
#endif
