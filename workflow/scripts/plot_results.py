#!/usr/bin/env python3
"""PNG plots of the results workflow: per plotted dataset the trajectories over the map
(walls and landmarks of the semantic map, ground truth, our filter, the baselines) and the
position error along the traverse; the lambda_h x lambda_m heatmaps (APE, RPE)."""

import argparse
import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

METHODS = [  # (run directory, legend, colour, line width, opacity); drawn in this order
    ("gps", "GPS alone", "tab:orange", 0.5, 0.35),
    ("amcl", "AMCL", "tab:purple", 0.8, 0.8),
    ("spf", "our filter", "tab:red", 1.1, 0.9),
]
CLASS_COLOURS = {"pole": "tab:blue", "trunk": "tab:green", "background": "grey"}

# WGS84 (the map export is in lon/lat) to the map's local ENU frame, exactly as
# libspf/geo/GeoOrigin does: geodetic -> ECEF -> ENU at the map origin.
A, F = 6378137.0, 1 / 298.257223563
E2 = F * (2 - F)


def ecef(lat_deg, lon_deg, h):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
    return ((n + h) * math.cos(lat) * math.cos(lon), (n + h) * math.cos(lat) * math.sin(lon),
            (n * (1 - E2) + h) * math.sin(lat))


def to_local(origin):
    lat0, lon0 = math.radians(origin["lat"]), math.radians(origin["lon"])
    x0, y0, z0 = ecef(origin["lat"], origin["lon"], origin.get("height", 0.0))

    def f(lon, lat):
        x, y, z = ecef(lat, lon, 0.0)
        dx, dy, dz = x - x0, y - y0, z - z0
        e = -math.sin(lon0) * dx + math.cos(lon0) * dy
        n = (-math.sin(lat0) * math.cos(lon0) * dx - math.sin(lat0) * math.sin(lon0) * dy
             + math.cos(lat0) * dz)
        return e, n
    return f


def read_errors(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def label_of(ds):
    return ds.replace("/", "_")


def plot_map(ax, out, ds):
    with open(os.path.join(out, ds, "map_info.json")) as fh:
        local = to_local(json.load(fh)["origin"])
    with open(os.path.join(out, ds, "map_export.geojson")) as fh:
        features = json.load(fh)["features"]
    for feat in features:
        p, g = feat["properties"], feat["geometry"]
        colour = CLASS_COLOURS.get(p.get("class"), "grey")
        if g["type"] == "LineString":
            xs, ys = zip(*(local(*c[:2]) for c in g["coordinates"]))
            ax.plot(xs, ys, color=colour, lw=2.5, alpha=0.35, solid_capstyle="butt")
        elif g["type"] == "Point":
            x, y = local(*g["coordinates"][:2])
            ax.plot(x, y, "o" if p.get("class") == "pole" else ".", color=colour, ms=4)


def trajectories(out, ds, dest):
    fig, ax = plt.subplots(figsize=(8, 6.5), dpi=72)
    plot_map(ax, out, ds)
    first = True
    xs_gt, ys_gt = [], []
    for method, name, colour, lw, alpha in METHODS:
        path = os.path.join(out, ds, "runs", method, "errors.csv")
        if not os.path.exists(path):
            continue
        rows = read_errors(path)
        if first:
            xs_gt, ys_gt = [float(r["ref_x"]) for r in rows], [float(r["ref_y"]) for r in rows]
            ax.plot(xs_gt, ys_gt, "k--", lw=1, label="ground truth", zorder=5)
            first = False
        ape = math.sqrt(sum(float(r["ape_m"]) ** 2 for r in rows) / len(rows))
        ax.plot([float(r["est_x"]) for r in rows], [float(r["est_y"]) for r in rows], color=colour,
                lw=lw, alpha=alpha, label=f"{name} (APE {ape:.2f} m)", zorder=4)
    if xs_gt:  # the vineyard, not where a lost estimate wandered off to
        ax.set_xlim(min(xs_gt) - 4, max(xs_gt) + 4)
        ax.set_ylim(min(ys_gt) - 4, max(ys_gt) + 4)
    ax.set_aspect("equal")
    ax.set_xlabel("x east [m]")
    ax.set_ylabel("y north [m]")
    ax.set_title(f"{ds}: trajectories over the map (walls/landmarks: blue pole, green trunk)",
                 fontsize=9)
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(dest)
    plt.close(fig)


def errors_along(out, ds, dest):
    fig, ax = plt.subplots(figsize=(9, 3.4), dpi=72)
    for method, name, colour, _, _ in METHODS:
        path = os.path.join(out, ds, "runs", method, "errors.csv")
        if not os.path.exists(path):
            continue
        rows = read_errors(path)
        s, dist, prev = 0.0, [], None
        for r in rows:
            p = (float(r["ref_x"]), float(r["ref_y"]))
            if prev:
                s += math.dist(p, prev)
            prev = p
            dist.append(s)
        ax.plot(dist, [max(float(r["ape_m"]), 0.01) for r in rows], color=colour, lw=0.8, label=name)
        if method == "spf" and "headland" in rows[0]:
            # Headland stretches (GT beyond the rows), where semantics are sparse.
            start = None
            for d, r in zip(dist + [None], rows + [None]):
                inside = r is not None and r["headland"] == "1"
                if inside and start is None:
                    start = d
                elif not inside and start is not None:
                    ax.axvspan(start, d if d is not None else dist[-1], color="grey", alpha=0.12, lw=0)
                    start = None
    ax.set_xlabel("distance along the ground truth [m] (grey: headland)")
    ax.set_ylabel("position error [m] (log)")
    ax.set_yscale("log")
    ax.set_ylim(bottom=0.01)
    ax.set_title(f"{ds}: error along the traverse (no alignment)", fontsize=9)
    ax.legend(fontsize=8, ncol=3)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(dest)
    plt.close(fig)


def heatmaps(grid_csv, dest):
    with open(grid_csv) as fh:
        cells = list(csv.DictReader(fh))
    if not cells:
        return False
    hs = sorted({float(c["lambda_h"]) for c in cells})
    ms = sorted({float(c["lambda_m"]) for c in cells})
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.2), dpi=72)
    for ax, key, title in zip(axes, ("ape_raw_m_mean", "rpe_1f_m_mean"), ("APE raw RMSE [m]", "RPE (1 frame) RMSE [m]")):
        z = [[math.nan] * len(ms) for _ in hs]
        for c in cells:
            v = c[key]
            z[hs.index(float(c["lambda_h"]))][ms.index(float(c["lambda_m"]))] = float(v) if v else math.nan
        im = ax.imshow(z, origin="lower", cmap="viridis_r")
        ax.set_xticks(range(len(ms)), [f"{m:g}" for m in ms])
        ax.set_yticks(range(len(hs)), [f"{h:g}" for h in hs])
        ax.set_xlabel("lambda_m [m]")
        ax.set_ylabel("lambda_h [m]")
        ax.set_title(title, fontsize=9)
        finite = [(v, i, j) for i, row in enumerate(z) for j, v in enumerate(row) if math.isfinite(v)]
        lo, hi = (min(finite)[0], max(finite)[0]) if finite else (0, 1)
        for v, i, j in finite:
            light = (v - lo) / (hi - lo) < 0.5 if hi > lo else True  # viridis_r: low = yellow
            ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=7, color="k" if light else "w")
        if finite:
            _, i, j = min(finite)
            ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, ec="red", lw=2))
        fig.colorbar(im, ax=ax, shrink=0.85)
    fig.suptitle("lambda_h x lambda_m on the real traverse (mean over seeds; red: minimum)", fontsize=9)
    fig.tight_layout()
    fig.savefig(dest)
    plt.close(fig)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", required=True)
    ap.add_argument("--datasets", nargs="+", required=True)
    ap.add_argument("--grid-csv", required=True)
    ap.add_argument("-o", "--output", required=True, help="directory for the PNGs")
    a = ap.parse_args()
    os.makedirs(a.output, exist_ok=True)
    for ds in a.datasets:
        trajectories(a.out, ds, os.path.join(a.output, f"trajectories_{label_of(ds)}.png"))
        errors_along(a.out, ds, os.path.join(a.output, f"error_{label_of(ds)}.png"))
    heatmaps(a.grid_csv, os.path.join(a.output, "lambda_heatmap.png"))
    print(f"plots: {sorted(os.listdir(a.output))}")


if __name__ == "__main__":
    main()
