"""Engine iterations per second with a trivial Python scorer against the Rust random scorer.

    python python/examples/scorer_overhead.py INSTANCE.vrp [SECONDS] [SEED]

Both runs use the preset nrr-heuristic (whose scorer is the Rust random one) for the same wall
time; the Python scorer draws its own uniform scores with NumPy. Prints one line per run and
the Python scorer's share of the run.
"""
from __future__ import annotations

import sys

import numpy as np

import nrr


class Uniform:
    """Random scores, drawn in Python."""

    name = "python-uniform"

    def __init__(self, seed: int):
        self.rng = np.random.default_rng(seed)

    def score(self, state, subgraphs):
        return self.rng.random(len(subgraphs))


def main() -> None:
    path = sys.argv[1]
    seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 30.0
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    inst = nrr.read_vrp(path)
    for label, scorer in (("rust random", None), ("python uniform", Uniform(seed))):
        r = nrr.solve(inst, time=seconds, seed=seed, scorer=scorer)
        s = r.stats
        loop = s["run_seconds"] - s["init_seconds"]
        print(f"{inst.name} {label:15s} threads {s['threads']} cost {r.cost:.0f} "
              f"iterations {s['iterations']} loop {loop:.1f} s "
              f"-> {s['iterations'] / loop:.2f} it/s, scoring {s['score_seconds']:.3f} s "
              f"({100 * s['score_seconds'] / loop:.2f} % of the loop)")


if __name__ == "__main__":
    main()
