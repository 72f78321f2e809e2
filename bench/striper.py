"""Timing of the manipulation and vision models.

    python bench/striper.py [--repeat N]

Rows: one striper sweep (32 x 256 disparity image from the solids) on an empty table and
on the cluttered bench of figure 4-16; the LOVP chain on that image; one simulated second
of arm + gripper + hand sensors (pymunk at 240 Hz, sensors at 9.8 / 14.3 Hz) grasping a
can with the hand behaviours of §3.3.  Median wall time over the repeats.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "striper"))
sys.path.insert(0, str(ROOT / "tests" / "world_arm"))

from arm_helpers import TABLE_H, can_at, table as arm_table  # noqa: E402
from hand_behaviours import HandBehaviours  # noqa: E402
from striper_scenes import CAN_R, STRIPER_X, can, cluttered_bench, table  # noqa: E402

from herbertc.world.lovp import find_cans  # noqa: E402
from herbertc.world.solids import INCH  # noqa: E402
from herbertc.world.striper import sweep  # noqa: E402
from herbertc.world.workspace import HandWorld, run_hand_loop  # noqa: E402


def timed(fn: Callable[[], object], repeat: int) -> float:
    out = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return statistics.median(out)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=10)
    a = ap.parse_args()
    simple = [*table(0.3, 2.8, -1.0, 1.0, 0.74), can(STRIPER_X + 1.2 + CAN_R, 0.0, 0.74)]
    bench = cluttered_bench()
    img = sweep(bench, (0.0, 0.0, 0.0), seed=0)

    hw = HandWorld([arm_table(), can_at(20 * INCH, 0.3 * INCH)], (0.0, 0.0, 0.0), seed=1)
    hw.place_hand((20 * INCH, TABLE_H + 2.5 * INCH))
    ctl = HandBehaviours()

    rows = [
        (f"striper sweep, table + can ({len(simple)} solids)", timed(lambda: sweep(simple, (0, 0, 0), seed=0), a.repeat), 32 / 30),
        (f"striper sweep, cluttered bench ({len(bench)} solids)", timed(lambda: sweep(bench, (0, 0, 0), seed=0), a.repeat), 32 / 30),
        ("LOVP chain on the bench image", timed(lambda: find_cans(img), a.repeat), 32 / 30),
        ("sweep + LOVP, cluttered bench", timed(lambda: find_cans(sweep(bench, (0, 0, 0), seed=0)), a.repeat), 32 / 30),
        ("1 s of arm + hand sim (grasping)", timed(lambda: run_hand_loop(hw, ctl, 1.0), a.repeat), 1.0),
    ]
    try:  # a whole scenario from the loader, if it is there (the cull keeps ~10 of ~60 solids)
        import math

        from herbertc.world.scenario import load_scenario

        sc = load_scenario(ROOT / "world" / "scenarios" / "office.toml")
        office = sc.solids(0.0)
        x, y = sc.cans[0].at
        pose = (x - 0.9 * math.cos(math.pi), y, math.pi)
        rows.append((f"sweep + LOVP, office.toml ({len(office)} solids)",
                     timed(lambda: find_cans(sweep(office, pose, seed=0)), a.repeat), 32 / 30))
    except (ImportError, OSError):
        pass
    w = max(len(r[0]) for r in rows)
    print(f"{'what':<{w}}  {'median ms':>10}  {'x real time':>11}")
    for name, t, real in rows:
        print(f"{name:<{w}}  {t * 1000:>10.2f}  {real / t:>11.1f}")


if __name__ == "__main__":
    main()
