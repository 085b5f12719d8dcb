#!/usr/bin/env bash
# Renders the pictures of the docs into docs/: the pipeline (docs/pipeline.dot, graphviz), the
# trajectory plot and the top view of the static map of a 20 s demo of its own (out/docs-demo,
# run when absent), so that the README's captions hold. graphviz and gnuplot come with setup.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
demo=$here/out/docs-demo
bash "$here/tools/setup.sh"
dot -Tpng -Gdpi=110 "$here/docs/pipeline.dot" -o "$here/docs/pipeline.png"
if [ ! -f "$demo/state/static_map.pcd" ]; then DURATION=20 bash "$here/tools/demo.sh" "$demo"; fi
cp "$demo/trajectory.png" "$here/docs/trajectory.png"
# static_map.pcd: binary, fields x y z intensity (float32); every 4th point is plenty for a view.
python3 - "$demo/state/static_map.pcd" "$demo/static_map_xyz.txt" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
start = data.index(b"DATA binary\n") + len(b"DATA binary\n")
with open(sys.argv[2], "w") as out:
    for i, (x, y, z, _) in enumerate(struct.iter_unpack("<4f", data[start:])):
        if i % 4 == 0:
            out.write(f"{x:.3f} {y:.3f} {z:.3f}\n")
PY
gnuplot <<GP
set terminal pngcairo size 1400,700 font "Helvetica,11"
set output "$here/docs/static_map.png"
set title "static map of the demo (top view, colour = height; moving people and cars removed)"
set xlabel "x [m]"; set ylabel "y [m]"; set cblabel "z [m]"
set size ratio -1
set palette rgbformulae 33,13,10
set cbrange [-1:6]
set xrange [-35:85]
set yrange [-25:30]
unset key
plot "$demo/static_map_xyz.txt" using 1:2:3 with dots palette
GP
echo "pictures.sh: docs/pipeline.png, docs/trajectory.png, docs/static_map.png"
