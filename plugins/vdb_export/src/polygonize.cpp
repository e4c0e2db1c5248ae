// hfx/vdb/mesh.h: bake_level_set, then openvdb::tools::volumeToMesh at isovalue 0.
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/task_arena.h>

#include <chrono>

#include "hfx/vdb/mesh.h"
#include "level_set.h"

namespace hfx::vdb {

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

PolygonMesh polygonize_here(const std::shared_ptr<const Tape>& tape, const BoxRequest& box,
                            const PolygonizeOptions& options, PolygonizeStats* stats) {
  openvdb::initialize();
  auto t0 = std::chrono::steady_clock::now();
  LevelSetStats ls;
  openvdb::FloatGrid::Ptr grid = bake_level_set(tape, box, options.half_width_voxels, &ls);
  double level_set_ms = ms_since(t0);

  auto t1 = std::chrono::steady_clock::now();
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.0, options.adaptivity);
  PolygonMesh mesh;
  mesh.points.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) mesh.points[i] = {points[i].x(), points[i].y(), points[i].z()};
  // volumeToMesh winds polygons clockwise seen from outside (Houdini's convention): reverse
  // them for the counter-clockwise order of PLY/OBJ tools (Blender, MeshLab).
  mesh.triangles.resize(triangles.size());
  for (size_t i = 0; i < triangles.size(); ++i) mesh.triangles[i] = {triangles[i][2], triangles[i][1], triangles[i][0]};
  mesh.quads.resize(quads.size());
  for (size_t i = 0; i < quads.size(); ++i) mesh.quads[i] = {quads[i][3], quads[i][2], quads[i][1], quads[i][0]};
  if (stats) {
    stats->sample = ls.sample.stats;
    stats->first_error = ls.sample.first_error;
    stats->first_error_loc = ls.sample.first_error_loc;
    stats->active_voxels = ls.active_voxels;
    stats->level_set_ms = level_set_ms;
    stats->mesh_ms = ms_since(t1);
  }
  return mesh;
}

}  // namespace

PolygonMesh polygonize(const std::shared_ptr<const Tape>& tape, const BoxRequest& box,
                       const PolygonizeOptions& options, PolygonizeStats* stats) {
  // volumeToMesh runs on TBB too: keep it inside the thread count the caller asked for.
  if (box.threads > 0) {
    PolygonMesh mesh;
    tbb::task_arena(box.threads).execute([&] { mesh = polygonize_here(tape, box, options, stats); });
    return mesh;
  }
  return polygonize_here(tape, box, options, stats);
}

}  // namespace hfx::vdb
