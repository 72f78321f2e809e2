"""World subcommands: `herbertc plot` (trajectories on a map) and `herbertc striper`
(a disparity image with the LOVP chain's can and rejected candidates)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from .errors import UsageError, UserError
from .cli_args import finite_float, output_path, seed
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


def _pose(text: str) -> tuple[float, float, float]:
    from .units import dimension, parse_quantity, si
    parts = [t.strip() for t in text.split(",")]
    if len(parts) != 3:
        raise UsageError(f"--pose {text}: expected X,Y,HEADING (e.g. --pose 1.5,2,90 or --pose 5ft,3ft,90deg)")
    out = []
    for k, (part, dim) in enumerate(zip(parts, ("length", "length", "angle"))):
        q = parse_quantity(part)
        if q is None:
            try:
                v = float(part)
            except ValueError:
                raise UsageError(f"--pose {text}: '{part}' is not a number")
            out.append(math.radians(v) if dim == "angle" else v)
        elif dimension(q[1]) != dim:
            raise UsageError(f"--pose {text}: '{part}' is not a{'n' if dim == 'angle' else ''} {dim}")
        else:
            out.append(float(si(*q)))
        if not math.isfinite(out[-1]):
            raise UsageError(f"--pose {text}: '{part}' is not a finite number")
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


def cmd_plot(args) -> int:
    from herbertc.world.plot import plot_runs
    from herbertc.world.scenario import load_scenario
    sc = load_scenario(args.world)
    runs = [_read_run(r) for r in args.runs]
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
