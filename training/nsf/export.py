"""Export a trained NSF run to ONNX: models/nsf-<name>-{encoder,head}.onnx, nsf-<name>.json and
nsf-<name>-parity.json (fixed inputs and the PyTorch scores, for the Rust parity test).

    python -m training.nsf.export --run nsf-sisr --name sisr
"""
from __future__ import annotations

import argparse
import json
import os

import numpy as np
import torch

from .data import NODE_FEATURES, SG_FEATURES
from .model import Nsf
from .train import RUNS

MODELS = os.path.join(os.path.dirname(__file__), "..", "..", "models")


def tensor_spec(name, dtype, shape):
    return {"name": name, "dtype": dtype, "shape": shape}


def parity_case(model, k: int, seed: int = 7):
    """A fixed random instance-like input: 60 nodes, 5 SGs of uneven size."""
    rng = np.random.default_rng(seed)
    nodes = 60
    nf = rng.random((nodes, len(NODE_FEATURES)), dtype=np.float32)
    knn = rng.integers(1, nodes, size=(nodes, k)).astype(np.int64)
    sizes = [12, 7, 20, 3, 15]
    width = max(sizes)
    members = np.zeros((len(sizes), width), dtype=np.int64)
    mask = np.zeros((len(sizes), width), dtype=np.float32)
    for i, s in enumerate(sizes):
        members[i, :s] = rng.choice(np.arange(1, nodes), size=s, replace=False)
        mask[i, :s] = 1.0
    feat = (model.head.meta_mean.numpy() + model.head.meta_std.numpy()
            * rng.standard_normal((len(sizes), len(SG_FEATURES))).astype(np.float32))
    with torch.no_grad():
        emb = model.encoder(torch.from_numpy(nf), torch.from_numpy(knn))
        score = model.head(emb, torch.from_numpy(members), torch.from_numpy(mask),
                           torch.from_numpy(feat.astype(np.float32)))
    return {"nodes": nodes, "k": k, "node_feat": nf.ravel().tolist(), "knn": knn.ravel().tolist(),
            "sgs": len(sizes), "width": width, "members": members.ravel().tolist(),
            "mask": mask.ravel().tolist(), "sg_feat": feat.astype(np.float32).ravel().tolist(),
            "score": score.numpy().tolist()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--run", required=True)
    ap.add_argument("--name", required=True)
    ap.add_argument("--out", default=MODELS)
    ap.add_argument("--training-command", default="")
    args = ap.parse_args(argv)
    run = os.path.join(RUNS, args.run)
    ckpt = torch.load(os.path.join(run, "best.pt"), map_location="cpu")
    config = ckpt["config"]
    sd = ckpt["state_dict"]
    model = Nsf(config, sd["head.meta_mean"].numpy(), sd["head.meta_std"].numpy())
    model.load_state_dict(sd)
    model.eval()
    with open(os.path.join(run, "metrics.json")) as f:
        metrics = json.load(f)
    k = config["k"]
    stem = f"nsf-{args.name}"
    enc_file, head_file = f"{stem}-encoder.onnx", f"{stem}-head.onnx"
    os.makedirs(args.out, exist_ok=True)
    nf = torch.rand(50, len(NODE_FEATURES))
    knn = torch.randint(1, 50, (50, k))
    torch.onnx.export(model.encoder, (nf, knn), os.path.join(args.out, enc_file),
                      input_names=["node_feat", "knn"], output_names=["node_emb"],
                      dynamic_axes={"node_feat": {0: "nodes"}, "knn": {0: "nodes"},
                                    "node_emb": {0: "nodes"}},
                      opset_version=17, dynamo=False)
    emb = model.encoder(nf, knn).detach()
    members = torch.randint(0, 50, (4, 9))
    mask = torch.ones(4, 9)
    feat = torch.rand(4, len(SG_FEATURES))
    torch.onnx.export(model.head, (emb, members, mask, feat), os.path.join(args.out, head_file),
                      input_names=["node_emb", "members", "mask", "sg_feat"],
                      output_names=["score"],
                      dynamic_axes={"node_emb": {0: "nodes"}, "members": {0: "sgs", 1: "width"},
                                    "mask": {0: "sgs", 1: "width"}, "sg_feat": {0: "sgs"},
                                    "score": {0: "sgs"}},
                      opset_version=17, dynamo=False)
    d = config["dim"]
    meta = {
        "name": args.name,
        "kind": "nsf",
        "recreate": metrics.get("recreate", "sisr"),  # the labels' recreate step
        "files": {"encoder": enc_file, "head": head_file},
        "architecture": {"dim": d, "layers": config["layers"], "hidden": config["hidden"],
                         "k": k, "pooling": config["pooling"], "use_nodes": config["use_nodes"],
                         "aggregation": "mean over kNN, residual, LayerNorm"},
        "features": {"node": NODE_FEATURES, "sg": SG_FEATURES},
        "normalisation": {
            "target": "gain / (current solution cost / number of customers)",
            "sg_mean": sd["head.meta_mean"].tolist(), "sg_std": sd["head.meta_std"].tolist(),
            "note": "sg_feat are fed raw; the head graph standardises them"},
        "training": {"args": metrics["args"], "sgs": metrics["sgs"],
                     "train_instances": len(metrics["train_instances"]),
                     "val_instances": metrics["val_instances"], "seconds": metrics["seconds"],
                     "device": metrics["device"], "command": args.training_command},
        "validation": metrics["best"],
        "tensors": {
            "encoder": {"inputs": [tensor_spec("node_feat", "float32", ["nodes", len(NODE_FEATURES)]),
                                   tensor_spec("knn", "int64", ["nodes", k])],
                        "outputs": [tensor_spec("node_emb", "float32", ["nodes", d])]},
            "head": {"inputs": [tensor_spec("node_emb", "float32", ["nodes", d]),
                                tensor_spec("members", "int64", ["sgs", "width"]),
                                tensor_spec("mask", "float32", ["sgs", "width"]),
                                tensor_spec("sg_feat", "float32", ["sgs", len(SG_FEATURES)])],
                     "outputs": [tensor_spec("score", "float32", ["sgs"])]},
        },
    }
    meta["validation"]["spearman"] = metrics["best"]["spearman"]
    with open(os.path.join(args.out, f"{stem}.json"), "w") as f:
        json.dump(meta, f, indent=1)
    with open(os.path.join(args.out, f"{stem}-parity.json"), "w") as f:
        json.dump(parity_case(model, k), f)
    print(f"wrote {args.out}/{stem}.json, {enc_file}, {head_file}, {stem}-parity.json")


if __name__ == "__main__":
    main()
