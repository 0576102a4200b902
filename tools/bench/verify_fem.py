#!/usr/bin/env python3
"""Voxel FEM against TetGen's tetrahedra (the connectors issue's check): the three busts of
../shared/models/classic at 375 mm on a 150 mm printer, standing on their base (--up per
model), with --verify-fem. Per cut: tension and shear p95 from both, their ratio (tetrahedral /
voxel), and the joint's smallest safety factor; per model the mesh sizes and seconds.

    python3 tools/bench/verify_fem.py [--exe build/chopper-vdb]
"""
import argparse, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import search  # noqa: E402
from search import ROOT, longest_side, run  # noqa: E402

BUSTS = [("classic/bust_max-planck.obj", "0,1,0"), ("classic/bust_nefertiti.obj", "0,0,1"),
         ("classic/bust_igea.ply", "0,1,0")]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "chopper-vdb"))
    a = ap.parse_args()
    search.FIDELITY = False
    print("| model | up | parts | cut | tension p95 voxel / tet MPa | ratio | shear p95 voxel / tet "
          "MPa | ratio | min safety factor | tetrahedra | verify s | total s |")
    print("| --- | --- | ---: | ---: | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: |")
    for rel, up in BUSTS:
        path = os.path.join(search.MODELS, rel)
        if not os.path.exists(path):
            continue
        longest, _ = longest_side(a.exe, path)
        rep, wall, rss, err = run(a.exe, path, "150x150x150", 375.0 / longest,
                                  ["--up", up, "--verify-fem"])
        if rep is None:
            print(f"| {rel} | {up} | FAILED: {err} | | | | | | | | | |", flush=True)
            continue
        check = rep["structure"]["verify_fem"]
        sf = [i["safety_factor"] for c in rep["tree"]["cuts"] for i in c["interfaces"]
              if i.get("safety_factor") is not None and i["connectors"] > 0]
        minsf = f"{min(sf):.0f}" if sf else "—"
        if check.get("error"):
            print(f"| {rel} | {up} | {len(rep['parts'])} | | TetGen: {check['error']} | | | | "
                  f"{minsf} | | | {wall:.1f} |", flush=True)
            continue
        for c in check["cuts"]:
            v, t = c["voxel"] or {}, c["tetrahedral"] or {}
            mpa = lambda d, k: f"{d[k]:.4f}" if k in d else "—"
            tr = c["tension_p95_ratio"]
            sr = c["shear_p95_ratio"]
            print(f"| {rel} | {up} | {len(rep['parts'])} | {c['cut']} | "
                  f"{mpa(v, 'tension_p95_mpa')} / {mpa(t, 'tension_p95_mpa')} | "
                  f"{'—' if tr is None else f'{tr:.2f}'} | "
                  f"{mpa(v, 'shear_p95_mpa')} / {mpa(t, 'shear_p95_mpa')} | "
                  f"{'—' if sr is None else f'{sr:.2f}'} | {minsf} | {check['tetrahedra']} | "
                  f"{check['seconds']:.1f} | {wall:.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
