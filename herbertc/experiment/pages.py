"""One HTML replay page (herbertc/viewer) per trial, linked from `herbertc experiment
report`.

A trial stores its measures and its trajectory's SHA-256, not every wire of every tick
(a 20-trial campaign would keep gigabytes).  A page is made by running the trial again
-- same seed, same code version, so the same run -- with every wire kept, and the
replay's trajectory hash is checked against the stored one: a page is only linked when
it shows the very run the table counts.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the CLI imports WHICH at start-up: keep this module light
    from .registry import Experiment, Variant
    from .store import Row

WHICH = ("none", "key", "all")
"""--pages: no pages; the worst and a typical trial's; every trial's."""


@dataclass(frozen=True)
class Page:
    path: Path | None  # None: not made (see why)
    why: str = ""


def page_name(exp: "Experiment", row: "Row") -> str:
    return f"{exp.name}-{row.seed:010d}.html"


def trial_page(exp: "Experiment", row: "Row", variant: "Variant", out_dir: Path) -> Page:
    """Replay `row` (a stored trial of `exp`'s `variant`) and write its page to out_dir."""
    from herbertc.viewer import write_run_page

    from . import trial
    from .runner import default_backend
    if exp.trial is not None:
        return Page(None, "a custom trial (no world run to replay)")
    backend = row.backend if row.backend != "c" else default_backend()
    rep = trial.replay(exp, row.seed, variant, backend)
    if row.trajectory_sha256 and rep.trajectory_sha256 != row.trajectory_sha256:
        return Page(None, f"the replay's trajectory differs from the stored trial's "
                          f"({rep.trajectory_sha256[:12]} vs {row.trajectory_sha256[:12]})")
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / page_name(exp, row)
    title = f"{exp.name} trial {row.trial} (seed {row.seed}): {'success' if row.success else 'failure'}"
    write_run_page(path, rep.circuit, rep.controller.columns, rep.controller.rows, title, rep.scenario,
                   rep.result, rep.result.robot)
    return Page(path)
