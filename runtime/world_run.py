"""`herbertc simulate CIRCUIT --world SCENARIO`: a compiled circuit driving the robot."""
from __future__ import annotations

from pathlib import Path

from herbertc import ir
from herbertc.interface_of import interface
from herbertc.runtime.backends import make_controller
from herbertc.wires import trace_columns


class WorldController:
    """A backend controller plus the interface and `drivers()` the co-simulation loop wants."""

    def __init__(self, circuit: ir.Circuit, backend: str, disabled: set[str]):
        self.c = circuit
        self.impl = make_controller(circuit, backend, circuit.param_values, disabled)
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


def simulate_world(c: ir.Circuit, args, disabled: set[str]) -> int:
    from herbertc.runtime.cosim import run
    from herbertc.runtime.trace import write_csv, write_plot, write_vcd
    from herbertc.world.scenario import load_scenario
    if args.ticks is not None:
        from herbertc.cli import UsageError
        raise UsageError("--ticks is for --stimulus; give --seconds with --world")
    sc = load_scenario(args.world, args.seed)
    ctl = WorldController(c, args.backend, disabled)
    res = run(sc, ctl, binding=args.robot, robot=args.robot, duration=args.seconds)
    if args.trajectory:
        res.write_trajectory(args.trajectory)
    if args.trace:
        write_csv(args.trace, ctl.columns, ctl.rows)
    if args.vcd:
        write_vcd(args.vcd, ctl.columns, ctl.rows, float(c.clock_hz), c.name)
    if args.plot or args.animate:
        import tempfile
        from herbertc.world.plot import animate, plot_runs
        traj = args.trajectory
        if traj is None:
            traj = str(Path(tempfile.mkdtemp(prefix="herbertc")) / "trajectory.csv")
            res.write_trajectory(traj)
        if args.plot:
            plot_runs(sc, [traj], args.plot, title=f"{c.name} in {Path(args.world).name}")
        if args.animate:
            animate(sc, traj, args.animate)
    if args.html:
        from herbertc.viewer import write_run_page
        write_run_page(args.html, c, ctl.columns, ctl.rows, f"{c.name} in {Path(args.world).name}", sc, res,
                       res.robot)
    print(f"{c.name} in {Path(args.world).name}: {res.sim_time:.1f} s simulated on {args.backend}; "
          f"contacts {res.contacts}")
    return 0
