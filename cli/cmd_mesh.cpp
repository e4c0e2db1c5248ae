// `hfx mesh MODEL -o out.ply|out.obj`: the surface F = 0 as polygons (OpenVDB's volumeToMesh
// on the sampled F, vertices then moved onto F = 0) with vertex colours from the attributes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "args.h"
#include "common.h"
#include "hfx/start_workers.h"
#include "vdb_commands.h"
#include "hfx/mesh/make_mesh.h"
#include "mesh_options.h"
#include "progress.h"

namespace hfx::cli {

namespace {

constexpr int kDefaultRes = 128;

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
      {"--adaptivity"},         {"--at"},     {"--threads"}, {"--stats", false}, {"--no-project", false},
      {"--max-memory"},         {"--no-space-check", false}};
  for (auto& s : mesh_colour_options()) specs.push_back(s);
  for (auto& s : progress_options()) specs.push_back(s);
  specs = specs + compile_limit_options() + std::vector<OptionSpec>{{"--timeout"}};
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
  hfx::mesh::MeshJob job;
  job.output = *out_path;
  if (auto b = args.get("--bbox")) job.box = parse_bbox(*b);
  if (args.get("--voxel-size") && args.get("--res")) throw usage_error("mesh: give --voxel-size or --res, not both");
  if (auto h = args.get("--voxel-size")) job.voxel_size = parse_positive("--voxel-size", *h);
  job.res = kDefaultRes;
  if (auto r = args.get("--res")) {
    double v;
    if (!parse_number(*r, v) || v != std::floor(v) || v < 2 || v > 65536)
      throw usage_error("--res: '" + *r + "' must be a whole number of voxels, 2..65536");
    job.res = static_cast<int>(v);
  }
  if (auto a = args.get("--adaptivity")) {
    double v;
    if (!parse_number(*a, v) || v < 0 || v > 1) throw usage_error("--adaptivity: '" + *a + "' must be 0..1");
    job.polygonize.adaptivity = v;
  }
  job.threads = mesh_threads(args);
  job.project = !args.has("--no-project");
  job.max_memory = parse_max_memory(args.get("--max-memory"));
  job.space_check = !args.has("--no-space-check");

  auto t0 = std::chrono::steady_clock::now();
  start_workers(job.threads);  // the other threads start while the model is read
  Model model = load_model(args.positionals()[0], args);
  int object = select_object(model, args.get("--object"));
  const ObjectInfo& info = model.program->objects()[object];
  job.object = info.name;
  job.at = mesh_fixed_coordinates(args, info, "mesh");
  MeshColours colours = mesh_colours(args, model, info);
  mesh_output_format(*out_path, colours);
  job.colors = colours.colors;
  job.converter = colours.converter ? &*colours.converter : nullptr;
  job.tape = compile_object(model, object, args);
  job.on_notice = print_mesh_notice;
  double prepare_ms = ms_since(t0);  // reading and compiling (the bounds search is added below)

  hfx::mesh::MeshOutput out;
  if (!run_cancellable(args, "mesh", job.output, job.progress, [&] {
        run_mesh_operation([&] { out = hfx::mesh::make_mesh(job); });
      }))
    return kExitCancelled;
  if (args.has("--stats")) {
    const BoxRequest box = out.region.box();
    char line[400];
    std::snprintf(line, sizeof line,
                  "grid=%dx%dx%d voxel=%.6g vertices=%zu faces=%zu active_voxels=%ld errors=%ld prepare_ms=%.2f "
                  "sample_ms=%.2f mesh_ms=%.2f project_ms=%.2f paint_ms=%.2f write_ms=%.2f\n",
                  box.nx, box.ny, box.nz, out.region.h, out.mesh.points.size(), out.mesh.face_count(),
                  out.polygonize.active_voxels, out.polygonize.sample.errors + out.paint.errors,
                  prepare_ms + out.bounds_ms, out.polygonize.sample_ms, out.polygonize.mesh_ms, out.project.ms,
                  out.paint.eval_ms, out.write_ms);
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
    "  --max-memory SIZE   refuse a mesh whose memory, estimated before it starts, exceeds\n"
    "                      SIZE (e.g. 64G; default: 80% of this machine's memory)\n"
    "  --no-space-check    write even when the file is larger than the folder's free space\n"
    "                      (a full disk is still an error, and the old file is kept)\n"
    "  --progress          show the progress bar even when stderr is not a terminal\n"
    "  --quiet             no progress bar (default: one on a terminal after a second)\n"
    "  --stats             one line of key=value figures on stderr\n"
    "  --timeout SECONDS  stop after this long with an error, writing nothing (default: none)\n"
    "  --loop-limit N, --compile-limit N, --tape-limit N, --max-input BYTES\n"
    "                     the limits of evaluation and compiling (docs/robustness.md)\n",
    run_mesh};

}  // namespace hfx::cli
