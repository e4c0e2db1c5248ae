// Interval forms of the FRep functions that stay native calls: hfDEllipsoid (a distance:
// 1-Lipschitz), the SARDF operations (by the branches a box can reach), hfBezierVolume (its
// formula over intervals) and the convolution surfaces of arcs and triangles (the field of
// a skeleton is monotone in the distance to it).
#include <cmath>
#include <vector>

#include "interval_forms.h"
#include "kernels.h"

namespace hfx::lib::frep_forms {

using namespace iform;

constexpr double kTiny = 1e-7;  // the SARDF code's "is zero" threshold (frep_blends.cpp)
constexpr double kBlendBulge = 1 - M_SQRT1_2;  // the rounded blend's largest offset, per unit radius

bool reals_are_points(const IntervalArg* a, const char* params) {
  for (int i = 0; params[i]; ++i)
    if (params[i] == 'r' && !is_point(a[i].value)) return false;
  return true;
}

double mid(Interval a) { return 0.5 * a.lo + 0.5 * a.hi; }
double magnitude(Interval a) { return std::max(std::fabs(a.lo), std::fabs(a.hi)); }

// Everything, and a possible error: the fallback of a form that gives up on its input.
Interval give_up(bool& fail) {
  fail = true;
  return kAll;
}

// ---- hfDEllipsoid(x, center, a, b, c). Outside, Newton's iteration from above finds the
// closest point: a signed distance, within half the box's diagonal of its value at the box's
// centre. Inside (from t = 0) it may stop at another root or none near the centre: there
// the value is only known to be |x - q| >= 0 for some q. Small semi-axes give up (the
// iteration's |s| < 1e-6 then stops it at once).
constexpr double kMinAxis = 0.5;
Interval d_ellipsoid(IntervalArg* a, bool& fail) {
  if (a[0].size != 3 || a[1].size < 3) return point(kSentinel);
  if (!reals_are_points(a, "aarrr") || !tame(a, "aarrr", 1e30)) return give_up(fail);
  const double ra = a[2].value.lo, rb = a[3].value.lo, rc = a[4].value.lo;
  if (std::fabs(ra) < kEps || std::fabs(rb) < kEps || std::fabs(rc) < kEps) return point(kSentinel);
  if (ra < kMinAxis || rb < kMinAxis || rc < kMinAxis) return give_up(fail);
  const double radius[3] = {ra, rb, rc}, big = std::max({ra, rb, rc});
  double m[3], zero[3] = {0, 0, 0}, r2 = 0;
  Interval rho = point(0), len2 = point(0);
  for (int i = 0; i < 3; ++i) {
    const Interval d = sub(a[0].data[i], a[1].data[i]);
    m[i] = mid(d);
    r2 += (d.hi - d.lo) * (d.hi - d.lo) / 4;
    rho = add(rho, scale(square(d), 1 / (radius[i] * radius[i])));
    len2 = add(len2, square(d));
  }
  const double far = std::sqrt(len2.hi) + big;  // |x - q| for any q on the surface
  if (rho.lo <= 1 + 1e-9) return {-far * (1 + 1e-12), kInf};  // may reach inside
  Arg args[5];
  args[0].data = m, args[0].size = 3;
  args[1].data = zero, args[1].size = 3;
  args[2].value = ra, args[3].value = rb, args[4].value = rc;
  Status st;
  const double v = kern::d_ellipsoid(args, st);
  if (st.error) return give_up(fail);
  // The iteration stops within about 1e-6 of s's scale: a little room for that.
  const double r = std::sqrt(r2) * (1 + 1e-12) + 1e-5 * (1 + std::fabs(v));
  return {std::max(v - r, -far), std::min(v + r, 0.0)};
}

// ---- SARDF
// The rounded union of x and y with radius r >= 0 lies in [max, max + (1 - 1/sqrt2) r]
// (on the band |x - y| <= r it is (x+y)/2 + r - sqrt(2r^2 - (x-y)^2)/2); the intersection
// mirrors it. With r < 0 the value is x or y.
Interval rounded(Interval x, Interval y, Interval r, bool uni) {
  const Interval m = uni ? max(x, y) : min(x, y);
  Interval v = m;
  if (r.hi > 0) {
    const double bulge = kBlendBulge * r.hi;
    v = uni ? Interval{m.lo, m.hi + bulge} : Interval{m.lo - bulge, m.hi};
  }
  if (r.lo < 0) v = hull(v, hull(x, y));
  // The band formula's rounding (it squares and subtracts), and its ds < 0 -> 0 guard when
  // r is about 0.
  const double scale_of = magnitude(x) + magnitude(y) + magnitude(r);
  v = widen(v, 1e-15, 1e-14 * scale_of);
  if (r.lo <= 1e-6 * scale_of) v = hull(v, point(0));
  return v;
}

Interval d_blend_uni(IntervalArg* a, bool& fail) {
  fail |= !tame(a, "rrr", 1e150);
  return rounded(a[0].value, a[1].value, a[2].value, true);
}
Interval d_blend_int(IntervalArg* a, bool& fail) {
  fail |= !tame(a, "rrr", 1e150);
  return rounded(a[0].value, a[1].value, a[2].value, false);
}

// The angle blend of two values of one sign: (-b - sqrt(b^2 - 4 A c)) / (2 A) with t = tan(alpha),
// A = t^2 + 2t - 1, b = -2t (x + y), c = x^2 + y^2 (union, both positive) or
// A = 1 - t^2 - 2t, b = 2t (x + y), c = -(x^2 + y^2) (intersection, both negative).
Interval angle_blend(Interval x, Interval y, Interval alpha, bool uni, bool& fail) {
  if (!is_point(alpha)) return give_up(fail);
  const double t = std::tan(alpha.lo);
  const double A = uni ? t * t + 2.0 * t - 1.0 : 1.0 - t * t - 2.0 * t;
  const Interval b = scale(add(x, y), uni ? -2.0 * t : 2.0 * t);
  Interval c = add(square(x), square(y));
  if (!uni) c = neg(c);
  const Interval ds = sub(square(b), scale(c, 4.0 * A));
  if (ds.lo < 0 || std::fabs(A) < 1e-12) return give_up(fail);  // NaN or a pole possible
  const Interval num = sub(neg(b), sqrt_pos(ds));
  return widen(scale(num, 1 / (2.0 * A)), 1e-13, 0);
}

// hfDUni(f1, f2, R, alpha) (uni) and hfDInt (not uni), branch by branch as
// sardf_union / sardf_intersection: the hull of what the branches the box reaches give; the
// quartic blend (both values within about 2R of 0, on the side of the bounded blend) gives up.
Interval sardf(Interval x, Interval y, Interval R, Interval alpha, bool uni, bool& fail) {
  Interval v = kNone;
  auto reaches_pos = [](Interval a) { return a.hi > kTiny; };
  auto reaches_neg = [](Interval a) { return a.lo < -kTiny; };
  auto reaches_tiny = [](Interval a) { return a.lo < kTiny && a.hi > -kTiny; };
  if (reaches_tiny(x) || reaches_tiny(y)) v = hull(v, hull(point(0), hull(x, y)));
  // Opposite signs: the positive one (union) or the negative one (intersection).
  if (reaches_neg(x) && reaches_pos(y)) v = hull(v, uni ? Interval{std::max(y.lo, kTiny), y.hi} : Interval{x.lo, std::min(x.hi, -kTiny)});
  if (reaches_pos(x) && reaches_neg(y)) v = hull(v, uni ? Interval{std::max(x.lo, kTiny), x.hi} : Interval{y.lo, std::min(y.hi, -kTiny)});
  const Interval xp = {std::max(x.lo, kTiny), x.hi}, yp = {std::max(y.lo, kTiny), y.hi};
  const Interval xn = {x.lo, std::min(x.hi, -kTiny)}, yn = {y.lo, std::min(y.hi, -kTiny)};
  // The angle side: both positive for the union, both negative for the intersection.
  const bool angle_side = uni ? (reaches_pos(x) && reaches_pos(y)) : (reaches_neg(x) && reaches_neg(y));
  if (angle_side) {
    const Interval px = uni ? xp : xn, py = uni ? yp : yn;
    v = hull(v, hull(px, py));
    v = hull(v, angle_blend(px, py, alpha, uni, fail));
    if (!uni) v = hull(v, point(0));  // the intersection's fall-through
  }
  // The blend side: both negative for the union, both positive for the intersection.
  const bool blend_side = uni ? (reaches_neg(x) && reaches_neg(y)) : (reaches_pos(x) && reaches_pos(y));
  if (blend_side) {
    const Interval bx = uni ? xn : xp, by = uni ? yn : yp;
    // The quartic's region: within 2R of 0 on both (or within R on one).
    const double reach = 2 * std::max(R.hi, 0.0);
    const bool quartic = uni ? (bx.hi >= -reach || by.hi >= -reach) : (bx.lo <= reach || by.lo <= reach);
    if (quartic && R.hi > 0) return give_up(fail);
    v = hull(v, rounded(bx, by, R, uni));
    v = hull(v, point(0));  // fall-throughs (NaN radius)
  }
  return v.lo <= v.hi ? v : point(0);
}

Interval d_uni(IntervalArg* a, bool& fail) {
  fail |= !tame(a, "rrrr", 1e150);
  return sardf(a[0].value, a[1].value, a[2].value, a[3].value, true, fail);
}
Interval d_int(IntervalArg* a, bool& fail) {
  fail |= !tame(a, "rrrr", 1e150);
  return sardf(a[0].value, a[1].value, a[2].value, a[3].value, false, fail);
}
Interval d_sub(IntervalArg* a, bool& fail) {
  fail |= !tame(a, "rrrr", 1e150);
  return sardf(a[0].value, neg(a[1].value), a[2].value, a[3].value, false, fail);
}

// ---- hfBezierVolume(x, l, m, n, bbox, w): the Bernstein sum over intervals (inside the box
// also within the control values' range), R-intersected (non-decreasing) with the box terms.
Interval int_power(Interval b, int k) {
  Interval r = point(1);
  for (int i = 0; i < k; ++i) r = mul(r, b);
  return k % 2 == 0 ? Interval{std::max(r.lo, 0.0), r.hi} : r;
}

// The kernel's x + y - sqrt(x*x + y*y). Where the squares may overflow (beyond 9e153) its
// root is inf and its value -inf (or NaN, which the guard reports): r_setop's hypot does not
// follow that, so the terms' ranges are taken in the kernel's order there.
Interval r_int(Interval x, Interval y) {
  const Interval ax = abs(x), ay = abs(y);
  if (ax.hi * ax.hi + ay.hi * ay.hi < kInf) return r_setop(x, y, false);
  Interval r = sub(add(x, y), sqrt_pos(add(square(x), square(y))));
  if (std::isnan(r.lo)) r.lo = -kInf;  // inf - inf at an end: anything
  if (std::isnan(r.hi)) r.hi = kInf;
  return r;
}

// (hi - x)(x - lo) for a point box [lo, hi]: a downward parabola with its top at the middle.
Interval box_term(Interval x, Interval lo, Interval hi) {
  if (!is_point(lo) || !is_point(hi)) return mul(sub(hi, x), sub(x, lo));
  auto f = [&](double v) { return (hi.lo - v) * (v - lo.lo); };
  double top = 0.5 * (lo.lo + hi.lo);
  Interval r = {std::min(f(x.lo), f(x.hi)), std::max(f(x.lo), f(x.hi))};
  if (x.lo < top && top < x.hi) r.hi = std::max(r.hi, f(top));
  return widen(r, 1e-15, 0);
}

Interval bezier_volume(IntervalArg* a, bool& fail) {
  constexpr int kMaxCount = 21;
  if (a[0].size != 3 || a[4].size < 6) return point(kSentinel);
  if (!reals_are_points(a, "arrraa")) return give_up(fail);
  const double lr = a[1].value.lo, mr = a[2].value.lo, nr = a[3].value.lo;
  if (!(lr < kMaxCount + 1) || !(mr < kMaxCount + 1) || !(nr < kMaxCount + 1)) return point(kSentinel);
  const int l = lr > 0 ? static_cast<int>(lr) : 0, m = mr > 0 ? static_cast<int>(mr) : 0,
            n = nr > 0 ? static_cast<int>(nr) : 0;
  if (static_cast<long>(l) * m * n > 0 && a[5].size < static_cast<long>(l) * m * n) return point(kSentinel);
  fail |= !tame(a, "arrraa", 1e15);
  const Interval* x = a[0].data;
  const Interval* box = a[4].data;
  Interval uvw[3];
  for (int i = 0; i < 3; ++i) {
    const Interval w = sub(box[3 + i], box[i]);
    if (!(w.lo > 0 || w.hi < 0)) return give_up(fail);  // "the bounding box is flat"
    uvw[i] = div(sub(x[i], box[i]), w);
  }
  // Bernstein bases along x (l), z (m) and y (n), as the kernel pairs them.
  auto bases = [](int count, Interval t, Interval* out) {
    for (int i = 0; i < count; ++i) {
      double c = 1;
      for (int k = 1; k <= i; ++k) c = c * (count - 1 - i + k) / k;
      out[i] = scale(mul(int_power(sub(point(1), t), count - 1 - i), int_power(t, i)), c);
    }
  };
  Interval bu[kMaxCount], bv[kMaxCount], bw[kMaxCount];
  bases(l, uvw[0], bu);
  bases(m, uvw[2], bv);
  bases(n, uvw[1], bw);
  const Interval* p = a[5].data;
  Interval sum = point(0), range = kNone;
  for (int i = 0; i < l; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < n; ++k) {
        const Interval w = p[i * m * n + j * n + k];
        sum = add(sum, mul(mul(mul(bu[i], bv[j]), bw[k]), w));
        range = hull(range, w);
      }
  sum = widen(sum, 1e-12, 1e-300);
  bool inside = true;
  for (const Interval& t : uvw) inside = inside && t.lo >= 0 && t.hi <= 1;
  if (inside && l * m * n > 0) {  // a convex combination of the control values
    const Interval r = widen(range, 1e-12, 0);
    sum = {std::max(sum.lo, r.lo), std::min(sum.hi, r.hi)};
  }
  const Interval xt = box_term(x[0], box[0], box[3]), yt = box_term(x[1], box[1], box[4]),
                 zt = box_term(x[2], box[2], box[5]);
  return widen(r_int(r_int(r_int(xt, yt), zt), sum), 1e-14, 0);
}

// ---- convolution surfaces: the field of a skeleton piece of size L (length or area) with
// kernel 1/(1 + S^2 r^2)^2 lies between L/(1 + S^2 dmax^2)^2 and L/(1 + S^2 dmin^2)^2 when
// every skeleton point is between dmin and dmax away from every point of the box. The
// original's closed forms are that integral times a constant `norm` (measured far away:
// 1/2 for arcs, S^3 for triangles; the property tests hold them to it).
Interval field_bound(double size, double S, double dmin, double dmax, double norm) {
  const double S2 = S * S;
  double lo = norm * size / ((1 + S2 * dmax * dmax) * (1 + S2 * dmax * dmax));
  double hi = norm * size / ((1 + S2 * dmin * dmin) * (1 + S2 * dmin * dmin));
  if (lo > hi) std::swap(lo, hi);
  // The analytic integrals round and cancel: room for that.
  const double room = 1e-6 * std::max(std::fabs(lo), std::fabs(hi));
  return {lo - room, hi + room};
}

// Distance range from the box to the axis-aligned box [lo, hi] of a skeleton piece.
void distance_to_box(const Interval* x, const double lo[3], const double hi[3], double& dmin, double& dmax) {
  double near2 = 0, far2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double gap = std::max({0.0, lo[i] - x[i].hi, x[i].lo - hi[i]});
    const double span = std::max(std::fabs(hi[i] - x[i].lo), std::fabs(x[i].hi - lo[i]));
    near2 += gap * gap;
    far2 += span * span;
  }
  dmin = std::sqrt(near2) * (1 - 1e-12);
  dmax = std::sqrt(far2) * (1 + 1e-12);
}

bool all_points(const IntervalArg& a, int n) {
  for (int i = 0; i < n; ++i)
    if (!is_point(a.data[i])) return false;
  return true;
}

double tri_area(const double* p, const double* q, const double* r) {
  const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
  const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
}

// One triangle's field bound; false when it is degenerate (the kernel's error).
bool triangle_bound(const Interval* x, const double* p, const double* q, const double* r, double S, Interval& out) {
  const double area = tri_area(p, q, r);
  if (!(area > 1e-9 * (std::fabs(p[0]) + std::fabs(q[0]) + std::fabs(r[0]) + 1))) return false;
  double lo[3], hi[3];
  for (int i = 0; i < 3; ++i) lo[i] = std::min({p[i], q[i], r[i]}), hi[i] = std::max({p[i], q[i], r[i]});
  double dmin, dmax;
  distance_to_box(x, lo, hi, dmin, dmax);
  out = field_bound(area, S, dmin, dmax, S * S * S);
  return true;
}

Interval conv_triangle(IntervalArg* a, bool& fail) {
  if (a[0].size != 3) return point(kSentinel);
  const int n = a[2].size;
  if (a[1].size < 9 * n) return point(kSentinel);
  if (!all_points(a[1], 9 * n) || !all_points(a[2], n) || !is_point(a[3].value) || !tame(a, "aaar", 1e15))
    return give_up(fail);
  std::vector<double> v(9 * n);
  for (int i = 0; i < 9 * n; ++i) v[i] = a[1].data[i].lo;
  Interval f = point(0);
  for (int i = 0; i < n; ++i) {
    const double S = a[2].data[i].lo;
    Interval t;
    if (S == 0 || !triangle_bound(a[0].data, &v[9 * i], &v[9 * i + 3], &v[9 * i + 6], S, t)) return give_up(fail);
    f = add(f, t);
  }
  return sub(f, a[3].value);
}

Interval conv_mesh(IntervalArg* a, bool& fail) {
  if (a[0].size != 3) return point(kSentinel);
  const int n = a[3].size, nv = a[1].size / 3;
  if (a[2].size < 3 * n) return point(kSentinel);
  if (!all_points(a[1], a[1].size) || !all_points(a[2], 3 * n) || !all_points(a[3], n) || !is_point(a[4].value) ||
      !tame(a, "aaaar", 1e15))
    return give_up(fail);
  Interval f = point(0);
  for (int i = 0; i < n; ++i) {
    double tri[9];
    for (int c = 0; c < 3; ++c) {
      const double id = a[2].data[3 * i + c].lo;
      if (!(id >= 1 && id < nv + 1.0)) return point(kSentinel);  // as the kernel: the first bad index
      for (int k = 0; k < 3; ++k) tri[3 * c + k] = a[1].data[3 * (static_cast<int>(id) - 1) + k].lo;
    }
    const double S = a[3].data[i].lo;
    Interval t;
    if (S == 0 || !triangle_bound(a[0].data, tri, tri + 3, tri + 6, S, t)) return give_up(fail);
    f = add(f, t);
  }
  return sub(f, a[4].value);
}

// hfConvArc: arc i lies on the circle of radius r about its centre, so its points are
// between | |x - c| - r | and |x - c| + r from x; its length is r theta (the kernel's degrees,
// with its truncated pi). The formula divides by the arc-frame coordinate x' (NaN on the
// plane x' = 0 and cancellation near it): boxes within kArcPlane of that plane give up.
constexpr double kArcPlane = 1e-3;
Interval conv_arc(IntervalArg* a, bool& fail) {
  if (a[0].size != 3) return point(kSentinel);
  const int n = a[6].size;
  if (a[1].size < 3 * n || a[2].size < n || a[3].size < n || a[4].size < 3 * n || a[5].size < n)
    return point(kSentinel);
  for (int k : {1, 2, 3, 4, 5, 6})
    if (!all_points(a[k], a[k].size)) return give_up(fail);
  if (!is_point(a[7].value) || !tame(a, "aaaaaaar", 1e15)) return give_up(fail);
  constexpr double kPi = 3.141592, rd = kPi / 180.0;
  const Interval* x = a[0].data;
  Interval f = point(0);
  for (int i = 0; i < n; ++i) {
    const double c[3] = {a[1].data[3 * i].lo, a[1].data[3 * i + 1].lo, a[1].data[3 * i + 2].lo};
    const double r = a[2].data[i].lo, theta = std::min(a[3].data[i].lo, 360.0), S = a[6].data[i].lo;
    const double angle = a[5].data[i].lo + kEps;
    double ai = a[4].data[3 * i].lo + kEps, aj = a[4].data[3 * i + 1].lo + kEps, ak = a[4].data[3 * i + 2].lo + kEps;
    const double alen = std::sqrt(ai * ai + aj * aj + ak * ak);
    if (!(r > 0) || !(theta > 0) || S == 0 || !(alen >= kEps)) return give_up(fail);
    ai /= alen, aj /= alen, ak /= alen;
    // x' of the arc frame: the first row of the rotation by -angle applied to x - c.
    const double ang = rd * -angle, co = std::cos(ang), si = std::sin(ang), oc = 1 - co;
    const double row[3] = {co + ai * ai * oc, -ak * si + ai * aj * oc, aj * si + ak * ai * oc};
    Interval xp = point(0);
    Interval dist2 = point(0);
    for (int k = 0; k < 3; ++k) {
      const Interval d = sub(x[k], point(c[k]));
      xp = add(xp, scale(d, row[k]));
      dist2 = add(dist2, square(d));
    }
    if (xp.lo < kArcPlane * (r + 1) && xp.hi > -kArcPlane * (r + 1)) return give_up(fail);
    const Interval dist = sqrt_pos(dist2);
    const double dmin = std::max({0.0, dist.lo - r, r - dist.hi}) * (1 - 1e-12);
    const double dmax = (dist.hi + r) * (1 + 1e-12);
    f = add(f, field_bound(r * theta * rd, S, dmin, dmax, 0.5));
  }
  return sub(f, a[7].value);
}

}  // namespace hfx::lib::frep_forms
