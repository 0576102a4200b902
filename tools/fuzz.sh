#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) in build-fuzz/, seeds their corpora from
# samples/ and a few hand-made inputs, and runs each target SECONDS (default 60) through CTest
# (label "fuzz"). A crash leaves build-fuzz/crash-TARGET-*; make it a regression test.
#   bash tools/fuzz.sh [SECONDS] [TARGET...]     e.g. bash tools/fuzz.sh 1800 stl ply
# Run it on an otherwise idle machine: a starved fuzzer reports its 30 s per-input timeout on
# inputs that take a second. FUZZ_JOBS=2 runs two targets at a time. The full log is build-fuzz/fuzz.log; the end prints
# each target's executions and result.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
bash tools/install-deps.sh
export DEBIAN_FRONTEND=noninteractive
dpkg-query -W -f='${Status}' clang libclang-rt-14-dev 2>/dev/null | grep -c "install ok installed" |
  grep -q 2 || { [ "$(id -u)" -eq 0 ] && apt-get install -y -qq clang libclang-rt-14-dev ||
                 sudo apt-get install -y -qq clang libclang-rt-14-dev; }
cmake -S . -B build-fuzz -DCHOPPER_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCHOPPER_FUZZ_SECONDS="$seconds" > /dev/null
cmake --build build-fuzz -j2
c=build-fuzz/corpus
mkdir -p $c/stl $c/obj $c/ply $c/off $c/options $c/config
# Seeds: the bundled samples (first 64 KiB) and small inputs of each flavour.
head -c 65536 samples/sculpture.stl > $c/stl/sculpture.stl
printf 'solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n' > $c/stl/ascii.stl
head -c 65536 samples/scan_holes.obj > $c/obj/scan_holes.obj
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1/1/1 2/2/2 4/4/4\nf -1 -2 -3\n' > $c/obj/tet.obj
head -c 65536 samples/assembly_nonmanifold.ply > $c/ply/assembly.ply
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2\n' > $c/ply/colour.ply
printf 'OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n4 0 1 3 2\n' > $c/off/quad.off
printf 'model.stl\n-p\n250x210x210\n-o\nout\n--up\n0,0,1\n--cut\n1,0,0,50\n--avoid\nsphere:1,2,3,4\n--max-memory\n8G\n--prefer\nbox:0,0,0,1,1,1\n--connector\ndowel\n' > $c/options/full
printf 'model.stl\n--printer\n100x100x100\n--output\no\n--material\npetg\n--labels\nnone\n--max-parts\n3\n--pack\n--plate-spacing\n4\n' > $c/options/kit
printf 'printer = 250x210x210\noutput = out\nbeam-width = 2\nclearance = 0.3\ncut = 0,0,1,10\navoid = sphere:0,0,0,5\n# comment\n[section]\n' > $c/config/basic.ini
status=0
ctest --test-dir build-fuzz -L fuzz -V -j "${FUZZ_JOBS:-1}" ${*:+-R "fuzz:($(IFS='|'; echo "$*"))$"} \
  > build-fuzz/fuzz.log 2>&1 || status=$?
grep -E "^[0-9]+: (Done [0-9]+ runs|SUMMARY)|Test +#[0-9]+: fuzz:" build-fuzz/fuzz.log || true
exit $status
