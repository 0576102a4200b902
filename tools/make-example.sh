#!/usr/bin/env bash
# Regenerates the README's worked example pictures in samples/example/ from the bundled
# sculpture, with the exact command the README shows.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
out=$(mktemp -d)
./build/chopper-vdb samples/sculpture.stl --printer 150x150x150 --up 0,0,1 --pack -o "$out/kit" -q
mkdir -p samples/example
cp "$out/kit/preview.png" "$out/kit/exploded.png" "$out/kit/stress.png" samples/example/
cp "$out/kit/assembly/step_01.png" samples/example/step_01.png
rm -rf "$out"
echo "samples/example/ updated"
