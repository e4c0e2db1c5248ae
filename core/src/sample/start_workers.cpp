// hfx/start_workers.h: an empty task per worker in the process's default arena makes the
// scheduler create them now.
#include "hfx/start_workers.h"

#include <tbb/task_arena.h>

#include <algorithm>

namespace hfx {

void start_workers(int threads) {
  const int available = tbb::this_task_arena::max_concurrency();
  const int workers = std::min(threads > 0 ? threads : available, available) - 1;
  for (int k = 0; k < workers; ++k) tbb::this_task_arena::enqueue([] {});
}

}  // namespace hfx
