// The reference evaluator: one point at a time, in double, with runtime errors.
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <span>

#include "hfx/eval.h"
#include "hfx/library.h"
#include "ir/call_args.h"
#include "ir/kernels.h"

namespace hfx {

namespace kernels {
const char kSqrtOfNegative[] = "square root of a negative value";
const char kDivisionByZero[] = "division by zero (|divisor| < 1e-6)";
const char kLoopLimitMessage[] =
    "the while loops ran more than the iteration limit at this point (a runaway loop? the limit is "
    "--loop-limit N on the commands; loop_limit in CompileOptions, hfx_compile_limits and Python's compile())";
}  // namespace kernels

ScalarEvaluator::ScalarEvaluator(std::shared_ptr<const Tape> tape) : tape_(std::move(tape)) {
  regs_.assign(tape_->num_regs, 0.0);
  std::copy(tape_->constants().begin(), tape_->constants().end(), regs_.begin());
  size_t scratch = 0;
  for (const Instr& in : tape_->code)
    if (in.op == Op::Call) scratch = std::max(scratch, static_cast<size_t>(in.c));
  scratch_.resize(scratch);
}

static bool fail(const Tape& t, const Instr& in, const char* message, RuntimeError* error) {
  if (error) {
    error->message = message;
    error->loc = in.loc >= 0 ? t.locs[in.loc] : SourceLoc{};
  }
  return false;
}

// Where each register's non-finite value came from (the tracing run of
// ScalarEvaluator::nonfinite_error): the loc of the operation that made a non-finite value
// out of finite operands, passed on by every operation that reads it; kNoOrigin where the
// value is finite or came in non-finite (x, s_in, a constant).
namespace {
constexpr int32_t kNoOrigin = -1;
struct Trace {
  int32_t* origin;
  // The origin of dst after an op that read `operands` and gave `v`.
  void write(int32_t dst, double v, const double* r, std::initializer_list<int32_t> operands, int32_t loc) {
    if (std::isfinite(v)) {
      origin[dst] = kNoOrigin;
      return;
    }
    for (int32_t reg : operands)
      if (reg >= 0 && !std::isfinite(r[reg])) {
        origin[dst] = origin[reg];
        return;
      }
    origin[dst] = loc;
  }
};
struct NoTrace {};

// A native library call: its result and 'w' outputs written to r; the error it raised where
// it is armed (then nothing is written), or nullptr.
template <bool kTrace>
inline const char* call(const Tape& t, const Instr& in, bool armed, double* r, double* scratch, Trace& trace) {
  lib::Arg args[kMaxCallArgs];
  int32_t nonfinite_arg = -1;
  gather_call_args(
      t, in,
      [&](int reg) {
        if (kTrace && nonfinite_arg < 0 && !std::isfinite(r[reg])) nonfinite_arg = reg;
        return r[reg];
      },
      scratch, args);
  lib::Status status;
  double v = lib::functions()[in.a].kernel(args, status);
  if (status.error && armed) return status.error;
  r[in.dst] = v;
  if constexpr (kTrace) trace.write(in.dst, v, r, {nonfinite_arg}, in.loc);
  scatter_call_outputs(t, in, scratch, [&](int reg, double value) {
    r[reg] = value;
    if constexpr (kTrace) trace.write(reg, value, r, {nonfinite_arg}, in.loc);
  });
  return nullptr;
}
}  // namespace

bool ScalarEvaluator::eval(const double* x, const double* s_in, double* f, double* s_out, RuntimeError* error) {
  return run<false>(x, s_in, f, s_out, error, nullptr);
}

RuntimeError ScalarEvaluator::nonfinite_error(const double* x, const double* s_in) {
  const Tape& t = *tape_;
  std::vector<int32_t> origin(t.num_regs, kNoOrigin);
  double f = 0;
  std::vector<double> s(t.s_dim);
  RuntimeError error;
  if (run<true>(x, s_in, &f, s.data(), &error, origin.data())) return {};
  return error;
}

template <bool kTrace>
bool ScalarEvaluator::run(const double* x, const double* s_in, double* f, double* s_out, RuntimeError* error,
                          int32_t* origin) {
  const Tape& t = *tape_;
  double* r = regs_.data();
  [[maybe_unused]] Trace trace{origin};
  if constexpr (kTrace) {
    for (int32_t& o : std::span(origin, t.num_regs)) o = kNoOrigin;
  }
  for (int i = 0; i < t.x_dim; ++i) r[t.x_regs[i]] = x[i];
  for (int i = 0; i < t.s_dim; ++i) r[t.s_in_regs[i]] = s_in ? s_in[i] : 0.0;
  const Instr* code = t.code.data();
  const int n = static_cast<int>(t.code.size());
  uint64_t trips = 0;  // of all while loops at this point (Tape::loop_limit)
  for (int pc = 0; pc < n; ++pc) {
    const Instr& in = code[pc];
    const bool armed = in.guard == kGuardAlways || (in.guard >= 0 && r[in.guard] != 0);
    switch (in.op) {
      case Op::JumpIfNot:
        if (r[in.a] == 0) pc = in.b - 1;
        continue;
      case Op::Jump:
        pc = in.b - 1;
        continue;
      case Op::LoopCheck:
        if (++trips > t.loop_limit) return fail(t, in, kernels::kLoopLimitMessage, error);
        continue;
      case Op::Assert:
      case Op::AssertNotNaN:
      case Op::AssertFinite:
        if (armed && !kernels::check_holds(in.op, r[in.a])) {
          if (error) {
            error->message = t.strings[in.b];
            error->loc = in.loc >= 0 ? t.locs[in.loc] : SourceLoc{};
          }
          return false;
        }
        continue;
      case Op::Load: {
        double k = kernels::round_half_up(r[in.a]);
        if (!(k >= 1 && k <= in.c)) {
          if (armed) return fail(t, in, "array index out of range", error);
          k = 1;
        }
        const int32_t src = t.extra[in.b + static_cast<int>(k) - 1];
        r[in.dst] = r[src];
        if constexpr (kTrace) origin[in.dst] = origin[src];
        continue;
      }
      case Op::Call:
        if (const char* e = call<kTrace>(t, in, armed, r, scratch_.data(), trace)) return fail(t, in, e, error);
        continue;
      HFX_VALUE_OP_CASES [[likely]] {
        const char* err = nullptr;
        double v = kernels::apply(in.op, r[in.a], in.b >= 0 ? r[in.b] : 0.0, in.c >= 0 ? r[in.c] : 0.0, err);
        if (err && armed) return fail(t, in, err, error);
        if constexpr (kTrace) {
          if (in.op == Op::Select)  // only the operand taken passes its origin on
            trace.write(in.dst, v, r, {r[in.a] != 0 ? in.b : in.c}, in.loc);
          else
            trace.write(in.dst, v, r, {in.a, in.b, in.c}, in.loc);
        }
        r[in.dst] = v;
      }
    }
  }
  // A NaN or an infinity as F or s[] is a runtime error (an overflow, inf - inf, ...); its
  // place is found by running the point again with tracing (nonfinite_error()).
  auto nonfinite = [&](int32_t reg, const std::string& what) {
    if (error) {
      error->message = what + (std::isnan(r[reg]) ? " is not a number (NaN)" : " is infinite (an overflow)");
      error->loc = {};
      if constexpr (kTrace) {
        if (origin[reg] >= 0) error->loc = t.locs[origin[reg]];
      } else {
        ScalarEvaluator again(tape_);
        error->loc = again.nonfinite_error(x, s_in).loc;
      }
    }
    return false;
  };
  if (!std::isfinite(r[t.f_reg])) return nonfinite(t.f_reg, "the model's value");
  *f = r[t.f_reg];
  for (int i = 0; i < t.s_dim; ++i)
    if (!std::isfinite(r[t.s_out_regs[i]])) return nonfinite(t.s_out_regs[i], "attribute s[" + std::to_string(i + 1) + "]");
  if (s_out)
    for (int i = 0; i < t.s_dim; ++i) s_out[i] = r[t.s_out_regs[i]];
  return true;
}

template bool ScalarEvaluator::run<false>(const double*, const double*, double*, double*, RuntimeError*, int32_t*);
template bool ScalarEvaluator::run<true>(const double*, const double*, double*, double*, RuntimeError*, int32_t*);

}  // namespace hfx
