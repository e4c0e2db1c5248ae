// The FRep library table: HyperFun names, parameter kinds, messages and kernels.
// Names, argument order and semantics follow the original interpreter's registration
// table (int_global.c). The hfA_* texturing entries live in texture_table.cpp and are
// appended after the FRep entries.
#include <cmath>
#include <vector>

#include "hfx/library.h"
#include "interval_forms.h"
#include "kernels.h"
#include "lanes.h"
#include "texture.h"

namespace hfx::lib {
namespace {

// Every kernel runs behind this guard: whatever the inputs, a NaN never leaves the library
// (the original would return it and poison the model value).
template <Kernel K>
double guarded(Arg* args, Status& status) {
  const double v = K(args, status);
  if (status.error) return 0;
  if (std::isnan(v)) {
    status.error = kLibraryNaN;
    return 0;
  }
  return v;
}

// Space mappings: the same, and the mapped point must not have become NaN either
// (e.g. a rotation by an infinite angle), since the model would read it next.
template <Kernel K>
double guarded_map(Arg* args, Status& status) {
  const double v = guarded<K>(args, status);
  if (status.error || v != 1.0) return v;
  for (int i = 0; i < 3; ++i)
    if (std::isnan(args[0].data[i])) {
      status.error = "space mapping: the mapped point is not a number for these arguments";
      return 0;
    }
  return v;
}

using namespace kern;

// clang-format off
const Function kFunctions[] = {
  // --- primitives
  {"hfSphere", "aar", "hfSphere(x[3], center[3], R)", "sphere: R^2 - |x - center|^2", &guarded<sphere>},
  {"hfEllipsoid", "aarrr", "hfEllipsoid(x[3], center[3], a, b, c)", "ellipsoid with semi-axes a, b, c", &guarded<ellipsoid>},
  {"hfCylinderX", "aar", "hfCylinderX(x[3], center[3], R)", "infinite cylinder along X", &guarded<cylinder_x>},
  {"hfCylinderY", "aar", "hfCylinderY(x[3], center[3], R)", "infinite cylinder along Y", &guarded<cylinder_y>},
  {"hfCylinderZ", "aar", "hfCylinderZ(x[3], center[3], R)", "infinite cylinder along Z", &guarded<cylinder_z>},
  {"hfEllCylX", "aarr", "hfEllCylX(x[3], center[3], a, b)", "infinite elliptic cylinder along X (semi-axes a in y, b in z)", &guarded<ell_cyl_x>},
  {"hfEllCylY", "aarr", "hfEllCylY(x[3], center[3], a, b)", "infinite elliptic cylinder along Y (semi-axes a in x, b in z)", &guarded<ell_cyl_y>},
  {"hfEllCylZ", "aarr", "hfEllCylZ(x[3], center[3], a, b)", "infinite elliptic cylinder along Z (semi-axes a in x, b in y)", &guarded<ell_cyl_z>},
  {"hfTorusX", "aarr", "hfTorusX(x[3], center[3], R, r0)", "torus about the X axis, radii R (revolution) and r0 (disk)", &guarded<torus_x>},
  {"hfTorusY", "aarr", "hfTorusY(x[3], center[3], R, r0)", "torus about the Y axis, radii R (revolution) and r0 (disk)", &guarded<torus_y>},
  {"hfTorusZ", "aarr", "hfTorusZ(x[3], center[3], R, r0)", "torus about the Z axis, radii R (revolution) and r0 (disk)", &guarded<torus_z>},
  {"hfBlock", "aarrr", "hfBlock(x[3], vertex[3], dx, dy, dz)", "box with minimum corner vertex and edge lengths dx, dy, dz", &guarded<block>},
  {"hfConeX", "aar", "hfConeX(x[3], center[3], R)", "infinite double cone along X with slope R", &guarded<cone_x>},
  {"hfConeY", "aar", "hfConeY(x[3], center[3], R)", "infinite double cone along Y with slope R", &guarded<cone_y>},
  {"hfConeZ", "aar", "hfConeZ(x[3], center[3], R)", "infinite double cone along Z with slope R", &guarded<cone_z>},
  {"hfEllConeX", "aarr", "hfEllConeX(x[3], center[3], a, b)", "infinite elliptic double cone along X", &guarded<ell_cone_x>},
  {"hfEllConeY", "aarr", "hfEllConeY(x[3], center[3], a, b)", "infinite elliptic double cone along Y", &guarded<ell_cone_y>},
  {"hfEllConeZ", "aarr", "hfEllConeZ(x[3], center[3], a, b)", "infinite elliptic double cone along Z", &guarded<ell_cone_z>},
  {"hfSuperell", "aarrrrr", "hfSuperell(x[3], center[3], a, b, c, s1, s2)", "superellipsoid, exponents s1 (z) and s2 (xy)", &guarded<superell>},
  {"hfBlobby", "aaaaaar", "hfBlobby(x[3], x0[n], y0[n], z0[n], a[n], b[n], T)", "blobby object: sum b exp(-a r^2) - T", &guarded<blobby>},
  {"hfMetaball", "aaaaaar", "hfMetaball(x[3], x0[n], y0[n], z0[n], b[n], d[n], T)", "metaballs (Nishimura): piecewise quadratic field - T", &guarded<metaball>},
  {"hfSoft", "aaaaar", "hfSoft(x[3], x0[n], y0[n], z0[n], d[n], T)", "soft objects (Wyvill): degree-6 field - T", &guarded<soft>},
  {"hfConvPoint", "aaar", "hfConvPoint(x[3], vect[3n], S[n], T)", "Cauchy convolution surface of points", &guarded<conv_point>},
  {"hfConvLine", "aaaar", "hfConvLine(x[3], begin[3n], end[3n], S[n], T)", "Cauchy convolution surface of segments", &guarded<conv_line>},
  {"hfConvLineR", "aaar", "hfConvLineR(x[3], begin[3n], end[3n], R)", "convolution segments with threshold set for radius R", &guarded<conv_line_r>},
  {"hfConvArc", "aaaaaaar", "hfConvArc(x[3], center[3n], radius[n], theta[n], axis[3n], angle[n], S[n], T)", "Cauchy convolution surface of circular arcs (angles in degrees)", &guarded<conv_arc>},
  {"hfConvCurve", "aaar", "hfConvCurve(x[3], vect[3(n+1)], S[n], T)", "Cauchy convolution surface of a polyline", &guarded<conv_curve>},
  {"hfConvTriangle", "aaar", "hfConvTriangle(x[3], vect[9n], S[n], T)", "Cauchy convolution surface of triangles", &guarded<conv_triangle>},
  {"hfConvMesh", "aaaar", "hfConvMesh(x[3], vect[3v], tri[3n], S[n], T)", "Cauchy convolution surface of an indexed triangle mesh (1-based)", &guarded<conv_mesh>},
  {"hfNoiseG", "arrr", "hfNoiseG(x[3], amp, freq, phase)", "Gardner's sine-series solid noise", &guarded<noise_g>},
  {"hfBezierVolume", "arrraa", "hfBezierVolume(x[3], l, m, n, bbox[6], w[l*m*n])", "Bezier volume clipped by its bounding box", &guarded<bezier_volume>},
  // --- distance primitives
  {"hfDConeX", "aar", "hfDConeX(x[3], center[3], R)", "signed distance to a double cone along X", &guarded<d_cone_x>},
  {"hfDConeY", "aar", "hfDConeY(x[3], center[3], R)", "signed distance to a double cone along Y", &guarded<d_cone_y>},
  {"hfDConeZ", "aar", "hfDConeZ(x[3], center[3], R)", "signed distance to a double cone along Z", &guarded<d_cone_z>},
  {"hfDCylinder", "aaar", "hfDCylinder(x[3], center[3], u[3], R)", "signed distance to an infinite cylinder of axis center + t u", &guarded<d_cylinder>},
  {"hfDEllipsoid", "aarrr", "hfDEllipsoid(x[3], center[3], a, b, c)", "signed distance to an ellipsoid (Newton iteration)", &guarded<d_ellipsoid>},
  {"hfDTorusX", "aarr", "hfDTorusX(x[3], center[3], R, r0)", "signed distance to a torus about X", &guarded<d_torus_x>},
  {"hfDTorusY", "aarr", "hfDTorusY(x[3], center[3], R, r0)", "signed distance to a torus about Y", &guarded<d_torus_y>},
  {"hfDTorusZ", "aarr", "hfDTorusZ(x[3], center[3], R, r0)", "signed distance to a torus about Z", &guarded<d_torus_z>},
  {"hfSawtooth", "rrrr", "hfSawtooth(t, n, a, f)", "sawtooth wave from n-1 Fourier terms", &guarded<sawtooth>},
  // --- space mappings (modify the first argument, return 1)
  {"hfShift3D", "wrrr", "hfShift3D(xt[3], dx, dy, dz)", "translation by (dx, dy, dz)", &guarded_map<shift3d>},
  {"hfScale3D", "wrrr", "hfScale3D(xt[3], sx, sy, sz)", "scaling about the origin", &guarded_map<scale3d>},
  {"hfRotate3DX", "wr", "hfRotate3DX(xt[3], theta)", "rotation about X by theta radians", &guarded_map<rotate3d_x>},
  {"hfRotate3DY", "wr", "hfRotate3DY(xt[3], theta)", "rotation about Y by theta radians", &guarded_map<rotate3d_y>},
  {"hfRotate3DZ", "wr", "hfRotate3DZ(xt[3], theta)", "rotation about Z by theta radians", &guarded_map<rotate3d_z>},
  {"hfTwistX", "wrrrr", "hfTwistX(xt[3], x1, x2, theta1, theta2)", "twist about X, angle linear from theta1 at x1 to theta2 at x2", &guarded_map<twist_x>},
  {"hfTwistY", "wrrrr", "hfTwistY(xt[3], y1, y2, theta1, theta2)", "twist about Y, angle linear from theta1 at y1 to theta2 at y2", &guarded_map<twist_y>},
  {"hfTwistZ", "wrrrr", "hfTwistZ(xt[3], z1, z2, theta1, theta2)", "twist about Z, angle linear from theta1 at z1 to theta2 at z2", &guarded_map<twist_z>},
  {"hfStretch3D", "warrr", "hfStretch3D(xt[3], x0[3], sx, sy, sz)", "scaling about the point x0", &guarded_map<stretch3d>},
  {"hfTaperX", "wrrrr", "hfTaperX(xt[3], x1, x2, s1, s2)", "taper along X: y, z scaled from s1 at x1 to s2 at x2", &guarded_map<taper_x>},
  {"hfTaperY", "wrrrr", "hfTaperY(xt[3], y1, y2, s1, s2)", "taper along Y: x, z scaled from s1 at y1 to s2 at y2", &guarded_map<taper_y>},
  {"hfTaperZ", "wrrrr", "hfTaperZ(xt[3], z1, z2, s1, s2)", "taper along Z: x, y scaled from s1 at z1 to s2 at z2", &guarded_map<taper_z>},
  {"hfSpaceMapCubic", "waaa", "hfSpaceMapCubic(xt[3], source[3n], target[3n], ratio[3n])", "space mapping moving source to target, cubic falloff", &guarded_map<space_map_cubic>},
  {"hfSpaceMapExp", "waaa", "hfSpaceMapExp(xt[3], source[3n], target[3n], ratio[3n])", "space mapping moving source to target, Gaussian falloff", &guarded_map<space_map_exp>},
  // --- blends and SARDF operations
  {"hfBlendUni", "rrrrr", "hfBlendUni(f1, f2, a0, a1, a2)", "blending union: R-union + a0/(1 + (f1/a1)^2 + (f2/a2)^2)", &guarded<blend_uni>},
  {"hfBlendInt", "rrrrr", "hfBlendInt(f1, f2, a0, a1, a2)", "blending intersection: R-intersection + a0/(1 + (f1/a1)^2 + (f2/a2)^2)", &guarded<blend_int>},
  {"hfDUni", "rrrr", "hfDUni(f1, f2, r, alpha)", "SARDF union (blend radius r, angle alpha)", &guarded<d_uni>},
  {"hfDInt", "rrrr", "hfDInt(f1, f2, r, alpha)", "SARDF intersection (blend radius r, angle alpha)", &guarded<d_int>},
  {"hfDSub", "rrrr", "hfDSub(f1, f2, r, alpha)", "SARDF subtraction: hfDInt(f1, -f2, r, alpha)", &guarded<d_sub>},
  {"hfDBlendUni", "rrr", "hfDBlendUni(f1, f2, r)", "SARDF rounded union of radius r", &guarded<d_blend_uni>},
  {"hfDBlendInt", "rrr", "hfDBlendInt(f1, f2, r)", "SARDF rounded intersection of radius r", &guarded<d_blend_int>},
};
// clang-format on

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

}  // namespace

std::span<const Function> functions() {
  static const std::vector<Function> all = [] {
    std::vector<Function> v(std::begin(kFunctions), std::end(kFunctions));
    const auto tex = texture_functions();
    v.insert(v.end(), tex.begin(), tex.end());
    for (const auto forms : {frep_interval_forms(), texture_interval_forms()})
      for (const IntervalForm& form : forms)
        for (Function& f : v)
          if (form.name == f.name) f.interval = form.kernel;
    for (const LanesForm& form : lanes_forms())
      for (Function& f : v)
        if (form.name == f.name) f.lanes = form.kernel;
    return v;
  }();
  return all;
}

int find(std::string_view name) {
  const auto all = functions();
  for (size_t i = 0; i < all.size(); ++i) {
    const std::string_view n = all[i].name;
    if (n.size() != name.size()) continue;
    bool same = true;
    for (size_t k = 0; k < n.size() && same; ++k) same = lower(n[k]) == lower(name[k]);
    if (same) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace hfx::lib
