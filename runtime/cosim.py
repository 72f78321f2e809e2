"""Fixed-step co-simulation: the world's physics, its sensors and a controller, each at its own rate.

Time is counted in physics steps (default 1/200 s), so every schedule is exact and a
run is reproducible to the byte.  At each step, in this order:
  1. every sensor due at this step is sampled (its own rate: Port.rate_hz, else the
     device's); between samples the last value is held;
  2. if a controller tick is due (the interface's clock_hz), the controller steps on
     the held values and every actuator command is handed to its device (the base then
     applies it at its own command rate, as TR 1151's base does);
  3. the physics advances one step, then the body's arm and hand (world/body.py) with
     the arm's plane following the base -- only if the circuit binds an arm, hand or
     can.* device; otherwise none of that is built or stepped.
The trajectory has one row per controller tick; with the body, it also has the
fingertip path, the hand's state and the striper's can report (world.body.COLUMNS).
"""
from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

from ..world.body import COLUMNS as BODY_COLUMNS
from ..world.body import Body, CanPlace, Scan
from ..world.devices import Device
from ..world.infrared import pack_bits
from ..world.office import OfficeWorld
from ..world.robot import HERBERT, RobotSpec, load_robot
from ..world.scenario import Scenario, load_scenario
from herbertc.errors import entry_point

from .binding import Binding, BindingError, BoundRobot, bind, load_binding
from .interface import Controller

COLUMNS = ("time_s", "x_m", "y_m", "heading_deg", "stalled", "contacts")


@dataclass
class Tick:
    """What one controller tick saw and did (handed to the per-tick callback)."""

    time: float
    pose: tuple[float, float, float]
    inputs: Mapping[str, int]
    outputs: Mapping[str, int]
    commands: Mapping[str, str]  # actuator -> device command word
    drivers: Mapping[str, str] | None


@dataclass
class Result:
    scenario: Scenario
    robot: RobotSpec
    columns: list[str]
    rows: list[tuple]
    contacts: int
    touched: list[tuple[float, str]]
    timing: dict[str, float] = field(default_factory=dict)  # wall seconds per part
    sim_time: float = 0.0
    cans: list[CanPlace] = field(default_factory=list)  # where every can ended up (with the body)
    scans: list[Scan] = field(default_factory=list)  # every striper sweep, when run(keep_scans=True)
    ticks: int = 0  # controller ticks run (len(rows) when the rows were kept)

    def column(self, name: str) -> list:
        i = self.columns.index(name)
        return [r[i] for r in self.rows]

    def csv_text(self) -> str:
        lines = [",".join(self.columns)]
        lines += [",".join(_fmt(v) for v in row) for row in self.rows]
        return "\n".join(lines) + "\n"

    def write_trajectory(self, path: str | Path) -> None:
        Path(path).write_text(self.csv_text(), encoding="utf-8")

    @property
    def real_time_factor(self) -> float:
        wall = sum(self.timing.values())
        return self.sim_time / wall if wall else math.inf


def _fmt(v: object) -> str:
    if isinstance(v, float):
        return f"{v:.4f}"
    return str(v)


def run(scenario: Scenario | str | Path, controller: Controller, binding: Binding | str | Path | None = None,
        duration: float | None = None, robot: RobotSpec | str | Path | None = None, physics_hz: float = 200.0,
        on_tick: Callable[[Tick], None] | None = None, extra_devices: Mapping[str, Device] | None = None,
        progress: bool | None = None, seed: int | None = None, keep_scans: bool = False,
        hand_options: Mapping[str, Any] | None = None, keep_rows: bool = True) -> Result:
    """Run `controller` in the scenario's world for `duration` s (default: the scenario's).

    binding/robot default to world/robots/herbert.toml.  extra_devices: devices other
    models provide (arm, striper), bound by name like the world's own.  keep_scans: keep
    every striper sweep's image on the result (for the HTML replay; 8 KB a sweep).
    hand_options: fields of the arm's HandWorld (world/workspace.py), e.g. a model variant.
    keep_rows: keep the trajectory (one row per tick) on the result; off, `rows` stays
    empty and a run needs constant memory however long it is (bench/memory.py).
    """
    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario, seed)
    if isinstance(scenario, Scenario) and seed is not None:
        raise ValueError("pass the seed to load_scenario when giving a Scenario")
    spec = robot if isinstance(robot, RobotSpec) else load_robot(robot or HERBERT)
    b = binding if isinstance(binding, Binding) else load_binding(binding or HERBERT)
    world = OfficeWorld(sc, spec, physics_hz)
    body = Body(world, keep_scans, hand_options)
    devices = dict(world.devices())
    devices.update(body.devices())
    devices.update(extra_devices or {})
    iface = controller.interface
    bound = bind(b, iface, devices)
    used = {s.device.name for s in bound.sensors} | {a.device.name for a in bound.actuators}
    controller.reset()
    return _loop(world, controller, bound, duration if duration is not None else sc.duration,
                 physics_hz, on_tick, progress, body if body.activate(used) else None, keep_rows)


def _loop(world: OfficeWorld, controller: Controller, bound: BoundRobot, duration: float, physics_hz: float,
          on_tick: Callable[[Tick], None] | None, progress: bool | None, body: Body | None = None,
          keep_rows: bool = True) -> Result:
    iface = controller.interface
    n_steps = int(round(duration * physics_hz))
    clock = iface.clock_hz
    sensors = bound.sensors
    held = {s.name: 0 for s in sensors}
    sample_k = [0] * len(sensors)
    next_sample = [0] * len(sensors)  # step index of each sensor's next sample
    next_any = 0
    tick_k, next_tick = 0, 0
    has_drivers = callable(getattr(controller, "drivers", None))
    acts = bound.actuators
    n_codes = [a.graded.codes() if a.graded is not None else len(a.commands) for a in acts]
    # a run that keeps no rows and has no callback reads nothing a tick's row holds
    need_row = keep_rows or on_tick is not None
    rings = list(world.rings)
    columns = list(COLUMNS) + ["v_mps", "turn_dps"] + [f"cmd_{a.name}" for a in acts] \
        + [f"ir_{r}" for r in rings] + ([f"driver_{a.name}" for a in acts] if has_drivers else []) \
        + (list(BODY_COLUMNS) if body is not None else [])
    rows: list[tuple] = []
    t_phys = t_sens = t_ctrl = 0.0
    show = progress if progress is not None else (sys.stderr.isatty() and duration > 5.0)
    bar_every = max(1, n_steps // 50)
    clock_now = time.perf_counter
    last_pose = world.pose
    for step in range(n_steps + 1):
        t1 = clock_now()
        if step >= next_any:
            for i, s in enumerate(sensors):
                if step >= next_sample[i]:
                    held[s.name] = s.device.read(s.width)
                    sample_k[i] += 1
                    next_sample[i] = int(round(sample_k[i] * physics_hz / s.rate_hz))
            next_any = min(next_sample, default=n_steps + 1)
            t0, t1 = t1, clock_now()
            t_sens += t1 - t0
        if step >= next_tick:
            inputs = dict(held)
            outputs = controller.step(inputs)
            commands = {}
            for a, n_code in zip(acts, n_codes):
                if a.name not in outputs:
                    raise BindingError(f"controller returned no command for actuator '{a.name}'")
                code = int(outputs[a.name])
                if not 0 <= code < n_code:
                    raise BindingError(f"controller sent code {code} to actuator '{a.name}', "
                                       f"which has {n_code} commands")
                if a.graded is not None:  # §6.4: the dual bundle's D as the device's rate
                    rate = a.graded.rate(code)
                    commands[a.name] = f"{rate:+.4f}"
                    a.device.rate(rate)  # type: ignore[misc]  # bind() checked it
                    continue
                commands[a.name] = a.commands[code]
                a.device.apply(a.commands[code])
            drivers = dict(controller.drivers()) if has_drivers and need_row else None
            t2 = clock_now()
            t_ctrl += t2 - t1
            if need_row:
                last_pose = _row(world, body, rows if keep_rows else None, on_tick, tick_k, clock, last_pose,
                                 acts, rings, inputs, outputs, commands, drivers)
            tick_k += 1
            next_tick = int(round(tick_k * physics_hz / clock))
            t1 = clock_now()
        if step == n_steps:
            break
        world.step()
        if body is not None:
            body.step()
        t_phys += clock_now() - t1
        if show and step % bar_every == 0:
            done = step / n_steps
            sys.stderr.write(f"\r[{'#' * int(done * 40):<40}] {world.t:6.1f}/{duration:.1f} s")
            sys.stderr.flush()
    if show:
        sys.stderr.write(f"\r[{'#' * 40}] {world.t:6.1f}/{duration:.1f} s\n")
    return Result(world.scenario, world.robot, columns, rows, world.contacts, list(world.touched),
                  {"physics": t_phys, "sensors": t_sens, "controller": t_ctrl}, n_steps / physics_hz,
                  body.cans() if body is not None else [], body.scans if body is not None else [], tick_k)


def _row(world: OfficeWorld, body: Body | None, rows: list[tuple] | None, on_tick, tick_k: int, clock: float,
         last_pose: tuple[float, float, float], acts, rings, inputs, outputs, commands, drivers,
         ) -> tuple[float, float, float]:
    """This tick's trajectory row (appended to `rows` unless None) and callback; returns the pose."""
    x, y, h = world.pose
    dt_tick = 1.0 / clock
    v = math.hypot(x - last_pose[0], y - last_pose[1]) / dt_tick if tick_k else 0.0
    if tick_k and ((x - last_pose[0]) * math.cos(h) + (y - last_pose[1]) * math.sin(h)) < 0:
        v = -v
    w = math.degrees(h - last_pose[2]) / dt_tick if tick_k else 0.0
    row = [world.t, x, y, math.degrees(h) % 360.0, int(world.stalled), world.contacts, v, w]
    row += [commands[a.name] for a in acts]
    row += [f"{_last_bits(world, r):04x}" for r in rings]
    if drivers is not None:
        row += [drivers.get(a.name, "") for a in acts]
    if body is not None:
        row += body.row()
    if rows is not None:
        rows.append(tuple(row))
    if on_tick is not None:
        on_tick(Tick(world.t, (x, y, h), inputs, dict(outputs), commands, drivers))
    return (x, y, h)


def _last_bits(world: OfficeWorld, ring: str) -> int:
    bins = world.last_bins(ring)
    return 0 if bins is None else pack_bits(bins > 0)


@entry_point
def main(argv: list[str] | None = None) -> int:
    """Run the hand-written Wander controller in a scenario (a smoke test of the world;
    compiled circuits run through `herbertc simulate --world`)."""
    import argparse

    from herbertc.cli_args import output_path, positive_seconds, seed
    from herbertc.outputs import atomic_output

    from .wander import Wander
    ap = argparse.ArgumentParser(prog="python -m herbertc.runtime.cosim", description=main.__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("-o", "--trajectory", metavar="OUT.csv", required=True, type=output_path(".csv", devices=True))
    ap.add_argument("--seconds", type=positive_seconds)
    ap.add_argument("--seed", type=seed)
    a = ap.parse_args(argv)
    r = run(a.scenario, Wander(), duration=a.seconds, seed=a.seed)
    with atomic_output(a.trajectory) as tmp:
        r.write_trajectory(tmp)
    print(f"{r.sim_time:g} s simulated, {r.contacts} contacts, {r.real_time_factor:.0f}x real time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
