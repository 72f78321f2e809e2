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
from typing import Any

from . import __version__
from .cli_args import output_path, positive_int, positive_seconds, seed
from .diagnostics import Diagnostics, failure_status
from .errors import CompileFailed, Exit, UsageError, entry_point, run_too_long
from .outputs import atomic_output, atomic_write, check_output_dir, check_output_path
from .suggest import did_you_mean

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

# --ticks / --seconds beyond this many controller ticks are refused unless --max-ticks is raised:
# a typo such as --ticks 10000000000 would otherwise run for hours with its trace in memory.
MAX_TICKS = 1_000_000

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
    p = sub.add_parser("simulate", help="run a circuit against a stimulus or a world",
                       epilog=f"--ticks and --seconds are limited to {MAX_TICKS:,} controller ticks "
                              "(--max-ticks raises the limit)")
    p.set_defaults(func=cmd_simulate)
    p.add_argument("file", metavar="CIRCUIT")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--stimulus", metavar="STIM", help="scripted sensor values (.toml phases or .csv rows)")
    src.add_argument("--world", metavar="SCENARIO", help="a world scenario (.toml)")
    p.add_argument("--ticks", type=positive_int, metavar="N", help="(stimulus) ticks to run (default: the stimulus' length)")
    p.add_argument("--seconds", type=positive_seconds, metavar="S", help="(world) simulated seconds (default: the scenario's)")
    p.add_argument("--max-ticks", type=positive_int, default=MAX_TICKS, metavar="N",
                   help=f"refuse runs longer than N controller ticks (default {MAX_TICKS:,})")
    p.add_argument("--seed", type=seed, metavar="N", help="(world) override the scenario's seed (an integer >= 0)")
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


def _compile(path: str, params: list[str], hardware: bool = False):
    """The compiled circuit's Result; CompileFailed (diagnostics printed) when it has errors."""
    from .driver import compile_file
    from .params import parse_overrides
    from .passes.context import Options
    pre = Diagnostics()
    overrides = parse_overrides(params, pre)
    if pre.has_errors:
        print(pre.render(), end="", file=sys.stderr)
        raise CompileFailed(Exit.USAGE)
    res = compile_file(path, Options(params=overrides))
    if hardware and res.ok and res.circuit is not None:
        from .hardware.report import budget_warnings
        budget_warnings(res.circuit, res.diags)
    text = res.diags.render()
    if text:
        print(text, end="", file=sys.stderr)
    if not res.ok:
        raise CompileFailed(failure_status(res.diags))
    return res


def cmd_check(args) -> int:
    if args.format == "json":
        from .check_json import cmd_check_json
        return cmd_check_json(args)
    status = Exit.OK
    for f in args.files:
        try:
            _compile(f, args.params, getattr(args, "hardware", False))
        except CompileFailed as e:
            status = max(status, e.status)
    return status


def cmd_compile(args) -> int:
    if args.standalone and args.backend != "c":
        raise UsageError("--standalone writes a C main program; it needs --backend c "
                         "(the Python module is imported, not run: see docs/cli.md)")
    if args.dump_ir and (args.output or args.standalone):
        raise UsageError("--dump-ir prints the IR on stdout and writes no code: drop -o/--standalone "
                         "(or redirect: > ir.txt)")
    if args.output:
        if args.backend == "c":
            check_output_dir(args.output)
        else:
            check_output_path(args.output, (".py",), devices=True)
    c = _compile(args.file, args.params).circuit
    if args.dump_ir:
        from .dump import dump_ir
        sys.stdout.write(dump_ir(c))
        return Exit.OK
    if args.per_board:
        if args.backend != "c" or not args.output or args.standalone:
            raise UsageError("--per-board writes C into a directory: give --backend c -o DIR (without --standalone)")
        from .hardware.firmware import write_per_board
        for written in write_per_board(c, args.output):
            print(written)
        return Exit.OK
    from .lower import lower
    prog = lower(c)
    if args.backend == "py":
        from .backend_py.emit import emit_python
        src = emit_python(prog, [Path(f).name for f in c.files[-1:]])
        if args.output:
            atomic_write(args.output, src)
        else:
            sys.stdout.write(src)
        return Exit.OK
    from .backend_c.emit import write_c
    if not args.output:
        raise UsageError("--backend c writes NAME.h and NAME.c into a directory: give -o DIR")
    try:
        paths = write_c(prog, args.output, standalone=args.standalone, sources=[Path(f).name for f in c.files[-1:]])
    except OSError as e:
        raise UsageError(f"-o {args.output}: cannot write: {e.strerror or e}") from None
    for path in paths:
        print(path)
    return Exit.OK


def _check_disabled(c, names: list[str], kind: str) -> list[str]:
    """The levels or modules named on the command line, as entity names (namespaces.py)."""
    from .namespaces import Ambiguous, resolve_in
    pool = list(c.levels) if kind == "level" else list(c.modules)
    flag = "disable-level" if kind == "level" else "kill"
    out = []
    for n in names:
        found = resolve_in(c.names, n, pool)
        if isinstance(found, Ambiguous):
            raise UsageError(f"--{flag} {n}: {found.message()}")
        if found is None:
            raise UsageError(f"--{flag} {n}: the circuit has no {kind} '{n}'; " + did_you_mean(n, pool, kind))
        out.append(found)
    return out


def cmd_simulate(args) -> int:
    if args.world:
        if args.ticks is not None:
            raise UsageError("--ticks is for --stimulus; give --seconds with --world")
    elif args.seconds is not None or args.trajectory or args.animate or args.robot \
            or (args.seed is not None and not args.hardware):
        raise UsageError("--seconds, --seed, --robot, --trajectory and --animate need --world (--seed: or --hardware)")
    from .hardware.cli import config as hardware_config
    hw = hardware_config(args)
    c = _compile(args.file, args.params).circuit
    disabled = set(_check_disabled(c, args.disable_level, "level")) | set(_check_disabled(c, args.kill, "module"))
    clock = float(c.clock_hz)
    if args.world:
        from herbertc.runtime.world_run import WorldOutputs, simulate_world
        outs = WorldOutputs(trace=args.trace, vcd=args.vcd, plot=args.plot, trajectory=args.trajectory,
                            animate=args.animate, html=args.html)
        return simulate_world(c, args.world, backend=args.backend, disabled=disabled, seconds=args.seconds,
                              seed=args.seed, robot=args.robot, outputs=outs, max_ticks=args.max_ticks, hardware=hw,
                              engine="c" if args.backend == "c" else "ref")
    from herbertc.interface_of import interface
    from herbertc.runtime.backends import make_controller
    from herbertc.runtime.stimulus import load_stimulus
    from herbertc.runtime.trace import write_csv, write_plot, write_vcd
    iface = interface(c)
    stim = load_stimulus(args.stimulus, iface)
    n = args.ticks if args.ticks is not None else stim.length
    if n > args.max_ticks:
        raise run_too_long(f"--ticks {n}" if args.ticks is not None else f"{args.stimulus}", n, clock, args.max_ticks)
    ctl: Any
    if hw is not None:
        from .hardware.sim import HardwareController
        from .hardware.cli import engine
        ctl = HardwareController(c, hw, c.param_values, disabled, engine=engine(args))
    else:
        ctl = make_controller(c, args.backend, c.param_values, disabled)
    keep = bool(args.trace or args.vcd or args.plot or args.html)  # rows only when something is written
    rows = []
    outs = {}
    for inputs in stim.ticks(n):
        outs = ctl.step(inputs)
        if keep:
            rows.append(ctl.probe())
    if args.trace:
        with atomic_output(args.trace) as tmp:
            write_csv(tmp, ctl.columns, rows)
    if args.vcd:
        with atomic_output(args.vcd) as tmp:
            write_vcd(tmp, ctl.columns, rows, clock, c.name)
    if args.plot:
        with atomic_output(args.plot) as tmp:
            write_plot(tmp, ctl.columns, rows, clock, f"{c.name} on {Path(args.stimulus).name}",
                       phases=[(p.name, p.start) for p in stim.phases])
    if args.html:
        from .viewer import write_run_page
        cols, page_rows = ctl.columns, rows
        if hw is not None:
            from .hardware.sim import without_links
            cols, page_rows = without_links(cols, rows)
        write_run_page(args.html, c, cols, page_rows, f"{c.name} on {Path(args.stimulus).name}")
    from .types import fmt_value
    final = ", ".join(f"{a}={fmt_value(v, c.actuators[a].type)}" for a, v in sorted(outs.items()))
    where = args.backend if hw is None else f"hardware ({hw.label()}; boards on {engine(args)})"
    print(f"{c.name}: {n} ticks ({n / clock:g} s) on {where}; final commands: {final}")
    return Exit.OK


if __name__ == "__main__":
    sys.exit(main())
