// In the hfx binary: vdb, mesh and paint as stubs that load hfx-vdb-commands.so and hand over
// to its C entry points (vdb_commands.h). The module is looked for beside the hfx binary (the
// build tree) and then in HFX_MODULE_RELDIR relative to it (the install tree: bin/hfx finds
// lib/hfx/hfx-vdb-commands.so; the directory is compiled in by cli/CMakeLists.txt).
#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstring>
#include <string>
#include <vector>

#include "hfx/version.h"
#include "vdb_commands.h"

#ifndef HFX_MODULE_RELDIR
#define HFX_MODULE_RELDIR "../lib/hfx"
#endif

namespace hfx::cli {

namespace {

constexpr char kModuleName[] = "hfx-vdb-commands.so";

std::string exe_dir() {
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  std::string dir = n > 0 ? std::string(exe, static_cast<size_t>(n)) : std::string(".");
  const size_t slash = dir.rfind('/');
  return slash == std::string::npos ? "." : dir.substr(0, slash);
}

struct Module {
  void* handle = nullptr;
  std::string path;   // the file loaded, or the places tried
  std::string error;  // why it did not load
  int (*run)(const char*, int, const char* const*) = nullptr;
  const char* (*usage)(const char*) = nullptr;
};

Module load() {
  Module m;
  const std::string dir = exe_dir();
  std::string tried;
  for (const std::string& candidate : {dir + "/" + kModuleName, dir + "/" HFX_MODULE_RELDIR "/" + kModuleName}) {
    if (access(candidate.c_str(), F_OK) != 0) {
      tried += (tried.empty() ? "" : " or ") + candidate;
      continue;
    }
    m.path = candidate;
    m.handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!m.handle) {
      m.error = dlerror();
      return m;
    }
    using Version = const char* (*)(void);
    const auto version = reinterpret_cast<Version>(dlsym(m.handle, "hfx_vdb_commands_version"));
    m.run = reinterpret_cast<decltype(m.run)>(dlsym(m.handle, "hfx_vdb_commands_run"));
    m.usage = reinterpret_cast<decltype(m.usage)>(dlsym(m.handle, "hfx_vdb_commands_usage"));
    if (!version || !m.run || !m.usage)
      m.error = "it lacks the entry points hfx_vdb_commands_version/run/usage";
    else if (std::strcmp(version(), HFX_VERSION_STRING) != 0)
      m.error = std::string("it is from hfx ") + version() + ", this is hfx " + HFX_VERSION_STRING;
    if (!m.error.empty()) m.run = nullptr;
    return m;
  }
  m.path = tried;
  m.error = "not found";
  return m;
}

const Module& module(const char* name) {
  static const Module m = load();
  if (!m.run)
    throw usage_error(std::string("'") + name + "' needs the module " + m.path + ", which did not load (" + m.error +
                      "); rebuild hfx (scripts/build.sh) or reinstall it (the module belongs beside the hfx binary "
                      "or in " HFX_MODULE_RELDIR " relative to it)");
  return m;
}

int run_module(const char* name, const std::vector<std::string>& words) {
  const Module& m = module(name);
  std::vector<const char*> argv;
  argv.reserve(words.size());
  for (const std::string& w : words) argv.push_back(w.c_str());
  return m.run(name, static_cast<int>(argv.size()), argv.data());
}
int run_vdb(const std::vector<std::string>& words) { return run_module("vdb", words); }
int run_vdb_merge(const std::vector<std::string>& words) { return run_module("vdb-merge", words); }
int run_farm(const std::vector<std::string>& words) { return run_module("farm", words); }
int run_mesh(const std::vector<std::string>& words) { return run_module("mesh", words); }
int run_paint(const std::vector<std::string>& words) { return run_module("paint", words); }

}  // namespace

const char* module_usage(const char* name) {
  const char* text = module(name).usage(name);
  if (!text) throw usage_error(std::string("the module hfx-vdb-commands.so has no command '") + name + "'");
  return text;
}

// usage nullptr: main asks the module for the help text (module_usage).
const Command kVdbCommand = {"vdb", kVdbSummary, nullptr, run_vdb};
const Command kVdbMergeCommand = {"vdb-merge", kVdbMergeSummary, nullptr, run_vdb_merge};
const Command kFarmCommand = {"farm", kFarmSummary, nullptr, run_farm};
const Command kMeshCommand = {"mesh", kMeshSummary, nullptr, run_mesh};
const Command kPaintCommand = {"paint", kPaintSummary, nullptr, run_paint};

}  // namespace hfx::cli
