"""Space tables drawn as the seed draws them: one box per array of agents.

`module veer[i in 0..15]` expands to sixteen modules and, on its actuator, a chain of
sixteen suppressors.  Figure 5-5 draws VEER as one module, so the agents of an array
(in one level) become one box, `VEER[0..15]`, and an unbroken run of their
suppressors on one actuator becomes one node.  `herbertc diagram --agents` draws
every agent instead.  The model keeps `aliases` (agent vertex -> table vertex) so a
diff can colour the table when one of its agents changed.
"""
from __future__ import annotations

from collections import defaultdict

from .. import ir
from ..nodes import KINDS
from .model import Edge, Model, Vertex, _label, _mode, _packets


def collapse(m: Model, c: ir.Circuit) -> Model:
    arrays: dict[str, list[ir.Module]] = defaultdict(list)
    for mod in c.modules.values():
        if mod.array is not None:
            arrays[mod.array].append(mod)
    alias: dict[str, str] = {}
    for name, agents in sorted(arrays.items()):
        levels = {m.vertices[a.key].cluster for a in agents}
        if len(agents) < 2 or len(levels) != 1:
            continue
        agents.sort(key=lambda a: a.index or 0)
        table = f"table:{name}"
        modes = {_mode(a.mode) for a in agents if a.mode is not None}
        packets = {_packets(a) for a in agents} - {""}
        lines = [f"space table: {len(agents)} agents", *(modes if len(modes) == 1 else ()),
                 *(packets if len(packets) == 1 else ())]
        attrs = {"label": _label(f"{name.upper()}[{agents[0].index}..{agents[-1].index}]", *lines), "shape": "box",
                 "tooltip": ", ".join(a.name for a in agents)}
        if modes:
            attrs["peripheries"] = "2"
        m.add(Vertex(table, attrs, levels.pop()))
        for a in agents:
            alias[a.key] = table
        _collapse_nodes(m, c, name, {a.name for a in agents}, alias)
    if not alias:
        return m
    out = Model(m.name, m.title, clusters=m.clusters)
    for v in m.vertices.values():
        if v.id not in alias:
            out.add(v)
    for e in m.edges.values():
        src, dst = alias.get(e.src, e.src), alias.get(e.dst, e.dst)
        if src != dst:
            ne = Edge(src, dst, dict(e.attrs))
            out.edges.setdefault(ne.key, ne)
    out.aliases = {**m.aliases, **alias}
    return out


def _collapse_nodes(m: Model, c: ir.Circuit, name: str, agents: set[str], alias: dict[str, str]) -> None:
    """Per actuator: the agents' nodes, if they form one unbroken chain of one kind."""
    by_target: dict[str, list[ir.Node]] = defaultdict(list)
    for n in c.nodes.values():
        dom = next((p.source for p in n.ports if p.role in ("dominant", "blocker")), None)
        if isinstance(dom, ir.Output) and dom.module.name in agents:
            by_target[n.target].append(n)
    for target, nodes in sorted(by_target.items()):
        ids = {n.id for n in nodes}
        kinds = {n.kind for n in nodes}
        inner = [n for n in nodes if isinstance(_inferior(n), ir.Node) and _inferior(n).id in ids]  # type: ignore[union-attr]
        fed = {_inferior(n).id for n in inner}  # type: ignore[union-attr]
        if len(nodes) < 2 or len(kinds) != 1 or len(inner) != len(nodes) - 1 or len(fed) != len(inner):
            continue  # interleaved with other modules: leave the nodes as they are
        first = m.vertices[nodes[0].key]
        kind = KINDS.get(nodes[0].kind)
        vid = f"tablenode:{target}.{name}"
        attrs = {k: v for k, v in first.attrs.items() if k != "group"}
        doc = f" ({kind.doc})" if kind else ""
        m.add(Vertex(vid, dict(attrs, tooltip=f"{target}: {len(nodes)} {nodes[0].kind} nodes, one per agent of "
                                                f"{name.upper()}, in the chain's order{doc}"), first.cluster))
        for n in nodes:
            alias[n.key] = vid


def _inferior(n: ir.Node) -> ir.Source | None:
    return next((p.source for p in n.ports if p.role not in ("dominant", "blocker")), None)
