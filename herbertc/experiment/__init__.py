"""`herbertc experiment`: the report's experiments as a registry of seeded trials.

One module per job: `registry` (what an experiment is, and the entries), `seeding` (a
trial's seed from (S, NAME, i)), `trial` (one trial, worker side), `store` (SQLite
results), `runner` (local process pool or Dask), `stats` (Wilson intervals, Fisher's
test), `summary` (the `--json` summary), `report` (HTML and markdown), `ablate`
(kill-each / disable-each-level), `sweep` (`-P` ranges and TOML grids), `api` (`run`
from Python), `cli`.

From Python, the same code path as `herbertc experiment run`::

    results = herbertc.experiment.run("course", trials=4, seconds=60)
    results["course"].rate
"""
from __future__ import annotations

from typing import Any


def run(*args: Any, **kwargs: Any):
    """Run seeded trials of registered experiments: :func:`herbertc.experiment.api.run`."""
    from .api import run as _run
    return _run(*args, **kwargs)


def names() -> list[str]:
    """The registered experiments (``herbertc experiment list``)."""
    from .registry import names as _names
    return _names()
