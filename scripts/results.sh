#!/usr/bin/env bash
# Regenerates docs/results.md and its plots (docs/results/*.png): builds spf, runs the results
# workflow (workflow/Snakefile: recordings, our filter, ablations, the lambda grid, baselines,
# evaluation, plots) on both cores, and renders the document from the workflow's outputs.
# Extra arguments go to snakemake (e.g. --config real_dataset=/path/to/rh_run1, or -n).
# Outputs of earlier runs in out/results/ are reused when nothing they depend on changed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
cores="${SPF_RESULTS_CORES:-2}"
start=$(date +%s)
snakemake -s workflow/Snakefile --cores "$cores" --rerun-incomplete out/results/summary.json \
  out/results/docs/results "$@"
elapsed=$(( $(date +%s) - start ))
wall="$(( elapsed / 60 )) min $(( elapsed % 60 )) s (workflow, ${cores} cores)"
revision="$(git describe --always --dirty 2>/dev/null || echo unknown)"
snakemake -s workflow/Snakefile --cores 1 --config wall_time="$wall" revision="$revision" "$@"
rm -rf docs/results
mkdir -p docs/results
cp out/results/docs/results/*.png docs/results/
cp out/results/docs/results.md docs/results.md
echo "results: docs/results.md and docs/results/ written; workflow took $wall"
