// The commands that need OpenVDB and OpenMesh (vdb, mesh, paint) live in a module of their
// own, hfx-vdb-commands.so beside the hfx binary, loaded only when one of them runs: linking
// OpenVDB into hfx cost every command, `hfx --version` included, 60-90 ms in the dynamic
// loader (OpenVDB's relocations) before main.
#pragma once
#include "common.h"

namespace hfx::cli {

inline constexpr char kVdbSummary[] = "bake an object into OpenVDB grids (level set, fog, colour, attributes)";
inline constexpr char kMeshSummary[] = "polygonise an object's surface, with vertex colours, as PLY or OBJ";
inline constexpr char kPaintSummary[] = "colour an existing mesh with a model's attributes at its vertices";

// In the hfx binary: the module's command called `name` (loading the module on first use);
// throws CliError when the module cannot be loaded.
const Command& module_command(const char* name);

}  // namespace hfx::cli

// The module's one entry point: its command called `name`, or nullptr.
extern "C" const hfx::cli::Command* hfx_vdb_commands_find(const char* name);
