"""Lowering: IR -> a straight-line program over integers (the LIR) that every backend prints.

The LIR is deliberately tiny so that printing it in Python and in C cannot disagree:
  expressions  ("const", v) ("var", Var) ("wrap", signed, width, e) ("bin", op, a, b)
               ("un", op, a) ("sel", c, a, b) ("call", helper, a, ...)
  statements   Let(name, e, comment) Comment(text)
A `Var` says where a variable lives (a local of the step function, or a member of the
state, the params or the inputs), so no backend parses it out of a name.
`bin` ops + - * & | ^ << ~ only ever appear directly under `wrap` (modular arithmetic,
then reduction to the declared width: the single definition of overflow); comparisons,
and/or, `div`/`mod` helpers, `shr` and `sel` are exact on in-range values.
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
from .nodes import KINDS, valid_only
from .types import GradedT, IntT, RecordT, TwoWireT, Type, wrap
from .winners import Labels, Tables, canonical, passing
from .wires import Column, trace_columns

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


@dataclass(frozen=True)
class Var:
    name: str
    space: str = "local"  # "local" | "state" | "param" | "input"


@dataclass(frozen=True)
class Let:
    name: str  # a local
    expr: tuple
    comment: str = ""


@dataclass(frozen=True)
class Comment:
    text: str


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


def W(t: Type, e) -> tuple:
    if e[0] == "const":  # fold: constants are already known to fit, but reduce anyway
        return ("const", wrap(e[1], t))
    return ("wrap", isinstance(t, IntT) and t.signed, t.width, e)


C0, C1 = ("const", 0), ("const", 1)
CODE = IntT(False, 32)  # winner codes (winners.py)


class Lowerer:
    def __init__(self, c: ir.Circuit):
        self.c = c
        self.p = Program(c.name, float(c.clock_hz))
        self.tmp = 0
        self.regs: dict[str, str] = {}  # held/rise/fall register state var per Call.state
        self.param_var: dict[str, str] = {}
        self.node_index = {n.id: i for i, n in enumerate(sorted(c.nodes.values(), key=lambda n: n.id))}
        self.pending_regs: dict[str, tuple[tuple, str]] = {}  # held/rise/fall: state -> next value
        self.deferred_prev: list[tuple[str, A.Expr]] = []  # prev(x): x is read after everything else
        self.tables = Tables(c)

    # helpers -----------------------------------------------------------------
    def let(self, name: str, e, comment: str = "") -> tuple:
        self.p.body.append(Let(name, e, comment))
        return ("var", Var(name))

    def fresh(self, base: str) -> str:
        self.tmp += 1
        return f"t{self.tmp}_{base}"

    def state(self, name: str, reset: int, comment: str, wide: bool = False) -> tuple:
        self.p.state.append(StateVar(name, reset, comment, wide))
        return ("var", Var(name, "state"))

    def nxt(self, state: str, e, comment: str = "") -> None:
        local = self.let(f"nx_{state}", e, comment)[1].name
        self.p.commit.append((state, local))

    def since(self, state: str, pres, limit, comment: str) -> tuple:
        """A hold timer: 0 on a tick with `pres`, else one more (saturating at `limit`); reset: never."""
        reg = self.state(state, NEVER, comment)
        v = self.let(self.fresh("since"), ("sel", pres, C0, ("call", "min", ("bin", "+", reg, C1), limit)))
        self.nxt(state, v)
        return v

    def keep_last(self, state: str, pres, val, comment: str) -> tuple:
        """`val` on a tick with `pres`, else what it was on the last such tick (0 at reset)."""
        reg = self.state(state, 0, comment)
        v = self.let(self.fresh("last"), ("sel", pres, val, reg))
        self.nxt(state, v)
        return v

    def ticks(self, d: ir.Dur) -> tuple:
        if d.param is not None:
            return ("var", Var(self.param_var[d.param.name], "param"))
        return ("const", d.ticks)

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
        self.env: dict[str, tuple] = {}
        for s in sorted(c.sensors.values(), key=lambda s: s.name):
            self.sensor(s)
        # a packet source: (present, value, winner code) LIR expressions
        self.out_vals: dict[ir.Output, tuple[tuple, tuple, tuple]] = {}
        self.node_vals: dict[str, tuple[tuple, tuple, tuple]] = {}
        self.p.body.append(Comment("2. wires, in dependency order"))
        for key in c.schedule:
            ent = c.entity(key)
            if isinstance(ent, ir.Monostable):
                self.env[key] = self.let(mangle("mono", ent.name), ("bin", ">", ("var", Var(mangle("cnt", ent.name), "state")), C0),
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
        self.nxt("tick", ("wrap", False, 64, ("bin", "+", self.tick, C1)))
        # probes
        self.p.columns = trace_columns(c)
        for col in self.p.columns:
            if col.group == "sensor":
                self.p.probes.append((None, self.env[f"field:{col.name}"][1].name))
            elif col.group in ("signal", "mono", "actuator", "winner"):
                self.p.probes.append((None, self.env[col.key][1].name))
            elif isinstance(col.entity, ir.Output):  # a module's packet
                pr, v, _ = self.out_vals[col.entity]
                self.p.probes.append((pr[1].name, v[1].name))
            elif isinstance(col.entity, ir.Node):
                pr, v, _ = self.node_vals[col.entity.id]
                self.p.probes.append((pr[1].name, v[1].name))
        return self.p

    def sensor(self, s: ir.Sensor) -> None:
        fields = [(f"{s.name}.{n}", t) for n, t in s.type.fields] if isinstance(s.type, RecordT) else [(s.name, s.type)]
        update = None
        if s.rate_hz is not None:
            r = s.rate_hz / self.c.clock_hz
            a, b = r.numerator, r.denominator
            acc = self.state(mangle("acc", s.name), b - a, f"rate accumulator of {s.name} ({s.rate_text}: {a} updates per {b} ticks)")
            total = self.let(self.fresh("acc"), ("bin", "+", acc, ("const", a)))
            update = self.let(mangle("upd", s.name), ("bin", ">=", total, ("const", b)), f"{s.name} updates this tick")
            self.nxt(mangle("acc", s.name), ("sel", update, ("bin", "-", total, ("const", b)), total))
        self.env[f"upd:{s.name}"] = update if update is not None else C1
        for f, t in fields:
            var = mangle("in", f)
            self.p.inputs.append((f, var, t))
            raw = W(t, ("var", Var(var, "input")))
            if update is None:
                self.env[f"field:{f}"] = self.let(mangle("sen", f), raw, f"sensor {f}")
            else:
                latch = self.state(mangle("latch", f), 0, f"last sample of {f}")
                v = self.let(mangle("sen", f), ("sel", update, raw, latch), f"sensor {f}")
                self.nxt(mangle("latch", f), v)
                self.env[f"field:{f}"] = v

    # expressions -------------------------------------------------------------
    def expr(self, e: A.Expr) -> tuple:
        f = e.folded
        if f is not None and not isinstance(e, A.Call):
            return ("const", f)
        if isinstance(e, A.Index) and isinstance(getattr(e, "ref", None), (ir.Signal, ir.Monostable)):
            return self.env[e.ref.key]  # an element of an array of signals or monostables
        if isinstance(e, A.NameRef):
            r = e.ref
            if isinstance(r, ir.Sensor):
                return self.env[f"field:{r.name}"]
            if isinstance(r, ir.Param):
                return ("var", Var(self.param_var[r.name], "param"))
            if isinstance(r, (ir.Signal, ir.Monostable, ir.Actuator)):  # an actuator: its command (a tap)
                return self.env[r.key]
            if isinstance(r, ir.Const):
                return ("const", r.value)
            raise AssertionError(e.name)
        if isinstance(e, A.Unary):
            v = self.expr(e.operand)
            if e.op == "not":
                return ("un", "not", v)
            return W(e.ty, ("un", e.op, v))
        if isinstance(e, A.Binary):
            a, b = self.expr(e.left), self.expr(e.right)
            op = e.op
            if isinstance(e.left.ty, GradedT):  # strengths saturate (docs/semantics.md, "Graded values")
                return LG.expr_binop(e, a, b)
            if op in ("+", "-", "*", "&", "|", "^", "<<"):
                if op == "<<":
                    return W(e.ty, ("call", "shl", a, b))
                return W(e.ty, ("bin", op, a, b))
            if op in ("/", "%"):
                return W(e.ty, ("call", "div" if op == "/" else "mod", a, b))
            if op == ">>":
                return ("call", "sar", a, b)
            return ("bin", op, a, b)  # comparisons, and, or: exact, 0/1
        if isinstance(e, A.IfExpr):
            c, a, b = self.expr(e.cond), self.expr(e.then), self.expr(e.else_)
            sel = ("sel", c, a, b)
            return W(e.ty, sel) if isinstance(e.ty, IntT) else sel
        if isinstance(e, A.Index):
            return ("call", "bit", self.expr(e.base), self.expr(e.index), ("const", e.base.ty.width))
        if isinstance(e, A.FieldAccess):
            bt = e.base.ty
            if isinstance(bt, RecordT) and isinstance(e.base, A.NameRef):  # a record sensor's field
                return self.env[f"field:{e.base.ref.name}.{e.name}"]
            v = self.expr(e.base)
            if isinstance(bt, GradedT):
                return LG.wire(v, bt, e.name)
            return ("call", "bit", v, ("const", 1 if e.name == bt.wires[0] else 0), ("const", 2))
        if isinstance(e, A.Call):
            return self.call(e)
        raise AssertionError(type(e))

    def register(self, e: A.Call) -> tuple[str, tuple]:
        """The state variable of held/rise/fall/prev, and its read."""
        assert e.state is not None  # check_types names every register
        state = mangle("reg", e.state.replace("$", "."))
        return state, self.state(state, 0, f"{e.func}() register in {e.state.split('$')[0]}")

    def call(self, e: A.Call) -> tuple:
        f = e.func
        if f == "prev":  # the register; its next value is read at the end of the tick (step 3)
            state, reg = self.register(e)
            self.deferred_prev.append((state, e.args[0]))
            return reg
        args = [self.expr(a) for a in e.args if a.ty is not None]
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
                inc = ("call", "min", ("bin", "+", reg, C1), n)
                out = self.let(self.fresh("held"), ("bin", "and", x, ("bin", ">=", ("bin", "+", reg, C1), n)))
                self.pending_regs[state] = (("sel", x, inc, C0), state)
            else:
                cond = ("bin", "and", x, ("un", "not", reg)) if f == "rise" else ("bin", "and", reg, ("un", "not", x))
                out = self.let(self.fresh(f), cond)
                self.pending_regs[state] = (x, state)
            return out
        t = e.ty
        if f.startswith(("u", "s")) and f[1:].isdigit() or f.startswith("bits"):
            return W(t, args[0])
        if f in ("min", "max"):
            return ("call", f, args[0], args[1])
        if f == "abs":  # saturates: abs(-128) on s8 is 127 (semantics.md, "Arithmetic")
            return W(t, ("call", "min", ("call", "abs", args[0]), ("const", t.hi)))
        w = ("const", e.args[0].ty.width)
        if f == "count":
            return ("call", "popcount", args[0])
        if f == "any":
            return ("bin", "!=", args[0], C0)
        if f == "all":
            return ("bin", "==", args[0], ("const", (1 << e.args[0].ty.width) - 1))
        if f in ("first", "grow", "erode"):  # printed with their argument 3 times: name it once
            arg = args[0] if args[0][0] in ("var", "const") else self.let(self.fresh(f), args[0])
            return ("call", f, arg, w)
        if f in ("rotl", "rotr", "shl", "shr"):
            return ("call", f"v{f}", args[0], args[1], w)
        raise AssertionError(f)

    # modules, nodes, actuators ------------------------------------------------
    def module(self, m: ir.Module) -> None:
        base = m.name
        app = self.let(mangle("app", base), self.expr(m.applicability) if m.applicability is not None else C1,
                       f"applicability of {m.name}")
        en = ("var", Var(mangle("en", m.name), "param"))
        if m.once:
            prev = self.state(mangle("prev", base), 0, f"{m.name}'s applicability last tick (packets once)")
            slot = ("un", "not", prev)
            self.nxt(mangle("prev", base), app)
        elif m.every is not None:
            period = self.ticks(m.every)
            phase = self.ticks(m.phase) if m.phase else C0
            slot = ("bin", "==", ("call", "umod", self.tick, period), ("call", "umod", phase, period))
        else:
            slot = C1
        fires = self.let(mangle("fire", base), ("bin", "and", ("bin", "and", app, slot), en), f"{m.name} sends a packet")
        for o in m.outputs:
            v = self.let(mangle("out", base + (f".{o.actuator}" if len(m.outputs) > 1 else "")),
                         W(o.type, self.expr(o.expr)), f"transfer function of {m.name} -> {o.target}")
            self.out_vals[o] = (fires, v, fires)  # winner code 1 (this module) when it fires

    def source(self, src) -> tuple[tuple, tuple, tuple]:
        return self.out_vals[src] if isinstance(src, ir.Output) else self.node_vals[src.id]

    def canonical(self, code: tuple, labels: Labels) -> tuple:
        """A label reached at several codes is always given its first (winners.canonical)."""
        for dup, first in canonical(labels).items():
            code = self.let(self.fresh("win"), ("sel", ("bin", "==", code, ("const", dup)), ("const", first), code))
        return code

    def combine(self, codes: list[tuple], tables: list[Labels]) -> tuple:
        """Codes of several sources -> the code of their row-major product table (winners.all_of)."""
        acc = codes[0]
        for code, t in zip(codes[1:], tables[1:]):
            acc = W(CODE, ("bin", "+", ("bin", "*", acc, ("const", len(t))), code))
        return acc

    def node(self, n: ir.Node) -> None:
        kind = KINDS[n.kind]
        idx = self.node_index[n.id]
        tag = f"n{idx}"
        hold = self.ticks(n.hold)
        views = []
        contributed = []  # winner code each port contributes (kind.winner "all")
        self.p.body.append(Comment(f"node {n.id}: {kind.name} ({kind.doc})"))
        for i, port in enumerate(n.ports):
            pres, val, code = self.source(port.source)
            contributed.append(("sel", pres, code, C0))
            if port.role in kind.timed:
                since = self.since(f"{tag}_since{i}", pres, hold, f"{n.id} {port.role}: ticks since its last packet")
                last = self.keep_last(f"{tag}_last{i}", pres, val, f"{n.id} {port.role}: its last packet")
                active = self.let(self.fresh("active"), ("bin", "<", since, hold))
                if valid_only(n.kind, isinstance(n.type, TwoWireT), port.role):  # §6.4: only a valid command dominates
                    pres = self.let(self.fresh("valid"), ("bin", "and", pres, ("bin", "!=", val, C0)))
                    active = self.let(self.fresh("active"), ("bin", "and", active, ("bin", "!=", last, C0)))
                views.append((pres, val, active, last))
                if kind.winner == "all":
                    lastw = self.keep_last(f"{tag}_lastw{i}", pres, code,
                                           f"{n.id} {port.role}: the winner code of its last packet")
                    contributed[i] = ("sel", active, lastw, C0)
            else:
                views.append((pres, val, pres, val))
        mask = ("const", (1 << n.type.width) - 1)
        bundle = n.bundle
        wmask = ("const", bundle.wire_mask(n.wire) if bundle is not None and n.wire else 0)
        locked = C0
        if kind.lockout:
            assert n.lock is not None  # build_arbitration gives every lock node its time
            lreg = self.state(f"{tag}_lock", 0, f"{n.id}: ticks left in the dominant's lock-out")
            lnow = self.let(self.fresh("lock"), ("sel", ("bin", "and", views[0][0], ("bin", "==", lreg, C0)), self.ticks(n.lock), lreg))
            locked = self.let(self.fresh("locked"), ("bin", ">", lnow, C0))
            self.nxt(f"{tag}_lock", ("call", "max", ("bin", "-", lnow, C1), C0))
        if kind.graded:  # §6.4: a mixing node (lower_graded.py)
            assert isinstance(n.type, GradedT)
            pres, val = LG.LOWER[kind.name](views, [port.source.type for port in n.ports], n.type,
                                            lambda base, e: self.let(self.fresh(base), e))
        else:
            pres, val = kind.lower(views, mask, wmask, locked)
        p = self.let(f"{tag}_present", pres, f"{n.id} sends a packet")
        v = self.let(f"{tag}_value", ("sel", p, W(n.type, val), C0), f"{n.id}'s packet")
        tables = [self.tables.source(port.source) for port in n.ports]
        if kind.winner == "first":
            ports = passing(n)
            offset = [sum(len(tables[j]) - 1 for j, _ in ports[:k]) for k in range(len(ports))]
            raw = C0
            for (i, _), off in reversed(list(zip(ports, offset))):
                code = self.source(n.ports[i].source)[2]
                raw = ("sel", views[i][0], W(CODE, ("bin", "+", code, ("const", off))) if off else code, raw)
        else:
            raw = self.combine(contributed, tables)
        win = self.let(f"{tag}_winner", ("sel", p, raw, C0), f"{n.id}'s winner code")
        self.node_vals[n.id] = (p, v, self.canonical(win, self.tables.source(n)))

    def actuator(self, a: ir.Actuator) -> None:
        base = a.name
        expire = self.ticks(a.expire)
        if a.wire_drivers:
            assert isinstance(a.type, TwoWireT)  # only a two-wire bundle splits into wires
            hi, lo = a.type.wires
            bits, anyp, codes = [], C0, []
            for w in (hi, lo):
                pres, val, code = self.source(a.wire_drivers[w])
                wire = f"{base}.{w}"
                since = self.since(mangle("wsince", wire), pres, expire, f"{wire}: ticks since its last packet")
                last = self.keep_last(mangle("wlast", wire), pres, val, f"{wire}: last packet")
                lastw = self.keep_last(mangle("wlastw", wire), pres, code, f"{wire}: the winner code of its last packet")
                bits.append(("sel", ("bin", "<", since, expire), last, C0))
                codes.append(("sel", ("bin", "<", since, expire), lastw, C0))
                anyp = ("bin", "or", anyp, pres)
            pres = self.let(self.fresh("present"), anyp)
            val = self.let(self.fresh("bundle"), ("wrap", False, 2, ("bin", "|", ("call", "shl", bits[0], C1), bits[1])))
            tables = [self.tables.source(a.wire_drivers[w]) for w in (hi, lo)]
            code = self.canonical(self.let(self.fresh("wires"), self.combine(codes, tables)), self.tables.actuators[base])
        else:
            pres, val, code = self.source(a.driver)
        valid = ("bin", "and", pres, ("bin", "!=", val, C0)) if isinstance(a.type, TwoWireT) else pres
        valid = self.let(self.fresh("valid"), valid)
        since = self.since(mangle("since", base), valid, expire, f"actuator {base}: ticks since its last valid packet")
        last = self.keep_last(mangle("last", base), valid, val, f"actuator {base}: its last valid command")
        lastw = self.keep_last(mangle("lastw", base), valid, code,
                               f"actuator {base}: the winner code of its last valid command")
        win = self.let(mangle("win", base), ("sel", ("bin", "<", since, expire), lastw, C0),
                       f"who commands {base} (a code of WINNERS[{base!r}]; 0 = none)")
        self.env[f"winner:{a.name}"] = win
        self.p.winners.append((a.name, win[1].name, self.tables.actuators[base]))
        if a.idle is None:
            cmd = last
        else:
            cmd = ("sel", ("bin", "<", since, expire), last, ("const", a.idle))
        v = self.let(mangle("act", base), cmd, f"actuator {base} (idle {a.idle_text})")
        self.env[a.key] = v
        self.p.outputs.append((a.name, v[1].name, a.type))

    def monostable(self, m: ir.Monostable) -> None:
        cnt_s = mangle("cnt", m.name)
        cnt = self.state(cnt_s, 0, f"{m.name}: ticks left ({m.kind}, {m.duration})")
        s = self.let(self.fresh("set"), self.expr(m.set_when))
        clr = self.let(self.fresh("clear"), self.expr(m.clear_when)) if m.clear_when is not None else C0
        dur = self.ticks(m.duration)
        dec = ("call", "max", ("bin", "-", cnt, C1), C0)
        if m.kind == "retrig":
            armed = ("sel", s, dur, dec)
        else:
            armed = ("sel", ("bin", "and", s, ("bin", "==", cnt, C0)), dur, dec)
        if m.refractory is not None:
            refr_s = mangle("refr", m.name)
            refr = self.state(refr_s, 0, f"{m.name}: refractory ticks left ({m.refractory})")
            armed = ("sel", ("bin", ">", refr, C0), dec, armed)
        c2 = self.let(self.fresh("count"), ("sel", clr, C0, armed))
        self.nxt(cnt_s, c2)
        if m.refractory is not None:
            fell = ("bin", "and", ("bin", ">", cnt, C0), ("bin", "==", c2, C0))
            self.nxt(refr_s, ("sel", fell, self.ticks(m.refractory), ("call", "max", ("bin", "-", refr, C1), C0)))


def lower(c: ir.Circuit) -> Program:
    return Lowerer(c).run()
