# Shared by tests/pov/*.sh (not a test itself): arguments, temp dir, checks, POV-Ray presence.
# Each script is run as: bash script HFX SRC SHARED MASKTOOL
set -u
HFX=$1
SRC=$2
SHARED=$3
MASK=$4
PY=/usr/bin/python3
CHECK="$SRC/tests/pov/povcheck.py"
CMP="$SRC/tests/pov/povcmp.py"
# POV-Ray reads files only below the scene's folder, /tmp and $HOME (povray.conf): work in /tmp.
T=$(mktemp -d /tmp/hfx_pov_test.XXXXXX)
trap 'rm -rf "$T"' EXIT
export HOME=$T  # a private home: POV-Ray's user config lookups stay out of the real one
fails=0
fail() {
  echo "FAIL: $*"
  fails=$((fails + 1))
}
if ! command -v povray >/dev/null; then
  echo "SKIP: povray is not installed (apt-get install povray)"
  exit 77
fi
# povcheck MODEL NAME ARGS...: one round trip (see povcheck.py); a failure is reported.
povcheck() {
  local model=$1 name=$2
  shift 2
  if ! "$PY" "$CHECK" "$HFX" "$MASK" "$model" "$T/$name" "$@" >"$T/$name.log" 2>&1; then
    fail "$name: $(tail -n 6 "$T/$name.log" | tr '\n' ' ')"
  else
    grep -E 'iou=' "$T/$name.log"
  fi
}
# pov_parse INC PREFIX: a scene that only includes INC and uses its macros must parse and
# render a tiny image without any warning.
pov_parse() {
  local inc=$1 p=$2 dir
  dir=$(dirname "$inc")
  cat >"$dir/parse.pov" <<POV
#version 3.7;
global_settings { assumed_gamma 1 }
#include "$(basename "$inc")"
// Looking away: the objects are parsed and built but never traced (only parsing is checked).
camera { location <0,0,-2000> look_at <0,0,-4000> }
light_source { <5,5,-20> rgb 1 }
object { ${p}_Isosurface() ${p}_Texture() }
sphere { 0, 0.1 ${p}_Texture() }
POV
  (cd "$dir" && povray +W16 +H16 -D -F -V parse.pov) >"$dir/parse.log" 2>&1
  local rc=$?
  if [ $rc != 0 ] || grep -vE 'Warning Stream|Error Stream' "$dir/parse.log" | grep -qE 'Warning|Error'; then
    fail "$inc does not parse cleanly (exit $rc): $(grep -E 'Warning|Error|line' "$dir/parse.log" | grep -v Stream | head -5 | tr '\n' ' ')"
  fi
}
finish() {
  if [ "$fails" != 0 ]; then
    echo "$fails check(s) failed"
    exit 1
  fi
  echo "all checks passed"
}
