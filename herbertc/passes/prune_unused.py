"""Pass 9: drop what an imported file declares and this circuit never uses.

A subsystem imports the robot's device file for the few sensors and actuators it
needs; the rest are not part of its circuit: no trace column, no stimulus input, no
warning (W0001/W0002 are about the file being checked, not the files it imports).
Only sensors, signals, standalone monostables and actuators nobody drives are dropped;
a module is never dropped (it is behaviour, not a declaration).
"""
from __future__ import annotations

from typing import TypeVar

import networkx as nx

from .. import ir
from .context import PassContext


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    g = c.graph
    root = c.names.root
    for a in list(c.actuators.values()):
        if a.span.file != root and a.driver is None and not a.wire_drivers:
            del c.actuators[a.name]
            g.remove_node(a.key)
    changed = True
    while changed:  # dropping a signal may leave what it read unread
        changed = _drop_unread(c.sensors, g, root) | _drop_unread(c.signals, g, root) \
            | _drop_unread(c.monostables, g, root)


Declared = TypeVar("Declared", ir.Sensor, ir.Signal, ir.Monostable)


def _drop_unread(table: dict[str, Declared], g: nx.DiGraph, root: str) -> bool:
    """Remove the imported entries nothing reads; True if any went."""
    dropped = False
    for name, e in list(table.items()):
        if e.span.file == root or getattr(e, "module", None) is not None:
            continue
        if g.has_node(e.key) and g.out_degree(e.key) == 0:
            del table[name]
            g.remove_node(e.key)
            dropped = True
    return dropped


def imported(c: ir.Circuit, e) -> bool:
    """Declared in a file the root imports (so warnings about it belong to that file)."""
    return e.span.file != c.names.root
