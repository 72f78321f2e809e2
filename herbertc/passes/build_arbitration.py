"""Pass 7: arbitration statements -> a tree of nodes per actuator (or actuator wire).

`hand <- deposit > grab > claw` is right-associative, suppress(deposit, suppress(grab,
claw)): the module added last (the dominant) sits nearest the actuator, as in figure
3-6.  A chain link whose dominant drives one wire of the inferior's bundle becomes
partial suppression.  Checks: every actuator has exactly one driver, every module
output is wired exactly once, node inputs have compatible types.
Default hold of a node: the longest packet period among the modules feeding its timed
input(s), so a stream of packets holds the node continuously (§2.3: "slightly longer
than the standard interpacket time").
"""
from __future__ import annotations

from .. import ast as A
from .. import ir
from ..nodes import KINDS
from ..suggest import did_you_mean
from ..source import Span
from ..types import BIT, TwoWireT, Type
from .check_types import ERR
from .durations import to_dur
from .context import PassContext

CALLS = {"suppress", "inhibit", "augment", "andnot"}  # the packet model is suppress(a, b, lock T)


class Builder:
    def __init__(self, ctx: PassContext, stmt: A.Arbitration):
        self.ctx, self.stmt = ctx, stmt
        self.c = ctx.circuit
        self.target = stmt.target.actuator + (f".{stmt.target.wire}" if stmt.target.wire else "")
        self.hold = to_dur(ctx, stmt.hold, f"hold of {self.target}'s nodes", None) if stmt.hold is not None else None
        self.used: list[tuple[ir.Output, str | None, Span]] = []  # (output, wire tapped, where it is named)
        self.ok = True

    def fail(self, code, msg, span, help=None):
        self.ctx.diags.error(code, msg, span, help)
        self.ok = False
        return None

    # a source is (entity, type, [modules under it])
    def build(self, e: A.ArbExpr):
        if isinstance(e, A.ArbRef):
            refs = self.refs(e)
            if refs is None:
                return None
            if len(refs) == 1:
                return refs[0]
            return self.chain(refs, e.span)
        if isinstance(e, A.ArbChain):
            terms = []
            for t in e.terms:
                if isinstance(t, A.ArbRef):
                    r = self.refs(t)
                    if r is None:
                        return None
                    terms.extend(r)
                else:
                    b = self.build(t)
                    if b is None:
                        return None
                    terms.append(b)
            return self.chain(terms, e.span)
        if isinstance(e, A.ArbCall):
            return self.call(e)
        return self.fail("E0404", "invalid arbitration expression", e.span)

    def refs(self, r: A.ArbRef):
        names = [r.name]
        if r.select is not None:
            kind, vals = r.select
            idx = list(range(vals[0], vals[1] + 1)) if kind == "range" else vals
            if kind == "range" and vals[1] < vals[0]:
                idx = list(range(vals[0], vals[1] - 1, -1))
            names = [f"{r.name}[{i}]" for i in idx]
        out = []
        for n in names:
            m = self.c.modules.get(n)
            if m is None:
                if n in self.c.sensors or n in self.c.signals:
                    return self.fail("E0404", f"'{n}' is not a module: only modules' outputs enter arbitration", r.span,
                                     help="wrap it in a module: module m -> ACT { when SIGNAL output ... }")
                return self.fail("E0101", f"unknown module '{n}'", r.span, help=did_you_mean(n, self.c.modules))
            outs = [o for o in m.outputs if o.actuator == self.stmt.target.actuator]
            if not outs:
                return self.fail("E0404", f"module '{n}' does not drive {self.stmt.target.actuator}", r.span,
                                 help=f"it drives: {', '.join(o.target for o in m.outputs) or 'nothing'}")
            o = outs[0]
            if o.type is ERR or o.type is None:
                self.ok = False
                return None
            self.used.append((o, r.wire, r.span))
            src = (o, o.type, [m])
            if r.wire is not None:
                src = self.wire_tap(src, r.wire, r.span)
            out.append(src)
        return out

    def wire_tap(self, src, wire: str, span):
        ent, t, mods = src
        if not isinstance(t, TwoWireT) or wire not in t.wires:
            return self.fail("E0404", f"'{wire}' is not a wire of {t}", span)
        return self.new_node("wire", span, BIT, [ir.Port("input", ent)], mods, wire=wire, bundle=t)

    def chain(self, terms, span):
        if any(t is None for t in terms):
            return None
        acc = terms[-1]
        for dom in reversed(terms[:-1]):
            acc = self.suppress(dom, acc, span, None, None)
            if acc is None:
                return None
        return acc

    def suppress(self, dom, inf, span, hold, lock):
        d_ent, d_t, d_mods = dom
        i_ent, i_t, i_mods = inf
        kind, wire = "suppress", None
        if lock is not None:
            kind = "lock"
        if d_t != i_t:
            if d_t == BIT and isinstance(i_t, TwoWireT) and isinstance(d_ent, ir.Output) and d_ent.wire in i_t.wires:
                kind, wire = "partial", d_ent.wire
                if lock is not None:
                    return self.fail("E0404", "a lock (packet-model) node cannot act on one wire", span)
            else:
                return self.fail("E0201", f"cannot arbitrate {_name(dom)} ({d_t}) against {_name(inf)} ({i_t})", span,
                                 help="both sides of a suppressor carry the same command type; a one-wire module "
                                      "(-> ACT.WIRE) partially suppresses a two-wire bundle")
        return self.new_node(kind, span, i_t, [ir.Port("dominant", d_ent), ir.Port("inferior", i_ent)],
                             d_mods + i_mods, hold=hold, lock=lock, wire=wire, bundle=i_t, timed_mods=d_mods)

    def call(self, e: A.ArbCall):
        if e.func not in CALLS:
            return self.fail("E0404", f"unknown arbitration node '{e.func}'", e.span,
                             help=did_you_mean(e.func, sorted(CALLS)) or f"nodes are: {', '.join(sorted(CALLS))}")
        args = []
        for a in e.args:
            if isinstance(a, A.ArbRef):
                r = self.refs(a)
                if r is None:
                    return None
                args.extend(r)
            else:
                b = self.build(a)
                if b is None:
                    return None
                args.append(b)
        hold = to_dur(self.ctx, e.hold, f"hold of {e.func}()", None) if e.hold is not None else None
        lock = to_dur(self.ctx, e.lock, f"lock of {e.func}()", None) if e.lock is not None else None
        if e.lock is not None and e.func != "suppress":
            return self.fail("E0404", "only suppress() takes a lock (the packet model)", e.span)
        if e.func in ("suppress", "inhibit", "andnot") and len(args) != 2:
            return self.fail("E0404", f"{e.func}() takes two inputs, {'dominant then inferior' if e.func != 'andnot' else 'the input then its blocker'}; got {len(args)}", e.span)
        if e.func == "augment" and len(args) < 2:
            return self.fail("E0404", "augment() takes two or more inputs", e.span)
        if e.func == "suppress":
            return self.suppress(args[0], args[1], e.span, hold, lock)
        types = {a[1] for a in args}
        if len(types) != 1:
            return self.fail("E0201", f"{e.func}() inputs must share one type, not {', '.join(sorted(map(str, types)))}", e.span)
        t = args[0][1]
        mods = [m for a in args for m in a[2]]
        if e.func == "inhibit":
            return self.new_node("inhibit", e.span, t, [ir.Port("dominant", args[0][0]), ir.Port("inferior", args[1][0])],
                                 mods, hold=hold, timed_mods=args[0][2])
        if e.func == "andnot":
            return self.new_node("andnot", e.span, t, [ir.Port("input", args[0][0]), ir.Port("blocker", args[1][0])],
                                 mods, hold=hold, timed_mods=args[1][2])
        return self.new_node("augment", e.span, t, [ir.Port("input", a[0]) for a in args], mods, hold=hold, timed_mods=mods)

    def new_node(self, kind, span, t, ports, mods, hold=None, lock=None, wire=None, bundle=None, timed_mods=None):
        k = KINDS[kind]
        first = timed_mods[0].name if timed_mods else mods[0].name
        base = f"{self.target}.{k.symbol}_{first}" + (f".{wire}" if kind == "wire" else "")
        nid, n = base, 2
        while nid in self.c.nodes:
            nid, n = f"{base}#{n}", n + 1
        if hold is None:
            hold = self.hold
        explicit = hold is not None
        if hold is None:
            period = max((m.period for m in (timed_mods or mods)), default=1)
            hold = ir.Dur(period, None, "")
        node = ir.Node(nid, span, kind, self.target, t, ports, hold, lock, wire)
        node.hold_explicit = explicit
        node.bundle = bundle
        self.c.nodes[nid] = node
        self.c.graph.add_node(node.key, entity=node)
        for p in ports:
            src = p.source
            self.c.graph.add_edge(src.module.key if isinstance(src, ir.Output) else src.key, node.key, register=False)
        return (node, t, mods)


def _name(src) -> str:
    ent = src[0]
    return ent.module.name if isinstance(ent, ir.Output) else ent.id


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    seen: dict[str, A.Arbitration] = {}
    wired: dict[ir.Output, A.Arbitration] = {}
    named: dict[tuple[ir.Output, str | None], Span] = {}  # where each output (or wire tap) is first named
    for stmt in ctx.arbitrations:
        tgt = stmt.target
        a = c.actuators.get(tgt.actuator)
        if a is None:
            if tgt.actuator in c.modules or tgt.actuator in c.sensors or tgt.actuator in c.signals:
                ctx.diags.error("E0406", f"'{tgt.actuator}' is not an actuator; arbitration drives actuator resources",
                                tgt.span, help="write ACTUATOR <- dominant > inferior")
            else:
                ctx.diags.error("E0101", f"unknown actuator '{tgt.actuator}'", tgt.span)
            continue
        if tgt.wire is not None and (not isinstance(a.type, TwoWireT) or tgt.wire not in a.type.wires):
            ctx.diags.error("E0406", f"'{tgt.actuator}.{tgt.wire}' is not a wire of {a.type}", tgt.span)
            continue
        key = tgt.actuator + (f".{tgt.wire}" if tgt.wire else "")
        clash = seen.get(key) or (seen.get(tgt.actuator) if tgt.wire else next(
            (s for k, s in seen.items() if k.startswith(tgt.actuator + ".")), None))
        if clash is not None:
            d = ctx.diags.error("E0402", f"{key} has two drivers", stmt.span,
                                help="merge them into one arbitration statement that orders all the modules")
            d.notes.append(("the other driver is here", clash.span))
            continue
        seen[key] = stmt
        b = Builder(ctx, stmt)
        root = b.build(stmt.arb)
        for o, wire, where in b.used:
            if wire is None and (o, None) in named:  # wire taps may fan out (figure 6-2)
                d = ctx.diags.error("E0405", f"module '{o.module.name}' is wired into {o.actuator}'s arbitration twice",
                                    where, help="a module's output enters one place in the network")
                d.notes.append(("first wired here", named[(o, None)]))
            named.setdefault((o, wire), where)
            wired[o] = stmt
        if root is None:
            continue
        ent, t, mods = root
        want = BIT if tgt.wire else a.type
        if t != want:
            ctx.diags.error("E0201", f"{key} takes {want} but its arbitration produces {t}", stmt.arb.span,
                            help="a one-wire module must be combined with the bundle it modifies")
            continue
        if tgt.wire:
            a.wire_drivers[tgt.wire] = ent
        else:
            a.driver = ent
        _edge(c, ent, a)
    # implicit wiring and driver checks
    for a in c.actuators.values():
        outs = [o for o in c.outputs() if o.actuator == a.name and o.type not in (ERR, None)]
        unwired = [o for o in outs if o not in wired]
        if a.driver is None and not a.wire_drivers:
            if any(k == a.name or k.startswith(a.name + ".") for k in seen):
                continue  # its statement failed; already reported
            if not outs:
                if not any(o.actuator == a.name for o in c.outputs()):
                    ctx.diags.error("E0401", f"actuator '{a.name}' is driven by no module", a.decl.name_span,
                                    help=f"add a module with `-> {a.name}`, or remove the actuator")
                continue
            whole = [o for o in outs if o.wire is None]
            if len(outs) == 1 and whole:
                a.driver = outs[0]
                wired[outs[0]] = None  # type: ignore[assignment]
                _edge(c, outs[0], a)
                continue
            names = ", ".join(o.module.name for o in outs)
            ctx.diags.error("E0402", f"actuator '{a.name}' has {len(outs)} drivers ({names}) and no arbitration", a.decl.name_span,
                            help=f"order them: {a.name} <- {' > '.join(o.module.name for o in reversed(outs))}")
            continue
        if a.wire_drivers and isinstance(a.type, TwoWireT):
            for w in a.type.wires:
                if w not in a.wire_drivers:
                    ctx.diags.error("E0401", f"wire '{a.name}.{w}' is driven by nothing", a.decl.name_span,
                                    help=f"a split bundle needs both wires: add `{a.name}.{w} <- ...`")
        for o in unwired:
            ctx.diags.error("E0403", f"module '{o.module.name}' drives {o.target} but is not in {a.name}'s arbitration",
                            (o.target_span or o.span),
                            help=f"add it to the `{a.name} <- ...` statement at the priority it should have")
        if not a.expire_explicit:
            mods = [o.module for o in outs]
            a.expire = ir.Dur(max((m.period for m in mods), default=1), None, "")


def _edge(c: ir.Circuit, ent, a: ir.Actuator) -> None:
    c.graph.add_edge(ent.module.key if isinstance(ent, ir.Output) else ent.key, a.key, register=False)
