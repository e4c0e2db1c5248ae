#!/bin/bash
# A 1,000-primitive model: the SDL include stays within POV-Ray's limits (functions per
# body, nesting, call depth, parameters), parses without warnings, and its values match
# `hfx eval`. A model too large for one chain falls back to df3 in auto mode.
. "$(dirname "$0")/lib_pov.bash"
cat >"$T/many.hf" <<'HF'
-- 1,000 small balls on a spiral (the loop is unrolled: 1,000 hfSphere calls in the tape),
-- joined by max (a chain of 1,000 R-unions overflows to inf inside).
my_model(x[3], a[1])
{
  array c[3];
  f = -1;
  i = 0;
  while (i < 1000) loop
    c[1] = 0.8 * cos(i * 0.0314) * (1 - i / 2000);
    c[2] = 0.8 * sin(i * 0.0314) * (1 - i / 2000);
    c[3] = -0.8 + i * 0.0016;
    f = max(f, hfSphere(x, c, 0.05));
    i = i + 1;
  endloop;
  my_model = f;
}
HF
if ! "$PY" "$SRC/tests/pov/povvalues.py" "$HFX" "$T/many.hf" "$T/many" --bbox -1,1,-1,1,-1,1 --gradient-res 24 \
    >"$T/many.log" 2>&1; then
  fail "1,000 primitives: $(tail -n 3 "$T/many.log" | tr '\n' ' ')"
else
  cat "$T/many.log"
fi
# The report on stderr: how many functions, how deep the chain.
"$HFX" pov "$T/many.hf" -o "$T/many.inc" --mode sdl --bbox -1,1,-1,1,-1,1 --gradient-res 24 2>"$T/err" ||
  fail "hfx pov failed: $(cat "$T/err")"
chain=$(sed -n 's/.*call chain \([0-9]*\).*/\1/p' "$T/err")
[ -n "$chain" ] && [ "$chain" -lt 1000 ] || fail "call chain '$chain' is not below POV-Ray's 1,024: $(cat "$T/err")"
echo "1,000 primitives: $(cat "$T/err" | tail -1)"
pov_parse "$T/many.inc" Many
finish
