#!/usr/bin/env bash
# The main job: installs dependencies, builds, localises the bundled real traverse
# (data/riseholme-run1: LiDAR-only semantics, degraded GPS) and prints its accuracy.
# Builds only what it runs: the spf tool (and its library), not the test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
SPF_TARGET=spf_cli bash scripts/build.sh
out=out/demo
mkdir -p "$out"
./build/apps/spf localize \
  --map maps/riseholme/riseholme.spfmap \
  --rawlog data/riseholme-run1/run1_gps-gm_seed11.rawlog \
  --config cfg/riseholme.yaml \
  --gt data/riseholme-run1/ground_truth.tum \
  -o "$out" --seed 1
echo
./build/apps/spf eval --ref data/riseholme-run1/ground_truth.tum --est "$out/trajectory.tum" \
  --map maps/riseholme/riseholme.spfmap --json "$out/eval.json"
echo
echo "results in $out/: trajectory.tum, steps.csv, summary.json, eval.json"
