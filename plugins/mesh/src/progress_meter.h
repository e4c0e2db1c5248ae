// Internal to plugins/mesh: a stage's progress from many threads, as hfx::Progress wants it
// (one call at a time, never decreasing, not more often than every 1/1000 of the stage).
#pragma once
#include <atomic>
#include <mutex>

#include "hfx/progress.h"

namespace hfx::mesh::detail {

class ProgressMeter {
 public:
  // `total` units of work make the stage's fraction 1.
  ProgressMeter(const Progress& progress, const char* stage, double total)
      : progress_(progress), stage_(stage), total_(total > 0 ? total : 1) {}

  // Any thread: `units` more are done. Throws hfx::Cancelled when the flag is set.
  void add(double units) {
    progress_.check();
    if (!progress_.report) return;
    double done;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ += units;
      done = done_;
    }
    set(done / total_);
  }
  // Any thread: the fraction done (reports only increases).
  void set(double fraction) {
    if (!progress_.report) return;
    if (fraction > 1) fraction = 1;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!(fraction > last_)) return;
    if (fraction < 1 && fraction - last_ < 1e-3 && last_ >= 0) return;
    last_ = fraction;
    progress_(fraction, stage_);
  }
  void start() { set(0); }
  void finish() { set(1); }

 private:
  const Progress& progress_;
  const char* stage_;
  double total_;
  double done_ = 0;
  double last_ = -1;
  std::mutex mutex_;
};

}  // namespace hfx::mesh::detail
