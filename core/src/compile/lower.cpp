// Expansions of library functions into tape ops (see lower.h). Each must agree bit for bit
// with its kernel in src/library: the same operations in the same order, the same sentinel
// for bad array sizes, the same error messages (and the NaN check of library_table.cpp).
// The GENERIC rows of library/frep_table.h get theirs from the one definition the kernel is
// made of; the others are written here beside their kernels.
#include <iterator>
#include <string_view>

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

struct Entry {
  std::string_view name;
  Lowering lower;
};

// The expansions of the GENERIC rows of library/frep_table.h and texture_table.h: their
// definitions instantiated with SymCtx, in the order of lib::functions() (the FRep rows,
// then the texturing rows).
#define HFX_EXPAND_GENERIC(name, params, signature, summary, def) &expand<gen::def>,
#define HFX_EXPAND_GENERIC_MAP(name, params, signature, summary, def) &expand_map<gen::def>,
#define HFX_EXPAND_NONE(name, params, signature, summary, kernel, interval) nullptr,
#define HFX_EXPAND_NONE_TEXTURE(name, params, signature, summary, kernel, interval, lanes, choices) nullptr,
#define HFX_EXPAND_TEXTURE(name, params, signature, summary, def, interval, lanes) \
  &expand_tex<gen::def, lib::texture_params::out_index(lib::texture_params::params)>,
constexpr Lowering kGenerated[] = {
    HFX_FREP_FUNCTIONS(HFX_EXPAND_GENERIC, HFX_EXPAND_GENERIC_MAP, HFX_EXPAND_NONE)
        HFX_TEXTURE_FUNCTIONS(HFX_EXPAND_TEXTURE, HFX_EXPAND_NONE_TEXTURE)};
#undef HFX_EXPAND_GENERIC
#undef HFX_EXPAND_GENERIC_MAP
#undef HFX_EXPAND_NONE
#undef HFX_EXPAND_TEXTURE
#undef HFX_EXPAND_NONE_TEXTURE

// hfBlock's expansion, written apart from its kernel (lower_primitives.cpp), by canonical
// name. The other functions have none (iterative, table-driven or too large: hfDEllipsoid,
// the SARDF quartics, hfBezierVolume, hfConvArc/Triangle/Mesh, and the texturing functions
// built on Perlin's tables or colour spaces: hfA_Circles, Crackles, NoiseP, Turbulence, the
// colour conversions, Mix, BlendUnion; in a model colour space other than sRGB the Lab /
// OkLab ones are expanded by lower_colorspace.cpp). The lookup tables and hfA_Spline are
// expanded up to a size (texture_tables.h) and stay native beyond it; hfA_Union is expanded
// for a constant mode.
constexpr Entry kLowerings[] = {
    {"hfBlock", lower_block},
};

}  // namespace

bool lower_call(Emitter& em, int fn, std::vector<LoweredArg>& args, int guard, int loc, int& result) {
  const auto fns = lib::functions();
  if (fn < 0 || static_cast<size_t>(fn) >= fns.size()) return false;
  Lowering lower = static_cast<size_t>(fn) < std::size(kGenerated) ? kGenerated[fn] : nullptr;
  if (!lower)
    for (const Entry& e : kLowerings)
      if (e.name == fns[fn].name) lower = e.lower;
  if (!lower) return false;
  Ops o{em, guard, loc};
  std::vector<LoweredArg> work = args;  // untouched if the expansion gives up
  if (!lower(o, work, result) || o.failed) return false;
  args = std::move(work);
  return true;
}

}  // namespace hfx
