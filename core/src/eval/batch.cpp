// The batch evaluator: register file, batches of kLanes points, results and errors. The
// lane loops themselves are in batch_run.h, compiled per instruction-set level; the ops
// that go lane by lane through scalar code (native library calls, branchy domain rules)
// are here, in baseline code.
#include "hfx/batch.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "hfx/eval.h"
#include "hfx/library.h"
#include "batch_jit.h"
#include "batch_lanes.h"
#include "ir/call_args.h"
#include "ir/kernels.h"

namespace hfx {

const char* const kBatchNaNMessage = "the model's value is not a number (NaN)";
const char* const kBatchInfMessage = "the model's value is infinite (an overflow)";
const char* const kBatchAttributeMessage = "an attribute s[] is not finite (NaN or infinite)";

bool float_lane_in_double(const Tape& t, BatchLanes<float>& s, int lane) {
  constexpr int kLanes = BatchLanes<float>::kLanes;
  std::vector<double> x(t.x_dim), s_in(t.s_dim), s_out(t.s_dim);
  for (int i = 0; i < t.x_dim; ++i) x[i] = s.in ? s.in[i][lane] : s.regs[t.x_regs[i] * kLanes + lane];
  for (int i = 0; i < t.s_dim; ++i)
    s_in[i] = s.in ? s.in[t.x_dim + i][lane] : s.regs[t.s_in_regs[i] * kLanes + lane];
  ScalarEvaluator scalar(std::shared_ptr<const Tape>(std::shared_ptr<const Tape>(), &t));  // not owned
  double f = 0;
  if (!scalar.eval(x.data(), s_in.data(), &f, s_out.data(), nullptr)) return false;
  s.regs[t.f_reg * kLanes + lane] = static_cast<float>(f);
  for (int i = 0; i < t.s_dim; ++i) s.regs[t.s_out_regs[i] * kLanes + lane] = static_cast<float>(s_out[i]);
  return true;
}

// The message of the error a compiled kernel recorded at pc: a check's text, or the domain
// error of a compiled op that checks one (jit::checked_op: emit_check in batch_jit_ops.cpp).
const char* check_message(const Tape& t, int32_t pc) {
  const Instr& in = t.code[pc];
  return with_static_op(in.op, [&](auto op) -> const char* {
    constexpr Op O = decltype(op)::value;
    if constexpr (is_check(O)) return t.strings[in.b].c_str();
    else if constexpr (!jit::checked_op(O)) return nullptr;  // (records no error)
    else if constexpr (O == Op::Sqrt) return kernels::kSqrtOfNegative;
    else if constexpr (O == Op::Div) return kernels::kDivisionByZero;
    else static_assert(kMissingForm<O>, "a compiled op that checks a domain needs its message here");
  });
}

SourceLoc batch_error_location(const Tape& t, int32_t code) {
  if (code < 0 || code >= static_cast<int32_t>(t.code.size())) return {};
  const Instr& in = t.code[code];
  return in.loc >= 0 ? t.locs[in.loc] : SourceLoc{};
}

// A native Call's arguments for a whole batch: laid out once, with the operands that are
// the same in every lane (constant registers) filled in once; per lane only the varying
// operands are copied in and the 'w' outputs copied out.
struct BatchCallPlan {
  struct Slot {
    double* place;  // in `work` or `scratch`
    int reg;
  };
  std::vector<double> scratch;  // array elements
  std::vector<Slot> varying;
  std::vector<Slot> outputs;  // 'w' results: scratch element -> register
  lib::Arg proto[kMaxCallArgs], work[kMaxCallArgs];
  // The batched kernels' operands (run_lanes_kernel).
  std::vector<const double*> in;
  std::vector<uint8_t> uniform;
  std::vector<double*> out;
  std::vector<double> in_values, out_values;  // kLanes per operand
  std::vector<double> result;
  std::vector<const char*> error;
  int sizes[kMaxCallArgs] = {};
  const char* text[kMaxCallArgs] = {};
};

template <class T>
BatchEvaluator<T>::BatchEvaluator(std::shared_ptr<const Tape> tape)
    : tape_(std::move(tape)), run_(batch_run_for<T>(batch_simd_level())), call_(std::make_shared<BatchCallPlan>()) {
  if (batch_jit_enabled() && batch_simd_level() == SimdLevel::Avx512) jit_ = std::make_shared<jit::Cache<T>>();
  // 64-byte aligned: each register then starts a cache line and an AVX-512 vector. Written
  // here: the constants only; eval_pruned zeroes the registers up to the largest tape run
  // so far (the padding lanes of a batch compute on what a register holds, so they start
  // from zeros as when the whole file was zeroed). A pruned tape renumbers its registers
  // densely after the constants, so the samplers' leaves stay in a small part of a file that
  // is 8 MB for prospero, and the pages never touched are never faulted in (zeroing all of
  // them cost a fresh process 8 MB of page faults).
  constexpr size_t kAlign = 64 / sizeof(T);
  storage_ = std::make_unique_for_overwrite<T[]>(static_cast<size_t>(tape_->num_regs) * kLanes + kAlign);
  regs_ = storage_.get();
  while (reinterpret_cast<uintptr_t>(regs_) % 64) ++regs_;
  for (size_t c = 0; c < tape_->constants().size(); ++c)
    std::fill_n(&regs_[c * kLanes], kLanes, static_cast<T>(tape_->constants()[c]));
  ready_regs_ = static_cast<int>(tape_->constants().size());
  err_.resize(kLanes);
  msg_.resize(kLanes);
  mask_.resize(kLanes);
  trips_.resize(kLanes);
  size_t scratch = 0;
  for (const Instr& in : tape_->code)
    if (in.op == Op::Call) scratch = std::max(scratch, static_cast<size_t>(in.c));
  call_->scratch.resize(scratch);
  reserve_loops(*tape_);
}

// Room for the loop stack: a loop is entered once per JumpIfNot at most.
template <class T>
void BatchEvaluator<T>::reserve_loops(const Tape& t) {
  size_t loops = 0;
  for (const Instr& in : t.code) loops += in.op == Op::JumpIfNot;
  if (loops > loop_pc_.size()) {
    loop_pc_.resize(loops);
    loop_saved_.resize(loops * kLanes);
  }
}

template <class T>
void BatchEvaluator<T>::eval(size_t n, const T* const* x, const T* const* s_in, T* f, T* const* s_out,
                             int32_t* errors, const char** messages) {
  eval_pruned(*tape_, n, x, s_in, f, s_out, errors, messages);
}

template <class T>
void BatchEvaluator<T>::eval_pruned(const Tape& t, size_t n, const T* const* x, const T* const* s_in, T* f,
                                    T* const* s_out, int32_t* errors, const char** messages) {
  // Only a tape with jumps can have loops (a pruned tape of a straight-line model is not
  // scanned: the samplers call this per leaf).
  if (&t != tape_.get() && !t.straight_line()) reserve_loops(t);
  if (t.num_regs > ready_regs_) {
    std::fill(regs_ + size_t(ready_regs_) * kLanes, regs_ + size_t(t.num_regs) * kLanes, T(0));
    ready_regs_ = t.num_regs;
  }
  const jit::Kernel* kernel = jit_ ? jit_->find(t, n) : nullptr;
  const bool direct = kernel && kernel->direct_inputs;
  inputs_.resize(static_cast<size_t>(t.x_dim + t.s_dim));
  BatchLanes<T> lanes{regs_, err_.data(), msg_.data(), mask_.data(), loop_pc_.data(), loop_saved_.data(),
                      call_.get(), trips_.data(), kernel ? kernel->fn : nullptr, direct ? inputs_.data() : nullptr,
                      f, s_out, errors, messages, 0};
  // The s[] of a batch without them: zeros (read by a kernel in place of s_in arrays).
  alignas(64) static const T kZeros[kLanes] = {};
  for (size_t start = 0; start < n; start += kLanes) {
    int m = static_cast<int>(std::min<size_t>(kLanes, n - start));
    if (direct) {  // the kernel reads them (and copies them in if it hands the batch back)
      for (int i = 0; i < t.x_dim; ++i) inputs_[i] = x[i] + start;
      for (int i = 0; i < t.s_dim; ++i) inputs_[t.x_dim + i] = s_in ? s_in[i] + start : kZeros;
    } else {
      for (int i = 0; i < t.x_dim; ++i) std::copy_n(x[i] + start, m, &regs_[t.x_regs[i] * kLanes]);
      for (int i = 0; i < t.s_dim; ++i) {
        T* r = &regs_[t.s_in_regs[i] * kLanes];
        if (s_in) std::copy_n(s_in[i] + start, m, r);
        else std::fill_n(r, m, T(0));
      }
    }
    lanes.start = start;
    run_(t, m, lanes);
  }
}

template <class T>
void run_scalar_op_lanes(const Tape& t, const Instr& in, int pc, int n, BatchLanes<T>& s) {
  constexpr int kLanes = BatchLanes<T>::kLanes;
  T* R = s.regs;
  T* d = R + in.dst * kLanes;
  const T* a = R + in.a * kLanes;
  const T* b = in.b >= 0 ? R + in.b * kLanes : nullptr;
  const T* g = in.guard >= 0 ? R + in.guard * kLanes : nullptr;
  for (int i = 0; i < n; ++i) {
    const char* e = nullptr;
    d[i] = static_cast<T>(kernels::apply(in.op, a[i], b ? double(b[i]) : 0.0, 0.0, e));
    if (e && s.err[i] == kBatchOk && s.mask[i] && (!g || g[i] != 0) && in.guard != kGuardNever)
      s.err[i] = pc, s.msg[i] = e;
  }
}

// A Call whose function has a batched kernel: its operands handed over as lane arrays
// (double registers directly, float ones converted), one kernel call for the batch.
template <class T>
void run_lanes_kernel(const Tape& t, const Instr& in, const lib::Function& fn, int pc, int n, BatchLanes<T>& s) {
  constexpr int kLanes = BatchLanes<T>::kLanes;
  BatchCallPlan& plan = *s.call;
  T* R = s.regs;
  // Operand counts first, so that the buffers do not move while pointers are taken.
  size_t nin = 0, nout = 0;
  for_each_call_param(t, in, [&](const CallParam<const int32_t>& p) {
    if (p.kind != 's') (p.outs ? nout : nin) += p.n;
  });
  if constexpr (!std::is_same_v<T, double>)
    if (plan.in_values.size() < nin * kLanes) plan.in_values.resize(nin * kLanes);
  if (plan.out_values.size() < nout * kLanes) plan.out_values.resize(nout * kLanes);
  plan.result.resize(kLanes);
  plan.error.resize(kLanes);
  plan.in.clear();
  plan.uniform.clear();
  plan.out.clear();
  const int nconst = static_cast<int>(t.constants().size());
  auto input = [&](int reg) {
    const T* r = R + reg * kLanes;
    plan.uniform.push_back(reg < nconst);
    if constexpr (std::is_same_v<T, double>) {
      plan.in.push_back(r);
    } else {
      double* v = plan.in_values.data() + plan.in.size() * kLanes;
      for (int i = 0; i < n; ++i) v[i] = double(r[i]);
      plan.in.push_back(v);
    }
  };
  for_each_call_param(t, in, [&](const CallParam<const int32_t>& p) {
    if (p.index >= kMaxCallArgs) return;
    plan.sizes[p.index] = 0;
    plan.text[p.index] = nullptr;
    if (p.kind == 'r') {
      input(p.regs[0]);
    } else if (p.kind == 's') {
      plan.text[p.index] = t.strings[p.regs[0]].c_str();
    } else {
      plan.sizes[p.index] = p.n;
      for (int e = 0; e < p.n; ++e) {
        const int reg = p.regs[e];
        if (p.outs) {
          double* v = plan.out_values.data() + plan.out.size() * kLanes;
          const T* r = R + reg * kLanes;
          for (int i = 0; i < n; ++i) v[i] = double(r[i]);
          plan.out.push_back(v);
        } else {
          input(reg);
        }
      }
    }
  });
  lib::LaneCall call;
  call.n = n;
  call.params = fn.params;
  call.in = plan.in.data();
  call.uniform = plan.uniform.data();
  call.out = plan.out.data();
  call.sizes = plan.sizes;
  call.text = plan.text;
  call.scratch = plan.scratch.data();
  call.result = plan.result.data();
  call.error = plan.error.data();
  fn.lanes(call);

  T* d = R + in.dst * kLanes;
  const T* g = in.guard >= 0 ? R + in.guard * kLanes : nullptr;
  for (int i = 0; i < n; ++i) {
    d[i] = static_cast<T>(plan.result[i]);
    if (plan.error[i] && s.err[i] == kBatchOk && s.mask[i] && (!g || g[i] != 0) && in.guard != kGuardNever)
      s.err[i] = pc, s.msg[i] = plan.error[i];
  }
  // The 'w' outputs, after everything was read (an output register may be an input's).
  size_t o = 0;
  for_each_call_param(t, in, [&](const CallParam<const int32_t>& p) {
    if (!p.outs) return;
    for (int e = 0; e < p.n; ++e) {
      T* r = R + p.outs[e] * kLanes;
      const double* v = plan.out[o++];
      for (int i = 0; i < n; ++i) r[i] = static_cast<T>(v[i]);
    }
  });
}

template <class T>
void run_call_lanes(const Tape& t, const Instr& in, int pc, int n, BatchLanes<T>& s) {
  const lib::Function& fn = lib::functions()[in.a];
  if (fn.lanes) {
    run_lanes_kernel(t, in, fn, pc, n, s);
    return;
  }
  constexpr int kLanes = BatchLanes<T>::kLanes;
  BatchCallPlan& plan = *s.call;
  T* R = s.regs;
  const int nconst = static_cast<int>(t.constants().size());
  plan.varying.clear();
  plan.outputs.clear();
  const int nargs = layout_call_args(t, in, plan.scratch.data(), plan.work, [&](int reg, double& place, bool written) {
    if (reg < nconst && !written) place = double(R[reg * kLanes]);
    else plan.varying.push_back({&place, reg});
  });
  scatter_call_outputs(t, in, plan.scratch.data(), [&](int reg, const double& value) {
    plan.outputs.push_back({const_cast<double*>(&value), reg});
  });
  std::memcpy(plan.proto, plan.work, sizeof(lib::Arg) * nargs);

  const lib::Kernel kernel = fn.kernel;
  T* d = R + in.dst * kLanes;
  const T* g = in.guard >= 0 ? R + in.guard * kLanes : nullptr;
  for (int i = 0; i < n; ++i) {
    std::memcpy(plan.work, plan.proto, sizeof(lib::Arg) * nargs);  // a kernel may change its Args
    for (const BatchCallPlan::Slot& v : plan.varying) *v.place = double(R[v.reg * kLanes + i]);
    lib::Status status;
    d[i] = static_cast<T>(kernel(plan.work, status));
    if (status.error && s.err[i] == kBatchOk && s.mask[i] && (!g || g[i] != 0) && in.guard != kGuardNever)
      s.err[i] = pc, s.msg[i] = status.error;
    for (const BatchCallPlan::Slot& o : plan.outputs) R[o.reg * kLanes + i] = static_cast<T>(*o.place);
  }
}

template void run_scalar_op_lanes<float>(const Tape&, const Instr&, int, int, BatchLanes<float>&);
template void run_scalar_op_lanes<double>(const Tape&, const Instr&, int, int, BatchLanes<double>&);
template void run_call_lanes<float>(const Tape&, const Instr&, int, int, BatchLanes<float>&);
template void run_call_lanes<double>(const Tape&, const Instr&, int, int, BatchLanes<double>&);

template class BatchEvaluator<float>;
template class BatchEvaluator<double>;

}  // namespace hfx
