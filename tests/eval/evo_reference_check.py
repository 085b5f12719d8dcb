#!/usr/bin/python3
"""Cross-check of stlio-eval's trajectory figures against an independent NumPy rendering of
evo's definitions (evo/core/sync.py associate_trajectories, evo/core/geometry.py
umeyama_alignment, evo_ape --align with the translation part), written from their description:

- association: walk the trajectory with fewer poses (the estimate on a tie), take the other's
  pose of nearest time (argmin, first on ties), keep the pair when |dt| <= max_diff;
- Umeyama without scale of the estimated positions onto the ground truth (S = diag(1, 1, -1)
  when det(U) det(V) < 0);
- APE = |p_gt - (R p_est + t)|, statistics rmse / mean / median / std (population) / min / max.

Usage: evo_reference_check.py STLIO_EVAL WORK_DIR. Exit 0 on agreement, 1 on a difference,
77 (skipped) without NumPy.
"""
import json
import math
import os
import subprocess
import sys

try:
    import numpy as np
except ImportError:
    print("numpy missing: skipped")
    sys.exit(77)


def write_tum(path, rows):
    with open(path, "w") as f:
        for r in rows:
            f.write(" ".join(repr(float(v)) for v in r) + "\n")


def make_data(rng):
    # Ground truth at 20 Hz along a 3-D curve; the estimate at 10 Hz with time jitter of up to
    # 6 ms, a gap, poses outside the tolerance, rotated and shifted, with noise and a slow drift.
    gt = []
    for k in range(1200):
        t = 1.7e9 + 0.05 * k
        s = 0.01 * k
        yaw = s * 0.8
        gt.append([t, 30 * math.cos(s), 18 * math.sin(1.7 * s), 2 * math.sin(0.3 * s),
                   0, 0, math.sin(yaw / 2), math.cos(yaw / 2)])
    gt = np.array(gt)
    angle = 0.9
    rot = np.array([[math.cos(angle), -math.sin(angle), 0],
                    [math.sin(angle), math.cos(angle), 0], [0, 0, 1]])
    est = []
    for k in range(0, 1200, 2):
        if 500 <= k < 560:
            continue  # a gap
        t = gt[k, 0] + rng.uniform(-0.006, 0.006)
        if k % 97 == 0:
            t += 0.02  # outside the 10 ms tolerance
        p = rot @ gt[k, 1:4] + np.array([4.0, -7.0, 1.5])
        p = p + rng.normal(0, 0.08, 3) + 0.002 * k * np.array([1, 0.5, 0])
        est.append([t, *p, 0, 0, 0, 1])
    return gt, np.array(est)


def evo_reference(gt, est, max_diff):
    walk_gt = len(gt) < len(est)
    short, long_ = (gt, est) if walk_gt else (est, gt)
    pairs = []
    for i, t in enumerate(short[:, 0]):
        j = int(np.argmin(np.abs(long_[:, 0] - t)))
        if abs(long_[j, 0] - t) <= max_diff:
            pairs.append((i, j) if walk_gt else (j, i))
    gi = [p[0] for p in pairs]
    ei = [p[1] for p in pairs]
    x = est[ei, 1:4].T
    y = gt[gi, 1:4].T
    mx, my = x.mean(axis=1), y.mean(axis=1)
    cov = (y - my[:, None]) @ (x - mx[:, None]).T / x.shape[1]
    u, _, v = np.linalg.svd(cov)
    s = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(v) < 0:
        s[2, 2] = -1
    r = u @ s @ v
    t = my - r @ mx
    err = np.linalg.norm(y - (r @ x + t[:, None]), axis=0)
    return {
        "matched": len(pairs),
        "rmse": float(np.sqrt(np.mean(err ** 2))),
        "mean": float(np.mean(err)),
        "median": float(np.median(err)),
        "std": float(np.std(err)),
        "min": float(np.min(err)),
        "max": float(np.max(err)),
        "path": float(np.sum(np.linalg.norm(np.diff(y, axis=1), axis=0))),
    }


def main():
    program, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    gt, est = make_data(np.random.default_rng(7))
    gt_path, est_path = os.path.join(work, "gt.tum"), os.path.join(work, "est.tum")
    write_tum(gt_path, gt)
    write_tum(est_path, est)
    run = subprocess.run([program, "--gt", gt_path, "--est", est_path],
                         capture_output=True, text=True, check=False)
    if run.returncode != 0:
        print(run.stdout, run.stderr)
        return 1
    got = json.loads(run.stdout.strip().splitlines()[-1])["trajectory"]
    want = evo_reference(gt, est, 0.01)
    print("reference:", want)
    failures = []
    if got["matched"] != want["matched"]:
        failures.append(f"matched {got['matched']} != {want['matched']}")
    for key in ("rmse", "mean", "median", "std", "min", "max"):
        if not math.isclose(got["ate_m"][key], want[key], rel_tol=1e-9, abs_tol=1e-12):
            failures.append(f"{key} {got['ate_m'][key]!r} != {want[key]!r}")
    if not math.isclose(got["path_length_m"], want["path"], rel_tol=1e-9):
        failures.append(f"path {got['path_length_m']} != {want['path']}")
    for f in failures:
        print("MISMATCH", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
