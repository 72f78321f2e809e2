"""navigation.hb (§5.2, figure 5-5: Stall, Avoid, Thigmo) end to end in the world.

* course.toml (figure 5-15) over 20 seeds: no contacts; walls followed at a roughly
  constant distance; centred in the narrow corridor.
* door.toml (figure 5-16) over 20 seeds: through the 26" door in at least 60% of runs
  (TR 1151 saw 4 of 5).

The runs are shared by the tests of a module (one fixture per scenario) and spread over
the machine's cores.  `python tests/test_navigation.py` prints the measured figures
(docs/navigation.md quotes them).
"""
from __future__ import annotations

import math
import os
import statistics
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
CIRCUIT = Path(os.environ.get("NAV_CIRCUIT", ROOT / "circuits" / "navigation.hb"))
SCENARIOS = ROOT / "world" / "scenarios"
SEEDS = tuple(range(1, 21))
FT = 0.3048
INCH = 0.0254
RADIUS = 9 * INCH  # Herbert is an 18" disc


def fast_backend() -> str:
    """The C backend when it can build here (tests/conftest.py's test), else the Python one."""
    from herbertc.backend_c.build import unavailable
    return "py" if unavailable() else "c"


# ------------------------------------------------------------------------------ running
@dataclass
class Run:
    seed: int
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    contacts: int
    touched: list
    drivers_t: list
    drivers_r: list


@lru_cache(maxsize=None)
def _circuit(params: tuple = ()):
    from herbertc.driver import compile_file
    from herbertc.passes.context import Options
    res = compile_file(str(CIRCUIT), Options(params=dict(params)))
    assert res.ok, res.diags.render()
    return res.circuit


def run_one(scenario: str, seed: int, backend: str, seconds: float | None = None, params: tuple = ()) -> Run:
    from herbertc.runtime.cosim import run
    from herbertc.runtime.world_run import WorldController
    from herbertc.world.scenario import load_scenario
    sc = load_scenario(SCENARIOS / scenario, seed)
    ctl = WorldController(_circuit(params), backend, set())
    ctl.rows = _NoRows()  # the circuit's wires are not needed, only its drivers
    r = run(sc, ctl, duration=seconds, progress=False)
    col = r.columns.index
    a = np.array([[row[col("time_s")], row[col("x_m")], row[col("y_m")], row[col("heading_deg")]]
                  for row in r.rows])
    return Run(seed, a[:, 0], a[:, 1], a[:, 2], a[:, 3], r.contacts, list(r.touched),
               [row[col("driver_translate")] for row in r.rows], [row[col("driver_rotate")] for row in r.rows])


class _NoRows(list):
    """Keep only the last probe row (WorldController.drivers reads rows[-1])."""

    def append(self, row) -> None:
        if len(self):
            self[0] = row
        else:
            super().append(row)


def run_many(scenario: str, seeds=SEEDS, backend: str | None = None, seconds: float | None = None,
             params: tuple = ()) -> list[Run]:
    backend = backend or fast_backend()
    workers = min(len(seeds), os.cpu_count() or 1)
    if workers <= 1:
        return [run_one(scenario, s, backend, seconds, params) for s in seeds]
    n = len(seeds)
    with ProcessPoolExecutor(workers) as ex:
        return list(ex.map(run_one, [scenario] * n, seeds, [backend] * n, [seconds] * n, [params] * n))


# ------------------------------------------------------------------------------ geometry
def _edges(scenario: str) -> np.ndarray:
    """Every edge of every solid the robot can bump into (x0, y0, x1, y1)."""
    from herbertc.world.scenario import load_scenario
    sc = load_scenario(SCENARIOS / scenario)
    edges = []
    for s in sc.static_solids():
        if s.is_circle or s.z_bottom > 1.2:
            continue
        p = s.footprint
        edges += [(*p[k], *p[(k + 1) % len(p)]) for k in range(len(p))]
    return np.array(edges)


def clearance(scenario: str, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Distance from the robot's rim to the nearest solid, per sample (m)."""
    e = _edges(scenario)
    x0, y0, x1, y1 = (e[:, k][None, :] for k in range(4))
    px, py = x[:, None], y[:, None]
    ex, ey = x1 - x0, y1 - y0
    u = np.clip(((px - x0) * ex + (py - y0) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
    d = np.hypot(px - (x0 + u * ex), py - (y0 + u * ey))
    return d.min(axis=1) - RADIUS


# ------------------------------------------------------------------------------ measures
@dataclass
class CourseFigures:
    seed: int
    contacts: int
    follow_mean_in: float      # clearance to the nearest wall while following, inches
    follow_spread_in: float    # its standard deviation
    following_frac: float      # fraction of the run spent following (a wall within 2 ft)
    corridor_offset_in: float | None  # mean |lateral offset| from the narrow corridor's centreline
    corridor_samples: int
    min_clearance_in: float


NARROW = (22 * FT + 0.3, 26 * FT - 0.1)  # y range of the 3.5 ft corridor (walls at x = 0 and 3.5 ft)
NARROW_X = (0.0 + 2 * INCH, 3.5 * FT - 2 * INCH)  # faces of the two walls


def course_figures(r: Run) -> CourseFigures:
    c = clearance("course.toml", r.x, r.y) / INCH
    moving = np.r_[False, np.hypot(np.diff(r.x), np.diff(r.y)) > 0.005 * (r.t[1] - r.t[0]) * 20]
    follow = moving & (c < 24)
    fc = c[follow]
    inside = (r.y > NARROW[0]) & (r.y < NARROW[1]) & (r.x > NARROW_X[0]) & (r.x < NARROW_X[1])
    centre = (NARROW_X[0] + NARROW_X[1]) / 2
    off = np.abs(r.x[inside] - centre) / INCH
    return CourseFigures(r.seed, r.contacts, float(np.mean(fc)) if len(fc) else math.nan,
                         float(np.std(fc)) if len(fc) else math.nan, float(follow.mean()),
                         float(np.mean(off)) if len(off) else None, int(inside.sum()), float(c.min()))


DOOR_Y = 8 * FT          # the dividing wall's centreline
DOOR_X = (7 * FT - 13 * INCH, 7 * FT + 13 * INCH)  # the 26" opening


def door_passed(r: Run) -> bool:
    """Passed: the robot's centre crossed the dividing wall's line inside the opening and
    got its whole body into the north room (rim beyond the wall's far face)."""
    north = r.y > DOOR_Y + 2 * INCH + RADIUS
    if not north.any():
        return False
    k = int(np.argmax(north))
    crossed = np.nonzero((r.y[:k] < DOOR_Y) & np.r_[r.y[1:k + 1] >= DOOR_Y])[0]
    return bool(len(crossed)) and all(DOOR_X[0] < r.x[j] < DOOR_X[1] for j in crossed[-1:])


# ------------------------------------------------------------------------------ tests
# The targets are asserted as written (`python tests/test_navigation.py` prints
# the measured figures; docs/navigation.md discusses them).  The door's contacts are not
# a target; a guard at the measured level keeps them from getting worse.


@pytest.fixture(scope="module")
def course_runs() -> list[Run]:
    return run_many("course.toml")


@pytest.fixture(scope="module")
def door_runs() -> list[Run]:
    return run_many("door.toml")


def test_course_no_contacts(course_runs):
    contacts = {r.seed: r.contacts for r in course_runs if r.contacts}
    assert not contacts, f"contacts by seed: {contacts}"


def test_course_walls_followed_at_a_roughly_constant_distance(course_runs):
    figs = [course_figures(r) for r in course_runs]
    following = [f for f in figs if f.following_frac >= 0.3]
    assert len(following) >= 14, [(f.seed, round(f.following_frac, 2)) for f in figs]
    for f in following:
        # stands off, well inside the 2 ft ring (seed 5, whose front-left sensors read at a
        # third of nominal, follows at 2.4 in: "sticks more tightly")
        assert 1 < f.follow_mean_in < 16, f
        assert f.follow_spread_in < 6, f             # roughly constant
    assert statistics.median(f.follow_spread_in for f in following) < 4.5


def test_course_reaches_the_narrow_corridor(course_runs):
    reached = [f.seed for f in map(course_figures, course_runs) if f.corridor_samples > 20]
    assert len(reached) >= 16, reached


def test_course_centred_in_the_narrow_corridor(course_runs):
    """3.5 ft corridor, 18" robot: 12" of clearance either side when centred.  (A robot
    following one wall at its usual ~9.5 in is already within 2.5 in of the centreline
    here, so this bounds wall-hugging more than it proves centring; docs/navigation.md.)"""
    figs = [course_figures(r) for r in course_runs]
    reached = [f for f in figs if f.corridor_samples > 20]
    assert len(reached) >= 10, "the narrow corridor was reached in fewer than 10 runs"
    centred = [f for f in reached if f.corridor_offset_in < 4]
    assert len(centred) >= 2 / 3 * len(reached), reached
    assert statistics.median(f.corridor_offset_in for f in reached) < 3.5


def test_door_passed_in_at_least_60_percent(door_runs):
    passed = [r.seed for r in door_runs if door_passed(r)]
    assert len(passed) >= 0.6 * len(door_runs), f"passed {len(passed)}/{len(door_runs)}: {passed}"


def test_door_contacts_no_worse_than_measured(door_runs):
    contacts = {r.seed: r.contacts for r in door_runs if r.contacts}
    assert sum(contacts.values()) <= 90 and len(contacts) <= 17, contacts


def test_the_same_run_on_every_backend(backend):
    """The world loop is deterministic and every backend computes the same circuit: the
    trajectory of a short course run is identical to the Python backend's to the bit."""
    ref = run_one("course.toml", 5, "py", seconds=15)
    r = run_one("course.toml", 5, backend, seconds=15)
    assert np.array_equal(r.x, ref.x) and np.array_equal(r.y, ref.y) and np.array_equal(r.heading, ref.heading)
    assert r.drivers_r == ref.drivers_r and r.drivers_t == ref.drivers_t


# ------------------------------------------------------------------------------ figures
def main() -> None:
    """python tests/test_navigation.py [BACKEND] [NAME=VALUE ...]: the figures of both scenarios."""
    import time
    args = sys.argv[1:]
    backend = args.pop(0) if args and "=" not in args[0] else fast_backend()
    params = tuple(sorted(tuple(a.split("=", 1)) for a in args))
    t0 = time.perf_counter()
    runs = run_many("course.toml", backend=backend, params=params)
    print(f"course.toml, {len(runs)} seeds, backend {backend}, params {dict(params)}, "
          f"{time.perf_counter() - t0:.1f} s wall")
    print(f"{'seed':>4} {'contacts':>8} {'follow':>7} {'spread':>7} {'frac':>5} {'corridor':>9} {'min':>6}")
    figs = [course_figures(r) for r in runs]
    for f in figs:
        co = "-" if f.corridor_offset_in is None else f"{f.corridor_offset_in:.1f}"
        print(f"{f.seed:>4} {f.contacts:>8} {f.follow_mean_in:>7.1f} {f.follow_spread_in:>7.1f} "
              f"{f.following_frac:>5.2f} {co:>9} {f.min_clearance_in:>6.1f}")
    offs = [f.corridor_offset_in for f in figs if f.corridor_offset_in is not None]
    print(f"contacts: total {sum(f.contacts for f in figs)}, seeds without any {sum(not f.contacts for f in figs)}"
          f"/{len(figs)}; following distance median {statistics.median(f.follow_mean_in for f in figs):.1f} in, "
          f"spread median {statistics.median(f.follow_spread_in for f in figs):.1f} in; narrow corridor reached "
          f"{len(offs)}/{len(figs)}, |offset| median "
          f"{statistics.median(offs) if offs else math.nan:.1f} in")
    t0 = time.perf_counter()
    runs = run_many("door.toml", backend=backend, params=params)
    passed = [r.seed for r in runs if door_passed(r)]
    print(f"door.toml, {len(runs)} seeds: passed {len(passed)}/{len(runs)} {passed}; contacts "
          f"{sum(r.contacts for r in runs)}, seeds without any {sum(not r.contacts for r in runs)}/{len(runs)} "
          f"({time.perf_counter() - t0:.1f} s wall)")


if __name__ == "__main__":
    main()
