"""`herbertc view RUN.csv --circuit FILE -o run.html`: a trace (and, for world runs,
its trajectory) as one self-contained HTML replay (herbertc/viewer, docs/viewer.md)."""
from __future__ import annotations

from pathlib import Path

from .cli_args import output_path, seed
from .errors import UsageError


def register(sub) -> None:
    p = sub.add_parser("view", help="a run as one self-contained HTML page: diagram lit by the winner, waveforms, map")
    p.add_argument("trace", metavar="RUN.csv", help="the trace `simulate --trace` wrote")
    p.add_argument("--circuit", required=True, metavar="CIRCUIT", help="the .hb file the run was made with")
    p.add_argument("--world", metavar="SCENARIO", help="(world runs) the scenario, to draw the map")
    p.add_argument("--trajectory", metavar="TRAJ.csv", help="(world runs) the trajectory `simulate --trajectory` wrote")
    p.add_argument("--seed", type=seed, metavar="N", help="(world runs) the seed the run used, if not the scenario's")
    p.add_argument("--robot", metavar="BINDING.toml", help="(world runs) the --robot file the run used, if any")
    p.add_argument("-o", dest="output", required=True, type=output_path(".html", ".htm"), metavar="OUT.html")
    p.set_defaults(func=cmd_view)


def _compile(path: str):
    """The circuit (herbertc.load), its warnings printed; CircuitError when it has errors."""
    import sys
    from .api import load
    c = load(path)
    if c.warnings_text:
        print(c.warnings_text, end="", file=sys.stderr)
    return c


def cmd_view(args) -> int:
    from .viewer import WorldRun, read_trace, read_trajectory, write_page
    if bool(args.world) != bool(args.trajectory):
        raise UsageError("--world and --trajectory go together (the map needs both the scenario and the path)")
    res = _compile(args.circuit)
    trace = read_trace(args.trace)
    world = None
    title = f"{res.ir.name}: {Path(args.trace).name}"
    if args.world:
        from herbertc.world.robot import load_robot
        from herbertc.world.scenario import load_scenario
        world = WorldRun(load_scenario(args.world, args.seed), read_trajectory(args.trajectory),
                         load_robot(args.robot) if args.robot else None)
        title = f"{res.ir.name} in {Path(args.world).name}"
    write_page(args.output, res.ir, trace, world, title, where=args.trace)
    print(args.output)
    return 0
