// The one opcode table: name, operand count and properties of every tape op.
// Every evaluator switches over Op; the language's math built-ins are looked up here.
#pragma once
#include <cstdint>
#include <string_view>
#include <type_traits>

namespace hfx {

// Flags of an op.
enum : unsigned {
  kOpErr = 1u << 0,      // may raise a runtime error (masked by the instruction's guard)
  kOpBuiltin = 1u << 1,  // callable from HyperFun by the name in the table
  kOpControl = 1u << 2,  // changes control flow or has a side effect other than dst
  kOpCheck = 1u << 3,    // an assertion: reads a, raises strings[b], c: owner, no dst
  // What the evaluators need to know of an op besides its kernel:
  kOpBool = 1u << 4,         // the result is 0 or 1 (the emitter folds truth() of it away)
  kOpZeroOnError = 1u << 5,  // the kernel returns 0 where it raises its error
  kOpExact = 1u << 6,        // interval ends are exact (no libm rounding to widen by an ulp)
  kOpFourWide = 1u << 7,     // IntervalEvaluator::eval4 has its four-box form
  kOpJit = 1u << 8,          // the batch JIT compiles it (float and double)
  kOpJitFloat = 1u << 9,     // the batch JIT compiles it in float only (vec_math.h's forms)
  kOpJitLoop = 1u << 10,     // compiled as vector math in loops of its own over the batch
  kOpJitBail = 1u << 11,     // its compiled form may send a batch back to the lane loops
};

//  X(Enum, name, arity, flags, kind)   `name` is also the HyperFun built-in name where kOpBuiltin.
//  kind: Value (an arithmetic op: its value and domain error are ir/op_kernels.h's kernels),
//  Check (an assertion, kOpCheck) or Special (Call, Load, loops and jumps: each evaluator's
//  own code).
#define HFX_OPCODES(X)                                                                                                   \
  X(Mov, "mov", 1, kOpExact | kOpFourWide | kOpJit, Value)                    /* dst = a */                              \
  X(Neg, "neg", 1, kOpExact | kOpFourWide | kOpJit, Value)                                                               \
  X(Abs, "abs", 1, kOpBuiltin | kOpExact | kOpFourWide | kOpJit, Value)                                                  \
  X(Sqrt, "sqrt", 1, kOpBuiltin | kOpErr | kOpJit, Value)                     /* a < 0: error */                         \
  X(Exp, "exp", 1, kOpBuiltin | kOpJitFloat | kOpJitLoop, Value)                                                         \
  X(Log, "log", 1, kOpBuiltin | kOpErr | kOpZeroOnError, Value)               /* a <= 0: error */                        \
  X(Logd, "logd", 1, kOpBuiltin | kOpErr | kOpZeroOnError, Value)             /* log10 */                                \
  X(Sin, "sin", 1, kOpBuiltin | kOpJitFloat | kOpJitLoop | kOpJitBail, Value)                                            \
  X(Cos, "cos", 1, kOpBuiltin | kOpJitFloat | kOpJitLoop | kOpJitBail, Value)                                            \
  X(Tan, "tan", 1, kOpBuiltin | kOpErr | kOpZeroOnError, Value)               /* |cos a| < EPS: error */                 \
  X(Asin, "asin", 1, kOpBuiltin | kOpErr | kOpZeroOnError, Value)             /* |a| > 1: error */                       \
  X(Acos, "acos", 1, kOpBuiltin | kOpErr | kOpZeroOnError, Value)                                                        \
  X(Atan, "atan", 1, kOpBuiltin | kOpJitFloat | kOpJitLoop, Value)                                                       \
  X(Sinh, "sinh", 1, kOpBuiltin, Value)                                                                                  \
  X(Cosh, "cosh", 1, kOpBuiltin, Value)                                                                                  \
  X(Tanh, "tanh", 1, kOpBuiltin, Value)                                                                                  \
  X(Sign, "sign", 1, kOpBuiltin | kOpExact | kOpJit, Value)                   /* -1, 0, 1 (the original: always 1) */    \
  X(Ceil, "ceil", 1, kOpBuiltin | kOpExact | kOpJit, Value)                                                              \
  X(Floor, "floor", 1, kOpBuiltin | kOpExact | kOpJit, Value)                                                            \
  X(Int, "int", 1, kOpBuiltin | kOpExact | kOpJit, Value)                     /* truncation toward 0 */                  \
  X(Frac, "frac", 1, kOpBuiltin | kOpJit, Value)                              /* a - int(a) */                           \
  X(Square, "square", 1, kOpFourWide | kOpJit, Value)                                                                    \
  X(SqrtRaw, "sqrt_raw", 1, kOpFourWide | kOpJit, Value)                      /* sqrt without a domain check (.vm) */    \
  X(Truth, "truth", 1, kOpBool | kOpExact | kOpJit, Value)                    /* |a| >= EPS ? 1 : 0 */                   \
  X(Not, "not", 1, kOpBool | kOpExact | kOpJit, Value)                        /* |a| >= EPS ? 0 : 1 */                   \
  X(Add, "add", 2, kOpFourWide | kOpJit, Value)                                                                          \
  X(Sub, "sub", 2, kOpFourWide | kOpJit, Value)                                                                          \
  X(Mul, "mul", 2, kOpFourWide | kOpJit, Value)                                                                          \
  X(Div, "div", 2, kOpErr | kOpZeroOnError | kOpJit, Value)                   /* |b| < EPS: error */                     \
  X(Pow, "pow", 2, kOpErr | kOpZeroOnError, Value)                            /* HyperFun ^ (see docs/language.md) */    \
  X(DivRaw, "div_raw", 2, kOpJit, Value)                                      /* IEEE a / b (library expansions) */      \
  X(PowRaw, "pow_raw", 2, kOpJitFloat | kOpJitLoop | kOpJitBail, Value)       /* std::pow (library expansions) */        \
  X(Max, "max", 2, kOpBuiltin | kOpExact | kOpFourWide | kOpJit, Value)                                                  \
  X(Min, "min", 2, kOpBuiltin | kOpExact | kOpFourWide | kOpJit, Value)                                                  \
  X(Atan2, "atan2", 2, kOpBuiltin, Value)                                                                                \
  X(Mod, "mod", 2, kOpBuiltin | kOpErr | kOpZeroOnError | kOpExact, Value)    /* fmod(round a, round b) */               \
  X(Union, "union", 2, kOpJit, Value)                                         /* a + b + sqrt(a^2 + b^2) */              \
  X(Inter, "inter", 2, kOpJit, Value)                                         /* a + b - sqrt(a^2 + b^2) */              \
  X(Diff, "diff", 2, kOpJit, Value)                                           /* a - b - sqrt(a^2 + b^2) */              \
  X(UnionHypot, "union_hypot", 2, kOpJitFloat, Value)                         /* a + b + std::hypot(a, b) (hfA_Union) */ \
  X(Lt, "lt", 2, kOpBool | kOpExact | kOpJit, Value)                          /* comparisons give 1 or 0 */              \
  X(Gt, "gt", 2, kOpBool | kOpExact | kOpJit, Value)                                                                     \
  X(Le, "le", 2, kOpBool | kOpExact | kOpJit, Value)                                                                     \
  X(Ge, "ge", 2, kOpBool | kOpExact | kOpJit, Value)                                                                     \
  X(Eq, "eq", 2, kOpBool | kOpExact | kOpJit, Value)                          /* |a - b| < EPS */                        \
  X(Ne, "ne", 2, kOpBool | kOpExact | kOpJit, Value)                                                                     \
  X(And, "and", 2, kOpBool | kOpExact | kOpJit, Value)                        /* truth(a) && truth(b) */                 \
  X(Or, "or", 2, kOpBool | kOpExact | kOpJit, Value)                                                                     \
  X(Select, "select", 3, kOpExact | kOpJit, Value)                            /* a != 0 ? b : c  (a is 0 or 1) */        \
  X(Assert, "assert", 1, kOpErr | kOpCheck | kOpJit, Check)                   /* a == 0: error strings[b]; c: owner */   \
  X(AssertNotNaN, "assert_not_nan", 1, kOpErr | kOpCheck | kOpJit, Check)     /* a is NaN: the same */                   \
  X(AssertFinite, "assert_finite", 1, kOpErr | kOpCheck | kOpJit, Check)      /* !(|a| <= DBL_MAX) */                    \
  X(Call, "call", 0, kOpErr, Special)                                         /* library fn a, operands extra[b..] */    \
  X(Load, "load", 1, kOpErr | kOpExact, Special)                              /* dst = reg extra[b + round(a) - 1] */    \
  X(LoopCheck, "loop_check", 0, kOpErr, Special)                              /* ++trips; error if > loop limit */       \
  X(JumpIfNot, "jump_if_not", 1, kOpControl, Special)                         /* a == 0: pc = b */                       \
  X(Jump, "jump", 0, kOpControl, Special)                                     /* pc = b */

enum class Op : uint8_t {
#define HFX_OP_ENUM(e, n, ar, fl, kind) e,
  HFX_OPCODES(HFX_OP_ENUM)
#undef HFX_OP_ENUM
};

// The table's kind column (see above).
enum class OpKind : uint8_t { Value, Check, Special };

struct OpInfo {
  Op op;
  const char* name;
  int arity;
  unsigned flags;
  OpKind kind;
};

inline constexpr OpInfo kOpInfo[] = {
#define HFX_OP_INFO(e, n, ar, fl, kind) {Op::e, n, ar, fl, OpKind::kind},
    HFX_OPCODES(HFX_OP_INFO)
#undef HFX_OP_INFO
};

inline constexpr int kOpCount = sizeof(kOpInfo) / sizeof(kOpInfo[0]);

constexpr const OpInfo& op_info(Op op) { return kOpInfo[static_cast<int>(op)]; }

// Generated case lists: `case Op::X:` for every op of one kind (and arity) of the table, so
// that a switch treating a group alike takes a new op of the group without an edit, and a
// switch that lists the ops of one group by name and the other groups by these lists is
// exhaustive without `default:` (-Wswitch names the op it lacks). The switches split along
// kinds: one function per kind (or arity), each listing its own ops.
#define HFX_VALUE_OP_CASES HFX_OPCODES(HFX_OP_CASE_IF_VALUE)           // kind Value
#define HFX_UNARY_VALUE_OP_CASES HFX_OPCODES(HFX_OP_CASE_IF_UNARY)     // kind Value, arity 1
#define HFX_BINARY_VALUE_OP_CASES HFX_OPCODES(HFX_OP_CASE_IF_BINARY)   // kind Value, arity 2
#define HFX_TERNARY_VALUE_OP_CASES HFX_OPCODES(HFX_OP_CASE_IF_TERNARY) // kind Value, arity 3
#define HFX_CHECK_OP_CASES HFX_OPCODES(HFX_OP_CASE_IF_CHECK)           // kind Check
#define HFX_SPECIAL_OP_CASES HFX_OPCODES(HFX_OP_CASE_IF_SPECIAL)       // kind Special
// Membership: HFX_OP_IN_<group>_<kind>[_<arity>] defined as HFX_PP_YES.
#define HFX_OP_IN_VALUE_Value HFX_PP_YES
#define HFX_OP_IN_UNARY_Value_1 HFX_PP_YES
#define HFX_OP_IN_BINARY_Value_2 HFX_PP_YES
#define HFX_OP_IN_TERNARY_Value_3 HFX_PP_YES
#define HFX_OP_IN_CHECK_Check HFX_PP_YES
#define HFX_OP_IN_SPECIAL_Special HFX_PP_YES
#define HFX_OP_CASE_IF_VALUE(e, n, ar, fl, kind) HFX_OP_CASE_IF(HFX_OP_IN_VALUE_##kind, e)
#define HFX_OP_CASE_IF_UNARY(e, n, ar, fl, kind) HFX_OP_CASE_IF(HFX_OP_IN_UNARY_##kind##_##ar, e)
#define HFX_OP_CASE_IF_BINARY(e, n, ar, fl, kind) HFX_OP_CASE_IF(HFX_OP_IN_BINARY_##kind##_##ar, e)
#define HFX_OP_CASE_IF_TERNARY(e, n, ar, fl, kind) HFX_OP_CASE_IF(HFX_OP_IN_TERNARY_##kind##_##ar, e)
#define HFX_OP_CASE_IF_CHECK(e, n, ar, fl, kind) HFX_OP_CASE_IF(HFX_OP_IN_CHECK_##kind, e)
#define HFX_OP_CASE_IF_SPECIAL(e, n, ar, fl, kind) HFX_OP_CASE_IF(HFX_OP_IN_SPECIAL_##kind, e)
// `case Op::e:` where `member` expands to HFX_PP_YES, nothing where it is not a macro.
#define HFX_OP_CASE_IF(member, e) HFX_PP_CAT(HFX_OP_CASE_, HFX_PP_TEST(member))(e)
#define HFX_OP_CASE_1(e) case Op::e:
#define HFX_OP_CASE_0(e)
#define HFX_PP_YES ~, 1
#define HFX_PP_TEST(...) HFX_PP_SECOND(__VA_ARGS__, 0, ~)
#define HFX_PP_SECOND(a, b, ...) b
#define HFX_PP_CAT(a, b) HFX_PP_CAT_(a, b)
#define HFX_PP_CAT_(a, b) a##b

// f(std::integral_constant<Op, op>{}): a run-time op handed to a template, where the ops a
// rule covers are chosen by the table's flags (`if constexpr`) rather than listed by hand,
// and an op whose flags ask for a form that is missing fails a static_assert that names it.
template <class F>
__attribute__((always_inline)) constexpr decltype(auto) with_static_op(Op op, F&& f) {
  switch (op) {
#define HFX_OP_STATIC_CASE(e, n, ar, fl, kind) \
  case Op::e: return f(std::integral_constant<Op, Op::e>{});
    HFX_OPCODES(HFX_OP_STATIC_CASE)
#undef HFX_OP_STATIC_CASE
  }
  __builtin_unreachable();
}

// false, depending on O: the condition of the static_assert that ends an `if constexpr`
// chain of with_static_op's rules (the compiler then prints the op, kMissingForm<Op::X>).
template <Op O>
inline constexpr bool kMissingForm = false;

// Assert and its fused forms (the emitter turns `assert(le(abs(v), inf) and ...)` into one
// AssertNotNaN / AssertFinite per value: no stores, and the checks of library expansions are
// half of a small tape).
constexpr bool is_check(Op op) { return (op_info(op).flags & kOpCheck) != 0; }

// Reads only its register operands a, b, c, writes dst and raises no error.
constexpr bool is_plain(Op op) { return (op_info(op).flags & (kOpErr | kOpControl | kOpCheck)) == 0; }

// The math built-in called `name` (lowercase), or nullptr.
const OpInfo* find_builtin(std::string_view lowercase_name);

// HyperFun's epsilon: truth, equality, division and domain checks.
inline constexpr double kEps = 1e-6;

}  // namespace hfx
