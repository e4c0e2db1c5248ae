#!/bin/bash
# Tiling cost: a bake in one piece against the same bake in N tiles (hfx vdb --tile i/N, run
# one after another as a farm would run them side by side) and their merge (hfx vdb-merge):
# the sum of the tiles' bake times over the one piece (the halo's and the per-tile overheads),
# and the merge time. total_ms of --stats (the bake inside the process, parsing excluded) and
# the merge's total_ms; medians of REPS runs. Not a test (timings never are).
#   bench/tile_bench.sh [HFX] [REPS] [MODEL] [VDB OPTIONS...]
#   bench/tile_bench.sh build/hfx 3 examples/paper_fig8_textured_union.hf --bbox -7,-11,-6,10,11,7 --res 512
set -eu
HFX=${1:-build/hfx}
REPS=${2:-3}
MODEL=${3:-$(dirname "$0")/../examples/paper_fig8_textured_union.hf}
shift $(($# < 3 ? $# : 3))
if [ $# -gt 0 ]; then OPTS=("$@"); else OPTS=(--bbox -7,-11,-6,10,11,7 --res 512); fi
TILES=${TILES:-1 2 4 8 16}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
median() { /usr/bin/python3 -c "import statistics,sys; print('%.0f' % statistics.median(float(x) for x in sys.argv[1:]))" "$@"; }
ms_of() { sed -n 's/.*total_ms=\([0-9.]*\).*/\1/p' "$1" | tail -1; }

one=()
for rep in $(seq "$REPS"); do
  "$HFX" vdb "$MODEL" -o "$out/one.vdb" "${OPTS[@]}" --stats --quiet 2>"$out/err"
  one+=("$(ms_of "$out/err")")
done
ONE=$(median "${one[@]}")
voxels=$(sed -n 's/.*surface_voxels=\([0-9]*\).*/\1/p' "$out/err" | tail -1)
echo "model: $(basename "$MODEL") ${OPTS[*]}; one piece: $ONE ms, $voxels surface voxels"
printf '| tiles | alignment | sum of tile bakes ms | over one piece | slowest tile ms | merge ms | tiles + merge over one piece |\n'
printf '|---|---|---|---|---|---|---|\n'
for n in $TILES; do
  sums=() slowest=() merges=()
  for rep in $(seq "$REPS"); do
    rm -f "$out"/t.tile*
    sum=0 slow=0
    for i in $(seq "$n"); do
      "$HFX" vdb "$MODEL" -o "$out/t.vdb" "${OPTS[@]}" --stats --quiet --tile "$i/$n" 2>"$out/err"
      ms=$(ms_of "$out/err")
      sum=$(/usr/bin/python3 -c "print($sum + $ms)")
      slow=$(/usr/bin/python3 -c "print(max($slow, $ms))")
    done
    "$HFX" vdb-merge "$out"/t.tile*.vdb -o "$out/m.vdb" --stats --quiet 2>"$out/merr"
    sums+=("$sum") slowest+=("$slow") merges+=("$(ms_of "$out/merr")")
  done
  align=$(/usr/bin/python3 -c "import pyopenvdb as v; print(v.readAll('$(ls "$out"/t.tile*.vdb | head -1)')[1]['hfx_tile_alignment'])")
  S=$(median "${sums[@]}") W=$(median "${slowest[@]}") M=$(median "${merges[@]}")
  /usr/bin/python3 -c "print('| $n | $align | $S | %.2f× | $W | $M | %.2f× |' % ($S / $ONE, ($S + $M) / $ONE))"
done
