// The hypervolume texturing rows of lib::functions() (texture_table.h), each kernel behind the
// texturing guard.
#include <cmath>

#include "color_lut.h"
#include "colour_spaces.h"
#include "interval_forms.h"
#include "lanes.h"
#include "texture.h"
#include "texture_table.h"
#include "texture_tables.h"

namespace hfx::lib {
namespace {

// Whatever the inputs, no NaN leaves a texturing kernel, neither as the value nor in an
// output array (a NaN colour would poison everything blended with it).
template <Kernel K, const char* Params>
double guarded(Arg* args, Status& status) {
  const double v = K(args, status);
  if (status.error) return 0;
  bool nan = std::isnan(v);
  for (int i = 0; Params[i] && !nan; ++i) {
    if (Params[i] != 'w' || !args[i].data) continue;
    for (int k = 0; k < args[i].size && !nan; ++k) nan = std::isnan(args[i].data[k]);
  }
  if (nan) {
    status.error = kTextureNaN;
    return 0;
  }
  return v;
}

using namespace tex;
using namespace texture_params;

// The batched kernel of a GENERIC row: its own, or (by_point) the kernel lane by lane.
constexpr LanesKernel by_point = nullptr;
template <Kernel K>
constexpr LanesKernel lanes_of(LanesKernel own) {
  return own ? own : &lanes_by_point<K, Guard::Texture>;
}

#define HFX_ROW_GENERIC(name, params, signature, summary, def, interval, lanes)                                 \
  {name, params, signature, summary, &guarded<gen::native<gen::def>, params>, nullptr, interval, \
   lanes_of<gen::native<gen::def>>(lanes)},
#define HFX_ROW_COLOUR(name, params, signature, summary, def, interval, choices)                  \
  {name, params, signature, summary, &guarded<gen::native<gen::def>, params>, choices, interval, \
   lanes_of<gen::native<gen::def>>(by_point)},
#define HFX_ROW_NATIVE(name, params, signature, summary, kernel, interval, lanes, choices) \
  {name, params, signature, summary, &guarded<kernel, params>, choices, interval, &lanes},
const Function kTexture[] = {HFX_TEXTURE_FUNCTIONS(HFX_ROW_GENERIC, HFX_ROW_COLOUR, HFX_ROW_NATIVE)};
#undef HFX_ROW_GENERIC
#undef HFX_ROW_COLOUR
#undef HFX_ROW_NATIVE

}  // namespace

std::span<const Function> texture_functions() { return kTexture; }

}  // namespace hfx::lib
