// Internal: library functions written once, generic over the value type. A definition is a
// function template over a context C; instantiated with NativeCtx (V = double) it is the
// native kernel, with compile/'s symbolic context (V = a register of the op builder) it is
// the expansion of a call into tape ops. One text, so the two agree bit for bit (cube_root
// aside, below).
//
// A definition sees its arguments and its vocabulary through the context `c`:
//   C::V                 the value type
//   c.size(i)            element count of array argument i (0: not an array); a fact at
//                        compile time for the expansion, read at run time by the kernel
//   c.value(i)           real argument i;  c.elem(i, k): element k of array argument i
//   c.text(i)            string argument i (a fact at compile time for the expansion)
//   c.set(i, k, v)       element k of 'w' argument i becomes v
//   c.k(v)               the constant v
//   c.check(ok, msg)     the error msg where ok is false. Native: false at once (return);
//                        symbolic: the check, emitted once the whole definition is expanded;
//                        false only where it fails for certain (the call then stays native)
//   c.result_check(ok)   the table's NaN guard spelt out (where ok is false the result is NaN,
//                        the library's NaN error): natively a no-op, the guard after the
//                        kernel reports it; symbolically the check, for definitions whose
//                        expansion uses ops that do not give the NaN (GENERIC_CHECKED rows)
//   c.pick(cond, t, e)   t() where cond holds, else e(): a branch natively (one side runs),
//                        a select symbolically
//   c.when(cond, i, body) body() where cond holds, body changing only elements of 'w'
//                        argument i: a branch natively, selects of the changed elements
//                        symbolically
//   c.unless(cond, i, body)  the same where cond does not hold
//   c.branch(cond, i, then, otherwise)  then() where cond holds, else otherwise(), both
//                        changing only elements of 'w' argument i
//   c.first(n, i, cond, then, otherwise)  then(j) for the first j < n where cond(j) holds,
//                        else otherwise(), changing only elements of 'w' argument i: a loop
//                        natively, a chain of selects from the last candidate symbolically
//   c.span(x, n, i, body) body(j, x - j) for the span j = floor(x) clamped to [0, n - 1]
//                        (0 for NaN), changing only elements of 'w' argument i: computed
//                        natively, a chain of selects on x >= j symbolically (the largest
//                        such j, the same span)
//   c.expandable(small)  false leaves the call native when expanding (too many candidates);
//                        natively always true
//   c.truth(b)           the condition b (a C++ bool) as C::B, the type comparisons give
//   c.num(b)             condition b as the value 1 or 0
//   c.known(v, limit, n) n = v, a count. Native: always; symbolic: only a constant of at most
//                        `limit` (else the call stays native)
// and the free functions below (for V = double; compile/lower_generic.h has the symbolic
// ones): sq, sqrt, abs, exp, sin, cos, atan, pow, log, cube_root, constant_like, add_nz,
// select, pick, r_union, r_union_hypot, r_inter_alpha0, not_nan, is_nan, is_finite, floor, trunc,
// odd_integer.
// Comparisons give bool natively and a 0/1 register symbolically; `==` is exact.
// add_nz is `a + b` where neither can be -0 (sums of squares, positive terms): the emitter
// may then fold 0 + b to b, which `+` does not (0 + -0 is +0).
#pragma once
#include <cmath>

#include "hfx/library.h"

namespace hfx::lib::gen {

inline double sq(double v) { return v * v; }
inline double sqrt(double v) { return std::sqrt(v); }
inline double abs(double v) { return std::fabs(v); }
inline double exp(double v) { return std::exp(v); }
inline double sin(double v) { return std::sin(v); }
inline double cos(double v) { return std::cos(v); }
inline double atan(double v) { return std::atan(v); }
inline double pow(double a, double b) { return std::pow(a, b); }
inline double log(double v) { return std::log(v); }  // of v > 0 (Op::Log symbolically)
// The cube root. Symbolically pow(v, 1/3) of v >= 0 (the tape has no cube root), within an ulp
// of it: the colour-space definitions use it, whose native kernel (the language's sRGB) and
// expansion (a model's own colour space) never compute the same call.
inline double cube_root(double v) { return std::cbrt(v); }
// The constant k in the value type of v.
inline double constant_like(double /*v*/, double k) { return k; }
inline double add_nz(double a, double b) { return a + b; }
inline bool is_nan(double v) { return std::isnan(v); }
inline bool is_finite(double v) { return std::isfinite(v); }
inline double trunc(double v) { return std::trunc(v); }
inline double floor(double v) { return std::floor(v); }
inline double select(bool cond, double t, double f) { return cond ? t : f; }
// c.pick for code that has no context: then() where cond holds, else otherwise().
template <class T, class E>
double pick(bool cond, T&& then, E&& otherwise) {
  return cond ? then() : otherwise();
}
// The R-union f1 + f2 + sqrt(f1^2 + f2^2) (Op::Union symbolically, which computes exactly so).
inline double r_union(double a, double b) { return a + b + std::sqrt(a * a + b * b); }
inline double r_inter(double a, double b) { return a + b - std::sqrt(a * a + b * b); }
// The R-intersection as hfBlock's kernel writes it with the original's ALPHA = 0:
// a + b - sqrt(|a a + b b - 2 ALPHA a b|). Symbolically Op::Inter, equal wherever a and b are
// finite (the 0 a b term is +-0 and a a + b b >= 0); where one is not, that term is NaN.
inline double r_inter_alpha0(double a, double b) { return a + b - std::sqrt(std::fabs(a * a + b * b - 2 * 0.0 * a * b)); }
inline bool not_nan(double v) { return !std::isnan(v); }
// f1 + f2 + hypot(f1, f2) (Op::UnionHypot): the R-union without overflow for huge f.
inline double r_union_hypot(double a, double b) { return a + b + std::hypot(a, b); }
// |fmod(n, 2)| == 1 for n an integer or inf or NaN (a sum of floors): every other course.
// Symbolically |frac(n/2)| == 1/2 (n/2 is exact, and every n beyond 2^53 is even for both).
inline bool odd_integer(double n) { return std::fabs(std::fmod(n, 2.0)) == 1; }

// The native side of a definition: the kernel's Args and Status.
struct NativeCtx {
  using V = double;
  using B = bool;
  Arg* a;
  Status& s;
  int size(int i) const { return a[i].data != nullptr ? a[i].size : 0; }
  double value(int i) const { return a[i].value; }
  const char* text(int i) const { return a[i].text; }
  double elem(int i, int k) const { return a[i].data[k]; }
  void set(int i, int k, double v) { a[i].data[k] = v; }
  static double k(double v) { return v; }
  bool check(bool ok, const char* message) {
    if (!ok) s.error = message;
    return ok;
  }
  static bool result_check(bool /*ok*/) { return true; }
  template <class T, class E>
  static double pick(bool cond, T&& then, E&& otherwise) {
    return cond ? then() : otherwise();
  }
  template <class B>
  static void when(bool cond, int /*arg*/, B&& body) {
    if (cond) body();
  }
  template <class Body>
  static void unless(bool cond, int /*arg*/, Body&& body) {
    if (!cond) body();
  }
  template <class T, class E>
  static void branch(bool cond, int /*arg*/, T&& then, E&& otherwise) {
    if (cond) then();
    else otherwise();
  }
  template <class Cond, class T, class E>
  static void first(int n, int /*arg*/, Cond&& cond, T&& then, E&& otherwise) {
    for (int j = 0; j < n; ++j)
      if (cond(j)) return then(j);
    otherwise();
  }
  template <class Body>
  static void span(double x, int n, int /*arg*/, Body&& body) {
    int j = static_cast<int>(std::floor(x));
    if (j > n - 1) j = n - 1;
    if (j < 0) j = 0;
    body(j, x - j);
  }
  static bool expandable(bool /*small*/) { return true; }
  static bool truth(bool b) { return b; }
  static double num(bool b) { return b ? 1.0 : 0.0; }
  static bool known(double v, double /*limit*/, double& n) {
    n = v;
    return true;
  }
};

// The native kernel of definition F (a lib::Kernel).
template <double (*F)(NativeCtx&)>
double native(Arg* a, Status& s) {
  NativeCtx c{a, s};
  return F(c);
}

}  // namespace hfx::lib::gen
