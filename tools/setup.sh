#!/usr/bin/env bash
# Installs every Debian 12 package stlio needs to build, test and run.
# Idempotent: when everything is installed it only checks and returns in a fraction of a second.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config ccache git
  # sanitizer builds (tools/sanitize.sh) and fuzzing: clang with its runtimes
  clang libclang-rt-14-dev
  # core and daemon libraries
  libeigen3-dev libpcl-dev libyaml-cpp-dev libspdlog-dev libfmt-dev robin-map-dev
  libreaderwriterqueue-dev libtbb-dev libcli11-dev libsystemd-dev nlohmann-json3-dev libjemalloc-dev
  cyclonedds-dev cyclonedds-tools
  # recordings: ROS 1 bags without ROS, ROS 2 MCAP compression
  librosbag-storage-dev libroslz4-dev libsensor-msgs-dev libnav-msgs-dev libzstd-dev liblz4-dev libbz2-dev
  libsqlite3-dev
  # tests: an independent bag writer, plots
  catch2 python3-rosbag python3-roslz4 python3-sensor-msgs python3-nav-msgs python3-numpy
  gnuplot-nox
  # the systemd unit's check (systemd-analyze verify) and the Debian package (dpkg-shlibdeps)
  systemd dpkg-dev
  # the docs' pictures (tools/docs/pictures.sh)
  graphviz
  # benchmarks and profiles (tools/bench: stlio-bench's config overrides; perf for the hot paths)
  python3-yaml linux-perf
)

# One dpkg-query for all packages keeps the already-installed case fast.
installed=$(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null |
  awk '$4 == "installed" { print $1 }' | sed 's/:.*//') || true
missing=()
for p in "${packages[@]}"; do
  if ! grep -qx "$p" <<<"$installed"; then missing+=("$p"); fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "stlio setup: installing ${#missing[@]} package(s): ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The independent ROS 2 bag writer of the tests (tests/fixtures/ros2bag: @mcap/core,
# @foxglove/rosmsg2-serialization, better-sqlite3, from the npm registry, pinned by its
# package-lock.json). Installed once per lock file into a cache outside the work tree and linked
# in, so a fresh clone (CI) does not rebuild better-sqlite3 every time.
fixture="$(cd "$(dirname "$0")/.." && pwd)/tests/fixtures/ros2bag"
if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
  echo "stlio setup: installing nodejs and npm (the tests' ROS 2 bag writer)"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nodejs npm
fi
lock_hash=$(sha256sum "$fixture/package-lock.json" | cut -c1-16)
cache="${XDG_CACHE_HOME:-$HOME/.cache}/stlio/ros2bag-writer-$lock_hash"
if [ ! -f "$cache/node_modules/.stlio-complete" ]; then
  echo "stlio setup: installing the tests' ROS 2 bag writer (npm ci, about 2 min) into $cache"
  rm -rf "$cache"
  mkdir -p "$cache"
  cp "$fixture/package.json" "$fixture/package-lock.json" "$cache/"
  (cd "$cache" && npm ci --no-audit --no-fund --loglevel=error)
  touch "$cache/node_modules/.stlio-complete"
fi
if [ "$(readlink "$fixture/node_modules" 2> /dev/null)" != "$cache/node_modules" ]; then
  rm -rf "$fixture/node_modules"
  ln -s "$cache/node_modules" "$fixture/node_modules"
fi
