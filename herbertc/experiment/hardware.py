"""The experiments on the hardware of TR 1151 §2.3 (herbertc/hardware): course, door,
grope and collect with every level on its own board, clocks skewed up to 0, 10 or 20%
with random phase, links at 300 or 1200 baud.  Entry names: `course-hw-s20-b300`,
`grope-hw-s10-b1200` etc.  Each is its synchronous entry's trial, unchanged, run on the
boards (trial.on_boards): the same trial seed draws the world and the boards' clocks
(the clocks under their own component word, herbertc/hardware/sim.py).  With the C
backend (the runner's default) the boards run their per-board C firmware, the same
bytes as the reference boards.  --disable-level LEVEL is the board's shutdown switch.
Results: docs/multiprocessor.md."""
from __future__ import annotations

from dataclasses import replace

from . import arm, creature, navigation  # noqa: F401  (they register the synchronous entries)
from . import registry
from .navigation import corridor_reached
from .registry import Experiment, register

SKEWS = (0, 10, 20)
BAUDS = (300, 1200)
BASES = ("course", "door", "grope", "collect")
# grope's and collect's entries on boards draw their synchronous entry's seeds: trial i is
# the same world (the can's place, the start) on boards and on one tick.  The course's and
# the door's draw their own (their tables were measured so).
PAIRED = ("grope", "collect")


def hardware_trial(sync: Experiment, skew: int, baud: int):
    """`sync`'s trial on boards at ±`skew`% and `baud`."""
    from .trial import OnBoards, on_boards, world_run
    boards = OnBoards(skew / 100, float(baud))

    def trial(exp, seed, variant, backend, *index):
        with on_boards(boards, seed):
            return (sync.trial or world_run)(sync, seed, variant, backend, *index)
    return trial


def _register() -> None:
    for base in BASES:
        sync = registry._REGISTRY[base]  # registered by the modules imported above
        for s in SKEWS:
            for b in BAUDS:
                register(replace(
                    sync, name=f"{base}-hw-s{s}-b{b}", title=f"{sync.title} — on boards, skew ±{s}%, {b} baud",
                    trial=hardware_trial(sync, s, b), seeds_of=base if base in PAIRED else None,
                    description=f"{sync.name} with each level on its own board (§2.3): clocks within ±{s}% "
                                f"and random phase, serial links at {b} baud, hardware suppressors. "
                                + sync.description))


_register()


def asynchrony_tables(store_path: str) -> str:
    """The tables of docs/multiprocessor.md from a results store: per scenario, success
    (k/n, Wilson 95%) and median contacts synchronously and on boards at each skew and
    baud rate; then the course with each board switched off.  The newest code version's
    rows of each trial count.  `python -m herbertc.experiment.hardware STORE`."""
    from .stats import median, wilson
    from .registry import Variant
    from .store import Row, Store
    latest: dict[tuple[str, str, int], Row] = {}
    hashes: dict[tuple[str, str, int], set] = {}
    with Store(store_path) as st:
        for r in sorted(st.rows(), key=lambda r: r.finished_at):
            latest[(r.experiment, r.params, r.trial)] = r
            hashes.setdefault((r.experiment, r.params, r.trial), set()).add(r.trajectory_sha256)
    cells: dict[tuple[str, tuple], list] = {}
    for (exp, params, _), row in latest.items():
        cells.setdefault((exp, Variant.from_key(params).disable_level), []).append(row)

    def cell(exp: str, off: tuple = ()) -> str:
        rows = cells.get((exp, off), [])
        if not rows:
            return "–"
        k, n = sum(r.success for r in rows), len(rows)
        lo, hi = wilson(k, n)
        med = median([r.measures["contacts"] for r in rows])
        return f"{k}/{n} ({lo:.0%}–{hi:.0%}), {med:g}"

    out = ["| scenario | synchronous | " + " | ".join(f"±{s}%, {b} baud" for b in BAUDS for s in SKEWS) + " |",
           "|---|---|" + "---|" * (len(SKEWS) * len(BAUDS))]
    for base in ("course", "door"):
        out.append(f"| {base} | {cell(base)} | "
                   + " | ".join(cell(f"{base}-hw-s{s}-b{b}") for b in BAUDS for s in SKEWS) + " |")
    def reached(exp: str, off: tuple) -> str:
        rows = cells.get((exp, off), [])
        return f"{sum(corridor_reached(r.measures) for r in rows)}/{len(rows)}" if rows else "–"

    out += ["", "| board switched off | course, synchronous | corridor reached | course on boards, ±20%, 300 baud "
                "| corridor reached |", "|---|---|---|---|---|"]
    for off in ((), ("Stall",), ("Avoid",), ("Thigmo",)):
        out.append(f"| {off[0] if off else '(none)'} | {cell('course', off)} | {reached('course', off)} "
                   f"| {cell('course-hw-s20-b300', off)} | {reached('course-hw-s20-b300', off)} |")
    trials = len(hashes)
    differ = sorted(f"{k[0]} #{k[2]}" for k, h in hashes.items() if len(h) > 1)
    out += ["", f"{trials} trials; " + (f"run again under a later code version with a different trajectory: "
                                        f"{', '.join(differ)}" if differ else
                                        "every trial run under several code versions had the same trajectory")]
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    import sys
    sys.stdout.write(asynchrony_tables(sys.argv[1] if len(sys.argv) > 1 else "experiments.sqlite"))
