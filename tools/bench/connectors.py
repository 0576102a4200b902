#!/usr/bin/env python3
"""Connector benchmark (the connectors issue): the real chopper-vdb on the benchmark models
(benchmark_models.tsv), with a baseline executable in the same run. Per model and executable:
connectors by kind and size, bare interfaces (and why), the median per interface, tongue
footprints, the smallest safety factor (with --up), the parts stage and total seconds, and
whether every part is closed and fits.

    python3 tools/bench/connectors.py [--exe build/chopper-vdb] [--baseline OLD_EXE]
                                      [--up 0,0,1] [--only NAME_SUBSTRING] [--extra MODEL.obj:PRINTER]

--extra MODEL:PRINTER[:LONGEST_MM] adds a model of your own (e.g. a thin shell), scaled to that
longest side. Without --extra the thin-walled shared models below run too (what the tongue is
for: housings, cases, plates).
"""
import argparse, collections, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from search import ROOT, benchmark_jobs, longest_side, run  # noqa: E402
import search  # noqa: E402


# Thin-walled shared models: an electronics housing (2 mm walls, 4 mm where they meet), an
# Arduino case, a 1/8 in tray bottom, a spool holder; scaled so that cuts cross their walls.
THIN_WALLED = [
    "printable/pychop3d_electronics_housing.stl:150x150x150:300",
    "printable/thingi10k_65004.stl:100x100x100:250",
    "printable/trimesh_1002_tray_bottom.stl:200x200x200",
    "printable/thingi10k_908460.stl:100x100x100:200",
]


def summary(rep):
    kinds = collections.Counter()
    sizes = collections.Counter()
    tongue_mm2 = 0.0
    per, bare, why = [], 0, collections.Counter()
    sf = None
    for cut in rep["tree"]["cuts"]:
        for k in cut["connectors"]:
            kinds[k["type"]] += 1
            if k["type"] == "tongue":
                tongue_mm2 += k["tongue"]["footprint_mm2"]
            else:
                sizes[f"{2 * k['radius_mm']:.1f}"] += 1
        for i in cut["interfaces"]:
            if i["connectors"] > 0:
                per.append(i["connectors"])
            else:
                bare += 1
                why[(i["problem"] or "?").split(" (")[0].split(";")[0][:40]] += 1
            if i.get("safety_factor") is not None and i["connectors"] > 0:
                sf = i["safety_factor"] if sf is None else min(sf, i["safety_factor"])
    per.sort()
    t = rep["timings_s"]
    return {
        "parts": len(rep["parts"]),
        "kinds": ", ".join(f"{n} {k}" for k, n in sorted(kinds.items())) or "none",
        "sizes": ", ".join(f"{n}×⌀{s}" for s, n in sorted(sizes.items(), key=lambda x: float(x[0]))),
        "tongue_mm2": tongue_mm2,
        "bare": bare,
        "why": "; ".join(f"{n} {w}" for w, n in why.most_common()),
        "median": per[len(per) // 2] if per else 0,
        "sf": sf,
        "parts_s": t.get("parts", 0),
        "connectors_s": t.get("connectors", 0),
        "sound": all(p["closed_manifold"] for p in rep["parts"]),
        "fit": all(p["fits_printer"] for p in rep["parts"]),
    }


def cell(s, key, fmt="{}"):
    return "—" if s is None else fmt.format(s[key])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "chopper-vdb"))
    ap.add_argument("--baseline", help="another chopper-vdb to compare with, in the same run")
    ap.add_argument("--up", help="gravity direction for the FEM (safety factors), e.g. 0,0,1")
    ap.add_argument("--only", help="models whose name contains this")
    ap.add_argument("--extra", action="append", default=[], help="MODEL:PRINTER[:LONGEST_MM]")
    a = ap.parse_args()
    search.FIDELITY = False
    jobs = [j for j in benchmark_jobs() if os.path.exists(j[1])]
    for e in a.extra or THIN_WALLED:
        path, printer, *size = e.split(":")
        if not os.path.isabs(path):
            path = os.path.join(search.MODELS, path)
        if os.path.exists(path):
            jobs.append((os.path.basename(path) + (f" @{size[0]}mm" if size else ""), path,
                         printer, float(size[0]) if size else None))
    if a.only:
        jobs = [j for j in jobs if a.only in j[0]]
    extra = ["--up", a.up] if a.up else []
    exes = [("before", a.baseline)] if a.baseline else []
    exes.append(("after", a.exe))
    print("| model | run | parts | connectors | peg sizes mm | tongue mm² | bare (why) | "
          "median / interface | min safety factor | connectors s | parts s | total s | "
          "closed, fit |")
    print("| --- | --- | ---: | --- | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | --- |")
    for name, path, printer, size in jobs:
        longest, _ = longest_side(a.exe, path)
        scale = size / longest if size else 1.0
        for label, exe in exes:
            rep, wall, rss, err = run(exe, path, printer, scale, extra)
            if rep is None:
                print(f"| {name} | {label} | FAILED: {err} | | | | | | | | | | |", flush=True)
                continue
            s = summary(rep)
            bare = f"{s['bare']}" + (f" ({s['why']})" if s["bare"] else "")
            sf = "—" if s["sf"] is None else f"{s['sf']:.0f}"
            print(f"| {name} | {label} | {s['parts']} | {s['kinds']} | {s['sizes']} | "
                  f"{s['tongue_mm2']:.0f} | {bare} | {s['median']} | {sf} | "
                  f"{s['connectors_s']:.1f} | {s['parts_s']:.1f} | {wall:.1f} | "
                  f"{'yes' if s['sound'] else 'NO'}, {'yes' if s['fit'] else 'NO'} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
