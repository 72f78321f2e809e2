"""Per-experiment figures from stored rows, and the `--json` summary of a run.

The JSON layout is stable (docs/experiments.md; schema in
docs/experiment-summary.schema.json): a field is only ever added, never renamed or
removed, and `schema` changes when one is.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from .registry import Experiment, Variant
from .stats import compatible, median, wilson
from .store import Row


def fmt_rate(r: float | None) -> str:
    """A success rate as a percentage, '–' when there were no trials (tables of report and ablate)."""
    return "–" if r is None else f"{r:.0%}"


SCHEMA = "herbertc-experiment-summary/1"


@dataclass
class Figures:
    """k of n with its Wilson 95% interval, the medians of the measures, and the paper's
    figure beside it."""

    exp: Experiment
    variant: Variant
    rows: list[Row]
    ran: int = 0

    @property
    def trials(self) -> int:
        return len(self.rows)

    @property
    def successes(self) -> int:
        return sum(r.success for r in self.rows)

    @property
    def rate(self) -> float | None:
        return self.successes / self.trials if self.trials else None

    @property
    def ci95(self) -> tuple[float, float]:
        return wilson(self.successes, self.trials)

    def medians(self) -> dict[str, float | None]:
        names = list(dict.fromkeys(k for r in self.rows for k in r.measures))
        return {k: median(r.measures.get(k) for r in self.rows) for k in names}

    def compatibility(self) -> tuple[bool, float] | None:
        """(compatible, Fisher p) against the paper's k of n; None when the paper gives no count."""
        p = self.exp.paper
        if p.successes is None or not p.trials or not self.trials:
            return None
        return compatible(p.successes, p.trials, self.successes, self.trials)

    def as_json(self) -> dict:
        lo, hi = self.ci95
        comp = self.compatibility()
        return {"trials": self.trials, "successes": self.successes, "rate": self.rate, "ci95": [lo, hi],
                "ran": self.ran, "measures": self.medians(),
                "compatible": None if comp is None else comp[0], "fisher_p": None if comp is None else comp[1]}


def variant_json(v: Variant) -> dict:
    return {"params": dict(v.params), "kill": list(v.kill), "disable_level": list(v.disable_level),
            "seconds": v.seconds}


def summary(figs: Sequence[Figures], interrupted: bool = False) -> dict:
    """{"experiments": {NAME: {trials, successes, rate, ci95, ran, paper, measures, ...,
    "variants": [...]}}}: the top-level figures pool every variant the command ran (one,
    unless it was a sweep or an ablation); `variants` has each on its own."""
    out: dict = {}
    for f in figs:
        e = out.setdefault(f.exp.name, {"title": f.exp.title, "paper": f.exp.paper.as_json(),
                                        "main_measure": f.exp.main_measure, "variants": []})
        e["variants"].append({"variant": variant_json(f.variant), **f.as_json()})
    for name, e in out.items():
        mine = [f for f in figs if f.exp.name == name]
        pooled = Figures(mine[0].exp, Variant(), [r for f in mine for r in f.rows], sum(f.ran for f in mine))
        e.update({k: v for k, v in pooled.as_json().items()})
    ordered = {name: {k: e[k] for k in ("title", "trials", "successes", "rate", "ci95", "ran", "paper", "measures",
                                        "main_measure", "compatible", "fisher_p", "variants")}
               for name, e in out.items()}
    return {"schema": SCHEMA, "interrupted": interrupted, "experiments": ordered}


def write_json(path: str | Path, data: dict) -> None:
    from herbertc.outputs import atomic_write
    atomic_write(path, json.dumps(data, indent=2) + "\n")
