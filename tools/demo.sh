#!/usr/bin/env bash
# The main job on the embedded default: simulate the built-in street-walk scene, replay it over
# loopback DDS into the daemon (stliod), record the daemon's outputs, evaluate them against the
# ground truth and print the accuracy.
# Usage: bash tools/demo.sh [OUTDIR]   (default out/demo; DURATION=20 for a shorter run)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build}
out=${1:-$here/out/demo}
duration=${DURATION:-60}
bash "$here/tools/setup.sh"
export CYCLONEDDS_URI="file://$here/config/cyclonedds-loopback.xml"  # loopback only, always
export PATH="/usr/bin:$PATH"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j "$(nproc)" --target stlio-sim stliod stlio-replay stlio-record stlio-eval
rm -rf "$out/rec" "$out/state"
"$build/tools/sim/stlio-sim" "$out/sim" --duration "$duration" --no-benchmark

config="$here/config/demo/stliod.yaml"
domain=42
"$build/daemon/stliod" --config "$config" --state-dir "$out/state" 2> "$out/stliod.log" &
daemon=$!
"$build/tools/record/stlio-record" --out "$out/rec" --config "$here/config/sensors/vlp16.yaml" \
  --domain "$domain" 2> "$out/record.log" &
recorder=$!
trap 'kill $daemon $recorder 2> /dev/null || true' EXIT
"$build/tools/replay/stlio-replay" "$out/sim/data.bag" --fast --domain "$domain"
kill -TERM "$daemon"
wait "$daemon"
wait "$recorder"
trap - EXIT
cat "$out/stliod.log" "$out/record.log"
# The evaluator's table (its JSON line, the same figures, goes to eval.json only), then the
# accuracy in one line.
"$build/tools/eval/stlio-eval" "$out/sim" "$out/rec" --plot "$out/trajectory.png" \
  --json "$out/eval.json" > "$out/eval.txt" || { cat "$out/eval.txt"; exit 1; }
grep -v '^{' "$out/eval.txt"
echo "demo: daemon outputs in $out/rec (state files in $out/state, plot: $out/trajectory.png)"
python3 - "$out/eval.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
t, l = e.get("trajectory", {}), e.get("labels", {})
parts = []
if t.get("status") == "ok":
    parts.append(f"ATE {t['ate_m']['rmse'] * 1000:.1f} mm RMSE ({t['ate_percent_of_path']:.3f} % "
                 f"of the {t['path_length_m']:.0f} m path)")
if l.get("status") == "ok":
    parts.append(f"dynamic points SA {l['sa'] * 100:.1f} % DA {l['da'] * 100:.1f} % "
                 f"HA {l['ha'] * 100:.1f} %")
print("demo: accuracy: " + (", ".join(parts) if parts else "not evaluated (see the table above)"))
PY
