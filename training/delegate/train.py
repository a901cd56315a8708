"""Trains the delegate regressor on `nrr sg-log` records (CPU, seconds to minutes).

    python -m delegate.train --data data/delegate-r1 --run delegate-r1

The model: standardised features, an MLP (ReLU, two hidden layers), squared loss on
`ln(1 + 1000 · gain / (customers · solution cost per customer))`. Validation on whole held-out instances; the run goes to
`delegate/runs/<run>/` (ignored): `model.pkl` and `metrics.json`.
"""

import argparse
import json
import pickle
import time
from pathlib import Path

import numpy as np
from sklearn.neural_network import MLPRegressor
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from . import data
from .metrics import ranking

RUNS = Path(__file__).resolve().parent / "runs"


def baselines(val):
    """The hand-made scores on the validation records, for the same metrics."""
    col = {name: val.x[:, i] for i, name in enumerate(data.FEATURES)}
    rng = np.random.default_rng(0)
    target = val.target()
    return {
        "recency (since_tried)": ranking(col["since_tried"], target, val.group),
        "random": ranking(rng.random(len(target)), target, val.group),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", nargs="+", required=True, help="folders of nrr sg-log .npz files")
    ap.add_argument("--run", required=True, help="run name (delegate/runs/<run>/)")
    ap.add_argument("--hidden", type=int, nargs="+", default=[64, 64])
    ap.add_argument("--alpha", type=float, default=1e-3, help="L2 penalty")
    ap.add_argument("--val-share", type=float, default=0.2)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)

    records = data.load(args.data)
    train, val = data.split_by_instance(records, args.val_share, args.seed)
    started = time.time()
    model = make_pipeline(
        StandardScaler(),
        MLPRegressor(hidden_layer_sizes=tuple(args.hidden), alpha=args.alpha,
                     early_stopping=True, validation_fraction=0.1, max_iter=500,
                     random_state=args.seed),
    )
    model.fit(train.x, train.target())
    seconds = time.time() - started
    pred = model.predict(val.x)
    target = val.target()
    metrics = {
        "data": args.data,
        "train_records": int(len(train.gain)),
        "val_records": int(len(val.gain)),
        "train_instances": sorted({train.names[i] for i in np.unique(train.instance)}),
        "val_instances": sorted({val.names[i] for i in np.unique(val.instance)}),
        "mae": float(np.mean(np.abs(pred - target))),
        "val": ranking(pred, target, val.group),
        "train": ranking(model.predict(train.x), train.target(), train.group),
        "baselines": baselines(val),
        "seconds": seconds,
        "config": vars(args),
    }
    out = RUNS / args.run
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "model.pkl", "wb") as f:
        pickle.dump(model, f)
    (out / "metrics.json").write_text(json.dumps(metrics, indent=2) + "\n")
    print(json.dumps({k: metrics[k] for k in ("train_records", "val_records", "mae", "val", "baselines", "seconds")}, indent=2))


if __name__ == "__main__":
    main()
