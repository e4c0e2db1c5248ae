// make_mesh.h: the mesh chain (region, polygonise, project, paint, write) and painting as one
// request each, on a task_arena of the operation's own.
#include "hfx/mesh/make_mesh.h"

#include <tbb/task_arena.h>

#include <chrono>
#include <stdexcept>
#include <string_view>

#include "hfx/atomic_file.h"
#include "hfx/memory_limit.h"

namespace hfx::mesh {

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

std::string replace_all(std::string s, const std::string& key, const std::string& value) {
  for (size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
    s.replace(at, key.size(), value);
  return s;
}

void notice(const NoticeFn& fn, Notice kind, const std::string& text) {
  if (fn) fn(kind, text);
}

// The converter: the caller's, else one made from the names (kept in `own`).
const color::Converter* converter_for(const MeshColors& colors, const color::Converter* given,
                                      std::optional<color::Converter>& own) {
  if (colors.map.empty()) return nullptr;
  if (given) return given;
  own = color_converter(colors);
  return &*own;
}

// Before any work: the format, and a path that can be written and is none of the inputs.
void check_output(const std::string& path, const ColorMap& map, const std::vector<std::string>& inputs) {
  if (path.empty()) return;
  MeshFormat format = format_of(path, true);  // MeshError for an unknown extension
  if (format == MeshFormat::Obj && map.opacity >= 0)
    throw std::invalid_argument("'" + path + "': OBJ vertex colours have no alpha; write the opacity map to a .ply file");
  try {
    hfx::check_output(path, inputs);
  } catch (const FileError& e) {
    throw MeshError(e.what());
  }
}

void check_tape(const std::shared_ptr<const Tape>& tape, const char* what) {
  if (!tape) throw std::invalid_argument(std::string(what) + ": no tape (compile the object first)");
  if (tape->x_dim < 3)
    throw std::invalid_argument(std::string(what) + ": the object has x[" + std::to_string(tape->x_dim) +
                                "]; meshes live in three coordinates x[1..3]");
}

std::vector<double> coordinates(const std::vector<double>& at, int x_dim) {
  std::vector<double> x(static_cast<size_t>(x_dim), 0.0);
  for (size_t k = 3; k < x.size() && k < at.size(); ++k) x[k] = at[k];
  return x;
}

void warn_vertices(const NoticeFn& fn, const PaintResult& r, size_t vertices, const Tape& tape) {
  if (r.errors == 0) return;
  notice(fn, Notice::Warning,
         std::to_string(r.errors) + " of " + std::to_string(vertices) +
             " vertices had runtime errors (painted magenta); the first: " +
             runtime_error_text(tape, r.first_error, r.first_error_loc));
}

// Writes atomically; cancelled before the write starts or before the rename.
void write_checked(const std::string& path, const Mesh& mesh, ColorType type, const Progress& progress,
                   bool space_check) {
  progress.check();
  WriteOptions write;
  write.color_type = type;
  write.space_check = space_check;
  write.cancel = progress.cancel;
  write_mesh(path, mesh, write);
}

int arena_threads(int threads) { return threads > 0 ? threads : tbb::task_arena::automatic; }

// The stages' shares of make_mesh's progress (bounds only when searched).
constexpr double kBoundsEnd = 0.05, kSampleEnd = 0.70, kPolygonEnd = 0.80, kProjectEnd = 0.88, kPaintEnd = 0.96;

// The box: as given, else the object's bounds, widened by a few voxels so that the narrow
// band around the surface fits; checked against the memory limit.
BoxRequest mesh_box(const MeshJob& job, const std::vector<double>& at, MeshOutput& out) {
  const Progress& progress = job.progress;
  auto t0 = std::chrono::steady_clock::now();
  progress.check();
  if (!job.box) progress(0, "bounds");
  RegionRequest rr;
  rr.box = job.box;
  rr.at = at;
  rr.search.cancel = progress.cancel;
  rr.on_bounds = [&](size_t, const Bounds& b) {
    if (b.status == Bounds::Found) notice(job.on_notice, Notice::Bounds, b.describe());
  };
  if (job.voxel_size)
    rr.voxel_size = job.voxel_size;
  else
    rr.res = job.res;
  rr.widen_cells = job.polygonize.half_width_voxels + 1;
  rr.max_points_per_axis = job.max_points_per_axis;
  rr.threads = job.threads;
  rr.object = job.object;
  rr.messages.unbounded = job.messages.unbounded;
  rr.messages.empty = job.messages.empty;
  rr.messages.too_many_points =
      replace_all(job.messages.too_many_points, "{max_points}", std::to_string(job.max_points_per_axis));
  out.region = resolve_region(job.tape, rr);
  BoxRequest box = out.region.box();
  box.at = at;
  box.threads = job.threads;
  box.cancel = progress.cancel;
  out.bounds_ms = ms_since(t0);
  if (!job.box) progress(kBoundsEnd, "bounds");
  // The band's level set (a float and the tree's share per voxel) and per surface voxel about
  // one vertex with its faces, colours and the PLY writer's copy.
  check_memory(band_memory_estimate(box.nx, box.ny, box.nz, 2.0 * job.polygonize.half_width_voxels + 1, 8, 256),
               job.max_memory, "the mesh of " + std::to_string(box.nx) + "x" + std::to_string(box.ny) + "x" +
                   std::to_string(box.nz) + " points", kMaxMemoryHint);
  return box;
}

// F = 0 as polygons; polygonize reports ("sampling", 0..1) then ("polygonising", 0..1),
// mapped to their shares of the job's progress from `start`.
void polygonize_box(const MeshJob& job, const BoxRequest& box, double start, MeshOutput& out) {
  const Progress& progress = job.progress;
  PolygonizeOptions options = job.polygonize;
  options.progress = Progress();
  options.progress.cancel = progress.cancel;
  if (progress.report) {
    auto r = progress.report;
    options.progress.report = [r, start](double f, const char* stage) {
      if (std::string_view(stage) == "sampling")
        r(start + (kSampleEnd - start) * f, stage);
      else
        r(kSampleEnd + (kPolygonEnd - kSampleEnd) * f, stage);
    };
  }
  out.mesh = polygonize(job.tape, box, options, &out.polygonize);
  if (out.polygonize.sample.errors > 0)
    notice(job.on_notice, Notice::Warning,
           std::to_string(out.polygonize.sample.errors) +
               " grid points had runtime errors (counted as outside); the first: " +
               runtime_error_text(*job.tape, out.polygonize.first_error, out.polygonize.first_error_loc));
  if (out.mesh.points.empty()) {
    std::string m = replace_all(job.messages.no_surface, "{object}", job.object);
    m = replace_all(m, "{nx}", std::to_string(box.nx));
    m = replace_all(m, "{ny}", std::to_string(box.ny));
    m = replace_all(m, "{nz}", std::to_string(box.nz));
    throw MeshError(m);
  }
}

MeshOutput make_mesh_here(const MeshJob& job) {
  check_tape(job.tape, "make_mesh");
  check_output(job.output, job.colors.map, {job.tape->source_name});
  std::optional<color::Converter> own;
  const color::Converter* converter = converter_for(job.colors, job.converter, own);
  const Progress& progress = job.progress;
  const Tape& tape = *job.tape;
  const std::vector<double> at = coordinates(job.at, tape.x_dim);
  MeshOutput out;
  const BoxRequest box = mesh_box(job, at, out);
  polygonize_box(job, box, job.box ? 0.0 : kBoundsEnd, out);

  // volumeToMesh interpolates F linearly between grid points, so its vertices can be most of a
  // voxel off a curved surface: a few Newton steps put them on the model's own F = 0.
  if (job.project) {
    ProjectRequest project;
    project.max_step = 0.5 * out.region.h;
    project.max_distance = out.region.h;
    project.iterations = job.project_iterations;
    project.at = at;
    project.progress = progress.stage(kPolygonEnd, kProjectEnd);
    out.project = project_to_surface(job.tape, out.mesh.points, project);
  }

  PaintRequest paint;
  paint.map = job.colors.map;
  paint.at = at;
  paint.converter = converter;
  paint.inset = 1e-3 * out.region.h;  // the surface's inside colour (docs/mesh.md, "Vertex colours")
  paint.max_inset_move = out.region.h;
  paint.progress = progress.stage(kProjectEnd, kPaintEnd);
  out.paint = paint_vertices(job.tape, out.mesh, paint);
  warn_vertices(job.on_notice, out.paint, out.mesh.points.size(), tape);

  progress.check();
  if (!job.output.empty()) {
    progress(kPaintEnd, "writing");
    auto t1 = std::chrono::steady_clock::now();
    write_checked(job.output, out.mesh, job.colors.color_type, progress, job.space_check);
    out.write_ms = ms_since(t1);
    progress(1, "writing");
  } else {
    progress(1, "painting");
  }
  return out;
}

PaintOutput paint_here(PaintJob& job) {
  check_tape(job.tape, "paint");
  if (job.colors.map.empty()) throw std::invalid_argument("paint: no attributes to paint with (the colour map is empty)");
  check_output(job.output, job.colors.map, {job.input, job.tape->source_name});
  if (!job.input.empty()) format_of(job.input, false);
  std::optional<color::Converter> own;
  const color::Converter* converter = converter_for(job.colors, job.converter, own);
  const Progress& progress = job.progress;
  const bool read = !job.input.empty();
  const double paint_start = read ? 0.2 : 0.0, paint_end = job.output.empty() ? 1.0 : 0.9;
  PaintOutput out;

  progress.check();
  auto t0 = std::chrono::steady_clock::now();
  if (read) {
    progress(0, "reading");
    out.mesh = read_mesh(job.input, &out.read);
    progress(paint_start, "reading");
    if (out.read.split_faces > 0)
      notice(job.on_notice, Notice::Note,
             std::to_string(out.read.split_faces) + " non-manifold face(s) of '" + job.input +
                 "' were kept with copies of their vertices");
  } else {
    out.mesh = std::move(job.mesh);
  }
  out.read_ms = ms_since(t0);

  PaintRequest request;
  request.map = job.colors.map;
  request.at = coordinates(job.at, job.tape->x_dim);
  request.s_in = job.s_in;
  request.transform = job.transform;
  request.converter = converter;
  request.progress = progress.stage(paint_start, paint_end);
  out.paint = paint_vertices(job.tape, out.mesh, request);
  warn_vertices(job.on_notice, out.paint, out.mesh.points.size(), *job.tape);

  progress.check();
  if (!job.output.empty()) {
    progress(paint_end, "writing");
    auto t1 = std::chrono::steady_clock::now();
    write_checked(job.output, out.mesh, job.colors.color_type, progress, job.space_check);
    out.write_ms = ms_since(t1);
    progress(1, "writing");
  }
  return out;
}

}  // namespace

color::Converter color_converter(const MeshColors& colors) {
  const std::string from = colors.colorspace.empty() ? std::string(color::kModelSpace) : colors.colorspace;
  return color::Config::load(colors.ocio_config).converter(from, colors.target_colorspace);
}

MeshOutput make_mesh(const MeshJob& job) {
  MeshOutput out;
  tbb::task_arena(arena_threads(job.threads)).execute([&] { out = make_mesh_here(job); });
  return out;
}

PaintOutput paint(PaintJob job) {
  PaintOutput out;
  tbb::task_arena(arena_threads(job.threads)).execute([&] { out = paint_here(job); });
  return out;
}


}  // namespace hfx::mesh
