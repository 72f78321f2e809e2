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


def hardware_trial(sync: Experiment, skew: int, baud: int, expire_tau: bool = False):
    """`sync`'s trial on boards at ±`skew`% and `baud` (expire_tau: HardwareConfig's)."""
    from .trial import OnBoards, on_boards, world_run
    boards = OnBoards(skew / 100, float(baud), expire_tau=expire_tau)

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
    # grope with the actuators' expiry stretched to the suppressors' time constant (not in
    # the seed: arm.hb's commands expire after one 10 ms tick, shorter than any packet)
    sync = registry._REGISTRY["grope"]
    for s in SKEWS:
        for b in BAUDS:
            register(replace(
                sync, name=f"grope-hw-s{s}-b{b}-tau", seeds_of="grope",
                title=f"{sync.title} — on boards, skew ±{s}%, {b} baud, commands held for the suppressors' time",
                trial=hardware_trial(sync, s, b, expire_tau=True),
                description=f"grope-hw-s{s}-b{b} with every actuator's expiry at least the hardware suppressors' "
                            "time constant (slightly longer than the interpacket time, §2.3), so a command lasts "
                            "until the next packet can come.  Not in the seed. " + sync.description))


_register()


# per base entry: the measure whose median a table cell shows beside the success rate
MEDIAN = {"course": "contacts", "door": "contacts", "grope": "parked_s", "collect": "grasps"}
VARIANTS = [f"-hw-s{s}-b{b}" for b in BAUDS for s in SKEWS]


def _label(suffix: str) -> str:
    s, b = suffix.removeprefix("-hw-s").removesuffix("-tau").split("-b")
    return f"±{s}%, {b} baud" + (", commands held τ" if suffix.endswith("-tau") else "")


def asynchrony_tables(store_path: str) -> str:
    """The tables of docs/multiprocessor.md from a results store: per scenario, success
    (k/n, Wilson 95%) and the median of its MEDIAN measure synchronously and on boards at
    each skew and baud rate; the course and grope with each board switched off; grope and
    collect on boards trial by trial beside the synchronous trial of the same seed, with
    collect's grasps and time per phase.  The newest code version's rows of each trial
    count; a section with no rows in the store is left out.
    `python -m herbertc.experiment.hardware STORE`."""
    from .stats import median, wilson
    from .registry import Variant
    from .store import Row, Store
    latest: dict[tuple[str, str, int], Row] = {}
    hashes: dict[tuple[str, str, int], set] = {}
    with Store(store_path) as st:
        for r in sorted(st.rows(), key=lambda r: r.finished_at):
            k = (r.experiment, r.params, r.seed)
            latest[k] = r
            hashes.setdefault(k, set()).add(r.trajectory_sha256)
    cells: dict[tuple[str, tuple], list] = {}
    for (exp, params, _), row in latest.items():
        cells.setdefault((exp, Variant.from_key(params).disable_level), []).append(row)
    for rows in cells.values():
        rows.sort(key=lambda r: (r.trial, r.seed))

    def base_of(exp: str) -> str:
        return exp.split("-hw-")[0]

    def cell(exp: str, off: tuple = ()) -> str:
        rows = cells.get((exp, off), [])
        if not rows:
            return "–"
        k, n = sum(r.success for r in rows), len(rows)
        lo, hi = wilson(k, n)
        med = median([r.measures.get(MEDIAN[base_of(exp)]) for r in rows])
        return f"{k}/{n} ({lo:.0%}–{hi:.0%}), {'–' if med is None else f'{med:g}'}"

    def has(base: str) -> bool:
        return any(base_of(e) == base for e, _ in cells)

    out = ["| scenario | synchronous | " + " | ".join(_label(v) for v in VARIANTS) + " |",
           "|---|---|" + "---|" * len(VARIANTS)]
    for base in BASES:
        if has(base):
            out.append(f"| {base} | {cell(base)} | " + " | ".join(cell(base + v) for v in VARIANTS) + " |")
        if base == "grope" and any(e.endswith("-tau") for e, _ in cells):
            out.append(f"| grope, commands held τ | {cell(base)} | "
                       + " | ".join(cell(base + v + "-tau") for v in VARIANTS) + " |")

    def reached(exp: str, off: tuple) -> str:
        rows = cells.get((exp, off), [])
        return f"{sum(corridor_reached(r.measures) for r in rows)}/{len(rows)}" if rows else "–"

    if any(base_of(e) == "course" and off for e, off in cells):
        out += ["", "| board switched off | course, synchronous | corridor reached | course on boards, ±20%, 300 baud "
                    "| corridor reached |", "|---|---|---|---|---|"]
    for off in ((), ("Stall",), ("Avoid",), ("Thigmo",)) if out[-1] == "|---|---|---|---|---|" else ():
        out.append(f"| {off[0] if off else '(none)'} | {cell('course', off)} | {reached('course', off)} "
                   f"| {cell('course-hw-s20-b300', off)} | {reached('course-hw-s20-b300', off)} |")
    grope_off = sorted({off for e, off in cells if base_of(e) == "grope" and off})
    if grope_off:
        def grasped(exp: str, off: tuple) -> str:
            rows = cells.get((exp, off), [])
            return f"{sum(bool(r.measures.get('grasped')) for r in rows)}/{len(rows)}" if rows else "–"
        out += ["", "| board switched off | grope, synchronous | grasped | grope on boards, ±20%, 300 baud | grasped |",
                "|---|---|---|---|---|"]
        for off in [(), *grope_off]:
            out.append(f"| {off[0] if off else '(none)'} | {cell('grope', off)} | {grasped('grope', off)} "
                       f"| {cell('grope-hw-s20-b300', off)} | {grasped('grope-hw-s20-b300', off)} |")
    for base in PAIRED:
        if not has(base):
            continue
        sync = {r.seed: r for r in cells.get((base, ()), [])}
        out += ["", f"| {base}: run | trials | " + ("retrieved | grasped | median parked_s | " if base == "grope" else
                                                   "delivered | grasps | " + " | ".join(
                                                       f"median {p}_s" for p in creature.PHASES) + " | ")
                + "same outcome as the synchronous trial of its seed |", "|---|---|---|---|" +
                ("---|---|" if base == "grope" else "---|" * len(creature.PHASES) + "---|")]
        for v in ["", *VARIANTS, *(v + "-tau" for v in VARIANTS)]:
            rows = cells.get((base + v, ()), [])
            if not rows:
                continue
            m = [r.measures for r in rows]
            if base == "grope":
                med = median([x["parked_s"] for x in m])
                what = (f"{sum(r.success for r in rows)} | {sum(bool(x['grasped']) for x in m)} | "
                        f"{'–' if med is None else f'{med:g} s'}")
            else:
                what = f"{sum(x['delivered'] for x in m)} | {sum(x['grasps'] for x in m)} | " + " | ".join(
                    f"{median([x[f'{p}_s'] for x in m]):g} s" for p in creature.PHASES)
            same = "–" if not v else _same(rows, sync, base)
            out.append(f"| {'synchronous' if not v else _label(v)} | {len(rows)} | {what} | {same} |")
    trials = len(hashes)
    differ = sorted(f"{k[0]} seed {k[2]}" for k, h in hashes.items() if len(h) > 1)
    out += ["", f"{trials} trials; " + (f"run again under a later code version with a different trajectory: "
                                        f"{', '.join(differ)}" if differ else
                                        "every trial run under several code versions had the same trajectory")]
    return "\n".join(out) + "\n"


def _same(rows, sync: dict, base: str) -> str:
    """Of the trials with a synchronous trial of the same seed: how many ended alike (grope:
    retrieved or not; collect: the same failure kind and number of grasps)."""
    pairs = [(r, sync[r.seed]) for r in rows if r.seed in sync]
    if not pairs:
        return "–"
    if base == "grope":
        same = sum(a.success == b.success for a, b in pairs)
    else:
        same = sum((a.measures["failure"], a.measures["grasps"]) == (b.measures["failure"], b.measures["grasps"])
                   for a, b in pairs)
    return f"{same}/{len(pairs)}"


if __name__ == "__main__":
    import sys
    sys.stdout.write(asynchrony_tables(sys.argv[1] if len(sys.argv) > 1 else "experiments.sqlite"))
