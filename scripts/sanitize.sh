#!/usr/bin/env bash
# The sanitizer build: the library, the tool, the tests and the libFuzzer harnesses with
# clang, AddressSanitizer + UndefinedBehaviorSanitizer (-O1 -g) in ./build-fuzz, then the test
# suite there (or the tests matching the ctest regex given). scripts/fuzz.sh uses the same
# build for the harnesses.
#   scripts/sanitize.sh ['ctest regex']     build and run the tests
#   scripts/sanitize.sh --configure         only configure build-fuzz (and install clang)
#   SPF_SANITIZE_TARGETS="test_core ..."    build only these targets (and what they need)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >/dev/null
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DSPF_FUZZ=ON >/dev/null
fi
[ "${1:-}" = "--configure" ] && exit 0
cmake --build build-fuzz -j "$(nproc)" ${SPF_SANITIZE_TARGETS:+--target $SPF_SANITIZE_TARGETS}
# MRPT, GDAL and OpenCV keep allocations for the life of the process: leaks are not checked.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --test-dir build-fuzz --output-on-failure -j "$(nproc)" ${1:+-R "$1"}
