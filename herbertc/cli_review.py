"""Review subcommands: `diagram`, `diff` and `fmt` (registered by cli.py)."""
from __future__ import annotations

import difflib
import subprocess
import sys
import tempfile
from pathlib import Path, PurePosixPath

from .errors import Exit, UsageError
from .outputs import atomic_write, check_output_path
from .suggest import did_you_mean

DIAGRAM_FORMATS = ("dot", "svg", "png", "pdf")


def register(sub) -> None:
    p = sub.add_parser("diagram", help="draw a circuit as a subsumption diagram (DOT, SVG, PNG)")
    p.set_defaults(func=cmd_diagram)
    p.add_argument("file", metavar="FILE", help="a circuit, or REV:path in this git repository")
    p.add_argument("-o", dest="output", metavar="OUT", help="OUT.dot, OUT.svg, OUT.png or OUT.pdf (default: DOT on stdout)")
    p.add_argument("--level", metavar="NAME", help="draw only this level of competence (and what it feeds)")
    p.add_argument("--actuator", metavar="NAME", help="draw only what drives this actuator")
    p.add_argument("--agents", action="store_true",
                   help="draw every agent of a space table (default: one box per table, as figure 5-5)")
    p.add_argument("--boards", action="store_true",
                   help="draw the partition: boards as clusters, serial lines as cables (docs/multiprocessor.md)")

    p = sub.add_parser("diff", help="the semantic difference of two circuits (files or REV:path)",
                       epilog="exit codes, like diff(1): 0 same meaning (only layout or comments changed), "
                              "1 the circuits differ, 2 a circuit does not compile, a usage error, or -o cannot be drawn")
    p.set_defaults(func=cmd_diff)
    p.add_argument("files", nargs="+", metavar="OLD NEW", help="two circuits: paths, or REV:path in this git repository")
    p.add_argument("-o", dest="output", metavar="OUT", help="also draw both in one diagram (.svg/.png/.pdf/.dot)")
    p.add_argument("--textconv", action="store_true",
                   help="print one file's semantic outline (for git's diff.hb.textconv; see docs/reviewing.md)")

    p = sub.add_parser("fmt", help="rewrite circuits in the canonical layout")
    p.set_defaults(func=cmd_fmt)
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument("--check", action="store_true", help="change nothing; list files that would change (exit 1 if any)")
    p.add_argument("--stdout", action="store_true", help="print the formatted text instead of rewriting the file")
    p.add_argument("--diff", action="store_true", help="print a unified diff of what would change")


# ------------------------------------------------------------------ helpers
def _compile(path: str, shown: tuple[str, str] | None = None, warnings: bool = True):
    """The circuit (herbertc.load), or None; its diagnostics printed, a temporary
    directory shown as `REV:` (`shown`)."""
    from .api import load
    from .errors import CircuitError
    try:
        c = load(path)
        text = c.warnings_text if warnings else ""
    except CircuitError as e:
        c, text = None, e.text
    if text:
        if shown is not None:
            text = text.replace(*shown)  # temp dir -> "REV:"
        print(text, end="", file=sys.stderr)
    return c


def _out_format(path: str) -> str:
    check_output_path(path, tuple("." + f for f in DIAGRAM_FORMATS))
    return Path(path).suffix.lower().lstrip(".")


def _write_diagram(diagram, path: str | None) -> int:
    """Print the DOT, or save the diagram (herbertc.diagram.figure.Diagram) by suffix."""
    from .diagram import GraphvizMissing
    if path is None:
        sys.stdout.write(diagram.dot)
        return 0
    _out_format(path)
    try:
        diagram.save(path)
    except GraphvizMissing as e:  # the format needs a tool this machine lacks: a usage error (.dot works)
        print(f"herbertc: error: {e}", file=sys.stderr)
        return Exit.USAGE
    return 0


def _check_choice(value: str | None, pool: list[str], flag: str, what: str) -> None:
    if value is not None and value not in pool:
        raise UsageError(f"{flag} {value}: the circuit has no {what} '{value}'; {did_you_mean(value, pool, what)}")


# ------------------------------------------------------------------ diagram
def cmd_diagram(args) -> int:
    if args.output:
        _out_format(args.output)
    with tempfile.TemporaryDirectory(prefix="herbertc-diagram-") as tmp:
        c = _load(args.file, Path(tmp), "rev", warnings=True)
    if c is None:
        return 1
    _check_choice(args.level, list(c.ir.levels), "--level", "level")
    _check_choice(args.actuator, list(c.ir.actuators), "--actuator", "actuator")
    if args.boards:
        if args.level or args.actuator:
            raise UsageError("--boards draws the whole circuit on its boards: drop --level/--actuator")
        from .diagram.figure import Diagram
        from .hardware.report import board_dot
        return _write_diagram(Diagram(board_dot(c.ir, args.agents), c.name), args.output)
    return _write_diagram(c.diagram(args.level, args.actuator, args.agents), args.output)


# ------------------------------------------------------------------ diff
def _git(*argv: str, cwd: str | None = None) -> subprocess.CompletedProcess:
    try:
        return subprocess.run(["git", *argv], cwd=cwd, capture_output=True, text=False)
    except FileNotFoundError:
        raise UsageError("REV:path needs git, which is not installed") from None


def _is_rev_spec(arg: str) -> bool:
    if Path(arg).exists() or ":" not in arg:
        return False
    rev = arg.split(":", 1)[0]
    return bool(rev) and _git("rev-parse", "--verify", "--quiet", f"{rev}^{{commit}}").returncode == 0


def _materialise(arg: str, into: Path) -> Path:
    """Write REV:path and, recursively, the files it imports (as they were at REV)
    under `into`, keeping their repository-relative layout so imports resolve."""
    from .diagnostics import Diagnostics
    from .parser import parse
    from . import ast as A
    from .source import SourceLoadError, decode_source
    rev, path = arg.split(":", 1)
    top = _git("rev-parse", "--show-toplevel")
    if top.returncode != 0:
        raise UsageError(f"{arg}: not inside a git repository")
    if path.startswith(("./", "../")) or path in (".", ".."):  # relative to the current directory
        prefix = _git("rev-parse", "--show-prefix").stdout.decode().strip()
        path = str(PurePosixPath(prefix) / path)
    root = _norm(path)
    todo, done = [root], set()
    while todo:
        rel = todo.pop()
        if rel in done:
            continue
        done.add(rel)
        got = _git("show", f"{rev}:{rel}")
        if got.returncode != 0:
            if rel == root:
                raise UsageError(f"{arg}: {got.stderr.decode(errors='replace').strip() or 'not found'}")
            continue  # a missing import: the compiler reports it
        dest = into / rel
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_bytes(got.stdout)
        try:
            prog = parse(decode_source(str(dest), got.stdout), Diagnostics())
        except SourceLoadError:
            prog = None  # the compiler reports it
        for item in prog.items if prog else []:
            if isinstance(item, A.ImportDecl):
                todo.append(_norm(str(PurePosixPath(rel).parent / item.path)))
    return into / root


def _norm(p: str) -> str:
    parts: list[str] = []
    for part in PurePosixPath(p).parts:
        if part == "..":
            if parts:
                parts.pop()
        elif part != ".":
            parts.append(part)
    return "/".join(parts)


def _load(arg: str, tmp: Path, side: str, warnings: bool = False):
    """Compile a file or a REV:path (materialised under tmp/side)."""
    if _is_rev_spec(arg):
        local = _materialise(arg, tmp / side)
        return _compile(str(local), shown=(f"{tmp / side}/", arg.split(":", 1)[0] + ":"), warnings=warnings)
    return _compile(arg, warnings=warnings)


def cmd_diff(args) -> int:
    if args.textconv:
        if len(args.files) != 1:
            raise UsageError("--textconv takes exactly one FILE")
        return _textconv(args.files[0])
    if len(args.files) != 2:
        raise UsageError(f"diff takes two circuits, OLD and NEW; got {len(args.files)}")
    if args.output:
        _out_format(args.output)
    from .semdiff import changed_keys, diff_circuits, render_changes
    with tempfile.TemporaryDirectory(prefix="herbertc-diff-") as tmp:
        old = _load(args.files[0], Path(tmp), "old")
        new = _load(args.files[1], Path(tmp), "new")
        if old is None or new is None:
            print("herbertc: error: cannot compare: a circuit does not compile (see above)", file=sys.stderr)
            return 2
        old, new = old.ir, new.ir
        changes = diff_circuits(old, new)
        sys.stdout.write(render_changes(changes, args.files[0], args.files[1]))
        if args.output:
            from .diagram import build, merge, to_dot
            from .diagram.figure import Diagram
            status = _write_diagram(Diagram(to_dot(merge(build(old), build(new), changed_keys(changes)))), args.output)
            if status:
                return 2
    return 1 if changes else 0


def _textconv(path: str) -> int:
    from .diagnostics import Diagnostics
    from .parser import parse
    from .semdiff import textconv_outline
    from .source import SourceLoadError, read_source
    try:
        src = read_source(path)
    except SourceLoadError as e:
        print(f"herbertc: error: {e.message}", file=sys.stderr)
        return 1
    prog = parse(src, Diagnostics())
    if prog is None:  # still show something diffable
        sys.stdout.write("# herbertc: syntax error; the file as written:\n" + src.text)
        return 0
    sys.stdout.write(textconv_outline(prog))
    return 0


# ------------------------------------------------------------------ fmt
def cmd_fmt(args) -> int:
    from .diagnostics import Diagnostics
    from .fmt import FormatError, format_text
    from .parser import parse
    from .source import SourceLoadError, read_source
    if args.check and args.stdout:
        raise UsageError("--check and --stdout do not go together")
    status, would = 0, []
    for f in args.files:
        try:
            src = read_source(f)
        except SourceLoadError as e:
            print(f"{e.path}: error: {e.message}", file=sys.stderr)
            status = 1
            continue
        diags = Diagnostics()
        if parse(src, diags) is None:
            print(diags.render(), end="", file=sys.stderr)
            status = 1
            continue
        try:
            out = format_text(src.text)
        except FormatError as e:
            print(f"{f}: error: {e}", file=sys.stderr)
            status = 1
            continue
        with open(f, encoding="utf-8", newline="") as fh:
            raw = fh.read()
        if args.stdout:
            sys.stdout.write(out)
            continue
        if out == raw:
            continue
        would.append(f)
        if args.diff:
            sys.stdout.writelines(difflib.unified_diff(raw.splitlines(True), out.splitlines(True), f, f + " (formatted)"))
        if not args.check and not args.diff:
            atomic_write(f, out)
            print(f"formatted {f}")
    if args.check or args.diff:
        for f in would:
            print(f"would reformat {f}", file=sys.stderr if args.diff else sys.stdout)
        if would:
            status = max(status, 1)
    return status
