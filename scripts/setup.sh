#!/usr/bin/env bash
# Installs the Debian packages spf needs (Debian 12). Idempotent: does nothing when all
# are present. Run as root (or with sudo available).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache
  libmrpt-dev mrpt-apps
  libgdal-dev gdal-bin
  libopencv-dev
  libyaml-cpp-dev
  libcli11-dev
  catch2
  libeigen3-dev
  nlohmann-json3-dev
  zlib1g-dev
  python3
  python3-matplotlib
  snakemake
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
