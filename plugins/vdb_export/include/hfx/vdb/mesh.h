// The surface F = 0 of a model as polygons: the sampled -F (the first phase of a bake: the
// sampler's culled octree, one OpenVDB leaf per evaluated block) polygonised by
// openvdb::tools::volumeToMesh at isovalue 0. No OpenVDB types here.
//
//   hfx::BoxRequest box = hfx::BoxRequest::cube(-1.2, 1.2, 129);      // voxel size 2.4/128
//   hfx::vdb::PolygonMesh m = hfx::vdb::polygonize(tape, box, {});
//   // m.points, m.triangles, m.quads: a closed surface (where the box holds the object),
//   // counter-clockwise seen from outside
//
// `hfx mesh` adds vertex colours (hfx/mesh/paint.h) and writes PLY or OBJ (hfx/mesh/mesh_io.h).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hfx/sampler.h"
#include "hfx/tape.h"

namespace hfx::vdb {

struct PolygonMesh {
  std::vector<std::array<float, 3>> points;        // world (model) coordinates
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  std::vector<std::array<uint32_t, 4>> quads;
};

struct PolygonizeOptions {
  // volumeToMesh's adaptivity: 0 keeps every voxel's quad; up to 1 merges flat regions into
  // fewer, larger polygons.
  double adaptivity = 0;
  float half_width_voxels = 3.0f;  // |value| of the culled regions and the background, in voxels
};

struct PolygonizeStats {
  BoxStats sample;          // the sampler's figures (errors: points that count as outside)
  std::string first_error;  // the first runtime error of the sampling, if any
  SourceLoc first_error_loc;
  long active_voxels = 0;  // of the sampled grid (the evaluated blocks' points)
  double sample_ms = 0;    // sampling and filling the grid
  double mesh_ms = 0;      // volumeToMesh and the copy into PolygonMesh
};

// The surface of `tape` sampled on `box` (its threads field sets the TBB threads; runtime-error
// points count as outside, as in the bake). Empty when the box holds no surface. Vertices lie
// on the linear interpolation of F between grid points (hfx/mesh/project.h moves them onto
// F = 0).
PolygonMesh polygonize(const std::shared_ptr<const Tape>& tape, const BoxRequest& box,
                       const PolygonizeOptions& options = {}, PolygonizeStats* stats = nullptr);

}  // namespace hfx::vdb
