// Region sampling for every host: a quadtree of tiles over a 2-D slice or an octree of
// blocks over a 3-D box, interval culling of empty and full tiles, tapes pruned per tile,
// batch evaluation at the leaves, tiles spread over TBB threads.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hfx/progress.h"
#include "hfx/source.h"
#include "hfx/tape.h"

namespace hfx {

struct SliceRequest {
  int width = 512, height = 512;
  double u0 = -10, u1 = 10, v0 = -10, v1 = 10;  // pixel centres span [u0,u1] x [v0,v1] cells
  int axis_u = 0, axis_v = 1;                    // 0-based coordinates along the image's columns and rows
  std::vector<double> at;                        // every coordinate's value (the u and v entries are ignored)
  std::vector<double> s_in;                      // initial s[] (empty: zeros)
  bool attributes = false;                       // compute s[] at inside pixels (no culling of full tiles)
  int threads = 0;                               // 0: all cores (an arena of the sampler's own)
  const std::atomic<bool>* cancel = nullptr;     // set: sample_slice throws hfx::Cancelled
};

struct SliceStats {
  long inside = 0;   // pixels with F > 0
  long tiles = 0;    // tiles evaluated with intervals
  long culled = 0;   // tiles decided by their interval alone
  long leaves = 0;   // tiles evaluated point by point
  double tape_mean = 0;  // mean length of the pruned tapes at the leaves
  long errors = 0;   // pixels whose evaluation raised a runtime error
  double eval_ms = 0;    // sampling time
};

struct Slice {
  int width = 0, height = 0, s_dim = 0;
  std::vector<float> f;        // row 0 at the top (largest v); culled pixels hold a value of the right sign
  std::vector<float> s;        // width * height * s_dim, zeros outside and at errors
  std::vector<uint8_t> error;  // 1 where a runtime error stopped the pixel
  std::string first_error;     // the message of the first such pixel (row-major order)
  SourceLoc first_error_loc;
  SliceStats stats;
};

Slice sample_slice(const std::shared_ptr<const Tape>& tape, const SliceRequest& request);

// ---- 3-D boxes -------------------------------------------------------------------------
// A regular, vertex-centred grid of nx*ny*nz points: point (i,j,k) is at
// (x0 + i*h, y0 + j*h, z0 + k*h) on the coordinates axis[0], axis[1], axis[2]; every other
// coordinate of the tape is fixed at `at` (so a 4-D model is sampled at a given time).
struct BoxRequest {
  int nx = 64, ny = 64, nz = 64;
  double x0 = 0, y0 = 0, z0 = 0;  // position of point (0,0,0)
  double h = 1;                   // voxel size: the spacing of points along every axis
  int axis[3] = {0, 1, 2};        // 0-based coordinates along i, j, k
  std::vector<double> at;         // every coordinate's value (the axis entries are ignored)
  std::vector<double> s_in;       // initial s[] (empty: zeros)
  bool attributes = false;        // compute s[] at inside points (no culling of full blocks);
                                  // without, only F: the geometry tape (compile.h) is sampled
  int threads = 0;                // 0: all cores (an arena of the sampler's own)
  const std::atomic<bool>* cancel = nullptr;  // set: sample_box throws hfx::Cancelled (checked
                                              // at every octree node)
  // Narrow bands (hfx vdb's level set). margin: a node's interval (and its pruned tape) covers
  // `margin` points beyond every face, so a culled block has F of one sign at least that far
  // around it. apron (0..margin): evaluated blocks carry F also on `apron` points beyond
  // every face (points outside the grid included), for gradients without neighbour lookups.
  int margin = 0;
  int apron = 0;
  // Blocks are culled only where the interval proves |F| > band (F < -band or F > band), so
  // every point with |F| <= band is evaluated (POV-Ray's clamped isosurface function).
  double band = 0;
  // Only the octree nodes that meet the index range [region_lo, region_hi) (per axis i, j, k)
  // are visited; the rest of the grid gives no blocks. The octree, its culling and its pruned
  // tapes stay the whole grid's, so every block reported is exactly the whole grid's block
  // (hfx vdb's tiles). A culled block may reach beyond the range; evaluated blocks are whole
  // leaves. Default: the whole grid.
  int region_lo[3] = {0, 0, 0};
  int region_hi[3] = {INT32_MAX, INT32_MAX, INT32_MAX};

  // n points per axis with the corners of the grid at lo and hi (h = (hi - lo) / (n - 1)).
  static BoxRequest cube(double lo, double hi, int n);
};

// A finished block of the octree. Block origins are multiples of kBoxLeaf in index space
// (blocks of kBoxLeaf^3 points match OpenVDB leaves); blocks at the far faces of the grid
// are clipped. Culled blocks may be larger than a leaf and carry no per-point arrays.
inline constexpr int kBoxLeaf = 8;
inline constexpr int kMaxApron = 4;  // BoxRequest::apron's limit
enum class BoxBlockKind { Evaluated, Empty, Full };
struct BoxBlock {
  int i0 = 0, j0 = 0, k0 = 0;  // first point of the block
  int ni = 0, nj = 0, nk = 0;  // its size in points
  BoxBlockKind kind = BoxBlockKind::Evaluated;
  // Empty/Full: the interval proves F < -band (resp. F > band) at every point without any
  // possible runtime error; `value` is the bound nearest zero (F.hi resp. F.lo), clamped to +-1e30.
  float value = 0;
  // Evaluated only (nullptr otherwise); point (i0+a, j0+b, k0+c) is at p = (c*nj + b)*ni + a,
  // or with an apron at p = ((c+apron)*(nj+2*apron) + b+apron)*(ni+2*apron) + a+apron for
  // a in [-apron, ni+apron) and so on (the apron's points are not counted in the stats).
  int apron = 0;
  const float* f = nullptr;          // F, 0 at errors
  const float* s = nullptr;          // s[p*s_dim + m]; nullptr unless attributes and s_dim > 0
  const uint8_t* error = nullptr;    // 1 where a runtime error stopped the point
  int s_dim = 0;
};

struct BoxStats {
  long inside = 0;       // points with F > 0 (culled full blocks included)
  long blocks = 0;       // octree nodes evaluated with intervals
  long culled = 0;       // nodes decided by their interval alone
  long leaves = 0;       // nodes evaluated point by point
  double tape_mean = 0;  // mean length of the pruned tapes at the leaves
  long errors = 0;       // points whose evaluation raised a runtime error
  double eval_ms = 0;    // sampling time (callbacks included)
};

struct BoxResult {
  BoxStats stats;
  std::string first_error;  // message of the first error point in (k, j, i) order
  SourceLoc first_error_loc;
};

// Called once per block, concurrently from TBB worker threads: it must be thread-safe. The
// arrays are valid only during the call. Every grid point lies in exactly one block; blocks
// arrive in no particular order. The callback must not wait on TBB work of its own (a
// waiting thread may run another block with the buffers the current one points into).
using BoxCallback = std::function<void(const BoxBlock&)>;

// Sparse output: the dense grid is never allocated.
BoxResult sample_box(const std::shared_ptr<const Tape>& tape, const BoxRequest& request, const BoxCallback& block);

// Dense output for tests and small grids: point (i,j,k) at (k*ny + j)*nx + i.
struct BoxGrid {
  int nx = 0, ny = 0, nz = 0, s_dim = 0;
  std::vector<float> f;        // culled points hold the block's value (the right sign)
  std::vector<float> s;        // points * s_dim, zeros outside, at errors and in culled blocks
  std::vector<uint8_t> error;  // 1 where a runtime error stopped the point
  std::string first_error;
  SourceLoc first_error_loc;
  BoxStats stats;
};
BoxGrid sample_box_dense(const std::shared_ptr<const Tape>& tape, const BoxRequest& request);

}  // namespace hfx
