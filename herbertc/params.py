"""Run-time parameters: `-P deposit.hold=1.5s` overrides, validated against the circuit.

Parameters live in the generated code's params struct, so overriding one does not
recompile anything; durations are converted to ticks here, once.  `-P board.TYPE.LIMIT=N`
sets a board type's limit (docs/multiprocessor.md, "Budgets"; `board` is a keyword, so no
parameter has such a name): it changes the budgets, never the generated code.
"""
from __future__ import annotations

from .diagnostics import Diagnostics
from .ir import Circuit
from .suggest import did_you_mean
from .passes.durations import too_short
from .types import BitsT, IntT
from .units import dimension, parse_quantity, si, to_ticks


def parse_overrides(items: list[str], diags: Diagnostics) -> dict[str, str]:
    out = {}
    for item in items:
        if "=" not in item:
            diags.error("E0601", f"-P {item}: expected NAME=VALUE (e.g. -P deposit.hold=1.5s)", None)
            continue
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def apply_overrides(c: Circuit, overrides: dict[str, str], diags: Diagnostics) -> None:
    c.param_values = {name: p.default for name, p in c.params.items()}
    from .namespaces import Ambiguous, resolve_in
    for written, text in overrides.items():
        if written.startswith(BOARD_PREFIX):
            _board_limit(c, written, text, diags)
            continue
        name = resolve_in(c.names, written, c.params)
        if isinstance(name, Ambiguous):
            diags.error("E0601", f"-P {written}: {name.message()}", None, help="write the qualified name of the one you mean")
            continue
        name = name or written
        p = c.params.get(name)
        if p is None:
            diags.error("E0601", f"-P {name}: the circuit has no parameter '{name}'", None,
                        help=did_you_mean(name, c.params) or
                        (f"parameters: {', '.join(sorted(c.params))}" if c.params else "this circuit declares no parameters"))
            continue
        if p.kind == "duration":
            q = parse_quantity(text)
            if q is None or dimension(q[1]) != "time":
                diags.error("E0601", f"-P {name}={text}: {name} is a duration; write e.g. {name}=1.5s", None)
                continue
            ticks, exact = to_ticks(si(*q), c.clock_hz)
            problem = too_short(exact)
            if problem == "negative":
                diags.error("E0302", f"-P {name}={text}: a duration cannot be negative", None,
                            help=f"give {name} at least one tick ({float(1000 / c.clock_hz):g} ms)")
                continue
            if problem:
                diags.error("E0302", f"-P {name}={text}: shorter than one tick ({float(1000 / c.clock_hz):g} ms)", None)
                continue
            if ticks >= 1 << 32:
                diags.error("E0601", f"-P {name}={text}: too long", None)
                continue
            if exact != ticks:  # as W0005 says for the same value in the source
                diags.warning("W0005", f"-P {name}={text} is {float(exact):.3g} ticks; rounded to {ticks}", None,
                              help="choose a duration that is a whole number of ticks")
            c.param_values[name] = ticks
        else:
            try:
                v = int(text, 0)
            except ValueError:
                diags.error("E0601", f"-P {name}={text}: {name} is an integer ({p.type})", None)
                continue
            if isinstance(p.type, IntT) and not p.type.fits(v) or isinstance(p.type, BitsT) and not 0 <= v < 1 << p.type.width \
                    or not isinstance(p.type, (IntT, BitsT)) and v not in (0, 1):
                diags.error("E0203", f"-P {name}={text}: {v} does not fit {p.type}", None)
                continue
            c.param_values[name] = v


BOARD_PREFIX = "board."


def _board_limit(c: Circuit, written: str, text: str, diags: Diagnostics) -> None:
    """`-P board.TYPE.LIMIT=N` -> c.board_limits[TYPE][field] (a declared board type's,
    or the built-in 6301's: the type of every board no declaration gives a type)."""
    from .hardware.partition import LIMITS, BoardType
    type_name, _, limit = written[len(BOARD_PREFIX):].rpartition(".")
    known = [*c.board_types, BoardType().name]
    if type_name not in known:
        diags.error("E0601", f"-P {written}: the circuit has no board type '{type_name}'", None,
                    help=(did_you_mean(type_name, known, "board type") or "") +
                    f" (write -P board.TYPE.LIMIT=N, e.g. -P board.{BoardType().name}.ram=256)")
        return
    if limit not in LIMITS:
        diags.error("E0601", f"-P {written}: a board type has no limit '{limit}'", None,
                    help=did_you_mean(limit, list(LIMITS), "limit") or f"limits: {', '.join(LIMITS)}")
        return
    try:
        v = int(text, 0)
    except ValueError:
        v = 0
    if v <= 0:
        diags.error("E0601", f"-P {written}={text}: a board's limit is a positive integer", None)
        return
    c.board_limits.setdefault(type_name, {})[LIMITS[limit]] = v
