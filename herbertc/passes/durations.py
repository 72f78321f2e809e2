"""Durations: a time literal or a duration parameter, to ticks at the circuit's clock.

One place for every pass that meets a duration (declare: parameter defaults; convert-
durations: modes, packet rates, expiry; check-types: held(); build-arbitration: node
holds and locks) and for -P overrides (params.py), so they agree on rounding (W0005) and
on what is too short (E0302: negative, or shorter than one tick).
"""
from __future__ import annotations

from fractions import Fraction

from .. import ast as A
from .. import ir
from ..units import dimension, si, to_ticks
from .context import PassContext
from .resolve_names import scope_lookup


def quantity_text(q: A.QuantityLit) -> str:
    """A quantity as written, normalised: `1 s`, `0.25 in`."""
    v = q.value
    return f"{v.numerator} {q.unit}" if v.denominator == 1 else f"{float(v):g} {q.unit}"


def too_short(exact: Fraction, minimum: int = 1) -> str | None:
    """Why `exact` ticks is not a duration (E0302), or None."""
    if exact < 0:
        return "negative"
    if exact < minimum:
        return "shorter than one tick"
    return None


def duration_ticks(ctx: PassContext, q: A.QuantityLit, what: str, minimum: int = 1) -> int:
    if dimension(q.unit) != "time":
        ctx.diags.error("E0301", f"{what} must be a duration (ms, s, min), not {q.unit}", q.span)
        return max(minimum, 1)
    ticks, exact = to_ticks(si(q.value, q.unit), ctx.circuit.clock_hz)
    problem = too_short(exact, minimum)
    if problem == "negative":
        ctx.diags.error("E0302", f"{what} is negative ({quantity_text(q)})", q.span,
                        help="a duration is at least one tick long")
        return max(minimum, 1)
    if problem:
        tick_ms = 1000 / ctx.circuit.clock_hz
        ctx.diags.error("E0302", f"{what} is {float(si(q.value, q.unit) * 1000):g} ms, shorter than one tick "
                        f"({float(tick_ms):g} ms at {float(ctx.circuit.clock_hz):g} Hz)", q.span,
                        help="lengthen it or raise the circuit's clock")
        return max(minimum, 1)
    if exact != ticks:
        ctx.diags.warning("W0005", f"{what}: {quantity_text(q)} is {float(exact):.3g} ticks; rounded to {ticks}", q.span,
                          help="choose a duration that is a whole number of ticks")
    return ticks


def to_dur(ctx: PassContext, e: A.Expr, what: str, module: str | None, minimum: int = 1) -> ir.Dur:
    """A duration position: a time literal or the name of a duration parameter."""
    if isinstance(e, A.QuantityLit):
        return ir.Dur(duration_ticks(ctx, e, what, minimum), None, quantity_text(e))
    if isinstance(e, A.NameRef):
        p = scope_lookup(ctx.circuit, module, e.name)
        if isinstance(p, ir.Param) and p.kind == "duration":
            e.ref = p
            return ir.Dur(p.default, p, e.name)
        ctx.diags.error("E0301", f"{what} must be a duration such as 200 ms or a duration parameter; "
                        f"'{e.name}' is {'not declared' if p is None else 'not a duration'}", e.span)
        return ir.Dur(1)
    ctx.diags.error("E0301", f"{what} must be a duration such as 200 ms", e.span)
    return ir.Dur(1)
