"""The `herbertc` command line.  Exit codes: 0 success (warnings allowed), 1 errors in
the input, 2 usage errors.  Bad input never produces a Python traceback (set
HERBERTC_DEBUG=1 to see one for an internal error)."""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from . import __version__
from .diagnostics import Diagnostics


class UsageError(Exception):
    pass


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
    ap = _Parser(prog="herbertc", description="Compiler and simulator for Connell's colony architecture (.hb circuits).")
    ap.add_argument("--version", action="version", version=f"herbertc {__version__}")
    sub = ap.add_subparsers(dest="cmd", parser_class=_Parser)
    p = sub.add_parser("check", help="check circuits and report every problem")
    p.set_defaults(func=cmd_check)
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument("-P", dest="params", action="append", default=[], metavar="NAME=VALUE")
    p.add_argument("--format", choices=["text", "json"], default="text",
                   help="json: one JSON array of diagnostics on stdout (docs/schema/diagnostics.schema.json)")
    p = sub.add_parser("compile", help="emit a step function")
    p.set_defaults(func=cmd_compile)
    p.add_argument("file", metavar="FILE")
    p.add_argument("--backend", choices=["py", "c"], default="py")
    p.add_argument("-o", dest="output", metavar="PATH", help="output file (py) or directory (c); default: stdout (py)")
    p.add_argument("--standalone", action="store_true", help="(c) also write main.c: sensor rows on stdin, actuator rows on stdout")
    p.add_argument("--dump-ir", action="store_true", help="print the IR (entities, schedule) instead of code")
    p.add_argument("-P", dest="params", action="append", default=[], metavar="NAME=VALUE")
    p = sub.add_parser("simulate", help="run a circuit against a stimulus or a world")
    p.set_defaults(func=cmd_simulate)
    p.add_argument("file", metavar="CIRCUIT")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--stimulus", metavar="STIM", help="scripted sensor values (.toml phases or .csv rows)")
    src.add_argument("--world", metavar="SCENARIO", help="a world scenario (.toml)")
    p.add_argument("--ticks", type=int, metavar="N", help="ticks to run (default: the stimulus' length)")
    p.add_argument("--seconds", type=float, metavar="S", help="(world) simulated seconds")
    p.add_argument("--seed", type=int, metavar="N", help="(world) override the scenario's seed")
    p.add_argument("--backend", choices=["ref", "py", "c"], default="py")
    p.add_argument("--trace", metavar="OUT.csv")
    p.add_argument("--vcd", metavar="OUT.vcd")
    p.add_argument("--plot", metavar="OUT.png")
    p.add_argument("--html", metavar="OUT.html", help="the run as a self-contained HTML replay (docs/viewer.md)")
    p.add_argument("--trajectory", metavar="OUT.csv", help="(world) pose per step")
    p.add_argument("--animate", metavar="OUT.gif", help="(world) top-down animation")
    p.add_argument("--robot", metavar="BINDING.toml", help="(world) robot binding (default: herbert)")
    _add_run_flags(p)
    for extra in _EXTENSIONS:
        try:
            mod = __import__(f"herbertc.{extra}", fromlist=["register"])
        except ModuleNotFoundError as e:
            if e.name != f"herbertc.{extra}":
                raise
            continue
        mod.register(sub)
    return ap


# Modules that add subcommands: each has register(subparsers) and sets `func` on its parsers.
_EXTENSIONS = ("cli_review", "cli_world", "cli_view")


def main(argv: list[str] | None = None) -> int:
    ap = build_parser()
    try:
        args = ap.parse_args(argv)
        if args.cmd is None:
            ap.print_help()
            return 2
        return args.func(args)
    except UsageError as e:
        print(f"herbertc: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 1
    except Exception as e:  # an internal error: still no traceback unless asked
        from herbertc.runtime.errors import UserError
        if isinstance(e, UserError):
            print(e.format(), end="", file=sys.stderr)
            return 1
        if os.environ.get("HERBERTC_DEBUG"):
            raise
        print(f"herbertc: internal error: {type(e).__name__}: {e}\n  help: this is a bug in herbertc; "
              "rerun with HERBERTC_DEBUG=1 for the traceback and report it", file=sys.stderr)
        return 3


def _compile(path: str, params: list[str]):
    from .driver import compile_file
    from .params import parse_overrides
    from .passes.context import Options
    pre = Diagnostics()
    overrides = parse_overrides(params, pre)
    if pre.has_errors:
        print(pre.render(), end="", file=sys.stderr)
        return None
    res = compile_file(path, Options(params=overrides))
    text = res.diags.render()
    if text:
        print(text, end="", file=sys.stderr)
    return res


def cmd_check(args) -> int:
    if args.format == "json":
        from .check_json import cmd_check_json
        return cmd_check_json(args)
    status = 0
    for f in args.files:
        res = _compile(f, args.params)
        if res is None or not res.ok:
            status = 1
    return status


def cmd_compile(args) -> int:
    res = _compile(args.file, args.params)
    if res is None or not res.ok:
        return 1
    c = res.circuit
    if args.dump_ir:
        from .dump import dump_ir
        sys.stdout.write(dump_ir(c))
        return 0
    from .lower import lower
    prog = lower(c)
    if args.backend == "py":
        from .backend_py.emit import emit_python
        src = emit_python(prog, [Path(f).name for f in c.files[-1:]])
        if args.output:
            _atomic_write(args.output, src)
        else:
            sys.stdout.write(src)
        return 0
    from .backend_c.emit import write_c
    if not args.output:
        raise UsageError("--backend c writes NAME.h and NAME.c into a directory: give -o DIR")
    for path in write_c(prog, args.output, standalone=args.standalone, sources=[Path(f).name for f in c.files[-1:]]):
        print(path)
    return 0


def _atomic_write(path: str, text: str) -> None:
    p = Path(path)
    if p.parent and not p.parent.exists():
        raise UsageError(f"output directory {p.parent} does not exist")
    tmp = p.with_name(f".{p.name}.tmp{os.getpid()}")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, p)


def _check_disabled(c, names: list[str], kind: str) -> None:
    import difflib
    pool = list(c.levels) if kind == "level" else list(c.modules)
    for n in names:
        if n not in pool:
            close = difflib.get_close_matches(n, pool, n=1)
            raise UsageError(f"--{'disable-level' if kind == 'level' else 'kill'} {n}: the circuit has no {kind} '{n}'"
                             + (f"; did you mean '{close[0]}'?" if close else f"; {kind}s: {', '.join(pool) or 'none'}"))


def cmd_simulate(args) -> int:
    res = _compile(args.file, args.params)
    if res is None or not res.ok:
        return 1
    c = res.circuit
    _check_disabled(c, args.disable_level, "level")
    _check_disabled(c, args.kill, "module")
    disabled = set(args.disable_level) | set(args.kill)
    if args.world:
        from herbertc.runtime.world_run import simulate_world
        return simulate_world(c, args, disabled)
    if args.seconds is not None or args.trajectory or args.animate:
        raise UsageError("--seconds, --trajectory and --animate need --world")
    from herbertc.interface_of import interface
    from herbertc.runtime.backends import make_controller
    from herbertc.runtime.stimulus import load_stimulus
    from herbertc.runtime.trace import write_csv, write_plot, write_vcd
    iface = interface(c)
    stim = load_stimulus(args.stimulus, iface)
    n = args.ticks if args.ticks is not None else stim.length
    if n < 1:
        raise UsageError("--ticks must be at least 1")
    ctl = make_controller(c, args.backend, c.param_values, disabled)
    rows = []
    outs = {}
    for inputs in stim.ticks(n):
        outs = ctl.step(inputs)
        rows.append(ctl.probe())
    if args.trace:
        write_csv(args.trace, ctl.columns, rows)
    if args.vcd:
        write_vcd(args.vcd, ctl.columns, rows, float(c.clock_hz), c.name)
    if args.plot:
        write_plot(args.plot, ctl.columns, rows, float(c.clock_hz), f"{c.name} on {Path(args.stimulus).name}")
    if args.html:
        from .viewer import write_run_page
        write_run_page(args.html, c, ctl.columns, rows, f"{c.name} on {Path(args.stimulus).name}")
    from .types import fmt_value
    final = ", ".join(f"{a}={fmt_value(v, c.actuators[a].type)}" for a, v in sorted(outs.items()))
    print(f"{c.name}: {n} ticks ({n / float(c.clock_hz):g} s) on {args.backend}; final commands: {final}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
