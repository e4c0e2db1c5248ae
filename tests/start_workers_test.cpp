// hfx::start_workers: the scheduler's worker threads exist before any parallel work.
// ctest runs each test in a process of its own, where the scheduler has not started yet
// (the libraries linked in may have threads of their own: counts are relative).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "hfx/start_workers.h"

namespace {

int threads_in_process() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/task")) ++n;
  return n;
}

// Waits (up to 10 s: a loaded machine schedules new threads late) for `n` threads.
bool reaches(int n) {
  for (int i = 0; i < 1000; ++i) {
    if (threads_in_process() >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace

TEST(StartWorkers, StartsTheOtherThreadsBeforeAnyWork) {
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: there is no worker to start";
  const int before = threads_in_process();
  hfx::start_workers(2);
  EXPECT_TRUE(reaches(before + 1)) << "no worker thread was started";
}

TEST(StartWorkers, OneThreadStartsNothing) {
  const int before = threads_in_process();
  hfx::start_workers(1);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(threads_in_process(), before);
}
