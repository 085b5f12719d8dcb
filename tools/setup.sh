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
  libreaderwriterqueue-dev libtbb-dev libcli11-dev libsystemd-dev nlohmann-json3-dev
  cyclonedds-dev cyclonedds-tools
  # recordings: ROS 1 bags without ROS, ROS 2 MCAP compression
  librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libzstd-dev liblz4-dev libbz2-dev
  # tests: an independent bag writer, plots
  catch2 python3-rosbag python3-roslz4 python3-sensor-msgs python3-nav-msgs python3-numpy
  gnuplot-nox
  # the systemd unit's check (systemd-analyze verify) and the Debian package (dpkg-shlibdeps)
  systemd dpkg-dev
)

# One dpkg-query for all packages keeps the already-installed case fast.
installed=$(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null |
  awk '$4 == "installed" { print $1 }' | sed 's/:.*//') || true
missing=()
for p in "${packages[@]}"; do
  if ! grep -qx "$p" <<<"$installed"; then missing+=("$p"); fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "stlio setup: installing ${#missing[@]} package(s): ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
