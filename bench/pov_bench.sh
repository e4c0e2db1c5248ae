#!/bin/bash
# POV-Ray parse and trace times of hfx includes (SDL functions and df3 bakes) beside
# POV-Ray's own functions.inc (f_sphere, f_torus) for the same shapes, and for corpus models.
#   bench/pov_bench.sh [RUNS] [WIDTH HEIGHT]     (default 3 runs, 160 x 120; medians)
# Each render: one isosurface, perspective camera, one light, Work_Threads=1.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
hfx=${HFX:-$root/build/hfx}
runs=${1:-3}
w=${2:-160}
h=${3:-120}
T=$(mktemp -d /tmp/hfx_pov_bench.XXXXXX)
trap 'rm -rf "$T"' EXIT
export HOME=$T
cat >"$T/sphere.hf" <<'HF'
-- The unit sphere as f_sphere has it: 1 - |x| (POV-Ray's f_sphere(x,y,z,1) = |x| - 1).
my_model(x[3], a[1]) { my_model = 1 - sqrt(x[1]*x[1] + x[2]*x[2] + x[3]*x[3]); }
HF
cat >"$T/torus.hf" <<'HF'
-- f_torus(x,y,z,0.8,0.3): radii 0.8 and 0.3 about y, as a distance.
my_model(x[3], a[1]) { q = sqrt(x[1]*x[1] + x[3]*x[3]) - 0.8; my_model = 0.3 - sqrt(q*q + x[2]*x[2]); }
HF
scene() {  # NAME INCLUDE-LINE FUNCTION BOX MAXGRAD
  cat >"$T/$1.pov" <<POV
#version 3.7;
global_settings { assumed_gamma 1 }
$2
camera { location <0, 1.5, -4> look_at 0 angle 40 }
light_source { <3, 5, -6> rgb 1 }
background { rgb 0.9 }
isosurface { function { $3 } contained_by { box { $4 } } max_gradient $5 threshold 0
  pigment { rgb <0.8, 0.6, 0.3> } }
POV
}
inc_scene() {  # NAME INC PREFIX
  scale=$(sed -n "s/#declare $3_Lo = <\\(.*\\)>;/\\1/p" "$T/$2" | tr -d '()' | awk -F, '{m=-$1; if(-$2>m)m=-$2; if(-$3>m)m=-$3; print m}')
  cat >"$T/$1.pov" <<POV
#version 3.7;
global_settings { assumed_gamma 1 }
#include "$2"
camera { location <0, 1.5, -4>*$scale look_at 0 angle 40 }
light_source { <3, 5, -6>*$scale rgb 1 }
background { rgb 0.9 }
object { $3_Isosurface() pigment { rgb <0.8, 0.6, 0.3> } }
POV
}
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
measure() {  # NAME -> "parse_s trace_s"
  local p=() t=()
  for _ in $(seq "$runs"); do
    (cd "$T" && povray +W$w +H$h -D -F -V Work_Threads=1 "$1.pov") >"$T/$1.log" 2>&1
    p+=("$(sed -n 's/.*Parse Time:.*(\([0-9.]*\) seconds).*/\1/p' "$T/$1.log" | head -1)")
    t+=("$(sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p' "$T/$1.log" | head -1)")
  done
  printf '%s %s\n' "$(printf '%s\n' "${p[@]}" | median)" "$(printf '%s\n' "${t[@]}" | median)"
}
printf '%-34s %10s %10s %12s\n' case parse_s trace_s max_gradient
row() { printf '%-34s %10s %10s %12s\n' "$1" $(measure "$2") "$3"; }
scene sphere_builtin '#include "functions.inc"' 'f_sphere(x,y,z,1)' '-1.2, 1.2' 1.1
row "sphere: functions.inc f_sphere" sphere_builtin 1.1
"$hfx" pov "$T/sphere.hf" -o "$T/sphere_sdl.inc" --name S --mode sdl --bbox -1.2,-1.2,-1.2,1.2,1.2,1.2 2>/dev/null
inc_scene sphere_sdl sphere_sdl.inc S
row "sphere: hfx sdl" sphere_sdl "$(sed -n 's/#declare S_MaxGradient = \([0-9.e+-]*\);.*/\1/p' "$T/sphere_sdl.inc")"
"$hfx" pov "$T/sphere.hf" -o "$T/sphere_df3.inc" --name D --mode df3 --res 128 --bbox -1.2,-1.2,-1.2,1.2,1.2,1.2 2>/dev/null
inc_scene sphere_df3 sphere_df3.inc D
row "sphere: hfx df3 (128^3)" sphere_df3 "$(sed -n 's/#declare D_MaxGradient = \([0-9.e+-]*\);.*/\1/p' "$T/sphere_df3.inc")"
scene torus_builtin '#include "functions.inc"' 'f_torus(x,y,z,0.8,0.3)' '-1.2, 1.2' 1.1
row "torus: functions.inc f_torus" torus_builtin 1.1
"$hfx" pov "$T/torus.hf" -o "$T/torus_sdl.inc" --name S --mode sdl --bbox -1.2,-1.2,-1.2,1.2,1.2,1.2 2>/dev/null
inc_scene torus_sdl torus_sdl.inc S
row "torus: hfx sdl" torus_sdl "$(sed -n 's/#declare S_MaxGradient = \([0-9.e+-]*\);.*/\1/p' "$T/torus_sdl.inc")"
"$hfx" pov "$T/torus.hf" -o "$T/torus_df3.inc" --name D --mode df3 --res 128 --bbox -1.2,-1.2,-1.2,1.2,1.2,1.2 2>/dev/null
inc_scene torus_df3 torus_df3.inc D
row "torus: hfx df3 (128^3)" torus_df3 "$(sed -n 's/#declare D_MaxGradient = \([0-9.e+-]*\);.*/\1/p' "$T/torus_df3.inc")"
C=$root/../shared/corpus/models
for m in bench_s3_blend doc_sample_superell_torus_soft; do
  [ -f "$C/$m.hf" ] || continue
  for mode in sdl df3; do
    "$hfx" pov "$C/$m.hf" -o "$T/${m}_$mode.inc" --name M --mode $mode --res 128 2>/dev/null
    inc_scene "${m}_$mode" "${m}_$mode.inc" M
    row "$m: hfx $mode" "${m}_$mode" "$(sed -n 's/#declare M_MaxGradient = \([0-9.e+-]*\);.*/\1/p' "$T/${m}_$mode.inc")"
  done
done
