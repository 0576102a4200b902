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
# The 3D viewer, half exploded, as headless Chromium (software WebGL) draws it.
chromium --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader \
  --disable-background-networking --disable-component-update --disable-sync --no-first-run \
  --user-data-dir="$out/profile" --virtual-time-budget=10000 --window-size=900,700 \
  --screenshot="$out/viewer.png" "file://$out/kit/assembly.html#explode=0.5" 2>/dev/null
cp "$out/viewer.png" samples/example/viewer.png
rm -rf "$out"
echo "samples/example/ updated"
