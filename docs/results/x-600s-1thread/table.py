#!/usr/bin/env python3
"""The table of docs/results/x-600s-1thread: one thread at 600 s (this folder, one `nrr bench`
folder per instance) beside two threads at 600 s (../x-600s-deepen). Gaps in % of the BKS."""
import json, os, statistics

here = os.path.dirname(os.path.abspath(__file__))
records = map(json.loads, open(os.path.join(here, "..", "x-600s-deepen", "runs.jsonl")))
two = {r["instance"]: r for r in records}
print("| instance | 1 thread, 600 s | iterations | 2 threads, 600 s (x-600s-deepen) |")
print("|---|--:|--:|--:|")
one_gaps, two_gaps = [], []
for inst in sorted(two, key=lambda i: int(i.split("-")[1][1:])):
    path = os.path.join(here, inst, "runs.jsonl")
    if not os.path.exists(path):
        continue
    r = json.loads(open(path).readline())
    one_gaps.append(r["gap_percent"])
    two_gaps.append(two[inst]["gap_percent"])
    print(f"| {inst} | {r['gap_percent']:.3f} | {r['iterations']} | {two[inst]['gap_percent']:.3f} |")
if one_gaps:
    print(f"| mean of {len(one_gaps)} | {statistics.mean(one_gaps):.3f} | | {statistics.mean(two_gaps):.3f} |")
