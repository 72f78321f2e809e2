"""`herbertc.experiment.run(...)`: the report's experiments from Python, the same code path
as `herbertc experiment run` (which calls `execute` below)."""
from __future__ import annotations

import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Mapping, Sequence

from .registry import Variant
from .summary import Figures


@dataclass
class Results:
    """The figures of every (experiment, variant) run: successes, rate, Wilson interval,
    the paper's figure and the medians of the measures (``Figures``)."""

    figures: list[Figures]
    interrupted: bool = False
    planned: int = 0  # trials asked for (stored before, or run now)

    def summary(self) -> dict:
        """What ``herbertc experiment run --json`` writes (docs/experiments.md)."""
        from .summary import summary
        return summary(self.figures, self.interrupted)

    def __getitem__(self, name: str) -> Figures:
        """The first figures of experiment ``name``."""
        for f in self.figures:
            if f.exp.name == name:
                return f
        raise KeyError(name)


def grid(params: Mapping[str, object] | None = None, sweep: Mapping[str, Sequence[object]] | None = None,
         kill: Iterable[str] = (), disable_levels: Iterable[str] = (), seconds: float | None = None) -> list[Variant]:
    """The variants of one run: ``params`` fixed, every combination of the ``sweep`` values."""
    from itertools import product
    fixed = {str(k): str(v) for k, v in (params or {}).items()}
    axes = list((sweep or {}).items())
    points = [dict(fixed, **{k: str(v) for (k, _), v in zip(axes, combo)})
              for combo in product(*(list(vals) for _, vals in axes))] if axes else [fixed]
    return [Variant.make(p, tuple(kill), tuple(disable_levels), seconds) for p in points]


def run(names: str | Sequence[str], *, trials: int = 20, seed: int = 0, params: Mapping[str, object] | None = None,
        sweep: Mapping[str, Sequence[object]] | None = None, kill: Iterable[str] = (),
        disable_levels: Iterable[str] = (), seconds: float | None = None, store: str | Path | None = None,
        fresh: bool = False, workers: int | None = None, backend: str | None = None, quiet: bool = True) -> Results:
    """Run seeded trials of registered experiments (``herbertc experiment list`` names them).

    Args:
        names: one experiment or several.
        trials: trials per experiment and variant; trial i's world seed derives from
            (seed, NAME, i), so the same arguments give the same results.
        params: ``-P`` overrides (``{"avoid.hold": "1s"}``); ``sweep``: values to try per
            parameter (every combination is a variant).
        kill, disable_levels, seconds: as the command line's flags.
        store: an SQLite results store to reuse and extend (default: a temporary one,
            so nothing is kept).
        workers: local worker processes (default: one per core); 1 runs the trials in
            this process (more spawn processes, which re-import a script's main module:
            guard a script's code with ``if __name__ == "__main__":``).
        backend: "c" (default when a C compiler is there), "py" or "ref".

    Returns:
        The :class:`Results`.
    """
    from .runner import check_names
    names = [names] if isinstance(names, str) else list(names)
    check_names(names)
    variants = grid(params, sweep, kill, disable_levels, seconds)
    if store is not None:
        return execute(names, variants, trials=trials, seed=seed, store=str(store), fresh=fresh, workers=workers,
                       backend=backend, quiet=quiet, inline=workers == 1)
    with tempfile.TemporaryDirectory(prefix="herbertc-experiment-") as tmp:
        return execute(names, variants, trials=trials, seed=seed, store=str(Path(tmp) / "store.sqlite"),
                       files=False, workers=workers, backend=backend, quiet=quiet, inline=workers == 1)


def execute(names: Sequence[str], variants: Sequence[Variant], *, trials: int, seed: int, store: str,
            fresh: bool = False, files: bool = True, workers: int | None = None, scheduler: str | None = None,
            dask_local: int | None = None, backend: str | None = None, quiet: bool = False,
            inline: bool = False) -> Results:
    """Plan, run (only the trials missing from `store`), store; the figures.  `inline`:
    run the trials in this process (InlinePool) instead of a pool."""
    from . import runner
    from .store import Store
    backend = backend or runner.default_backend()
    with Store(store) as st:
        files_dir = str(Path(store).resolve().with_suffix(".files")) if files else None
        plans = runner.plan(st, names, list(variants), trials, seed, backend, fresh, files_dir)
        missing = sum(len(p.missing) for p in plans)
        outcome = runner.Outcome(plans)
        if missing:
            ex = InlinePool() if inline else runner.make_executor(workers, scheduler, dask_local)
            try:
                if not quiet:
                    print(f"{missing} trial(s) to run on {ex.describe()} "
                          f"({sum(len(p.wanted) for p in plans) - missing} already stored)", file=sys.stderr)
                outcome = runner.execute(plans, st, ex, quiet)
            finally:
                ex.close()
        figs = []
        for p in plans:
            have = {r.seed: r for r in st.rows(p.key)}
            figs.append(Figures(p.exp, p.variant, [have[s.seed] for s in p.wanted if s.seed in have], p.ran))
    return Results(figs, outcome.interrupted, sum(len(p.wanted) for p in plans))


class InlinePool:
    """The executor of one worker: every trial in this process, as it is submitted."""

    workers = 1

    def describe(self) -> str:
        return "this process"

    def submit(self, spec):
        from concurrent.futures import Future
        from .trial import execute
        f: Future = Future()
        try:
            f.set_result(execute(spec))
        except Exception as e:  # raised again by result(), as a pool's future would
            f.set_exception(e)
        return f

    @staticmethod
    def result(f) -> dict:
        return f.result()

    def wait_any(self, futures: set) -> tuple[set, set]:
        return set(futures), set()

    def cancel(self, futures: set) -> set:
        return set()

    def close(self) -> None:
        pass
