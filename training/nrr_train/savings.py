"""Clarke-Wright parallel savings (reference baseline for validation)."""

from __future__ import annotations

import numpy as np


def savings_routes(depot: np.ndarray, cust: np.ndarray, demand: np.ndarray, capacity: int) -> list[list[int]]:
    """Routes as lists of customer indices (1-based, 0 = depot)."""
    n = cust.shape[0]
    pts = np.vstack([np.asarray(depot, dtype=np.float64)[None, :], np.asarray(cust, dtype=np.float64)])
    d = np.sqrt(((pts[:, None, :] - pts[None, :, :]) ** 2).sum(-1))
    d0 = d[0, 1:]
    iu, ju = np.triu_indices(n, 1)
    sav = d0[iu] + d0[ju] - d[1:, 1:][iu, ju]
    order = np.argsort(-sav, kind="stable")
    route_of = list(range(n))
    routes: dict[int, list[int]] = {i: [i] for i in range(n)}
    load = {i: int(demand[i]) for i in range(n)}
    for idx in order:
        if sav[idx] <= 0:
            break
        i, j = int(iu[idx]), int(ju[idx])
        ri, rj = route_of[i], route_of[j]
        if ri == rj or load[ri] + load[rj] > capacity:
            continue
        a, b = routes[ri], routes[rj]
        if a[-1] == i and b[0] == j:
            new = a + b
        elif a[0] == i and b[-1] == j:
            new = b + a
        elif a[-1] == i and b[-1] == j:
            new = a + b[::-1]
        elif a[0] == i and b[0] == j:
            new = a[::-1] + b
        else:
            continue
        routes[ri] = new
        load[ri] += load[rj]
        del routes[rj], load[rj]
        for c in b:
            route_of[c] = ri
    return [[c + 1 for c in r] for r in routes.values()]


def routes_cost(depot: np.ndarray, cust: np.ndarray, routes: list[list[int]]) -> float:
    pts = np.vstack([np.asarray(depot, dtype=np.float64)[None, :], np.asarray(cust, dtype=np.float64)])
    total = 0.0
    for r in routes:
        seq = [0] + list(r) + [0]
        p = pts[seq]
        total += float(np.sqrt(((p[1:] - p[:-1]) ** 2).sum(-1)).sum())
    return total


def savings_costs(inst: dict) -> np.ndarray:
    out = []
    for b in range(inst["cust"].shape[0]):
        r = savings_routes(inst["depot"][b], inst["cust"][b], inst["demand"][b], int(inst["capacity"][b]))
        out.append(routes_cost(inst["depot"][b], inst["cust"][b], r))
    return np.asarray(out)
