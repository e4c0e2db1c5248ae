#!/bin/bash
# Colours at chosen pixels match the attributes: sRGB model colours reach POV-Ray's linear
# space (assumed_gamma 1, linear PPM output) through the SDL decoding curve and matrix and
# through OCIO in df3 bakes; opacity becomes transmit. The ball is seen through both of its
# surfaces on black: pixel = (1 - T)(1 + T) * colour with T = 1 - opacity.
. "$(dirname "$0")/lib_pov.bash"
cat >"$T/col.hf" <<'HF'
-- A unit ball: sRGB colour (1, 0.2, 0.5) where x < 0, (0.1, 0.6, 0.9) where x >= 0; opacity s[4].
my_model(x[3], a[1], s[4])
{
  s[1] = 1; s[2] = 0.2; s[3] = 0.5; s[4] = 0.25;
  if (x[1] >= 0) then
    s[1] = 0.1; s[2] = 0.6; s[3] = 0.9;
  endif;
  my_model = 1 - x[1]*x[1] - x[2]*x[2] - x[3]*x[3];
}
HF
# (1 - T)(1 + T) = 0.25 * 1.75 = 0.4375 times the decoded colours.
want_left="0.4375 0.01448 0.09364"
want_right="0.00438 0.13936 0.34449"
for mode in sdl df3; do
  mkdir -p "$T/$mode"
  if ! "$HFX" pov "$T/col.hf" -o "$T/$mode/col.inc" --name C --mode $mode --bbox -1.1,1.1,-1.1,1.1,-1.1,1.1 \
      --map s1,s2,s3=color,s4=opacity --res 64 2>"$T/$mode/err"; then
    fail "$mode: hfx pov failed: $(cat "$T/$mode/err")"
    continue
  fi
  cat >"$T/$mode/col.pov" <<'POV'
#version 3.7;
global_settings { assumed_gamma 1 ambient_light 1 }
#include "col.inc"
camera { orthographic location <0,0,-10> look_at <0,0,0> right <2.4,0,0> up <0,2.4,0> }
background { rgb 0 }
object { C_Isosurface() texture { C_Pigment() finish { ambient 1 diffuse 0 } } }
POV
  (cd "$T/$mode" && povray +W48 +H48 -D +FP File_Gamma=1.0 +Ocol.ppm -V col.pov) >"$T/$mode/log" 2>&1 ||
    fail "$mode: povray failed: $(tail -5 "$T/$mode/log")"
  if grep -vE 'Warning Stream|Error Stream' "$T/$mode/log" | grep -qE 'Warning|Error'; then
    fail "$mode: POV-Ray warned: $(grep -E 'Warning|Error' "$T/$mode/log" | grep -v Stream | head -3 | tr '\n' ' ')"
  fi
  # 8-bit PPM: 1/255 quantisation plus a little interpolation at the surface.
  "$PY" "$CMP" pixel "$T/$mode/col.ppm" 12 24 $want_left 0.012 || fail "$mode: left half colour"
  "$PY" "$CMP" pixel "$T/$mode/col.ppm" 36 24 $want_right 0.012 || fail "$mode: right half colour"
  "$PY" "$CMP" pixel "$T/$mode/col.ppm" 2 2 0 0 0 0.001 || fail "$mode: background"
done
grep -q 'sRGB decoding curve and a 3x3 matrix' "$T/sdl/err" || fail "sdl: the colour note does not name the decoding curve"
# A colour space whose conversion is no matrix (CIELab) cannot go into SDL functions...
if "$HFX" pov "$T/col.hf" -o "$T/lab.inc" --mode sdl --colorspace CIELab --bbox -1,1,-1,1,-1,1 2>"$T/lab.err"; then
  fail "CIELab colours in --mode sdl should fail"
else
  grep -q "use --mode df3" "$T/lab.err" || fail "CIELab sdl: no hint: $(cat "$T/lab.err")"
  [ ! -e "$T/lab.inc" ] || fail "CIELab sdl: a failed run left an include"
fi
# ...auto takes df3 and says why.
"$HFX" pov "$T/col.hf" -o "$T/lab2.inc" --colorspace CIELab --bbox -1,1,-1,1,-1,1 --res 24 2>"$T/lab2.err" ||
  fail "CIELab auto failed: $(cat "$T/lab2.err")"
grep -q "auto chose df3: the colour conversion" "$T/lab2.err" || fail "CIELab auto: no reason on stderr: $(cat "$T/lab2.err")"
finish
