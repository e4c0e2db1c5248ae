// Convolution surfaces with the Cauchy kernel 1/(1 + S^2 r^2)^2 (McCormack & Sherstyuk),
// integrated analytically over arcs, triangles and meshes; result = field - T. The points
// and segments are written once over the value type in frep_convolution.h.
#include <cmath>

#include "kernels.h"

namespace hfx::lib::kern {
namespace {

double sq(double v) { return v * v; }

struct V3 {
  double x, y, z;
};
V3 at(const double* p) { return {p[0], p[1], p[2]}; }
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double len(V3 a) { return std::sqrt(dot(a, a)); }

// Field of one triangle: the longest edge becomes a1-a2, b is the foot of the height from
// a3; the integral splits into three arctangent terms. False on a degenerate triangle.
bool triangle_field(V3 x, V3 a1, V3 a2, V3 a3, double S, double& out) {
  {
    const double l0 = len(sub(a2, a1)), l1 = len(sub(a3, a2)), l2 = len(sub(a1, a3));
    if (l1 >= l2 && l1 > l0) {
      const V3 t = a1;
      a1 = a2, a2 = a3, a3 = t;
    } else if (l2 >= l1 && l2 > l0) {
      const V3 t = a1;
      a1 = a3, a3 = a2, a2 = t;
    }
  }
  const V3 a21 = sub(a2, a1), a13 = sub(a1, a3);
  const double base2 = dot(a21, a21);
  if (base2 == 0) return false;
  const double t = -dot(a21, a13) / base2;
  const V3 b = {a1.x + t * a21.x, a1.y + t * a21.y, a1.z + t * a21.z};
  const V3 ub = sub(a2, b), vb = sub(a3, b);
  const double ul = len(ub), vl = len(vb);
  if (ul == 0 || vl == 0) return false;
  const V3 u_dir = {ub.x / ul, ub.y / ul, ub.z / ul};
  const V3 v_dir = {vb.x / vl, vb.y / vl, vb.z / vl};
  const V3 d = sub(x, b);
  const double d2 = dot(d, d);
  const double u = dot(d, u_dir), v = dot(d, v_dir);
  const double h = vl;
  const double a1l = len(sub(a1, b)), a2l = ul;
  const double g = v - h;
  const double m = a2l * g + u * h;
  const double k = u * h - a1l * g;
  const double C2 = 1.0 / (S * S) + d2 - u * u;
  const double C = std::sqrt(C2);
  const double q = C2 - v * v;
  const double w = C2 - 2.0 * v * h + h * h;
  const double A2 = a1l * a1l * w + h * h * (q + u * u) - 2.0 * a1l * h * u * g;
  const double B2 = a2l * a2l * w + h * h * (q + u * u) + 2.0 * a2l * h * u * g;
  const double A = std::sqrt(A2), B = std::sqrt(B2);
  const double n1 = a1l + u, n2 = a2l - u;
  const double n3 = a1l * n1 + v * h, n4 = -a1l * u - g * h;
  const double n5 = -a2l * n2 - v * h, n6 = -a2l * u + g * h;
  const double arc1 = k * (std::atan(n3 / A) + std::atan(n4 / A)) / A;
  const double arc2 = m * (std::atan(n5 / B) + std::atan(n6 / B)) / B;
  const double arc3 = v * (std::atan(n1 / C) + std::atan(n2 / C)) / C;
  out = (arc1 + arc2 + arc3) / (2.0 * q * S);
  return true;
}

// Rotation by `ang` (radians) about the unit axis (i, j, k), applied to p (Rodrigues matrix).
V3 rotate(V3 p, double i, double j, double k, double ang) {
  const double c = std::cos(ang), s = std::sin(ang), oc = 1.0 - c;
  return {(c + i * i * oc) * p.x + (-k * s + i * j * oc) * p.y + (j * s + k * i * oc) * p.z,
          (k * s + i * j * oc) * p.x + (c + j * j * oc) * p.y + (-i * s + j * k * oc) * p.z,
          (-j * s + k * i * oc) * p.x + (i * s + j * k * oc) * p.y + (c + k * k * oc) * p.z};
}

// Field of an arc of radius r in the xy plane of the arc frame, from angle 0 to th (radians,
// th <= pi), at point p given in that frame.
double arc_field(V3 p, double r, double S, double th) {
  const double S2 = S * S;
  const double a = 2.0 * r * S2;
  const double d2 = dot(p, p);
  const double b = 1.0 + r * r * S2 + S2 * d2;
  const double p2 = -(r * r * r * r) * (S2 * S2) + 2.0 * r * r * S2 * (S2 * (d2 - 2.0 * p.z * p.z) - 1.0) -
                    sq(1.0 + S2 * d2);
  const double p1 = std::sqrt(std::fabs(p2));
  const double p3 = p1 * p2;
  const double f1 = (b * p.y) / (p.x * p2 * (a * p.x - b)) +
                    (a * (p.x * p.x + p.y * p.y) * std::sin(th) - b * p.y) /
                        (p.x * p2 * (a * (p.x * std::cos(th) + p.y * std::sin(th)) - b));
  const double t2 = std::tan(th / 2.0);
  const double f2 = p2 < 0.0 ? 2.0 * b * (std::atan(-a * p.y / p1) + std::atan((a * p.y - (a * p.x + b) * t2) / p1)) / p3
                             : 2.0 * b * (std::atanh(a * p.y / p1) + std::atanh(((a * p.x + b) * t2 - a * p.y) / p1)) / p3;
  return f1 + f2;
}

}  // namespace

// hfConvTriangle(x, vect, S, T): N = size(S) triangles, 9 coordinates each in vect.
double conv_triangle(Arg* a, Status& s) {
  if (!is_point(a[0])) return kSentinel;
  const int n = a[2].size;
  if (!has(a[1], 9L * n)) return kSentinel;
  const V3 x = at(a[0].data);
  double f = 0;
  for (int i = 0; i < n; ++i) {
    const double* t = a[1].data + 9 * i;
    const double S = a[2].data[i];
    if (S == 0) return s.error = "hfConvTriangle: a kernel width S is zero", 0;
    double v;
    if (!triangle_field(x, at(t), at(t + 3), at(t + 6), S, v))
      return s.error = "hfConvTriangle: a triangle is degenerate", 0;
    f += v;
  }
  return f - a[3].value;
}

// hfConvMesh(x, vect, tri, S, T): N = size(S) triangles given by 1-based vertex numbers in tri.
double conv_mesh(Arg* a, Status& s) {
  if (!is_point(a[0])) return kSentinel;
  const int n = a[3].size;
  const int n_vertices = a[1].data ? a[1].size / 3 : 0;
  if (!has(a[2], 3L * n)) return kSentinel;
  const V3 x = at(a[0].data);
  double f = 0;
  for (int i = 0; i < n; ++i) {
    V3 v[3];
    for (int c = 0; c < 3; ++c) {
      const double id = a[2].data[3 * i + c];
      // (int) truncation as in the original; anything outside 1..n_vertices is bad input.
      if (!(id >= 1 && id < n_vertices + 1.0)) return kSentinel;
      v[c] = at(a[1].data + 3 * (static_cast<int>(id) - 1));
    }
    const double S = a[3].data[i];
    if (S == 0) return s.error = "hfConvMesh: a kernel width S is zero", 0;
    double val;
    if (!triangle_field(x, v[0], v[1], v[2], S, val))
      return s.error = "hfConvMesh: a triangle is degenerate", 0;
    f += val;
  }
  return f - a[4].value;
}

// hfConvArc(x, center, radius, theta, axis, angle, S, T): arc i has centre center_i, radius
// radius_i and opening theta_i degrees in the plane rotated by angle_i degrees about axis_i.
// As in the original: EPS is added to the angle and to each axis component (to dodge
// singular frames), theta is clamped to 360 and an arc over 180 degrees is split in a
// 180-degree arc plus the rest turned by half a turn. The original wrote the adjusted angle
// and theta back into the caller's arrays; this works on local copies instead.
double conv_arc(Arg* a, Status& s) {
  if (!is_point(a[0])) return kSentinel;
  const int n = a[6].size;
  if (!has(a[1], 3L * n) || !has(a[2], n) || !has(a[3], n) || !has(a[4], 3L * n) || !has(a[5], n))
    return kSentinel;
  constexpr double kPi = 3.141592;  // the original's truncated pi: part of its results
  constexpr double rd = kPi / 180.0;
  const V3 x = at(a[0].data);
  double f = 0;
  for (int i = 0; i < n; ++i) {
    const V3 c = at(a[1].data + 3 * i);
    const double r = a[2].data[i];
    double theta = a[3].data[i];
    const double angle = a[5].data[i] + kEps;
    double ai = a[4].data[3 * i] + kEps, aj = a[4].data[3 * i + 1] + kEps, ak = a[4].data[3 * i + 2] + kEps;
    double alen = std::sqrt(ai * ai + aj * aj + ak * ak);
    if (alen < kEps) alen = kEps;
    ai /= alen, aj /= alen, ak /= alen;
    const double S = a[6].data[i];
    const V3 local = rotate(sub(x, c), ai, aj, ak, rd * -angle);
    if (theta > 360.0) theta = 360.0;
    if (theta > 180.0) {
      const V3 turned = rotate(local, 0.0, 0.0, 1.0, rd * -180.0);
      f += arc_field(turned, r, S, (theta - 180.0) * rd);
      theta = 180.0;
    }
    f += arc_field(local, r, S, theta * rd);
    if (std::isnan(f)) return s.error = "hfConvArc: the arc field is undefined at this point", 0;
  }
  return f - a[7].value;
}

}  // namespace hfx::lib::kern
