"""Which wires a trace shows, in which order, and how their values are written.

One definition shared by every backend and the reference evaluator, so traces from
any of them can be compared byte for byte.  Columns are grouped (sensors, signals,
monostables, module outputs, arbitration nodes, actuators) and sorted by name within
each group; each actuator's column is followed by its winner, `ACTUATOR.winner` (the
module(s) whose command reaches it this tick, winners.py).
"""
from __future__ import annotations

from dataclasses import dataclass

from . import ir
from .types import BIT, EnumT, RecordT, Type, fmt_value
from .winners import Tables

GROUPS = ("sensor", "signal", "mono", "module", "node", "actuator", "winner")


@dataclass(frozen=True)
class Column:
    name: str  # CSV header / VCD variable
    group: str
    type: Type
    key: str  # IR graph key
    entity: ir.Entity | None = None


def trace_columns(c: ir.Circuit) -> list[Column]:
    cols: list[Column] = []
    for s in sorted(c.sensors.values(), key=lambda s: s.name):
        if isinstance(s.type, RecordT):
            for n, t in s.type.fields:
                cols.append(Column(f"{s.name}.{n}", "sensor", t, s.key))
        else:
            cols.append(Column(s.name, "sensor", s.type, s.key))
    cols += [Column(s.name, "signal", s.type, s.key, s) for s in sorted(c.signals.values(), key=lambda s: s.name)]
    cols += [Column(m.name, "mono", m.value_type or BIT, m.key, m) for m in sorted(c.monostables.values(), key=lambda m: m.name)]
    outs = sorted(c.outputs(), key=lambda o: o.label)
    cols += [Column(o.label, "module", o.type, o.key, o) for o in outs]
    cols += [Column(n.id, "node", n.type, n.key, n) for n in sorted(c.nodes.values(), key=lambda n: n.id)]
    tables = Tables(c)
    for a in sorted(c.actuators.values(), key=lambda a: a.name):
        cols.append(Column(a.name, "actuator", a.type, a.key, a))
        cols.append(Column(winner_column(a.name), "winner", EnumT(winner_column(a.name), tables.actuators[a.name]),
                           f"winner:{a.name}", a))
    return cols


def winner_column(actuator: str) -> str:
    return f"{actuator}.winner"


def format_cell(v: int | None, t: Type) -> str:
    return "" if v is None else fmt_value(v, t)
