#!/usr/bin/env python3
"""Foundation benchmark: every model of ../shared/models through the real chopper-vdb.

Each model is scaled so its longest side is --size mm (default 200) and run at --voxel mm
(default 1) with a printer large enough to hold it, so the level set and remesh are what is
measured. Prints a markdown table: model, triangles, defects, voxel size, level-set time,
output closed/manifold, level-set volume against the input's signed volume (closed inputs).

    python3 tools/bench/models.py [--exe build/chopper-vdb] [--models ../shared/models]
"""
import argparse, json, os, subprocess, sys, tempfile, time

def main():
    root = os.path.abspath(ARGS.models)
    files = []
    for dirpath, _, names in os.walk(root):
        if "/sources" in dirpath:
            continue
        for n in sorted(names):
            if n.lower().endswith((".stl", ".obj", ".ply", ".off")):
                files.append(os.path.join(dirpath, n))
    files.sort()
    print("| model | triangles | defects | voxel mm | level set s | total s | closed+manifold | volume vs input |")
    print("| --- | ---: | --- | ---: | ---: | ---: | :---: | ---: |")
    failures = 0
    for f in files:
        rel = os.path.relpath(f, root)
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "o")
            probe = subprocess.run([ARGS.exe, "--info", f], capture_output=True, text=True)
            if probe.returncode != 0:
                m = probe.stderr.strip().splitlines()
                print(f"| {rel} | | | | | | error: {m[-1] if m else probe.returncode} | |")
                failures += 1
                continue
            b = json.loads(probe.stdout)["bounding_box_mm"]
            longest = max(b["max"][i] - b["min"][i] for i in range(3))
            scale = ARGS.size / longest
            t0 = time.time()
            r = subprocess.run([ARGS.exe, f, "--scale", repr(scale), "--printer", "1e5x1e5x1e5",
                                "--voxel-size", str(ARGS.voxel), "-q", "-o", out],
                               capture_output=True, text=True)
            wall = time.time() - t0
            if r.returncode != 0:
                msg = r.stderr.strip().splitlines()
                print(f"| {rel} | | | | | {wall:.1f} | FAILED: {msg[-1] if msg else r.returncode} | |")
                failures += 1
                continue
            rep = json.load(open(os.path.join(out, "report.json")))
            i = rep["input"]
            defects = []
            for key, label in [("boundary_edges", "open"), ("nonmanifold_edges", "nm-edges"),
                               ("inconsistent_orientation_edges", "flipped"),
                               ("nonmanifold_vertices", "nm-verts"), ("degenerate_faces", "degen"),
                               ("duplicate_faces", "dup")]:
                if i[key]:
                    defects.append(f"{label} {i[key]}")
            if i["shells"] > 1:
                defects.append(f"{i['shells']} shells")
            ok = all(p["closed_manifold"] for p in rep["parts"])
            vol = rep["level_set"]["volume_mm3"]
            ratio = ""
            if i["closed"] and i["signed_volume_mm3"] != 0:
                ratio = f"{vol / abs(i['signed_volume_mm3']):.3f}"
            print(f"| {rel} | {i['triangles']} | {', '.join(defects) or 'none'} | "
                  f"{rep['settings']['voxel_size_mm']:.2f} | {rep['timings_s']['level set']:.2f} | "
                  f"{rep['timings_s']['total']:.2f} | {'yes' if ok else 'NO'} | {ratio} |", flush=True)
    print(f"\n{len(files)} models, {failures} failed")
    return 1 if failures else 0

if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--exe", default=os.path.join(here, "..", "..", "build", "chopper-vdb"))
    ap.add_argument("--models", default=os.path.join(here, "..", "..", "..", "shared", "models"))
    ap.add_argument("--size", type=float, default=200.0)
    ap.add_argument("--voxel", type=float, default=1.0)
    ARGS = ap.parse_args()
    sys.exit(main())
