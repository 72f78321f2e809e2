"""The hardware simulator: every board on its own clock, packets on serial lines,
hardware suppressor nodes with time constants (TR 1151 §2.3; docs/multiprocessor.md).

Each board runs the reference evaluator's semantics (herbertc/evaluator.py) for its own
modules and its software arbitration, at its own rate: the circuit's clock times
(1 + skew), skew drawn uniformly within ±`skew`, and a random phase -- both from the
run's seed (`default_rng([seed, COMPONENT, board index])`).  What crosses a board goes
as packets: a line's transmitter sends the newest packet its board produced as soon as
the line is free (strobe, then the bits, content-dependent duration; link.py); a
receiver sees a packet on the board's first tick after the packet's last bit.  A
hardware suppressor switches to its dominant input at each dominant strobe and back
`suppressor_s` seconds later; a packet that does not pass the switch whole is
truncated and dropped (its receiver sees either a new strobe or no strobe at all).
The actuators (the motor controllers) take the last whole packet on their cables at
the circuit's nominal clock, the rate the world steps the controller.

Limit: with no skew and no phase, infinite baud and a suppressor time constant below
one tick, this is the synchronous run tick for tick (tests/test_hardware.py).
"""
from __future__ import annotations

import bisect
import copy
import heapq
import math
from dataclasses import dataclass, field, replace
from typing import Any, Mapping

import numpy as np

from .. import ir
from ..evaluator import Evaluator
from ..types import Type
from ..wires import Column, trace_columns
from .link import LinkTiming
from .partition import Hw, Line, Partition, Sw, board_reads, partition, refuse_node_taps

COMPONENT = 0x2E3  # §2.3: this component's word in default_rng([seed, COMPONENT, i])
ABSENT = (False, 0, ())


@dataclass(frozen=True)
class HardwareConfig:
    seed: int = 0
    skew: float = 0.2  # each board's clock within ±skew of nominal ("as much as 20%")
    phase: bool = True  # a random phase per board ("an arbitrary phase")
    baud: float = 300.0
    suppressor_s: float | None = None  # None: slightly longer than the interpacket time (§2.3)
    # not in the seed: every actuator's expiry at least the suppressors' time constant, so a
    # command lasts until the next packet can come (stretch_expiry)
    expire_tau: bool = False

    def timing(self) -> LinkTiming:
        return LinkTiming(self.baud)

    def label(self) -> str:
        return (f"seed {self.seed}, skew ±{self.skew * 100:g}%{'' if self.phase else ', no phase'}, "
                f"{self.baud:g} baud")


def engine_for(backend: str) -> str:
    """The boards' engine for a backend: their per-board C firmware for c (the same bytes
    as the reference boards, faster), else the reference semantics (ref, py)."""
    return "c" if backend == "c" else "ref"


@dataclass
class Packet:
    start: float
    end: float
    value: int
    winner: tuple[str, ...]


class BoardEvaluator(Evaluator):
    """The full circuit's evaluator, restricted to one board: its modules, its software
    nodes; what comes over serial lines read from `inbox`; an arbitration chain that
    ends in a hardware node evaluated with its foreign input cut."""

    def __init__(self, circuit: ir.Circuit, modules: set[str], nodes: set[str], cut: set[ir.Key],
                 params=None, disabled=frozenset(), taps: frozenset[str] = frozenset()):
        self.board_modules = modules
        self.board_nodes = nodes
        self.cut = cut
        self.inbox: dict[ir.Key, tuple] = {}
        self.taps = taps  # the actuators whose commands its modules read (heard on their cables)
        super().__init__(circuit, params, disabled)

    def _module(self, m, env, out_vals) -> None:
        if m.name in self.board_modules:
            super()._module(m, env, out_vals)
        else:
            for o in m.outputs:
                out_vals[o] = ABSENT

    def _node(self, n, out_vals, node_vals):
        return super()._node(n, out_vals, node_vals) if n.id in self.board_nodes else ABSENT

    def _source(self, src, out_vals, node_vals):
        if src is None:  # an actuator nothing drives (a device file alone)
            return ABSENT
        k = src.key
        if k in self.inbox:
            return self.inbox[k]
        if k in self.cut:
            return ABSENT
        return super()._source(src, out_vals, node_vals)

    def _tapped(self, n, node_vals):
        """A node tap of a node whose cable this board listens on: the packet heard."""
        return self.inbox[n.key] if n.key in self.inbox else node_vals[n.id]

    def _actuator(self, a, out_vals, node_vals):
        """A tapped actuator: its rules applied to the packets the board hears on its
        cables (inbox), on the board's own clock; any other: nothing (not this board's)."""
        if a.name in self.taps:
            return Evaluator._actuator(self, a, out_vals, node_vals)
        return 0, ()

    def _commit_mono(self, m, env) -> None:
        if m.module is None or m.module in self.board_modules:
            super()._commit_mono(m, env)

    def _wires(self, env, out_vals, node_vals):
        self.out_vals, self.node_vals = out_vals, node_vals
        return super()._wires(env, out_vals, node_vals)

    def run(self, inputs, inbox) -> None:
        """One tick of this board (the face shared with firmware.CBoard)."""
        self.inbox = inbox
        self.step(inputs)

    def sent(self, src: ir.Source) -> tuple:
        """(present, value, winner) of a source this board computed in its last tick."""
        return self.out_vals[src] if isinstance(src, ir.Output) else self.node_vals[src.id]


class MotorEvaluator(BoardEvaluator):
    """The actuators' end of the cables: no modules, no nodes, the actuators' own logic
    (expiry, idle, two-wire) on the packets received.  It also computes the trace's
    sensors, signals and top-level monostables; `wires=False` leaves the signals and
    monostables out (they feed only the trace, never a command): the commands, their
    winners and the sensors stay, at a fraction of the cost on a large circuit."""

    def __init__(self, circuit, params=None, disabled=frozenset(), wires: bool = True):
        if not wires:
            circuit = copy.copy(circuit)
            circuit.schedule = [k for k in circuit.schedule if k.kind == "actuator"]
            circuit.monostables = {}
        super().__init__(circuit, set(), set(), set(), params, disabled)
        if not wires:
            self.columns = [col for col in self.columns if col.group in ("sensor", "actuator", "winner")]

    def _actuator(self, a, out_vals, node_vals):
        return Evaluator._actuator(self, a, out_vals, node_vals)


@dataclass
class Transmitter:
    line: Line
    packets: list[Packet] = field(default_factory=list)
    pending: tuple[int, tuple[str, ...]] | None = None
    free_at: float = -math.inf


@dataclass
class BoardClock:
    name: str
    period: float
    phase: float
    skew: float
    n: int = 0

    def time(self, n: int) -> float:
        return self.phase + n * self.period


class HardwareController:
    """reset() / step(inputs) -> {actuator: code} / probe(): the controller face of
    runtime/backends.py, one step per nominal tick of the circuit's clock."""

    def __init__(self, circuit: ir.Circuit, config: HardwareConfig = HardwareConfig(),
                 params: Mapping[str, int] | None = None, disabled=frozenset(), part: Partition | None = None,
                 engine: str = "ref", wires: bool = True):
        self.engine = engine  # "ref": each board on the reference evaluator; "c": on its firmware (firmware.py)
        self.wires = wires  # False: probe() leaves signals and top-level monostables None (MotorEvaluator)
        self.evals: dict[str, BoardEvaluator] = {}  # made once, reset by every reset()
        self.cfg = config
        self.timing = config.timing()
        self.period = 1.0 / float(circuit.clock_hz)
        # hardware suppressor time constant: slightly longer than the interpacket time
        # (the longest packet plus the rest, or a (slow) board's tick if that is longer)
        slow_tick = self.period / (1 - config.skew) if config.skew < 1 else self.period
        self.tau = config.suppressor_s if config.suppressor_s is not None else \
            1.25 * max(self.timing.longest_s + self.timing.gap_s, slow_tick)
        if config.expire_tau:
            circuit = stretch_expiry(circuit, math.ceil(self.tau / self.period))
        self.c = circuit
        self.p = part or partition(circuit)
        refuse_node_taps(self.p, firmware=engine == "c")
        self.disabled = set(disabled)
        self.params = params
        self.columns: list[Column] = trace_columns(circuit) + [
            Column(f"link:{ln.name}", "link", _type(ln), ln.key, ln) for ln in sorted(self.p.lines.values(),
                                                                                    key=lambda ln: ln.name)]
        self.motor = MotorEvaluator(circuit, params, self.disabled, wires)
        self.drivers = {s.key for a in circuit.actuators.values()
                        for s in ([a.driver] if a.driver is not None else []) + list(a.wire_drivers.values())}
        self.reset()

    # ------------------------------------------------------------------ state
    def reseed(self, seed: int) -> None:
        """Draw the boards' clocks from `seed` at the next reset() (a new trial on the same
        boards: the firmware is built once)."""
        self.cfg = replace(self.cfg, seed=seed)

    def reset(self) -> None:
        c, p = self.c, self.p
        self.order = p.order()
        self.clocks: dict[str, BoardClock] = {}
        for i, name in enumerate(sorted(p.boards)):
            b = p.boards[name]
            rng = np.random.default_rng([self.cfg.seed, COMPONENT, i])
            skew = float(rng.uniform(-self.cfg.skew, self.cfg.skew)) if self.cfg.skew > 0 else 0.0
            period = self.period / (1.0 + skew)
            phase = float(rng.uniform(0.0, period)) if self.cfg.phase else 0.0
            self.clocks[name] = BoardClock(name, period, phase, skew)
            if name in self.evals:
                self.evals[name].reset()
            elif self.engine == "c":
                from .firmware import CBoard
                self.evals[name] = CBoard(p, name, self.params, self.disabled)  # type: ignore[assignment]
            else:
                cut = {h.inferior for h in p.hardware() if h.board == name}
                self.evals[name] = BoardEvaluator(c, set(b.modules), set(b.software_nodes), cut, self.params,
                                                  self.disabled, frozenset(board_reads(c, b.modules)[1]))
        self.motor.reset()
        self._plan: list[tuple] | None = None  # probe()'s (evaluator, column name) per column
        self.tx: dict[ir.Key, Transmitter] = {k: Transmitter(ln) for k, ln in p.lines.items() if isinstance(ln.src, Sw)}
        # (receiver, line) -> (the time it last listened, the (end, start) of the last packet it took)
        self.heard: dict[tuple[str, ir.Key], tuple[float, tuple[float, float]]] = {}
        self.queue: list[tuple] = []
        self.seq = 0
        for name, clk in self.clocks.items():
            if name not in self.disabled:  # a board's shutdown switch (§2.3): it never runs
                self._push(clk.time(0), 0, self.order.index(name), ("tick", name))
        self.k = 0
        self.inputs: Mapping[str, int] = {}

    def _push(self, t: float, prio: int, sub: int, ev: tuple) -> None:
        self.seq += 1
        heapq.heappush(self.queue, (t, prio, sub, self.seq, ev))

    # ------------------------------------------------------------------ lines
    def packets(self, key: ir.Key, t0: float, t1: float) -> list[Packet]:
        """The whole packets on line `key` whose last bit falls in (t0, t1]."""
        ln = self.p.lines[key]
        if isinstance(ln.src, Sw):
            pk = self.tx[key].packets  # in time order: ends increase
            lo = bisect.bisect_right(pk, t0, key=_end)
            hi = bisect.bisect_right(pk, t1, key=_end)
            return pk[lo:hi]
        h: Hw = ln.src  # type: ignore[assignment]
        return self._switch(h, t0, t1)

    def _switch(self, h: Hw, t0: float, t1: float) -> list[Packet]:
        """A hardware node's output: its dominant packets that end within `tau` of their
        strobe (suppressor only), and its inferior's packets during which no dominant
        strobe came or was still holding the switch."""
        tau = self.tau
        dom = self.tx[h.dominant].packets
        out: list[Packet] = []
        if h.kind == "suppress":
            lo = bisect.bisect_right(dom, t0, key=_end)
            hi = bisect.bisect_right(dom, t1, key=_end)
            out += [q for q in dom[lo:hi] if q.end <= q.start + tau]  # else cut off when the switch fell back
        for q in self.packets(h.inferior, t0, t1):
            # any dominant strobe in (start - tau, end]: switched away for some of it
            i = bisect.bisect_right(dom, q.start - tau, key=_start)
            if i < len(dom) and dom[i].start <= q.end:
                continue  # truncated (or inhibited)
            out.append(q)
        out.sort(key=lambda q: (q.end, q.start))
        return out

    def _receive(self, who: str, key: ir.Key, t: float) -> tuple:
        """The newest whole packet on `key` that `who` has not taken yet.  A packet that
        ends at the very instant `who` last listened, sent after it listened (a board
        later in the same instant: infinite baud), is taken now, not lost."""
        t0, last = self.heard.get((who, key), (-math.inf, (-math.inf, -math.inf)))
        got = [q for q in self.packets(key, math.nextafter(t0, -math.inf), t) if (q.end, q.start) > last]
        if not got:
            self.heard[(who, key)] = (t, last)
            return ABSENT
        q = got[-1]
        self.heard[(who, key)] = (t, (q.end, q.start))
        return (True, q.value, q.winner)

    def _send(self, tx: Transmitter, t: float) -> None:
        if tx.pending is None or t < tx.free_at:
            return
        value, winner = tx.pending
        tx.pending = None
        end = t + self.timing.duration(value)
        tx.packets.append(Packet(t, end, value, winner))
        tx.free_at = end + self.timing.gap_s
        if tx.free_at > t:
            self._push(tx.free_at, 1, 0, ("free", tx.line.key))
        self._trim(tx, t)

    def _trim(self, tx: Transmitter, t: float) -> None:
        """Forget packets long past (every receiver has taken them)."""
        horizon = t - 4 * max(self.tau, self.period * 2, self.timing.longest_s) - 1.0
        if len(tx.packets) > 64 and tx.packets[0].end < horizon:
            tx.packets = [q for q in tx.packets if q.end >= horizon]

    # ------------------------------------------------------------------ time
    def _tick(self, name: str, t: float) -> None:
        ev = self.evals[name]
        b = self.p.boards[name]
        ev.run(self.inputs, {ln.key: self._receive(name, ln.key, t) for ln in b.inputs})
        for ln in b.outputs:
            val = ev.sent(ln.source)
            tx = self.tx[ln.key]
            if val[0]:
                tx.pending = (val[1], val[2])
            self._send(tx, t)
        clk = self.clocks[name]
        clk.n += 1
        self._push(clk.time(clk.n), 0, self.order.index(name), ("tick", name))

    def _run_until(self, t: float, inclusive: bool) -> None:
        while self.queue and (self.queue[0][0] < t or (inclusive and self.queue[0][0] == t)):
            tm, _, _, _, ev = heapq.heappop(self.queue)
            if ev[0] == "tick":
                self._tick(ev[1], tm)
            else:
                self._send(self.tx[ev[1]], tm)

    def step(self, inputs: Mapping[str, int]) -> dict[str, int]:
        t = self.k * self.period
        self._run_until(t, inclusive=False)
        self.inputs = dict(inputs)
        self._run_until(t, inclusive=True)
        m = self.motor
        m.inbox = {k: self._receive("motor", k, t) for k in self.drivers}
        out = m.step(self.inputs)
        self.k += 1
        return out

    # ------------------------------------------------------------------ probe
    def arrivals(self) -> dict[ir.Key, int | None]:
        """Per line: the last whole packet that arrived during the last nominal tick."""
        t = (self.k - 1) * self.period
        t_prev = (self.k - 2) * self.period if self.k > 1 else -math.inf
        out = {}
        for k in self.p.lines:
            got = self.packets(k, t_prev, t)
            out[k] = got[-1].value if got else None
        return out

    def probe(self) -> tuple:
        arrivals = self.arrivals()
        if self._plan is None:
            self._plan = self._probe_plan()
        return tuple(arrivals.get(name) if ev is None else ev.values.get(name) if ev.values else None
                     for ev, name in self._plan)

    def _probe_plan(self) -> list[tuple]:
        """Per trace column, (the evaluator that computes it, its name); (None, line key)
        for a link column."""
        owner: dict[str, str] = {}
        for name, b in self.p.boards.items():
            for mname in b.modules:
                owner[mname] = name
        plan: list[tuple] = []
        for col in self.columns:
            ent: Any = col.entity
            if col.group == "link":
                plan.append((None, ir.Key(col.key)))
                continue
            ev: Any = self.motor
            if col.group == "module":
                ev = self.evals[owner[ent.module.name]]
            elif col.group == "mono" and ent.module is not None:
                ev = self.evals[owner[ent.module]]
            elif col.group == "node":
                ev = self.evals[self.p.loc[ent.key].board]  # type: ignore[union-attr]
            plan.append((ev, col.name))
        return plan

    def describe_clocks(self) -> list[str]:
        return [f"board {n}: clock {1 / c.period:.3f} Hz (skew {c.skew * 100:+.1f}%), phase {c.phase * 1e3:.1f} ms"
                for n, c in sorted(self.clocks.items())]


def stretch_expiry(circuit: ir.Circuit, ticks: int) -> ir.Circuit:
    """The circuit with every actuator expiring after at least `ticks` (its expiry is
    otherwise its modules' packet period, one tick for most: at 100 Hz 10 ms, shorter than
    any packet at 300 or 1200 baud, so on boards a command would last one tick per packet).
    Not in the seed; HardwareConfig.expire_tau.  An expiry given by a parameter is kept."""
    out = copy.copy(circuit)
    out.graph = circuit.graph.copy()
    out.actuators = {}
    for name, a in circuit.actuators.items():
        if a.expire.param is None and a.expire.ticks < ticks:
            a = copy.copy(a)
            a.expire = ir.Dur(ticks, None, f"{ticks} ticks (on boards)")
            out.graph.nodes[a.key]["entity"] = a
        out.actuators[name] = a
    return out


def _end(q: Packet) -> float:
    return q.end


def _start(q: Packet) -> float:
    return q.start


def _type(ln: Line) -> Type:
    return ln.source.type


def without_links(columns: list[Column], rows: list) -> tuple[list[Column], list]:
    """The trace without its link columns (what a synchronous run's reader expects: the
    HTML replay checks its columns against the circuit's)."""
    keep = [i for i, col in enumerate(columns) if col.group != "link"]
    return [columns[i] for i in keep], [tuple(row[i] for i in keep) for row in rows]
