"""Lowering: IR -> a straight-line program over integers (the LIR, lir.py) that every backend prints.

The LIR is deliberately tiny so that printing it in Python and in C cannot disagree: its
expressions are the records of lir.py (Const, Var, Wrap, Bin, Un, Sel, Call), its
statements Let and Comment.  A `Var` says where a variable lives (a local of the step
function, or a member of the state, the params or the inputs), so no backend parses it
out of a name.  `Bin` ops + - * & | ^ and `shl` only ever appear directly under `Wrap`
(modular arithmetic, then reduction to the declared width: the single definition of
overflow); comparisons, and/or, `div`/`mod` helpers, `sar` and `Sel` are exact on
in-range values.
A tick is: latch sensors, compute every wire in schedule order, compute every
register's next value, then commit all registers at once (two-phase, so register
chains update correctly).
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

from . import ast as A
from . import ir
from . import lower_graded as LG
from . import lower_theta as LT
from .lir import C0, C1, Bin, Call, Comment, Const, Expr, Let, Sel, Un, Var, Wrap
from .nodes import KINDS, valid_only
from .types import GradedT, IntT, RecordT, ThetaT, TwoWireT, Type, VectorT, wrap
from .winners import Labels, Tables, canonical, passing
from .wires import Column, trace_columns

__all__ = ["Comment", "Let", "Program", "StateVar", "Var", "lower", "mangle"]

MAX_IDENT = 60
NEVER = 1 << 30  # reset value of "ticks since the last packet": longer than any hold


def mangle(prefix: str, name: str) -> str:
    """A collision-free identifier for an .hb name: `.` and `[` become `__`, `]` vanishes,
    the namespace separator `::` becomes `__9` (after `__` an index is all digits and a
    name never starts with one).  .hb names cannot contain `__` or end in `_` (E0110), so
    the mapping is injective; the prefix keeps every identifier clear of C and Python keywords."""
    body = name.replace("::", "__9").replace(".", "__").replace("[", "__").replace("]", "")
    ident = f"{prefix}_{body}"
    if len(ident) > MAX_IDENT:
        digest = hashlib.sha1(name.encode()).hexdigest()[:10]
        ident = f"{ident[:MAX_IDENT - 12]}_{digest}"
    return ident


@dataclass
class StateVar:
    name: str
    reset: int
    comment: str
    wide: bool = False  # needs 64 bits (tick counter)


@dataclass
class Program:
    name: str
    clock_hz: float
    inputs: list[tuple[str, str, Type]] = field(default_factory=list)  # (field, var, type)
    state: list[StateVar] = field(default_factory=list)
    params: list[tuple[str, str, int, str]] = field(default_factory=list)  # (hb name, var, default, comment)
    enables: list[tuple[str, str, str | None]] = field(default_factory=list)  # (module, var, level)
    body: list[Let | Comment] = field(default_factory=list)
    commit: list[tuple[str, str]] = field(default_factory=list)  # state var <- local
    outputs: list[tuple[str, str, Type]] = field(default_factory=list)  # (actuator, local, type)
    winners: list[tuple[str, str, Labels]] = field(default_factory=list)  # (actuator, local, label table)
    columns: list[Column] = field(default_factory=list)
    probes: list[tuple[str | None, str]] = field(default_factory=list)  # (present local or None, value local)


def W(t: Type, e: Expr) -> Expr:
    if isinstance(e, Const):  # fold: constants are already known to fit, but reduce anyway
        return Const(wrap(e.value, t))
    return Wrap(isinstance(t, IntT) and t.signed, t.width, e)


CODE = IntT(False, 32)  # winner codes (winners.py)


class Lowerer:
    def __init__(self, c: ir.Circuit):
        self.c = c
        self.p = Program(c.name, float(c.clock_hz))
        self.tmp = 0
        self.regs: dict[str, str] = {}  # held/rise/fall register state var per Call.state
        self.param_var: dict[str, str] = {}
        self.node_index = {n.id: i for i, n in enumerate(sorted(c.nodes.values(), key=lambda n: n.id))}
        self.pending_regs: dict[str, tuple[Expr, str]] = {}  # held/rise/fall: state -> next value
        self.deferred_prev: list[tuple[str, A.Expr]] = []  # prev(x): x is read after everything else
        self.tables = Tables(c)

    # helpers -----------------------------------------------------------------
    def let(self, name: str, e: Expr, comment: str = "") -> Var:
        self.p.body.append(Let(name, e, comment))
        return Var(name)

    @staticmethod
    def local(x: Expr) -> str:
        """The name of a local every traced wire is bound to."""
        assert isinstance(x, Var) and x.space == "local", x
        return x.name

    def fresh(self, base: str) -> str:
        self.tmp += 1
        return f"t{self.tmp}_{base}"

    def state(self, name: str, reset: int, comment: str, wide: bool = False) -> Var:
        self.p.state.append(StateVar(name, reset, comment, wide))
        return Var(name, "state")

    def nxt(self, state: str, e, comment: str = "") -> None:
        local = self.let(f"nx_{state}", e, comment).name
        self.p.commit.append((state, local))

    def since(self, state: str, pres: Expr, limit: Expr, comment: str) -> Var:
        """A hold timer: 0 on a tick with `pres`, else one more (saturating at `limit`); reset: never."""
        reg = self.state(state, NEVER, comment)
        v = self.let(self.fresh("since"), Sel(pres, C0, Call("min", (Bin("+", reg, C1), limit))))
        self.nxt(state, v)
        return v

    def keep_last(self, state: str, pres: Expr, val: Expr, comment: str) -> Var:
        """`val` on a tick with `pres`, else what it was on the last such tick (0 at reset)."""
        reg = self.state(state, 0, comment)
        v = self.let(self.fresh("last"), Sel(pres, val, reg))
        self.nxt(state, v)
        return v

    @staticmethod
    def one_tick(limit: Expr) -> bool:
        """A hold (or expiry) of exactly one tick: "active" is then "present this tick" and the
        last value is this tick's, so the since/last registers are dead and not made
        (since < 1 holds only on a tick with a packet: the timer restarts at 0 and is
        otherwise >= 1).  Only for a constant: a parameter may change at run time."""
        return isinstance(limit, Const) and limit.value == 1

    def ticks(self, d: ir.Dur) -> Expr:
        if d.param is not None:
            return Var(self.param_var[d.param.name], "param")
        return Const(d.ticks)

    # program -----------------------------------------------------------------
    def run(self) -> Program:
        c = self.c
        for name, prm in sorted(c.params.items()):
            var = mangle("p", name)
            self.param_var[name] = var
            default = c.param_values.get(name, prm.default)
            unit = " ticks" if prm.kind == "duration" else ""
            self.p.params.append((name, var, default, f"{name} = {prm.source_text}{'' if not unit else f' ({default}{unit})'}"))
        for m in sorted(c.modules.values(), key=lambda m: m.name):
            self.p.enables.append((m.name, mangle("en", m.name), m.level))
        self.tick = self.state("tick", 0, "ticks since reset", wide=True)
        self.p.body.append(Comment("1. sensors (sampled at their declared rates; sample-and-hold between updates)"))
        self.env: dict[str, Expr] = {}
        for s in sorted(c.sensors.values(), key=lambda s: s.name):
            self.sensor(s)
        # a packet source: (present, value, winner code) LIR expressions
        self.out_vals: dict[ir.Output, tuple[Var, Var, Var]] = {}
        self.node_vals: dict[str, tuple[Var, Var, Var]] = {}
        self.p.body.append(Comment("2. wires, in dependency order"))
        for key in c.schedule:
            ent = c.entity(key)
            if isinstance(ent, ir.Monostable):
                cnt: Expr = Var(mangle("cnt", ent.name), "state")
                self.env[key] = self.let(mangle("mono", ent.name), cnt if ent.kind == "peak" else Bin(">", cnt, C0),
                                         f"monostable {ent.name}")
            elif isinstance(ent, ir.Signal):
                self.env[key] = self.let(mangle("sig", ent.name), W(ent.type, self.expr(ent.expr)), f"signal {ent.name}")
            elif isinstance(ent, ir.Module):
                self.module(ent)
            elif isinstance(ent, ir.Node):
                self.node(ent)
            elif isinstance(ent, ir.Actuator):
                self.actuator(ent)
        self.p.body.append(Comment("3. registers' next values (committed together at the end of the tick)"))
        while self.deferred_prev:  # prev(x): x may be a wire computed after the reader (its own command)
            state, arg = self.deferred_prev.pop(0)
            self.pending_regs[state] = (self.let(self.fresh("prev"), self.expr(arg)), state)
        for mono in sorted(c.monostables.values(), key=lambda m: m.name):
            self.monostable(mono)
        for reg, (local_expr, state) in sorted(self.pending_regs.items()):
            self.nxt(state, local_expr)
        self.nxt("tick", Wrap(False, 64, Bin("+", self.tick, C1)))
        # probes
        self.p.columns = trace_columns(c)
        for col in self.p.columns:
            if col.group == "sensor":
                self.p.probes.append((None, self.local(self.env[f"field:{col.name}"])))
            elif col.group in ("signal", "mono", "actuator", "winner"):
                self.p.probes.append((None, self.local(self.env[col.key])))
            elif isinstance(col.entity, ir.Output):  # a module's packet
                pr, v, _ = self.out_vals[col.entity]
                self.p.probes.append((pr.name, v.name))
            elif isinstance(col.entity, ir.Node):
                pr, v, _ = self.node_vals[col.entity.id]
                self.p.probes.append((pr.name, v.name))
        return self.p

    def sensor(self, s: ir.Sensor) -> None:
        fields = [(f"{s.name}.{n}", t) for n, t in s.type.fields] if isinstance(s.type, RecordT) else [(s.name, s.type)]
        update = None
        if s.rate_hz is not None:
            r = s.rate_hz / self.c.clock_hz
            a, b = r.numerator, r.denominator
            acc = self.state(mangle("acc", s.name), b - a, f"rate accumulator of {s.name} ({s.rate_text}: {a} updates per {b} ticks)")
            total = self.let(self.fresh("acc"), Bin("+", acc, Const(a)))
            update = self.let(mangle("upd", s.name), Bin(">=", total, Const(b)), f"{s.name} updates this tick")
            self.nxt(mangle("acc", s.name), Sel(update, Bin("-", total, Const(b)), total))
        self.env[f"upd:{s.name}"] = update if update is not None else C1
        for f, t in fields:
            var = mangle("in", f)
            self.p.inputs.append((f, var, t))
            raw = W(t, Var(var, "input"))
            if update is None:
                self.env[f"field:{f}"] = self.let(mangle("sen", f), raw, f"sensor {f}")
            else:
                latch = self.state(mangle("latch", f), 0, f"last sample of {f}")
                v = self.let(mangle("sen", f), Sel(update, raw, latch), f"sensor {f}")
                self.nxt(mangle("latch", f), v)
                self.env[f"field:{f}"] = v

    # expressions -------------------------------------------------------------
    def expr(self, e: A.Expr) -> Expr:
        f = e.folded
        if f is not None and not isinstance(e, A.Call):
            return Const(f)
        if isinstance(e, A.Index) and isinstance(getattr(e, "ref", None), (ir.Signal, ir.Monostable)):
            return self.env[e.ref.key]  # an element of an array of signals or monostables
        if isinstance(e, A.NameRef):
            r = e.ref
            if isinstance(r, ir.Sensor):
                return self.env[f"field:{r.name}"]
            if isinstance(r, ir.Param):
                return Var(self.param_var[r.name], "param")
            if isinstance(r, (ir.Signal, ir.Monostable, ir.Actuator)):  # an actuator: its command (a tap)
                return self.env[r.key]
            if isinstance(r, ir.Const):
                return Const(r.value)
            raise AssertionError(e.name)
        if isinstance(e, A.Unary):
            v = self.expr(e.operand)
            if e.op == "not":
                return Un("not", v)
            return W(e.ty, Un(e.op, v))
        if isinstance(e, A.Binary):
            a, b = self.expr(e.left), self.expr(e.right)
            op = e.op
            if isinstance(e.left.ty, GradedT):  # strengths saturate (docs/semantics.md, "Graded values")
                return LG.expr_binop(e, a, b)
            if op in ("+", "-", "*", "&", "|", "^", "<<"):
                if op == "<<":
                    return W(e.ty, Call("shl", (a, b)))
                return W(e.ty, Bin(op, a, b))
            if op in ("/", "%"):
                return W(e.ty, Call("div" if op == "/" else "mod", (a, b)))
            if op == ">>":
                return Call("sar", (a, b))
            return Bin(op, a, b)  # comparisons, and, or: exact, 0/1
        if isinstance(e, A.IfExpr):
            c, a, b = self.expr(e.cond), self.expr(e.then), self.expr(e.else_)
            sel = Sel(c, a, b)
            return W(e.ty, sel) if isinstance(e.ty, IntT) else sel
        if isinstance(e, A.Index):
            return Call("bit", (self.expr(e.base), self.expr(e.index), Const(e.base.ty.width)))
        if isinstance(e, A.FieldAccess):
            bt = e.base.ty
            if isinstance(bt, RecordT) and isinstance(e.base, A.NameRef):  # a record sensor's field
                return self.env[f"field:{e.base.ref.name}.{e.name}"]
            v = self.expr(e.base)
            if isinstance(bt, GradedT):
                return LG.wire(v, bt, e.name)
            if isinstance(bt, VectorT):
                return LT.mag(v) if e.name == "mag" else LT.heading(v)
            return Call("bit", (v, Const(1 if e.name == bt.wires[0] else 0), Const(2)))
        if isinstance(e, A.Call):
            return self.call(e)
        if isinstance(e, A.NodeTap):  # this tick's packet leaving the node (its value local is 0 when none)
            return self.node_vals[e.node.id][1]
        raise AssertionError(type(e))

    def register(self, e: A.Call) -> tuple[str, Var]:
        """The state variable of held/rise/fall/prev, and its read."""
        assert e.state is not None  # check_types names every register
        state = mangle("reg", e.state.replace("$", "."))
        return state, self.state(state, 0, f"{e.func}() register in {e.state.split('$')[0]}")

    def call(self, e: A.Call) -> Expr:
        f = e.func
        if f == "prev":  # the register; its next value is read at the end of the tick (step 3)
            state, reg = self.register(e)
            self.deferred_prev.append((state, e.args[0]))
            return reg
        args = [self.expr(a) for a in e.args if a.ty is not None]
        if isinstance(e.ty, VectorT) and f == "vec":
            return LT.vec(args[0], args[1], e.ty)
        if isinstance(e.ty, ThetaT) and f in ("cosine", "pattern"):
            return LT.cosine(args[0], args[1], e.ty) if f == "cosine" else LT.pattern(args, e.ty)
        if f in ("argmax", "cell") and isinstance(e.args[0].ty, ThetaT):
            t = e.args[0].ty
            return LT.argmax(args[0], t, lambda base, x: self.let(self.fresh(base), x)) if f == "argmax" else LT.cell(args[0], args[1], t)
        if f == "updated":
            return self.env[f"upd:{e.sensor}"]
        if isinstance(e.ty, GradedT) and (f in ("frac", "strength") or e.ty.wires and f in (*e.ty.wires, e.ty.name)):
            if f == "frac":
                return LG.frac(args[0], args[1], e.ty.frac)
            if f == "strength":
                return LG.strength(args[0], e.args[0].ty)
            return LG.make(e.ty, f, args)
        if f in ("held", "rise", "fall"):
            state, reg = self.register(e)
            x = self.let(self.fresh(f), args[0])
            if f == "held":
                n = self.ticks(e.ticks)
                inc = Call("min", (Bin("+", reg, C1), n))
                out = self.let(self.fresh("held"), Bin("and", x, Bin(">=", Bin("+", reg, C1), n)))
                self.pending_regs[state] = (Sel(x, inc, C0), state)
            else:
                cond = Bin("and", x, Un("not", reg)) if f == "rise" else Bin("and", reg, Un("not", x))
                out = self.let(self.fresh(f), cond)
                self.pending_regs[state] = (x, state)
            return out
        t = e.ty
        if f.startswith(("u", "s")) and f[1:].isdigit() or f.startswith("bits"):
            return W(t, args[0])
        if f in ("min", "max"):
            return Call(f, (args[0], args[1]))
        if f == "abs":  # saturates: abs(-128) on s8 is 127 (semantics.md, "Arithmetic")
            return W(t, Call("min", (Call("abs", (args[0],)), Const(t.hi))))
        w = Const(e.args[0].ty.width)
        if f == "count":
            return Call("popcount", (args[0],))
        if f == "any":
            return Bin("!=", args[0], C0)
        if f == "all":
            return Bin("==", args[0], Const((1 << e.args[0].ty.width) - 1))
        if f in ("first", "grow", "erode"):  # printed with their argument 3 times: name it once
            arg = args[0] if isinstance(args[0], (Var, Const)) else self.let(self.fresh(f), args[0])
            return Call(f, (arg, w))
        if f in ("rotl", "rotr", "shl", "shr"):
            return Call(f"v{f}", (args[0], args[1], w))
        raise AssertionError(f)

    # modules, nodes, actuators ------------------------------------------------
    def module(self, m: ir.Module) -> None:
        base = m.name
        app = self.let(mangle("app", base), self.expr(m.applicability) if m.applicability is not None else C1,
                       f"applicability of {m.name}")
        en = Var(mangle("en", m.name), "param")
        if m.once:
            prev = self.state(mangle("prev", base), 0, f"{m.name}'s applicability last tick (packets once)")
            slot: Expr = Un("not", prev)
            self.nxt(mangle("prev", base), app)
        elif m.every is not None:
            period = self.ticks(m.every)
            phase = self.ticks(m.phase) if m.phase else C0
            slot = Bin("==", Call("umod", (self.tick, period)), Call("umod", (phase, period)))
        else:
            slot = C1
        when = app if slot == C1 else Bin("and", app, slot)
        fires = self.let(mangle("fire", base), Bin("and", when, en), f"{m.name} sends a packet")
        for o in m.outputs:
            v = self.let(mangle("out", base + (f".{o.actuator}" if len(m.outputs) > 1 else "")),
                         W(o.type, self.expr(o.expr)), f"transfer function of {m.name} -> {o.target}")
            self.out_vals[o] = (fires, v, fires)  # winner code 1 (this module) when it fires

    def source(self, src: ir.Output | ir.Node) -> tuple[Var, Var, Var]:
        return self.out_vals[src] if isinstance(src, ir.Output) else self.node_vals[src.id]

    def canonical(self, code: Var, labels: Labels) -> Var:
        """A label reached at several codes is always given its first (winners.canonical)."""
        for dup, first in canonical(labels).items():
            code = self.let(self.fresh("win"), Sel(Bin("==", code, Const(dup)), Const(first), code))
        return code

    def combine(self, codes: list[Expr], tables: list[Labels]) -> Expr:
        """Codes of several sources -> the code of their row-major product table (winners.all_of)."""
        acc = codes[0]
        for code, t in zip(codes[1:], tables[1:]):
            acc = W(CODE, Bin("+", Bin("*", acc, Const(len(t))), code))
        return acc

    def node(self, n: ir.Node) -> None:
        kind = KINDS[n.kind]
        idx = self.node_index[n.id]
        tag = f"n{idx}"
        hold = self.ticks(n.hold)
        views = []
        contributed: list[Expr] = []  # winner code each port contributes (kind.winner "all")
        self.p.body.append(Comment(f"node {n.id}: {kind.name} ({kind.doc})"))
        for i, port in enumerate(n.ports):
            pres, val, code = self.source(port.source)
            contributed.append(Sel(pres, code, C0))
            if port.role in kind.timed:
                since = self.since(f"{tag}_since{i}", pres, hold, f"{n.id} {port.role}: ticks since its last packet")
                last = self.keep_last(f"{tag}_last{i}", pres, val, f"{n.id} {port.role}: its last packet")
                active = self.let(self.fresh("active"), Bin("<", since, hold))
                if valid_only(n.kind, isinstance(n.type, TwoWireT), port.role):  # §6.4: only a valid command dominates
                    pres = self.let(self.fresh("valid"), Bin("and", pres, Bin("!=", val, C0)))
                    active = self.let(self.fresh("active"), Bin("and", active, Bin("!=", last, C0)))
                views.append((pres, val, active, last))
                if kind.winner == "all":
                    lastw = self.keep_last(f"{tag}_lastw{i}", pres, code,
                                           f"{n.id} {port.role}: the winner code of its last packet")
                    contributed[i] = Sel(active, lastw, C0)
            else:
                views.append((pres, val, pres, val))
        mask = Const((1 << n.type.width) - 1)
        bundle = n.bundle
        wmask = Const(bundle.wire_mask(n.wire) if bundle is not None and n.wire else 0)
        locked: Expr = C0
        if kind.lockout:
            assert n.lock is not None  # build_arbitration gives every lock node its time
            lreg = self.state(f"{tag}_lock", 0, f"{n.id}: ticks left in the dominant's lock-out")
            lnow = self.let(self.fresh("lock"), Sel(Bin("and", views[0][0], Bin("==", lreg, C0)), self.ticks(n.lock), lreg))
            locked = self.let(self.fresh("locked"), Bin(">", lnow, C0))
            self.nxt(f"{tag}_lock", Call("max", (Bin("-", lnow, C1), C0)))
        if kind.graded:  # §6.4: a mixing node (lower_graded.py, lower_theta.py)
            assert isinstance(n.type, (GradedT, VectorT, ThetaT))
            out_pres, out_val = {**LG.LOWER, **LT.LOWER}[kind.name](views, [port.source.type for port in n.ports], n.type,
                                                    lambda base, e: self.let(self.fresh(base), e), n.oversample)
        else:
            out_pres, out_val = kind.lower(views, mask, wmask, locked)
        p = self.let(f"{tag}_present", out_pres, f"{n.id} sends a packet")
        v = self.let(f"{tag}_value", Sel(p, W(n.type, out_val), C0), f"{n.id}'s packet")
        tables = [self.tables.source(port.source) for port in n.ports]
        if kind.winner == "first":
            ports = passing(n)
            offset = [sum(len(tables[j]) - 1 for j, _ in ports[:k]) for k in range(len(ports))]
            raw: Expr = C0
            for (i, _), off in reversed(list(zip(ports, offset))):
                code = self.source(n.ports[i].source)[2]
                raw = Sel(views[i][0], W(CODE, Bin("+", code, Const(off))) if off else code, raw)
        else:
            raw = self.combine(contributed, tables)
        win = self.let(f"{tag}_winner", Sel(p, raw, C0), f"{n.id}'s winner code")
        self.node_vals[n.id] = (p, v, self.canonical(win, self.tables.source(n)))

    def actuator(self, a: ir.Actuator) -> None:
        base = a.name
        expire = self.ticks(a.expire)
        if a.wire_drivers:
            assert isinstance(a.type, TwoWireT)  # only a two-wire bundle splits into wires
            hi, lo = a.type.wires
            bits: list[Expr] = []
            codes: list[Expr] = []
            anyp: Expr = C0
            for w in (hi, lo):
                pres, val, code = self.source(a.wire_drivers[w])
                wire = f"{base}.{w}"
                anyp = Bin("or", anyp, pres)
                if self.one_tick(expire):
                    bits.append(Sel(pres, val, C0))
                    codes.append(Sel(pres, code, C0))
                    continue
                since = self.since(mangle("wsince", wire), pres, expire, f"{wire}: ticks since its last packet")
                last = self.keep_last(mangle("wlast", wire), pres, val, f"{wire}: last packet")
                lastw = self.keep_last(mangle("wlastw", wire), pres, code, f"{wire}: the winner code of its last packet")
                bits.append(Sel(Bin("<", since, expire), last, C0))
                codes.append(Sel(Bin("<", since, expire), lastw, C0))
            pres = self.let(self.fresh("present"), anyp)
            val = self.let(self.fresh("bundle"), Wrap(False, 2, Bin("|", Call("shl", (bits[0], C1)), bits[1])))
            tables = [self.tables.source(a.wire_drivers[w]) for w in (hi, lo)]
            code = self.canonical(self.let(self.fresh("wires"), self.combine(codes, tables)), self.tables.actuators[base])
        else:
            assert a.driver is not None  # build_arbitration gives every used actuator a driver
            pres, val, code = self.source(a.driver)
        valid = Bin("and", pres, Bin("!=", val, C0)) if isinstance(a.type, TwoWireT) else pres
        valid = self.let(self.fresh("valid"), valid)
        if self.one_tick(expire):  # a command lasts its own tick: no timer, no last winner
            active: Expr = valid
            lastw = code
            # without an idle value the actuator keeps its last command (the register stays)
            last = val if a.idle is not None else \
                self.keep_last(mangle("last", base), valid, val, f"actuator {base}: its last valid command")
        else:
            since = self.since(mangle("since", base), valid, expire, f"actuator {base}: ticks since its last valid packet")
            active = Bin("<", since, expire)
            last = self.keep_last(mangle("last", base), valid, val, f"actuator {base}: its last valid command")
            lastw = self.keep_last(mangle("lastw", base), valid, code,
                                   f"actuator {base}: the winner code of its last valid command")
        win = self.let(mangle("win", base), Sel(active, lastw, C0),
                       f"who commands {base} (a code of WINNERS[{base!r}]; 0 = none)")
        self.env[f"winner:{a.name}"] = win
        self.p.winners.append((a.name, win.name, self.tables.actuators[base]))
        cmd: Expr = last
        if a.idle is not None:
            cmd = Sel(active, last, Const(a.idle))
        v = self.let(mangle("act", base), cmd, f"actuator {base} (idle {a.idle_text})")
        self.env[a.key] = v
        self.p.outputs.append((a.name, v.name, a.type))

    def monostable(self, m: ir.Monostable) -> None:
        cnt_s = mangle("cnt", m.name)
        cnt = self.state(cnt_s, 0, f"{m.name}: ticks left ({m.kind}, {m.duration})")
        s = self.let(self.fresh("set"), self.expr(m.set_when))
        clr = self.let(self.fresh("clear"), self.expr(m.clear_when)) if m.clear_when is not None else C0
        dur = self.ticks(m.duration)
        if m.kind == "peak":  # §6.4: max(set, m - max(ONE / D, 1), 0); cleared: 0
            assert isinstance(m.value_type, GradedT)
            one = Const(m.value_type.one)
            step = Call("max", (Call("div", (one, dur)), C1))
            ramp = Call("max", (Wrap(True, m.value_type.frac + 3, Bin("-", cnt, step)), C0))
            self.nxt(cnt_s, self.let(self.fresh("peak"), Sel(clr, C0, Call("max", (s, ramp)))))
            return
        dec = Call("max", (Bin("-", cnt, C1), C0))
        if m.kind == "retrig":
            armed = Sel(s, dur, dec)
        else:
            armed = Sel(Bin("and", s, Bin("==", cnt, C0)), dur, dec)
        if m.refractory is not None:
            refr_s = mangle("refr", m.name)
            refr = self.state(refr_s, 0, f"{m.name}: refractory ticks left ({m.refractory})")
            armed = Sel(Bin(">", refr, C0), dec, armed)
        c2 = self.let(self.fresh("count"), armed if clr == C0 else Sel(clr, C0, armed))
        self.nxt(cnt_s, c2)
        if m.refractory is not None:
            fell = Bin("and", Bin(">", cnt, C0), Bin("==", c2, C0))
            self.nxt(refr_s, Sel(fell, self.ticks(m.refractory), Call("max", (Bin("-", refr, C1), C0))))


def lower(c: ir.Circuit) -> Program:
    return Lowerer(c).run()
