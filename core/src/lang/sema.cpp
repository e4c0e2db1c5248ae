// Name resolution and checks on the syntax tree: fills Expr/Stmt::ref and Object::scalars,
// reports semantic errors and the warnings about the original's surprising precedence.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <string>

#include <strings.h>

#include "frontend.h"
#include "hfx/library.h"
#include "hfx/opcodes.h"
#include "lexer.h"

namespace hfx {
namespace {

using ast::BinOp;
using ast::Expr;
using ast::Ref;
using ast::Stmt;
using ast::UnOp;

std::string line_of(SourceLoc loc) { return "line " + std::to_string(loc.line); }

std::string plural(int n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// Case-insensitive edit distance (for "did you mean").
int edit_distance(std::string_view a, std::string_view b) {
  std::vector<int> prev(b.size() + 1), row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      int same = std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, row);
  }
  return prev[b.size()];
}

bool is_level1(BinOp op) {
  return op == BinOp::Add || op == BinOp::Sub || op == BinOp::Union || op == BinOp::Inter || op == BinOp::Diff ||
         op == BinOp::Product;
}
bool is_setop(BinOp op) { return op == BinOp::Union || op == BinOp::Inter || op == BinOp::Diff || op == BinOp::Product; }

const char* op_text(BinOp op) {
  switch (op) {
    case BinOp::Add: return "+";
    case BinOp::Sub: return "-";
    case BinOp::Union: return "|";
    case BinOp::Inter: return "&";
    case BinOp::Diff: return "\\";
    case BinOp::Product: return "@";
    default: return "?";
  }
}
const char* unop_text(UnOp op) { return op == UnOp::Neg ? "-" : op == UnOp::Plus ? "+" : "~"; }

class Sema {
 public:
  Sema(ast::Module& module, std::vector<Diagnostic>& diags) : module_(module), diags_(diags) {}

  void run() {
    for (size_t i = 0; i < module_.objects.size(); ++i) check_object(static_cast<int>(i));
  }

 private:
  void error(SourceLoc loc, std::string message, std::string hint = "") {
    budget_.error(loc, std::move(message), std::move(hint));
  }
  void warning(SourceLoc loc, std::string message, std::string hint) {
    if (budget_.spent()) return;
    diags_.push_back({Severity::Warning, loc, std::move(message), std::move(hint)});
  }

  int find_object(const std::string& name) const {
    for (size_t i = 0; i < module_.objects.size(); ++i)
      if (module_.objects[i].name == name) return static_cast<int>(i);
    return -1;
  }
  // Index of a declared array of the current object, or -1.
  int find_array(const std::string& name) const {
    for (size_t i = 0; i < obj_->arrays.size(); ++i)
      if (obj_->arrays[i].name == name) return static_cast<int>(i);
    return -1;
  }
  static bool is_function_name(const std::string& name) {
    return find_builtin(name) != nullptr || lib::find(name) >= 0;
  }
  static std::string function_spelling(const std::string& name) {
    int i = lib::find(name);
    return i >= 0 ? std::string(lib::functions()[i].name) : name;
  }

  // ---- objects ----
  void check_object(int index) {
    obj_index_ = index;
    obj_ = &module_.objects[index];
    ast::Object& o = *obj_;
    o.scalars.clear();
    scalar_slot_.clear();
    assigned_at_.clear();
    reported_.clear();

    int first = find_object(o.name);
    if (first != index)
      error(o.loc, "object '" + o.spelling + "' is defined twice", "the first definition is at " + line_of(module_.objects[first].loc));
    if (is_function_name(o.name))
      error(o.loc, "the object name '" + o.spelling + "' is the name of a " +
                       (find_builtin(o.name) ? "built-in" : "library") + " function",
            "choose another name for the object");
    else if (o.name == "x" || o.name == "a" || o.name == "s")
      error(o.loc, "'" + o.spelling + "' is reserved for a parameter array and cannot name an object", "choose another name");
    if (o.x_dim == 0)
      error(o.loc, "object '" + o.spelling + "' has no x[n] parameter",
            "the parameters are x[n], a[m] and optionally s[k]: " + o.spelling + "(x[3], a[1])");
    else if (o.a_dim == 0)
      error(o.loc, "object '" + o.spelling + "' has no a[m] parameter",
            "declare a[1] even if the object does not use it: " + o.spelling + "(x[" + std::to_string(o.x_dim) + "], a[1])");

    for (size_t i = 0; i < o.arrays.size(); ++i) {
      const ast::ArrayDecl& d = o.arrays[i];
      int prev = find_array(d.name);
      if (d.name == "x" || d.name == "a" || d.name == "s")
        error(d.loc, "'" + d.spelling + "' is a parameter array and cannot be declared again", "choose another name");
      else if (is_function_name(d.name))
        error(d.loc, "the array name '" + d.spelling + "' is the name of a function", "choose another name");
      else if (d.name == o.name)
        error(d.loc, "the array '" + d.spelling + "' has the name of its object", "choose another name");
      else if (prev != static_cast<int>(i))
        error(d.loc, "array '" + d.spelling + "' is declared twice", "the first declaration is at " + line_of(o.arrays[prev].loc));
    }

    collect_assignments(o.body);
    for (Stmt& s : o.body) check_stmt(s);
    if (o.result) check_value(*o.result);
  }

  // Where each scalar is first assigned (for the "used before it is assigned" hint).
  void collect_assignments(const std::vector<Stmt>& body) {
    for (const Stmt& s : body) {
      if (s.kind == Stmt::Kind::Assign) assigned_at_.emplace(s.name, s.loc);
      collect_assignments(s.body);
      collect_assignments(s.else_body);
    }
  }

  // ---- statements ----
  void check_stmt(Stmt& s) {
    switch (s.kind) {
      case Stmt::Kind::Assign:
        check_value(*s.value);
        assign_scalar(s);
        break;
      case Stmt::Kind::AssignIndex: {
        check_value(*s.index);
        check_value(*s.value);
        int size = 0;
        if (resolve_array(s.name, s.spelling, s.name_loc, true, s.ref, s.ref_index, size))
          check_constant_index(*s.index, s.spelling, size);
        break;
      }
      case Stmt::Kind::AssignArray: {
        int size = 0;
        if (resolve_array(s.name, s.spelling, s.name_loc, true, s.ref, s.ref_index, size) &&
            static_cast<int>(s.literal.size()) != size)
          error(s.name_loc, "array '" + s.spelling + "' has " + plural(size, "element") + " but the literal has " +
                                std::to_string(s.literal.size()),
                "give exactly " + plural(size, "number") + " in [...]");
        break;
      }
      case Stmt::Kind::If:
      case Stmt::Kind::While:
        check_value(*s.cond);
        for (Stmt& b : s.body) check_stmt(b);
        for (Stmt& b : s.else_body) check_stmt(b);
        break;
    }
  }

  void assign_scalar(Stmt& s) {
    const std::string& n = s.name;
    if (n == "x" || n == "a") {
      error(s.name_loc, "cannot assign to '" + s.spelling + "': the parameter arrays x and a are read-only",
            "copy the values into a local array or variable instead");
      return;
    }
    if (n == "s" && !obj_->has_s) return no_s(s.name_loc);
    if (n == "s" || find_array(n) >= 0) {
      error(s.name_loc, "'" + s.spelling + "' is an array; assign an element (" + s.spelling + "[1] = ...) or the whole array (" +
                            s.spelling + " = [...])");
      return;
    }
    if (n == obj_->name) {
      error(s.name_loc, "the object's name '" + s.spelling + "' can only be assigned once, as the final result");
      return;
    }
    if (is_function_name(n)) {
      error(s.name_loc, "'" + s.spelling + "' is the name of a function and cannot be a variable", "choose another name");
      return;
    }
    auto it = scalar_slot_.find(n);
    if (it == scalar_slot_.end()) {
      it = scalar_slot_.emplace(n, static_cast<int>(obj_->scalars.size())).first;
      obj_->scalars.push_back(n);
    }
    s.ref = Ref::Scalar;
    s.ref_index = it->second;
  }

  void no_s(SourceLoc loc) {
    error(loc, "'s' is used but object '" + obj_->spelling + "' declares no s[] parameter",
          "add s[k] to the parameters: " + obj_->spelling + "(x[" + std::to_string(obj_->x_dim) + "], a[" +
              std::to_string(obj_->a_dim) + "], s[3])");
  }

  // An array named `name` (x, a, s or declared): sets ref/index/size, or reports why not.
  bool resolve_array(const std::string& name, const std::string& spelling, SourceLoc loc, bool write, Ref& ref,
                     int& index, int& size) {
    if (name == "x" || name == "a") {
      if (write) {
        error(loc, "cannot assign to '" + spelling + "': the parameter arrays x and a are read-only",
              "copy the values into a local array: array v[N];");
        return false;
      }
      ref = name == "x" ? Ref::X : Ref::A;
      size = name == "x" ? obj_->x_dim : obj_->a_dim;
      return true;
    }
    if (name == "s") {
      if (!obj_->has_s) {
        no_s(loc);
        return false;
      }
      ref = Ref::S;
      size = obj_->s_dim;
      return true;
    }
    int i = find_array(name);
    if (i >= 0) {
      ref = Ref::Array;
      index = i;
      size = obj_->arrays[i].size;
      return true;
    }
    if (name == obj_->name) {
      error(loc, "the object's name '" + spelling + "' is not an array", "declare an array with another name: array v[N];");
    } else if (scalar_slot_.count(name) || assigned_at_.count(name)) {
      error(loc, "'" + spelling + "' is a scalar variable, not an array",
            "declare an array with another name: array " + spelling + "2[N];");
    } else {
      error(loc, "array '" + spelling + "' is not declared",
            "declare it at the top of the object: array " + spelling + "[N];");
    }
    return false;
  }

  // A literal index (possibly signed) must lie in 1..size (indices are rounded half up).
  void check_constant_index(const Expr& index, const std::string& spelling, int size) {
    double v = 0;
    if (index.kind == Expr::Kind::Number) {
      v = index.number;
    } else if (index.kind == Expr::Kind::Unary && (index.unop == UnOp::Neg || index.unop == UnOp::Plus) &&
               index.args[0]->kind == Expr::Kind::Number) {
      v = index.unop == UnOp::Neg ? -index.args[0]->number : index.args[0]->number;
    } else {
      return;
    }
    double k = std::floor(v + 0.5);
    if (k < 1 || k > size) {
      std::string shown = k == v ? std::to_string(static_cast<long long>(std::max(-1e18, std::min(1e18, k))))
                                 : std::string(index.spelling.empty() ? "" : index.spelling);
      if (shown.empty()) shown = std::to_string(v);
      error(index.loc, "index " + shown + " is out of range: '" + spelling + "' has " + plural(size, "element"),
            "indices run from 1 to " + std::to_string(size));
    }
  }

  // ---- expressions ----
  void check_value(Expr& e) {
    switch (e.kind) {
      case Expr::Kind::Number: return;
      case Expr::Kind::String:
        error(e.loc, "a string is only allowed as a text argument of a library function");
        return;
      case Expr::Kind::Name: return resolve_scalar(e);
      case Expr::Kind::Index: {
        check_value(*e.args[0]);
        int size = 0;
        if (resolve_array(e.name, e.spelling, e.loc, false, e.ref, e.ref_index, size))
          check_constant_index(*e.args[0], e.spelling, size);
        return;
      }
      case Expr::Kind::Unary: check_value(*e.args[0]); return;
      case Expr::Kind::Binary:
        warn_binary(e);
        check_value(*e.args[0]);
        check_value(*e.args[1]);
        return;
      case Expr::Kind::Call: return check_call(e);
    }
  }

  void resolve_scalar(Expr& e) {
    auto it = scalar_slot_.find(e.name);
    if (it != scalar_slot_.end()) {
      e.ref = Ref::Scalar;
      e.ref_index = it->second;
      return;
    }
    const std::string& n = e.name;
    if (n == "s" && !obj_->has_s) return no_s(e.loc);
    if (n == "x" || n == "a" || n == "s" || find_array(n) >= 0) {
      error(e.loc, "array '" + e.spelling + "' is used as a number", "use an element such as " + e.spelling + "[1]");
      return;
    }
    if (n == obj_->name) {
      error(e.loc, "the object's name '" + e.spelling + "' can only be used as the target of the final assignment",
            "keep intermediate values in another variable");
      return;
    }
    if (is_function_name(n) || find_object(n) >= 0) {
      error(e.loc, "'" + e.spelling + "' is a function; call it with its arguments: " + e.spelling + "(...)");
      return;
    }
    if (!reported_.insert(n).second) return;  // one message per variable
    auto later = assigned_at_.find(n);
    if (later != assigned_at_.end())
      error(e.loc, "variable '" + e.spelling + "' is used before it is assigned",
            "its first assignment is at " + line_of(later->second) + ", after this use");
    else
      error(e.loc, "variable '" + e.spelling + "' is used before it is assigned",
            "'" + e.spelling + "' is never assigned in '" + obj_->spelling + "'; assign it first: " + e.spelling + " = ...;");
  }

  // The precedence warnings: the original's rules differ from ordinary mathematics.
  void warn_binary(const Expr& e) {
    const Expr& l = *e.args[0];
    if (e.binop == BinOp::Pow && l.kind == Expr::Kind::Unary && !l.parenthesized && l.unop != UnOp::Not) {
      std::string u = unop_text(l.unop);
      warning(l.loc, "'" + u + "' applies before '^': " + u + "x^2 is (" + u + "x)^2 here",
              "write " + u + "(x^2) if you meant that; write (" + u + "x)^2 to keep this meaning without a warning");
    }
    if (is_level1(e.binop) && l.kind == Expr::Kind::Binary && is_level1(l.binop) && !l.parenthesized &&
        (is_setop(e.binop) || is_setop(l.binop)) && l.binop != e.binop) {
      std::string a = op_text(l.binop), b = op_text(e.binop);
      warning(e.loc, "'" + a + "' and '" + b + "' have the same precedence: p " + a + " q " + b + " r is (p " + a +
                         " q) " + b + " r",
              "add parentheses to make the order explicit");
    }
    if (e.binop == BinOp::Product)
      warning(e.loc, "'@' is evaluated as the intersection '&' (as in the original interpreter)",
              "write '&' to say so");
  }

  // ---- calls ----
  void check_call(Expr& e) {
    const std::string& n = e.name;
    int argc = static_cast<int>(e.args.size());
    if (const OpInfo* op = find_builtin(n)) {
      e.ref = Ref::Builtin;
      e.ref_index = static_cast<int>(op->op);
      std::string sig = std::string(op->name) + (op->arity == 1 ? "(v)" : "(a, b)");
      if (argc != op->arity)
        error(e.loc, "'" + e.spelling + "' takes " + plural(op->arity, "argument") + ", got " + std::to_string(argc),
              "write " + sig);
      for (int i = 0; i < argc; ++i) check_number_arg(e, i, sig);
      return;
    }
    int li = lib::find(n);
    if (li >= 0) {
      const lib::Function& f = lib::functions()[li];
      e.ref = Ref::Library;
      e.ref_index = li;
      int want = static_cast<int>(std::strlen(f.params));
      if (argc != want)
        error(e.loc, "'" + std::string(f.name) + "' takes " + plural(want, "argument") + ", got " + std::to_string(argc),
              std::string("its signature is ") + f.signature);
      for (int i = 0; i < std::min(argc, want); ++i) {
        char kind = f.params[i];
        if (kind == 'r') check_number_arg(e, i, f.signature);
        else if (kind == 's') check_string_arg(e, i, f.signature);
        else check_array_arg(e, i, f.signature);
      }
      return;
    }
    int oi = find_object(n);
    if (oi >= 0) return check_object_call(e, oi);
    std::string hint = suggest(n);
    error(e.loc, "unknown function '" + e.spelling + "'",
          hint.empty() ? "it is not a built-in, a library function or an object defined earlier in the file"
                       : "did you mean '" + hint + "'?");
  }

  std::string suggest(const std::string& name) const {
    std::string best;
    int best_d = 1 << 30;
    auto consider = [&](std::string_view cand) {
      int d = edit_distance(name, cand);
      if (d < best_d) {
        best_d = d;
        best = std::string(cand);
      }
    };
    for (const OpInfo& info : kOpInfo)
      if (info.flags & kOpBuiltin) consider(info.name);
    for (const lib::Function& f : lib::functions()) consider(f.name);
    for (int i = 0; i < obj_index_; ++i) consider(module_.objects[i].spelling);
    int limit = name.size() <= 3 ? 1 : name.size() <= 6 ? 2 : 3;
    return best_d <= limit ? best : std::string();
  }

  std::string arg_name(const Expr& call, int i) const {
    return "argument " + std::to_string(i + 1) + " of '" + function_spelling(call.name) + "'";
  }

  void check_number_arg(Expr& call, int i, const std::string& sig) {
    Expr& a = *call.args[i];
    if (a.kind == Expr::Kind::Name && (a.name == "x" || a.name == "a" || a.name == "s" || find_array(a.name) >= 0) &&
        !scalar_slot_.count(a.name)) {
      error(a.loc, arg_name(call, i) + " must be a number, but '" + a.spelling + "' is an array",
            "its signature is " + sig + "; pass an element such as " + a.spelling + "[1]");
      return;
    }
    if (a.kind == Expr::Kind::String) {
      error(a.loc, arg_name(call, i) + " must be a number, not a string", "its signature is " + sig);
      return;
    }
    check_value(a);
  }

  void check_string_arg(Expr& call, int i, const std::string& sig) {
    Expr& a = *call.args[i];
    if (a.kind != Expr::Kind::String) {
      error(a.loc, arg_name(call, i) + " must be a string in double quotes", "its signature is " + sig);
      return;
    }
    check_string_choice(call, i, lib::functions()[call.ref_index]);
  }

  // A function that names its accepted texts (Function::choices) gets a wrong one reported
  // here, at compile time, with the valid list.
  void check_string_choice(Expr& call, int i, const lib::Function& f) {
    if (!f.choices) return;
    const std::string& text = call.args[i]->name;
    std::string valid;
    for (const char* const* c = f.choices; *c; ++c) {
      if (strcasecmp(text.c_str(), *c) == 0) return;
      valid += std::string(valid.empty() ? "" : ", ") + "\"" + *c + "\"";
    }
    error(call.args[i]->loc, arg_name(call, i) + " must be one of " + valid + " (any case), not \"" + text + "\"",
          std::string("its signature is ") + f.signature);
  }

  void check_array_arg(Expr& call, int i, const std::string& sig) {
    Expr& a = *call.args[i];
    if (a.kind != Expr::Kind::Name) {
      error(a.loc, arg_name(call, i) + " must be an array (x, a, s or a declared array), found an expression",
            "its signature is " + sig);
      if (a.kind != Expr::Kind::String) check_value(a);
      return;
    }
    bool array_name = a.name == "x" || a.name == "a" || a.name == "s" || find_array(a.name) >= 0;
    if (!array_name && (scalar_slot_.count(a.name) || assigned_at_.count(a.name))) {
      error(a.loc, arg_name(call, i) + " must be an array, but '" + a.spelling + "' is a scalar variable",
            "its signature is " + sig);
      return;
    }
    int size = 0;
    resolve_array(a.name, a.spelling, a.loc, false, a.ref, a.ref_index, size);
  }

  // Obj(xarr, aarr[, sarr]) with array names; sizes against the callee's parameters.
  void check_object_call(Expr& e, int oi) {
    const ast::Object& callee = module_.objects[oi];
    if (oi == obj_index_) {
      error(e.loc, "object '" + callee.spelling + "' cannot call itself", "objects are not recursive");
      return;
    }
    if (oi > obj_index_) {
      error(e.loc, "object '" + callee.spelling + "' is defined after '" + obj_->spelling +
                       "'; an object can only call objects defined before it",
            "move '" + callee.spelling + "' above '" + obj_->spelling + "' in the file");
      return;
    }
    e.ref = Ref::Object;
    e.ref_index = oi;
    int argc = static_cast<int>(e.args.size());
    // The callee's s size: what it declares, or 1 when it declares no s (the original reports
    // 1; the compiler gives every object that one cell).
    const int s_size = callee.has_s ? callee.s_dim : 1;
    std::string form = callee.spelling + "(x, a" + (s_size == 1 ? "[, s]" : ", s") + ")";
    if (argc < 2 || argc > 3) {
      error(e.loc, "object '" + callee.spelling + "' is called with " + plural(argc, "argument") + "; it takes 2 or 3 arrays",
            "write " + form);
      return;
    }
    // The original's rule: every array has exactly the callee's size ("wrong number of items
    // in array"; a callee without s has size 1, so its sarr has one element), and without an
    // s array the callee runs on the caller's s[1], so its s must have one element (declared
    // s[1], or none).
    static const char* kWrong = "wrong number of items in array: ";
    if (argc == 2 && s_size != 1)
      error(e.loc,
            kWrong + std::string("'") + callee.spelling + "' declares s[" + std::to_string(callee.s_dim) +
                "], but a call without an s array gives it one attribute, the caller's s[1]",
            "pass an s array of exactly " + plural(callee.s_dim, "element") + " as the third argument: " +
                callee.spelling + "(x, a, sarr)");
    static const char* kRole[] = {"x", "a", "s"};
    int want[] = {callee.x_dim, callee.a_dim, s_size};
    for (int i = 0; i < argc; ++i) {
      Expr& a = *e.args[i];
      if (a.kind != Expr::Kind::Name) {
        error(a.loc, std::string("argument ") + std::to_string(i + 1) + " of object '" + callee.spelling +
                         "' must be an array name (its " + kRole[i] + " array), found an expression",
              "write " + form);
        continue;
      }
      int size = 0;
      if (scalar_slot_.count(a.name)) {
        error(a.loc, std::string("argument ") + std::to_string(i + 1) + " of object '" + callee.spelling +
                         "' must be an array, but '" + a.spelling + "' is a scalar variable",
              "write " + form);
        continue;
      }
      if (!resolve_array(a.name, a.spelling, a.loc, false, a.ref, a.ref_index, size)) continue;
      if (size == want[i]) continue;
      std::string declared = i == 2 && !callee.has_s
                                 ? std::string("declares no s[], so its s has 1 element (s[1])")
                                 : "declares " + std::string(kRole[i]) + "[" + std::to_string(want[i]) + "]";
      error(a.loc,
            kWrong + std::string("the ") + kRole[i] + " array passed to '" + callee.spelling + "' has " +
                plural(size, "element") + ", but '" + callee.spelling + "' " + declared,
            "pass an array of exactly " + plural(want[i], "element") + ": declare one (e.g. 'array t[" +
                std::to_string(want[i]) + "];'), fill it and pass it");
    }
  }

  ast::Module& module_;
  std::vector<Diagnostic>& diags_;
  ast::Object* obj_ = nullptr;
  int obj_index_ = 0;
  ErrorBudget budget_{diags_};
  std::map<std::string, int> scalar_slot_;       // scalars assigned so far -> slot
  std::map<std::string, SourceLoc> assigned_at_;  // every scalar assignment (first one)
  std::set<std::string> reported_;
};

}  // namespace

void check_module(ast::Module& module, const SourceFile& file, std::vector<Diagnostic>& diags) {
  (void)file;
  Sema(module, diags).run();
}

}  // namespace hfx
