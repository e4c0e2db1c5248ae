#!/usr/bin/env bash
# oneTBB built with ThreadSanitizer, for the TSan build (scripts/sanitize.sh tsan): Debian's
# libtbb is not instrumented, so TSan cannot see the synchronisation inside it and reports
# its task hand-offs as races. This builds Debian's own source of the installed libtbb-dev
# (apt-get source, the same version and Debian patches) with -fsanitize=thread into
#
#   build-tsan/onetbb/install   (lib/libtbb.so.12, include/, lib/cmake/TBB)
#
# once: when that version is installed there already it does nothing. The source comes
# through a private apt state (a deb-src list under build-tsan/onetbb/apt), so the machine's
# apt sources are not changed and no root is needed.
set -euo pipefail
cd "$(dirname "$0")/.."

dir=${1:-build-tsan/onetbb}
version=$(dpkg-query -W -f='${source:Version}' libtbb-dev)
stamp="$dir/install/hfx-tsan-onetbb-version"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$version" ]; then
  exit 0
fi

mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
rm -rf "$dir/apt" "$dir/src" "$dir/build" "$dir/install"
mkdir -p "$dir/apt/parts" "$dir/apt/lists/partial" "$dir/apt/cache/archives/partial" "$dir/src"
. /etc/os-release
cat >"$dir/apt/parts/debian-src.sources" <<EOF
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: $VERSION_CODENAME $VERSION_CODENAME-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb-src
URIs: http://deb.debian.org/debian-security
Suites: $VERSION_CODENAME-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
apt=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$dir/apt/parts"
     -o Dir::State::Lists="$dir/apt/lists" -o Dir::Cache="$dir/apt/cache")
# As root apt downloads as the user _apt, who cannot write into the build folder.
[ "$(id -u)" -ne 0 ] || apt+=(-o APT::Sandbox::User=root)
echo "tsan_tbb.sh: fetching Debian's onetbb $version source"
apt-get "${apt[@]}" -qq update
(cd "$dir/src" && apt-get "${apt[@]}" -qq source "onetbb=$version" >/dev/null) || {
  echo "tsan_tbb.sh: apt-get source onetbb=$version failed" >&2
  exit 1
}
src=$(find "$dir/src" -mindepth 1 -maxdepth 1 -type d -name 'onetbb-*' | head -n 1)

echo "tsan_tbb.sh: building libtbb with -fsanitize=thread"
# Only libtbb (hfx and OpenVDB link nothing else of oneTBB); no tests, no IPO (oneTBB turns
# it off for TSan itself).
# (GCC warns that TSan does not see atomic_thread_fence, which oneTBB uses in a few places.)
log="$dir/build.log"
if ! { cmake -S "$src" -B "$dir/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread \
         -DTBB_TEST=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF -DCMAKE_INSTALL_PREFIX="$dir/install" \
         -DCMAKE_INSTALL_LIBDIR=lib &&
       cmake --build "$dir/build" -j2 && cmake --install "$dir/build"; } >"$log" 2>&1; then
  tail -n 40 "$log" >&2
  echo "tsan_tbb.sh: building oneTBB failed (the whole output: $log)" >&2
  exit 1
fi
rm -rf "$dir/apt" "$dir/src" "$dir/build"
echo "$version" >"$stamp"
echo "tsan_tbb.sh: oneTBB $version with TSan in $dir/install"
