#!/usr/bin/env bash
# The core's layers point one way (docs/architecture.md, "Layers"): a folder of core/src may
# include the internal headers of the folders below it only. ir/ (the tape, the op table,
# the op kernels, the call-operand decoder, the emitter) is the bottom; everything above uses it.
#   usage: tests/layers.sh SOURCE_DIR
set -euo pipefail
src=${1:?usage: layers.sh SOURCE_DIR}/core/src

declare -A allowed=(
  [ir]=""
  [library]="ir"
  [lang]="ir"
  [eval]="ir library"
  [compile]="ir library lang"
  [sample]="ir library eval"
  [io]="ir eval"
)

status=0
for dir in "$src"/*/; do
  layer=$(basename "$dir")
  if [[ ! -v allowed[$layer] ]]; then
    echo "layers.sh: core/src/$layer/ is not in the layer table; add it with the layers it may use"
    status=1
    continue
  fi
  while IFS= read -r hit; do
    file=${hit%%:*}
    rest=${hit#*:}
    line=${rest%%:*}
    target=$(sed -E 's/.*#include "([^"]*)".*/\1/' <<<"$rest")
    case "$target" in
      ../*) echo "${file#"$src"/}:$line: includes '$target' by a relative path; name the layer (\"ir/...\")"; status=1 ;;
      */*)
        used=${target%%/*}
        [[ -v allowed[$used] ]] || continue  # hfx/ public headers and libraries
        if [[ "$used" != "$layer" && " ${allowed[$layer]} " != *" $used "* ]]; then
          echo "core/src/${file#"$src"/}:$line: $layer/ includes $target, but $layer/ may use only: ${allowed[$layer]:-nothing}"
          status=1
        fi ;;
    esac
  done < <(grep -rnE '^#include "[^"]+"' "$dir" || true)
done
[ $status -eq 0 ] && echo "layers.sh: every include of core/src points down ($(ls -d "$src"/*/ | wc -l) layers)"
exit $status
