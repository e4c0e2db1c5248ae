# Checks shared by tests/cli/cli_mesh.sh and cli_paint.sh (sourced after lib.bash): mesh
# files read with tests/cli/mesh_lib.py (numpy over the PLY bytes; OBJ text), never through
# hfx's own mesh library.
MESHPY="/usr/bin/python3 $(dirname "$0")/mesh_lib.py"

# check_colours MESH MODEL CONVERSION [X4]: the mesh's colours against hfx eval at its vertices
# (with x[4] = X4 when given). CONVERSION: srgb (none), linear (sRGB -> linear Rec.709), grey3
# (s3 as grey).
check_colours() {
  local mesh=$1 model=$2 conv=$3 x4=${4:-}
  $MESHPY points "$mesh" | sed "s/\$/ $x4/" >"$T/pts.txt" || { fail "cannot read $mesh"; return; }
  "$HFX" eval "$model" --points "$T/pts.txt" >"$T/eval.txt" || { fail "hfx eval on $mesh's points"; return; }
  $MESHPY colours "$mesh" >"$T/col.txt"
  /usr/bin/python3 - "$T/eval.txt" "$T/col.txt" "$conv" "$mesh" "$(dirname "$0")" <<'PY' || fail "colours of $mesh ($conv)"
import sys
import numpy as np
sys.path.insert(0, sys.argv[5])
import mesh_lib
ev = np.loadtxt(sys.argv[1], ndmin=2)
col = np.loadtxt(sys.argv[2], ndmin=2)
conv, mesh = sys.argv[3], sys.argv[4]
s = ev[:, 1:4] if conv != 'grey3' else np.repeat(ev[:, 3:4], 3, axis=1)
want = mesh_lib.srgb_to_linear(s) if conv == 'linear' else s
if mesh.endswith('.ply') and open(mesh, 'rb').read(400).find(b'uchar red') >= 0:
    # hfx rounds the float32 colour: round(clamp(c) * 255), computed in double.
    want = want.astype(np.float32).astype(np.float64)
    want, tol = np.floor(np.clip(want, 0, 1) * 255 + 0.5) / 255, 1e-9
else:
    if mesh.endswith('.obj'):  # OBJ colours are clamped to 0..1 (no --float-colors in these tests)
        want = np.clip(want, 0, 1)
    tol = 2e-4 if conv == 'linear' else 1e-6
if len(ev) != len(col):
    sys.exit(f'{len(ev)} evaluated points, {len(col)} colours')
err = np.abs(col[:, :3] - want).max()
if not err <= tol:
    sys.exit(f'max colour error {err} > {tol}')
PY
}
