"""The simulated robot and its office (installed as herbertc.world).

``herbertc.world.load_scenario(path, seed=None)`` reads and checks a scenario file
(world/scenarios/, docs/world.md); the rest of the package is internal.
"""
from __future__ import annotations

from typing import Any

__all__ = ["load_scenario"]


def __getattr__(name: str) -> Any:  # pymunk and the geometry load on first use
    if name == "load_scenario":
        from .scenario import load_scenario
        return load_scenario
    raise AttributeError(f"module 'herbertc.world' has no attribute '{name}'")
