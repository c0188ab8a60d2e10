#!/usr/bin/env python3
"""Collects the `spf eval` JSON files of the results workflow into one CSV row per run
(runs.csv), the mean and std over seeds per dataset group and method (summary.json), and the
lambda_h x lambda_m grid (lambda_grid.csv). Reads only files; fails loudly on a missing one."""

import argparse
import csv
import json
import math
import os
import re
import sys

METRICS = [
    "ape_raw_m", "ape_aligned_m", "rpe_1f_m", "rpe_world_1f_m", "row_correct",
    "corridor_correct", "wrong_corridor_episodes", "wrong_corridor_length_m",
    "cross_track_rmse_m", "ape_in_rows_m", "ape_headland_m", "wall_s",
]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"summarize: cannot read {path}: {e}")


def run_row(out, ds, method):
    d = os.path.join(out, ds, "runs", method)
    raw, aligned = load(os.path.join(d, "eval_raw.json")), load(os.path.join(d, "eval_aligned.json"))
    v = raw.get("vineyard", {})
    corridor = v.get("corridor", {})
    row = {
        "dataset": ds,
        "group": ds.rsplit("/", 1)[0] if ds.startswith("sim/") else "real",
        "seed": int(re.sub(r"^\D+", "", ds.rsplit("/", 1)[-1])),
        "method": method,
        "poses": raw["association"]["pairs"],
        "ape_raw_m": raw["ape"]["translation_m"]["rmse"],
        "ape_aligned_m": aligned["ape"]["translation_m"]["rmse"],
        "rpe_1f_m": raw["rpe"]["translation_m"]["rmse"],
        "rpe_world_1f_m": raw["rpe"]["translation_world_m"]["rmse"],
        "row_correct": v.get("published", {}).get("row_correct_fraction"),
        "corridor_correct": corridor.get("correct_fraction"),
        "wrong_corridor_episodes": corridor.get("wrong_episodes"),
        "wrong_corridor_length_m": corridor.get("wrong_length_m"),
        "cross_track_rmse_m": corridor.get("cross_track_error_m", {}).get("rmse"),
        "ape_in_rows_m": v.get("ape_in_rows_m", {}).get("rmse"),
        "ape_headland_m": v.get("ape_headland_m", {}).get("rmse"),
        "wall_s": None,
    }
    summary = os.path.join(d, "summary.json")
    if os.path.exists(summary):
        s = load(summary)
        row["wall_s"] = s.get("timing", {}).get("wall_s", s.get("seconds"))
    return row


def mean_std(values):
    """Mean and population std (divisor n) of the finite values; None if there are none."""
    xs = [float(x) for x in values if x is not None and math.isfinite(float(x))]
    if not xs:
        return None, None, 0
    m = sum(xs) / len(xs)
    return m, math.sqrt(sum((x - m) ** 2 for x in xs) / len(xs)), len(xs)


def aggregate(rows):
    groups = {}
    for r in rows:
        groups.setdefault((r["group"], r["method"]), []).append(r)
    out = []
    for (group, method), rs in groups.items():
        entry = {"group": group, "method": method, "seeds": sorted(r["seed"] for r in rs)}
        for k in METRICS:
            m, s, n = mean_std(r[k] for r in rs)
            entry[k] = {"mean": m, "std": s, "n": n}
        out.append(entry)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", required=True)
    for k in ("real", "sim", "lambda-ds", "real-methods", "sim-methods", "lambda-methods", "lidar-sim",
              "lidar-sim-methods"):
        ap.add_argument("--" + k, nargs="*", default=[])
    ap.add_argument("--runs-csv", required=True)
    ap.add_argument("--summary", required=True)
    ap.add_argument("--grid-csv", required=True)
    ap.add_argument("--bench", help="JSON of `spf bench amcl` (our filter and AMCL timed side by side)")
    a = ap.parse_args()

    rows = [run_row(a.out, ds, m) for ds in a.real for m in a.real_methods]
    rows += [run_row(a.out, ds, m) for ds in a.sim for m in a.sim_methods]
    rows += [run_row(a.out, ds, m) for ds in a.lidar_sim for m in a.lidar_sim_methods]
    grid_rows = [run_row(a.out, ds, m) for ds in a.lambda_ds for m in a.lambda_methods]

    fields = ["dataset", "group", "seed", "method", "poses"] + METRICS
    with open(a.runs_csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows + grid_rows:
            w.writerow(r)

    grid = []
    for method in a.lambda_methods:
        h, m = re.match(r"lambda-h([0-9.]+)-m([0-9.]+)$", method).groups()
        rs = [r for r in grid_rows if r["method"] == method]
        cell = {"lambda_h": float(h), "lambda_m": float(m), "runs": len(rs)}
        for k in ("ape_raw_m", "ape_aligned_m", "rpe_1f_m", "corridor_correct"):
            mu, sd, _ = mean_std(r[k] for r in rs)
            cell[k + "_mean"], cell[k + "_std"] = mu, sd
        grid.append(cell)
    with open(a.grid_csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(grid[0].keys()) if grid else ["lambda_h", "lambda_m"])
        w.writeheader()
        for c in grid:
            w.writerow(c)

    with open(a.summary, "w") as f:
        json.dump({"aggregates": aggregate(rows), "runs": rows, "lambda_datasets": a.lambda_ds,
                   "bench": load(a.bench) if a.bench else None}, f, indent=1)
    print(f"summarize: {len(rows)} runs, {len(grid)} grid cells -> {a.summary}")


if __name__ == "__main__":
    main()
