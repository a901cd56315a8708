"""Loading `nrr sg-log` records: one `.npz` per instance (format in training/README.md)."""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: Column names of `sg_feat`, as `nrr_heuristics::TRIAL_FEATURES` computes them.
FEATURES = [
    "progress", "size_rel", "tours_rel", "cost_ratio", "rho_z", "fill", "slack",
    "fresh_share", "staleness", "age", "never_tried", "since_tried", "tried_last",
    "since_gain", "gained_last",
]


@dataclass
class Records:
    """All records of a folder, rows aligned."""

    x: np.ndarray         # [R, 15] float32, the SG's features at the call that chose it
    gain: np.ndarray      # [R] float64, its cost before less after the recreation
    sg_cost: np.ndarray   # [R] float64, its cost before
    group: np.ndarray     # [R] int64, unique per (instance, engine call)
    instance: np.ndarray  # [R] int64, index into `names`
    names: list

    def target(self):
        """The regression target: `ln(1 + 1000 · max(gain, 0) / (customers · c̄))`, c̄ the
        solution's cost per customer (`sg_cost / customers / cost_ratio`): the gain per
        customer recreated, i.e. per unit of sub-solver work, in per mille of the mean cost
        of a customer, log-compressed (a few SGs gain 10-100× the median). Normalising by the
        SG's own cost instead would discount every SG far from the depot."""
        ratio = self.x[:, FEATURES.index("cost_ratio")].astype(np.float64)
        return np.log1p(1000.0 * np.maximum(self.gain, 0.0) * ratio / np.maximum(self.sg_cost, 1e-9))

    def subset(self, mask):
        return Records(self.x[mask], self.gain[mask], self.sg_cost[mask], self.group[mask],
                       self.instance[mask], self.names)


def load(folders):
    """The records of every `.npz` under `folders` (a path or a list of paths)."""
    if isinstance(folders, (str, Path)):
        folders = [folders]
    files = sorted(p for f in folders for p in Path(f).glob("*.npz"))
    if not files:
        raise FileNotFoundError(f"no .npz records under {folders}")
    xs, gains, costs, groups, insts, names = [], [], [], [], [], []
    offset = 0
    for i, path in enumerate(files):
        with np.load(path) as z:
            x = z["sg_feat"]
            if x.shape[1] != len(FEATURES):
                raise ValueError(f"{path}: sg_feat has {x.shape[1]} columns, expected {len(FEATURES)}")
            g = z["group"]
            xs.append(x.astype(np.float32))
            gains.append(z["gain"])
            costs.append(z["sg_cost"])
            groups.append(g + offset)
            insts.append(np.full(len(g), i, dtype=np.int64))
            offset += int(g.max()) + 1 if len(g) else 0
        names.append(f"{path.parent.name}/{path.stem}")
    return Records(np.concatenate(xs), np.concatenate(gains), np.concatenate(costs),
                   np.concatenate(groups), np.concatenate(insts), names)


def split_by_instance(records, share=0.2, seed=0):
    """(train, validation): whole instances (by stem, so one instance's runs of several folders
    stay on one side), `share` of them held out."""
    stems = sorted({n.split("/", 1)[1] for n in records.names})
    rng = np.random.default_rng(seed)
    held = set(rng.choice(stems, size=max(1, round(share * len(stems))), replace=False))
    inst_held = np.array([n.split("/", 1)[1] in held for n in records.names])
    mask = inst_held[records.instance]
    return records.subset(~mask), records.subset(mask)
