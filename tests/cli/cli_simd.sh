#!/bin/bash
# HFX_SIMD: every instruction-set level gives the same image byte for byte; a level the CPU
# lacks or an unknown name falls back with a warning and still works.
set -u
HFX=$1
SRC=$2
SHARED=$3
. "$(dirname "$0")/lib.bash"

model="$SRC/examples/paper_fig8_textured_union.hf"
levels="sse2"
grep -qw avx2 /proc/cpuinfo && levels="$levels avx2"
grep -qw avx512f /proc/cpuinfo && grep -qw avx512bw /proc/cpuinfo && levels="$levels avx512"
for level in $levels; do
  HFX_SIMD=$level run "$HFX" slice "$model" --res 96 --attr --threads 1 -o "$T/$level.png"
  expect 0 "slice at $level"
  if grep -q 'warning: HFX_SIMD' "$T/err"; then
    fail "HFX_SIMD=$level: unexpected fallback"
    show
  fi
  [ -s "$T/$level.png" ] || fail "no image at $level"
  cmp -s "$T/sse2.png" "$T/$level.png" || fail "the image at $level differs from sse2"
done

HFX_SIMD=avx9000 run "$HFX" slice "$model" --res 32 --threads 1 -o "$T/bogus.png"
expect 0 "unknown HFX_SIMD"
err_has "HFX_SIMD=avx9000 is not one of sse2, avx2, avx512" "unknown HFX_SIMD"
echo "levels compared: $levels"
finish
