#include "hfx/opcodes.h"

namespace hfx {

const OpInfo* find_builtin(std::string_view name) {
  for (const OpInfo& info : kOpInfo)
    if ((info.flags & kOpBuiltin) && name == info.name) return &info;
  return nullptr;
}

}  // namespace hfx
