// AST -> tape for one object and fixed a[]: a symbolic execution of the program in which
// every value is a register of the Emitter (constants included). Known values fold as they
// go, loops whose condition folds are unrolled, data-dependent `if`s become selects with
// each branch's runtime errors guarded by its condition, and what cannot be straightened
// (a while loop whose condition depends on x) stays a loop over loop-carried registers.
#include "hfx/compile.h"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "hfx/call_operands.h"
#include "hfx/library.h"
#include "ir/emitter.h"
#include "ir/kernels.h"
#include "lang/ast.h"
#include "library/color_lut.h"
#include "lower.h"

namespace hfx {
namespace {

using ast::Expr;
using ast::Ref;
using ast::Stmt;

// A variable or array element: its value register and a 0/1 register "has been assigned".
// Invariant: val < 0 exactly when def is the constant 0.
struct Slot {
  int val = -1;
  int def = -1;
  bool operator==(const Slot& o) const { return val == o.val && def == o.def; }
  bool operator<(const Slot& o) const { return val != o.val ? val < o.val : def < o.def; }
};

struct Env {
  std::vector<Slot> scalars;
  std::vector<std::vector<Slot>> arrays;
  std::vector<Slot> x, a, s;
  bool operator==(const Env& o) const {
    return scalars == o.scalars && arrays == o.arrays && s == o.s;
  }
};

// What a loop body may change: filled before a loop is compiled as a real loop.
struct Assigned {
  std::set<int> scalars;
  std::set<int> arrays;
  bool s = false;
  bool x = false, a = false;  // arrays passed as modifiable library arguments
};

// Compiling took more work or made a longer tape than CompileOptions allows.
struct OverBudget {
  std::string message, hint;
};

class Compiler {
 public:
  Compiler(const Program& program, const CompileOptions& options, std::vector<Diagnostic>& diags)
      : program_(program), module_(*program.module()), options_(options), diags_(diags) {}

  std::shared_ptr<Tape> run(int object_index) {
    object_ = object_index;
    const ast::Object& obj = module_.objects[object_index];
    if (options_.a.size() > static_cast<size_t>(obj.a_dim)) {
      diags_.push_back({Severity::Error, obj.loc,
                        "object '" + obj.spelling + "' takes " + std::to_string(obj.a_dim) + " parameter(s) a[], got " +
                            std::to_string(options_.a.size()),
                        "pass at most " + std::to_string(obj.a_dim) + " values"});
      return nullptr;
    }
    if (!within_limits(obj)) return nullptr;
    Tape& tape = em_.tape();
    tape.source_name = program_.source().name();
    tape.object_name = obj.spelling;
    tape.x_dim = obj.x_dim;
    tape.s_dim = obj.has_s ? obj.s_dim : 0;
    tape.loop_limit = options_.loop_limit;

    Env env = fresh_env(obj);
    for (int i = 0; i < obj.x_dim; ++i) {
      int r = em_.fresh();
      tape.x_regs.push_back(r);
      env.x.push_back({r, em_.true_reg()});
    }
    for (int i = 0; i < obj.a_dim; ++i) {
      double v = i < static_cast<int>(options_.a.size()) ? options_.a[i] : 0.0;
      env.a.push_back({em_.constant(v), em_.true_reg()});
    }
    for (int i = 0; i < tape.s_dim; ++i) {
      int r = em_.fresh();
      tape.s_in_regs.push_back(r);
      env.s.push_back({r, em_.true_reg()});
    }
    // An object without s[] still has the cell s[1] (the original reports s size 1), at 0:
    // two-argument object calls run their callee on it (object_call). It is no output.
    if (env.s.empty()) env.s.push_back({c0(), em_.true_reg()});
    int f = -1;
    try {
      statements(obj.body, env, obj);
      f = value(*obj.result, env, obj);
    } catch (const OverBudget& e) {
      error(obj.loc, e.message, e.hint);
      return nullptr;
    }
    ++nodes_;  // the assignment of the result
    tape.f_reg = f;
    tape.interpreted_nodes = nodes_;
    // The loop limit is on the trips of all loops at a point; the unrolled ones are done
    // (counted whichever branch they are in), the loops left count the rest at run time.
    if (unrolled_trips_ > options_.loop_limit) {
      error(obj.loc, "the while loops of object '" + obj.spelling + "' run more than the iteration limit (" +
                         std::to_string(options_.loop_limit) + ") at every point",
            "raise the limit (--loop-limit N on the commands; loop_limit in CompileOptions, hfx_compile_limits and "
            "Python's compile()) or shorten the loops");
      return nullptr;
    }
    tape.loop_limit = options_.loop_limit - unrolled_trips_;
    for (int i = 0; i < tape.s_dim; ++i) tape.s_out_regs.push_back(env.s[i].val);
    finalize_tape(em_, options_.dce);
    if (failed_) return nullptr;
    return std::make_shared<Tape>(std::move(em_.tape()));
  }

 private:
  // Every element is a register: refuse sizes that cannot be meant (and would exhaust memory).
  bool within_limits(const ast::Object& obj) {
    constexpr long kMaxElements = 1 << 20;
    long total = static_cast<long>(obj.x_dim) + obj.a_dim + obj.s_dim;
    for (const ast::ArrayDecl& d : obj.arrays) total += d.size;
    for (const ast::Object& o : module_.objects)
      if (&o != &obj)
        for (const ast::ArrayDecl& d : o.arrays) total += d.size;
    if (obj.x_dim > 1024 || obj.s_dim > 4096 || total > kMaxElements) {
      diags_.push_back({Severity::Error, obj.loc,
                        "object '" + obj.spelling + "' declares too many array elements (" + std::to_string(total) + ")",
                        "hfx supports up to 1024 coordinates x[] and 1,048,576 array elements in all"});
      return false;
    }
    return true;
  }

  Env fresh_env(const ast::Object& obj) {
    Env env;
    env.scalars.assign(obj.scalars.size(), unset());
    for (const ast::ArrayDecl& d : obj.arrays) env.arrays.emplace_back(d.size, unset());
    return env;
  }
  Slot unset() const { return {-1, em_.false_reg()}; }
  int c0() { return em_.constant(0); }
  int loc(SourceLoc l) { return em_.add_loc(l); }

  std::vector<Slot>& array_of(Env& env, Ref ref, int index) {
    switch (ref) {
      case Ref::X: return env.x;
      case Ref::A: return env.a;
      case Ref::S: return env.s;
      case Ref::Array: return env.arrays.at(index);
      default: throw std::logic_error("not an array reference");
    }
  }

  // Reads a slot; raises "not assigned" on the paths where it has no value.
  int read(const Slot& slot, const std::string& what, SourceLoc where) {
    if (slot.val < 0) {
      em_.assert_true(em_.false_reg(), what + " is used before it is assigned", guard_, loc(where));
      return c0();
    }
    if (slot.def != em_.true_reg())
      em_.assert_true(slot.def, what + " is used before it is assigned on this path", guard_, loc(where));
    return slot.val;
  }

  // One step of compiling (an expression or statement visited); refuses to go on past the
  // budget or the tape size of CompileOptions, long before time or memory run out.
  void spend() {
    if (++work_ > options_.max_compile_work) {
      const ast::Object& top = module_.objects[object_];
      throw OverBudget{"compiling object '" + top.spelling + "' takes more than " + std::to_string(options_.max_compile_work) +
                           " steps (the compile budget)",
                       "the model expands to a very large tape (object calls nested many levels deep, long loops "
                       "unrolled?); raise the budget with --compile-limit N on the commands (max_compile_work in CompileOptions "
                       "and hfx_compile_limits, compile_limit in Python's compile())"};
    }
    if (em_.tape().code.size() > options_.max_tape_size) {
      const ast::Object& top = module_.objects[object_];
      throw OverBudget{"the tape of object '" + top.spelling + "' grows beyond " + std::to_string(options_.max_tape_size) +
                           " instructions (the tape-size limit)",
                       "raise it with --tape-limit N on the commands (max_tape_size in CompileOptions and hfx_compile_limits, "
                       "tape_limit in Python's compile())"};
    }
  }

  // ---- expressions -------------------------------------------------------------------
  int value(const Expr& e, Env& env, const ast::Object& obj) {
    ++nodes_;
    spend();
    switch (e.kind) {
      case Expr::Kind::Number: return em_.constant(e.number);
      case Expr::Kind::String: return c0();  // only meaningful as a library argument
      case Expr::Kind::Name: {
        if (e.ref == Ref::Scalar) return read(env.scalars.at(e.ref_index), "variable '" + e.spelling + "'", e.loc);
        // A whole array where a number is expected: sema reports it; be robust.
        return c0();
      }
      case Expr::Kind::Index: return element(array_of(env, e.ref, e.ref_index), *e.args[0], e.spelling, env, obj, e.loc);
      case Expr::Kind::Unary: {
        int a = value(*e.args[0], env, obj);
        switch (e.unop) {
          case ast::UnOp::Plus: return a;
          case ast::UnOp::Neg:
          case ast::UnOp::Negate: return em_.op(Op::Neg, a);
          case ast::UnOp::Not: return em_.op(Op::Not, a);
        }
        return a;
      }
      case Expr::Kind::Binary: {
        int a = value(*e.args[0], env, obj);
        int b = value(*e.args[1], env, obj);
        return em_.op(binary_op(e.binop), a, b, -1, guard_, loc(e.loc));
      }
      case Expr::Kind::Call:
        if (e.ref == Ref::Builtin) {
          Op op = static_cast<Op>(e.ref_index);
          int a = e.args.size() > 0 ? value(*e.args[0], env, obj) : c0();
          int b = e.args.size() > 1 ? value(*e.args[1], env, obj) : -1;
          return em_.op(op, a, b, -1, guard_, loc(e.loc));
        }
        if (e.ref == Ref::Library) return library_call(e, env, obj);
        if (e.ref == Ref::Object) return object_call(e, env, obj);
        return c0();
    }
    return c0();
  }

  static Op binary_op(ast::BinOp op) {
    switch (op) {
      case ast::BinOp::Add: return Op::Add;
      case ast::BinOp::Sub: return Op::Sub;
      case ast::BinOp::Mul: return Op::Mul;
      case ast::BinOp::Div: return Op::Div;
      case ast::BinOp::Pow: return Op::Pow;
      case ast::BinOp::Union: return Op::Union;
      case ast::BinOp::Inter: return Op::Inter;
      case ast::BinOp::Diff: return Op::Diff;
      case ast::BinOp::Product: return Op::Inter;  // see docs/language.md: the FRep Cartesian product
      case ast::BinOp::Lt: return Op::Lt;
      case ast::BinOp::Gt: return Op::Gt;
      case ast::BinOp::Le: return Op::Le;
      case ast::BinOp::Ge: return Op::Ge;
      case ast::BinOp::Eq: return Op::Eq;
      case ast::BinOp::Ne: return Op::Ne;
      case ast::BinOp::And: return Op::And;
      case ast::BinOp::Or: return Op::Or;
    }
    return Op::Add;
  }

  int condition(const Expr& e, Env& env, const ast::Object& obj) { return em_.op(Op::Truth, value(e, env, obj)); }

  // arr[index] with HyperFun's rounding and range check.
  int element(std::vector<Slot>& arr, const Expr& index, const std::string& name, Env& env, const ast::Object& obj,
              SourceLoc where) {
    int idx = value(index, env, obj);
    int n = static_cast<int>(arr.size());
    double v;
    if (em_.is_const(idx, &v)) {
      double k = kernels::round_half_up(v);
      if (k < 1 || k > n) {
        em_.assert_true(em_.false_reg(), index_message(name, k, n), guard_, loc(where));
        return c0();
      }
      int i = static_cast<int>(k);
      return read(arr[i - 1], "'" + name + "[" + std::to_string(i) + "]'", where);
    }
    std::vector<int32_t> vals, defs;
    bool all_defined = true;
    for (const Slot& s : arr) {
      vals.push_back(s.val < 0 ? c0() : s.val);
      defs.push_back(s.def);
      all_defined &= s.def == em_.true_reg();
    }
    int l = loc(where);
    int r = em_.load(idx, vals, guard_, l);
    if (!all_defined) {
      int d = em_.load(idx, defs, guard_, l);
      em_.assert_true(d, "an element of '" + name + "' is used before it is assigned", guard_, l);
    }
    return r;
  }

  static std::string index_message(const std::string& name, double k, int n) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", k);
    return "index " + std::string(buf) + " is out of range for '" + name + "' (1.." + std::to_string(n) + ")";
  }

  int library_call(const Expr& e, Env& env, const ast::Object& obj) {
    const lib::Function& fn = lib::functions()[e.ref_index];
    std::string kinds = fn.params;
    std::vector<int32_t> operands;
    std::vector<int> outputs;
    struct Out { std::vector<Slot>* arr; std::vector<int> regs; };
    std::vector<Out> outs;
    bool all_const = true;
    int l = loc(e.loc);
    for (size_t i = 0; i < kinds.size() && i < e.args.size(); ++i) {
      const Expr& arg = *e.args[i];
      char kind = kinds[i];
      if (kind == 'r') {
        int v = value(arg, env, obj);
        all_const &= em_.is_const(v);
        operands.push_back(v);
      } else if (kind == 's') {
        operands.push_back(em_.add_string(arg.name));
      } else {
        std::vector<Slot>& arr = array_of(env, arg.ref, arg.ref_index);
        operands.push_back(static_cast<int32_t>(arr.size()));
        for (const Slot& s : arr) {
          if (s.def != em_.true_reg())
            em_.assert_true(s.def, "some items of array '" + arg.spelling + "' are unassigned when it is passed to " +
                                       fn.name, guard_, loc(arg.loc));
          int v = s.val < 0 ? c0() : s.val;
          all_const &= em_.is_const(v);
          operands.push_back(v);
        }
        if (kind == 'w') {
          Out o{&arr, {}};
          for (size_t k = 0; k < arr.size(); ++k) {
            int r = em_.fresh();
            o.regs.push_back(r);
            operands.push_back(r);
            outputs.push_back(r);
          }
          outs.push_back(std::move(o));
        }
      }
    }
    // A colour-space function: its values depend on what the model's RGB is.
    std::vector<std::string> texts;
    for_each_call_param(fn.params, operands.data(), [&](const CallParam<int32_t>& p) {
      if (p.kind == 's') texts.push_back(em_.tape().strings[p.regs[0]]);
    });
    const bool colour = reads_color_space(e.ref_index, texts);
    if (colour) em_.tape().uses_color_space = true;
    const bool own_colour = colour && options_.color && !lib::tex::is_builtin_srgb(*options_.color);
    if (all_const && options_.fold && !own_colour) {
      double result;
      std::vector<std::vector<double>> outv;
      if (fold_call(fn, kinds, operands, result, outv)) {
        size_t k = 0;
        for (Out& o : outs) {
          for (size_t j = 0; j < o.arr->size(); ++j) (*o.arr)[j] = {em_.constant(outv[k][j]), em_.true_reg()};
          ++k;
        }
        return em_.constant(result);
      }
    }
    if (options_.lower || own_colour) {
      // Expanded into ops where an expansion exists (batch, interval and pruning see inside).
      std::vector<LoweredArg> largs(kinds.size());
      for_each_call_param(fn.params, operands.data(), [&](const CallParam<int32_t>& p) {
        LoweredArg& arg = largs[p.index];
        if (p.kind == 'r') arg.value = p.regs[0];
        else if (p.kind == 's') arg.text = em_.tape().strings[p.regs[0]];
        else arg.elements.assign(p.regs, p.regs + p.n);
      });
      int result = -1;
      const bool lowered =
          lower_call(em_, e.ref_index, largs, guard_, l, result, own_colour ? options_.color.get() : nullptr);
      if (lowered) {
        size_t o = 0;
        for (size_t i = 0; i < kinds.size(); ++i)
          if (kinds[i] == 'w') {
            Out& out = outs[o++];
            for (size_t j = 0; j < out.arr->size() && j < largs[i].elements.size(); ++j)
              (*out.arr)[j] = {largs[i].elements[j], em_.true_reg()};
          }
        return result;
      }
    }
    int r = em_.call(e.ref_index, operands, outputs, guard_, l, outs.empty());
    for (Out& o : outs)
      for (size_t j = 0; j < o.arr->size(); ++j) (*o.arr)[j] = {o.regs[j], em_.true_reg()};
    return r;
  }

  // Runs a library kernel at compile time; false if it reports an error (then it is
  // left to the evaluator, which reports it where the call is reached).
  bool fold_call(const lib::Function& fn, const std::string& kinds, const std::vector<int32_t>& ops, double& result,
                 std::vector<std::vector<double>>& outv) {
    std::vector<std::vector<double>> buffers;
    std::vector<lib::Arg> args(kinds.size());
    buffers.reserve(kinds.size());
    for_each_call_param(fn.params, ops.data(), [&](const CallParam<const int32_t>& p) {
      lib::Arg& arg = args[p.index];
      if (p.kind == 'r') {
        double v = 0;
        em_.is_const(p.regs[0], &v);
        arg.value = v;
      } else if (p.kind == 's') {
        arg.text = em_.tape().strings[p.regs[0]].c_str();
      } else {
        std::vector<double>& buffer = buffers.emplace_back(p.n);
        for (int k = 0; k < p.n; ++k) em_.is_const(p.regs[k], &buffer[k]);
        arg.data = buffer.data();
        arg.size = p.n;
      }
    });
    lib::Status status;
    result = fn.kernel(args.data(), status);
    if (status.error || !std::isfinite(result)) return false;
    size_t b = 0;
    for (size_t i = 0; i < kinds.size(); ++i) {
      if (kinds[i] == 'a' || kinds[i] == 'w') {
        if (kinds[i] == 'w') outv.push_back(buffers[b]);
        ++b;
      }
    }
    return true;
  }

  // Name(x, a[, s]): the callee is inlined with copies of x and a (sema checked that the
  // sizes are the callee's). Name(x, a, sarr): the callee's s starts as a copy of sarr and
  // is copied back into it (a callee without s has s size 1: its one cell s[1] starts from
  // sarr[1], which only its own two-argument calls can change). Name(x, a): the callee
  // (s[1] or no s) runs on the caller's own s[1], copied in and back (every Env has at
  // least that cell).
  int object_call(const Expr& e, Env& env, const ast::Object& obj) {
    const ast::Object& callee = module_.objects.at(e.ref_index);
    if (++inline_depth_ > 64) {
      error(e.loc, "object calls nested too deeply");
      --inline_depth_;
      return c0();
    }
    Env inner = fresh_env(callee);
    auto copy_in = [&](const Expr& arg, int dim) {
      std::vector<Slot> out = array_of(env, arg.ref, arg.ref_index);
      out.resize(dim, {c0(), em_.true_reg()});
      return out;
    };
    inner.x = copy_in(*e.args[0], callee.x_dim);
    inner.a = copy_in(*e.args[1], callee.a_dim);
    const bool s_arg = e.args.size() > 2;
    if (s_arg)
      inner.s = copy_in(*e.args[2], callee.has_s ? callee.s_dim : 1);  // no s: the one cell s[1]
    else
      inner.s.assign(1, env.s.at(0));
    // A call of the same object on the same values under the same guard gives the same
    // registers: compiled once (without this, objects that call the previous one twice
    // take 2^depth inlinings).
    CallKey key{e.ref_index, guard_, inner.x, inner.a, inner.s};
    int r = -1;
    const CallResult* known = find_call(key);
    if (known) {
      r = known->result;
      inner.s = known->s;
      nodes_ += known->nodes;
    } else {
      const uint64_t nodes_before = nodes_;
      statements(callee.body, inner, callee);
      r = value(*callee.result, inner, callee);
      calls_.back().emplace(std::move(key), CallResult{r, inner.s, nodes_ - nodes_before});
    }
    if (s_arg) {
      std::vector<Slot>& target = array_of(env, e.args[2]->ref, e.args[2]->ref_index);
      for (size_t i = 0; i < target.size() && i < inner.s.size(); ++i) target[i] = inner.s[i];
    } else {
      env.s[0] = inner.s.at(0);
    }
    --inline_depth_;
    return r;
  }

  // ---- statements --------------------------------------------------------------------
  void statements(const std::vector<Stmt>& body, Env& env, const ast::Object& obj) {
    for (const Stmt& s : body) statement(s, env, obj);
  }

  void statement(const Stmt& s, Env& env, const ast::Object& obj) {
    ++nodes_;
    spend();
    switch (s.kind) {
      case Stmt::Kind::Assign: {
        int v = value(*s.value, env, obj);
        if (s.ref == Ref::Scalar) env.scalars.at(s.ref_index) = {v, em_.true_reg()};
        return;
      }
      case Stmt::Kind::AssignIndex: assign_element(s, env, obj); return;
      case Stmt::Kind::AssignArray: {
        std::vector<Slot>& arr = array_of(env, s.ref, s.ref_index);
        for (size_t i = 0; i < arr.size() && i < s.literal.size(); ++i) arr[i] = {em_.constant(s.literal[i]), em_.true_reg()};
        nodes_ += 2 * s.literal.size();  // a number and an element store each
        return;
      }
      case Stmt::Kind::If: if_statement(s, env, obj); return;
      case Stmt::Kind::While: while_statement(s, env, obj); return;
    }
  }

  void assign_element(const Stmt& s, Env& env, const ast::Object& obj) {
    std::vector<Slot>& arr = array_of(env, s.ref, s.ref_index);
    int idx = value(*s.index, env, obj);
    int v = value(*s.value, env, obj);
    int n = static_cast<int>(arr.size());
    double k;
    if (em_.is_const(idx, &k)) {
      k = kernels::round_half_up(k);
      if (k < 1 || k > n) {
        em_.assert_true(em_.false_reg(), index_message(s.spelling, k, n), guard_, loc(s.name_loc));
        return;
      }
      arr[static_cast<int>(k) - 1] = {v, em_.true_reg()};
      return;
    }
    // A data-dependent index: every element becomes a select on the rounded index.
    int r = em_.op(Op::Floor, em_.op(Op::Add, idx, em_.constant(0.5)));
    int ok = em_.op(Op::And, em_.op(Op::Ge, r, em_.constant(1)), em_.op(Op::Le, r, em_.constant(n)));
    em_.assert_true(ok, "index out of range for '" + s.spelling + "' (1.." + std::to_string(n) + ")", guard_,
                    loc(s.name_loc));
    for (int i = 0; i < n; ++i) {
      int hit = em_.op(Op::Eq, r, em_.constant(i + 1));
      Slot old = arr[i];
      arr[i] = {em_.op(Op::Select, hit, v, old.val < 0 ? c0() : old.val), em_.op(Op::Select, hit, em_.true_reg(), old.def)};
    }
  }

  Slot merge(int cond, const Slot& t, const Slot& e) {
    if (t == e) return t;
    if (t.val < 0 && e.val < 0) return t;
    int val = em_.op(Op::Select, cond, t.val < 0 ? c0() : t.val, e.val < 0 ? c0() : e.val);
    int def = em_.op(Op::Select, cond, t.def, e.def);
    return {val, def};
  }

  void merge_all(int cond, std::vector<Slot>& out, const std::vector<Slot>& t, const std::vector<Slot>& e) {
    for (size_t i = 0; i < out.size(); ++i) out[i] = merge(cond, t[i], e[i]);
  }

  int and_guard(int c) { return guard_ < 0 ? c : em_.op(Op::And, guard_, c); }

  void if_statement(const Stmt& s, Env& env, const ast::Object& obj) {
    int c = condition(*s.cond, env, obj);
    double v;
    if (em_.is_const(c, &v)) {
      statements(v != 0 ? s.body : s.else_body, env, obj);
      return;
    }
    int saved_guard = guard_;
    Env else_env = env;
    guard_ = and_guard(c);
    const uint64_t before_then = nodes_;
    statements(s.body, env, obj);
    const uint64_t then_nodes = nodes_ - before_then;
    guard_ = saved_guard;
    int not_c = em_.op(Op::Not, c);
    guard_ = and_guard(not_c);
    statements(s.else_body, else_env, obj);
    const uint64_t else_nodes = nodes_ - before_then - then_nodes;
    nodes_ = before_then + std::min(then_nodes, else_nodes);  // an interpreter runs one branch
    guard_ = saved_guard;
    Env then_env = env;
    merge_all(c, env.scalars, then_env.scalars, else_env.scalars);
    for (size_t i = 0; i < env.arrays.size(); ++i) merge_all(c, env.arrays[i], then_env.arrays[i], else_env.arrays[i]);
    merge_all(c, env.s, then_env.s, else_env.s);
    merge_all(c, env.x, then_env.x, else_env.x);
    merge_all(c, env.a, then_env.a, else_env.a);
  }

  void while_statement(const Stmt& s, Env& env, const ast::Object& obj) {
    int unrolled = 0;
    for (;;) {
      const uint64_t nodes_before = nodes_;
      int c = condition(*s.cond, env, obj);
      double v;
      if (!em_.is_const(c, &v) || !options_.fold) {
        nodes_ = nodes_before;  // dynamic_loop counts the condition
        break;
      }
      if (v == 0) return;
      // Past half the tape-size limit a static loop stays a loop rather than fill the tape.
      if (unrolled >= options_.max_unrolled_iterations ||
          em_.tape().code.size() > std::min<uint64_t>(kMaxUnrolledCode, options_.max_tape_size / 2))
        break;
      ++unrolled;
      ++unrolled_trips_;  // counts against the loop limit on every path (see run())
      Env before = env;
      statements(s.body, env, obj);
      if (env == before && env.x == before.x && env.a == before.a) {
        // The body changes nothing the condition could depend on: it would spin forever.
        em_.assert_true(em_.false_reg(), "this while loop never ends: its condition stays true", guard_, loc(s.loc));
        diags_.push_back({Severity::Warning, s.loc, "this while loop never ends when it is reached: its condition stays true",
                          "make the loop body change a variable of the condition"});
        return;
      }
    }
    dynamic_loop(s, env, obj);
  }

  // A loop that stays a loop: carried variables live in fixed registers.
  void dynamic_loop(const Stmt& s, Env& env, const ast::Object& obj) {
    Assigned as;
    collect(s.body, as);
    std::vector<Slot*> carried;
    for (int i : as.scalars) carried.push_back(&env.scalars[i]);
    for (int i : as.arrays)
      for (Slot& sl : env.arrays[i]) carried.push_back(&sl);
    if (as.s)
      for (Slot& sl : env.s) carried.push_back(&sl);
    if (as.x)
      for (Slot& sl : env.x) carried.push_back(&sl);
    if (as.a)
      for (Slot& sl : env.a) carried.push_back(&sl);
    std::vector<Slot> regs;
    for (Slot* sl : carried) {
      Slot r{em_.fresh(), em_.true_reg()};
      em_.mov(r.val, sl->val < 0 ? c0() : sl->val);
      if (sl->def != em_.true_reg()) {
        r.def = em_.fresh();
        em_.mov(r.def, sl->def);
      }
      *sl = r;
      regs.push_back(r);
    }
    em_.push_scope();
    calls_.emplace_back();  // calls compiled in the body are not valid after it
    int top = em_.label();
    int c = and_guard(condition(*s.cond, env, obj));
    int exit = em_.jump_if_not(c);
    em_.loop_check(loc(s.loc));
    statements(s.body, env, obj);
    // Parallel move of the new values into the carried registers.
    std::set<int> carried_regs;
    for (const Slot& r : regs) carried_regs.insert(r.val), carried_regs.insert(r.def);
    std::vector<std::pair<int, int>> moves;
    for (size_t i = 0; i < carried.size(); ++i) {
      Slot now = *carried[i];
      int nv = now.val < 0 ? c0() : now.val;
      if (nv != regs[i].val) moves.push_back({regs[i].val, nv});
      if (now.def != regs[i].def) {
        if (regs[i].def == em_.true_reg()) continue;  // defined before the loop: stays so
        moves.push_back({regs[i].def, now.def});
      }
    }
    for (auto& m : moves)
      if (carried_regs.count(m.second)) {
        int t = em_.fresh();
        em_.mov(t, m.second);
        m.second = t;
      }
    for (auto& m : moves) em_.mov(m.first, m.second);
    em_.jump(top);
    em_.patch(exit, em_.label());
    em_.pop_scope();
    calls_.pop_back();
    for (size_t i = 0; i < carried.size(); ++i) *carried[i] = regs[i];
  }

  void collect(const std::vector<Stmt>& body, Assigned& as) {
    for (const Stmt& s : body) {
      if (s.kind == Stmt::Kind::Assign && s.ref == Ref::Scalar) as.scalars.insert(s.ref_index);
      if (s.kind == Stmt::Kind::AssignIndex || s.kind == Stmt::Kind::AssignArray) mark_array(s.ref, s.ref_index, as);
      if (s.value) collect(*s.value, as);
      if (s.index) collect(*s.index, as);
      if (s.cond) collect(*s.cond, as);
      collect(s.body, as);
      collect(s.else_body, as);
    }
  }
  void mark_array(Ref ref, int index, Assigned& as) {
    if (ref == Ref::Array) as.arrays.insert(index);
    if (ref == Ref::S) as.s = true;
    if (ref == Ref::X) as.x = true;
    if (ref == Ref::A) as.a = true;
  }
  void collect(const Expr& e, Assigned& as) {
    if (e.kind == Expr::Kind::Call && e.ref == Ref::Library) {
      const char* kinds = lib::functions()[e.ref_index].params;
      for (size_t i = 0; kinds[i] && i < e.args.size(); ++i)
        if (kinds[i] == 'w') mark_array(e.args[i]->ref, e.args[i]->ref_index, as);
    }
    if (e.kind == Expr::Kind::Call && e.ref == Ref::Object) {
      if (e.args.size() > 2)
        mark_array(e.args[2]->ref, e.args[2]->ref_index, as);
      else
        as.s = true;  // the callee runs on the caller's s[1]
    }
    for (const ast::ExprPtr& a : e.args) collect(*a, as);
  }

  void error(SourceLoc where, const std::string& message, const std::string& hint = "") {
    diags_.push_back({Severity::Error, where, message, hint});
    failed_ = true;
  }

  static constexpr size_t kMaxUnrolledCode = 2'000'000;

  // Object calls already compiled: callee, guard and the values of x, a and s passed in.
  struct CallKey {
    int callee, guard;
    std::vector<Slot> x, a, s;
    auto tie() const { return std::tie(callee, guard, x, a, s); }
    bool operator<(const CallKey& o) const { return tie() < o.tie(); }
  };
  struct CallResult {
    int result;
    std::vector<Slot> s;  // the callee's s[] when it returned
    uint64_t nodes;       // its interpreted_nodes
  };
  const CallResult* find_call(const CallKey& key) const {
    for (auto level = calls_.rbegin(); level != calls_.rend(); ++level)
      if (auto it = level->find(key); it != level->end()) return &it->second;
    return nullptr;
  }
  std::vector<std::map<CallKey, CallResult>> calls_{1};  // one level per loop body being compiled
  uint64_t work_ = 0;  // steps of compiling (spend())
  int object_ = 0;     // the object being compiled

  const Program& program_;
  const ast::Module& module_;
  const CompileOptions& options_;
  std::vector<Diagnostic>& diags_;
  Emitter em_;
  int guard_ = -1;  // register: 1 where the statements being compiled run (-1: everywhere)
  int inline_depth_ = 0;
  bool failed_ = false;
  uint64_t nodes_ = 0;  // Tape::interpreted_nodes
  uint64_t unrolled_trips_ = 0;  // loop iterations unrolled while compiling
};

}  // namespace

std::shared_ptr<const Tape> compile(const Program& program, int object, const CompileOptions& options,
                                    std::vector<Diagnostic>& diags) {
  if (program.vm_tape()) return program.vm_tape();
  if (!program.module() || object < 0 || object >= static_cast<int>(program.module()->objects.size())) {
    diags.push_back({Severity::Error, {}, "no such object", ""});
    return nullptr;
  }
  Compiler compiler(program, options, diags);
  return compiler.run(object);
}

}  // namespace hfx
