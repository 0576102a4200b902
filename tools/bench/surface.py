#!/usr/bin/env python3
"""Surface benchmark (the print-resolution issue): every benchmark model through two
executables (a baseline and this build) at default options, one row per model and executable:
parts, the input -> parts and parts -> input distances (this build's chopper-fidelity for both:
mean / p95 / max mm, cut faces and connectors excluded), STL bytes and triangles of the print
files, the parts stage and total seconds, peak memory, and where the outer surface came from.

    python3 tools/bench/surface.py --baseline OLD/chopper-vdb [--baseline OLDER/chopper-vdb]
                                   [--exe build/chopper-vdb] [--after-args "OPTIONS"]
                                   [--quick | --scans] [--only NAME_SUBSTRING]

Scans and soups read high by construction: the input itself has holes and inner faces.
"""
import argparse, json, os, subprocess, sys, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from search import MODELS, benchmark_jobs, fidelity, longest_side  # noqa: E402

QUICK = ("sculpture", "bunny", "rocker", "max-planck", "scan_holes")
# --scans: real open scans (holes, inner sheets, overlapping shells) under ../shared/models.
SCANS = (("scan/bunny_zipper_holes.ply @375mm", "scan/bunny_zipper_holes.ply", "150x150x150", 375),
         ("scan/lionstatue_open.obj @375mm", "scan/lionstatue_open.obj", "150x150x150", 375),
         ("scan/demosthenes_photoscan.obj @375mm", "scan/demosthenes_photoscan.obj",
          "150x150x150", 375),
         ("scan/kitten_holes.off @375mm", "scan/kitten_holes.off", "150x150x150", 375),
         ("scan/bunny_rangescan_top2.ply @300mm", "scan/bunny_rangescan_top2.ply", "150x150x150",
          300),
         ("scan/bunny_rangescans_merged.ply @600mm, 250 x 210 x 210 printer",
          "scan/bunny_rangescans_merged.ply", "250x210x210", 600))


def measure(exe, path, printer, scale, fid, extra=()):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "o")
        cmd = [exe, path, "--printer", printer, "--scale", repr(scale), "-q", "-o", out, *extra]
        t0 = time.time()
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        _, _, rusage = os.wait4(p.pid, 0)
        wall = time.time() - t0
        err = p.stderr.read().strip().splitlines()
        if not os.path.exists(os.path.join(out, "report.json")):
            return {"error": err[-1:] or ["no report"]}
        rep = json.load(open(os.path.join(out, "report.json")))
        f = subprocess.run([fid, out, "--samples", "100000"], capture_output=True, text=True)
        measured = json.loads(f.stdout) if f.returncode == 0 else None
        stl = [os.path.join(out, p["file"]) for p in rep["parts"]]
        return {
            "parts": len(rep["parts"]),
            "fits": all(p["fits_printer"] for p in rep["parts"]),
            "bytes": sum(os.path.getsize(s) for s in stl),
            "triangles": sum(p["triangles"] for p in rep["parts"]),
            "parts_s": rep["timings_s"].get("parts", 0),
            "total_s": wall,
            "rss_mb": rusage.ru_maxrss / 1024,
            "fidelity": measured,
            "surface": rep.get("surface", {}).get("outer_surface", "the level set"),
        }


def thick(r):
    """The input -> parts maximum away from features thinner than two voxels (and their rims),
    the thin and rim sample counts, and the maximum with the rims counted in."""
    f = (r.get("fidelity") or {}).get("input_to_parts", {})
    if f.get("thin_points", -1) < 0:
        return "-"
    return (f"{f['max_thick_mm']:.3f} ({f['thin_points']} + {f['rim_points']}; "
            f"rims in {f['max_ray_thick_mm']:.3f})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=os.path.join(HERE, "..", "..", "build", "chopper-vdb"))
    ap.add_argument("--baseline", required=True, action="append",
                    help="an executable to compare against (repeatable: each is a row, labelled "
                    "by its folder's name)")
    ap.add_argument("--quick", action="store_true", help=f"only {', '.join(QUICK)}")
    ap.add_argument("--only", default=None)
    ap.add_argument("--scans", action="store_true", help="the real scans instead (open inputs)")
    ap.add_argument("--after-args", default="",
                    help="options for this build's runs only, e.g. \"--voxel-size 0.4\" (the "
                    "baselines run at default options)")
    a = ap.parse_args()
    jobs = benchmark_jobs()
    if a.scans:
        jobs = [(name, os.path.join(MODELS, file), printer, size)
                for name, file, printer, size in SCANS]
    jobs = [j for j in jobs if os.path.exists(j[1])]
    if a.quick:
        jobs = [j for j in jobs if any(q in j[0] for q in QUICK)]
    if a.only:
        jobs = [j for j in jobs if a.only in j[0]]
    # One measurement for both runs: the chopper-fidelity beside this build's executable.
    fid = os.path.join(os.path.dirname(os.path.abspath(a.exe)), "chopper-fidelity")
    print("| model | run | parts | input → parts mm (mean / p95 / max) | max where ≥ 2 voxels "
          "thick mm (thin + rim samples; with rims) | parts → input mm | STL MB | triangles | parts s | total s | "
          "peak MB | outer surface |")
    print("| --- | --- | ---: | --- | --- | --- | ---: | ---: | ---: | ---: | ---: | --- |")
    for name, path, printer, size in jobs:
        longest, _ = longest_side(a.exe, path)
        scale = size / longest if size else 1.0
        runs = [(os.path.basename(os.path.dirname(os.path.abspath(b))), b) for b in a.baseline]
        for label, exe in runs + [("after", a.exe)]:
            extra = a.after_args.split() if exe == a.exe else []
            r = measure(exe, path, printer, scale, fid, extra)
            if "error" in r:
                print(f"| {name} | {label} | FAILED: {r['error']} |||||||||")
                continue
            surface = r["surface"].split(" (")[0]
            print(f"| {name} | {label} | {r['parts']}{'' if r['fits'] else ' (a part misses)'} | "
                  f"{fidelity(r, 'input_to_parts', 4) or '-'} | {thick(r)} | "
                  f"{fidelity(r, 'parts_to_input', 4) or '-'} | "
                  f"{r['bytes'] / 1e6:.1f} | {r['triangles']} | {r['parts_s']:.1f} | "
                  f"{r['total_s']:.1f} | {r['rss_mb']:.0f} | {surface} |", flush=True)


if __name__ == "__main__":
    main()
