// Blending set operations (Pasko & Savchenko) and the SARDF operations of Fayolle et al.
// ("signed approximate real distance functions"): union/intersection whose result stays
// close to a distance, with a bounded blend of radius R and an angle alpha.
#include <cmath>

#include "kernels.h"

namespace hfx::lib::kern {
namespace {

constexpr double kTiny = 1e-7;    // the SARDF code's "is zero" threshold
constexpr double kLarge = 1e10;   // what the root finder's guarded division returns on overflow
constexpr double kPiRoots = 3.1415926535897932384626433832795;

int sgn(double v) { return v == 0 ? 0 : (v < 0 ? -1 : 1); }

// a / b, with 0/0 = 0 and overflow or division by zero replaced by +-kLarge.
double guarded_div(double a, double b) {
  if (b == 0) return a == 0 ? 0 : kLarge * sgn(a);
  if (a == 0) return 0;
  if (a + b == a) return kLarge * sgn(a) * sgn(b);
  return a / b;
}

struct Roots {
  int n = 0;
  double v[5] = {0, 0, 0, 0, 0};
  void add(double r) {
    if (n < 5) v[n++] = r;
  }
};

Roots linear(double c1, double c0) {
  Roots r;
  if (c1 != 0) r.add(guarded_div(-c0, c1));
  return r;
}

// Distinct real roots, "+sqrt" one first; a double root is reported once.
Roots quadratic(double c2, double c1, double c0) {
  if (c2 == 0) return linear(c1, c0);
  Roots r;
  const double disc = c1 * c1 - 4 * c2 * c0;
  if (disc == 0) {
    r.add(guarded_div(-c1, 2 * c2));
  } else if (disc > 0) {
    r.add(guarded_div(-c1 + std::sqrt(disc), 2 * c2));
    r.add(guarded_div(-c1 - std::sqrt(disc), 2 * c2));
  }
  return r;
}

// Real roots of a cubic: trigonometric form for three roots, Cardano for one.
Roots cubic(double c3, double c2, double c1, double c0) {
  if (c3 == 0) return quadratic(c2, c1, c0);
  Roots r;
  if (c2 == 0 && c1 == 0) {
    r.add(std::cbrt(guarded_div(-c0, c3)));
    return r;
  }
  if (c0 == 0) {
    r.add(0);
    const Roots q = quadratic(c3, c2, c1);
    for (int i = 0; i < q.n; ++i)
      if (q.v[i] != 0) r.add(q.v[i]);
    return r;
  }
  double k, p, q;
  if (c2 != 0) {
    k = guarded_div(-c2, 3 * c3);
    p = guarded_div(3 * c3 * c1 - c2 * c2, -3 * c3 * c3);
    q = guarded_div(2 * c2 * c2 * c2 - 9 * c3 * c2 * c1 + 27 * c3 * c3 * c0, -27 * c3 * c3 * c3);
  } else {
    k = 0;
    p = guarded_div(-c1, c3);
    q = guarded_div(-c0, c3);
  }
  const double p3_27 = p * p / 27 * p;
  const double w = q / 4 * q - p3_27;
  if (w < 0) {
    const double a = std::acos(guarded_div(q, 2 * std::sqrt(p3_27))) / 3;
    const double t = std::sqrt(p * 1.33333333333333);
    r.add(t * std::cos(a) + k);
    r.add(t * std::cos(a + 2.0 * kPiRoots / 3.0) + k);
    r.add(t * std::cos(a + 4.0 * kPiRoots / 3.0) + k);
  } else if (w == 0) {
    r.add(2 * std::cbrt(q / 2) + k);
  } else {
    r.add(std::cbrt(q / 2 + std::sqrt(w)) + std::cbrt(q / 2 - std::sqrt(w)) + k);
  }
  return r;
}

// SARDF union, bounded blend (radius R) where both are negative, angle alpha where both
// are positive. ok = false where the root the construction needs does not exist.
double sardf_union(double x, double y, double R, double alpha, bool& ok) {
  ok = true;
  if (std::fabs(x) < kTiny && std::fabs(y) < kTiny) return 0;
  if (std::fabs(x) < kTiny) return y > 0 ? y : 0;
  if (std::fabs(y) < kTiny) return x > 0 ? x : 0;
  if (!(std::fabs(y) > kTiny && std::fabs(x) > kTiny)) return 0;
  if (y > 0 && x < 0) return y;
  if (x > 0 && y < 0) return x;
  if (x > 0 && y > 0) {
    const double t = std::tan(alpha);
    const double g = 1.0 / t, g2 = t, gt = x / y;  // g = +-inf for alpha = 0, as in the original
    if (gt < g && gt > g2) {
      const double aa = t * t + 2.0 * t - 1.0, b = -2.0 * t * (x + y), c = x * x + y * y;
      return (-b - std::sqrt(b * b - 4.0 * aa * c)) / (2.0 * aa);
    }
    if (gt >= g) return x;
    if (gt <= g2) return y;
    return 0;
  }
  if (x < 0 && y < 0) {
    const double lim2 = (x + 2 * R) * (x + 2 * R) + (y + 2 * R) * (y + 2 * R);
    if (x >= -R || y >= -R || (x >= -2 * R && y >= -2 * R && lim2 >= R * R)) {
      const double xx = -x * x / (4.0 * R), yy = -y * y / (4.0 * R);
      if (x <= yy && y <= xx) {
        const double sr = std::sqrt(R);
        double v[5];
        const int n = quartic_roots(1.0, -4.0 * sr, -4.0 * R, -4.0 * sr * (x + y), -(x * x + y * y), v);
        if (n < 2) return ok = false, 0;
        return -v[1] * v[1];
      }
      if (y > xx) return y;
      if (yy < x) return x;
      return 0;
    }
    if (y <= x + R && y >= x - R) {
      const double aa = 2, b = -2 * x - 4 * R - 2 * y, c = x * x + y * y + R * R + 2 * x * R + 2 * y * R;
      const double ds = b * b - 4 * aa * c;
      return ds >= 0 ? (-b - std::sqrt(ds)) / (2 * aa) : 0;
    }
    if (y < x - R) return x;
    if (y > x + R) return y;
  }
  return 0;
}

// SARDF intersection: bounded blend (radius R) where both are positive, angle alpha where
// both are negative.
double sardf_intersection(double x, double y, double R, double alpha, bool& ok) {
  ok = true;
  if (std::fabs(x) < kTiny && std::fabs(y) < kTiny) return 0;
  if (std::fabs(y) < kTiny) return x > 0 ? 0 : x;
  if (std::fabs(x) < kTiny) return y > 0 ? 0 : y;
  if (!(std::fabs(y) > kTiny && std::fabs(x) > kTiny)) return 0;
  if (x < 0 && y > 0) return x;
  if (y < 0 && x > 0) return y;
  if (x > 0 && y > 0) {
    const double lim = (x - 2 * R) * (x - 2 * R) + (y - 2 * R) * (y - 2 * R);
    if (x <= R || y <= R || (x <= 2 * R && y <= 2 * R && lim >= R * R)) {
      const double xx = x * x / (4.0 * R), yy = y * y / (4.0 * R);
      if (xx <= y && yy <= x) {
        const double sr = std::sqrt(R);
        double v[5];
        const int n = quartic_roots(1.0, -4.0 * sr, -4.0 * R, 4.0 * (x + y) * sr, -(x * x + y * y), v);
        if (n < 2) return ok = false, 0;
        return v[1] * v[1];
      }
      if (xx > y) return y;
      if (yy > x) return x;
      return 0;
    }
    if (y <= x + R && y >= x - R) {
      const double aa = 2, b = -2 * x + 4 * R - 2 * y, c = x * x + y * y + R * R - 2 * x * R - 2 * y * R;
      const double ds = b * b - 4 * aa * c;
      return ds >= 0 ? (-b + std::sqrt(ds)) / (2 * aa) : 0;
    }
    if (y < x - R) return y;
    if (y > x + R) return x;
    return 0;
  }
  if (x < 0 && y < 0) {
    const double t = std::tan(alpha);
    const double g = 1.0 / t, g2 = t, gt = x / y;
    if (gt < g && gt > g2) {
      const double aa = 1.0 - t * t - 2.0 * t, b = 2.0 * t * (x + y), c = -x * x - y * y;
      const double ds = b * b - 4.0 * aa * c;
      return (-b - std::sqrt(ds)) / (2.0 * aa);
    }
    if (gt >= g) return x;
    if (gt <= g2) return y;
  }
  return 0;
}

// Rounded union/intersection: inside the band |f1 - f2| <= r the circle of radius r tangent
// to both lines, else max/min.
double band_blend(double x, double y, double r, bool uni) {
  if (y <= x + r && y >= x - r) {
    const double aa = 2.0;
    const double b = uni ? -2.0 * x - 4.0 * r - 2.0 * y : -2.0 * x + 4.0 * r - 2.0 * y;
    const double c = uni ? x * x + y * y + r * r + 2.0 * x * r + 2.0 * y * r
                         : x * x + y * y + r * r - 2.0 * x * r - 2.0 * y * r;
    const double ds = b * b - 4.0 * aa * c;
    if (ds < 0) return 0;
    return uni ? (-b - std::sqrt(ds)) / (2.0 * aa) : (-b + std::sqrt(ds)) / (2.0 * aa);
  }
  if (y < x - r) return uni ? x : y;
  if (y > x + r) return uni ? y : x;
  return 0;  // r is NaN
}

}  // namespace

int quartic_roots(double c4, double c3, double c2, double c1, double c0, double out[5]) {
  Roots r;
  if (c0 == 0) {
    r.add(0);
    const Roots c = cubic(c4, c3, c2, c1);
    for (int i = 0; i < c.n; ++i)
      if (c.v[i] != 0) r.add(c.v[i]);
  } else {
    const double a3 = guarded_div(c3, c4), a2 = guarded_div(c2, c4);
    const double a1 = guarded_div(c1, c4), a0 = guarded_div(c0, c4);
    // Largest real root of the resolvent cubic (the original compares its roots this way).
    const Roots cb = cubic(-8, 4 * a2, 8 * a0 - 2 * a1 * a3, a1 * a1 - a0 * (4 * a2 - a3 * a3));
    double hi = cb.n > 0 ? cb.v[0] : 0;
    if (cb.n == 2) {
      if (cb.v[1] > hi) hi = cb.v[1];
    } else if (cb.n == 3) {
      const double other = cb.v[1] > cb.v[2] ? cb.v[1] : cb.v[2];
      if (other > hi) hi = other;
    }
    const double hi2 = hi * hi;
    if (hi2 > a0) {
      const double b = std::sqrt(hi2 - a0);
      const double m = guarded_div(a3 * hi - a1, 2 * b);
      const Roots q1 = quadratic(1, a3 / 2 + m, hi + b);
      const Roots q2 = quadratic(1, a3 / 2 - m, hi - b);
      for (int i = 0; i < q1.n; ++i) r.add(q1.v[i]);
      for (int i = 0; i < q2.n; ++i) r.add(q2.v[i]);
    }
  }
  for (int i = 0; i < 5; ++i) out[i] = r.v[i];
  return r.n;
}

// hfDUni(f1, f2, r, alpha)
double d_uni(Arg* a, Status& s) {
  bool ok;
  const double d = sardf_union(a[0].value, a[1].value, a[2].value, a[3].value, ok);
  if (!ok) return s.error = "hfDUni: no blend distance at this point (quartic has no such root)", 0;
  return d;
}

// hfDInt(f1, f2, r, alpha)
double d_int(Arg* a, Status& s) {
  bool ok;
  const double d = sardf_intersection(a[0].value, a[1].value, a[2].value, a[3].value, ok);
  if (!ok) return s.error = "hfDInt: no blend distance at this point (quartic has no such root)", 0;
  return d;
}

// hfDSub(f1, f2, r, alpha) = hfDInt(f1, -f2, r, alpha)
double d_sub(Arg* a, Status& s) {
  bool ok;
  const double d = sardf_intersection(a[0].value, -a[1].value, a[2].value, a[3].value, ok);
  if (!ok) return s.error = "hfDSub: no blend distance at this point (quartic has no such root)", 0;
  return d;
}

// hfDBlendUni(f1, f2, r), hfDBlendInt(f1, f2, r)
double d_blend_uni(Arg* a, Status&) { return band_blend(a[0].value, a[1].value, a[2].value, true); }
double d_blend_int(Arg* a, Status&) { return band_blend(a[0].value, a[1].value, a[2].value, false); }

}  // namespace hfx::lib::kern
