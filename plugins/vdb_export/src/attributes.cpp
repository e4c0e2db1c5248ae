// Attribute evaluation at the points of a narrow band: prune for the group's cube, then one
// double-precision batch.
#include "attributes.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace hfx::vdb {

namespace {
double value_or_zero(const std::vector<double>& v, int i) { return i < int(v.size()) ? v[i] : 0.0; }
}  // namespace

AttributePoints::AttributePoints(std::shared_ptr<const Tape> tape, const BoxRequest& box, std::vector<int> wanted)
    : tape_(std::move(tape)), box_(box), wanted_(std::move(wanted)), interval_(tape_), batch_(tape_) {
  x_.resize(tape_->x_dim);
  s_.resize(tape_->s_dim);
  if (!box_.s_in.empty()) s_in_.resize(tape_->s_dim);
}

std::shared_ptr<const Tape> AttributePoints::pruned_for(const std::shared_ptr<const Tape>& t, const double lo[3],
                                                         const double hi[3]) {
  const Tape& root = *tape_;
  ibox_.resize(root.x_dim);
  for (int c = 0; c < root.x_dim; ++c) ibox_[c] = {value_or_zero(box_.at, c), value_or_zero(box_.at, c)};
  for (int a = 0; a < 3; ++a)
    if (box_.axis[a] < root.x_dim) ibox_[box_.axis[a]] = {lo[a], hi[a]};
  is_in_.resize(root.s_dim);
  for (int m = 0; m < root.s_dim; ++m) is_in_[m] = {value_or_zero(box_.s_in, m), value_or_zero(box_.s_in, m)};
  interval_.retarget(t);
  bool may_fail = false;
  interval_.eval(ibox_.data(), is_in_.data(), &may_fail);
  return interval_.prune();
}

void AttributePoints::narrow(const double lo[3], const double hi[3]) { parent_ = pruned_for(tape_, lo, hi); }

long AttributePoints::eval(size_t n, const double* xyz, const double lo[3], const double hi[3], float* values,
                           uint8_t* error) {
  const Tape& root = *tape_;
  const size_t k = wanted_.size();
  if (n == 0) return 0;
  // The tape pruned for this group's cube.
  std::shared_ptr<const Tape> pruned = pruned_for(parent_ ? parent_ : tape_, lo, hi);

  xp_.clear();
  for (int c = 0; c < root.x_dim; ++c) {
    x_[c].assign(n, value_or_zero(box_.at, c));
    xp_.push_back(x_[c].data());
  }
  for (int a = 0; a < 3; ++a) {
    if (box_.axis[a] >= root.x_dim) continue;
    double* dst = x_[box_.axis[a]].data();
    for (size_t p = 0; p < n; ++p) dst[p] = xyz[3 * p + a];
  }
  sip_.clear();
  for (size_t m = 0; m < s_in_.size(); ++m) {
    s_in_[m].assign(n, value_or_zero(box_.s_in, int(m)));
    sip_.push_back(s_in_[m].data());
  }
  sp_.clear();
  for (auto& s : s_) {
    s.resize(n);
    sp_.push_back(s.data());
  }
  f_.resize(n);
  err_.resize(n);
  batch_.eval_pruned(*pruned, n, xp_.data(), sip_.empty() ? nullptr : sip_.data(), f_.data(),
                     sp_.empty() ? nullptr : sp_.data(), err_.data());
  long errors = 0;
  for (size_t p = 0; p < n; ++p) {
    bool bad = err_[p] != kBatchOk;
    for (size_t m = 0; m < k && !bad; ++m) bad = !std::isfinite(s_[wanted_[m]][p]);
    error[p] = bad;
    errors += bad;
    for (size_t m = 0; m < k; ++m) values[p * k + m] = bad ? 0.0f : static_cast<float>(std::clamp(s_[wanted_[m]][p], -double(FLT_MAX), double(FLT_MAX)));
  }
  return errors;
}

}  // namespace hfx::vdb
