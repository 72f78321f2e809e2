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
from ..namespaces import Ambiguous
from ..types import BIT, EnumT, GradedT, IntT, ThetaT, TwoWireT, VectorT
from .check_types import ERR
from .durations import to_dur

MAX_OVERSAMPLE = 64  # an augmentation cluster's k: (1 - a)^k is k products in the generated code
from .context import PassContext
from .lint import _modules_under

CALLS = {"suppress", "inhibit", "augment", "andnot", "valve", "vsum", "theta"}  # the packet model is suppress(a, b, lock T)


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
            found = self.c.names.resolve(n, r.span.file)
            if isinstance(found, Ambiguous):
                return self.fail("E0111", found.message(), r.span, help="write the qualified name of the one you mean")
            n = found or n
            m = self.c.modules.get(n)
            if m is None and r.select is None and any(x.array == n for x in self.c.modules.values()):
                # a whole array (a space table, 1-D or 2-D): its elements in order, the first dominant
                elems = [x for x in self.c.modules.values() if x.array == n]
                sub = [A.ArbRef(r.span, x.name, None, r.wire) for x in elems]
                for s in sub:
                    one = self.refs(s)
                    if one is None:
                        return None
                    out.extend(one)
                continue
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
        if isinstance(d_t, GradedT) or isinstance(i_t, GradedT):
            return self.valve(dom, inf, span, hold, lock)
        if isinstance(d_t, (VectorT, ThetaT)) or isinstance(i_t, (VectorT, ThetaT)):
            return self.fail("E0201", f"vector commands are fused, not suppressed: {_name(dom)} ({d_t}) > "
                             f"{_name(inf)} ({i_t})", span,
                             help="add them with vsum(a, b) (potential fields) or theta(a, b) (theta-space, "
                                  "docs/graded.md)")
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

    def valve(self, dom, inf, span, hold, lock):
        """`a > b` on graded commands: a valve suppressor (figure 6-4), mixing instead of switching."""
        (d_ent, d_t, d_mods), (i_ent, i_t, i_mods) = dom, inf
        if lock is not None:
            return self.fail("E0404", "a valve suppressor mixes graded commands; it has no lock", span)
        if d_t != i_t:
            return self.fail("E0201", f"a valve suppressor mixes two commands of one graded type, not {_name(dom)} "
                             f"({d_t}) and {_name(inf)} ({i_t})", span,
                             help="give both modules the actuator's graded type (docs/graded.md)")
        return self.new_node("valve", span, i_t, [ir.Port("dominant", d_ent), ir.Port("inferior", i_ent)],
                             d_mods + i_mods, hold=hold, timed_mods=d_mods + i_mods)

    def graded_call(self, e: A.ArbCall, args, hold):
        """inhibit() and augment() of graded commands: the valve inhibitor and the augmentation cluster."""
        mods = [m for a in args for m in a[2]]
        t = args[-1][1] if e.func == "inhibit" else args[0][1]
        if e.func == "inhibit":
            (d_ent, d_t, _), (i_ent, i_t, _) = args
            if not isinstance(d_t, GradedT) or not isinstance(i_t, GradedT) or d_t.frac != i_t.frac:
                return self.fail("E0201", f"a valve inhibitor's dominant sets how much {_name(args[1])} ({i_t}) "
                                 f"passes, so it must be a strength of its resolution, not {_name(args[0])} ({d_t})",
                                 e.span, help=f"send {i_t.strength() if isinstance(i_t, GradedT) else 'graded'} from "
                                 f"{_name(args[0])}, or inhibit a switched command with a switched one")
            return self.new_node("vinhibit", e.span, i_t, [ir.Port("dominant", d_ent), ir.Port("inferior", i_ent)],
                                 mods, hold=hold, timed_mods=mods)
        if e.func == "augment":
            if any(a[1] != t for a in args):
                return self.fail("E0201", "an augmentation cluster adds commands of one graded type, not "
                                 + ", ".join(sorted({str(a[1]) for a in args})), e.span)
            node = self.new_node("cluster", e.span, t, [ir.Port("input", a[0]) for a in args], mods, hold=hold,
                                 timed_mods=mods)
            node[0].oversample = e.oversample[0] if e.oversample is not None else 1
            return node
        return self.fail("E0201", f"{e.func}() works on wires, not on the graded {t}", e.span,
                         help="graded commands are mixed by `>` (valve), inhibit() and augment()")

    def vector_call(self, e: A.ArbCall, args, hold):
        """vsum() and theta() of vector commands (§6.4: potential fields, theta-space summation)."""
        if e.func not in ("vsum", "theta"):
            return self.fail("E0201", f"{e.func}() does not take vector commands", e.span,
                             help="vector commands are fused by vsum(a, b) or theta(a, b) (docs/graded.md)")
        want = (VectorT, ThetaT) if e.func == "theta" else VectorT
        bad = next((a for a in args if not isinstance(a[1], want)), None)
        if bad is not None:
            return self.fail("E0201", f"{e.func}() fuses {'vectors or theta-space patterns' if e.func == 'theta' else 'vector commands'}, "
                             f"but {_name(bad)} sends {bad[1]}", e.span,
                             help="give the actuator a vector type (actuator steer : vector[36]) or, for theta(), "
                                  "a pattern type (theta[12])")
        if len({a[1] for a in args}) != 1:
            return self.fail("E0201", f"{e.func}() fuses vectors over one set of headings, not "
                             + ", ".join(sorted({str(a[1]) for a in args})), e.span,
                             help="every input and the actuator share one vector[N]")
        if len(args) < 2:
            return self.fail("E0404", f"{e.func}() takes two or more inputs", e.span)
        mods = [m for a in args for m in a[2]]
        return self.new_node(e.func, e.span, args[0][1], [ir.Port("input", a[0]) for a in args], mods, hold=hold,
                             timed_mods=mods)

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
        if e.oversample is not None and (e.func != "augment" or not all(isinstance(a[1], GradedT) for a in args)):
            return self.fail("E0404", "only augment() of graded commands takes oversample (an augmentation "
                             "cluster's k, TR 1151 §6.4)", e.oversample[1],
                             help="drop `oversample`, or give the actuator a graded type")
        if e.oversample is not None and not 1 <= e.oversample[0] <= MAX_OVERSAMPLE:
            return self.fail("E0203", f"oversample {e.oversample[0]} is out of range (1..{MAX_OVERSAMPLE})",
                             e.oversample[1], help="the seed's example is 10: `augment(a, b, oversample 10)`")
        if e.func in ("suppress", "inhibit", "andnot") and len(args) != 2:
            return self.fail("E0404", f"{e.func}() takes two inputs, {'dominant then inferior' if e.func != 'andnot' else 'the input then its blocker'}; got {len(args)}", e.span)
        if e.func == "augment" and len(args) < 2:
            return self.fail("E0404", "augment() takes two or more inputs", e.span)
        if e.func == "valve" and len(args) != 2:
            return self.fail("E0404", f"valve() takes two inputs, dominant then inferior; got {len(args)}", e.span)
        if e.func == "valve" and not all(isinstance(a[1], GradedT) for a in args):
            bad = next(a for a in args if not isinstance(a[1], GradedT))
            return self.fail("E0201", f"valve() mixes graded commands by their strength, but {_name(bad)} sends "
                             f"{bad[1]}, which has none", e.span,
                             help="give the actuator a graded type (graded, or graded { left, right }) "
                                  "or switch with `>` (suppression)")
        if e.func in ("vsum", "theta") or any(isinstance(a[1], (VectorT, ThetaT)) for a in args):
            return self.vector_call(e, args, hold)
        if e.func in ("suppress", "valve"):
            return self.suppress(args[0], args[1], e.span, hold, lock)
        if any(isinstance(a[1], GradedT) for a in args):
            return self.graded_call(e, args, hold)
        types = {a[1] for a in args}
        if len(types) != 1:
            return self.fail("E0201", f"{e.func}() inputs must share one type, not {', '.join(sorted(map(str, types)))}", e.span)
        t = args[0][1]
        if e.func == "augment" and isinstance(t, EnumT):
            return self.fail("E0201", f"augment() ORs wires; on the enumeration {t} it would make codes that are "
                             "no command (1 | 2 = 3)", e.span,
                             help="augment bits or two-wire bundles; order other commands with `>` (suppression)")
        if e.func == "augment" and isinstance(t, IntT):
            # TR 1151 §6.4 adds graded values (v1 + v2 - v1*v2); a bitwise OR of two numbers is neither
            return self.fail("E0201", f"augment() ORs wires; on the integer {t} it would send a number no module "
                             "sent (1 | 2 = 3)", e.span,
                             help="augment bits, bits[N] or two-wire bundles; order numbers with `>` (suppression), "
                                  "or add them in one module's output")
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
        node.origin = self.stmt.span.file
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
    rejected: set = set()  # modules of a statement already reported as a second driver
    named: dict[tuple[ir.Output, str | None], Span] = {}  # where each output (or wire tap) is first named
    settled = _settled(ctx)
    for stmt in [s for s in ctx.arbitrations if not s.add and s not in settled]:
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
                                help="merge them into one arbitration statement that orders all the modules"
                                if clash.span.file == stmt.span.file else
                                f"to add modules to {clash.span.file}'s chain without editing it, write `{key} <+ ...`")
            d.notes.append(("the other driver is here", clash.span))
            rejected.update(c.names.resolve(n, stmt.span.file) or n for n in _arb_names(stmt.arb))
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
    adds = [s for s in ctx.arbitrations if s.add]
    for stmt in adds:
        add_to_chain(ctx, stmt, wired, named, adds)
    # implicit wiring and driver checks
    outputs_of: dict[str, list[ir.Output]] = {}  # by actuator, once: a scan per actuator is quadratic
    for o in c.outputs():
        outputs_of.setdefault(o.actuator, []).append(o)
    for a in c.actuators.values():
        outs = [o for o in outputs_of.get(a.name, ()) if o.type not in (ERR, None)]
        unwired = [o for o in outs if o not in wired]
        if a.driver is None and not a.wire_drivers:
            if any(k == a.name or k.startswith(a.name + ".") for k in seen):
                continue  # its statement failed; already reported
            if not outs:
                if a.span.file != c.names.root or not c.modules:
                    continue  # an imported device this circuit does not use (dropped by prune_unused), or a device file
                if a.name not in outputs_of:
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
            if o.module.name in rejected or o.module.array in rejected:
                continue
            ctx.diags.error("E0403", f"module '{o.module.name}' drives {o.target} but is not in {a.name}'s arbitration",
                            (o.target_span or o.span),
                            help=f"add it to the `{a.name} <- ...` statement at the priority it should have")
        if not a.expire_explicit:
            mods = [o.module for o in outs]
            a.expire = ir.Dur(max((m.period for m in mods), default=1), None, "")


def _settled(ctx: PassContext) -> list[A.Arbitration]:
    """Imported chains the root file re-places: when two imported files each write `ACT <- ...`
    (Swivel's `rotate <- quench > twist > limp` beside navigation's), the importer settles it
    by naming the one's modules in its own `ACT <+ ...` statements; that chain is not built
    and its modules go where those statements put them (an unplaced one is E0403)."""
    c = ctx.circuit
    root = c.names.root
    chains = [s for s in ctx.arbitrations if not s.add]
    placed: dict[str, set[str]] = {}
    for s in ctx.arbitrations:
        if s.add and s.span.file == root:
            placed.setdefault(_key(s), set()).update(_resolved(c, s))
    out: list[A.Arbitration] = []
    for s in chains:
        key = _key(s)
        others = [o for o in chains if o is not s and _key(o) == key and all(o is not x for x in out)]
        if s.span.file != root and others and all(o.span.file != root for o in others) \
                and placed.get(key, set()) & set(_resolved(c, s)):
            out.append(s)
    return out


def _key(s: A.Arbitration) -> str:
    return s.target.actuator + (f".{s.target.wire}" if s.target.wire else "")


def _resolved(c: ir.Circuit, s: A.Arbitration) -> list[str]:
    out = []
    for n in _arb_names(s.arb):
        r = c.names.resolve(n, s.span.file)
        out.append(r if isinstance(r, str) else n)
    return out


def _edge(c: ir.Circuit, ent, a: ir.Actuator) -> None:
    c.graph.add_edge(ent.module.key if isinstance(ent, ir.Output) else ent.key, a.key, register=False)


def _arb_names(e: A.ArbExpr) -> list[str]:
    if isinstance(e, A.ArbRef):
        return [e.name]
    if isinstance(e, A.ArbChain):
        return [n for t in e.terms for n in _arb_names(t)]
    if isinstance(e, A.ArbCall):
        return [n for a in e.args if isinstance(a, A.ArbExpr) for n in _arb_names(a)]
    return []


def _slots(root, parent=None, port=None):
    """Every place a source enters the tree, dominant first (priority order):
    (source, parent node or None for the actuator, port index)."""
    yield root, parent, port
    if isinstance(root, ir.Node):
        for i, p in enumerate(root.ports):
            yield from _slots(p.source, root, i)


def _module_of(src) -> ir.Module | None:
    """The module a leaf stands for: its output, or a wire tap of its output."""
    if isinstance(src, ir.Output):
        return src.module
    if isinstance(src, ir.Node) and src.kind == "wire" and isinstance(src.ports[0].source, ir.Output):
        return src.ports[0].source.module
    return None


def add_to_chain(ctx: PassContext, stmt: A.Arbitration, wired: dict, named: dict, adds: list[A.Arbitration]) -> None:
    """`ACT <+ NEW [above X | below Y] [as suppressor | as inhibitor] [hold T]`: a higher level
    adds one node to an imported chain (subsumption by addition, §2.2): NEW suppresses (or
    inhibits) the part of the chain at the named point and everything below it, and the
    lower file's nodes are left exactly as they were."""
    c = ctx.circuit
    tgt = stmt.target
    a = c.actuators.get(tgt.actuator)
    if a is None:
        ctx.diags.error("E0101" if tgt.actuator not in c.modules else "E0406",
                        f"unknown actuator '{tgt.actuator}'", tgt.span)
        return
    key = tgt.actuator + (f".{tgt.wire}" if tgt.wire else "")
    root = a.wire_drivers.get(tgt.wire) if tgt.wire else a.driver
    if root is None and not tgt.wire:
        # a lower file's lone module drives the actuator without a statement
        added = {c.names.resolve(n, s.span.file) for s in adds if s.target.actuator == a.name for n in _arb_names(s.arb)}
        outs = [o for o in c.outputs() if o.actuator == a.name and o not in wired and o.type not in (ERR, None)
                and o.module.name not in added and (o.module.array or o.module.name) not in added]
        if len(outs) == 1 and outs[0].wire is None:
            root = a.driver = outs[0]
            wired[outs[0]] = stmt
            _edge(c, root, a)
    if root is None:
        ctx.diags.error("E0407", f"{key} has no chain to add to", tgt.span,
                        help=f"`<+` adds to an imported arbitration; to write the whole chain, use `{key} <- ...`")
        return
    kind = "suppressor"
    if stmt.kind is not None:
        kind = stmt.kind[0]
        if kind not in ("suppressor", "inhibitor"):
            ctx.diags.error("E0407", f"'{kind}' is not a node kind for `<+`", stmt.kind[1],
                            help="write `as suppressor` (the default) or `as inhibitor`")
            return
    b = Builder(ctx, stmt)
    new = b.build(stmt.arb)
    for o, wire, where in b.used:
        if wire is None and ((o, None) in named or wired.get(o, stmt) is None):
            d = ctx.diags.error("E0405", f"module '{o.module.name}' is wired into {o.actuator}'s arbitration twice",
                                where, help="a module's output enters one place in the network")
            if (o, None) in named:
                d.notes.append(("first wired here", named[(o, None)]))
        named.setdefault((o, wire), where)
        wired[o] = stmt
    if new is None:
        return
    slot, below_bottom = _find_slot(ctx, c, root, stmt)
    if slot is None:
        return
    old, parent, port = slot
    old_src = (old, old.type, _modules_under(old))
    if below_bottom:  # `below Y` where Y is the last of the chain: Y keeps its place over NEW
        made = b.suppress(old_src, new, stmt.span, None, None)
    elif kind == "inhibitor":
        if isinstance(old.type, (VectorT, ThetaT)):
            ctx.diags.error("E0201", f"vector commands and theta-space patterns are fused, not inhibited: {key} "
                            f"carries {old.type}", stmt.span,
                            help="write the fusion in one statement: ACT <- vsum(a, b) or theta(a, b)")
            return
        if new[1] != old.type:
            ctx.diags.error("E0201", f"cannot inhibit {old.type} with {new[1]}", stmt.span)
            return
        made = b.new_node("vinhibit" if isinstance(old.type, GradedT) else "inhibit", stmt.span, old.type, [ir.Port("dominant", new[0]), ir.Port("inferior", old)],
                          new[2] + old_src[2], timed_mods=new[2])
    else:
        made = b.suppress(new, old_src, stmt.span, None, None)
    if made is None:
        return
    node = made[0]
    g = c.graph
    old_key = old.module.key if isinstance(old, ir.Output) else old.key
    if parent is None:
        if tgt.wire:
            a.wire_drivers[tgt.wire] = node
        else:
            a.driver = node
        if g.has_edge(old_key, a.key):
            g.remove_edge(old_key, a.key)
        _edge(c, node, a)
    else:
        parent.ports[port].source = node
        still = any((p.source.module.key if isinstance(p.source, ir.Output) else p.source.key) == old_key
                    for p in parent.ports)
        if not still and g.has_edge(old_key, parent.key):
            g.remove_edge(old_key, parent.key)
        g.add_edge(node.key, parent.key, register=False)


def _find_slot(ctx: PassContext, c: ir.Circuit, root, stmt: A.Arbitration):
    """The slot NEW takes: ((source, parent, port), below_bottom) or (None, False) after an error."""
    slots = list(_slots(root))
    if stmt.place is None:
        return slots[0], False
    where, name, span = stmt.place
    found = c.names.resolve(name, stmt.span.file)
    if isinstance(found, Ambiguous):
        ctx.diags.error("E0111", found.message(), span, help="write the qualified name of the one you mean")
        return None, False
    found = found or name
    if found in c.levels:
        wanted = set(c.levels[found])
    elif found in c.modules or any(m.array == found for m in c.modules.values()):
        wanted = {m.name for m in c.modules.values() if m.name == found or m.array == found}
    else:
        ctx.diags.error("E0101", f"unknown module or level '{name}'", span)
        return None, False
    # leaves in priority order; a leaf that is a node's dominant stands for that node
    leaves = [(i, sl) for i, sl in enumerate(slots) if _module_of(sl[0]) is not None
              and not (isinstance(sl[0], ir.Output) and sl[1] is not None and sl[1].kind == "wire")]
    hits = [(i, sl) for i, sl in leaves if _module_of(sl[0]).name in wanted]
    if not hits:
        names = ", ".join(dict.fromkeys(_module_of(sl[0]).name for _, sl in leaves))
        ctx.diags.error("E0407", f"'{name}' is not in {stmt.target.actuator}'s chain", span,
                        help=f"the chain is: {names}")
        return None, False
    i, (src, parent, port) = hits[0] if where == "above" else hits[-1]
    dominant = parent is not None and parent.ports[port].role == "dominant" and parent.kind != "wire"
    if where == "above":
        if dominant:  # the node X dominates: NEW goes over X and everything X suppresses
            return _slot_of(slots, parent), False
        return (src, parent, port), False
    if dominant:  # below Y: NEW goes over what Y suppresses
        return (parent.ports[1 - port].source, parent, 1 - port), False
    return (src, parent, port), True


def _slot_of(slots, node):
    return next(sl for sl in slots if sl[0] is node)
