#!/bin/bash
# Generates the includes for the scenes here with `hfx pov` and renders them with POV-Ray.
#   examples/povray/render.sh [OUTDIR] [WIDTH HEIGHT]     (default out/povray, 320 x 240)
# POV-Ray reads files only from the scene's folder, /tmp and $HOME, so the scenes are copied
# beside the generated includes and df3 files.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
hfx=${HFX:-$root/build/hfx}
out=${1:-$root/out/povray}
w=${2:-320}
h=${3:-240}
mkdir -p "$out"
ex=$root/examples
"$hfx" pov "$ex/drilled_block.hf" -o "$out/drilled_block.inc" --name Block
"$hfx" pov "$ex/paper_fig8_textured_union.hf" -o "$out/paper_fig8.inc" --name Fig8 --res 160
"$hfx" pov "$ex/paper_fig7_star6d.hf" -o "$out/paper_fig7.inc" --name Fig7 --map s1,s2,s3=color,s4=opacity \
  --gradient-res 48
cp "$here"/*.pov "$out/"
cd "$out"
for scene in drilled_block paper_fig8 texture_mesh paper_fig7_spreadsheet; do
  echo "== povray $scene.pov -> $out/$scene.png"
  clock=
  case $scene in paper_fig7_spreadsheet | texture_mesh) clock=+K1 ;; esac
  povray +W"$w" +H"$h" -D +A0.3 $clock +O"$scene.png" "$scene.pov" 2>"$scene.log" || {
    tail -20 "$scene.log"
    exit 1
  }
  grep -E 'Warning|Error' "$scene.log" | grep -v Stream || true
done
