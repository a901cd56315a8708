#!/usr/bin/env python3
"""Best cost over wall time: nrr's trajectory CSVs (`seconds,best_cost`) beside FILO2's log.

FILO2's log times its phases ("Done in N seconds/milliseconds.") before the core optimisation,
whose progress lines give iterations and iterations per second; a line's wall second is the
phases' sum plus iterations / rate. Its first point is the Clarke & Wright solution, the second
the route minimisation's.
Usage: plot.py OUT.png FILO2_LOG LABEL=NRR.csv [LABEL=NRR.csv ...]  (needs matplotlib)"""
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def filo2_points(log):
    """(wall second, best cost so far) from FILO2's log."""
    phases, points, offset = [], [], None
    for line in open(log, errors="replace"):
        m = re.match(r"Done in (\d+) (seconds|milliseconds)", line)
        if m and offset is None:
            phases.append(int(m[1]) / (1000 if m[2] == "milliseconds" else 1))
        m = re.match(r"(Initial|Final) solution: obj = ([\d.e+]+)", line)
        if m:
            points.append((sum(phases), float(m[2])))
        if line.startswith("Running COREOPT"):
            offset = sum(phases)
        f = line.split()
        if offset is not None and len(f) == 11:
            try:
                it, obj, rate = int(f[1]), float(f[2]), float(f[4])
            except ValueError:
                continue
            if rate > 0:
                points.append((offset + it / rate, obj))
    best, out = float("inf"), []
    for t, c in points:
        best = min(best, c)
        out.append((t, best))
    return out


def main():
    png, log, runs = sys.argv[1], sys.argv[2], sys.argv[3:]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    t, c = zip(*filo2_points(log))
    ax.step(t, c, where="post", label="FILO2 (1 thread)")
    for run in runs:
        label, path = run.split("=", 1)
        rows = [line.split(",") for line in open(path).read().split()[1:]]
        ax.step([float(r[0]) for r in rows], [float(r[1]) for r in rows], where="post", label=label)
    ax.set_xlabel("wall seconds")
    ax.set_ylabel("best cost")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main()
