"""Diagnostics: `FILE:LINE:COL: error[CODE]: message`, the source line, a caret, a help line.

Codes are stable (docs/diagnostics.md lists them); tests/bad/ holds one golden per code family.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .source import SourceFile, Span

# code -> one-line description (kept in sync with docs/diagnostics.md by a test)
CODES: dict[str, str] = {
    "E0001": "syntax error",
    "E0002": "invalid source file (unreadable, not UTF-8, NUL byte, too large)",
    "E0003": "import cannot be resolved",
    "E0004": "circular import",
    "E0005": "expression nested too deeply to compile",
    "E0101": "unknown name",
    "E0102": "duplicate name",
    "E0103": "a module may not read another module's output (modules are independent)",
    "E0104": "wrong kind of name here",
    "E0105": "unknown function or wrong number of arguments",
    "E0106": "unknown type",
    "E0107": "unknown field",
    "E0108": "invalid array range",
    "E0109": "module clause missing or repeated",
    "E0110": "reserved name (contains '__' or ends with '_'), or a qualified name in a declaration",
    "E0111": "ambiguous name: several files declare it",
    "E0112": "two files with the same circuit name (namespace)",
    "E0201": "type mismatch",
    "E0202": "width out of range",
    "E0203": "constant does not fit its type",
    "E0204": "not a compile-time constant",
    "E0205": "invalid enumeration or two-wire definition",
    "E0206": "invalid idle behaviour",
    "E0301": "unit error (unknown unit, wrong dimension, or no unit context)",
    "E0302": "duration shorter than one tick",
    "E0303": "invalid clock or rate",
    "E0401": "actuator nobody drives",
    "E0402": "wire with two drivers",
    "E0403": "module output not wired into its actuator's arbitration",
    "E0404": "invalid arbitration node",
    "E0405": "module wired twice",
    "E0406": "arbitration target is not an actuator wire",
    "E0407": "invalid addition to an imported chain (`<+`)",
    "E0408": "a node tap (`ACTUATOR@MODULE`) names no node",
    "E0409": "an ambiguous node tap: the module has several nodes on the chain",
    "E0410": "a circuit with no modules (a device file) compiled or simulated",
    "E0411": "an actuator's winner table too large (too many mixed modules)",
    "E0501": "combinational cycle",
    "E0601": "invalid parameter override",
    "E0901": "invalid board declaration (unknown level, module, board type or limit)",
    "E0902": "a level or module placed on two boards, or a board declared twice",
    "W0001": "unused sensor",
    "W0002": "unused declaration",
    "W0003": "module can never win arbitration",
    "W0004": "node hold shorter than the dominant's packet period",
    "W0005": "constant rounded to its unit",
    "W0901": "a board over its budget (check --hardware)",
    "W0902": "a board that names no level and no module",
}


@dataclass
class Diagnostic:
    severity: str  # "error" | "warning"
    code: str
    message: str
    span: Span | None
    help: str | None = None
    notes: list[tuple[str, Span | None]] = field(default_factory=list)

    @property
    def is_error(self) -> bool:
        return self.severity == "error"


def is_flag_error(d: Diagnostic) -> bool:
    """A -P override the circuit rejects (no position in a file): a usage error, like --kill's."""
    return d.span is None and d.message.startswith("-P ")


def failure_status(diags: "Diagnostics") -> int:
    """The exit status of a circuit that did not compile: 2 (usage) when every error is
    about a flag such as -P, else 1 (input); herbertc.errors.Exit."""
    from .errors import Exit
    errors = [d for d in diags.items if d.is_error]
    return Exit.USAGE if errors and all(map(is_flag_error, errors)) else Exit.INPUT


# How many errors `render` shows before it stops (`herbertc check --max-errors N`; 0: all),
# like gcc's -fmax-errors and clang's -ferror-limit (20).  The driver also stops at the next
# pass boundary once this many errors are in, so a huge broken file answers quickly.
DEFAULT_MAX_ERRORS = 20


class Diagnostics:
    """Collects diagnostics across passes; passes never raise on user mistakes."""

    def __init__(self, max_errors: int = DEFAULT_MAX_ERRORS) -> None:
        self.items: list[Diagnostic] = []
        self.sources: dict[str, SourceFile] = {}
        self.max_errors = max_errors  # 0: no limit

    def add_source(self, src: SourceFile) -> None:
        self.sources[src.path] = src

    def error(self, code: str, message: str, span: Span | None, help: str | None = None) -> Diagnostic:
        d = Diagnostic("error", code, message, span, help)
        self.items.append(d)
        return d

    def warning(self, code: str, message: str, span: Span | None, help: str | None = None) -> Diagnostic:
        d = Diagnostic("warning", code, message, span, help)
        self.items.append(d)
        return d

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.items)

    @property
    def error_count(self) -> int:
        return sum(d.is_error for d in self.items)

    @property
    def limit_reached(self) -> bool:
        return 0 < self.max_errors <= self.error_count

    def sorted(self) -> list[Diagnostic]:
        seen: set[tuple] = set()
        out = []
        for d in sorted(self.items, key=lambda d: (d.span.sort_key() if d.span else ("", 0, 0), d.code, d.message)):
            key = (d.code, d.message, d.span)
            if key not in seen:
                seen.add(key)
                out.append(d)
        return out

    def shown(self) -> tuple[list[Diagnostic], int]:
        """The diagnostics `render` prints, in order (every warning, the first `max_errors`
        errors by position), and how many errors it leaves out."""
        out, errors, left_out = [], 0, 0
        for d in self.sorted():
            if d.is_error:
                errors += 1
                if 0 < self.max_errors < errors:
                    left_out += 1
                    continue
            out.append(d)
        return out, left_out

    def render(self) -> str:
        shown, left_out = self.shown()
        text = "".join(render(d, self.sources) for d in shown)
        if left_out:
            text += (f"herbertc: {left_out} more error{'s' if left_out > 1 else ''} not shown: checking stopped "
                     f"at the pass that reached the limit of {self.max_errors} (--max-errors N; 0 for no limit)\n")
        return text


def render(d: Diagnostic, sources: dict[str, SourceFile]) -> str:
    out = []
    if d.span:
        out.append(f"{d.span.file}:{d.span.line}:{d.span.col}: {d.severity}[{d.code}]: {d.message}\n")
        src = sources.get(d.span.file)
        if src is not None:
            text = src.line_text(d.span.line).expandtabs(1)
            out.append(f"  {d.span.line:>4} | {text}\n")
            width = (d.span.end_col - d.span.col) if d.span.end_line == d.span.line else len(text) - d.span.col + 1
            width = max(1, min(width, max(1, len(text) - d.span.col + 1)))
            out.append(f"       | {' ' * (d.span.col - 1)}{'^' * width}\n")
    else:
        out.append(f"{d.severity}[{d.code}]: {d.message}\n")
    for note, span in d.notes:
        where = f"{span.file}:{span.line}:{span.col}: " if span else ""
        out.append(f"  note: {where}{note}\n")
    if d.help:
        out.append(f"  help: {d.help}\n")
    return "".join(out)
