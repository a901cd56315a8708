#!/usr/bin/env python3
"""Seeds 1-3 on the 11 instances of issue 31's table, one thread each beside FILO2: our gap per
seed and its mean against FILO2's at the same wall second (read from its log, ../filo2_log.py).
Belgium from ../belgium-1thread-scan (all three seeds); X seed 1 from ../x-1thread-whole (its
whole/ runs), seeds 2-3 from ../x-1thread-seeds. Since session 26 the preset removes routes from
the start where they are long, which changes Ghent2, Brussels2 and Flanders2: their runs come
from ../belgium-1thread-fewer (seeds 1-3, each beside its FILO2 run). Gaps in % of the BKS.
Usage: seeds.py [--before] (--before: the preset of session 25, without those runs)"""
import json, os, statistics, sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, ".."))
from filo2_log import Filo2Log  # noqa: E402

res = os.path.join(here, "..")
X = ["X-n513-k21", "X-n573-k30", "X-n716-k35", "X-n749-k98", "X-n895-k37", "X-n1001-k43"]
BELGIUM = ["Leuven2", "Antwerp1", "Ghent2", "Brussels2", "Flanders2"]
# (folder, runs, seeds, FILO2 logs' folder, instances or None for all)
SOURCES = [("x-1thread-whole", "whole", {1}, "x-1thread-whole", None),
           ("x-1thread-seeds", "nrr", {2, 3}, "x-1thread-seeds", None),
           ("belgium-1thread-scan", "nrr", {1, 2, 3}, "belgium-1thread-scan", None)]
FEWER = {"Ghent2", "Brussels2", "Flanders2"}
if "--before" not in sys.argv:
    SOURCES += [("belgium-1thread-fewer", "nrr", {1, 2, 3}, "belgium-1thread-fewer", FEWER)]
gap = lambda cost, bks: 100.0 * (cost - bks) / bks

found = {}  # (instance, seed) -> (ours, FILO2 at the same wall second)
for folder, sub, seeds, filo_folder, only in SOURCES:
    path = os.path.join(res, folder, sub, "runs.jsonl")
    if not os.path.exists(path):
        continue
    for line in open(path):
        r = json.loads(line)
        if r["seed"] not in seeds or (only is not None and r["instance"] not in only):
            continue
        log_path = os.path.join(res, filo_folder, "filo2", f"{r['instance']}-seed{r['seed']}.log")
        try:
            log = Filo2Log(log_path)
        except (OSError, ValueError):  # not run, or still running
            continue
        filo = gap(log.at_wall(r["budget_s"], log.points[0][1]), r["bks"])
        found[(r["instance"], r["seed"])] = (r["gap_percent"], filo)

print("| instance | nrr seeds 1 / 2 / 3 | nrr mean | FILO2 same second, seeds 1 / 2 / 3 | FILO2 mean |")
print("|---|--:|--:|--:|--:|")
means = {}  # instance -> (our mean, FILO2's mean, seeds)
fmt = lambda v: " / ".join(f"{x:.3f}" for x in v)
for inst in X + BELGIUM:
    runs = [found[(inst, s)] for s in (1, 2, 3) if (inst, s) in found]
    if not runs:
        continue
    ours, filo = [r[0] for r in runs], [r[1] for r in runs]
    means[inst] = (statistics.mean(ours), statistics.mean(filo), len(runs))
    print(f"| {inst} | {fmt(ours)} | {means[inst][0]:.3f} | {fmt(filo)} | {means[inst][1]:.3f} |")
for name, group in (("X", X), ("Belgium", BELGIUM)):
    rows = [means[inst] for inst in group if inst in means]
    if rows:
        print(f"| mean of the {len(rows)} {name} | | {statistics.mean(r[0] for r in rows):.3f} | "
              f"| {statistics.mean(r[1] for r in rows):.3f} |")
ahead = sum(o < f for o, f, _ in means.values())
print(f"\nnrr's mean below FILO2's on {ahead} of {len(means)} "
      f"(seeds per instance: {sorted({n for _, _, n in means.values()})})")
