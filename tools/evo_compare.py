#!/usr/bin/env python3
"""Cross-checks `spf eval` against evo (evo_ape / evo_rpe) on the same TUM files.

Usage:
  evo_compare.py --spf build/apps/spf [--evo-bin DIR] [--tol 1e-6] REF.tum EST.tum [REF2 EST2 ...]
  evo_compare.py --spf build/apps/spf --synthetic OUTDIR [--seed N]   # make test files, then compare

For every pair of files it runs a set of configurations (APE raw / SE(3) / Sim(3) / planar,
translation and rotation; RPE in frames and metres, translation and rotation) through both
tools and compares every statistic (rmse, mean, median, std, min, max, sse). The sse is compared
relative to its magnitude (it grows with the number of poses); the others absolutely. Exits 1 on
any disagreement beyond the tolerance, 2 if evo is not installed.
"""

import argparse
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import zipfile

STATS = ["rmse", "mean", "median", "std", "min", "max", "sse"]

# (name, evo tool, evo args, spf eval args, path of the statistics in spf's JSON).
# "-a xy" differs by definition (evo aligns in 3D, then projects; spf projects, then aligns in
# SE(2)): it is compared only when both trajectories are planar and the 3D fit does not turn the
# plane over (R[2][2] < 0: a mirror image in the plane, which SE(2) excludes).
PLANAR_ONLY = {"APE -a xy"}
CONFIGS = [
    ("APE raw", "evo_ape", [], [], ("ape", "translation_m")),
    ("APE -a", "evo_ape", ["-a"], ["--align"], ("ape", "translation_m")),
    ("APE -a -s", "evo_ape", ["-a", "-s"], ["--align", "--correct-scale"], ("ape", "translation_m")),
    ("APE -s", "evo_ape", ["-s"], ["--correct-scale"], ("ape", "translation_m")),
    ("APE raw xy", "evo_ape", ["--project_to_plane", "xy"], ["--planar"], ("ape", "translation_m")),
    ("APE -a xy", "evo_ape", ["-a", "--project_to_plane", "xy"], ["--align", "--planar"], ("ape", "translation_m")),
    ("APE rot deg", "evo_ape", ["-r", "angle_deg"], [], ("ape", "rotation_deg")),
    ("APE t_max_diff .005", "evo_ape", ["--t_max_diff", "0.005"], ["--t-max-diff", "0.005"], ("ape", "translation_m")),
    ("APE t_offset .01", "evo_ape", ["--t_offset", "0.01", "--t_max_diff", "0.02"],
     ["--t-offset", "0.01", "--t-max-diff", "0.02"], ("ape", "translation_m")),
    ("RPE 1 f", "evo_rpe", ["--delta", "1", "-u", "f"], ["--rpe-delta", "1", "-u", "f"], ("rpe", "translation_m")),
    ("RPE 5 f", "evo_rpe", ["--delta", "5", "-u", "f"], ["--rpe-delta", "5", "-u", "f"], ("rpe", "translation_m")),
    ("RPE 1 m", "evo_rpe", ["--delta", "1", "-u", "m"], ["--rpe-delta", "1", "-u", "m"], ("rpe", "translation_m")),
    ("RPE 5 m", "evo_rpe", ["--delta", "5", "-u", "m"], ["--rpe-delta", "5", "-u", "m"], ("rpe", "translation_m")),
    ("RPE 1 m -a -s", "evo_rpe", ["--delta", "1", "-u", "m", "-a", "-s"],
     ["--rpe-delta", "1", "-u", "m", "--align", "--correct-scale"], ("rpe", "translation_m")),
    ("RPE 1 f rot deg", "evo_rpe", ["--delta", "1", "-u", "f", "-r", "angle_deg"],
     ["--rpe-delta", "1", "-u", "f"], ("rpe", "rotation_deg")),
    ("RPE 1 f xy", "evo_rpe", ["--delta", "1", "-u", "f", "--project_to_plane", "xy"],
     ["--rpe-delta", "1", "-u", "f", "--planar"], ("rpe", "translation_m")),
]


def yaw_quat(yaw):
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def write_tum(path, rows):
    with open(path, "w") as f:
        f.write("# t tx ty tz qx qy qz qw\n")
        for r in rows:
            f.write(" ".join("%.9f" % v for v in r) + "\n")


def make_synthetic(outdir, seed):
    """A serpentine ground truth (10 corridors, 2.5 m apart, 17 m rows, 3.4 Hz, heading of the
    track) and two estimates: a planar one with noise, slow drift, jittered and missing stamps
    (fewer poses than the reference), and a 3D one with altitude/tilt noise and more poses than
    the reference (it drives the association from the other side)."""
    rng = random.Random(seed)
    os.makedirs(outdir, exist_ok=True)
    pts = []
    for k in range(10):
        y = 2.5 * k + 1.25
        xs = [-4 + 0.25 * i for i in range(101)]  # 25 m per corridor incl. headland
        if k % 2:
            xs.reverse()
        pts += [(x, y) for x in xs]
        if k < 9:  # headland turn to the next corridor
            x_end = xs[-1]
            for i in range(1, 10):
                pts.append((x_end, y + 2.5 * i / 10))
    t0 = 1.0e9
    gt = []
    for i, (x, y) in enumerate(pts):
        j = min(i + 1, len(pts) - 1)
        dx, dy = pts[j][0] - pts[max(j - 1, 0)][0], pts[j][1] - pts[max(j - 1, 0)][1]
        yaw = math.atan2(dy, dx)
        gt.append((t0 + i / 3.4, x, y, 0.0) + yaw_quat(yaw))
    write_tum(os.path.join(outdir, "gt.tum"), gt)

    est = []
    bx = by = 0.0
    for r in gt:
        bx = 0.99 * bx + rng.gauss(0, 0.05)
        by = 0.99 * by + rng.gauss(0, 0.05)
        if rng.random() < 0.05:
            continue  # a dropped estimate
        t = r[0] + rng.uniform(-0.008, 0.008)  # within the default t_max_diff
        if rng.random() < 0.02:
            t = r[0] + 0.02  # too far from any reference stamp: not associated
        yaw = 2 * math.atan2(r[6], r[7]) + rng.gauss(0, 0.05)
        est.append((t, r[1] + bx + rng.gauss(0, 0.3), r[2] + by + rng.gauss(0, 0.3), 0.0) + yaw_quat(yaw))
    write_tum(os.path.join(outdir, "est_planar.tum"), est)

    est3 = []
    for r in gt:
        for dt in (0.0, 0.147):  # twice the reference rate: more poses than the reference
            roll, pitch = rng.gauss(0, 0.03), rng.gauss(0, 0.03)
            yaw = 2 * math.atan2(r[6], r[7]) + rng.gauss(0, 0.1)
            cr, sr, cp, sp, cy, sy = (math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2),
                                      math.sin(pitch / 2), math.cos(yaw / 2), math.sin(yaw / 2))
            q = (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                 cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)
            # a slightly scaled and rotated copy, so that Sim(3) alignment has work to do
            x, y = 1.02 * r[1] + 0.5, 1.02 * r[2] - 0.3
            c, s = math.cos(0.03), math.sin(0.03)
            est3.append((r[0] + dt, c * x - s * y + rng.gauss(0, 0.2), s * x + c * y + rng.gauss(0, 0.2),
                         rng.gauss(0, 0.3)) + q)
    write_tum(os.path.join(outdir, "est_3d.tum"), est3)
    return [(os.path.join(outdir, "gt.tum"), os.path.join(outdir, "est_planar.tum")),
            (os.path.join(outdir, "gt.tum"), os.path.join(outdir, "est_3d.tum"))]


def is_planar(path):
    """z = 0 and rotations about z only on every line."""
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = [float(x) for x in line.split()]
            if abs(v[3]) > 1e-12 or abs(v[4]) > 1e-12 or abs(v[5]) > 1e-12:
                return False
    return True


def run_evo(evo_bin, tool, ref, est, extra, tmp):
    out = os.path.join(tmp, "evo_result.zip")
    if os.path.exists(out):
        os.remove(out)
    cmd = [os.path.join(evo_bin, tool) if evo_bin else tool, "tum", ref, est] + extra + \
          ["--save_results", out, "--no_warnings"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with zipfile.ZipFile(out) as z:
        return json.loads(z.read("stats.json")), cmd


def run_spf(spf, ref, est, extra, tmp):
    out = os.path.join(tmp, "spf_result.json")
    cmd = [spf, "eval", "--ref", ref, "--est", est, "--json", out] + extra
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        return json.load(f), cmd


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--spf", required=True, help="path of the spf executable")
    ap.add_argument("--evo-bin", default="", help="directory of evo_ape/evo_rpe (default: PATH)")
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--synthetic", metavar="OUTDIR", help="write synthetic trajectories there and use them")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("files", nargs="*", help="REF EST [REF EST ...]")
    a = ap.parse_args()

    evo_ape = os.path.join(a.evo_bin, "evo_ape") if a.evo_bin else shutil.which("evo_ape")
    if not evo_ape or not os.path.exists(evo_ape):
        print("evo is not installed (pip install evo==1.38.1); nothing compared", file=sys.stderr)
        return 2
    pairs = make_synthetic(a.synthetic, a.seed) if a.synthetic else []
    if len(a.files) % 2:
        ap.error("files must come in REF EST pairs")
    pairs += list(zip(a.files[0::2], a.files[1::2]))
    if not pairs:
        ap.error("nothing to compare: give REF EST files or --synthetic OUTDIR")

    worst = 0.0
    failures = compared = 0
    with tempfile.TemporaryDirectory() as tmp:
        for ref, est in pairs:
            print(f"\n{ref}  vs  {est}")
            print(f"{'configuration':<20} {'n':>5} {'evo rmse':>14} {'spf rmse':>14} {'max |diff|':>11}")
            planar = is_planar(ref) and is_planar(est)
            flipped = False
            if planar:
                aligned3d, _ = run_spf(a.spf, ref, est, ["--align"], tmp)
                flipped = aligned3d["alignment"]["rotation"][2][2] < 0
            for name, tool, evo_args, spf_args, path in CONFIGS:
                if name in PLANAR_ONLY and not planar:
                    print(f"{name:<20} skipped: not planar data (the two definitions differ there)")
                    continue
                if name in PLANAR_ONLY and flipped:
                    print(f"{name:<20} skipped: the best 3D fit turns the plane over (mirror image), "
                          "which SE(2) excludes")
                    continue
                evo_stats, _ = run_evo(a.evo_bin, tool, ref, est, evo_args, tmp)
                spf_json, _ = run_spf(a.spf, ref, est, spf_args, tmp)
                spf_stats = spf_json[path[0]][path[1]]
                diff = 0.0
                for k in STATS:
                    d = abs(evo_stats[k] - spf_stats[k])
                    if k == "sse":
                        d /= max(1.0, abs(evo_stats[k]))
                    diff = max(diff, d)
                worst = max(worst, diff)
                ok = diff <= a.tol
                failures += not ok
                compared += 1
                print(f"{name:<20} {spf_stats['n']:>5} {evo_stats['rmse']:>14.9f} {spf_stats['rmse']:>14.9f} "
                      f"{diff:>11.2e} {'ok' if ok else 'DISAGREE'}")
    print(f"\n{compared} comparisons, worst difference {worst:.2e} "
          f"(tolerance {a.tol:g}): {'all agree' if failures == 0 else f'{failures} disagree'}")
    return 0 if failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
