// hfx/mesh/polygonize.h: the sampled -F as an OpenVDB grid, then openvdb::tools::volumeToMesh at
// isovalue 0. The one OpenVDB translation unit of plugins/mesh; the sampling is the bake's
// (sample_minus_f of plugins/vdb_export's level_set.h).
//
// Why not bake_level_set's narrow band: volumeToMesh needs only the sign change of F along
// voxel edges, which the sampled -F already has; distances over a band are work a mesh does
// not use. (The first bake_level_set, with levelSetRebuild, cost 30-100x the sampling and lost
// parts of doc_sample_superell_torus_soft at some box origins: docs/PERFORMANCE.md.) So the
// fill below is the bake's first phase (same leaves, same tiles), plus the active layers
// that volumeToMesh needs where culled blocks meet the surface.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "hfx/mesh/polygonize.h"
#include "level_set.h"
#include "progress_meter.h"

namespace hfx::mesh {

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// -F sampled as the bake does (sample_minus_f), then inside tiles on the culled full blocks.
openvdb::FloatGrid::Ptr minus_f_for_meshing(const std::shared_ptr<const Tape>& tape, const BoxRequest& box,
                                            float outside, BoxResult& sampled_out, const Progress& progress) {
  detail::ProgressMeter meter(progress, "sampling", 1.0);
  meter.start();
  vdb::SampledMinusF sampled =
      vdb::sample_minus_f(tape, box, outside, progress.report ? vdb::ProgressFn([&](double f) { meter.set(f); }) : nullptr);
  meter.finish();
  sampled_out = std::move(sampled.sampled);
  openvdb::FloatGrid::Ptr grid = sampled.grid;
  const std::vector<openvdb::CoordBBox>& full_blocks = sampled.full_blocks;
  // The surface can pass between the last point of one block and the first of the next,
  // where neither block's interval sees it (a full block beside an empty one, or an evaluated
  // one beside a culled one). volumeToMesh meshes only edges at active voxels: so the full
  // blocks' outer layers become active voxels (their interiors stay inactive tiles), and one
  // dilation adds the culled neighbours' first layer, with their values. Every sign change
  // between grid points then has an active voxel on each side.
  for (const openvdb::CoordBBox& bb : full_blocks) {
    grid->tree().fill(bb, -outside, /*active=*/false);
    const openvdb::Coord lo = bb.min(), hi = bb.max();
    for (int axis = 0; axis < 3; ++axis) {
      openvdb::Coord a = lo, b = hi;
      b[axis] = lo[axis];
      grid->tree().fill(openvdb::CoordBBox(a, b), -outside, /*active=*/true);
      a = lo, b = hi;
      a[axis] = hi[axis];
      grid->tree().fill(openvdb::CoordBBox(a, b), -outside, /*active=*/true);
    }
  }
  openvdb::tools::dilateActiveValues(grid->tree(), 1, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                     openvdb::tools::IGNORE_TILES);
  grid->setTransform(vdb::box_transform(box));
  // Negative inside: volumeToMesh classifies (and winds) a GRID_LEVEL_SET that way; it reads
  // any other float grid as a fog volume, inside where values are above the isovalue.
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  return grid;
}

Mesh polygonize_here(const std::shared_ptr<const Tape>& tape, const BoxRequest& box, const PolygonizeOptions& options,
                     PolygonizeStats* stats) {
  openvdb::initialize();
  if (!(box.h > 0) || !std::isfinite(box.h) || box.nx < 1 || box.ny < 1 || box.nz < 1)
    throw std::invalid_argument("polygonize: the box needs a positive voxel size and at least one point per axis");
  auto t0 = std::chrono::steady_clock::now();
  BoxResult sampled;
  const float outside = static_cast<float>(options.half_width_voxels * box.h);
  openvdb::FloatGrid::Ptr grid = minus_f_for_meshing(tape, box, outside, sampled, options.progress);
  double sample_ms = ms_since(t0);
  options.progress.check();
  options.progress(0, "polygonising");

  auto t1 = std::chrono::steady_clock::now();
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  if (grid->tree().activeVoxelCount() > 0)
    openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.0, options.adaptivity);
  options.progress.check();
  Mesh mesh;
  mesh.points.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) mesh.points[i] = {points[i].x(), points[i].y(), points[i].z()};
  // volumeToMesh winds polygons clockwise seen from outside (Houdini's convention): reverse
  // them for the counter-clockwise order of PLY/OBJ tools (Blender, MeshLab). Quads first.
  mesh.face_vertices.reserve(quads.size() * 4 + triangles.size() * 3);
  mesh.face_starts.reserve(quads.size() + triangles.size() + 1);
  for (const auto& q : quads) mesh.add_face({q[3], q[2], q[1], q[0]});
  for (const auto& t : triangles) mesh.add_face({t[2], t[1], t[0]});
  if (stats) {
    stats->sample = sampled.stats;
    stats->first_error = sampled.first_error;
    stats->first_error_loc = sampled.first_error_loc;
    stats->active_voxels = static_cast<long>(grid->activeVoxelCount());
    stats->sample_ms = sample_ms;
    stats->mesh_ms = ms_since(t1);
  }
  options.progress(1, "polygonising");
  return mesh;
}

}  // namespace

Mesh polygonize(const std::shared_ptr<const Tape>& tape, const BoxRequest& box, const PolygonizeOptions& options,
                PolygonizeStats* stats) {
  // volumeToMesh runs on TBB too: keep it inside the thread count the caller asked for, on an
  // arena of the call's own.
  Mesh mesh;
  tbb::task_arena arena(box.threads > 0 ? box.threads : tbb::task_arena::automatic);
  arena.execute([&] { mesh = polygonize_here(tape, box, options, stats); });
  return mesh;
}

}  // namespace hfx::mesh
