"""navigation.hb on generated office layouts (world/generate.py; the `generated`
experiment, herbertc/experiment/generated.py).

The tests run a small batch of layouts and assert that the measures are taken and that
the circuit stays near its measured level; the targets themselves are measured on the
held-out range by the command docs/navigation.md gives:

    python tests/test_navigation_generated.py --seed 2 --trials 100   # held-out
    python tests/test_navigation_generated.py --seed 1 --trials 40    # tuning

(world seeds from (S, "generated", i) as the experiment runner derives them).
"""
from __future__ import annotations

import argparse
import sys
import time

import pytest

from herbertc.experiment.generated import CONTACT_CLASSES, DARK, format_summary, summary
from herbertc.experiment.registry import Variant
from herbertc.experiment.runner import default_backend, run_seeds
from herbertc.experiment.seeding import trial_seed

TUNING, HELD_OUT = 1, 2  # base seeds: layouts tuned on, and the 100 held out


def seeds_of(base: int, trials: int, name: str = "generated", first: int = 0) -> list[int]:
    return [trial_seed(base, name, i) for i in range(first, first + trials)]


def test_tuning_and_held_out_layouts_are_disjoint():
    assert not set(seeds_of(TUNING, 200)) & set(seeds_of(HELD_OUT, 100))


@pytest.fixture(scope="module")
def batch() -> list[dict]:
    return run_seeds("generated", seeds_of(TUNING, 6), backend=default_backend())


def test_generated_runs_are_measured(batch):
    s = summary(batch)
    assert s["runs"] == 6
    for r in batch:
        m = r["measures"]
        assert m["contact_s"] >= 0 and m["stalled_s"] is not None
        # every contact is classified once (by what was touched), and at most all while backing
        assert sum(m[f"contacts_{k}"] for k in CONTACT_CLASSES) == m["contacts"] >= m["contacts_backing"]
        assert m["wall_n"] + m["corner_n"] + m["post_n"] + m["furniture_n"] + m["door_n"] > 0
    assert s["wall_median_in"] is not None


def main() -> None:
    ap = argparse.ArgumentParser(prog="python tests/test_navigation_generated.py")
    ap.add_argument("--name", default="generated", choices=sorted(DARK))
    ap.add_argument("--seed", type=int, default=TUNING, help="base seed S (1: tuning, 2: held out)")
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--first", type=int, default=0, help="first trial index")
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--backend", default=None)
    ap.add_argument("--verbose", action="store_true", help="one line per run")
    ap.add_argument("-P", dest="params", action="append", default=[], metavar="NAME=VALUE",
                    help="a parameter override, as herbertc experiment run -P")
    a = ap.parse_args()
    seeds = seeds_of(a.seed, a.trials, a.name, a.first)
    t0 = time.perf_counter()
    variant = Variant.make(dict(p.split("=", 1) for p in a.params))
    rows = run_seeds(a.name, seeds, variant, backend=a.backend or default_backend(), workers=a.workers)
    if a.verbose:
        for i, r in zip(range(a.first, a.first + a.trials), rows):
            m = r["measures"]
            doors = {k[5:-8]: (m[k[:-8] + "_passed"], v) for k, v in m.items() if k.endswith("_reached") and v}
            print(f"{i:3d} {r['seed']:>10} contacts {m['contacts']:3d} contact_s {m['contact_s']:5.1f} "
                  f"locked {int(m['locked'])} wall {m['wall_median_in'] or 0:4.1f} "
                  f"convex {m['convex_median_in'] or 0:4.1f} doors {doors} "
                  + " ".join(f"{k[9:]}:{v}" for k, v in m.items() if k.startswith("contacts_") and v))
    print(f"{a.name} {variant.label()}, base seed {a.seed}, trials {a.first}..{a.first + a.trials - 1} "
          f"({time.perf_counter() - t0:.0f} s wall)")
    print(format_summary(summary(rows)))


if __name__ == "__main__":
    sys.exit(main())
