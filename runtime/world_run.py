"""`herbertc simulate CIRCUIT --world SCENARIO`: a compiled circuit driving the robot."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from herbertc import ir
from herbertc.interface_of import interface
from herbertc.runtime.backends import make_controller
from herbertc.winners import Tables
from herbertc.wires import trace_columns, winner_column


class WorldController:
    """A backend controller plus the interface and `drivers()` the co-simulation loop wants.

    keep_rows: record every tick's probe row in `rows` (for --trace, --vcd, --html); off,
    only the last row is kept, so a long run needs constant memory."""

    def __init__(self, circuit: ir.Circuit, backend: str, disabled: set[str], *, keep_rows: bool = True):
        self.c = circuit
        self.impl = make_controller(circuit, backend, circuit.param_values, disabled)
        self.interface = interface(circuit)
        self.columns = trace_columns(circuit)
        self.index = {col.key if col.group in ("node", "module") else col.name: i for i, col in enumerate(self.columns)}
        self.keep_rows = keep_rows
        self.rows: list[tuple] = []
        self._last: tuple | None = None
        # the driver of each actuator is its winner wire (herbertc/winners.py), a column of the probe
        tables = Tables(circuit).actuators  # the label table of each ACTUATOR.winner column
        self._winners = [(a, self.index[winner_column(a)], labels) for a, labels in sorted(tables.items())]

    def reset(self) -> None:
        self.impl.reset()
        self.rows.clear()
        self._last = None

    def step(self, inputs):
        out = self.impl.step(inputs)
        self._last = row = self.impl.probe()
        if self.keep_rows:
            self.rows.append(row)
        return out

    def drivers(self) -> dict[str, str]:
        """actuator -> the module(s) whose command reached it on the last tick ("" = none)."""
        row = self._last
        if row is None:
            return {a: "" for a, _, _ in self._winners}
        return {a: labels[row[i]] for a, i, labels in self._winners}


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
                   outputs: WorldOutputs = WorldOutputs(), max_ticks: int | None = None) -> int:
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
    ctl = WorldController(c, backend, disabled, keep_rows=bool(outputs.trace or outputs.vcd or outputs.html))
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
