"""Arbitration node kinds.  The set is open: a kind is an entry in KINDS, and every pass
asks the entry rather than testing for "suppress or inhibit".

Each input port is seen through its hold timer (docs/semantics.md, "Nodes"): a port
is *present* on a tick when a packet arrives on it, and *active* for `hold` ticks
from its last packet (§2.1: nodes "remain active for a small amount of time after the
last triggering input").  `evaluate` is the reference meaning of a kind (used by the
reference evaluator), `lower` its generated-code form (used by lower.py), and the
differential tests hold the two to each other.  `winner` says which modules' commands
leave the node (docs/semantics.md, "Winners"): "first" = the first present port among
`passes` (a node that picks one packet), "all" = every port's contribution, in port
order (a node that combines wires).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from . import graded as G
from . import theta as TH
from .lir import C0, C1, Bin, Const, Expr, Sel, Un
from .types import ThetaT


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
    lower: Callable[..., tuple[Expr, Expr]]  # LIR (present, value) from LIR port views
    winner: str  # "first" | "all"
    passes: tuple[str, ...] = ()  # for "first": the roles whose packet can leave the node, in priority order
    # A lock-out register: a dominant packet arriving while it is 0 loads it with the node's
    # `lock` duration; `evaluate`/`lower` get `locked` = register > 0 (Brooks' packet model).
    lockout: bool = False
    # Only a valid two-wire command on these roles dominates (§6.4, figure 6-2).
    valid_roles: tuple[str, ...] = ()
    # A graded node (§6.4, figures 6-3 and 6-4): it mixes its ports' values instead of picking
    # one; `evaluate(views, port_types, type, k)` and lower_graded's `(views, port_types, type, let,
    # k)` instead (k: the node's oversampling, augmentation clusters only).
    graded: bool = False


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


def valid_only(kind: str, two_wire: bool, role: str) -> bool:
    """A two-wire dominant acts only while its command is valid (§6.4, figure 6-2): a
    `none` (00) packet is received (it restarts the hold timer and becomes the last
    value) but neither suppresses, inhibits nor seizes; the port counts as present
    only with a valid packet and as active only while its last packet was valid."""
    return two_wire and role in KINDS[kind].valid_roles


def _held(p: PortView) -> int:
    """A graded port's value: its last packet while active, else 0 (a silent module is strength 0)."""
    return p.last if p.active else 0


def _valve(ports, types, t, k=1):
    d, i = ports
    return d.present or i.present, G.valve(_held(d), _held(i), t)


def _vinhibit(ports, types, t, k=1):
    d, i = ports
    return i.present, G.inhibit(_held(d), types[0], _held(i), t)


def _cluster(ports, types, t, k=1):
    return any(p.present for p in ports), G.cluster([_held(p) for p in ports], t, k)


def _vsum(ports, types, t, k=1):
    return any(p.present for p in ports), TH.vsum([_held(p) for p in ports], t.heads)


def _theta(ports, types, t, k=1):
    """On vectors the cosine encoding and arg-max (figure 6-7); on theta[N] patterns the pointwise sum."""
    f = TH.tsum if isinstance(t, ThetaT) else TH.theta
    return any(p.present for p in ports), f([_held(p) for p in ports], t.heads)



# Generated-code form of each kind: LIR views (present, value, active, last) -> LIR (present, value).


def _l_suppress(v, mask, wm, locked):
    (dp, dv, da, dl), (ip, iv, ia, il) = v
    return Bin("or", dp, Bin("and", Un("not", da), ip)), Sel(dp, dv, iv)


def _l_inhibit(v, mask, wm, locked):
    (dp, dv, da, dl), (ip, iv, ia, il) = v
    return Bin("and", ip, Un("not", da)), iv


def _l_partial(v, mask, wm, locked):
    (dp, dv, da, dl), (ip, iv, ia, il) = v
    base = Sel(ip, iv, C0)
    replaced = Bin("|", Bin("&", base, Const(mask.value & ~wm.value)), Sel(dl, wm, C0))
    return Bin("or", dp, ip), Sel(da, replaced, base)


def _l_augment(v, mask, wm, locked):
    pres, val = C0, C0
    for p, _, a, l in v:
        pres = Bin("or", pres, p)
        val = Bin("|", val, Sel(a, l, C0))
    return pres, val


def _l_andnot(v, mask, wm, locked):
    (ap, av, aa, al), (bp, bv, ba, bl) = v
    block = Sel(ba, bl, C0)
    return ap, Bin("&", av, Un("~", block))


def _l_wire(v, mask, wm, locked):
    ((p, val, a, l),) = v
    return p, Sel(Bin("!=", Bin("&", val, wm), C0), C1, C0)


def _l_lock(v, mask, wm, locked):
    (dp, dv, da, dl), (ip, iv, ia, il) = v
    return Bin("or", dp, Bin("and", ip, Un("not", locked))), Sel(dp, dv, iv)


KINDS: dict[str, NodeKind] = {k.name: k for k in (
    NodeKind("suppress", "S", ("dominant", "inferior"), ("dominant",),
             "the dominant's packets replace the inferior's (figure 2-2)", _suppress, _l_suppress,
             "first", ("dominant", "inferior"), valid_roles=("dominant",)),
    NodeKind("inhibit", "I", ("dominant", "inferior"), ("dominant",),
             "the dominant's packets block the inferior's (figure 2-2)", _inhibit, _l_inhibit,
             "first", ("inferior",), valid_roles=("dominant",)),
    NodeKind("partial", "P", ("dominant", "inferior"), ("dominant",),
             "suppression of one wire of a two-wire bundle (CRUSH/SPREAD, figure 3-6)", _partial, _l_partial,
             "all"),
    NodeKind("augment", "OR", ("input",), ("input",),
             "OR of the active inputs' wires (figure 6-2)", _augment, _l_augment, "all"),
    NodeKind("andnot", "AN", ("input", "blocker"), ("blocker",),
             "the first input with the blocker's wires cleared (figure 6-2)", _andnot, _l_andnot,
             "first", ("input",)),
    NodeKind("wire", "W", ("input",), (),
             "one wire of a two-wire bundle, as a bit", _wire, _l_wire, "first", ("input",)),
    NodeKind("lock", "L", ("dominant", "inferior"), ("dominant",),
             "Brooks' 1986 packet model: one dominant packet seizes the node for a fixed time (figure 2-6a)", _lock,
             _l_lock, "first", ("dominant", "inferior"), lockout=True, valid_roles=("dominant",)),
)}
for _k in (
    NodeKind("valve", "V", ("dominant", "inferior"), ("dominant", "inferior"),
             "valve suppressor: D = D2 + D1 (1 - S2), S = S2 + S1 (1 - S2) (figure 6-4)", _valve, None,  # type: ignore[arg-type]
             "all", graded=True),
    NodeKind("vinhibit", "VI", ("dominant", "inferior"), ("dominant", "inferior"),
             "valve inhibitor: v = v1 (1 - v2), v2 the dominant's strength (figure 6-3)", _vinhibit, None,  # type: ignore[arg-type]
             "first", ("inferior",), graded=True),
    NodeKind("cluster", "A", ("input",), ("input",),
             "augmentation cluster: v = v1 + v2 - v1 v2 (figure 6-3); oversampled k times: 1 - (1 - v)^k",
             _cluster, None,  # type: ignore[arg-type]
             "all", graded=True),
    # §6.4's potential fields and Arbib and House's theta-space (figures 6-5 .. 6-7): vector commands
    # (herbertc/theta.py); their generated-code form is lower_theta.py's.
    NodeKind("vsum", "VS", ("input",), ("input",),
             "vector fusion: the inputs' x and y components added, the resultant's length at its heading "
             "(potential fields, figure 6-5)", _vsum, None,  # type: ignore[arg-type]
             "all", graded=True),
    NodeKind("theta", "TH", ("input",), ("input",),
             "theta-space summation: each input's pattern m cos(theta - alpha) over N headings, summed "
             "pointwise; the arg-max heading at the peak's height (figures 6-6, 6-7)", _theta, None,  # type: ignore[arg-type]
             "all", graded=True),
):
    KINDS[_k.name] = _k
BY_SYMBOL = {k.symbol: k for k in KINDS.values()}
