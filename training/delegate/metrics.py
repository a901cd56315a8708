"""Ranking quality of SG scores within each engine call."""

import numpy as np
from scipy.stats import spearmanr


def ranking(score, target, group, min_rows=4):
    """Mean within-call Spearman of `score` against `target` (`ln(1 + per-mille gain)`), and
    capture@quarter: the per-mille gain of the quarter of the call's SGs ranked highest over
    that of its best quarter (calls with at least `min_rows` records and some gain)."""
    rhos, captures = [], []
    for g in np.unique(group):
        idx = np.flatnonzero(group == g)
        if len(idx) < min_rows:
            continue
        s, t = score[idx], target[idx]
        a = np.expm1(t)
        if np.ptp(t) > 0 and np.ptp(s) > 0:
            rhos.append(spearmanr(s, t).statistic)
        k = max(1, len(idx) // 4)
        best = np.sort(a)[::-1][:k].sum()
        if best > 0:
            # Ties in the score broken by position: a constant score captures by luck.
            captures.append(a[np.argsort(-s, kind="stable")[:k]].sum() / best)
    return {
        "spearman": float(np.mean(rhos)) if rhos else 0.0,
        "capture_quarter": float(np.mean(captures)) if captures else 0.0,
        "calls": len(captures),
    }
