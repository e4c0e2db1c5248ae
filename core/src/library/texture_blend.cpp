// hfA_Union's batched kernel, written out (the scalar hfA_Union, Lerp, Cerp, Spline, the
// lookup tables and Gradient are written once over the value type in texture_colours.h,
// texture_tables.h and texture_math.h).
#include <cmath>

#include "lanes.h"
#include "texture.h"

namespace hfx::lib::tex {

// hfA_Union over lanes, written out (it is the call textured models make most, five times
// per point in Fig. 8's example): the same arithmetic as union_attr, lane by lane, without
// the per-lane argument arrays. Parameters "rrwaar": in = f1, f2, c1[], c2[], mode.
void union_attr_lanes(const LaneCall& c) {
  const int no = c.sizes[2], n1 = c.sizes[3], n2 = c.sizes[4];
  const double *const *f1 = c.in, *const *f2 = c.in + 1;
  const double* const* c1 = c.in + 2;
  const double* const* c2 = c1 + n1;
  const double* mode_in = c.in[2 + n1 + n2];
  double* const* out = c.out;
  const int n_c1 = no < n1 ? no : n1, n_c2 = no < n2 ? no : n2, n_both = n_c1 < n2 ? n_c1 : n2;
  for (int i = 0; i < c.n; ++i) {
    const double a = (*f1)[i], b = (*f2)[i];
    const double u = a + b + std::hypot(a, b);
    if (u > -kEps) {
      const bool in1 = a >= 0, in2 = b >= 0;
      if (in1 && !in2) {
        for (int k = 0; k < n_c1; ++k) out[k][i] = c1[k][i];
      } else if (in2 && !in1) {
        for (int k = 0; k < n_c2; ++k) out[k][i] = c2[k][i];
      } else if (const double m = mode_in[i]; std::fabs(m) < 1e6) {
        const long mode = std::lround(m);
        if (mode == 0) {
          for (int k = 0; k < n_c1; ++k) out[k][i] = c1[k][i];
        } else if (mode == 1) {
          for (int k = 0; k < n_c2; ++k) out[k][i] = c2[k][i];
        } else if (mode >= 2 && mode <= 5) {
          for (int k = 0; k < n_both; ++k) {
            const double p = c1[k][i], q = c2[k][i];
            out[k][i] = mode == 2 ? p + q : mode == 3 ? fmin_ab(p, q) : mode == 4 ? fmax_ab(p, q) : p - q;
          }
        }
      }
    }
    bool nan = std::isnan(u);
    for (int k = 0; k < no; ++k) nan = nan || std::isnan(out[k][i]);
    c.result[i] = nan ? 0.0 : u;
    c.error[i] = nan ? kTextureNaN : nullptr;
  }
}

}  // namespace hfx::lib::tex
