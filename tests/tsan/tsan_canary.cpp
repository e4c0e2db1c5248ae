// The TSan build's own check that its verdict means something (ctest threads.tsan_*):
//   tsan_canary race     a tbb::parallel_for body increments a plain int: TSan must report
//                        a data race (it sees the task bodies).
//   tsan_canary handoff  each task writes its own slot, the caller reads them all after
//                        parallel_for returns, as the samplers' statistics do: TSan must stay
//                        silent (it sees oneTBB's completion hand-off; with an
//                        uninstrumented libtbb it reports this as a race).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <cstring>
#include <vector>

int main(int argc, char** argv) {
  const bool race = argc > 1 && std::strcmp(argv[1], "race") == 0;
  int shared = 0;
  std::vector<long> slots(64, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, 64, 1), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      if (race) ++shared;
      for (int k = 0; k < 10000; ++k) slots[i] += k % 7;
    }
  });
  long total = shared;
  for (long s : slots) total += s;
  std::printf("%ld\n", total);
  return 0;
}
