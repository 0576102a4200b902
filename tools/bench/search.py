#!/usr/bin/env python3
"""Search benchmark (the search issue): the real chopper-vdb on generated samples, classic models
scaled to a 375 mm longest side with a 150 mm cube printer, and the other open implementation's
(pychop3d) examples at its settings. Prints markdown tables: one run per model, then the beam
width study (b = 1, 2, 4, 8) on one model.

    python3 tools/bench/search.py [--exe build/chopper-vdb] [--quick] [--no-fidelity]

The fidelity columns (chopper-fidelity, built beside the executable): distances between the
parts and the input surface, both ways, cut faces and connectors excluded (the input is the
reference even where it is open or a soup, so scans read high).
"""
import argparse, json, os, subprocess, sys, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
MODELS = os.path.abspath(os.path.join(ROOT, "..", "shared", "models"))
FIDELITY = True  # --no-fidelity turns the distance measurement off



def benchmark_jobs():
    """(name, path, printer, longest side or None) from benchmark_models.tsv; None if a shared
    model is missing."""
    jobs = []
    for line in open(os.path.join(HERE, "benchmark_models.tsv")):
        if not line.strip() or line.startswith("#"):
            continue
        name, file, printer, size = line.rstrip("\n").split("\t")
        path = os.path.join(ROOT, file) if file.startswith("samples/") else os.path.join(MODELS, file)
        jobs.append((name, path, printer, None if size == "-" else float(size)))
    return jobs


def longest_side(exe, path):
    info = json.loads(subprocess.run([exe, "--info", path], capture_output=True, text=True,
                                     check=True).stdout)
    b = info["bounding_box_mm"]
    return max(b["max"][i] - b["min"][i] for i in range(3)), info["triangles"]


def run(exe, path, printer, scale=1.0, extra=()):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "o")
        cmd = [exe, path, "--printer", printer, "--scale", repr(scale), "-q", "-o", out, *extra]
        t0 = time.time()
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        _, _, rusage = os.wait4(p.pid, 0)
        wall = time.time() - t0
        err = p.stderr.read()
        if not os.path.exists(os.path.join(out, "report.json")):
            return None, wall, rusage.ru_maxrss / 1024, err.strip().splitlines()[-1:]
        rep = json.load(open(os.path.join(out, "report.json")))
        # Fidelity: the parts against the input surface, away from the cuts (chopper-fidelity).
        fid = os.path.join(os.path.dirname(os.path.abspath(exe)), "chopper-fidelity")
        if FIDELITY and os.path.exists(fid):
            f = subprocess.run([fid, out, "--samples", "100000"], capture_output=True, text=True)
            if f.returncode == 0:
                rep["fidelity"] = json.loads(f.stdout)
        return rep, wall, rusage.ru_maxrss / 1024, None


def row(name, tris, rep, wall, rss, err):
    if rep is None:
        return f"| {name} | {tris} | FAILED: {err} | | | | | | | | |"
    s, t = rep["search"], rep["timings_s"]
    fits = all(p["fits_printer"] for p in rep["parts"])
    stages = " / ".join(f"{t.get(k, 0):.1f}" for k in ["level set", "search grid", "search",
                                                        "connectors", "parts"])
    c = rep["connectors"]
    # Parts carry pegs and pockets: compare the model with Σ parts − pegs + pockets. The model's
    # volume is the input's own when it is closed (parts rebuilt from its triangles come out
    # nearer it than the coarse model-wide level set), else the level set's.
    inp = rep["input"]
    closed = inp["closed"] and inp["shells"] == 1 and inp["signed_volume_mm3"] > 0
    model = inp["signed_volume_mm3"] if closed else rep["level_set"]["volume_mm3"]
    vol = (rep["search"]["parts_volume_mm3"] - c["pegs_volume_mm3"] + c["pockets_volume_mm3"]) \
        / model
    missing = f", {c['interfaces_without_connector']} bare" if c["interfaces_without_connector"] else ""
    # Connectors per interface that has any: the median (fewer, larger where they fit).
    per = sorted(i["connectors"] for cut in rep["tree"]["cuts"] for i in cut["interfaces"]
                 if i["connectors"] > 0)
    if per:
        missing += f", median {per[len(per) // 2]}"
    ind = s.get("independent")
    won = (f" {s['chosen']} (beam {s['beam_parts']}, grid {s['grid_parts']}" +
           (f", independent {ind['parts']}" if ind else "") + ")")
    return (f"| {name} | {tris} | {len(rep['parts'])}{'' if fits else ' (NOT ALL FIT)'}{won} | "
            f"{s['theta0']:.0f} | {s['occupied_grid_cells']} | {s['objective']['total']:.3f} | "
            f"{c['count']}{missing} | {stages} | {wall:.1f} | {rss:.0f} | {vol:.4f} "
            f"({'input' if closed else 'level set'}) | {fidelity(rep, 'input_to_parts')} | "
            f"{fidelity(rep, 'parts_to_input')} |")


def fidelity(rep, way, digits=3):
    """mean / p95 / max mm of rep["fidelity"] (chopper-fidelity's JSON) one way, or ""."""
    f = rep.get("fidelity")
    if not f:
        return ""
    d = f[way]
    return f"{d['mean_mm']:.{digits}f} / {d['p95_mm']:.{digits}f} / {d['max_mm']:.{digits - 1}f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "chopper-vdb"))
    ap.add_argument("--quick", action="store_true", help="fewer models, no beam study")
    ap.add_argument("--no-fidelity", action="store_true", help="skip the distance column")
    a = ap.parse_args()
    global FIDELITY
    FIDELITY = not a.no_fidelity
    print("| model | triangles | parts: chosen (beam, grid, independent) | Θ0 | occupied grid cells | objective | connectors (bare, median per interface) | "
          "s: level set / search grid / search / connectors / parts | total s | peak RSS MB | "
          "(Σ parts − pegs + pockets) / model volume | input → parts mm: mean / p95 / max | "
          "parts → input mm: mean / p95 / max |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: | --- | --- |")
    jobs = [j for j in benchmark_jobs() if os.path.exists(j[1])]
    if not os.path.isdir(MODELS):
        print("(../shared/models absent: samples only)", file=sys.stderr)
    if a.quick:
        jobs = jobs[:6]
    for name, path, printer, size in jobs:
        longest, tris = longest_side(a.exe, path)
        scale = size / longest if size else 1.0
        rep, wall, rss, err = run(a.exe, path, printer, scale)
        print(row(name, tris, rep, wall, rss, err), flush=True)
    if a.quick or not os.path.isdir(MODELS):
        return 0
    print("\nBeam width study (classic/fertility.off at 375 mm, 150 mm printer):\n")
    print("| b | parts | objective | search s | total s |")
    print("| ---: | ---: | ---: | ---: | ---: |")
    path = os.path.join(MODELS, "classic/fertility.off")
    longest, _ = longest_side(a.exe, path)
    for b in [1, 2, 4, 8]:
        rep, wall, rss, err = run(a.exe, path, "150x150x150", 375.0 / longest, ["-b", str(b)])
        if rep is None:
            print(f"| {b} | FAILED: {err} | | | |")
            continue
        print(f"| {b} | {len(rep['parts'])} | {rep['search']['objective']['total']:.3f} | "
              f"{rep['timings_s']['search']:.1f} | {wall:.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
