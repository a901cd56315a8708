#!/usr/bin/env python3
"""The table of docs/results/x-1thread-whole: nrr-heuristic on one thread, annealed whole
(whole/, seeds 1 and 2) and as before (base/, seed 1), against FILO2's short run (seed 1)
started together with the seed-1 whole run on the other core. FILO2's cost at nrr's budget is
read from its log at the same wall second (its core seconds plus the time its log shows before
the core optimisation) and at the same core second (../shared/tools/peers/filo2_at.py's
convention); its full run's cost and wall time beside. Gaps in % of the BKS.
Usage: table.py [RESULTS_DIR]"""
import json, os, statistics, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from filo2_log import Filo2Log  # noqa: E402

root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))


def runs(folder):
    path = os.path.join(root, folder, "runs.jsonl")
    out = {}
    if os.path.exists(path):
        for line in open(path):
            r = json.loads(line)
            out[(r["instance"], r["seed"])] = r
    return out


def filo2(instance, budget):
    """(cost at wall second `budget`, at core second `budget`, full-run cost, wall seconds)."""
    path = os.path.join(root, "filo2", f"{instance}-seed1.log")
    if not os.path.exists(path):
        return None
    log = Filo2Log(path)
    first = log.points[0][1]
    return log.at_wall(budget, first), log.at_core(budget, first), log.final, log.wall


whole, base = runs("whole"), runs("base")
gap = lambda cost, bks: 100.0 * (cost - bks) / bks
print("| instance | budget (s) | base, seed 1 | whole, seed 1 | whole, seed 2 | FILO2 same wall s | "
      "FILO2 same core s | FILO2 full run (wall s) |")
print("|---|--:|--:|--:|--:|--:|--:|--:|")
cols = {k: [] for k in ("base", "w1", "w2", "fw", "fc", "ff")}
for inst in sorted({i for i, _ in whole}, key=lambda i: int(i.split("-")[1][1:])):
    w1, w2, b = whole.get((inst, 1)), whole.get((inst, 2)), base.get((inst, 1))
    if not (w1 and w2 and b):
        continue
    bks, budget = w1["bks"], w1["budget_s"]
    f = filo2(inst, budget)
    if f is None:
        continue
    row = {"base": b["gap_percent"], "w1": w1["gap_percent"], "w2": w2["gap_percent"],
           "fw": gap(f[0], bks), "fc": gap(f[1], bks), "ff": gap(f[2], bks)}
    for k, v in row.items():
        cols[k].append(v)
    print(f"| {inst} | {budget:.0f} | {row['base']:.3f} | {row['w1']:.3f} | {row['w2']:.3f} | "
          f"{row['fw']:.3f} | {row['fc']:.3f} | {row['ff']:.3f} ({f[3]:.0f}) |")
n = len(cols["base"])
if n:
    m = {k: statistics.mean(v) for k, v in cols.items()}
    print(f"| mean of {n} | | {m['base']:.3f} | {m['w1']:.3f} | {m['w2']:.3f} | {m['fw']:.3f} | "
          f"{m['fc']:.3f} | {m['ff']:.3f} |")
    ahead = sum(w < f for w, f in zip(cols["w1"], cols["fw"]))
    print(f"\nwhole seed 1 below FILO2 at the same wall second on {ahead} of {n}; "
          f"below base on {sum(w < b for w, b in zip(cols['w1'], cols['base']))} of {n}")
