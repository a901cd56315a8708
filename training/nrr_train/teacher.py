"""Supervised (teacher-forced) training from heuristic solutions.

The teacher file is JSON lines written by the Rust example
``cargo run --release -p nrr-neural --example teacher_solutions`` (SISR solutions of
generated instances; coordinates in the unit square, customers 1..n, routes as lists).

Each teacher solution becomes ``perms`` action sequences (random route order, random direction
per route; one random square symmetry per instance), decoded with the POMO rollout rules and
the teacher's next node forced at every step; the loss is the mean negative log-likelihood of
the teacher's choices (the forced first customer excluded).

``consistent_sl_loss`` leaves the route order to the model instead; ``self_labels`` and
``per_start_self_loss`` take the labels from the model's own ×8 rollouts (self-imitation).
Measured in docs/experiments/2026-12-15-training-session-6.md: all of them lower the RL model's validation.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import torch

from .data import instance_arrays, to_torch
from .model import PomoCVRP, augment8, augment8_instance, group_augmented, rollout, step_mask


class Labels:
    """Solutions with their instances, the fields the SL losses read: ``n``, ``depot``,
    ``cust``, ``demand``, ``capacity`` (the generator's arrays) and ``routes``."""

    def __init__(self, inst: dict, routes: list[list[list[int]]]):
        self.n = inst["cust"].shape[1]
        self.depot, self.cust, self.demand, self.capacity = (inst[k] for k in ("depot", "cust", "demand", "capacity"))
        self.routes = routes

    def __len__(self) -> int:
        return len(self.routes)


class TeacherSet(Labels):
    """All teacher instances of one file (same n), with the teacher's and savings' costs."""

    def __init__(self, path: str | Path):
        rows = [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]
        if not rows:
            raise SystemExit(f"{path}: no teacher solutions")
        n = len(rows[0]["cust"])
        if any(len(r["cust"]) != n for r in rows):
            raise SystemExit(f"{path}: instances of different sizes")
        super().__init__(instance_arrays(rows), [r["routes"] for r in rows])
        self.teacher_cost = np.array([r["cost"] for r in rows])
        self.savings_cost = np.array([r["savings_cost"] for r in rows])


def tour_routes(tour: list[int]) -> list[list[int]]:
    """A rollout's node sequence split at the depot visits into routes."""
    routes, cur = [], []
    for node in tour:
        if node == 0:
            if cur:
                routes.append(cur)
            cur = []
        else:
            cur.append(node)
    if cur:
        routes.append(cur)
    return routes


@torch.no_grad()
def greedy_x8(model: PomoCVRP, depot, cust, dem_norm, dem, cap):
    """Greedy rollouts from every start under the 8 symmetries: costs (8B, P) and tours
    (8B, P, T), stacked transformation-major like ``augment8``."""
    was_training = model.training
    model.eval()
    cost, _, tours = rollout(model, *augment8_instance(depot, cust, dem_norm, dem, cap), mode="greedy")
    model.train(was_training)
    return cost, tours


@torch.no_grad()
def self_labels(model: PomoCVRP, inst: dict) -> Labels:
    """The model's own best solution of each instance -- the cheapest greedy rollout over all
    starts and the 8 symmetries, i.e. what ×8 evaluation returns -- as labels for
    self-imitation (expert iteration with the ×8 multi-start search as the expert)."""
    cost, tours = (group_augmented(x, 8) for x in greedy_x8(model, *to_torch(inst)))
    best = cost.argmin(dim=1)
    return Labels(inst, [tour_routes(tours[i, best[i]].tolist()) for i in range(len(best))])


def sequences(routes: list[list[int]], perms: int, rng: np.random.Generator) -> np.ndarray:
    """(perms, L) node sequences ``r1.., 0, r2.., 0, ...`` (L = n + #routes)."""
    out = []
    for _ in range(perms):
        seq = []
        for k in rng.permutation(len(routes)):
            r = routes[k]
            seq.extend(r if rng.random() < 0.5 else r[::-1])
            seq.append(0)
        out.append(seq)
    return np.array(out, dtype=np.int64)


def random_symmetry(depot: torch.Tensor, cust: torch.Tensor, rng: np.random.Generator):
    """``depot`` (B, 2) and ``cust`` (B, n, 2) under one random symmetry of the unit square per
    instance."""
    b, n = cust.shape[0], cust.shape[1]
    sym = torch.as_tensor(rng.integers(0, 8, size=b))
    ar = torch.arange(b)
    return augment8(depot).reshape(8, b, 2)[sym, ar], augment8(cust).reshape(8, b, n, 2)[sym, ar]


def teacher_batch(data, idx: np.ndarray, rng: np.random.Generator):
    """(depot, cust, dem_norm, dem, cap) tensors of the instances ``idx`` of a teacher set, each
    under one random symmetry."""
    depot, cust = random_symmetry(torch.as_tensor(data.depot[idx]), torch.as_tensor(data.cust[idx]), rng)
    dem = torch.as_tensor(data.demand[idx])
    cap = torch.as_tensor(data.capacity[idx])
    return depot, cust, dem.to(torch.float32) / cap[:, None].to(torch.float32), dem, cap


class ForcedDecode:
    """Encoder outputs and POMO decode state of (B, P) trajectories after their forced first
    customers ``start``; :meth:`logp` scores the next move, :meth:`move` makes it."""

    def __init__(self, model: PomoCVRP, depot, cust, dem_norm, dem, cap, start: torch.Tensor):
        batch, perms = start.shape
        self.model = model
        self.enc = model.encode(depot, cust, dem_norm)
        self.dem_full = torch.cat([torch.zeros(batch, 1, dtype=dem.dtype), dem], dim=1)
        self.bi = torch.arange(batch).unsqueeze(1).expand(batch, perms)
        self.pi = torch.arange(perms).unsqueeze(0).expand(batch, perms)
        self.cap = cap.unsqueeze(1).expand(batch, perms)
        self.visited = torch.zeros(batch, perms, cust.shape[1] + 1, dtype=torch.bool)
        self.visited[self.bi, self.pi, start] = True
        self.rem = self.cap - self.dem_full[self.bi, start]
        self.current = start

    def finished(self) -> torch.Tensor:
        """(B, P): every customer served."""
        return self.visited[:, :, 1:].all(-1)

    def logp(self, finished: torch.Tensor) -> torch.Tensor:
        """(B, P, n + 1) log-probabilities of the next move under the POMO mask."""
        mask = step_mask(self.visited, self.rem, self.dem_full, self.current, finished)
        load = self.rem.to(torch.float32) / self.cap.to(torch.float32)
        return self.model.decode_step(*self.enc, self.current, load, mask)

    def move(self, nxt: torch.Tensor):
        self.rem = torch.where(nxt == 0, self.cap, self.rem - self.dem_full[self.bi, nxt])
        self.visited[self.bi, self.pi, nxt] = True
        self.current = nxt


def forced_nll(model: PomoCVRP, depot, cust, dem_norm, dem, cap, tgt: torch.Tensor) -> torch.Tensor:
    """Mean NLL of the node sequences ``tgt`` (B, P, T) -- rollout tours: the start customer first,
    padded with depot zeros -- decoded with the POMO rules and every move forced; moves after the
    last customer is served (forced returns to the depot) are not counted."""
    dec = ForcedDecode(model, depot, cust, dem_norm, dem, cap, tgt[:, :, 0])
    nll = torch.zeros(())
    count = 0
    for t in range(1, tgt.shape[2]):
        finished = dec.finished()
        if bool(finished.all()):
            break
        nxt = tgt[:, :, t]
        lp = dec.logp(finished).gather(-1, nxt.unsqueeze(-1)).squeeze(-1)
        nll = nll - torch.where(finished, torch.zeros_like(lp), lp).sum()
        count += int((~finished).sum())
        dec.move(nxt)
    return nll / max(count, 1)


def sl_loss(model: PomoCVRP, data: TeacherSet, batch: int, perms: int, rng: np.random.Generator):
    """Mean NLL of the teacher's choices on a random batch (``perms`` random route orders and
    directions per instance); also returns the sequence length."""
    idx = rng.choice(len(data), size=batch, replace=False)
    seqs = [sequences(data.routes[i], perms, rng) for i in idx]
    length = max(s.shape[1] for s in seqs)
    tgt = np.zeros((batch, perms, length), dtype=np.int64)
    for b, s in enumerate(seqs):
        tgt[b, :, : s.shape[1]] = s
    return forced_nll(model, *teacher_batch(data, idx, rng), torch.as_tensor(tgt)), length


def route_links(routes: list[list[int]], n: int):
    """Per node of one solution (index 0 = depot, unused): the next node of its route read
    forwards and backwards (0 after the last customer), and whether it is a route's first or last
    customer. Returns (fwd, bwd, is_first, is_end) arrays of length n + 1."""
    fwd = np.zeros(n + 1, dtype=np.int64)
    bwd = np.zeros(n + 1, dtype=np.int64)
    is_first = np.zeros(n + 1, dtype=bool)
    is_end = np.zeros(n + 1, dtype=bool)
    for r in routes:
        for a, b in zip(r[:-1], r[1:]):
            fwd[a], bwd[b] = b, a
        is_first[r[0]] = True
        is_end[r[0]] = is_end[r[-1]] = True
    return fwd, bwd, is_first, is_end


def consistent_sl_loss(model: PomoCVRP, data: TeacherSet, batch: int, perms: int, rng: np.random.Generator):
    """NLL of the teacher's routes with the route order left to the model.

    Unlike :func:`sl_loss`, no route order is imposed: inside a route the target is the teacher's
    next customer (the direction is the one the route was entered by), and at the depot the target
    is the *set* of endpoints of the routes not yet driven (loss ``-log sum p``), after which the
    decode follows the endpoint the model itself ranks highest. The ``perms`` trajectories of an
    instance start at distinct route endpoints (repeated when there are fewer). Returns the mean
    NLL per decision and the decoded tours (batch, perms, T): node sequences from the start
    customer on, padded with depot zeros."""
    idx = rng.choice(len(data), size=batch, replace=False)
    n = data.n
    links = [route_links(data.routes[i], n) for i in idx]
    fwd, bwd, is_first, is_end = (torch.as_tensor(np.stack([x[j] for x in links])) for j in range(4))
    starts = np.stack([np.resize(rng.permutation(np.flatnonzero(x[3])), perms) for x in links])
    dec = ForcedDecode(model, *teacher_batch(data, idx, rng), torch.as_tensor(starts))
    bi = dec.bi
    forward = is_first[bi, dec.current]
    end_open = is_end.unsqueeze(1).expand(batch, perms, n + 1)
    nll = torch.zeros(())
    count = 0
    tours = [dec.current]
    while True:
        finished = dec.finished()
        if bool(finished.all()):
            break
        logp = dec.logp(finished)
        at_depot = dec.current == 0
        in_route = torch.where(forward, fwd[bi, dec.current], bwd[bi, dec.current])
        # at the depot: the open routes' endpoints (all feasible there: the vehicle is full);
        # elsewhere, and at the depot once finished, the plain log-probabilities so that
        # logsumexp never sees a row of -inf (its backward would give NaN); unused there
        allowed = (end_open & ~dec.visited) | ~(at_depot & ~finished).unsqueeze(-1)
        lp_allowed = logp.masked_fill(~allowed, float("-inf"))
        nxt = torch.where(at_depot, lp_allowed.detach().argmax(-1), in_route)
        lp_route = logp.gather(-1, in_route.unsqueeze(-1)).squeeze(-1)
        lp = torch.where(at_depot, torch.logsumexp(lp_allowed, dim=-1), lp_route)
        nll = nll - torch.where(finished, torch.zeros_like(lp), lp).sum()
        count += int((~finished).sum())
        forward = torch.where(at_depot, is_first[bi, nxt], forward)
        dec.move(nxt)
        tours.append(nxt)
    return nll / max(count, 1), torch.stack(tours, dim=-1)


def per_start_self_loss(model: PomoCVRP, inst: dict, rng: np.random.Generator) -> torch.Tensor:
    """Self-imitation that keeps the multi-start diversity: for every instance and start
    customer, the label is the cheapest of the model's 8 greedy rollouts from that start (one
    per symmetry of the unit square), taught -- in one random symmetry per instance -- as the
    exact node sequence the model produced. Imitating one best solution per instance instead
    (``self_labels``) pulls all starts to the same solution; measured in docs/experiments/2026-12-15-training-session-6.md."""
    depot, cust, dem_norm, dem, cap = to_torch(inst)
    cost, tours = greedy_x8(model, depot, cust, dem_norm, dem, cap)
    b, (p, t) = depot.shape[0], tours.shape[1:]
    best = cost.reshape(8, b, p).argmin(dim=0)  # (b, p): best symmetry per start
    tgt = tours.reshape(8, b, p, t).gather(0, best[None, :, :, None].expand(1, b, p, t))[0]
    depot, cust = random_symmetry(depot, cust, rng)
    return forced_nll(model, depot, cust, dem_norm, dem, cap, tgt)
