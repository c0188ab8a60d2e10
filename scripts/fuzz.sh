#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz (clang, ASan + UBSan, in ./build-fuzz, the
# build of scripts/sanitize.sh) and runs each for SECONDS (default 60), one after the other, at
# the lowest CPU priority. New inputs go to build-fuzz/corpus/<harness>/ (seeded from
# tests/fuzz/corpus/<harness>/); a crash leaves build-fuzz/findings/<harness>/crash-* and ends
# the script non-zero: copy it into tests/fuzz/corpus/<harness>/ as a regression input once
# fixed.
#   scripts/fuzz.sh [SECONDS] [HARNESS...]     SECONDS=0: replay the corpus only
#   SPF_FUZZ_RUNS=N stops a harness after N executions (or SECONDS, whichever comes first).
# Prints per harness the executions, the corpus size and the coverage reached.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true

bash scripts/sanitize.sh --configure
harnesses=("$@")
if [ ${#harnesses[@]} -eq 0 ]; then
  for f in tests/fuzz/fuzz_*.cpp; do n=$(basename "$f" .cpp); harnesses+=("${n#fuzz_}"); done
fi
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]}"

# MRPT, GDAL and OpenCV keep some allocations for the life of the process.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for h in "${harnesses[@]}"; do
  seeds="tests/fuzz/corpus/$h"
  work="build-fuzz/corpus/$h"
  findings="build-fuzz/findings/$h"
  mkdir -p "$work" "$findings"
  log="build-fuzz/fuzz_$h.log"
  if [ "$seconds" = 0 ]; then
    # Replay: each seed and regression input once.
    if nice -n 19 "build-fuzz/tests/fuzz/fuzz_$h" -rss_limit_mb=4096 -timeout=30 "$seeds"/* >"$log" 2>&1; then
      echo "fuzz $h: replayed $(ls "$seeds" | wc -l) inputs, no finding"
    else
      echo "fuzz $h: FINDING while replaying (see $log)"; tail -30 "$log"; status=1
    fi
    continue
  fi
  runs=()
  [ -n "${SPF_FUZZ_RUNS:-}" ] && runs=(-runs="$SPF_FUZZ_RUNS")
  # A fixed seed (and a run count) makes a run repeatable: CI fuzzes the same inputs every time.
  [ -n "${SPF_FUZZ_SEED:-}" ] && runs+=(-seed="$SPF_FUZZ_SEED")
  start=$(date +%s)
  if nice -n 19 "build-fuzz/tests/fuzz/fuzz_$h" "$work" "$seeds" -max_total_time="$seconds" "${runs[@]}" -rss_limit_mb=4096 \
      -malloc_limit_mb=4096 -timeout=30 -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1; then
    result="no finding"
  else
    result="FINDING (see $log and $findings/)"; status=1
  fi
  elapsed=$(( $(date +%s) - start ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  echo "fuzz $h: ${execs:-?} executions in ${elapsed} s, $(ls "$work" | wc -l) corpus inputs, ${cov:-cov: ?}: $result"
  [ "$result" = "no finding" ] || tail -40 "$log"
done
exit $status
