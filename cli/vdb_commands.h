// The commands that need OpenVDB and OpenMesh (vdb, mesh, paint) live in a module of their
// own, hfx-vdb-commands.so, loaded only when one of them runs: linking OpenVDB into hfx cost
// every command, `hfx --version` included, 60-90 ms in the dynamic loader (OpenVDB's
// relocations) before main.
//
// The module links the shared hfx libraries (libhfx_core.so, libhfx_vdb.so, ...) that the
// binary has already loaded, so a process holds one core (one JIT cache, one library table).
// Only plain C crosses the dlopen: the entry points below take C strings and return an exit
// code or a C string; the module prints its own errors and catches every exception.
#pragma once
#include "common.h"

namespace hfx::cli {

inline constexpr char kVdbSummary[] = "bake an object into OpenVDB grids (level set, fog, colour, attributes)";
inline constexpr char kVdbMergeSummary[] = "merge the tiles of a bake (hfx vdb --tile i/N) into the one-piece bake";
inline constexpr char kFarmSummary[] = "bake on a Slurm cluster: frames and tiles as a job array, merged, watched to the end";
inline constexpr char kMeshSummary[] = "polygonise an object's surface, with vertex colours, as PLY or OBJ";
inline constexpr char kPaintSummary[] = "colour an existing mesh with a model's attributes at its vertices";

// In the hfx binary: the help text of the module's command `name` (loading the module on
// first use); throws CliError when the module cannot be loaded or lacks the command.
const char* module_usage(const char* name);

}  // namespace hfx::cli

// The module's entry points (C linkage, C types only; resolved with dlsym).
extern "C" {
// The version of hfx the module was built from (HFX_VERSION_STRING); the binary refuses a
// module of another version.
const char* hfx_vdb_commands_version(void);
// Runs the command `name` with its words argv[0..argc-1] (the words after the command name)
// and returns the exit code; errors are printed to stderr as `hfx: error: ...`. An unknown
// `name` returns 2 (usage) after printing an error.
int hfx_vdb_commands_run(const char* name, int argc, const char* const* argv);
// The help text of the command `name`, or NULL when the module has no such command.
const char* hfx_vdb_commands_usage(const char* name);
}
