#!/usr/bin/env bash
# The main job: installs dependencies, builds, and runs spf on the bundled dataset.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out/demo
./build/apps/spf --version
