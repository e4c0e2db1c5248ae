#!/bin/bash
# The same bake through the command line and through the C API (the Python package over
# libhfx.so), interleaved: the cost of the host API against `hfx vdb`.
#   bench/host_api_bench.sh [RUNS] [RES]      (default 5 runs, Fig. 8 at --res 256)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-5}
res=${2:-256}
model=$root/examples/paper_fig8_textured_union.hf
T=$(mktemp -d /tmp/hfx_host_bench.XXXXXX)
trap 'rm -rf "$T"' EXIT
cat >"$T/bake.py" <<'PY'
import sys, time
t0 = time.perf_counter()
import hfx
ev = hfx.load(sys.argv[1]).compile()
t1 = time.perf_counter()
hfx.bake_vdb(ev, sys.argv[2], res=int(sys.argv[3]))
t2 = time.perf_counter()
print(f"{(t1 - t0) * 1000:.0f} {(t2 - t1) * 1000:.0f}")
PY
printf '%-4s %14s %18s %16s %16s\n' run cli_process_ms python_process_ms py_import_load_ms py_bake_call_ms
for i in $(seq "$runs"); do
  s=$(date +%s%N); "$root/build/hfx" vdb "$model" -o "$T/cli.vdb" --res "$res" --quiet 2>/dev/null; e=$(date +%s%N)
  s2=$(date +%s%N)
  read -r load bake < <(PYTHONPATH=$root/python HFX_LIBRARY=$root/build/libhfx.so /usr/bin/python3 "$T/bake.py" "$model" "$T/py.vdb" "$res")
  e2=$(date +%s%N)
  printf '%-4s %14s %18s %16s %16s\n' "$i" $(((e - s) / 1000000)) $(((e2 - s2) / 1000000)) "$load" "$bake"
done
