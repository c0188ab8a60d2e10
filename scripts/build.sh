#!/usr/bin/env bash
# Configures and builds spf in ./build (Release). Usage: scripts/build.sh [extra cmake args]
# SPF_TARGET=NAME builds that target only (scripts/demo.sh: the spf tool, not the tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@"
fi
cmake --build build -j "$(nproc)" ${SPF_TARGET:+--target "$SPF_TARGET"}
