"""Train the neural scoring function on `nrr sg-data` files.

    python -m training.nsf.train --data training/data/nsf-sisr --run nsf-sisr

One step = one training instance, its node encoder run once, the head on up to
`--groups-per-step` of its labelled iterations. Writes runs/<run>/best.pt (weights only, for
export), metrics.json (validation metrics of the best epoch) and a log.
"""
from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np
import torch

from .data import NODE_FEATURES, SG_FEATURES, load_folder, pad_members, split_by_instance
from .model import Nsf

RUNS = os.path.join(os.path.dirname(__file__), "runs")


def pick_device(name: str) -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(name)


def spearman(a: np.ndarray, b: np.ndarray) -> float:
    if len(a) < 3:
        return float("nan")
    ra = np.argsort(np.argsort(a)).astype(float)
    rb = np.argsort(np.argsort(b)).astype(float)
    if ra.std() == 0 or rb.std() == 0:
        return float("nan")
    return float(np.corrcoef(ra, rb)[0, 1])


def capture(scores: np.ndarray, y: np.ndarray, k: int) -> float:
    """Share of the best-k SGs' achieved improvement that the top-k by `scores` achieves."""
    oracle = np.sort(y)[::-1][:k].sum()
    if oracle <= 0:
        return float("nan")
    return float(y[np.argsort(-scores, kind="stable")[:k]].sum() / oracle)


def group_metrics(groups, k: int = 16) -> dict:
    """groups: list of dicts with pred, y, potential (noiseless) and drive (the scores of the
    scorer that chose the SGs of the labelled run)."""
    out = {"spearman": [], "spearman_potential": [], "capture": [], "capture_potential": [],
           "capture_drive": [], "capture_random": []}
    for g in groups:
        y = g["y"]
        out["spearman"].append(spearman(g["pred"], y))
        out["spearman_potential"].append(spearman(g["potential"], y))
        if len(y) > k:
            out["capture"].append(capture(g["pred"], y, k))
            out["capture_potential"].append(capture(g["potential"], y, k))
            out["capture_drive"].append(capture(g["drive"], y, k))
            oracle = np.sort(y)[::-1][:k].sum()
            if oracle > 0:
                out["capture_random"].append(float(k * y.mean() / oracle))
    # None (JSON null, which the Rust loader reads) where a metric has no defined value.
    res = {key: float(np.nanmean(v)) if np.isfinite(v).any() else None for key, v in out.items()}
    res["groups"] = len(groups)
    res["groups_with_more_than_k"] = len(out["capture"])
    return res


def tensors(inst, device):
    return (torch.from_numpy(inst.node_feat).to(device), torch.from_numpy(inst.knn).to(device))


def predict(model, inst, device):
    model.eval()
    with torch.no_grad():
        nf, knn = tensors(inst, device)
        emb = model.encoder(nf, knn)
        preds = np.zeros(len(inst.target), dtype=np.float32)
        for idx in inst.groups():
            m, mask = pad_members(inst.members, idx)
            p = model.head(emb, torch.from_numpy(m).to(device), torch.from_numpy(mask).to(device),
                           torch.from_numpy(inst.sg_feat[idx]).to(device))
            preds[idx] = p.cpu().numpy()
    return preds


def evaluate(model, data, device) -> dict:
    groups, err, by_drive = [], [], {}
    pot_col = SG_FEATURES.index("potential")
    for inst in data:
        pred = predict(model, inst, device)
        err.append(pred - inst.target)
        for idx in inst.groups():
            g = {"pred": pred[idx], "y": inst.target[idx], "potential": inst.sg_feat[idx, pot_col],
                 "drive": inst.inner_score[idx]}
            groups.append(g)
            by_drive.setdefault(inst.drive, []).append(g)
    e = np.concatenate(err)
    res = group_metrics(groups)
    # The same metrics on the states each driving scorer led to (e.g. random vs NSF runs).
    res["by_drive"] = {d: group_metrics(gs) for d, gs in sorted(by_drive.items())}
    res["mae"] = float(np.abs(e).mean())
    res["mse"] = float((e ** 2).mean())
    return res


def listwise_loss(pred, y, tau: float):
    target = torch.softmax(y / tau, dim=0)
    return -(target * torch.log_softmax(pred, dim=0)).sum()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--data", required=True)
    ap.add_argument("--run", required=True)
    ap.add_argument("--epochs", type=int, default=40)
    ap.add_argument("--lr", type=float, default=5e-4)
    ap.add_argument("--dim", type=int, default=64)
    ap.add_argument("--layers", type=int, default=4)
    ap.add_argument("--hidden", type=int, default=128)
    ap.add_argument("--pooling", choices=["meanmax", "summax"], default="meanmax")
    ap.add_argument("--no-nodes", action="store_true", help="meta features only (ablation)")
    ap.add_argument("--loss", choices=["huber", "listwise"], default="huber")
    ap.add_argument("--tau", type=float, default=2.0, help="listwise target temperature")
    ap.add_argument("--groups-per-step", type=int, default=6)
    ap.add_argument("--val-frac", type=float, default=0.2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--device", default="auto", help="auto (CUDA when present), cpu, cuda")
    args = ap.parse_args(argv)

    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    device = pick_device(args.device)
    data = load_folder(args.data)
    train, val = split_by_instance(data, args.val_frac, args.seed)
    feats = np.concatenate([d.sg_feat for d in train])
    mean, std = feats.mean(0), feats.std(0) + 1e-6
    config = {"node_features": len(NODE_FEATURES), "sg_features": len(SG_FEATURES),
              "dim": args.dim, "layers": args.layers, "hidden": args.hidden,
              "pooling": args.pooling, "use_nodes": not args.no_nodes, "k": int(data[0].knn.shape[1])}
    model = Nsf(config, mean, std).to(device)
    opt = torch.optim.Adam(model.parameters(), lr=args.lr)
    sched = torch.optim.lr_scheduler.StepLR(opt, step_size=max(1, args.epochs // 2), gamma=0.5)
    out = os.path.join(RUNS, args.run)
    os.makedirs(out, exist_ok=True)
    log = open(os.path.join(out, "log.txt"), "a")
    n_sgs = sum(len(d.target) for d in data)
    print(f"{len(train)} train / {len(val)} val instances, {n_sgs} SGs, device {device}", file=log,
          flush=True)
    best, best_metrics = -np.inf, None
    started = time.time()
    for epoch in range(args.epochs):
        model.train()
        losses = []
        for i in rng.permutation(len(train)):
            inst = train[i]
            groups = inst.groups()
            chosen = rng.choice(len(groups), size=min(args.groups_per_step, len(groups)), replace=False)
            nf, knn = tensors(inst, device)
            emb = model.encoder(nf, knn) if config["use_nodes"] else None
            loss = 0.0
            for g in chosen:
                idx = groups[g]
                m, mask = pad_members(inst.members, idx)
                pred = model.head(emb, torch.from_numpy(m).to(device),
                                  torch.from_numpy(mask).to(device),
                                  torch.from_numpy(inst.sg_feat[idx]).to(device))
                y = torch.from_numpy(inst.target[idx]).to(device)
                if args.loss == "huber":
                    loss = loss + torch.nn.functional.huber_loss(pred, y, delta=1.0)
                else:
                    loss = loss + listwise_loss(pred, y, args.tau)
            loss = loss / len(chosen)
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 0.5)
            opt.step()
            losses.append(float(loss))
        sched.step()
        metrics = evaluate(model, val, device)
        def fmt(v):
            return "n/a" if v is None else f"{v:.3f}"
        m = {k: fmt(v) for k, v in metrics.items() if not isinstance(v, dict)}
        line = (f"epoch {epoch + 1} loss {np.mean(losses):.4f} val mae {m['mae']} "
                f"spearman {m['spearman']} (potential {m['spearman_potential']}) "
                f"capture16 {m['capture']} (potential {m['capture_potential']}, "
                f"drive {m['capture_drive']}, random {m['capture_random']}) "
                f"{time.time() - started:.0f} s; by drive: "
                + ", ".join(f"{d} {fmt(dm['spearman'])}/{fmt(dm['capture'])}/{fmt(dm['capture_drive'])}"
                            for d, dm in metrics["by_drive"].items()))
        print(line, flush=True)
        print(line, file=log, flush=True)
        key = -np.inf if metrics["spearman"] is None else metrics["spearman"]
        if key > best:
            best, best_metrics = key, dict(metrics, epoch=epoch + 1)
            torch.save({"config": config, "state_dict": model.state_dict()},
                       os.path.join(out, "best.pt"))
    summary = {"args": vars(args), "config": config, "best": best_metrics,
               "recreate": data[0].recreate,
               "train_instances": [d.name for d in train], "val_instances": [d.name for d in val],
               "sgs": n_sgs, "seconds": time.time() - started, "device": str(device)}
    with open(os.path.join(out, "metrics.json"), "w") as f:
        json.dump(summary, f, indent=1)
    print(json.dumps(best_metrics))


if __name__ == "__main__":
    main()
