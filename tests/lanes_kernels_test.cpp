// The batched kernels (lib::Function::lanes) against the scalar kernels they batch: for every
// library function that has one, random calls over many lanes (ordinary values, integers,
// zeros, huge values, infinities and NaN; arrays of several sizes) must give bit for bit the
// scalar kernel's value, 'w' outputs and error message at every lane.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "hfx/library.h"

namespace {

using hfx::lib::Arg;
using hfx::lib::Function;
using hfx::lib::LaneCall;
using hfx::lib::Status;

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

double random_value(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 19);
  std::uniform_real_distribution<double> u(-8, 8);
  switch (kind(rng)) {
    case 0: return 0.0;
    case 1: return std::round(u(rng));  // lattice points, exact cell boundaries
    case 2: return std::round(u(rng)) * 0.5;
    case 3: return 1e300 * u(rng);
    case 4: return kind(rng) < 10 ? INFINITY : -INFINITY;
    case 5: return NAN;
    case 6: return u(rng) * 1e-9;
    default: return u(rng);
  }
}

// One batch of `lanes` random calls of f with array sizes `sizes`; compares lane by lane.
void check_batch(const Function& f, const std::vector<int>& sizes, std::mt19937_64& rng, int lanes) {
  const int np = static_cast<int>(std::strlen(f.params));
  // Texts: each accepted choice in turn (or a fixed one).
  std::vector<const char*> text(np, nullptr);
  for (int a = 0; a < np; ++a)
    if (f.params[a] == 's') {
      if (f.choices) {
        int count = 0;
        while (f.choices[count]) ++count;
        text[a] = f.choices[std::uniform_int_distribution<int>(0, count - 1)(rng)];
      } else {
        text[a] = "RGB";
      }
    }
  // Lane values: in[k][lane] for 'r' and 'a' elements, out[k][lane] for 'w' elements.
  std::vector<std::vector<double>> in, out;
  int total = 0;
  for (int a = 0; a < np; ++a) {
    const char k = f.params[a];
    if (k == 'r') in.emplace_back(lanes);
    if (k == 'a') for (int e = 0; e < sizes[a]; ++e) in.emplace_back(lanes);
    if (k == 'w') for (int e = 0; e < sizes[a]; ++e) out.emplace_back(lanes);
    if (k == 'a' || k == 'w') total += sizes[a];
  }
  // Real-life calls repeat values across lanes (constant arrays): half the operands are,
  // and half of those say so (LaneCall::uniform), as the evaluator does for constants.
  std::vector<uint8_t> uniform;
  for (auto* group : {&in, &out})
    for (auto& v : *group) {
      const bool constant = std::uniform_int_distribution<int>(0, 1)(rng);
      const double c = random_value(rng);
      for (double& x : v) x = constant ? c : random_value(rng);
      if (group == &in) uniform.push_back(constant && std::uniform_int_distribution<int>(0, 1)(rng));
    }
  const std::vector<std::vector<double>> out_before = out;

  std::vector<const double*> in_p;
  std::vector<double*> out_p;
  for (auto& v : in) in_p.push_back(v.data());
  for (auto& v : out) out_p.push_back(v.data());
  std::vector<double> scratch(total + 1), result(lanes, -7.0);
  std::vector<const char*> error(lanes, "not written");
  LaneCall call;
  call.n = lanes;
  call.params = f.params;
  call.in = in_p.data();
  call.uniform = uniform.data();
  call.out = out_p.data();
  call.sizes = sizes.data();
  call.text = text.data();
  call.scratch = scratch.data();
  call.result = result.data();
  call.error = error.data();
  f.lanes(call);

  for (int i = 0; i < lanes; ++i) {
    std::vector<Arg> args(np);
    std::vector<std::vector<double>> arrays(np);
    int ki = 0, ko = 0;
    std::string where = std::string(f.name) + " lane " + std::to_string(i) + " (";
    for (int a = 0; a < np; ++a) {
      const char k = f.params[a];
      if (k == 'r') {
        args[a].value = in[ki++][i];
        where += std::to_string(args[a].value) + " ";
      } else if (k == 's') {
        args[a].text = text[a];
      } else {
        arrays[a].resize(sizes[a] + 1);  // an empty array is not a null pointer (as in the evaluator)
        for (int e = 0; e < sizes[a]; ++e) arrays[a][e] = k == 'w' ? out_before[ko++][i] : in[ki++][i];
        args[a].data = arrays[a].data();
        args[a].size = sizes[a];
        where += "[" + std::to_string(sizes[a]) + "] ";
      }
    }
    where += ")";
    Status status;
    const double v = f.kernel(args.data(), status);
    ASSERT_TRUE(same(v, result[i])) << where << ": scalar " << v << ", batched " << result[i];
    ASSERT_EQ(std::string(status.error ? status.error : "-"), std::string(error[i] ? error[i] : "-")) << where;
    ko = 0;
    for (int a = 0; a < np; ++a) {
      if (f.params[a] != 'w') continue;
      for (int e = 0; e < sizes[a]; ++e, ++ko) {
        ASSERT_TRUE(same(arrays[a][e], out[ko][i]))
            << where << ": output " << a << "[" << e << "] scalar " << arrays[a][e] << ", batched " << out[ko][i];
      }
    }
  }
}

TEST(LanesKernels, EqualScalarKernelsOverRandomCalls) {
  std::mt19937_64 rng(20261214);
  int functions = 0;
  for (const Function& f : hfx::lib::functions()) {
    if (!f.lanes) continue;
    ++functions;
    const int np = static_cast<int>(std::strlen(f.params));
    for (int trial = 0; trial < 60; ++trial) {
      // Mostly the sizes the functions expect (points of 3, colours of 3 or 4, tables of a
      // few rows), sometimes too short or odd ones.
      static const int kSizes[] = {3, 3, 3, 4, 9, 12, 2, 1, 0, 5};
      std::vector<int> sizes(np, 0);
      for (int a = 0; a < np; ++a)
        if (f.params[a] == 'a' || f.params[a] == 'w')
          sizes[a] = kSizes[std::uniform_int_distribution<int>(0, trial < 30 ? 3 : 9)(rng)];
      check_batch(f, sizes, rng, trial % 7 == 0 ? 1 : 37);
      if (HasFatalFailure()) return;
    }
  }
  // Every hfA_* texturing function is batched.
  EXPECT_GE(functions, 33);
}

}  // namespace
