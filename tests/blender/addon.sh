#!/bin/bash
# The Blender add-on in real, headless Blender 3.4: install the zip into a sandboxed user
# folder, enable it, and run tests/blender/addon_checks.py inside Blender.
#   bash addon.sh HFX SRC SHARED ZIP
set -u
HFX=$1
SRC=$2
ZIP=$4
if ! command -v blender >/dev/null; then
  echo "SKIP: blender is not installed (apt-get install blender)"
  exit 77
fi
T=$(mktemp -d /tmp/hfx_blender_test.XXXXXX)
trap 'rm -rf "$T"' EXIT
export BLENDER_USER_CONFIG=$T/config BLENDER_USER_SCRIPTS=$T/scripts HOME=$T
mkdir -p "$BLENDER_USER_CONFIG" "$BLENDER_USER_SCRIPTS"
blender -b --factory-startup --python-exit-code 1 --python "$SRC/tests/blender/addon_checks.py" -- \
  "$ZIP" "$HFX" "$SRC" "$T/work" 2>&1 | grep -vE '^(Blender quit|Color management|Read prefs|Warning: Unable to open)'
exit "${PIPESTATUS[0]}"
