"""Maps, paths and animations of runs, in the manner of figures 5-15 and 5-16.

    python -m herbertc.world.plot SCENARIO.toml --plot map.png [run1.csv run2.csv ...]
    python -m herbertc.world.plot SCENARIO.toml --animate run.gif run.csv

--plot draws the walls, doors, furniture footprints (tables and chairs by their tops,
legs shown), cans, start and home, and every trajectory CSV given (a composite, like
TR 1151's "composite of 5 runs").  --animate draws the top-down view over time with each
IR beam (lit when its sensor sees something) and, if the CSV has driver_* columns, the
name of the module driving each actuator.
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path
from typing import Protocol, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from herbertc.errors import entry_point  # noqa: E402

from .infrared import IRRing  # noqa: E402
from .robot import HERBERT, RobotSpec, load_robot  # noqa: E402
from .scenario import Scenario, load_scenario  # noqa: E402

STYLE = {  # kind -> (face, edge, zorder)
    "wall": ("0.25", "0.1", 3), "door": ("#d9b380", "#8a6a3a", 4), "box": ("0.75", "0.3", 3),
    "bookcase": ("#8c6d4f", "#4a3520", 3), "table-top": ("none", "0.35", 2), "table-leg": ("0.3", "0.2", 3),
    "chair-seat": ("none", "0.55", 2), "chair-leg": ("0.45", "0.3", 3), "chair-back": ("0.6", "0.4", 3),
    "can": ("#c0392b", "#7b241c", 5), "leg": ("#2e86c1", "#1b4f72", 5),
}


def solid_style(s) -> tuple[str, str, int, bool]:
    """(face, edge, zorder, dashed outline) of a solid on the map: by kind, dark
    materials (low albedo, which the IR sees badly) drawn dark."""
    face, edge, z = STYLE.get(s.kind, ("0.7", "0.3", 3))
    if s.kind in ("box", "wall") and s.material.albedo < 0.4:
        face = "0.45" if s.kind == "box" else "0.05"
    return face, edge, z, s.kind in ("table-top", "chair-seat")


def draw_map(ax: plt.Axes, sc: Scenario, t: float | None = 0.0) -> None:
    """Static map: solids by kind (dark = low albedo), iron, lamps, start and home;
    people where they are at time t (None: leave them out)."""
    for s in sc.static_solids() + (sc.people_solids(t) if t is not None else []):
        face, edge, z, dashed = solid_style(s)
        if s.is_circle:
            ax.add_patch(Circle(s.center, s.radius, fc=face, ec=edge, lw=0.6, zorder=z))
        else:
            ax.add_patch(Polygon(s.footprint, closed=True, fc=face, ec=edge, lw=0.6, zorder=z,
                                 ls="--" if dashed else "-"))
    for r in sc.iron:
        ax.add_patch(Circle(r.center, r.radius, fc="none", ec="0.5", hatch="...", lw=0.3, zorder=1))
    for lamp in sc.lights:
        ax.add_patch(Circle(lamp.center, lamp.radius, fc="#fff5cc", ec="none", alpha=0.5, zorder=0))
    for p in sc.people:
        xs, ys = zip(*(list(p.path) + ([p.path[0]] if p.loop else [])))
        ax.plot(xs, ys, ":", color="#2e86c1", lw=0.8, zorder=1)
    marks = [(sc.start, "start", "green"), (sc.home, "home", "purple")]
    if (sc.home.x, sc.home.y) == (sc.start.x, sc.start.y):
        marks = [(sc.start, "start/home", "green")]
    for pose, label, color in marks:
        ax.plot(pose.x, pose.y, "o", color=color, ms=5, zorder=6)
        ax.annotate(label, (pose.x, pose.y), textcoords="offset points", xytext=(4, 4), fontsize=7, color=color)
    x0, y0, x1, y1 = sc.bounds()
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")


class Run(Protocol):
    """A run in memory (runtime.cosim.Result): trajectory columns and one row per tick."""

    columns: list[str]
    rows: list[tuple]


def read_csv(path: str | Path) -> dict[str, list[str]]:
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    return {h: [r[i] for r in body] for i, h in enumerate(head)}


def columns_of(run: str | Path | Run) -> dict[str, list]:
    """A run's trajectory by column: read from a CSV, or taken from the run's rows."""
    if isinstance(run, (str, Path)):
        return read_csv(run)
    return {h: [r[i] for r in run.rows] for i, h in enumerate(run.columns)}


def plot_runs(sc: Scenario, runs: Sequence[str | Path | Run], out: str | Path, title: str | None = None,
              labels: Sequence[str] | None = None) -> None:
    """A map with every run's path on it (figure 5-15/5-16 style composite).  A run is a
    trajectory CSV (labelled by its file name) or a run's result (labelled "run N")."""
    fig, ax = plt.subplots(figsize=(7, 7))
    draw_map(ax, sc)
    for i, run in enumerate(runs):
        d = columns_of(run)
        label = labels[i] if labels else Path(run).stem if isinstance(run, (str, Path)) else f"run {i + 1}"
        xs, ys = [float(v) for v in d["x_m"]], [float(v) for v in d["y_m"]]
        ax.plot(xs, ys, "-", lw=1.0, color=plt.cm.tab10(i % 10), zorder=7, label=label)
        hits = [j for j in range(1, len(xs)) if int(d["contacts"][j]) != int(d["contacts"][j - 1])]
        ax.plot([xs[j] for j in hits], [ys[j] for j in hits], "x", color="red", ms=6, zorder=8)
        if "tip_x_m" in d:  # a run with the arm: the fingertips' path, dotted
            ax.plot([float(v) for v in d["tip_x_m"]], [float(v) for v in d["tip_y_m"]], ":", lw=1.0,
                    color=plt.cm.tab10(i % 10), zorder=7)
    if runs:
        ax.plot([], [], "x", color="red", ms=6, label="contact")
        ax.legend(fontsize=7, loc="upper right")
    ax.set_title(title or f"{sc.name}: {len(runs)} run(s)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def beam_layout(sc: Scenario, spec: RobotSpec) -> dict[str, list[tuple[float, float, float]]]:
    """Each IR ring's beams in the robot's frame, as drawn: (mount bearing, beam
    direction, length), radians and metres; a dead or blocked sensor is a 3 cm stub.
    Built with the run's own draws (seed, ring index), so the beams are the run's."""
    radius = spec.base.diameter / 2
    out = {}
    for i, r in enumerate(spec.rings):
        ring = IRRing(r, radius, sc.seed, i)
        dirs = ring.beam_directions()
        out[r.name] = [(float(ring.bearings[j]), float(dirs[j]), float(ring.ranges[j]) if ring.working[j] else 0.03)
                       for j in range(r.count)]
    return out


def animate(sc: Scenario, run: str | Path | Run, out: str | Path, robot: RobotSpec | None = None,
            fps: int = 10, max_frames: int = 200) -> int:
    """A GIF of a run (a trajectory CSV or a run's result): the robot, its IR beams
    (lit = seeing) and who drives what.

    Frames are subsampled to at most `max_frames`; returns the number written.
    """
    spec = robot or load_robot(HERBERT)
    d = columns_of(run)
    n = len(d["time_s"])
    every = max(1, math.ceil(n / max_frames))
    frames = list(range(0, n, every))
    radius = spec.base.diameter / 2
    rings = beam_layout(sc, spec)
    drivers = [k for k in d if k.startswith("driver_")]
    # the overlay text gets its own strip above the map, never over the walls
    fig, ax = plt.subplots(figsize=(6, 6 + 0.14 * (len(drivers) + 1)))
    draw_map(ax, sc, None)
    body = Circle((0, 0), radius, fc="#f4d03f", ec="k", lw=0.8, zorder=9)
    ax.add_patch(body)
    nose, = ax.plot([], [], "k-", lw=1.5, zorder=10)
    beams = {name: [ax.plot([], [], "-", lw=0.8, zorder=8)[0] for _ in r] for name, r in rings.items()}
    path_line, = ax.plot([], [], "-", color="0.4", lw=0.6, zorder=7)
    strip = 0.14 * (len(drivers) + 1) / fig.get_figheight()
    fig.tight_layout(rect=(0, 0, 1, 1 - strip - 0.01))
    label = fig.text(0.01, 0.995, "", va="top", fontsize=7, family="monospace")
    legs = [Circle(s.center, s.radius, fc="#2e86c1", ec="none", zorder=9) for s in sc.people_solids(0.0)]
    for c in legs:
        ax.add_patch(c)

    def update(k: int):
        i = frames[k]
        t, x, y = float(d["time_s"][i]), float(d["x_m"][i]), float(d["y_m"][i])
        h = math.radians(float(d["heading_deg"][i]))
        body.center = (x, y)
        nose.set_data([x, x + radius * math.cos(h)], [y, y + radius * math.sin(h)])
        for name, ring in rings.items():
            bits = int(d.get(f"ir_{name}", ["0"] * n)[i], 16)
            for j, (line, (mount, direction, r)) in enumerate(zip(beams[name], ring)):
                ox, oy = x + radius * math.cos(h + mount), y + radius * math.sin(h + mount)
                line.set_data([ox, ox + r * math.cos(h + direction)], [oy, oy + r * math.sin(h + direction)])
                lit = bits >> j & 1
                line.set_color(("#e74c3c" if name == "bottom" else "#8e44ad") if lit else "0.8")
                line.set_alpha(1.0 if lit else 0.5)
        path_line.set_data([float(v) for v in d["x_m"][: i + 1]], [float(v) for v in d["y_m"][: i + 1]])
        for c, s in zip(legs, sc.people_solids(t)):
            c.center = s.center
        text = f"t={t:6.1f} s  contacts={d['contacts'][i]}  {'STALLED' if int(d['stalled'][i]) == 1 else ''}"
        for k2 in drivers:
            text += f"\n{k2[7:]:>10}: {d[k2][i]}"
        label.set_text(text)
        return []

    anim = FuncAnimation(fig, update, frames=len(frames), blit=False)
    anim.save(out, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return len(frames)


@entry_point
def main(argv: list[str] | None = None) -> int:
    from herbertc.cli_args import output_path, positive_int
    from herbertc.outputs import atomic_output
    ap = argparse.ArgumentParser(prog="python -m herbertc.world.plot", description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("csv", nargs="*", help="trajectory CSVs from runtime.cosim")
    ap.add_argument("--plot", metavar="PNG", type=output_path(".png", ".svg", ".pdf"), help="map + paths of every CSV")
    ap.add_argument("--animate", metavar="GIF", type=output_path(".gif"), help="animation of the first CSV")
    ap.add_argument("--robot", default=str(HERBERT))
    ap.add_argument("--frames", type=positive_int, default=200)
    a = ap.parse_args(argv)
    sc = load_scenario(a.scenario)
    if a.plot:
        with atomic_output(a.plot) as tmp:
            plot_runs(sc, a.csv, tmp)
    if a.animate:
        if not a.csv:
            ap.error("--animate needs a trajectory CSV")
        with atomic_output(a.animate) as tmp:
            animate(sc, a.csv[0], tmp, load_robot(a.robot), max_frames=a.frames)
    if not (a.plot or a.animate):
        ap.error("give --plot and/or --animate")
    return 0


if __name__ == "__main__":
    sys.exit(main())
