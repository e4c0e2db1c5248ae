#!/bin/bash
# The progress bar (--progress into a file, quiet when piped, --quiet) and Ctrl-C: SIGINT
# cancels a bake, which exits 130 with one line saying what was kept, leaves no temporary
# file and keeps the old output. No timing thresholds: the bar is forced, and the signal is
# sent once the progress line shows the bake has started.
set -u
HFX=$1
SRC=$2
SHARED=$3
. "$(dirname "$0")/lib.bash"
FIG8="$SRC/examples/paper_fig8_textured_union.hf"
MORPH="$SRC/examples/sphere_to_torus.hf"

# --progress into a file: one line per report (\r-separated), stage, percent, elapsed, left,
# the last at 100%, then the command's own line.
run "$HFX" vdb "$FIG8" -o "$T/a.vdb" --res 48 --progress
expect 0 "--progress"
tr '\r' '\n' <"$T/err" >"$T/lines"
grep -qE '^hfx vdb .*a\.vdb: sampling +\[[# ]+\] +[0-9]+%  [0-9]+:[0-9]{2} elapsed, ([0-9]+:[0-9]{2}|\?) left' "$T/lines" ||
  { fail "--progress: no sampling line"; cat "$T/lines"; }
for stage in bounds attributes writing; do
  grep -qE ": $stage +\[" "$T/lines" || fail "--progress: no $stage line"
done
grep -qE '\] 100%' "$T/lines" || fail "--progress: never 100%"
# Percentages never go down.
grep -oE '\] +[0-9]+%' "$T/lines" | tr -dc '0-9\n' | awk 'NR > 1 && $1 < p { bad = 1 } { p = $1 } END { exit bad }' ||
  fail "--progress: the percentage went down"
tail -n 1 "$T/lines" | grep -q "^hfx: wrote $T/a.vdb" || fail "--progress: the last line is not the wrote line"

# Piped (stderr not a terminal): no bar; --quiet neither.
for flags in "" "--quiet"; do
  run "$HFX" vdb "$FIG8" -o "$T/b.vdb" --res 48 $flags
  expect 0 "piped $flags"
  grep -q '%' "$T/err" && fail "piped $flags: a progress line"
done
run "$HFX" vdb "$FIG8" -o "$T/b.vdb" --res 48 --quiet --progress
expect 2 "--quiet --progress"
err_has "give --quiet or --progress, not both" "--quiet --progress"

# A frame sequence: one labelled line per frame.
run "$HFX" vdb "$MORPH" -o "$T/m.vdb" --bbox -1.2,-1.2,-1.2,1.2,1.2,1.2 --res 24 --frames 1:3 --progress
expect 0 "sequence --progress"
for f in 1 2 3; do
  tr '\r' '\n' <"$T/err" | grep -q "^hfx vdb frame $f/3 $T/m.000$f.vdb: " || fail "sequence: no line of frame $f"
done

# wait_for FILE PATTERN: until the pattern shows in the file (at most 30 s).
wait_for() {
  for _ in $(seq 300); do
    grep -q -- "$2" "$1" 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}

# interrupted COMMAND DIR OUT ARGS...: `hfx COMMAND ARGS... -o DIR/OUT --progress` gets SIGINT
# once it samples: exit 130, one "cancelled" line, the old file as it was, no temporary file.
interrupted() {
  local cmd=$1 dir=$2 out=$3
  shift 3
  mkdir -p "$dir"
  echo "the old file" >"$dir/$out"
  cp "$dir/$out" "$dir/old"
  "$HFX" "$cmd" "$@" -o "$dir/$out" --progress 2>"$dir.err" &
  local pid=$!
  wait_for "$dir.err" "sampling" || fail "$cmd SIGINT: never started"
  kill -INT "$pid"
  wait "$pid"
  local c=$?
  [ "$c" = 130 ] || { fail "$cmd SIGINT: exit $c, expected 130"; tr '\r' '\n' <"$dir.err" | tail -5; }
  grep -q "^hfx $cmd: cancelled; $dir/$out was not written (the old file is kept)$" "$dir.err" ||
    { fail "$cmd SIGINT: no cancelled line"; tr '\r' '\n' <"$dir.err" | tail -3; }
  cmp -s "$dir/$out" "$dir/old" || fail "$cmd SIGINT: the old file changed"
  ls "$dir" | grep -q tmp && fail "$cmd SIGINT: a temporary file was left: $(ls "$dir")"
}
interrupted vdb "$T/c" out.vdb "$FIG8" --res 1200

# SIGTERM during a sequence, after its first frame: the frames written are named.
mkdir -p "$T/s"
"$HFX" vdb "$MORPH" -o "$T/s/m.vdb" --bbox -1.2,-1.2,-1.2,1.2,1.2,1.2 --res 400 --frames 1:200 --progress \
  2>"$T/s.err" &
pid=$!
wait_for "$T/s.err" "hfx: wrote" || fail "SIGTERM: no frame was written"
kill -TERM "$pid"
wait "$pid"
rc=$?
[ "$rc" = 130 ] || fail "SIGTERM: exit $rc, expected 130"
grep -qE "^hfx vdb: cancelled; frames? 1(\.\.[0-9]+)? (was|were) written \($T/s/m.0001.vdb" "$T/s.err" ||
  { fail "SIGTERM: no cancelled line naming the frames"; tr '\r' '\n' <"$T/s.err" | tail -3; }
ls "$T/s" | grep -q tmp && fail "SIGTERM: a temporary file was left"
[ -f "$T/s/m.0001.vdb" ] || fail "SIGTERM: frame 1 is gone"
[ -f "$T/s/m.0200.vdb" ] && fail "SIGTERM: the last frame was written"

# hfx mesh and hfx paint: the bar with --progress, and SIGINT keeps the old file.
run "$HFX" mesh "$FIG8" -o "$T/m.ply" --res 48 --progress
expect 0 "mesh --progress"
tr '\r' '\n' <"$T/err" | grep -qE '^hfx mesh .*m\.ply: (sampling|polygonising) +\[' || fail "mesh --progress: no line"
run "$HFX" paint "$T/m.ply" "$FIG8" -o "$T/p.ply" --progress
expect 0 "paint --progress"
tr '\r' '\n' <"$T/err" | grep -qE '^hfx paint .*p\.ply: painting +\[' || fail "paint --progress: no line"
interrupted mesh "$T/mc" out.ply "$FIG8" --res 1000

finish
