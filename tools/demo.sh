#!/usr/bin/env bash
# The main job on the embedded default: simulate the built-in street-walk scene, estimate the
# trajectory, evaluate it against the ground truth and print the accuracy.
# Until the estimator lands (issue 3) the estimate is the IMU-only dead-reckoning baseline.
# Usage: bash tools/demo.sh [OUTDIR]   (default out/demo; DURATION=60 for the full minute)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build}
out=${1:-$here/out/demo}
duration=${DURATION:-20}
bash "$here/tools/setup.sh"
export CYCLONEDDS_URI="file://$here/config/cyclonedds-loopback.xml"
export PATH="/usr/bin:$PATH"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j "$(nproc)" --target stlio-sim stlio-deadreckon stlio-eval
mkdir -p "$out/run"
"$build/tools/sim/stlio-sim" "$out/sim" --duration "$duration"
"$build/tools/baseline/stlio-deadreckon" "$out/sim/data.bag" --out "$out/run/trajectory.tum"
"$build/tools/eval/stlio-eval" --gt "$out/sim/gt.tum" --est "$out/run/trajectory.tum" \
  --plot "$out/trajectory.png" --json "$out/eval.json"
echo "demo: outputs in $out (plot: $out/trajectory.png)"
