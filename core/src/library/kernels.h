// Internal: the kernels behind the FRep library table (library_table.cpp).
// Each takes the HyperFun arguments in call order (args[0] = first argument).
#pragma once
#include <cmath>

#include "hfx/library.h"

namespace hfx::lib::kern {

inline constexpr double kAlpha = 0.0;  // R-function parameter ALPHA of the original

// Array helpers: every index is checked against the size before it is read.
inline bool is_point(const Arg& a) { return a.data != nullptr && a.size == 3; }
inline bool has(const Arg& a, long n) { return n <= 0 || (a.data != nullptr && a.size >= n); }

// ---- the primitives written once over the value type are in frep_primitives.h

// ---- convolution surfaces, Cauchy kernel (frep_convolution.cpp)
double conv_arc(Arg* a, Status& s);
double conv_triangle(Arg* a, Status& s);
double conv_mesh(Arg* a, Status& s);

// ---- the space mappings are written once over the value type in frep_transforms.h

// ---- blends and SARDF set operations (frep_blends.cpp)
double d_uni(Arg* a, Status& s);
double d_int(Arg* a, Status& s);
double d_sub(Arg* a, Status& s);
double d_blend_uni(Arg* a, Status& s);
double d_blend_int(Arg* a, Status& s);

// ---- distance primitives (frep_distance.cpp)
double d_ellipsoid(Arg* a, Status& s);

// ---- Bezier volume (frep_bezier.cpp)
double bezier_volume(Arg* a, Status& s);

// Real roots of c4 x^4 + c3 x^3 + c2 x^2 + c1 x + c0 (Ferrari, resolvent cubic), in the
// order the SARDF code of the original relies on; returns the count (at most 4).
int quartic_roots(double c4, double c3, double c2, double c1, double c0, double out[5]);

}  // namespace hfx::lib::kern
