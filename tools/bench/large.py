#!/usr/bin/env python3
"""Large models (issue 8): the two target runs and the scaling study, through the real chopper-vdb.

    python3 tools/bench/large.py [--exe build/chopper-vdb] [--models ../shared/models]
                                 [--only targets|triangles|size|scaling] [--plot large_scaling.png]
    python3 tools/bench/large.py --only search --baseline OLD_EXE [--search-plot search_scaling.png]

targets    igea_subdiv_1075k at 1,000 mm and bunny_rangescans_merged at 600 mm, printer
           250 x 210 x 210 (targets: under 180 s end to end, igea under 6 GB and fewer parts
           than occupied printer cells)
triangles  the generated sculpture (chopper-make-samples --sculpture) meshed at 4 / 2 / 1 / 0.5 mm
           (17k -> 1.07M triangles), always 750 mm tall on a 150 mm printer: cost against input size
size       the 67k-triangle sculpture at 2x, 4x, 6x, 8x, 10x a 150 mm printer (3 -> 100+ parts):
           cost against part count (the cost per part should stay near flat)
scaling    triangles and size (the plot needs both)
search     the size study at 2x-12x (--multiples) for this executable and --baseline: parts,
           f_seam, which search won, and a plot of parts against search seconds for both

Prints markdown tables (stage seconds from report.json, wall time and peak RSS from GNU time) and,
when gnuplot is installed, a PNG plot of the two studies.
"""
import argparse, json, os, shutil, subprocess, sys, tempfile

STAGES = ["level set", "search grid", "search", "connectors", "labels", "parts", "3mf", "viewer"]


def longest_side(exe, path):
    info = json.loads(subprocess.run([exe, "info", path], capture_output=True, text=True,
                                     check=True).stdout)
    b = info["bounding_box_mm"]
    return max(b["max"][i] - b["min"][i] for i in range(3)), info["triangles"]


def run(exe, path, size_mm, printer, tmp):
    longest, triangles = longest_side(exe, path)
    out = os.path.join(tmp, "out")
    rss_file = os.path.join(tmp, "rss")
    cmd = ["/usr/bin/time", "-f", "%e %M", "-o", rss_file, exe, path, "--scale",
           repr(size_mm / longest), "--printer", printer, "-q", "--force", "-o", out]
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall, rss_kb = open(rss_file).read().split()[-2:]
    row = {"model": os.path.basename(path), "triangles": triangles, "size": size_mm,
           "wall": float(wall), "rss_gb": int(rss_kb) / 1e6, "ok": r.returncode == 0}
    if r.returncode != 0:
        row["error"] = (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[-1]
        return row
    rep = json.load(open(os.path.join(out, "report.json")))
    row["parts"] = len(rep["parts"])
    row["cells"] = rep["search"]["occupied_grid_cells"]
    s = rep["search"]
    ind = s.get("independent")
    row["won"] = "%s (%d/%d/%s/%s)" % (s["chosen"], s["beam_parts"], s["grid_parts"],
                                       s.get("guillotine_parts") or "-",
                                       ind["parts"] if ind else "-")
    grid = s.get("grid_objective")
    row["seam"] = "%.3f / %s" % (s["objective"]["f_seam"],
                                 "%.3f" % grid["f_seam"] if grid else "-")
    row["closed"] = all(p["closed_manifold"] for p in rep["parts"])
    row["stages"] = {s: rep["timings_s"].get(s, 0.0) for s in STAGES}
    row["voxel"] = rep["settings"]["voxel_size_mm"]
    row["model_voxel"] = rep["level_set"]["voxel_size_mm"]
    # The kit's page: assembly.html and its viewer (target: a 60-part page under 6 MB).
    viewer = (rep.get("view") or {}).get("viewer") or {}
    row["page_mb"] = (os.path.getsize(os.path.join(out, "assembly.html")) +
                      viewer.get("bytes", 0)) / 1e6
    shutil.rmtree(out)
    return row


def table(title, rows):
    print(f"\n### {title}\n")
    print("| model | triangles | mm | voxel (model) | parts | chosen (beam/grid/guillotine/independent) | "
          "f_seam (chosen / grid) | cells | closed | " +
          " | ".join(STAGES) + " | wall s | s/part | peak GB | page MB |")
    print("| --- | ---: | ---: | ---: | ---: | --- | --- | ---: | :---: | " +
          " | ".join("---:" for _ in STAGES) +
          " | ---: | ---: | ---: | ---: |")
    for r in rows:
        if not r["ok"]:
            print(f"| {r['model']} | {r['triangles']} | {r['size']:.0f} | | | | | FAILED: {r['error']} |" +
                  " |" * (len(STAGES) + 1) + f" {r['wall']:.1f} | | {r['rss_gb']:.2f} | |")
            continue
        st = " | ".join(f"{r['stages'][s]:.1f}" for s in STAGES)
        print(f"| {r['model']} | {r['triangles']} | {r['size']:.0f} | {r['voxel']:.2f} "
              f"({r['model_voxel']:.2f}) | {r['parts']} | {r['won']} | {r['seam']} | {r['cells']} | "
              f"{'yes' if r['closed'] else 'NO'} | {st} | {r['wall']:.1f} | "
              f"{r['wall'] / r['parts']:.2f} | {r['rss_gb']:.2f} | {r['page_mb']:.1f} |")
    sys.stdout.flush()


def plot(tri_rows, size_rows, path):
    if not shutil.which("gnuplot"):
        print(f"\n(gnuplot not installed: no plot; apt-get install gnuplot-nox)")
        return
    with tempfile.TemporaryDirectory() as tmp:
        a, b = os.path.join(tmp, "tri.dat"), os.path.join(tmp, "size.dat")
        with open(a, "w") as f:
            for r in tri_rows:
                if r["ok"]:
                    f.write(f"{r['triangles']} {r['wall']} {r['rss_gb']}\n")
        with open(b, "w") as f:
            for r in size_rows:
                if r["ok"]:
                    f.write(f"{r['parts']} {r['wall']} {r['wall'] / r['parts']} {r['rss_gb']}\n")
        script = f"""
set terminal pngcairo size 1200,480 font ',11'
set output '{path}'
set multiplot layout 1,2
set title 'Sculpture 750 mm, printer 150 mm: input size'
set xlabel 'input triangles'; set logscale x; set ylabel 'seconds'; set y2label 'peak RSS (GB)'
set ytics nomirror; set y2tics; set key top left
plot '{a}' using 1:2 with linespoints lw 2 title 'wall time', '{a}' using 1:3 axes x1y2 with linespoints lw 2 title 'peak RSS'
unset logscale x
set title 'Sculpture 67k triangles at 2x-10x the printer: part count'
set xlabel 'parts'; set ylabel 'seconds'; set y2label 'seconds per part'
plot '{b}' using 1:2 with linespoints lw 2 title 'wall time', '{b}' using 1:3 axes x1y2 with linespoints lw 2 title 'seconds per part'
unset multiplot
"""
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
    print(f"\nplot: {path}")


def search_plot(rows_by_exe, path):
    """Parts against search seconds, one curve per executable (the size study's runs)."""
    if not shutil.which("gnuplot"):
        print(f"\n(gnuplot not installed: no plot; apt-get install gnuplot-nox)")
        return
    with tempfile.TemporaryDirectory() as tmp:
        plots = []
        for k, (label, rows) in enumerate(rows_by_exe):
            dat = os.path.join(tmp, f"s{k}.dat")
            with open(dat, "w") as f:
                for r in rows:
                    if r["ok"]:
                        f.write(f"{r['parts']} {r['stages']['search']}\n")
            plots.append(f"'{dat}' using 1:2 with linespoints lw 2 title '{label}'")
        script = f"""
set terminal pngcairo size 800,480 font ',11'
set output '{path}'
set title 'Sculpture 67k triangles on a 150 mm printer: search time against parts'
set xlabel 'parts (chosen partition)'; set ylabel 'search seconds'; set key top left
plot {', '.join(plots)}
"""
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
    print(f"\nplot: {path}")


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=os.path.join(root, "build", "chopper-vdb"))
    ap.add_argument("--make-samples", default=os.path.join(root, "build", "chopper-make-samples"))
    ap.add_argument("--models", default=os.path.join(root, "..", "shared", "models"))
    ap.add_argument("--only", choices=["targets", "triangles", "size", "scaling", "search"])
    ap.add_argument("--plot", default="large_scaling.png")
    ap.add_argument("--baseline", help="with --only search: an older chopper-vdb to compare")
    ap.add_argument("--search-plot", default="search_scaling.png")
    ap.add_argument("--multiples", default="2,4,6,8,10,12",
                    help="with --only search: the sculpture's sizes in printer sides "
                         "(24: 3.6 m, ~1,000 parts)")
    args = ap.parse_args()
    tri_rows, size_rows = [], []
    with tempfile.TemporaryDirectory() as tmp:
        if args.only in (None, "targets"):
            rows = []
            for rel, size in [("large/igea_subdiv_1075k.ply", 1000),
                              ("scan/bunny_rangescans_merged.ply", 600)]:
                path = os.path.join(args.models, rel)
                if not os.path.exists(path):
                    print(f"(skipped {rel}: not under {args.models})")
                    continue
                rows.append(run(args.exe, path, size, "250x210x210", tmp))
            table("Targets: printer 250 x 210 x 210 mm", rows)
        if args.only == "search":
            # The search at scale: this executable and a baseline on the sculpture at 2x-12x.
            mesh = os.path.join(tmp, "sculpture_2mm.stl")
            subprocess.run([args.make_samples, "--sculpture", "2", mesh], check=True,
                           capture_output=True)
            curves = []
            for label, exe in [("baseline", args.baseline), ("this", args.exe)]:
                if not exe:
                    continue
                rows = [run(exe, mesh, 150 * float(k), "150x150x150", tmp)
                        for k in args.multiples.split(",")]
                table(f"Search at scale ({label}: {exe}): the sculpture, 150 mm printer", rows)
                curves.append((label, rows))
            search_plot(curves, args.search_plot)
            return
        if args.only in (None, "triangles", "size", "scaling"):
            meshes = {}
            for h in ([4, 2, 1, 0.5] if args.only != "size" else [2]):
                p = os.path.join(tmp, f"sculpture_{h}mm.stl")
                subprocess.run([args.make_samples, "--sculpture", str(h), p], check=True,
                               capture_output=True)
                meshes[h] = p
            if args.only in (None, "triangles", "scaling"):
                tri_rows = [run(args.exe, meshes[h], 750, "150x150x150", tmp) for h in [4, 2, 1, 0.5]]
                table("Input size: sculpture 750 mm on a 150 mm printer", tri_rows)
            if args.only in (None, "size", "scaling"):
                size_rows = [run(args.exe, meshes[2], 150 * k, "150x150x150", tmp)
                             for k in [2, 4, 6, 8, 10]]
                table("Model size / printer size: the 67k-triangle sculpture, 150 mm printer",
                      size_rows)
    if any(r["ok"] for r in tri_rows) and any(r["ok"] for r in size_rows):
        plot(tri_rows, size_rows, args.plot)


if __name__ == "__main__":
    main()
