"""Statistics of the instance generators (nrr_train.data).

    cd training && .venv/bin/python -m pytest tests -q      (or: .venv/bin/python tests/test_data.py)
"""

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from nrr_train import data as D  # noqa: E402
from nrr_train.savings import savings_routes, routes_cost  # noqa: E402

B = 4000


def _beta_ref(a=D.BETA_A, b=D.BETA_B, cut=D.UNIFORM_CUT):
    """(P(f < cut), E[f * 1{f >= cut}]) for f ~ Beta(a, b), by quadrature."""
    lbeta = math.lgamma(a) + math.lgamma(b) - math.lgamma(a + b)
    # P(f < cut) with f = u^2 (removes the u^-1/2 singularity for a = 0.5)
    u = np.linspace(0.0, math.sqrt(cut), 20001)
    g = 2 * u ** (2 * a - 1) * (1 - u ** 2) ** (b - 1) / math.exp(lbeta)
    p_cut = np.trapezoid(g, u)
    x = np.linspace(cut, 1.0, 200001)
    pdf = x ** (a - 1) * (1 - x) ** (b - 1) / math.exp(lbeta)
    mean_tail = np.trapezoid(x * pdf, x)
    return p_cut, mean_tail


def test_uniform_generator():
    rng = np.random.default_rng(1)
    for n, cap in ((10, 30), (20, 30), (21, 40), (50, 40), (51, 50), (100, 50)):
        inst = D.generate_uniform(rng, 8, n)
        assert inst["cust"].shape == (8, n, 2) and inst["depot"].shape == (8, 2)
        assert (inst["capacity"] == cap).all()
    inst = D.generate_uniform(rng, B, 50)
    d = inst["demand"]
    assert d.min() == 1 and d.max() == 9
    assert abs(d.mean() - 5.0) < 0.02
    assert abs(inst["cust"].mean() - 0.5) < 0.005
    assert inst["cust"].min() >= 0 and inst["cust"].max() <= 1
    assert abs(inst["depot"].mean() - 0.5) < 0.01


def test_mixed_generator_stats():
    rng = np.random.default_rng(2)
    n = 100
    inst = D.generate_mixed(rng, B, n, return_meta=True)
    meta = inst["meta"]
    # demands 1..9 (mean 5), capacity 50
    d = inst["demand"]
    assert d.min() == 1 and d.max() == 9 and abs(d.mean() - 5.0) < 0.02
    assert (inst["capacity"] == 50).all()
    # coordinates in the unit square
    assert inst["cust"].min() >= 0 and inst["cust"].max() <= 1
    # depot: inner square with prob 0.5, outer band otherwise
    dep = inst["depot"]
    inner = np.all((dep >= 1 / 3) & (dep <= 2 / 3), axis=1)
    assert (inner == meta["depot_inner"]).all()
    assert abs(inner.mean() - 0.5) < 0.03
    assert dep.min() >= 0 and dep.max() <= 1
    # number of components 1..9
    assert meta["k"].min() == 1 and meta["k"].max() == 9 and abs(meta["k"].mean() - 5.0) < 0.15
    # uniform fraction ~ Beta(0.5, 9), cut at 0.04
    p_cut, mean_tail = _beta_ref()
    f = meta["frac"]
    assert ((f == 0) | (f >= D.UNIFORM_CUT)).all()
    assert abs((f == 0).mean() - p_cut) < 0.03, ((f == 0).mean(), p_cut)
    assert abs(f.mean() - mean_tail) < 0.004, (f.mean(), mean_tail)
    assert (meta["n_unif"] == np.rint(f * n)).all()
    # GMM part min-max normalised: instances without uniform points span [0,1] per axis
    pure = meta["n_unif"] == 0
    c = inst["cust"][pure]
    assert np.allclose(c.min(axis=1), 0.0, atol=1e-6) and np.allclose(c.max(axis=1), 1.0, atol=1e-6)


def test_train_batch_mix():
    rng = np.random.default_rng(3)
    inst = D.generate_train_batch(rng, 64, 50)
    assert inst["cust"].shape == (64, 50, 2)
    assert (inst["capacity"] == 50).sum() == 32 and (inst["capacity"] == 40).sum() == 32


def test_validation_set_fixed():
    a = D.validation_set(50, 20, seed=5)
    b = D.validation_set(50, 20, seed=5)
    assert all(np.array_equal(a[k], b[k]) for k in ("depot", "cust", "demand", "capacity"))


def test_savings_feasible():
    rng = np.random.default_rng(4)
    inst = D.generate_mixed(rng, 5, 60)
    for i in range(5):
        routes = savings_routes(inst["depot"][i], inst["cust"][i], inst["demand"][i], 50)
        flat = sorted(c for r in routes for c in r)
        assert flat == list(range(1, 61))
        assert all(inst["demand"][i][np.array(r) - 1].sum() <= 50 for r in routes)
        single = [[c] for c in range(1, 61)]
        assert routes_cost(inst["depot"][i], inst["cust"][i], routes) < routes_cost(inst["depot"][i], inst["cust"][i], single)



def test_load_instances_and_pool(tmp_path=None):
    """JSON-lines instances load with the generator's dtypes; mixed sizes and empty files are refused."""
    import json
    import tempfile

    d = Path(tmp_path or tempfile.mkdtemp())
    rows = [{"depot": [0.0, 0.5], "cust": [[0.1 * k, 0.2] for k in range(1, 4)], "demand": [1, 2, 3],
             "capacity": 7 + k, "routes": [[1, 2, 3]], "cost": 1.0, "savings_cost": 1.0} for k in range(5)]
    (d / "a.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    inst = D.load_instances(str(d / "a.jsonl"))
    assert inst["cust"].shape == (5, 3, 2) and inst["cust"].dtype == np.float32
    assert inst["demand"].dtype == np.int64 and list(inst["capacity"]) == [7, 8, 9, 10, 11]
    assert D.load_instances(f"{d / 'a.jsonl'},{d / 'a.jsonl'}")["cust"].shape[0] == 10
    assert D.load_instances(str(d / "a.jsonl"), limit=2)["cust"].shape[0] == 2
    batch = D.sample_pool(np.random.default_rng(0), inst, 16)
    assert batch["cust"].shape == (16, 3, 2) and set(batch["capacity"]) <= set(inst["capacity"])
    mixed = D.concat([batch, D.generate_train_batch(np.random.default_rng(1), 4, 3)])
    assert mixed["cust"].shape == (20, 3, 2)
    bad = dict(rows[0], cust=[[0.1, 0.1]], demand=[1])
    (d / "b.jsonl").write_text(json.dumps(rows[0]) + "\n" + json.dumps(bad) + "\n")
    (d / "c.jsonl").write_text("\n")
    for name in ("b.jsonl", "c.jsonl"):
        try:
            D.load_instances(str(d / name))
        except SystemExit:
            continue
        raise AssertionError(f"{name} should be refused")


if __name__ == "__main__":
    for name, fn in list(globals().items()):
        if name.startswith("test_") and callable(fn):
            fn()
            print("ok", name)
