"""Graceful degradation, quantified: an experiment with each module switched off and with
each level disabled (§2.3's per-board shutdown switch).

"If a single agent fails the robot continues to function, albeit at a lower level of
competence" — the table gives the success rate and the main measure per variant, beside
the intact circuit's.
"""
from __future__ import annotations

from dataclasses import dataclass

from . import registry, trial
from .registry import Variant
from .summary import Figures, fmt_rate


def variants(name: str, kill_each: bool, disable_each_level: bool, seconds: float | None = None) -> list[Variant]:
    """The intact circuit first, then one variant per module and/or per level."""
    exp = registry.get(name)
    c = trial.compile_circuit(str(registry.circuit_path(exp)), ())
    out = [Variant.make(seconds=seconds)]
    if kill_each:
        out += [Variant.make(kill=[m], seconds=seconds) for m in trial.kill_names(c)]
    if disable_each_level:
        out += [Variant.make(disable_level=[lv], seconds=seconds) for lv in c.levels]
    return out


def _what(v: Variant) -> str:
    if v.kill:
        return f"{', '.join(v.kill)} killed"
    if v.disable_level:
        return f"level {', '.join(v.disable_level)} disabled"
    return "intact"


@dataclass
class Table:
    figs: list[Figures]

    def rows(self) -> list[tuple[str, str, str, str, str]]:
        base = self.figs[0]
        main = base.exp.main_measure
        b = base.medians().get(main)
        out = []
        for f in self.figs:
            lo, hi = f.ci95
            m = f.medians().get(main)
            delta = "" if f is base or m is None or b is None else f"{m - b:+.3g}"
            out.append((_what(f.variant), f"{f.successes}/{f.trials}", f"{fmt_rate(f.rate)} ({lo:.0%}–{hi:.0%})",
                        "–" if m is None else f"{m:.3g}", delta))
        return out

    def header(self) -> tuple[str, ...]:
        main = self.figs[0].exp.main_measure
        return ("variant", "successes", "rate (95% CI)", f"median {main}", "change")

    def text(self) -> str:
        rows = [self.header()] + self.rows()
        w = [max(len(r[k]) for r in rows) for k in range(5)]
        return "\n".join("  ".join(c.ljust(w[k]) for k, c in enumerate(r)).rstrip() for r in rows)

    def markdown(self) -> str:
        exp = self.figs[0].exp
        lines = [f"### Ablation: {exp.name} ({exp.title})", "",
                 "| " + " | ".join(self.header()) + " |", "|---|---:|---:|---:|---:|"]
        lines += ["| " + " | ".join(r) + " |" for r in self.rows()]
        return "\n".join(lines) + "\n"

    def chart(self, path: str) -> None:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        labels = [_what(f.variant) for f in self.figs]
        rates = [f.rate or 0.0 for f in self.figs]
        err = error_bars(rates, [f.ci95 for f in self.figs])
        fig, ax = plt.subplots(figsize=(7, 0.35 * len(labels) + 1.2))
        colours = ["tab:green" if i == 0 else "tab:blue" if f.variant.kill else "tab:orange"
                   for i, f in enumerate(self.figs)]
        ax.barh(range(len(labels)), rates, xerr=err, color=colours, capsize=2)
        ax.set_yticks(range(len(labels)), labels, fontsize=8)
        ax.invert_yaxis()
        ax.set_xlim(0, 1)
        ax.set_xlabel("success rate (Wilson 95% interval)")
        exp = self.figs[0].exp
        counts = sorted({f.trials for f in self.figs})
        n = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]}–{counts[-1]}"
        ax.set_title(f"{exp.name}: each module / level switched off ({n} trials per variant)", fontsize=9)
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)


def error_bars(rates: list[float], intervals: list[tuple[float, float]]) -> list[list[float]]:
    """matplotlib's [below, above] error lengths (never negative: rounding puts 1.0 a hair
    above a Wilson upper bound of 1)."""
    return [[max(0.0, r - lo) for r, (lo, _) in zip(rates, intervals)],
            [max(0.0, hi - r) for r, (_, hi) in zip(rates, intervals)]]


def table(figs: list[Figures]) -> Table:
    return Table(figs)
