// Loading a benchmark model: a file or inline text, its default object, a[1] = 1 when it has a[].
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "hfx/compile.h"
#include "hfx/program.h"

namespace hfx::bench {

inline std::shared_ptr<const Tape> load(const std::string& path_or_text, bool file) {
  std::vector<Diagnostic> diags;
  auto program = file ? Program::parse_file(path_or_text, diags) : Program::parse("bench.hf", path_or_text, diags);
  if (!program) return nullptr;
  CompileOptions o;
  if (program->objects()[program->default_object()].a_dim >= 1) o.a = {1};
  return compile(*program, program->default_object(), o, diags);
}

}  // namespace hfx::bench
