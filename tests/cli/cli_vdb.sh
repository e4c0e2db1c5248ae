#!/bin/bash
# hfx vdb: files read back with pyopenvdb, colours against hfx eval, frame sequences, atomic
# writes, errors.
set -u
HFX=$1
SRC=$2
SHARED=$3
. "$(dirname "$0")/lib.bash"
PY=/usr/bin/python3
CHECK="$SRC/tests/cli/check_vdb.py"
if ! $PY -c 'import pyopenvdb' 2>/dev/null; then
  echo "SKIP: /usr/bin/python3 cannot import pyopenvdb (apt-get install python3-openvdb)"
  exit 77
fi

cat >"$T/ball.hf" <<'HF'
-- A ball with a colour that varies across it, and s[4] for a float grid.
my_model(x[3], a[1], s[4])
{
  s[1] = 0.5 + 0.4 * x[1]; s[2] = 0.25; s[3] = 0.5 + 0.4 * x[3]; s[4] = 1;
  my_model = a[1] + 1 - (x[1]^2 + x[2]^2 + x[3]^2);
}
HF
BOX="--bbox -1,-1,-1,1,1,1"

# A whole bake: grids, classes, metadata; colours equal hfx eval's (no conversion).
run "$HFX" vdb "$T/ball.hf" -o "$T/ball.vdb" $BOX --res 40 --map s1,s2,s3=color --map s4=opacity \
  --target-colorspace sRGB --stats
expect 0 "bake a ball"
err_has "wrote $T/ball.vdb" "bake a ball"
err_has "surface_voxels=" "--stats"
run $PY "$CHECK" "$T/ball.vdb" --grids surface,density,color,opacity --meta hfx_object=my_model \
  --meta "hfx_model=$T/ball.hf" --meta hfx_a=0 --meta hfx_colorspace=sRGB --points 40 --eval "$HFX" "$T/ball.hf"
expect 0 "pyopenvdb check of the ball"

# The default grids with a colour: surface, density, color; --grids picks; Cd for Houdini.
run "$HFX" vdb "$T/ball.hf" -o "$T/cd.vdb" $BOX --voxel-size 0.05 --color-name Cd --grids surface,Cd --half
expect 0 "--color-name Cd --grids surface,Cd --half"
run $PY "$CHECK" "$T/cd.vdb" --grids surface,Cd --meta hfx_colorspace=lin_rec709
expect 0 "Cd file"

# Without --bbox the bounds are found by interval culling (and said); unbounded: --bbox asked for.
run "$HFX" vdb "$T/ball.hf" -o "$T/found.vdb" --res 24 --grids surface
expect 0 "bounds found"
err_has "bounds:" "bounds found"
run $PY "$CHECK" "$T/found.vdb" --grids surface
expect 0 "bounds found: file"
echo 'my_model(x[3], a[1]) { my_model = x[1]; }' >"$T/half.hf"
run "$HFX" vdb "$T/half.hf" -o "$T/half.vdb" --res 24
expect 1 "an unbounded object"
err_has "--bbox" "an unbounded object"
[ -e "$T/half.vdb" ] && fail "an unbounded object wrote a file"

# --eikonal: distances by fast sweeping, same grids.
run "$HFX" vdb "$T/ball.hf" -o "$T/eik.vdb" $BOX --res 30 --eikonal --grids surface
expect 0 "--eikonal"
run $PY "$CHECK" "$T/eik.vdb" --grids surface
expect 0 "--eikonal file"

# --a is used and recorded.
run "$HFX" vdb "$T/ball.hf" -o "$T/a.vdb" --bbox -1.5,-1.5,-1.5,1.5,1.5,1.5 --res 30 --a 1 --grids surface
expect 0 "--a 1"
run $PY "$CHECK" "$T/a.vdb" --grids surface --meta hfx_a=1
expect 0 "--a metadata"

# Atomic writes: a failing bake keeps the old file and leaves no temporary behind.
echo "old contents" >"$T/keep.vdb"
run "$HFX" vdb "$T/ball.hf" -o "$T/keep.vdb" --bbox 5,5,5,6,6,6 --res 8
expect 1 "a box that misses the object"
expect_fail "a box that misses the object"
err_has "no point inside the box" "a box that misses the object"
[ "$(cat "$T/keep.vdb")" = "old contents" ] || fail "the old file was changed by a failed bake"
ls -A "$T" | grep -q '\.tmp\.' && fail "a temporary file was left behind"

# Frame sequences: x[4] is time; out.vdb -> out.0001.vdb ...; # runs in the name.
cat >"$T/grow.hf" <<'HF'
-- A ball of radius 0.5 + x[4]/2 whose colour shows x[5].
my_model(x[5], a[1], s[3])
{
  r = 0.5 + x[4] / 2;
  s[1] = x[5]; s[2] = 0; s[3] = 0;
  my_model = r*r - (x[1]^2 + x[2]^2 + x[3]^2);
}
HF
run "$HFX" vdb "$T/grow.hf" -o "$T/seq/grow.vdb" $BOX --res 24 --frames 1:3 --time 0:1
expect_fail "a missing folder"
err_has "does not exist" "a missing folder"
mkdir -p "$T/seq"
run "$HFX" vdb "$T/grow.hf" -o "$T/seq/grow.vdb" $BOX --res 24 --frames 1:3 --time 0:1 --at 5=0.25 \
  --target-colorspace sRGB
expect 0 "three frames"
n=$(ls "$T/seq" | grep -c '^grow\.[0-9]\{4\}\.vdb$')
[ "$n" = 3 ] || fail "expected 3 frame files, got $n: $(ls "$T/seq")"
for f in 1:0 2:0.5 3:1; do
  frame=${f%%:*} time=${f#*:}
  run $PY "$CHECK" "$T/seq/grow.000$frame.vdb" --meta "hfx_time=$time" --meta "hfx_frame=$frame" \
    --meta "hfx_x=$time,0.25" --points 10 --eval "$HFX" "$T/grow.hf" --at "4=$time,5=0.25"
  expect 0 "frame $frame"
done
# The level set grows with time: frame 3 has more active voxels than frame 1.
run $PY -c "
import pyopenvdb as v, sys
a = v.read('$T/seq/grow.0001.vdb', 'surface').activeVoxelCount()
b = v.read('$T/seq/grow.0003.vdb', 'surface').activeVoxelCount()
sys.exit(0 if b > 1.5 * a else 'frame 3 has %d voxels, frame 1 %d' % (b, a))"
expect 0 "the ball grows over the frames"
run "$HFX" vdb "$T/grow.hf" -o "$T/seq/g_##.vdb" $BOX --res 12 --frames 8:10 --grids surface
expect 0 "frames with ## in the name"
for f in 08 09 10; do [ -f "$T/seq/g_$f.vdb" ] || fail "no g_$f.vdb"; done

# A paper example with colours (sRGB -> lin_rec709), read back.
run "$HFX" vdb "$SRC/examples/paper_fig8_textured_union.hf" -o "$T/fig8.vdb" --bbox -7,-11,-6,10,11,7 --res 64
expect 0 "paper_fig8"
run $PY "$CHECK" "$T/fig8.vdb" --grids surface,density,color --meta hfx_colorspace=lin_rec709
expect 0 "paper_fig8 read back"

# Usage errors: one clear line each.
bad() {  # bad WHAT EXPECTED-TEXT ARGS...
  local what=$1 text=$2
  shift 2
  run "$HFX" vdb "$@"
  expect 2 "$what"
  one_line_error "$what"
  err_has "$text" "$what"
}
bad "no output" "no output file" "$T/ball.hf" $BOX --res 8
bad "no spacing" "--voxel-size H" "$T/ball.hf" -o "$T/x.vdb" $BOX
bad "both spacings" "not both" "$T/ball.hf" -o "$T/x.vdb" $BOX --res 8 --voxel-size 0.1
bad "bad bbox" "six numbers" "$T/ball.hf" -o "$T/x.vdb" --bbox 1,2,3 --res 8
bad "empty bbox" "x0 < x1" "$T/ball.hf" -o "$T/x.vdb" --bbox 1,0,0,0,1,1 --res 8
bad "nan in bbox" "not a finite number" "$T/ball.hf" -o "$T/x.vdb" --bbox 0,0,0,nan,1,1 --res 8
bad "inf in bbox" "not a finite number" "$T/ball.hf" -o "$T/x.vdb" --bbox 0,0,0,1,1e999,1 --res 8
bad "tiny voxels" "at most" "$T/ball.hf" -o "$T/x.vdb" $BOX --voxel-size 1e-6
bad "frames on a 3-D model" "no time coordinate" "$T/ball.hf" -o "$T/x.vdb" $BOX --res 8 --frames 1:2
bad "time without frames" "add --frames" "$T/grow.hf" -o "$T/x.vdb" $BOX --res 8 --time 0:1
bad "--at on a grid axis" "spans the grid" "$T/grow.hf" -o "$T/x.vdb" $BOX --res 8 --at 2=1
bad "--at x4 with frames" "--time" "$T/grow.hf" -o "$T/x.vdb" $BOX --res 8 --frames 1:2 --at 4=1
bad "a missing attribute" "s9 does not exist" "$T/ball.hf" -o "$T/x.vdb" $BOX --res 8 --map s9=heat
bad "two attributes" "map one" "$T/ball.hf" -o "$T/x.vdb" $BOX --res 8 --map s1,s2=uv
bad "an unknown grid" "no grid 'smoke'" "$T/ball.hf" -o "$T/x.vdb" $BOX --res 8 --grids surface,smoke
bad "an unknown colour space" "no_such_space" "$T/ball.hf" -o "$T/x.vdb" $BOX --res 8 --target-colorspace no_such_space
bad "a bad frame range" "F0:F1" "$T/grow.hf" -o "$T/x.vdb" $BOX --res 8 --frames 3:1
[ -e "$T/x.vdb" ] && fail "a usage error wrote a file"

finish
