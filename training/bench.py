"""Time training steps (and greedy inference) for one configuration, one torch thread.

    nice -n 10 env OMP_NUM_THREADS=1 training/.venv/bin/python training/bench.py --n 50 --batch 64 --layers 3 --dim 128
Run one configuration per process so the peak RSS is that configuration's.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
import numpy as np
import torch

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from nrr_train import data as D  # noqa: E402
from nrr_train.model import PomoCVRP, evaluate  # noqa: E402
from train import DEFAULTS, peak_rss_mb, train_step  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=50)
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--layers", type=int, default=3)
    ap.add_argument("--dim", type=int, default=128)
    ap.add_argument("--steps", type=int, default=3)
    ap.add_argument("--infer", type=int, default=0, help="also time greedy inference on this many instances")
    a = ap.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    cfg = {**DEFAULTS, "n": a.n, "batch": a.batch}
    model = PomoCVRP(dim=a.dim, layers=a.layers)
    opt = torch.optim.Adam(model.parameters(), lr=1e-4)
    rng = np.random.default_rng(0)
    train_step(model, opt, rng, cfg)  # warm-up
    times = []
    for _ in range(a.steps):
        t0 = time.time()
        train_step(model, opt, rng, cfg)
        times.append(time.time() - t0)
    res = {"n": a.n, "batch": a.batch, "layers": a.layers, "dim": a.dim, "sec_step": float(np.median(times)),
           "peak_rss_mb": round(peak_rss_mb())}
    if a.infer:
        t = D.to_torch(D.generate_mixed(rng, a.infer, a.n))
        t0 = time.time()
        evaluate(model, *t, aug=False)
        res["greedy_infer_sec"] = time.time() - t0
    print(json.dumps(res), flush=True)


if __name__ == "__main__":
    main()
