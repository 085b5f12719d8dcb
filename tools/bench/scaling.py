#!/usr/bin/env python3
"""Scaling report of stlio-run: ms per scan against points per scan, window length, threads and
map size, and peak memory against run length. Each part is one or more stlio-bench runs (so
every figure is a stlio-bench figure); this script makes the scenario variants, runs them and
tabulates. Markdown on stdout, every figure in OUT/scaling.json. See tools/bench/README.md.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import ablation as ab  # noqa: E402

import yaml  # noqa: E402  (python3-yaml, installed by tools/setup.sh)

BENCH = Path(__file__).resolve().parent / "stlio-bench"
BASE_SCENARIO = "street_walk"
# (stlio-sim model, Ouster columns or None, stlio-run config): about 26 k to 262 k points a scan.
SENSORS = [("vlp16", None, "vlp16"), ("os1-64", 1024, "os1-64"), ("os1-128", 512, "os1-128"),
           ("os1-128", 1024, "os1-128"), ("os1-128", 2048, "os1-128")]
WINDOWS = [0.5, 1.0, 1.5, 2.0, 3.0]


def parse_args(argv):
    p = argparse.ArgumentParser(description="Scaling report of stlio-run (tools/bench/README.md).")
    p.add_argument("--out", default="out/scaling", help="output folder (default: %(default)s)")
    p.add_argument("--build", default="build", help="build folder (default: %(default)s)")
    p.add_argument("--duration", type=float, default=20.0,
                   help="simulated seconds of the points, window and thread parts "
                        "(default: %(default)s)")
    p.add_argument("--lengths", nargs="+", type=float, default=[60.0, 120.0, 240.0],
                   help="run lengths (s, VLP-16) of the memory part (default: %(default)s)")
    p.add_argument("--repeats", type=int, default=1, help="stlio-bench --repeats (default: 1)")
    p.add_argument("--parts", nargs="+", default=["points", "window", "threads", "length"],
                   choices=["points", "window", "threads", "length"],
                   help="what to measure (default: all)")
    args = p.parse_args(argv)
    args.out = Path(args.out).resolve()
    return args


def bench(args, folder, extra):
    """One stlio-bench run; returns its bench.json (raises on failure)."""
    folder.mkdir(parents=True, exist_ok=True)
    command = [sys.executable, str(BENCH), "--out", str(folder), "--a-build", args.build,
               "--repeats", str(args.repeats)] + extra
    ab.log("$ " + " ".join(command))
    with open(folder / "bench.log", "w") as log:
        code = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT).returncode
    report = ab.read_json(folder / "bench.json")
    if code != 0 or report is None:
        raise SystemExit(f"scaling: stlio-bench failed (exit {code}), see {folder / 'bench.log'}")
    return report


def scenario_variant(args, model, columns):
    base = yaml.safe_load(ab.scenario_file(BASE_SCENARIO).read_text())
    base["sensor"] = {"model": model} | ({"columns": columns} if columns else {})
    name = f"{BASE_SCENARIO}-{model}" + (f"-{columns}" if columns else "")
    path = args.out / "scenarios" / f"{name}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    text = f"# {BASE_SCENARIO} seen by {model}" + (f" at {columns} columns" if columns else "")
    path.write_text(text + " (tools/bench/scaling.py)\n" + yaml.safe_dump(base, sort_keys=False))
    return path


def total(variant, stage="total"):
    return ab.dig(variant, "stages_ms", stage, "median")


def points_part(args):
    pairs = [f"{scenario_variant(args, model, cols)}:{config}" for model, cols, config in SENSORS]
    report = bench(args, args.out / "points",
                   ["--keep-sensor", "--duration", repr(args.duration), "--pairs"] + pairs)
    rows = []
    for pair, (model, cols, _) in zip(report["pairs"], SENSORS):
        v = pair["variants"][0]
        rows.append({"sensor": model + (f" x{cols}" if cols else ""),
                     "points": v["points_median"], "total_ms": total(v),
                     "p95_ms": ab.dig(v, "stages_ms", "total", "p95"),
                     "stages_ms": {s: total(v, s) for s in v["stages_ms"]},
                     "peak_rss_mb": v["peak_rss_mb"],
                     "ms_per_10k_points": 1e4 * total(v) / v["points_median"]})
    return rows


def window_part(args):
    rows = []
    for w in WINDOWS:
        report = bench(args, args.out / "window",
                       ["--duration", repr(args.duration), "--pairs", "street_walk:vlp16",
                        "--a-set", f"dynamic.window_seconds={w}", "--eval"])
        v = report["pairs"][0]["variants"][0]
        rows.append({"window_s": w, "total_ms": total(v), "stability_ms": total(v, "stability"),
                     "map_update_ms": total(v, "map_update"), "peak_rss_mb": v["peak_rss_mb"],
                     "ate_m": v.get("ate_m"), "ha": v.get("ha")})
    return rows


def threads_part(args):
    report = bench(args, args.out / "threads",
                   ["--duration", repr(args.duration), "--pairs", "street_walk:vlp16",
                    "--a-args", "--threads 1", "--a-name", "1 thread",
                    "--b-args", f"--threads {os.cpu_count()}",
                    "--b-name", f"{os.cpu_count()} threads"])
    a, b = report["pairs"][0]["variants"]
    return [{"threads": 1, "stages_ms": {s: total(a, s) for s in a["stages_ms"]}},
            {"threads": os.cpu_count(), "stages_ms": {s: total(b, s) for s in b["stages_ms"]}}]


def map_size_rows(run_dir, bins=4):
    """total ms median per stretch of a run, with the static map's size at its end."""
    rows = []
    with open(run_dir / "timing.csv") as f:
        header = f.readline().strip().split(",")
        for line in f:
            cells = dict(zip(header, line.strip().split(",")))
            if cells.get("state") in ("tracking", "degraded"):
                rows.append((float(cells["total_ms"]), int(cells["map_points"])))
    out = []
    for k in range(bins):
        part = rows[k * len(rows) // bins:(k + 1) * len(rows) // bins]
        if part:
            out.append({"stretch": f"{k + 1}/{bins}", "map_points": part[-1][1],
                        "total_ms": statistics.median(t for t, _ in part)})
    return out


def length_part(args):
    rows = []
    for length in args.lengths:
        folder = args.out / f"length-{length:g}"
        report = bench(args, folder, ["--duration", repr(length), "--pairs", "street_walk:vlp16"])
        v = report["pairs"][0]["variants"][0]
        rows.append({"length_s": length, "peak_rss_mb": v["peak_rss_mb"], "total_ms": total(v),
                     "by_stretch": map_size_rows(folder / "street_walk-vlp16" / "run-a")})
    return rows


def fmt(value, spec=".2f"):
    return "n/a" if value is None else format(value, spec)


def tables(result):
    lines = []
    if "points" in result:
        lines += ["### ms per scan against points per scan (street_walk)", "",
                  "| sensor | points/scan | total median | p95 | ms per 10 k points | undistort "
                  "| downsample | stability | registration | map_update | mapping | peak RSS MB |",
                  "|" + "---|" * 12]
        for r in result["points"]:
            st = r["stages_ms"]
            lines.append("| " + " | ".join(
                [r["sensor"], fmt(r["points"], ".0f"), fmt(r["total_ms"]), fmt(r["p95_ms"]),
                 fmt(r["ms_per_10k_points"])] +
                [fmt(st.get(s)) for s in ("undistort", "downsample", "stability", "registration",
                                          "map_update", "mapping")] +
                [fmt(r["peak_rss_mb"], ".0f")]) + " |")
        lines.append("")
    if "window" in result:
        lines += ["### against the window length (street_walk:vlp16)", "",
                  "| window s | total median | stability | map_update | peak RSS MB | ATE m "
                  "| HA % |", "|" + "---|" * 7]
        for r in result["window"]:
            ha = r["ha"]
            lines.append("| " + " | ".join(
                [fmt(r["window_s"], "g"), fmt(r["total_ms"]), fmt(r["stability_ms"]),
                 fmt(r["map_update_ms"]), fmt(r["peak_rss_mb"], ".0f"), fmt(r["ate_m"], ".4f"),
                 fmt(None if ha is None else 100 * ha, ".1f")]) + " |")
        lines.append("")
    if "threads" in result:
        one, many = result["threads"]
        lines += ["### threads (street_walk:vlp16)", "",
                  f"| stage | 1 thread | {many['threads']} threads | speed-up |", "|---|---|---|---|"]
        for s, t1 in one["stages_ms"].items():
            tn = many["stages_ms"].get(s)
            lines.append(f"| {s} | {fmt(t1)} | {fmt(tn)} | "
                         f"{fmt(t1 / tn if t1 and tn else None)} |")
        lines.append("")
    if "length" in result:
        lines += ["### memory and time against run length (street_walk:vlp16)", "",
                  "| run s | peak RSS MB | total median | per quarter of the run: map points "
                  "-> total median ms |", "|---|---|---|---|"]
        for r in result["length"]:
            stretches = ", ".join(f"{s['map_points']} -> {s['total_ms']:.2f}"
                                  for s in r["by_stretch"])
            lines.append(f"| {r['length_s']:g} | {fmt(r['peak_rss_mb'], '.0f')} | "
                         f"{fmt(r['total_ms'])} | {stretches} |")
    return "\n".join(lines)


def main(argv):
    args = parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    parts = {"points": points_part, "window": window_part, "threads": threads_part,
             "length": length_part}
    result = {"duration_s": args.duration, "repeats": args.repeats}
    for name in args.parts:
        result[name] = parts[name](args)
        (args.out / "scaling.json").write_text(json.dumps(result, indent=2) + "\n")
    print(tables(result))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
