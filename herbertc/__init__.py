"""herbertc: compiler and simulator for Connell's colony architecture.

The public, stable Python API is what this module exports (``__all__``)::

    import herbertc
    hand = herbertc.load("circuits/hand.hb")
    run = hand.simulate("circuits/stimuli/hand-grasp.toml")
    run["hand"], run.labels("hand"), run.winner("hand")

Everything else (herbertc.ir, herbertc.passes, herbertc.runtime, ...) is internal and may
change.  docs/api.md is the guide.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

from .api import Circuit, load  # noqa: E402  (after __version__: modules below import it)
from .errors import CircuitError, Note, Problem, UsageError, UserError  # noqa: E402

if TYPE_CHECKING:
    from .diagram.figure import Diagram
    from .info import ActuatorInfo, CircuitInfo, LevelInfo, ModuleInfo, ParamInfo, SensorInfo
    from .run import Run, WorldRun

__all__ = ["load", "Circuit", "Run", "WorldRun", "Diagram", "CircuitError", "Problem", "Note", "UserError", "UsageError",
           "CircuitInfo", "LevelInfo", "ModuleInfo", "SensorInfo", "ActuatorInfo", "ParamInfo", "__version__"]

_LAZY = {"Run": "run", "WorldRun": "run", "Diagram": "diagram.figure", "CircuitInfo": "info", "LevelInfo": "info",
         "ModuleInfo": "info", "SensorInfo": "info", "ActuatorInfo": "info", "ParamInfo": "info"}


def __getattr__(name: str) -> Any:  # numpy and the IR load on first use, not on `herbertc --help`
    mod = _LAZY.get(name)
    if mod is None:
        raise AttributeError(f"module 'herbertc' has no attribute '{name}'")
    import importlib
    return getattr(importlib.import_module(f"{__name__}.{mod}"), name)


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
