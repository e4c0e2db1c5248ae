// The corpus cases for benchmarks: every ../shared/corpus/expect/*.tsv file names a model, its
// object and a[] values; each case is that model compiled, with the box of its expected points.
#pragma once
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "hfx/compile.h"
#include "hfx/program.h"

namespace hfx::bench {

struct CorpusCase {
  std::string name;  // the expectation file's stem, e.g. lib_primitives.a3
  std::shared_ptr<const hfx::Tape> tape;
  std::vector<double> lo, hi;  // the box of the expected points
  int calls = 0;
};

// Line 1 of an expectation file: "# model=M object=O a=v1,v2 dim=n sdim=k ...".
inline std::map<std::string, std::string> header(const std::string& line) {
  std::map<std::string, std::string> kv;
  std::istringstream in(line.substr(1));
  std::string item;
  while (in >> item) {
    auto eq = item.find('=');
    if (eq != std::string::npos) kv[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return kv;
}

// Empty when ../shared/corpus is absent.
inline std::vector<CorpusCase> load_corpus() {
  std::vector<CorpusCase> cases;
  const std::string root = std::string(HFX_SHARED_DIR) + "/corpus/";
  if (!std::filesystem::exists(root + "expect")) return cases;
  std::vector<std::filesystem::path> files;
  for (auto& e : std::filesystem::directory_iterator(root + "expect"))
    if (e.path().extension() == ".tsv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& path : files) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    auto kv = header(line);
    std::vector<hfx::Diagnostic> diags;
    auto program = hfx::Program::parse_file(root + "models/" + kv["model"], diags);
    if (!program) continue;
    int object = program->find_object(kv["object"]);
    if (object < 0) continue;
    hfx::CompileOptions o;
    std::istringstream as(kv["a"]);
    for (std::string v; std::getline(as, v, ',');) o.a.push_back(std::stod(v));
    CorpusCase c;
    c.name = path.stem().string();
    c.tape = hfx::compile(*program, object, o, diags);
    if (!c.tape) continue;
    const int dim = c.tape->x_dim;
    c.lo.assign(dim, 1e300);
    c.hi.assign(dim, -1e300);
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
      std::istringstream row(line);
      for (int k = 0; k < dim; ++k) {
        double v;
        if (!(row >> v)) break;
        c.lo[k] = std::min(c.lo[k], v);
        c.hi[k] = std::max(c.hi[k], v);
      }
    }
    for (int k = 0; k < dim; ++k)
      if (!(c.lo[k] < c.hi[k])) c.lo[k] = -10, c.hi[k] = 10;
    for (const hfx::Instr& in : c.tape->code) c.calls += in.op == hfx::Op::Call;
    cases.push_back(std::move(c));
  }
  return cases;
}

}  // namespace hfx::bench
