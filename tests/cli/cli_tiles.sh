#!/bin/bash
# hfx vdb --tile i/N and hfx vdb-merge: the tiles of a textured bake, of a geometry-only bake
# and of a frame sequence merge into files equal to the one-piece bakes (compare_vdb.py over
# pyopenvdb: metadata, grids, every active value); tile names; the refusals (another bake, a
# missing tile, a duplicate, mixed counts, not a tile); a refused merge writes nothing.
set -u
HFX=$1
SRC=$2
SHARED=$3
. "$(dirname "$0")/lib.bash"
PY=/usr/bin/python3
CMP="$(dirname "$0")/compare_vdb.py"

same() {  # same A B WHAT
  "$PY" "$CMP" "$1" "$2" >"$T/cmp" 2>&1 || { fail "$3: $(cat "$T/cmp")"; }
}

# The textured model (Fig. 8): colour and an opacity grid; 2, 3 and 8 tiles.
FIG8="$SRC/examples/paper_fig8_textured_union.hf"
OPTS=(--bbox -7,-11,-6,10,11,7 --res 80 --map s1,s2,s3=color --map s4=opacity --threads 2 --quiet)
run "$HFX" vdb "$FIG8" -o "$T/fig8.vdb" "${OPTS[@]}"
expect 0 "one-piece fig8"
for n in 2 3 8; do
  for i in $(seq 1 $n); do
    run "$HFX" vdb "$FIG8" -o "$T/fig8_t.vdb" "${OPTS[@]}" --tile "$i/$n"
    expect 0 "fig8 tile $i/$n"
  done
  [ -f "$T/fig8_t.tile1of$n.vdb" ] || fail "no $T/fig8_t.tile1of$n.vdb"
  run "$HFX" vdb-merge "$T"/fig8_t.tile*of$n.vdb -o "$T/fig8_m$n.vdb" --stats
  expect 0 "merge of $n fig8 tiles"
  err_has "tiles=$n" "merge --stats"
  same "$T/fig8.vdb" "$T/fig8_m$n.vdb" "fig8, $n tiles"
done
[ -f "$T/fig8_t.tile03of8.vdb" ] && fail "tile names pad to the digits of N (8: one digit)"

# Geometry only, on 128-voxel internal nodes.
BLOCK="$SRC/examples/drilled_block.hf"
run "$HFX" vdb "$BLOCK" -o "$T/block.vdb" --res 270 --threads 2 --quiet
expect 0 "one-piece block"
for i in 1 2 3; do
  run "$HFX" vdb "$BLOCK" -o "$T/block_t.vdb" --res 270 --threads 2 --quiet --tile "$i/3"
  expect 0 "block tile $i/3"
done
run "$HFX" vdb-merge "$T/block_t.tile3of3.vdb" "$T/block_t.tile1of3.vdb" "$T/block_t.tile2of3.vdb" -o "$T/block_m.vdb"
expect 0 "merge of block tiles in any order"
same "$T/block.vdb" "$T/block_m.vdb" "block, 3 tiles"
"$PY" -c "
import pyopenvdb as vdb, sys
m = vdb.readAllGridMetadata('$T/block_t.tile2of3.vdb')
f = vdb.readAll('$T/block_t.tile2of3.vdb')[1]
assert f['hfx_tile'] == '2/3' and f['hfx_tile_alignment'] == '128', f
assert 'hfx_tile' not in vdb.readAll('$T/block_m.vdb')[1]
" || fail "tile metadata"

# A frame sequence: frames x tiles, merged per frame.
MORPH="$SRC/examples/sphere_to_torus.hf"
MOPTS=(--bbox -1.2,-1.2,-1.2,1.2,1.2,1.2 --res 48 --frames 1:3 --threads 2 --quiet)
run "$HFX" vdb "$MORPH" -o "$T/morph.vdb" "${MOPTS[@]}"
expect 0 "one-piece sequence"
for i in 1 2; do
  run "$HFX" vdb "$MORPH" -o "$T/morph_t.vdb" "${MOPTS[@]}" --tile "$i/2"
  expect 0 "sequence tile $i/2"
done
for f in 0001 0002 0003; do
  run "$HFX" vdb-merge "$T/morph_t.$f.tile1of2.vdb" "$T/morph_t.$f.tile2of2.vdb" -o "$T/morph_m.$f.vdb"
  expect 0 "merge of frame $f"
  same "$T/morph.$f.vdb" "$T/morph_m.$f.vdb" "frame $f"
done

# Refusals: exit 1, the file named, nothing written.
run "$HFX" vdb-merge "$T/morph_t.0001.tile1of2.vdb" "$T/morph_t.0002.tile2of2.vdb" -o "$T/bad.vdb"
expect 1 "tiles of two frames"
err_has "'$T/morph_t.0002.tile2of2.vdb' is a tile of another bake than '$T/morph_t.0001.tile1of2.vdb'" "another bake"
run "$HFX" vdb-merge "$T/fig8_t.tile1of8.vdb" "$T/fig8_t.tile2of8.vdb" "$T/fig8_t.tile5of8.vdb" -o "$T/bad.vdb"
expect 1 "missing tiles"
err_has "tiles 3, 4, 6, 7, 8 of 8 are missing" "missing tiles listed"
run "$HFX" vdb-merge "$T/block_t.tile1of3.vdb" "$T/block_t.tile1of3.vdb" "$T/block_t.tile2of3.vdb" -o "$T/bad.vdb"
expect 1 "duplicate"
err_has "are both tile 1/3" "duplicate named"
run "$HFX" vdb-merge "$T/fig8_t.tile1of2.vdb" "$T/fig8_t.tile2of3.vdb" -o "$T/bad.vdb"
expect 1 "mixed counts"
err_has "is tile 2/3 but" "mixed counts"
run "$HFX" vdb-merge "$T/block_t.tile1of3.vdb" "$T/block.vdb" -o "$T/bad.vdb"
expect 1 "not a tile"
err_has "'$T/block.vdb' is not a tile" "not a tile"
[ -e "$T/bad.vdb" ] && fail "a refused merge wrote its output"
ls "$T" | grep -q '\.tmp' && fail "temporary files left"

# Usage errors.
run "$HFX" vdb "$BLOCK" -o "$T/x.vdb" --res 40 --tile 0/2
expect 2 "--tile 0/2"
err_has "--tile: '0/2' must be i/N" "--tile message"
run "$HFX" vdb "$BLOCK" -o "$T/x.vdb" --res 40 --tile 2/2 --eikonal
expect 2 "--tile with --eikonal"
err_has "cannot be tiled" "eikonal message"
run "$HFX" vdb "$BLOCK" -o "$T/x.vdb" --res 16 --tile 1/500
expect 2 "too many tiles"
err_has "too small for 500 tiles" "too many tiles message"
run "$HFX" vdb-merge -o "$T/x.vdb"
expect 2 "vdb-merge without parts"
run "$HFX" vdb-merge --help
expect 0 "vdb-merge --help"
out_has "usage: hfx vdb-merge" "vdb-merge help"

finish
