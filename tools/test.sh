#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds stlio (Release, with tests) and runs every test.
# Usage: bash tools/test.sh            (BUILD_DIR defaults to build/)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build}
bash "$here/tools/setup.sh"
# DDS traffic stays on loopback in every test.
export CYCLONEDDS_URI="file://$here/config/cyclonedds-loopback.xml"
# Debian's ROS 1 Python tools (the independent bag writer) need Debian's python, not a pyenv one.
export PATH="/usr/bin:$PATH"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSTLIO_BUILD_TESTS=ON
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
