"""Hardware budgets per board (TR 1151 §2.3): state bytes against the board's RAM, an
estimate of the operations per packet period, serial inputs/outputs and hardware
suppressors against what a board has.  The numbers are estimates (docs/multiprocessor.md,
"Budgets"): what a careful 6800 coder would need, counted from the IR; not a compiler's
exact figures.

State: a monostable's counter (and refractory counter) in as many bytes as its duration
needs; a held/rise/fall/prev register; a node port's hold counter and last packet; a
sensor's latch; a packet buffer (3 bytes) and a bit counter per serial line; a packet
period counter per `every` module.  Operations: per tick, 3 instructions per byte of
operand per operator (load, operate, store on an 8-bit machine) over the expressions
the board evaluates (its modules and the signals they read), 8 per node port and per
monostable; times the ticks in one packet period (clock / packets a second).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .. import ast as A
from .. import ir
from ..passes.walk import subexprs
from .partition import Board, Hw, Partition

OPS_PER_BYTE = 3
OPS_PER_PORT = 8
OPS_PER_MONO = 8


def nbytes(max_value: int) -> int:
    return max(1, math.ceil(max(max_value, 1).bit_length() / 8))


@dataclass(frozen=True)
class Budget:
    board: str
    modules: int
    state_bytes: int
    ops_per_packet: int
    serial_in: int
    serial_out: int
    suppressors: int

    def over(self, b: Board) -> list[str]:
        """What exceeds the board type's limits, in words with the numbers."""
        t = b.type
        out = []
        if self.state_bytes > t.ram_bytes:
            out.append(f"{self.state_bytes} bytes of state > {t.ram_bytes} bytes of RAM")
        if self.ops_per_packet > t.ops_per_packet:
            out.append(f"~{self.ops_per_packet} operations per packet > {t.ops_per_packet}")
        if self.serial_in > t.serial_in:
            out.append(f"{self.serial_in} serial inputs > {t.serial_in}")
        if self.serial_out > t.serial_out:
            out.append(f"{self.serial_out} serial outputs > {t.serial_out}")
        if self.suppressors > t.suppressors:
            out.append(f"{self.suppressors} hardware suppressor nodes > {t.suppressors}")
        return out


def _needs(c: ir.Circuit, b: Board) -> list[ir.Key]:
    """The signals, monostables and sensors the board's modules read (transitively)."""
    import networkx as nx
    seen: set[ir.Key] = set()
    for m in b.modules:
        seen |= {ir.Key(k) for k in nx.ancestors(c.graph, c.modules[m].key)}
    return sorted(k for k in seen if k.kind in ("signal", "mono", "sensor"))


def _expr_cost(e: A.Expr | None) -> tuple[int, int]:
    """(operations, register bytes) of one expression."""
    if e is None:
        return 0, 0
    ops = regs = 0
    for x in subexprs(e):
        width = getattr(getattr(x, "ty", None), "width", 8) or 8
        if isinstance(x, (A.Unary, A.Binary, A.IfExpr, A.Call, A.Index, A.FieldAccess)):
            ops += OPS_PER_BYTE * nbytes((1 << width) - 1)
        if isinstance(x, A.Call) and x.state is not None:
            regs += nbytes(x.ticks.ticks) if x.func == "held" and x.ticks is not None else nbytes((1 << width) - 1)
    return ops, regs


def budget(p: Partition, b: Board) -> Budget:
    c = p.circuit
    ops = state = 0
    exprs: list[A.Expr | None] = []
    monos: list[ir.Monostable] = []
    for k in _needs(c, b):
        e = c.entity(k)
        if isinstance(e, ir.Signal):
            exprs.append(e.expr)
        elif isinstance(e, ir.Monostable):
            monos.append(e)
        elif isinstance(e, ir.Sensor):
            state += nbytes((1 << e.type.width) - 1)
    for name in b.modules:
        m = c.modules[name]
        exprs.append(m.applicability)
        exprs += [o.expr for o in m.outputs] + [s.expr for s in m.lets]
        if m.mode is not None and m.mode not in monos:
            monos.append(m.mode)
        if m.every is not None:
            state += nbytes(m.every.ticks)
        if m.once:
            state += 1
    for mono in monos:
        exprs += [mono.set_when, mono.clear_when]
        state += nbytes(mono.duration.ticks) + (nbytes(mono.refractory.ticks) if mono.refractory else 0)
        ops += OPS_PER_MONO
    for x in exprs:
        o, r = _expr_cost(x)
        ops += o
        state += r
    for nid in b.software_nodes:
        n = c.nodes[nid]
        for _ in n.ports:
            state += nbytes(n.hold.ticks) + nbytes((1 << n.type.width) - 1)
            ops += OPS_PER_PORT
        if n.lock is not None:
            state += nbytes(n.lock.ticks)
    hws = [h for h in p.hardware() if h.board == b.name]
    serial_in = len(b.inputs) + len(hws)  # the software's inputs, and each suppressor's inferior jack
    serial_out = len([ln for ln in b.outputs if not isinstance(ln.dests[0], Hw)]) + len(hws)
    per_line = math.ceil(b.type.packet_bits / 8) + 1
    state += per_line * (len(b.inputs) + len(b.outputs))
    ticks_per_packet = float(c.clock_hz) / b.type.packet_hz
    return Budget(b.name, len(b.modules), state, math.ceil(ops * ticks_per_packet), serial_in, serial_out, len(hws))


def budgets(p: Partition) -> list[Budget]:
    return [budget(p, b) for b in p.boards.values()]
