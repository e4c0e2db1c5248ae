#!/bin/bash
# The limits of evaluation and bad input (docs/robustness.md): input size, loop work per
# point, the compile budget and tape size, non-finite results as errors with their place,
# NaN/inf in numeric options, --timeout. Each a clear error naming the limit, never a hang.
set -u
HFX=$1
SRC=$2
SHARED=$3
. "$(dirname "$0")/lib.bash"

# ---- input size -----------------------------------------------------------------------------
run "$HFX" check /dev/zero
expect 1 "check /dev/zero"
err_has "is larger than the input-size limit (64 MiB)" "check /dev/zero"
err_has "--max-input" "check /dev/zero"
run "$HFX" check "$T"
expect 1 "check a directory"
err_has "is a directory" "check a directory"
printf 'my_model(x[3], a[1]) { my_model = 1 - x[1]*x[1]; }\n' >"$T/small.hf"
run "$HFX" check "$T/small.hf" --max-input 20
expect 1 "--max-input below the file's size"
err_has "input-size limit (20 bytes)" "--max-input 20"
run "$HFX" check "$T/small.hf" --max-input 1000
expect 0 "--max-input above the file's size"
run "$HFX" eval - --at 0,0,0 --max-input 100000 < <(head -c 200000 /dev/zero)
expect 1 "a stream over --max-input"
err_has "<stdin> is larger than the input-size limit" "a stream over --max-input"
run "$HFX" eval "$T/small.hf" --points /dev/zero
expect 1 "eval --points /dev/zero"
err_has "/dev/zero:1: the line is longer than 1 MiB" "eval --points /dev/zero"
printf '0 0 0\n0.5 nan 0\n' >"$T/nanpoints.txt"
run "$HFX" eval "$T/small.hf" --points "$T/nanpoints.txt"
expect 1 "a NaN in a points file"
err_has "nanpoints.txt:2: 'nan' is not a finite number" "a NaN in a points file"
run "$HFX" eval /dev/zero --at 0,0,0 --max-input 1000
expect 1 "eval /dev/zero"
err_has "input-size limit" "eval /dev/zero"

# ---- loop work per point --------------------------------------------------------------------
cat >"$T/nested.hf" <<'HF'
my_model(x[3], a[1]) {
  i = 0; t = 0;
  while i < 10000000 + x[1]*0 loop
    j = 0;
    while j < 10000000 + x[2]*0 loop
      j = j + 1; t = t + 1;
    endloop;
    i = i + 1;
  endloop;
  my_model = t;
}
HF
run "$HFX" eval "$T/nested.hf" --at 0,0,0
expect 0 "nested loops"
out_has "error: the while loops ran more than the iteration limit at this point" "nested loops"
out_has "nested.hf:5:5" "nested loops: the place"
out_has "--loop-limit" "nested loops: how to raise it"
for n in 10000000 10000001; do
  printf 'my_model(x[3], a[1]) {\n  i = 0;\n  while i < %s loop\n    i = i + 1;\n  endloop;\n  my_model = i + x[1];\n}\n' $n >"$T/loop$n.hf"
done
run "$HFX" eval "$T/loop10000000.hf" --at 0,0,0
out_has "10000000" "a loop of exactly the limit"
grep -q error "$T/out" && fail "a loop of exactly the limit failed: $(cat "$T/out")"
run "$HFX" eval "$T/loop10000001.hf" --at 0,0,0
out_has "iteration limit" "a loop of the limit + 1"
run "$HFX" eval "$T/loop10000001.hf" --at 0,0,0 --loop-limit 10000001
out_has "10000001" "--loop-limit raised"
run "$HFX" eval "$T/loop10000000.hf" --at 0,0,0 --loop-limit 100
expect 1 "--loop-limit below the unrolled trips"
err_has "run more than the iteration limit (100) at every point" "--loop-limit 100"

# ---- compile budget and tape size -----------------------------------------------------------
{
  echo 'o0(x[3], a[1]) { o0 = 1 - x[1]*x[1]; }'
  for k in $(seq 1 30); do echo "o$k(x[3], a[1]) { o$k = o$((k - 1))(x, a) + o$((k - 1))(x, a); }"; done
  echo 'my_model(x[3], a[1]) { my_model = o30(x, a); }'
} >"$T/same30.hf"
{
  echo 'o0(x[3], a[1]) { o0 = 1 - x[1]*x[1]; }'
  for k in $(seq 1 30); do
    echo "o$k(x[3], a[1]) { array y[3], z[3]; y[1] = x[1] + 1; y[2] = x[2]; y[3] = x[3]; z[1] = x[1] * 2; z[2] = x[2]; z[3] = x[3]; o$k = o$((k - 1))(y, a) + o$((k - 1))(z, a); }"
  done
  echo 'my_model(x[3], a[1]) { my_model = o30(x, a); }'
} >"$T/diff30.hf"
run "$HFX" eval "$T/same30.hf" --at 0.5,0,0
expect 0 "30 levels of identical calls"
out_has "805306368" "30 levels of identical calls: 0.75 * 2^30"
run "$HFX" eval "$T/diff30.hf" --at 0.5,0,0
expect 1 "30 levels of different calls"
err_has "(the compile budget)" "different calls"
err_has "--compile-limit" "different calls: how to raise it"
run "$HFX" eval "$T/same30.hf" --at 0.5,0,0 --compile-limit 50
expect 1 "--compile-limit 50"
err_has "more than 50 steps" "--compile-limit 50"
run "$HFX" info "$T/same30.hf" --tape --tape-limit 5
expect 1 "--tape-limit 5"
err_has "beyond 5 instructions (the tape-size limit)" "--tape-limit 5"
err_has "--tape-limit" "--tape-limit 5"
for bad in 0 -3 1.5 nan inf x; do
  run "$HFX" eval "$T/small.hf" --at 0,0,0 --compile-limit "$bad"
  expect 2 "--compile-limit $bad"
  err_has "--compile-limit: '$bad' is not a whole number" "--compile-limit $bad"
done

# ---- non-finite results ---------------------------------------------------------------------
printf 'my_model(x[3], a[1]) {\n  m = 1e308*10 + x[1];\n  my_model = m;\n}\n' >"$T/inf.hf"
run "$HFX" eval "$T/inf.hf" --at 0,0,0
out_has "error: the model's value is infinite (an overflow) at $T/inf.hf:2:12" "1e308*10"
printf 'my_model(x[3], a[1]) {\n  my_model = a[1]*10 + x[1];\n}\n' >"$T/ainf.hf"
run "$HFX" eval "$T/ainf.hf" --at 0,0,0 --a 1e308
out_has "infinite (an overflow) at $T/ainf.hf:2:18" "--a 1e308"
printf 'my_model(x[3], a[1], s[1]) {\n  s[1] = 1e308*10;\n  my_model = x[1];\n}\n' >"$T/sinf.hf"
run "$HFX" eval "$T/sinf.hf" --at 0,0,0
out_has "error: attribute s[1] is infinite (an overflow) at $T/sinf.hf:2:15" "s[1] = 1e308*10"
printf 'my_model(x[3], a[1]) {\n  array c[3];\n  c = [1e308, 0, 0];\n  my_model = hfSphere(x, c, 1);\n}\n' >"$T/sphere.hf"
run "$HFX" eval "$T/sphere.hf" --at 0,0,0
out_has "infinite (an overflow) at $T/sphere.hf:4:14" "hfSphere at 1e308"
printf 'my_model(x[3], a[1]) {\n  v = x[1] * 1e300;\n  w = v * v;\n  my_model = w - w;\n}\n' >"$T/nan.hf"
run "$HFX" eval "$T/nan.hf" --at 1,0,0
out_has "error: the model's value is not a number (NaN) at $T/nan.hf:3:9" "NaN with its place"
# No overflow reaching F: no error.
printf 'my_model(x[3], a[1]) { my_model = 1 / (1e308*10) + x[1]; }\n' >"$T/fine.hf"
run "$HFX" eval "$T/fine.hf" --at 1,0,0
out_has "1" "an overflow that does not reach F"
grep -q error "$T/out" && fail "an overflow that does not reach F is an error"
# The samplers count F = inf as an error, not as inside.
run "$HFX" slice "$T/inf.hf" -o "$T/inf.png" --res 32 --stats
expect 0 "slice of an infinite F"
err_has "errors=1024" "slice of an infinite F: every pixel an error"

# ---- NaN and inf in numeric options ---------------------------------------------------------
for v in nan inf -inf 1e999; do
  run "$HFX" eval "$T/small.hf" --at "0,$v,0"
  expect 2 "eval --at $v"
  err_has "--at" "eval --at $v"
  run "$HFX" eval "$T/small.hf" --at 0,0,0 --a "$v"
  expect 2 "eval --a $v"
  err_has "--a" "eval --a $v"
  run "$HFX" slice "$T/small.hf" -o "$T/x.png" --res "$v"
  expect 2 "slice --res $v"
  err_has "--res" "slice --res $v"
  run "$HFX" slice "$T/small.hf" -o "$T/x.png" --region "-1,1,$v,1"
  expect 2 "slice --region $v"
  err_has "--region" "slice --region $v"
  run "$HFX" vdb "$T/small.hf" -o "$T/x.vdb" --voxel-size "$v" --bbox -1,-1,-1,1,1,1
  expect 2 "vdb --voxel-size $v"
  err_has "--voxel-size" "vdb --voxel-size $v"
  run "$HFX" mesh "$T/small.hf" -o "$T/x.ply" --res 8 --bbox "-1,-1,-1,1,1,$v"
  expect 2 "mesh --bbox $v"
  err_has "--bbox" "mesh --bbox $v"
  run "$HFX" pov "$T/small.hf" -o "$T/x.inc" --gradient-res "$v"
  expect 2 "pov --gradient-res $v"
  err_has "--gradient-res" "pov --gradient-res $v"
  # Each "command option" pair with the value in place of a number.
  for c in "eval --s" "vdb --band" "vdb --threads" "mesh --adaptivity" "mesh --voxel-size" "pov --gradient-band" \
    "paint --transform"; do
    set -- $c
    case $1 in
      eval) run "$HFX" eval "$T/small.hf" --at 0,0,0 "$2" "$v" ;;
      paint) run "$HFX" paint "$T/none.ply" "$T/small.hf" -o "$T/x.ply" "$2" "$v,0,0,0,0,1,0,0,0,0,1,0" ;;
      vdb) run "$HFX" vdb "$T/small.hf" -o "$T/x.vdb" --res 8 "$2" "$v" ;;
      mesh) run "$HFX" mesh "$T/small.hf" -o "$T/x.ply" --res 8 "$2" "$v" ;;
      pov) run "$HFX" pov "$T/small.hf" -o "$T/x.inc" "$2" "$v" ;;
    esac
    expect 2 "$1 $2 $v"
    err_has "$2" "$1 $2 $v"
  done
  run "$HFX" vdb "$T/small.hf" -o "$T/x.vdb" --res 8 --frames 1:3 --time "0,$v"
  expect 2 "vdb --time $v"
  err_has "--time" "vdb --time $v"
  for opt in --timeout --loop-limit --max-input; do
    run "$HFX" eval "$T/small.hf" --at 0,0,0 $opt "$v"
    expect 2 "eval $opt $v"
    err_has "$opt" "eval $opt $v"
  done
done
[ -e "$T/x.png" ] || [ -e "$T/x.vdb" ] || [ -e "$T/x.ply" ] || [ -e "$T/x.inc" ] && fail "a refused command wrote a file"

# ---- --timeout ------------------------------------------------------------------------------
# 20,000 loop trips at every point: seconds for any of these commands, stopped after 0.3 s.
cat >"$T/slow.hf" <<'HF'
my_model(x[3], a[1], s[3]) {
  i = 0;
  while i < 20000 + x[1]*0 loop
    i = i + 1;
  endloop;
  s[1] = 1; s[2] = 0.5; s[3] = 0;
  my_model = 1 - x[1]*x[1] - x[2]*x[2] - x[3]*x[3] + 0*i;
}
HF
seq 1 200000 | awk '{print $1/200000, 0, 0}' >"$T/points.txt"
run "$HFX" eval "$T/slow.hf" --points "$T/points.txt" --timeout 0.3 -o "$T/slow.txt"
expect 1 "eval --timeout"
err_has "did not finish within its time limit of 0.3 s" "eval --timeout"
[ -e "$T/slow.txt" ] && fail "eval --timeout -o left its output"
# To stdout: what was printed stays, every line whole, and the error says how far it got.
run "$HFX" eval "$T/slow.hf" --points "$T/points.txt" --timeout 0.3
expect 1 "eval --timeout to stdout"
err_has "did not finish within its time limit of 0.3 s and was stopped" "eval --timeout to stdout"
printed=$(wc -l <"$T/out")
[ "$printed" -lt 200000 ] || fail "eval --timeout to stdout evaluated every point"
grep -qE "stopped (before any result was written|after $printed points)" "$T/err" ||
  fail "eval --timeout to stdout: the message does not count the $printed lines printed"
awk 'NF != 4 { exit 1 }' "$T/out" || fail "eval --timeout to stdout left a partial line"
run "$HFX" slice "$T/slow.hf" -o "$T/slow.png" --res 512 --region -1,1,-1,1 --timeout 0.3
expect 1 "slice --timeout"
err_has "time limit of 0.3 s" "slice --timeout"
B="--bbox -1,-1,-1,1,1,1"
run "$HFX" vdb "$T/slow.hf" -o "$T/slow.vdb" --res 128 $B --timeout 0.3
expect 1 "vdb --timeout"
err_has "time limit of 0.3 s" "vdb --timeout"
run "$HFX" mesh "$T/slow.hf" -o "$T/slow.ply" --res 128 $B --timeout 0.3
expect 1 "mesh --timeout"
err_has "time limit of 0.3 s" "mesh --timeout"
run "$HFX" pov "$T/slow.hf" -o "$T/slow.inc" --mode df3 --res 128 $B --timeout 0.3
expect 1 "pov --timeout"
err_has "time limit of 0.3 s" "pov --timeout"
run "$HFX" mesh "$T/small.hf" -o "$T/ball.ply" --res 96 --bbox -1.2,-1.2,-1.2,1.2,1.2,1.2
expect 0 "a mesh to paint"
run "$HFX" paint "$T/ball.ply" "$T/slow.hf" -o "$T/painted.ply" --timeout 0.3
expect 1 "paint --timeout"
err_has "time limit of 0.3 s" "paint --timeout"
for f in slow.png slow.vdb slow.ply slow.inc painted.ply; do
  [ -e "$T/$f" ] && fail "$f was written although the command timed out"
  ls "$T" | grep -q "^$f\.tmp" && fail "a temporary file of $f was left behind"
done
# A limit that is not reached changes nothing.
run "$HFX" eval "$T/small.hf" --at 0.5,0,0 --timeout 60
expect 0 "eval --timeout 60"
out_has "0.75" "eval --timeout 60"
finish
