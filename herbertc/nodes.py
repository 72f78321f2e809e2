"""Arbitration node kinds.  The set is open: a kind is an entry in KINDS, and every pass
asks the entry rather than testing for "suppress or inhibit".

Each input port is seen through its hold timer (docs/semantics.md, "Nodes"): a port
is *present* on a tick when a packet arrives on it, and *active* for `hold` ticks
from its last packet (§2.1: nodes "remain active for a small amount of time after the
last triggering input").  `evaluate` is the reference meaning of a kind (used by the
reference evaluator); lower.py gives each kind its generated-code form, and the
differential tests hold the two to each other.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable


@dataclass(frozen=True)
class PortView:
    present: bool  # a packet arrived this tick
    value: int  # this tick's packet (meaningful when present)
    active: bool  # within hold of the last packet
    last: int  # the last packet's value


@dataclass(frozen=True)
class NodeKind:
    name: str  # the .hb spelling: suppress, inhibit, augment, andnot, ...
    symbol: str  # the mark drawn in diagrams and used in node ids: S, I, P, OR, AN, W, L
    roles: tuple[str, ...]  # port roles in order; ("input", ...) = variadic
    timed: tuple[str, ...]  # roles whose hold timer matters
    doc: str
    evaluate: Callable[..., tuple[bool, int]]


def _suppress(ports, mask, wire_mask, locked):
    d, i = ports
    if d.present:
        return True, d.value
    if d.active:
        return False, 0
    return i.present, i.value


def _inhibit(ports, mask, wire_mask, locked):
    d, i = ports
    return (i.present and not d.active), i.value


def _partial(ports, mask, wire_mask, locked):
    d, i = ports
    base = i.value if i.present else 0
    if d.active:
        base = (base & ~wire_mask & mask) | (wire_mask if d.last else 0)
    return (d.present or i.present), base


def _augment(ports, mask, wire_mask, locked):
    value = 0
    for p in ports:
        if p.active:
            value |= p.last
    return any(p.present for p in ports), value


def _andnot(ports, mask, wire_mask, locked):
    a, b = ports
    block = b.last if b.active else 0
    return a.present, a.value & ~block & mask


def _wire(ports, mask, wire_mask, locked):
    (src,) = ports
    return src.present, 1 if src.value & wire_mask else 0


def _lock(ports, mask, wire_mask, locked):
    d, i = ports
    if d.present:
        return True, d.value
    return (i.present and not locked), i.value


VALID_ONLY = ("suppress", "inhibit", "lock")


def valid_only(kind: str, two_wire: bool, role: str) -> bool:
    """A two-wire dominant acts only while its command is valid (§6.4, figure 6-2): a
    `none` (00) packet is received (it restarts the hold timer and becomes the last
    value) but neither suppresses, inhibits nor seizes; the port counts as present
    only with a valid packet and as active only while its last packet was valid."""
    return two_wire and kind in VALID_ONLY and role == "dominant"


KINDS: dict[str, NodeKind] = {k.name: k for k in (
    NodeKind("suppress", "S", ("dominant", "inferior"), ("dominant",),
             "the dominant's packets replace the inferior's (figure 2-2)", _suppress),
    NodeKind("inhibit", "I", ("dominant", "inferior"), ("dominant",),
             "the dominant's packets block the inferior's (figure 2-2)", _inhibit),
    NodeKind("partial", "P", ("dominant", "inferior"), ("dominant",),
             "suppression of one wire of a two-wire bundle (CRUSH/SPREAD, figure 3-6)", _partial),
    NodeKind("augment", "OR", ("input",), ("input",),
             "OR of the active inputs' wires (figure 6-2)", _augment),
    NodeKind("andnot", "AN", ("input", "blocker"), ("blocker",),
             "the first input with the blocker's wires cleared (figure 6-2)", _andnot),
    NodeKind("wire", "W", ("input",), (),
             "one wire of a two-wire bundle, as a bit", _wire),
    NodeKind("lock", "L", ("dominant", "inferior"), ("dominant",),
             "Brooks' 1986 packet model: one dominant packet seizes the node for a fixed time (figure 2-6a)", _lock),
)}
BY_SYMBOL = {k.symbol: k for k in KINDS.values()}
