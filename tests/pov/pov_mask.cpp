// The silhouette hfx computes for an orthographic view down -z (camera on the -z side looking
// toward +z, POV-Ray's default orientation): a pixel is inside when F > 0 anywhere on the
// column through its centre within the box's z range, sampled by the box sampler on a grid
// with the pixel size as spacing. Writes a PGM (255 inside). Used by tests/pov/*.sh.
//
//   hfx_pov_mask MODEL x0,x1,y0,y1,z0,z1 WIDTH HEIGHT out.pgm [t]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "hfx/compile.h"
#include "hfx/program.h"
#include "hfx/sampler.h"

int main(int argc, char** argv) {
  if (argc < 6) {
    std::cerr << "usage: hfx_pov_mask MODEL x0,x1,y0,y1,z0,z1 WIDTH HEIGHT out.pgm [t]\n";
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
  hfx::CompileOptions opt;
  int obj = prog->default_object();
  opt.a.resize(prog->objects()[obj].a_dim, 0.0);
  auto tape = hfx::compile(*prog, obj, opt, diags);
  if (!tape) return 1;
  // The grid is kSub times finer than the pixels (thin slivers along z are not missed);
  // columns at pixel centres are those with i % kSub == kSub / 2.
  constexpr int kSub = 5;
  hfx::BoxRequest req;
  const double px = (b[1] - b[0]) / w;  // square pixels: the image spans x0..x1
  req.h = px / kSub;
  req.nx = w * kSub, req.ny = h * kSub;
  req.x0 = b[0] + req.h / 2;
  req.y0 = (b[2] + b[3]) / 2 - px * h / 2 + req.h / 2;
  req.z0 = b[4];
  req.nz = static_cast<int>(std::ceil((b[5] - b[4]) / req.h)) + 1;
  req.at.assign(tape->x_dim, 0.0);
  if (argc > 6 && tape->x_dim > 3) req.at[3] = std::atof(argv[6]);
  std::vector<unsigned char> mask(static_cast<size_t>(w) * h, 0);
  hfx::sample_box(tape, req, [&](const hfx::BoxBlock& blk) {
    for (int k = 0; k < blk.nk; ++k)
      for (int j = 0; j < blk.nj; ++j)
        for (int i = 0; i < blk.ni; ++i) {
          bool in = blk.kind == hfx::BoxBlockKind::Full ||
                    (blk.kind == hfx::BoxBlockKind::Evaluated && blk.f[(k * blk.nj + j) * blk.ni + i] > 0 &&
                     !(blk.error && blk.error[(k * blk.nj + j) * blk.ni + i]));
          if (!in) continue;
          const int gi = blk.i0 + i, gj = blk.j0 + j;
          if (gi % kSub != kSub / 2 || gj % kSub != kSub / 2) continue;
          // Row 0 is the top of the image (largest y).
          size_t p = static_cast<size_t>(h - 1 - gj / kSub) * w + gi / kSub;
          mask[p] = 255;  // racing writes all store the same value
        }
  });
  std::ofstream out(argv[5], std::ios::binary);
  out << "P5\n" << w << " " << h << "\n255\n";
  out.write(reinterpret_cast<const char*>(mask.data()), static_cast<std::streamsize>(mask.size()));
  return out ? 0 : 1;
}
