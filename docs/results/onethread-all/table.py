#!/usr/bin/env python3
"""The table of docs/results/onethread-all (issue 31): nrr-heuristic on one thread against
FILO2's short run started together with it on the other core, at FILO2's published mean
short-run time rounded up, on the X instances with n >= 501 and on Belgium. The 12 X instances
of ../x-1thread-whole come from there (its whole/ runs, the same preset, and its FILO2 logs);
the others from nrr/ and filo2/ here. FILO2's cost at nrr's budget is read from its log at the
same wall second and at the same core second (../filo2_log.py); its full run's cost and wall
time beside, and its published 10-seed mean gap. Gaps in % of the BKS.
Usage: table.py [SEED] [DIR]: DIR (default: this folder) holds nrr/ and filo2/ of another run of
run.sh, e.g. ../belgium-1thread-scan; the x-1thread-whole runs are added only to this folder's."""
import csv, json, os, statistics, sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, ".."))
from filo2_log import Filo2Log  # noqa: E402

seed = int(sys.argv[1]) if len(sys.argv) > 1 else 1
root = os.path.abspath(sys.argv[2]) if len(sys.argv) > 2 else here
anchors = os.path.join(here, "..", "..", "..", "..", "shared", "anchors")
whole = [(os.path.join(here, "..", "x-1thread-whole"), "whole")] if root == here else []
SETS = {
    "X": ("filo2-x-n501-short.csv", whole + [(root, "nrr")]),
    "Belgium": ("filo2-belgium-short.csv", [(root, "nrr")]),
}


def runs(root, folder):
    path = os.path.join(root, folder, "runs.jsonl")
    out = {}
    if os.path.exists(path):
        for line in open(path):
            r = json.loads(line)
            if r["seed"] == seed:
                out[r["instance"]] = (root, r)
    return out


gap = lambda cost, bks: 100.0 * (cost - bks) / bks
for name, (anchor, sources) in SETS.items():
    published = {r["instance"]: r for r in csv.DictReader(open(os.path.join(anchors, anchor)))}
    found = {}
    for root, folder in sources:
        found.update(runs(root, folder))
    rows = []
    for inst in published:
        if inst not in found:
            continue
        root, r = found[inst]
        path = os.path.join(root, "filo2", f"{inst}-seed{seed}.log")
        try:
            log = Filo2Log(path)
        except (OSError, ValueError):  # not run, or still running
            continue
        bks, budget = r["bks"], r["budget_s"]
        first = log.points[0][1]
        rows.append((inst, budget, r["gap_percent"], gap(log.at_wall(budget, first), bks),
                     gap(log.at_core(budget, first), bks), gap(log.final, bks), log.wall,
                     float(published[inst]["mean_gap_pct"])))
    if not rows:
        continue
    print(f"\n{name}, seed {seed}, one thread each\n")
    print("| instance | budget (s) | nrr | FILO2 same wall s | FILO2 same core s | "
          "FILO2 full run (wall s) | FILO2 published mean |")
    print("|---|--:|--:|--:|--:|--:|--:|")
    for i, b, g, fw, fc, ff, wall, pub in rows:
        print(f"| {i} | {b:.0f} | {g:.3f} | {fw:.3f} | {fc:.3f} | {ff:.3f} ({wall:.0f}) | {pub:.3f} |")
    m = [statistics.mean(r[k] for r in rows) for k in (2, 3, 4, 5, 7)]
    print(f"| mean of {len(rows)} | | {m[0]:.3f} | {m[1]:.3f} | {m[2]:.3f} | {m[3]:.3f} | {m[4]:.3f} |")
    ahead = sum(r[2] < r[3] for r in rows)
    print(f"\nnrr below FILO2 at the same wall second on {ahead} of {len(rows)}; "
          f"below its full run on {sum(r[2] < r[5] for r in rows)} of {len(rows)}")
