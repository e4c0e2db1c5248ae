// Expansions of library functions into tape ops (see lower.h): the GENERIC rows of
// library/frep_table.h and texture_table.h get theirs from the one definition their native
// kernel is made of (lower_generic.h), so the two agree bit for bit: values, sentinels and
// error messages. The COLOUR rows' expansions are for a model authored in a colour space other
// than the language's sRGB, whose transform they read.
#include <iterator>

#include "library/colour_spaces.h"
#include "library/frep_blends.h"
#include "library/frep_convolution.h"
#include "library/frep_primitives.h"
#include "library/frep_table.h"
#include "library/frep_transforms.h"
#include "library/texture_colours.h"
#include "library/texture_table.h"
#include "library/texture_tables.h"
#include "lower_generic.h"

namespace hfx {
namespace {

using namespace lowering;
namespace gen = lib::gen;

// The expansions of the GENERIC rows: their definitions instantiated with SymCtx, in the
// order of lib::functions() (the FRep rows, then the texturing rows). NATIVE rows have none
// (iterative, table-driven or too large: hfDEllipsoid, the SARDF quartics, hfBezierVolume,
// hfConvArc/Triangle/Mesh, and the texturing functions built on Perlin's tables or colour
// spaces). The lookup tables and hfA_Spline are expanded up to a size (texture_tables.h) and
// hfA_Union for a constant mode; beyond, they stay native calls.
// Each row's two expansions: in the language's own sRGB (`plain`) and, for the COLOUR rows,
// in a model's own colour space (Ops::colour).
struct Lowerings {
  Lowering plain, colour;
};
#define HFX_EXPAND_GENERIC(name, params, signature, summary, def) {&expand<gen::def>, nullptr},
#define HFX_EXPAND_GENERIC_MAP(name, params, signature, summary, def) {&expand_map<gen::def>, nullptr},
#define HFX_EXPAND_GENERIC_CHECKED(name, params, signature, summary, def) {&expand_checked<gen::def>, nullptr},
#define HFX_EXPAND_NONE(name, params, signature, summary, kernel, interval) {nullptr, nullptr},
#define HFX_EXPAND_NONE_TEXTURE(name, params, signature, summary, kernel, interval, lanes, choices) {nullptr, nullptr},
#define HFX_EXPAND_COLOUR(name, params, signature, summary, def, interval, choices) \
  {nullptr, &expand_tex<gen::def, lib::texture_params::out_index(lib::texture_params::params)>},
#define HFX_EXPAND_TEXTURE(name, params, signature, summary, def, interval, lanes) \
  {&expand_tex<gen::def, lib::texture_params::out_index(lib::texture_params::params)>, nullptr},
constexpr Lowerings kGenerated[] = {
    HFX_FREP_FUNCTIONS(HFX_EXPAND_GENERIC, HFX_EXPAND_GENERIC_MAP, HFX_EXPAND_GENERIC_CHECKED, HFX_EXPAND_NONE)
        HFX_TEXTURE_FUNCTIONS(HFX_EXPAND_TEXTURE, HFX_EXPAND_COLOUR, HFX_EXPAND_NONE_TEXTURE)};
#undef HFX_EXPAND_GENERIC
#undef HFX_EXPAND_GENERIC_MAP
#undef HFX_EXPAND_GENERIC_CHECKED
#undef HFX_EXPAND_NONE
#undef HFX_EXPAND_NONE_TEXTURE
#undef HFX_EXPAND_COLOUR
#undef HFX_EXPAND_TEXTURE

}  // namespace

bool reads_color_space(int fn, const std::vector<std::string>& texts) {
  return fn >= 0 && static_cast<size_t>(fn) < std::size(kGenerated) && kGenerated[fn].colour && gen::reads_colour_space(texts);
}

bool lower_call(Emitter& em, int fn, std::vector<LoweredArg>& args, int guard, int loc, int& result,
                const ColorTransform* colour) {
  const auto fns = lib::functions();
  if (fn < 0 || static_cast<size_t>(fn) >= fns.size() || static_cast<size_t>(fn) >= std::size(kGenerated)) return false;
  const Lowering lower = colour ? kGenerated[fn].colour : kGenerated[fn].plain;
  if (!lower) return false;
  Ops o{em, guard, loc};
  o.colour = colour;
  std::vector<LoweredArg> work = args;  // untouched if the expansion gives up
  if (!lower(o, work, result) || o.failed) return false;
  args = std::move(work);
  return true;
}

}  // namespace hfx
