#!/usr/bin/env python3
"""Renders docs/results.md from the outputs of the results workflow (summary.json,
lambda_grid.csv, the plots and the command.txt files beside each output). Every number in the
document comes from those files, except the published reference values quoted from
../shared/data/riseholme/README.md (paper 2) and the paper's ablation table (paper 1)."""

import argparse
import csv
import json
import os

import yaml

# Published, paper 2 (README of the Riseholme data): translation RMSE, mean ± std over the
# GPS seeds 11/22/33, evo_ape tum raw and -a; "row correct" fraction.
PUBLISHED = {
    "gps": ("3.04 ± 0.13", "2.98 ± 0.13", "0.64"),
    "amcl-known": ("1.37 ± 0.47", "1.02 ± 0.30", "0.67"),  # ROS AMCL; its start is not documented
    "amcl-gnss": ("1.33", "", ""),  # AMCL+NGNSS (raw APE only is quoted)
    "spf": ("1.07 ± 0.09", "1.04 ± 0.10", "0.73"),
}
# Published, paper 1 (semantic_pf_vineyard.tex, Table II): APE mean (std) over the poses of one
# run, i.i.d. 2 m CEP GPS, camera detections.
PUBLISHED_ABLATION = {
    "spf": "1.20 (0.83)",
    "abl-no-gps": "3.62 (2.44)",
    "abl-poles-only": "1.27 (0.79)",
    "abl-trunks-only": "1.61 (1.16)",
}
NAMES = {
    "spf": "our filter",
    "smoother": "our filter + smoother (--smooth)",
    "abl-no-hypotheses": "ablation: no aliasing hypotheses",
    "abl-no-across-evidence": "ablation: no move across the rows on GPS evidence",
    "abl-no-reversal": "ablation: no turning the set round on GPS evidence",
    "abl-no-along-copies": "ablation: no copies along the rows",
    "abl-no-calibration": "ablation: no odometry calibration (rotation and translation scale 1)",
    "abl-no-rotation-scale": "ablation: no rotation scale (1)",
    "abl-no-translation-scale": "ablation: no translation scale (1)",
    "abl-white-gps": "ablation: GPS as white noise (no bias model)",
    "gps": "GPS alone (`spf baseline gps`)",
    "amcl": "AMCL, GPS start (`spf baseline amcl`)",
    "amcl-known": "AMCL, known start (`--init-pose`: first GT pose)",
    "amcl-gnss": "AMCL + GNSS, GPS start (`--gnss`)",
    "amcl-tuned": "AMCL, known start, odometry rotation × 0.828 and α 0.002 (calibrated / tuned on this traverse)",
    "abl-no-gps": "ablation: no GPS (semantics only)",
    "abl-poles-only": "ablation: poles only",
    "abl-trunks-only": "ablation: trunks only",
    "abl-no-background": "ablation: no background beams",
    "abl-static-alpha": "ablation: static α = 0.5",
    "abl-adaptive-alpha": "ablation: adaptive α, eq. (7)",
    "abl-walls-only": "ablation: walls only (no point landmarks)",
    "abl-points-only": "ablation: point landmarks only (walls weigh 0)",
    "abl-walls-and-points": "ablation: walls + point landmarks",
}


BASELINES = ("gps", "amcl", "amcl-known", "amcl-gnss", "amcl-tuned")


def fmt(stat, digits=2):
    if not stat or stat["mean"] is None:
        return "–"
    if stat["n"] > 1:
        return f"{stat['mean']:.{digits}f} ± {stat['std']:.{digits}f}"
    return f"{stat['mean']:.{digits}f}"


def method_order(methods):
    head = [m for m in ("spf", "smoother") if m in methods]
    abl = [m for m in methods if m.startswith("abl-")]
    tail = [m for m in BASELINES if m in methods]
    return head + abl + tail


def read_cmd(out, *parts):
    path = os.path.join(out, *parts)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return f.read().strip()


def table(aggs, group, published):
    rows = {a["method"]: a for a in aggs if a["group"] == group}
    head = ("| method | APE raw [m] | APE aligned [m] | RPE 1 frame [m] | row correct | corridor correct "
            "| wrong-corridor episodes | cross-track [m] | run [s] |")
    sep = "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    if published:
        head += " published APE raw | published aligned | published row correct |"
        sep += "---:|---:|---:|"
    lines = [head, sep]
    for m in method_order(list(rows)):
        a = rows[m]
        cells = [NAMES.get(m, m), fmt(a["ape_raw_m"]), fmt(a["ape_aligned_m"]), fmt(a["rpe_1f_m"]),
                 fmt(a["row_correct"]), fmt(a["corridor_correct"]), fmt(a["wrong_corridor_episodes"], 0),
                 fmt(a["cross_track_rmse_m"]), fmt(a["wall_s"], 1)]
        if published:
            cells += list(PUBLISHED.get(m, ("", "", "")))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def ablation_table(aggs, group):
    rows = {a["method"]: a for a in aggs if a["group"] == group}
    lines = ["| configuration | APE raw [m] | APE in rows [m] | APE headland [m] | corridor correct | paper 1 APE mean (std) |",
             "|---|---:|---:|---:|---:|---:|"]
    for m in method_order(list(rows)):
        if m in BASELINES:
            continue
        a = rows[m]
        lines.append(f"| {NAMES.get(m, m)} | {fmt(a['ape_raw_m'])} | {fmt(a['ape_in_rows_m'])} | "
                     f"{fmt(a['ape_headland_m'])} | {fmt(a['corridor_correct'])} | {PUBLISHED_ABLATION.get(m, '')} |")
    return "\n".join(lines)


def grid_table(grid_csv):
    with open(grid_csv) as f:
        cells = list(csv.DictReader(f))
    if not cells:
        return "(no grid)", None
    hs = sorted({float(c["lambda_h"]) for c in cells})
    ms = sorted({float(c["lambda_m"]) for c in cells})
    val = {(float(c["lambda_h"]), float(c["lambda_m"])): c for c in cells}
    lines = ["| λ_h \\ λ_m | " + " | ".join(f"{m:g}" for m in ms) + " |",
             "|---|" + "---:|" * len(ms)]
    for h in hs:
        row = []
        for m in ms:
            c = val.get((h, m))
            row.append(f"{float(c['ape_raw_m_mean']):.2f} / {float(c['rpe_1f_m_mean']):.2f}" if c and c["ape_raw_m_mean"] else "–")
        lines.append(f"| **{h:g}** | " + " | ".join(row) + " |")
    best = min((c for c in cells if c["ape_raw_m_mean"]), key=lambda c: float(c["ape_raw_m_mean"]))
    return "\n".join(lines), best


def summary_lines(aggs, sim_groups):
    """A few sentences computed from the numbers, so they stay true when the numbers change."""
    by = {(a["group"], a["method"]): a for a in aggs}

    def v(group, method, key="ape_raw_m"):
        a = by.get((group, method))
        return a[key]["mean"] if a and a[key]["mean"] is not None else None

    lines = []
    ours, gps, amcl = v("real", "spf"), v("real", "gps"), v("real", "amcl")
    if ours is not None and gps is not None:
        lines.append(f"Real traverse: our filter {ours:.2f} m APE raw (published, with camera: 1.07 m), "
                     f"{100 * (1 - ours / gps):.0f} % below the GPS alone ({gps:.2f} m; published 3.04 m "
                     f"with altitude error); corridor correct {v('real', 'spf', 'corridor_correct'):.2f} "
                     f"against {v('real', 'gps', 'corridor_correct'):.2f} for the GPS.")
    known, gnss, tuned = v("real", "amcl-known"), v("real", "amcl-gnss"), v("real", "amcl-tuned")
    if amcl is not None or known is not None:
        parts = []
        if amcl is not None:
            parts.append(f"{amcl:.2f} m from the GPS start")
        if known is not None:
            parts.append(f"{known:.2f} m from the known start (published ROS AMCL 1.37 m)")
        if gnss is not None:
            parts.append(f"AMCL + GNSS {gnss:.2f} m (published 1.33 m)")
        text = "AMCL (nav2_amcl's algorithm and defaults) on the real traverse: " + ", ".join(parts) + "."
        if tuned is not None:
            text += (f" With the odometry's rotation corrected by a calibrated scale and smaller odometry alphas "
                     f"(both fitted on this traverse), from the known start: {tuned:.2f} m — the odometry "
                     "over-rotates every U-turn by 1.21 and amcl's defaults cannot absorb it (docs/evaluation.md).")
        lines.append(text)
    abl = [(v("real", m), m) for (g, m) in by if g == "real" and m.startswith("abl-") and v("real", m) is not None]
    if abl and ours is not None:
        best, bm = min(abl)
        worst, wm = max(abl)
        short = lambda m: NAMES.get(m, m).replace("ablation: ", "")
        lines.append(f"Ablations (real): the largest loss is {short(wm)} ({worst:.2f} m); "
                     + (f"{short(bm)} is *better* than the full configuration ({best:.2f} m vs "
                        f"{ours:.2f} m)." if best < ours else f"none beats the full configuration."))
    for g in sim_groups:
        o, am, gp = v(g, "spf"), v(g, "amcl-known"), v(g, "gps")
        if o is None:
            continue
        text = f"{g} (camera semantics): our filter {o:.2f} m"
        if gp is not None:
            text += f", GPS alone {gp:.2f} m"
        if am is not None:
            text += f", AMCL (known start) {am:.2f} m" + (" — better than our filter here (its grid is mapped from the "
                                             "other direction in the same, static simulated world)" if am < o else "")
        lines.append(text + ".")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", required=True)
    ap.add_argument("--summary", required=True)
    ap.add_argument("--grid-csv", required=True)
    ap.add_argument("--plots", required=True)
    ap.add_argument("--real-config", default="cfg/riseholme.yaml", help="for its lambda values in the text")
    ap.add_argument("--revision", default="", help="the source revision the numbers come from")
    ap.add_argument("--wall-time", default="", help="duration of the run that produced this, for the text")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    with open(a.summary) as f:
        summary = json.load(f)
    aggs = summary["aggregates"]
    runs = summary["runs"]
    out = a.out
    real = sorted({r["dataset"] for r in runs if r["group"] == "real"})
    real_seeds = sorted({r["seed"] for r in runs if r["group"] == "real"})
    # Simulated traverses calibrated to the real one (LiDAR-only) have their own section.
    is_lidar = lambda g: g.startswith("sim/riseholme-lidar")
    lidar_groups = sorted({r["group"] for r in runs if is_lidar(r["group"])})
    lidar_seeds = sorted({r["seed"] for r in runs if is_lidar(r["group"])})
    sim_groups = sorted({r["group"] for r in runs if r["group"] != "real" and not is_lidar(r["group"])})
    sim_seeds = sorted({r["seed"] for r in runs if r["group"] != "real" and not is_lidar(r["group"])})
    plots = sorted(os.listdir(a.plots))
    rel_plots = os.path.basename(a.plots.rstrip("/"))
    grid_md, best = grid_table(a.grid_csv)
    with open(a.real_config) as f:
        lik = (yaml.safe_load(f) or {}).get("likelihood") or {}
    lam = (lik.get("lambda_h", "4 (default)"), lik.get("lambda_m", "4 (default)"))
    first = real[0] if real else None
    P = []
    w = P.append

    w("# Results: our filter, its ablations and the baselines\n")
    w("Generated by `bash scripts/results.sh` (the Snakemake workflow `workflow/Snakefile`, config "
      "`workflow/config.yaml`, then `workflow/scripts/render_results.py`); do not edit by hand. "
      "Every number below is read from the workflow's outputs in `out/results/` "
      "(`summary.json`, `runs.csv`, `lambda_grid.csv`; one `eval_raw.json` / `eval_aligned.json` "
      "per run); the published numbers are quoted from `../shared/data/riseholme/README.md` "
      "(paper 2) and the paper's Table II (paper 1)." +
      (f" Source revision: `{a.revision}`." if a.revision else "") +
      (f" The run that wrote this file took {a.wall_time} on the 2-core development machine "
       "(shared with other work)." if a.wall_time else "") + "\n")
    w("Metrics (`spf eval`, definitions in `docs/evaluation.md`, identical to evo 1.38.1): translation "
      "RMSE of the APE without alignment (*raw*, `evo_ape tum`) and after SE(3) Umeyama alignment "
      "(*aligned*, `evo_ape -a`); RPE translation RMSE over consecutive poses (delta 1 frame, evo's "
      "default); the published *row correct* fraction (nearest row line; flawed, see "
      "`docs/evaluation.md`) and our *corridor correct* fraction, wrong-corridor episodes and the "
      "cross-track error to the corridor's centre line (RMSE, in-row poses). Mean ± std over the "
      "seeds (population std, divisor n). *run* is the wall time of one localisation on the shared 2-core machine while the other jobs run (indicative only).\n")

    w("## What differs from the published setting\n")
    w("- **No camera on the real data.** The published filter used RGB-D instance masks; the public "
      "release of the traverse has no images. Our real-traverse filter (`cfg/riseholme.yaml`) "
      "detects trunks and posts in the 2D LiDAR scan and resolves their classes against the map "
      "around its own estimate; it also scores the detected centres against the surveyed points "
      "(`landmark_weight`, an extension). Its particles also carry the odometry's rotation scale "
      "and translation scale and the GPS bias (docs/localization.md). The likelihood's penalties "
      f"(λ_h = {lam[0]}, λ_m = {lam[1]} m, point-landmark weight {lik.get('landmark_weight', 0)}) "
      "come from earlier tuning on this traverse; the scan weight `obs_scale` and the translation "
      "scale's walk were chosen on its first half only (docs/localization.md, \"Parameters\") — "
      "there is no second real traverse here.\n"
      "- **Camera semantics only in simulation.** The paper-like scenarios (`cfg/sim/paper.yaml`, "
      "`cfg/sim/paper-reverse.yaml`: Riseholme-like 10-row layout, serpentine, both directions) "
      "are simulated by `spf simulate` with a synthetic camera (instance masks, misses, false "
      "positives, class confusions), clutter and foliage; they are not the authors' recordings.\n"
      "- **Our GPS model.** On the real traverse the degraded GPS is paper 2's model (white 1 m + "
      "Gauss-Markov bias 1 m / 30 s + 0.5 % Student-t outliers) as implemented in "
      "`libspf/gps/GpsNoise` — horizontal only; the published noisy-GNSS error (3.04 m) included "
      "altitude error, ours (2D) is lower. The simulated paper-like scenarios use the paper's own "
      "GPS, i.i.d. noise of 2.0 m CEP; paper 2's biased GPS on the same simulated traverse is the "
      "stress scenario `cfg/sim/stress-gps-bias.yaml` (docs/localization.md).\n"
      "- **AMCL.** Our re-implementation of nav2_amcl (its diff odometry model, likelihood field, "
      "KLD resampling, update thresholds and defaults; parameters side by side in "
      "`docs/evaluation.md`), not ROS's binary. Three start settings, each stated: from the GPS "
      "(default; no ground truth), from the known first ground-truth pose (`--init-pose`, the "
      "setting of published AMCL comparisons), and AMCL + GNSS (weights times the GPS fix "
      "likelihood; GPS start). On the real data its occupancy grid is built from the *same* "
      "traverse it then localises in (only one real traverse exists; optimistic for AMCL; each "
      "run's summary.json says so, from the scans it shares with the grid); on the simulated data "
      "the grid of each direction is built from the *other* direction's scans at its ground-truth "
      "poses (same seed, same world).\n"
      "- **Ablations** follow the paper's definitions where it has them: *no GPS* removes the GPS "
      "term (the GPS still gives the initial particles; the moves across the rows, which only the "
      "GPS can decide, do not happen); *poles/trunks only* ignore the other class's "
      "detections (their beams stay background). The paper-1 ablation numbers are means (std) over "
      "the poses of one run with i.i.d. GPS, not RMSE over seeds: an order of magnitude, not a "
      "like-for-like comparison.\n")

    w("## Summary\n")
    for line in summary_lines(aggs, sim_groups):
        w(f"- {line}")
    w("")
    w(f"## Real traverse (Riseholme `rh_run1`, LiDAR-only semantics, GPS gm seeds {', '.join(map(str, real_seeds))})\n")
    w(table(aggs, "real", True) + "\n")
    w("Published: paper 2, the authors' filter *with camera detections*, ROS AMCL, noisy GNSS "
      "(3 seeds).\n")
    bench = summary.get("bench")
    if bench:
        w("### Time, side by side (`spf bench amcl`)\n")
        w(f"Whole traverse `{bench['rawlog']}` (inputs read included), one core, our filter and AMCL "
          f"({bench['amcl_defaults']} defaults, {bench['amcl_start']} start) one after the other in one job "
          "on the shared 2-core machine:\n")
        w("| method | wall [s] | CPU [s] | filter updates | mean particles | particle updates | per CPU second |")
        w("|---|---:|---:|---:|---:|---:|---:|")
        for name, key in (("our filter", "ours"), ("AMCL", "amcl")):
            b = bench[key]
            w(f"| {name} | {b['wall_s']:.2f} | {b['cpu_s']:.2f} | {b['updates']} | {b['mean_particles']:.0f} | "
              f"{b['particle_updates']:.0f} | {b['particle_updates_per_cpu_s']:.0f} |")
        w(f"\nCPU time ratio our filter / AMCL: {bench['cpu_ratio']:.2f} (target ≤ 1: "
          f"{'met' if bench['target_met'] else 'NOT met'}).\n")
    w("### Ablations on the real traverse\n")
    w(ablation_table(aggs, "real") + "\n")
    w("### λ_h × λ_m (paper Fig. 4)\n")
    lam_ds = summary.get("lambda_datasets", [])
    w(f"Our real-traverse configuration with λ_h, λ_m ∈ 1–5 m (σ_obs = {lik.get('sigma_obs', 0.05)} m; `range_error_cap` = λ_m "
      f"so that a hit never costs more than a miss), on {', '.join(lam_ds)}; cells: APE raw / RPE "
      f"(1 frame) RMSE [m], mean over those runs. CSV: `out/results/lambda_grid.csv`."
      + (f" Best APE: λ_h = {float(best['lambda_h']):g}, λ_m = {float(best['lambda_m']):g} "
         f"({float(best['ape_raw_m_mean']):.2f} m); the configuration itself uses λ_h = {lam[0]}, "
         f"λ_m = {lam[1]} m (its result on all seeds: the first table)." if best else "") + "\n")
    w(grid_md + "\n")
    if "lambda_heatmap.png" in plots:
        w(f"![lambda heatmap]({rel_plots}/lambda_heatmap.png)\n")

    w(f"## Simulated paper-like traverses (camera semantics, `cfg/camera.yaml`, seeds {', '.join(map(str, sim_seeds))})\n")
    for g in sim_groups:
        w(f"### {g}\n")
        w(table(aggs, g, False) + "\n")
        w(ablation_table(aggs, g) + "\n")

    if lidar_groups:
        w(f"## Simulated Riseholme traverse calibrated to rh_run1 (LiDAR-only, `{a.real_config}`, seeds "
          f"{', '.join(map(str, lidar_seeds))})\n")
        w("`cfg/sim/riseholme-lidar.yaml` and its reverse twin: the Riseholme survey as the world, the route of "
          "rh_run1, paper 2's gm GPS, and the real traverse's error statistics (over-rotating odometry, LiDAR "
          "returns, clutter; the side-by-side table is in docs/simulator.md).\n")
        by = {(x["group"], x["method"]): x for x in aggs}
        real_spf = by.get(("real", "spf"))
        for g in lidar_groups:
            w(f"### {g}\n")
            w(table(aggs, g, False) + "\n")
            w(ablation_table(aggs, g) + "\n")
            sim_spf = by.get((g, "spf"))
            if real_spf and sim_spf and real_spf["ape_raw_m"]["mean"] and sim_spf["ape_raw_m"]["mean"] is not None:
                r_, s_ = real_spf["ape_raw_m"]["mean"], sim_spf["ape_raw_m"]["mean"]
                w(f"Our filter here {s_:.2f} m APE raw against {r_:.2f} m on rh_run1: "
                  f"{100 * (s_ - r_) / r_:+.0f} % (target: within ±25 %).\n")
    w("On the simulated traverses the GPS noise of a seed is the same sequence in both directions "
      "(hence identical GPS-alone numbers), and the world is the same; only one seed is run by "
      "default (no std; `--config sim_seeds=[11,22,33]` for more).\n")
    w("## Plots\n")
    w("Per plotted recording (first seed): the trajectories over the semantic map (walls and "
      "landmarks, blue pole, green trunk), and the position error along the ground-truth path "
      "without alignment (log scale; grey: headland).\n")
    shown = sorted({p.split("_", 1)[1] for p in plots if p.startswith("trajectories_")},
                   key=lambda n: (not n.startswith("real"), n))
    for name in shown:
        for kind in ("trajectories", "error"):
            if f"{kind}_{name}" in plots:
                w(f"![{kind} {name}]({rel_plots}/{kind}_{name})\n")

    w("## Commands\n")
    w("Regenerate everything (build, workflow on both cores, this document): `bash scripts/results.sh`. "
      "The workflow alone: `snakemake -s workflow/Snakefile --cores 2` (on a cluster: the same "
      "with `--profile <your slurm profile>` or `--cluster ...`; every job is one single-threaded "
      "`spf` command). Any key of `workflow/config.yaml` can be overridden with `--config key=value` "
      "(e.g. `real_dataset=/path/to/rh_run1`, `lambda_seeds=[11,22,33]`). The exact commands of "
      f"the jobs, as run (GPS seed {real_seeds[0] if real_seeds else ''} and the first simulated "
      "dataset; the other seeds differ only in the seed and paths):\n")
    w("```")
    if first:
        for parts in [(first, "command.txt"), ("real", "grid_command.txt"),
                      (first, "runs", "spf", "command.txt"), (first, "runs", "abl-no-gps", "command.txt"),
                      (first, "runs", "gps", "command.txt"), (first, "runs", "amcl", "command.txt"),
                      (first, "runs", "amcl-known", "command.txt"), (first, "runs", "amcl-gnss", "command.txt"),
                      (first, "runs", "amcl-tuned", "command.txt"),
                      ("bench", "command.txt"),
                      (first, "runs", "spf", "eval_command.txt")]:
            c = read_cmd(out, *parts)
            if c:
                w(c)
    sim_ds = sorted({r["dataset"] for r in runs if r["group"] != "real"})
    if sim_ds:
        d = sim_ds[0]
        for parts in [(d, "command.txt"), (d, "map_command.txt"), (d, "grid_command.txt"),
                      (d, "runs", "spf", "command.txt"), (d, "runs", "amcl", "command.txt")]:
            c = read_cmd(out, *parts)
            if c:
                w(c)
    w("```\n")
    with open(a.output, "w") as f:
        f.write("\n".join(P))
    print(f"render: wrote {a.output}")


if __name__ == "__main__":
    main()
