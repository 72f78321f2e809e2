"""Run-time parameters: `-P deposit.hold=1.5s` overrides, validated against the circuit.

Parameters live in the generated code's params struct, so overriding one does not
recompile anything; durations are converted to ticks here, once.
"""
from __future__ import annotations

from .diagnostics import Diagnostics
from .ir import Circuit
from .suggest import did_you_mean
from .passes.durations import too_short
from .types import IntT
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
    for name, text in overrides.items():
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
            c.param_values[name] = ticks
        else:
            try:
                v = int(text, 0)
            except ValueError:
                diags.error("E0601", f"-P {name}={text}: {name} is an integer ({p.type})", None)
                continue
            if isinstance(p.type, IntT) and not p.type.fits(v) or not isinstance(p.type, IntT) and v not in (0, 1):
                diags.error("E0203", f"-P {name}={text}: {v} does not fit {p.type}", None)
                continue
            c.param_values[name] = v
