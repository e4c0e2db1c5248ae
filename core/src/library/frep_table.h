// Internal: the FRep library table, one row per function: HyperFun name, parameter kinds
// (one char each: 'r' real, 'a' array, 'w' array it modifies, 's' string), signature for
// messages, one-line summary, and the definition:
//   GENERIC(..., def)      written once over the value type (frep_primitives.h,
//                          frep_transforms.h): the native kernel is gen::def<NativeCtx>, the
//                          compiler's expansion gen::def<SymCtx> (compile/lower.cpp)
//   GENERIC_MAP(..., def)  the same for a space mapping, which modifies its first argument
//                          and returns 1
//   GENERIC_CHECKED(..., def)  the same for a definition that checks its own NaN result
//                          (hfBlock), so that the expansion adds no check of its own
//   NATIVE(..., kernel, interval)  a native kernel of kernels.h only, and its interval form
//                          (interval_frep.cpp; nullptr: the expansion gives the intervals)
// library_table.cpp makes the first rows of lib::functions() from it and compile/lower.cpp
// the expansions, in the same order; the batched evaluator runs these kernels lane by lane
// (the expansions are what it evaluates, as ops). Names, argument order and semantics follow the original interpreter's
// registration table (int_global.c).
#pragma once

// clang-format off
#define HFX_FREP_FUNCTIONS(GENERIC, GENERIC_MAP, GENERIC_CHECKED, NATIVE) \
  /* --- primitives */ \
  GENERIC("hfSphere", "aar", "hfSphere(x[3], center[3], R)", "sphere: R^2 - |x - center|^2", sphere) \
  GENERIC("hfEllipsoid", "aarrr", "hfEllipsoid(x[3], center[3], a, b, c)", "ellipsoid with semi-axes a, b, c", ellipsoid) \
  GENERIC("hfCylinderX", "aar", "hfCylinderX(x[3], center[3], R)", "infinite cylinder along X", cylinder<0>) \
  GENERIC("hfCylinderY", "aar", "hfCylinderY(x[3], center[3], R)", "infinite cylinder along Y", cylinder<1>) \
  GENERIC("hfCylinderZ", "aar", "hfCylinderZ(x[3], center[3], R)", "infinite cylinder along Z", cylinder<2>) \
  GENERIC("hfEllCylX", "aarr", "hfEllCylX(x[3], center[3], a, b)", "infinite elliptic cylinder along X (semi-axes a in y, b in z)", ell_cyl<0>) \
  GENERIC("hfEllCylY", "aarr", "hfEllCylY(x[3], center[3], a, b)", "infinite elliptic cylinder along Y (semi-axes a in x, b in z)", ell_cyl<1>) \
  GENERIC("hfEllCylZ", "aarr", "hfEllCylZ(x[3], center[3], a, b)", "infinite elliptic cylinder along Z (semi-axes a in x, b in y)", ell_cyl<2>) \
  GENERIC("hfTorusX", "aarr", "hfTorusX(x[3], center[3], R, r0)", "torus about the X axis, radii R (revolution) and r0 (disk)", torus<0>) \
  GENERIC("hfTorusY", "aarr", "hfTorusY(x[3], center[3], R, r0)", "torus about the Y axis, radii R (revolution) and r0 (disk)", torus<1>) \
  GENERIC("hfTorusZ", "aarr", "hfTorusZ(x[3], center[3], R, r0)", "torus about the Z axis, radii R (revolution) and r0 (disk)", torus<2>) \
  GENERIC_CHECKED("hfBlock", "aarrr", "hfBlock(x[3], vertex[3], dx, dy, dz)", "box with minimum corner vertex and edge lengths dx, dy, dz", block) \
  GENERIC("hfConeX", "aar", "hfConeX(x[3], center[3], R)", "infinite double cone along X with slope R", cone<0>) \
  GENERIC("hfConeY", "aar", "hfConeY(x[3], center[3], R)", "infinite double cone along Y with slope R", cone<1>) \
  GENERIC("hfConeZ", "aar", "hfConeZ(x[3], center[3], R)", "infinite double cone along Z with slope R", cone<2>) \
  GENERIC("hfEllConeX", "aarr", "hfEllConeX(x[3], center[3], a, b)", "infinite elliptic double cone along X", ell_cone<0>) \
  GENERIC("hfEllConeY", "aarr", "hfEllConeY(x[3], center[3], a, b)", "infinite elliptic double cone along Y", ell_cone<1>) \
  GENERIC("hfEllConeZ", "aarr", "hfEllConeZ(x[3], center[3], a, b)", "infinite elliptic double cone along Z", ell_cone<2>) \
  GENERIC("hfSuperell", "aarrrrr", "hfSuperell(x[3], center[3], a, b, c, s1, s2)", "superellipsoid, exponents s1 (z) and s2 (xy)", superell) \
  GENERIC("hfBlobby", "aaaaaar", "hfBlobby(x[3], x0[n], y0[n], z0[n], a[n], b[n], T)", "blobby object: sum b exp(-a r^2) - T", blobby) \
  GENERIC("hfMetaball", "aaaaaar", "hfMetaball(x[3], x0[n], y0[n], z0[n], b[n], d[n], T)", "metaballs (Nishimura): piecewise quadratic field - T", metaball) \
  GENERIC("hfSoft", "aaaaar", "hfSoft(x[3], x0[n], y0[n], z0[n], d[n], T)", "soft objects (Wyvill): degree-6 field - T", soft) \
  GENERIC("hfConvPoint", "aaar", "hfConvPoint(x[3], vect[3n], S[n], T)", "Cauchy convolution surface of points", conv_point) \
  GENERIC("hfConvLine", "aaaar", "hfConvLine(x[3], begin[3n], end[3n], S[n], T)", "Cauchy convolution surface of segments", conv_line) \
  GENERIC("hfConvLineR", "aaar", "hfConvLineR(x[3], begin[3n], end[3n], R)", "convolution segments with threshold set for radius R", conv_line_r) \
  NATIVE("hfConvArc", "aaaaaaar", "hfConvArc(x[3], center[3n], radius[n], theta[n], axis[3n], angle[n], S[n], T)", "Cauchy convolution surface of circular arcs (angles in degrees)", conv_arc, frep_forms::conv_arc) \
  GENERIC("hfConvCurve", "aaar", "hfConvCurve(x[3], vect[3(n+1)], S[n], T)", "Cauchy convolution surface of a polyline", conv_curve) \
  NATIVE("hfConvTriangle", "aaar", "hfConvTriangle(x[3], vect[9n], S[n], T)", "Cauchy convolution surface of triangles", conv_triangle, frep_forms::conv_triangle) \
  NATIVE("hfConvMesh", "aaaar", "hfConvMesh(x[3], vect[3v], tri[3n], S[n], T)", "Cauchy convolution surface of an indexed triangle mesh (1-based)", conv_mesh, frep_forms::conv_mesh) \
  GENERIC("hfNoiseG", "arrr", "hfNoiseG(x[3], amp, freq, phase)", "Gardner's sine-series solid noise", noise_g) \
  NATIVE("hfBezierVolume", "arrraa", "hfBezierVolume(x[3], l, m, n, bbox[6], w[l*m*n])", "Bezier volume clipped by its bounding box", bezier_volume, frep_forms::bezier_volume) \
  /* --- distance primitives */ \
  GENERIC("hfDConeX", "aar", "hfDConeX(x[3], center[3], R)", "signed distance to a double cone along X", d_cone<0>) \
  GENERIC("hfDConeY", "aar", "hfDConeY(x[3], center[3], R)", "signed distance to a double cone along Y", d_cone<1>) \
  GENERIC("hfDConeZ", "aar", "hfDConeZ(x[3], center[3], R)", "signed distance to a double cone along Z", d_cone<2>) \
  GENERIC("hfDCylinder", "aaar", "hfDCylinder(x[3], center[3], u[3], R)", "signed distance to an infinite cylinder of axis center + t u", d_cylinder) \
  NATIVE("hfDEllipsoid", "aarrr", "hfDEllipsoid(x[3], center[3], a, b, c)", "signed distance to an ellipsoid (Newton iteration)", d_ellipsoid, frep_forms::d_ellipsoid) \
  GENERIC("hfDTorusX", "aarr", "hfDTorusX(x[3], center[3], R, r0)", "signed distance to a torus about X", d_torus<0>) \
  GENERIC("hfDTorusY", "aarr", "hfDTorusY(x[3], center[3], R, r0)", "signed distance to a torus about Y", d_torus<1>) \
  GENERIC("hfDTorusZ", "aarr", "hfDTorusZ(x[3], center[3], R, r0)", "signed distance to a torus about Z", d_torus<2>) \
  GENERIC("hfSawtooth", "rrrr", "hfSawtooth(t, n, a, f)", "sawtooth wave from n-1 Fourier terms", sawtooth) \
  /* --- space mappings (modify the first argument, return 1) */ \
  GENERIC_MAP("hfShift3D", "wrrr", "hfShift3D(xt[3], dx, dy, dz)", "translation by (dx, dy, dz)", shift3d) \
  GENERIC_MAP("hfScale3D", "wrrr", "hfScale3D(xt[3], sx, sy, sz)", "scaling about the origin", scale3d) \
  GENERIC_MAP("hfRotate3DX", "wr", "hfRotate3DX(xt[3], theta)", "rotation about X by theta radians", rotate3d<0>) \
  GENERIC_MAP("hfRotate3DY", "wr", "hfRotate3DY(xt[3], theta)", "rotation about Y by theta radians", rotate3d<1>) \
  GENERIC_MAP("hfRotate3DZ", "wr", "hfRotate3DZ(xt[3], theta)", "rotation about Z by theta radians", rotate3d<2>) \
  GENERIC_MAP("hfTwistX", "wrrrr", "hfTwistX(xt[3], x1, x2, theta1, theta2)", "twist about X, angle linear from theta1 at x1 to theta2 at x2", twist<0>) \
  GENERIC_MAP("hfTwistY", "wrrrr", "hfTwistY(xt[3], y1, y2, theta1, theta2)", "twist about Y, angle linear from theta1 at y1 to theta2 at y2", twist<1>) \
  GENERIC_MAP("hfTwistZ", "wrrrr", "hfTwistZ(xt[3], z1, z2, theta1, theta2)", "twist about Z, angle linear from theta1 at z1 to theta2 at z2", twist<2>) \
  GENERIC_MAP("hfStretch3D", "warrr", "hfStretch3D(xt[3], x0[3], sx, sy, sz)", "scaling about the point x0", stretch3d) \
  GENERIC_MAP("hfTaperX", "wrrrr", "hfTaperX(xt[3], x1, x2, s1, s2)", "taper along X: y, z scaled from s1 at x1 to s2 at x2", taper<0>) \
  GENERIC_MAP("hfTaperY", "wrrrr", "hfTaperY(xt[3], y1, y2, s1, s2)", "taper along Y: x, z scaled from s1 at y1 to s2 at y2", taper<1>) \
  GENERIC_MAP("hfTaperZ", "wrrrr", "hfTaperZ(xt[3], z1, z2, s1, s2)", "taper along Z: x, y scaled from s1 at z1 to s2 at z2", taper<2>) \
  GENERIC_MAP("hfSpaceMapCubic", "waaa", "hfSpaceMapCubic(xt[3], source[3n], target[3n], ratio[3n])", "space mapping moving source to target, cubic falloff", space_map<true>) \
  GENERIC_MAP("hfSpaceMapExp", "waaa", "hfSpaceMapExp(xt[3], source[3n], target[3n], ratio[3n])", "space mapping moving source to target, Gaussian falloff", space_map<false>) \
  /* --- blends and SARDF operations */ \
  GENERIC("hfBlendUni", "rrrrr", "hfBlendUni(f1, f2, a0, a1, a2)", "blending union: R-union + a0/(1 + (f1/a1)^2 + (f2/a2)^2)", blend<false>) \
  GENERIC("hfBlendInt", "rrrrr", "hfBlendInt(f1, f2, a0, a1, a2)", "blending intersection: R-intersection + a0/(1 + (f1/a1)^2 + (f2/a2)^2)", blend<true>) \
  NATIVE("hfDUni", "rrrr", "hfDUni(f1, f2, r, alpha)", "SARDF union (blend radius r, angle alpha)", d_uni, frep_forms::d_uni) \
  NATIVE("hfDInt", "rrrr", "hfDInt(f1, f2, r, alpha)", "SARDF intersection (blend radius r, angle alpha)", d_int, frep_forms::d_int) \
  NATIVE("hfDSub", "rrrr", "hfDSub(f1, f2, r, alpha)", "SARDF subtraction: hfDInt(f1, -f2, r, alpha)", d_sub, frep_forms::d_sub) \
  NATIVE("hfDBlendUni", "rrr", "hfDBlendUni(f1, f2, r)", "SARDF rounded union of radius r", d_blend_uni, frep_forms::d_blend_uni) \
  NATIVE("hfDBlendInt", "rrr", "hfDBlendInt(f1, f2, r)", "SARDF rounded intersection of radius r", d_blend_int, frep_forms::d_blend_int)
// clang-format on
