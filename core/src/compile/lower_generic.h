// Internal: the symbolic side of the generic library definitions (library/generic.h). A
// Sym is a register of the op builder; its operators and functions emit the op the native
// kernel's C++ performs (IEEE +, -, *, /, sqrt, pow; `==` exact; `+` with the emitter's
// 0 + -0 rule, add_nz without), so a definition instantiated with SymCtx emits the same
// arithmetic as its native kernel.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "library/colour_spaces.h"
#include "library/generic.h"
#include "library/lanes.h"
#include "lower_internal.h"

namespace hfx::lowering {

struct Sym {
  int r = -1;
  Ops* o = nullptr;
};

namespace sym_detail {
inline Sym lift(Ops* o, double v) { return {o->c(v), o}; }
}  // namespace sym_detail

#define HFX_SYM_BINARY(OPER, CALL)                                                                  \
  inline Sym operator OPER(Sym a, Sym b) { return {a.o->CALL(a.r, b.r), a.o}; }                    \
  inline Sym operator OPER(Sym a, double b) { return a OPER sym_detail::lift(a.o, b); }            \
  inline Sym operator OPER(double a, Sym b) { return sym_detail::lift(b.o, a) OPER b; }
HFX_SYM_BINARY(+, add)
HFX_SYM_BINARY(-, sub)
HFX_SYM_BINARY(*, mul)
HFX_SYM_BINARY(/, div)
HFX_SYM_BINARY(<, lt)
HFX_SYM_BINARY(>, gt)
HFX_SYM_BINARY(<=, le)
HFX_SYM_BINARY(>=, ge)
HFX_SYM_BINARY(==, exactly)
HFX_SYM_BINARY(||, or_)
HFX_SYM_BINARY(&&, and_)
#undef HFX_SYM_BINARY

inline Sym operator-(Sym a) { return {a.o->neg(a.r), a.o}; }
inline Sym operator!(Sym a) { return {a.o->not_(a.r), a.o}; }
inline Sym sq(Sym a) { return {a.o->sq(a.r), a.o}; }
inline Sym sqrt(Sym a) { return {a.o->sqrt(a.r), a.o}; }
inline Sym abs(Sym a) { return {a.o->abs(a.r), a.o}; }
inline Sym exp(Sym a) { return {a.o->op(Op::Exp, a.r), a.o}; }
inline Sym sin(Sym a) { return {a.o->op(Op::Sin, a.r), a.o}; }
inline Sym cos(Sym a) { return {a.o->op(Op::Cos, a.r), a.o}; }
inline Sym atan(Sym a) { return {a.o->op(Op::Atan, a.r), a.o}; }
inline Sym pow(Sym a, Sym b) { return {a.o->pow(a.r, b.r), a.o}; }
inline Sym pow(Sym a, double b) { return pow(a, sym_detail::lift(a.o, b)); }
inline Sym pow(double a, Sym b) { return pow(sym_detail::lift(b.o, a), b); }
inline Sym log(Sym a) { return {a.o->op(Op::Log, a.r), a.o}; }
inline Sym cube_root(Sym a) { return pow(a, 1.0 / 3); }
inline Sym constant_like(Sym v, double k) { return sym_detail::lift(v.o, k); }
inline Sym add_nz(Sym a, Sym b) { return {a.o->add_nz(a.r, b.r), a.o}; }
inline Sym select(Sym cond, Sym t, Sym f) { return {t.o->select(cond.r, t.r, f.r), t.o}; }
template <class T, class E>
Sym pick(Sym cond, T&& then, E&& otherwise) {
  const Sym t = then(), f = otherwise();
  return select(cond, t, f);
}
inline Sym r_union(Sym a, Sym b) { return {a.o->op(Op::Union, a.r, b.r), a.o}; }
inline Sym r_inter(Sym a, Sym b) { return {a.o->op(Op::Inter, a.r, b.r), a.o}; }
inline Sym r_inter_alpha0(Sym a, Sym b) { return {a.o->op(Op::Inter, a.r, b.r), a.o}; }
inline Sym not_nan(Sym a) { return {a.o->not_nan(a.r), a.o}; }
inline Sym is_nan(Sym a) { return {a.o->not_(a.o->not_nan(a.r)), a.o}; }
inline Sym is_finite(Sym a) { return {a.o->finite(a.r), a.o}; }
inline Sym trunc(Sym a) { return {a.o->op(Op::Int, a.r), a.o}; }
inline Sym floor(Sym a) { return {a.o->op(Op::Floor, a.r), a.o}; }
inline Sym r_union_hypot(Sym a, Sym b) { return {a.o->op(Op::UnionHypot, a.r, b.r), a.o}; }
inline Sym odd_integer(Sym n) {
  Ops& o = *n.o;
  return {o.exactly(o.abs(o.op(Op::Frac, o.div(n.r, o.c(2)))), o.c(0.5)), n.o};
}

// The expansion's side of a definition: the call's lowered arguments.
struct SymCtx {
  using V = Sym;
  using B = Sym;
  Ops& o;
  Args& a;
  int size(int i) const { return static_cast<int>(a[i].elements.size()); }
  Sym value(int i) { return {a[i].value, &o}; }
  const char* text(int i) const { return a[i].text.c_str(); }
  Sym elem(int i, int k) { return {a[i].elements[k], &o}; }
  void set(int i, int k, Sym v) { a[i].elements[k] = v.r; }
  Sym k(double v) { return {o.c(v), &o}; }
  // The checks, emitted in order once the whole definition has been expanded (emit_checks):
  // a later certain failure leaves the call native and then no check of it may stay behind.
  std::vector<std::pair<int, const char*>> checks;
  bool check(Sym ok, const char* message) {
    double v;
    if (o.em.is_const(ok.r, &v) && v == 0) o.failed = true;
    checks.push_back({ok.r, message});
    return !o.failed;
  }
  bool result_check(Sym ok) { return check(ok, lib::kLibraryNaN); }
  void emit_checks() {
    if (!o.failed)
      for (auto [ok, message] : checks) o.require(ok, message);
  }
  // A check of compile-time facts: a certain failure leaves the call native.
  bool check(bool ok, const char*) {
    if (!ok) o.failed = true;
    return ok;
  }
  template <class T, class E>
  Sym pick(Sym cond, T&& then, E&& otherwise) {
    const Sym t = then(), f = otherwise();
    return select(cond, t, f);
  }
  template <class B>
  void when(Sym cond, int arg, B&& body) {
    const std::vector<int> before = a[arg].elements;
    body();
    auto& after = a[arg].elements;
    for (size_t k = 0; k < after.size(); ++k)
      if (after[k] != before[k]) after[k] = o.select(cond.r, after[k], before[k]);
  }
  template <class Body>
  void unless(Sym cond, int arg, Body&& body) {
    const std::vector<int> before = a[arg].elements;
    body();
    auto& after = a[arg].elements;
    for (size_t k = 0; k < after.size(); ++k)
      if (after[k] != before[k]) after[k] = o.select(cond.r, before[k], after[k]);
  }
  template <class T, class E>
  void branch(Sym cond, int arg, T&& then, E&& otherwise) {
    auto& elements = a[arg].elements;
    const std::vector<int> before = elements;
    then();
    const std::vector<int> taken = elements;
    elements = before;
    otherwise();
    for (size_t k = 0; k < elements.size(); ++k)
      if (taken[k] != elements[k]) elements[k] = o.select(cond.r, taken[k], elements[k]);
  }
  template <class Cond, class T, class E>
  void first(int n, int arg, Cond&& cond, T&& then, E&& otherwise) {
    auto& elements = a[arg].elements;
    const std::vector<int> start = elements;
    otherwise();
    for (int j = n - 1; j >= 0; --j) {
      const std::vector<int> later = elements;
      elements = start;
      then(j);
      const Sym holds = cond(j);
      for (size_t k = 0; k < elements.size(); ++k)
        elements[k] = elements[k] != later[k] ? o.select(holds.r, elements[k], later[k]) : later[k];
    }
  }
  template <class Body>
  void span(Sym x, int n, int arg, Body&& body) {
    auto& elements = a[arg].elements;
    const std::vector<int> start = elements;
    for (int j = 0; j < n; ++j) {
      const std::vector<int> lower = elements;
      elements = start;
      body(j, x - k(j));  // span 0 keeps a +0, as the kernel's int: x - 0 is x
      if (j == 0) continue;
      const int take = o.ge(x.r, o.c(j));
      for (size_t e = 0; e < elements.size(); ++e)
        elements[e] = elements[e] != lower[e] ? o.select(take, elements[e], lower[e]) : lower[e];
    }
  }
  bool expandable(bool small) {
    if (!small) o.failed = true;
    return small;
  }
  Sym truth(bool b) { return k(b ? 1 : 0); }
  static Sym num(Sym b) { return b; }
  bool known(Sym v, double limit, double& n) {
    if (o.em.is_const(v.r, &n) && !(n > limit)) return true;
    o.failed = true;
    return false;
  }
};

// ---- the colour-space definitions (library/colour_spaces.h)

// The colour space the model is authored in (lower_call's transform).
inline lib::gen::ColourSpace colour_space(const SymCtx& c) { return lib::gen::colour_space_of(*c.o.colour); }

// A LUT step: a call of hfA_ColorLut1D, which reads the registered table (folded for a constant).
inline Sym lut_step(const ColorStep& s, int ch, Sym v) {
  Ops& o = *v.o;
  double value;
  if (o.em.is_const(v.r, &value)) return {o.c(color_lut_lookup(s.lut[ch], value, s.half_domain)), &o};
  static const int lut_fn = lib::find("hfA_ColorLut1D");
  const int id = lib::register_color_lut(s.lut[ch], s.half_domain);
  if (id < 0 || lut_fn < 0) return o.failed = true, v;
  const int key = o.em.add_string("lut#" + std::to_string(id));
  return {o.em.call(lut_fn, {v.r, key}, {}, o.guard, o.loc, true), &o};
}

// HLS mixing is not expanded (lib::gen::mix_colours leaves those calls native first).
inline lib::gen::Rgb<Sym> mix_hls(SymCtx& c, const lib::gen::Rgb<Sym>& p, const lib::gen::Rgb<Sym>&, Sym) {
  c.o.failed = true;
  return p;
}

// The expansion of definition F (a Lowering): F's value, with guarded<>'s NaN check.
template <Sym (*F)(SymCtx&)>
bool expand(Ops& o, Args& a, int& result) {
  SymCtx c{o, a, {}};
  result = F(c).r;
  c.emit_checks();
  if (!o.failed) o.result_not_nan(result);
  return true;
}

// The same for a texturing function (guarded<> of texture_table.cpp) whose 'w' array, if it
// has one, is argument W (-1: none): the value's check stays while the value is live, the
// elements' while one of them is (tex_done).
template <Sym (*F)(SymCtx&), int W>
bool expand_tex(Ops& o, Args& a, int& result) {
  SymCtx c{o, a, {}};
  const int value = F(c).r;
  c.emit_checks();
  if (o.failed) return true;
  return tex_done(o, value, W >= 0 ? &a[W].elements : nullptr, result);
}

// The same for a definition that checks its own NaN (the guard's check is in it).
template <Sym (*F)(SymCtx&)>
bool expand_checked(Ops& o, Args& a, int& result) {
  SymCtx c{o, a, {}};
  result = F(c).r;
  c.emit_checks();
  return true;
}

// The same for a space mapping (guarded_map): where F returns 1, the mapped point (the first
// three elements of the 'w' array) must not be NaN.
template <Sym (*F)(SymCtx&)>
bool expand_map(Ops& o, Args& a, int& result) {
  SymCtx c{o, a, {}};
  result = F(c).r;
  c.emit_checks();
  double v;
  if (o.failed || !o.em.is_const(result, &v) || v != 1.0) return true;
  const auto& x = a[0].elements;
  o.require(o.and_(o.and_(o.not_nan(x[0]), o.not_nan(x[1])), o.not_nan(x[2])),
            "space mapping: the mapped point is not a number for these arguments");
  return true;
}

}  // namespace hfx::lowering
