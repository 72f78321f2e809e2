"""Speed of the whole robot: circuits/herbert.hb driving the base, arm, hand and striper in office.toml.

    python bench/creature.py [--seconds 60] [--seeds 7] [--repeat 1] [--no-command]

Two rows per seed, both on the C backend:

* "loop": the co-simulation in this process (`Circuit.run_world`, no trace or
  trajectory kept), its wall time split as runtime/cosim.py times it -- physics (pymunk
  for the base and the arm's side view, the base model, the body's per-step coupling),
  sensors (IR rings, hand sensors, striper sweeps and the LOVP chain) and the
  controller (the C step and its probe) -- and the process's CPU seconds, steadier than
  wall time on a shared machine;
* "command": the whole `herbertc simulate circuits/herbert.hb --world
  world/scenarios/office.toml --seed S --seconds N --backend c` as a user (or an
  experiment campaign) runs it, start-up included, wall and CPU seconds of the child.

The C build is cached, so neither row includes gcc.  Reports the best of --repeat runs.
"""
from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CIRCUIT = ROOT / "circuits" / "herbert.hb"
SCENARIO = ROOT / "world" / "scenarios" / "office.toml"


def loop_row(circuit, seed: int, seconds: float) -> tuple[float, float, dict[str, float]]:
    """(wall s, CPU s, timing split) of one in-process run."""
    t0, c0 = time.perf_counter(), time.process_time()
    run = circuit.run_world(str(SCENARIO), seconds=seconds, seed=seed, backend="c", trace=False,
                            trajectory=False)
    return time.perf_counter() - t0, time.process_time() - c0, run.result.timing


def command_row(seed: int, seconds: float) -> tuple[float, float]:
    """(wall s, CPU s of the child) of the whole `herbertc simulate` command."""
    before = os.times()
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "herbertc", "simulate", str(CIRCUIT), "--world", str(SCENARIO),
                    "--seed", str(seed), "--seconds", f"{seconds:g}", "--backend", "c"],
                   check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = os.times()
    return wall, (after.children_user - before.children_user) + (after.children_system - before.children_system)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--seeds", default="7", help="comma-separated scenario seeds")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--no-command", action="store_true", help="only the in-process loop")
    a = ap.parse_args(argv)

    import herbertc
    from herbertc.backend_c.build import unavailable
    if why := unavailable():
        print(f"skipped: the C backend cannot be built here ({why})")
        return 0
    circuit = herbertc.load(str(CIRCUIT))
    circuit.run_world(str(SCENARIO), seconds=0.1, backend="c", trace=False, trajectory=False)  # build the C once
    print(f"{CIRCUIT.name} on {SCENARIO.name}, --backend c, {a.seconds:g} s simulated; "
          f"Python {platform.python_version()}, {platform.machine()}, best of {a.repeat}")
    print("| seed | what | physics s | sensors s | step s | wall s | CPU s | x real time (wall) | x real time (CPU) |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for seed in (int(s) for s in a.seeds.split(",")):
        wall, cpu, t = min((loop_row(circuit, seed, a.seconds) for _ in range(a.repeat)), key=lambda r: r[1])
        print(f"| {seed} | loop | {t['physics']:.2f} | {t['sensors']:.2f} | {t['controller']:.2f} | {wall:.2f} | "
              f"{cpu:.2f} | {a.seconds / wall:.1f}x | {a.seconds / cpu:.1f}x |", flush=True)
        if not a.no_command:
            wall, cpu = min((command_row(seed, a.seconds) for _ in range(a.repeat)), key=lambda r: r[1])
            print(f"| {seed} | command | | | | {wall:.2f} | {cpu:.2f} | {a.seconds / wall:.1f}x | "
                  f"{a.seconds / cpu:.1f}x |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
