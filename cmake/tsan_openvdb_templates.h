// Forced into every translation unit of the TSan build (CMakeLists.txt, HFX_SANITIZE=thread):
// OpenVDB's headers then declare no `extern template`s, so the tools hfx calls (fast sweeping,
// the level-set checks and measures, pruning, a tree's parallel clearing) are instantiated in
// hfx's own instrumented objects instead of being taken from Debian's uninstrumented
// libopenvdb.so. There TSan cannot see the completion of their parallel_fors, and it
// reported oneTBB's scheduler reading the caller's task_group_context and wait state, on the
// caller's stack, as racing with the caller's next use of that stack.
// oneTBB's C++20 constraints off: LevelSetSphere's parallel_reduce body does not meet them
// (OpenVDB 10 with oneTBB 2021.8), which only its explicit instantiation kept from being compiled
// here. They select no overload that valid code would not get.
#pragma once
#define __TBB_USE_CONSTRAINTS 0
#if __has_include(<openvdb/version.h>)
#include <openvdb/version.h>
#undef OPENVDB_USE_EXPLICIT_INSTANTIATION
#endif
