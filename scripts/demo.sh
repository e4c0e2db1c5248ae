#!/usr/bin/env bash
# The main job on a bundled example: installs, builds, checks and evaluates a model and
# renders a slice of it to out/.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
scripts/build.sh

model=examples/drilled_block.hf
hfx=build/hfx
mkdir -p out

echo "== hfx check $model"
"$hfx" check "$model"

echo "== hfx info $model"
"$hfx" info "$model"

echo "== hfx eval $model: F > 0 inside, < 0 outside"
echo "   points: in the solid, in a drill hole, in the bore, in the dome, far outside"
printf '%s\n' "0 0.5 0.5" "0.6 0.6 0" "0 0 0" "0 0 1.5" "3 3 3" | "$hfx" eval "$model" --points -

echo "== hfx slice $model, top view at z = 0.5 -> out/drilled_block_top.png"
"$hfx" slice "$model" -o out/drilled_block_top.png --res 512 --region -1.6,1.6,-1.6,1.6 --axes 1,2 --at 3=0.5
echo "== hfx slice $model, front view at y = 0 -> out/drilled_block_front.png"
"$hfx" slice "$model" -o out/drilled_block_front.png --res 512 --region -1.6,1.6,-1.4,2 --axes 1,3 --at 2=0

echo "== hfx vdb $model -> out/drilled_block.vdb (OpenVDB: level set surface + fog density)"
"$hfx" vdb "$model" -o out/drilled_block.vdb --bbox -1.2,-1.2,-1.2,1.2,1.2,1.9 --res 256
echo "== hfx vdb examples/paper_fig8_textured_union.hf -> out/fig8.vdb (+ colour in Rec.709 linear)"
"$hfx" vdb examples/paper_fig8_textured_union.hf -o out/fig8.vdb --bbox -7,-11,-6,10,11,7 --res 256

echo "== hfx pov $model -> out/drilled_block.inc (POV-Ray SDL functions and macros)"
"$hfx" pov "$model" -o out/drilled_block.inc --name Block
echo "== povray examples/povray/drilled_block.pov -> out/drilled_block.png (160 x 120)"
# POV-Ray reads only the scene's folder, /tmp and $HOME: render beside the include.
cp examples/povray/drilled_block.pov out/
(cd out && povray +W160 +H120 -D +A0.3 +Odrilled_block.png drilled_block.pov 2>drilled_block.povray.log) ||
  { tail -5 out/drilled_block.povray.log; exit 1; }

echo "== blender: the add-on imports examples/paper_fig8_textured_union.hf as a textured surface -> out/fig8_blender.png"
# A private Blender user folder: the add-on is installed there, not in the user's own.
bl=$(mktemp -d "${TMPDIR:-/tmp}/hfx-demo-blender.XXXXXX")
BLENDER_USER_CONFIG=$bl/config BLENDER_USER_SCRIPTS=$bl/scripts blender -b --factory-startup --python-exit-code 1 \
  --python scripts/blender_demo.py -- "$PWD/build/hfx_blender.zip" "$PWD/examples/paper_fig8_textured_union.hf" \
  "$PWD/out/fig8_blender.png" >out/fig8_blender.log 2>&1 || { tail -20 out/fig8_blender.log; rm -rf "$bl"; exit 1; }
rm -rf "$bl"
grep '^blender_demo:' out/fig8_blender.log

echo "== done: see out/"
ls -l out/
