"""Real-time factor of the world loop: simulated seconds per wall second.

    python bench/world.py [--scenario world/scenarios/course.toml] [--duration 120] [--repeat 3]

Runs the hand-written Wander controller (runtime/wander.py) through runtime/cosim.py and
splits the wall time between physics (pymunk + base model), sensor sampling (IR ray
casts, compass, stall) and the controller step.  Reports the best of --repeat runs.
"""
from __future__ import annotations

import argparse
import platform
import time
from pathlib import Path

from herbertc.runtime.cosim import run
from herbertc.runtime.wander import Wander

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=str(ROOT / "world" / "scenarios" / "course.toml"))
    ap.add_argument("--duration", type=float, default=120.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--physics-hz", type=float, default=200.0)
    a = ap.parse_args()
    best = None
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        r = run(a.scenario, Wander(), duration=a.duration, physics_hz=a.physics_hz, progress=False)
        wall = time.perf_counter() - t0
        if best is None or wall < best[0]:
            best = (wall, r)
    wall, r = best
    loop = sum(r.timing.values())
    print(f"scenario {Path(a.scenario).name}, {a.duration:g} s simulated, physics {a.physics_hz:g} Hz, "
          f"controller {Wander.interface.clock_hz:g} Hz; Python {platform.python_version()}, best of {a.repeat}")
    print(f"{'part':<12}{'wall s':>9}{'share':>8}{'x real time':>14}")
    for part, secs in r.timing.items():
        print(f"{part:<12}{secs:>9.3f}{secs / loop:>8.1%}{r.sim_time / secs:>14.0f}")
    print(f"{'loop total':<12}{loop:>9.3f}{1:>8.0%}{r.sim_time / loop:>14.0f}")
    print(f"{'incl. setup':<12}{wall:>9.3f}{'':>8}{r.sim_time / wall:>14.0f}")


if __name__ == "__main__":
    main()
