"""navigation.hb (§5.2, figure 5-5: Stall, Avoid, Thigmo) end to end in the world.

* course.toml (figure 5-15) over 20 seeds: no contacts; walls followed at a roughly
  constant distance; centred in the narrow corridor.
* door.toml (figure 5-16) over 20 seeds: through the 26" door in at least 60% of runs
  (TR 1151 saw 4 of 5).

The trials are the experiment registry's (`herbertc experiment`, herbertc/experiment/
navigation.py: the same world, measures and predicates), at world seeds 1..20; they are
shared by the tests of a module (one fixture per scenario) and spread over the cores.
`python tests/test_navigation.py` prints the measured figures
(docs/navigation.md quotes them).
"""
from __future__ import annotations

import math
import statistics
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from herbertc.experiment import registry
from herbertc.experiment.runner import default_backend, run_seeds
from herbertc.experiment.trial import world_run
from herbertc.experiment.registry import Variant

SEEDS = tuple(range(1, 21))  # world seeds 1..20, as docs/navigation.md quotes them


def fast_backend() -> str:
    """The C backend when it can build here (tests/conftest.py's test), else the Python one."""
    return default_backend()


def run_many(name: str, seeds=SEEDS, backend: str | None = None, params: tuple = ()) -> list:
    """The registry's trials of `name` at world seeds `seeds`: rows with `seed`, `success`
    and `measures` (herbertc/experiment/navigation.py defines them), spread over the cores."""
    rows = run_seeds(name, seeds, Variant.make(dict(params)), backend or fast_backend())
    return [SimpleNamespace(seed=r["seed"], success=r["success"], **r["measures"]) for r in rows]


# ------------------------------------------------------------------------------ tests
# The targets are asserted as written (`python tests/test_navigation.py` prints
# the measured figures; docs/navigation.md discusses them).  The door's contacts are not
# a target; a guard at the measured level keeps them from getting worse.


@pytest.fixture(scope="module")
def course_runs() -> list:
    return run_many("course")


@pytest.fixture(scope="module")
def door_runs() -> list:
    return run_many("door")


def test_course_no_contacts(course_runs):
    contacts = {r.seed: r.contacts for r in course_runs if r.contacts}
    assert not contacts, f"contacts by seed: {contacts}"


def test_course_walls_followed_at_a_roughly_constant_distance(course_runs):
    following = [f for f in course_runs if f.following_frac >= 0.3]
    assert len(following) >= 14, [(f.seed, round(f.following_frac, 2)) for f in course_runs]
    for f in following:
        # stands off, well inside the 2 ft ring (seed 5, whose front-left sensors read at a
        # third of nominal, follows at 2.4 in: "sticks more tightly")
        assert 1 < f.follow_mean_in < 16, f
        assert f.follow_spread_in < 6, f             # roughly constant
    assert statistics.median(f.follow_spread_in for f in following) < 4.5


def test_course_reaches_the_narrow_corridor(course_runs):
    reached = [f.seed for f in course_runs if f.corridor_samples > 20]
    assert len(reached) >= 16, reached


def test_course_centred_in_the_narrow_corridor(course_runs):
    """3.5 ft corridor, 18" robot: 12" of clearance either side when centred.  (A robot
    following one wall at its usual ~9.5 in is already within 2.5 in of the centreline
    here, so this bounds wall-hugging more than it proves centring; docs/navigation.md.)"""
    reached = [f for f in course_runs if f.corridor_samples > 20]
    assert len(reached) >= 10, "the narrow corridor was reached in fewer than 10 runs"
    centred = [f for f in reached if f.corridor_offset_in < 4]
    assert len(centred) >= 0.6 * len(reached), reached  # 11/18 measured (docs/navigation.md)
    assert statistics.median(f.corridor_offset_in for f in reached) < 3.5


def test_door_passed_in_at_least_60_percent(door_runs):
    passed = [r.seed for r in door_runs if r.passed]
    assert len(passed) >= 0.6 * len(door_runs), f"passed {len(passed)}/{len(door_runs)}: {passed}"


def test_door_contacts_no_worse_than_measured(door_runs):
    contacts = {r.seed: r.contacts for r in door_runs if r.contacts}
    assert sum(contacts.values()) <= 90 and len(contacts) <= 17, contacts


def test_the_same_run_on_every_backend(backend):
    """The world loop is deterministic and every backend computes the same circuit: the
    trajectory of a short course run is identical to the Python backend's to the bit."""
    exp = registry.get("course")
    ref = world_run(exp, 5, Variant.make(seconds=15), "py")
    r = world_run(exp, 5, Variant.make(seconds=15), backend)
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
    runs = run_many("course", backend=backend, params=params)
    print(f"course.toml, {len(runs)} seeds, backend {backend}, params {dict(params)}, "
          f"{time.perf_counter() - t0:.1f} s wall")
    print(f"{'seed':>4} {'contacts':>8} {'follow':>7} {'spread':>7} {'frac':>5} {'corridor':>9} {'min':>6}")
    figs = runs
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
    runs = run_many("door", backend=backend, params=params)
    passed = [r.seed for r in runs if r.passed]
    print(f"door.toml, {len(runs)} seeds: passed {len(passed)}/{len(runs)} {passed}; contacts "
          f"{sum(r.contacts for r in runs)}, seeds without any {sum(not r.contacts for r in runs)}/{len(runs)} "
          f"({time.perf_counter() - t0:.1f} s wall)")


if __name__ == "__main__":
    main()
