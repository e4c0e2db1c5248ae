// Moving mesh vertices onto the model's surface F = 0: a few Newton steps along the
// gradient (p <- p - F grad F / |grad F|^2, the gradient by forward differences), in double
// precision on all cores. The polygoniser's vertices lie on its sampled level set, up to
// about half a voxel off a curved surface; after this they lie on the model's own surface
// wherever F is smooth.
//
//   hfx::mesh::ProjectRequest req;
//   req.max_step = 0.5 * voxel_size;     // never move a vertex farther than this per step
//   req.at.assign(tape->x_dim, 0.0);
//   hfx::mesh::ProjectResult r = hfx::mesh::project_to_surface(tape, mesh.points, req);
//
// A step is kept only when it decreases |F|; points where F or the gradient fails (runtime
// errors, a zero gradient) stay where they are. Faces are not touched.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "hfx/progress.h"
#include "hfx/tape.h"

namespace hfx::mesh {

struct ProjectRequest {
  double max_step = 0;      // the largest move of one step (required: > 0), e.g. half a voxel
  double max_distance = 0;  // the largest total move (0: 2 * max_step)
  int iterations = 4;
  std::vector<double> at;  // the value of every coordinate; the first three come from the points
  int threads = 0;         // N: an arena of N threads of the call's own; 0: the caller's arena
  // ("projecting", fraction of the vertices); the cancel flag is checked before every batch of
  // 64 vertices: hfx::Cancelled, the points partly moved.
  Progress progress;
};

struct ProjectResult {
  long moved = 0;  // vertices that moved
  long stuck = 0;  // vertices left where they were (errors, zero gradient, no decrease)
  double max_abs_f_before = 0, max_abs_f_after = 0;
  double ms = 0;
};

ProjectResult project_to_surface(const std::shared_ptr<const Tape>& tape, std::vector<std::array<float, 3>>& points,
                                 const ProjectRequest& request);

}  // namespace hfx::mesh
