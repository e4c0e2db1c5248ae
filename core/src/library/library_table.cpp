// lib::functions(): the FRep rows of frep_table.h, then the hfA_* texturing rows of
// texture_table.h (texture_table.cpp).
#include <cmath>
#include <vector>

#include "hfx/library.h"
#include "interval_forms.h"
#include "frep_blends.h"
#include "frep_convolution.h"
#include "frep_primitives.h"
#include "frep_table.h"
#include "frep_transforms.h"
#include "kernels.h"
#include "lanes.h"
#include "texture.h"

namespace hfx::lib {
namespace {

// Every kernel runs behind this guard: whatever the inputs, a NaN never leaves the library
// (the original would return it and poison the model value).
template <Kernel K>
double guarded(Arg* args, Status& status) {
  const double v = K(args, status);
  if (status.error) return 0;
  if (std::isnan(v)) {
    status.error = kLibraryNaN;
    return 0;
  }
  return v;
}

// Space mappings: the same, and the mapped point must not have become NaN either
// (e.g. a rotation by an infinite angle), since the model would read it next.
template <Kernel K>
double guarded_map(Arg* args, Status& status) {
  const double v = guarded<K>(args, status);
  if (status.error || v != 1.0) return v;
  for (int i = 0; i < 3; ++i)
    if (std::isnan(args[0].data[i])) {
      status.error = "space mapping: the mapped point is not a number for these arguments";
      return 0;
    }
  return v;
}

using namespace kern;

#define HFX_ROW_GENERIC(name, params, signature, summary, def) \
  {name, params, signature, summary, &guarded<gen::native<gen::def>>},
#define HFX_ROW_GENERIC_MAP(name, params, signature, summary, def) \
  {name, params, signature, summary, &guarded_map<gen::native<gen::def>>},
#define HFX_ROW_NATIVE(name, params, signature, summary, kernel, interval) \
  {name, params, signature, summary, &guarded<kernel>, nullptr, interval},
const Function kFunctions[] = {HFX_FREP_FUNCTIONS(HFX_ROW_GENERIC, HFX_ROW_GENERIC_MAP, HFX_ROW_GENERIC, HFX_ROW_NATIVE)};
#undef HFX_ROW_GENERIC
#undef HFX_ROW_GENERIC_MAP
#undef HFX_ROW_NATIVE

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

}  // namespace

std::span<const Function> functions() {
  static const std::vector<Function> all = [] {
    std::vector<Function> v(std::begin(kFunctions), std::end(kFunctions));
    const auto tex = texture_functions();
    v.insert(v.end(), tex.begin(), tex.end());
    return v;
  }();
  return all;
}

int find(std::string_view name) {
  const auto all = functions();
  for (size_t i = 0; i < all.size(); ++i) {
    const std::string_view n = all[i].name;
    if (n.size() != name.size()) continue;
    bool same = true;
    for (size_t k = 0; k < n.size() && same; ++k) same = lower(n[k]) == lower(name[k]);
    if (same) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace hfx::lib
