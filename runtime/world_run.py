"""`herbertc simulate CIRCUIT --world SCENARIO`: a compiled circuit driving the robot."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from herbertc import ir
from herbertc.interface_of import interface
from herbertc.runtime.backends import make_controller
from herbertc.wires import trace_columns


class WorldController:
    """A backend controller plus the interface and `drivers()` the co-simulation loop wants."""

    def __init__(self, circuit: ir.Circuit, backend: str, disabled: set[str], impl=None):
        self.c = circuit
        self.impl = impl if impl is not None else make_controller(circuit, backend, circuit.param_values, disabled)
        self.interface = interface(circuit)
        self.columns = trace_columns(circuit)
        self.index = {col.key if col.group in ("node", "module") else col.name: i for i, col in enumerate(self.columns)}
        self.rows: list[tuple] = []

    def reset(self) -> None:
        self.impl.reset()
        self.rows.clear()

    def step(self, inputs):
        out = self.impl.step(inputs)
        self.rows.append(tuple(self.impl.probe()))
        return out

    def _driver(self, src, row) -> str:
        if isinstance(src, ir.Output):
            return src.module.name if row[self.index[src.key]] is not None else ""
        if row[self.index[src.key]] is None:
            return ""
        for p in src.ports:  # the dominant first: whoever's packet is passing
            name = self._driver(p.source, row)
            if name:
                return name
        return ""

    def drivers(self) -> dict[str, str]:
        row = self.rows[-1] if self.rows else None
        out = {}
        for a in self.c.actuators.values():
            if row is None:
                out[a.name] = ""
            elif a.driver is not None:
                out[a.name] = self._driver(a.driver, row)
            else:
                out[a.name] = "+".join(filter(None, (self._driver(s, row) for s in a.wire_drivers.values())))
        return out


@dataclass(frozen=True)
class WorldOutputs:
    """Where `simulate --world` writes (None: not written).  Paths are checked by the CLI."""

    trace: str | None = None  # every wire per tick (CSV)
    vcd: str | None = None  # every wire (VCD)
    plot: str | None = None  # the path on the map (.png/.svg/.pdf)
    trajectory: str | None = None  # pose per tick (CSV)
    animate: str | None = None  # top-down animation (GIF)
    html: str | None = None  # the HTML replay (herbertc/viewer)


def simulate_world(c: ir.Circuit, scenario: str, *, backend: str = "py", disabled: set[str] = frozenset(),
                   seconds: float | None = None, seed: int | None = None, robot: str | None = None,
                   outputs: WorldOutputs = WorldOutputs(), max_ticks: int | None = None, hardware=None,
                   engine: str = "ref") -> int:
    """Run circuit `c` in `scenario` for `seconds` (default: the scenario's), write `outputs`
    (each atomically: complete or absent), print a summary; returns the exit status."""
    from herbertc.errors import run_too_long
    from herbertc.outputs import atomic_output
    from herbertc.runtime.cosim import run
    from herbertc.runtime.trace import write_csv, write_vcd
    from herbertc.world.scenario import load_scenario
    sc = load_scenario(scenario, seed)
    duration = seconds if seconds is not None else sc.duration
    ticks = round(duration * float(c.clock_hz))
    if max_ticks is not None and ticks > max_ticks:
        what = f"--seconds {seconds:g}" if seconds is not None else f"{scenario} (its duration)"
        raise run_too_long(what, ticks, float(c.clock_hz), max_ticks)
    impl = None
    if hardware is not None:  # the boards of §2.3 (herbertc/hardware)
        from herbertc.hardware.sim import HardwareController
        impl = HardwareController(c, hardware, c.param_values, disabled, engine=engine)
        backend = f"hardware ({hardware.label()}; boards on {engine})"
    ctl = WorldController(c, backend, disabled, impl)
    res = run(sc, ctl, binding=robot, robot=robot, duration=seconds, keep_scans=outputs.html is not None)
    name = Path(scenario).name
    if outputs.trajectory:
        with atomic_output(outputs.trajectory) as tmp:
            res.write_trajectory(tmp)
    if outputs.trace:
        with atomic_output(outputs.trace) as tmp:
            write_csv(tmp, ctl.columns, ctl.rows)
    if outputs.vcd:
        with atomic_output(outputs.vcd) as tmp:
            write_vcd(tmp, ctl.columns, ctl.rows, float(c.clock_hz), c.name)
    if outputs.plot or outputs.animate:
        from herbertc.world.plot import animate, plot_runs
        if outputs.plot:
            with atomic_output(outputs.plot) as tmp:
                plot_runs(sc, [res], tmp, title=f"{c.name} in {name}", labels=[c.name])
        if outputs.animate:
            with atomic_output(outputs.animate) as tmp:
                animate(sc, res, tmp)
    if outputs.html:
        from herbertc.viewer import write_run_page
        write_run_page(outputs.html, c, ctl.columns, ctl.rows, f"{c.name} in {name}", sc, res, res.robot)
    print(f"{c.name} in {name}: {res.sim_time:.1f} s simulated on {backend}; contacts {res.contacts}")
    return 0
