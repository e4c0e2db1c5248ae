#!/bin/bash
# hfx mesh: closed surfaces with the right Euler characteristic (sphere 2, torus 0), vertices
# on the surface, colours equal to hfx eval's at the vertices, read back independently
# (numpy over the PLY bytes, OBJ text); bounds found without --bbox; errors; atomic writes.
set -u
HFX=$1
SRC=$2
SHARED=$3
. "$(dirname "$0")/lib.bash"
. "$(dirname "$0")/mesh_checks.bash"

cat >"$T/ball.hf" <<'HF'
-- A ball of radius 0.8, coloured by position.
my_model(x[3], a[1], s[3])
{
  s[1] = 0.5 + 0.5*x[1]; s[2] = x[2]*x[2]; s[3] = 0.9 - 0.5*x[3];
  my_model = 0.64 - x[1]^2 - x[2]^2 - x[3]^2;
}
HF
cat >"$T/torus.hf" <<'HF'
my_model(x[3], a[1], s[3])
{
  s[1] = 0.2; s[2] = 0.5 + 0.4*x[3]; s[3] = 0.7;
  r = sqrt(x[1]^2 + x[2]^2) - 0.6;
  my_model = 0.25^2 - r^2 - x[3]^2;
}
HF
cat >"$T/plain.hf" <<'HF'
my_model(x[3], a[1]) { my_model = 0.64 - x[1]^2 - x[2]^2 - x[3]^2; }
HF
cat >"$T/growing.hf" <<'HF'
-- A ball whose radius is x[4].
my_model(x[4], a[1], s[3]) { s[1] = x[4]; s[2] = 0; s[3] = 1; my_model = x[4]^2 - x[1]^2 - x[2]^2 - x[3]^2; }
HF
cat >"$T/halfspace.hf" <<'HF'
my_model(x[3], a[1]) { my_model = -x[1]; }
HF
cat >"$T/nothing.hf" <<'HF'
my_model(x[3], a[1]) { my_model = -1 - x[1]^2; }
HF
cat >"$T/fails.hf" <<'HF'
-- Fails on the plane x = 0.
my_model(x[3], a[1], s[3]) { s[1] = 1 / x[1]; s[2] = 0.5; s[3] = 0.5; my_model = 0.5 - x[1]^2 - x[2]^2 - x[3]^2; }
HF

# summary_is MESH "V F KIND CHANNELS CLOSED EULER" WHAT: the first fields of mesh_lib's summary
# (vertices, faces may be '*'), and a positive enclosed volume (faces wound outwards).
summary_is() {
  $MESHPY summary "$1" >"$T/sum.txt" 2>&1 || { fail "$3: cannot read $1"; cat "$T/sum.txt"; return; }
  read -r v f kind ch closed euler vol <"$T/sum.txt"
  read -r wv wf wkind wch wclosed weuler <<<"$2"
  for pair in "$wv:$v" "$wf:$f" "$wkind:$kind" "$wch:$ch" "$wclosed:$closed" "$weuler:$euler"; do
    want=${pair%%:*} got=${pair#*:}
    [ "$want" = "*" ] || [ "$want" = "$got" ] || { fail "$3: summary '$(cat "$T/sum.txt")', expected '$2'"; return; }
  done
  /usr/bin/python3 -c "import sys; sys.exit(0 if float('$vol') > 0 else 'volume $vol')" || fail "$3: faces wound inwards"
}

# 1. A sphere: closed, Euler characteristic 2, vertices within 0.1 voxel of the sphere,
#    colours from the model (sRGB bytes).
run "$HFX" mesh "$T/ball.hf" -o "$T/ball.ply" --bbox -1,-1,-1,1,1,1 --res 40 --stats
expect 0 "mesh a sphere"
err_has "grid=41x41x41" "--stats grid"
summary_is "$T/ball.ply" "* * uchar 3 1 2" "sphere PLY"
check_colours "$T/ball.ply" "$T/ball.hf" srgb
/usr/bin/python3 - "$T/ball.ply" "$(dirname "$0")" <<'PY' || fail "sphere vertices on the surface"
import sys
import numpy as np
sys.path.insert(0, sys.argv[2])
import mesh_lib
p, c, f, kind = mesh_lib.load(sys.argv[1])
h = 2 / 40
err = np.abs(np.linalg.norm(p, axis=1) - 0.8).max()
vol = mesh_lib.signed_volume(p, f)
ball = 4 / 3 * np.pi * 0.8 ** 3
if not (err < 1e-3 * h and abs(vol - ball) < 0.01 * ball):
    sys.exit(f'max distance {err} (voxel {h}), volume {vol} vs {ball}')
PY

# 2. A torus: closed, Euler characteristic 0; OBJ with 'v x y z r g b'; float colours in linear.
run "$HFX" mesh "$T/torus.hf" -o "$T/torus.obj" --bbox -1,-1,-0.5,1,1,0.5 --voxel-size 0.04
expect 0 "mesh a torus as OBJ"
summary_is "$T/torus.obj" "* * obj 3 1 0" "torus OBJ"
check_colours "$T/torus.obj" "$T/torus.hf" srgb
run "$HFX" mesh "$T/torus.hf" -o "$T/torus.ply" --bbox -1,-1,-0.5,1,1,0.5 --voxel-size 0.04 --float-colors \
  --target-colorspace lin_rec709
expect 0 "mesh a torus with linear float colours"
summary_is "$T/torus.ply" "* * float 3 1 0" "torus PLY"
check_colours "$T/torus.ply" "$T/torus.hf" linear

# 3. No --bbox: the bounds are found (and reported); adaptivity gives fewer faces, still closed.
run "$HFX" mesh "$T/ball.hf" -o "$T/found.ply" --res 32
expect 0 "mesh without --bbox"
err_has "bounds: x -0.8" "bounds reported"
summary_is "$T/found.ply" "* * uchar 3 1 2" "found-bounds sphere"
run "$HFX" mesh "$T/ball.hf" -o "$T/adaptive.ply" --res 32 --adaptivity 0.8
expect 0 "mesh --adaptivity"
summary_is "$T/adaptive.ply" "* * uchar 3 1 2" "adaptive sphere"
fine=$(cut -d' ' -f2 <<<"$($MESHPY summary "$T/found.ply")")
coarse=$(cut -d' ' -f2 <<<"$($MESHPY summary "$T/adaptive.ply")")
[ "$coarse" -lt "$fine" ] || fail "--adaptivity 0.8 gave $coarse faces, not fewer than $fine"

# 4. No s[]: geometry only; an extra coordinate fixed with --at; a mesh painted afterwards.
run "$HFX" mesh "$T/plain.hf" -o "$T/plain.ply" --bbox -1,-1,-1,1,1,1 --res 24
expect 0 "mesh a model without s[]"
summary_is "$T/plain.ply" "* * none 0 1 2" "uncoloured sphere"
run "$HFX" mesh "$T/growing.hf" -o "$T/grown.ply" --bbox -1,-1,-1,1,1,1 --res 32 --at 4=0.5
expect 0 "mesh a 4-D model at x4 = 0.5"
/usr/bin/python3 - "$T/grown.ply" "$(dirname "$0")" <<'PY' || fail "--at 4=0.5: a ball of radius 0.5, red 0.5"
import sys
import numpy as np
sys.path.insert(0, sys.argv[2])
import mesh_lib
p, c, f, kind = mesh_lib.load(sys.argv[1])
r = np.linalg.norm(p, axis=1)
sys.exit(0 if abs(r.mean() - 0.5) < 0.01 and np.allclose(c[:, 0], 128 / 255) else f'{r.mean()} {c[:3]}')
PY
run "$HFX" paint "$T/plain.ply" "$T/torus.hf" -o "$T/painted.ply"
expect 0 "paint a mesh made by hfx mesh"
summary_is "$T/painted.ply" "* * uchar 3 1 2" "painted sphere"
check_colours "$T/painted.ply" "$T/torus.hf" srgb

# 5. A corpus model (the HyperFun sample: superellipsoid, torus and soft object) meshes closed.
if [ -f "$SHARED/corpus/models/doc_sample_superell_torus_soft.hf" ]; then
  run "$HFX" mesh "$SHARED/corpus/models/doc_sample_superell_torus_soft.hf" -o "$T/sample.ply" --res 48
  expect 0 "mesh the corpus sample"
  summary_is "$T/sample.ply" "* * none 0 1 *" "corpus sample"
else
  echo "skipped: no corpus in $SHARED"
fi

# 6. Runtime errors: in HyperFun an error stops the whole point, so grid points on the plane
#    x = 0 count as outside (a warning says so); no NaN reaches the file.
run "$HFX" mesh "$T/fails.hf" -o "$T/fails.ply" --bbox -1,-1,-1,1,1,1 --res 20 --float-colors
expect 0 "mesh with runtime errors"
err_has "grid points had runtime errors (counted as outside)" "grid error warning"
err_has "fails.hf:2:" "grid error place"
$MESHPY colours "$T/fails.ply" | grep -qi nan && fail "NaN in the colours"

# 7. Errors: clean failures with messages; the old file stays.
echo old >"$T/keep.ply"
run "$HFX" mesh "$T/halfspace.hf" -o "$T/keep.ply" --res 16
expect 1 "an unbounded model without --bbox"
err_has "--bbox" "unbounded message"
run "$HFX" mesh "$T/nothing.hf" -o "$T/keep.ply" --res 16
expect 1 "an empty model"
err_has "is empty" "empty model message"
run "$HFX" mesh "$T/ball.hf" -o "$T/keep.ply" --bbox 3,3,3,4,4,4 --res 16
expect 1 "a box without the surface"
err_has "no surface" "empty box message"
run "$HFX" mesh "$T/ball.hf" -o "$T/keep.ply" --res 16 --voxel-size 0.1
expect 2 "--res and --voxel-size"
run "$HFX" mesh "$T/ball.hf" -o "$T/keep.ply" --bbox 1,1,1,0,0,0
expect 2 "an inverted --bbox"
run "$HFX" mesh "$T/ball.hf" -o "$T/keep.ply" --bbox 0,0,0,1,1,NaN
expect 2 "a NaN in --bbox"
err_has "not a finite number" "NaN --bbox message"
run "$HFX" mesh "$T/ball.hf" -o "$T/keep.ply" --bbox -1,-1,-1,1,1,1 --voxel-size 1e-7
expect 2 "a grid too fine"
err_has "at most" "grid size message"
run "$HFX" mesh "$T/ball.hf" -o "$T/keep.vdb" --res 16
expect 2 "an unknown output format"
run "$HFX" mesh "$T/plain.hf" -o "$T/keep.ply" --res 16 --map s1,s2,s3=color
expect 2 "--map on a model without s[]"
err_has "declares no s[] attributes to map" "--map message"
one_line_error "--map without s[]"
run "$HFX" mesh "$T/ball.hf" -o "$T/keep.ply" --res 16 --adaptivity 2
expect 2 "--adaptivity out of range"
run "$HFX" mesh "$T/ball.hf" -o "$T/keep.ply" --res 16 --colorspace Nope
expect 2 "an unknown colour space"
[ "$(cat "$T/keep.ply")" = old ] || fail "a failed mesh changed the old output"
ls "$T" | grep -q '\.tmp\.' && fail "temporary files left behind"

finish
