#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds stlio (Release, with tests) and runs every test, then
# every test again under ASan + UBSan and the daemon's pipeline tests under TSan (clang builds in
# build-sanitize-*/, tools/sanitize.sh), then a short run of every fuzz target (tools/fuzz.sh,
# STLIO_FUZZ_SECONDS each, default 10; a finding fails the run).
# Usage: bash tools/test.sh            (BUILD_DIR defaults to build/)
#        STLIO_SANITIZERS=0 bash tools/test.sh   (the Release tests only: a quick local check)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build}
bash "$here/tools/setup.sh"
# DDS traffic stays on loopback in every test.
export CYCLONEDDS_URI="file://$here/config/cyclonedds-loopback.xml"
# Debian's ROS 1 Python tools (the independent bag writer) need Debian's python, not a pyenv one.
export PATH="/usr/bin:$PATH"
# ccache hits across checkouts (CI builds a fresh clone each time).
export CCACHE_BASEDIR="$here" CCACHE_NOHASHDIR=true
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSTLIO_BUILD_TESTS=ON
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
if [ "${STLIO_SANITIZERS:-1}" != 0 ]; then
  bash "$here/tools/sanitize.sh" address,undefined
  bash "$here/tools/sanitize.sh" thread
  bash "$here/tools/fuzz.sh" "${STLIO_FUZZ_SECONDS:-10}"
fi
