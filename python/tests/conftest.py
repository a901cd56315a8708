"""Shared fixtures: the repository's small instances and the `nrr` binary the parity tests
compare against (``$NRR_BIN``, else ``target/debug/nrr`` or ``target/release/nrr`` under
``$CARGO_TARGET_DIR`` or the repository's ``target/``; ``cargo test --workspace`` builds it)."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "data"


def parse_sol(text: str) -> list:
    """The routes of a CVRPLIB ``.sol`` text."""
    return [
        [int(c) for c in line.split(":", 1)[1].split()]
        for line in text.splitlines()
        if line.startswith("Route")
    ]


def check_solution(instance, routes, cost) -> None:
    """Independent feasibility and cost check: every customer once, loads within the
    capacity, the cost recomputed with the instance's own distances."""
    seen = sorted(c for r in routes for c in r)
    assert seen == list(range(1, instance.num_customers + 1))
    demands = instance.demands
    assert all(sum(int(demands[c]) for c in r) <= instance.capacity for r in routes)
    total = sum(
        sum(instance.distance(a, b) for a, b in zip([0] + r, r + [0])) for r in routes if r
    )
    assert total == pytest.approx(cost, abs=1e-6)


@pytest.fixture(scope="session")
def nrr_bin() -> Path:
    if "NRR_BIN" in os.environ:
        return Path(os.environ["NRR_BIN"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    for profile in ("debug", "release"):
        path = target / profile / "nrr"
        if path.is_file():
            return path
    pytest.fail(f"no nrr binary under {target} (build it with cargo build -p nrr-cli, or set NRR_BIN)")


def run_cli(
    nrr_bin: Path, *args: str, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess:
    """The binary with `args`; `env` is added to this process's environment."""
    full = None if env is None else {**os.environ, **env}
    return subprocess.run(
        [str(nrr_bin), *args], capture_output=True, text=True, timeout=600, env=full
    )
