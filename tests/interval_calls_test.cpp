// The interval forms of the library functions that stay native Calls: for random boxes
// (tiny to large, degenerate, around each function's singular points) every point value and
// attribute lies in the interval and every point error is announced by may_fail; every
// function has a form and a case here unless it is on a documented list; corpus models
// with Calls now get culled tiles, and the sampler still equals brute force on them.
#include <algorithm>
#include <filesystem>
#include <random>
#include <set>
#include <string>

#include "hfx/interval.h"
#include "hfx/library.h"
#include "hfx/sampler.h"
#include "library/color_lut.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::test;

namespace {

// Expanded into tape ops by core/src/compile/lower.cpp: their interval forms are those of
// the ops (docs/architecture.md, "Interval forms of library calls"). Those that keep a form
// of their own (for tapes compiled with CompileOptions::lower = false) are tested unlowered.
const std::set<std::string> kExpanded = {
    "hfSphere", "hfEllipsoid", "hfCylinderX", "hfCylinderY", "hfCylinderZ", "hfEllCylX", "hfEllCylY", "hfEllCylZ",
    "hfTorusX", "hfTorusY", "hfTorusZ", "hfBlock", "hfConeX", "hfConeY", "hfConeZ", "hfEllConeX", "hfEllConeY",
    "hfEllConeZ", "hfSuperell", "hfBlobby", "hfMetaball", "hfSoft", "hfConvPoint", "hfConvLine", "hfConvLineR",
    "hfConvCurve", "hfNoiseG", "hfSawtooth", "hfDConeX", "hfDConeY", "hfDConeZ", "hfDCylinder", "hfDTorusX",
    "hfDTorusY", "hfDTorusZ", "hfShift3D", "hfScale3D", "hfRotate3DX", "hfRotate3DY", "hfRotate3DZ", "hfTwistX",
    "hfTwistY", "hfTwistZ", "hfStretch3D", "hfTaperX", "hfTaperY", "hfTaperZ", "hfSpaceMapCubic", "hfSpaceMapExp",
    "hfBlendUni", "hfBlendInt", "hfA_Step", "hfA_Pulse", "hfA_Floor", "hfA_SmoothStep", "hfA_Modulo",
    "hfA_SetColor", "hfA_Lerp", "hfA_Cerp", "hfA_Clamp", "hfA_Wave", "hfA_Gradient", "hfA_NoiseG",
    "hfA_CheckerBoard", "hfA_Wall"};
// hfA_LookUpTable, hfA_SmoothLookUpTable and hfA_Spline are expanded up to a size
// (library/texture_tables.h); their cases below use larger tables, which stay native calls.
// hfA_Union is expanded for a constant mode: its case has a mode per point.
// Native, without an interval form (all of the reals, may fail): none today.
const std::set<std::string> kNoIntervalForm = {};

struct Case {
  const char* fn;
  std::string body;  // the model's statements; x[1..dim] are the box coordinates
  int dim = 3;
  double lo = -4, hi = 4;
  std::vector<std::vector<double>> singular;  // box centres that deserve attention
};

std::string model(const Case& c) {
  return "my_model(x[" + std::to_string(c.dim) + "], a[1], s[4]) {\n" + c.body + "\n}";
}

// ", v0, v0 + step, ..." (n values): the tail of a table too large to be expanded.
std::string more_values(int n, double v0, double step) {
  std::string r;
  for (int i = 0; i < n; ++i) r += ", " + std::to_string(v0 + step * i);
  return r;
}

// hfA_ColorLut1D's table (what the compiler registers for a LUT step of a colour space): a
// wavy, non-monotone one, so that a range's ends do not bound it.
std::string lut_key() {
  std::vector<double> table(40);
  for (size_t i = 0; i < table.size(); ++i) table[i] = std::sin(0.7 * static_cast<double>(i)) + 0.02 * i;
  return "lut#" + std::to_string(lib::register_color_lut(table));
}

// clang-format off
const std::vector<Case> kCases = {
  {"hfDEllipsoid", "array c[3]; c = [0.5, 0, -0.5]; my_model = hfDEllipsoid(x, c, 3, 1.5, 1);", 3, -6, 6,
   {{0.5, 0, -0.5}, {3.5, 0, -0.5}, {0.5, 1.5, -0.5}}},
  {"hfDUni", "my_model = hfDUni(x[1], x[2], 0.5, 0);", 2, -3, 3, {{0, 0}, {-0.5, -0.5}, {1, 1}}},
  {"hfDInt", "my_model = hfDInt(x[1], x[2], 0.5, 0.3);", 2, -3, 3, {{0, 0}, {0.5, 0.5}, {-1, -1}}},
  {"hfDSub", "my_model = hfDSub(x[1], x[2], 0.4, 0);", 2, -3, 3, {{0, 0}, {0.5, -0.5}}},
  {"hfDBlendUni", "my_model = hfDBlendUni(x[1], x[2], 0.7);", 2, -3, 3, {{0, 0}, {0.7, 0}}},
  {"hfDBlendInt", "my_model = hfDBlendInt(x[1], x[2], 0.7);", 2, -3, 3, {{0, 0}, {0, 0.7}}},
  {"hfBezierVolume",
   "array b[6], w[8]; b = [-2, -2, -2, 2, 2, 2]; w = [1, -1, 0.5, 2, -3, 1, 0, 1];"
   " my_model = hfBezierVolume(x, 2, 2, 2, b, w);", 3, -3, 3, {{-2, -2, -2}, {2, 2, 2}, {0, 0, 0}}},
  {"hfConvArc",
   "array c[3], r[1], th[1], ax[3], an[1], k[1]; c = [0, 0, 0]; r = [2]; th = [270]; ax = [0, 0, 1]; an = [0]; k = [1];"
   " my_model = hfConvArc(x, c, r, th, ax, an, k, 0.2);", 3, -5, 5, {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.01, 1, 0}}},
  {"hfConvTriangle",
   "array v[9], k[1]; v = [0, 0, 0, 2, 0, 0, 0, 1.5, 0.5]; k = [1.5];"
   " my_model = hfConvTriangle(x, v, k, 0.3);", 3, -4, 4, {{0, 0, 0}, {2, 0, 0}, {0.5, 0.3, 0.1}}},
  {"hfConvMesh",
   "array v[12], t[6], k[2]; v = [0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 2]; t = [1, 2, 3, 1, 2, 4]; k = [1, 2];"
   " my_model = hfConvMesh(x, v, t, k, 0.3);", 3, -4, 4, {{0, 0, 0}, {1, 1, 0}}},
  {"hfA_Union",
   "array o[3], c1[3], c2[3], ctr[3]; o = [0.1, 0.2, 0.3]; c1 = [1, 0, 0]; c2 = [0, 0, 1]; ctr = [0, 0, 0];"
   " f = hfA_Union(x[1], x[2], o, c1, c2, floor(x[1] * 0.01) + 3); s[1] = o[1]; s[2] = o[2]; s[3] = o[3]; my_model = f;", 2, -3, 3,
   {{0, 0}, {0, 1}, {-1, 0}}},
  {"hfA_Spline",
   "array o[2], k[72]; o = [0, 0]; k = [0, 1, 1, 0, 3, -2, 0.5, 0.5, -1, 4, 2, 2" + more_values(60, 0.5, -0.1) + "];"
   " e = hfA_Spline(o, k, x[1], -2, 2); s[1] = o[1]; s[2] = o[2]; my_model = e + o[1];", 1, -3, 3,
   {{-2}, {2}, {0}, {-2 + 4.0 / 33}}},
  {"hfA_LookUpTable",
   "array o[3], cm[9], en[66]; o = [0, 0, 0]; cm = [1, 0, 0, 0, 1, 0, 0, 0, 1]; en = [-1, 0, 1" +
   more_values(63, 10, 1) + "]; e = hfA_LookUpTable(x[1], o, cm, en); s[1] = o[1]; s[2] = o[2]; s[3] = o[3];"
   " my_model = o[1] - o[2];", 1, -3, 3, {{-1}, {0}, {1}}},
  {"hfA_SmoothLookUpTable",
   "array o[3], cm[9], en[66]; o = [0, 0, 0]; cm = [1, 0, 0, 0, 1, 0, 0, 0, 1]; en = [-1, 0, 1" +
   more_values(63, 10, 1) + "]; e = hfA_SmoothLookUpTable(x[1], o, cm, en); s[1] = o[1]; s[2] = o[2]; s[3] = o[3];"
   " my_model = o[1] - o[3];", 1, -3, 3, {{-1}, {0}, {1}}},
  {"hfA_SetAttributes",
   "array o[3], v[3]; o = [0, 0, 0]; v = [0, 2, 3]; v[1] = x[1];"
   " e = hfA_SetAttributes(x[2], o, v); s[1] = o[1]; s[2] = o[2]; my_model = o[1] + e;", 2, -3, 3, {{0, 0}}},
  {"hfA_Gradient", "my_model = hfA_Gradient(x[1], 0.2, 0.9, x[2], 1);", 2, -3, 3, {{1, 1}, {0, 1}}},
  {"hfA_Wave", "my_model = hfA_Wave(x[1], x[2], 0.5, 3);", 2, -3, 3, {{0, 0.5}}},
  {"hfA_NoiseG", "my_model = hfA_NoiseG(x, 0.7, 1.4) - 0.5;", 3, -5, 5, {{0, 0, 0}}},
  {"hfA_NoiseP", "my_model = hfA_NoiseP(x) - 0.5;", 3, -5, 5, {{0, 0, 0}, {1, 1, 1}}},
  {"hfA_Turbulence", "my_model = hfA_Turbulence(x, 8) - 0.3;", 3, -5, 5, {{0, 0, 0}}},
  {"hfA_CheckerBoard",
   "array o[3], b[3], g[3], c1[3], c2[3]; o = [0, 0, 0]; b = [1, 1, 1]; g = [0.5, 0.5, 0.5]; c1 = [1, 0, 0]; c2 = [0, 0, 1];"
   " e = hfA_CheckerBoard(x, b, g, o, c1, c2); s[1] = o[1]; s[3] = o[3]; my_model = e - o[1];", 3, -4, 4,
   {{0, 0, 0}, {1, 1, 1}}},
  {"hfA_Wall",
   "array o[3], b[4], g[3], c1[3], c2[3]; o = [0, 0, 0]; b = [2, 1, 1, 0.5]; g = [0.2, 0.2, 0.2]; c1 = [1, 0, 0]; c2 = [0, 0, 1];"
   " e = hfA_Wall(x, b, g, o, c1, c2); s[1] = o[1]; s[3] = o[3]; my_model = e - 0.5;", 3, -4, 4, {{0, 0, 0}}},
  {"hfA_Circles",
   "array o[3], cm[9], th[3]; o = [0, 0, 0]; cm = [1, 0, 0, 0, 1, 0, 0, 0, 1]; th = [0, 0.3, 0.6];"
   " e = hfA_Circles(x, o, cm, th); s[1] = o[1]; s[2] = o[2]; my_model = e + o[1] - 1.5;", 3, -3, 3, {{0, 0, 0}}},
  {"hfA_Crackles",
   "array o[3], cm[9], th[3]; o = [0, 0, 0]; cm = [1, 0, 0, 0, 1, 0, 0, 0, 1]; th = [0, 0.3, 0.6];"
   " e = hfA_Crackles(x, o, 1.5, cm, th); s[1] = o[1]; s[2] = o[2]; my_model = e + o[2] - 1.5;", 3, -3, 3, {{0, 0, 0}}},
  {"hfA_RGBToHSV",
   "array c[3], o[3]; c = [0, 0, 0.5]; c[1] = x[1]; c[2] = x[2]; o = [0, 0, 0]; e = hfA_RGBToHSV(c, o);"
   " s[1] = o[1]; s[2] = o[2]; s[3] = o[3]; my_model = o[3] - 0.5 + e;", 2, -0.5, 1.5, {{0.5, 0.5}, {0, 0}}},
  {"hfA_HSVToRGB",
   "array c[3], o[3]; c = [0, 0, 0.8]; c[1] = x[1] * 100; c[2] = x[2]; o = [0, 0, 0]; e = hfA_HSVToRGB(c, o);"
   " s[1] = o[1]; s[2] = o[2]; s[3] = o[3]; my_model = o[1] - 0.5 + e;", 2, -1, 4, {{0, 0}, {1.2, 0.5}}},
  {"hfA_RGBToHLS",
   "array c[3], o[3]; c = [0, 0, 0.25]; c[1] = x[1]; c[2] = x[2]; o = [0, 0, 0]; e = hfA_RGBToHLS(c, o);"
   " s[1] = o[1]; s[2] = o[2]; s[3] = o[3]; my_model = o[2] - 0.5 + e;", 2, -0.5, 1.5, {{0.5, 0.5}, {0.25, 0.25}}},
  {"hfA_HLSToRGB",
   "array c[3], o[3]; c = [0, 0, 0.6]; c[1] = x[1] * 100; c[2] = x[2]; o = [0, 0, 0]; e = hfA_HLSToRGB(c, o);"
   " s[1] = o[1]; s[2] = o[2]; s[3] = o[3]; my_model = o[1] - 0.5 + e;", 2, -1, 4, {{0, 0.5}, {1.2, 0.5}}},
  {"hfA_RGBToLab",
   "array c[3], o[3]; c = [0, 0, 0.5]; c[1] = x[1]; c[2] = x[2]; o = [0, 0, 0]; e = hfA_RGBToLab(c, o);"
   " s[1] = o[1]; s[2] = o[2]; my_model = e - 0.5;", 2, -0.5, 1.5, {{0, 0}}},
  {"hfA_LabToRGB",
   "array c[3], o[3]; c = [0, 0, 5]; c[1] = x[1] * 50; c[2] = x[2] * 20; o = [0, 0, 0]; e = hfA_LabToRGB(c, o);"
   " s[1] = o[1]; s[2] = o[2]; my_model = e - 0.5;", 2, -1, 3, {{0, 0}}},
  {"hfA_RGBToOkLab",
   "array c[3], o[3]; c = [0, 0, 0.5]; c[1] = x[1]; c[2] = x[2]; o = [0, 0, 0]; e = hfA_RGBToOkLab(c, o);"
   " s[1] = o[1]; s[2] = o[2]; my_model = e - 0.5;", 2, -0.5, 1.5, {{0, 0}}},
  {"hfA_OkLabToRGB",
   "array c[3], o[3]; c = [0, 0, 0.05]; c[1] = x[1]; c[2] = x[2] * 0.1; o = [0, 0, 0]; e = hfA_OkLabToRGB(c, o);"
   " s[1] = o[1]; s[2] = o[2]; my_model = e - 0.5;", 2, -0.5, 1.5, {{0, 0}}},
  {"hfA_Mix",
   "array o[4], c1[4], c2[4]; o = [0, 0, 0, 0]; c1 = [1, 0, 0, 1]; c2 = [0, 0.5, 1, 0];"
   " e = hfA_Mix(o, c1, c2, x[1], \"RGB\"); s[1] = o[1]; s[2] = o[2]; s[4] = o[4]; my_model = e - o[3];", 1, -1, 2,
   {{0}, {1}}},
  {"hfA_BlendUnion",
   "array o[3], c1[3], c2[3]; o = [0, 0, 0]; c1 = [1, 0, 0]; c2 = [0, 0, 1];"
   " e = hfA_BlendUnion(x[1], x[2], o, c1, c2, 0.5, 1, 2, \"Lab\"); s[1] = o[1]; s[2] = o[2]; my_model = e;", 2, -3, 3,
   {{0, 0}}},
  {"hfA_Clamp", "my_model = hfA_Clamp(x[1], -1, x[2]);", 2, -3, 3, {{-1, -1}, {0, 0}}},
  {"hfA_ColorLut1D", "s[1] = hfA_ColorLut1D(x[2], \"" + lut_key() + "\"); my_model = hfA_ColorLut1D(x[1], \"" +
   lut_key() + "\");", 2, -0.5, 1.5, {{0, 0}, {1, 1}, {0.5, 0.5}}},
};
// clang-format on

bool has_native_call(const Tape& t, const char* fn) {
  const int index = lib::find(fn);
  for (const Instr& in : t.code)
    if (in.op == Op::Call && in.a == index) return true;
  return false;
}

// Random boxes of sizes 1e-6 .. 4, some flat in some coordinates, a quarter of them centred
// on (or next to) a singular point; points at corners and inside.
void check_case(const Case& c, unsigned seed, int boxes = 300, int points = 24) {
  CompileOptions options;
  options.lower = !kExpanded.count(c.fn);
  Compiled comp = compile_text(model(c), options);
  ASSERT_TRUE(comp.tape) << c.fn << ":\n" << comp.messages;
  ASSERT_TRUE(has_native_call(*comp.tape, c.fn)) << c.fn << " is no longer a native call in its test model";
  const Tape& tape = *comp.tape;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  IntervalEvaluator ie(comp.tape);
  ScalarEvaluator ev(comp.tape);
  int bounded = 0;
  for (int b = 0; b < boxes; ++b) {
    std::vector<Interval> box(tape.x_dim);
    const double size = std::pow(10.0, -6 + 6.6 * unit(rng));
    const std::vector<double>* at = (!c.singular.empty() && rng() % 4 == 0) ? &c.singular[rng() % c.singular.size()] : nullptr;
    for (int k = 0; k < tape.x_dim; ++k) {
      double centre = at ? (*at)[k] + (rng() % 2 ? 0.0 : size * (unit(rng) - 0.5)) : c.lo + (c.hi - c.lo) * unit(rng);
      double w = rng() % 5 == 0 ? 0.0 : size * (0.2 + unit(rng));
      box[k] = {centre - w * unit(rng), centre + w * unit(rng)};
    }
    bool may_fail = false;
    const Interval F = ie.eval(box.data(), nullptr, &may_fail);
    bounded += std::isfinite(F.lo) && std::isfinite(F.hi) && !may_fail;
    std::vector<Interval> S(tape.s_dim);
    for (int k = 0; k < tape.s_dim; ++k) S[k] = ie.attribute(k);
    for (int p = 0; p < points; ++p) {
      std::vector<double> x(tape.x_dim);
      for (int k = 0; k < tape.x_dim; ++k) {
        const int pick = rng() % 4;
        x[k] = pick == 0 ? box[k].lo : pick == 1 ? box[k].hi : box[k].lo + (box[k].hi - box[k].lo) * unit(rng);
      }
      double f;
      std::vector<double> s(tape.s_dim);
      RuntimeError err;
      if (!ev.eval(x.data(), nullptr, &f, s.data(), &err)) {
        ASSERT_TRUE(may_fail) << c.fn << ": a point failed (" << err.message << ") but the interval said it cannot";
        continue;
      }
      ASSERT_TRUE(F.contains(f)) << c.fn << ": " << f << " not in [" << F.lo << ", " << F.hi << "] at x1 = " << x[0]
                                 << " (box " << box[0].lo << ".." << box[0].hi << ")";
      for (int k = 0; k < tape.s_dim; ++k)
        ASSERT_TRUE(S[k].contains(s[k])) << c.fn << ": s[" << k + 1 << "] = " << s[k] << " not in [" << S[k].lo
                                         << ", " << S[k].hi << "]";
    }
  }
  // The form is not the fallback: most boxes get a finite range without a possible error.
  EXPECT_GT(bounded, boxes / 3) << c.fn << ": the interval form rarely bounds anything";
}

}  // namespace

TEST(IntervalCalls, EveryNativeFunctionHasAFormAndATestCase) {
  std::set<std::string> cased;
  for (const Case& c : kCases) cased.insert(c.fn);
  for (const lib::Function& f : lib::functions()) {
    const std::string name = f.name;
    if (kExpanded.count(name) && !f.interval) {
      EXPECT_FALSE(cased.count(name)) << name << " is expanded into ops without a form of its own: its case tests nothing";
      continue;
    }
    if (kNoIntervalForm.count(name)) {
      EXPECT_EQ(f.interval, nullptr) << name << " has an interval form: take it off kNoIntervalForm";
      continue;
    }
    EXPECT_NE(f.interval, nullptr) << name << " stays a native call but has no interval form (or add it to "
                                   << "kNoIntervalForm and the list in docs/architecture.md)";
    EXPECT_TRUE(cased.count(name)) << name << " has an interval form but no case in kCases";
  }
}

TEST(IntervalCalls, PointValuesLieInTheIntervals) {
  unsigned seed = 1;
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.fn);
    check_case(c, seed++);
  }
}

// The corpus models whose tapes hold Calls (or did, before their expansion): tiles are
// culled now, and the slice equals brute force.
TEST(IntervalCalls, CorpusModelsWithCallsAreCulled) {
  const std::string dir = std::string(HFX_SHARED_DIR) + "/corpus/models/written_here/";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "../shared/corpus is absent";
  struct Model {
    const char* file;
    double a;
    bool expanded = false;  // its calls are expanded into ops now
  };
  const Model models[] = {{"attr_hsv_noise.hf", 0},        {"attr_union_wave.hf", 0, true}, {"attr_toolbox.hf", 2, true},
                          {"attr_toolbox.hf", 3, true}, {"attr_toolbox.hf", 4, true},    {"attr_toolbox.hf", 5, true},
                          {"attr_toolbox.hf", 7, true}, {"attr_toolbox.hf", 9, true}};
  for (const Model& m : models) {
    SCOPED_TRACE(std::string(m.file) + " a=" + std::to_string(m.a));
    std::vector<Diagnostic> diags;
    auto program = Program::parse_file(dir + m.file, diags);
    ASSERT_TRUE(program);
    CompileOptions o;
    o.a = {m.a};
    auto tape = compile(*program, program->default_object(), o, diags);
    ASSERT_TRUE(tape);
    bool calls = false;
    for (const Instr& in : tape->code) calls |= in.op == Op::Call;
    if (m.expanded) {
      EXPECT_FALSE(calls) << "the expansion went back to a native call";
    } else {
      ASSERT_TRUE(calls) << "no native call left in this model: pick another";
    }
    SliceRequest r;
    r.width = 160;
    r.height = 120;
    r.u0 = -8, r.u1 = 8, r.v0 = -6, r.v1 = 6;
    r.threads = 2;
    const Slice s = sample_slice(tape, r);
    EXPECT_GT(s.stats.culled, 0);
    ScalarEvaluator ev(tape);
    long inside = 0;
    for (int j = 0; j < r.height; ++j)
      for (int i = 0; i < r.width; ++i) {
        double x[3] = {-8 + (i + 0.5) * 16.0 / r.width, 6 - (j + 0.5) * 12.0 / r.height, 0}, f;
        const bool ok = ev.eval(x, nullptr, &f, nullptr, nullptr);
        const size_t q = size_t(j) * r.width + i;
        ASSERT_EQ(!ok, s.error[q] != 0) << "pixel " << i << "," << j;
        if (!ok) continue;
        inside += f > 0;
        ASSERT_EQ(f > 0, s.f[q] > 0) << "pixel " << i << "," << j << " f=" << f;
      }
    EXPECT_EQ(inside, s.stats.inside);
  }
}
