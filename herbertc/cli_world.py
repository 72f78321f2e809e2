"""World subcommands: `herbertc plot` (trajectories on a map) and `herbertc striper`
(a disparity image with the LOVP chain's can and rejected candidates)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from .errors import UsageError, UserError
from .cli_args import finite_float, output_path, positive_int, positive_seconds, seed
from .outputs import atomic_output

IMAGE_FORMATS = (".png", ".svg", ".pdf")


def register(sub) -> None:
    p = sub.add_parser("plot", help="draw one or more trajectory CSVs on their scenario's map")
    p.add_argument("runs", nargs="+", metavar="RUN.csv")
    p.add_argument("--world", required=True, metavar="SCENARIO", help="the scenario the runs were made in")
    p.add_argument("-o", dest="output", required=True, type=output_path(*IMAGE_FORMATS), metavar="OUT.png",
                   help="the map (.png, .svg or .pdf)")
    p.set_defaults(func=cmd_plot)
    p = sub.add_parser("striper", help="one laser-striper sweep from a pose, with the LOVP chain's verdict; "
                                        "--calibrate writes the Seek level's calibration table")
    p.add_argument("scenario", metavar="SCENARIO", nargs="?")
    p.add_argument("--calibrate", action="store_true",
                   help="image a plane at the workspace's near and far boundaries and a post at the grab zone's "
                        "edges (TR 1151 §4.3) and write the constants circuits/vision.hb imports to -o FILE.hb")
    p.add_argument("--pose", metavar="X,Y,HEADING",
                   help="metres, metres, degrees counter-clockwise from east (units allowed: 3ft,2ft,90deg)")
    p.add_argument("--seed", type=seed, default=None, help="override the scenario's seed (an integer >= 0)")
    p.add_argument("--time", type=finite_float, default=0.0, metavar="S", help="scenario time (people move)")
    p.add_argument("-o", dest="output", required=True, type=output_path(*IMAGE_FORMATS, ".hb"), metavar="IMAGE.png",
                   help="the disparity image with a legend (.png, .svg or .pdf); with --calibrate, the table (.hb)")
    p.set_defaults(func=cmd_striper)
    p = sub.add_parser("world", help="world files: `world generate` writes a seeded office layout")
    p.set_defaults(func=lambda a: _world_usage())
    wsub = p.add_subparsers(dest="world_cmd", parser_class=type(p))
    g = wsub.add_parser("generate", help="a seeded office layout (rooms, corridors, doors, furniture, posts) "
                        "as a scenario file")
    g.add_argument("--seed", type=seed, required=True, help="the layout's seed (an integer >= 0); the same "
                   "seed writes the same file")
    g.add_argument("--rooms", type=_rooms, default=None, metavar="N", help="grid cells, 1..12 (default: 2-6, drawn)")
    g.add_argument("--dark", type=_fraction, default=0.3, metavar="F",
                   help="the chance that each item is dark, 0..1 (default 0.3; 0: light materials only)")
    g.add_argument("--duration", type=positive_seconds, default=150.0, metavar="S",
                   help="the scenario's run length in seconds (default 150)")
    g.add_argument("-o", dest="output", required=True, type=output_path(".toml"), metavar="LAYOUT.toml")
    g.set_defaults(func=cmd_generate)


def _world_usage() -> int:
    raise UsageError("give a subcommand: generate\n  help: run `herbertc world generate --help`")


def _rooms(text: str) -> int:
    import argparse
    v = positive_int(text)
    if v > 12:
        raise argparse.ArgumentTypeError(f"{v}: expected 1..12 rooms")
    return v


def _fraction(text: str) -> float:
    import argparse
    v = finite_float(text)
    if not 0.0 <= v <= 1.0:
        raise argparse.ArgumentTypeError(f"{v:g}: expected a fraction 0..1")
    return v


def cmd_generate(args) -> int:
    from herbertc.world.generate import generate_layout
    lay = generate_layout(args.seed, rooms=args.rooms, dark=args.dark, duration=args.duration)
    with atomic_output(args.output) as tmp:
        Path(tmp).write_text(lay.text, encoding="utf-8")
    sc = lay.scenario()
    print(f"{args.output}: {lay.rooms} room(s){', corridor ' + lay.corridor if lay.corridor else ''}; "
          f"{len(sc.doors)} door(s), {len(sc.posts)} post(s), "
          f"{len(sc.tables) + len(sc.chairs) + len(sc.bookcases) + len(sc.boxes)} piece(s) of furniture")
    return 0


def _pose(text: str, flag: str = "--pose") -> tuple[float, float, float]:
    """X,Y,HEADING in metres, metres, degrees (or with units: 5ft,3ft,90deg)."""
    from .units import dimension, parse_quantity, si
    parts = [t.strip() for t in text.split(",")]
    if len(parts) != 3:
        raise UsageError(f"{flag} {text}: expected X,Y,HEADING (e.g. {flag} 1.5,2,90 or {flag} 5ft,3ft,90deg)")
    out = []
    for k, (part, dim) in enumerate(zip(parts, ("length", "length", "angle"))):
        q = parse_quantity(part)
        if q is None:
            try:
                v = float(part)
            except ValueError:
                raise UsageError(f"{flag} {text}: '{part}' is not a number")
            out.append(math.radians(v) if dim == "angle" else v)
        elif dimension(q[1]) != dim:
            raise UsageError(f"{flag} {text}: '{part}' is not a{'n' if dim == 'angle' else ''} {dim}")
        else:
            out.append(float(si(*q)))
        if not math.isfinite(out[-1]):
            raise UsageError(f"{flag} {text}: '{part}' is not a finite number")
    return out[0], out[1], out[2]


@dataclass
class _Run:
    """A trajectory CSV, read and checked (what world.plot draws)."""

    columns: list[str]
    rows: list[tuple]


_NEEDED = ("time_s", "x_m", "y_m", "heading_deg", "stalled", "contacts")


def _read_run(path: str) -> _Run:
    import csv
    try:
        with open(path, encoding="utf-8", newline="") as f:
            text = f.read()
    except OSError as e:
        raise UserError(path, f"cannot read the run: {e.strerror}") from None
    except UnicodeDecodeError:
        raise UserError(path, "not a trajectory CSV (not UTF-8 text)") from None
    rows = list(csv.reader(text.splitlines()))
    hint = "write one with simulate --world ... --trajectory RUN.csv"
    if not rows or tuple(rows[0][:len(_NEEDED)]) != _NEEDED:
        raise UserError(path, "not a trajectory CSV", 1, 1, text=text, hint=f"its header starts {','.join(_NEEDED)}; {hint}")
    head = rows[0]
    for ln, row in enumerate(rows[1:], start=2):
        if len(row) != len(head):
            raise UserError(path, f"row has {len(row)} cells but the header has {len(head)}", ln, 1, text=text)
        for i, name in enumerate(_NEEDED):
            try:
                v = float(row[i])
            except ValueError:
                v = math.nan
            if not math.isfinite(v):
                col = sum(len(c) + 1 for c in row[:i]) + 1
                raise UserError(path, f"{name} '{row[i]}' is not a finite number", ln, col, text=text)
    return _Run(head, [tuple(r) for r in rows[1:]])


def _outside(sc, run: _Run) -> str | None:
    """Where a trajectory leaves the world's bounds (the extent of its solids, with the
    robot's radius to spare), or None."""
    x0, y0, x1, y1 = sc.bounds(margin=0.25)
    for row in run.rows:
        x, y = float(row[1]), float(row[2])
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            return (f"the trajectory leaves the bounds of {{world}} (x {x0:.2f}..{x1:.2f} m, y {y0:.2f}..{y1:.2f} m) at "
                    f"t = {float(row[0]):.2f} s, ({x:.2f} m, {y:.2f} m)")
    return None


def cmd_plot(args) -> int:
    from herbertc.world.plot import plot_runs
    from herbertc.world.scenario import load_scenario
    sc = load_scenario(args.world)
    runs = [_read_run(r) for r in args.runs]
    for path, run in zip(args.runs, runs):
        warning = _outside(sc, run)
        if warning:
            import sys
            print(f"{path}: warning: {warning.format(world=args.world)}; was the run made in another world?",
                  file=sys.stderr)
    with atomic_output(args.output) as tmp:
        plot_runs(sc, runs, tmp, labels=[Path(r).stem for r in args.runs])
    print(args.output)
    return 0


def cmd_striper(args) -> int:
    if args.calibrate:
        return _calibrate(args)
    if args.scenario is None or args.pose is None:
        raise UsageError("striper: give SCENARIO and --pose X,Y,HEADING (or --calibrate -o TABLE.hb)")
    if Path(args.output).suffix == ".hb":
        raise UsageError(f"-o {args.output}: an image is .png, .svg or .pdf (a .hb table is written by --calibrate)")
    from herbertc.world.scenario import load_scenario
    from herbertc.world.striper_image import render_striper_image
    pose = _pose(args.pose)
    sc = load_scenario(args.scenario, args.seed)
    with atomic_output(args.output) as tmp:
        rep = render_striper_image(sc.solids(args.time), pose, tmp, seed=sc.seed if hasattr(sc, "seed") else 0)
    found = f"can at x={rep.x}, y={rep.y}, disparity={rep.disparity}" if rep.seen else "no can"
    print(f"{args.output}: {found}; {len(rep.rejected)} rejected candidate(s)")
    return 0


def _calibrate(args) -> int:
    from herbertc.world.striper_calibration import calibrate, write_table
    if args.scenario is not None or args.pose is not None or args.time != 0.0:
        raise UsageError("striper --calibrate takes no SCENARIO, --pose or --time: it images its own planes")
    if Path(args.output).suffix != ".hb":
        raise UsageError(f"-o {args.output}: --calibrate writes a .hb table (e.g. -o circuits/devices/striper-calibration.hb)")
    cal = calibrate(seed=args.seed or 0)
    with atomic_output(args.output) as tmp:
        Path(tmp).write_text(write_table(cal), encoding="utf-8")
    print(f"{args.output}: ALIGN slice {cal.ws_left}..{cal.ws_right}; APPROACH region {cal.x0}.."
          f"{cal.x0 + 8 * cal.bin_width - 1} in bins of {cal.bin_width}")
    return 0
