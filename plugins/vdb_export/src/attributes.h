// Attribute evaluation at arbitrary points of a bake (the voxels of a narrow band, or the
// surface points they are extended from), in double precision, with the tape pruned for
// each group of nearby points. No OpenVDB here: the grids code hands over plain arrays.
//
//   AttributePoints ap(tape, box, {0, 1, 2});      // s[1..3]
//   ap.eval(n, xyz, lo, hi, values, errors);      // values[p*3 + m] = s[m+1] at point p
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "hfx/batch.h"
#include "hfx/interval.h"
#include "hfx/sampler.h"
#include "hfx/tape.h"

namespace hfx::vdb {

// Not thread-safe: one per thread (they may share the tape).
class AttributePoints {
 public:
  // `box` gives the fixed coordinates (at), the initial s[] (s_in) and which coordinates the
  // three components of a point are (axis); `wanted` lists 0-based attribute indices.
  AttributePoints(std::shared_ptr<const Tape> tape, const BoxRequest& box, std::vector<int> wanted);

  // n points xyz[3p..3p+2], all inside the axis-aligned cube [lo, hi] (used to prune the
  // tape). values[p*wanted.size() + m] gets attribute wanted[m] at point p; a point whose
  // evaluation raised a runtime error (or gave a non-finite value) gets zeros and
  // error[p] = 1. Returns the number of such points.
  long eval(size_t n, const double* xyz, const double lo[3], const double hi[3], float* values, uint8_t* error);

  // The following eval() calls have their points in the cube [lo, hi] too: their tapes are
  // pruned from the tape pruned for it (a group of leaves pays for the whole tape's interval
  // pass once; pruning keeps every point's value, so the results are the same).
  void narrow(const double lo[3], const double hi[3]);

  const std::vector<int>& wanted() const { return wanted_; }

 private:
  std::shared_ptr<const Tape> pruned_for(const std::shared_ptr<const Tape>& t, const double lo[3], const double hi[3]);

  std::shared_ptr<const Tape> tape_;
  std::shared_ptr<const Tape> parent_;  // narrow()'s tape (the whole tape before)
  BoxRequest box_;
  std::vector<int> wanted_;
  IntervalEvaluator interval_;
  BatchEvaluator<double> batch_;
  std::vector<std::vector<double>> x_, s_in_, s_;
  std::vector<double> f_;
  std::vector<const double*> xp_, sip_;
  std::vector<double*> sp_;
  std::vector<int32_t> err_;
  std::vector<Interval> ibox_, is_in_;
};

}  // namespace hfx::vdb
