#!/usr/bin/env python3
"""Mapping benchmark: dynamic-point labels and the static map, with ground-truth and estimated
poses, with and without the spatial consistency check (SCC), and the mapping stage's ms per scan.

For every SCENARIO:SENSOR pair: stlio-sim once (with the benchmark frames) into
OUT/SCENARIO-SENSOR/sim, then four runs of stlio-run: `gt` (--poses sim/gt.tum) and `joint`
(the estimator), each with the sensor config as it is (`scc`) and with `consistency.enabled:
false` (`noscc`), each evaluated by stlio-eval. Prints a markdown table and writes every figure
to OUT/mapping.json. Shares its helpers with ablation.py; see tools/bench/README.md.
"""
import argparse
import json
import os
import shutil
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import ablation as ab  # noqa: E402

DEFAULT_PAIRS = ["street_walk:vlp16", "vehicle_street:os1-128", "tunnel_traffic:avia",
                 "crowd:mid360"]
VARIANTS = [("gt", "scc"), ("gt", "noscc"), ("joint", "scc"), ("joint", "noscc")]


def parse_args(argv):
    p = argparse.ArgumentParser(description="Mapping benchmark of stlio-run "
                                            "(see tools/bench/README.md).")
    p.add_argument("--out", default="out/mapping", help="output folder (default: %(default)s)")
    p.add_argument("--build", default="build", help="CMake build folder (default: build)")
    p.add_argument("--pairs", nargs="+", default=DEFAULT_PAIRS, metavar="SCENARIO:SENSOR",
                   help="(default: %(default)s)")
    p.add_argument("--duration", type=float, default=None,
                   help="simulated seconds (default: the scenario's own duration)")
    ab.add_platform_option(p)
    p.add_argument("--keep-bags", action="store_true",
                   help="keep each run's outputs.bag (large: removed once evaluated by default)")
    args = p.parse_args(argv)
    if args.duration is not None and args.duration <= 0:
        p.error("--duration must be positive")
    pairs = []
    for text in ab.split_list(args.pairs):
        scenario, sep, sensor = text.partition(":")
        if not sep or not scenario or not sensor:
            p.error(f"--pairs: '{text}' is not SCENARIO:SENSOR")
        for path in (ab.scenario_file(scenario), ab.sensor_config(sensor)):
            if not path.is_file():
                p.error(f"--pairs {text}: no {path.relative_to(ab.REPO)}")
        pairs.append((scenario, sensor))
    args.pairs = pairs
    args.programs = ab.find_programs(p, args.build)
    return args


def run_variant(args, scenario, sensor, poses, scc, pair_dir):
    name = f"{poses}-{scc}"
    run_dir, eval_json = pair_dir / f"run-{name}", pair_dir / f"eval-{name}.json"
    shutil.rmtree(run_dir, ignore_errors=True)
    if eval_json.exists():
        eval_json.unlink()
    if scc == "noscc":
        config = ab.run_config(args, scenario, sensor, pair_dir,
                               extra={"consistency": {"enabled": False}}, name="config-noscc.yaml")
    else:
        config = ab.run_config(args, scenario, sensor, pair_dir)
    command = [args.programs["run"], pair_dir / "sim" / "data.bag", "--config", config,
               "--out", run_dir, "--quiet", "--dynamic-mode", "joint"]
    if poses == "gt":
        command += ["--poses", pair_dir / "sim" / "gt.tum"]
    code, seconds = ab.run_logged(command, pair_dir / "logs" / f"run-{name}.log")
    ab.log(f"[{scenario}:{sensor}] run {name}: exit {code} in {seconds:.0f} s")
    result = {"scenario": scenario, "sensor": sensor, "poses": poses, "scc": scc,
              "status": "failed", "run_seconds": seconds}
    if code == 0:
        code, _ = ab.run_logged([args.programs["eval"], pair_dir / "sim", run_dir, "--json",
                                 eval_json], pair_dir / "logs" / f"eval-{name}.json.log")
        result["status"] = "ok" if code == 0 else f"stlio-eval exit {code}"
    else:
        result["status"] = f"stlio-run exit {code}"
    if not args.keep_bags and (run_dir / "outputs.bag").exists():
        (run_dir / "outputs.bag").unlink()
    summary = ab.read_json(run_dir / "summary.json") or {}
    ev = ab.read_json(eval_json) or {}
    result.update({
        "ate_percent_of_path": ab.dig(ev, "trajectory", "ate_percent_of_path"),
        "sa": ab.dig(ev, "labels", "sa"), "da": ab.dig(ev, "labels", "da"),
        "ha": ab.dig(ev, "labels", "ha"),
        "map_sa": ab.dig(ev, "map", "sa"), "map_da": ab.dig(ev, "map", "da"),
        "map_ha": ab.dig(ev, "map", "ha"), "map_alignment": ab.dig(ev, "map", "alignment"),
        "map_points": ab.dig(summary, "static_map", "points"),
        "replica_identical": ab.dig(summary, "static_map", "replica_identical"),
        "mapping_ms_median": ab.dig(summary, "timing", "ms_per_scan", "mapping", "median"),
        "mapping_ms_p95": ab.dig(summary, "timing", "ms_per_scan", "mapping", "p95"),
        "total_ms_median": ab.dig(summary, "timing", "ms_per_scan", "total", "median"),
    })
    return result


def table(results):
    lines = ["| scenario | sensor | poses | SCC | status | ATE % | SA | DA | HA | map SA | map DA "
             "| map HA | replica | mapping ms median | p95 | total ms median |",
             "|" + "---|" * 16]
    for r in results:
        pct = [ab.fmt(r[k], ".1f", 100) for k in ("sa", "da", "ha", "map_sa", "map_da", "map_ha")]
        lines.append("| " + " | ".join(
            [r["scenario"], r["sensor"], r["poses"], r["scc"], r["status"],
             ab.fmt(r["ate_percent_of_path"], ".3f")] + pct +
            [str(r["replica_identical"]), ab.fmt(r["mapping_ms_median"], ".2f"),
             ab.fmt(r["mapping_ms_p95"], ".2f"), ab.fmt(r["total_ms_median"], ".1f")]) + " |")
    return "\n".join(lines)


def main(argv):
    args = parse_args(argv)
    args.out = Path(args.out).resolve()
    args.out.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("CYCLONEDDS_URI",
                          f"file://{ab.REPO / 'config' / 'cyclonedds-loopback.xml'}")
    start = time.monotonic()
    results = []
    for scenario, sensor in args.pairs:
        pair_dir = args.out / f"{scenario}-{sensor}"
        failure = ab.simulate(args, scenario, sensor, pair_dir, benchmark=True)
        for poses, scc in VARIANTS:
            if failure:
                results.append({"scenario": scenario, "sensor": sensor, "poses": poses,
                                "scc": scc, "status": failure})
                continue
            results.append(run_variant(args, scenario, sensor, poses, scc, pair_dir))
    for r in results:
        for key in ("ate_percent_of_path", "sa", "da", "ha", "map_sa", "map_da", "map_ha",
                    "replica_identical", "mapping_ms_median", "mapping_ms_p95",
                    "total_ms_median"):
            r.setdefault(key, None)
    report = {"pairs": [f"{s}:{n}" for s, n in args.pairs], "duration_s": args.duration,
              "wall_time_s": time.monotonic() - start, "results": results}
    with open(args.out / "mapping.json", "w") as f:
        json.dump(report, f, indent=2)
        f.write("\n")
    print(table(results))
    ab.log(f"mapping: {args.out / 'mapping.json'}, {report['wall_time_s']:.0f} s")
    return 0 if all(r["status"] == "ok" for r in results) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
