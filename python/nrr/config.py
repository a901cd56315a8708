"""The solver's configurations: the presets (``nrr config show NAME``) as TOML or dictionaries.

    >>> import nrr
    >>> nrr.config.presets()
    ['savings', 'sweep', 'rr', 'nrr-heuristic', 'nrr']
    >>> cfg = nrr.config.get("nrr-heuristic", set=["search.selector.max=8"])
    >>> result = nrr.solve("data/A-n32-k5.vrp", config=cfg, iterations=5)
"""
from __future__ import annotations

import json
from typing import Iterable, List, Optional

from . import _nrr

__all__ = ["check", "get", "presets", "show"]


def presets() -> List[str]:
    """The preset names (the ``method`` values of ``nrr.solve``)."""
    return list(_nrr.config_presets())


def show(name: str, set: Optional[Iterable[str]] = None) -> str:
    """The preset ``name`` as TOML, changed by ``set`` (``"KEY=VALUE"`` strings): what
    ``nrr config show NAME --set ...`` prints and ``nrr solve --config`` reads."""
    return _nrr.config_show(name, list(set or []))


def get(name: str, set: Optional[Iterable[str]] = None) -> dict:
    """The preset ``name`` as a dictionary (``solve(config=...)`` takes it), changed by
    ``set``."""
    return json.loads(_nrr.config_json(name, list(set or [])))


def check(text: str) -> str:
    """A TOML configuration with every default filled in (``nrr config check``); a
    ``ValueError`` names a bad key or value."""
    return _nrr.config_check(text)
