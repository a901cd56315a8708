"""Rank quality of an exported NSF model on `nrr sg-data` files, overall and by the scorer that
drove each labelled run (`--drive`), with onnxruntime: the question whether a model ranks the
SGs of the states it leads to as well as those of the states it was trained on.

    python -m nsf.evaluate --model ../models/nsf-sisr --data data/nsf-sisr-v2
"""
from __future__ import annotations

import argparse
import json

import numpy as np
import onnxruntime as ort

from .data import SG_FEATURES, load_folder, pad_members
from .train import group_metrics


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--model", required=True, help="path prefix of <prefix>.json and its graphs")
    ap.add_argument("--data", required=True)
    args = ap.parse_args(argv)
    meta = json.load(open(args.model + ".json"))
    folder = args.model.rsplit("/", 1)[0] if "/" in args.model else "."
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    enc = ort.InferenceSession(f"{folder}/{meta['files']['encoder']}", opts)
    head = ort.InferenceSession(f"{folder}/{meta['files']['head']}", opts)
    pot_col = SG_FEATURES.index("potential")
    groups, by_drive = [], {}
    for inst in load_folder(args.data):
        (emb,) = enc.run(None, {"node_feat": inst.node_feat, "knn": inst.knn})
        for idx in inst.groups():
            m, mask = pad_members(inst.members, idx)
            (pred,) = head.run(None, {"node_emb": emb, "members": m, "mask": mask,
                                      "sg_feat": inst.sg_feat[idx]})
            g = {"pred": pred, "y": inst.target[idx], "potential": inst.sg_feat[idx, pot_col],
                 "drive": inst.inner_score[idx]}
            groups.append(g)
            by_drive.setdefault(inst.drive, []).append(g)
    out = {"all": group_metrics(groups)}
    out.update({d: group_metrics(gs) for d, gs in sorted(by_drive.items())})
    print(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main()
