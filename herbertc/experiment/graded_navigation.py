"""Graded against switched navigation (TR 1151 §6.4; docs/graded.md, "Navigation"):
circuits/navigation_graded.hb and circuits/navigation.hb on the same worlds, with the
same measures as the navigation experiments (herbertc/experiment/navigation.py and
generated.py) and the smoothness of the turn command.

    python -m herbertc.experiment.graded_navigation [--seeds 20] [--layouts 10] [--plot OUT.svg]

prints the comparison table docs/graded.md quotes (markdown) and draws the turn command
over time for both circuits on one run.  Not an entry of the experiment registry: the
table is a one-off measurement of two circuits, not a claim of the report.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

CIRCUITS = {"switched": "circuits/navigation.hb", "graded": "circuits/navigation_graded.hb"}
TURN_COLUMNS = ("cmd_rotate", "cmd_steer")  # the switched actuator's words / the graded one's rate
WORDS = {"left": 1.0, "right": -1.0, "hold": 0.0}
HELD_OUT = 2  # the generated layouts' held-out base seed (tests/test_navigation_generated.py)


def turn_command(columns: list[str], rows: list[tuple]) -> np.ndarray:
    """The commanded turn per tick in [-1, 1], left positive: the switched left / right /
    hold as +1 / -1 / 0, the graded rate as sent (runtime/cosim.py writes it as +0.1234)."""
    i = next(columns.index(c) for c in TURN_COLUMNS if c in columns)
    return np.array([WORDS[v] if v in WORDS else float(v) for v in (row[i] for row in rows)])


def smoothness(u: np.ndarray, dt: float) -> dict:
    """turn_tv_per_s: total variation of the command per second (sum |du| / duration);
    reversals_per_min: sign changes between non-zero commands per minute; turning_frac:
    the fraction of ticks with a non-zero command."""
    span = max(len(u) * dt, dt)
    nz = u[u != 0]
    return {"turn_tv_per_s": float(np.abs(np.diff(u)).sum() / span),
            "reversals_per_min": float(np.count_nonzero(np.diff(np.sign(nz)) != 0) * 60 / span),
            "turning_frac": float(np.count_nonzero(u) / max(len(u), 1))}


@dataclass(frozen=True)
class Job:
    circuit: str  # a key of CIRCUITS
    world: str  # "course" | "door" | "generated"
    seed: int
    backend: str
    seconds: float | None = None


def run_job(job: Job) -> tuple:
    """(run, command, measures) of one circuit in one world."""
    from herbertc.runtime.cosim import run
    from herbertc.world.scenario import load_scenario

    from . import generated, navigation
    from .registry import scenarios_dir
    from .trial import _controller, pack_world_run
    ctl = _controller(CIRCUITS[job.circuit], (), frozenset(), job.backend)
    if job.world == "generated":
        sc = generated.layout(job.seed, 0.0)
    else:
        sc = load_scenario(scenarios_dir() / f"{job.world}.toml", job.seed)
    r = run(sc, ctl, duration=job.seconds or sc.duration, progress=False)
    w = pack_world_run(job.seed, sc, r)
    m = {"course": navigation.course_measures, "door": navigation.door_measures,
         "generated": lambda w: generated.measures_of(w, 0.0)}[job.world](w)
    u = turn_command(r.columns, r.rows)
    m.update(smoothness(u, 1.0 / ctl.interface.clock_hz))
    return w, u, m


def _measures(job: Job) -> dict:
    return run_job(job)[2]


def _med(xs) -> float:
    xs = [x for x in xs if x is not None and x == x]
    return statistics.median(xs) if xs else float("nan")


def table(results: dict[tuple[str, str], list[dict]], counts: dict[str, int]) -> str:
    """The markdown comparison table (rows: figures, columns: the two circuits)."""
    def cell(world: str, f) -> list[str]:
        return [f(results[(c, world)]) for c in CIRCUITS]

    rows = [
        (f"course.toml ({counts['course']} seeds): contacts, total (seeds without)",
         cell("course", lambda ms: f"{sum(m['contacts'] for m in ms)} ({sum(not m['contacts'] for m in ms)})")),
        ("course: wall distance while following, median (in)",
         cell("course", lambda ms: f"{_med(m['follow_mean_in'] for m in ms):.1f}")),
        ("course: its spread within a run, median (in)",
         cell("course", lambda ms: f"{_med(m['follow_spread_in'] for m in ms):.1f}")),
        ("course: narrow corridor reached",
         cell("course", lambda ms: f"{sum(m['corridor_samples'] > 20 for m in ms)}")),
        (f"door.toml ({counts['door']} seeds): door passed",
         cell("door", lambda ms: f"{sum(bool(m['passed']) for m in ms)}")),
        ("door: contacts, total (seeds without)",
         cell("door", lambda ms: f"{sum(m['contacts'] for m in ms)} ({sum(not m['contacts'] for m in ms)})")),
        (f"generated layouts ({counts['generated']}): contacts, total (runs without)",
         cell("generated", lambda ms: f"{sum(m['contacts'] for m in ms)} ({sum(not m['contacts'] for m in ms)})")),
        ("generated: doors passed / reached",
         cell("generated", lambda ms: "{}/{}".format(
             sum(v for m in ms for k, v in m.items() if k.startswith("door_") and k.endswith("_passed")),
             sum(v for m in ms for k, v in m.items() if k.startswith("door_") and k.endswith("_reached"))))),
        ("generated: wall clearance while following, median of run medians (in)",
         cell("generated", lambda ms: f"{_med(m['wall_median_in'] for m in ms):.1f}")),
        ("generated: locked (60 s without 0.5 m of progress)",
         cell("generated", lambda ms: f"{sum(bool(m['locked']) for m in ms)}")),
    ]
    for key, label in (("turn_tv_per_s", "turn command: total variation per second, median (all runs)"),
                       ("reversals_per_min", "turn command: left/right reversals per minute, median (all runs)"),
                       ("turning_frac", "turn command: fraction of ticks turning, median (all runs)")):
        rows.append((label, [f"{_med(m[key] for w in ('course', 'door', 'generated') for m in results[(c, w)]):.2f}"
                             for c in CIRCUITS]))
    out = ["| measure | " + " | ".join(CIRCUITS) + " |", "|---|" + "---|" * len(CIRCUITS)]
    out += [f"| {label} | " + " | ".join(cells) + " |" for label, cells in rows]
    return "\n".join(out)


def plot(world: str, seed: int, backend: str, path: str, seconds: float | None = None) -> None:
    """The turn command over time for both circuits on one run (docs/graded.md's figure)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(CIRCUITS), 1, figsize=(9, 4.5), sharex=True)
    for ax, name in zip(axes, CIRCUITS):
        w, u, m = run_job(Job(name, world, seed, backend, seconds))
        ax.step(w.t, u, where="post", lw=0.8, color="tab:blue" if name == "switched" else "tab:orange")
        ax.set_ylim(-1.1, 1.1)
        ax.set_yticks([-1, 0, 1])
        ax.set_ylabel(f"{name}\nturn (right -1 .. left +1)", fontsize=8)
        ax.set_title(f"{CIRCUITS[name]}: {m['contacts']} contacts, total variation "
                     f"{m['turn_tv_per_s']:.2f}/s, {m['reversals_per_min']:.1f} reversals/min", fontsize=8)
    axes[-1].set_xlabel(f"time (s), {world}.toml seed {seed}")
    fig.tight_layout()
    fig.savefig(path, metadata={"Date": None} if path.endswith(".svg") else None)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    from .runner import default_backend
    ap = argparse.ArgumentParser(prog="python -m herbertc.experiment.graded_navigation",
                                 description="graded against switched navigation: the table of docs/graded.md")
    ap.add_argument("--seeds", type=int, default=20, help="world seeds 1..N of course.toml and door.toml")
    ap.add_argument("--layouts", type=int, default=20,
                    help="generated layouts: the first N of the held-out range (base seed 2; the circuit was "
                         "tuned on base seed 1)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--backend", default=None)
    ap.add_argument("--plot", metavar="OUT.svg", help="draw the turn command of both circuits on door.toml seed 1")
    a = ap.parse_args(argv)
    backend = a.backend or default_backend()
    from .seeding import trial_seed
    seeds = {"course": list(range(1, a.seeds + 1)), "door": list(range(1, a.seeds + 1)),
             "generated": [trial_seed(HELD_OUT, "generated", i) for i in range(a.layouts)]}
    jobs = [Job(c, w, s, backend) for c in CIRCUITS for w, ss in seeds.items() for s in ss]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(a.workers) as pool:
        ms = list(pool.map(_measures, jobs))
    results: dict[tuple[str, str], list[dict]] = {}
    for j, m in zip(jobs, ms):
        results.setdefault((j.circuit, j.world), []).append(m)
    print(table(results, {w: len(s) for w, s in seeds.items()}))
    print(f"\n{len(jobs)} runs on {backend}, {time.perf_counter() - t0:.0f} s wall")
    if a.plot:
        plot("door", 1, backend, a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
