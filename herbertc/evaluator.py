"""The reference evaluator: the meaning of a circuit, by direct interpretation of the IR.

It shares no code with the backends beyond the IR itself (and nodes.KINDS' reference
`evaluate`), so the differential tests compare two independent implementations of
docs/semantics.md.  Slow and simple on purpose.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from . import ast as A
from . import graded as G
from . import theta as TH
from . import ir
from .nodes import KINDS, PortView, valid_only
from .types import BitsT, GradedT, IntT, RecordT, ThetaT, TwoWireT, Type, VectorT, wrap
from .winners import Tables, join, passing
from .wires import trace_columns


def _trunc_div(a: int, b: int) -> int:
    if b == 0:
        return 0
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


def eval_pure(e: A.Unary | A.Binary, vals: dict) -> int:
    """Exact value of an operator applied to constant operands (constant folding)."""
    if isinstance(e, A.Unary):
        v = vals[e.operand]
        return {"not": lambda: 1 - v, "-": lambda: -v, "~": lambda: ~v}[e.op]()
    a, b = vals[e.left], vals[e.right]
    return _binop(e.op, a, b)


def _binop(op: str, a: int, b: int) -> int:
    if op == "+": return a + b
    if op == "-": return a - b
    if op == "*": return a * b
    if op == "/": return _trunc_div(a, b)
    if op == "%": return 0 if b == 0 else a - b * _trunc_div(a, b)
    if op == "&": return a & b
    if op == "|": return a | b
    if op == "^": return a ^ b
    if op == "<<": return a << min(max(b, 0), 63)
    if op == ">>": return a >> min(max(b, 0), 63)
    if op == "==": return int(a == b)
    if op == "!=": return int(a != b)
    if op == "<": return int(a < b)
    if op == "<=": return int(a <= b)
    if op == ">": return int(a > b)
    if op == ">=": return int(a >= b)
    if op == "and": return int(bool(a) and bool(b))
    if op == "or": return int(bool(a) or bool(b))
    raise ValueError(op)


def _rot(v: int, n: int, w: int) -> int:
    n %= w
    m = (1 << w) - 1
    return ((v << n) | (v >> (w - n))) & m if n else v


@dataclass
class _Command:
    """An actuator's latch: ticks since its last valid command, that command, and who sent it."""
    since: int
    value: int = 0
    winner: tuple[str, ...] = ()


class Evaluator:
    """reset() / step(inputs) -> {actuator: command}; `row()` gives every wire of the last tick."""

    def __init__(self, circuit: ir.Circuit, params: Mapping[str, int] | None = None,
                 disabled: set[str] | frozenset = frozenset()):
        self.c = circuit
        self.params = dict(circuit.param_values or {p: v.default for p, v in circuit.params.items()})
        self.params.update(params or {})
        self.disabled = set(disabled)
        self.columns = trace_columns(circuit)
        self.winner_labels = Tables(circuit).actuators
        self.reset()

    # --------------------------------------------------------------- state
    def reset(self) -> None:
        c = self.c
        self.t = 0
        self.latch: dict[str, int] = {}
        self.acc: dict[str, int] = {}
        for s in c.sensors.values():
            for f in _fields(s):
                self.latch[f] = 0
            if s.rate_hz is not None:
                a, b = _ratio(s.rate_hz, c.clock_hz)
                self.acc[s.name] = b - a
        self.mono = {m.name: [0, 0] for m in c.monostables.values()}  # count, refractory
        self.regs: dict[str, int] = {}  # held/rise/fall registers
        self.prev_app = {m.name: 0 for m in c.modules.values()}
        self.ports: dict[tuple, list] = {}  # (node, port) or (actuator, wire) -> [since, last, last winner]
        self.locks = {n.id: 0 for n in c.nodes.values()}
        self.act = {a.name: _Command(self._ticks(a.expire)) for a in c.actuators.values()}
        for n in c.nodes.values():
            for i, _ in enumerate(n.ports):
                self.ports[(n.id, i)] = [self._ticks(n.hold), 0, ()]
        self.values: dict[str, int | None] = {}

    def _ticks(self, d: ir.Dur) -> int:
        return self.params[d.param.name] if d.param is not None else d.ticks

    # --------------------------------------------------------------- one tick
    def step(self, inputs: Mapping[str, int]) -> dict[str, int]:
        c = self.c
        env: dict[str, int] = {}
        pending: dict[str, int] = {}
        self.pending = pending
        self.deferred: list[tuple[str, A.Expr]] = []  # prev(x) registers: x is read after everything else
        # 1. sensors, sampled at their rates (sample and hold)
        for s in c.sensors.values():
            update = True
            if s.rate_hz is not None:
                a, b = _ratio(s.rate_hz, c.clock_hz)
                acc = self.acc[s.name] + a
                update = acc >= b
                self.acc[s.name] = acc - b if update else acc
            env[f"upd:{s.name}"] = int(update)
            for f, ft in _fields_typed(s):
                if update:
                    self.latch[f] = wrap(int(inputs.get(f, 0)), ft)
                env[f] = self.latch[f]
        # 2. everything else, in schedule order
        # a packet: (present, value, winner: the names of the modules it comes from)
        out_vals: dict[ir.Output, tuple[bool, int, tuple[str, ...]]] = {}
        node_vals: dict[str, tuple[bool, int, tuple[str, ...]]] = {}
        for key in c.schedule:
            ent = c.entity(key)
            if isinstance(ent, ir.Monostable):
                count = self.mono[ent.name][0]
                env[key] = count if ent.kind == "peak" else int(count > 0)
            elif isinstance(ent, ir.Signal):
                env[key] = wrap(self.ev(ent.expr, env), ent.type)
            elif isinstance(ent, ir.Module):
                self._module(ent, env, out_vals)
            elif isinstance(ent, ir.Node):
                node_vals[ent.id] = self._node(ent, out_vals, node_vals)
                present, value, _ = self._tapped(ent, node_vals)
                env[key] = value if present else 0  # what a node tap reads (rotate@flip)
            elif isinstance(ent, ir.Actuator):
                env[key], winner = self._actuator(ent, out_vals, node_vals)
                env[f"winner:{ent.name}"] = self.winner_labels[ent.name].index(join(winner))
        # 3. commit registers
        while self.deferred:  # prev(x): x may be a wire computed after the reader (its own command)
            state, arg = self.deferred.pop(0)
            pending[state] = self.ev(arg, env)
        for m in c.monostables.values():
            self._commit_mono(m, env)
        self.regs.update(pending)
        self.t = (self.t + 1) & 0xFFFFFFFFFFFFFFFF  # the tick counter is 64 bits in every backend
        self.values = self._wires(env, out_vals, node_vals)
        return {a.name: env[a.key] for a in c.actuators.values()}

    def _module(self, m: ir.Module, env, out_vals) -> None:
        app = 1 if m.applicability is None else self.ev(m.applicability, env)
        values = [wrap(self.ev(o.expr, env), o.type) for o in m.outputs]
        enabled = m.name not in self.disabled and (m.level is None or m.level not in self.disabled)
        if m.once:
            fires = bool(app) and not self.prev_app[m.name]
        elif m.every is not None:
            period = self._ticks(m.every)
            phase = self._ticks(m.phase) if m.phase else 0
            fires = bool(app) and (self.t % period) == (phase % period)
        else:
            fires = bool(app)
        self.prev_app[m.name] = app
        fires = bool(fires and enabled)
        for o, v in zip(m.outputs, values):
            out_vals[o] = (fires, v, (m.name,) if fires else ())

    def _tapped(self, n: ir.Node, node_vals) -> tuple[bool, int, tuple[str, ...]]:
        """The packet a node tap of `n` reads: the node's (a board hears it on a cable)."""
        return node_vals[n.id]

    def _source(self, src, out_vals, node_vals) -> tuple[bool, int, tuple[str, ...]]:
        return out_vals[src] if isinstance(src, ir.Output) else node_vals[src.id]

    def _node(self, n: ir.Node, out_vals, node_vals) -> tuple[bool, int, tuple[str, ...]]:
        kind = KINDS[n.kind]
        hold = self._ticks(n.hold)
        views = []
        winners = []  # per port: the winner of its packet this tick, and of what it contributes
        for i, p in enumerate(n.ports):
            present, value, win = self._source(p.source, out_vals, node_vals)
            st = self.ports[(n.id, i)]
            since = 0 if present else min(st[0] + 1, hold)
            last = value if present else st[1]
            valid = valid_only(n.kind, isinstance(n.type, TwoWireT), p.role)
            vpresent = present and value != 0 if valid else present  # §6.4: only a valid command dominates
            last_win = win if vpresent else st[2]
            st[0], st[1], st[2] = since, last, last_win
            timed = p.role in kind.timed
            active = since < hold if timed else present
            if valid:
                active = active and last != 0
            views.append(PortView(vpresent, value, active, last if timed else value))
            winners.append((win, (last_win if timed else win) if active else ()))
        locked = False
        if kind.lockout:
            assert n.lock is not None  # build_arbitration gives every lock node its time
            lock_ticks = self._ticks(n.lock)
            lreg = self.locks[n.id]
            lnow = lock_ticks if (views[0].present and lreg == 0) else lreg
            locked = lnow > 0
            self.locks[n.id] = max(lnow - 1, 0)
        t = n.type
        if kind.graded:  # §6.4: a mixing node (herbertc/graded.py, herbertc/theta.py)
            assert isinstance(t, (GradedT, VectorT, ThetaT))
            present, value = kind.evaluate(views, [p.source.type for p in n.ports], t, n.oversample)
            if not present:
                return False, 0, ()
            if kind.winner == "first":
                return True, value, next(winners[i][0] for i, _ in passing(n) if views[i].present)
            return True, value, tuple(name for _, contributes in winners for name in contributes)
        mask = (1 << t.width) - 1
        bundle = n.bundle
        wmask = bundle.wire_mask(n.wire) if (bundle is not None and n.wire) else 0
        present, value = kind.evaluate(views, mask, wmask, locked)
        if not present:
            return False, 0, ()
        if kind.winner == "first":
            winner = next(winners[i][0] for i, _ in passing(n) if views[i].present)
        else:
            winner = tuple(name for _, contributes in winners for name in contributes)
        return True, wrap(value, t), winner

    def _actuator(self, a: ir.Actuator, out_vals, node_vals) -> tuple[int, tuple[str, ...]]:
        """This tick's command, and the modules whose command it is (none once it expired)."""
        expire = self._ticks(a.expire)
        if a.wire_drivers:
            assert isinstance(a.type, TwoWireT)  # only a two-wire bundle splits into wires
            hi, lo = a.type.wires
            bits = []
            anyp = False
            win: tuple[str, ...] = ()
            for w in (hi, lo):
                p, v, pw = self._source(a.wire_drivers[w], out_vals, node_vals)
                st = self.ports.setdefault((a.name, w), [expire, 0, ()])
                since = 0 if p else min(st[0] + 1, expire)
                st[0] = since
                if p:
                    st[1], st[2] = v, pw
                bits.append(st[1] if since < expire else 0)
                if since < expire:
                    win += st[2]
                anyp = anyp or p
            present, value = anyp, (bits[0] << 1) | bits[1]
        else:
            present, value, win = self._source(a.driver, out_vals, node_vals)
        valid = present and not (isinstance(a.type, TwoWireT) and value == 0)
        cmd = self.act[a.name]
        cmd.since = 0 if valid else min(cmd.since + 1, expire)
        if valid:
            cmd.value, cmd.winner = value, win
        winner = cmd.winner if cmd.since < expire else ()
        if cmd.since < expire or a.idle is None:
            return cmd.value, winner
        return a.idle, winner

    def _commit_mono(self, m: ir.Monostable, env) -> None:
        st = self.mono[m.name]
        count, refr = st
        s = self.ev(m.set_when, env)
        clr = self.ev(m.clear_when, env) if m.clear_when is not None else 0
        dur = self._ticks(m.duration)
        if m.kind == "peak":  # §6.4: follow a rise at once, ramp down from a local maximum
            assert isinstance(m.value_type, GradedT)  # check_types gives every peak memory its type
            st[0] = 0 if clr else max(s, count - max(m.value_type.one // dur, 1), 0)
            return
        if clr:
            c2 = 0
        elif refr > 0:
            c2 = max(count - 1, 0)
        elif m.kind == "retrig":
            c2 = dur if s else max(count - 1, 0)
        else:
            c2 = dur if (count == 0 and s) else max(count - 1, 0)
        if m.refractory is not None:
            refr = self._ticks(m.refractory) if (count > 0 and c2 == 0) else max(refr - 1, 0)
        st[0], st[1] = c2, refr

    # --------------------------------------------------------------- expressions
    def ev(self, e: A.Expr, env) -> int:
        f = e.folded
        if f is not None and not isinstance(e, A.Call):
            return f
        if isinstance(e, A.Index) and isinstance(getattr(e, "ref", None), (ir.Signal, ir.Monostable)):
            return env[e.ref.key]  # an element of an array of signals or monostables
        if isinstance(e, A.NameRef):
            r = e.ref
            if isinstance(r, ir.Sensor):
                return env[r.name]
            if isinstance(r, ir.Param):
                return self.params[r.name]
            if isinstance(r, (ir.Signal, ir.Monostable, ir.Actuator)):  # an actuator: its command (a tap)
                return env[r.key]
            if isinstance(r, ir.Const):
                return r.value
            raise AssertionError(f"unresolved {e.name}")
        if isinstance(e, A.Unary):
            v = self.ev(e.operand, env)
            if e.op == "not":
                return 1 - v
            return wrap(-v if e.op == "-" else ~v, e.ty)
        if isinstance(e, A.Binary):
            a = self.ev(e.left, env)
            b = self.ev(e.right, env)
            if isinstance(e.left.ty, GradedT):  # strengths: saturating, docs/semantics.md "Graded values"
                return int(G.binop(e.op, a, b, e.left.ty.frac))
            r = _binop(e.op, a, b)
            return wrap(r, e.ty) if isinstance(e.ty, (IntT, BitsT)) else r
        if isinstance(e, A.IfExpr):
            cnd = self.ev(e.cond, env)
            a = self.ev(e.then, env)
            b = self.ev(e.else_, env)
            return wrap(a if cnd else b, e.ty) if isinstance(e.ty, IntT) else (a if cnd else b)
        if isinstance(e, A.Index):
            v = self.ev(e.base, env)
            i = self.ev(e.index, env)
            return (v >> i) & 1 if 0 <= i < e.base.ty.width else 0
        if isinstance(e, A.FieldAccess):
            bt = e.base.ty
            if isinstance(bt, RecordT) and isinstance(e.base, A.NameRef):  # a record sensor's field
                return env[f"{e.base.ref.name}.{e.name}"]
            v = self.ev(e.base, env)
            if isinstance(bt, GradedT):
                return G.wire(v, bt, e.name)
            if isinstance(bt, VectorT):
                return TH.unpack(v)[0 if e.name == "mag" else 1]
            return (v >> (1 if e.name == bt.wires[0] else 0)) & 1
        if isinstance(e, A.Call):
            return self._call(e, env)
        if isinstance(e, A.NodeTap):  # this tick's packet leaving the node, 0 when none leaves it
            return env[e.node.key]
        raise AssertionError(type(e))

    def _call(self, e: A.Call, env) -> int:
        f = e.func
        if f == "prev":  # the register; its next value is read at the end of the tick (step 3)
            assert e.state is not None  # check_types names every register
            self.deferred.append((e.state, e.args[0]))
            return self.regs.get(e.state, 0)
        args = [self.ev(a, env) for a in e.args if a.ty is not None]
        t0 = e.ty
        if isinstance(t0, GradedT):
            if f == "frac":
                return G.frac(args[0], args[1], t0.frac)
            if f == "strength":
                return G.strength(args[0], e.args[0].ty)
            if t0.wires and f == t0.name:
                return G.pack(args[0], args[1], t0.frac)
            if t0.wires and f in t0.wires:
                return G.make(t0, f, args[0])
        if isinstance(t0, VectorT) and f == "vec":
            return TH.vec(args[0], args[1], t0.heads)
        if isinstance(t0, ThetaT) and f in ("cosine", "pattern"):
            return TH.cosine(args[0], args[1], t0.heads) if f == "cosine" else TH.pack_cells(args, t0.heads)
        if f in ("argmax", "cell") and isinstance(e.args[0].ty, ThetaT):
            n = e.args[0].ty.heads
            return TH.argmax(args[0], n) if f == "argmax" else TH.cell(args[0], args[1], n)
        if f == "updated":
            return env[f"upd:{e.sensor}"]
        if f in ("held", "rise", "fall"):
            assert e.state is not None  # check_types names every register
            reg = self.regs.get(e.state, 0)
            x = args[0]
            if f == "held":
                n = self._ticks(e.ticks)
                out = int(bool(x) and reg + 1 >= n)
                nxt = min(reg + 1, n) if x else 0
            else:
                out = int(x and not reg) if f == "rise" else int(reg and not x)
                nxt = x
            self.pending[e.state] = nxt
            return out
        t: Type = e.ty
        if f.startswith(("u", "s")) and f[1:].isdigit() or f.startswith("bits"):
            return wrap(args[0], t)
        if f == "min":
            return min(args)
        if f == "max":
            return max(args)
        if f == "abs":  # saturates: abs(-128) on s8 is 127
            assert isinstance(t, IntT)
            return wrap(min(abs(args[0]), t.hi), t)
        w = e.args[0].ty.width
        m = (1 << w) - 1
        v = args[0]
        if f == "count":
            return bin(v).count("1")
        if f == "any":
            return int(v != 0)
        if f == "all":
            return int(v == m)
        if f == "first":
            return (v & -v).bit_length() - 1 if v else w
        if f == "rotl":
            return _rot(v, args[1], w)
        if f == "rotr":
            return _rot(v, -args[1] % w, w)
        if f == "shl":
            n = args[1]
            return (v << n) & m if 0 <= n < w else 0
        if f == "shr":
            n = args[1]
            return v >> n if 0 <= n < w else 0
        if f == "grow":
            return v | _rot(v, 1, w) | _rot(v, w - 1, w)
        if f == "erode":
            return v & _rot(v, 1, w) & _rot(v, w - 1, w)
        raise AssertionError(f)

    # --------------------------------------------------------------- probes
    def _wires(self, env, out_vals, node_vals) -> dict[str, int | None]:
        vals: dict[str, int | None] = {}
        for col in self.columns:
            k = col.key
            if col.group == "sensor":
                vals[col.name] = env[col.name]
            elif col.group in ("signal", "mono", "actuator", "winner"):
                vals[col.name] = env[k]
            elif isinstance(col.entity, ir.Output):  # a module's packet
                p, v, _ = out_vals[col.entity]
                vals[col.name] = v if p else None
            elif isinstance(col.entity, ir.Node):
                p, v, _ = node_vals[col.entity.id]
                vals[col.name] = v if p else None
        return vals

    def row(self) -> list[int | None]:
        return [self.values[c.name] for c in self.columns]


def _fields(s: ir.Sensor) -> list[str]:
    return [f for f, _ in _fields_typed(s)]


def _fields_typed(s: ir.Sensor):
    if isinstance(s.type, RecordT):
        return [(f"{s.name}.{n}", t) for n, t in s.type.fields]
    return [(s.name, s.type)]


def _ratio(rate, clock) -> tuple[int, int]:
    r = rate / clock
    return r.numerator, r.denominator
