// The surface F = 0 of a model as polygons: the sampled -F (the first phase of a bake: the
// sampler's culled octree, one OpenVDB leaf per evaluated block) polygonised by
// openvdb::tools::volumeToMesh at isovalue 0. No OpenVDB types here: OpenVDB stays in
// src/polygonize.cpp, the one file of plugins/mesh that includes it.
//
//   hfx::BoxRequest box = hfx::BoxRequest::cube(-1.2, 1.2, 129);      // voxel size 2.4/128
//   hfx::mesh::Mesh m = hfx::mesh::polygonize(tape, box, {});
//   // m.points and m's faces (quads first, then triangles): a closed surface (where the box
//   // holds the object), counter-clockwise seen from outside; no colours
//
// The whole chain (bounds, polygonise, project onto F = 0, paint, write) is
// hfx::mesh::make_mesh (hfx/mesh/make_mesh.h).
#pragma once
#include <memory>
#include <string>

#include "hfx/mesh/mesh.h"
#include "hfx/progress.h"
#include "hfx/sampler.h"
#include "hfx/tape.h"

namespace hfx::mesh {

struct PolygonizeOptions {
  // volumeToMesh's adaptivity: 0 keeps every voxel's quad; up to 1 merges flat regions into
  // fewer, larger polygons.
  double adaptivity = 0;
  float half_width_voxels = 3.0f;  // |value| of the culled regions and the background, in voxels
  // Reports ("sampling", fraction of the box's points) and ("polygonising", 0 then 1); its
  // cancel flag is checked between the phases (the sampler checks box.cancel at every node;
  // pass the same flag there). volumeToMesh itself cannot be interrupted.
  Progress progress;
};

struct PolygonizeStats {
  BoxStats sample;          // the sampler's figures (errors: points that count as outside)
  std::string first_error;  // the first runtime error of the sampling, if any
  SourceLoc first_error_loc;
  long active_voxels = 0;  // of the sampled grid (the evaluated blocks' points)
  double sample_ms = 0;    // sampling and filling the grid
  double mesh_ms = 0;      // volumeToMesh and the copy into the Mesh
};

// The surface of `tape` sampled on `box` (its threads field sets the TBB threads of an arena
// of the call's own; runtime-error points count as outside, as in the bake). Empty when the
// box holds no surface. Vertices lie on the linear interpolation of F between grid points
// (hfx/mesh/project.h moves them onto F = 0). Throws hfx::Cancelled when box.cancel or
// options.progress.cancel is set.
Mesh polygonize(const std::shared_ptr<const Tape>& tape, const BoxRequest& box, const PolygonizeOptions& options = {},
                PolygonizeStats* stats = nullptr);

}  // namespace hfx::mesh
