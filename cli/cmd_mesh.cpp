// `hfx mesh MODEL -o out.ply|out.obj`: the surface F = 0 as polygons (OpenVDB's volumeToMesh
// on the sampled F, vertices then moved onto F = 0) with vertex colours from the attributes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "args.h"
#include "common.h"
#include "vdb_commands.h"
#include "hfx/bounds.h"
#include "hfx/region.h"
#include "hfx/mesh/project.h"
#include "hfx/mesh/polygonize.h"
#include "mesh_options.h"

namespace hfx::cli {

namespace {

constexpr int kDefaultRes = 128;
constexpr long kMaxPointsPerAxis = 100000;

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

double parse_positive(const std::string& flag, const std::string& text) {
  double v;
  if (!parse_number(text, v) || !(v > 0)) throw usage_error(flag + ": '" + text + "' must be a positive number");
  return v;
}

int run_mesh(const std::vector<std::string>& words) {
  std::vector<OptionSpec> specs = {
      {"-o", true, "--output"}, {"--object"}, {"--a"},       {"--bbox"},         {"--voxel-size"},       {"--res"},
      {"--adaptivity"},         {"--at"},     {"--threads"}, {"--stats", false}, {"--no-project", false}};
  for (auto& s : mesh_colour_options()) specs.push_back(s);
  Args args("mesh", words, specs);
  if (args.positionals().size() != 1)
    throw usage_error("mesh: give exactly one model; usage: hfx mesh MODEL -o out.ply (--voxel-size H | --res N)");
  auto out_path = args.get("-o");
  if (!out_path || out_path->empty()) throw usage_error("mesh: no output file; add -o out.ply (or out.obj)");
  try {
    hfx::mesh::format_of(*out_path, true);
  } catch (const hfx::mesh::MeshError& e) {
    throw usage_error(e.what());
  }
  std::optional<std::array<double, 6>> bbox;
  if (auto b = args.get("--bbox")) bbox = parse_bbox(*b);
  if (args.get("--voxel-size") && args.get("--res")) throw usage_error("mesh: give --voxel-size or --res, not both");
  std::optional<double> voxel;
  if (auto h = args.get("--voxel-size")) voxel = parse_positive("--voxel-size", *h);
  int res = kDefaultRes;
  if (auto r = args.get("--res")) {
    double v;
    if (!parse_number(*r, v) || v != std::floor(v) || v < 2 || v > 65536)
      throw usage_error("--res: '" + *r + "' must be a whole number of voxels, 2..65536");
    res = static_cast<int>(v);
  }
  hfx::mesh::PolygonizeOptions options;
  if (auto a = args.get("--adaptivity")) {
    double v;
    if (!parse_number(*a, v) || v < 0 || v > 1) throw usage_error("--adaptivity: '" + *a + "' must be 0..1");
    options.adaptivity = v;
  }
  const int threads = mesh_threads(args);

  auto t0 = std::chrono::steady_clock::now();
  Model model = load_model(args.positionals()[0]);
  int object = select_object(model, args.get("--object"));
  const ObjectInfo& info = model.program->objects()[object];
  std::vector<double> at = mesh_fixed_coordinates(args, info, "mesh");
  MeshColours colours = mesh_colours(args, model, info);
  mesh_output_format(*out_path, colours);
  auto tape = compile_object(model, object, args.get("--a"));

  // The box: --bbox as given, else the object's bounds found by interval culling, widened by
  // a few voxels so that the narrow band around the surface fits.
  RegionRequest rr;
  rr.box = bbox;
  rr.at = at;
  rr.on_bounds = [](size_t, const Bounds& b) {
    if (b.status == Bounds::Found) std::cerr << "hfx: " << b.describe() << "\n";
  };
  if (voxel) rr.voxel_size = voxel;
  else rr.res = res;
  rr.widen_cells = options.half_width_voxels + 1;
  rr.max_points_per_axis = kMaxPointsPerAxis;
  rr.threads = threads;
  rr.object = info.name;
  rr.messages.unbounded = "cannot find where object '{object}' ends (it may reach the search box [-1000, 1000]^3, or "
                          "intervals cannot bound it); give the box to mesh with --bbox x0,y0,z0,x1,y1,z1";
  rr.messages.empty = "object '{object}' is empty (F < 0 everywhere in [-1000, 1000]^3): nothing to mesh";
  rr.messages.too_many_points = "mesh: voxel size {h} gives {whole_points} points along axis {axis_number} (at most " +
                                std::to_string(kMaxPointsPerAxis) + "); choose a larger --voxel-size or a smaller --res";
  const Region region = resolve_region_or_fail(tape, rr);
  const double h = region.h;
  BoxRequest box = region.box();
  box.at = at;
  box.threads = threads;
  double prepare_ms = ms_since(t0);  // reading, compiling, finding the bounds

  hfx::mesh::PolygonizeStats pstats;
  hfx::mesh::Mesh mesh = hfx::mesh::polygonize(tape, box, options, &pstats);
  if (pstats.sample.errors > 0)
    std::cerr << "hfx: warning: " << pstats.sample.errors
              << " grid points had runtime errors (counted as outside); the first: "
              << runtime_error_text(*tape, pstats.first_error, pstats.first_error_loc) << "\n";
  if (mesh.points.empty())
    throw model_error("no surface of object '" + info.name + "' in the box (" + std::to_string(box.nx) + "x" +
                      std::to_string(box.ny) + "x" + std::to_string(box.nz) +
                      " points): check --bbox, or use a smaller --voxel-size for thin parts");

  // volumeToMesh interpolates F linearly between grid points, so its vertices can be most of a
  // voxel off a curved surface: a few Newton steps put them on the model's own F = 0.
  hfx::mesh::ProjectResult projected;
  if (!args.has("--no-project")) {
    hfx::mesh::ProjectRequest project;
    project.max_step = 0.5 * h;
    project.max_distance = h;
    project.at = at;
    project.threads = threads;
    projected = hfx::mesh::project_to_surface(tape, mesh.points, project);
  }

  hfx::mesh::PaintRequest paint;
  paint.map = colours.map;
  paint.at = at;
  paint.threads = threads;
  paint.converter = colours.converter ? &*colours.converter : nullptr;
  hfx::mesh::PaintResult painted = hfx::mesh::paint_vertices(tape, mesh, paint);
  warn_vertex_errors(painted, mesh.points.size(), *tape);

  auto t1 = std::chrono::steady_clock::now();
  write_mesh_or_fail(*out_path, mesh, colours.write);
  if (args.has("--stats")) {
    char line[400];
    std::snprintf(line, sizeof line,
                  "grid=%dx%dx%d voxel=%.6g vertices=%zu faces=%zu active_voxels=%ld errors=%ld prepare_ms=%.2f "
                  "sample_ms=%.2f mesh_ms=%.2f project_ms=%.2f paint_ms=%.2f write_ms=%.2f\n",
                  box.nx, box.ny, box.nz, h, mesh.points.size(), mesh.face_count(), pstats.active_voxels,
                  pstats.sample.errors + painted.errors, prepare_ms, pstats.sample_ms, pstats.mesh_ms, projected.ms,
                  painted.eval_ms, ms_since(t1));
    std::cerr << line;
  }
  return kExitOk;
}

}  // namespace

const Command kMeshCommand = {
    "mesh", kMeshSummary,
    "usage: hfx mesh MODEL -o out.ply|out.obj [--object NAME] [--a LIST] [--bbox x0,y0,z0,x1,y1,z1]\n"
    "                (--voxel-size H | --res N) [--adaptivity A] [--map LIST=color] [--colorspace IN]\n"
    "                [--target-colorspace OUT] [--float-colors] [--at k=v,...] [--no-project]\n"
    "                [--threads N] [--stats]\n\n"
    "Samples F on a grid (interval culling, pruned tapes, all cores) into an OpenVDB grid and\n"
    "polygonises F = 0 with volumeToMesh: quads and triangles, counter-clockwise seen\n"
    "from outside; a few Newton steps then move each vertex onto the model's F = 0 (at most\n"
    "one voxel). Each vertex gets a colour from the attributes there: a binary PLY (uchar\n"
    "colours, or float with --float-colors) or an OBJ with 'v x y z r g b' lines. Grid points\n"
    "with runtime errors count as outside; vertices whose attributes fail are magenta.\n\n"
    "  -o, --output FILE   the mesh to write (atomically)\n"
    "  --object NAME       the object (case-insensitive; default: my_model, else the first)\n"
    "  --a LIST            the object's a[] values, exactly a_dim of them (default: zeros)\n"
    "  --bbox LIST         the box to mesh; default: the object's bounds, found by interval\n"
    "                      culling in [-1000, 1000]^3 (printed on stderr), plus a small margin\n"
    "  --voxel-size H      the grid spacing\n"
    "  --res N             N voxels along the box's longest side (default 128)\n"
    "  --adaptivity A      0 (default: every voxel's polygon) .. 1 (merge flat regions)\n"
    "  --map LIST=TARGET   which attributes colour the vertices: s1,s2,s3=color (RGB, the\n"
    "                      default when s[] has three or more), sI=color (grey), sI=opacity\n"
    "  --colorspace IN     the space the model's colours are authored in (default: the model's\n"
    "                      '-- colorspace:' line, else sRGB)\n"
    "  --target-colorspace OUT  the space of the file's colours (default sRGB, what mesh\n"
    "                      viewers expect)\n"
    "  --ocio-config FILE  the OCIO config (default: $OCIO, else the bundled hfx.ocio)\n"
    "  --float-colors      PLY colours as floats (unclamped) instead of bytes (clamped to 0..1)\n"
    "  --at k=v,...        values of coordinates x[4] and up (default 0), e.g. time: --at 4=0.5\n"
    "  --no-project        keep volumeToMesh's vertices (F interpolated linearly, up to a\n"
    "                      voxel off a curved surface) instead of moving them onto F = 0\n"
    "  --threads N         worker threads (default: all cores)\n"
    "  --stats             one line of key=value figures on stderr\n",
    run_mesh};

}  // namespace hfx::cli
