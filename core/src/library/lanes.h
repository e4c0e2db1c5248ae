// Internal: batched kernels (lib::LanesKernel) made from the scalar ones. A kernel's own
// file instantiates lanes_by_point<kernel, guard> next to the kernel's definition, so that
// the kernel is inlined into the loop over the lanes: one call per batch instead of one
// indirect call (and an argument copy) per lane, and exactly the scalar kernel's arithmetic
// (same code, same compiler flags), hence the same values.
//
//   HFX_LANES_KERNEL(wave, Guard::Texture)   // defines wave_lanes(const LaneCall&)
#pragma once
#include <cmath>

#include "hfx/library.h"

namespace hfx::lib {

// The messages of the table's NaN guards (library_table.cpp, texture_table.cpp).
inline constexpr const char* kLibraryNaN = "library function: the result is not a number for these arguments";
inline constexpr const char* kTextureNaN = "texturing function: the result is not a number for these arguments";

// Which guard of the table wraps the kernel: the FRep one checks the value, the texturing one
// the value and the 'w' outputs.
enum class Guard { Library, Texture };

inline constexpr int kMaxLaneParams = 16;  // as kMaxCallArgs of the evaluator

// Runs K lane by lane over c (params: the function's parameter kinds), with the table's
// guard. The 'w' arrays are read from and written back to c.out.
// One per-lane list of copies, short enough for the calls the library sees (longer
// lists, e.g. a mesh of many vertices that vary per lane, take the copy-everything path).
inline constexpr int kMaxLaneCopies = 64;

// Flattened: K and its helpers are inlined into the loop. The kernels write only into the
// data of their 'w' arrays and never change their Args' fields, so one set of Args serves
// every lane; the inputs that are the same in every lane (constant colours, tables,
// centres) are written into it once.
template <Kernel K, Guard G>
[[gnu::flatten]] void lanes_by_point(const LaneCall& c) {
  const char* params = c.params;
  Arg args[kMaxLaneParams];
  double* in_place[kMaxLaneCopies];
  int in_index[kMaxLaneCopies];
  double* out_place[kMaxLaneCopies];
  int nargs = 0, in = 0, nin = 0, nout = 0;
  bool fits = true;
  double* scratch = c.scratch;
  auto input = [&](double* place) {
    *place = c.in[in][0];
    if (!c.uniform[in]) {
      if (nin < kMaxLaneCopies) in_place[nin] = place, in_index[nin++] = in;
      else fits = false;
    }
    ++in;
  };
  for (const char* k = params; *k && nargs < kMaxLaneParams; ++k, ++nargs) {
    Arg& a = args[nargs];
    a = {};
    if (*k == 's') {
      a.text = c.text[nargs];
    } else if (*k == 'r') {
      input(&a.value);
    } else {
      a.size = c.sizes[nargs];
      a.data = scratch;
      scratch += a.size;
      for (int e = 0; e < a.size; ++e) {
        if (*k == 'a') input(a.data + e);
        else if (nout < kMaxLaneCopies) out_place[nout++] = a.data + e;
        else fits = false;
      }
    }
  }
  if (!fits) {
    // Every input and output copied per lane.
    for (int i = 0; i < c.n; ++i) {
      int ki = 0, ko = 0;
      for (int a = 0; a < nargs; ++a) {
        if (params[a] == 'r') args[a].value = c.in[ki++][i];
        else if (params[a] == 'a')
          for (int e = 0; e < args[a].size; ++e) args[a].data[e] = c.in[ki++][i];
        else if (params[a] == 'w')
          for (int e = 0; e < args[a].size; ++e) args[a].data[e] = c.out[ko++][i];
      }
      Status status;
      double v = K(args, status);
      bool nan = !status.error && std::isnan(v);
      ko = 0;
      for (int a = 0; a < nargs; ++a)
        if (params[a] == 'w')
          for (int e = 0; e < args[a].size; ++e) {
            const double o = args[a].data[e];
            if constexpr (G == Guard::Texture) nan = nan || (!status.error && std::isnan(o));
            c.out[ko++][i] = o;
          }
      if (nan) status.error = G == Guard::Texture ? kTextureNaN : kLibraryNaN;
      c.result[i] = status.error ? 0.0 : v;
      c.error[i] = status.error;
    }
    return;
  }
  for (int i = 0; i < c.n; ++i) {
    for (int k = 0; k < nin; ++k) *in_place[k] = c.in[in_index[k]][i];
    for (int k = 0; k < nout; ++k) *out_place[k] = c.out[k][i];
    Status status;
    double v = K(args, status);
    bool nan = !status.error && std::isnan(v);
    for (int k = 0; k < nout; ++k) {
      const double o = *out_place[k];
      if constexpr (G == Guard::Texture) nan = nan || (!status.error && std::isnan(o));
      c.out[k][i] = o;
    }
    if (nan) status.error = G == Guard::Texture ? kTextureNaN : kLibraryNaN;
    c.result[i] = status.error ? 0.0 : v;
    c.error[i] = status.error;
  }
}

// Defines NAME_lanes, the batched form of kernel NAME (declared in kernels.h / texture.h).
#define HFX_LANES_KERNEL(NAME, GUARD) \
  void NAME##_lanes(const LaneCall& c) { lanes_by_point<NAME, GUARD>(c); }

}  // namespace hfx::lib
