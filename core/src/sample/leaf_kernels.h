// The loops around the batch evaluation of a sampler leaf (internal): filling a box leaf's
// coordinates, and one scan for errors and inside points.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hfx/batch.h"
#include "hfx/sampler.h"

namespace hfx::sample {

// The per-leaf loops around the batch evaluation, compiled twice on x86-64 (baseline SSE2
// and AVX2, chosen with the batch level: the samplers are not built per level like
// batch_run.h).
// They only copy and compare, so both give the same bits.
#if defined(__x86_64__) && defined(__GNUC__)
#define HFX_LEAF_AVX2 1
#endif

// One axis' coordinates c[] over a leaf of pi x pj x pk points (point p = (k*pj + j)*pi + i):
// axis 0 repeats the row c[0..pi), axis 1 holds c[j] along row j, axis 2 c[k] over plane k.
// W: pi when known at compile time (the leaf without apron), so that rows become a few
// vector stores; 0: pi at run time.
template <int W>
[[gnu::always_inline]] inline void fill_axis_rows(float* __restrict x, const float* __restrict c, int axis,
                                                   int pi_run, int pj, int pk) {
  const int pi = W ? W : pi_run;
  if (axis == 0) {
    for (int r = 0; r < pj * pk; ++r, x += pi)
      for (int q = 0; q < pi; ++q) x[q] = c[q];
  } else if (axis == 1) {
    for (int k = 0; k < pk; ++k)
      for (int j = 0; j < pj; ++j, x += pi)
        for (int q = 0; q < pi; ++q) x[q] = c[j];
  } else {
    const int plane = pi * pj;
    for (int k = 0; k < pk; ++k, x += plane)
      for (int q = 0; q < plane; ++q) x[q] = c[k];
  }
}

[[gnu::always_inline]] inline void fill_axis_body(float* x, const float* c, int axis, int pi, int pj, int pk) {
  if (pi == kBoxLeaf) fill_axis_rows<kBoxLeaf>(x, c, axis, kBoxLeaf, pj, pk);
  else fill_axis_rows<0>(x, c, axis, pi, pj, pk);
}

// The AND of the n error codes (kBatchOk, -1, exactly when no point failed: every other
// code has a zero bit) and, in *positive, the count of F > 0. No branches, no stores.
[[gnu::always_inline]] inline int32_t scan_leaf_body(const int32_t* __restrict err, const float* __restrict f,
                                                     size_t n, int* positive) {
  static_assert(kBatchOk == -1 && kBatchNaN == -2);
  int32_t all = -1;
  int count = 0;  // ints: gcc vectorises the loop only then
  for (size_t q = 0; q < n; ++q) all &= err[q], count += f[q] > 0;
  *positive = count;
  return all;
}

inline void fill_axis_base(float* x, const float* c, int axis, int pi, int pj, int pk) {
  fill_axis_body(x, c, axis, pi, pj, pk);
}
inline int32_t scan_leaf_base(const int32_t* err, const float* f, size_t n, int* positive) {
  return scan_leaf_body(err, f, n, positive);
}
#ifdef HFX_LEAF_AVX2
[[gnu::target("avx2")]] inline void fill_axis_avx2(float* x, const float* c, int axis, int pi, int pj, int pk) {
  fill_axis_body(x, c, axis, pi, pj, pk);
}
[[gnu::target("avx2")]] inline int32_t scan_leaf_avx2(const int32_t* err, const float* f, size_t n, int* positive) {
  return scan_leaf_body(err, f, n, positive);
}
#endif

struct LeafKernels {
  void (*fill_axis)(float* x, const float* c, int axis, int pi, int pj, int pk);
  int32_t (*scan)(const int32_t* err, const float* f, size_t n, int* positive);
};

inline LeafKernels leaf_kernels() {
#ifdef HFX_LEAF_AVX2
  if (batch_simd_level() != SimdLevel::Portable) return {fill_axis_avx2, scan_leaf_avx2};
#endif
  return {fill_axis_base, scan_leaf_base};
}

}  // namespace hfx::sample
