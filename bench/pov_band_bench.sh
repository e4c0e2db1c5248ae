#!/bin/bash
# POV-Ray trace time of SDL isosurfaces against the width of the band their function is
# clamped to (hfx pov --gradient-band, in cells of the max_gradient grid), in boxes 1x, 1.2x
# and 2x the object's bounds. A narrow band keeps max_gradient at the surface's slope but
# makes POV-Ray's solver step through the flat part (it can only discard stretches shorter
# than 2 band / max_gradient); 512 cells is wider than any box: a bound over the whole box.
#   bench/pov_band_bench.sh [RUNS] [WIDTH HEIGHT] [BANDS]   (default 2 runs, 160 x 120, fastest
#                                                           run; bands "2 4 8 16 32 512")
# Each render: one isosurface, perspective camera framing the object's bounds, Work_Threads=1.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
hfx=${HFX:-$root/build/hfx}
runs=${1:-2}
w=${2:-160}
h=${3:-120}
bands=${4:-2 4 8 16 32 512}
T=$(mktemp -d /tmp/hfx_pov_band.XXXXXX)
trap 'rm -rf "$T"' EXIT
export HOME=$T
cat >"$T/sphere.hf" <<'HF'
-- hfSphere: R^2 - r^2, whose slope doubles from r = 1 to r = 2.
my_model(x[3], a[1]) { array c[3]; c = [0, 0, 0]; my_model = hfSphere(x, c, 1); }
HF
models=("$T/sphere.hf" "$root/examples/blended_dumbbell.hf")
C=$root/../shared/corpus/models
for m in bench_s2_csg bench_s3_blend doc_sample_superell_torus_soft hfa_applet_default_torus_piriform; do
  [ -f "$C/$m.hf" ] && models+=("$C/$m.hf")
done
vec() { sed -n "s/#declare M_$2 = <\\(.*\\)>;/\\1/p" "$1" | tr -d '()'; }
fastest() { sort -g | head -1; }
printf '%-36s %5s %5s %10s %12s %9s\n' model scale band trace_s max_gradient band_F
for model in "${models[@]}"; do
  name=$(basename "$model" .hf)
  "$hfx" pov "$model" -o "$T/b.inc" --name M --mode sdl --gradient-res 8 2>/dev/null
  lo=$(vec "$T/b.inc" Lo) hi=$(vec "$T/b.inc" Hi)
  for scale in 1 1.2 2; do
    bbox=$(awk -v lo="$lo" -v hi="$hi" -v s="$scale" 'BEGIN { split(lo, l, ","); split(hi, u, ",");
      for (i = 1; i <= 3; i++) { c = (l[i] + u[i]) / 2; a[i] = c + (l[i] - c) * s; b[i] = c + (u[i] - c) * s }
      printf "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", a[1], a[2], a[3], b[1], b[2], b[3] }')
    cam=$(awk -v lo="$lo" -v hi="$hi" 'BEGIN { split(lo, l, ","); split(hi, u, ",");
      r = 0; for (i = 1; i <= 3; i++) { c[i] = (l[i] + u[i]) / 2; d = (u[i] - l[i]) / 2; r += d * d }
      r = sqrt(r); printf "<%g,%g,%g>+<0,0.6,-1.6>*%g|<%g,%g,%g>", c[1], c[2], c[3], r * 1.8, c[1], c[2], c[3] }')
    for band in $bands; do
      "$hfx" pov "$model" -o "$T/m.inc" --name M --mode sdl --bbox "$bbox" --gradient-band "$band" 2>/dev/null
      cat >"$T/m.pov" <<POV
#version 3.7;
global_settings { assumed_gamma 1 }
#include "m.inc"
camera { location ${cam%|*} look_at ${cam#*|} angle 40 }
light_source { ${cam%|*} + <3,5,-2> rgb 1 }
background { rgb 0.9 }
object { M_Isosurface() pigment { rgb <0.8, 0.6, 0.3> } }
POV
      t=()
      for _ in $(seq "$runs"); do
        (cd "$T" && povray +W$w +H$h -D -F -V Work_Threads=1 m.pov) >"$T/m.log" 2>&1
        t+=("$(sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p' "$T/m.log" | head -1)")
      done
      holes=$(grep -q "may contain holes" "$T/m.log" && echo " HOLES" || true)
      printf '%-36s %5s %5s %10s %12s %9s%s\n' "$name" "$scale" "$band" "$(printf '%s\n' "${t[@]}" | fastest)" \
        "$(sed -n 's/#declare M_MaxGradient = \([0-9.e+-]*\);.*/\1/p' "$T/m.inc")" \
        "$(sed -n 's/#declare M_Band = \([0-9.e+-]*\);.*/\1/p' "$T/m.inc")" "$holes"
    done
  done
done
