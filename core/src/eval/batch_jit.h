// Straight-line tapes compiled to AVX-512 machine code for the batch evaluator.
//
// The lane loops (batch_run.h) run one op over all the lanes of a batch, so every op loads
// its operands from the register file and stores its result: for a small tape that is most
// of the time. A compiled kernel runs the whole tape over one vector of lanes (16 floats or
// 8 doubles) at a time with the values in zmm registers (spilled to their place in the
// register file only when the 30 registers are not enough), then the next vector.
// The ops and their order are the lane loops' own IEEE ops, so results, NaNs, -0s and error
// codes are the same bit for bit (tests/jit_test.cpp compares them on random tapes).
//
// Compiled: straight-line tapes of the arithmetic, comparison, select, R-function and check
// ops (what small models and the samplers' pruned leaf tapes are made of), and in float sin,
// cos, exp, atan and pow with a constant exponent (vec_math.h's polynomials and products,
// instruction for instruction) and UnionHypot. A tape with any other op
// (other transcendental functions, native calls, array loads, loops) runs in the lane loops
// as before.
//
// Usage (batch.cpp):
//   jit::Cache<float> cache;                          // one per BatchEvaluator (one thread)
//   const jit::Kernel* k = cache.find(tape, n);      // compiled once asked for enough points
//   lanes.jit = k ? k->fn : nullptr;                  // batch_run.h's run() then calls it
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "hfx/tape.h"

namespace hfx::jit {

// The machine code of one tape: fn(regs, err, n, in) runs a batch of n lanes over the
// register file (constants broadcast in theirs; x and s too unless direct_inputs) and
// writes F and s[] to theirs; err[i] (kBatchOk on entry) gets the pc of the
// first check that failed in lane i < n. Returns bit 0 (1) if any lane failed, bit 2 (4)
// if F or an s[] is not finite (NaN or infinite) in some lane < n; 2 if a sin/cos argument is beyond the vector
// math's range (2^20) or a pow base is not positive and finite in some lane < n: the batch
// is then run by the lane loops.
// direct_inputs: the kernel reads x[i] and s[i] from in[0, x_dim + s_dim) (the batch's
// coordinate and attribute arrays, n values each) instead of their registers, which then
// need not be filled (but must be, for the lane loops, when it returns 2); true when the
// tape never writes an input register nor returns one as F or s[], and reads no register
// before writing it.
struct Kernel {
  using Fn = int (*)(void* regs, int32_t* err, int n, const void* const* in);
  Fn fn = nullptr;           // in the process's code arena (batch_jit.cpp), never freed
  size_t code_bytes = 0;
  bool direct_inputs = false;
};

// The ops whose compiled form checks a domain and records the pc where it fails: the ops
// it compiles (kOpJit, kOpJitFloat) that may raise an error. Their checks are
// Generator::emit_check's, their messages check_message()'s (batch.cpp).
constexpr bool checked_op(Op op) {
  const unsigned f = op_info(op).flags;
  return (f & kOpErr) != 0 && (f & (kOpJit | kOpJitFloat)) != 0;
}

// Whether this build and CPU compile tapes (x86-64 with AVX-512 F/DQ/BW/VL and xbyak).
bool supported();

// The tape compiled for T (float or double), or nullptr where it has an op the compiler does
// not handle, or its register file is too large to address.
template <class T>
std::unique_ptr<Kernel> compile(const Tape& tape);

// The kernels of the tapes one evaluator runs (its tape and the tapes pruned from it),
// found by content: the samplers prune a new Tape object per tile, and neighbouring tiles
// often get the same code. A tape is compiled once it has been asked for kCompileAfter
// points in all (compiling costs about as much as interpreting a few thousand points), so
// one-off evaluations and the many short-lived tapes of a large model's tiles stay
// interpreted. Compiled kernels are also kept process-wide (they read constants from the
// register file, so they depend on the code and the few constants they bake in): the
// evaluators of other threads and of later samplings of the same model take them from there.
template <class T>
class Cache {
 public:
  static constexpr size_t kCompileAfter = 4096;
  static constexpr size_t kMaxEntries = 4096;  // kernels kept process-wide (then emptied)

  // The kernel for `tape`, about to be run on n points; nullptr: interpret it.
  const Kernel* find(const Tape& tape, size_t n);

  // What a kernel depends on: the code, the registers it reads and writes, and the
  // constants it bakes in (pow's exponents: the code for x^3 is three products).
  struct Key {
    std::vector<Instr> code;
    std::vector<int32_t> x_regs, s_in_regs, s_out_regs;
    int32_t f_reg = -1;
    int num_regs = 0;
    std::vector<double> baked;
  };

 private:
  static constexpr size_t kCountSlots = 4096;
  std::vector<uint32_t> counts_;  // points asked for, per hash slot, of tapes not compiled
  struct Compiled {
    std::shared_ptr<const Kernel> kernel;  // nullptr: the tape has ops the JIT lacks
    std::unique_ptr<Key> key;              // the compiled tape (a hash collision runs interpreted)
  };
  std::unordered_map<uint64_t, Compiled> compiled_;
};

extern template class Cache<float>;
extern template class Cache<double>;

}  // namespace hfx::jit
