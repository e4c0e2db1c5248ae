#!/usr/bin/env bash
# The Debian package: `cpack -G DEB` into a temporary directory; its control fields (the
# Debian 12 runtime packages found by dpkg-shlibdeps), its file list, and the unpacked tree
# (dpkg -x, no root needed) running `hfx --version` and `hfx vdb` from /usr/bin/hfx's place.
# With HFX_TEST_APT_INSTALL=1 (CI as root on a throwaway machine) it also installs the
# package with apt-get, runs the installed hfx and purges the package again.
# usage: deb_test.sh BUILD_DIR SOURCE_DIR [CPACK]
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
cpack=${3:-cpack}
unset OCIO HFX_DATA_DIR
tmp=$(mktemp -d /tmp/hfx-deb-test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v dpkg-deb >/dev/null || { echo "SKIP: no dpkg-deb"; exit 0; }

"$cpack" --config "$build/CPackConfig.cmake" -G DEB -B "$tmp/out" >"$tmp/cpack.log" 2>&1 ||
  { cat "$tmp/cpack.log"; fail "cpack -G DEB"; }
deb=$(ls "$tmp"/out/hfx_*.deb)
depends=$(dpkg-deb --field "$deb" Depends)
echo "Depends: $depends"
names=$(echo "$depends" | tr ',' '\n' | awk '{print $1}')
for p in libopenvdb10.0 libtbb12 libopencolorio2.1 libopenmesh1 libpng16-16 libstdc++6; do
  echo "$names" | grep -qxF "$p" || fail "Depends lacks $p"
done
[ "$(dpkg-deb --field "$deb" Package)" = hfx ] || fail "package name"
dpkg-deb --contents "$deb" | awk '{print $6}' >"$tmp/files"
for f in ./usr/bin/hfx ./usr/lib/hfx/hfx-vdb-commands.so ./usr/lib/libhfx_core.so.0 ./usr/lib/libhfx.so.0 \
         ./usr/include/hfx/hfx.h ./usr/share/hfx/hfx.ocio ./usr/lib/cmake/hfx/hfxConfig.cmake \
         ./usr/lib/pkgconfig/hfx.pc; do
  grep -qx -- "$f" "$tmp/files" || grep -qx -- "$f -> .*" "$tmp/files" || fail "the package lacks $f"
done
if [ -f "$src/python/hfx/__init__.py" ]; then
  grep -q '^./usr/lib/python3/dist-packages/hfx/__init__.py$' "$tmp/files" || fail "the package lacks the Python package"
  echo "$names" | grep -qxF python3-numpy || fail "Depends lacks python3-numpy"
fi

# Unpacked anywhere, the tree runs: RUNPATHs and the module's place are relative.
dpkg -x "$deb" "$tmp/root"
hfx=$tmp/root/usr/bin/hfx
[ "$("$hfx" --version)" = "hfx 0.1.0" ] || fail "unpacked hfx --version"
"$hfx" vdb "$src/examples/drilled_block.hf" -o "$tmp/block.vdb" --res 24 >/dev/null 2>&1 || fail "unpacked hfx vdb"
[ -s "$tmp/block.vdb" ] || fail "unpacked hfx vdb wrote nothing"

if [ "${HFX_TEST_APT_INSTALL:-0}" = 1 ]; then
  if dpkg-query -W -f='${Status}' hfx 2>/dev/null | grep -q "ok installed"; then fail "a package hfx is installed already; not touching it"; fi
  apt-get install -y "$deb" >"$tmp/apt.log" 2>&1 || { cat "$tmp/apt.log"; fail "apt-get install"; }
  ok=1
  [ "$(/usr/bin/hfx --version)" = "hfx 0.1.0" ] || ok=0
  /usr/bin/hfx vdb "$src/examples/drilled_block.hf" -o "$tmp/apt.vdb" --res 24 >/dev/null 2>&1 || ok=0
  [ "$(pkg-config --modversion hfx)" = 0.1.0 ] || ok=0
  apt-get purge -y hfx >>"$tmp/apt.log" 2>&1 || fail "apt-get purge hfx"
  [ $ok = 1 ] || fail "the hfx installed by apt-get did not run"
  echo "apt-get install, run, purge: ok"
else
  echo "(set HFX_TEST_APT_INSTALL=1 to install the package with apt-get too)"
fi
echo "deb test ok"
