"""CVRP instance generators (unit-square coordinates), vectorised with numpy.

Two distributions, matching the spec of the Rust crate ``nrr-data``:

* ``uniform``: depot and customers uniform in [0, 1]^2, integer demands uniform
  in 1..=9, capacity 30 for n <= 20, 40 for n <= 50, else 50.
* ``mixed`` (paper appendix "Dataset generation"): depot with probability 0.5
  uniform in the inner square [1/3, 2/3]^2, otherwise uniform in the outer band
  [0, 1]^2 minus the inner square (rejection sampling).  K ~ U{1..9} Gaussian
  components, means ~ N(0, 1) per axis, diagonal variances ~ U(0.05, 0.1) per
  axis (std = sqrt(var)).  Uniform fraction f ~ Beta(0.5, 9), set to 0 when
  f < 0.04; round(f * n) customers are uniform in [0, 1]^2, the others are
  drawn from the GMM (component chosen uniformly) and min-max normalised per
  axis to [0, 1] (over the GMM points of the instance only).  Integer demands
  uniform in 1..=9 (the paper text; the reference code draws wider weights),
  capacity 50 for every n.

Everything returns a dict of numpy arrays with a leading batch axis:
``depot`` (B, 2) float32, ``cust`` (B, n, 2) float32, ``demand`` (B, n) int64,
``capacity`` (B,) int64.
"""

from __future__ import annotations

import numpy as np

INNER_LO = 1.0 / 3.0
INNER_HI = 2.0 / 3.0
BETA_A = 0.5
BETA_B = 9.0
UNIFORM_CUT = 0.04
K_MAX = 9
VAR_LO = 0.05
VAR_HI = 0.1
DEMAND_LO = 1
DEMAND_HI = 9
MIXED_CAPACITY = 50


def uniform_capacity(n: int) -> int:
    """Capacity used for uniform instances with n customers."""
    if n <= 20:
        return 30
    if n <= 50:
        return 40
    return 50


def _demands(rng: np.random.Generator, batch: int, n: int) -> np.ndarray:
    return rng.integers(DEMAND_LO, DEMAND_HI + 1, size=(batch, n), dtype=np.int64)


def generate_uniform(rng: np.random.Generator, batch: int, n: int) -> dict:
    depot = rng.random((batch, 2))
    cust = rng.random((batch, n, 2))
    return {
        "depot": depot.astype(np.float32),
        "cust": cust.astype(np.float32),
        "demand": _demands(rng, batch, n),
        "capacity": np.full(batch, uniform_capacity(n), dtype=np.int64),
    }


def _in_inner(p: np.ndarray) -> np.ndarray:
    return np.all((p >= INNER_LO) & (p <= INNER_HI), axis=-1)


def sample_mixed_depot(rng: np.random.Generator, batch: int):
    """Returns (depot (B, 2), inner flag (B,))."""
    inner = rng.random(batch) < 0.5
    depot = np.empty((batch, 2))
    n_in = int(inner.sum())
    depot[inner] = INNER_LO + (INNER_HI - INNER_LO) * rng.random((n_in, 2))
    todo = np.flatnonzero(~inner)
    while todo.size:
        p = rng.random((todo.size, 2))
        ok = ~_in_inner(p)
        depot[todo[ok]] = p[ok]
        todo = todo[~ok]
    return depot, inner


def sample_uniform_fraction(rng: np.random.Generator, batch: int) -> np.ndarray:
    f = rng.beta(BETA_A, BETA_B, size=batch)
    f[f < UNIFORM_CUT] = 0.0
    return f


def generate_mixed(rng: np.random.Generator, batch: int, n: int, return_meta: bool = False) -> dict:
    depot, inner = sample_mixed_depot(rng, batch)
    k = rng.integers(1, K_MAX + 1, size=batch)  # components per instance
    means = rng.standard_normal((batch, K_MAX, 2))
    stds = np.sqrt(rng.uniform(VAR_LO, VAR_HI, size=(batch, K_MAX, 2)))
    comp = np.floor(rng.random((batch, n)) * k[:, None]).astype(np.int64)
    comp = np.minimum(comp, (k - 1)[:, None])
    bidx = np.arange(batch)[:, None]
    gmm = means[bidx, comp] + stds[bidx, comp] * rng.standard_normal((batch, n, 2))

    frac = sample_uniform_fraction(rng, batch)
    n_unif = np.rint(frac * n).astype(np.int64)
    # which positions are uniform: a random subset of size n_unif per instance
    order = np.argsort(rng.random((batch, n)), axis=1)
    rank = np.empty_like(order)
    rank[bidx, order] = np.arange(n)[None, :]
    is_unif = rank < n_unif[:, None]  # (B, n)

    # min-max normalise the GMM points per instance and axis
    big = np.inf
    lo = np.where(is_unif[..., None], big, gmm).min(axis=1, keepdims=True)
    hi = np.where(is_unif[..., None], -big, gmm).max(axis=1, keepdims=True)
    lo = np.where(np.isfinite(lo), lo, 0.0)
    hi = np.where(np.isfinite(hi), hi, 1.0)
    span = hi - lo
    safe = np.where(span > 1e-12, span, 1.0)
    gmm_n = np.where(span > 1e-12, (gmm - lo) / safe, 0.5)

    unif = rng.random((batch, n, 2))
    cust = np.where(is_unif[..., None], unif, gmm_n)
    out = {
        "depot": depot.astype(np.float32),
        "cust": cust.astype(np.float32),
        "demand": _demands(rng, batch, n),
        "capacity": np.full(batch, MIXED_CAPACITY, dtype=np.int64),
    }
    if return_meta:
        out["meta"] = {"depot_inner": inner, "k": k, "frac": frac, "n_unif": n_unif}
    return out


def concat(parts: list[dict]) -> dict:
    return {key: np.concatenate([p[key] for p in parts], axis=0) for key in ("depot", "cust", "demand", "capacity")}


def generate_train_batch(rng: np.random.Generator, batch: int, n: int, mixed_share: float = 0.5) -> dict:
    """Training batch: ``mixed_share`` of the instances mixed, the rest uniform."""
    n_mixed = int(round(batch * mixed_share))
    parts = []
    if n_mixed:
        parts.append(generate_mixed(rng, n_mixed, n))
    if batch - n_mixed:
        parts.append(generate_uniform(rng, batch - n_mixed, n))
    return concat(parts)


def validation_set(n: int, size: int = 200, seed: int = 12345, kind: str = "mixed") -> dict:
    rng = np.random.default_rng(seed)
    if kind == "mixed":
        return generate_mixed(rng, size, n)
    return generate_uniform(rng, size, n)


def to_torch(inst: dict, device="cpu"):
    """(depot_xy, cust_xy, demand_norm, demand_int, capacity) as torch tensors."""
    import torch

    depot = torch.as_tensor(inst["depot"], dtype=torch.float32, device=device)
    cust = torch.as_tensor(inst["cust"], dtype=torch.float32, device=device)
    dem = torch.as_tensor(inst["demand"], dtype=torch.int64, device=device)
    cap = torch.as_tensor(inst["capacity"], dtype=torch.int64, device=device)
    dem_norm = dem.to(torch.float32) / cap[:, None].to(torch.float32)
    return depot, cust, dem_norm, dem, cap


def load_instances(paths: str, limit: int | None = None) -> dict:
    """Instances from JSON-lines files (comma-separated paths), e.g. the sub-graph-shaped
    (``--shape wedge``) output of the Rust ``teacher_solutions`` example, already in the
    model's frame.  Only ``depot``, ``cust``, ``demand`` and ``capacity`` are read; all
    instances must have the same number of customers.  ``limit``: the first ``limit`` only."""
    import json
    from pathlib import Path

    rows = []
    for path in (p for p in paths.split(",") if p):
        with open(Path(path)) as f:
            for line in f:
                if line.strip():
                    rows.append(json.loads(line))
                    if limit is not None and len(rows) >= limit:
                        break
        if limit is not None and len(rows) >= limit:
            break
    if not rows:
        raise SystemExit(f"{paths}: no instances")
    sizes = {len(r["cust"]) for r in rows}
    if len(sizes) != 1:
        raise SystemExit(f"{paths}: instances of different sizes {sorted(sizes)}")
    return instance_arrays(rows)


def instance_arrays(rows: list[dict]) -> dict:
    """The generator's dict of arrays from parsed JSON instance rows (same n)."""
    return {
        "depot": np.array([r["depot"] for r in rows], dtype=np.float32),
        "cust": np.array([r["cust"] for r in rows], dtype=np.float32),
        "demand": np.array([r["demand"] for r in rows], dtype=np.int64),
        "capacity": np.array([r["capacity"] for r in rows], dtype=np.int64),
    }


def sample_pool(rng: np.random.Generator, pool: dict, batch: int) -> dict:
    """``batch`` instances drawn uniformly (with replacement) from a loaded pool."""
    idx = rng.integers(0, pool["cust"].shape[0], size=batch)
    return {key: pool[key][idx] for key in ("depot", "cust", "demand", "capacity")}
