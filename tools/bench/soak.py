#!/usr/bin/env python3
"""Soak benchmark: stliod fed by stlio-replay for a long sequence over loopback DDS.

stlio-sim once into OUT/sim (its gt_labels.bag is deleted: not needed, and large), then one run
of stliod (input RELIABLE) and stlio-replay at --rate x real time, sampling stliod's resident
memory (VmRSS) every --sample s. At the end: SIGTERM to the daemon, which logs its counters.
Prints the RSS after the warm-up and at the end, the growth after the warm-up, and the scan
accounting: every cloud the replay published is received by the daemon, and every received scan
is published (processed, or refused by the input checks, each with its labels) or counted as
dropped. Writes every figure, and the RSS series, to OUT/soak.json. See tools/bench/README.md.
"""
import argparse
import json
import os
import re
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import ablation as ab  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def parse_args(argv):
    p = argparse.ArgumentParser(description="stliod soak: memory and scan accounting over a long "
                                            "replay (see tools/bench/README.md).")
    p.add_argument("--out", default="out/soak", help="output folder (default: %(default)s)")
    p.add_argument("--build", default="build", help="CMake build folder (default: build)")
    p.add_argument("--scenario", default="street_walk", help="library scenario (default: %(default)s)")
    p.add_argument("--sensor", default="vlp16", help="sensor model (default: %(default)s)")
    p.add_argument("--duration", type=float, default=1800.0,
                   help="simulated seconds (default: %(default)s)")
    p.add_argument("--rate", type=float, default=2.0, help="x real time (default: %(default)s)")
    p.add_argument("--warmup", type=float, default=0.2,
                   help="share of the run before the RSS reference is taken (default: %(default)s)")
    p.add_argument("--sample", type=float, default=5.0, help="s between RSS samples")
    p.add_argument("--domain", type=int, default=78, help="DDS domain (default: %(default)s)")
    p.add_argument("--snapshot-period", type=float, default=None,
                   help="stliod's snapshot_period, s (default: stliod's own)")
    p.add_argument("--memory-release-period", type=float, default=None,
                   help="stliod's memory_release_period, s of scan time (default: stliod's own)")
    args = p.parse_args(argv)
    if not 0 <= args.warmup < 1:
        p.error("--warmup must be in [0, 1)")
    if args.rate <= 0:
        p.error("--rate must be > 0 (a soak runs at a fixed rate)")
    build = Path(args.build) if Path(args.build).is_absolute() else REPO / args.build
    args.programs = {"sim": build / "tools/sim/stlio-sim", "daemon": build / "daemon/stliod",
                     "replay": build / "tools/replay/stlio-replay"}
    missing = [str(v) for v in args.programs.values() if not os.access(v, os.X_OK)]
    if missing:
        p.error("not built: " + ", ".join(missing))
    return args


def rss_mb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


def daemon_counters(log_text):
    """The figures of stliod's last 'stopped:' line (stliod_main.cpp statusLine)."""
    m = None
    for m in re.finditer(r"stopped: scans (\d+) received, (\d+) published, (\d+) dropped, "
                         r"(\d+) rejected; IMU (\d+) \((\d+) rejected\)", log_text):
        pass
    if m is None:
        return None
    keys = ["received", "published", "dropped", "rejected", "imu_received", "imu_rejected"]
    counters = dict(zip(keys, (int(v) for v in m.groups())))
    # The memory part of the same line: the process's RSS and the estimator's maps (MB).
    tail = log_text[m.end():].splitlines()[0] if log_text[m.end():] else ""
    mem = MEMORY_RE.search(tail)
    if mem:
        counters["memory_mb"] = dict(zip(MEMORY_KEYS, (int(v) for v in mem.groups())))
    return counters


MEMORY_RE = re.compile(r"memory MB: process (\d+), heap in use (\d+), long-term map (\d+), "
                       r"temporal window (\d+), static map (\d+), static map copy (\d+); "
                       r"map snapshots (\d+)")
MEMORY_KEYS = ["process", "heap_in_use", "long_term_map", "temporal_window", "static_map",
               "static_map_copy", "snapshots"]


class NotifyListener:
    """A NOTIFY_SOCKET for stliod: it sends STATUS= (its counters and memory) every 0.2 s, as it
    would to systemd. Keeps the latest memory figures."""

    def __init__(self, path):
        path.unlink(missing_ok=True)
        self.path = path
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.sock.bind(str(path))
        self.sock.settimeout(0.5)
        self.memory = None
        self.running = True
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def loop(self):
        while self.running:
            try:
                text = self.sock.recv(65536).decode(errors="replace")
            except socket.timeout:
                continue
            except OSError:
                return
            m = MEMORY_RE.search(text)
            if m:
                self.memory = dict(zip(MEMORY_KEYS, (int(v) for v in m.groups())))

    def close(self):
        self.running = False
        self.thread.join(timeout=2)
        self.sock.close()
        self.path.unlink(missing_ok=True)


def window_stat(samples, start, end, stat):
    values = [r for t, r in samples if start <= t <= end]
    return stat(values) if values else None


def percent_growth(before, after):
    return (after / before - 1) * 100 if before and after else None


def replay_counts(log_text):
    m = re.search(r"published (\d+) clouds and (\d+) IMU", log_text)
    return (int(m.group(1)), int(m.group(2))) if m else (None, None)


def main(argv):
    args = parse_args(argv)
    os.environ["CYCLONEDDS_URI"] = f"file://{REPO}/config/cyclonedds-loopback.xml"
    out = Path(args.out)
    error = ab.simulate(args, args.scenario, args.sensor, out)
    if error:
        ab.log(error)
        return 1
    (out / "sim" / "gt_labels.bag").unlink(missing_ok=True)
    logs = out / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    config = out / "stliod.yaml"
    config.write_text(f"sensor: {ab.sensor_config(args.sensor)}\n"
                      f"dds:\n  domain: {args.domain}\n  input_reliability: reliable\n"
                      "  input_depth: 1000\n" +
                      (f"snapshot_period: {args.snapshot_period!r}\n"
                       if args.snapshot_period is not None else "") +
                      (f"memory_release_period: {args.memory_release_period!r}\n"
                       if args.memory_release_period is not None else ""))
    daemon_log = logs / "stliod.log"
    notify = NotifyListener((out / "notify.sock").resolve())  # sd_notify needs an absolute path
    daemon = subprocess.Popen([str(args.programs["daemon"]), "--config", str(config),
                               "--state-dir", str(out / "state")],
                              stdout=open(daemon_log, "w"), stderr=subprocess.STDOUT,
                              env=dict(os.environ, NOTIFY_SOCKET=str(notify.path)))
    time.sleep(1.0)  # subscribed before the replay starts
    replay_log = logs / "replay.log"
    replay = subprocess.Popen([str(args.programs["replay"]), str(out / "sim" / "data.bag"),
                               "--domain", str(args.domain), "-q", "--rate", repr(args.rate)],
                              stdout=open(replay_log, "w"), stderr=subprocess.STDOUT)
    start = time.monotonic()
    series = []
    expected = args.duration / args.rate
    components = []  # [t, {component: MB}] from stliod's STATUS
    while replay.poll() is None:
        series.append([round(time.monotonic() - start, 1), rss_mb(daemon.pid)])
        components.append([series[-1][0], notify.memory])
        ab.log(f"soak: {series[-1][0]:.0f} / {expected:.0f} s, stliod RSS {series[-1][1]:.0f} MB"
               f", maps {notify.memory}")
        time.sleep(args.sample)
    replay_seconds = time.monotonic() - start
    series.append([round(replay_seconds, 1), rss_mb(daemon.pid)])
    time.sleep(2.0)  # the last scans through the pipeline
    daemon.send_signal(signal.SIGTERM)
    daemon_code = daemon.wait(timeout=300)
    notify.close()
    counters = daemon_counters(daemon_log.read_text())
    clouds, imu = replay_counts(replay_log.read_text())

    samples = [(t, r) for t, r in series if r is not None]
    # The run starts with the daemon's first scan (the replay may take half a minute to open a
    # large bag whose pages are not cached): its maps' memory turns non-zero then.
    first = next((t for t, m in components if m and m.get("long_term_map")), 0.0)
    t0 = first + args.warmup * (replay_seconds - first)
    after = [(t, r) for t, r in samples if t >= t0]
    reference = after[0][1] if after else None
    peak_after = max(r for _, r in after) if after else None
    final = samples[-1][1] if samples else None
    growth = percent_growth(reference, peak_after)
    # Less sensitive to a snapshot in transit: the median of the minute after the warm-up
    # against that of the last minute.
    first_minute = window_stat(samples, t0, t0 + 60, statistics.median)
    last_minute = window_stat(samples, replay_seconds - 60, replay_seconds, statistics.median)
    median_growth = percent_growth(first_minute, last_minute)
    # Like with like where the resident set is a sawtooth (stliod's periodic purge): the largest
    # sample of each minute, before a purge in both.
    first_max = window_stat(samples, t0, t0 + 60, max)
    last_max = window_stat(samples, replay_seconds - 60, replay_seconds, max)
    max_growth = percent_growth(first_max, last_max)
    accounted = counters is not None and clouds is not None and \
        counters["received"] == clouds and \
        counters["published"] + counters["dropped"] == counters["received"]
    result = {"scenario": args.scenario, "sensor": args.sensor, "duration_s": args.duration,
              "rate": args.rate, "replay_seconds": replay_seconds, "replay_exit": replay.returncode,
              "daemon_exit": daemon_code, "replay_clouds": clouds, "replay_imu": imu,
              "daemon": counters, "every_scan_accounted": accounted,
              "warmup_share": args.warmup, "first_scan_s": first, "warmup_end_s": t0,
              "rss_mb_after_warmup": reference,
              "rss_mb_peak_after_warmup": peak_after, "rss_mb_final": final,
              "rss_growth_after_warmup_percent": growth,
              "rss_mb_median_first_minute_after_warmup": first_minute,
              "rss_mb_median_last_minute": last_minute,
              "rss_median_growth_percent": median_growth,
              "rss_mb_max_first_minute_after_warmup": first_max, "rss_mb_max_last_minute": last_max,
              "rss_max_growth_percent": max_growth, "rss_series": series,
              "memory_mb_series": components}
    (out / "soak.json").write_text(json.dumps(result, indent=2) + "\n")
    print("| sequence | rate | wall s | clouds published | received | processed + refused "
          "| dropped | all accounted | RSS MB after warm-up | peak after | final | growth |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    c = counters or {}
    print(f"| {args.scenario} {args.sensor} {args.duration:g} s | {args.rate:g}x | "
          f"{replay_seconds:.0f} | {clouds} | {c.get('received')} | {c.get('published')} | "
          f"{c.get('dropped')} | {accounted} | {ab.fmt(reference, '.0f')} | "
          f"{ab.fmt(peak_after, '.0f')} | {ab.fmt(final, '.0f')} | {ab.fmt(growth, '.1f')} % |")
    print(f"RSS median, first minute after the warm-up {ab.fmt(first_minute, '.0f')} MB, last "
          f"minute {ab.fmt(last_minute, '.0f')} MB: {ab.fmt(median_growth, '.1f')} %")
    print(f"RSS maximum, first minute after the warm-up {ab.fmt(first_max, '.0f')} MB, last "
          f"minute {ab.fmt(last_max, '.0f')} MB: {ab.fmt(max_growth, '.1f')} %")
    def memory_text(m):  # MB figures, then the snapshot count
        mb = ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in m.items() if k != "snapshots")
        return mb + f"; map snapshots published {m.get('snapshots')}"
    warm = next((m for t, m in components if m and t >= t0), None)
    if warm:
        print("stliod after the warm-up, MB: " + memory_text(warm))
    if c.get("memory_mb"):
        print("stliod at its stop, MB: " + memory_text(c["memory_mb"]))
    return 0 if accounted and daemon_code == 0 and replay.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
