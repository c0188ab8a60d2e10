#!/usr/bin/env python3
"""Systematic offsets between a traverse's LiDAR, its RTK track and the survey.

    spf frontend eval-lidar --dataset D --survey S --align --csv per_frame.csv
    tools/lidar_offsets.py per_frame.csv [--split INDEX]

`--align` moves each frame's reference pose so that the raw returns land on the surveyed
trunk/post surfaces; the CSV holds that per-frame correction (align_x, align_y, align_yaw: the
scan frame to the corrected frame) and the heading of the track. The correction of frame i,
taken to the world frame, is modelled as

    c_i = W + R(heading_i) L

W: an offset of the survey against the RTK frame (east, north; the same whatever the robot
does), L: an offset of the LiDAR against the RTK antenna in the robot frame (forward, left;
turns with the robot; a lever arm, or a latency at the near-constant speed of the traverse).
They separate because the traverse drives the corridors both ways. Solved by least squares,
for the frames up to --split (data.csv index) and after it, so each half checks the other;
the mount yaw is the median of align_yaw."""
import argparse
import csv
import math
import statistics


def solve(rows, cols):
    """Least squares for A p = b given as (row of A, b) pairs: normal equations, Gauss-Jordan."""
    n = cols
    m = [[0.0] * (n + 1) for _ in range(n)]
    for a, y in rows:
        for i in range(n):
            for j in range(n):
                m[i][j] += a[i] * a[j]
            m[i][n] += a[i] * y
    for i in range(n):
        p = max(range(i, n), key=lambda k: abs(m[k][i]))
        m[i], m[p] = m[p], m[i]
        for k in range(n):
            if k != i:
                f = m[k][i] / m[i][i]
                m[k] = [x - f * z for x, z in zip(m[k], m[i])]
    return [m[i][n] / m[i][i] for i in range(n)]


def report(name, frames):
    eqs = []
    for r in frames:
        h = float(r["heading"])
        x, y = float(r["align_x"]), float(r["align_y"])
        c, s = math.cos(h), math.sin(h)
        eqs.append(([1, 0, c, -s], c * x - s * y))
        eqs.append(([0, 1, s, c], s * x + c * y))
    p = solve(eqs, 4)
    res = [b - sum(ai * pi for ai, pi in zip(a, p)) for a, b in eqs]
    rms = math.sqrt(sum(e * e for e in res) / len(res))
    yaw = statistics.median(math.degrees(float(r["align_yaw"])) for r in frames)
    print(f"{name}: {len(frames)} frames | survey offset east {p[0]:+.3f} north {p[1]:+.3f} m | "
          f"LiDAR forward {p[2]:+.3f} left {p[3]:+.3f} m | yaw {yaw:+.2f} deg (median) | "
          f"per-frame residual {rms:.3f} m per axis")
    print(f"   eval-lidar options that apply it: --survey-shift {p[0]:.3f} {p[1]:.3f} "
          f"--lidar-forward {p[2]:.3f} --lidar-left {p[3]:.3f} --lidar-yaw {yaw:.2f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--split", type=int, default=None, help="last data.csv index of the first half")
    a = ap.parse_args()
    with open(a.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "align_x" not in rows[0]:
        raise SystemExit(f"{a.csv}: no align_x column (write it with spf frontend eval-lidar --align --csv)")
    rows = [r for r in rows if float(r["align_x"]) != 0 or float(r["align_y"]) != 0]
    if len(rows) < 4:
        raise SystemExit(f"{a.csv}: fewer than 4 aligned frames")
    report("all", rows)
    if a.split is not None:
        for name, sel in (("first half", lambda r: int(r["index"]) <= a.split),
                          ("second half", lambda r: int(r["index"]) > a.split)):
            part = [r for r in rows if sel(r)]
            if len(part) >= 4:
                report(name, part)


if __name__ == "__main__":
    main()
