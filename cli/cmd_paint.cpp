// `hfx paint MESH MODEL -o out.ply`: an existing mesh coloured with a model's attributes at
// its vertices (texturing a BRep model, as in the paper's Fig. 9).
#include <chrono>
#include <cstdio>
#include <iostream>

#include "args.h"
#include "common.h"
#include "vdb_commands.h"
#include "mesh_options.h"

namespace hfx::cli {

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

int run_paint(const std::vector<std::string>& words) {
  std::vector<OptionSpec> specs = {{"-o", true, "--output"}, {"--object"},  {"--a"},           {"--at"},
                                   {"--transform"},          {"--threads"}, {"--stats", false}};
  for (auto& s : mesh_colour_options()) specs.push_back(s);
  Args args("paint", words, specs);
  if (args.positionals().size() != 2)
    throw usage_error("paint: give a mesh and a model; usage: hfx paint MESH MODEL -o out.ply");
  const std::string mesh_path = args.positionals()[0];
  auto out_path = args.get("-o");
  if (!out_path || out_path->empty()) throw usage_error("paint: no output file; add -o out.ply (or out.obj)");
  try {
    hfx::mesh::format_of(*out_path, true);
    hfx::mesh::format_of(mesh_path, false);
  } catch (const hfx::mesh::MeshError& e) {
    throw usage_error(e.what());
  }
  hfx::mesh::PaintRequest request;
  if (auto t = args.get("--transform")) {
    std::vector<double> v = parse_number_list("--transform", *t);
    if (v.size() != 12)
      throw usage_error(
          "--transform: give 12 numbers, the rows of a 3x4 matrix [M | t] that maps mesh points to "
          "model points (got " +
          std::to_string(v.size()) + ")");
    request.transform.emplace();
    std::copy(v.begin(), v.end(), request.transform->begin());
  }
  request.threads = mesh_threads(args);

  Model model = load_model(args.positionals()[1]);
  int object = select_object(model, args.get("--object"));
  const ObjectInfo& info = model.program->objects()[object];
  request.at = mesh_fixed_coordinates(args, info, "paint");
  MeshColours colours = mesh_colours(args, model, info);
  mesh_output_format(*out_path, colours);
  if (colours.map.empty())
    throw usage_error("paint: object '" + info.name + "' " +
                      (info.s_dim == 0 ? std::string("declares no s[] attributes: there is nothing to paint with")
                                       : "has s[" + std::to_string(info.s_dim) +
                                             "], fewer than three for a default colour; give --map sI=color (grey) "
                                             "or --map sI,sJ,sK=color"));
  request.map = colours.map;
  request.converter = colours.converter ? &*colours.converter : nullptr;
  auto tape = compile_object(model, object, args.get("--a"));

  auto t0 = std::chrono::steady_clock::now();
  hfx::mesh::Mesh mesh;
  hfx::mesh::ReadInfo read;
  try {
    mesh = hfx::mesh::read_mesh(mesh_path, &read);
  } catch (const hfx::mesh::MeshError& e) {
    throw model_error(e.what());
  }
  double read_ms = ms_since(t0);
  if (read.split_faces > 0)
    std::cerr << "hfx: note: " << read.split_faces << " non-manifold face(s) of '" << mesh_path
              << "' were kept with copies of their vertices\n";

  hfx::mesh::PaintResult painted;
  try {
    painted = hfx::mesh::paint_vertices(tape, mesh, request);
  } catch (const std::invalid_argument& e) {
    throw usage_error(e.what());
  }
  warn_vertex_errors(painted, mesh.points.size(), *tape);

  auto t1 = std::chrono::steady_clock::now();
  write_mesh_or_fail(*out_path, mesh, colours.write);
  if (args.has("--stats")) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "vertices=%zu faces=%zu errors=%ld out_of_range=%ld read_ms=%.2f eval_ms=%.2f write_ms=%.2f\n",
                  mesh.points.size(), mesh.face_count(), painted.errors, painted.clamped, read_ms, painted.eval_ms,
                  ms_since(t1));
    std::cerr << line;
  }
  return kExitOk;
}

}  // namespace

const Command kPaintCommand = {
    "paint", kPaintSummary,
    "usage: hfx paint MESH MODEL -o out.ply|out.obj [--object NAME] [--a LIST] [--map LIST=color]\n"
    "                 [--colorspace IN] [--target-colorspace OUT] [--float-colors] [--at k=v,...]\n"
    "                 [--transform M] [--threads N] [--stats]\n\n"
    "Reads MESH (.ply, .obj, .off or .stl), evaluates the model's attributes s[] at every\n"
    "vertex and writes the mesh with vertex colours: a binary PLY (uchar colours, or float\n"
    "with --float-colors) or an OBJ with 'v x y z r g b' lines. The mesh's own colours are\n"
    "replaced; its points and faces are kept. Texturing a BRep model, as in the paper's Fig. 9.\n"
    "Vertices whose evaluation fails are painted magenta (their count goes to stderr).\n\n"
    "  -o, --output FILE   the mesh to write (atomically: an old file is replaced only by a\n"
    "                      complete one)\n"
    "  --object NAME       the object (case-insensitive; default: my_model, else the first)\n"
    "  --a LIST            the object's a[] values, exactly a_dim of them (default: zeros)\n"
    "  --map LIST=TARGET   which attributes colour the vertices: s1,s2,s3=color (RGB, the\n"
    "                      default), sI=color (grey), sI=opacity (an alpha channel); repeatable\n"
    "  --colorspace IN     the space the model's colours are authored in (default: the model's\n"
    "                      '-- colorspace:' line, else sRGB)\n"
    "  --target-colorspace OUT  the space of the file's colours (default sRGB, what mesh\n"
    "                      viewers expect); e.g. lin_rec709 with --float-colors\n"
    "  --ocio-config FILE  the OCIO config (default: $OCIO, else the bundled hfx.ocio)\n"
    "  --float-colors      PLY colours as floats (unclamped) instead of bytes (clamped to 0..1)\n"
    "  --at k=v,...        values of coordinates x[4] and up (default 0), e.g. time: --at 4=0.5\n"
    "  --transform M       12 numbers, the rows of [M | t]: mesh point p is evaluated at the\n"
    "                      model point M p + t (default: the mesh is in model coordinates)\n"
    "  --threads N         worker threads (default: all cores)\n"
    "  --stats             one line of key=value figures on stderr\n",
    run_paint};

}  // namespace hfx::cli
