#!/usr/bin/env python3
"""A/B check for changes that must not change results (refactors): runs every benchmark model
(tools/bench/benchmark_models.tsv, scaled as search.py does) plus a few option variants with two
executables and compares what they wrote — report.json with every timing removed, and every other
output file byte for byte (files named with --ignore, e.g. a picture the change redraws, are only
checked to exist in both). Prints a table and exits 1 on any difference.

    python3 tools/bench/same_reports.py --a /tmp/base/chopper-vdb --b build/chopper-vdb \
        [--ignore stress.png] [--quick]
"""
import argparse, filecmp, json, os, subprocess, sys, tempfile, time

from search import MODELS, ROOT, benchmark_jobs, longest_side

# Options that reach the stages the plain runs skip: FEM and plates, dowels and hollow parts,
# fixed cuts and guidance.
VARIANTS = [
    ("samples/sculpture.stl --up --pack", "samples/sculpture.stl", "150x150x150", 1.0,
     ["--up", "0,0,1", "--pack"]),
    ("samples/sculpture.stl dowel hollow", "samples/sculpture.stl", "150x150x150", 1.0,
     ["--connector", "dowel", "--hollow", "3"]),
    ("samples/sculpture.stl --cut --avoid", "samples/sculpture.stl", "150x150x150", 1.0,
     ["--cut", "0,0,1,150", "--avoid", "sphere:0,0,300,40"]),
]

TIMING_KEYS = {"timings_s", "seconds", "solve_seconds", "search_phases_s"}


def strip_timings(value):
    if isinstance(value, dict):
        return {k: strip_timings(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [strip_timings(v) for v in value]
    return value


def files_under(folder):
    out = set()
    for base, _, names in os.walk(folder):
        for n in names:
            out.add(os.path.relpath(os.path.join(base, n), folder))
    return out


def run(exe, path, printer, scale, extra, out):
    cmd = [exe, path, "--printer", printer, "--scale", repr(scale), "-q", "-o", out, *extra]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p.returncode, time.time() - t0, p.stderr.strip().splitlines()[-1:] if p.returncode else []


def first_difference(a, b, where="report"):
    if type(a) != type(b):
        return where
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{where}.{k}"
            d = first_difference(a[k], b[k], f"{where}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where} (length {len(a)} vs {len(b)})"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{where}: {a!r} vs {b!r}"


def load_report(out_dir):
    """report.json without timings, its own output folder named OUT (the runner-ups' commands
    name it, and the two runs write to different folders)."""
    text = open(os.path.join(out_dir, "report.json")).read().replace(out_dir, "OUT")
    return strip_timings(json.loads(text))


def compare(a_dir, b_dir, ignore):
    ra, rb = load_report(a_dir), load_report(b_dir)
    diff = first_difference(ra, rb)
    if diff:
        return diff
    fa, fb = files_under(a_dir), files_under(b_dir)
    if fa != fb:
        return "files: " + ", ".join(sorted(fa ^ fb))
    for f in sorted(fa):
        if f == "report.json" or os.path.basename(f) in ignore:
            continue
        pa, pb = os.path.join(a_dir, f), os.path.join(b_dir, f)
        if filecmp.cmp(pa, pb, shallow=False):
            continue
        # A page that names its own output folder (the runner-ups' commands) is the same page.
        ta, tb = open(pa, "rb").read(), open(pb, "rb").read()
        if ta.replace(a_dir.encode(), b"OUT") != tb.replace(b_dir.encode(), b"OUT"):
            return f"{f} differs"
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--a", required=True, help="the reference executable (e.g. today's main)")
    ap.add_argument("--b", default=os.path.join(ROOT, "build", "chopper-vdb"))
    ap.add_argument("--ignore", action="append", default=[],
                    help="output file name compared by presence only (repeatable)")
    ap.add_argument("--quick", action="store_true", help="the samples and variants only")
    a = ap.parse_args()
    jobs = []
    for name, path, printer, size in benchmark_jobs():
        if not os.path.exists(path) or (a.quick and not name.startswith("samples/")):
            continue
        scale = size / longest_side(a.a, path)[0] if size else 1.0
        jobs.append((name, path, printer, scale, []))
    for name, file, printer, scale, extra in VARIANTS:
        jobs.append((name, os.path.join(ROOT, file), printer, scale, extra))
    if not os.path.isdir(MODELS):
        print("(../shared/models absent: samples only)", file=sys.stderr)
    print("| model | a s | b s | same |")
    print("| --- | ---: | ---: | --- |")
    failed = 0
    for name, path, printer, scale, extra in jobs:
        with tempfile.TemporaryDirectory() as tmp:
            oa, ob = os.path.join(tmp, "a"), os.path.join(tmp, "b")
            ca, ta, ea = run(a.a, path, printer, scale, extra, oa)
            cb, tb, eb = run(a.b, path, printer, scale, extra, ob)
            if ca or cb:
                verdict = "same failure" if ca == cb and ea == eb else f"exit {ca} vs {cb}: {ea} {eb}"
            else:
                d = compare(oa, ob, set(a.ignore))
                verdict = "yes" if d is None else "NO: " + d
            failed += not verdict.startswith(("yes", "same failure"))
            print(f"| {name} | {ta:.1f} | {tb:.1f} | {verdict} |", flush=True)
    print(f"\n{len(jobs) - failed} of {len(jobs)} runs identical but for timings")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
