#!/usr/bin/env bash
# Installs the Debian packages chopper-vdb needs to build, test and benchmark (gnuplot-nox draws
# the benchmarks' plots). Idempotent: packages that
# are already installed are skipped, and apt is not touched at all when nothing is missing.
set -euo pipefail
packages=(
  build-essential cmake ccache pkg-config
  libopenvdb-dev libtbb-dev libeigen3-dev libopenmesh-dev libtet1.5-dev
  libboost-program-options-dev libboost-iostreams-dev catch2
  libpng-dev nlohmann-json3-dev lib3mf-dev libzip-dev zlib1g-dev
  libjs-three
  admesh chromium prusa-slicer
  gnuplot-nox
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
