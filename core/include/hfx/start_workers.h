// Starts the task scheduler and its worker threads when a command begins, so that its
// parallel work does not wait for them. A fresh process otherwise creates them when that
// work begins: loading tbbmalloc, looking for libirml and creating the threads (≈ 0.5 ms on
// the caller's thread), after which an idle vCPU may take milliseconds to run the new thread
// (docs/PERFORMANCE.md, "Thread scaling"). Reading and compiling the model hides that wait:
// `hfx slice prospero.vm --threads 2` samples in 6.5 ms instead of 8.7–9.7.
//
//   hfx::start_workers(threads);  // first thing; threads as --threads (0: every core)
//   auto tape = compile(...);
//   sample_slice(tape, request);  // finds its worker threads running
//
// threads == 1 starts nothing. The workers run one empty task and then wait as usual.
#pragma once

namespace hfx {

void start_workers(int threads);

}  // namespace hfx
