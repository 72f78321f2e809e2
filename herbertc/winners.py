"""Which module's command reaches each actuator: the label tables of the winner wires.

Every packet source carries, beside its value, a *winner code*: an index into the
source's label table, whose entry names the modules the packet comes from ("" = none,
always code 0; several modules are joined by "+", dominant first).  A module output's
table is ("", module); a node's follows from its kind's `winner` rule (nodes.py):

  "first"  the packet of the first present port among `passes`: the tables of those
           ports, concatenated (code 0 shared), each port's codes shifted past the
           ones before it;
  "all"    every port's contribution in port order (a timed port's last packet while
           it is active, an untimed port's packet when present): the row-major product
           of the ports' tables, code = ((c0 * n1) + c1) * n2 + ...

An actuator's table is its driver's, or for a split two-wire bundle the product of
its two wires' drivers (first wire first).  The same modules can reach a node by two
paths (a wire tap), so one label may appear at several codes; the code a circuit
computes is always the label's first one (`canonical`).  The reference evaluator
computes winners as tuples of module names and encodes them with these tables; the
generated code computes the codes directly (lower.py): the differential tests compare
the two.  docs/semantics.md, "Winners".
"""
from __future__ import annotations

from itertools import product

from . import ir
from .nodes import KINDS
from .types import TwoWireT

Labels = tuple[str, ...]


def join(parts) -> str:
    """Module names (or "+"-joined labels) -> one label, each module once, in order."""
    names: dict[str, None] = {}
    for p in parts:
        for n in p.split("+"):
            if n:
                names[n] = None
    return "+".join(names)


def canonical(labels: Labels) -> dict[int, int]:
    """Codes whose label appeared at a smaller code -> that first code."""
    first: dict[str, int] = {}
    remap = {}
    for code, label in enumerate(labels):
        if label in first:
            remap[code] = first[label]
        else:
            first[label] = code
    return remap


def first_of(tables: list[Labels]) -> Labels:
    out = [""]
    for t in tables:
        out += t[1:]
    return tuple(out)


def all_of(tables: list[Labels]) -> Labels:
    return tuple(join(combo) for combo in product(*tables))


def passing(n: ir.Node) -> list[tuple[int, ir.Port]]:
    """(port index, port) of a "first" node's passing ports, in priority order."""
    kind = KINDS[n.kind]
    return [(i, p) for role in kind.passes for i, p in enumerate(n.ports) if p.role == role]


class Tables:
    """Label tables of every source (by IR key) and actuator (by name) of one circuit."""

    def __init__(self, c: ir.Circuit):
        self.by_key: dict[str, Labels] = {}
        self.actuators: dict[str, Labels] = {}
        for a in sorted(c.actuators.values(), key=lambda a: a.name):
            if a.wire_drivers:
                assert isinstance(a.type, TwoWireT)
                hi, lo = a.type.wires
                self.actuators[a.name] = all_of([self.source(a.wire_drivers[hi]), self.source(a.wire_drivers[lo])])
            else:
                self.actuators[a.name] = self.source(a.driver) if a.driver is not None else ("",)

    def source(self, src: ir.Source) -> Labels:
        got = self.by_key.get(src.key)
        if got is not None:
            return got
        if isinstance(src, ir.Output):
            t: Labels = ("", src.module.name)
        else:
            kind = KINDS[src.kind]
            if kind.winner == "first":
                t = first_of([self.source(p.source) for _, p in passing(src)])
            else:
                t = all_of([self.source(p.source) for p in src.ports])
        self.by_key[src.key] = t
        return t
