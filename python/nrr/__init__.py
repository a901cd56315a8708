"""Neural Ruin Recreate: a large-scale CVRP solver whose strategies can be written in Python.

    >>> import nrr
    >>> inst = nrr.read_vrp("data/A-n32-k5.vrp")
    >>> result = nrr.solve(inst, time=5, seed=1)
    >>> result.cost, len(result.routes)

The engine is the Rust workspace's (`nrr-core`, `nrr-heuristics`, `nrr-config`); this package
holds it as `nrr._nrr` and runs it with the GIL released. `docs/python.md` in the repository
is the guide: instances from files, NumPy arrays and `vrplib`, presets and configurations,
scorers, recreates and callbacks written in Python.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Mapping, Optional, Sequence, Union

import numpy as np

from . import config
from ._nrr import (
    NODE_FEATURES,
    SG_FEATURES,
    Instance,
    State,
    SubGraphs,
    SubProblem,
    __version__,
)
from ._nrr import read_vrp as _read_vrp
from ._nrr import solve as _solve

__all__ = [
    "Instance",
    "NODE_FEATURES",
    "Result",
    "SG_FEATURES",
    "State",
    "SubGraphs",
    "SubProblem",
    "config",
    "read_vrp",
    "solve",
    "__version__",
]

PathLike = Union[str, "os.PathLike[str]"]


def read_vrp(path: PathLike) -> Instance:
    """Reads a CVRPLIB ``.vrp`` file (EUC_2D or EXPLICIT). A bad file raises ``ValueError``
    naming the file, the line and the field, with the message the ``nrr`` binary prints."""
    return _read_vrp(os.fspath(path))


def _as_instance(instance: Union[Instance, PathLike, Mapping[str, Any]]) -> Instance:
    if isinstance(instance, Instance):
        return instance
    if isinstance(instance, Mapping):
        return Instance.from_vrplib(dict(instance))
    if isinstance(instance, (str, os.PathLike)):
        return read_vrp(instance)
    raise TypeError(
        "instance must be an nrr.Instance, a path to a .vrp file or a vrplib dictionary, "
        f"not {type(instance).__name__}"
    )


@dataclass(frozen=True)
class Result:
    """The outcome of :func:`solve`."""

    cost: float
    """The best solution's cost, recomputed from the instance."""
    routes: list
    """The best solution: one list of customers per route, numbered 1..n as in a CVRPLIB
    ``.sol`` file (node 0, the depot, is left out)."""
    initial_cost: float
    """The cost of the first solution."""
    trajectory: np.ndarray
    """``(points, 2)``: seconds since the run started and the best cost, at each new best."""
    stats: dict
    """Counters and times: ``iterations``, ``accepted``, ``improvements``, ``restarts``,
    ``subgraphs_recreated``, seconds per stage (``init_seconds``, ``subgraphs_seconds``,
    ``score_seconds``, ``select_seconds``, ``recreate_seconds``, ``accept_seconds``),
    ``setup_seconds`` (neighbour lists), ``seconds`` (the whole call), ``threads`` and
    ``interrupted`` (stopped by Ctrl-C)."""
    config: dict
    """The effective configuration (what ``solve(config=...)`` takes back)."""
    method: str
    """The preset's name, the configuration file's stem, or ``"config"``."""
    seed: int
    """The seed of the run."""

    @property
    def iterations(self) -> int:
        """Iterations done."""
        return self.stats["iterations"]

    @property
    def interrupted(self) -> bool:
        """Whether Ctrl-C (``KeyboardInterrupt``) ended the run early."""
        return self.stats["interrupted"]


def _progress_bar() -> Callable[[dict], None]:
    try:
        from tqdm.auto import tqdm
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("progress=True needs tqdm (pip install tqdm)") from e
    bar = tqdm(total=1000, unit="‰", bar_format="{l_bar}{bar}| {elapsed}<{remaining} {postfix}")

    def update(event: dict) -> None:
        kind = event["kind"]
        if kind in ("started", "new_best"):
            bar.set_postfix_str(f"best {event['cost']:.0f}", refresh=False)
        elif kind == "iteration":
            bar.update(int(event["progress"] * 1000) - bar.n)  # redrawn at tqdm's own pace
        elif kind == "done":
            bar.update(bar.total - bar.n)
            bar.close()

    return update


def solve(
    instance: Union[Instance, PathLike, Mapping[str, Any]],
    method: Optional[str] = None,
    time: Optional[float] = 10.0,
    seed: int = 1,
    iterations: Optional[int] = None,
    config: Union[None, Mapping[str, Any], PathLike] = None,
    scorer: Any = None,
    recreate: Any = None,
    callback: Optional[Callable[[dict], None]] = None,
    progress: bool = False,
    threads: Optional[int] = None,
    set: Optional[Union[Mapping[str, Any], Iterable[str]]] = None,
    backend: Optional[str] = None,
    ort_lib: Optional[PathLike] = None,
) -> Result:
    """Solves ``instance`` and returns the best solution found.

    ``instance``: an :class:`Instance`, a ``.vrp`` path or a ``vrplib.read_instance``
    dictionary. ``method``: a preset (``nrr.config.presets()``; default ``nrr-heuristic``);
    ``config`` instead: a configuration as a dictionary (``Result.config``,
    ``nrr.config.get``) or a TOML file (``nrr config show`` writes one). ``set``: keys changed
    after that, as ``nrr solve --set`` does (a mapping ``{"search.selector.max": 8}`` or
    ``"KEY=VALUE"`` strings).

    The run stops at ``time`` seconds (counted from this call, as ``nrr solve --time``
    counts from the command's start), after ``iterations`` iterations, or at Ctrl-C, whichever
    comes first; Ctrl-C (``KeyboardInterrupt``) returns the best solution so far with
    ``Result.interrupted`` set (and is raised where no complete solution exists yet). The same seed and iteration budget give the same routes as
    ``nrr solve --iterations N --seed S`` (with a ``time`` long enough not to stop it first),
    with any number of ``threads`` (default: all cores; ``RAYON_NUM_THREADS`` is honoured).

    ``scorer``: an object with ``score(state, subgraphs) -> sequence of floats`` (one per SG,
    higher = rebuild first) replacing the configuration's scorer; with ``needs_features =
    True`` its ``subgraphs`` carry the NSF's inputs (``features``, ``members``, ``mask``).
    A scorer with ``observe(indices, gains)`` is told, after every call, which of its SGs were
    recreated (indices into that call's ``subgraphs``) and what each recreation gained (cost
    before less after), before the engine accepts or rejects the step.
    ``recreate``: an object with ``recreate(subproblems) -> list of routes per sub-problem``
    (routes as lists of the sub-problem's customers 1..m) replacing the configuration's
    recreate; the engine checks every solution it returns. An exception raised in either, or
    in ``callback``, ends the run and is raised here.

    ``callback``: called with one dictionary per event (``kind`` is ``started``,
    ``new_best``, ``iteration`` or ``restart``). ``progress=True`` shows a ``tqdm`` bar.
    ``backend``/``ort_lib``: the inference backend of learned parts (``tract``, built in, or
    ``onnxruntime`` with the library of the PyPI wheel).
    """
    inst = _as_instance(instance)
    config_json = config_file = None
    if isinstance(config, Mapping):
        config_json = json.dumps(config)
    elif config is not None:
        config_file = os.fspath(config)
    if isinstance(set, Mapping):
        assignments = [f"{k}={_toml_value(v)}" for k, v in set.items()]
    else:
        assignments = [str(a) for a in (set or [])]
    callbacks = [c for c in (callback, _progress_bar() if progress else None) if c]

    def dispatch(event: dict) -> None:
        for c in callbacks:
            c(event)

    try:
        out = _solve(
            inst,
            method=method,
            config_json=config_json,
            config_file=config_file,
            set=assignments,
            time=None if time is None else float(time),
            iterations=iterations,
            seed=seed,
            threads=threads,
            backend=backend,
            ort_lib=None if ort_lib is None else os.fspath(ort_lib),
            scorer=scorer,
            recreate=recreate,
            callback=dispatch if callbacks else None,
        )
    finally:
        if progress:
            callbacks[-1]({"kind": "done"})
    return Result(
        cost=out["cost"],
        routes=out["routes"],
        initial_cost=out["initial_cost"],
        trajectory=out["trajectory"],
        stats=out["stats"],
        config=json.loads(out["config_json"]),
        method=out["method"],
        seed=out["seed"],
    )


def _toml_value(value: Any) -> str:
    """A Python value as the TOML literal ``--set`` takes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, Sequence):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot set a configuration key to {value!r}")
