// The library functions written once over the value type (core/src/library/generic.h):
// the native kernel and the expansion into tape ops are two instantiations of one
// definition and must agree bit for bit, with the same errors, for arguments a model may
// pass: every real and array element a free input, taking edge values (zeros of both signs,
// tiny and huge magnitudes, infinities, NaN), arrays of the right size and of sizes that
// give the sentinel.
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "hfx/color_transform.h"
#include "hfx/compile.h"
#include "hfx/library.h"
#include "library/colour_spaces.h"
#include "library/frep_table.h"
#include "library/texture_table.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::test;

namespace {

// The functions written once over the value type: the GENERIC rows of the tables.
#define HFX_NAME(name, params, signature, summary, def) name,
#define HFX_SKIP(name, params, signature, summary, kernel, interval)
#define HFX_TEXTURE_NAME(name, params, signature, summary, def, interval, lanes) name,
#define HFX_TEXTURE_SKIP(name, params, signature, summary, kernel, interval, lanes, choices)
// The COLOUR rows expand only in a model's own colour space (tests/color_model_test.cpp).
#define HFX_COLOUR_SKIP(name, params, signature, summary, def, interval, choices)
const char* const kGeneric[] = {HFX_FREP_FUNCTIONS(HFX_NAME, HFX_NAME, HFX_NAME, HFX_SKIP)
                                    HFX_TEXTURE_FUNCTIONS(HFX_TEXTURE_NAME, HFX_COLOUR_SKIP, HFX_TEXTURE_SKIP)};
#undef HFX_NAME
#undef HFX_SKIP
#undef HFX_TEXTURE_NAME
#undef HFX_TEXTURE_SKIP
#undef HFX_COLOUR_SKIP

int calls_of(const Tape& t, int fn) {
  int n = 0;
  for (const Instr& in : t.code) n += in.op == Op::Call && in.a == fn;
  return n;
}

// Arguments the expansion needs as constants: hfSawtooth's term count (around its limits)
// and hfA_Union's mode (every mode, one rounded, out of range, huge).
struct Fixed {
  const char* fn;
  size_t param;
  std::vector<const char*> values;
};
const Fixed kFixed[] = {
    {"hfSawtooth", 1, {"1", "2", "3.7", "6", "65"}},
    {"hfA_Union", 5, {"0", "1", "2", "3", "4", "5", "6", "-1", "4.2", "2e7"}},
};

struct Model {
  std::string text;
  int x_dim = 0, s_dim = 0;
};

// The call of f with every real argument and array element an input x[k] (but `fixed`'s,
// which is `value`); array i has sizes[i] elements; the elements of 'w' arrays are copied to s[] after the call.
Model call_model(const lib::Function& f, const std::vector<int>& sizes, const Fixed* fixed, const char* value) {
  Model m;
  std::string decl, fill, args, out;
  int x = 0;
  const std::string params = f.params;
  for (size_t i = 0; i < params.size(); ++i) {
    if (i) args += ", ";
    if (params[i] == 'r') {
      if (fixed && i == fixed->param) args += value;
      else args += "x[" + std::to_string(++x) + "]";
      continue;
    }
    const std::string name = "p" + std::to_string(i);
    decl += (decl.empty() ? "array " : ", ") + name + "[" + std::to_string(sizes[i]) + "]";
    for (int k = 1; k <= sizes[i]; ++k) {
      fill += " " + name + "[" + std::to_string(k) + "] = x[" + std::to_string(++x) + "];";
      if (params[i] == 'w') out += " s[" + std::to_string(++m.s_dim) + "] = " + name + "[" + std::to_string(k) + "];";
    }
    args += name;
  }
  m.x_dim = x;
  m.text = "my_model(x[" + std::to_string(std::max(x, 1)) + "], a[1]" +
           (m.s_dim ? ", s[" + std::to_string(m.s_dim) + "]" : std::string()) + ")\n{\n " +
           (decl.empty() ? "" : decl + ";\n") + fill + "\n v = " + f.name + "(" + args + ");\n" + out +
           "\n my_model = v;\n}\n";
  return m;
}

// The sizes to try for the array parameters: the point argument 3 (and once 4), the others
// all of one size or with the last one shorter (per-item lists such as S[n] beside
// coordinate lists of 3n): sizes that fit and sizes that give the sentinel.
std::vector<std::vector<int>> size_sets(const lib::Function& f) {
  const std::string params = f.params;
  std::vector<std::vector<int>> sets;
  int last = -1;
  for (size_t i = 1; i < params.size(); ++i)
    if (params[i] != 'r') last = static_cast<int>(i);
  auto make = [&](int first, int others, int last_size) {
    std::vector<int> s(params.size(), 0);
    for (size_t i = 0; i < params.size(); ++i)
      if (params[i] != 'r') s[i] = i == 0 ? first : static_cast<int>(i) == last ? last_size : others;
    sets.push_back(s);
  };
  for (int n : {3, 6, 2, 4, 1, 9}) make(3, n, n);
  if (last > 0) make(3, 6, 2), make(3, 6, 1), make(3, 9, 2), make(3, 9, 3);
  if (params[0] != 'r') make(4, 3, 3), make(2, 3, 3);
  return sets;
}

double edge_value(std::mt19937& rng) {
  const double inf = std::numeric_limits<double>::infinity();
  static const double kEdges[] = {0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 3.0, 1e-7, -1e-7, 1e300, -1e300, inf, -inf, std::nan("")};
  std::uniform_int_distribution<int> pick(0, 3 * static_cast<int>(std::size(kEdges)) - 1);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  const int k = pick(rng);
  return k < static_cast<int>(std::size(kEdges)) ? kEdges[k] : u(rng);
}

TEST(GenericLibrary, NativeAndExpansionAgreeOnEdgeArguments) {
  std::mt19937 rng(2026);
  int compared = 0, errors = 0, functions = 0;
  for (const char* name : kGeneric) {
    const int fi = lib::find(name);
    ASSERT_GE(fi, 0) << name;
    const lib::Function& f = lib::functions()[fi];
    ++functions;
    const Fixed* fixed = nullptr;
    for (const Fixed& x : kFixed)
      if (std::string(x.fn) == f.name) fixed = &x;
    for (const auto& sizes : size_sets(f)) {
      for (const char* value : fixed ? fixed->values : std::vector<const char*>{nullptr}) {
        const Model m = call_model(f, sizes, fixed, value);
        CompileOptions on, off;
        off.lower = false;
        Compiled lowered = compile_text(m.text, on), native = compile_text(m.text, off);
        ASSERT_TRUE(lowered.tape && native.tape) << m.text << lowered.messages << native.messages;
        EXPECT_EQ(calls_of(*lowered.tape, fi), 0) << m.text << disassemble(*lowered.tape);
        ScalarEvaluator en(native.tape), el(lowered.tape);
        for (int p = 0; p < 300; ++p) {
          std::vector<double> x(std::max(m.x_dim, 1));
          for (double& v : x) v = edge_value(rng);
          double fn = 0, fl = 0;
          std::vector<double> sn(m.s_dim), sl(m.s_dim);
          RuntimeError rn, rl;
          const bool okn = en.eval(x.data(), nullptr, &fn, sn.data(), &rn);
          const bool okl = el.eval(x.data(), nullptr, &fl, sl.data(), &rl);
          ASSERT_EQ(okn, okl) << m.text << rn.message << " / " << rl.message;
          ++compared;
          if (!okn) {
            ++errors;
            EXPECT_EQ(rn.message, rl.message) << m.text;
            continue;
          }
          EXPECT_EQ(fn, fl) << m.text;
          EXPECT_EQ(std::signbit(fn), std::signbit(fl)) << m.text;
          for (int i = 0; i < m.s_dim; ++i) {
            EXPECT_EQ(sn[i], sl[i]) << m.text << " s[" << i + 1 << "]";
            EXPECT_EQ(std::signbit(sn[i]), std::signbit(sl[i])) << m.text << " s[" << i + 1 << "]";
          }
        }
      }
    }
  }
  EXPECT_GE(functions, 40);
  EXPECT_GT(errors, compared / 50);  // the error paths (NaN results, zero radii) were reached
  EXPECT_LT(errors, compared);
}

// A transform with a step of every kind but the LUT's (each negative style, a log with its
// linear segment and its inverse, clamping and free ranges), in from_xyz.
ColorTransform every_step_transform() {
  using K = ColorStep::Kind;
  using N = ColorStep::Negative;
  ColorTransform t;
  ColorStep m;
  m.kind = K::Matrix;
  const double mat[9] = {0.9, 0.1, 0, 0.05, 1, -0.05, 0, 0.2, 0.7};
  for (int i = 0; i < 9; ++i) m.m[i] = mat[i];
  m.offset[1] = 0.01;
  t.from_xyz.push_back(m);
  for (N n : {N::Clamp, N::Mirror, N::PassThru}) {
    ColorStep e;
    e.kind = K::Exponent, e.negative = n;
    e.gamma[0] = 1.1, e.gamma[1] = 0.9, e.gamma[2] = 1.05;
    t.from_xyz.push_back(e);
  }
  for (K k : {K::ExponentWithLinearInverse, K::ExponentWithLinear}) {
    ColorStep e;
    e.kind = k, e.negative = N::Mirror;
    for (int c = 0; c < 3; ++c) e.gamma[c] = 2.2, e.offset[c] = 0.099;
    t.from_xyz.push_back(e);
  }
  for (K k : {K::Log, K::AntiLog}) {
    ColorStep l;
    l.kind = k, l.base = 10, l.has_break = true;
    for (int c = 0; c < 3; ++c)
      l.log_side_slope[c] = 0.25, l.log_side_offset[c] = 0.6, l.lin_side_slope[c] = 5, l.lin_side_offset[c] = 0.05,
      l.lin_side_break[c] = 0.01, l.linear_slope[c] = 3, l.linear_offset[c] = 0.4;
    t.from_xyz.push_back(l);
  }
  for (bool clamp : {true, false}) {
    ColorStep r;
    r.kind = K::Range, r.has_lo = r.has_hi = clamp;
    for (int c = 0; c < 3; ++c) r.scale[c] = 1.25, r.offset[c] = -0.1, r.lo[c] = 0, r.hi[c] = 1;
    t.from_xyz.push_back(r);
  }
  t.to_xyz = t.from_xyz;  // the expansion reads both; this test the way back
  return t;
}

// The COLOUR rows' expansion in a model's colour space is the generic definition over that
// space: the tape's values equal the definition's native instantiation over the same
// ColourSpace bit for bit (LabToRGB and OkLabToRGB, which take no cube root, the one word
// whose two sides differ), through every kind of transform step.
TEST(GenericLibrary, ColourExpansionsAreTheirDefinitionsOverTheTransform) {
  auto t = std::make_shared<ColorTransform>(every_step_transform());
  CompileOptions options;
  options.color = t;
  const Compiled c = compile_text(R"(my_model(x[3], a[1], s[6]) {
  array v[3], p[3], q[3];
  v[1] = x[1]; v[2] = x[2]; v[3] = x[3];
  p = [0, 0, 0]; q = [0, 0, 0];
  u = hfA_LabToRGB(v, p);
  u = hfA_OkLabToRGB(v, q);
  s[1] = p[1]; s[2] = p[2]; s[3] = p[3]; s[4] = q[1]; s[5] = q[2]; s[6] = q[3];
  my_model = u;
})", options);
  ASSERT_TRUE(c.tape) << c.messages;
  const int lab = lib::find("hfA_LabToRGB"), ok = lib::find("hfA_OkLabToRGB");
  EXPECT_EQ(calls_of(*c.tape, lab) + calls_of(*c.tape, ok), 0) << disassemble(*c.tape);
  const lib::gen::ColourSpace space = lib::gen::colour_space_of(*t);
  ScalarEvaluator ev(c.tape);
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> l(-5, 105), ab(-60, 60), okl(-0.1, 1.1), okab(-0.3, 0.3);
  int compared = 0;
  for (int i = 0; i < 2000; ++i) {
    const bool oklab = i % 2;
    const double x[3] = {oklab ? okl(rng) : l(rng), oklab ? okab(rng) : ab(rng), oklab ? okab(rng) : ab(rng)};
    double f = 0, s[6];
    RuntimeError err;
    if (!ev.eval(x, nullptr, &f, s, &err)) continue;  // a NaN colour: the texturing guard's error
    const lib::gen::Rgb<double> in = {x[0], x[1], x[2]};
    const lib::gen::Rgb<double> want_lab = lib::gen::from_lab(space, in), want_ok = lib::gen::from_oklab(space, in);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(s[k], want_lab[k]) << "LabToRGB " << x[0] << " " << x[1] << " " << x[2] << " [" << k << "]";
      EXPECT_EQ(std::signbit(s[k]), std::signbit(want_lab[k]));
      EXPECT_EQ(s[3 + k], want_ok[k]) << "OkLabToRGB " << x[0] << " " << x[1] << " " << x[2] << " [" << k << "]";
      EXPECT_EQ(std::signbit(s[3 + k]), std::signbit(want_ok[k]));
    }
    ++compared;
  }
  EXPECT_GT(compared, 500);
}

}  // namespace
