// The FRep and texturing library: one table of names, parameter kinds and kernels.
#pragma once
#include <cstdint>
#include <span>
#include <string_view>

#include "hfx/interval.h"

namespace hfx::lib {

// One argument as a kernel receives it, in the order of the HyperFun call.
struct Arg {
  double value = 0;          // 'r'
  double* data = nullptr;    // 'a' (read only) and 'w' (modified in place)
  int size = 0;              // element count of data
  const char* text = nullptr;  // 's'
};

// A kernel that cannot compute its value sets `error` (a static string) and returns 0.
struct Status {
  const char* error = nullptr;
};

using Kernel = double (*)(Arg* args, Status& status);

// One argument as an interval kernel receives it: 'r' an interval, 'a' an array of
// intervals, 'w' the same, overwritten with the ranges of the new values, 's' the text.
struct IntervalArg {
  Interval value;
  Interval* data = nullptr;
  int size = 0;
  const char* text = nullptr;
};

// The range of the kernel's value for all argument values inside the intervals (and the
// ranges of its 'w' outputs). Sets may_fail when some of them may raise an error (the
// kernel's own or the table's NaN guard); leaves it alone otherwise.
using IntervalKernel = Interval (*)(IntervalArg* args, bool& may_fail);

// One call over n lanes (points) at once, for the batch evaluator. The 'r' values and the
// elements of the 'a' arrays, in the order of the parameters, have n values each:
// in[k][lane]. The elements of the 'w' arrays, in order, have n values each in
// out[k][lane], holding the input values on entry (a kernel that leaves an array as it is
// leaves them). result[lane] gets the value; error[lane] a static message where the scalar
// kernel (with the table's NaN guard) would have set one, then result 0; nullptr elsewhere.
// A batched kernel gives exactly the values, outputs and errors of the scalar kernel
// (tests/lanes_kernels_test.cpp compares them over random points).
struct LaneCall {
  int n = 0;
  const char* params = nullptr;       // the function's parameter kinds (Function::params)
  const double* const* in = nullptr;
  const uint8_t* uniform = nullptr;   // per in[k]: 1 when every lane holds the same value
  double* const* out = nullptr;
  const int* sizes = nullptr;         // per parameter: the array's element count (0 for 'r', 's')
  const char* const* text = nullptr;  // per parameter: the 's' text (nullptr otherwise)
  double* scratch = nullptr;          // room for one lane's array elements (all arrays)
  double* result = nullptr;
  const char** error = nullptr;
};
using LanesKernel = void (*)(const LaneCall& call);

struct Function {
  const char* name;       // canonical spelling, e.g. "hfSphere" (matched case-insensitively)
  const char* params;     // one char per parameter: 'r' real, 'a' array, 'w' array it modifies, 's' string
  const char* signature;  // for messages: "hfSphere(x[3], center[3], R)"
  const char* summary;    // one line
  Kernel kernel;
  // The values its 's' parameters accept (matched case-insensitively; nullptr-terminated),
  // checked at compile time; nullptr: any text.
  const char* const* choices = nullptr;
  // The interval form (core/src/library/interval_*.cpp); nullptr: the evaluator assumes
  // any value and a possible error (docs/architecture.md lists those functions).
  IntervalKernel interval = nullptr;
  // The batched kernel (core/src/library/lanes_*.cpp); nullptr: the batch evaluator runs
  // `kernel` lane by lane.
  LanesKernel lanes = nullptr;
};

std::span<const Function> functions();

// Index into functions() of the function called `name` (any case), or -1.
int find(std::string_view name);

// Returned by primitives on bad input (as the original does).
inline constexpr double kSentinel = -1111111111111.0;
inline constexpr double kEps = 1e-6;

}  // namespace hfx::lib
