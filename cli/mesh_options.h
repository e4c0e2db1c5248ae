// What `hfx mesh` and `hfx paint` share: the colour options (--map, --colorspace,
// --target-colorspace, --ocio-config, --float-colors), --at, --threads, the printing of the
// operations' notices and the mapping of their errors to exit codes. The operations
// themselves are library calls (hfx/mesh/make_mesh.h).
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "args.h"
#include "common.h"
#include "hfx/color.h"
#include "hfx/mesh/make_mesh.h"

namespace hfx::cli {

// The option specs both commands accept (each command adds its own).
std::vector<OptionSpec> mesh_colour_options();

// --map (default s1,s2,s3) and the colour conversion from the model's space (--colorspace,
// else the model's `-- colorspace:` line, else sRGB) to --target-colorspace (default sRGB,
// the display sRGB that mesh viewers assume for vertex colours).
struct MeshColours {
  hfx::mesh::MeshColors colors;
  std::optional<hfx::color::Converter> converter;  // set when the map is not empty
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

// --quiet and --progress (the progress bar, cli/progress.h).
std::vector<OptionSpec> progress_options();

// Runs `operation` with a progress bar for `output` (progress_mode(args)) and SIGINT/SIGTERM
// as its cancel flag (`progress` is the request's, filled here). Returns false when it was
// cancelled, after printing "hfx COMMAND: cancelled; OUTPUT was not written ...".
bool run_cancellable(const Args& args, const char* command, const std::string& output, hfx::Progress& progress,
                     const std::function<void()>& operation);

// The operations' notices on stderr: "hfx: <bounds>", "hfx: note: ...", "hfx: warning: ...".
void print_mesh_notice(hfx::mesh::Notice kind, const std::string& text);

// Runs a mesh operation with its errors as CLI errors: a region that cannot be found or is
// empty, a mesh file that cannot be read or written, no surface: exit 1; too many points, a
// bad request: exit 2.
void run_mesh_operation(const std::function<void()>& operation);

}  // namespace hfx::cli
