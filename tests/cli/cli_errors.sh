#!/bin/bash
# hfx: help, version, usage errors and hostile input: clean errors, never a crash.
set -u
HFX=$1
SRC=$2
SHARED=$3
. "$(dirname "$0")/lib.bash"

run "$HFX" --version
expect 0 "--version"
out_has "hfx 0." "--version"
run "$HFX" --help
expect 0 "--help"
cp "$T/out" "$T/help"
for c in check info eval slice; do
  grep -q "^  $c " "$T/help" || fail "--help does not list $c"
  run "$HFX" help "$c"
  expect 0 "help $c"
  out_has "usage: hfx $c" "help $c"
  run "$HFX" "$c" --help
  expect 0 "$c --help"
  out_has "usage: hfx $c" "$c --help"
done
run "$HFX" help nothing
expect 2 "help unknown command"
one_line_error "help unknown command"
run "$HFX"
expect 2 "no command"
run "$HFX" frobnicate x.hf
expect 2 "unknown command"
err_has "unknown command 'frobnicate'" "unknown command"
one_line_error "unknown command"
run "$HFX" --frobnicate
expect 2 "unknown top-level flag"
one_line_error "unknown top-level flag"

cat >"$T/ok.hf" <<'HF'
my_model(x[3], a[1]) { my_model = 1 - x[1]*x[1] - x[2]*x[2] - x[3]*x[3]; }
HF
for c in check info eval slice; do
  run "$HFX" "$c" "$T/ok.hf" --no-such-flag
  expect 2 "$c unknown flag"
  err_has "unknown option '--no-such-flag'" "$c unknown flag"
  one_line_error "$c unknown flag"
done
run "$HFX" eval "$T/ok.hf" --at=0,0,0
expect 0 "--flag=value form"
run "$HFX" check "$T/ok.hf" --tape=1
expect 2 "check --tape (not an option of check)"

# Hostile input files, through every command that reads a model.
: >"$T/empty.hf"
python3 -c "
import random, sys
random.seed(20261214)
sys.stdout.buffer.write(bytes(random.getrandbits(8) for _ in range(4096)))" >"$T/garbage.hf"
python3 -c "print('q' * (1 << 20))" >"$T/longline.hf"
python3 -c "print('my_model(x[3], a[1]) { my_model = ' + '(' * 100000 + '1' + ')' * 100000 + '; }')" >"$T/nested.hf"
python3 -c "print('my_model(x[3], a[1]) { my_model = ' + '-' * 100000 + '1; }')" >"$T/unary.hf"
python3 -c "print('my_model(x[3], a[1]) { my_model = ' + 'sqrt(' * 100000 + '1' + ')' * 100000 + '; }')" >"$T/calls.hf"
python3 -c "print('my_model(x[3], a[1]) {' + 'if (x[1] > 0) then ' * 50000 + 'y = 1;' + 'endif; ' * 50000 + 'my_model = 1; }')" >"$T/ifs.hf"
printf 'my_model(x[3], a[1]) { my_model = 1; \xff\xfe\x00\x01 }\n' >"$T/nul.hf"
printf 'my_model(x[3], a[1]) {\n  my_model = 1 -\n' >"$T/truncated.hf"
for f in empty garbage longline nested unary calls ifs nul truncated; do
  run "$HFX" check "$T/$f.hf"
  expect_fail "check $f"
  run "$HFX" info "$T/$f.hf"
  expect_fail "info $f"
  run "$HFX" eval "$T/$f.hf" --at 0,0,0
  expect_fail "eval $f"
  run "$HFX" slice "$T/$f.hf" --res 4 -o "$T/$f.png"
  expect_fail "slice $f"
  [ -e "$T/$f.png" ] && fail "slice $f wrote an image"
done
# Messages stay readable: nothing longer than a few hundred characters per line.
run "$HFX" check "$T/longline.hf"
longest=$(awk '{ if (length($0) > m) m = length($0) } END { print m + 0 }' "$T/err")
[ "$longest" -lt 400 ] || fail "check longline: a $longest-character message line"

# Missing and unreadable files.
run "$HFX" check "$T/missing.hf"
expect 1 "check missing"
err_has "missing.hf" "check missing"
run "$HFX" eval "$T/missing.hf" --at 0,0,0
expect 1 "eval missing"
one_line_error "eval missing"
if [ "$(id -u)" != 0 ]; then
  cp "$T/ok.hf" "$T/secret.hf"
  chmod 000 "$T/secret.hf"
  run "$HFX" check "$T/secret.hf"
  expect 1 "check unreadable"
fi

# Model from stdin.
run "$HFX" check - <"$T/ok.hf"
expect 0 "check stdin"

# vdb, mesh and paint live in hfx-vdb-commands.so beside the binary (cli/vdb_commands.h):
# their help comes from the module, and a binary without it says so for those commands
# only.
for c in vdb mesh paint; do
  run "$HFX" help "$c"
  expect 0 "help $c (from the module)"
  out_has "usage: hfx $c" "help $c"
done
mkdir -p "$T/alone"
cp "$HFX" "$T/alone/hfx"
run "$T/alone/hfx" check "$T/ok.hf"
expect 0 "check without the module"
run "$T/alone/hfx" vdb "$T/ok.hf" -o "$T/alone/x.vdb" --res 8
expect 2 "vdb without the module"
err_has "hfx-vdb-commands.so" "vdb without the module"
[ -e "$T/alone/x.vdb" ] && fail "vdb without the module wrote a file"

finish
