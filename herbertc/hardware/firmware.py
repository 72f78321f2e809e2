"""Per-board firmware: each board of a partition as a circuit of its own, compiled by
the C backend (`herbertc compile --backend c --per-board -o DIR`).

A board's circuit keeps its modules, its software arbitration and the signals and
monostables they read; every packet stream that reaches its software from elsewhere (a
serial input line, or the input a hardware suppressor takes instead of the software:
"cut") becomes a receiver module `rx.N` gated by two sensors, `rx_N_present` (a whole
packet arrived since the last tick) and `rx_N_value` (its bits).  An actuator whose
command the board's modules read (a tap) is in the board's circuit too, driven by the
receivers of its cables, so the board applies the actuator's rules to what it hears.  The board's outputs
are wires of its own trace (the module outputs and node outputs that the partition's
lines carry).  The generated C has a fixed-size state struct and no heap or stdio; a
serial unit `hb_serial.h` encodes and decodes a 24-bit packet as §2.3's pulse lengths.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field

import networkx as nx

from .. import ast as A
from .. import ir
from ..source import Span
from ..types import BIT
from .partition import Board, Partition, Sw, board_reads, drivers, refuse_node_taps


@dataclass
class Rx:
    source: ir.Key  # the foreign source it stands for
    present: str  # sensor names
    value: str
    module: str


@dataclass
class BoardCircuit:
    board: str
    circuit: ir.Circuit
    rx: list[Rx] = field(default_factory=list)


def _ref(ent, span) -> A.NameRef:
    r = A.NameRef(span, ent.name)
    r.ref = ent
    r.ty = ent.type
    return r


MOTORS = "motor_controllers"  # the host harness's unit for the actuators' end of the cables (host.py)


def board_circuit(p: Partition, board: str) -> BoardCircuit:
    """Board `board`'s circuit; MOTORS: the motor controllers (every driven actuator's
    rules over the packets on its cables, as sim.py's MotorEvaluator)."""
    c = p.circuit
    if board == MOTORS:
        keep: set[ir.Key] = set()
        b, taps = Board(MOTORS), [a for a in sorted(c.actuators) if drivers(c.actuators[a])]
    else:
        b = p.boards[board]
        keep, taps = board_reads(c, b.modules)
    refuse_node_taps(p, firmware=True)
    sub = ir.Circuit(f"{c.name}_{board}", c.clock_hz, files=list(c.files))
    sub.consts, sub.params, sub.param_values, sub.types, sub.names = c.consts, c.params, c.param_values, c.types, c.names
    sub.sensors = {s.name: s for s in c.sensors.values() if s.key in keep}
    sub.signals = {s.name: s for s in c.signals.values() if s.key in keep}
    sub.monostables = {m.name: m for m in c.monostables.values() if m.key in keep}
    sub.modules = {m: c.modules[m] for m in b.modules}
    g = nx.DiGraph()
    for k in keep:
        g.add_node(k, entity=c.entity(k))
    for u, v, d in c.graph.edges(data=True):
        if u in keep and v in keep:
            g.add_edge(u, v, **d)
    rxs: list[Rx] = []
    rx_out: dict[ir.Key, ir.Output] = {}
    nodes: dict[str, ir.Node] = {}
    span = c.modules[b.modules[0]].span if b.modules else Span(c.files[-1] if c.files else "<circuit>", 1, 1, 1, 2)

    def receiver(key: ir.Key, ty, actuator: str) -> ir.Output:
        """The packet stream `key` heard from elsewhere, as a module gated by two sensors."""
        if key not in rx_out:
            i = len(rxs)
            pres = ir.Sensor(f"rx_{i}_present", span, BIT)
            val = ir.Sensor(f"rx_{i}_value", span, ty)
            mod = ir.Module(f"rx.{i}", span, board, _ref(pres, span), None)
            out = ir.Output(mod, actuator, None, _ref(val, span), ty, span)
            mod.outputs.append(out)
            sub.sensors[pres.name], sub.sensors[val.name] = pres, val
            sub.modules[mod.name] = mod
            for e in (pres, val, mod):
                g.add_node(e.key, entity=e)
            g.add_edge(pres.key, mod.key)
            g.add_edge(val.key, mod.key)
            rx_out[key] = out
            rxs.append(Rx(key, pres.name, val.name, mod.name))
        return rx_out[key]

    for nid in [k.name for k in c.schedule if k.kind == "node" and k.name in b.software_nodes]:
        n = c.nodes[nid]
        ports = []
        for port in n.ports:
            src = port.source
            if isinstance(src, ir.Node) and src.id in nodes:
                src = nodes[src.id]
            elif p.loc[port.source.key] != Sw(board) or (isinstance(src, ir.Node) and src.id not in b.software_nodes):
                src = receiver(port.source.key, port.source.type, n.target.split(".")[0])
            ports.append(ir.Port(port.role, src))
        nn = copy.copy(n)
        nn.ports = ports
        nodes[nid] = nn
        g.add_node(nn.key, entity=nn)
        for port in ports:
            g.add_edge(port.source.module.key if isinstance(port.source, ir.Output) else port.source.key, nn.key)
    sub.nodes = nodes
    for name in taps:  # a tapped actuator: its rules over what the board hears on its cables
        a = copy.copy(c.actuators[name])
        heard = {}
        for s in drivers(a):
            local = p.loc[s.key] == Sw(board)
            heard[s.key] = (nodes[s.id] if isinstance(s, ir.Node) else s) if local else receiver(s.key, s.type, name)
        if a.driver is not None:
            a.driver = heard[a.driver.key]
        a.wire_drivers = {w: heard[d.key] for w, d in a.wire_drivers.items()}
        sub.actuators[name] = a
        g.add_node(a.key, entity=a)
        for s in heard.values():
            g.add_edge(s.module.key if isinstance(s, ir.Output) else s.key, a.key)
        for reader in c.graph.successors(a.key):
            if ir.Key(reader) in keep:
                g.add_edge(a.key, reader, **c.graph.edges[a.key, reader])
    sub.levels = {board: list(sub.modules)}
    sub.graph = g
    from ..passes.schedule import ORDER
    sub.schedule = list(nx.lexicographical_topological_sort(
        nx.DiGraph([(u, v) for u, v, d in g.edges(data=True) if not d.get("register")]) if g.edges else g,
        key=lambda k: (ORDER.get(ir.Key(k).kind, 9), k)))
    stepped = ("mono", "signal", "module", "node", "actuator")
    sub.schedule = [ir.Key(k) for k in sub.schedule if ir.Key(k).kind in stepped]
    missing = [k for k in g.nodes if ir.Key(k).kind in stepped and k not in sub.schedule]
    sub.schedule += sorted(ir.Key(k) for k in missing)
    return BoardCircuit(board, sub, rxs)


class CBoard:
    """One board on its generated C (ctypes), with BoardEvaluator's face (run, sent,
    values): the host harness's board.  Packets' winners are bookkeeping of the harness,
    not bits on the wire: a node's is its first present input's (dominant first)."""

    def __init__(self, p: Partition, board: str, params=None, disabled=frozenset()):
        from ..backend_c.loader import CController
        self.bc = board_circuit(p, board)
        mods = self.bc.circuit.modules.values()
        # the switched-off modules and levels this board runs (a board switched off whole
        # never ticks: sim.py); the others are not in its circuit
        mine = {d for d in disabled if d in self.bc.circuit.modules or any(m.level == d for m in mods)}
        self.ctl = CController(self.bc.circuit, params, mine)
        self.names = [col.name for col in self.ctl.columns]
        self.values: dict[str, int | None] = {}
        self.rx_of = {r.source: r for r in self.bc.rx}
        self.rx_mod = {r.module: r for r in self.bc.rx}
        self.inbox: dict = {}

    def reset(self) -> None:
        """Power-on state again (a new run on the same library)."""
        self.ctl.reset()
        self.values, self.inbox = {}, {}

    def run(self, inputs, inbox) -> None:
        self.inbox = inbox
        feed = dict(inputs)
        for r in self.bc.rx:
            present, value, _ = inbox.get(r.source, (False, 0, ()))
            feed[r.present], feed[r.value] = int(present), value
        self.ctl.step(feed)
        self.values = dict(zip(self.names, self.ctl.probe()))

    def sent(self, src: ir.Source) -> tuple:
        sub = self.bc.circuit
        if isinstance(src, ir.Output):
            v = self.values.get(src.label)
            if v is None:
                return (False, 0, ())
            r = self.rx_mod.get(src.module.name)
            return (True, v, self.inbox.get(r.source, (False, 0, ()))[2] if r else (src.module.name,))
        n = sub.nodes[src.id]
        v = self.values.get(n.id)
        if v is None:
            return (False, 0, ())
        from ..nodes import KINDS
        wins = [self.sent(port.source) for port in n.ports]
        if KINDS[n.kind].winner == "all":  # a node that combines wires: every present input's
            return (True, v, tuple(name for present, _, win in wins if present for name in win))
        return (True, v, next((win for present, _, win in wins if present), ()))


def serial_source(timing=None) -> tuple[str, str]:
    """hb_serial.h and hb_serial.c: a packet as pulse widths (in units) and back, with
    link.py's widths.  The strobe is its own line on the board, so it is not a pulse here."""
    from .link import LinkTiming
    t = timing or LinkTiming()
    h = f"""/* hb_serial: the packets of TR 1151 §2.3 as pulse-length modulation (herbertc/hardware/link.py).
 * Generated by herbertc; freestanding: no heap, no I/O library. */
#ifndef HB_SERIAL_H
#define HB_SERIAL_H
#include <stdint.h>

#define HB_PACKET_BITS {t.bits}
#define HB_STROBE_UNITS {t.strobe_units}
#define HB_ZERO_UNITS {t.zero_units}
#define HB_ONE_UNITS {t.one_units}
#define HB_GAP_UNITS {t.gap_units}

/* The data pulses of one packet, low bit first; returns the packet's length in units
 * (strobe included): a packet with many ones takes longer. */
uint16_t hb_serial_encode(uint32_t value, uint8_t pulses[HB_PACKET_BITS]);
/* A received pulse train -> its value; 0 (the packet is dropped) unless it is whole:
 * exactly HB_PACKET_BITS pulses after a strobe, each a zero's or a one's width. */
int hb_serial_decode(const uint8_t *pulses, uint8_t n, uint32_t *value);
#endif
"""
    c = """/* hb_serial: see hb_serial.h.  Generated by herbertc. */
#include "hb_serial.h"

uint16_t hb_serial_encode(uint32_t value, uint8_t pulses[HB_PACKET_BITS]) {
    uint16_t units = HB_STROBE_UNITS;
    uint8_t i;
    for (i = 0; i < HB_PACKET_BITS; i++) {
        pulses[i] = (uint8_t)(((value >> i) & 1u) ? HB_ONE_UNITS : HB_ZERO_UNITS);
        units = (uint16_t)(units + pulses[i]);
    }
    return units;
}

int hb_serial_decode(const uint8_t *pulses, uint8_t n, uint32_t *value) {
    uint32_t v = 0;
    uint8_t i;
    if (n != HB_PACKET_BITS) {
        return 0; /* truncated: a suppressor switched mid-packet */
    }
    for (i = 0; i < HB_PACKET_BITS; i++) {
        if (pulses[i] == HB_ONE_UNITS) {
            v |= (uint32_t)1u << i;
        } else if (pulses[i] != HB_ZERO_UNITS) {
            return 0;
        }
    }
    *value = v;
    return 1;
}
"""
    return h, c
