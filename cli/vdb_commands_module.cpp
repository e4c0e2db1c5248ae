// The entry points of hfx-vdb-commands.so (see vdb_commands.h): plain C over the module's
// commands. No exception leaves the module.
#include <cstring>
#include <string>
#include <vector>

#include "hfx/version.h"
#include "vdb_commands.h"

using namespace hfx::cli;

namespace {

const Command* find(const char* name) {
  if (!name) return nullptr;
  for (const Command* c : {&kVdbCommand, &kVdbMergeCommand, &kFarmCommand, &kMeshCommand, &kPaintCommand})
    if (!std::strcmp(c->name, name)) return c;
  return nullptr;
}

}  // namespace

#define HFX_MODULE_EXPORT __attribute__((visibility("default")))

extern "C" HFX_MODULE_EXPORT const char* hfx_vdb_commands_version(void) { return HFX_VERSION_STRING; }

extern "C" HFX_MODULE_EXPORT const char* hfx_vdb_commands_usage(const char* name) {
  const Command* c = find(name);
  return c ? c->usage : nullptr;
}

extern "C" HFX_MODULE_EXPORT int hfx_vdb_commands_run(const char* name, int argc, const char* const* argv) {
  return run_reporting_errors([&]() -> int {
    const Command* c = find(name);
    if (!c) throw usage_error(std::string("the module hfx-vdb-commands.so has no command '") + (name ? name : "") + "'");
    std::vector<std::string> words;
    for (int i = 0; i < argc; ++i) words.emplace_back(argv[i] ? argv[i] : "");
    return c->run(words);
  });
}
