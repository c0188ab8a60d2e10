#!/usr/bin/env bash
# Installs the Debian packages spf needs (Debian 12) and the Python environment of the ROS
# bag converter (.venv, pinned versions of tools/rosbag/requirements.txt). Idempotent: does
# nothing when all are present. Run as root (or with sudo available).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache
  clang libclang-rt-14-dev
  libmrpt-dev mrpt-apps
  libgdal-dev gdal-bin
  libopencv-dev
  libyaml-cpp-dev
  libcli11-dev
  catch2
  libeigen3-dev
  nlohmann-json3-dev
  zlib1g-dev
  liblz4-dev
  python3
  python3-venv
  python3-matplotlib
  snakemake
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
else
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The bag converter's environment: rebuilt only when requirements.txt changed (its hash is
# kept in .venv/requirements.sha256). The only download of the project besides apt.
root="$(cd "$(dirname "$0")/.." && pwd)"
req="$root/tools/rosbag/requirements.txt"
venv="$root/.venv"
want="$(sha256sum "$req" | cut -d' ' -f1)"
if [ -x "$venv/bin/python3" ] && [ "$(cat "$venv/requirements.sha256" 2>/dev/null)" = "$want" ]; then
  echo "setup: python environment .venv up to date"
else
  echo "setup: creating the python environment .venv ($req)"
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check --no-cache-dir -r "$req"
  echo "$want" > "$venv/requirements.sha256"
fi
