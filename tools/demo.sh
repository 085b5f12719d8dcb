#!/usr/bin/env bash
# The main job on the embedded default: simulate the built-in street-walk scene, run the offline
# estimator on it, evaluate against the ground truth and print the accuracy.
# Usage: bash tools/demo.sh [OUTDIR]   (default out/demo; DURATION=20 for a shorter run)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build}
out=${1:-$here/out/demo}
duration=${DURATION:-60}
bash "$here/tools/setup.sh"
export CYCLONEDDS_URI="file://$here/config/cyclonedds-loopback.xml"
export PATH="/usr/bin:$PATH"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j "$(nproc)" --target stlio-sim stlio-run stlio-eval
"$build/tools/sim/stlio-sim" "$out/sim" --duration "$duration" --no-benchmark
"$build/tools/run/stlio-run" "$out/sim/data.bag" --config "$here/config/sensors/vlp16.yaml" \
  --out "$out/run"
"$build/tools/eval/stlio-eval" "$out/sim" "$out/run" --plot "$out/trajectory.png" \
  --json "$out/eval.json"
echo "demo: outputs in $out (plot: $out/trajectory.png)"
