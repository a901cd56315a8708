"""Loading `nrr sg-data` files: one `.npz` per instance (format in training/README.md)."""
from __future__ import annotations

import glob
import os
from dataclasses import dataclass

import numpy as np

NODE_FEATURES = ["x", "y", "dx", "dy", "rho", "phi", "demand", "is_depot", "knn_dist"]
SG_FEATURES = [
    "progress", "size_share", "size", "tours", "cost_ratio", "centre_dx", "centre_dy", "fill",
    "slack", "rho", "rho_z", "fresh_share", "mix", "staleness", "age", "potential",
]


# `meta[3]` of `nrr sg-data` (the run's scorer kind; `--drive` before 2026-12-20): the scorer
# that chose the SGs of the labelled run (`by-count`: nrr-heuristic's own since 2026-12-24,
# the learned delegate on calls with 300 to 10,000 candidate SGs, random on the others).
DRIVES = ["random", "potential", "nsf", "by-count"]
# `meta[4]` of `nrr sg-data` (the run's recreate kind; `--recreate` before 2026-12-20): the
# recreate step whose gains are the labels.
RECREATES = ["sisr", "pomo"]


@dataclass
class InstanceData:
    """The labelled SGs of one instance."""

    name: str
    node_feat: np.ndarray  # [nodes, 9] f32
    knn: np.ndarray  # [nodes, K] i64
    sg_feat: np.ndarray  # [S, 16] f32
    members: list  # S arrays of node ids
    group: np.ndarray  # [S] labelled-iteration index
    target: np.ndarray  # [S] gain / cost per customer
    gain: np.ndarray  # [S] raw gain
    inner_score: np.ndarray  # [S] the score the run's scorer (`--drive`) gave
    drive: str  # that scorer: random, potential or nsf (data without the code: potential)
    recreate: str  # the labelling recreate step: sisr or pomo (data without the code: sisr)

    def groups(self) -> list[np.ndarray]:
        """SG indices of each labelled iteration."""
        return [np.flatnonzero(self.group == g) for g in np.unique(self.group)]


def load_npz(path: str) -> InstanceData:
    z = dict(np.load(path))  # read every array once (indexing the NpzFile re-reads it)
    offsets, flat = z["offsets"], z["members"]
    members = [flat[offsets[i]:offsets[i + 1]] for i in range(len(offsets) - 1)]
    return InstanceData(
        name=os.path.splitext(os.path.basename(path))[0],
        node_feat=z["node_feat"].astype(np.float32),
        knn=z["knn"].astype(np.int64),
        sg_feat=z["sg_feat"].astype(np.float32),
        members=members,
        group=z["group"],
        target=(z["gain"] / z["cost_per_customer"]).astype(np.float32),
        gain=z["gain"],
        inner_score=z["inner_score"],
        drive=DRIVES[int(z["meta"][3])] if len(z["meta"]) > 3 else "potential",
        recreate=RECREATES[int(z["meta"][4])] if len(z["meta"]) > 4 else "sisr",
    )


def load_folder(folder: str) -> list[InstanceData]:
    files = sorted(glob.glob(os.path.join(folder, "*.npz")))
    if not files:
        raise SystemExit(f"no .npz files in {folder} (make them with `nrr sg-data`)")
    data = [load_npz(f) for f in files]
    kinds = sorted({d.recreate for d in data})
    if len(kinds) > 1:
        raise SystemExit(f"{folder} mixes labels of several recreate steps ({', '.join(kinds)}): "
                         "one scorer per recreate method")
    return data


def split_by_instance(data: list[InstanceData], val_frac: float, seed: int):
    """Train/validation split by instance (never by SG)."""
    rng = np.random.default_rng(seed)
    order = rng.permutation(len(data))
    n_val = max(1, int(round(val_frac * len(data))))
    val = [data[i] for i in sorted(order[:n_val])]
    train = [data[i] for i in sorted(order[n_val:])]
    return train, val


def pad_members(members: list, idx: np.ndarray):
    """`[len(idx), width]` node ids (0 = padding) and mask."""
    width = max(1, max(len(members[i]) for i in idx))
    m = np.zeros((len(idx), width), dtype=np.int64)
    mask = np.zeros((len(idx), width), dtype=np.float32)
    for r, i in enumerate(idx):
        m[r, : len(members[i])] = members[i]
        mask[r, : len(members[i])] = 1.0
    return m, mask
