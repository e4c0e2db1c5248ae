// fidget / Prospero "vm" tapes: one SSA op per line, `_id op args...`, inside where the
// value is < 0. Read as an hfx tape whose F is the negated value (FRep: inside where F > 0).
#include <cstdlib>
#include <string>
#include <string_view>
#include <unordered_map>

#include "ir/emitter.h"
#include "frontend.h"

namespace hfx {
namespace {

// The vm operations with operands: the tape op each is and its operand count.
const std::unordered_map<std::string_view, std::pair<Op, int>> kOps = {
    {"add", {Op::Add, 2}}, {"sub", {Op::Sub, 2}}, {"mul", {Op::Mul, 2}},       {"min", {Op::Min, 2}},
    {"max", {Op::Max, 2}}, {"neg", {Op::Neg, 1}}, {"square", {Op::Square, 1}}, {"sqrt", {Op::SqrtRaw, 1}},
    {"abs", {Op::Abs, 1}}, {"sin", {Op::Sin, 1}}, {"cos", {Op::Cos, 1}},       {"exp", {Op::Exp, 1}},
};

}  // namespace

std::shared_ptr<Tape> read_vm_tape(const SourceFile& file, std::vector<Diagnostic>& diags) {
  Emitter em;
  std::unordered_map<std::string_view, int> ids;  // views into file.text()
  int vars[3] = {-1, -1, -1};
  int last = -1;
  int line_no = 0;
  int errors = 0;
  std::string_view text = file.text();
  auto error = [&](int col, std::string msg, std::string hint = "") {
    if (++errors <= 50) diags.push_back({Severity::Error, {line_no, col}, std::move(msg), std::move(hint)});
  };
  // Words of a line by hand: a stream per line cost more than the rest of hfx slice's parse.
  size_t pos = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    size_t cursor = 0;
    auto next_word = [&](size_t* column = nullptr) {
      while (cursor < line.size() && (line[cursor] == ' ' || line[cursor] == '\t')) ++cursor;
      size_t begin = cursor;
      while (cursor < line.size() && line[cursor] != ' ' && line[cursor] != '\t') ++cursor;
      if (column) *column = begin;
      return line.substr(begin, cursor - begin);
    };
    size_t start = 0, op_at = 0;
    std::string_view id = next_word(&start);
    if (id.empty() || id[0] == '#') continue;
    std::string_view op = next_word(&op_at);
    if (op.empty()) {
      error(static_cast<int>(start) + 1, "expected `_id op args...`", "each line of a .vm tape is one operation");
      continue;
    }
    int col = static_cast<int>(op_at) + 1;
    int result = -1;
    if (op == "var-x" || op == "var-y" || op == "var-z") {
      int axis = op[4] - 'x';
      if (vars[axis] < 0) vars[axis] = em.fresh();
      result = vars[axis];
    } else if (op == "const") {
      std::string number(next_word());
      char* end = nullptr;
      double v = std::strtod(number.c_str(), &end);
      if (number.empty() || *end) {
        error(col, "`const` needs a number, found '" + number + "'");
        continue;
      }
      result = em.constant(v);
    } else if (auto it = kOps.find(op); it != kOps.end()) {
      int args[2] = {-1, -1};
      bool ok = true;
      for (int k = 0; k < it->second.second; ++k) {
        std::string_view ref = next_word();
        auto found = ids.find(ref);
        if (found == ids.end()) {
          error(col, "operand '" + std::string(ref) + "' of `" + std::string(op) + "` is not defined on an earlier line");
          ok = false;
          break;
        }
        args[k] = found->second;
      }
      if (!ok) continue;
      result = em.op(it->second.first, args[0], args[1]);
    } else {
      error(col, "unknown operation '" + std::string(op) + "'",
            "supported: var-x var-y var-z const add sub mul neg square sqrt min max abs sin cos exp");
      continue;
    }
    ids[id] = result;
    last = result;
  }
  if (errors > 50) diags.push_back({Severity::Error, {}, "too many errors in the tape, stopping", ""});
  if (errors) return nullptr;
  if (last < 0) {
    diags.push_back({Severity::Error, {1, 1}, "the tape has no operations", ""});
    return nullptr;
  }
  Tape& t = em.tape();
  int dim = vars[2] >= 0 ? 3 : 2;
  for (int i = 0; i < dim; ++i) {
    if (vars[i] < 0) vars[i] = em.fresh();
    t.x_regs.push_back(vars[i]);
  }
  t.x_dim = dim;
  t.source_name = file.name();
  std::string stem = file.name();
  if (size_t slash = stem.find_last_of('/'); slash != std::string::npos) stem = stem.substr(slash + 1);
  if (stem.size() > 3) stem = stem.substr(0, stem.size() - 3);
  t.object_name = stem;
  t.f_reg = em.op(Op::Neg, last);
  finalize_tape(em, true);
  return std::make_shared<Tape>(std::move(t));
}

}  // namespace hfx
