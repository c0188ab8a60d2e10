#!/usr/bin/env python3
"""The trajectory of MRPT's stock pf-localization app as a TUM file, for `spf eval`.

The app writes no trajectory. Its particle dumps (particles/particles_NNNNN.txt: "x y yaw
log_weight" per particle, every 10 steps) give the weighted mean at step NNNNN; with --log (the
app's standard output) the "PDF estimation" line of every step is used instead. Step k of the
app is frame k of the semantic rawlog (the app does not filter at step 0: that line is the
initial distribution), so the stamps come from the trajectory of the `spf localize` run that
exported the rawlog (one row per frame). Standard library only.

    scripts/stock_app_trajectory.py OUT/pf-localization-out_000_0002000 \
        --stamps OUT/trajectory.tum -o OUT/stock.tum [--log OUT/stock.log]
    spf eval --ref gt.tum --est OUT/stock.tum --map MAP [--csv errors.csv]
"""
import argparse
import math
import os
import re
import sys

DUMP = re.compile(r"particles_(\d+)\.txt$")
PDF = re.compile(r"PDF estimation: \(([-+\d.eE]+),([-+\d.eE]+),([-+\d.eE]+)deg\)")


def fail(msg):
    sys.exit("error: " + msg)


def read_stamps(path):
    stamps = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if not line.strip() or line.startswith("#"):
                continue
            try:
                stamps.append(float(line.split()[0]))
            except ValueError:
                fail(f"{path}:{n}: not a TUM row")
    return stamps


def weighted_mean(path):
    """(x, y, yaw) of a dump, weights normalised in log space; yaw is the circular mean."""
    rows = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if not line.strip() or line[0] in "%#":
                continue
            v = line.split()
            try:
                rows.append(tuple(float(x) for x in v[:4]))
            except ValueError:
                fail(f"{path}:{n}: expected 'x y yaw log_weight'")
            if len(v) < 4:
                fail(f"{path}:{n}: expected 'x y yaw log_weight'")
    if not rows:
        fail(f"{path}: no particles")
    top = max(r[3] for r in rows)
    w = [math.exp(r[3] - top) for r in rows]
    s = sum(w)
    x = sum(wi * r[0] for wi, r in zip(w, rows)) / s
    y = sum(wi * r[1] for wi, r in zip(w, rows)) / s
    c = sum(wi * math.cos(r[2]) for wi, r in zip(w, rows))
    sn = sum(wi * math.sin(r[2]) for wi, r in zip(w, rows))
    return x, y, math.atan2(sn, c)


def from_dumps(expdir):
    pdir = os.path.join(expdir, "particles")
    if not os.path.isdir(pdir):
        fail(f"{expdir}: no particles/ directory (is it the app's <logOutput_dir>_000_<N> directory?)")
    out = {}
    for name in os.listdir(pdir):
        m = DUMP.match(name)
        if m:
            out[int(m.group(1))] = weighted_mean(os.path.join(pdir, name))
    if not out:
        fail(f"{pdir}: no particles_NNNNN.txt dumps")
    return out


def from_log(path):
    out = {}
    with open(path, errors="replace") as f:
        for line in f:
            m = PDF.search(line)
            if m:
                out[len(out)] = (float(m.group(1)), float(m.group(2)), math.radians(float(m.group(3))))
    if not out:
        fail(f"{path}: no 'PDF estimation' lines (was the app run with GENERATE_LOG_INFO=1 and libspf.so preloaded?)")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("expdir", help="the app's output directory <logOutput_dir>_000_<particles_count>")
    ap.add_argument("--stamps", required=True, help="trajectory.tum of the spf localize run that exported the rawlog")
    ap.add_argument("--log", help="the app's standard output: every step's estimate instead of every 10th")
    ap.add_argument("-o", "--out", required=True, help="TUM file to write")
    a = ap.parse_args()
    stamps = read_stamps(a.stamps)
    poses = from_log(a.log) if a.log else from_dumps(a.expdir)
    if max(poses) >= len(stamps):
        fail(f"{a.stamps}: {len(stamps)} frames, but the app reached step {max(poses)} (not the run that exported the rawlog?)")
    with open(a.out, "w") as f:
        f.write("# MRPT pf-localization, " + ("per-step log " + a.log if a.log else "particle dumps of " + a.expdir) + "\n")
        for k in sorted(poses):
            x, y, yaw = poses[k]
            f.write(f"{stamps[k]:.6f} {x:.6f} {y:.6f} 0 0 0 {math.sin(yaw / 2):.9f} {math.cos(yaw / 2):.9f}\n")
    print(f"{a.out}: {len(poses)} poses")


if __name__ == "__main__":
    main()
