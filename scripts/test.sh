#!/usr/bin/env bash
# The full test suite: installs dependencies, builds with warnings as errors, runs ctest;
# then the unit tests under ASan + UBSan, the threaded samplers under TSan and a bounded run
# of every fuzz target, each in a build folder of its own (docs/robustness.md, "Fuzzing and
# sanitizers").
set -euo pipefail
cd "$(dirname "$0")/.."

stage() {
  local start=$SECONDS
  "$@"
  echo "test.sh: '$*' took $((SECONDS - start)) s"
}
stage scripts/setup.sh
stage scripts/build.sh --werror
stage ctest --test-dir build --output-on-failure -j2
stage scripts/sanitize.sh asan
stage scripts/sanitize.sh tsan
stage scripts/fuzz.sh --time 20 --report-only
