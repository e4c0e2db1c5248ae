// The entry point of hfx-vdb-commands.so (see vdb_commands.h): the module's commands by name.
#include <cstring>

#include "vdb_commands.h"

using namespace hfx::cli;

extern "C" __attribute__((visibility("default"))) const Command* hfx_vdb_commands_find(const char* name) {
  for (const Command* c : {&kVdbCommand, &kMeshCommand, &kPaintCommand})
    if (!std::strcmp(c->name, name)) return c;
  return nullptr;
}
