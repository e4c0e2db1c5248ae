#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, build-fuzz/) and runs each of them.
#
#   scripts/fuzz.sh                       # every target for 20 s from its seeds (seed 1)
#   scripts/fuzz.sh --report-only         # CI: the same, a finding reported but not fatal
#   scripts/fuzz.sh --time 3600 eval      # a long run of one target (an hour)
#   scripts/fuzz.sh --time 0 --jobs 2 eval   # until stopped (Ctrl-C), two processes
#
# Targets: parse eval vm capi pov mesh (fuzz/fuzz_NAME.cpp). Seeds are read in place from
# examples/, ../shared/corpus/models and fuzz/seeds/; what the fuzzer adds goes to
# build-fuzz/fuzz/corpus/NAME (kept between runs), crashes to build-fuzz/fuzz/artifacts/NAME.
# A crash is reproduced with `build-fuzz/fuzz/fuzz_NAME FILE` and then becomes a test of
# tests/fuzz_regressions_test.cpp (docs/robustness.md). Exit status: 0 when no target found
# anything (always 0 with --report-only: how far 20 s explore depends on the machine's
# speed, so a new finding is news to triage, not a verdict on the change; the seeds and every
# past finding are asserted by the test suite).
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
shared=$(cd "$src/.." && pwd)/shared

time_per_target=20
jobs=1
report_only=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time) time_per_target=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --report-only) report_only=1; shift ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(parse eval vm capi pov mesh)

if ! clang++ -fsanitize=fuzzer -x c++ -o /dev/null - <<<'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' 2>/dev/null; then
  echo "fuzz.sh: clang++ cannot build libFuzzer targets (apt-get install clang)" >&2
  exit 1
fi
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1 (libFuzzer's advice; a quarter less compile time than -O2), line tables for the stacks.
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHFX_FUZZ=ON -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" "${launcher[@]}" >/dev/null
build_targets=(hfx_fuzz_dict)
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
cmake --build build-fuzz -j2 --target "${build_targets[@]}"

out=build-fuzz/fuzz
models=("$src/examples")
[ -d "$shared/corpus/models" ] && models+=("$shared/corpus/models")
found=0
for t in "${targets[@]}"; do
  # Seeds (read in place, never written), dictionary and the largest input tried.
  case "$t" in
    parse|eval|capi|pov) seeds=("${models[@]}"); dict=$out/hf.dict; max_len=4096 ;;
    vm) seeds=("$src/fuzz/seeds/vm"); dict=$src/fuzz/vm.dict; max_len=4096 ;;
    mesh) seeds=("$src/fuzz/seeds/mesh"); dict=$src/fuzz/mesh.dict; max_len=2048 ;;
    *) echo "fuzz.sh: unknown target '$t' (parse eval vm capi pov mesh)" >&2; exit 2 ;;
  esac
  mkdir -p "$out/corpus/$t" "$out/artifacts/$t"
  args=(-max_len=$max_len -timeout=20 -rss_limit_mb=2560 -dict="$dict" -print_final_stats=1
        -artifact_prefix="$out/artifacts/$t/")
  [ "$time_per_target" != 0 ] && args+=(-max_total_time="$time_per_target")
  if [ "$jobs" -gt 1 ]; then args+=(-fork="$jobs"); else args+=(-seed=1); fi
  echo "== fuzz_$t: ${time_per_target}s (0: until stopped)"
  start=$SECONDS
  # ASan: no leak checking (the process-wide JIT arena and the library caches are never
  # freed by design); UBSan findings are fatal (-fno-sanitize-recover).
  if ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1 "$out/fuzz_$t" "${args[@]}" "$out/corpus/$t" "${seeds[@]}" \
    >"$out/fuzz_$t.log" 2>&1; then
    echo "   ok in $((SECONDS - start)) s: $(grep -E '^stat::number_of_executed_units' "$out/fuzz_$t.log" | awk '{print $2}') inputs," \
      "$(ls "$out/corpus/$t" | wc -l) in its corpus"
  else
    found=1
    echo "   FOUND a problem (log: $out/fuzz_$t.log):"
    grep -E 'hfx fuzz check failed|ERROR: |runtime error|SUMMARY|Test unit written' "$out/fuzz_$t.log" | head -8 | sed 's/^/   /'
  fi
done
if [ "$found" != 0 ] && [ "$report_only" = 1 ]; then
  echo "fuzz.sh: NEW FINDINGS above (inputs in $out/artifacts/): reproduce with build-fuzz/fuzz/fuzz_NAME FILE," \
    "fix, and add the input to fuzz/regressions/NAME/ (not fatal with --report-only)"
  exit 0
fi
exit $found
