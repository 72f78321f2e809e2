"""A circuit as a drawing: vertices and edges in the style of TR 1151's figures.

Sensors (P's) at the left, actuator resources (A's) at the right, modules as boxes
grouped into their level of competence, derived predicates (signals) and standalone
monostables as their own rounded boxes, arbitration nodes as small circles marked
with their kind (S, I, OR, AN, W, L; partial suppression is an S on one wire).  A
chain of partial suppressors on a two-wire bundle is drawn as in figure 3-6: the
bundle splits into its wires, each suppressor sits on its own wire, and the wires
rejoin.  Vertex ids are the IR keys ("module:deposit"), so they only depend on names.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from html import escape

from .. import ir
from ..nodes import KINDS
from ..exprtext import expr_text, num_text
from ..types import TwoWireT


@dataclass
class Vertex:
    id: str
    attrs: dict[str, str]  # DOT attributes; "label" may be an HTML label (<...>)
    cluster: str | None = None  # level name
    rank: str | None = None  # "source" (sensors) | "sink" (actuators)


@dataclass
class Edge:
    src: str
    dst: str
    attrs: dict[str, str] = field(default_factory=dict)

    @property
    def key(self) -> tuple[str, str, str]:
        return (self.src, self.dst, self.attrs.get("headport", "") + self.attrs.get("label", ""))


@dataclass
class Model:
    name: str
    title: str
    vertices: dict[str, Vertex] = field(default_factory=dict)
    edges: dict[tuple[str, str, str], Edge] = field(default_factory=dict)
    clusters: dict[str, dict[str, str]] = field(default_factory=dict)  # level -> cluster attrs
    aliases: dict[str, str] = field(default_factory=dict)  # IR key -> the vertex drawing it (tables.py)

    def add(self, v: Vertex) -> None:
        self.vertices[v.id] = v

    def connect(self, src: str, dst: str, **attrs: str) -> None:
        e = Edge(src, dst, dict(attrs))
        self.edges[e.key] = e


def _h(text: str) -> str:
    return escape(text, quote=True)


def _label(title: str, *lines: str, bold: bool = True) -> str:
    head = f"<B>{_h(title)}</B>" if bold else _h(title)
    rest = "".join(f'<BR/><FONT POINT-SIZE="9">{_h(s)}</FONT>' for s in lines if s)
    return f"<{head}{rest}>"


def _dur(d: ir.Dur) -> str:
    if d.param is not None:
        return f"{d.param.name.split('.')[-1]} = {d.param.source_text}"
    return str(d)


def _mode(m: ir.Monostable) -> str:
    s = f"mode: {m.kind} for {_dur(m.duration)}"
    return s + (f", refractory {_dur(m.refractory)}" if m.refractory else "")


def _packets(m: ir.Module) -> str:
    if m.once:
        return "packets once"
    if m.every is not None:
        return f"packets every {_dur(m.every)}" + (f" phase {_dur(m.phase)}" if m.phase else "")
    return ""


def _other_params(m: ir.Module) -> str:
    """The module's parameters the mode and packet lines do not show (one read only in a
    condition, `held(x, parked)`): an edit of any parameter shows in the diagram."""
    durs = [m.every, m.phase] + ([m.mode.duration, m.mode.refractory] if m.mode else [])
    shown = {d.param.name for d in durs if d is not None and d.param is not None}
    return ", ".join(f"{p.name.split('.')[-1]} = {p.source_text}" for p in m.params if p.name not in shown)


def vid(src: ir.Source) -> str:
    return src.module.key if isinstance(src, ir.Output) else src.key


def _drawn(c: ir.Circuit, key: str) -> bool:
    ent = c.entity(key)
    if isinstance(ent, (ir.Sensor, ir.Module, ir.Node, ir.Actuator)):
        return True
    return isinstance(ent, (ir.Signal, ir.Monostable)) and ent.module is None


def _inputs(c: ir.Circuit, key: str) -> set[str]:
    """Drawn vertices feeding `key`, looking through consts, params, lets and modes."""
    out: set[str] = set()
    stack, seen = list(c.graph.predecessors(key)), set()
    while stack:
        k = stack.pop()
        if k in seen or k not in c.graph:
            continue
        seen.add(k)
        if "entity" not in c.graph.nodes[k]:
            continue
        if _drawn(c, k):
            out.add(k)
        elif not k.startswith(("const:", "param:")):
            stack.extend(c.graph.predecessors(k))
    return out


def _partial_chains(c: ir.Circuit) -> list[list[ir.Node]]:
    """Maximal runs n1 <- n2 <- ... of partial suppressors, each the inferior of the next."""
    def is_partial(s: object) -> bool:
        return isinstance(s, ir.Node) and s.kind == "partial" and isinstance(s.type, TwoWireT)

    consumer: dict[str, ir.Node] = {}
    for n in c.nodes.values():
        if is_partial(n):
            inf = n.port("inferior").source
            if is_partial(inf):
                consumer[inf.id] = n  # type: ignore[union-attr]
    chains = []
    for n in sorted(c.nodes.values(), key=lambda n: n.id):
        if is_partial(n) and not is_partial(n.port("inferior").source):
            chain = [n]
            while chain[-1].id in consumer:
                chain.append(consumer[chain[-1].id])
            chains.append(chain)
    return chains


def _node_vertex(n: ir.Node, level: str | None, origin: str | None = None) -> Vertex:
    sym = "S" if n.kind == "partial" else KINDS[n.kind].symbol if n.kind in KINDS else n.kind
    kind = KINDS.get(n.kind)
    tip = f"{n.id}: {kind.doc if kind else n.kind}; hold {n.hold}" + (f"; lock {n.lock}" if n.lock else "") \
        + (f"; oversample {n.oversample}" if n.oversample > 1 else "")
    attrs = {"label": sym, "shape": "circle", "fixedsize": "true", "width": "0.3" if len(sym) == 1 else "0.4",
             "fontsize": "10", "tooltip": tip}
    if origin is not None:  # a composed circuit: the file whose statement added this node
        attrs.update(xlabel=origin, tooltip=f"{tip}; added by {origin}")
    if n.kind == "wire":
        attrs.update(label=f"W\n{n.wire}", shape="circle", width="0.45", fontsize="8")
    if kind is not None and kind.lockout:
        attrs["peripheries"] = "2"
    return Vertex(n.key, attrs, level)


_DOMINANT = {"dominant", "blocker"}


def build(c: ir.Circuit) -> Model:
    m = Model(c.name, f"{c.name} ({num_text(c.clock_hz)} Hz)")
    level_of = {mod: lv for lv, mods in c.levels.items() for mod in mods}
    composed = len({mod.span.file for mod in c.modules.values()}) > 1
    for lv in c.levels:
        ns = c.names.namespace(c.modules[c.levels[lv][0]].span.file) if composed and c.levels[lv] else ""
        m.clusters[lv] = {"label": f"{lv} ({ns})" if ns and ns not in lv else lv}
    for s in c.sensors.values():
        m.add(Vertex(s.key, {"label": _label(s.name, f"{s.type}" + (f" @ {s.rate_text}" if s.rate_hz else "")),
                             "shape": "plaintext"}, rank="source"))
    for s in c.signals.values():
        if s.module is None:
            m.add(Vertex(s.key, {"label": _label(s.name, expr_text(s.expr)), "shape": "box", "style": "rounded,dashed"}))
    for mono in c.monostables.values():
        if mono.module is None:
            m.add(Vertex(mono.key, {"label": _label(mono.name, _mode(mono), "set when " + expr_text(mono.set_when)),
                                    "shape": "box", "style": "rounded", "peripheries": "2"}))
    for mod in c.modules.values():
        lines = [_mode(mod.mode) if mod.mode else "", _packets(mod), _other_params(mod)]
        attrs = {"label": _label(mod.name.upper(), *lines), "shape": "box"}
        if mod.mode is not None:
            attrs["peripheries"] = "2"  # mode memory: the doubled box
        m.add(Vertex(mod.key, attrs, level_of.get(mod.name)))
    for a in c.actuators.values():
        m.add(Vertex(a.key, {"label": _label(a.name, str(a.type)), "shape": "plaintext"}, rank="sink"))
    for key in sorted(c.graph.nodes):  # data dependencies into drawn vertices
        if key.startswith(("module:", "signal:", "mono:")) and key in m.vertices:
            for src in _inputs(c, key):
                if src in m.vertices and not src.startswith("node:"):
                    if src.startswith("actuator:"):  # a tap reads a wire back: drawn, not ranked
                        m.connect(src, key, color="gray40", constraint="false")  # (dot's init_rank fails on the cycle)
                    else:
                        m.connect(src, key, color="gray40")
    _arbitration(c, m, level_of)
    _node_taps(c, m)
    return m


def _node_taps(c: ir.Circuit, m: Model) -> None:
    """A node tap (`rotate@flip`) reads a node's output back: a dashed edge labelled as written,
    drawn but not ranked (as an actuator tap)."""
    from ..passes.bind_taps import tap_reads
    names = tap_reads(c)
    for key in sorted(c.graph.nodes):
        if key.startswith(("module:", "signal:", "mono:")) and key in m.vertices:
            for src in sorted(_inputs(c, key)):
                if src.startswith("node:") and src in m.vertices:
                    m.connect(src, key, color="gray40", style="dashed", constraint="false",
                              label=names.get((src.split(":", 1)[1], key), ""), fontsize="9")


def _arbitration(c: ir.Circuit, m: Model, level_of: dict[str, str]) -> None:
    chains = _partial_chains(c)
    in_chain = {n.id for ch in chains for n in ch}
    composed = len({n.origin for n in c.nodes.values()}) > 1
    joined = {ch[-1].id: f"join:{ch[0].id}" for ch in chains}

    def source(s: ir.Source) -> str:
        return joined.get(s.id, vid(s)) if isinstance(s, ir.Node) else vid(s)

    def wide(s: ir.Source) -> dict[str, str]:
        t = s.type if isinstance(s, (ir.Node, ir.Output)) else None
        return {"penwidth": "2"} if isinstance(t, TwoWireT) else {}

    for n in c.nodes.values():
        dom = next((p for p in n.ports if p.role in _DOMINANT), None)
        feeder = dom.source if dom is not None else n.ports[0].source
        lv = level_of.get(feeder.module.name) if isinstance(feeder, ir.Output) else None
        m.add(_node_vertex(n, lv, c.names.namespace(n.origin) if composed else None))
        for p in n.ports:
            if n.id in in_chain and p.role == "inferior":
                continue  # drawn by the split below
            port = "n" if p.role in _DOMINANT else "w"
            m.connect(source(p.source), n.key, headport=port, **wide(p.source))
    for ch in chains:
        bundle: TwoWireT = ch[0].type  # type: ignore[assignment]
        split, join = f"split:{ch[0].id}", f"join:{ch[0].id}"
        levels = {m.vertices[n.key].cluster for n in ch}
        lv = levels.pop() if len(levels) == 1 else None
        dot = {"shape": "point", "width": "0.08", "tooltip": f"{ch[0].target} splits into {', '.join(bundle.wires)}"}
        m.add(Vertex(split, dict(dot), lv))
        m.add(Vertex(join, dict(dot, tooltip=f"{ch[0].target}: wires rejoin"), lv))
        inf = ch[0].port("inferior").source
        m.connect(source(inf), split, penwidth="2")
        for w in bundle.wires:
            prev = split
            for n in (x for x in ch if x.wire == w):
                m.connect(prev, n.key, headport="w", label=w if prev == split else "", fontsize="9")
                prev = n.key
            m.connect(prev, join, label=w if prev == split else "", fontsize="9")
    for a in c.actuators.values():
        if a.driver is not None:
            m.connect(source(a.driver), a.key, **wide(a.driver))
        for w in sorted(a.wire_drivers):
            m.connect(source(a.wire_drivers[w]), a.key, label=w, fontsize="9")
        for w, root in ([("", a.driver)] if a.driver is not None else sorted(a.wire_drivers.items())):
            _trunk(m, root, a.name + (f".{w}" if w else ""), joined)
        m.vertices[a.key].attrs["group"] = a.name


def _trunk(m: Model, root: ir.Source, group: str, joined: dict[str, str]) -> None:
    """Line up the path of inferiors from the actuator back to the weakest module
    (graphviz `group`), so the suppressors sit on one straight wire as in the figures."""
    s: ir.Source | None = root
    while s is not None:
        if isinstance(s, ir.Output):
            m.vertices[s.module.key].attrs["group"] = group
            return
        if s.id in joined:
            m.vertices[joined[s.id]].attrs["group"] = group
            m.vertices["split:" + joined[s.id][len("join:"):]].attrs["group"] = group
            while s.kind == "partial" and isinstance(s.port("inferior").source, ir.Node) \
                    and s.port("inferior").source.kind == "partial":
                s = s.port("inferior").source  # type: ignore[assignment]
            s = s.port("inferior").source
            continue
        if s.kind != "partial":
            m.vertices[s.key].attrs["group"] = group
        inf = next((p for p in s.ports if p.role not in _DOMINANT), None)
        s = inf.source if inf is not None else None
