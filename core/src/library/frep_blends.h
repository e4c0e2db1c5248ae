// Internal: the blending union and intersection, written once over the value type
// (generic.h) for the native kernels and the compiler's expansions (also behind
// hfA_BlendUnion's value). The SARDF operations are native only (frep_blends.cpp).
#pragma once
#include "frep_primitives.h"

namespace hfx::lib::gen {

// The R-union (Int: R-intersection) of f1 and f2 plus the displacement
// a0/(1 + (f1/a1)^2 + (f2/a2)^2); a1, a2 are checked to be non-zero by the caller.
template <bool Int, class V>
V blend_value(V f1, V f2, V a0, V a1, V a2) {
  const V t = a0 / (1 + (f1 / a1) * (f1 / a1) + (f2 / a2) * (f2 / a2));
  return (Int ? r_inter(f1, f2) : r_union(f1, f2)) + t;
}

// hfBlendUni / hfBlendInt(f1, f2, a0, a1, a2).
template <bool Int, class C>
Val<C> blend(C& c) {
  const Val<C> a1 = c.value(3), a2 = c.value(4);
  if (!c.check(!(a1 == 0 || a2 == 0), Int ? "hfBlendInt: a1 or a2 is zero" : "hfBlendUni: a1 or a2 is zero"))
    return c.k(0);
  return blend_value<Int>(c.value(0), c.value(1), c.value(2), a1, a2);
}

}  // namespace hfx::lib::gen
