// Builds a tape one instruction at a time, folding constants and sharing common
// subexpressions as it goes. Registers are virtual; finalize() (dce.cpp) renumbers them.
#pragma once
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "hfx/tape.h"

namespace hfx {

class Emitter {
 public:
  Emitter();

  // A register holding `v` (shared by every use of the same value).
  int constant(double v);
  bool is_const(int reg, double* value = nullptr) const;
  bool is_bool(int reg) const;  // known to hold 0 or 1
  int true_reg() const { return true_; }
  int false_reg() const { return false_; }

  // A register that the caller loads (x, initial s) or assigns with mov() (loop state).
  int fresh();

  // op(a[, b[, c]]) under `guard` (kOpErr ops raise only where guard is non-zero; -1: always).
  // Folds constant operands and reuses an identical earlier instruction.
  int op(Op op, int a, int b = -1, int c = -1, int guard = -1, int loc = -1);

  // dst = src, for loop-carried registers (never folded or shared).
  void mov(int dst, int src);

  // Raise strings[message] where `cond` is 0 and the guard holds.
  // `owner` >= 0: the check of a library call's expansion whose output is that register;
  // dead-code elimination keeps it only while the owner is live (as a native Call's errors
  // go with the call). -1: the check always stays.
  void assert_true(int cond, const std::string& message, int guard, int loc, int owner = -1);

  // A library call: fn, operand list (layout in compiler.cpp), result register, and the
  // registers the call defines besides its result (outputs of 'w' arrays).
  int call(int fn, const std::vector<int32_t>& operands, const std::vector<int>& outputs, int guard, int loc,
           bool shareable);
  // dst = element round(index) of `elements` (1-based), error if out of range.
  int load(int index, const std::vector<int32_t>& elements, int guard, int loc);

  // Control flow for loops that could not be unrolled.
  int label() const { return static_cast<int>(tape_.code.size()); }
  int jump_if_not(int cond);       // returns the instruction to patch
  void jump(int target);
  void patch(int instr, int target);
  void loop_check(int loc);  // one trip of a loop (Tape::loop_limit)

  int add_loc(SourceLoc loc);
  int add_string(const std::string& s);

  // Common-subexpression scopes: instructions emitted inside a loop body may not have run
  // after it, so their entries are dropped when the scope closes.
  void push_scope();
  void pop_scope();

  Tape& tape() { return tape_; }
  const std::vector<uint8_t>& const_flags() const { return is_const_; }
  const std::vector<double>& const_values() const { return value_; }

 private:
  struct Key {
    uint64_t a, b;
    bool operator==(const Key& o) const { return a == o.a && b == o.b; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const { return k.a * 0x9E3779B97F4A7C15ull ^ (k.b + (k.a >> 7)); }
  };
  int emit(Instr in);
  int identity(Op o, int a, int b, int c, bool ka, bool kb, bool kc, double va, double vb, double vc);
  // The checks (op, operand) whose conjunction `cond` is, or false where splitting it would
  // change its meaning; `first` becomes the lowest instruction read.
  bool split_checks(int cond, std::vector<std::pair<Op, int>>& parts, int& first) const;
  void emit_check(Op op, int operand, int msg, int guard, int loc, int owner);
  int lookup(const Key& k) const;
  void remember(const Key& k, int reg);

  Tape tape_;  // code, extra, locs, strings; registers are virtual until finalize()
  std::vector<uint8_t> is_const_;
  std::vector<uint8_t> is_bool_;
  std::vector<double> value_;
  std::vector<int> def_;  // register -> the last instruction that wrote it, -1: none
  std::unordered_map<uint64_t, int> const_regs_;
  std::vector<std::unordered_map<Key, int, KeyHash>> scopes_;
  std::unordered_map<std::string, int> string_ids_;
  int true_ = -1, false_ = -1;
};

// Dead code elimination and register renumbering (constants first, then x, s, the rest);
// sets tape.num_regs and tape.constants. Instructions that can raise an error are kept.
void finalize_tape(Emitter& emitter, bool dce);

}  // namespace hfx
