#!/usr/bin/env python3
"""How much an odometry over- or under-rotates its turns, against a ground-truth track.

    tools/odom_turn_ratio.py DATASET_DIR/data.csv GT.tum [--min-turn-deg 150]

data.csv: the Riseholme layout (odom_orient_z/w per frame); GT.tum: `spf import --gt` of the same
dataset (one pose per frame, heading of the track). For every turn of the ground-truth heading
larger than --min-turn-deg (the headland U-turns), the heading change of the odometry over the
same frames is compared with the ground truth's; prints each turn and the ratio of the sums
(> 1: the odometry over-rotates). The inverse is the rotation scale that corrects it
(`spf baseline amcl --odom-rotation-scale`). Uses ground truth: a calibration, stated as such."""
import argparse
import csv
import math


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data_csv")
    ap.add_argument("gt_tum")
    ap.add_argument("--min-turn-deg", type=float, default=150.0)
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.data_csv)))
    odom = [2 * math.atan2(float(r["odom_orient_z"]), float(r["odom_orient_w"])) for r in rows]
    gt = [l.split() for l in open(a.gt_tum) if l.strip() and not l.startswith("#")]
    n = min(len(odom), len(gt))
    gx, gy = [float(l[1]) for l in gt[:n]], [float(l[2]) for l in gt[:n]]
    # cumulative heading of the odometry, and of the ground-truth track (chords of +-3 frames
    # over 0.3 m, so that standing still adds nothing)
    cum_o = [0.0]
    for i in range(1, n):
        cum_o.append(cum_o[-1] + wrap(odom[i] - odom[i - 1]))
    cum_g, last = [0.0] * n, None
    for i in range(n):
        lo, hi = max(0, i - 3), min(n - 1, i + 3)
        if i:
            cum_g[i] = cum_g[i - 1]
        if math.hypot(gx[hi] - gx[lo], gy[hi] - gy[lo]) > 0.3:
            h = math.atan2(gy[hi] - gy[lo], gx[hi] - gx[lo])
            if last is not None:
                cum_g[i] += wrap(h - last)
            last = h
    sum_o = sum_g = 0.0
    i = 0
    while i < n - 1:
        if abs(cum_g[min(n - 1, i + 10)] - cum_g[i]) > math.radians(30):
            j = i
            while j < n - 1 and abs(cum_g[min(n - 1, j + 10)] - cum_g[j]) > math.radians(10):
                j += 1
            s, e = max(0, i - 5), min(n - 1, j + 15)
            o, g = math.degrees(cum_o[e] - cum_o[s]), math.degrees(cum_g[e] - cum_g[s])
            if abs(g) >= a.min_turn_deg:
                print(f"turn frames {s:4d}-{e:4d}: odometry {o:7.1f} deg, ground truth {g:7.1f} deg, ratio {o / g:.3f}")
                sum_o, sum_g = sum_o + abs(o), sum_g + abs(g)
            i = e
        i += 1
    if sum_g == 0:
        raise SystemExit("no turn above --min-turn-deg")
    print(f"all turns: odometry / ground truth = {sum_o / sum_g:.3f}; rotation scale that corrects it: {sum_g / sum_o:.3f}")


if __name__ == "__main__":
    main()
