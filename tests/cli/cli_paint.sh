#!/bin/bash
# hfx paint: a mesh's vertex colours equal hfx eval's attributes at its vertices (after the
# colour conversion), read back independently (numpy over the PLY bytes, OBJ text); maps,
# runtime errors, transforms, extra coordinates, atomic writes and the error messages.
set -u
HFX=$1
SRC=$2
SHARED=$3
. "$(dirname "$0")/lib.bash"
. "$(dirname "$0")/mesh_checks.bash"

cat >"$T/ball.hf" <<'HF'
-- Colours that vary over space, leaving 0..1 in places; s[4] is an opacity.
my_model(x[3], a[1], s[4])
{
  s[1] = 0.5 + 0.5*x[1]; s[2] = x[2]*x[2]; s[3] = 1.2 - x[3]; s[4] = 0.25 + 0.5*x[2];
  my_model = 1 - x[1]^2 - x[2]^2 - x[3]^2;
}
HF
cat >"$T/time.hf" <<'HF'
my_model(x[4], a[1], s[3]) { s[1] = x[4]; s[2] = 0.5; s[3] = x[1]; my_model = 1 - x[1]^2 - x[2]^2 - x[3]^2; }
HF
cat >"$T/fails.hf" <<'HF'
-- s[1] fails where x[1] = 0.
my_model(x[3], a[1], s[3]) { s[1] = 1 / x[1]; s[2] = 0.5; s[3] = 0.5; my_model = 1 - x[1]^2; }
HF
cat >"$T/plain.hf" <<'HF'
my_model(x[3], a[1]) { my_model = 1 - x[1]^2 - x[2]^2 - x[3]^2; }
HF
cat >"$T/two.hf" <<'HF'
my_model(x[3], a[1], s[2]) { s[1] = 0.3; s[2] = 0.6; my_model = 1 - x[1]^2; }
HF
cat >"$T/flat.hf" <<'HF'
my_model(x[2], a[1], s[3]) { s[1] = 1; my_model = 1 - x[1]^2 - x[2]^2; }
HF
# A cube of six quads with an irregular vertex order, as an OBJ without colours.
cat >"$T/cube.obj" <<'OBJ'
# a cube
v -0.5 -0.5 -0.5
v 0.5 -0.5 -0.5
v -0.5 0.5 -0.5
v 0.5 0.5 -0.5
v -0.5 -0.5 0.5
v 0.5 -0.5 0.5
v -0.5 0.5 0.5
v 0.3 0.7 0.5
f 1 3 4 2
f 5 6 8 7
f 1 2 6 5
f 3 7 8 4
f 1 5 7 3
f 2 4 8 6
OBJ

# 1. OBJ in, binary PLY (uchar) out: 8 vertices, 6 quads, colours from the model in sRGB.
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/p.ply" --stats
expect 0 "paint to PLY"
err_has "vertices=8 faces=6 errors=0" "paint --stats"
run $MESHPY summary "$T/p.ply"
out_has "8 6 uchar 3 1 2" "PLY summary (vertices faces kind channels closed euler)"
check_colours "$T/p.ply" "$T/ball.hf" srgb

# 2. Float colours in linear Rec.709 (the colour module's sRGB -> linear), values beyond 1 kept.
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/lin.ply" --float-colors --target-colorspace lin_rec709
expect 0 "paint --float-colors"
run $MESHPY summary "$T/lin.ply"
out_has "8 6 float 3" "float PLY"
check_colours "$T/lin.ply" "$T/ball.hf" linear
/usr/bin/python3 -c "
import sys; sys.path.insert(0, '$(dirname "$0")'); import mesh_lib
p, c, f, k = mesh_lib.load('$T/lin.ply')
sys.exit(0 if c.max() > 1 else 'float colours were clamped')" || fail "float colours keep values above 1"

# 3. OBJ out with 'v x y z r g b'; the model's own '-- colorspace:' line is honoured.
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/p.obj"
expect 0 "paint to OBJ"
check_colours "$T/p.obj" "$T/ball.hf" srgb
{ echo "-- colorspace: lin_rec709"; cat "$T/ball.hf"; } >"$T/ball_linear.hf"
run "$HFX" paint "$T/cube.obj" "$T/ball_linear.hf" -o "$T/declared.obj"
expect 0 "paint a model that declares its colour space"
/usr/bin/python3 - "$T/p.obj" "$T/declared.obj" <<'PY' || fail "a linear model's colours are encoded to sRGB"
import sys
import numpy as np
a = np.array([[float(x) for x in l.split()[4:7]] for l in open(sys.argv[1]) if l.startswith('v ')])
b = np.array([[float(x) for x in l.split()[4:7]] for l in open(sys.argv[2]) if l.startswith('v ')])
# Linear values encoded to sRGB are larger where 0 < v < 1.
m = (a > 0.01) & (a < 0.99)
sys.exit(0 if m.any() and (b[m] > a[m] + 1e-3).all() else f'{a[m]} vs {b[m]}')
PY

# 4. Maps: grey from s3; RGBA with s4 as opacity.
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/grey.ply" --map s3=color --float-colors
expect 0 "paint --map s3=color"
check_colours "$T/grey.ply" "$T/ball.hf" grey3
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/rgba.ply" --map s1,s2,s3=color --map s4=opacity
expect 0 "paint with opacity"
run $MESHPY summary "$T/rgba.ply"
out_has "8 6 uchar 4" "RGBA PLY"
check_colours "$T/rgba.ply" "$T/ball.hf" srgb

# 5. A painted PLY painted again (PLY in, colours replaced), and through --transform:
#    mesh points scaled by 2 and shifted by (0.1, 0, 0) before the model sees them.
run "$HFX" paint "$T/rgba.ply" "$T/time.hf" -o "$T/again.ply" --at 4=0.75
expect 0 "paint a PLY with colours"
run $MESHPY summary "$T/again.ply"
out_has "8 6 uchar 3" "repainted PLY drops the alpha"
check_colours "$T/again.ply" "$T/time.hf" srgb 0.75
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/moved.obj" --transform 2,0,0,0.1,0,2,0,0,0,0,2,0
expect 0 "paint --transform"
/usr/bin/python3 - "$T/moved.obj" <<'PY' || fail "--transform: colours at M p + t"
import sys
import numpy as np
v = np.array([[float(x) for x in l.split()[1:7]] for l in open(sys.argv[1]) if l.startswith('v ')])
x = 2 * v[:, 0] + 0.1
s1 = np.clip(0.5 + 0.5 * x, 0, 1)  # OBJ colours are clamped
sys.exit(0 if np.abs(v[:, 3] - s1).max() < 1e-6 else f'{v[:, 3]} vs {s1}')
PY

# 6. Runtime errors: magenta vertices, a warning with the place, no NaN anywhere.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3\n' >"$T/quad.obj"
run "$HFX" paint "$T/quad.obj" "$T/fails.hf" -o "$T/fails.ply" --float-colors
expect 0 "paint with runtime errors"
err_has "2 of 4 vertices had runtime errors (painted magenta)" "error warning"
err_has "fails.hf:2:" "error place"
run $MESHPY colours "$T/fails.ply"
if [ "$(sed -n 1p "$T/out")" != "1.0 0.0 1.0" ] || [ "$(sed -n 3p "$T/out")" != "1.0 0.0 1.0" ] ||
   [ "$(sed -n 2p "$T/out")" != "1.0 0.5 0.5" ] || grep -qi nan "$T/out"; then
  fail "error vertices are magenta, the others evaluated"
  show
fi

# 7. Blender (a real host) imports both files with the colours hfx wrote, decoding them as
#    sRGB: what it shows is the sRGB EOTF of the file's values.
if command -v blender >/dev/null 2>&1; then
  for f in p.ply p.obj; do
    if ! timeout 120 blender -b --factory-startup --python "$(dirname "$0")/blender_mesh_colours.py" -- \
        "$T/$f" "$T/blender_$f.txt" >"$T/blender.log" 2>&1; then
      fail "Blender could not import $f"
      tail -5 "$T/blender.log"
      continue
    fi
    /usr/bin/python3 - "$T/$f" "$T/blender_$f.txt" "$(dirname "$0")" <<'PY' || fail "Blender's colours of $f"
import sys
import numpy as np
sys.path.insert(0, sys.argv[3])
import mesh_lib
p, c, f, kind = mesh_lib.load(sys.argv[1])
b = np.loadtxt(sys.argv[2], ndmin=2)
if len(b) < 4:
    sys.exit(f'Blender has {len(b)} vertices')
for row in b:
    i = np.argmin(np.linalg.norm(p - row[:3], axis=1))
    want = mesh_lib.srgb_to_linear(c[i, :3])
    if np.linalg.norm(p[i] - row[:3]) > 1e-5 or np.abs(row[3:6] - want).max() > 2e-3:
        sys.exit(f'vertex {row[:3]}: Blender {row[3:6]}, file {c[i, :3]} (linear {want})')
PY
  done
else
  echo "skipped: no blender"
fi

# 8. Errors: each a clean failure with a message; the old output stays intact.
echo "old" >"$T/keep.ply"
printf 'v 0 0 0\nv 1 0 0\nf 1 2 7\n' >"$T/badface.obj"
: >"$T/empty.obj"
echo "not a mesh" >"$T/junk.ply"
run "$HFX" paint "$T/badface.obj" "$T/ball.hf" -o "$T/keep.ply"
expect 1 "a face with a missing vertex"
err_has "malformed" "bad face message"
run "$HFX" paint "$T/empty.obj" "$T/ball.hf" -o "$T/keep.ply"
expect 1 "an empty mesh"
err_has "holds no vertices" "empty mesh message"
run "$HFX" paint "$T/junk.ply" "$T/ball.hf" -o "$T/keep.ply"
expect 1 "a file that is not a PLY"
err_has "cannot read" "junk message"
run "$HFX" paint "$T/missing.ply" "$T/ball.hf" -o "$T/keep.ply"
expect 1 "a missing mesh"
err_has "No such file" "missing mesh message"
run "$HFX" paint "$T/cube.fbx" "$T/ball.hf" -o "$T/keep.ply"
expect 2 "an unknown input format"
err_has "unknown extension '.fbx'" "unknown format message"
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/keep.stl"
expect 2 "an output format without colours"
err_has "not .stl" "output format message"
run "$HFX" paint "$T/cube.obj" "$T/plain.hf" -o "$T/keep.ply"
expect 2 "a model without s[]"
err_has "declares no s[] attributes" "no s[] message"
run "$HFX" paint "$T/cube.obj" "$T/plain.hf" -o "$T/keep.ply" --map s1,s2,s3=color
expect 2 "--map on a model without s[]"
err_has "declares no s[] attributes to map" "--map without s[] message"
one_line_error "--map without s[]"
run "$HFX" paint "$T/cube.obj" "$T/two.hf" -o "$T/keep.ply"
expect 2 "two attributes and no --map"
err_has "--map sI=color" "two attributes hint"
run "$HFX" paint "$T/cube.obj" "$T/two.hf" -o "$T/keep.ply" --map s2=color
expect 0 "grey from one of two attributes"
echo "old" >"$T/keep.ply"
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/keep.ply" --map s1,s2,s9=color
expect 2 "--map index out of range"
err_has "s9 does not exist" "--map range message"
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/keep.ply" --target-colorspace NoSuchSpace
expect 2 "an unknown colour space"
err_has "NoSuchSpace" "colour space message"
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/keep.obj" --map s4=opacity
expect 2 "opacity into an OBJ"
err_has "no alpha" "OBJ alpha message"
run "$HFX" paint "$T/cube.obj" "$T/flat.hf" -o "$T/keep.ply"
expect 2 "a 2-D model"
err_has "meshes live in three coordinates" "2-D message"
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/keep.ply" --transform 1,2,3
expect 2 "a short --transform"
run "$HFX" paint "$T/cube.obj" "$T/time.hf" -o "$T/keep.ply" --at 2=1
expect 2 "--at on a mesh coordinate"
run "$HFX" paint "$T/cube.obj" -o "$T/keep.ply"
expect 2 "one positional"
run "$HFX" paint "$T/cube.obj" "$T/ball.hf"
expect 2 "no -o"
[ "$(cat "$T/keep.ply")" = old ] || fail "a failed paint changed the old output"
mkdir -p "$T/ro"
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/ro/nodir/x.ply"
expect 1 "an output folder that does not exist"
ls "$T" | grep -q '\.tmp\.' && fail "temporary files left behind: $(ls "$T" | grep '\.tmp\.')"

# A binary PLY cut anywhere in its header: a clear error at once, never a hang (OpenMesh's
# reader loops for ever on some cuts; hfx checks the header first).
run "$HFX" paint "$T/cube.obj" "$T/ball.hf" -o "$T/whole.ply"
expect 0 "a PLY to cut"
hdr=$(grep -abo end_header "$T/whole.ply" | head -1 | cut -d: -f1)
hung=0
for n in $(seq 1 "$hdr"); do
  head -c "$n" "$T/whole.ply" >"$T/cut.ply"
  timeout 10 "$HFX" paint "$T/cut.ply" "$T/ball.hf" -o "$T/cut_out.ply" >/dev/null 2>"$T/cut.err"
  c=$?
  if [ "$c" = 124 ]; then hung=$((hung + 1)); elif [ "$c" != 1 ] || ! grep -q "header is cut or malformed\|holds no vertices\|cannot read" "$T/cut.err"; then
    fail "a PLY cut after $n bytes: exit $c: $(head -c 300 "$T/cut.err")"
  fi
done
[ "$hung" = 0 ] || fail "$hung cuts of a PLY header hung"
head -c 100 "$T/whole.ply" >"$T/cut.ply"
run "$HFX" paint "$T/cut.ply" "$T/ball.hf" -o "$T/cut_out.ply"
expect 1 "a cut PLY header"
err_has "its header is cut or malformed (line" "a cut PLY header"

finish
