// Resolving the region a host samples: the box (given, or the object's bounds found by
// interval culling over every frame) and, when asked, the grid on it (a voxel size, or a
// resolution along the box's longest side), with each host's padding rule and a limit on
// points. One resolver for every host: hfx vdb, hfx mesh and hfx pov now; the C API, the
// Python package and the Blender add-on later.
//
//   hfx::RegionRequest req;
//   req.at = {0, 0, 0, 0.5};          // x[4] = 0.5 (every coordinate beyond x[3])
//   req.res = 256;                    // or req.voxel_size = 0.01; neither: the box alone
//   req.grid_pad_cells = 4;           // e.g. a narrow band's half width + 1
//   hfx::Region r = hfx::resolve_region(tape, req);   // throws hfx::RegionError
//   hfx::BoxRequest box = r.box();    // nx, ny, nz, x0, y0, z0, h for sample_box
//
// The steps, in order (each a field below, off by default unless said):
//   1. the box: `box` as given, else the union of find_bounds over `frames` (or `at` alone);
//      an unbounded frame stops the search: `fallback` if given, else an error; every frame
//      empty: an error;
//   2. found boxes only: a flat axis grows by `flat_margin` on each side, then every axis by
//      max(`margin_rel` * its size, `margin_min`);
//   3. the voxel size h: `voxel_size`, or the (step 2) box's longest side / `res`;
//   4. found boxes only: the box grows by `widen_cells` * h on each side (in model units);
//   5. the grid: `grid_pad_cells` whole cells beyond the box on every side (given boxes too),
//      ceil(size / h - 1e-9) + 1 + 2 * pad points per axis, at most `max_points_per_axis`.
// Errors say what is wrong and how to fix it, in the caller's words (`RegionMessages`).
#pragma once
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hfx/bounds.h"
#include "hfx/sampler.h"
#include "hfx/tape.h"

namespace hfx {

// The error messages, with placeholders: {object} (RegionRequest::object), {frame} (the
// label of the frame concerned, frame_labels; "" without labels), and for too_many_points
// {h} and {points} (std::to_string of the voxel size and of the point count, "%f"),
// {whole_points} (the point count as a whole number), {axis} (x, y or z), {axis_number}
// (1..3). The defaults are the CLI's (hfx vdb's) words; other hosts put theirs.
struct RegionMessages {
  std::string unbounded =
      "object '{object}' may reach the faces of the search box [-1000, 1000]^3{frame} (or intervals cannot bound "
      "it there); give the box with --bbox x0,y0,z0,x1,y1,z1";
  std::string empty = "object '{object}' is empty: F < 0 everywhere in [-1000, 1000]^3; nothing to sample";
  std::string too_many_points =
      "the voxel size {h} gives {points} points along {axis}; at most the limit: use a larger --voxel-size or a "
      "smaller --res";
};

struct RegionRequest {
  // 1. The box: given (lo < hi, finite), else found by interval culling.
  std::optional<std::array<double, 6>> box;  // x0, y0, z0, x1, y1, z1
  // The frames searched when no box is given: each every coordinate's value (as
  // BoundsRequest::at; x[1..3] ignored). Empty: the one frame `at`. The box found is the
  // union over the frames where the object is not empty, so a sequence shares one grid.
  std::vector<std::vector<double>> frames;
  std::vector<double> at;
  std::vector<std::string> frame_labels;  // per frame, for {frame} in messages (optional)
  BoundsRequest search;                   // the search box and depth; `at` is set per frame
  // A box used when the search finds the object unbounded (e.g. the model's own
  // `-- bounds:` comment); Region::source is then Fallback and steps 2 and 4 are skipped.
  std::optional<std::array<double, 6>> fallback;
  // Called after each frame's search with its bounds (a host reports them as it goes).
  std::function<void(std::size_t frame, const Bounds&)> on_bounds;

  // 2. Found boxes: growth (hfx vdb: flat_margin 0.5; hfx pov: margin_rel 0.02, margin_min
  // 1e-3, so that the surface never touches the contained_by box).
  double flat_margin = 0;  // a flat axis (size <= 0) grows by this on each side
  double margin_rel = 0, margin_min = 0;

  // 3. The grid: voxel_size, or res voxels along the longest side; neither: no grid (the
  // box alone, hfx pov).
  std::optional<double> voxel_size;
  std::optional<int> res;
  // 4. Found boxes: widened by this many voxels on each side before the points are counted
  // (hfx mesh: the narrow band's half width + 1, so the band around the surface fits).
  double widen_cells = 0;
  // 5. Whole cells of grid beyond the box on every side, given boxes too (hfx vdb: the
  // band + 1, so that a narrow band around a surface at the box's faces is whole).
  int grid_pad_cells = 0;
  long max_points_per_axis = 32768;

  int threads = 0;  // the bounds search's threads (0: all cores)
  std::string object = "object";  // the object's name, for {object}
  RegionMessages messages;
};

struct Region {
  enum Source { Given, Found, Fallback };
  Source source = Given;
  bool automatic() const { return source != Given; }  // not given: found (or the fallback)
  // The box after steps 1, 2 and 4 (what a host reports, e.g. as metadata or contained_by).
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  // The grid (when a voxel size or a resolution was asked for): points per axis, voxel size,
  // and the position of point (0,0,0) (lo - grid_pad_cells * h).
  bool has_grid = false;
  int n[3] = {0, 0, 0};
  double h = 0;
  double origin[3] = {0, 0, 0};
  // Bounds of the search (status Found: the union before step 2; Unbounded: the unbounded
  // frame's); frames_searched counts the frames looked at.
  Bounds bounds;
  std::size_t frames_searched = 0;
  // One line for users: the Bounds line of a found box, else how the box was chosen.
  std::string description;

  // The grid as a sample_box request (nx..nz, x0..z0, h; set `at` and `threads` yourself).
  BoxRequest box() const;
};

// What went wrong, with a message from RegionMessages (or, for a bad request, one naming the
// field). The host maps kind to its own exit code or exception.
struct RegionError : std::runtime_error {
  enum Kind { BadRequest, Unbounded, Empty, TooManyPoints };
  Kind kind;
  RegionError(Kind k, const std::string& message) : std::runtime_error(message), kind(k) {}
};

Region resolve_region(const std::shared_ptr<const Tape>& tape, const RegionRequest& request);

}  // namespace hfx
