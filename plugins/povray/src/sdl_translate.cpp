// Tape -> SdlGraph: every op as an SDL expression with hfx's exact semantics (kernels.h):
// the values hfx computes where an unarmed check fails (sqrt|a|, log -> 0, x/0 -> 0 ...) and,
// for armed checks, an error flag that the include turns into "outside" (F) and 0 (s[]).
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "hfx/call_operands.h"
#include "hfx/library.h"
#include "hfx/povray.h"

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

  // An armed check: err += guard ? cond : 0.
  void error_term(const Instr& in, int cond) {
    if (in.guard == kGuardNever) return;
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

  // One op's SDL expression (its node; -1: none), a function per kind (and arity) of the
  // op table, each listing its own ops and the other groups by opcodes.h's case lists.
  void step(const Instr& in) {
    const int a = in.a >= 0 && op_info(in.op).arity >= 1 ? value(in.a) : -1;
    const int b = in.b >= 0 && op_info(in.op).arity >= 2 ? value(in.b) : -1;
    const int c = in.c >= 0 && op_info(in.op).arity >= 3 ? value(in.c) : -1;
    int out = -1;
    switch (in.op) {
      HFX_UNARY_VALUE_OP_CASES out = unary(in, a); break;
      HFX_BINARY_VALUE_OP_CASES out = binary(in, a, b); break;
      HFX_TERNARY_VALUE_OP_CASES out = ternary(in, a, b, c); break;
      HFX_CHECK_OP_CASES check(in, a); break;
      HFX_SPECIAL_OP_CASES out = special(in, a); break;
    }
    if (in.dst >= 0 && out >= 0) reg_[in.dst] = out;
  }

  int unary(const Instr& in, int a) {
    int out = -1;
    switch (in.op) {
      case Op::Mov:
        out = a;
        break;
      case Op::Neg:
        out = expr("(-$0)", {a});
        break;
      case Op::Abs:
        out = expr("abs($0)", {a}, true);
        break;
      case Op::Sqrt:
        if (nonneg(a)) {
          out = expr("sqrt($0)", {a}, true);
        } else {
          out = expr("sqrt(abs($0))", {a}, true);
          error_term(in, expr("($0<0)", {a}));
        }
        break;
      case Op::SqrtRaw:
        out = expr(nonneg(a) ? "sqrt($0)" : "sqrt(max($0,0))", {a}, true);
        break;
      case Op::Exp:
        out = expr("exp($0)", {a}, true);
        break;
      case Op::Log:
      case Op::Logd:
        out = expr(in.op == Op::Log ? "@__log($0)" : "@__logd($0)", {a});
        error_term(in, expr("($0<=0)", {a}));
        break;
      case Op::Sin:
        out = expr("sin($0)", {a});
        break;
      case Op::Cos:
        out = expr("cos($0)", {a});
        break;
      case Op::Tan:
        out = expr("@__tan($0)", {a});
        error_term(in, expr(std::string("(abs(cos($0))<") + kEpsText + ")", {a}));
        break;
      case Op::Asin:
      case Op::Acos:
        out = expr(in.op == Op::Asin ? "@__asin($0)" : "@__acos($0)", {a});
        error_term(in, expr("(abs($0)>1)", {a}));
        break;
      case Op::Atan:
        out = expr("atan($0)", {a});
        break;
      case Op::Sinh:
        out = expr("sinh($0)", {a});
        break;
      case Op::Cosh:
        out = expr("cosh($0)", {a}, true);
        break;
      case Op::Tanh:
        out = expr("tanh($0)", {a});
        break;
      case Op::Sign:
        out = expr("select($0,-1,0,1)", {a});
        break;
      case Op::Ceil:
        out = expr("ceil($0)", {a});
        break;
      case Op::Floor:
        out = expr("floor($0)", {a});
        break;
      case Op::Int:
        out = expr("int($0)", {a});
        break;
      case Op::Frac:
        out = expr("@__frac($0)", {a});
        break;
      case Op::Square:
        out = expr("@__sq($0)", {a}, true);
        break;
      case Op::Truth:
        out = expr(std::string("(abs($0)>=") + kEpsText + ")", {a}, true);
        break;
      case Op::Not:
        out = expr(std::string("(abs($0)<") + kEpsText + ")", {a}, true);
        break;
      HFX_BINARY_VALUE_OP_CASES HFX_TERNARY_VALUE_OP_CASES HFX_CHECK_OP_CASES HFX_SPECIAL_OP_CASES break;
    }
    return out;
  }

  int binary(const Instr& in, int a, int b) {
    int out = -1;
    switch (in.op) {
      case Op::Add:
        out = expr("($0+$1)", {a, b}, nonneg(a) && nonneg(b));
        break;
      case Op::Sub:
        out = expr("($0-$1)", {a, b});
        break;
      case Op::Mul:
        out = expr("($0*$1)", {a, b}, (nonneg(a) && nonneg(b)) || a == b);
        break;
      case Op::Div:
        if (is_const(b) && std::fabs(node(b).value) >= kEps) {
          out = expr("($0/$1)", {a, b});
        } else {
          out = expr("@__div($0,$1)", {a, b});
          error_term(in, expr(std::string("(abs($0)<") + kEpsText + ")", {b}));
        }
        break;
      case Op::DivRaw:
        out = is_const(b) && node(b).value != 0 ? expr("($0/$1)", {a, b}) : expr("@__divraw($0,$1)", {a, b});
        break;
      case Op::Pow:
        out = power(in, a, b);
        break;
      case Op::PowRaw:
        if (is_const(b) && node(b).value == std::floor(node(b).value) && node(b).value >= 0)
          out = expr("pow($0,$1)", {a, b});
        else
          out = expr("@__powraw($0,$1)", {a, b});
        break;
      case Op::Max:
        out = expr("max($0,$1)", {a, b}, nonneg(a) || nonneg(b));
        break;
      case Op::Min:
        out = expr("min($0,$1)", {a, b}, nonneg(a) && nonneg(b));
        break;
      case Op::Atan2:
        out = expr("atan2($0,$1)", {a, b});
        break;
      case Op::Mod:
        out = expr("@__mod($0,$1)", {a, b});
        error_term(in, expr("(abs(floor($0+0.5))<0.5)", {b}));
        break;
      case Op::Union:
        out = expr("@__union($0,$1)", {a, b});
        break;
      case Op::UnionHypot:  // hypot as sqrt(a^2 + b^2): within an ulp short of overflow
        out = expr("@__union($0,$1)", {a, b});
        break;
      case Op::Inter:
        out = expr("@__inter($0,$1)", {a, b});
        break;
      case Op::Diff:
        out = expr("@__diff($0,$1)", {a, b});
        break;
      case Op::Lt:
        out = expr("($0<$1)", {a, b}, true);
        break;
      case Op::Gt:
        out = expr("($0>$1)", {a, b}, true);
        break;
      case Op::Le:
        // x <= +inf is hfx's NaN test; POV-Ray never sees a NaN here (every op is guarded).
        out = is_const(b) && node(b).value == INFINITY ? constant(1) : expr("($0<=$1)", {a, b}, true);
        break;
      case Op::Ge:
        out = expr("($0>=$1)", {a, b}, true);
        break;
      case Op::Eq:
        out = expr(std::string("(abs($0-$1)<") + kEpsText + ")", {a, b}, true);
        break;
      case Op::Ne:
        out = expr(std::string("(abs($0-$1)>=") + kEpsText + ")", {a, b}, true);
        break;
      case Op::And:
        out = expr(std::string("((abs($0)>=") + kEpsText + ")*(abs($1)>=" + kEpsText + "))", {a, b}, true);
        break;
      case Op::Or:
        out = expr(std::string("((abs($0)>=") + kEpsText + ")|(abs($1)>=" + kEpsText + "))", {a, b}, true);
        break;
      HFX_UNARY_VALUE_OP_CASES HFX_TERNARY_VALUE_OP_CASES HFX_CHECK_OP_CASES HFX_SPECIAL_OP_CASES break;
    }
    return out;
  }

  int ternary(const Instr& in, int a, int b, int c) {
    int out = -1;
    switch (in.op) {
      case Op::Select:
        out = expr("select(-abs($0),$1,$2)", {a, b, c}, nonneg(b) && nonneg(c));
        break;
      HFX_UNARY_VALUE_OP_CASES HFX_BINARY_VALUE_OP_CASES HFX_CHECK_OP_CASES HFX_SPECIAL_OP_CASES break;
    }
    return out;
  }

  void check(const Instr& in, int a) {
    switch (in.op) {
      case Op::Assert:
        if (is_const(a) && node(a).value != 0) break;
        error_term(in, expr("(abs($0)<=0)", {a}));
        break;
      case Op::AssertNotNaN: break;  // POV-Ray never sees a NaN here (see Op::Le)
      case Op::AssertFinite:
        error_term(in, expr("(abs($0)>$1)", {a, constant(std::numeric_limits<double>::max())}));
        break;
      HFX_VALUE_OP_CASES HFX_SPECIAL_OP_CASES break;
    }
  }

  // Load's value, or -1 (a Call sets its registers itself).
  int special(const Instr& in, int a) {
    int out = -1;
    switch (in.op) {
      case Op::Load:
        out = load(in, a);
        break;
      case Op::Call:
        call(in);
        break;
      // (straight-line tapes only: loops are unrolled before)
      case Op::LoopCheck: case Op::JumpIfNot: case Op::Jump:
        throw PovError(std::string("internal: op '") + op_info(in.op).name + "' reached the SDL translator");
      HFX_VALUE_OP_CASES HFX_CHECK_OP_CASES break;
    }
    return out;
  }

  // HyperFun's b ^ e (kernels::power), specialised for a constant exponent.
  int power(const Instr& in, int b, int e) {
    if (!is_const(e)) {
      error_term(in, expr("@__powerr($0,$1)", {b, e}));
      return expr("@__pow($0,$1)", {b, e});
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
