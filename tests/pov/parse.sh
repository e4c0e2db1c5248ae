#!/bin/bash
# Every example's include (auto mode: SDL or df3) parses in POV-Ray without a warning and
# its macros work on an isosurface and on another object; bad input gets clear errors and
# leaves no file behind.
. "$(dirname "$0")/lib_pov.bash"
for m in "$SRC"/examples/*.hf; do
  name=$(basename "$m" .hf)
  mkdir -p "$T/$name"
  prefix=P_$name
  if ! "$HFX" pov "$m" -o "$T/$name/$name.inc" --name "$prefix" --res 24 --gradient-res 24 2>"$T/$name/err"; then
    fail "$name: hfx pov failed: $(cat "$T/$name/err")"
    continue
  fi
  pov_parse "$T/$name/$name.inc" "$prefix"
  echo "$name: $(grep -o 'wrote .*' "$T/$name/err" | head -1)"
done
# The 6-D model's spreadsheet macro parses (a 2 x 3 grid).
inc="$T/paper_fig7_star6d/paper_fig7_star6d.inc"
if [ -f "$inc" ]; then
  cat >"$T/paper_fig7_star6d/sheet.pov" <<'POV'
#version 3.7;
global_settings { assumed_gamma 1 }
#include "paper_fig7_star6d.inc"
camera { location <0,0,-2000> look_at <0,0,-4000> }
object { P_paper_fig7_star6d_Spreadsheet(2, 3, 0, 1, 0, 1, <3, 3, 0>) }
POV
  (cd "$T/paper_fig7_star6d" && povray +W16 +H16 -D -F -V sheet.pov) >"$T/sheet.log" 2>&1 ||
    fail "spreadsheet: $(grep -E 'Error|line' "$T/sheet.log" | head -3 | tr '\n' ' ')"
  grep -vE 'Warning Stream|Error Stream' "$T/sheet.log" | grep -qE 'Warning|Error' &&
    fail "spreadsheet warned: $(grep -E 'Warning' "$T/sheet.log" | grep -v Stream | head -3 | tr '\n' ' ')"
fi

# Errors: what, and what to do; exit 2 for usage, 1 for models; no output file.
err() {
  local want=$1 what=$2
  shift 2
  "$HFX" pov "$@" >"$T/o" 2>"$T/e"
  local rc=$?
  [ $rc = "$want" ] || fail "$what: exit $rc, expected $want: $(cat "$T/e")"
  grep -q '^hfx: error: ' "$T/e" || fail "$what: no 'hfx: error:' line"
  [ ! -e "$T/bad.inc" ] || { fail "$what: left $T/bad.inc"; rm -f "$T/bad.inc"; }
}
EX=$SRC/examples
err 2 "no output" "$EX/drilled_block.hf"
err 2 "bad mode" "$EX/drilled_block.hf" -o "$T/bad.inc" --mode fast
err 2 "bad bbox" "$EX/drilled_block.hf" -o "$T/bad.inc" --bbox 1,0,0,1,0,1
err 2 "short bbox" "$EX/drilled_block.hf" -o "$T/bad.inc" --bbox 0,1
err 2 "bad name" "$EX/drilled_block.hf" -o "$T/bad.inc" --name 9lives
err 2 "bad map" "$EX/paper_fig8_textured_union.hf" -o "$T/bad.inc" --map s1,s2=color
err 2 "map beyond s_dim" "$EX/paper_fig8_textured_union.hf" -o "$T/bad.inc" --map s1,s2,s9=color
err 2 "unknown colour space" "$EX/paper_fig8_textured_union.hf" -o "$T/bad.inc" --colorspace Nonesuch
err 2 "--at of x, y or z" "$EX/sphere_to_torus.hf" -o "$T/bad.inc" --at 2=1
err 1 "sdl with a native call" "$EX/paper_fig8_textured_union.hf" -o "$T/bad.inc" --mode sdl
grep -q 'hfA_NoiseP at .*paper_fig8_textured_union.hf:[0-9]*:[0-9]*.*use --mode df3' "$T/e" ||
  fail "sdl with a native call: the message should name hfA_NoiseP, its place and df3: $(cat "$T/e")"
echo 'my_model(x[2], a[1]) { my_model = 1 - x[1]*x[1] - x[2]*x[2]; }' >"$T/disc.hf"
err 1 "a 2-D model" "$T/disc.hf" -o "$T/bad.inc" --bbox -1,1,-1,1,-1,1
grep -q 'three coordinates' "$T/e" || fail "a 2-D model: the message should ask for x[3]: $(cat "$T/e")"
echo 'my_model(x[3], a[1]) { my_model = 1 - ; }' >"$T/broken.hf"
err 1 "broken model" "$T/broken.hf" -o "$T/bad.inc"
grep -q 'broken.hf:1:' "$T/e" || fail "broken model: no file:line: $(cat "$T/e")"
err 1 "a folder that does not exist" "$EX/drilled_block.hf" -o "$T/no/such/dir.inc"
grep -q "cannot write '$T/no/such/dir.inc'" "$T/e" || fail "no folder: the message should name the file: $(cat "$T/e")"
err 1 "a folder as the output" "$EX/drilled_block.hf" -o "$T"
# An existing include survives a failed run untouched.
echo "// old" >"$T/bad.inc"
"$HFX" pov "$EX/paper_fig8_textured_union.hf" -o "$T/bad.inc" --mode sdl 2>/dev/null && fail "sdl with a native call succeeded"
[ "$(cat "$T/bad.inc")" = "// old" ] || fail "a failed run changed the existing include"
rm -f "$T/bad.inc"
finish
