"""The errors a user can cause, and the exit codes the command line gives for them.

Every package (compiler, runtime, world) raises these; herbertc/cli.py turns them into
a message and an exit code.  This module imports nothing from herbertc, so anything
may import it without a cycle.
"""
from __future__ import annotations

import functools
import os
import signal
import sys
import threading
from dataclasses import dataclass
from enum import IntEnum
from typing import Callable, Sequence


class Exit(IntEnum):
    """`herbertc`'s exit codes (documented in docs/cli.md and `herbertc --help`)."""

    OK = 0  # success; warnings allowed.  `diff`: no semantic difference
    INPUT = 1  # errors in the input: a circuit, stimulus, scenario or binding.  `diff`: the circuits differ
    USAGE = 2  # the command line is wrong: an unknown flag, a bad value, an unwritable output path
    INTERNAL = 3  # a bug in herbertc (HERBERTC_DEBUG=1 shows the traceback)
    INTERRUPTED = 130  # Ctrl-C; no partial output is left behind


class UsageError(Exception):
    """A wrong command line: the message names the flag and says what to give instead."""


class CompileFailed(Exception):
    """A circuit with errors: its diagnostics are printed already; exit with `status`
    (INPUT, or USAGE when every error is about a flag such as -P)."""

    def __init__(self, status: int):
        super().__init__(status)
        self.status = status


@dataclass(frozen=True)
class Note:
    """A place a diagnostic points to besides its own (`note:` in the text form): the
    message, and where (None for a note with no position).  Columns are 1-based; the end
    is exclusive."""

    message: str
    file: str | None = None
    line: int | None = None
    column: int | None = None
    end_line: int | None = None
    end_column: int | None = None


@dataclass(frozen=True)
class Problem:
    """One diagnostic of a circuit, as plain data (herbertc.diagnostics.Diagnostic without
    its spans' internals): where (file, line, column and the exclusive end; None for a
    problem with a flag or argument such as a parameter override), its stable code
    (docs/diagnostics.md; "" for an unknown module or level name), the message, the help
    line and the notes.  `herbertc check --format json` prints these (check_json.py)."""

    severity: str  # "error" | "warning"
    code: str
    message: str
    file: str | None = None
    line: int | None = None
    column: int | None = None
    help: str | None = None
    end_line: int | None = None
    end_column: int | None = None  # exclusive
    notes: tuple[Note, ...] = ()


class CircuitError(Exception):
    """A circuit that does not compile, or an argument that does not fit it (a parameter
    override, a module to kill, a level to disable): what `herbertc.load` raises.

    `problems` holds every diagnostic (errors and warnings, in file order); `str(e)` is
    their rendering (a wrong argument reads `herbertc: error: --kill grib: ...`), `file:line:col`, the source line, a caret and a help line, exactly as
    `herbertc check` prints it; `status` is the exit code the command line gives (1: the
    circuit; 2: only an argument is wrong)."""

    def __init__(self, problems: Sequence[Problem], text: str, status: int = 1):
        super().__init__(text.rstrip("\n"))
        self.problems = list(problems)
        self.text = text
        self.status = status

    @property
    def errors(self) -> list[Problem]:
        return [p for p in self.problems if p.severity == "error"]


def run_too_long(what: str, ticks: int, clock_hz: float, limit: int, why: str = "") -> UsageError:
    """The error for a run beyond `--max-ticks` (simulate's guard against a mistyped length);
    `why`: how a default limit was derived (runlimit.py)."""
    because = f" ({why})" if why else ""
    return UsageError(f"{what}: {ticks:,} ticks ({ticks / clock_hz:,.0f} s at {clock_hz:g} Hz) is more than the "
                      f"limit of {limit:,} ticks{because}\n  help: a run this long needs --max-ticks {ticks}")


class UserError(Exception):
    """An error in an input file (stimulus, scenario, binding): `FILE:LINE:COL: error: message`,
    the line, a caret, and a help line."""

    def __init__(self, path: str | None, message: str, line: int | None = None, col: int | None = None,
                 hint: str | None = None, text: str | None = None):
        super().__init__(message)
        self.path, self.message, self.line, self.col, self.hint, self.text = path, message, line, col, hint, text

    def format(self) -> str:
        where = ""
        if self.path:
            where = self.path + (f":{self.line}" if self.line else "") + (f":{self.col}" if self.line and self.col else "") + ": "
        out = [f"{where}error: {self.message}\n"]
        if self.text is not None and self.line:
            lines = self.text.split("\n")
            if 1 <= self.line <= len(lines):
                src = lines[self.line - 1]
                out.append(f"  {self.line:>4} | {src}\n")
                if self.col:
                    out.append(f"       | {' ' * (self.col - 1)}^\n")
        if self.hint:
            out.append(f"  help: {self.hint}\n")
        return "".join(out)


def entry_point(main: Callable[..., int]) -> Callable[..., int]:
    """Wrap a command's main(): every error above becomes its message and exit code, Ctrl-C
    exits 130, and anything else is reported as a bug (HERBERTC_DEBUG=1: the traceback)."""
    @functools.wraps(main)
    def run(*args, **kwargs) -> int:
        interrupted = []

        def on_sigint(signum, frame):  # as Python's own handler, but remembered: see below
            interrupted.append(signum)
            raise KeyboardInterrupt

        watch = threading.current_thread() is threading.main_thread() \
            and signal.getsignal(signal.SIGINT) is signal.default_int_handler
        if watch:
            signal.signal(signal.SIGINT, on_sigint)
        try:
            return int(main(*args, **kwargs))
        except CompileFailed as e:  # its diagnostics are printed
            return e.status
        except CircuitError as e:  # the diagnostics, as `herbertc check` prints them
            print(e.text, end="", file=sys.stderr)
            return e.status
        except UsageError as e:
            print(f"herbertc: error: {e}", file=sys.stderr)
            return Exit.USAGE
        except UserError as e:
            print(e.format(), end="", file=sys.stderr)
            return Exit.INPUT
        except KeyboardInterrupt:
            return _interrupted()
        except BrokenPipeError:
            return Exit.INPUT
        except Exception as e:
            if interrupted:  # Ctrl-C inside a C extension's import surfaces as ImportError: still Ctrl-C
                return _interrupted()
            if os.environ.get("HERBERTC_DEBUG"):
                raise
            print(f"herbertc: internal error: {type(e).__name__}: {e}\n  help: this is a bug in herbertc; "
                  "rerun with HERBERTC_DEBUG=1 for the traceback and report it", file=sys.stderr)
            return Exit.INTERNAL
        finally:
            if watch:
                signal.signal(signal.SIGINT, signal.default_int_handler)
    return run


def _interrupted() -> int:
    if sys.stderr.isatty():
        print(file=sys.stderr)  # off a progress bar's line
    print("herbertc: interrupted; no partial output written", file=sys.stderr)
    return Exit.INTERRUPTED
