#!/usr/bin/env python3
"""kiss_compare: stlio-run against KISS-ICP (stlio-kiss) on the same simulated scans, runs
interleaved, ms per scan and ATE (issue 9; see tools/bench/README.md).

Both programs decode the bag the same way and time only the odometry of each scan (stlio-run's
`total_ms`: every stage of the method; stlio-kiss: KISS-ICP's RegisterFrame). Repeats alternate
the order (A B, B A, ...) so that a slow stretch of a noisy machine falls on both.
"""
import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import ablation as ab  # noqa: E402


def parse_args(argv):
    p = argparse.ArgumentParser(description="stlio-run against KISS-ICP on the same scans "
                                            "(see tools/bench/README.md).")
    p.add_argument("--kiss", required=True,
                   help="the stlio-kiss program (built with -DSTLIO_KISS_ICP_DIR=...)")
    p.add_argument("--out", default="out/kiss", help="output folder (default: %(default)s)")
    p.add_argument("--build", default="build", help="build folder of stlio-sim, stlio-run, "
                   "stlio-eval (default: %(default)s)")
    p.add_argument("--pairs", nargs="+", default=["street_walk:vlp16"], metavar="SCENARIO:SENSOR")
    p.add_argument("--duration", type=float, default=None, help="simulated seconds")
    p.add_argument("--repeats", type=int, default=3, help="runs of each (default: %(default)s)")
    ab.add_platform_option(p)
    args = p.parse_args(argv)
    if not os.access(args.kiss, os.X_OK):
        p.error(f"--kiss {args.kiss}: not an executable")
    if args.repeats < 1:
        p.error("--repeats must be at least 1")
    args.programs = ab.find_programs(p, args.build)
    args.pairs = [tuple(text.split(":", 1)) for text in ab.split_list(args.pairs)]
    for pair in args.pairs:
        if len(pair) != 2 or not all(pair):
            p.error(f"--pairs: '{':'.join(pair)}' is not SCENARIO:SENSOR")
        for path in (ab.scenario_file(pair[0]), ab.sensor_config(pair[1])):
            if not path.is_file():
                p.error(f"--pairs {':'.join(pair)}: no {path}")
    return args


def total_ms(timing_csv):
    """Median and p95 of timing.csv's total_ms, and the rows counted (stlio-run's: the scans
    processed; stlio-kiss's: every scan)."""
    values = []
    with open(timing_csv) as f:
        header = f.readline().strip().split(",")
        for line in f:
            cells = dict(zip(header, line.strip().split(",")))
            if "state" in cells and cells["state"] not in ("tracking", "degraded"):
                continue
            values.append(float(cells["total_ms"]))
    ordered = sorted(values)
    p95 = ordered[min(len(ordered) - 1, int(0.95 * len(ordered)))] if ordered else None
    return (statistics.median(values) if values else None), p95, len(values)


def ate(args, pair_dir, run_dir, name):
    json_path = pair_dir / f"eval-{name}.json"
    ab.run_logged([args.programs["eval"], "--gt", pair_dir / "sim" / "gt.tum", "--est",
                   run_dir / "trajectory.tum", "--json", json_path],
                  pair_dir / "logs" / f"eval-{name}.log")
    return ab.dig(ab.read_json(json_path) or {}, "trajectory", "ate_m", "rmse")


def compare_pair(args, scenario, sensor):
    pair_dir = (Path(args.out) / f"{Path(scenario).stem}-{sensor}").resolve()
    failure = ab.simulate(args, scenario, sensor, pair_dir)
    if failure:
        return {"pair": f"{scenario}:{sensor}", "status": failure}
    bag = pair_dir / "sim" / "data.bag"
    config = ab.run_config(args, scenario, sensor, pair_dir)
    commands = {
        "stlio": lambda d: [args.programs["run"], bag, "--config", config, "--out", d, "--quiet"],
        "kiss": lambda d: [Path(args.kiss).resolve(), bag, "--config", config, "--out", d]}
    result = {"pair": f"{scenario}:{sensor}", "status": "ok",
              **{name: {"medians": [], "p95": [], "scans": 0} for name in commands}}
    for repeat in range(args.repeats):
        order = list(commands) if repeat % 2 == 0 else list(reversed(list(commands)))
        for name in order:
            run_dir = pair_dir / f"run-{name}"
            code, seconds = ab.run_logged(commands[name](run_dir),
                                          pair_dir / "logs" / f"{name}-{repeat}.log")
            ab.log(f"[{scenario}:{sensor}] {name} repeat {repeat + 1}/{args.repeats}: "
                   f"exit {code} in {seconds:.1f} s")
            if code != 0:
                result["status"] = f"{name} exit {code}"
                return result
            median, p95, scans = total_ms(run_dir / "timing.csv")
            result[name]["medians"].append(median)
            result[name]["p95"].append(p95)
            result[name]["scans"] = scans
            if repeat == 0:
                result[name]["ate_m"] = ate(args, pair_dir, run_dir, name)
            (run_dir / "outputs.bag").unlink(missing_ok=True)
    for name in commands:
        result[name]["median_ms"] = statistics.median(result[name]["medians"])
        result[name]["p95_ms"] = statistics.median(result[name]["p95"])
    return result


def fmt(value, spec=".2f"):
    return "n/a" if value is None else format(value, spec)


def main(argv):
    args = parse_args(argv)
    os.environ.setdefault("CYCLONEDDS_URI",
                          f"file://{ab.REPO / 'config' / 'cyclonedds-loopback.xml'}")
    start = time.monotonic()
    results = [compare_pair(args, scenario, sensor) for scenario, sensor in args.pairs]
    print("| pair | scans | stlio median / p95 ms | KISS-ICP median / p95 ms | KISS-ICP / stlio "
          "(median) | stlio medians per repeat | KISS-ICP medians per repeat | ATE m stlio | "
          "ATE m KISS-ICP |")
    print("|" + "---|" * 9)
    for r in results:
        if r["status"] != "ok":
            print(f"| {r['pair']} | failed: {r['status']} |" + " |" * 7)
            continue
        s, k = r["stlio"], r["kiss"]
        print(f"| {r['pair']} | {s['scans']} | {fmt(s['median_ms'])} / {fmt(s['p95_ms'])} | "
              f"{fmt(k['median_ms'])} / {fmt(k['p95_ms'])} | "
              f"{fmt(k['median_ms'] / s['median_ms'], '.2f')} | "
              f"{' '.join(fmt(m) for m in s['medians'])} | "
              f"{' '.join(fmt(m) for m in k['medians'])} | {fmt(s.get('ate_m'), '.4f')} | "
              f"{fmt(k.get('ate_m'), '.4f')} |")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "kiss_compare.json").write_text(json.dumps(results, indent=2) + "\n")
    ab.log(f"kiss_compare: {out / 'kiss_compare.json'}, {time.monotonic() - start:.0f} s")
    return 0 if all(r["status"] == "ok" for r in results) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
