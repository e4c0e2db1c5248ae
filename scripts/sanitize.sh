#!/usr/bin/env bash
# The tests under sanitizers, each in a build folder of its own (GCC, -Og -g1):
#
#   scripts/sanitize.sh asan   # build-asan: ASan + UBSan (every finding fatal) over the core's
#                              # tests (core.*), the C API, colour and POV-Ray tests (host.*),
#                              # the OpenVDB bakes (vdb.*) and the mesh tests (mesh.*)
#   scripts/sanitize.sh tsan   # build-tsan: TSan over the threaded samplers' tests (threads.*)
#                              # and the OpenVDB bakes (vdb.*), linked with a oneTBB built
#                              # with TSan (scripts/tsan_tbb.sh)
#
# TSan needs the instrumented oneTBB: with Debian's libtbb it reports TBB's own task
# hand-offs as races (the synchronisation happens inside libtbb.so, which TSan does not
# see). For the same reason the TSan build compiles OpenVDB's tools itself
# (cmake/tsan_openvdb_templates.h) rather than taking Debian's libopenvdb.so's; scripts/tsan.supp
# suppresses the one harmless race that shows in OpenVDB's own code (the file says why).
# docs/robustness.md ("Sanitizers") says what runs where and how long it takes.
set -euo pipefail
cd "$(dirname "$0")/.."

kinds=("$@")
[ ${#kinds[@]} -gt 0 ] || kinds=(asan)

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
status=0
for kind in "${kinds[@]}"; do
  case "$kind" in
    asan) sanitize=address,undefined targets=(hfx_core_tests hfx_host_tests hfx_vdb_tests hfx_mesh_tests)
          tests='^(core|host|vdb|mesh)\.' ;;
    tsan) sanitize=thread targets=(hfx_thread_tests hfx_vdb_tests) tests='^(threads|vdb)\.' ;;
    *) echo "sanitize.sh: unknown kind '$kind' (asan or tsan)" >&2; exit 2 ;;
  esac
  dir=build-$kind
  start=$SECONDS
  extra=()
  if [ "$kind" = tsan ]; then
    scripts/tsan_tbb.sh "$dir/onetbb"
    # hfx finds oneTBB by its CMake config, OpenVDB's FindTBB module by TBB_ROOT; -U drops
    # what an earlier configure found (Debian's libtbb).
    tbb="$PWD/$dir/onetbb/install"
    extra=(-DTBB_DIR="$tbb/lib/cmake/TBB" -DTBB_ROOT="$tbb" -DTBB_INCLUDEDIR="$tbb/include"
           -DTBB_LIBRARYDIR="$tbb/lib" -U 'Tbb_*')
  fi
  # -Og -g1 (line tables): the reports keep their file:line stacks. -Og compiles in about
  # 0.55 of -O1's CPU time (an OpenVDB file, vdb_file.cpp: 74 s against 135 s) and runs the
  # tests at nearly -O1's speed; -O0 compiles in a third but runs the OpenVDB tests 3-5x slower.
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-Og -g1 -DNDEBUG" \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-Og -g1 -DNDEBUG" -DHFX_WERROR=ON -DHFX_BUILD_BENCH=OFF \
    -DHFX_SANITIZE="$sanitize" "${launcher[@]}" "${extra[@]}" >/dev/null
  cmake --build "$dir" -j2 --target "${targets[@]}"
  built=$((SECONDS - start))
  start=$SECONDS
  # ASan: leaks are not failures (the JIT's code arena and the library's caches live as long
  # as the process, by design).
  if ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
     TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp" \
     ctest --test-dir "$dir" -j2 --output-on-failure -R "$tests"; then
    echo "sanitize.sh $kind: passed (build ${built} s, tests $((SECONDS - start)) s)"
  else
    echo "sanitize.sh $kind: FAILED (build ${built} s, tests $((SECONDS - start)) s)"
    status=1
  fi
done
exit $status
