#!/usr/bin/env bash
# Installs dependencies, builds, and runs the test suite (the default CTest label set: every
# test except those labelled "slow"; pass -L slow or --all to run those too).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
cd build
if [ "${1:-}" = "--all" ]; then
  ctest --output-on-failure -j2
else
  ctest --output-on-failure -j2 -LE "slow|clients" "$@"
fi
