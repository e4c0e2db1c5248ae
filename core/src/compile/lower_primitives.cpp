// The expansion of hfBlock, written apart from its kernel (frep_primitives.cpp) as Op::Inter
// with the checks that give the kernel's NaN. The other
// FRep expansions come from their one definition in library/frep_*.h (lower.cpp).

#include "library/frep_primitives.h"
#include "lower_generic.h"

namespace hfx::lowering {
namespace {

using lib::kSentinel;

bool sentinel(Ops& o, int& result) {
  result = o.c(kSentinel);
  return true;
}

}  // namespace

// With ALPHA = 0 the kernel's f = a + b - sqrt(|a*a + b*b - 2*0*a*b|) equals Op::Inter
// wherever a and b are finite (the 0*a*b term is +-0 and a*a + b*b >= 0); where one is not,
// that term is NaN and the kernel reports a NaN result. Inter keeps the intervals tight.
bool lower_block(Ops& o, Args& a, int& result) {
  if (a[0].elements.size() != 3 || a[1].elements.size() < 3) return sentinel(o, result);
  const auto& x = a[0].elements;
  const auto& v = a[1].elements;
  int t[3];
  for (int i = 0; i < 3; ++i) t[i] = o.mul(o.sub(x[i], v[i]), o.sub(o.add(v[i], a[2 + i].value), x[i]));
  const int bad = o.or_(o.or_(o.lt(a[2].value, o.c(0)), o.lt(a[3].value, o.c(0))), o.lt(a[4].value, o.c(0)));
  const int f = o.op(Op::Inter, t[0], t[1]);
  const int f2 = o.op(Op::Inter, f, t[2]);
  // NaN exactly where the kernel's is: an infinite slab term or an (already NaN) Inter.
  int ok = o.and_(o.and_(o.finite(t[0]), o.finite(t[1])), o.and_(o.finite(f), o.finite(t[2])));
  ok = o.and_(ok, o.not_nan(f2));
  result = o.select(bad, o.c(kSentinel), f2);
  o.require(o.or_(bad, ok), "library function: the result is not a number for these arguments");
  return true;
}

}  // namespace hfx::lowering
