#!/bin/bash
# hfx info: objects, dimensions, the default mark, --tape.
set -u
HFX=$1
SRC=$2
SHARED=$3
. "$(dirname "$0")/lib.bash"

cat >"$T/two.hf" <<'HF'
Ball(x[2], a[1]) { Ball = 1 - x[1]*x[1] - x[2]*x[2]; }

Painted(x[3], a[2], s[3])
{
  s[1] = x[1]; s[2] = a[2]; s[3] = 0.5;
  Painted = a[1] - x[1]*x[1] - x[2]*x[2] - x[3]*x[3];
}
HF

run "$HFX" info "$T/two.hf"
expect 0 "info"
out_has "2 objects" "info"
out_has "* Ball(x[2], a[1])" "info: default marked"
out_has "Painted(x[3], a[2], s[3])" "info: dims"
out_has "x_dim=3 a_dim=2 s_dim=3" "info: dims"
grep -q '^\* Painted' "$T/out" && fail "info: Painted marked as default"

run "$HFX" info "$T/two.hf" --tape --object painted --a 1,2
expect 0 "info --tape"
out_has "; Painted:" "info --tape"
out_has "instructions" "info --tape"
lines=$(wc -l <"$T/out")
[ "$lines" -gt 5 ] || { fail "info --tape: listing too short ($lines lines)"; show; }

run "$HFX" info "$T/two.hf" --tape --a 1,2
expect 2 "info --tape with a[] for an object without a[]"
err_has "--a" "info --tape wrong a count"

run "$HFX" info "$T/two.hf" --object nothing
expect 2 "info unknown object"
err_has "available: Ball, Painted" "info unknown object"
one_line_error "info unknown object"

run "$HFX" info "$T/two.hf" --bogus
expect 2 "info unknown flag"
err_has "--bogus" "info unknown flag"

run "$HFX" info
expect 2 "info without model"

run "$HFX" info "$T/nothere.hf"
expect 1 "info missing file"
one_line_error "info missing file"

# --bounds: the box found by interval culling (a unit sphere at (2,0,0)).
cat >"$T/ball.hf" <<'HF'
my_model(x[3], a[1]) { array c[3]; c = [2, 0, 0]; my_model = hfSphere(x, c, 1); }
HF
run "$HFX" info "$T/ball.hf" --bounds
expect 0 "info --bounds"
out_has "found by interval culling" "info --bounds"
# x from about 1 to 3: parse the numbers and check them to 1 %.
line=$(grep "^bounds:" "$T/out")
x0=$(sed -E 's/^bounds: x ([-0-9.e]+)\.\.([-0-9.e]+),.*/\1/' <<<"$line")
x1=$(sed -E 's/^bounds: x ([-0-9.e]+)\.\.([-0-9.e]+),.*/\2/' <<<"$line")
awk -v a="$x0" -v b="$x1" 'BEGIN { exit !(a <= 1 && a > 0.98 && b >= 3 && b < 3.02) }' ||
  fail "info --bounds: x range $x0..$x1, want about 1..3"

cat >"$T/plane.hf" <<'HF'
my_model(x[3], a[1]) { my_model = x[3]; }
HF
run "$HFX" info "$T/plane.hf" --bounds
expect 0 "info --bounds unbounded"
out_has "unbounded" "info --bounds unbounded"

finish
