"""Instances from files, NumPy arrays and vrplib dictionaries; bad input is a ValueError with
the message the `nrr` binary prints."""
from __future__ import annotations

import numpy as np
import pytest

import nrr
from conftest import DATA, run_cli


def test_read_vrp_gives_the_files_instance():
    inst = nrr.read_vrp(DATA / "A-n32-k5.vrp")
    assert inst.num_customers == 31
    assert inst.capacity == 100
    assert inst.rounding == "cvrplib"
    assert inst.coords.shape == (32, 2)
    assert inst.demands[0] == 0
    # EUC_2D: each edge rounded to the nearest integer.
    a, b = inst.coords[0], inst.coords[1]
    assert inst.distance(0, 1) == float(np.floor(np.hypot(*(a - b)) + 0.5))


def test_numpy_arrays_build_the_same_instance_as_the_file():
    inst = nrr.read_vrp(DATA / "A-n32-k5.vrp")
    coords, demands = inst.coords, inst.demands
    same = nrr.Instance(coords, demands, inst.capacity)
    assert same.num_customers == inst.num_customers
    assert all(same.distance(0, c) == inst.distance(0, c) for c in range(32))
    # Lists, float32 and integer-valued float demands are converted; the result is the same.
    listed = nrr.Instance(coords.astype(np.float32).tolist(), demands.astype(float), inst.capacity)
    assert np.array_equal(listed.demands, demands)
    a = nrr.solve(inst, iterations=3, time=600, seed=2)
    b = nrr.solve(same, iterations=3, time=600, seed=2)
    assert a.routes == b.routes and a.cost == b.cost


def test_the_depot_row_becomes_node_zero():
    coords = np.array([[5.0, 5.0], [0.0, 0.0], [10.0, 10.0]])
    inst = nrr.Instance(coords, [3, 0, 4], capacity=10, depot=1, rounding="exact")
    assert np.array_equal(inst.coords[0], [0.0, 0.0])
    assert list(inst.demands) == [0, 3, 4]
    assert inst.distance(0, 2) == pytest.approx(np.hypot(10, 10))


def test_vrplib_dictionary():
    vrplib = pytest.importorskip("vrplib")
    data = vrplib.read_instance(str(DATA / "X-n101-k25.vrp"))
    from_dict = nrr.Instance.from_vrplib(data)
    from_file = nrr.read_vrp(DATA / "X-n101-k25.vrp")
    assert from_dict.name == "X-n101-k25"
    a = nrr.solve(data, iterations=2, time=600, seed=1)
    b = nrr.solve(from_file, iterations=2, time=600, seed=1)
    assert a.routes == b.routes
    assert from_dict.num_customers == 100


@pytest.mark.parametrize(
    "coords, demands, capacity, message",
    [
        ([[0, 0], [1, 1]], [0, 11], 10, "customer 1 has demand 11, more than the capacity 10"),
        ([[0, 0], [1, 1]], [0, 1, 2], 10, "2 coordinates but 3 demands"),
        ([[0, 0], [1, 1]], [0, 1.5], 10, "demands[1] is 1.5"),
        ([[0, 0], [1, 1]], [0, -1], 10, "demands[1] is -1"),
        ([[0, 0, 0], [1, 1, 1]], [0, 1], 10, "expected (nodes, 2)"),
        ([[0, 0], [np.nan, 1]], [0, 1], 10, "node 1 has a non-finite coordinate"),
        ([[0, 0]], [0], 10, "no customers"),
        ([[0, 0], [1, 1]], [0, 1], 0, "capacity is 0"),
        ([[0, 0], [1, 1]], [0, 1], -5, "capacity is -5"),
    ],
)
def test_bad_arrays_are_value_errors(coords, demands, capacity, message):
    with pytest.raises(ValueError, match=None) as err:
        nrr.Instance(np.asarray(coords, dtype=float), demands, capacity)
    assert message in str(err.value)


def test_a_bad_file_gives_the_clis_message(tmp_path, nrr_bin):
    bad = tmp_path / "bad.vrp"
    text = (DATA / "A-n32-k5.vrp").read_text().replace("CAPACITY : 100", "CAPACITY : lots")
    bad.write_text(text)
    with pytest.raises(ValueError) as err:
        nrr.read_vrp(bad)
    cli = run_cli(nrr_bin, "solve", str(bad), "--iterations", "1")
    assert cli.returncode != 0
    assert cli.stderr.strip() == f"error: {err.value}"
    assert "CAPACITY" in str(err.value) and str(bad) in str(err.value)
    missing = tmp_path / "missing.vrp"
    with pytest.raises(ValueError, match="missing.vrp"):
        nrr.read_vrp(missing)
