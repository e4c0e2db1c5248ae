// F and the attributes baked to 16-bit df3 files for models POV-Ray functions cannot hold
// (native calls, data-dependent loops, very large models). The box sampler evaluates the
// grid (interval culling, pruned tapes, TBB threads); this file only stores what it hands
// over. POV-Ray reads a df3 over [0,1)^3 with sample i at i/N and wraps between the last and
// the first sample, so the grid carries a border of two samples beyond the box on each side.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>

#include "hfx/color.h"
#include "hfx/povray.h"
#include "hfx/sampler.h"

namespace hfx::pov {
namespace {

constexpr int kPad = 2;

// Outside points take the mean of their filled 6-neighbours, a few layers deep, so that
// trilinear lookups at the surface do not mix in the zeros hfx gives outside.
void dilate(std::vector<float>& v, std::vector<uint8_t> filled, int nx, int ny, int nz, int layers) {
  for (int l = 0; l < layers; ++l) {
    std::vector<uint8_t> next = filled;
    std::vector<float> out = v;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          size_t p = (static_cast<size_t>(k) * ny + j) * nx + i;
          if (filled[p]) continue;
          double sum = 0;
          int cnt = 0;
          const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
          for (const auto& o : d) {
            int a = i + o[0], b = j + o[1], c = k + o[2];
            if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
            size_t q = (static_cast<size_t>(c) * ny + b) * nx + a;
            if (filled[q]) sum += v[q], ++cnt;
          }
          if (cnt) out[p] = static_cast<float>(sum / cnt), next[p] = 1;
        }
    v.swap(out);
    filled.swap(next);
  }
}

}  // namespace

void write_df3(const std::string& path, int nx, int ny, int nz, const std::vector<float>& values,
               std::vector<std::unique_ptr<AtomicFile>>* pending) {
  if (nx < 1 || ny < 1 || nz < 1 || nx > 65535 || ny > 65535 || nz > 65535)
    throw PovError("df3: a grid of " + std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz) +
                   " points cannot be stored (1..65535 per axis)");
  std::string data;
  data.reserve(6 + values.size() * 2);
  auto put16 = [&](unsigned v) {
    data.push_back(static_cast<char>((v >> 8) & 0xff));
    data.push_back(static_cast<char>(v & 0xff));
  };
  put16(nx), put16(ny), put16(nz);
  for (float f : values) {
    double c = std::isnan(f) ? 0.0 : std::clamp(static_cast<double>(f), 0.0, 1.0);
    put16(static_cast<unsigned>(std::lround(c * 65535.0)));
  }
  if (!pending) return write_file_atomic(path, data);
  try {
    auto file = std::make_unique<AtomicFile>(path);
    file->stream().write(data.data(), static_cast<std::streamsize>(data.size()));
    file->prepare();
    pending->push_back(std::move(file));
  } catch (const FileError& e) {
    throw PovWriteError(e.what());
  }
}

namespace {

// The baked grid: F, the attributes, and what each point is.
struct Grid {
  int n[3];
  size_t total;
  int sd;                        // attributes per point
  std::vector<float> f, s;       // s: sd values a point
  std::vector<uint8_t> error;    // 1: a runtime error there
  std::vector<uint8_t> filled;   // 1: inside, attributes evaluated
  std::vector<uint8_t> culled;   // 1: in a block intervals proved empty, 2: full
  size_t at(int i, int j, int k) const { return (static_cast<size_t>(k) * n[1] + j) * n[0] + i; }
};

// The box sampler's blocks stored into the grid.
BoxResult sample_grid(const std::shared_ptr<const Tape>& tape, const Df3Request& req, const Df3Bake& out, Grid& g) {
  g.f.assign(g.total, 0.0f);
  g.s.assign(g.total * g.sd, 0.0f);
  g.error.assign(g.total, 0);
  g.filled.assign(g.total, 0);
  g.culled.assign(g.total, 0);
  BoxRequest br;
  br.nx = g.n[0], br.ny = g.n[1], br.nz = g.n[2];
  br.x0 = out.origin[0], br.y0 = out.origin[1], br.z0 = out.origin[2];
  br.h = out.h;
  br.at = req.at;
  br.attributes = g.sd > 0;
  br.threads = req.threads;
  br.cancel = req.cancel;
  const int sd = g.sd;
  return sample_box(tape, br, [&](const BoxBlock& b) {
    for (int c = 0; c < b.nk; ++c)
      for (int bb = 0; bb < b.nj; ++bb)
        for (int a = 0; a < b.ni; ++a) {
          const size_t p = g.at(b.i0 + a, b.j0 + bb, b.k0 + c);
          if (b.kind != BoxBlockKind::Evaluated) {
            g.f[p] = b.value;
            g.culled[p] = b.kind == BoxBlockKind::Empty ? 1 : 2;
            continue;
          }
          const size_t q = (static_cast<size_t>(c) * b.nj + bb) * b.ni + a;
          if (b.error && b.error[q]) {
            g.error[p] = 1;
            continue;
          }
          g.f[p] = b.f[q];
          if (b.s && b.f[q] > 0) {
            g.filled[p] = 1;
            for (int m = 0; m < sd; ++m) g.s[p * sd + m] = b.s[q * sd + m];
          }
        }
  });
}

// The steepest slope across the surface between neighbouring samples, and the largest |F|.
void surface_slope(const Grid& g, double h, double& slope, double& fmax) {
  slope = 0, fmax = 0;
  for (int k = 0; k + 1 < g.n[2]; ++k)
    for (int j = 0; j + 1 < g.n[1]; ++j)
      for (int i = 0; i + 1 < g.n[0]; ++i) {
        const size_t p = g.at(i, j, k);
        if (g.error[p]) continue;
        fmax = std::max(fmax, static_cast<double>(std::fabs(g.f[p])));
        const size_t nb[3] = {p + 1, p + g.n[0], p + static_cast<size_t>(g.n[0]) * g.n[1]};
        for (size_t q : nb)
          if (!g.error[q] && (g.f[p] > 0) != (g.f[q] > 0))
            slope = std::max(slope, std::fabs(static_cast<double>(g.f[q] - g.f[p])) / h);
      }
}

// Culled blocks carry only the interval bound nearest zero; stored as is it would make
// steps (steep for POV-Ray's max_gradient). Their points get values continued from the
// evaluated neighbours at the surface's slope, keeping the proven sign, band/slope deep.
void continue_culled(Grid& g, double slope, double h, double band) {
  std::vector<uint8_t> known(g.total);
  for (size_t p = 0; p < g.total; ++p) known[p] = g.culled[p] == 0 && !g.error[p];
  const int passes = 2 * static_cast<int>(std::ceil(band / (slope * h))) + 4;
  const long sx = 1, sy = g.n[0], sz = static_cast<long>(g.n[0]) * g.n[1];
  // 26 neighbours, each step as long as it is (a chamfer distance within ~8% of the
  // Euclidean one), so the continued field is about as steep as the surface in every direction.
  struct Nb {
    long off;
    int d[3];
    double len;
  };
  std::vector<Nb> nbs;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz)
          nbs.push_back({dx * sx + dy * sy + dz * sz, {dx, dy, dz}, std::sqrt(double(dx * dx + dy * dy + dz * dz))});
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<float> next = g.f;
    std::vector<uint8_t> kn = known;
    bool changed = false;
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) {
          const size_t p = g.at(i, j, k);
          if (!g.culled[p]) continue;  // evaluated points keep their values
          const bool empty = g.culled[p] == 1;
          double best = empty ? -1e300 : 1e300;
          bool any = false;
          const int c[3] = {i, j, k};
          for (const Nb& nb : nbs) {
            bool inside = true;
            for (int ax = 0; ax < 3; ++ax) inside = inside && c[ax] + nb.d[ax] >= 0 && c[ax] + nb.d[ax] < g.n[ax];
            if (!inside) continue;
            const size_t q = static_cast<size_t>(static_cast<long>(p) + nb.off);
            if (!known[q]) continue;
            any = true;
            const double step = slope * h * nb.len;
            best = empty ? std::max(best, g.f[q] - step) : std::min(best, g.f[q] + step);
          }
          if (!any) continue;
          // Only the sign is proven there: the interval bound itself would leave steps.
          const double tiny = 1e-4 * band;
          const double v = empty ? std::clamp(best, -band, -tiny) : std::clamp(best, tiny, band);
          // Shortest chamfer paths win: a value only moves towards the surface's side.
          if (known[p] && (empty ? v <= g.f[p] : v >= g.f[p])) continue;
          next[p] = static_cast<float>(v);
          kn[p] = 1;
          changed = true;
        }
    g.f.swap(next);
    known.swap(kn);
    if (!changed) break;
  }
  // Beyond that depth the continued values have reached the clamp: the rest is flat.
  for (size_t p = 0; p < g.total; ++p)
    if (g.culled[p] && !known[p]) g.f[p] = static_cast<float>(g.culled[p] == 1 ? -band : band);
}

// max_gradient: the largest slope of the field POV-Ray sees, the trilinear interpolation
// of the stored (16-bit) samples. Inside a cell df/dx is bilinear in (y, z) and constant
// along x (likewise df/dy, df/dz), so |grad f|^2 is convex along every axis-parallel line
// and takes its maximum at a corner, where the gradient is the three cell edges' differences
// there over h. Secants between neighbouring samples alone miss that where steep edges of
// different axes meet, and POV-Ray found such slopes ("may contain holes"). The field is
// flat at +-band beyond the band, so only cells near it count.
double trilinear_max_gradient(const Grid& g, const std::vector<float>& fs, double band, double h) {
  double gq = 0;
  const double unit = 2 * band / 65535.0;
  auto q16 = [&](int i, int j, int k) {
    return static_cast<double>(std::lround(std::clamp(double(fs[g.at(i, j, k)]), 0.0, 1.0) * 65535.0));
  };
  for (int k = 0; k + 1 < g.n[2]; ++k)
    for (int j = 0; j + 1 < g.n[1]; ++j)
      for (int i = 0; i + 1 < g.n[0]; ++i) {
        double v[2][2][2];
        for (int c = 0; c < 8; ++c) v[c & 1][(c >> 1) & 1][c >> 2] = q16(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
        for (int c = 0; c < 8; ++c) {
          const int a = c & 1, b = (c >> 1) & 1, e = c >> 2;
          const double dx = v[1][b][e] - v[0][b][e], dy = v[a][1][e] - v[a][0][e], dz = v[a][b][1] - v[a][b][0];
          gq = std::max(gq, std::sqrt(dx * dx + dy * dy + dz * dz) * unit / h);
        }
      }
  return gq;
}

// The attributes, dilated off the surface and scaled to their range, then the colour
// (converted to POV-Ray's linear space by OCIO here: exact, any conversion) and opacity.
void write_attributes(const Grid& g, const Df3Request& req, Df3Bake& out,
                      const std::function<std::string(const std::string&)>& file_of,
                      const std::function<std::string(const std::string&)>& path_of) {
  const size_t total = g.total;
  const int sd = g.sd;
  auto write = [&](const std::string& name, const std::vector<float>& v, double scale, double bias) {
    write_df3(path_of(file_of(name)), g.n[0], g.n[1], g.n[2], v, req.pending);
    out.channels.push_back({name, file_of(name), scale, bias});
  };
  std::vector<std::vector<float>> attr(sd, std::vector<float>(total));
  for (int m = 0; m < sd; ++m) {
    for (size_t p = 0; p < total; ++p) attr[m][p] = g.s[p * sd + m];
    dilate(attr[m], g.filled, g.n[0], g.n[1], g.n[2], 3);
  }
  for (int m = 0; m < sd; ++m) {
    float lo = 0, hi = 0;
    bool any = false;
    for (size_t p = 0; p < total; ++p)
      if (g.filled[p]) {
        lo = any ? std::min(lo, attr[m][p]) : attr[m][p];
        hi = any ? std::max(hi, attr[m][p]) : attr[m][p];
        any = true;
      }
    double scale = hi > lo ? hi - lo : 1.0;
    std::vector<float> v(total);
    for (size_t p = 0; p < total; ++p) v[p] = static_cast<float>((attr[m][p] - lo) / scale);
    // value = sample * scale + lo  ==  (sample - bias) * scale with bias = -lo / scale
    write("s" + std::to_string(m + 1), v, scale, -lo / scale);
  }
  if (req.color[0] >= 0) {
    std::vector<float> rgb(total * 3);
    for (size_t p = 0; p < total; ++p)
      for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = attr[req.color[c]][p];
    if (req.to_linear && !req.to_linear->is_noop()) req.to_linear->apply(rgb.data(), total);
    const char* names[3] = {"r", "g", "b"};
    for (int c = 0; c < 3; ++c) {
      std::vector<float> v(total);
      for (size_t p = 0; p < total; ++p) v[p] = rgb[p * 3 + c];
      write(names[c], v, 1, 0);
    }
  }
  if (req.opacity >= 0) {
    std::vector<float> v(total);
    for (size_t p = 0; p < total; ++p) v[p] = static_cast<float>(1.0 - std::clamp(attr[req.opacity][p], 0.0f, 1.0f));
    write("t", v, 1, 0);
  }
}

}  // namespace

Df3Bake bake_df3(const std::shared_ptr<const Tape>& tape, const Df3Request& req) {
  Df3Bake out;
  double side = 0;
  for (int a = 0; a < 3; ++a) side = std::max(side, req.hi[a] - req.lo[a]);
  const int res = std::clamp(req.res, 8, 2048);
  const double h = side / (res - 1);
  Grid g;
  for (int a = 0; a < 3; ++a) {
    g.n[a] = static_cast<int>(std::ceil((req.hi[a] - req.lo[a]) / h - 1e-9)) + 1 + 2 * kPad;
    out.n[a] = g.n[a];
    out.origin[a] = req.lo[a] - kPad * h;
  }
  out.h = h;
  g.total = static_cast<size_t>(g.n[0]) * g.n[1] * g.n[2];
  g.sd = tape->s_dim;
  out.points = static_cast<long>(g.total);
  BoxResult r = sample_grid(tape, req, out, g);
  out.errors = r.stats.errors;
  out.first_error = r.first_error;

  // The signed field: clamped to +-band around the surface, band = 6 cells of the steepest
  // surface gradient, so 16 bits resolve the part the isosurface uses.
  double slope, fmax;
  surface_slope(g, h, slope, fmax);
  double band = slope > 0 ? 6 * h * slope : std::max(fmax, 1.0);
  if (fmax > 0) band = std::min(band, fmax);
  if (!(band > 0)) band = 1;
  if (slope > 0) continue_culled(g, slope, h, band);
  std::vector<float> fs(g.total);
  for (size_t p = 0; p < g.total; ++p) {
    double v = g.error[p] ? -band : std::clamp(static_cast<double>(g.f[p]), -band, band);
    fs[p] = static_cast<float>(0.5 + 0.5 * v / band);
  }
  const double gq = trilinear_max_gradient(g, fs, band, h);
  out.max_gradient = gq > 0 ? 1.01 * gq : 1;  // 1%: POV-Ray's float arithmetic
  out.band = band;

  auto file_of = [&](const std::string& ch) { return req.stem + "_" + ch + ".df3"; };
  auto path_of = [&](const std::string& file) { return req.dir.empty() ? file : req.dir + "/" + file; };
  if (req.cancel && req.cancel->load(std::memory_order_relaxed)) throw Cancelled();
  write_df3(path_of(file_of("f")), g.n[0], g.n[1], g.n[2], fs, req.pending);
  out.channels.push_back({"f", file_of("f"), 2 * band, 0.5});
  write_attributes(g, req, out, file_of, path_of);
  return out;
}

}  // namespace hfx::pov
