#!/usr/bin/env bash
# Installs dependencies, builds, and runs chopper-vdb on the bundled sculpture sample.
# Output: out/sculpture/ (parts/ ready to print, assembled/, report.json, preview.png,
# exploded.png).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
./build/chopper-vdb samples/sculpture.stl --printer 150x150x150 -o out/sculpture --force
echo "output in $(pwd)/out/sculpture"
