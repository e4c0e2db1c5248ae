// hfA_RGBToLab, LabToRGB, RGBToOkLab, OkLabToRGB and hfA_Mix / hfA_BlendUnion in "Lab" or
// "OkLab" for a model authored in a colour space other than the language's sRGB: the model
// RGB -> CIE XYZ (D65) chain of its ColorTransform (from the OCIO config, hfx_color) becomes
// tape ops, exactly (matrices, exponents, ExponentWithLinear, logs, ranges), and a 1-D LUT
// step a call of hfA_ColorLut1D per channel. Then the CIE / Oklab formulas of
// texture_colorspace.cpp over that XYZ. HLS and RGB blends stay on the model's numbers.
#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <string>
#include <strings.h>

#include "library/color_lut.h"
#include "library/frep_blends.h"
#include "lower_colorspace.h"
#include "lower_generic.h"

namespace hfx::lowering {
namespace {

using K = ColorStep::Kind;
using N = ColorStep::Negative;
using Rgb = std::array<int, 3>;

struct Colour {
  Ops& o;
  const ColorTransform& t;
  int lut_fn;

  // Sum of the terms, skipping zero coefficients (one term at least).
  int dot(const double* row, const Rgb& v, double offset) {
    int r = -1;
    for (int j = 0; j < 3; ++j) {
      if (row[j] == 0) continue;
      const int term = row[j] == 1 ? v[j] : o.mul(o.c(row[j]), v[j]);
      r = r < 0 ? term : o.add(r, term);
    }
    if (r < 0) r = o.c(0);
    return offset == 0 ? r : o.add(r, o.c(offset));
  }
  Rgb matrix(const double* m, const Rgb& v, const double* offset) {
    static constexpr double kZero[3] = {0, 0, 0};
    if (!offset) offset = kZero;
    return {dot(m, v, offset[0]), dot(m + 3, v, offset[1]), dot(m + 6, v, offset[2])};
  }
  Rgb matrix(const double (*m)[3], const Rgb& v) { return matrix(&m[0][0], v, nullptr); }

  // sign(v) * f(|v|)
  template <class F>
  int mirrored(int v, F f) {
    const int p = f(o.abs(v));
    return o.select(o.lt(v, o.c(0)), o.neg(p), p);
  }

  int exponent(const ColorStep& s, int c, int v) {
    const int g = o.c(s.gamma[c]);
    if (s.negative == N::Mirror) return mirrored(v, [&](int a) { return o.pow(a, g); });
    if (s.negative == N::PassThru) return o.select(o.lt(v, o.c(0)), v, o.pow(o.abs(v), g));
    return o.pow(o.select(o.gt(v, o.c(0)), v, o.c(0)), g);
  }

  int ewl(const ColorStep& s, int c, int v, bool inverse) {
    const double g = s.gamma[c], a = s.offset[c];
    const double brk = a / (g - 1), lin_brk = std::pow((brk + a) / (1 + a), g), slope = brk / lin_brk;
    auto curve = [&](int x) {
      if (!inverse)
        return o.select(o.lt(x, o.c(brk)), o.div(x, o.c(slope)),
                        o.pow(o.div(o.add(x, o.c(a)), o.c(1 + a)), o.c(g)));
      return o.select(o.lt(x, o.c(lin_brk)), o.mul(x, o.c(slope)),
                      o.sub(o.mul(o.c(1 + a), o.pow(x, o.c(1 / g))), o.c(a)));
    };
    return s.negative == N::Mirror ? mirrored(v, curve) : curve(v);
  }

  int log_value(const ColorStep& s, int c, int v) {
    const int x = o.add(o.mul(o.c(s.lin_side_slope[c]), v), o.c(s.lin_side_offset[c]));
    const int safe = o.select(o.gt(x, o.c(FLT_MIN)), x, o.c(FLT_MIN));
    const int l = o.div(o.op(Op::Log, safe), o.c(std::log(s.base)));
    const int r = o.add(o.mul(o.c(s.log_side_slope[c]), l), o.c(s.log_side_offset[c]));
    if (!s.has_break) return r;
    const int line = o.add(o.mul(o.c(s.linear_slope[c]), v), o.c(s.linear_offset[c]));
    return o.select(o.le(v, o.c(s.lin_side_break[c])), line, r);
  }

  int anti_log(const ColorStep& s, int c, int v) {
    const int x = o.div(o.sub(v, o.c(s.log_side_offset[c])), o.c(s.log_side_slope[c]));
    const int r = o.div(o.sub(o.pow(o.c(s.base), x), o.c(s.lin_side_offset[c])), o.c(s.lin_side_slope[c]));
    if (!s.has_break) return r;
    double brk[3] = {s.lin_side_break[c], s.lin_side_break[c], s.lin_side_break[c]};
    ColorStep fwd = s;
    fwd.kind = K::Log;
    apply_color_steps({fwd}, brk);
    const int line = o.div(o.sub(v, o.c(s.linear_offset[c])), o.c(s.linear_slope[c]));
    return o.select(o.le(v, o.c(brk[c])), line, r);
  }

  int range(const ColorStep& s, int c, int v) {
    int r = o.add(o.mul(v, o.c(s.scale[c])), o.c(s.offset[c]));
    if (s.has_lo) r = o.select(o.gt(r, o.c(s.lo[c])), r, o.c(s.lo[c]));
    if (s.has_hi) r = o.select(o.lt(r, o.c(s.hi[c])), r, o.c(s.hi[c]));
    return r;
  }

  int lut(const ColorStep& s, int c, int v) {
    double value;
    if (o.em.is_const(v, &value)) return o.c(color_lut_lookup(s.lut[c], value, s.half_domain));  // folded
    const int id = lib::register_color_lut(s.lut[c], s.half_domain);
    if (id < 0 || lut_fn < 0) return o.failed = true, v;
    const int key = o.em.add_string("lut#" + std::to_string(id));
    return o.em.call(lut_fn, {v, key}, {}, o.guard, o.loc, true);
  }

  Rgb steps(const std::vector<ColorStep>& list, Rgb v) {
    for (const ColorStep& s : list) {
      if (s.kind == K::Matrix) {
        v = matrix(s.m, v, s.offset);
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        switch (s.kind) {
          case K::Matrix: break;
          case K::Exponent: v[c] = exponent(s, c, v[c]); break;
          case K::ExponentWithLinear: v[c] = ewl(s, c, v[c], false); break;
          case K::ExponentWithLinearInverse: v[c] = ewl(s, c, v[c], true); break;
          case K::Log: v[c] = log_value(s, c, v[c]); break;
          case K::AntiLog: v[c] = anti_log(s, c, v[c]); break;
          case K::Range: v[c] = range(s, c, v[c]); break;
          case K::Lut1D: v[c] = lut(s, c, v[c]); break;
        }
      }
    }
    return v;
  }

  // ---- CIELab (D65 white of the config, L in 0..100) and Oklab over XYZ.
  static constexpr double kEpsilon = 216.0 / 24389.0, kKappa = 24389.0 / 27.0;
  int lab_f(int t) {
    return o.select(o.gt(t, o.c(kEpsilon)), o.pow(t, o.c(1.0 / 3)),
                    o.div(o.add(o.mul(o.c(kKappa), t), o.c(16)), o.c(116)));
  }
  int lab_f_inv(int f) {
    const int f3 = o.mul(o.mul(f, f), f);
    return o.select(o.gt(f3, o.c(kEpsilon)), f3, o.div(o.sub(o.mul(o.c(116), f), o.c(16)), o.c(kKappa)));
  }
  Rgb to_lab(const Rgb& rgb) {
    const Rgb xyz = steps(t.to_xyz, rgb);
    const int fx = lab_f(o.div(xyz[0], o.c(t.white[0]))), fy = lab_f(o.div(xyz[1], o.c(t.white[1])));
    const int fz = lab_f(o.div(xyz[2], o.c(t.white[2])));
    return {o.sub(o.mul(o.c(116), fy), o.c(16)), o.mul(o.c(500), o.sub(fx, fy)), o.mul(o.c(200), o.sub(fy, fz))};
  }
  Rgb from_lab(const Rgb& lab) {
    const int fy = o.div(o.add(lab[0], o.c(16)), o.c(116));
    const int fx = o.add(fy, o.div(lab[1], o.c(500))), fz = o.sub(fy, o.div(lab[2], o.c(200)));
    const Rgb xyz = {o.mul(o.c(t.white[0]), lab_f_inv(fx)), o.mul(o.c(t.white[1]), lab_f_inv(fy)),
                     o.mul(o.c(t.white[2]), lab_f_inv(fz))};
    return steps(t.from_xyz, xyz);
  }

  // Oklab's M1 takes linear sRGB: over XYZ it is M1 * (sRGB's XYZ -> RGB).
  static void product(const double (*a)[3], const double (*b)[3], double (*r)[3]) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  }
  Rgb to_oklab(const Rgb& rgb) {
    const lib::tex::OklabConstants& k = lib::tex::oklab_constants();
    double m[3][3];
    product(k.m1, lib::tex::srgb_constants().from_xyz, m);
    Rgb lms = matrix(m, steps(t.to_xyz, rgb));
    for (int& v : lms) v = mirrored(v, [&](int a) { return o.pow(a, o.c(1.0 / 3)); });
    return matrix(k.m2, lms);
  }
  Rgb from_oklab(const Rgb& lab) {
    const lib::tex::OklabConstants& k = lib::tex::oklab_constants();
    double m[3][3];
    product(lib::tex::srgb_constants().to_xyz, k.m1_inv, m);
    Rgb lms = matrix(k.m2_inv, lab);
    for (int& v : lms) v = o.mul(o.mul(v, v), v);
    return steps(t.from_xyz, matrix(m, lms));
  }

  Rgb to_space(bool ok, const Rgb& v) { return ok ? to_oklab(v) : to_lab(v); }
  Rgb from_space(bool ok, const Rgb& v) { return ok ? from_oklab(v) : from_lab(v); }

  // tex::mix_colors for Lab / OkLab: the first three elements through the space, the rest linear.
  bool mix(std::vector<int>& out, const std::vector<int>& c1, const std::vector<int>& c2, int w, bool ok) {
    const size_t n = std::min({out.size(), c1.size(), c2.size()});
    if (n < 3) return false;  // the native call raises the error
    const Rgb p = to_space(ok, {c1[0], c1[1], c1[2]}), q = to_space(ok, {c2[0], c2[1], c2[2]});
    const int w1 = o.sub(o.c(1), w);
    Rgb m;
    for (int i = 0; i < 3; ++i) m[i] = o.add(o.mul(w1, p[i]), o.mul(w, q[i]));
    const Rgb r = from_space(ok, m);
    for (int i = 0; i < 3; ++i) out[i] = r[i];
    for (size_t i = 3; i < n; ++i) out[i] = o.add(o.mul(w1, c1[i]), o.mul(w, c2[i]));
    return true;
  }
};

// "Lab" -> false, "OkLab" -> true; anything else (RGB, HLS) stays native.
bool perceptual(const std::string& text, bool& ok) {
  if (strcasecmp(text.c_str(), "Lab") == 0) return ok = false, true;
  if (strcasecmp(text.c_str(), "OkLab") == 0) return ok = true, true;
  return false;
}

int is_inf(Ops& o, int v) { return o.gt(o.abs(v), o.c(DBL_MAX)); }

// tex::blend_union_weight
int blend_union_weight(Ops& o, int f1, int f2) {
  const int zero = o.c(0), half = o.c(0.5), one = o.c(1);
  const int p1 = o.select(o.gt(f1, zero), f1, zero), p2 = o.select(o.gt(f2, zero), f2, zero);
  const int sp = o.add(p1, p2), sf = o.add(f1, f2);
  const int inside = o.select(is_inf(o, p2), o.select(is_inf(o, p1), half, one), o.div(p2, sp));
  const int outside = o.select(is_inf(o, f1), o.select(is_inf(o, f2), half, one), o.div(f1, sf));
  return o.select(o.gt(sp, zero), inside, o.select(o.lt(sf, zero), outside, half));
}

}  // namespace

bool is_color_space_function(std::string_view name, const std::vector<std::string>& texts) {
  if (name == "hfA_RGBToLab" || name == "hfA_LabToRGB" || name == "hfA_RGBToOkLab" || name == "hfA_OkLabToRGB")
    return true;
  bool ok;
  if (name == "hfA_Mix" || name == "hfA_BlendUnion") return !texts.empty() && perceptual(texts.back(), ok);
  return false;
}

bool lower_color_call(Emitter& em, std::string_view name, std::vector<LoweredArg>& args, const ColorTransform& t,
                      int guard, int loc, int& result) {
  Ops o{em, guard, loc};
  Colour col{o, t, lib::find("hfA_ColorLut1D")};
  std::vector<LoweredArg> a = args;  // untouched if the expansion gives up
  bool done = false;
  if (name == "hfA_RGBToLab" || name == "hfA_LabToRGB" || name == "hfA_RGBToOkLab" || name == "hfA_OkLabToRGB") {
    auto& in = a[0].elements;
    auto& out = a[1].elements;
    if (in.size() < 3 || out.size() < 3) return false;  // the sentinel, natively
    const bool ok = name.find("OkLab") != std::string_view::npos;
    const Rgb v = {in[0], in[1], in[2]};
    const Rgb r = name.substr(0, 6) == "hfA_RG" ? col.to_space(ok, v) : col.from_space(ok, v);
    for (int i = 0; i < 3; ++i) out[i] = r[i];
    done = tex_done(o, o.c(1), &out, result);
  } else if (name == "hfA_Mix") {
    bool ok;
    if (!perceptual(a[4].text, ok)) return false;
    const int t_arg = a[3].value, zero = o.c(0), one = o.c(1);
    const int w = o.select(o.gt(t_arg, zero), o.select(o.lt(t_arg, one), t_arg, one), zero);  // NaN gives 0
    done = col.mix(a[0].elements, a[1].elements, a[2].elements, w, ok) && tex_done(o, w, &a[0].elements, result);
  } else if (name == "hfA_BlendUnion") {
    bool ok;
    if (!perceptual(a[8].text, ok)) return false;
    const int f1 = a[0].value, f2 = a[1].value, a0 = a[5].value, a1 = a[6].value, a2 = a[7].value;
    o.require(o.not_(o.or_(o.exactly(a1, o.c(0)), o.exactly(a2, o.c(0)))), "hfA_BlendUnion: a1 or a2 is zero");
    auto sym = [&](int r) { return Sym{r, &o}; };
    const int v = lib::gen::blend_value<false>(sym(f1), sym(f2), sym(a0), sym(a1), sym(a2)).r;
    done = col.mix(a[2].elements, a[3].elements, a[4].elements, blend_union_weight(o, f1, f2), ok) &&
           tex_done(o, v, &a[2].elements, result);
  }
  if (!done || o.failed) return false;
  args = std::move(a);
  return true;
}

}  // namespace hfx::lowering
