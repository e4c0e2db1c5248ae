// In the hfx binary: vdb, mesh and paint as stubs that load hfx-vdb-commands.so (from the
// directory of the hfx binary itself) and hand over to the module's command.
#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <string>

#include "vdb_commands.h"

namespace hfx::cli {

namespace {

std::string module_path() {
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  std::string dir = n > 0 ? std::string(exe, static_cast<size_t>(n)) : std::string(".");
  const size_t slash = dir.rfind('/');
  dir = slash == std::string::npos ? "." : dir.substr(0, slash);
  return dir + "/hfx-vdb-commands.so";
}

int run_module(const char* name, const std::vector<std::string>& words) { return module_command(name).run(words); }
int run_vdb(const std::vector<std::string>& words) { return run_module("vdb", words); }
int run_mesh(const std::vector<std::string>& words) { return run_module("mesh", words); }
int run_paint(const std::vector<std::string>& words) { return run_module("paint", words); }

}  // namespace

const Command& module_command(const char* name) {
  static const std::string path = module_path();
  static void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  static const std::string error = handle ? "" : dlerror();
  if (!handle)
    throw usage_error(std::string("'") + name + "' needs the module " + path + ", which did not load (" + error +
                      "); rebuild hfx (scripts/build.sh) or keep the module beside the hfx binary");
  using Find = const Command* (*)(const char*);
  const auto find = reinterpret_cast<Find>(dlsym(handle, "hfx_vdb_commands_find"));
  const Command* c = find ? find(name) : nullptr;
  if (!c) throw usage_error(std::string("the module ") + path + " has no command '" + name + "'");
  return *c;
}

// usage nullptr: main asks the module for the help text (module_command).
const Command kVdbCommand = {"vdb", kVdbSummary, nullptr, run_vdb};
const Command kMeshCommand = {"mesh", kMeshSummary, nullptr, run_mesh};
const Command kPaintCommand = {"paint", kPaintSummary, nullptr, run_paint};

}  // namespace hfx::cli
