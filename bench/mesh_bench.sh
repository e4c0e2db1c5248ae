#!/bin/bash
# Mesh extraction time: `hfx mesh --stats` on a sphere and a corpus model at several
# resolutions, REPS runs each, medians of each phase. Not a test (timings never are).
#   bench/mesh_bench.sh [HFX] [SHARED] [REPS] [RES...]
#   bench/mesh_bench.sh build/hfx ../shared 3 64 128 256
set -eu
HFX=${1:-build/hfx}
SHARED=${2:-../shared}
REPS=${3:-3}
shift $(($# < 3 ? $# : 3))
RES=${*:-64 128 256}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '| model | --res | grid | vertices | faces | prepare ms | sample ms | volumeToMesh ms | project ms | paint ms | write ms | total ms |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|---|\n'
for model in "$SHARED/corpus/models/bench_s1_sphere.hf" "$SHARED/corpus/models/doc_sample_superell_torus_soft.hf" \
             "$(dirname "$0")/../examples/paper_fig8_textured_union.hf"; do
  for res in $RES; do
    for rep in $(seq "$REPS"); do
      /usr/bin/time -f 'total_ms=%e' "$HFX" mesh "$model" -o "$out/m.ply" --res "$res" --stats 2>"$out/err.$rep" >/dev/null
    done
    cat "$out"/err.* | /usr/bin/python3 -c "
import re, statistics, sys
rows = {}
for line in sys.stdin:
    for k, v in re.findall(r'(\w+)=([0-9.x]+)', line):
        rows.setdefault(k, []).append(v)
med = lambda k: statistics.median(float(v) for v in rows[k])
print(f\"| $(basename "$model" .hf) | $res | {rows['grid'][0]} | {rows['vertices'][0]} | {rows['faces'][0]} | \"
      f\"{med('prepare_ms'):.0f} | {med('sample_ms'):.0f} | {med('mesh_ms'):.0f} | \"
      f\"{med('project_ms'):.0f} | {med('paint_ms'):.0f} | {med('write_ms'):.0f} | {med('total_ms') * 1000:.0f} |\")"
    rm -f "$out"/err.*
  done
done
