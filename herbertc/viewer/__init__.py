"""`herbertc view`: a run as one self-contained HTML page (no server, no network:
script, style, data and the subsumption diagram are inlined).

    build_page(circuit, trace, world=None) -> str
        trace: the run's trace (viewer.trace.Table of the CSV `simulate --trace` writes)
        world: WorldRun(scenario, trajectory Table, robot spec) for world runs

The page (assets/viewer.js) replays the run tick by tick: the diagram `herbertc
diagram` draws with the winning module's path to each actuator lit, each module's
packets and mode memory, waveforms, the map for world runs, a search box.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from herbertc import ir
from herbertc.errors import UserError
from herbertc.types import BitT, EnumT, TwoWireT
from herbertc.wires import trace_columns

from .paths import routes
from .svg import diagram_svg
from .trace import Table, read_table, rle

__all__ = ["build_page", "page_data", "write_page", "write_run_page", "read_trace", "read_trajectory", "WorldRun", "WINNER"]

WINNER = ".winner"  # the trace column `<actuator>.winner` (the module whose command reaches it)


@dataclass
class WorldRun:
    scenario: object  # herbertc.world.scenario.Scenario
    trajectory: Table
    robot: object = None  # RobotSpec; None: Herbert
    scans: list = field(default_factory=list)  # world.body.Scan: the striper's sweeps (not in the CSVs)


def read_trace(path: str | Path) -> Table:
    return read_table(path, "trace", "tick", hint="write one with `herbertc simulate ... --trace run.csv`")


def read_trajectory(path: str | Path) -> Table:
    return read_table(path, "trajectory", "time_s",
                      hint="write one with `herbertc simulate ... --world SCENARIO --trajectory traj.csv`")


def _kind(t) -> str:
    if isinstance(t, BitT):
        return "bit"
    if isinstance(t, (EnumT, TwoWireT)):
        return "enum"
    return "int"


def _check_trace(c: ir.Circuit, trace: Table, where: str) -> None:
    def wires(names):  # winner columns may be there or not (traces from before they existed)
        return [h for h in names if not (h.endswith(WINNER) and h[: -len(WINNER)] in c.actuators)]
    want = wires(col.name for col in trace_columns(c))
    have = wires(trace.header[1:])
    if have != want:
        missing = [w for w in want if w not in have]
        extra = [h for h in have if h not in want]
        detail = (f"missing {', '.join(missing[:5])}" if missing else "") + ("; " if missing and extra else "") \
            + (f"unexpected {', '.join(extra[:5])}" if extra else "") or "columns in another order"
        raise UserError(where, f"this trace was not written by circuit '{c.name}' as it is now ({detail})", 1, 1,
                        "give --circuit the .hb file that `simulate --trace` ran, as it was then")


def page_data(c: ir.Circuit, trace: Table, world: WorldRun | None = None, title: str = "",
              where: str = "trace") -> dict:
    _check_trace(c, trace, where)
    from herbertc import diagram
    model = diagram.build(c)
    svg, vids, eids = diagram_svg(model)
    cols = {col.name: col for col in trace_columns(c)}
    columns = []
    for h in trace.header[1:]:
        if h in cols and cols[h].group != "winner":
            columns.append({"name": h, "group": cols[h].group, "kind": _kind(cols[h].type)})
        else:
            columns.append({"name": h, "group": "winner", "kind": "enum"})
    modules = []
    for mod in c.modules.values():
        modules.append({"name": mod.name, "v": vids.get(model.aliases.get(mod.key, mod.key)),
                        "outs": [o.label for o in mod.outputs], "mode": mod.mode.name if mod.mode else None,
                        "level": mod.level})
    nodes = [{"name": n.id, "v": vids.get(model.aliases.get(n.key, n.key))} for n in c.nodes.values()]
    acts = []
    for a_name, per in routes(c, model).items():
        rs = {}
        for name, r in per.items():
            rs[name] = {"v": [vids[v] for v in r.vertices if v in vids],
                       "e": sorted({e for uv in r.edges for e in eids.get(uv, [])}),
                       "d": [vids[v] for v in r.dominant if v in vids]}
        acts.append({"name": a_name, "winner": a_name + WINNER if a_name + WINNER in trace.columns else None,
                     "routes": rs})
    data = {"title": title or c.name, "circuit": c.name, "clock_hz": float(c.clock_hz), "ticks": trace.ticks,
            "columns": columns, "runs": {h: rle(trace.columns[h]) for h in trace.header[1:]},
            "modules": modules, "nodes": nodes, "actuators": acts, "svg": svg, "world": None}
    if world is not None:
        from .world import world_data
        data["world"] = world_data(world, trace.ticks)
    return data


def _asset(name: str) -> str:
    return resources.files(__package__).joinpath("assets", name).read_text(encoding="utf-8")


def build_page(c: ir.Circuit, trace: Table, world: WorldRun | None = None, title: str = "",
               where: str = "trace") -> str:
    data = json.dumps(page_data(c, trace, world, title, where), separators=(",", ":"), sort_keys=True)
    data = data.replace("</", "<\\/")  # never ends the <script> element early
    html = _asset("page.html")
    return (html.replace("/*STYLE*/", _asset("viewer.css"))
                .replace("/*SCRIPT*/", _asset("viewer.js"))
                .replace("{{DATA}}", data)
                .replace("{{TITLE}}", _escape(title or c.name)))


def _escape(s: str) -> str:
    from html import escape
    return escape(s, quote=True)


def write_page(path: str | Path, c: ir.Circuit, trace: Table, world: WorldRun | None = None, title: str = "",
               where: str = "trace") -> None:
    from herbertc.outputs import atomic_write
    atomic_write(path, build_page(c, trace, world, title, where))


def write_run_page(path: str | Path, c: ir.Circuit, columns, rows, title: str, scenario=None, result=None,
                   robot=None) -> None:
    """`simulate --html`: the page of a run just made, read back from the trace (and
    trajectory) exactly as `simulate --trace` writes them, so the page of a run and
    `herbertc view` of its files are the same."""
    import tempfile
    from herbertc.runtime.trace import write_csv
    with tempfile.TemporaryDirectory(prefix="herbertc-view-") as tmp:
        write_csv(str(Path(tmp) / "trace.csv"), columns, rows)
        trace = read_trace(Path(tmp) / "trace.csv")
        world = None
        if scenario is not None:
            result.write_trajectory(Path(tmp) / "trajectory.csv")
            world = WorldRun(scenario, read_trajectory(Path(tmp) / "trajectory.csv"), robot,
                             list(getattr(result, "scans", [])))
    write_page(path, c, trace, world, title)
