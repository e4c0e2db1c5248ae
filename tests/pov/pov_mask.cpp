// The silhouette hfx computes for an orthographic view of a box: a pixel is inside when F > 0
// (without a runtime error) anywhere on the ray through its centre within the box, sampled
// along the ray at a fifth of the pixel size. Writes a PGM (255 inside). Used by tests/pov/*.
//
//   hfx_pov_mask MODEL x0,x1,y0,y1,z0,z1 WIDTH HEIGHT out.pgm [t] [--camera C R U D] [--a A]
//
// Without --camera the view looks down +z (camera on the -z side, POV-Ray's default
// orientation) and the image spans x0..x1 (square pixels, centred on the box in y). With
// --camera the pixel (col, row) is the ray from C + ((col+.5)/W - .5) R + (.5 - (row+.5)/H) U
// along D, as POV-Ray's `camera { orthographic location C right R up U direction D }` shoots
// it; each of C R U D is "x,y,z". t is x[4] of a 4-D model; --a gives a[] ("v1,v2,...").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <vector>

#include "hfx/batch.h"
#include "hfx/compile.h"
#include "hfx/program.h"

namespace {

bool parse3(const char* s, double v[3]) { return std::sscanf(s, "%lf,%lf,%lf", &v[0], &v[1], &v[2]) == 3; }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::cerr << "usage: hfx_pov_mask MODEL x0,x1,y0,y1,z0,z1 WIDTH HEIGHT out.pgm [t] [--camera C R U D] [--a A]\n";
    return 2;
  }
  std::vector<hfx::Diagnostic> diags;
  auto prog = hfx::Program::parse_file(argv[1], diags);
  if (!prog) {
    std::cerr << "cannot parse " << argv[1] << "\n";
    return 1;
  }
  double b[6];
  if (std::sscanf(argv[2], "%lf,%lf,%lf,%lf,%lf,%lf", &b[0], &b[1], &b[2], &b[3], &b[4], &b[5]) != 6) return 2;
  const int w = std::atoi(argv[3]), h = std::atoi(argv[4]);
  double t = 0;
  bool camera = false;
  double C[3], R[3], U[3], D[3];
  std::vector<double> a_values;
  for (int i = 6; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--camera") && i + 4 < argc) {
      if (!parse3(argv[i + 1], C) || !parse3(argv[i + 2], R) || !parse3(argv[i + 3], U) || !parse3(argv[i + 4], D))
        return 2;
      camera = true;
      i += 4;
    } else if (!std::strcmp(argv[i], "--a") && i + 1 < argc) {
      for (const char* p = argv[++i]; *p;) {
        char* end;
        a_values.push_back(std::strtod(p, &end));
        p = *end == ',' ? end + 1 : end;
        if (end == p && *p) return 2;
      }
    } else {
      t = std::atof(argv[i]);
    }
  }
  if (!camera) {  // down +z over x0..x1, centred in y
    const double side = b[1] - b[0];
    const double cy = (b[2] + b[3]) / 2;
    const double Cz[3] = {(b[0] + b[1]) / 2, cy, b[4] - 1}, Rz[3] = {side, 0, 0},
                 Uz[3] = {0, side * h / w, 0}, Dz[3] = {0, 0, 1};
    std::copy(Cz, Cz + 3, C), std::copy(Rz, Rz + 3, R), std::copy(Uz, Uz + 3, U), std::copy(Dz, Dz + 3, D);
  }
  hfx::CompileOptions opt;
  int obj = prog->default_object();
  opt.a = a_values;
  opt.a.resize(prog->objects()[obj].a_dim, 0.0);
  auto tape = hfx::compile(*prog, obj, opt, diags);
  if (!tape) return 1;

  const double dn = std::sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2]);
  for (double& d : D) d /= dn;
  const double px = std::sqrt(R[0] * R[0] + R[1] * R[1] + R[2] * R[2]) / w;
  const double step = px / 5;  // thin slivers along the ray are not missed
  std::vector<unsigned char> mask(static_cast<size_t>(w) * h, 0);
  hfx::BatchEvaluator<double> batch(tape);
  std::vector<std::vector<double>> x(tape->x_dim);
  std::vector<double> f;
  std::vector<int32_t> err;
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const double u = (col + 0.5) / w - 0.5, v = 0.5 - (row + 0.5) / h;
      double o[3];
      for (int k = 0; k < 3; ++k) o[k] = C[k] + u * R[k] + v * U[k];
      // The ray's stretch inside the box (slabs).
      double t0 = -1e300, t1 = 1e300;
      for (int k = 0; k < 3; ++k) {
        const double lo = b[2 * k], hi = b[2 * k + 1];
        if (std::fabs(D[k]) < 1e-15) {
          if (o[k] < lo || o[k] > hi) t0 = 1, t1 = 0;
          continue;
        }
        double ta = (lo - o[k]) / D[k], tb = (hi - o[k]) / D[k];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
      }
      if (!(t1 >= t0)) continue;
      const size_t n = static_cast<size_t>(std::floor((t1 - t0) / step)) + 1;
      for (auto& c : x) c.assign(n, 0.0);
      if (tape->x_dim > 3) std::fill(x[3].begin(), x[3].end(), t);
      for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) x[k][i] = o[k] + (t0 + i * step) * D[k];
      std::vector<const double*> xs;
      for (auto& c : x) xs.push_back(c.data());
      f.resize(n);
      err.resize(n);
      batch.eval(n, xs.data(), nullptr, f.data(), nullptr, err.data());
      for (size_t i = 0; i < n; ++i)
        if (err[i] == hfx::kBatchOk && f[i] > 0) {
          mask[static_cast<size_t>(row) * w + col] = 255;
          break;
        }
    }
  std::ofstream out(argv[5], std::ios::binary);
  out << "P5\n" << w << " " << h << "\n255\n";
  out.write(reinterpret_cast<const char*>(mask.data()), static_cast<std::streamsize>(mask.size()));
  return out ? 0 : 1;
}
