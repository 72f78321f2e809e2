"""Real-time factor of circuits/navigation.hb on course.toml, per backend.

    python bench/realtime.py [--circuit circuits/navigation.hb] [--scenario world/scenarios/course.toml]
                             [--duration 120] [--repeat 3] [--backends ref,py,c] [--seed 1]

Compiles the circuit once, then for each backend runs it through runtime/cosim.py
(WorldController, the same path as `herbertc simulate --world`) and splits the loop's
wall time between physics (pymunk + the base model), sensors (IR ray casts, compass,
stall) and the controller (the circuit's step function plus the trace probe the
controller wrapper records each tick).  Reports the best of --repeat runs per backend;
the real-time factor is simulated seconds per wall second.  The C backend is skipped
when it cannot be built here.
"""
from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--circuit", default=str(ROOT / "circuits" / "navigation.hb"))
    ap.add_argument("--scenario", default=str(ROOT / "world" / "scenarios" / "course.toml"))
    ap.add_argument("--duration", type=float, default=120.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--backends", default="ref,py,c")
    a = ap.parse_args()

    from herbertc.driver import compile_file
    from herbertc.passes.context import Options
    from herbertc.runtime.cosim import run
    from herbertc.runtime.world_run import WorldController
    from herbertc.backend_c.build import unavailable
    from herbertc.world.scenario import load_scenario

    res = compile_file(a.circuit, Options())
    if not res.ok:
        sys.exit(res.diags.render())
    circuit = res.circuit
    rows = []
    for backend in a.backends.split(","):
        if backend == "c" and (why := unavailable()):
            print(f"c: skipped ({why})")
            continue
        best = None
        for _ in range(a.repeat):
            sc = load_scenario(a.scenario, a.seed)
            ctl = WorldController(circuit, backend, set())
            t0 = time.perf_counter()
            r = run(sc, ctl, duration=a.duration, progress=False)
            wall = time.perf_counter() - t0
            if best is None or sum(r.timing.values()) < sum(best[1].timing.values()):
                best = (wall, r)
        rows.append((backend, *best))
    print(f"{Path(a.circuit).name} on {Path(a.scenario).name}: {a.duration:g} s simulated, physics 200 Hz, "
          f"circuit {float(circuit.clock_hz):g} Hz; Python {platform.python_version()}, "
          f"{platform.machine()}, best of {a.repeat}")
    print("| backend | physics s | sensors s | step s | loop s | RTF (loop) | RTF (step only) | contacts |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for backend, wall, r in rows:
        t = r.timing
        loop = sum(t.values())
        print(f"| {backend} | {t['physics']:.3f} | {t['sensors']:.3f} | {t['controller']:.3f} | {loop:.3f} | "
              f"{r.sim_time / loop:.0f}x | {r.sim_time / t['controller']:.0f}x | {r.contacts} |")


if __name__ == "__main__":
    main()
