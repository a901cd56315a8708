#!/usr/bin/env python3
"""The side-by-side table of docs/results/italy-filo2: nrr-heuristic (one thread, two threads)
against FILO2 run beside it on the other core. FILO2's cost at nrr's budget is read from its log
two ways: at the same second of its core optimisation (../shared/tools/peers/filo2_at.py's
convention, which leaves out its pre-processing, construction and route minimisation) and at the
same wall second (core second = wall second - FILO2's time before its core, from its total wall
time). Usage: table.py [RESULTS_DIR]"""
import csv, json, os, statistics, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from filo2_log import Filo2Log  # noqa: E402

root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
anchors = {r["instance"]: r for r in csv.DictReader(open(os.path.join(
    root, "../../../../shared/anchors/filo2-italy-short.csv")))}


def runs(folder):
    path = os.path.join(root, folder, "runs.jsonl")
    out = {}
    if os.path.exists(path):
        for line in open(path):
            r = json.loads(line)
            out[(r["instance"], r["seed"])] = r
    return out


def filo2(instance, seed, budget):
    """(cost at core second `budget`, at wall second `budget`, full-run cost, wall seconds)."""
    path = os.path.join(root, "filo2", f"{instance}-seed{seed}.log")
    if not os.path.exists(path):
        return None
    log = Filo2Log(path)
    return log.at_core(budget), log.at_wall(budget), log.final, log.wall


one, two = runs("1thread"), runs("2threads")
print("| instance | seed | budget (s) | nrr 1 thread | FILO2 at the same core second | "
      "FILO2 at the same wall second | FILO2 full run (wall s) | nrr 2 threads |")
print("|---|--:|--:|--:|--:|--:|--:|--:|")
for (instance, seed), r in sorted(one.items()):
    b = r["budget_s"]
    f = filo2(instance, seed, b)
    t = two.get((instance, seed))
    fmt = lambda x: f"{x:,.0f}" if x is not None else "–"
    print(f"| {instance} | {seed} | {b:.0f} | {fmt(r['cost'])} | {fmt(f[0])} | {fmt(f[1])} | "
          f"{fmt(f[2])} ({f[3]:.0f}) | {fmt(t['cost']) if t else '–'} |")
for instance in sorted({i for i, _ in one}):
    mean = lambda rs: statistics.mean(x["cost"] for x in rs) if rs else None
    a = [r for (i, _), r in one.items() if i == instance]
    b = [r for (i, _), r in two.items() if i == instance]
    fs = [filo2(i, s, r["budget_s"]) for (i, s), r in one.items() if i == instance]
    pub = float(anchors[instance]["short_mean_cost"])
    print(f"\n{instance}: nrr 1 thread mean {mean(a):,.0f} over {len(a)} seeds "
          f"(range {min(x['cost'] for x in a):,.0f}–{max(x['cost'] for x in a):,.0f}); "
          f"FILO2 here at the same wall second {statistics.mean(f[1] for f in fs):,.0f}, "
          f"full run {statistics.mean(f[2] for f in fs):,.0f} "
          f"in {statistics.mean(f[3] for f in fs):.0f} s wall; "
          + (f"nrr 2 threads mean {mean(b):,.0f} over {len(b)} seeds" if b else "no 2-thread run")
          + f"; FILO2 published short-run mean {pub:,.0f}")
