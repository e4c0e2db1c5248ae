// The reference evaluator: one point at a time, in double, with runtime errors.
#include <cmath>
#include <cstring>

#include "hfx/eval.h"
#include "hfx/library.h"
#include "call_args.h"
#include "kernels.h"

namespace hfx {

namespace kernels {
const char kSqrtOfNegative[] = "square root of a negative value";
const char kDivisionByZero[] = "division by zero (|divisor| < 1e-6)";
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

bool ScalarEvaluator::eval(const double* x, const double* s_in, double* f, double* s_out, RuntimeError* error) {
  const Tape& t = *tape_;
  double* r = regs_.data();
  for (int i = 0; i < t.x_dim; ++i) r[t.x_regs[i]] = x[i];
  for (int i = 0; i < t.s_dim; ++i) r[t.s_in_regs[i]] = s_in ? s_in[i] : 0.0;
  const Instr* code = t.code.data();
  const int n = static_cast<int>(t.code.size());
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
        if (++r[in.dst] > static_cast<double>(t.loop_limit))
          return fail(t, in, "while loop stopped after the iteration limit (a runaway loop?)", error);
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
        r[in.dst] = r[t.extra[in.b + static_cast<int>(k) - 1]];
        continue;
      }
      case Op::Call: {
        lib::Arg args[kMaxCallArgs];
        gather_call_args(t, in, [&](int reg) { return r[reg]; }, scratch_.data(), args);
        lib::Status status;
        double v = lib::functions()[in.a].kernel(args, status);
        if (status.error && armed) return fail(t, in, status.error, error);
        r[in.dst] = v;
        scatter_call_outputs(t, in, scratch_.data(), [&](int reg, double value) { r[reg] = value; });
        continue;
      }
      default: {
        const char* err = nullptr;
        double v = kernels::apply(in.op, r[in.a], in.b >= 0 ? r[in.b] : 0.0, in.c >= 0 ? r[in.c] : 0.0, err);
        if (err && armed) return fail(t, in, err, error);
        r[in.dst] = v;
      }
    }
  }
  double fv = r[t.f_reg];
  if (std::isnan(fv)) {
    if (error) *error = {"the model's value is not a number (NaN) here", {}};
    return false;
  }
  *f = fv;
  if (s_out)
    for (int i = 0; i < t.s_dim; ++i) {
      double sv = r[t.s_out_regs[i]];
      if (std::isnan(sv)) {
        if (error) *error = {"attribute s[" + std::to_string(i + 1) + "] is not a number (NaN) here", {}};
        return false;
      }
      s_out[i] = sv;
    }
  return true;
}

}  // namespace hfx
