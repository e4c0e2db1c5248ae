// hfDEllipsoid, the distance primitive iterated to convergence (the cones, tori and the
// cylinder of the family are written once over the value type in frep_primitives.h).
// Positive inside, about the Euclidean distance to the surface near it.
#include <cmath>

#include "kernels.h"

namespace hfx::lib::kern {
namespace {

bool delta(const Arg* a, double d[3]) {
  if (!is_point(a[0]) || !has(a[1], 3)) return false;
  for (int i = 0; i < 3; ++i) d[i] = a[0].data[i] - a[1].data[i];
  return true;
}

}  // namespace

// hfDEllipsoid(x, center, a, b, c): signed distance to the ellipsoid. The closest point is
// c + a^2 d/(t + a^2) (per axis) where t is a root of
// s(t) = p^2 q^2 r^2 - a^2 dx^2 q^2 r^2 - b^2 dy^2 p^2 r^2 - c^2 dz^2 p^2 q^2 (p = t + a^2, ...),
// found by Newton's method from t = 0 inside and t = max(a,b,c)|d| outside, as the original does
// (at most 128 steps, stop when |s| < 1e-6).
double d_ellipsoid(Arg* a, Status& s) {
  double d[3];
  if (!delta(a, d)) return kSentinel;
  const double ra = a[2].value, rb = a[3].value, rc = a[4].value;
  if (std::fabs(ra) < kEps || std::fabs(rb) < kEps || std::fabs(rc) < kEps) return kSentinel;
  const double a2 = ra * ra, b2 = rb * rb, c2 = rc * rc;
  const double a2u2 = a2 * d[0] * d[0], b2v2 = b2 * d[1] * d[1], c2w2 = c2 * d[2] * d[2];
  const double ur = d[0] / ra, vr = d[1] / rb, wr = d[2] / rc;
  const bool inside = ur * ur + vr * vr + wr * wr < 1.0;
  double t = 0;
  if (!inside) {  // start outside at max(a, b, c) |d| (signed max, as the original)
    double m = ra;
    if (rb > m) m = rb;
    if (rc > m) m = rc;
    t = m * std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  }
  for (int i = 0; i < 128; ++i) {
    const double p = t + a2, q = t + b2, r = t + c2;
    const double p2 = p * p, q2 = q * q, r2 = r * r;
    const double sv = p2 * q2 * r2 - a2u2 * q2 * r2 - b2v2 * p2 * r2 - c2w2 * p2 * q2;
    if (std::fabs(sv) < 1e-6) break;
    const double pq = p * q, pr = p * r, qr = q * r, pqr = p * q * r;
    const double ds = 2.0 * (pqr * (qr + pr + pq) - a2u2 * qr * (q + r) - b2v2 * pr * (p + r) - c2w2 * pq * (p + q));
    if (ds == 0 || std::isnan(ds)) break;  // a flat step: keep the current estimate
    t -= sv / ds;
  }
  const double* x = a[0].data;
  const double* c = a[1].data;
  const double den[3] = {t + a2, t + b2, t + c2};
  if (den[0] == 0 || den[1] == 0 || den[2] == 0)
    return s.error = "hfDEllipsoid: the distance iteration did not converge", 0;
  const double diff[3] = {(a2 * x[0] + t * c[0]) / den[0] - x[0], (b2 * x[1] + t * c[1]) / den[1] - x[1],
                          (c2 * x[2] + t * c[2]) / den[2] - x[2]};
  const double dist = std::sqrt(diff[0] * diff[0] + diff[1] * diff[1] + diff[2] * diff[2]);
  return inside ? dist : -dist;
}

}  // namespace hfx::lib::kern
