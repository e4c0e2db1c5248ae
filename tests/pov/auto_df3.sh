#!/bin/bash
# A model with a data-dependent while loop has no SDL form: --mode sdl fails naming the loop
# and its place, --mode auto bakes df3 (saying why) and that include renders like hfx's
# silhouette.
. "$(dirname "$0")/lib_pov.bash"
cat >"$T/loop.hf" <<'HF'
-- A ball whose radius comes out of a loop that halves r until it is below 0.1: the trip
-- count depends on the point, so the loop stays a loop in the tape.
my_model(x[3], a[1])
{
  r = sqrt(x[1]*x[1] + x[2]*x[2] + x[3]*x[3]);
  v = r;
  n = 0;
  while (v > 0.1) loop
    v = v / 2;
    n = n + 1;
  endloop;
  my_model = 0.8 - r + 0.001 * n;
}
HF
if "$HFX" pov "$T/loop.hf" -o "$T/sdl.inc" --mode sdl --bbox -1,1,-1,1,-1,1 2>"$T/sdl.err"; then
  fail "--mode sdl accepted a data-dependent loop"
else
  grep -q "while loop" "$T/sdl.err" && grep -q "loop.hf:8:" "$T/sdl.err" && grep -q "use --mode df3" "$T/sdl.err" ||
    fail "--mode sdl: the message should name the while loop, its line and df3: $(cat "$T/sdl.err")"
  [ ! -e "$T/sdl.inc" ] || fail "--mode sdl left a file behind"
fi
povcheck "$T/loop.hf" loop_auto --mode auto --expect-mode df3 --size 64 --hfx-arg=--bbox --hfx-arg=-1,1,-1,1,-1,1 \
  --hfx-arg=--res --hfx-arg=80
grep -q "auto chose df3: a while loop" "$T/loop_auto.log" || fail "auto: no reason on stderr: $(cat "$T/loop_auto.log")"
finish
