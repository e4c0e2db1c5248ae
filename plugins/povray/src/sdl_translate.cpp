// Tape -> SdlGraph: every op as an SDL expression with hfx's exact semantics. An arithmetic
// op is its kernel (ir/op_kernels.h) instantiated with sdl::Value (sdl_value.h), which gives
// the values hfx computes where an unarmed check fails (sqrt|a|, log -> 0 ...); this file adds
// what the kernels do not say: armed checks (an error flag that the include turns into
// "outside" for F and 0 for s[]), hfx's division by |b| < eps, ^ by a constant, loads and
// library calls.
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "hfx/call_operands.h"
#include "hfx/library.h"
#include "hfx/povray.h"
#include "sdl_value.h"

namespace hfx::pov {
namespace {

constexpr const char* kEpsText = "1e-06";

class Translator {
 public:
  explicit Translator(const Tape& t) : t_(t) {}

  SdlGraph run() {
    g_.x_dim = t_.x_dim;
    reg_.assign(t_.num_regs, -1);
    const auto& k = t_.constants();
    for (size_t i = 0; i < k.size(); ++i) reg_[i] = constant(k[i]);
    for (int i = 0; i < t_.x_dim; ++i) {
      SdlNode n;
      n.kind = SdlNode::Input;
      n.input = i;
      reg_[t_.x_regs[i]] = add(std::move(n));
    }
    for (int i = 0; i < t_.s_dim; ++i) reg_[t_.s_in_regs[i]] = constant(0);
    for (const Instr& in : t_.code) step(in);
    g_.f = value(t_.f_reg);
    for (int i = 0; i < t_.s_dim; ++i) g_.s.push_back(value(t_.s_out_regs[i]));
    return std::move(g_);
  }

 private:
  const Tape& t_;
  SdlGraph g_;
  std::vector<int> reg_;  // register -> node

  int add(SdlNode n) {
    g_.nodes.push_back(std::move(n));
    return static_cast<int>(g_.nodes.size()) - 1;
  }
  int constant(double v) {
    SdlNode n;
    n.kind = SdlNode::Const;
    n.value = v;
    n.nonneg = v >= 0;
    return add(std::move(n));
  }
  int expr(std::string tmpl, std::vector<int> args, bool nonneg = false) {
    SdlNode n;
    n.kind = SdlNode::Expr;
    n.tmpl = std::move(tmpl);
    n.args = std::move(args);
    n.nonneg = nonneg;
    return add(std::move(n));
  }
  // Registers never written hold 0 (the evaluators zero them).
  int value(int reg) {
    if (reg < 0 || reg >= static_cast<int>(reg_.size())) return constant(0);
    if (reg_[reg] < 0) reg_[reg] = constant(0);
    return reg_[reg];
  }
  const SdlNode& node(int i) const { return g_.nodes[i]; }
  bool is_const(int i) const { return node(i).kind == SdlNode::Const; }
  bool nonneg(int i) const { return node(i).nonneg; }

  // An armed check: err += guard ? cond : 0 (no check: cond < 0).
  void error_term(const Instr& in, int cond) {
    if (in.guard == kGuardNever || cond < 0) return;
    if (is_const(cond) && node(cond).value == 0) return;
    int term = cond;
    if (in.guard >= 0) {
      int guard = value(in.guard);
      if (is_const(guard)) {
        if (node(guard).value == 0) return;
      } else {
        term = expr("(($0!=0)*$1)", {guard, cond});
      }
    }
    g_.err = g_.err < 0 ? term : expr("($0+$1)", {g_.err, term});
  }

  void step(const Instr& in) {
    const int a = in.a >= 0 && op_info(in.op).arity >= 1 ? value(in.a) : -1;
    const int b = in.b >= 0 && op_info(in.op).arity >= 2 ? value(in.b) : -1;
    const int c = in.c >= 0 && op_info(in.op).arity >= 3 ? value(in.c) : -1;
    int out = -1;
    switch (in.op) {
      HFX_VALUE_OP_CASES
        out = arithmetic(in, a, b, c);
        break;
      case Op::Assert:
        if (is_const(a) && node(a).value != 0) return;
        error_term(in, expr("(abs($0)<=0)", {a}));
        return;
      case Op::AssertNotNaN: return;  // POV-Ray never sees a NaN here (see sdl_value.cpp's <=)
      case Op::AssertFinite:
        error_term(in, expr("(abs($0)>$1)", {a, constant(std::numeric_limits<double>::max())}));
        return;
      case Op::Load:
        out = load(in, a);
        break;
      case Op::Call:
        out = call(in);
        return;
      // (straight-line tapes only: loops are unrolled before)
      case Op::LoopCheck: case Op::JumpIfNot: case Op::Jump:
        throw PovError(std::string("internal: op '") + op_info(in.op).name + "' reached the SDL translator");
    }
    if (in.dst >= 0 && out >= 0) reg_[in.dst] = out;
  }

  // An arithmetic op: its kernel in SDL, then its armed check. Division keeps hfx's 0 where
  // |b| < eps (the kernel's a / b is the value elsewhere; its / in SDL is IEEE's, guarded at 0),
  // and a constant exponent of ^ has forms of its own.
  int arithmetic(const Instr& in, int a, int b, int c) {
    if (in.op == Op::Pow) return power(in, a, b);
    const int out = in.op == Op::Div && !divisor_is_safe(b) ? expr("@__div($0,$1)", {a, b}) : kernel(in, a, b, c);
    if ((op_info(in.op).flags & kOpErr) != 0) error_term(in, domain_condition(in, a, b));
    return out;
  }
  bool divisor_is_safe(int b) const { return is_const(b) && std::fabs(node(b).value) >= kEps; }

  // Where op raises its domain error (kernels::domain_error), as a 0/1 node; -1 where it cannot.
  // An op of the table that may fail (kOpErr; Pow has power()) without a form here stops
  // the build (kMissingForm names it).
  int domain_condition(const Instr& in, int a, int b) {
    const std::string eps = kEpsText;
    return with_static_op(in.op, [&](auto op) -> int {
      constexpr Op O = decltype(op)::value;
      if constexpr (O == Op::Sqrt) return nonneg(a) ? -1 : expr("($0<0)", {a});
      else if constexpr (O == Op::Log || O == Op::Logd) return expr("($0<=0)", {a});
      else if constexpr (O == Op::Tan) return expr("(abs(cos($0))<" + eps + ")", {a});
      else if constexpr (O == Op::Asin || O == Op::Acos) return expr("(abs($0)>1)", {a});
      else if constexpr (O == Op::Div) return divisor_is_safe(b) ? -1 : expr("(abs($0)<" + eps + ")", {b});
      else if constexpr (O == Op::Mod) return expr("(abs(floor($0+0.5))<0.5)", {b});
      else if constexpr ((op_info(O).flags & kOpErr) == 0 || O == Op::Pow || is_check(O) || O == Op::Call ||
                         O == Op::Load || O == Op::LoopCheck)
        return -1;  // no domain error of its own (^, checks, calls, loads and loops are translated apart)
      else static_assert(kMissingForm<O>, "an op that may fail needs its SDL domain condition here");
    });
  }

  // Op's kernel (ir/op_kernels.h) over sdl::Value: the op as one node.
  int kernel(const Instr& in, int a, int b, int c) {
    const int arity = op_info(in.op).arity;
    const std::vector<int> args{a, b, c};
    std::vector<sdl::Value> v;
    for (int i = 0; i < 3; ++i)
      v.push_back(i < arity ? sdl::Value::operand(i, args[i], nonneg(args[i]),
                                                  is_const(args[i]) ? &node(args[i]).value : nullptr)
                            : sdl::Value(0.0));
    const sdl::Value r = sdl::kernel(in.op, v[0], v[1], v[2]);
    if (r.is_operand()) return r.operand_node();
    if (r.is_number()) return constant(r.number());
    const std::vector<int> used(args.begin(), args.begin() + arity);
    if (const char* helper = sdl::kernel_helper(in.op)) {
      std::string call = std::string("@__") + helper + "(";
      for (int i = 0; i < arity; ++i) call += (i ? ",$" : "$") + std::to_string(i);
      return expr(call + ")", used, r.nonneg());
    }
    // A node's template holds each operand once (sdl_split.cpp): else the op needs a helper.
    for (int i = 0; i < arity; ++i)
      if (r.uses(i) != 1)
        throw PovError(std::string("internal: the SDL form of op '") + op_info(in.op).name + "' reads operand " +
                       std::to_string(i + 1) + " " + std::to_string(r.uses(i)) +
                       " times; give it a helper (sdl_value.cpp, kernel_helper)");
    return expr(r.node_text(), used, r.nonneg());
  }

  // HyperFun's b ^ e (kernels::power), specialised for a constant exponent.
  int power(const Instr& in, int b, int e) {
    if (!is_const(e)) {
      error_term(in, expr("@__powerr($0,$1)", {b, e}));
      return kernel(in, b, e, -1);
    }
    const double ev = node(e).value;
    if (ev - std::floor(ev) < kEps) {
      const double k = std::floor(std::fabs(ev) + 0.5);
      if (ev <= kEps) error_term(in, expr(std::string("(abs($0)<") + kEpsText + ")", {b}));
      int kn = constant(k);
      return expr(ev < 0 ? "@__powinv($0,$1)" : "@__powi($0,$1)", {b, kn});
    }
    if (ev <= kEps) error_term(in, expr(std::string("(abs($0)<") + kEpsText + ")", {b}));
    error_term(in, expr(std::string("($0<=-") + kEpsText + ")", {b}));
    return expr("@__powf($0,$1)", {b, e});
  }

  // dst = r[extra[b + round(a) - 1]]; out of range: element 1 (and an error when armed).
  int load(const Instr& in, int index) {
    const int count = in.c;
    std::vector<int> elems(count);
    for (int j = 0; j < count; ++j) elems[j] = value(t_.extra[in.b + j]);
    if (count <= 0) return constant(0);
    int k = expr("floor($0+0.5)", {index});
    error_term(in, expr("(($0<1)|($0>" + std::to_string(count) + "))", {k}));
    if (count == 1) return elems[0];
    // A balanced tree of selects on k over 1..count; k < 1 falls to element 1.
    std::function<int(int, int)> tree = [&](int lo, int hi) -> int {
      if (lo == hi) return elems[lo - 1];
      int mid = (lo + hi) / 2;
      return expr("select($0-" + std::to_string(mid) + ".5,$1,$2)", {k, tree(lo, mid), tree(mid + 1, hi)});
    };
    int inside = tree(1, count);
    return expr("select($0-" + std::to_string(count) + ".5,$1,$2)", {k, inside, elems[0]});
  }

  // Native library calls with an SDL form; the others are obstacles (sdl_obstacle).
  int call(const Instr& in) {
    const lib::Function& fn = lib::functions()[in.a];
    const std::string name = fn.name;
    struct Param {
      char kind = 0;
      int reg = -1;
      std::vector<int> in, out;
    };
    std::vector<Param> ps;
    for_each_call_param(t_, in, [&](const CallParam<const int32_t>& p) {
      Param q;
      q.kind = p.kind;
      if (p.kind == 'r' || p.kind == 's') {
        q.reg = p.regs[0];
      } else {
        q.in.assign(p.regs, p.regs + p.n);
        if (p.outs) q.out.assign(p.outs, p.outs + p.n);
      }
      ps.push_back(std::move(q));
    });
    auto r = [&](int i) { return value(ps[i].reg); };
    int result = -1;
    if (name == "hfA_Gradient") {
      result = expr("@__gradient($0,$1,$2,$3,$4)", {r(0), r(1), r(2), r(3), r(4)});
    } else if (name == "hfA_Wave") {
      result = expr("@__wave($0,$1,$2,$3)", {r(0), r(1), r(2), r(3)});
    } else if (name == "hfA_SetColor") {
      int f = r(0);
      int ok = expr("($0>=0)", {f}, true);
      const Param& s = ps[1];
      for (size_t i = 0; i < s.out.size() && i < 3; ++i)
        reg_[s.out[i]] = expr("select(-$0,$1,$2)", {ok, r(2 + static_cast<int>(i)), value(s.in[i])});
      for (size_t i = 3; i < s.out.size(); ++i) reg_[s.out[i]] = value(s.in[i]);
      result = constant(1);
    } else if (name == "hfA_SetAttributes") {
      int ok = expr("($0>=0)", {r(0)}, true);
      const Param &s = ps[1], &s1 = ps[2];
      for (size_t i = 0; i < s.out.size(); ++i)
        reg_[s.out[i]] =
            i < s1.in.size() ? expr("select(-$0,$1,$2)", {ok, value(s1.in[i]), value(s.in[i])}) : value(s.in[i]);
      result = constant(1);
    } else if (name == "hfA_Union") {
      // texture_blend.cpp union_attr; the mode must be a constant.
      int f1 = r(0), f2 = r(1), mode = r(5);
      result = expr("@__union($0,$1)", {f1, f2});
      const Param &out = ps[2], &c1 = ps[3], &c2 = ps[4];
      if (!is_const(mode)) throw PovError(obstacle_text(in, "hfA_Union with a mode that is not a constant"));
      const double m = node(mode).value;
      const long md = std::fabs(m) < 1e6 ? std::lround(m) : -1;
      int near = expr(std::string("($0>-") + kEpsText + ")", {result}, true);
      int in1 = expr("($0>=0)", {f1}, true), in2 = expr("($0>=0)", {f2}, true);
      int only1 = expr("($0*(1-$1))", {in1, in2}, true), only2 = expr("($0*(1-$1))", {in2, in1}, true);
      for (size_t i = 0; i < out.out.size(); ++i) {
        int old = value(out.in[i]);
        // copy_into copies min(size) elements; a missing element keeps the old value.
        int v1 = i < c1.in.size() ? value(c1.in[i]) : old;
        int v2 = i < c2.in.size() ? value(c2.in[i]) : old;
        int both = old;
        if (md == 0)
          both = v1;
        else if (md == 1)
          both = v2;
        else if (md >= 2 && md <= 5 && i < c1.in.size() && i < c2.in.size()) {
          const char* tm = md == 2 ? "($0+$1)" : md == 3 ? "min($0,$1)" : md == 4 ? "max($0,$1)" : "($0-$1)";
          both = expr(tm, {v1, v2});
        }
        int v = expr("select(-$0,$1,select(-$2,$3,$4))", {only1, v1, only2, v2, both});
        reg_[out.out[i]] = expr("select(-$0,$1,$2)", {near, v, old});
      }
    } else {
      throw PovError(obstacle_text(in, "the library function " + name + " (no SDL form)"));
    }
    if (in.dst >= 0) reg_[in.dst] = result;
    return result;
  }

  std::string obstacle_text(const Instr& in, const std::string& what) const;
};

std::string where(const Tape& t, const Instr& in) {
  if (in.loc < 0 || in.loc >= static_cast<int>(t.locs.size()) || t.locs[in.loc].line <= 0) return "";
  return " at " + t.source_name + ":" + std::to_string(t.locs[in.loc].line) + ":" + std::to_string(t.locs[in.loc].col);
}

std::string Translator::obstacle_text(const Instr& in, const std::string& what) const {
  return "--mode sdl: " + what + where(t_, in) + " cannot be written as a POV-Ray function; use --mode df3 (or auto)";
}

bool has_sdl_form(const std::string& name) {
  return name == "hfA_Gradient" || name == "hfA_Wave" || name == "hfA_SetColor" || name == "hfA_SetAttributes" ||
         name == "hfA_Union";
}

}  // namespace

std::string sdl_obstacle(const Tape& t) {
  for (size_t pc = 0; pc < t.code.size(); ++pc) {
    const Instr& in = t.code[pc];
    if (in.op == Op::JumpIfNot || in.op == Op::Jump || in.op == Op::LoopCheck) {
      // Control ops may carry no place: name the first op around them that does.
      std::string at = where(t, in);
      for (size_t q = pc; at.empty() && q < t.code.size(); ++q) at = where(t, t.code[q]);
      for (size_t q = pc; at.empty() && q-- > 0;) at = where(t, t.code[q]);
      return "--mode sdl: a while loop whose trip count depends on the point" + at +
             " cannot be written as a POV-Ray function (POV-Ray functions have no loops); use --mode df3 (or auto)";
    }
    if (in.op == Op::Call) {
      std::string name = lib::functions()[in.a].name;
      if (!has_sdl_form(name))
        return "--mode sdl: the library function " + name + where(t, in) +
               " has no SDL form (it stays a native call in hfx); use --mode df3 (or auto)";
    }
  }
  return "";
}

SdlGraph translate_tape(const Tape& tape) {
  std::string why = sdl_obstacle(tape);
  if (!why.empty()) throw PovError(why);
  return Translator(tape).run();
}

}  // namespace hfx::pov
