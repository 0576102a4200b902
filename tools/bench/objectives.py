#!/usr/bin/env python3
"""What each objective term changes (the search issue's with/without study): the real chopper-vdb on
one model with every weight at its default, then with one term switched off at a time. Prints a
markdown table: parts, each term of the final tree, the cuts, and whether the partition changed.

    python3 tools/bench/objectives.py [--exe build/chopper-vdb] [--model samples/sculpture.stl]
"""
import argparse, json, os, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))

TERMS = ["part", "util", "connector", "fragility", "seam", "symmetry", "structure"]


def run(exe, model, printer, extra):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "o")
        p = subprocess.run([exe, model, "--printer", printer, "-q", "-o", out, *extra],
                           capture_output=True, text=True)
        if p.returncode != 0:
            return None, p.stderr.strip().splitlines()[-1:]
        return json.load(open(os.path.join(out, "report.json"))), None


def cuts_of(rep):
    return [(tuple(round(x, 2) for x in c["normal"]), round(c["offset_mm"], 1)) for c in rep["tree"]["cuts"]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "chopper-vdb"))
    ap.add_argument("--model", default=os.path.join(ROOT, "samples", "sculpture.stl"))
    ap.add_argument("--printer", default="150x150x150")
    ap.add_argument("--up", default="0,0,1", help="gravity axis for the structural term ('' = none)")
    a = ap.parse_args()
    base_args = ["--up", a.up] if a.up else []
    print(f"Model {os.path.relpath(a.model, ROOT)}, printer {a.printer}, --up {a.up or 'none'}\n")
    print("| run | parts | " + " | ".join(f"f_{t}" for t in TERMS) + " | total | bare interfaces | cuts (normal, offset mm) | changed |")
    print("| --- | ---: | " + " | ".join("---:" for _ in TERMS) + " | ---: | ---: | --- | --- |")
    base = None
    for term in [None] + TERMS[1:]:
        extra = list(base_args)
        if term:
            extra += [f"--w-{term}", "0"]
        rep, err = run(a.exe, a.model, a.printer, extra)
        name = "all terms" if term is None else f"without f_{term}"
        if rep is None:
            print(f"| {name} | FAILED: {err} |")
            continue
        o = rep["search"]["objective"]
        cuts = cuts_of(rep)
        if base is None:
            base = cuts
        changed = "—" if term is None else ("no" if cuts == base else "yes")
        print(f"| {name} | {len(rep['parts'])} | " + " | ".join(f"{o.get('f_' + t, 0):.3f}" for t in TERMS) +
              f" | {o['total']:.3f} | {rep['connectors']['interfaces_without_connector']} | "
              + "; ".join(f"{n} {d}" for n, d in cuts) + f" | {changed} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
