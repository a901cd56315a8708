#!/usr/bin/env python3
"""Anytime view of the one-thread runs of this folder: time to the first solution and to the
first improvement, and the best cost at 10 % of FILO2's wall time here (its log beside) and of
its published mean short-run time. Usage: anytime.py [RESULTS_DIR]"""
import csv, json, os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from filo2_log import Filo2Log  # noqa: E402

root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
anchors = {r["instance"]: r for r in csv.DictReader(open(os.path.join(
    root, "../../../../shared/anchors/filo2-italy-short.csv")))}


def best_at(trajectory, seconds):
    costs = [p["best_cost"] for p in trajectory if p["seconds"] <= seconds]
    return f"{costs[-1]:,.0f}" if costs else "none yet"


print("| instance | seed | first solution (s, cost) | first improvement (s) | FILO2 wall here (s) "
      "| nrr at 10 % of it | nrr at 10 % of FILO2's published time |")
print("|---|--:|--:|--:|--:|--:|--:|")
for line in open(os.path.join(root, "1thread", "runs.jsonl")):
    r = json.loads(line)
    t = r["trajectory"]
    first = t[0]
    better = next((p["seconds"] for p in t if p["best_cost"] < first["best_cost"]), None)
    log = os.path.join(root, "filo2", f"{r['instance']}-seed{r['seed']}.log")
    wall = Filo2Log(log).wall if os.path.exists(log) else None
    published = float(anchors[r["instance"]]["short_mean_time_s"]) if r["instance"] in anchors else None
    print(f"| {r['instance']} | {r['seed']} | {first['seconds']:.1f}, {first['best_cost']:,.0f} | "
          f"{better:.1f} | {wall:.0f} | {best_at(t, 0.1 * wall)} (at {0.1 * wall:.1f} s) | "
          f"{best_at(t, 0.1 * published)} (at {0.1 * published:.1f} s) |")
