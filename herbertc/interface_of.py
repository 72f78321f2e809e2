"""The run-time interface of a compiled circuit (runtime/interface.py) from its IR."""
from __future__ import annotations

from . import ir
from .runtime.interface import CircuitInterface, Port, PortType
from .types import BitT, BitsT, EnumT, GradedT, IntT, RecordT, ThetaT, TwoWireT, Type, VectorT


def port_type(t: Type) -> PortType:
    if isinstance(t, BitT):
        return PortType("bit", 1)
    if isinstance(t, IntT):
        return PortType("sint" if t.signed else "uint", t.width)
    if isinstance(t, BitsT):
        return PortType("bits", t.width)
    if isinstance(t, EnumT):
        return PortType("enum", t.width, t.labels)
    if isinstance(t, TwoWireT):
        return PortType("twowire", 2, t.wires)
    if isinstance(t, GradedT):  # the raw fixed-point counts (a dual bundle: L above R), docs/semantics.md
        return PortType("graded", t.width, t.wires or (), frac=t.frac)
    if isinstance(t, VectorT):  # m << 16 | heading; `width` carries N, the headings
        return PortType("vector", t.width, (), frac=15, heads=t.heads)
    if isinstance(t, ThetaT):  # the packed cells; `heads` carries N
        return PortType("theta", t.width, (), heads=t.heads)
    if isinstance(t, RecordT):
        return PortType("record", 0, (), tuple((n, port_type(ft)) for n, ft in t.fields))
    raise TypeError(t)


def interface(c: ir.Circuit) -> CircuitInterface:
    sensors = tuple(Port(s.name, port_type(s.type), float(s.rate_hz) if s.rate_hz else None,
                         float(s.unit.scale) if s.unit else None)
                    for s in sorted(c.sensors.values(), key=lambda s: s.name))
    acts = tuple(Port(a.name, port_type(a.type)) for a in sorted(c.actuators.values(), key=lambda a: a.name))
    return CircuitInterface(c.name, float(c.clock_hz), sensors, acts)
