"""Runs: parity with the `nrr` binary, configurations, callbacks, Ctrl-C, threads, errors."""
from __future__ import annotations

import _thread
import signal
import threading
import time as clock

import numpy as np
import pytest

import nrr
from conftest import DATA, check_solution, parse_sol, run_cli


def test_same_seed_and_iterations_give_the_clis_routes(tmp_path, nrr_bin):
    path = DATA / "X-n101-k25.vrp"
    out = tmp_path / "cli.sol"
    cli = run_cli(
        nrr_bin, "solve", str(path), "--iterations", "6", "--time", "600", "--seed", "3",
        "--out", str(out),
    )
    assert cli.returncode == 0, cli.stderr
    result = nrr.solve(path, iterations=6, time=600, seed=3)
    assert result.routes == parse_sol(out.read_text())
    assert result.iterations == 6
    check_solution(nrr.read_vrp(path), result.routes, result.cost)
    # One thread (nrr-heuristic anneals the whole instance there): the CLI's routes on one.
    one = tmp_path / "one.sol"
    cli = run_cli(
        nrr_bin, "solve", str(path), "--iterations", "6", "--time", "600", "--seed", "3",
        "--out", str(one), env={"RAYON_NUM_THREADS": "1"},
    )
    assert cli.returncode == 0, cli.stderr
    single = nrr.solve(path, iterations=6, time=600, seed=3, threads=1)
    assert single.routes == parse_sol(one.read_text())
    check_solution(nrr.read_vrp(path), single.routes, single.cost)


def test_a_method_without_a_one_thread_rule_gives_the_same_routes_on_any_thread_count():
    path = DATA / "X-n101-k25.vrp"
    runs = [
        nrr.solve(path, method="rr", set={"search.recreate.kind": "sisr"}, iterations=6,
                  time=600, seed=3, threads=t).routes
        for t in (1, 2, 3)
    ]
    assert runs[0] == runs[1] == runs[2]


def test_a_changed_key_gives_the_clis_routes_too(tmp_path, nrr_bin):
    path = DATA / "A-n32-k5.vrp"
    out = tmp_path / "cli.sol"
    cli = run_cli(
        nrr_bin, "solve", str(path), "--method", "rr", "--set", "search.selector.count=2",
        "--iterations", "4", "--time", "600", "--out", str(out),
    )
    assert cli.returncode == 0, cli.stderr
    result = nrr.solve(path, method="rr", set={"search.selector.count": 2}, iterations=4, time=600)
    assert result.routes == parse_sol(out.read_text())
    assert result.method == "rr"


def test_the_effective_configuration_round_trips(tmp_path):
    path = DATA / "A-n32-k5.vrp"
    first = nrr.solve(path, iterations=4, time=600, seed=5)
    assert first.config == nrr.config.get("nrr-heuristic")
    again = nrr.solve(path, config=first.config, iterations=4, time=600, seed=5)
    assert again.routes == first.routes
    toml = tmp_path / "mine.toml"
    toml.write_text(nrr.config.show("nrr-heuristic"))
    from_file = nrr.solve(path, config=toml, iterations=4, time=600, seed=5)
    assert from_file.routes == first.routes and from_file.method == "mine"
    assert "[search.recreate]" in nrr.config.show("nrr-heuristic")
    assert nrr.config.presets() == ["savings", "sweep", "rr", "nrr-heuristic", "nrr"]
    assert nrr.config.check(nrr.config.show("rr")) == nrr.config.show("rr")


def test_construction_methods_run_without_a_loop():
    result = nrr.solve(DATA / "A-n32-k5.vrp", method="savings")
    assert result.iterations == 0
    check_solution(nrr.read_vrp(DATA / "A-n32-k5.vrp"), result.routes, result.cost)


def test_callback_sees_the_events_and_the_trajectory_matches():
    events = []
    result = nrr.solve(DATA / "X-n101-k25.vrp", iterations=8, time=600, callback=events.append)
    kinds = [e["kind"] for e in events]
    assert kinds[0] == "started" and kinds.count("iteration") == 8
    bests = [e["cost"] for e in events if e["kind"] in ("started", "new_best")]
    assert result.trajectory.shape == (len(bests), 2)
    assert np.array_equal(result.trajectory[:, 1], bests)
    assert result.trajectory[-1, 1] == result.cost


def test_keyboard_interrupt_returns_the_best_solution():
    path = DATA / "X-n101-k25.vrp"
    # Python leaves SIGINT ignored when it starts with it ignored (a job started with `&` from a
    # script), and then `interrupt_main` does nothing: the test installs the usual handler.
    inherited = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        timer = threading.Timer(1.5, _thread.interrupt_main)
        timer.start()
        started = clock.monotonic()
        result = nrr.solve(path, time=120)
        timer.join()
    finally:
        signal.signal(signal.SIGINT, inherited)
    assert clock.monotonic() - started < 30
    assert result.interrupted
    check_solution(nrr.read_vrp(path), result.routes, result.cost)


def test_the_gil_is_released_while_the_engine_runs():
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(1)
            clock.sleep(0.01)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        nrr.solve(DATA / "X-n101-k25.vrp", time=1.5)
    finally:
        done.set()
        ticker.join()
    assert len(ticks) > 50


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"method": "fastest"}, "fastest"),
        ({"time": 0}, "time must be a positive number of seconds"),
        ({"time": None, "iterations": None}, "give time or iterations"),
        ({"set": ["search.selector.nope=1"]}, "search.selector.nope=1"),
        ({"method": "rr", "config": {"init": {}}}, "give one of method, config"),
        ({"config": {"init": {"construction": {"kind": "magic"}}}}, "magic"),
        ({"method": "savings", "scorer": object()}, "loop methods only"),
        ({"method": "rr", "backend": "tract"}, "apply to the learned parts"),
        ({"threads": 0}, "threads must be at least 1"),
    ],
)
def test_bad_arguments_are_value_errors(kwargs, message):
    with pytest.raises(ValueError) as err:
        nrr.solve(DATA / "A-n32-k5.vrp", **({"iterations": 1} | kwargs))
    assert message in str(err.value)


def test_an_unknown_preset_gives_the_clis_message(nrr_bin):
    with pytest.raises(ValueError) as err:
        nrr.solve(DATA / "A-n32-k5.vrp", method="fastest")
    cli = run_cli(nrr_bin, "config", "show", "fastest")
    assert str(err.value) in cli.stderr


def test_a_shipped_model_is_found_by_name(tmp_path, monkeypatch):
    monkeypatch.delenv("NRR_MODELS", raising=False)
    nsf = ["search.scorer.kind=nsf"]  # the shipped nsf-sisr, by name
    result = nrr.solve(DATA / "A-n32-k5.vrp", set=nsf, iterations=2, time=600)
    assert result.config["search"]["scorer"]["model"] == "nsf-sisr"
    monkeypatch.setenv("NRR_MODELS", str(tmp_path))
    with pytest.raises(ValueError) as err:
        nrr.solve(DATA / "A-n32-k5.vrp", set=nsf, iterations=2, time=600)
    assert "only NRR_MODELS, which is set" in str(err.value) and str(tmp_path) in str(err.value)
