"""The `herbertc` command line.

Exit codes (herbertc.errors.Exit; docs/cli.md): 0 success (warnings allowed), 1 errors in
the input (a circuit, stimulus, scenario or binding; `diff`: the circuits differ), 2 usage
errors (the command line is wrong, including an output path that cannot be written),
3 an internal error (a bug in herbertc), 130 interrupted by Ctrl-C (no partial output is
left).  Bad input never produces a Python traceback (set HERBERTC_DEBUG=1 to see one for
an internal error).
"""
from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path
from typing import Sequence

from . import __version__
from .cli_args import error_limit, output_path, positive_int, positive_seconds, seed
from .diagnostics import DEFAULT_MAX_ERRORS
from .errors import CircuitError, Exit, UsageError, entry_point, run_too_long
from .outputs import atomic_write, check_output_dir, check_output_path
from .runlimit import TIME_LIMIT, RunLimit, default_limit
from .wires import trace_columns

# Modules that add subcommands, each with register(subparsers) setting `func` on its parsers.
# Add a subcommand module by adding its name here.
SUBCOMMANDS = (
    "herbertc.cli_review",
    "herbertc.cli_world",
    "herbertc.experiment.cli",
    "herbertc.cli_view",
    "herbertc.cli_info",
)

EXIT_CODES = """exit codes:
  0    success (warnings allowed); diff: no semantic difference
  1    errors in the input (circuit, stimulus, scenario, binding)
  2    usage error: a wrong flag or value, an output path that cannot be written
  3    internal error: a bug in herbertc (HERBERTC_DEBUG=1 shows the traceback)
  130  interrupted (Ctrl-C); no partial output is left behind
diff, like diff(1): 0 same meaning, 1 the circuits differ, 2 a circuit does not compile or a usage error
see docs/cli.md for every command and flag"""

# --ticks / --seconds beyond the default limit (runlimit.py: 1,000,000 ticks, fewer when the
# trace would not fit in memory) are refused unless --max-ticks is given.
MAX_TICKS = TIME_LIMIT

PLOT_FORMATS = (".png", ".svg", ".pdf")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse would print usage and exit 2 itself; keep it, clearer
        raise UsageError(f"{message}\n  help: run `{self.prog} --help`")


def _add_run_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("-P", dest="params", action="append", default=[], metavar="NAME=VALUE",
                   help="override a parameter, e.g. -P deposit.hold=1.5s")
    p.add_argument("--disable-level", action="append", default=[], metavar="LEVEL",
                   help="switch a level of competence off (its board's shutdown switch, §2.3)")
    p.add_argument("--kill", action="append", default=[], metavar="MODULE", help="switch one module off")


def build_parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="herbertc", description="Compiler and simulator for Connell's colony architecture (.hb circuits).",
                 epilog=EXIT_CODES, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=f"herbertc {__version__}")
    sub = ap.add_subparsers(dest="cmd", parser_class=_Parser)
    p = sub.add_parser("check", help="check circuits and report every problem")
    p.set_defaults(func=cmd_check)
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument("-P", dest="params", action="append", default=[], metavar="NAME=VALUE",
                   help="check with a parameter overridden, e.g. -P deposit.hold=1.5s")
    p.add_argument("--format", choices=["text", "json"], default="text",
                   help="json: one JSON array of diagnostics on stdout (docs/schema/diagnostics.schema.json)")
    p.add_argument("--hardware", action="store_true",
                   help="also check each board's budget (RAM, operations per packet, serial links; docs/multiprocessor.md)")
    p.add_argument("--max-errors", type=error_limit, default=DEFAULT_MAX_ERRORS, metavar="N",
                   help=f"show the first N errors and stop checking once there are N (default {DEFAULT_MAX_ERRORS}; "
                        "0: no limit; --format json lists every error)")
    p = sub.add_parser("compile", help="emit a step function")
    p.set_defaults(func=cmd_compile)
    p.add_argument("file", metavar="FILE")
    p.add_argument("--backend", choices=["py", "c"], default="py", help="py: one Python module (default); c: NAME.h and NAME.c")
    p.add_argument("-o", dest="output", metavar="PATH",
                   help="output file OUT.py (py) or directory, created if missing (c); default: stdout (py)")
    p.add_argument("--standalone", action="store_true",
                   help="(c only) also write main.c: sensor rows on stdin, actuator rows on stdout")
    p.add_argument("--per-board", action="store_true",
                   help="(c only) one freestanding C unit per board, hb_serial.[ch] and boards.json (docs/multiprocessor.md)")
    p.add_argument("--dump-ir", action="store_true", help="print the IR (entities, schedule) instead of code")
    p.add_argument("-P", dest="params", action="append", default=[], metavar="NAME=VALUE",
                   help="compile with a parameter's default overridden")
    from .hardware.cli import add_harness_flags
    add_harness_flags(p)
    p = sub.add_parser("simulate", help="run a circuit against a stimulus or a world",
                       epilog=f"--ticks and --seconds are limited to {MAX_TICKS:,} controller ticks, fewer when "
                              "the trace would not fit in half the available memory (--max-ticks sets the limit)")
    p.set_defaults(func=cmd_simulate)
    p.add_argument("file", metavar="CIRCUIT")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--stimulus", metavar="STIM", help="scripted sensor values (.toml phases or .csv rows)")
    src.add_argument("--world", metavar="SCENARIO", help="a world scenario (.toml)")
    p.add_argument("--ticks", type=positive_int, metavar="N", help="(stimulus) ticks to run (default: the stimulus' length)")
    p.add_argument("--seconds", type=positive_seconds, metavar="S", help="(world) simulated seconds (default: the scenario's)")
    p.add_argument("--max-ticks", type=positive_int, default=None, metavar="N",
                   help=f"refuse runs longer than N controller ticks (default {MAX_TICKS:,}, or what fits in memory)")
    p.add_argument("--seed", type=seed, metavar="N", help="(world) override the scenario's seed (an integer >= 0)")
    p.add_argument("--start", metavar="X,Y,HEADING",
                   help="(world) override the start pose: metres, metres, degrees CCW from east (units allowed: "
                        "5ft,3ft,90deg); checked like the scenario's own")
    p.add_argument("--backend", choices=["ref", "py", "c"], default="py",
                   help="ref: the reference evaluator; py: generated Python (default); c: generated C (needs cc)")
    p.add_argument("--trace", type=output_path(".csv", devices=True), metavar="OUT.csv", help="every wire, one row per tick")
    p.add_argument("--vcd", type=output_path(".vcd", devices=True), metavar="OUT.vcd", help="every wire as a waveform (GTKWave)")
    p.add_argument("--plot", type=output_path(*PLOT_FORMATS), metavar="OUT.png",
                   help="stimulus: a timing diagram; world: the path on the map (.png, .svg or .pdf)")
    p.add_argument("--html", type=output_path(".html", ".htm"), metavar="OUT.html",
                   help="the run as a self-contained HTML replay (docs/viewer.md)")
    p.add_argument("--trajectory", type=output_path(".csv", devices=True), metavar="OUT.csv", help="(world) pose per tick")
    p.add_argument("--animate", type=output_path(".gif"), metavar="OUT.gif", help="(world) top-down animation")
    p.add_argument("--robot", metavar="BINDING.toml",
                   help="(world) robot binding: which device drives each sensor and actuator "
                        "(default: herbert; see docs/world.md, \"Binding a circuit to the robot\")")
    _add_run_flags(p)
    from .hardware.cli import add_flags as add_hardware_flags
    add_hardware_flags(p)
    for name in SUBCOMMANDS:
        importlib.import_module(name).register(sub)
    return ap


@entry_point
def main(argv: list[str] | None = None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    if args.cmd is None:
        ap.print_help()
        return Exit.USAGE
    return args.func(args)


def _load(path: str, params: list[str], kill: Sequence[str] = (), disable_level: Sequence[str] = (),
          max_errors: int | None = None):
    """The circuit (herbertc.load) with its warnings printed; CircuitError when it has errors."""
    from .api import load, parse_params
    c = load(path, params=parse_params(params), kill=kill, disable_levels=disable_level, max_errors=max_errors)
    if c.warnings_text:
        print(c.warnings_text, end="", file=sys.stderr)
    return c


def _budget_warnings(c) -> None:
    """`check --hardware`: W0901 for each board over its limits (herbertc/hardware)."""
    from .api import board_warnings
    text = board_warnings(c)[1]
    if text:
        print(text, end="", file=sys.stderr)


def cmd_check(args) -> int:
    if args.format == "json":
        from .check_json import cmd_check_json
        return cmd_check_json(args)
    status = 0
    for f in args.files:
        try:
            c = _load(f, args.params, max_errors=args.max_errors)
            if getattr(args, "hardware", False):
                _budget_warnings(c)
        except CircuitError as e:
            print(e.text, end="", file=sys.stderr)
            status = max(status, e.status)
    return status


def cmd_compile(args) -> int:
    if args.standalone and args.backend != "c":
        raise UsageError("--standalone writes a C main program; it needs --backend c "
                         "(the Python module is imported, not run: see docs/cli.md)")
    if args.dump_ir and (args.output or args.standalone):
        raise UsageError("--dump-ir prints the IR on stdout and writes no code: drop -o/--standalone "
                         "(or redirect: > ir.txt)")
    from .hardware.cli import harness_config
    harness = harness_config(args)  # --seed/--skew/--baud/--no-phase: only with --per-board
    if args.output:
        if args.backend == "c":
            check_output_dir(args.output)
        else:
            check_output_path(args.output, (".py",), devices=True)
    c = _load(args.file, args.params)
    if args.dump_ir:
        from .dump import dump_ir
        sys.stdout.write(dump_ir(c.ir))
        return Exit.OK
    if args.per_board:
        if args.backend != "c" or not args.output or args.standalone:
            raise UsageError("--per-board writes C into a directory: give --backend c -o DIR (without --standalone)")
        from .hardware.firmware import write_per_board
        for written in write_per_board(c.ir, args.output, harness):
            print(written)
        return Exit.OK
    if args.backend == "py":
        src = c.python_source()
        if args.output:
            atomic_write(args.output, src)
        else:
            sys.stdout.write(src)
        return Exit.OK
    if not args.output:
        raise UsageError("--backend c writes NAME.h and NAME.c into a directory: give -o DIR")
    try:
        paths = c.write_c(args.output, standalone=args.standalone)
    except OSError as e:
        raise UsageError(f"-o {args.output}: cannot write: {e.strerror or e}") from None
    for path in paths:
        print(path)
    return Exit.OK


def cmd_simulate(args) -> int:
    if args.world:
        if args.ticks is not None:
            raise UsageError("--ticks is for --stimulus; give --seconds with --world")
    elif (args.seconds is not None or args.trajectory or args.animate or args.robot or args.start
          or (args.seed is not None and not args.hardware)):
        raise UsageError("--seconds, --seed, --start, --robot, --trajectory and --animate need --world "
                         "(--seed: or --hardware)")
    from .hardware.cli import config as hardware_config
    hw = hardware_config(args)
    c = _load(args.file, args.params, args.kill, args.disable_level)
    # rows only when something is written (a world run's --plot draws the trajectory, not wires)
    keep = bool(args.trace or args.vcd or args.html or (args.plot and not args.world))
    limit = (RunLimit(args.max_ticks, "") if args.max_ticks is not None
             else default_limit(len(trace_columns(c.ir)), keep))
    if args.world:
        return _simulate_world(c, args, limit, keep, hw)
    stim = c.stimulus(args.stimulus)
    n = args.ticks if args.ticks is not None else stim.length
    if n > limit.ticks:
        raise run_too_long(f"--ticks {n}" if args.ticks is not None else f"{args.stimulus}", n, c.clock_hz,
                           limit.ticks, limit.reason)
    run = c.simulate(stim, ticks=n, backend=args.backend, trace=keep, hardware=hw)
    _write_outputs(run, args, plot="timing_diagram")
    final = ", ".join(f"{a}={v}" for a, v in run.final.items())
    print(f"{c.name}: {n} ticks ({n / c.clock_hz:g} s) on {_where(args, hw)}; final commands: {final}")
    return Exit.OK


def _write_outputs(run, args, plot: str) -> None:
    """Each output flag given, through the run's writer (each atomic: complete or absent);
    `plot`: the writer --plot uses (a timing diagram, or the map of a world run)."""
    for flag, writer in (("trajectory", "to_trajectory_csv"), ("trace", "to_csv"), ("vcd", "to_vcd"), ("plot", plot),
                         ("animate", "animate"), ("html", "to_html")):
        path = getattr(args, flag)
        if path:
            getattr(run, writer)(path)


def _where(args, hw) -> str:
    if hw is None:
        return args.backend
    from .hardware.cli import engine
    return f"hardware ({hw.label()}; boards on {engine(args)})"


def _simulate_world(c, args, limit: RunLimit, keep: bool, hw=None) -> int:
    """`simulate --world`: each output written atomically (complete or absent), then a summary."""
    from .cli_world import _pose
    start = _pose(args.start, "--start") if args.start else None
    run = c.run_world(args.world, seconds=args.seconds, seed=args.seed, robot=args.robot, backend=args.backend,
                      max_ticks=limit.ticks, keep_scans=args.html is not None, trace=keep, start=start,
                      hardware=hw, trajectory=bool(args.trajectory or args.plot or args.animate or args.html))
    _write_outputs(run, args, plot="plot_map")
    print(f"{c.name} in {Path(args.world).name}: {run.sim_time:.1f} s simulated on {_where(args, hw)}; "
          f"contacts {run.contacts}")
    return Exit.OK


if __name__ == "__main__":
    sys.exit(main())
