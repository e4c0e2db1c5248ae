// The SDL writer's value type for the op kernels (core/src/ir/op_kernels.h): its arithmetic,
// comparisons, select() and math calls build a POV-Ray expression instead of a number, so
// that kernels::value<O>(a, b, c) instantiated with it is op O written in SDL. What POV-Ray's
// function language does differently from C++ is said here once: no ?: (select() becomes
// POV-Ray's select on a negative test), truth values are the 0/1 of its comparisons, and no
// NaN or infinity may appear (sqrt, ln, log, tan, asin, acos, / and pow go through the
// guarded helpers of sdl_helpers, which give 0 where hfx's kernels report a domain error).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "hfx/opcodes.h"

namespace hfx::pov::sdl {

struct Expr;
using ExprPtr = std::shared_ptr<const Expr>;

class Value {
 public:
  explicit Value(double number);
  explicit Value(ExprPtr e) : e_(std::move(e)) {}
  // $index, standing for SdlGraph node `node` (nonneg: known >= 0; constant: its value, or null).
  static Value operand(int index, int node, bool nonneg, const double* constant);
  // A helper function's parameter, by name.
  static Value param(const std::string& name);

  const ExprPtr& expr() const { return e_; }
  bool nonneg() const;
  // The expression as a node template (binary operations parenthesised, so that it can stand
  // for an operand anywhere) or as a helper's body (bare).
  std::string node_text() const;
  std::string body_text() const;
  // How often $index occurs in node_text().
  int uses(int index) const;
  bool is_operand() const;
  int operand_node() const;
  bool is_number() const;
  double number() const;

 private:
  ExprPtr e_;
};

// Op O's kernel over these operands (kernels::value<O> through the op table; the operators and
// math calls it finds are sdl_value.cpp's).
Value kernel(Op op, const Value& a, const Value& b, const Value& c);

// The helper an op is written as a call of, its body the op's kernel over parameters a, b
// (sdl_helpers declares it): ops whose kernel reads an operand twice (POV-Ray functions have
// no local variables) and mod (shorter text than its expansion). nullptr for the others.
const char* kernel_helper(Op op);
// The body of kernel_helper(op): the kernel over parameters a (and b).
std::string kernel_helper_body(Op op);

}  // namespace hfx::pov::sdl
