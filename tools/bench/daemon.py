#!/usr/bin/env python3
"""Daemon benchmark: stliod fed by stlio-replay at given rates over loopback DDS.

For every SCENARIO:SENSOR pair: stlio-sim once into OUT/SCENARIO-SENSOR/sim, then for every
rate (x real time; 0 = flow-controlled) one run of stliod + stlio-record + stlio-replay, and
stlio-eval of the recorded folder. Prints a markdown table: scans received / published /
dropped by the daemon, latency from a cloud's arrival to its odometry's publication (p50 / p99 /
max), the largest gap between consecutive odometry stamps (continuity under drops), and ATE.
Writes every figure to OUT/daemon.json. See tools/bench/README.md.
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import ablation as ab  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def parse_args(argv):
    p = argparse.ArgumentParser(description="stliod latency and drop benchmark "
                                            "(see tools/bench/README.md).")
    p.add_argument("--out", default="out/daemon", help="output folder (default: %(default)s)")
    p.add_argument("--build", default="build", help="CMake build folder (default: build)")
    p.add_argument("--pairs", nargs="+", default=["street_walk:vlp16"], metavar="SCENARIO:SENSOR")
    p.add_argument("--rates", nargs="+", type=float, default=[1.0, 3.0],
                   help="x real time, 0 = flow-controlled (default: %(default)s)")
    p.add_argument("--duration", type=float, default=None, help="simulated seconds")
    p.add_argument("--domain", type=int, default=77, help="DDS domain (default: %(default)s)")
    p.add_argument("--settle", type=float, default=2.0,
                   help="s after the first pose before the steady latency counts: the scans "
                        "of the IMU initialisation window wait for it by design "
                        "(default: %(default)s)")
    p.add_argument("--memory-release-period", type=float, default=None,
                   help="stliod's memory_release_period, s of scan time (default: stliod's own)")
    args = p.parse_args(argv)
    build = Path(args.build) if Path(args.build).is_absolute() else REPO / args.build
    args.programs = {"sim": build / "tools/sim/stlio-sim", "eval": build / "tools/eval/stlio-eval",
                     "daemon": build / "daemon/stliod",
                     "replay": build / "tools/replay/stlio-replay",
                     "record": build / "tools/record/stlio-record"}
    missing = [str(v) for v in args.programs.values() if not os.access(v, os.X_OK)]
    if missing:
        p.error("not built: " + ", ".join(missing))
    return args


def run_rate(args, scenario, sensor, pair_dir, rate):
    tag = "fast" if rate == 0 else f"x{rate:g}"
    run_dir = pair_dir / tag
    logs = run_dir / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    config = run_dir / "stliod.yaml"
    config.write_text(f"sensor: {ab.sensor_config(sensor)}\n"
                      f"dds:\n  domain: {args.domain}\n  input_reliability: reliable\n"
                      "  input_depth: 1000\n" +
                      (f"memory_release_period: {args.memory_release_period!r}\n"
                       if args.memory_release_period is not None else ""))
    daemon = subprocess.Popen([str(args.programs["daemon"]), "--config", str(config),
                               "--state-dir", str(run_dir / "state")],
                              stdout=open(logs / "stliod.log", "w"), stderr=subprocess.STDOUT)
    recorder = subprocess.Popen([str(args.programs["record"]), "--out", str(run_dir / "rec"),
                                 "--config", str(ab.sensor_config(sensor)),
                                 "--domain", str(args.domain),
                                 "--stats", str(run_dir / "stats.json")],
                                stdout=open(logs / "record.log", "w"), stderr=subprocess.STDOUT)
    replay = [args.programs["replay"], pair_dir / "sim" / "data.bag", "--domain", args.domain,
              "-q"] + (["--fast"] if rate == 0 else ["--rate", repr(rate)])
    code, seconds = ab.run_logged(replay, logs / "replay.log")
    daemon.send_signal(signal.SIGTERM)
    daemon_code = daemon.wait(timeout=120)
    record_code = recorder.wait(timeout=120)
    ab.log(f"[{scenario}:{sensor}] {tag}: replay exit {code} in {seconds:.0f} s, "
           f"stliod exit {daemon_code}, stlio-record exit {record_code}")
    ab.run_logged([args.programs["eval"], pair_dir / "sim", run_dir / "rec", "--json",
                   run_dir / "eval.json"], logs / "eval.log")
    stats = ab.read_json(run_dir / "stats.json") or {}
    ev = ab.read_json(run_dir / "eval.json") or {}
    status = stats.get("daemon_status", {})
    rows = ab.dig(stats, "latency_per_scan", "rows") or []
    steady = sorted(ms for t, ms in rows if ms is not None and rows and t >= rows[0][0] + args.settle)
    return {"rate": rate, "replay_seconds": seconds, "replay_exit": code,
            "daemon_exit": daemon_code, "record_exit": record_code,
            "scans_received": status.get("scans_received"),
            "scans_published": status.get("scans_processed"),
            "scans_dropped": status.get("scans_dropped"),
            "latency_ms": stats.get("latency_ms"),
            "steady_latency_ms": {"scans": len(steady),
                                  "p50": steady[len(steady) // 2] if steady else None,
                                  "p99": steady[min(len(steady) - 1, int(0.99 * len(steady)))]
                                  if steady else None,
                                  "max": steady[-1] if steady else None},
            "odometry_max_gap_s": stats.get("odometry_max_gap_s"),
            "ate_m": ab.dig(ev, "trajectory", "ate_m", "rmse"),
            "ha": ab.dig(ev, "labels", "ha")}


def main(argv):
    args = parse_args(argv)
    os.environ["CYCLONEDDS_URI"] = f"file://{REPO}/config/cyclonedds-loopback.xml"
    out = Path(args.out)
    results = []
    for pair in args.pairs:
        scenario, sensor = pair.split(":")
        pair_dir = out / f"{scenario}-{sensor}"
        error = ab.simulate(args, scenario, sensor, pair_dir)
        if error:
            ab.log(error)
            continue
        for rate in args.rates:
            r = run_rate(args, scenario, sensor, pair_dir, rate)
            r["pair"] = pair
            results.append(r)
    (out / "daemon.json").write_text(json.dumps(results, indent=2) + "\n")
    print("| pair | rate | received | published | dropped | latency p50 / p99 / max ms "
          f"| after the first {args.settle:g} s with a pose | max odometry gap s | ATE m | HA |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        lat = r["latency_ms"] or {}
        st = r["steady_latency_ms"]
        rate = "flow-controlled" if r["rate"] == 0 else f"{r['rate']:g}x"
        print(f"| {r['pair']} | {rate} | {r['scans_received']} | {r['scans_published']} | "
              f"{r['scans_dropped']} | {ab.fmt(lat.get('p50'), '.1f')} / "
              f"{ab.fmt(lat.get('p99'), '.1f')} / {ab.fmt(lat.get('max'), '.1f')} | "
              f"{ab.fmt(st['p50'], '.1f')} / {ab.fmt(st['p99'], '.1f')} / "
              f"{ab.fmt(st['max'], '.1f')} | "
              f"{ab.fmt(r['odometry_max_gap_s'], '.2f')} | {ab.fmt(r['ate_m'], '.3f')} | "
              f"{ab.fmt(r['ha'], '.1f', 100)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
