// The frames of x[4..] an include must hold for: the box search and the max_gradient
// measurement run over each coordinate not fixed by --at at the ends and the middle of its
// range (the model's '-- bounds:' range, else the clock's 0..1).
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

namespace hfx::pov {

inline std::vector<std::vector<double>> extra_coordinate_frames(
    const std::vector<double>& at, const std::vector<char>& fixed,
    const std::vector<std::pair<double, double>>& extra_range, int x_dim) {
  std::vector<std::vector<double>> frames = {at};
  for (int i = 3; i < x_dim; ++i) {
    if (i < static_cast<int>(fixed.size()) && fixed[i]) continue;  // the user's --at value
    const std::pair<double, double> range =
        i - 3 < static_cast<int>(extra_range.size()) ? extra_range[i - 3] : std::pair<double, double>{0.0, 1.0};
    std::vector<std::vector<double>> next;
    for (const auto& f : frames)
      for (int k = 0; k < 3; ++k) {
        next.push_back(f);
        next.back()[i] = range.first + (range.second - range.first) * k / 2.0;
      }
    frames = std::move(next);
  }
  return frames;
}

}  // namespace hfx::pov
