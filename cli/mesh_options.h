// What `hfx mesh` and `hfx paint` share: the colour options (--map, --colorspace,
// --target-colorspace, --ocio-config, --float-colors), --at, --threads, and the warning
// about vertices whose evaluation failed.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "args.h"
#include "common.h"
#include "hfx/color.h"
#include "hfx/mesh/mesh_io.h"
#include "hfx/mesh/paint.h"

namespace hfx::cli {

// The option specs both commands accept (each command adds its own).
std::vector<OptionSpec> mesh_colour_options();

// The display sRGB that mesh viewers assume for vertex colours.
inline constexpr const char* kMeshTargetSpace = "sRGB";

// --map (default s1,s2,s3) and the colour conversion from the model's space (--colorspace,
// else the model's `-- colorspace:` line, else sRGB) to --target-colorspace (default sRGB).
struct MeshColours {
  hfx::mesh::ColorMap map;
  std::optional<hfx::color::Converter> converter;  // set when the map is not empty
  hfx::mesh::WriteOptions write;
};
// Throws usage errors for a bad --map or an unknown colour space.
MeshColours mesh_colours(const Args& args, const Model& model, const ObjectInfo& info);

// The output's format from its name (a usage error for an unknown one); an opacity map needs
// PLY (OBJ's vertex colours have no alpha).
hfx::mesh::MeshFormat mesh_output_format(const std::string& path, const MeshColours& colours);

// --at k=v,... (repeatable) on top of zeros for every coordinate; coordinates 1..3 come from
// the mesh and may not be fixed. Throws usage errors.
std::vector<double> mesh_fixed_coordinates(const Args& args, const ObjectInfo& info, const char* command);

// --threads N (0: all cores).
int mesh_threads(const Args& args);

// "hfx: warning: 3 of 1200 vertices had runtime errors (painted magenta); the first: ..."
void warn_vertex_errors(const hfx::mesh::PaintResult& r, size_t vertices, const Tape& tape);
// hfx::mesh::write_mesh with its failures as model errors (exit 1).
void write_mesh_or_fail(const std::string& path, const hfx::mesh::Mesh& mesh, const hfx::mesh::WriteOptions& write);

}  // namespace hfx::cli
