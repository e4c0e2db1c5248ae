// sdl::Value: POV-Ray expressions built by the op kernels (see sdl_value.h).
#include "sdl_value.h"

#include <cmath>

#include "hfx/povray.h"
#include "ir/op_kernels.h"

namespace hfx::pov::sdl {

// Binding strength of a binary operator. Comparisons and the truth products are
// parenthesised wherever they are an operand; arithmetic only where precedence needs it.
enum Prec { kLogical = 1, kCompare, kAdd, kMul, kUnary };

struct Expr {
  enum Kind { Operand, Number, Param, Neg, Binary, Call, Select } kind = Number;
  int index = -1, node = -1;  // Operand
  bool is_const = false;      // Number, or an Operand that is a constant node
  double number = 0;
  std::string name;  // Param, Binary's operator, Call's function
  int prec = 0;      // Binary
  std::vector<ExprPtr> args;
  bool nonneg = false;  // known >= 0
};

// A condition: a POV-Ray comparison (0 or 1), a product of them, or a constant.
class Truth {
 public:
  explicit Truth(ExprPtr e) : e_(std::move(e)) {}
  const ExprPtr& expr() const { return e_; }

 private:
  ExprPtr e_;
};

namespace {

ExprPtr make(Expr e) { return std::make_shared<const Expr>(std::move(e)); }

ExprPtr number_expr(double v) {
  Expr e;
  e.kind = Expr::Number;
  e.is_const = true;
  e.number = v;
  e.nonneg = v >= 0;
  return make(std::move(e));
}

ExprPtr call(const char* name, std::vector<ExprPtr> args, bool nonneg = false) {
  Expr e;
  e.kind = Expr::Call;
  e.name = name;
  e.args = std::move(args);
  e.nonneg = nonneg;
  return make(std::move(e));
}

ExprPtr binary(const char* op, int prec, ExprPtr a, ExprPtr b, bool nonneg) {
  Expr e;
  e.kind = Expr::Binary;
  e.name = op;
  e.prec = prec;
  e.args = {std::move(a), std::move(b)};
  e.nonneg = nonneg;
  return make(std::move(e));
}

// The same value: one expression, or two operands that are one graph node.
bool same(const ExprPtr& a, const ExprPtr& b) {
  return a == b || (a->kind == Expr::Operand && b->kind == Expr::Operand && a->node == b->node);
}

bool is_binary(const ExprPtr& e, const char* op) { return e->kind == Expr::Binary && e->name == op; }
bool is_number(const ExprPtr& e, double v) { return e->kind == Expr::Number && e->number == v; }

enum class Ctx { Bare, Wrapped, Left, Right };

std::string print(const ExprPtr& e, Ctx ctx, int parent = 0);

std::string print_args(const std::vector<ExprPtr>& args) {
  std::string s;
  for (size_t i = 0; i < args.size(); ++i) s += (i ? "," : "") + print(args[i], Ctx::Bare);
  return s;
}

// POV-Ray's select(A, B, C) is A < 0 ? B : C.
std::string print_select(const Expr& e) {
  const ExprPtr &c = e.args[0], &t = e.args[1], &f = e.args[2];
  std::string test;
  if (is_binary(c, "!=") && is_number(c->args[1], 0))  // L != 0: -|L| < 0
    test = "-" + print(call("abs", {c->args[0]}), Ctx::Right, kUnary);
  else  // a 0/1 condition: -c < 0 where it holds
    test = "-" + print(c, Ctx::Right, kUnary);
  return "select(" + test + "," + print(t, Ctx::Bare) + "," + print(f, Ctx::Bare) + ")";
}

std::string print(const ExprPtr& e, Ctx ctx, int parent) {
  switch (e->kind) {
    case Expr::Operand: return "$" + std::to_string(e->index);
    case Expr::Param: return e->name;
    case Expr::Number: {
      std::string s = sdl_number(e->number);  // negatives come parenthesised
      return ctx == Ctx::Bare && s.front() == '(' ? s.substr(1, s.size() - 2) : s;
    }
    case Expr::Call: return e->name + "(" + print_args(e->args) + ")";
    case Expr::Select: return print_select(*e);
    case Expr::Neg: {
      std::string s = "-" + print(e->args[0], Ctx::Right, kUnary);
      return ctx == Ctx::Bare ? s : "(" + s + ")";
    }
    case Expr::Binary: {
      std::string s = print(e->args[0], Ctx::Left, e->prec) + e->name + print(e->args[1], Ctx::Right, e->prec);
      bool parens = false;
      if (ctx == Ctx::Wrapped)
        parens = true;
      else if (ctx != Ctx::Bare)
        parens = e->prec <= kCompare || (parent > kCompare && (ctx == Ctx::Left ? e->prec < parent : e->prec <= parent));
      return parens ? "(" + s + ")" : s;
    }
  }
  return "";
}

// How often $index occurs in text (templates have at most ten operands: $0..$9).
int count(const std::string& text, int index) {
  const std::string key = "$" + std::to_string(index);
  int n = 0;
  for (size_t p = text.find(key); p != std::string::npos; p = text.find(key, p + 1)) ++n;
  return n;
}

bool constant(const Value& v, double* out) {
  if (!v.expr()->is_const) return false;
  *out = v.expr()->number;
  return true;
}

}  // namespace

Value::Value(double v) : e_(number_expr(v)) {}

Value Value::operand(int index, int node, bool nonneg, const double* constant) {
  Expr e;
  e.kind = Expr::Operand;
  e.index = index;
  e.node = node;
  e.nonneg = nonneg;
  if (constant) {
    e.is_const = true;
    e.number = *constant;
  }
  return Value(make(std::move(e)));
}

Value Value::param(const std::string& name) {
  Expr e;
  e.kind = Expr::Param;
  e.name = name;
  return Value(make(std::move(e)));
}

bool Value::nonneg() const { return e_->nonneg; }
std::string Value::node_text() const { return print(e_, Ctx::Wrapped); }
std::string Value::body_text() const { return print(e_, Ctx::Bare); }
int Value::uses(int index) const { return count(node_text(), index); }
bool Value::is_operand() const { return e_->kind == Expr::Operand; }
int Value::operand_node() const { return e_->node; }
bool Value::is_number() const { return e_->kind == Expr::Number; }
double Value::number() const { return e_->number; }

Value operator-(const Value& a) {
  Expr e;
  e.kind = Expr::Neg;
  e.args = {a.expr()};
  return Value(make(std::move(e)));
}
Value operator+(const Value& a, const Value& b) {
  return Value(binary("+", kAdd, a.expr(), b.expr(), a.nonneg() && b.nonneg()));
}
Value operator-(const Value& a, const Value& b) { return Value(binary("-", kAdd, a.expr(), b.expr(), false)); }
Value operator*(const Value& a, const Value& b) {
  return Value(binary("*", kMul, a.expr(), b.expr(), (a.nonneg() && b.nonneg()) || same(a.expr(), b.expr())));
}
// POV-Ray's / gives infinities: by a non-zero constant as is, else guarded (0 where b is 0).
Value operator/(const Value& a, const Value& b) {
  double k;
  if (constant(b, &k) && k != 0) return Value(binary("/", kMul, a.expr(), b.expr(), false));
  return Value(call("@__divraw", {a.expr(), b.expr()}));
}

Truth operator<(const Value& a, const Value& b) { return Truth(binary("<", kCompare, a.expr(), b.expr(), true)); }
Truth operator>(const Value& a, const Value& b) { return Truth(binary(">", kCompare, a.expr(), b.expr(), true)); }
// x <= +inf is hfx's NaN test; POV-Ray never sees a NaN (every op is guarded).
Truth operator<=(const Value& a, const Value& b) {
  double k;
  if (constant(b, &k) && k == INFINITY) return Truth(number_expr(1));
  return Truth(binary("<=", kCompare, a.expr(), b.expr(), true));
}
Truth operator>=(const Value& a, const Value& b) { return Truth(binary(">=", kCompare, a.expr(), b.expr(), true)); }
Truth operator!=(const Value& a, const Value& b) { return Truth(binary("!=", kCompare, a.expr(), b.expr(), true)); }
Truth operator!=(const Value& a, double b) { return a != Value(b); }

// The truth products: 0/1 values, so & is a product.
Truth both(const Truth& p, const Truth& q) { return Truth(binary("*", kLogical, p.expr(), q.expr(), true)); }
Truth either(const Truth& p, const Truth& q) { return Truth(binary("|", kLogical, p.expr(), q.expr(), true)); }

Value select(const Truth& c, const Value& t, const Value& f) {
  const ExprPtr& ce = c.expr();
  if (ce->kind == Expr::Number) return ce->number != 0 ? t : f;
  // A comparison is its own 0/1 value; its negation the opposite comparison (no NaN here).
  if (is_number(t.expr(), 1) && is_number(f.expr(), 0)) return Value(ce);
  if (is_number(t.expr(), 0) && is_number(f.expr(), 1) && ce->prec == kCompare) {
    static const char* const kFlip[][2] = {{"<", ">="}, {">=", "<"}, {">", "<="}, {"<=", ">"}, {"!=", "="}};
    for (const auto& [op, neg] : kFlip)
      if (ce->name == op) return Value(binary(neg, kCompare, ce->args[0], ce->args[1], true));
  }
  // a > b ? a : b and a < b ? a : b
  if ((is_binary(ce, ">") || is_binary(ce, "<")) && same(t.expr(), ce->args[0]) && same(f.expr(), ce->args[1])) {
    const bool mx = ce->name == ">";
    return Value(call(mx ? "max" : "min", {t.expr(), f.expr()},
                      mx ? t.nonneg() || f.nonneg() : t.nonneg() && f.nonneg()));
  }
  Expr e;
  e.kind = Expr::Select;
  e.args = {ce, t.expr(), f.expr()};
  e.nonneg = t.nonneg() && f.nonneg();
  return Value(make(std::move(e)));
}

// POV-Ray's select(A, B, C, D): A < 0 ? B : A == 0 ? C : D.
Value by_sign(const Value& a, const Value& neg, const Value& zero, const Value& pos) {
  return Value(call("select", {a.expr(), neg.expr(), zero.expr(), pos.expr()},
                    neg.nonneg() && zero.nonneg() && pos.nonneg()));
}

namespace {
Value fn(const char* name, const Value& a, bool nonneg = false) { return Value(call(name, {a.expr()}, nonneg)); }
Value fn(const char* name, const Value& a, const Value& b) { return Value(call(name, {a.expr(), b.expr()})); }
}  // namespace

Value fabs(const Value& a) { return fn("abs", a, true); }
// POV-Ray's sqrt of a negative value is NaN: |y| for y >= 0 is y, and other operands not
// known >= 0 are clamped (sqrt_raw of library expansions, where IEEE gives NaN).
Value sqrt(const Value& a) {
  const ExprPtr& e = a.expr();
  if (e->kind == Expr::Call && e->name == "abs" && e->args[0]->nonneg) return Value(call("sqrt", {e->args[0]}, true));
  if (a.nonneg()) return fn("sqrt", a, true);
  return fn("sqrt", Value(call("max", {e, number_expr(0)})), true);
}
Value exp(const Value& a) { return fn("exp", a, true); }
Value log(const Value& a) { return fn("@__log", a); }
Value log10(const Value& a) { return fn("@__logd", a); }
Value sin(const Value& a) { return fn("sin", a); }
Value cos(const Value& a) { return fn("cos", a); }
Value tan(const Value& a) { return fn("@__tan", a); }
Value asin(const Value& a) { return fn("@__asin", a); }
Value acos(const Value& a) { return fn("@__acos", a); }
Value atan(const Value& a) { return fn("atan", a); }
Value sinh(const Value& a) { return fn("sinh", a); }
Value cosh(const Value& a) { return fn("cosh", a, true); }
Value tanh(const Value& a) { return fn("tanh", a); }
Value ceil(const Value& a) { return fn("ceil", a); }
Value floor(const Value& a) { return fn("floor", a); }
Value trunc(const Value& a) { return fn("int", a); }
// POV-Ray's pow is NaN for a negative base and a fractional exponent: only a constant
// non-negative integer exponent goes to it directly.
Value pow(const Value& a, const Value& b) {
  double k;
  if (constant(b, &k) && k == std::floor(k) && k >= 0) return fn("pow", a, b);
  return fn("@__powraw", a, b);
}
Value atan2(const Value& a, const Value& b) { return fn("atan2", a, b); }
// As sqrt(a^2 + b^2): within an ulp of hypot short of overflow.
Value hypot(const Value& a, const Value& b) { return sqrt(a * a + b * b); }
Value fmod(const Value& a, const Value& b) { return fn("@__mod1", a, b); }
Value round_half_up(const Value& a) { return floor(a + Value(0.5)); }
Value power_value(const Value& b, const Value& e) { return fn("@__pow", b, e); }

namespace {
using KernelFn = Value (*)(const Value&, const Value&, const Value&);
template <Op O>
Value kernel_of(const Value& a, const Value& b, const Value& c) {
  return kernels::value<O, Value>(a, b, c);
}
constexpr KernelFn kKernels[] = {
#define HFX_SDL_KERNEL(e, n, ar, fl, kind) &kernel_of<Op::e>,
    HFX_OPCODES(HFX_SDL_KERNEL)
#undef HFX_SDL_KERNEL
};
}  // namespace

Value kernel(Op op, const Value& a, const Value& b, const Value& c) {
  return kKernels[static_cast<int>(op)](a, b, c);
}

const char* kernel_helper(Op op) {
  static constexpr struct {
    Op op;
    const char* helper;
  } kHelpers[] = {{Op::Square, "sq"},   {Op::Frac, "frac"}, {Op::Union, "union"},     {Op::Inter, "inter"},
                  {Op::Diff, "diff"},   {Op::Mod, "mod"},   {Op::UnionHypot, "union"}};
  for (const auto& h : kHelpers)
    if (h.op == op) return h.helper;
  return nullptr;
}

std::string kernel_helper_body(Op op) {
  const Value a = Value::param("a"), b = Value::param("b"), c = Value::param("c");
  return kernel(op, a, b, c).body_text();
}

}  // namespace hfx::pov::sdl
