"""The map of a world run for the page: solids (styled as world/plot.py draws them),
start and home, the trajectory, each IR ring's beams in the robot's frame and, per
tick, which beams see something (run-length encoded like every other wire); for runs
with the arm its side view (arm.py), with the striper its sweeps (striper.py)."""
from __future__ import annotations

from matplotlib.colors import to_hex

from herbertc.errors import UserError
from herbertc.world.plot import beam_layout, solid_style
from herbertc.world.robot import HERBERT, load_robot

from .trace import rle

RING_COLOURS = {"bottom": "#e74c3c", "top": "#8e44ad"}


def _colour(c: str) -> str:
    return "none" if c == "none" else to_hex(c)


def world_data(run, ticks: int) -> dict:
    sc, traj = run.scenario, run.trajectory
    spec = run.robot or load_robot(HERBERT)
    if traj.ticks != ticks:
        raise UserError(None, f"the trajectory has {traj.ticks} rows and the trace {ticks}: they are not one run",
                        hint="give the --trajectory and --trace of the same `simulate --world` run")
    solids = []
    for s in sorted(sc.static_solids(), key=lambda s: solid_style(s)[2]):
        face, edge, _, dashed = solid_style(s)
        d = {"k": s.kind, "fc": _colour(face), "ec": _colour(edge), "dash": dashed}
        if s.is_circle:
            d.update(c=[round(s.center[0], 4), round(s.center[1], 4)], r=round(s.radius, 4))
        else:
            d["f"] = [[round(x, 4), round(y, 4)] for x, y in s.footprint]
        solids.append(d)
    rings = [{"name": name, "colour": RING_COLOURS.get(name, "#8e44ad"),
              "beams": [[round(a, 5), round(b, 5), round(r, 4)] for a, b, r in beams],
              "lit": rle(traj.columns.get(f"ir_{name}", ["0"] * ticks))}
             for name, beams in beam_layout(sc, spec).items()]
    col = traj.columns
    r3 = lambda v: round(float(v), 3)  # noqa: E731
    circles = {"iron": [[r3(i.center[0]), r3(i.center[1]), r3(i.radius)] for i in sc.iron],
               "lights": [[r3(lamp.center[0]), r3(lamp.center[1]), r3(lamp.radius)] for lamp in sc.lights],
               "people": [[[r3(x), r3(y)] for x, y in list(p.path) + ([p.path[0]] if p.loop else [])]
                          for p in sc.people]}
    from .arm import side_view
    from .striper import scans_data
    extra = {"arm": side_view(sc, traj), "striper": scans_data(run.scans, [float(v) for v in col["time_s"]])}
    return {**extra, "name": sc.name, "bounds": [round(v, 3) for v in sc.bounds()], "solids": solids, **circles,
            "start": [sc.start.x, sc.start.y], "home": [sc.home.x, sc.home.y], "radius": spec.base.diameter / 2,
            "x": [round(float(v), 3) for v in col["x_m"]], "y": [round(float(v), 3) for v in col["y_m"]],
            "h": [round(float(v), 1) for v in col["heading_deg"]],
            "contacts": rle(col["contacts"]), "stalled": rle(col["stalled"]), "rings": rings}
