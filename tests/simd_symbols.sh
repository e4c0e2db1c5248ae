#!/bin/bash
# The per-level objects of the batch lane loops (core/src/eval/batch_{portable,avx2,avx512}.cpp)
# may define global symbols only inside their own namespace hfx::batch_<level>. A shared
# inline function compiled into one of them (e.g. std::fill_n<double*, int, double>) would
# be a weak symbol the linker keeps once for the whole program: possibly the AVX-512 copy,
# which would then crash the baseline path on CPUs without AVX-512.
# Usage: simd_symbols.sh OBJECT...   (ctest passes all of hfx_core's objects)
fails=0 checked=0
objects=()
for arg in "$@"; do  # ctest may pass the object list as one ;-separated word
  IFS=';' read -ra parts <<<"$arg"
  objects+=("${parts[@]}")
done
for obj in "${objects[@]}"; do
  case "$obj" in
    *batch_portable.cpp.o) ns=batch_portable ;;
    *batch_avx2.cpp.o) ns=batch_avx2 ;;
    *batch_avx512.cpp.o) ns=batch_avx512 ;;
    *) continue ;;
  esac
  checked=$((checked + 1))
  # global definitions (text, data, weak, unique); local ones (lowercase t/d/...) are private
  bad=$(nm -C --defined-only "$obj" | awk '$2 ~ /^[TDBRWVu]$/' | grep -v " hfx::$ns::" || true)
  if [ -n "$bad" ]; then
    echo "FAIL: $obj defines global symbols outside hfx::$ns:"
    echo "$bad" | sed 's/^/    /'
    fails=$((fails + 1))
  fi
done
if [ "$checked" = 0 ]; then
  echo "FAIL: no batch level objects among the arguments"
  exit 1
fi
echo "$checked level objects checked, $fails with shared symbols"
[ "$fails" = 0 ]
