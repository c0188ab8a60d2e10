#!/usr/bin/env bash
# Builds the library, the tool and the tests with AddressSanitizer + UndefinedBehaviorSanitizer
# in ./build-asan (gcc, -O1) and runs the test suite there (or the ctest -R pattern given).
#   scripts/sanitize.sh ['ctest regex']
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f build-asan/CMakeCache.txt ]; then
  cmake -S . -B build-asan "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DSPF_SANITIZE=ON
fi
cmake --build build-asan -j "$(nproc)"
# MRPT, GDAL and OpenCV keep allocations for the life of the process: leaks are not checked.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" ${1:+-R "$1"}
