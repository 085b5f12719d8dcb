#!/usr/bin/env python3
"""Scenario x dynamic-mode ablation: simulate, run stlio-run in each mode, evaluate, tabulate.

For every SCENARIO:SENSOR pair: stlio-sim once into OUT/SCENARIO-SENSOR/sim (kept while its
duration and scenario file match), then per mode stlio-run into run-MODE and stlio-eval into
eval-MODE.json; logs in OUT/SCENARIO-SENSOR/logs/. Prints two markdown tables (figures, ATE
ratios against joint) and writes every figure to OUT/ablation.json. See tools/bench/README.md.
"""
import argparse
import concurrent.futures
import json
import math
import os
import re
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

try:
    import yaml
except ImportError:  # only a platform merge needs it
    yaml = None

REPO = Path(__file__).resolve().parents[2]
DEFAULT_PAIRS = ["street_walk:vlp16", "vehicle_street:os1-64", "tunnel_traffic:avia", "crowd:mid360"]
DEFAULT_MODES = ["off", "sequential", "joint"]
DIVERGED_ATE_PERCENT = 10.0  # ATE RMSE above this share of the path length: diverged
REFERENCE_MODE = "joint"  # denominator of the ratio table
RATIO_MODES = ["off", "sequential"]

PRINT_LOCK = threading.Lock()


def log(message):
    with PRINT_LOCK:
        print(message, file=sys.stderr, flush=True)


def split_list(values):
    """Accepts both `--pairs a b` and `--pairs a,b`."""
    return [item for value in values for item in value.split(",") if item]


def parse_args(argv):
    p = argparse.ArgumentParser(
        description="Scenario x dynamic-mode ablation of stlio-run (see tools/bench/README.md).")
    p.add_argument("--out", default="out/ablation", help="output folder (default: %(default)s)")
    p.add_argument("--build", default="build",
                   help="CMake build folder with stlio-sim, stlio-run, stlio-eval; relative paths "
                        "are tried from the current folder, then the repository (default: build)")
    p.add_argument("--pairs", nargs="+", default=DEFAULT_PAIRS, metavar="SCENARIO:SENSOR",
                   help="scenario (config/scenarios/NAME.yaml) and stlio-sim sensor; config "
                        "config/sensors/SENSOR.yaml (default: %(default)s)")
    p.add_argument("--modes", nargs="+", default=DEFAULT_MODES, metavar="MODE",
                   help="stlio-run --dynamic-mode values (default: %(default)s)")
    p.add_argument("--duration", type=float, default=None,
                   help="simulated seconds (default: the scenario's own duration)")
    p.add_argument("--jobs", type=int, default=1,
                   help="pairs processed in parallel (default: %(default)s)")
    add_platform_option(p)
    p.add_argument("--no-mode-flag", action="store_true",
                   help="do not pass --dynamic-mode to stlio-run (the config's mode is used)")
    args = p.parse_args(argv)
    args.pairs = split_list(args.pairs)
    args.modes = split_list(args.modes)
    if args.jobs < 1:
        p.error("--jobs must be at least 1")
    if args.duration is not None and args.duration <= 0:
        p.error("--duration must be positive")
    if len(set(args.modes)) != len(args.modes):
        p.error("--modes lists a mode twice")
    pairs = []
    for text in args.pairs:
        scenario, sep, sensor = text.partition(":")
        if not sep or not scenario or not sensor:
            p.error(f"--pairs: '{text}' is not SCENARIO:SENSOR")
        for path in (scenario_file(scenario), sensor_config(sensor)):
            if not path.is_file():
                p.error(f"--pairs {text}: no {path.relative_to(REPO)}")
        pairs.append((scenario, sensor))
    args.pairs = pairs
    args.programs = find_programs(p, args.build)
    return args


def scenario_file(scenario):
    """A library name (config/scenarios/NAME.yaml) or a path to a scenario file (*.yaml)."""
    if scenario.endswith(".yaml"):
        return Path(scenario).resolve()
    return REPO / "config" / "scenarios" / f"{scenario}.yaml"


def sensor_config(sensor):
    return REPO / "config" / "sensors" / f"{sensor}.yaml"


def add_platform_option(parser):
    parser.add_argument("--platform", choices=["auto", "none", "vehicle"], default="auto",
                        help="settings merged over the sensor config: auto = "
                             "config/platforms/vehicle.yaml for scenarios with `motion: "
                             "vehicle`, none = the sensor config as it is (default: %(default)s)")


def load_yaml(path):
    if yaml is None:
        raise SystemExit(f"reading {path} needs python3-yaml (tools/setup.sh installs it); "
                         "or --platform none")
    return yaml.safe_load(Path(path).read_text()) or {}


def scenario_platform(scenario):
    """`vehicle` when the scenario's trajectory is driven by a vehicle, else None."""
    trajectory = load_yaml(scenario_file(scenario)).get("trajectory")
    motion = trajectory.get("motion") if isinstance(trajectory, dict) else None
    return "vehicle" if motion == "vehicle" else None


def platform_of(args, scenario):
    choice = getattr(args, "platform", "auto")
    if choice == "none":
        return None
    return scenario_platform(scenario) if choice == "auto" else choice


def merge_into(tree, extra):
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(tree.get(key), dict):
            merge_into(tree[key], value)
        else:
            tree[key] = value
    return tree


def config_tree(args, scenario, sensor):
    """The sensor config as a dict, with the pair's platform settings merged over it, and a
    description of where it came from."""
    tree, what = load_yaml(sensor_config(sensor)), str(sensor_config(sensor))
    platform = platform_of(args, scenario)
    if platform is not None:
        fragment = REPO / "config" / "platforms" / f"{platform}.yaml"
        merge_into(tree, load_yaml(fragment))
        what += f" with {fragment}"
    return tree, what


def run_config(args, scenario, sensor, pair_dir, extra=None, name="config-run.yaml"):
    """The config stlio-run gets: the sensor config itself when there is nothing to merge, else
    a copy in pair_dir/name with the platform settings and `extra` (a dict) merged over it."""
    if platform_of(args, scenario) is None and not extra:
        return sensor_config(sensor)
    tree, what = config_tree(args, scenario, sensor)
    if extra:
        merge_into(tree, extra)
        what += f" and {json.dumps(extra)}"
    path = pair_dir / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"# {what}\n" + yaml.safe_dump(tree, sort_keys=False))
    return path


def find_programs(parser, build):
    candidates = [Path(build)] if Path(build).is_absolute() else [Path.cwd() / build, REPO / build]
    names = {"sim": "tools/sim/stlio-sim", "run": "tools/run/stlio-run",
             "eval": "tools/eval/stlio-eval"}
    for folder in candidates:
        programs = {key: folder / rel for key, rel in names.items()}
        if all(os.access(path, os.X_OK) for path in programs.values()):
            return programs
    parser.error(f"--build {build}: stlio-sim, stlio-run and stlio-eval not all built there "
                 "(cmake --build BUILD --target stlio-sim stlio-run stlio-eval)")
    return None


def run_logged(command, log_path):
    """Runs a command with its stdout and stderr in log_path; returns (exit code, seconds)."""
    log_path.parent.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    with open(log_path, "w") as out:
        out.write("$ " + " ".join(str(c) for c in command) + "\n")
        out.flush()
        try:
            code = subprocess.run([str(c) for c in command], stdout=out, stderr=subprocess.STDOUT,
                                  stdin=subprocess.DEVNULL).returncode
        except OSError as e:
            out.write(f"cannot start: {e}\n")
            code = -1
    return code, time.monotonic() - start


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def scenario_duration(scenario):
    """The top-level `duration:` of a scenario file, or None."""
    match = re.search(r"^duration:\s*([0-9.eE+-]+)", scenario_file(scenario).read_text(), re.M)
    return float(match.group(1)) if match else None


def simulation_is_current(sim_dir, scenario, duration, benchmark=False):
    summary = read_json(sim_dir / "sim_summary.json")
    if summary is None or not (sim_dir / "data.bag").is_file():
        return False
    if benchmark and not (sim_dir / "gt_cloud.pcd").is_file():
        return False
    # stlio-sim keeps a copy of the scenario it simulated: an edited scenario is simulated anew.
    copy = sim_dir / "scenario.yaml"
    if not copy.is_file() or copy.read_text() != scenario_file(scenario).read_text():
        return False
    wanted = duration if duration is not None else scenario_duration(scenario)
    got = summary.get("duration_s")
    return wanted is not None and got is not None and math.isclose(got, wanted, rel_tol=1e-6)


def simulate(args, scenario, sensor, pair_dir, benchmark=False):
    """benchmark: also the pcd/ frames and gt_cloud.pcd (for the static-map figures)."""
    sim_dir = pair_dir / "sim"
    if simulation_is_current(sim_dir, scenario, args.duration, benchmark):
        log(f"[{scenario}:{sensor}] sim: kept {sim_dir}")
        return None
    shutil.rmtree(sim_dir, ignore_errors=True)
    # keep_sensor: the scenario's own sensor section (e.g. an Ouster `columns` setting), which
    # --sensor would replace; `sensor` then only names the config of stlio-run.
    sensor_option = [] if getattr(args, "keep_sensor", False) else ["--sensor", sensor]
    command = [args.programs["sim"], scenario_file(scenario), sim_dir, "--quiet"] + \
        sensor_option + ([] if benchmark else ["--no-benchmark"])
    if args.duration is not None:
        command += ["--duration", repr(args.duration)]
    code, seconds = run_logged(command, pair_dir / "logs" / "sim.log")
    log(f"[{scenario}:{sensor}] sim: exit {code} in {seconds:.0f} s")
    if code != 0 or not (sim_dir / "sim_summary.json").is_file():
        return f"stlio-sim exit {code} (see {pair_dir / 'logs' / 'sim.log'})"
    return None


def dig(tree, *keys):
    for key in keys:
        if not isinstance(tree, dict) or key not in tree:
            return None
        tree = tree[key]
    return tree


def figures(run_dir, eval_json):
    """The table's figures from the run's summary.json and stlio-eval's JSON (None: absent)."""
    summary = read_json(run_dir / "summary.json") or {}
    ev = read_json(eval_json) or {}
    return {
        "path_m": dig(ev, "trajectory", "path_length_m"),
        "ate_m": dig(ev, "trajectory", "ate_m", "rmse"),
        "ate_percent_of_path": dig(ev, "trajectory", "ate_percent_of_path"),
        "end_drift_percent_of_path": dig(ev, "trajectory", "end_drift_percent_of_path"),
        "rpe_translation_percent": dig(ev, "trajectory", "rpe", "translation_percent", "mean"),
        "ms_per_scan_median": dig(summary, "timing", "ms_per_scan", "total", "median"),
        "ms_per_scan_p95": dig(summary, "timing", "ms_per_scan", "total", "p95"),
        "supported_recall": dig(ev, "labels", "supported_recall"),
        "false_exclusion": dig(ev, "labels", "false_exclusion"),
        "unreliable_share_static": dig(ev, "labels", "unreliable_share_static"),
        "unreliable_share_dynamic": dig(ev, "labels", "unreliable_share_dynamic"),
        "sa": dig(ev, "labels", "sa"),
        "da": dig(ev, "labels", "da"),
        "ha": dig(ev, "labels", "ha"),
    }


def run_mode(args, scenario, sensor, mode, pair_dir):
    run_dir = pair_dir / f"run-{mode}"
    eval_json = pair_dir / f"eval-{mode}.json"
    shutil.rmtree(run_dir, ignore_errors=True)  # never report a previous run's figures
    logs = [pair_dir / "logs" / f"{step}-{mode}.log" for step in ("run", "eval")]
    for stale in [eval_json] + logs:
        if stale.exists():
            stale.unlink()
    result = {"scenario": scenario, "sensor": sensor, "mode": mode, "status": "failed",
              "reason": "", "run_dir": str(run_dir), "eval_json": str(eval_json)}
    command = [args.programs["run"], pair_dir / "sim" / "data.bag", "--config",
               run_config(args, scenario, sensor, pair_dir), "--out", run_dir, "--quiet"]
    if not args.no_mode_flag:
        command += ["--dynamic-mode", mode]
    code, seconds = run_logged(command, pair_dir / "logs" / f"run-{mode}.log")
    result["run_seconds"] = seconds
    log(f"[{scenario}:{sensor}] run {mode}: exit {code} in {seconds:.0f} s")
    if code != 0 or not (run_dir / "trajectory.tum").is_file():
        result["reason"] = f"stlio-run exit {code}" if code != 0 else "no trajectory.tum"
        result.update(figures(run_dir, eval_json))
        return result
    code, _ = run_logged([args.programs["eval"], pair_dir / "sim", run_dir, "--json", eval_json],
                         pair_dir / "logs" / f"eval-{mode}.log")
    result.update(figures(run_dir, eval_json))
    status = dig(read_json(eval_json) or {}, "trajectory", "status")
    if code != 0 or status != "ok" or result["ate_m"] is None:
        result["reason"] = f"stlio-eval exit {code}, trajectory {status or 'not evaluated'}"
        return result
    ate_percent = result["ate_percent_of_path"]
    diverged = ate_percent is not None and ate_percent > DIVERGED_ATE_PERCENT
    result["status"] = "diverged" if diverged else "ok"
    if diverged:
        result["reason"] = f"ATE > {DIVERGED_ATE_PERCENT:g} % of path"
    return result


def process_pair(args, scenario, sensor):
    pair_dir = args.out / f"{scenario}-{sensor}"
    failure = simulate(args, scenario, sensor, pair_dir)
    if failure:
        absent = figures(pair_dir / "none", pair_dir / "none.json")
        return [dict({"scenario": scenario, "sensor": sensor, "mode": mode, "status": "failed",
                      "reason": failure}, **absent) for mode in args.modes]
    return [run_mode(args, scenario, sensor, mode, pair_dir) for mode in args.modes]


def ratios(results, pairs):
    by_key = {(r["scenario"], r["sensor"], r["mode"]): r for r in results}
    rows = []
    for scenario, sensor in pairs:
        row = {"scenario": scenario, "sensor": sensor}
        joint = by_key.get((scenario, sensor, REFERENCE_MODE))
        for mode in RATIO_MODES:
            other = by_key.get((scenario, sensor, mode))
            value = None
            if other and joint and other["status"] != "failed" and joint["status"] != "failed":
                if joint["ate_m"]:
                    value = other["ate_m"] / joint["ate_m"]
            row[f"ate_{mode}_over_{REFERENCE_MODE}"] = value
        rows.append(row)
    return rows


def fmt(value, spec, scale=1.0):
    return "n/a" if value is None else format(value * scale, spec)


def markdown_tables(results, ratio_rows):
    lines = ["| scenario | sensor | mode | status | path m | ATE m | ATE % path | drift % | RPE % "
             "| ms/scan median | ms/scan p95 | supported recall | false exclusion | HA |",
             "|" + "---|" * 14]
    for r in results:
        if r["status"] == "failed":
            figures_text = ["-"] * 10
        else:
            figures_text = [
                fmt(r["path_m"], ".1f"), fmt(r["ate_m"], ".3f"),
                fmt(r["ate_percent_of_path"], ".2f"), fmt(r["end_drift_percent_of_path"], ".2f"),
                fmt(r["rpe_translation_percent"], ".2f"), fmt(r["ms_per_scan_median"], ".1f"),
                fmt(r["ms_per_scan_p95"], ".1f"), fmt(r["supported_recall"], ".1f", 100),
                fmt(r["false_exclusion"], ".2f", 100), fmt(r["ha"], ".1f", 100)]
        status = r["status"] + (f" ({r['reason']})" if r.get("reason") else "")
        lines.append("| " + " | ".join([r["scenario"], r["sensor"], r["mode"], status]
                                       + figures_text) + " |")
    lines += ["", "| scenario | sensor | "
              + " | ".join(f"ATE({m})/ATE({REFERENCE_MODE})" for m in RATIO_MODES) + " |",
              "|" + "---|" * (2 + len(RATIO_MODES))]
    for row in ratio_rows:
        cells = [fmt(row[f"ate_{m}_over_{REFERENCE_MODE}"], ".2f") for m in RATIO_MODES]
        lines.append("| " + " | ".join([row["scenario"], row["sensor"]] + cells) + " |")
    return "\n".join(lines)


def main(argv):
    args = parse_args(argv)
    args.out = Path(args.out).resolve()
    args.out.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("CYCLONEDDS_URI",
                          f"file://{REPO / 'config' / 'cyclonedds-loopback.xml'}")
    start = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        per_pair = list(pool.map(lambda pair: process_pair(args, *pair), args.pairs))
    results = [r for pair_results in per_pair for r in pair_results]
    ratio_rows = ratios(results, args.pairs)
    report = {
        "pairs": [f"{s}:{n}" for s, n in args.pairs],
        "modes": args.modes,
        "duration_s": args.duration,
        "mode_flag": not args.no_mode_flag,
        "diverged_ate_percent_of_path": DIVERGED_ATE_PERCENT,
        "wall_time_s": time.monotonic() - start,
        "results": results,
        "ratios": ratio_rows,
    }
    with open(args.out / "ablation.json", "w") as f:
        json.dump(report, f, indent=2)
        f.write("\n")
    print(markdown_tables(results, ratio_rows))
    log(f"ablation: {args.out / 'ablation.json'}, {report['wall_time_s']:.0f} s")
    return 1 if any(r["status"] == "failed" for r in results) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
