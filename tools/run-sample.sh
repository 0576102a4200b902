#!/usr/bin/env bash
# Installs dependencies, builds, and runs chopper-vdb on the bundled sculpture sample.
# Output: out/sculpture/ (assembly.html with its 3D viewer in viewer/, parts/ ready to print,
# parts.3mf, plates/, assembled/, report.json, preview.png, exploded.png, stress.png).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
./build/chopper-vdb samples/sculpture.stl --printer 150x150x150 --up 0,0,1 --pack \
  -o out/sculpture --force
echo "output in $(pwd)/out/sculpture (open assembly.html)"
