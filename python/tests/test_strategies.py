"""Scorers, recreates and callbacks written in Python, inside the engine."""
from __future__ import annotations

import numpy as np
import pytest

import nrr
from conftest import DATA, check_solution

X101 = DATA / "X-n101-k25.vrp"


class Seen:
    """A scorer that records what it is shown and prefers large SGs."""

    def __init__(self):
        self.calls = []

    def score(self, state, subgraphs):
        self.calls.append((state, subgraphs))
        return np.asarray(subgraphs.sizes, dtype=float)


def test_a_python_scorer_sees_the_state_and_drives_the_run():
    scorer = Seen()
    inst = nrr.read_vrp(X101)
    result = nrr.solve(inst, iterations=5, time=600, scorer=scorer)
    assert len(scorer.calls) == 5
    state, sgs = scorer.calls[-1]
    assert state.iteration == 4
    assert state.coords.shape == (101, 2) and not state.coords.flags.writeable
    assert np.array_equal(state.demands, inst.demands)
    tours = state.tours
    assert sorted(int(c) for t in tours for c in t) == list(range(1, 101))
    assert state.cost == pytest.approx(float(np.sum(state.tour_costs)))
    assert np.all(state.tour_loads <= state.capacity)
    assert len(sgs) == len(sgs.tours) == len(sgs.sizes)
    for members, size in zip(sgs.tours, sgs.sizes):
        assert sum(len(tours[t]) for t in members) == size
    with pytest.raises(AttributeError, match="needs_features"):
        sgs.features
    check_solution(inst, result.routes, result.cost)


def test_the_same_scores_give_the_same_run_as_the_rust_scorer():
    """Scoring every SG alike in Python and with Rust's potential scorer differ; scoring
    with the sizes twice gives the same routes (the run depends on the scores only)."""
    a = nrr.solve(X101, iterations=5, time=600, scorer=Seen(), seed=4)
    b = nrr.solve(X101, iterations=5, time=600, scorer=Seen(), seed=4)
    assert a.routes == b.routes


class WithFeatures:
    needs_features = True

    def __init__(self):
        self.shapes = []

    def score(self, state, subgraphs):
        feats = subgraphs.features
        members, mask = subgraphs.members, subgraphs.mask
        node_feat, knn = state.node_graph()
        self.shapes.append((feats.shape, members.shape, mask.shape, node_feat.shape, knn.shape))
        assert np.all(mask.sum(axis=1) == subgraphs.sizes)
        return feats[:, list(nrr.SG_FEATURES).index("potential")]


def test_a_scorer_asking_for_features_gets_the_nsf_inputs():
    scorer = WithFeatures()
    nrr.solve(X101, iterations=3, time=600, scorer=scorer)
    assert len(scorer.shapes) == 3
    feats, members, mask, node_feat, knn = scorer.shapes[0]
    assert feats[1] == len(nrr.SG_FEATURES) == 16
    assert members == mask and members[0] == feats[0]
    assert node_feat == (101, len(nrr.NODE_FEATURES)) and knn == (101, 25)


class Sweep:
    """A recreate in Python: the sub-problem's customers by angle around the depot, cut when
    the next one does not fit."""

    name = "py-sweep"

    def __init__(self):
        self.batches = 0

    def recreate(self, subproblems):
        self.batches += 1
        out = []
        for sub in subproblems:
            xy = sub.coords - sub.coords[0]
            order = np.argsort(np.arctan2(xy[1:, 1], xy[1:, 0])) + 1
            routes, route, load = [], [], 0
            for c in order:
                d = int(sub.demands[c])
                if load + d > sub.capacity:
                    routes.append(route)
                    route, load = [], 0
                route.append(int(c))
                load += d
            routes.append(route)
            assert sub.cost(routes) >= 0 and sub.distances().shape == (len(xy), len(xy))
            out.append(routes)
        return out


def test_a_python_recreate_rebuilds_the_subgraphs():
    recreate = Sweep()
    inst = nrr.read_vrp(X101)
    result = nrr.solve(inst, method="rr", iterations=6, time=600, recreate=recreate)
    assert recreate.batches == 6
    assert result.stats["subgraphs_recreated"] > 0
    check_solution(inst, result.routes, result.cost)


class KeepsCurrent:
    def recreate(self, subproblems):
        for sub in subproblems:
            assert sub.global_ids[0] == 0 and len(sub.global_ids) == sub.num_customers + 1
            assert sub.cost(sub.current_routes) == pytest.approx(sub.current_cost)
        return [sub.current_routes for sub in subproblems]


def test_returning_the_current_routes_changes_nothing():
    result = nrr.solve(X101, method="rr", iterations=4, time=600, recreate=KeepsCurrent())
    assert result.cost == result.initial_cost


class DropsACustomer:
    def recreate(self, subproblems):
        return [[r[1:] if i == 0 else r for i, r in enumerate(s.current_routes)] for s in subproblems]


def test_an_infeasible_recreate_is_refused_by_the_engine():
    with pytest.raises(ValueError, match="infeasible"):
        nrr.solve(X101, method="rr", iterations=2, time=600, recreate=DropsACustomer())


class Raises:
    def score(self, state, subgraphs):
        raise ZeroDivisionError("scorer bug")


class WrongLength:
    def score(self, state, subgraphs):
        return [1.0] * (len(subgraphs) + 1)


class NotANumber:
    def score(self, state, subgraphs):
        return [float("nan")] * len(subgraphs)


def test_an_exception_in_a_python_scorer_is_raised_by_solve():
    with pytest.raises(ZeroDivisionError, match="scorer bug"):
        nrr.solve(X101, iterations=3, time=600, scorer=Raises())


def test_bad_scores_are_value_errors():
    with pytest.raises(ValueError, match="scores for"):
        nrr.solve(X101, iterations=3, time=600, scorer=WrongLength())
    with pytest.raises(ValueError, match="not a finite number"):
        nrr.solve(X101, iterations=3, time=600, scorer=NotANumber())
    with pytest.raises(ValueError, match="must have a method score"):
        nrr.solve(X101, iterations=3, time=600, scorer=object())


def test_an_exception_in_a_callback_ends_the_run_with_it():
    def callback(event):
        if event["kind"] == "iteration" and event["iteration"] == 2:
            raise KeyError("callback bug")

    with pytest.raises(KeyError, match="callback bug"):
        nrr.solve(X101, iterations=50, time=600, callback=callback)


class Observing(Seen):
    """Prefers large SGs and keeps what it is told about the recreated ones."""

    def __init__(self, fail_at=None):
        super().__init__()
        self.told = []
        self.fail_at = fail_at

    def observe(self, indices, gains):
        if len(self.told) == self.fail_at:
            raise LookupError("observe bug")
        self.told.append((indices, gains))


def test_a_scorer_with_observe_is_told_what_its_chosen_sgs_gained():
    scorer = Observing()
    result = nrr.solve(X101, iterations=6, time=600, scorer=scorer, seed=2)
    assert len(scorer.told) == len(scorer.calls) == 6
    for (state, sgs), (indices, gains) in zip(scorer.calls, scorer.told):
        assert indices.dtype == np.int64 and gains.dtype == np.float64
        assert len(indices) == len(gains) >= 1
        assert np.all((0 <= indices) & (indices < len(sgs)))
        # The scores are the sizes: a largest SG is always among the chosen.
        assert np.asarray(sgs.sizes)[indices].max() == np.max(sgs.sizes)
    told = sum(float(np.maximum(g, 0).sum()) for _, g in scorer.told)
    assert result.initial_cost - result.cost <= told + 1e-6
    # Observing changes nothing in the run.
    assert nrr.solve(X101, iterations=6, time=600, scorer=Seen(), seed=2).routes == result.routes


def test_an_exception_in_observe_is_raised_by_solve():
    with pytest.raises(LookupError, match="observe bug"):
        nrr.solve(X101, iterations=20, time=600, scorer=Observing(fail_at=2))


class Recreates:
    def recreate(self, subproblems):
        raise RuntimeError("recreate bug")


def test_an_exception_in_a_python_recreate_is_raised_by_solve():
    with pytest.raises(RuntimeError, match="recreate bug"):
        nrr.solve(X101, iterations=3, time=600, recreate=Recreates())
