"""Greedy POMO rollout driven by the exported ONNX graphs (numpy state, as the
Rust side will do it).  Used by the export checks and tests."""

from __future__ import annotations

import numpy as np


def make_sessions(encoder_path, decoder_path):
    import onnxruntime as ort

    so = ort.SessionOptions()
    so.intra_op_num_threads = 1
    so.inter_op_num_threads = 1
    prov = ["CPUExecutionProvider"]
    return (ort.InferenceSession(str(encoder_path), so, providers=prov),
            ort.InferenceSession(str(decoder_path), so, providers=prov))


def mask_np(visited, rem, dem_full, current, finished):
    forbid = visited | (dem_full[:, None, :] > rem[:, :, None])
    forbid[:, :, 0] = current == 0
    forbid[finished] = True
    forbid[:, :, 0] &= ~finished
    return np.where(forbid, -np.inf, 0.0).astype(np.float32)


def greedy_rollout_onnx(enc, dec, depot, cust, demand, capacity, starts=None):
    """depot (B,2), cust (B,n,2) float32, demand (B,n) int, capacity (B,) int.
    Returns (cost (B,P) float64, tours list[B][P] of node sequences incl. leading
    and trailing depot), first-step log-probs (B,P,n+1)."""
    depot = np.asarray(depot, np.float32)
    cust = np.asarray(cust, np.float32)
    demand = np.asarray(demand, np.int64)
    capacity = np.asarray(capacity, np.int64)
    b, n, _ = cust.shape
    if starts is None:
        starts = np.tile(np.arange(1, n + 1, dtype=np.int64), (b, 1))
    p = starts.shape[1]
    dem_norm = (demand.astype(np.float32) / capacity[:, None].astype(np.float32)).astype(np.float32)
    node_emb, keys, values, shk = enc.run(None, {"depot_xy": depot, "cust_xy": cust, "demand": dem_norm})
    coords = np.concatenate([depot[:, None, :], cust], axis=1).astype(np.float32)
    dem_full = np.concatenate([np.zeros((b, 1), np.int64), demand], axis=1)
    bi = np.arange(b)[:, None].repeat(p, 1)
    pi = np.arange(p)[None, :].repeat(b, 0)
    visited = np.zeros((b, p, n + 1), bool)
    current = starts.astype(np.int64).copy()
    visited[bi, pi, current] = True
    rem = capacity[:, None] - dem_full[bi, current]
    cost = np.linalg.norm(coords[bi, current] - depot[:, None, :], axis=-1).astype(np.float64)
    seq = [np.zeros((b, p), np.int64), current]
    first_lp = None
    for _ in range(3 * n + 10):
        finished = visited[:, :, 1:].all(-1)
        if (finished & (current == 0)).all():
            break
        mask = mask_np(visited, rem, dem_full, current, finished)
        load = (rem.astype(np.float32) / capacity[:, None].astype(np.float32)).astype(np.float32)
        (lp,) = dec.run(None, {"node_emb": node_emb, "keys": keys, "values": values, "single_head_key": shk,
                               "current_node": current, "load": load, "ninf_mask": mask})
        if first_lp is None:
            first_lp = lp
        nxt = lp.argmax(-1)
        cost += np.linalg.norm(coords[bi, nxt] - coords[bi, current], axis=-1)
        rem = np.where(nxt == 0, capacity[:, None], rem - dem_full[bi, nxt])
        visited[bi, pi, nxt] = True
        current = nxt
        seq.append(nxt)
    seq = np.stack(seq, -1)
    return cost, [[trim_tour(seq[i, j].tolist()) for j in range(p)] for i in range(b)], first_lp


def trim_tour(t: list[int]) -> list[int]:
    """Drop trailing repeated depot entries, keep one closing 0."""
    while len(t) >= 2 and t[-1] == 0 and t[-2] == 0:
        t.pop()
    if t[-1] != 0:
        t.append(0)
    return t
