// Interval evaluation over a box of space, and tape pruning: the shorter tape that gives
// the same values everywhere inside the box (libfive / fidget style).
#pragma once
#include <memory>
#include <vector>

#include "hfx/tape.h"

namespace hfx {

// A closed range of doubles. Where a value may also be NaN, the evaluator says so beside
// the range (IntervalEvaluator::may_be_nan): the range bounds the values that are not NaN.
struct Interval {
  double lo = 0, hi = 0;
  bool contains(double v) const { return v >= lo && v <= hi; }
};

// Not thread-safe: one per thread.
class IntervalEvaluator {
 public:
  explicit IntervalEvaluator(std::shared_ptr<const Tape> tape);

  // Evaluates another tape from now on (e.g. one pruned from this one), reusing memory.
  void retarget(std::shared_ptr<const Tape> tape);

  // The range of F over the box x[0..x_dim) (s starts in s_in, nullptr: 0).
  // *may_fail: some point of the box may raise a runtime error, F may be NaN or infinite
  // or an attribute NaN there (which the point evaluators report as errors; an infinite
  // attribute is found at the points, as attributes decide no cull), or the tape has a loop,
  // which intervals do not follow: then F is unbounded.
  Interval eval(const Interval* x, const Interval* s_in, bool* may_fail);
  // Ranges of the attributes after eval().
  Interval attribute(int i) const;
  // After eval(): the range of register `reg` over the box, and whether it may be NaN at a
  // point of the box that reaches it without an error (the range bounds the other values).
  Interval range(int reg) const;
  bool may_be_nan(int reg) const;

  // After eval(): a tape valid inside that box (same registers, fewer instructions):
  // min/max/select branches that cannot win there are dropped, error checks that cannot
  // fire there are disarmed, and what no longer contributes is removed.
  std::shared_ptr<const Tape> prune() const;

  const std::shared_ptr<const Tape>& tape() const { return tape_; }

  // Four boxes in one pass over the tape (the quarters of a tile: one instruction
  // dispatch for four ranges). Only for tapes that four_wide() accepts: straight-line,
  // single assignment and made of ops that raise no errors (add, sub, mul, square, neg,
  // sqrt_raw, min, max, mov, abs); F[k] and may_fail[k] (nullptr: not wanted) are exactly
  // what eval() gives for box k (these ops raise no errors, but inf - inf or sqrt_raw of a
  // negative value make F NaN).
  static bool four_wide(const Tape& tape);
  void eval4(const Interval* const x[4], const Interval* s_in, Interval F[4], bool may_fail[4]);
  // After eval4(): prune() for box k.
  std::shared_ptr<const Tape> prune4(int k) const;

 private:
  struct alignas(64) Ranges4 {
    double lo[4], hi[4];
  };
  std::shared_ptr<const Tape> prune_single_assignment(const uint8_t* choice, size_t stride) const;

  std::shared_ptr<const Tape> tape_;
  std::vector<Interval> regs_;
  // Per register: 1 where it may be NaN somewhere in the box (regs_ bounds the other values).
  std::vector<uint8_t> nan_;
  // Per instruction after eval(): 1 = operand a decides, 2 = b decides, 3 = c decides
  // (min/max/select), and whether its error check can fire.
  std::vector<uint8_t> choice_;
  std::vector<uint8_t> can_fail_;
  mutable std::vector<int32_t> alias_;  // prune() scratch, identity between calls
  mutable std::vector<uint8_t> live_;   // prune() scratch, all 0 between calls
  mutable std::vector<int32_t> order_;  // prune() scratch
  mutable std::vector<int32_t> renamed_;  // prune() scratch
  std::vector<Ranges4> regs4_;      // eval4() registers, constants filled per family
  struct Nan4 {
    uint8_t box[4];
  };
  std::vector<Nan4> nan4_;          // eval4(): nan_ per box (only after a pass that needs them)
  bool constants4_finite_ = true;   // no constant of regs4_'s family is infinite or NaN
  uint64_t regs4_family_ = 0;
  bool regs4_ready_ = false;
  std::vector<uint8_t> choice4_;    // eval4(): choice of box k for instruction pc at [4 pc + k]
  long decided4_[4] = {};
  bool evaluated4_ = false;
  long decided_ = 0;  // after eval(): choices made and checks disarmed (0: prune() has nothing to do)
  bool evaluated_ = false;
  bool unbounded_ = false;
};

}  // namespace hfx
